"""One-dimensional face distributions: clustered on the surface, geometric towards the far field.

A distribution is a strictly increasing array of *face* coordinates; grid nodes are the
midpoints of consecutive faces (see `README.md` in this folder for the naming grammar).
"""

from __future__ import annotations

import numpy as np
from scipy.optimize import brentq


class GridError(ValueError):
    """A grid specification that cannot be built; names the field at fault."""

    def __init__(self, field: str, message: str):
        self.field = field
        super().__init__(f"grid.{field}: {message}")


def clustered_unit(n: int, cluster_start: float = 0.0, cluster_end: float = 0.0) -> np.ndarray:
    """Faces on [0, 1] with ``n`` cells, clustered towards either end.

    A blend of a uniform and a cosine (both ends) or sine (one end) distribution:
    ``cluster_*`` in [0, 1]; 0 is uniform, 1 is the full cosine/sine law at that end.
    Returns faces[n + 1] with faces[0] = 0 and faces[n] = 1.
    """
    if n < 1:
        raise GridError("cells", f"needs at least 1 cell, got {n}")
    for name, c in (("cluster_start", cluster_start), ("cluster_end", cluster_end)):
        if not 0.0 <= c <= 1.0:
            raise GridError(name, f"must lie in [0, 1], got {c}")
    u = np.linspace(0.0, 1.0, n + 1)
    lo = 1.0 - np.cos(0.5 * np.pi * u)          # fine at u = 0
    hi = np.sin(0.5 * np.pi * u)                # fine at u = 1
    s = u + cluster_start * (lo - u) * (1.0 - u) + cluster_end * (hi - u) * u
    s[0], s[-1] = 0.0, 1.0
    if np.any(np.diff(s) <= 0.0):
        raise GridError("cluster", "clustering folds the distribution; reduce it")
    return s


def geometric_extension(first_width: float, length: float, ratio: float) -> np.ndarray:
    """Cell widths growing geometrically from ``first_width`` that sum exactly to ``length``.

    The number of cells is the smallest for which growth at ``ratio`` covers ``length``; the
    ratio is then adjusted (never above the requested one) so that the widths sum to
    ``length`` exactly. Returns widths[m] (m >= 1), first width equal to ``first_width``
    up to the adjustment of the ratio.
    """
    if first_width <= 0.0:
        raise GridError("first_width", f"must be > 0, got {first_width}")
    if length <= 0.0:
        raise GridError("far_field", f"distance must be > 0, got {length}")
    if ratio < 1.0:
        raise GridError("stretch_ratio", f"must be >= 1, got {ratio}")
    if length <= first_width:
        return np.array([length])
    if ratio == 1.0:
        m = int(np.ceil(length / first_width))
        return np.full(m, length / m)
    m = int(np.ceil(np.log1p(length * (ratio - 1.0) / first_width) / np.log(ratio)))
    m = max(m, 1)

    def total(r: float) -> float:
        return first_width * (m if r == 1.0 else (r**m - 1.0) / (r - 1.0)) - length

    if total(1.0) >= 0.0:
        return np.full(m, length / m)
    r = brentq(total, 1.0, ratio, xtol=1e-15)
    return first_width * r ** np.arange(m)


def faces_with_extensions(core: np.ndarray, before: float, after: float, ratio: float) -> np.ndarray:
    """Extend a core face distribution by geometric cells by ``before`` and ``after`` lengths."""
    parts = [core]
    if before > 0.0:
        w = geometric_extension(core[1] - core[0], before, ratio)
        parts.insert(0, core[0] - np.cumsum(w)[::-1])
    if after > 0.0:
        w = geometric_extension(core[-1] - core[-2], after, ratio)
        parts.append(core[-1] + np.cumsum(w))
    return np.concatenate(parts)


def nodes_of(faces: np.ndarray) -> np.ndarray:
    """Node (cell-centre) coordinates: midpoints of consecutive faces."""
    return 0.5 * (faces[1:] + faces[:-1])
