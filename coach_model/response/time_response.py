"""Time response of the coach to sampled track input, by exact discretisation in complex modes.

The equations of motion ``M z'' + C z' + K z = Ku u(t) + Cu u'(t)`` (``Ku``, ``Cu`` the model's
``track_displacement_input`` and ``track_velocity_input``, ``u`` the profile under axles 1 to 4)
are written in first-order form ``q' = A q + B0 u + B1 u'`` with ``q = [z, z']``,
``B0 = [0; M^-1 Ku]``, ``B1 = [0; M^-1 Cu]``. With the complex modes of ``A``
(:func:`coach_model.damped_modes`: right eigenvectors ``V``, left ``W = V^-1``, eigenvalues
``lambda_k``) every modal coordinate ``eta_k = W_k q`` obeys the scalar equation

    eta_k' = lambda_k eta_k + (W B0 u)_k + (W B1 u')_k,

exact for non-proportional damping. On a uniform grid ``t_n = t_0 + n h`` the input is taken
piecewise linear between samples (first-order hold, FOH) and the scalar equation is integrated
exactly over each step:

    eta_k[n+1] = e^{lambda_k h} eta_k[n] + Gamma0_k f_k[n] + Gamma1_k (f_k[n+1] - f_k[n]),
    Gamma0 = h phi1(lambda h),  Gamma1 = h phi2(lambda h),
    phi1(x) = (e^x - 1) / x,  phi2(x) = (e^x - 1 - x) / x^2,

with ``f_k[n]`` and ``f_k[n+1]`` the modal force, linear over the step, at its start and end
(both taken within the step: the right and left limits where ``u'`` jumps). Two treatments of
the profile velocity ``u'``:

- ``track_velocity=None``: ``u'`` is the derivative of the piecewise-linear ``u``, i.e. constant
  ``(u[n+1] - u[n]) / h`` over each step. The response is then *exact* for a piecewise-linear
  profile (to rounding), whatever the step.
- ``track_velocity`` given: ``u`` and ``u'`` are each held to first order (FOH on both). For a
  smooth profile both treatments converge as ``h^2``.

The recursion is one first-order filter per mode (``scipy.signal.lfilter``), so the cost is
linear in the number of samples with no Python loop over time. Only one mode of each complex
conjugate pair is integrated; the other is its conjugate because the input is real.

Accelerations come from the equations of motion, ``z'' = M^-1 (Ku u + Cu u' - C z' - K z)``.
Where ``u'`` jumps (at every sample of a piecewise-linear profile) the velocity input, and so the
acceleration, is taken right-continuous: the slope of the step that starts at the sample (the last
sample takes the slope of the last step).

This module also holds the result type :class:`TimeResponse` shared with
:mod:`coach_model.response.harmonic`.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass, field

import numpy as np
import scipy.linalg
import scipy.signal
from numpy.typing import ArrayLike, NDArray

from ..errors import ParameterError
from ..modal.modes import DampedModes, modes_of
from ..model.assembly import CoachModel
from ..validation import real_number
from .outputs import OutputSet, output_set

__all__ = ["TimeResponse", "time_response"]

#: Relative tolerance on the spacing of a time grid called uniform: ``|dt_n - h| <= 1e-6 h``.
UNIFORM_GRID_TOLERANCE = 1e-6


@dataclass(frozen=True, eq=False)
class TimeResponse:
    """The coach's response over a time vector.

    Attributes
    ----------
    model : CoachModel
        The model analysed.
    time : ndarray, shape (n_time,)
        Time [s].
    displacement, velocity, acceleration : ndarray, shape (n_time, n_dof)
        DOF displacements [m, rad], velocities [m/s, rad/s] and accelerations [m/s^2, rad/s^2],
        in the order of ``model.dofs``.
    positions : ndarray, shape (n_x,)
        Positions along the body, from its leading end, where the body is reported [m].
    body_displacement, body_acceleration : ndarray, shape (n_time, n_x)
        The body's vertical displacement [m] and acceleration [m/s^2] at ``positions``.
    seat_displacement, seat_acceleration : ndarray, shape (n_time,), or None
        Seat + passenger bounce displacement [m] and acceleration [m/s^2]; None without seat.
    track_displacement, track_velocity : ndarray, shape (n_time, 4)
        The track profile under axles 1 to 4 [m] and its time derivative [m/s], as used.
    outputs : OutputSet or None
        The named outputs asked for (see :mod:`coach_model.response.outputs`).
    output_values : ndarray, shape (n_time, n_out), or None
        Their values, in the outputs' units.
    """

    model: CoachModel = field(repr=False)
    time: NDArray[np.float64] = field(repr=False)
    displacement: NDArray[np.float64] = field(repr=False)
    velocity: NDArray[np.float64] = field(repr=False)
    acceleration: NDArray[np.float64] = field(repr=False)
    positions: NDArray[np.float64] = field(repr=False)
    body_displacement: NDArray[np.float64] = field(repr=False)
    body_acceleration: NDArray[np.float64] = field(repr=False)
    seat_displacement: NDArray[np.float64] | None = field(repr=False)
    seat_acceleration: NDArray[np.float64] | None = field(repr=False)
    track_displacement: NDArray[np.float64] = field(repr=False)
    track_velocity: NDArray[np.float64] = field(repr=False)
    outputs: OutputSet | None = field(repr=False)
    output_values: NDArray[np.float64] | None = field(repr=False)

    def output(self, name: str) -> NDArray[np.float64]:
        """The time history of one of the named outputs asked for.

        Parameters
        ----------
        name : str
            One of ``self.outputs.names``.

        Returns
        -------
        ndarray, shape (n_time,)
            In the output's unit.
        """
        names = () if self.outputs is None else self.outputs.names
        if name not in names:
            raise ParameterError("name", name, f"one of the outputs computed: {names}")
        return self.output_values[:, names.index(name)]


# --------------------------------------------------------------------------------------------
# Validation and result assembly shared with harmonic.py (private)
# --------------------------------------------------------------------------------------------

def _check_model(model: object) -> CoachModel:
    if not isinstance(model, CoachModel):
        raise ParameterError("model", type(model).__name__, "a CoachModel from build_model")
    return model


def _check_time(time: ArrayLike, *, nonnegative: bool, minimum_size: int = 1
                ) -> NDArray[np.float64]:
    """A time vector: 1-D, at least ``minimum_size`` points, finite, strictly increasing."""
    allowed = (f"a 1-D array of at least {minimum_size} finite, strictly increasing times [s]"
               + (", all >= 0" if nonnegative else ""))
    try:
        t = np.asarray(time, dtype=float)
    except (TypeError, ValueError):
        raise ParameterError("time", time, allowed) from None
    if t.ndim != 1 or t.size < minimum_size or not np.all(np.isfinite(t)):
        raise ParameterError("time", time, allowed)
    if t.size > 1 and not np.all(np.diff(t) > 0.0):
        raise ParameterError("time", time, allowed)
    if nonnegative and t[0] < 0.0:
        raise ParameterError("time", float(t[0]), allowed)
    return t


def _check_real(value: object, name: str, *, positive: bool, unit: str) -> float:
    return real_number(name, value, unit=unit, positive=positive)


def _check_state(value: ArrayLike | None, n: int, name: str) -> NDArray[np.float64]:
    if value is None:
        return np.zeros(n)
    allowed = f"None or a finite array of shape ({n},), one value per DOF of the model"
    try:
        array = np.asarray(value, dtype=float)
    except (TypeError, ValueError):
        raise ParameterError(name, value, allowed) from None
    if array.shape != (n,) or not np.all(np.isfinite(array)):
        raise ParameterError(name, value, allowed)
    return array


def _check_positions(model: CoachModel, positions: ArrayLike | None
                     ) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """Positions along the body (default: leading end, centre, trailing end) and their map."""
    L = model.params.body_length
    if positions is None:
        x = np.array([0.0, 0.5 * L, L])
    else:
        allowed = f"finite positions along the body, 0 <= x <= body_length = {L:g} m"
        try:
            x = np.atleast_1d(np.asarray(positions, dtype=float))
        except (TypeError, ValueError):
            raise ParameterError("positions", positions, allowed) from None
        if x.ndim != 1 or x.size == 0 or not np.all(np.isfinite(x)):
            raise ParameterError("positions", positions, allowed)
        bad = (x < 0.0) | (x > L)
        if np.any(bad):
            raise ParameterError("positions", float(x[bad][0]), allowed)
    return x, model.body_displacement_matrix(x)


def _check_outputs(model: CoachModel, outputs: str | Sequence[str] | None) -> OutputSet | None:
    if outputs is None:
        return None
    return output_set(model, outputs)


def _mass_solve(model: CoachModel, damped: bool) -> dict[str, NDArray[np.float64]]:
    """``M^-1`` times K, C, Ku and Cu (C and Cu zero when undamped)."""
    factor = scipy.linalg.cho_factor(model.M, check_finite=False)
    n = model.n_dof
    stacked = np.hstack([model.K, model.track_displacement_input,
                         model.C, model.track_velocity_input])
    solved = scipy.linalg.cho_solve(factor, stacked, check_finite=False)
    K, Ku = solved[:, :n], solved[:, n:n + 4]
    C, Cu = solved[:, n + 4:2 * n + 4], solved[:, 2 * n + 4:]
    if not damped:
        C = np.zeros_like(C)
        Cu = np.zeros_like(Cu)
    return {"K": K, "Ku": Ku, "C": C, "Cu": Cu}


def _accelerations(minv: dict[str, NDArray[np.float64]], state: NDArray[np.float64],
                   u: NDArray[np.float64], ud: NDArray[np.float64]) -> NDArray[np.float64]:
    """``z'' = M^-1 (Ku u + Cu u' - K z - C z')`` row by row, shape (n_time, n_dof).

    ``state`` is ``[z, z']`` row by row, shape (n_time, 2 n_dof).
    """
    state_gain = np.hstack([minv["K"], minv["C"]])
    track_gain = np.hstack([minv["Ku"], minv["Cu"]])
    if state.flags.f_contiguous:  # stored as (2n, n_time): work in that layout
        zdd = track_gain @ np.vstack([u.T, ud.T])
        zdd -= state_gain @ state.T
        return zdd.T
    zdd = np.hstack([u, ud]) @ track_gain.T
    zdd -= state @ state_gain.T
    return zdd


def _real_form(R: NDArray[np.complex128]) -> NDArray[np.float64]:
    """Real matrix ``G`` with ``Re(eta @ R.T) = eta.view(float) @ G`` (re, im interleaved)."""
    G = np.empty((2 * R.shape[1], R.shape[0]))
    G[0::2] = R.real.T
    G[1::2] = -R.imag.T
    return G


def _output_values(outputs: OutputSet | None, z: NDArray[np.float64], zd: NDArray[np.float64],
                   zdd: NDArray[np.float64], u: NDArray[np.float64], ud: NDArray[np.float64],
                   udd: NDArray[np.float64] | None) -> NDArray[np.float64] | None:
    if outputs is None:
        return None
    dofs = (z, zd, zdd)
    track = (u, ud, udd)
    values = np.empty((z.shape[0], len(outputs)))
    for j, out in enumerate(outputs.outputs):
        k = out.derivative
        values[:, j] = dofs[k] @ out.dof_weights
        if np.any(out.track_weights != 0.0):
            if track[k] is None:
                raise ParameterError(
                    "outputs", out.name,
                    "outputs that need the track's acceleration, which a sampled profile does "
                    "not define")
            values[:, j] += track[k] @ out.track_weights
    return values


def _build(cls: type, model: CoachModel, time: NDArray[np.float64], z: NDArray[np.float64],
           zd: NDArray[np.float64], zdd: NDArray[np.float64], u: NDArray[np.float64],
           ud: NDArray[np.float64], udd: NDArray[np.float64] | None,
           positions: NDArray[np.float64], body_map: NDArray[np.float64],
           outputs: OutputSet | None, **extra: object):
    """Assemble a (read-only) result object of class ``cls``."""
    body_z = z @ body_map.T
    body_a = zdd @ body_map.T
    if model.seat_dof is not None:
        seat_z = z[:, model.seat_dof].copy()
        seat_a = zdd[:, model.seat_dof].copy()
    else:
        seat_z = seat_a = None
    values = _output_values(outputs, z, zd, zdd, u, ud, udd)
    arrays = dict(time=time.copy(), displacement=z, velocity=zd, acceleration=zdd,
                  positions=positions.copy(), body_displacement=body_z, body_acceleration=body_a,
                  seat_displacement=seat_z, seat_acceleration=seat_a, track_displacement=u,
                  track_velocity=ud, output_values=values)
    for array in arrays.values():
        if array is not None:
            array.setflags(write=False)
    return cls(model=model, outputs=outputs, **arrays, **extra)


def _half_modes(modes: DampedModes) -> tuple[NDArray[np.complex128], NDArray[np.complex128],
                                             NDArray[np.complex128]]:
    """One mode per conjugate pair: eigenvalues, weighted right shapes, left shapes.

    The right shapes (columns, 2n x m) carry a factor 2 for a complex pair (whose conjugate
    partner contributes the complex conjugate) and 1 for a real eigenvalue, so that
    ``q = Re(V_half @ eta_half)`` for any real response.
    """
    index = np.asarray(modes.mode_indices)
    lam = np.asarray(modes.eigenvalues)[index]
    weight = np.where(lam.imag != 0.0, 2.0, 1.0)
    right = np.asarray(modes.state_shapes)[:, index] * weight
    left = np.asarray(modes.left_shapes)[index, :]
    return lam, right, left


# --------------------------------------------------------------------------------------------
# Exact first-order-hold discretisation
# --------------------------------------------------------------------------------------------

_SERIES_RADIUS = 0.5
_SERIES_TERMS = 22


def _phi_functions(x: NDArray[np.complex128]) -> tuple[NDArray[np.complex128],
                                                        NDArray[np.complex128]]:
    """``phi1(x) = (e^x - 1)/x`` and ``phi2(x) = (e^x - 1 - x)/x^2``, accurate for every x.

    A Taylor series ``phi_p(x) = sum_j x^j / (j + p)!`` is used for ``|x| < 0.5`` (22 terms:
    truncation below 1e-24), the closed forms elsewhere (where they lose at most a few ulp).
    """
    x = np.asarray(x, dtype=complex)
    small = np.abs(x) < _SERIES_RADIUS
    phi1 = np.empty_like(x)
    phi2 = np.empty_like(x)
    xs = x[small]
    s1 = np.zeros_like(xs)
    s2 = np.zeros_like(xs)
    for j in range(_SERIES_TERMS, -1, -1):  # Horner
        s1 = s1 * xs + 1.0 / math.factorial(j + 1)
        s2 = s2 * xs + 1.0 / math.factorial(j + 2)
    phi1[small] = s1
    phi2[small] = s2
    xl = x[~small]
    p1 = np.expm1(xl) / xl
    phi1[~small] = p1
    phi2[~small] = (p1 - 1.0) / xl
    return phi1, phi2


def _first_order_filter(pole: NDArray[np.complex128], drive_parts: NDArray[np.float64],
                        start: NDArray[np.complex128]) -> NDArray[np.float64]:
    """``eta[:, 0] = start``, ``eta[:, n+1] = pole * eta[:, n] + drive[:, n]``, per row (mode).

    ``drive_parts`` is ``[Re drive; Im drive]``, shape (2m, n_steps); the result is
    ``[Re eta; Im eta]``, shape (2m, n_steps + 1). One ``scipy.signal.lfilter`` call per mode:
    the loop over the time steps runs in compiled code.
    """
    m = pole.size
    n_steps = drive_parts.shape[1]
    parts = np.empty((2 * m, n_steps + 1))
    parts[:m, 0] = start.real
    parts[m:, 0] = start.imag
    for k in range(m):
        drive = drive_parts[k] + 1j * drive_parts[m + k]
        eta = scipy.signal.lfilter([1.0], [1.0, -pole[k]], drive, zi=[pole[k] * start[k]])[0]
        parts[k, 1:] = eta.real
        parts[m + k, 1:] = eta.imag
    return parts


def _check_track(value: ArrayLike | None, n_time: int, name: str, unit: str
                 ) -> NDArray[np.float64] | None:
    if value is None:
        return None
    allowed = f"a finite array of shape (n_time, 4) = ({n_time}, 4): axles 1 to 4 [{unit}]"
    try:
        array = np.asarray(value, dtype=float)
    except (TypeError, ValueError):
        raise ParameterError(name, value, allowed) from None
    if array.shape != (n_time, 4) or not np.all(np.isfinite(array)):
        raise ParameterError(name, getattr(array, "shape", value), allowed)
    return array


def time_response(model: CoachModel, time: ArrayLike, track_displacement: ArrayLike,
                  track_velocity: ArrayLike | None = None, *,
                  initial_displacement: ArrayLike | None = None,
                  initial_velocity: ArrayLike | None = None,
                  positions: ArrayLike | None = None,
                  outputs: str | Sequence[str] | None = None,
                  modes: DampedModes | None = None) -> TimeResponse:
    """Response of the coach to a sampled track profile under its axles, on a uniform grid.

    Exact discretisation in the complex modes of the first-order form (see the module
    docstring): exact for a piecewise-linear profile when ``track_velocity`` is None, second
    order in the step otherwise. Non-proportional damping is handled exactly.

    Parameters
    ----------
    model : CoachModel
        The coach (from :func:`coach_model.build_model`).
    time : array_like, shape (n_time,)
        Uniform time grid [s]: at least 2 finite, strictly increasing points with equal spacing
        (to a relative 1e-6). The initial conditions hold at ``time[0]``.
    track_displacement : array_like, shape (n_time, 4)
        Track profile under axles 1 to 4 at each time, positive up [m] (e.g. from
        ``coach_model.track`` for a travelling profile with the axle delays).
    track_velocity : array_like, shape (n_time, 4), optional
        Its time derivative [m/s]. Default None: the derivative of the piecewise-linear profile
        (constant over each step; right-continuous at the samples).
    initial_displacement, initial_velocity : array_like, shape (n_dof,), optional
        DOF displacements [m, rad] and velocities [m/s, rad/s] at ``time[0]``. Default rest.
    positions : array_like, optional
        Positions along the body, from its leading end, where the body displacement and
        acceleration are reported, 0 <= x <= body_length [m]. Default: leading end, centre,
        trailing end.
    outputs : str or sequence of str, optional
        Named outputs (see :mod:`coach_model.response.outputs`) to evaluate as well. Outputs
        needing the track's acceleration are refused (a sampled profile does not define it).
    modes : DampedModes, optional
        ``damped_modes(model)``, if already computed.

    Returns
    -------
    TimeResponse

    Raises
    ------
    ParameterError
        For a time vector that is not uniform, sorted, finite or has fewer than 2 points,
        track arrays of the wrong shape or not finite, bad initial conditions, positions off
        the body, unknown outputs, or modes of another model.

    Examples
    --------
    >>> import numpy as np
    >>> from coach_model import build_model, presets
    >>> model = build_model(presets.modern_coach())
    >>> t = np.linspace(0.0, 1.0, 1001)
    >>> u = np.repeat(np.minimum(t, 0.1)[:, None] * 0.01, 4, axis=1)  # a 1 mm ramp, then a step
    >>> response = time_response(model, t, u)
    >>> response.displacement.shape
    (1001, 25)
    """
    model = _check_model(model)
    t = _check_time(time, nonnegative=False, minimum_size=2)
    n_time = t.size
    step = (t[-1] - t[0]) / (n_time - 1)
    if np.max(np.abs(np.diff(t) - step)) > UNIFORM_GRID_TOLERANCE * step:
        raise ParameterError("time", "non-uniform grid",
                             "a uniform time grid (equal steps to a relative 1e-6), e.g. "
                             "numpy.linspace; resample the input first")
    u = _check_track(track_displacement, n_time, "track_displacement", "m")
    ud_given = _check_track(track_velocity, n_time, "track_velocity", "m/s")
    n = model.n_dof
    z0 = _check_state(initial_displacement, n, "initial_displacement")
    v0 = _check_state(initial_velocity, n, "initial_velocity")
    x, body_map = _check_positions(model, positions)
    out_set = _check_outputs(model, outputs)
    modes = modes_of(model, modes, damped=True)

    lam, right, left = _half_modes(modes)
    minv = _mass_solve(model, damped=True)
    b0 = left[:, n:] @ minv["Ku"]  # modal force per metre of profile, shape (m, 4)
    b1 = left[:, n:] @ minv["Cu"]  # ... per metre per second of profile velocity
    phi1, phi2 = _phi_functions(lam * step)
    gamma0 = step * phi1  # weight of the force at the step's start
    gamma1 = step * phi2  # weight of the force's change over the step
    du = np.diff(u, axis=0)
    if ud_given is None:
        slope = du / step
        ud = np.vstack([slope, slope[-1:]])
        # f = b0 (u_n + du s/h) + b1 du/h over the step
        weights = np.hstack([b0 * gamma0[:, None], b0 * gamma1[:, None]
                             + b1 * (gamma0 / step)[:, None]])
        samples = np.hstack([u[:-1], du])
    else:
        ud = ud_given
        weights = np.hstack([b0 * gamma0[:, None], b1 * gamma0[:, None],
                             b0 * gamma1[:, None], b1 * gamma1[:, None]])
        samples = np.hstack([u[:-1], ud[:-1], du, np.diff(ud, axis=0)])
    # complex weights times real samples, as one real product: rows [Re; Im], (2m, n_time - 1)
    drive_parts = np.vstack([weights.real, weights.imag]) @ samples.T
    eta0 = left @ np.concatenate([z0, v0])
    eta_parts = _first_order_filter(np.exp(lam * step), drive_parts, eta0)
    # [z, z'] = Re(right @ eta), computed as (2n, n_time) and handed out transposed
    q = (np.hstack([right.real, -right.imag]) @ eta_parts).T
    z, zd = q[:, :n], q[:, n:]
    zdd = _accelerations(minv, q, u, ud)
    return _build(TimeResponse, model, t, z, zd, zdd, u.copy(), np.array(ud, copy=True), None,
                  x, body_map, out_set)
