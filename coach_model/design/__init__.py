"""Design verification of the coach.

- :mod:`~coach_model.design.bending`: the first vertical body bending frequency >= 10 Hz
  (:func:`check_first_bending`);
- :mod:`~coach_model.design.check`: every criterion at once, per speed and track, pass or fail
  (:func:`design_check` -> :class:`DesignCheck`);
- :mod:`~coach_model.design.limits`: the limits, their units and where they come from;
- :mod:`~coach_model.design.wheel_load`: static and dynamic wheel-rail loads.
"""

from __future__ import annotations

from .bending import FIRST_BENDING_MINIMUM_HZ, BendingCheck, check_first_bending
from .check import (
    DEFAULT_SPEEDS,
    DEFAULT_TRACKS,
    SIGMA_FACTOR,
    Criterion,
    DesignCheck,
    design_check,
)
from .limits import DEFAULT_LIMITS, LIMITS, Limit, check_limits
from .wheel_load import STANDARD_GRAVITY, static_axle_loads, wheel_force_response

__all__ = [
    "DEFAULT_LIMITS",
    "DEFAULT_SPEEDS",
    "DEFAULT_TRACKS",
    "FIRST_BENDING_MINIMUM_HZ",
    "LIMITS",
    "SIGMA_FACTOR",
    "STANDARD_GRAVITY",
    "BendingCheck",
    "Criterion",
    "DesignCheck",
    "Limit",
    "check_first_bending",
    "check_limits",
    "design_check",
    "static_axle_loads",
    "wheel_force_response",
]

# The bending check's objects keep their public home (numpy's ``set_module`` practice): they
# lived in the module ``coach_model.design`` before it became a package.
for _obj in (BendingCheck, check_first_bending):
    _obj.__module__ = __name__
del _obj
