"""Input checks shared by the comfort modules (private; one wording, one error type).

Every check raises :class:`coach_model.errors.ParameterError` naming the argument, the offending
value and what is allowed, and returns a clean float array, so that no NaN travels inward.
"""

from __future__ import annotations

import math

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ..errors import ParameterError
from ..validation import real_number

__all__: list[str] = []


def _first_bad(array: NDArray[np.float64], bad: NDArray[np.bool_]) -> float:
    return float(array[bad].flat[0])


def float_array(key: str, value: ArrayLike, unit: str) -> NDArray[np.float64]:
    """``value`` as a float array of finite numbers, else ParameterError(key)."""
    if isinstance(value, (str, bytes)):
        raise ParameterError(key, value, f"an array of finite real numbers [{unit}]")
    try:
        array = np.asarray(value, dtype=float)
    except (TypeError, ValueError):
        raise ParameterError(key, value, f"an array of finite real numbers [{unit}]") from None
    bad = ~np.isfinite(array)
    if np.any(bad):
        raise ParameterError(key, _first_bad(array, bad),
                             f"finite real numbers everywhere (no NaN or inf) [{unit}]")
    return array


def frequencies(key: str, value: ArrayLike, *, minimum_size: int = 2) -> NDArray[np.float64]:
    """A 1-D, finite, strictly increasing grid of frequencies >= 0 [Hz]."""
    f = float_array(key, value, "Hz")
    if f.ndim != 1 or f.size < minimum_size:
        raise ParameterError(key, value,
                             f"a 1-D array of at least {minimum_size} frequencies [Hz]")
    if f[0] < 0.0:
        raise ParameterError(key, float(f[0]), "frequencies >= 0 [Hz]")
    if f.size > 1 and not np.all(np.diff(f) > 0.0):
        k = int(np.argmin(np.diff(f) > 0.0))
        raise ParameterError(key, float(f[k + 1]),
                             "strictly increasing frequencies (no repeats) [Hz]")
    return f


def psd(key: str, value: ArrayLike, n_freq: int, unit: str) -> NDArray[np.float64]:
    """A one-sided PSD of shape (n_freq,) or (n_freq, n_out), finite and >= 0."""
    g = float_array(key, value, unit)
    if g.ndim not in (1, 2) or g.shape[0] != n_freq:
        raise ParameterError(key, f"array of shape {g.shape}",
                             f"shape ({n_freq},) or ({n_freq}, n_out): frequency axis first, "
                             "as long as frequencies_hz")
    bad = g < 0.0
    if np.any(bad):
        raise ParameterError(key, _first_bad(g, bad), f"a PSD >= 0 everywhere [{unit}]")
    return g


def sampling_rate(key: str, value: object, minimum: float | None = None) -> float:
    """A sampling rate > 0 [Hz], at least ``minimum`` when given."""
    fs = real_number(key, value, unit="Hz", positive=True)
    if minimum is not None and fs < minimum:
        raise ParameterError(key, value, f"a sampling rate >= {minimum:g} Hz")
    return fs


def signal(key: str, value: ArrayLike, axis: int) -> tuple[NDArray[np.float64], int]:
    """A finite, at least 1-D float array and its normalised time axis."""
    x = float_array(key, value, "m/s^2")
    if x.ndim == 0:
        raise ParameterError(key, value, "an array of samples, at least 1-D")
    if isinstance(axis, bool) or not isinstance(axis, (int, np.integer)):
        raise ParameterError("axis", axis, f"an integer in [-{x.ndim}, {x.ndim - 1}]")
    if not -x.ndim <= int(axis) < x.ndim:
        raise ParameterError("axis", axis, f"an integer in [-{x.ndim}, {x.ndim - 1}]")
    axis = int(axis) % x.ndim
    if x.shape[axis] < 2:
        raise ParameterError(key, f"array of shape {x.shape}",
                             f"at least 2 samples along axis {axis}")
    return x, axis


def choice(key: str, value: object, allowed: tuple[str, ...]) -> str:
    """``value`` if it is one of ``allowed``, else ParameterError(key) listing them."""
    if not isinstance(value, str) or value not in allowed:
        raise ParameterError(key, value, f"one of {', '.join(repr(a) for a in allowed)}")
    return value


def nonnegative_scalar(key: str, value: object, unit: str) -> float:
    """A finite float >= 0."""
    number = real_number(key, value, unit=unit)
    if number < 0.0 or not math.isfinite(number):
        raise ParameterError(key, value, f"a finite real number >= 0 [{unit}]")
    return number


def as_result(values: NDArray[np.float64]) -> NDArray[np.float64] | float:
    """A float for a 0-d result, otherwise the array."""
    values = np.asarray(values, dtype=float)
    if values.ndim == 0:
        return float(values)
    return values
