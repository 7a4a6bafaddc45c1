"""The one error type of :mod:`aerotsd.geometry`."""

from __future__ import annotations

__all__ = ["GeometryError"]


class GeometryError(ValueError):
    """Invalid geometry input.

    ``field`` names the offending input (a constructor argument, a case-file key or an array);
    the message names that field and states the allowed values, e.g.
    ``GeometryError("chord", "must be > 0 at every station; got -0.1 at index 2")``.
    It subclasses :class:`ValueError`, so ``except ValueError`` also catches it.
    """

    def __init__(self, field: str, message: str):
        self.field = field
        self.message = message
        super().__init__(f"{field}: {message}")
