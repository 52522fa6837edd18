"""Assembled coach models: sizes, matrix properties, statics against hand calculations, inputs."""

from __future__ import annotations

import math

import numpy as np
import pytest
import scipy.linalg

from coach_model import build_model, presets
from coach_model.errors import ParameterError
from coach_model.model import critical_compression

#: Rigid wheel-rail contact: no contact spring, hence no contact damper either.
RIGID = {"contact_stiffness": None, "contact_damping": None}

CONFIGS = [(body, seat, rigid) for body in ("beam", "lumped") for seat in (True, False)
           for rigid in (False, True)]


def make(params, body, seat, rigid, n_elements=7):
    if rigid:
        params = params.replace(**RIGID)
    return build_model(params, body=body, n_elements=n_elements, seat=seat)


def series_compliance(p) -> float:
    """Vertical compliance under one bogie pivot of secondary + 2 primaries + 2 contacts [m/N]:
    the pivot carries F, each axle F/2."""
    contact = 0.0 if p.rigid_contact else 1.0 / (2.0 * p.contact_stiffness)
    return 1.0 / p.secondary_stiffness + 1.0 / (2.0 * p.primary_stiffness) + contact


# -- sizes and labels -----------------------------------------------------------------------------
@pytest.mark.parametrize(("body", "n_elements", "seat", "rigid", "n_dof"), [
    ("beam", 7, True, False, 25), ("beam", 7, False, False, 24), ("beam", 7, True, True, 21),
    ("beam", 1, False, True, 8), ("beam", 30, True, False, 71), ("lumped", 7, False, False, 10),
    ("lumped", 7, True, False, 11), ("lumped", 7, False, True, 6)])
def test_dof_counts(preset, body, n_elements, seat, rigid, n_dof):
    model = make(preset, body, seat, rigid, n_elements)
    assert model.n_dof == n_dof
    assert len(model.dofs) == n_dof
    assert len(set(model.dofs)) == n_dof
    assert model.M.shape == model.C.shape == model.K.shape == (n_dof, n_dof)
    assert model.track_displacement_input.shape == (n_dof, 4)
    assert model.track_velocity_input.shape == (n_dof, 4)
    n_body = 2 * (n_elements + 1) if body == "beam" else 2
    np.testing.assert_array_equal(model.body_dofs, np.arange(n_body))
    np.testing.assert_array_equal(model.bogie_dofs, [[n_body, n_body + 1],
                                                      [n_body + 2, n_body + 3]])
    assert len(model.axle_dofs) == (0 if rigid else 4)
    assert model.has_seat == seat
    assert model.seat_dof == (n_dof - 1 if seat else None)
    assert model.n_elements == (n_elements if body == "beam" else None)
    every = np.concatenate([model.body_dofs, model.bogie_dofs.ravel(), model.axle_dofs]
                           + ([[model.seat_dof]] if seat else []))
    np.testing.assert_array_equal(np.sort(every), np.arange(n_dof))


def test_default_model_is_the_25_dof_beam(beam_model):
    assert beam_model.body == "beam"
    assert beam_model.n_elements == 7
    assert beam_model.n_dof == 25
    assert beam_model.dofs[beam_model.seat_dof] == "seat bounce"


# -- matrix properties --------------------------------------------------------------------------
@pytest.mark.parametrize(("body", "seat", "rigid"), CONFIGS)
def test_mass_and_stiffness_symmetric_positive_definite(preset, body, seat, rigid):
    model = make(preset, body, seat, rigid)
    for matrix in (model.M, model.K):
        np.testing.assert_allclose(matrix, matrix.T, rtol=0, atol=1e-9 * np.abs(matrix).max())
        assert np.linalg.eigvalsh(matrix).min() > 0
        np.linalg.cholesky(matrix)
    C = model.C
    np.testing.assert_allclose(C, C.T, rtol=0, atol=1e-9 * np.abs(C).max())
    assert np.linalg.eigvalsh(C).min() > -1e-10 * np.abs(C).max()


def test_arrays_are_read_only(beam_model):
    for array in (beam_model.M, beam_model.C, beam_model.K, beam_model.track_displacement_input):
        with pytest.raises(ValueError):
            array[0, 0] = 1.0


@pytest.mark.parametrize("body", ["beam", "lumped"])
def test_body_inertia_is_the_rigid_body_inertia(preset, body):
    p = preset.replace(crosswind_added_mass=30.0)
    model = build_model(p, body=body, seat=False)
    L = p.body_length
    B = model.body_displacement_matrix(np.array([0.0, L]))
    # Rigid bounce and pitch of the body in DOF space, from the displacement at the two ends.
    bounce = np.linalg.lstsq(B[:, model.body_dofs], [1.0, 1.0], rcond=None)[0]
    pitch = np.linalg.lstsq(B[:, model.body_dofs], [-L / 2, L / 2], rcond=None)[0]
    if body == "beam":  # the minimum-norm solution above is not rigid; build it node by node
        x = np.linspace(0.0, L, model.n_elements + 1)
        bounce = np.zeros(len(model.body_dofs))
        bounce[0::2] = 1.0
        pitch = np.zeros(len(model.body_dofs))
        pitch[0::2] = x - L / 2
        pitch[1::2] = 1.0
    Mb = model.M[np.ix_(model.body_dofs, model.body_dofs)]
    assert bounce @ Mb @ bounce == pytest.approx(p.body_mass + 30.0 * L, rel=1e-12)
    expected = p.body_mass * L**2 / 12 + p.body_section_rotary_inertia * L + 30.0 * L**3 / 12
    assert pitch @ Mb @ pitch == pytest.approx(expected, rel=1e-12)


def test_total_mass(preset, beam_model):
    x = np.linspace(0.0, preset.body_length, beam_model.n_elements + 1)
    lift = np.zeros(beam_model.n_dof)
    lift[beam_model.body_dofs[0::2]] = 1.0
    lift[beam_model.bogie_dofs[:, 0]] = 1.0
    lift[beam_model.axle_dofs] = 1.0
    lift[beam_model.seat_dof] = 1.0
    assert x.size == len(beam_model.body_dofs) // 2
    total = preset.body_mass + 2 * preset.bogie_mass + 4 * preset.axle_mass + preset.seat_mass
    assert lift @ beam_model.M @ lift == pytest.approx(total, rel=1e-12)


# -- track input: static rigid-body equilibria (independent of the assembly) --------------------
def rigid_motion(model, lift: float, slope: float) -> np.ndarray:
    """DOFs of the whole coach moved rigidly: w(x) = lift + slope (x - L/2)."""
    p = model.params
    L = p.body_length
    z = np.zeros(model.n_dof)
    if model.body == "lumped":
        z[model.body_dofs] = [lift, slope]
    else:
        x = np.linspace(0.0, L, model.n_elements + 1)
        z[model.body_dofs[0::2]] = lift + slope * (x - L / 2)
        z[model.body_dofs[1::2]] = slope
    for j, xb in enumerate(p.bogie_positions):
        z[model.bogie_dofs[j]] = [lift + slope * (xb - L / 2), slope]
    for i, xa in zip(model.axle_dofs, p.axle_positions, strict=False):
        z[i] = lift + slope * (xa - L / 2)
    if model.has_seat:
        z[model.seat_dof] = lift + slope * (p.seat_position - L / 2)
    return z


@pytest.mark.parametrize(("body", "seat", "rigid"), CONFIGS)
def test_uniform_track_lift_lifts_everything_rigidly(preset, body, seat, rigid):
    model = make(preset.replace(seat_position=7.3), body, seat, rigid)
    z = np.linalg.solve(model.K, model.track_displacement_input @ np.ones(4))
    np.testing.assert_allclose(z, rigid_motion(model, 1.0, 0.0), atol=1e-9)


@pytest.mark.parametrize(("body", "seat", "rigid"), CONFIGS)
def test_sloped_track_tilts_everything_rigidly(preset, body, seat, rigid):
    """u_i = slope (x_i - L/2): every spring keeps its length, the coach turns as one body."""
    model = make(preset.replace(seat_position=7.3, body_damping_alpha=0.0), body, seat, rigid)
    slope = 1e-3
    u = slope * (np.array(model.axle_positions) - preset.body_length / 2)
    expected = rigid_motion(model, 0.0, slope)
    z = np.linalg.solve(model.K, model.track_displacement_input @ u)
    np.testing.assert_allclose(z, expected, atol=1e-10)
    # A rigid motion at the track's rate stretches no damper either: C z' = Cu u'.
    np.testing.assert_allclose(model.C @ expected, model.track_velocity_input @ u,
                               atol=1e-9 * np.abs(model.C).max())


@pytest.mark.parametrize("n_elements", [7, 50])
@pytest.mark.parametrize("rigid", [False, True])
def test_static_point_load_at_mid_body(preset, n_elements, rigid):
    """A force F at L/2: each pivot carries F/2 (statics), so each pivot sinks F/2 times the series
    compliance. With every load and support on a node (50 elements of 0.5 m), Hermite elements are
    exact, and the centre sinks further by the simply supported span's F s^3 / (48 EI)."""
    p = preset.replace(**RIGID) if rigid else preset
    model = build_model(p, n_elements=n_elements, seat=False)
    F = -1.0e4
    L, s = p.body_length, p.bogie_spacing
    load = model.body_displacement_matrix(L / 2)[0] * F
    z = np.linalg.solve(model.K, load)
    w = model.body_displacement_matrix(np.array((*p.bogie_positions, L / 2))) @ z
    pivot = F / 2 * series_compliance(p)
    np.testing.assert_allclose(w[:2], pivot, rtol=1e-9)
    if n_elements == 50:
        assert w[2] == pytest.approx(pivot + F * s**3 / (48 * p.body_bending_stiffness),
                                     rel=1e-9)
    for j in range(2):
        assert z[model.bogie_dofs[j, 0]] == pytest.approx(
            F / 2 * (series_compliance(p) - 1 / p.secondary_stiffness), rel=1e-9)


def test_static_pitch_moment_on_the_lumped_body(preset):
    """A moment T: pivot forces -+T/s, so theta = 2 T / s^2 times the series compliance."""
    model = build_model(preset, body="lumped", seat=False)
    T = 5.0e3
    z = np.linalg.solve(model.K, np.array([0.0, T] + [0.0] * (model.n_dof - 2)))
    s = preset.bogie_spacing
    assert z[1] == pytest.approx(2 * T / s**2 * series_compliance(preset), rel=1e-12)
    assert z[0] == pytest.approx(0.0, abs=1e-15)


# -- body displacement matrix --------------------------------------------------------------------
def test_lumped_body_displacement_is_rigid(lumped_model, preset):
    x = np.array([0.0, 3.0, 12.5, 25.0])
    B = lumped_model.body_displacement_matrix(x)
    assert B.shape == (4, lumped_model.n_dof)
    np.testing.assert_allclose(B[:, :2], np.column_stack([np.ones(4), x - 12.5]))
    np.testing.assert_array_equal(B[:, 2:], 0.0)


def test_beam_body_displacement_at_nodes(beam_model, preset):
    x = np.linspace(0.0, preset.body_length, 8)
    B = beam_model.body_displacement_matrix(x)
    expected = np.zeros((8, beam_model.n_dof))
    expected[np.arange(8), 2 * np.arange(8)] = 1.0
    np.testing.assert_allclose(B, expected, atol=1e-12)


@pytest.mark.parametrize("x", [-0.1, 25.1, math.nan, math.inf, [1.0, 30.0], []])
def test_body_displacement_matrix_bad_x(beam_model, x):
    with pytest.raises(ParameterError) as exc:
        beam_model.body_displacement_matrix(x)
    assert exc.value.key == "x"


# -- rigid against very stiff contact ------------------------------------------------------------
@pytest.mark.parametrize("body", ["beam", "lumped"])
def test_rigid_contact_is_the_limit_of_stiff_contact(preset, body):
    rigid = build_model(preset.replace(**RIGID), body=body)
    stiff = build_model(preset.replace(contact_stiffness=1e13), body=body)
    assert stiff.n_dof - rigid.n_dof == 4
    f_rigid = np.sqrt(scipy.linalg.eigh(rigid.K, rigid.M, eigvals_only=True))
    f_stiff = np.sqrt(scipy.linalg.eigh(stiff.K, stiff.M, eigvals_only=True))
    np.testing.assert_allclose(f_stiff[:rigid.n_dof], f_rigid, rtol=1e-5)
    # The removed axle hops sit at the contact's sqrt(k_c / m_axle), far above.
    np.testing.assert_allclose(f_stiff[rigid.n_dof:], math.sqrt(1e13 / preset.axle_mass),
                               rtol=1e-2)


def test_rigid_contact_input_drives_the_primary_suspension(preset):
    model = build_model(preset.replace(**RIGID), body="lumped", seat=False)
    Ku = model.track_displacement_input
    # Each axle's input acts on its bogie only, with the primary stiffness and its lever arm.
    for i, xa in enumerate(preset.axle_positions):
        j = i // 2
        bounce, pitch = model.bogie_dofs[j]
        assert Ku[bounce, i] == pytest.approx(preset.primary_stiffness)
        assert Ku[pitch, i] == pytest.approx(preset.primary_stiffness
                                             * (xa - preset.bogie_positions[j]))
        others = np.setdiff1d(np.arange(model.n_dof), [bounce, pitch])
        np.testing.assert_array_equal(Ku[others, i], 0.0)


# -- axial force and crosswind ------------------------------------------------------------------
@pytest.mark.parametrize("body", ["beam", "lumped"])
def test_axial_force_enters_the_stiffness_as_p_l_in_rigid_pitch(preset, body):
    P = 3.0e4
    base = build_model(preset, body=body, seat=False)
    loaded = build_model(preset.replace(axial_force=P), body=body, seat=False)
    pitch = rigid_motion(base, 0.0, 1.0)
    assert pitch @ (loaded.K - base.K) @ pitch == pytest.approx(P * preset.body_length, rel=1e-6)
    np.testing.assert_array_equal(loaded.body_elastic_stiffness, base.body_elastic_stiffness)
    np.testing.assert_array_equal(loaded.M, base.M)


def test_compression_just_below_the_limit_builds_positive_definite(preset):
    limit = critical_compression(preset)
    coach = preset.replace(axial_force=-0.999 * limit)
    for body, n in (("beam", 7), ("beam", 24), ("beam", 60), ("lumped", 7)):
        model = build_model(coach, body=body, n_elements=n)
        assert np.linalg.eigvalsh(model.K).min() > 0


@pytest.mark.parametrize(("body", "n_elements"), [("beam", 7), ("beam", 1), ("beam", 24),
                                                  ("lumped", 7)])
@pytest.mark.parametrize("factor", [1.0001, 1.01, 1.15])
def test_compression_beyond_buckling_is_refused_by_build_model(preset, body, n_elements, factor):
    """The parameters object accepts the compression (below its closed-form bound k2 s^2/(2L),
    18 % above the buckling load on the preset); build_model refuses it for every body model,
    naming axial_force and the limit, since the coach itself (its flexible body) buckles. The
    limit here is the rigid body's closed form, within 0.3 % above the flexible one."""
    rigid = lumped_critical_compression(preset)
    force = -factor * rigid
    coach = preset.replace(axial_force=force)  # no error yet
    assert coach.axial_force == force
    with pytest.raises(ParameterError) as exc:
        build_model(coach, body=body, n_elements=n_elements)
    assert exc.value.key == "axial_force"
    assert exc.value.value == force
    assert "axial_force" in str(exc.value) and "buckling" in str(exc.value)
    # The limit quoted is the buckling load, within the flexible body's 0.3 % of the rigid one.
    quoted = float(str(exc.value).split("axial_force > ")[1].split(" N")[0])
    assert -quoted == pytest.approx(rigid, rel=5e-3)


def test_lumped_model_of_a_coach_whose_flexible_body_buckles_is_refused(preset):
    """Between the flexible body's buckling load and the rigid body's, the lumped model itself
    is still positive definite, but the coach is not: refused."""
    flexible, rigid = critical_compression(preset), lumped_critical_compression(preset)
    assert flexible < rigid
    coach = preset.replace(axial_force=-0.5 * (flexible + rigid))
    with pytest.raises(ParameterError) as exc:
        build_model(coach, body="lumped")
    assert exc.value.key == "axial_force"


def beam_buckling_load(p, n_elements: int) -> float:
    """Buckling load of the seatless n-element beam model: the smallest P with K0 - P KG
    singular, from the assembled matrices at two axial forces (K is linear in P)."""
    base = build_model(p, n_elements=n_elements, seat=False)
    unit = build_model(p.replace(axial_force=1e4), n_elements=n_elements, seat=False)
    KG = (unit.K - base.K) / 1e4
    mu = scipy.linalg.eigh(KG, base.K, eigvals_only=True)
    return 1.0 / mu[-1]


def test_the_model_s_own_mesh_is_checked_too(preset, monkeypatch):
    """Finite elements overestimate buckling loads, so a finer mesh can be indefinite below the
    reference mesh's load. On the preset 24 elements are converged to 1e-7, below the solver's
    noise; with the reference coarsened to 1 element (0.07 % stiffer than 7), a force between
    the two loads passes the reference check and must be caught by the 7-element model's own."""
    import coach_model.model.assembly as assembly

    one, seven = beam_buckling_load(preset, 1), beam_buckling_load(preset, 7)
    assert seven < one
    monkeypatch.setattr(assembly, "_CRITICAL_MESH", 1)
    coach = preset.replace(axial_force=-0.5 * (one + seven))
    assert build_model(coach, n_elements=1).n_dof == 2 * 2 + 9  # the 1-element model carries it
    with pytest.raises(ParameterError, match="7 elements") as exc:
        build_model(coach, n_elements=7)
    assert exc.value.key == "axial_force"


def test_tension_of_any_size_builds(preset):
    limit = critical_compression(preset)
    model = build_model(preset.replace(axial_force=10.0 * limit))
    assert np.linalg.eigvalsh(model.K).min() > 0


def lumped_critical_compression(p) -> float:
    """Rigid body: P_crit L equals the static pitch stiffness s^2 / (2 series compliance)."""
    return p.bogie_spacing**2 / (2.0 * p.body_length * series_compliance(p))


@pytest.mark.parametrize("factor", [1.0, 100.0, 200.0, 1000.0, 5000.0])
def test_critical_compression_against_the_rigid_body(preset, factor):
    """The flexible body has more freedom than the rigid one, so it buckles at a slightly lower
    load, approaching the rigid body's closed form as EI grows (the bending compliance's share,
    0.3 % at the preset EI, falls as 1 / EI)."""
    p = preset.replace(body_bending_stiffness=factor * preset.body_bending_stiffness)
    rigid = lumped_critical_compression(p)
    limit = critical_compression(p)
    assert limit <= rigid * (1 + 1e-9)
    assert limit == pytest.approx(rigid, rel=5e-3 / factor + 1e-6)


def test_critical_compression_makes_the_fine_beam_singular(preset):
    """At the returned load the 24-element stiffness is singular (to the eigen solver's
    accuracy); 1 % above it, it is indefinite."""
    limit = critical_compression(preset)
    base = build_model(preset, n_elements=24, seat=False)
    unit = build_model(preset.replace(axial_force=1e4), n_elements=24, seat=False)
    KG = (unit.K - base.K) / 1e4  # well conditioned at the preset EI
    at_limit = scipy.linalg.eigh(base.K - 0.99 * limit * KG, base.M, eigvals_only=True)[0]
    above = scipy.linalg.eigh(base.K - 1.01 * limit * KG, base.M, eigvals_only=True)[0]
    assert at_limit > 0 > above


def test_crosswind_added_mass_is_translational_only(preset):
    a = 50.0
    base = build_model(preset, seat=False)
    wind = build_model(preset.replace(crosswind_added_mass=a), seat=False)
    nb = base.body_dofs
    unit_mass = build_model(presets.modern_coach(body_mass=preset.body_length,
                                                 body_section_rotary_inertia=0.0),
                            seat=False).M[np.ix_(nb, nb)]
    np.testing.assert_allclose(wind.M[np.ix_(nb, nb)] - base.M[np.ix_(nb, nb)], a * unit_mass,
                               rtol=1e-12, atol=1e-9)
    np.testing.assert_array_equal(wind.K, base.K)


# -- bad options ----------------------------------------------------------------------------------
@pytest.mark.parametrize(("kwargs", "key"), [
    ({"body": "flexible"}, "body"), ({"body": None}, "body"),
    ({"n_elements": 0}, "n_elements"), ({"n_elements": 501}, "n_elements"),
    ({"n_elements": 2.5}, "n_elements"), ({"n_elements": True}, "n_elements"),
    ({"n_elements": "7"}, "n_elements"), ({"n_elements": -3}, "n_elements"),
    ({"n_elements": 7.0}, "n_elements"), ({"n_elements": np.True_}, "n_elements"),
    ({"seat": 1}, "seat"), ({"seat": "yes"}, "seat"), ({"seat": None}, "seat"),
    ({"seat": np.int64(1)}, "seat"), ({"body": "lumped", "seat": 0}, "seat"),
])
def test_build_model_bad_options(preset, kwargs, key):
    with pytest.raises(ParameterError) as exc:
        build_model(preset, **kwargs)
    assert exc.value.key == key
    assert key in str(exc.value)


def test_build_model_options_are_keyword_only(preset):
    with pytest.raises(TypeError):
        build_model(preset, "lumped")  # type: ignore[misc]
    with pytest.raises(TypeError):
        build_model(preset, "beam", 7)  # type: ignore[misc]


def test_build_model_defaults_are_the_25_dof_beam_with_seat(preset):
    model = build_model(preset)
    assert (model.body, model.n_elements, model.has_seat, model.n_dof) == ("beam", 7, True, 25)


def test_build_model_accepts_numpy_scalars_for_options(preset):
    model = build_model(preset, n_elements=np.int64(3), seat=np.False_)
    assert model.n_elements == 3 and type(model.n_elements) is int
    assert not model.has_seat
    assert model.n_dof == 2 * 4 + 8


def test_lumped_body_ignores_the_element_count(preset):
    assert build_model(preset, body="lumped", n_elements=0).n_elements is None


def test_build_model_needs_parameters(preset):
    with pytest.raises(ParameterError) as exc:
        build_model(preset.to_dict())
    assert exc.value.key == "params"


@pytest.mark.parametrize("n_elements", [1, 500])
def test_element_count_bounds_are_accepted(preset, n_elements):
    assert build_model(preset, n_elements=n_elements, seat=False).n_dof == \
        2 * (n_elements + 1) + 8
