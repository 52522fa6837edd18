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
    assert "1 <= n_elements <= 500" in failure.value.evalue
