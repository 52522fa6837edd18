"""The rigid (lumped) car body: bounce and pitch about the centre of gravity.

DOFs ``[z, theta]``: bounce of the centre of gravity (positive up) and pitch, ``theta = dw/dx`` with
x pointing from the leading end to the trailing end, so that a point at offset ``d`` from the
centre of gravity (positive rearward) moves by ``z + theta d``.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ..errors import ParameterError

__all__ = ["rigid_body_on_supports", "rigid_point_vectors"]


def rigid_point_vectors(offsets: ArrayLike) -> NDArray[np.float64]:
    """Rows mapping ``[z, theta]`` of a rigid body to the displacement of points on it.

    Parameters
    ----------
    offsets : array_like
        Offsets of the points from the centre of gravity along x, positive rearward [m].

    Returns
    -------
    ndarray, shape (len(offsets), 2)
        ``w = R @ [z, theta]``, rows ``[1, d]``.
    """
    d = np.atleast_1d(np.asarray(offsets, dtype=float))
    return np.stack([np.ones_like(d), d], axis=-1)


def rigid_body_on_supports(*, mass: float, pitch_inertia: float, support_offsets: ArrayLike,
                           support_stiffnesses: ArrayLike
                           ) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """Mass and stiffness matrices of a rigid body in bounce and pitch on grounded springs.

    Parameters
    ----------
    mass : float
        Body mass [kg]. > 0.
    pitch_inertia : float
        Pitch inertia about the centre of gravity [kg m^2]. > 0.
    support_offsets : array_like
        Offsets of the springs from the centre of gravity, positive rearward [m].
    support_stiffnesses : array_like
        Stiffness of each spring [N/m]. >= 0, same length as ``support_offsets``.

    Returns
    -------
    M, K : ndarray, shape (2, 2)
        Mass [kg, kg m^2] and stiffness [N/m, N, N m/rad] for the DOFs ``[z, theta]``.
    """
    for key, value in (("mass", mass), ("pitch_inertia", pitch_inertia)):
        if not (np.isfinite(value) and value > 0):
            raise ParameterError(key, value, "a finite number > 0")
    R = rigid_point_vectors(support_offsets)
    k = np.atleast_1d(np.asarray(support_stiffnesses, dtype=float))
    if k.shape != (R.shape[0],) or not np.all(np.isfinite(k)) or np.any(k < 0):
        raise ParameterError("support_stiffnesses", support_stiffnesses,
                             "finite values >= 0 N/m, one per support offset")
    return np.diag([float(mass), float(pitch_inertia)]), (R.T * k) @ R
