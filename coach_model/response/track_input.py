"""How one track profile reaches the four axles.

A vertical-plane model: both rails carry one profile ``u(s)`` along the track (s in metres, in
the running direction). The coach runs at speed ``v`` with its leading end first; axle i stands
``x_i - x_1`` behind the leading axle (``x_i`` = ``model.axle_positions``) and meets any feature of
the profile ``tau_i = (x_i - x_1) / v`` seconds after the leading axle. In the frequency domain
axle i's input is the leading axle's times ``exp(-j omega tau_i)``.

Every response function spells the in-phase case the same way: ``speed`` sets the delays and
``in_phase=True`` drops them (all axles moving in phase, the thesis's case).
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ..model.assembly import CoachModel
from ..validation import check_speed

__all__ = ["axle_delays", "axle_phase_factors"]


def axle_delays(model: CoachModel, speed: float) -> NDArray[np.float64]:
    """Time by which each axle follows the leading axle over the same profile.

    Parameters
    ----------
    model : CoachModel
        The coach.
    speed : float
        Running speed [m/s] (within the model's speed range).

    Returns
    -------
    ndarray, shape (4,)
        ``tau_i = (x_i - x_1) / v`` [s].
    """
    v = check_speed(speed)
    x = np.asarray(model.axle_positions)
    return (x - x[0]) / v


def axle_phase_factors(model: CoachModel, omega: ArrayLike, speed: float
                       ) -> NDArray[np.complex128]:
    """Complex factors ``exp(-j omega tau_i)`` from the profile under the leading axle to axle i.

    Parameters
    ----------
    model : CoachModel
        The coach.
    omega : array_like
        Angular frequencies [rad/s].
    speed : float
        Running speed [m/s].

    Returns
    -------
    ndarray of complex, shape (len(omega), 4)
    """
    w = np.atleast_1d(np.asarray(omega, dtype=float))
    return np.exp(-1j * np.outer(w, axle_delays(model, speed)))
