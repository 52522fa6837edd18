"""Checks of scalar arguments at the package's boundaries (one place, one wording).

Every check raises :class:`coach_model.errors.ParameterError` naming the argument, its value and
the allowed range (with its unit), and returns the value as a plain Python ``float``, ``int`` or
``bool``. Python and numpy scalars are accepted alike (``int``, ``float``, ``numpy.integer``,
``numpy.floating``); booleans are never numbers here (``True`` is not ``1``), and nothing else
(strings, 0-d arrays, ``Decimal``) is converted. Bounds are inclusive unless the name says
otherwise (``positive`` means ``> 0``).

The speed range the model is valid for
--------------------------------------
:func:`check_speed` accepts running speeds ``MIN_SPEED <= v <= MAX_SPEED``, 1 to 150 m/s (3.6 to
540 km/h). The reasons:

- Below 1 m/s a ride analysis is meaningless (walking pace) and cannot be computed economically:
  the axles' delays ``tau = (x_i - x_1) / v`` (up to 21.56 m / v on the preset) make the transfer
  functions ripple with period ``2 pi / tau_max`` in omega, and the random response's quadrature
  grid resolves that ripple with a fixed number of points per period, so its size grows as
  ``1 / v``: at 1e-4 m/s it needs 4 to 16 GB. At 1 m/s it is a few thousand points.
- Above 150 m/s the model's assumptions are not stated to hold: the linear wheel-rail contact and
  the track spectra (FRA classes, German high-speed track) describe running speeds of today's
  lines, and 150 m/s (540 km/h) is already near the world wheel-rail record (574.8 km/h,
  2007). 1e6 m/s used to be accepted silently.

The spectra themselves (:mod:`coach_model.track.spectra`) remain plain functions of any speed
> 0; the range applies where the coach model runs at a speed (the responses, the command line).
"""

from __future__ import annotations

import math

import numpy as np

from .errors import ParameterError

__all__ = ["MAX_SPEED", "MIN_SPEED", "check_bool", "check_int", "check_speed", "real_number"]

#: Lowest running speed the model is valid for [m/s] (3.6 km/h); see the module docstring.
MIN_SPEED = 1.0
#: Highest running speed the model is valid for [m/s] (540 km/h); see the module docstring.
MAX_SPEED = 150.0

_REAL = (int, float, np.integer, np.floating)
_INTEGER = (int, np.integer)
_BOOL = (bool, np.bool_)


def _is_bool(value: object) -> bool:
    return isinstance(value, _BOOL)


def _range_text(key: str, *, positive: bool, minimum: float | None,
                maximum: float | None) -> str:
    """``' > 0'``, ``' >= a'``, ``' <= b'``, ``', a <= key <= b'`` (or empty)."""
    inclusive_lower = minimum is not None and (not positive or minimum > 0.0)
    if inclusive_lower and maximum is not None:
        return f", {minimum:g} <= {key} <= {maximum:g}"
    lower = f">= {minimum:g}" if inclusive_lower else ("> 0" if positive else None)
    parts = [part for part in (lower, None if maximum is None else f"<= {maximum:g}") if part]
    return (" " + " and ".join(parts)) if parts else ""


def real_number(key: str, value: object, *, unit: str, positive: bool = False,
                minimum: float | None = None, maximum: float | None = None) -> float:
    """``value`` as a finite float within the given bounds, else ParameterError(key).

    Parameters
    ----------
    key : str
        Argument name for the error message.
    value : object
        The value given: ``int``, ``float``, ``numpy.integer`` or ``numpy.floating``; booleans
        (``bool``, ``numpy.bool_``) are refused.
    unit : str
        Unit for the error message, e.g. ``"m/s"``.
    positive : bool, optional
        Require ``value > 0`` (strict). Default False.
    minimum : float, optional
        Require ``value >= minimum`` (inclusive) [unit]. Default: no lower bound.
    maximum : float, optional
        Require ``value <= maximum`` (inclusive) [unit]. Default: no upper bound.

    Returns
    -------
    float
        The value as a plain Python float.

    Raises
    ------
    ParameterError
        Wrong type, not finite (nan, inf, or an integer too large for a float), or outside the
        bounds; the message names ``key``, the value and the allowed range with ``unit``.

    Examples
    --------
    >>> import numpy as np
    >>> real_number("length", 25, unit="m", positive=True)
    25.0
    >>> real_number("ratio", np.float32(0.5), unit="-", minimum=0.0, maximum=1.0)
    0.5
    """
    def refused() -> ParameterError:  # the message is worded only when it is needed
        allowed = (f"a finite real number"
                   f"{_range_text(key, positive=positive, minimum=minimum, maximum=maximum)} "
                   f"[{unit}]")
        return ParameterError(key, value, allowed)

    if _is_bool(value) or not isinstance(value, _REAL):
        raise refused()
    try:
        number = float(value)
    except OverflowError:  # an int beyond the float range
        raise refused() from None
    if not math.isfinite(number):
        raise refused()
    if positive and not number > 0.0:
        raise refused()
    if minimum is not None and not number >= minimum:
        raise refused()
    if maximum is not None and not number <= maximum:
        raise refused()
    return number


def check_int(key: str, value: object, *, minimum: int | None = None,
              maximum: int | None = None) -> int:
    """``value`` as a plain int within inclusive bounds (a count such as ``n_elements``).

    Parameters
    ----------
    key : str
        Argument name for the error message.
    value : object
        The value given: ``int`` or ``numpy.integer``. Booleans and floats (even ``7.0``) are
        refused: a count is given as an integer.
    minimum : int, optional
        Smallest allowed value (inclusive). Default: no lower bound.
    maximum : int, optional
        Largest allowed value (inclusive). Default: no upper bound.

    Returns
    -------
    int
        The value as a plain Python int.

    Raises
    ------
    ParameterError
        Wrong type or outside the bounds.

    Examples
    --------
    >>> check_int("n_elements", 7, minimum=1, maximum=500)
    7
    """
    if minimum is not None and maximum is not None:
        allowed = f"an integer, {minimum} <= {key} <= {maximum}"
    elif minimum is not None:
        allowed = f"an integer >= {minimum}"
    elif maximum is not None:
        allowed = f"an integer <= {maximum}"
    else:
        allowed = "an integer"
    if _is_bool(value) or not isinstance(value, _INTEGER):
        raise ParameterError(key, value, allowed)
    number = int(value)
    if (minimum is not None and number < minimum) or (maximum is not None and number > maximum):
        raise ParameterError(key, value, allowed)
    return number


def check_bool(key: str, value: object) -> bool:
    """``value`` as a plain bool; only ``True``, ``False`` and ``numpy.bool_`` are accepted.

    Parameters
    ----------
    key : str
        Argument name for the error message.
    value : object
        The value given. ``0``, ``1``, ``None`` and strings such as ``"yes"`` are refused (no
        truthiness).

    Returns
    -------
    bool

    Raises
    ------
    ParameterError
        Anything but a boolean.

    Examples
    --------
    >>> import numpy as np
    >>> check_bool("seat", np.True_)
    True
    """
    if not _is_bool(value):
        raise ParameterError(key, value, "True or False")
    return bool(value)


def check_speed(speed: object, *, name: str = "speed") -> float:
    """A running speed within the range the model is valid for.

    Parameters
    ----------
    speed : float
        Running speed [m/s], ``MIN_SPEED <= speed <= MAX_SPEED`` (1 to 150 m/s, 3.6 to 540 km/h,
        inclusive); see the module docstring for why.
    name : str, optional
        Argument name used in the error message (e.g. ``"--speed"`` on the command line).
        Default ``"speed"``.

    Returns
    -------
    float
        The speed as a plain float [m/s].

    Raises
    ------
    ParameterError
        Not a real number, not finite, or outside the range; the message gives the range.

    Examples
    --------
    >>> check_speed(44.4)
    44.4
    """
    allowed = (f"a running speed {MIN_SPEED:g} <= {name} <= {MAX_SPEED:g} m/s "
               f"({3.6 * MIN_SPEED:g} to {3.6 * MAX_SPEED:g} km/h), the range the model is "
               "valid for")
    if _is_bool(speed) or not isinstance(speed, _REAL):
        raise ParameterError(name, speed, allowed)
    try:
        value = float(speed)
    except OverflowError:
        raise ParameterError(name, speed, allowed) from None
    if not MIN_SPEED <= value <= MAX_SPEED:  # also refuses nan
        raise ParameterError(name, speed, allowed)
    return value
