"""Result objects of the comfort indices: small, frozen, each naming its unit and its method.

Arrays inside are read-only. ``value`` is a float for one channel and an ndarray (one entry per
channel or output) otherwise; labels follow the same shape rule (a str, or a tuple of str in
the flattened order of ``value``).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

__all__ = ["ContinuousComfort", "MeanComfort", "MeanComfortEstimate", "SperlingIndex"]


@dataclass(frozen=True, eq=False)
class MeanComfort:
    """EN 12299 vertical partial mean-comfort index from a record.

    Attributes
    ----------
    value : float or ndarray
        ``N_MV,z = 6 a_ZP95`` [-], one per channel.
    a_p95 : float or ndarray
        95th percentile of the 5 s r.m.s. values [m/s^2].
    window_rms : ndarray, shape (n_windows, ...)
        The r.m.s. of the weighted record in each consecutive 5 s window [m/s^2].
    label : str or tuple of str
        The comfort scale's word for ``value`` (:func:`~coach_model.comfort.en12299.
        mean_comfort_label`).
    weighting : str
        The weighting applied ("Wb", the ISO 2631-4 Wb, unless asked otherwise).
    percentile_rule : str
        "nearest_rank" or "linear" (see :mod:`coach_model.comfort.en12299`).
    unit : str
        Unit of ``value`` ("-").
    method : str
        How ``value`` was computed.
    """

    value: NDArray[np.float64] | float
    a_p95: NDArray[np.float64] | float
    window_rms: NDArray[np.float64]
    label: str | tuple[str, ...]
    weighting: str
    percentile_rule: str
    unit: str = "-"
    method: str = "EN 12299 standard method, vertical partial index N_MV,z = 6 a_ZP95"

    @property
    def n_windows(self) -> int:
        """Number of complete 5 s windows used."""
        return int(self.window_rms.shape[0])


@dataclass(frozen=True, eq=False)
class MeanComfortEstimate:
    """Spectral (stationary Gaussian) estimate of EN 12299's vertical mean-comfort index.

    Attributes
    ----------
    value : float or ndarray
        The estimate of ``N_MV,z`` [-], ``6 a_z`` with ``a_z`` per ``method``.
    a_wb : float or ndarray
        Overall weighted r.m.s. over the grid's band [m/s^2].
    a_p95 : float or ndarray
        Gaussian estimate of the 95th percentile of the 5 s r.m.s. [m/s^2].
    degrees_of_freedom : float or ndarray
        ``nu = 2 T (int G_w df)^2 / int G_w^2 df`` of the 5 s mean square, >= 1 [-].
    label : str or tuple of str
        The comfort scale's word for ``value``.
    weighting : str
        The weighting applied.
    method : str
        "rms" (``N = 6 a_wb``) or "gaussian_p95" (``N = 6 a_p95``), with a description.
    unit : str
        Unit of ``value`` ("-").
    """

    value: NDArray[np.float64] | float
    a_wb: NDArray[np.float64] | float
    a_p95: NDArray[np.float64] | float
    degrees_of_freedom: NDArray[np.float64] | float
    label: str | tuple[str, ...]
    weighting: str
    method: str
    unit: str = "-"


@dataclass(frozen=True, eq=False)
class ContinuousComfort:
    """EN 12299 continuous comfort: 5 s moving r.m.s. of the weighted record, every 1 s.

    Attributes
    ----------
    time_s : ndarray, shape (n,)
        End of each 5 s window, from the record's start [s].
    values : ndarray, shape (n, ...)
        ``Cc_z(t)``: r.m.s. of the weighted record over ``[t - 5 s, t)`` [m/s^2].
    weighting : str
        The weighting applied.
    unit : str
        Unit of ``values``.
    method : str
        How ``values`` were computed.
    """

    time_s: NDArray[np.float64]
    values: NDArray[np.float64]
    weighting: str
    unit: str = "m/s^2"
    method: str = "EN 12299 continuous comfort Cc_z: 5 s moving r.m.s., stepped every 1 s"


@dataclass(frozen=True, eq=False)
class SperlingIndex:
    """Sperling's ride index Wz and the formula that produced it.

    Attributes
    ----------
    value : float or ndarray
        Wz [-].
    direction : str
        "vertical" or "lateral".
    formula : str
        Which formula: the spectral one with the analytic B weighting, or the single-component
        one with the piecewise F(f) combined as ``(sum Wz_i^10)^(1/10)``.
    components : ndarray or None
        Wz of each harmonic component (harmonic formula only) [-].
    ride_quality : str or tuple of str
        Ride-quality scale word(s) (:func:`~coach_model.comfort.sperling.
        sperling_ride_quality`).
    perception : str or tuple of str
        Passenger-perception scale word(s).
    unit : str
        Unit of ``value`` ("-").
    """

    value: NDArray[np.float64] | float
    direction: str
    formula: str
    components: NDArray[np.float64] | None
    ride_quality: str | tuple[str, ...]
    perception: str | tuple[str, ...]
    unit: str = "-"


def _frozen(array: NDArray[np.float64]) -> NDArray[np.float64]:
    out = np.array(array, dtype=float)
    out.flags.writeable = False
    return out


def _labels(values: NDArray[np.float64] | float, rule) -> str | tuple[str, ...]:
    if np.ndim(values) == 0:
        return rule(float(values))
    return tuple(rule(float(v)) for v in np.ravel(values))


def _value(values: NDArray[np.float64]) -> NDArray[np.float64] | float:
    values = np.asarray(values, dtype=float)
    if values.ndim == 0:
        return float(values)
    return _frozen(values)
