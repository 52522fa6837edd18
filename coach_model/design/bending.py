"""Design criteria of the car body.

The criterion used in the thesis and the literature it surveys: the first vertical bending natural
frequency of the car body must be at least 10 Hz, so that it stays clear of the bogie and
suspension modes and of the band where people are most sensitive to vertical vibration.
"""

from __future__ import annotations

from dataclasses import dataclass

from ..modal.classify import elements_needed
from ..modal.modes import DampedModes, UndampedModes

__all__ = ["FIRST_BENDING_MINIMUM_HZ", "BendingCheck", "check_first_bending"]

#: Minimum first vertical body bending frequency [Hz].
FIRST_BENDING_MINIMUM_HZ = 10.0


@dataclass(frozen=True)
class BendingCheck:
    """Result of the first-bending-frequency design check.

    Attributes
    ----------
    frequency_hz : float or None
        First vertical body bending natural frequency [Hz]; None when the model has no body
        bending mode (the lumped, rigid body) or none is identified as the first.
    minimum_hz : float
        The required minimum [Hz].
    resolved : bool or None, optional
        Whether the body's mesh resolves that mode (at least
        ``coach_model.modal.elements_needed(1)`` = 4 elements, below the mesh's cutoff); None
        (the default) when not stated.
    n_elements : int or None, optional
        Number of beam elements of the model (None: lumped body, or not stated) [-].
    passed : bool or None
        ``frequency_hz >= minimum_hz``; None when not applicable or not resolved by the mesh
        (a frequency the mesh does not resolve is not judged: refine the mesh).
    """

    frequency_hz: float | None
    minimum_hz: float
    resolved: bool | None = None
    n_elements: int | None = None

    @property
    def passed(self) -> bool | None:
        """Whether the check is met (None: not applicable, or not resolved by the mesh)."""
        if self.frequency_hz is None or self.resolved is False:
            return None
        return self.frequency_hz >= self.minimum_hz

    def __str__(self) -> str:
        if self.frequency_hz is None:
            if self.n_elements is None:
                return "first body bending: not applicable (rigid body model)"
            return (f"first body bending: no mode of the {self.n_elements}-element beam is "
                    "identified as such: NOT JUDGED")
        text = f"first body bending {self.frequency_hz:.3f} Hz, required >= {self.minimum_hz:g} Hz"
        if self.resolved is False:
            return (f"{text}: NOT JUDGED, the {self.n_elements}-element mesh does not resolve it "
                    f"(needs >= {elements_needed(1)} elements)")
        return f"{text}: {'PASS' if self.passed else 'FAIL'}"


def check_first_bending(modes: UndampedModes | DampedModes, *,
                        minimum_hz: float = FIRST_BENDING_MINIMUM_HZ) -> BendingCheck:
    """Check the first vertical body bending frequency against its design minimum.

    A first bending mode the body's mesh does not resolve (``modes.resolved``) is not judged:
    ``passed`` is None and the text says so.

    Parameters
    ----------
    modes : UndampedModes or DampedModes
        Modes of the coach (the damped natural frequency is used for damped modes).
    minimum_hz : float, optional
        Required minimum [Hz], default 10.

    Returns
    -------
    BendingCheck
    """
    i = modes.first_bending_index
    return BendingCheck(frequency_hz=modes.first_bending_frequency_hz, minimum_hz=minimum_hz,
                        resolved=None if i is None else bool(modes.resolved[i]),
                        n_elements=modes.model.n_elements)
