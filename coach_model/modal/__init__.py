"""Modal analysis: undamped (real) and damped (complex, first-order) modes, and their names."""

from .classify import ENERGY_GROUPS, energy_fractions, mode_labels
from .modes import DampedModes, UndampedModes, damped_modes, modes_of, state_matrix, undamped_modes

__all__ = [
    "ENERGY_GROUPS",
    "DampedModes",
    "UndampedModes",
    "damped_modes",
    "energy_fractions",
    "mode_labels",
    "modes_of",
    "state_matrix",
    "undamped_modes",
]
