"""Parameter studies of the coach: sensitivities, the thesis's comparisons, sweeps.

:func:`sweep` (with :func:`write_study`, :func:`study_summary`, :func:`parse_vary`) lives in
:mod:`coach_model.studies.sweep`; the sensitivities and the thesis's studies in their modules.
"""

from .sweep import (
    COMFORT_VARIABLES,
    DEFLECTIONS,
    PLACES,
    QUANTITIES,
    parse_vary,
    study_summary,
    sweep,
    write_study,
)

__all__ = [
    "COMFORT_VARIABLES",
    "DEFLECTIONS",
    "PLACES",
    "QUANTITIES",
    "parse_vary",
    "study_summary",
    "sweep",
    "write_study",
]
