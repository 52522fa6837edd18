"""How one track profile reaches the four axles.

A vertical-plane model: both rails carry one profile ``u(s)`` along the track (s in metres, in
the running direction). The coach runs at speed ``v`` with its leading end first; axle i stands
``x_i - x_1`` behind the leading axle (``x_i`` = ``model.axle_positions``) and meets any feature of
the profile ``tau_i = (x_i - x_1) / v`` seconds after the leading axle. In the frequency domain
axle i's input is the leading axle's times ``exp(-j omega tau_i)``.

``speed=None`` everywhere means the thesis's case: all axles moving in phase (no delays).
"""

from __future__ import annotations

import math

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ..errors import ParameterError
from ..model.assembly import CoachModel

__all__ = ["axle_delays", "axle_phase_factors", "check_speed"]


def check_speed(speed: object, *, name: str = "speed") -> float:
    """Validate a running speed.

    Parameters
    ----------
    speed : float
        Running speed [m/s]; finite and > 0.
    name : str, optional
        Argument name used in the error message.

    Returns
    -------
    float
    """
    if isinstance(speed, bool) or not isinstance(speed, (int, float, np.floating, np.integer)):
        raise ParameterError(name, speed, "a running speed > 0 m/s")
    value = float(speed)
    if not (math.isfinite(value) and value > 0.0):
        raise ParameterError(name, speed, "a finite running speed > 0 m/s")
    return value


def axle_delays(model: CoachModel, speed: float | None) -> NDArray[np.float64]:
    """Time by which each axle follows the leading axle over the same profile.

    Parameters
    ----------
    model : CoachModel
        The coach.
    speed : float or None
        Running speed [m/s] (> 0), or None for all axles in phase.

    Returns
    -------
    ndarray, shape (4,)
        ``tau_i = (x_i - x_1) / v`` [s]; zeros when ``speed`` is None.
    """
    if speed is None:
        return np.zeros(4)
    v = check_speed(speed)
    x = np.asarray(model.axle_positions)
    return (x - x[0]) / v


def axle_phase_factors(model: CoachModel, omega: ArrayLike, speed: float | None
                       ) -> NDArray[np.complex128]:
    """Complex factors ``exp(-j omega tau_i)`` from the profile under the leading axle to axle i.

    Parameters
    ----------
    model : CoachModel
        The coach.
    omega : array_like
        Angular frequencies [rad/s].
    speed : float or None
        Running speed [m/s], or None for all axles in phase.

    Returns
    -------
    ndarray of complex, shape (len(omega), 4)
    """
    w = np.atleast_1d(np.asarray(omega, dtype=float))
    return np.exp(-1j * np.outer(w, axle_delays(model, speed)))
