"""Two-node Hermite beam elements and the uniform free-free beam built from them.

Pure functions over plain arrays. Element DOFs are ``[w1, theta1, w2, theta2]`` with
``theta = dw/dx``; a beam of ``n`` equal elements has ``2 (n + 1)`` DOFs ordered node by node,
``[w_0, theta_0, w_1, theta_1, ..., w_n, theta_n]``, node 0 at x = 0.

Element matrices (Przemieniecki, *Theory of Matrix Structural Analysis*, 1968, ch. 11; the same
as in the project's reference sheet of beam elements):

- bending stiffness ``EI/l^3 [[12, 6l, -12, 6l], ...]``
- consistent translational mass ``m l / 420 [[156, 22l, 54, -13l], ...]``
- rotary inertia (Rayleigh beam) ``rho_I / (30 l) [[36, 3l, -36, 3l], ...]``
- geometric stiffness of an axial force P (tension positive) ``P / (30 l)`` times the rotary
  inertia pattern, from the strain energy ``1/2 int P (w')^2 dx``.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike, NDArray

__all__ = [
    "assemble_elements",
    "assemble_uniform_beam",
    "beam_interpolation_matrix",
    "element_bending_stiffness",
    "element_consistent_mass",
    "element_geometric_stiffness",
    "element_rotary_inertia",
    "hermite_shape_functions",
]


def element_bending_stiffness(bending_stiffness: float, length: float) -> NDArray[np.float64]:
    """Bending stiffness matrix of one Hermite element.

    Parameters
    ----------
    bending_stiffness : float
        EI [N m^2].
    length : float
        Element length l [m].

    Returns
    -------
    ndarray, shape (4, 4)
        [N/m, N, N m per the DOF pairing].
    """
    l = length
    pattern = np.array([[12.0, 6 * l, -12.0, 6 * l],
                        [6 * l, 4 * l * l, -6 * l, 2 * l * l],
                        [-12.0, -6 * l, 12.0, -6 * l],
                        [6 * l, 2 * l * l, -6 * l, 4 * l * l]])
    return bending_stiffness / l**3 * pattern


def element_consistent_mass(mass_per_length: float, length: float) -> NDArray[np.float64]:
    """Consistent translational mass matrix of one Hermite element.

    Parameters
    ----------
    mass_per_length : float
        Mass per unit length m [kg/m].
    length : float
        Element length l [m].

    Returns
    -------
    ndarray, shape (4, 4)
        [kg, kg m, kg m^2 per the DOF pairing].
    """
    l = length
    pattern = np.array([[156.0, 22 * l, 54.0, -13 * l],
                        [22 * l, 4 * l * l, 13 * l, -3 * l * l],
                        [54.0, 13 * l, 156.0, -22 * l],
                        [-13 * l, -3 * l * l, -22 * l, 4 * l * l]])
    return mass_per_length * l / 420.0 * pattern


def _slope_pattern(length: float) -> NDArray[np.float64]:
    l = length
    return np.array([[36.0, 3 * l, -36.0, 3 * l],
                     [3 * l, 4 * l * l, -3 * l, -l * l],
                     [-36.0, -3 * l, 36.0, -3 * l],
                     [3 * l, -l * l, -3 * l, 4 * l * l]])


def element_rotary_inertia(section_rotary_inertia: float, length: float) -> NDArray[np.float64]:
    """Rotary inertia (Rayleigh) mass matrix of one Hermite element.

    Parameters
    ----------
    section_rotary_inertia : float
        Rotary inertia of the cross-section per unit length rho_I [kg m].
    length : float
        Element length l [m].

    Returns
    -------
    ndarray, shape (4, 4)
    """
    return section_rotary_inertia / (30.0 * length) * _slope_pattern(length)


def element_geometric_stiffness(axial_force: float, length: float) -> NDArray[np.float64]:
    """Geometric (stress) stiffness matrix of one Hermite element under an axial force.

    Parameters
    ----------
    axial_force : float
        Axial force P, tension positive [N].
    length : float
        Element length l [m].

    Returns
    -------
    ndarray, shape (4, 4)
    """
    return axial_force / (30.0 * length) * _slope_pattern(length)


def assemble_elements(element: NDArray[np.float64], n_elements: int) -> NDArray[np.float64]:
    """Assemble ``n_elements`` equal, consecutive two-node beam elements.

    Parameters
    ----------
    element : ndarray, shape (4, 4)
        The element matrix, DOFs ``[w1, theta1, w2, theta2]``.
    n_elements : int
        Number of elements.

    Returns
    -------
    ndarray, shape (2(n+1), 2(n+1))
    """
    size = 2 * (n_elements + 1)
    out = np.zeros((size, size))
    for e in range(n_elements):
        out[2 * e:2 * e + 4, 2 * e:2 * e + 4] += element
    return out


def assemble_uniform_beam(*, n_elements: int, length: float, bending_stiffness: float,
                          mass_per_length: float, section_rotary_inertia: float = 0.0,
                          axial_force: float = 0.0
                          ) -> tuple[NDArray[np.float64], NDArray[np.float64],
                                     NDArray[np.float64]]:
    """Mass, elastic stiffness and geometric stiffness of a uniform free-free beam.

    Parameters
    ----------
    n_elements : int
        Number of equal elements (>= 1).
    length : float
        Beam length [m].
    bending_stiffness : float
        EI [N m^2].
    mass_per_length : float
        Translational mass per unit length [kg/m].
    section_rotary_inertia : float, optional
        rho_I [kg m], default 0 (Euler-Bernoulli).
    axial_force : float, optional
        Axial force, tension positive [N], default 0.

    Returns
    -------
    mass, bending_stiffness_matrix, geometric_stiffness : ndarray, shape (2(n+1), 2(n+1))
        Consistent mass plus rotary inertia; elastic bending stiffness; geometric stiffness.
    """
    l = length / n_elements
    mass = assemble_elements(element_consistent_mass(mass_per_length, l)
                     + element_rotary_inertia(section_rotary_inertia, l), n_elements)
    stiffness = assemble_elements(element_bending_stiffness(bending_stiffness, l), n_elements)
    geometric = assemble_elements(element_geometric_stiffness(axial_force, l), n_elements)
    return mass, stiffness, geometric


def hermite_shape_functions(s: ArrayLike, length: float) -> NDArray[np.float64]:
    """Cubic Hermite shape functions of an element at local coordinates ``s = x / l``.

    Parameters
    ----------
    s : array_like
        Local coordinates in [0, 1] [-].
    length : float
        Element length l [m].

    Returns
    -------
    ndarray, shape (len(s), 4)
        ``[N1, N2, N3, N4]`` so that ``w = N @ [w1, theta1, w2, theta2]``.
    """
    s = np.asarray(s, dtype=float)
    s2 = s * s
    s3 = s2 * s
    return np.stack([1 - 3 * s2 + 2 * s3,
                     length * (s - 2 * s2 + s3),
                     3 * s2 - 2 * s3,
                     length * (s3 - s2)], axis=-1)


def beam_interpolation_matrix(x: ArrayLike, *, length: float, n_elements: int
                              ) -> NDArray[np.float64]:
    """Matrix mapping the beam's nodal DOFs to its displacement at positions ``x``.

    Parameters
    ----------
    x : array_like
        Positions along the beam, 0 <= x <= length [m] (checked by the caller).
    length : float
        Beam length [m].
    n_elements : int
        Number of equal elements.

    Returns
    -------
    ndarray, shape (len(x), 2(n+1))
        ``w(x) = B @ q_beam`` with ``q_beam`` ordered as in the module docstring.
    """
    x = np.atleast_1d(np.asarray(x, dtype=float))
    l = length / n_elements
    element = np.minimum(np.floor(x / l).astype(int), n_elements - 1)
    element = np.maximum(element, 0)
    s = x / l - element
    shapes = hermite_shape_functions(s, l)
    out = np.zeros((x.size, 2 * (n_elements + 1)))
    rows = np.arange(x.size)[:, None]
    cols = 2 * element[:, None] + np.arange(4)[None, :]
    out[rows, cols] = shapes
    return out
