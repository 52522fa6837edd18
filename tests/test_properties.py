"""Property-based tests over realistic coaches (hypothesis)."""

from __future__ import annotations

import json
import tempfile
from pathlib import Path

import numpy as np
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from coach_model import CoachParameters, build_model, presets, undamped_modes

SETTINGS = settings(max_examples=25, deadline=None,
                    suppress_health_check=[HealthCheck.too_slow])
BASE = presets.modern_coach()


def around(key: str, decades: float = 0.5):
    """The preset value times 10^u, u uniform in [-decades, decades]."""
    value = getattr(BASE, key)
    return st.floats(-decades, decades).map(lambda u: value * 10.0**u)


@st.composite
def coaches(draw):
    length = draw(st.floats(18.0, 28.0))
    spacing = draw(st.floats(0.5, 0.8)) * length
    contact = draw(st.one_of(st.none(), around("contact_stiffness")))
    return BASE.replace(
        body_mass=draw(st.floats(20e3, 60e3)),
        body_length=length,
        body_bending_stiffness=draw(st.floats(1e9, 1e10)),
        body_section_rotary_inertia=draw(st.floats(0.0, 2.0 * BASE.body_section_rotary_inertia)),
        body_damping_beta=draw(st.floats(0.0, 1e-3)),
        bogie_spacing=spacing,
        wheelbase=draw(st.floats(1.8, 3.0)),
        bogie_mass=draw(around("bogie_mass", 0.2)),
        secondary_stiffness=draw(around("secondary_stiffness")),
        secondary_damping=draw(around("secondary_damping")),
        primary_stiffness=draw(around("primary_stiffness")),
        primary_damping=draw(around("primary_damping")),
        contact_stiffness=contact,
        seat_stiffness=draw(around("seat_stiffness")),
        seat_damping=draw(around("seat_damping")),
        seat_position=draw(st.floats(0.0, 1.0)) * length,
    )


def rigid_lift(model) -> np.ndarray:
    z = np.zeros(model.n_dof)
    z[model.body_dofs[0::2] if model.body == "beam" else model.body_dofs[:1]] = 1.0
    z[model.bogie_dofs[:, 0]] = 1.0
    z[model.axle_dofs] = 1.0
    if model.has_seat:
        z[model.seat_dof] = 1.0
    return z


@SETTINGS
@given(coach=coaches(), body=st.sampled_from(["beam", "lumped"]), seat=st.booleans(),
       n_elements=st.integers(2, 12))
def test_matrices_and_frequencies(coach, body, seat, n_elements):
    model = build_model(coach, body=body, n_elements=n_elements, seat=seat)
    for matrix in (model.M, model.K):
        np.testing.assert_allclose(matrix, matrix.T, rtol=0, atol=1e-9 * np.abs(matrix).max())
        np.linalg.cholesky(matrix)
    C = model.C
    np.testing.assert_allclose(C, C.T, rtol=0, atol=1e-9 * np.abs(C).max())
    assert np.linalg.eigvalsh(C).min() > -1e-9 * np.abs(C).max()
    modes = undamped_modes(model)
    f = modes.frequencies_hz
    assert np.all(np.isfinite(f)) and np.all(f > 0)
    assert len(modes.labels) == len(model.dofs) == model.n_dof
    # A uniform lift of the track lifts the whole coach rigidly.
    z = np.linalg.solve(model.K, model.track_displacement_input @ np.ones(4))
    np.testing.assert_allclose(z, rigid_lift(model), atol=1e-8)


@SETTINGS
@given(coach=coaches())
def test_stiff_beam_bounce_and_pitch_match_the_lumped_body(coach):
    stiff = coach.replace(body_bending_stiffness=1000.0 * coach.body_bending_stiffness)
    beam = undamped_modes(build_model(stiff, seat=False)).frequencies_hz[:2]
    lumped = undamped_modes(build_model(stiff, body="lumped", seat=False)).frequencies_hz[:2]
    np.testing.assert_allclose(beam, lumped, rtol=1e-3)


@SETTINGS
@given(coach=coaches())
def test_reversed_seat_keeps_the_frequencies(coach):
    mirrored = coach.replace(seat_position=coach.body_length - coach.seat_position)
    a = undamped_modes(build_model(coach)).frequencies_hz
    b = undamped_modes(build_model(mirrored)).frequencies_hz
    np.testing.assert_allclose(a, b, rtol=1e-8)


@SETTINGS
@given(coach=coaches())
def test_json_round_trip(coach):
    assert CoachParameters.from_dict(json.loads(json.dumps(coach.to_dict()))) == coach
    with tempfile.TemporaryDirectory() as folder:
        path = Path(folder) / "coach.json"
        coach.to_json(path)
        assert CoachParameters.from_json(path) == coach
