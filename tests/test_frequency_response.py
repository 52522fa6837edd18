"""Frequency response: checked against a direct dense solve, symmetry, closed forms and limits.

Oracles (none of them the modal sum under test):
- the direct solve of ``(K - w^2 M + j w C) X = (Ku + j w Cu) P(w)`` (or the wheel forces), one
  dense linear solve per frequency;
- the fore-aft and per-bogie symmetry of the coach (seat at the body centre): the body responds
  only to the part of the axle inputs symmetric within each bogie, so that geometric filtering
  is an exact identity (``track_spectra.md``: bounce ~ cos(w l_c / v) cos(w l_b / v), pitch ~
  sin(w l_c / v) cos(w l_b / v));
- the base-excited single-DOF transmissibility of the seat on the body,
  ``|T|^2 = (1 + (2 zeta r)^2) / ((1 - r^2)^2 + (2 zeta r)^2)`` (``beams_and_oracles.md``);
- the static limit: at 0 Hz with all axles in phase the whole coach follows the track.
"""

from __future__ import annotations

import numpy as np
import pytest

from coach_model import build_model, damped_modes, presets
from coach_model.constants import TWO_PI
from coach_model.errors import ParameterError
from coach_model.modal.modes import is_mirror_symmetric
from coach_model.response import output_set
from coach_model.response._common import phase_factors
from coach_model.response.frequency import (
    FrequencyResponse,
    frequency_response,
    wheel_force_input,
)

OUTPUTS = [
    "body_displacement@0",
    "body_acceleration@12.5",
    "body_velocity@20.3",
    "seat_acceleration",
    "secondary_deflection_2",
    "primary_deflection_1",
    "dof_velocity:bogie 1 pitch",
]


def _models():
    rigid = presets.modern_coach(contact_stiffness=None)
    elastic = presets.modern_coach()
    return {
        "beam-elastic": build_model(elastic),
        "beam-rigid": build_model(rigid),
        "lumped-elastic": build_model(elastic, body="lumped"),
        "lumped-rigid": build_model(rigid, body="lumped"),
        # the seat off mid-length: not mirror-symmetric, the unsplit eigenproblem
        "beam-elastic-seat-off-centre": build_model(elastic.replace(seat_position=7.3)),
        "lumped-rigid-seat-off-centre": build_model(rigid.replace(seat_position=19.0),
                                                    body="lumped"),
    }


MODELS = _models()


def _direct(model, frequencies_hz, names, speed, input="track"):
    """Dense solve per frequency, and the per-axle receptances likewise."""
    outs = output_set(model, names)
    omega = 2.0 * np.pi * np.asarray(frequencies_hz)
    x = np.asarray(model.axle_positions)
    tau = np.zeros(4) if speed is None else (x - x[0]) / speed
    values = np.empty((omega.size, len(outs)), dtype=complex)
    per_axle = np.empty((omega.size, len(outs), 4), dtype=complex)
    for k, w in enumerate(omega):
        Z = model.K - w**2 * model.M + 1j * w * model.C
        if input == "track":
            rhs = model.track_displacement_input + 1j * w * model.track_velocity_input
            track = outs.track_weights
        else:
            rhs = wheel_force_input(model)
            track = np.zeros_like(outs.track_weights)
        X = np.linalg.solve(Z, rhs)  # (n, 4): one column per axle
        power = (1j * w) ** outs.derivatives
        per_axle[k] = power[:, None] * (outs.dof_weights @ X + track)
        values[k] = per_axle[k] @ np.exp(-1j * w * tau)
    return values, per_axle


def _normwise_error(a, b):
    """Largest error of each output over the frequencies, relative to that output's peak."""
    return np.max(np.abs(a - b), axis=0) / np.max(np.abs(b), axis=0)


@pytest.mark.parametrize("name", list(MODELS))
@pytest.mark.parametrize("speed", [None, 27.0])
@pytest.mark.parametrize("input", ["track", "force"])
def test_equals_direct_solve(name, speed, input):
    model = MODELS[name]
    rng = np.random.default_rng(7)
    f = np.concatenate([[0.0], np.sort(rng.uniform(0.05, 100.0, 24))])
    r = frequency_response(model, f, outputs=OUTPUTS, speed=speed, in_phase=speed is None,
                           per_axle=True, input=input)
    values, per_axle = _direct(model, f, OUTPUTS, speed, input)
    assert isinstance(r, FrequencyResponse)
    assert r.values.shape == (f.size, len(OUTPUTS))
    assert r.per_axle.shape == (f.size, len(OUTPUTS), 4)
    # Relative to each output's peak over the frequencies: a strongly attenuated output (the
    # seat's acceleration at 80 Hz, 1e-6 of its peak) is the sum of larger cancelling modal terms.
    # The combined value's scale is that of its axle contributions (in phase the bogie pitch
    # cancels exactly).
    scale = np.max(np.sum(np.abs(per_axle), axis=2), axis=0)
    assert np.all(np.max(np.abs(r.values - values), axis=0) < 1e-9 * scale)
    # Each output's scale: its largest receptance over frequencies and axles (bogie 1's pitch
    # is not driven by bogie 2's axles at all: exactly 0, round-off in the modal sum).
    scale = np.max(np.abs(per_axle), axis=(0, 2))
    assert np.all(np.max(np.abs(r.per_axle - per_axle), axis=(0, 2)) < 1e-9 * scale)
    # Pointwise in the ride band, where nothing is strongly attenuated.
    band = f <= 20.0
    error = np.abs(r.per_axle[band] - per_axle[band])
    assert np.all(error <= 1e-8 * np.abs(per_axle[band]) + 1e-10 * scale[None, :, None])
    # Without per_axle the same values.
    alone = frequency_response(model, f, outputs=OUTPUTS, speed=speed, in_phase=speed is None,
                               input=input)
    assert alone.per_axle is None
    assert np.all(np.abs(alone.values - r.values) <= 1e-12 * scale)


def test_units_names_and_reuse_of_modes(beam_model):
    f = np.linspace(0.5, 30.0, 50)
    modes = damped_modes(beam_model)
    a = frequency_response(beam_model, f, outputs=OUTPUTS, speed=40.0)
    b = frequency_response(beam_model, f, outputs=output_set(beam_model, OUTPUTS), speed=40.0,
                           modes=modes)
    # Modes computed inside take the raw eigensystem (split into its mirror halves on this
    # symmetric coach) and one solve, precomputed modes their
    # left eigenvectors: the same sum to rounding, not bit for bit.
    scale = np.max(np.abs(a.values), axis=0)
    assert np.all(np.max(np.abs(a.values - b.values), axis=0) <= 1e-10 * scale)
    assert a.names == tuple(OUTPUTS)
    assert a.units[0] == "m/m" and a.units[1] == "(m/s^2)/m" and a.units[6] == "(rad/s)/m"
    force = frequency_response(beam_model, f, outputs=["seat_acceleration"], input="force",
                               in_phase=True)
    assert force.units == ("(m/s^2)/N",)
    np.testing.assert_array_equal(a["seat_acceleration"], a.values[:, 3])
    np.testing.assert_allclose(a.angular_frequencies, 2 * np.pi * f)
    assert not a.values.flags.writeable


@pytest.mark.parametrize("body", ["lumped", "beam"])
def test_static_limit_follows_the_track(body, preset):
    """At 0 Hz, all axles in phase, every bounce DOF moves 1 m per m and nothing deflects."""
    model = build_model(preset, body=body)
    names = [f"dof:{label}" for label in model.dofs]
    r = frequency_response(model, [0.0], outputs=names, in_phase=True)
    expected = np.array([0.0 if ("pitch" in d or "theta" in d) else 1.0 for d in model.dofs])
    np.testing.assert_allclose(r.values[0], expected, atol=1e-9)
    deflections = frequency_response(model, [0.0], outputs=["secondary_deflection_1",
                                                    "primary_deflection_4",
                                                    "contact_deflection_2"], in_phase=True)
    np.testing.assert_allclose(deflections.values, 0.0, atol=1e-9)


def test_wheel_force_input_geometry(preset):
    elastic = build_model(preset)
    F = wheel_force_input(elastic)
    expected = np.zeros((elastic.n_dof, 4))
    expected[elastic.axle_dofs, [0, 1, 2, 3]] = 1.0
    np.testing.assert_array_equal(F, expected)
    rigid = build_model(preset.replace(contact_stiffness=None))
    F = wheel_force_input(rigid)
    x_b = preset.bogie_positions
    for i, x in enumerate(preset.axle_positions):
        j = i // 2
        column = np.zeros(rigid.n_dof)
        column[rigid.bogie_dofs[j, 0]] = 1.0
        column[rigid.bogie_dofs[j, 1]] = x - x_b[j]
        np.testing.assert_allclose(F[:, i], column)


# --- geometric filtering of a symmetric coach --------------------------------------------------

SPEED = 33.0


def _half_spacings(preset):
    return preset.bogie_spacing / 2.0, preset.wheelbase / 2.0  # l_c, l_b


@pytest.mark.parametrize("body", ["lumped", "beam"])
@pytest.mark.parametrize("contact", ["elastic", "rigid"])
def test_bounce_filtering_identity(body, contact, preset):
    """Centre outputs: H(v) = H(in phase) exp(-j w (l_b + l_c)/v) cos(w l_b / v) cos(w l_c / v)."""
    assert preset.seat_position == pytest.approx(preset.body_length / 2.0)  # symmetric coach
    params = preset if contact == "elastic" else preset.replace(contact_stiffness=None)
    model = build_model(params, body=body)
    l_c, l_b = _half_spacings(preset)
    centre = preset.body_length / 2.0
    names = [f"body_displacement@{centre}", f"body_acceleration@{centre}", "seat_acceleration"]
    f = np.linspace(0.2, 40.0, 301)
    w = 2 * np.pi * f
    moving = frequency_response(model, f, outputs=names, speed=SPEED).values
    in_phase = frequency_response(model, f, outputs=names, in_phase=True).values
    factor = (np.exp(-1j * w * (l_b + l_c) / SPEED) * np.cos(w * l_b / SPEED)
              * np.cos(w * l_c / SPEED))
    expected = in_phase * factor[:, None]
    assert np.all(_normwise_error(moving, expected) < 1e-9)


@pytest.mark.parametrize("body", ["lumped", "beam"])
def test_pitch_filtering_identity(body, preset):
    """Body pitch: the axles of a symmetric coach act as h (1, 1, -1, -1), giving
    4 j h exp(-j w (l_b + l_c)/v) cos(w l_b / v) sin(w l_c / v); nothing in phase."""
    model = build_model(preset, body=body)
    l_c, l_b = _half_spacings(preset)
    name = "dof:body pitch"
    f = np.linspace(0.2, 40.0, 301)
    w = 2 * np.pi * f
    if body == "lumped":
        r = frequency_response(model, f, outputs=[name], speed=SPEED, per_axle=True)
        h = r.per_axle[:, 0, :]
        moving = r.values[:, 0]
        in_phase = frequency_response(model, f, outputs=[name], in_phase=True).values[:, 0]
    else:
        # body_displacement at x minus at L - x: antisymmetric about the centre, like pitch.
        L = preset.body_length
        names = ["body_displacement@3.0", f"body_displacement@{L - 3.0}"]
        r = frequency_response(model, f, outputs=names, speed=SPEED, per_axle=True)
        h = r.per_axle[:, 0, :] - r.per_axle[:, 1, :]
        moving = r.values[:, 0] - r.values[:, 1]
        in_phase = (frequency_response(model, f, outputs=names,
                                       in_phase=True).values @ np.array([1.0, -1.0]))
    scale = np.max(np.abs(h))
    # symmetry of the per-axle receptances
    np.testing.assert_allclose(h[:, 1], h[:, 0], rtol=0, atol=1e-9 * scale)
    np.testing.assert_allclose(h[:, 2], -h[:, 0], rtol=0, atol=1e-9 * scale)
    np.testing.assert_allclose(h[:, 3], -h[:, 0], rtol=0, atol=1e-9 * scale)
    np.testing.assert_allclose(in_phase, 0.0, atol=1e-9 * scale)
    expected = (4j * h[:, 0] * np.exp(-1j * w * (l_b + l_c) / SPEED) * np.cos(w * l_b / SPEED)
                * np.sin(w * l_c / SPEED))
    assert np.max(np.abs(moving - expected)) < 1e-9 * np.max(np.abs(expected))


def test_filtering_zeros(preset, lumped_model, beam_model):
    """Zeros at f = (2k+1) v/(4 l_c) (bounce), k v/(2 l_c) (pitch), (2k+1) v/(4 l_b) (bogie
    bounce, hence every body output)."""
    l_c, l_b = _half_spacings(preset)
    v = SPEED
    k = np.arange(4)
    bounce_zeros = (2 * k + 1) * v / (4 * l_c)
    pitch_zeros = (k + 1) * v / (2 * l_c)
    bogie_zeros = (2 * k[:2] + 1) * v / (4 * l_b)
    grid = np.linspace(0.1, 30.0, 400)

    def peak(model, names):
        return np.max(np.abs(frequency_response(model, grid, outputs=names, speed=v).values),
                      axis=0)

    centre = f"body_displacement@{preset.body_length / 2}"
    for model in (lumped_model, beam_model):
        names = [centre, "seat_acceleration"]
        at = frequency_response(model, bounce_zeros, outputs=names, speed=v).values
        assert np.all(np.abs(at) < 1e-9 * peak(model, names))
    at = frequency_response(lumped_model, pitch_zeros, outputs=["dof:body pitch"], speed=v).values
    assert np.all(np.abs(at) < 1e-9 * peak(lumped_model, ["dof:body pitch"]))
    body_names = ["body_acceleration@0", centre, "secondary_deflection_1", "dof:bogie 2 bounce"]
    for model in (lumped_model, beam_model):
        at = frequency_response(model, bogie_zeros, outputs=body_names, speed=v).values
        scale = np.max(np.abs(frequency_response(model, np.linspace(0.1, 60, 600),
                                                 outputs=body_names,
                                                 speed=v).values), axis=0)
        assert np.all(np.abs(at) < 1e-9 * scale)
    # and not zero in between (the test can fail)
    between = frequency_response(lumped_model, bounce_zeros[:2] + 0.3 * v / (4 * l_c),
                                 outputs=[centre], speed=v).values
    assert np.all(np.abs(between) > 1e-3 * peak(lumped_model, [centre]))


# --- the seat on the body: single-DOF base-excitation transmissibility -------------------------

@pytest.mark.parametrize("speed", [None, 41.0])
def test_seat_transmissibility(speed, preset):
    params = preset.replace(seat_position=7.3)
    model = build_model(params)
    x = params.seat_position
    f = np.linspace(0.0, 60.0, 241)
    r = frequency_response(model, f, outputs=["seat_displacement", f"body_displacement@{x}",
                                      "seat_acceleration", f"body_acceleration@{x}"],
                           speed=speed, in_phase=speed is None)
    m, k, c = params.seat_mass, params.seat_stiffness, params.seat_damping
    ratio = 2 * np.pi * f / np.sqrt(k / m)
    zeta = c / (2 * np.sqrt(k * m))
    T2 = (1 + (2 * zeta * ratio) ** 2) / ((1 - ratio**2) ** 2 + (2 * zeta * ratio) ** 2)
    H = r.values
    # A ratio of two modal sums: above the ride band both are small sums of larger modal terms
    # (see test_equals_direct_solve), hence 1e-6 there and 1e-8 below 15 Hz.
    low = (f > 0.0) & (f <= 15.0)  # (the acceleration ratio is 0/0 at 0 Hz)
    for rtol, part in ((1e-8, low), (1e-6, f > 0.0)):
        np.testing.assert_allclose(np.abs(H[part, 0] / H[part, 1]) ** 2, T2[part], rtol=rtol)
        np.testing.assert_allclose(np.abs(H[part, 2] / H[part, 3]) ** 2, T2[part], rtol=rtol)
    w = 2 * np.pi * f
    T = (k + 1j * w * c) / (k - m * w**2 + 1j * w * c)
    np.testing.assert_allclose(H[:, 0] / H[:, 1], T, rtol=1e-6)


# --- errors ------------------------------------------------------------------------------------

@pytest.mark.parametrize("bad", [[], [1.0, 1.0], [2.0, 1.0], [-1.0, 2.0], [0.0, np.nan],
                                 [[1.0, 2.0]], "abc"])
def test_bad_frequencies(bad, lumped_model):
    with pytest.raises(ParameterError) as info:
        frequency_response(lumped_model, bad, outputs=["seat_acceleration"], in_phase=True)
    assert info.value.key == "frequencies_hz"


@pytest.mark.parametrize("bad", [0.0, -5.0, np.nan, np.inf, "fast", True])
def test_bad_speed(bad, lumped_model):
    with pytest.raises(ParameterError) as info:
        frequency_response(lumped_model, [1.0], outputs=["seat_acceleration"], speed=bad)
    assert info.value.key == "speed"


@pytest.mark.parametrize("bad", ["body_acceleration@30", "body_acceleration@-1", "nonsense",
                                 "dof:no such dof", []])
def test_bad_outputs(bad, lumped_model):
    with pytest.raises(ParameterError) as info:
        frequency_response(lumped_model, [1.0], outputs=bad, in_phase=True)
    assert info.value.key in ("output", "outputs")


def test_other_bad_arguments(lumped_model, beam_model, preset):
    with pytest.raises(ParameterError) as info:
        frequency_response(lumped_model, [1.0], outputs=["seat_acceleration"], input="voltage",
                           in_phase=True)
    assert info.value.key == "input"
    with pytest.raises(ParameterError) as info:
        frequency_response(lumped_model, [1.0], outputs=["seat_acceleration"],
                           modes=damped_modes(beam_model), in_phase=True)
    assert info.value.key == "modes"
    with pytest.raises(ParameterError) as info:
        frequency_response(lumped_model, [1.0], outputs=["seat_acceleration"], per_axle="yes",
                           in_phase=True)
    assert info.value.key == "per_axle"
    with pytest.raises(ParameterError) as info:
        frequency_response(lumped_model, [1.0], in_phase=True,
                           outputs=output_set(beam_model, ["seat_acceleration"]))
    assert info.value.key == "outputs"
    rigid = build_model(preset.replace(contact_stiffness=None), body="lumped")
    with pytest.raises(ParameterError):
        frequency_response(rigid, [1.0], outputs=["contact_deflection_1"], in_phase=True)


@pytest.mark.parametrize("speed", [1.0, 30.0, 150.0])
def test_axle_phase_factors_by_reduced_angles(beam_model, speed):
    """cos/sin of the angle reduced in whole turns against the complex exponential, up to
    angles of a few thousand radians (1 m/s, 200 Hz, 20 m between the outer axles)."""
    omega = TWO_PI * np.linspace(0.0, 200.0, 4001)
    x = np.asarray(beam_model.axle_positions)
    delays = (x - x[0]) / speed
    expected = np.exp(-1j * np.outer(omega, delays))
    got = phase_factors(omega, delays)
    assert got.shape == expected.shape
    # the angle itself is known to eps * angle only: compare at that level
    angle = np.outer(omega, delays)
    assert np.all(np.abs(got - expected) <= 4e-16 * (1.0 + angle))


def test_both_eigenproblem_paths_are_exercised():
    """The symmetric coaches above take the split (mirror halves) path, the others the whole
    eigenproblem; test_equals_direct_solve checks both against a dense solve."""
    symmetric = {name: is_mirror_symmetric(model) for name, model in MODELS.items()}
    assert symmetric["beam-elastic"] and symmetric["lumped-rigid"]
    assert not symmetric["beam-elastic-seat-off-centre"]
    assert not symmetric["lumped-rigid-seat-off-centre"]
