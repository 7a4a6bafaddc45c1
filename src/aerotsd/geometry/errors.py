"""The one error type of :mod:`aerotsd.geometry`."""

from __future__ import annotations

import numpy as np

__all__ = ["GeometryError", "finite_float", "positive_float"]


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


def finite_float(value, field: str, allowed: str) -> float:
    """``value`` as a finite float, else GeometryError naming ``field`` and the ``allowed`` values."""
    try:
        v = float(value)
    except (TypeError, ValueError):
        raise GeometryError(field, f"must be {allowed}; got {value!r}") from None
    if not np.isfinite(v):
        raise GeometryError(field, f"must be {allowed}; got {value!r}")
    return v


def positive_float(value, field: str, what: str) -> float:
    """``value`` as a finite float > 0, else GeometryError naming ``field``."""
    v = finite_float(value, field, f"{what} > 0 (finite)")
    if not v > 0.0:
        raise GeometryError(field, f"must be {what} > 0 (finite); got {value!r}")
    return v
