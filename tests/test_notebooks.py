"""Batch runs of the notebooks through papermill's Python API (interactive section off).

Oracles: the DOF count ``2 (N + 1) + 4 + 4 + 1`` of a beam model with elastic contact and a seat
(and ``2 + 4 + 4`` for the lumped body without seat) shows that the injected parameters reach the
model; a softened body (EI = 2e9 N m^2) must fail the 10 Hz design check (free-free first bending
of a uniform beam ``(4.730^2 / 2 pi) sqrt(EI / (m L^4))`` is 7.1 Hz for 1280 kg/m over 25 m);
a bad parameter must stop the run with the package's ParameterError naming it.
"""

from __future__ import annotations

import json
import math
from pathlib import Path

import pytest

papermill = pytest.importorskip("papermill")
nbformat = pytest.importorskip("nbformat")

from coach_model import presets  # noqa: E402

NOTEBOOKS = Path(__file__).resolve().parent.parent / "notebooks"
MODAL = NOTEBOOKS / "01_modal_analysis.ipynb"


def _run(tmp_path: Path, name: str, **parameters):
    output = tmp_path / name
    papermill.execute_notebook(
        str(MODAL), str(output), parameters={"interactive": False, **parameters},
        kernel_name="python3", progress_bar=False, log_output=False, cwd=str(NOTEBOOKS),
        store_widget_state=False)
    return nbformat.read(output, as_version=4)


def _stdout(notebook) -> str:
    return "".join(output.get("text", "") for cell in notebook.cells if cell.cell_type == "code"
                   for output in cell.get("outputs", []) if output.get("output_type") == "stream")


@pytest.mark.slow
def test_modal_notebook_runs_with_overrides(tmp_path):
    n = 10
    notebook = _run(tmp_path, "soft.ipynb", body_bending_stiffness=2e9, n_elements=n)
    text = _stdout(notebook)
    assert f"{n} elements, seat True: {2 * (n + 1) + 4 + 4 + 1} DOFs" in text
    assert "EI = 2e+09 N m^2" in text
    # The uniform free-free beam's first bending, 4.730^2 / (2 pi) sqrt(EI / (m L^4)), is
    # 7.1 Hz here: well under the 10 Hz minimum, so the check must fail.
    coach = presets.modern_coach()
    free_free = 4.730**2 / (2 * math.pi) * math.sqrt(
        2e9 / (coach.body_mass / coach.body_length * coach.body_length**4))
    assert free_free < 10.0
    assert "FAIL" in text and "PASS" not in text
    assert "interactive section skipped" in text
    kinds = {key for cell in notebook.cells for output in cell.get("outputs", [])
             for key in output.get("data", {})}
    assert "application/vnd.plotly.v1+json" in kinds  # the static figures were produced


@pytest.mark.slow
def test_modal_notebook_reads_a_parameters_file(tmp_path):
    path = tmp_path / "coach.json"
    presets.modern_coach(secondary_stiffness=1.0e6).to_json(path)
    assert json.loads(path.read_text())["secondary_stiffness"] == 1.0e6
    notebook = _run(tmp_path, "file.ipynb", params_path=str(path), body="lumped", seat=False)
    text = _stdout(notebook)
    assert "secondary k = 1e+06 N/m" in text
    assert f"lumped body, seat False: {2 + 4 + 4} DOFs" in text
    assert "not applicable" in text  # no bending mode in a rigid body


@pytest.mark.slow
def test_modal_notebook_refuses_bad_parameter(tmp_path):
    with pytest.raises(papermill.PapermillExecutionError) as failure:
        _run(tmp_path, "bad.ipynb", n_elements=0)
    assert failure.value.ename == "ParameterError"
    assert "n_elements = 0" in failure.value.evalue
    assert "500" in failure.value.evalue


# --- 02_ride_response.ipynb --------------------------------------------------------------------
# Oracles: the DOF count 2 (N + 1) + 4 + 4 + 1 shows that n_elements reaches the model; the speed
# printed in km/h is 3.6 times the injected m/s; the injected track class and outputs are named
# in the printed tables; nine static figures are made; a bad speed or track stops the run with
# the package's ParameterError naming the value and the allowed range.

RIDE = NOTEBOOKS / "02_ride_response.ipynb"


def _run_ride(tmp_path: Path, name: str, **parameters):
    output = tmp_path / name
    papermill.execute_notebook(
        str(RIDE), str(output), parameters={"interactive": False, **parameters},
        kernel_name="python3", progress_bar=False, log_output=False, cwd=str(NOTEBOOKS),
        store_widget_state=False)
    return nbformat.read(output, as_version=4)


@pytest.mark.slow
def test_ride_notebook_runs_with_overrides(tmp_path):
    n, speed = 10, 30.0
    outputs = ["body_acceleration@6.25", "seat_acceleration", "secondary_deflection_2"]
    notebook = _run_ride(tmp_path, "ride.ipynb", speed=speed, track="FRA4", n_elements=n,
                         outputs=outputs, speeds=[20.0, 40.0])
    text = _stdout(notebook)
    assert f"{n} elements, seat True: {2 * (n + 1) + 4 + 4 + 1} DOFs" in text
    assert f"v = {speed:g} m/s ({3.6 * speed:.0f} km/h)" in text
    assert "US FRA class 4" in text and "FRA class 4" in text
    assert "outputs: " + ", ".join(outputs) in text
    assert "body_acceleration@6.25 [m/s^2]" in text and "secondary_deflection_2 [m]" in text
    assert "20 m/s" in text and "40 m/s" in text and "60 m/s" not in text
    assert "modal_coupling = " in text
    assert "interactive section skipped" in text
    figures = [output for cell in notebook.cells for output in cell.get("outputs", [])
               if "application/vnd.plotly.v1+json" in output.get("data", {})]
    assert len(figures) == 9


@pytest.mark.slow
@pytest.mark.parametrize("parameters, message", [
    ({"speed": -5}, ["speed = -5", "150 m/s"]),
    ({"track": "FRA9"}, ["'FRA9'", "FRA1, FRA2, FRA3, FRA4, FRA5, FRA6, german_low"]),
    ({"duration": -1.0}, ["duration = -1.0", "> 0 [s]"]),
])
def test_ride_notebook_refuses_bad_parameter(tmp_path, parameters, message):
    with pytest.raises(papermill.PapermillExecutionError) as failure:
        _run_ride(tmp_path, "bad.ipynb", **parameters)
    assert failure.value.ename == "ParameterError"
    for part in message:
        assert part in failure.value.evalue
