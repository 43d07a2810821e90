"""Errors raised by undulate.

Every error that a user can cause derives from :class:`UndulateError`, so the CLI can print
one clear line for it and exit non-zero, and library users can catch it.
"""

from __future__ import annotations


class UndulateError(ValueError):
    """Base class of all user-facing errors (bad input, bad parameters, bad files)."""


class InputError(UndulateError):
    """Bad array input: wrong shape, non-finite values, degenerate bodies."""


class ParameterError(UndulateError):
    """A physical or numerical parameter outside its valid range (e.g. K <= 0)."""


class FormatError(UndulateError):
    """A file that cannot be read: malformed content, unknown units, missing fields."""

    def __init__(self, path, message: str):
        self.path = str(path)
        super().__init__(f"{self.path}: {message}")


def require_positive(name: str, value: float) -> float:
    """Return ``value`` as float, or raise :class:`ParameterError` unless it is finite and > 0."""
    try:
        value = float(value)
    except (TypeError, ValueError):
        raise ParameterError(f"{name} must be a number, got {value!r}") from None
    if not (value > 0 and value < float("inf")):
        raise ParameterError(f"{name} must be finite and > 0, got {value!r}")
    return value
