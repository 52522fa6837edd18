"""Suspension optimisation of the coach under the design check's constraints.

- :mod:`~coach_model.optimise.optimise`: minimise a comfort index over parameters subject to
  design-check criteria (:func:`optimise` -> :class:`OptimisationResult`);
- :mod:`~coach_model.optimise.pareto`: the trade-off of comfort against suspension travel
  (:func:`pareto_front` -> :class:`ParetoFront`);
- :mod:`~coach_model.optimise.plots`: :func:`pareto_plot` (plotly, imported when called).
"""

from __future__ import annotations

from .optimise import (
    ACTIVE_TOLERANCE,
    AGGREGATES,
    DEFAULT_CONSTRAINTS,
    DEFAULT_MAXITER,
    DEFAULT_POPSIZE,
    OBJECTIVES,
    OptimisationResult,
    optimise,
)

__all__ = [
    "ACTIVE_TOLERANCE",
    "AGGREGATES",
    "DEFAULT_CONSTRAINTS",
    "DEFAULT_MAXITER",
    "DEFAULT_POPSIZE",
    "OBJECTIVES",
    "OptimisationResult",
    "optimise",
]
