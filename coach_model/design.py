"""Design criteria of the car body.

The criterion used in the thesis and the literature it surveys: the first vertical bending natural
frequency of the car body must be at least 10 Hz, so that it stays clear of the bogie and
suspension modes and of the band where people are most sensitive to vertical vibration.
"""

from __future__ import annotations

from dataclasses import dataclass

from .modal.modes import DampedModes, UndampedModes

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
        bending mode (the lumped, rigid body).
    minimum_hz : float
        The required minimum [Hz].
    passed : bool or None
        ``frequency_hz >= minimum_hz``; None when not applicable.
    """

    frequency_hz: float | None
    minimum_hz: float

    @property
    def passed(self) -> bool | None:
        """Whether the check is met (None: not applicable to a rigid body)."""
        if self.frequency_hz is None:
            return None
        return self.frequency_hz >= self.minimum_hz

    def __str__(self) -> str:
        if self.frequency_hz is None:
            return "first body bending: not applicable (rigid body model)"
        verdict = "PASS" if self.passed else "FAIL"
        return (f"first body bending {self.frequency_hz:.3f} Hz, required >= "
                f"{self.minimum_hz:g} Hz: {verdict}")


def check_first_bending(modes: UndampedModes | DampedModes, *,
                        minimum_hz: float = FIRST_BENDING_MINIMUM_HZ) -> BendingCheck:
    """Check the first vertical body bending frequency against its design minimum.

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
    return BendingCheck(frequency_hz=modes.first_bending_frequency_hz, minimum_hz=minimum_hz)
