"""Checks of scalar arguments at the package's boundaries (one place, one wording).

Every check raises :class:`coach_model.errors.ParameterError` naming the argument, its value and
the allowed range, and returns the value as a plain ``float``.
"""

from __future__ import annotations

import math

import numpy as np

from .errors import ParameterError

__all__ = ["real_number"]

_REAL = (int, float, np.integer, np.floating)


def real_number(key: str, value: object, *, unit: str, positive: bool = False) -> float:
    """``value`` as a finite float (``> 0`` when ``positive``), else ParameterError(key).

    Parameters
    ----------
    key : str
        Argument name for the error message.
    value : object
        The value given; booleans are refused.
    unit : str
        Unit for the error message.
    positive : bool, optional
        Require ``value > 0``.

    Returns
    -------
    float
    """
    allowed = f"a finite real number{' > 0' if positive else ''} [{unit}]"
    if isinstance(value, bool) or not isinstance(value, _REAL):
        raise ParameterError(key, value, allowed)
    number = float(value)
    if not math.isfinite(number) or (positive and not number > 0.0):
        raise ParameterError(key, value, allowed)
    return number
