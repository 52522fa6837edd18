"""Exceptions raised by coach_model.

Every error that comes from bad input names the offending argument or parameter key, the value
that was given and the range that is allowed, so that a user at a notebook slider or a batch
report can see at once what to change.
"""

from __future__ import annotations

from typing import Any

__all__ = ["CoachModelError", "MissingParameterError", "ParameterError"]


def _restore(cls: type, state: dict[str, Any], args: tuple[Any, ...]) -> BaseException:
    """Rebuild a pickled error without calling its ``__init__`` (which has its own signature)."""
    error = cls.__new__(cls)
    error.args = args
    error.__dict__.update(state)
    return error


class CoachModelError(ValueError):
    """Base class of the errors coach_model raises for bad input."""


class ParameterError(CoachModelError):
    """A coach parameter or analysis argument is missing, of the wrong type or out of range.

    The message reads ``"{key} = {value!r} is not allowed: {allowed}"`` unless ``message`` is
    given (used where that sentence would not read well, e.g. a key given twice in a file).

    Parameters
    ----------
    key : str
        Name of the parameter or argument (the JSON key for a coach parameter, the option for
        the command line).
    value : object
        The value that was given.
    allowed : str
        Human-readable description of what is allowed, with the unit.
    message : str, optional
        The whole message, replacing the standard sentence; it must still name ``key``, the
        value and what is allowed.

    Attributes
    ----------
    key, value, allowed
        As given, for programmatic handling (a batch runner reports them per case).

    Notes
    -----
    The errors pickle (for multiprocessing batch runs) with their attributes.
    """

    def __init__(self, key: str, value: object, allowed: str, *,
                 message: str | None = None) -> None:
        self.key = key
        self.value = value
        self.allowed = allowed
        super().__init__(message if message is not None
                         else f"{key} = {value!r} is not allowed: {allowed}")

    def __reduce__(self) -> tuple[Any, ...]:
        return (_restore, (type(self), dict(self.__dict__), self.args))


class MissingParameterError(ParameterError):
    """A required coach parameter is missing.

    The message reads ``"{key} is required ({allowed})"``; ``value`` is ``None``.

    Parameters
    ----------
    key : str
        The missing parameter's key.
    allowed : str
        What the key must hold: meaning, unit and allowed range.
    """

    def __init__(self, key: str, allowed: str) -> None:
        super().__init__(key, None, allowed, message=f"{key} is required ({allowed})")
