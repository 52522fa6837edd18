"""The rigid body on springs: the textbook 2-DOF bounce-pitch case and the coach's lumped body."""

from __future__ import annotations

import math

import numpy as np
import pytest
import scipy.linalg

from coach_model import build_model, undamped_modes
from coach_model.errors import ParameterError
from coach_model.model import rigid_body_on_supports, rigid_point_vectors

# Rao, *Mechanical Vibrations*: car of 1000 kg, radius of gyration 0.9 m, front spring 18 kN/m
# 1.0 m ahead of the centre of gravity, rear spring 22 kN/m 1.5 m behind it.
TEXTBOOK = dict(mass=1000.0, pitch_inertia=810.0, support_offsets=[-1.0, 1.5],
                support_stiffnesses=[18e3, 22e3])


def test_textbook_matrices_by_hand():
    M, K = rigid_body_on_supports(**TEXTBOOK)
    np.testing.assert_array_equal(M, np.diag([1000.0, 810.0]))
    k1, k2, d1, d2 = 18e3, 22e3, -1.0, 1.5
    coupling = k1 * d1 + k2 * d2
    expected = np.array([[k1 + k2, coupling], [coupling, k1 * d1**2 + k2 * d2**2]])
    np.testing.assert_allclose(K, expected, rtol=1e-15)


def test_textbook_frequencies_and_nodes():
    M, K = rigid_body_on_supports(**TEXTBOOK)
    omega2, shapes = scipy.linalg.eigh(K, M)
    np.testing.assert_allclose(np.sqrt(omega2), [5.8593, 9.4341], rtol=1e-4)
    nodes = -shapes[0] / shapes[1]  # z + theta d = 0
    np.testing.assert_allclose(np.abs(nodes), [2.6461, 0.3061], rtol=1e-4)
    assert nodes[0] * nodes[1] < 0  # opposite sides of the centre of gravity
    # The low mode turns about a point behind the centre of gravity (the softer front moves more).
    assert nodes[0] > 0


def test_rigid_point_vectors():
    R = rigid_point_vectors([-2.0, 0.0, 3.0])
    np.testing.assert_array_equal(R, [[1, -2], [1, 0], [1, 3]])
    z, theta = 0.01, 0.002
    np.testing.assert_allclose(R @ [z, theta], [z - 2 * theta, z, z + 3 * theta])


@pytest.mark.parametrize(("key", "value"), [("mass", 0.0), ("mass", -5.0), ("mass", math.nan),
                                            ("pitch_inertia", 0.0), ("pitch_inertia", math.inf)])
def test_bad_body(key, value):
    with pytest.raises(ParameterError) as exc:
        rigid_body_on_supports(**{**TEXTBOOK, key: value})
    assert key in str(exc.value)


@pytest.mark.parametrize("stiffnesses", [[18e3], [18e3, -1.0], [18e3, math.nan], [1, 2, 3]])
def test_bad_supports(stiffnesses):
    with pytest.raises(ParameterError) as exc:
        rigid_body_on_supports(**{**TEXTBOOK, "support_stiffnesses": stiffnesses})
    assert "support_stiffnesses" in str(exc.value)


def test_coach_lumped_body_on_stiff_bogies_is_a_rigid_body_on_two_springs(preset):
    """With near-rigid primary suspension and rigid contact the bogie frames stay put, and the
    lumped body bounces and pitches as a rigid body on its two secondary springs:
    omega_bounce^2 = 2 k / m, omega_pitch^2 = 2 k (s/2)^2 / J."""
    coach = preset.replace(primary_stiffness=1e13, contact_stiffness=None)
    modes = undamped_modes(build_model(coach, body="lumped", seat=False))
    k, s = coach.secondary_stiffness, coach.bogie_spacing
    bounce = math.sqrt(2 * k / coach.body_mass)
    pitch = math.sqrt(2 * k * (s / 2) ** 2 / coach.lumped_pitch_inertia)
    np.testing.assert_allclose(modes.angular_frequencies[:2], sorted([bounce, pitch]), rtol=1e-5)
    assert set(modes.labels[:2]) == {"body bounce", "body pitch"}
