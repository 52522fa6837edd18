"""The coach running over a realised (sampled) random track: the time-domain counterpart of
:func:`coach_model.response.random.random_response`, and what comfort evaluation over 5 s windows
uses.

The profile comes from :func:`coach_model.track.realisation.profile_realisation` (seeded, exact
variance); each axle meets it ``(x_i - x_1) / v`` after the leading axle
(:func:`coach_model.track.realisation.axle_inputs`, profile and velocity exact); the response is
:func:`coach_model.response.time_response.time_response` (exact first-order-hold discretisation).
"""

from __future__ import annotations

from collections.abc import Sequence

from numpy.typing import ArrayLike

from ..modal.modes import DampedModes
from ..model.assembly import CoachModel
from ..track.realisation import ProfileRealisation, axle_inputs
from .time_response import TimeResponse, time_response
from .track_input import check_speed

__all__ = ["track_run_response"]


def track_run_response(model: CoachModel, realisation: ProfileRealisation, *, speed: float,
                       time: ArrayLike, start: float = 0.0,
                       outputs: str | Sequence[str] | None = None,
                       positions: ArrayLike | None = None,
                       modes: DampedModes | None = None) -> TimeResponse:
    """Response of the coach, from rest, running at constant speed over a realised track.

    Parameters
    ----------
    model : CoachModel
        The coach.
    realisation : ProfileRealisation
        The track profile (periodic with its ``length``).
    speed : float
        Running speed [m/s], > 0.
    time : array_like
        Uniform time grid [s], strictly increasing, at least 2 points; the leading axle stands
        at ``start + speed * time`` along the track.
    start : float, optional
        Track position of the leading axle at ``time = 0`` [m], default 0.
    outputs : str or sequence of str, optional
        Named outputs to evaluate (see :mod:`coach_model.response.outputs`).
    positions : array_like, optional
        Positions along the body where its displacement and acceleration are reported [m].
    modes : DampedModes, optional
        Precomputed ``damped_modes(model)``.

    Returns
    -------
    TimeResponse
        Starts from rest at ``time[0]``: discard the first seconds (a few times the slowest
        modal decay time, ``1 / (zeta omega)``) before taking statistics.
    """
    v = check_speed(speed)
    u, u_dot = axle_inputs(realisation, speed=v, axle_positions=model.axle_positions, time=time,
                           start=start)
    return time_response(model, time, u, u_dot, outputs=outputs, positions=positions,
                         modes=modes)
