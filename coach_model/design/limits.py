"""The limits of the design check, each with its unit, its sense and where it comes from.

Every limit has a default and a ``source`` that says honestly whether the number is a standard's
or the project's choice. A caller replaces any of them by key (``design_check(...,
limits={"secondary_travel": 0.05})``); the criterion's ``source`` then says the caller set it.

=====================  =========  ====  ========================================================
key                    default    unit  criterion (sense) and source of the default
=====================  =========  ====  ========================================================
``first_bending``      10         Hz    first vertical body bending frequency >= limit; the
                                        thesis (Aba 1994) and the literature it surveys
``mesh_convergence``   0.01       -     relative change of that frequency from n to 2n beam
                                        elements <= limit; the project's choice (see below)
``n_mv_z``             1.5        -     EN 12299 vertical partial mean comfort N_MV,z <= limit
                                        (floor); project's choice inside EN 12299's
                                        "comfortable" band 1 <= N < 2
``sperling_wz``        2.5        -     Sperling's ride index Wz <= limit (floor); project's
                                        choice between "good" (2) and "satisfactory" (3)
``a_wb``               0.315      m/s2  ISO 2631 Wb-weighted r.m.s. <= limit (floor); ISO
                                        2631-1 Annex C "not uncomfortable", applied to Wb
``a_wk``               0.315      m/s2  ISO 2631-1 Wk-weighted r.m.s. <= limit (seat); ISO
                                        2631-1 Annex C "not uncomfortable"
``secondary_travel``   0.040      m     3-sigma secondary deflection <= limit; project's default
``primary_travel``     0.020      m     3-sigma primary deflection <= limit; project's default
``wheel_load_ratio``   0.6        -     3-sigma dynamic over static wheel load <= limit;
                                        project's choice after EN 14363's wheel-unloading limit
=====================  =========  ====  ========================================================

The mesh tolerance, 1 %: the beam's Hermite elements converge as ``h^4`` in frequency, so the
change from n to 2n elements is 15/16 of the n-element mesh's own error: a change <= 1 % bounds
that error at about 1.07 %, 0.1 Hz at the 10 Hz limit. That is small next to the uncertainty of
the equivalent beam's bending stiffness itself (tens of per cent), so a tighter tolerance buys
nothing, while a one-element beam fails it plainly. The preset: 1 element 12.94 Hz against 10.92
Hz with 2 (18.5 %, fails); 2 elements 0.11 %, 4 elements 0.09 %, 7 elements 0.011 % (pass). Two
elements pass the mesh check by coincidence but do not resolve the mode (fewer than 4 elements,
:attr:`coach_model.UndampedModes.resolved`): the bending criterion fails them instead.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass
from typing import Literal

from ..errors import ParameterError
from ..validation import real_number
from .bending import FIRST_BENDING_MINIMUM_HZ

__all__ = ["DEFAULT_LIMITS", "LIMITS", "Limit", "check_limits", "limit_source"]


@dataclass(frozen=True)
class Limit:
    """One limit of the design check.

    Attributes
    ----------
    key : str
        Its key in ``limits`` (also the name of the criteria it judges).
    default : float
        The default value [unit].
    unit : str
        Unit of the limit and of the value it judges.
    sense : {">=", "<="}
        ``">="``: the value must be at least the limit (a minimum); ``"<="``: at most.
    meaning : str
        What is judged, in words.
    source : str
        Where the default comes from (a standard, or the project's choice, said so).
    """

    key: str
    default: float
    unit: str
    sense: Literal[">=", "<="]
    meaning: str
    source: str


#: Every limit of the design check, by key.
LIMITS: dict[str, Limit] = {limit.key: limit for limit in (
    Limit("first_bending", FIRST_BENDING_MINIMUM_HZ, "Hz", ">=",
          "first vertical body bending natural frequency (undamped)",
          "Aba (1994) and the literature it surveys: first vertical bending of the car body "
          ">= 10 Hz (coach_model.design.FIRST_BENDING_MINIMUM_HZ)"),
    Limit("mesh_convergence", 0.01, "-", "<=",
          "relative change of the first bending frequency from n to 2n beam elements",
          "project's choice: 1 % bounds the mesh's own frequency error at about 1 % (Hermite "
          "elements converge as h^4), 0.1 Hz at the 10 Hz limit"),
    Limit("n_mv_z", 1.5, "-", "<=",
          "EN 12299 vertical partial mean comfort N_MV,z = 6 a_ZP95 (Wb) on the floor, "
          "stationary Gaussian estimate",
          "project's choice inside EN 12299's 'comfortable' band 1 <= N_MV < 2 (the standard "
          "sets no pass limit; the vertical part leaves room for the lateral and longitudinal "
          "parts N_MV combines)"),
    Limit("sperling_wz", 2.5, "-", "<=",
          "Sperling's ride index Wz (vertical) on the floor",
          "project's choice: a widely used acceptance value for passenger coaches, between "
          "'good' (2) and 'satisfactory' (3) on Sperling's ride-quality scale; not a "
          "standard's number"),
    Limit("a_wb", 0.315, "m/s^2", "<=",
          "ISO 2631-4 / ISO 8041 Wb-weighted r.m.s. vertical acceleration on the floor",
          "ISO 2631-1:1997 Annex C: a_w < 0.315 m/s^2 'not uncomfortable'; applying it to the "
          "Wb-weighted floor value (rail vehicles, ISO 2631-4) is the project's choice"),
    Limit("a_wk", 0.315, "m/s^2", "<=",
          "ISO 2631-1 Wk-weighted r.m.s. vertical acceleration at the seat (seated passenger)",
          "ISO 2631-1:1997 Annex C: a_w < 0.315 m/s^2 'not uncomfortable'"),
    Limit("secondary_travel", 0.040, "m", "<=",
          "3-sigma dynamic secondary suspension deflection (body at pivot minus bogie frame)",
          "project's default for an air-spring bogie (+-40 mm of dynamic travel to the bump "
          "stops); replace it by the bogie's actual stops less static and load allowances"),
    Limit("primary_travel", 0.020, "m", "<=",
          "3-sigma dynamic primary suspension deflection (bogie frame over the axle minus the "
          "axle)",
          "project's default for a coil-spring primary (+-20 mm of dynamic travel); replace it "
          "by the bogie's actual stops less static and load allowances"),
    Limit("wheel_load_ratio", 0.6, "-", "<=",
          "3-sigma dynamic wheel-rail force over the static wheel load (per axle, = per wheel)",
          "project's choice after EN 14363's limit on wheel unloading dQ/Q0 <= 0.6 (a "
          "quasi-static limit of its twist test, used here for the 3-sigma dynamic unloading "
          "on a random track; not a standard's ride criterion)"),
)}

#: The default limits, by key [their units].
DEFAULT_LIMITS: dict[str, float] = {key: limit.default for key, limit in LIMITS.items()}


def check_limits(limits: Mapping[str, float] | None) -> dict[str, float]:
    """The limits to use: the defaults, replaced by the caller's where given.

    Parameters
    ----------
    limits : mapping of str to float, or None
        Limits to replace, by key (see :data:`LIMITS`) [each key's unit]; each finite and > 0.
        None: the defaults.

    Returns
    -------
    dict of str to float
        Every key of :data:`LIMITS` with its value [its unit].

    Raises
    ------
    ParameterError
        ``limits`` not a mapping (key ``limits``), an unknown key (key ``limits``, the value is
        the unknown key), or a value not a finite number > 0 (key ``limits['KEY']``).

    Examples
    --------
    >>> check_limits({"a_wk": 0.5})["a_wk"]
    0.5
    """
    out = dict(DEFAULT_LIMITS)
    if limits is None:
        return out
    if not isinstance(limits, Mapping):
        raise ParameterError("limits", limits, f"None or a mapping of limit keys "
                                               f"({', '.join(LIMITS)}) to numbers")
    for key, value in limits.items():
        if key not in LIMITS:
            raise ParameterError("limits", key, f"a limit key: one of {', '.join(LIMITS)}")
        out[key] = real_number(f"limits['{key}']", value, unit=LIMITS[key].unit, positive=True)
    return out


def limit_source(key: str, value: float) -> str:
    """Where a limit's value comes from: its default's source, or the caller.

    Parameters
    ----------
    key : str
        A key of :data:`LIMITS`.
    value : float
        The limit used [its unit].

    Returns
    -------
    str
        The default's source when ``value`` is the default, else a sentence saying the caller
        set it (and what the default and its source are).
    """
    limit = LIMITS[key]
    if value == limit.default:
        return limit.source
    return (f"set by the caller (default {limit.default:g} {limit.unit}: {limit.source})")
