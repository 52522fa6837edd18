"""Exceptions raised by coach_model.

Every error that comes from bad input names the offending argument or parameter key, the value
that was given and the range that is allowed, so that a user at a notebook slider or a batch
report can see at once what to change.
"""

from __future__ import annotations

__all__ = ["CoachModelError", "ParameterError"]


class CoachModelError(ValueError):
    """Base class of the errors coach_model raises for bad input."""


class ParameterError(CoachModelError):
    """A coach parameter or analysis argument is missing, of the wrong type or out of range.

    Parameters
    ----------
    key : str
        Name of the parameter or argument (the JSON key for a coach parameter).
    value : object
        The value that was given.
    allowed : str
        Human-readable description of what is allowed, with the unit.

    Attributes
    ----------
    key, value, allowed
        As given, for programmatic handling (a batch runner reports them per case).
    """

    def __init__(self, key: str, value: object, allowed: str) -> None:
        self.key = key
        self.value = value
        self.allowed = allowed
        super().__init__(f"{key} = {value!r} is not allowed: {allowed}")
