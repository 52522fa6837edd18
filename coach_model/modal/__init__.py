"""Modal analysis: undamped (real) and damped (complex, first-order) modes, and their names."""

from .classify import (
    ENERGY_GROUPS,
    ModeClassification,
    classify_modes,
    elements_needed,
    energy_fractions,
    mode_labels,
    ordinal,
    resolution_cutoff,
    resolved_bending_order,
)
from .modes import DampedModes, UndampedModes, damped_modes, modes_of, state_matrix, undamped_modes

__all__ = [
    "ENERGY_GROUPS",
    "DampedModes",
    "ModeClassification",
    "UndampedModes",
    "classify_modes",
    "damped_modes",
    "elements_needed",
    "energy_fractions",
    "mode_labels",
    "modes_of",
    "ordinal",
    "resolution_cutoff",
    "resolved_bending_order",
    "state_matrix",
    "undamped_modes",
]
