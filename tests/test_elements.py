"""Hermite beam elements and the free-free beam, against closed forms and energy integrals."""

from __future__ import annotations

import numpy as np
import pytest
import scipy.linalg
from conftest import FREE_FREE_BETA_L, free_free_frequencies_hz, slope_ratio

from coach_model.model import (
    assemble_elements,
    assemble_uniform_beam,
    beam_interpolation_matrix,
    element_bending_stiffness,
    element_consistent_mass,
    element_geometric_stiffness,
    element_rotary_inertia,
    hermite_shape_functions,
)

EI, MASS, LENGTH = 5.0e9, 1280.0, 25.0
GAUSS_S, GAUSS_W = np.polynomial.legendre.leggauss(8)
GAUSS_S = 0.5 * (GAUSS_S + 1.0)
GAUSS_W = 0.5 * GAUSS_W


def _shape_derivatives(l: float, order: int) -> np.ndarray:
    """d^order N / dx^order at the Gauss points, from an exact cubic fit of the shape functions."""
    s = np.linspace(0.0, 1.0, 9)
    values = hermite_shape_functions(s, l)
    out = np.empty((GAUSS_S.size, 4))
    for j in range(4):
        poly = np.polynomial.Polynomial.fit(s * l, values[:, j], 3, domain=[0, l], window=[0, l])
        out[:, j] = poly.deriv(order)(GAUSS_S * l) if order else poly(GAUSS_S * l)
    return out


def _integral(a: np.ndarray, b: np.ndarray, l: float) -> np.ndarray:
    """int_0^l a^T b dx by 8-point Gauss quadrature (exact for the degree-6 products)."""
    return l * np.einsum("g,gi,gj->ij", GAUSS_W, a, b)


ELEMENTS = [
    (element_bending_stiffness, 2),
    (element_consistent_mass, 0),
    (element_rotary_inertia, 1),
    (element_geometric_stiffness, 1),
]


@pytest.mark.parametrize("l", [0.3, 1.0, 3.5])
@pytest.mark.parametrize(("element", "order"), ELEMENTS)
def test_element_matrix_is_the_energy_integral_of_the_shape_functions(element, order, l):
    """K = EI int N''^T N'', M = m int N^T N, M_r = rho_I int N'^T N', K_G = P int N'^T N'."""
    coefficient = 2.7
    d = _shape_derivatives(l, order)
    expected = coefficient * _integral(d, d, l)
    np.testing.assert_allclose(element(coefficient, l), expected, rtol=1e-10,
                               atol=1e-12 * np.abs(expected).max())


@pytest.mark.parametrize(("element", "order"), ELEMENTS)
def test_element_matrices_symmetric(element, order):
    matrix = element(3.0, 1.7)
    np.testing.assert_array_equal(matrix, matrix.T)


def _rigid(l: float) -> np.ndarray:
    """Rigid bounce [1, 0, 1, 0] and rigid rotation about node 1 [0, 1, l, 1], as columns."""
    return np.array([[1.0, 0.0], [0.0, 1.0], [1.0, l], [0.0, 1.0]])


@pytest.mark.parametrize("l", [0.5, 2.0, 25.0 / 7])
def test_bending_stiffness_has_exactly_the_rigid_modes_as_null_space(l):
    K = element_bending_stiffness(EI, l)
    eigenvalues = np.linalg.eigvalsh(K)
    scale = eigenvalues.max()
    assert np.sum(np.abs(eigenvalues) < 1e-12 * scale) == 2
    assert np.all(eigenvalues > -1e-12 * scale)
    np.testing.assert_allclose(K @ _rigid(l), 0.0, atol=1e-12 * scale)


@pytest.mark.parametrize("l", [0.5, 2.0, 25.0 / 7])
def test_consistent_mass_rigid_body_inertia(l):
    M = element_consistent_mass(MASS, l)
    bounce, rotation = _rigid(l).T
    assert bounce @ M @ bounce == pytest.approx(MASS * l, rel=1e-13)
    # Rotation about node 1: int_0^l m x^2 dx; the bounce-rotation coupling int m x dx.
    assert rotation @ M @ rotation == pytest.approx(MASS * l**3 / 3, rel=1e-13)
    assert bounce @ M @ rotation == pytest.approx(MASS * l**2 / 2, rel=1e-13)
    assert np.all(np.linalg.eigvalsh(M) > 0)


@pytest.mark.parametrize("l", [0.5, 2.0])
def test_rotary_inertia_rigid_body(l):
    Mr = element_rotary_inertia(640.0, l)
    bounce, rotation = _rigid(l).T
    assert bounce @ Mr @ bounce == pytest.approx(0.0, abs=1e-9)
    assert rotation @ Mr @ rotation == pytest.approx(640.0 * l, rel=1e-13)


@pytest.mark.parametrize("P", [1.0e4, -3.0e5])
@pytest.mark.parametrize("l", [0.5, 2.0])
def test_geometric_stiffness_energy_of_rigid_motion(P, l):
    """int P w'^2 dx for w = theta x is P l theta^2; a translation stores nothing."""
    theta = 0.013
    KG = element_geometric_stiffness(P, l)
    bounce, rotation = _rigid(l).T
    assert (theta * rotation) @ KG @ (theta * rotation) == pytest.approx(P * l * theta**2,
                                                                         rel=1e-13)
    np.testing.assert_allclose(KG @ bounce, 0.0, atol=1e-9 * abs(P))


# -- shape functions ------------------------------------------------------------------------------
S = np.linspace(0.0, 1.0, 23)


@pytest.mark.parametrize("l", [0.4, 1.0, 3.0])
def test_shape_functions_partition_of_unity_and_linear_field(l):
    N = hermite_shape_functions(S, l)
    np.testing.assert_allclose(N[:, 0] + N[:, 2], 1.0, atol=1e-14)
    a, b = 0.7, -1.9
    nodal = np.array([a, b, a + b * l, b])
    np.testing.assert_allclose(N @ nodal, a + b * S * l, atol=1e-13)


@pytest.mark.parametrize("l", [0.4, 3.0])
def test_shape_functions_reproduce_a_cubic(l):
    c = np.array([0.3, -1.1, 0.8, 0.45])
    w = np.polynomial.Polynomial(c)
    nodal = np.array([w(0.0), w.deriv()(0.0), w(l), w.deriv()(l)])
    np.testing.assert_allclose(hermite_shape_functions(S, l) @ nodal, w(S * l),
                               atol=1e-12 * max(1.0, l**3))


@pytest.mark.parametrize("l", [0.4, 3.0])
def test_shape_functions_nodal_values_and_slopes(l):
    N = hermite_shape_functions(np.array([0.0, 1.0]), l)
    np.testing.assert_allclose(N, [[1, 0, 0, 0], [0, 0, 1, 0]], atol=1e-15)
    h = 1e-6
    dN0 = (hermite_shape_functions(np.array([h]), l)[0] - N[0]) / (h * l)
    dN1 = (N[1] - hermite_shape_functions(np.array([1 - h]), l)[0]) / (h * l)
    np.testing.assert_allclose(dN0, [0, 1, 0, 0], atol=1e-5)
    np.testing.assert_allclose(dN1, [0, 0, 0, 1], atol=1e-5)


# -- interpolation over the whole beam ---------------------------------------------------------
@pytest.mark.parametrize("n", [1, 3, 7])
def test_interpolation_matrix_nodal_values(n):
    rng = np.random.default_rng(n)
    q = rng.normal(size=2 * (n + 1))
    x = np.linspace(0.0, LENGTH, n + 1)
    B = beam_interpolation_matrix(x, length=LENGTH, n_elements=n)
    assert B.shape == (n + 1, 2 * (n + 1))
    np.testing.assert_allclose(B @ q, q[0::2], atol=1e-12)


@pytest.mark.parametrize("n", [2, 7])
def test_interpolation_is_c1_across_element_boundaries(n):
    rng = np.random.default_rng(7 + n)
    q = rng.normal(size=2 * (n + 1))
    l = LENGTH / n
    h = 1e-7
    for i in range(1, n):
        x = i * l
        pts = np.array([x - 2 * h, x - h, x, x + h, x + 2 * h])
        w = beam_interpolation_matrix(pts, length=LENGTH, n_elements=n) @ q
        assert w[1] == pytest.approx(w[3], abs=1e-6)   # C0
        left = (w[2] - w[0]) / (2 * h)
        right = (w[4] - w[2]) / (2 * h)
        assert left == pytest.approx(q[2 * i + 1], abs=1e-5)  # C1: both sides = nodal slope
        assert right == pytest.approx(q[2 * i + 1], abs=1e-5)


def test_interpolation_reproduces_a_global_cubic_everywhere():
    n = 5
    w = np.polynomial.Polynomial([0.2, -0.05, 0.01, -3e-4])
    nodes = np.linspace(0.0, LENGTH, n + 1)
    q = np.empty(2 * (n + 1))
    q[0::2] = w(nodes)
    q[1::2] = w.deriv()(nodes)
    x = np.linspace(0.0, LENGTH, 311)
    np.testing.assert_allclose(beam_interpolation_matrix(x, length=LENGTH, n_elements=n) @ q,
                               w(x), atol=1e-12)


# -- assembly -------------------------------------------------------------------------------------
def test_assemble_elements_overlaps_shared_nodes():
    element = np.arange(16.0).reshape(4, 4)
    out = assemble_elements(element, 2)
    assert out.shape == (6, 6)
    assert out[2, 2] == element[2, 2] + element[0, 0]
    assert out[0, 4] == 0.0
    assert out.sum() == pytest.approx(2 * element.sum())


@pytest.mark.parametrize("n", [1, 4, 9])
def test_uniform_beam_rigid_body_properties(n):
    rho_I, P = 700.0, 2.0e4
    M, K, KG = assemble_uniform_beam(n_elements=n, length=LENGTH, bending_stiffness=EI,
                                     mass_per_length=MASS, section_rotary_inertia=rho_I,
                                     axial_force=P)
    x = np.linspace(0.0, LENGTH, n + 1)
    bounce = np.zeros(2 * (n + 1))
    bounce[0::2] = 1.0
    pitch = np.zeros(2 * (n + 1))
    pitch[0::2] = x - LENGTH / 2
    pitch[1::2] = 1.0
    assert bounce @ M @ bounce == pytest.approx(MASS * LENGTH, rel=1e-13)
    assert pitch @ M @ pitch == pytest.approx(MASS * LENGTH**3 / 12 + rho_I * LENGTH, rel=1e-12)
    assert bounce @ M @ pitch == pytest.approx(0.0, abs=1e-8 * MASS * LENGTH**2)
    for rigid in (bounce, pitch):
        np.testing.assert_allclose(K @ rigid, 0.0, atol=1e-6 * np.abs(K).max())
    assert pitch @ KG @ pitch == pytest.approx(P * LENGTH, rel=1e-12)
    for matrix in (M, K, KG):
        np.testing.assert_array_equal(matrix, matrix.T)
    eigenvalues = np.linalg.eigvalsh(K)
    assert np.sum(np.abs(eigenvalues) < 1e-10 * eigenvalues.max()) == 2


def _free_free_error(n: int) -> np.ndarray:
    M, K, _ = assemble_uniform_beam(n_elements=n, length=LENGTH, bending_stiffness=EI,
                                    mass_per_length=MASS)
    eigenvalues = scipy.linalg.eigh(K, M, eigvals_only=True)
    rigid = np.abs(eigenvalues[:2])
    assert np.all(rigid < 1e-6 * eigenvalues[2])
    f = np.sqrt(eigenvalues[2:5]) / (2 * np.pi)
    exact = free_free_frequencies_hz(length=LENGTH, bending_stiffness=EI, mass_per_length=MASS)
    return f / exact - 1.0


def test_free_free_beam_closed_form_20_elements():
    error = _free_free_error(20)
    assert np.all(np.abs(error) < 1e-4), error
    assert np.all(error > -1e-6)  # consistent mass: Rayleigh-Ritz, frequencies from above


def test_free_free_beam_error_falls_with_the_mesh():
    errors = np.array([_free_free_error(n) for n in (2, 4, 8, 16)])
    # Nested Hermite meshes are nested Ritz subspaces: every error falls, and stays >= 0.
    assert np.all(np.diff(errors, axis=0) < 0), errors
    assert np.all(errors > -1e-6)
    # Fourth-order convergence of the frequency of mode 1: ratio ~ 16 per halving.
    assert errors[2, 0] / errors[3, 0] > 10


def test_rayleigh_rotary_inertia_ratios():
    """omega_R / omega_EB for r / L = 1/24 against the sheet's converged values and against the
    Rayleigh quotient of the exact Euler-Bernoulli shape, 1 / sqrt(1 + r^2 int w'^2 / int w^2)."""
    n = 40
    r = LENGTH / 24
    rho_I = MASS * r**2
    M0, K, _ = assemble_uniform_beam(n_elements=n, length=LENGTH, bending_stiffness=EI,
                                     mass_per_length=MASS)
    MR, _, _ = assemble_uniform_beam(n_elements=n, length=LENGTH, bending_stiffness=EI,
                                     mass_per_length=MASS, section_rotary_inertia=rho_I)
    ratio = np.sqrt(scipy.linalg.eigh(K, MR, eigvals_only=True)[2:5]
                    / scipy.linalg.eigh(K, M0, eigvals_only=True)[2:5])
    np.testing.assert_allclose(ratio, [0.9596, 0.9168, 0.8687], atol=2e-3)
    quotient = [1.0 / np.sqrt(1.0 + (r / LENGTH) ** 2 * slope_ratio(bl))
                for bl in FREE_FREE_BETA_L[:3]]
    np.testing.assert_allclose(ratio, quotient, atol=1e-3)


@pytest.mark.parametrize("P", [-2.0e6, 2.0e6])
def test_axial_force_moves_free_free_frequencies_the_right_way(P):
    n = 16
    M, K, _ = assemble_uniform_beam(n_elements=n, length=LENGTH, bending_stiffness=EI,
                                    mass_per_length=MASS)
    _, _, KG = assemble_uniform_beam(n_elements=n, length=LENGTH, bending_stiffness=EI,
                                     mass_per_length=MASS, axial_force=P)
    base = scipy.linalg.eigh(K, M, eigvals_only=True)[2:5]
    loaded = scipy.linalg.eigh(K + KG, M, eigvals_only=True)[2:5]
    assert np.all(np.sign(loaded - base) == np.sign(P))
