"""Delaunay triangulation with a deterministic cocircular tie-break, and point location.

Akima (1978) triangulates with IDTANG, whose swap test is equivalent to the Delaunay in-circle
test on convex quadrilaterals (akima.md section 2.1(a)).  Where the Delaunay triangulation is not
unique -- four or more cocircular points, as in every rectangle of a structured grid -- IDTANG,
Qhull and TRIPACK each choose by their own insertion order, and the quintic (hence the result)
depends on the choice.  Here the choice is fixed by a rule on the geometry alone:

    **Tie-break.**  Of the two diagonals of a cocircular convex quadrilateral, keep the one
    through the lexicographically smallest vertex (smallest x, then smallest y).

A rectangle of an axis-aligned grid is therefore always split from its lower-left to its
upper-right corner; a convex polygon of more cocircular points becomes a fan from its smallest
vertex.  The result does not depend on the input order or on Qhull: the Qhull Delaunay
triangulation is post-processed by Lawson flips (strict in-circle violations are flipped, ties
are settled by the rule).  "Cocircular" means an in-circle determinant within a relative
``INCIRCLE_RTOL`` of its magnitude bound, i.e. equal up to rounding of the coordinates.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy.spatial import Delaunay

from . import _tri_kernels as K
from .validation import InterpolationInputError

__all__ = ["Triangulation", "Location", "delaunay_triangulation"]

# Relative in-circle tolerance deciding "cocircular" (rounding of the coordinates, with margin).
INCIRCLE_RTOL = 1e-10
# Twice the area over the longest edge squared below which a triangle is a collinear sliver.
SLIVER_RTOL = 1e-12
# Barycentric tolerance of the inclusive point-in-triangle test (akima.md 2.1(e): SIDE >= 0).
INSIDE_TOL = 1e-12

INSIDE, RECTANGLE, WEDGE = K.INSIDE, K.RECTANGLE, K.WEDGE


@dataclass(frozen=True)
class Location:
    """Region of each target point.

    ``kind[m]``: INSIDE (0), RECTANGLE (1) or WEDGE (2).  ``index[m]``: the triangle index for
    INSIDE, the border position k of segment ``hull[k] -> hull[k+1]`` for RECTANGLE, the border
    position k of vertex ``hull[k]`` for WEDGE.
    """

    kind: np.ndarray
    index: np.ndarray


@dataclass(frozen=True)
class Triangulation:
    """Triangulation of scattered points.

    Attributes: ``x, y[n]``; ``triangles[nt, 3]`` vertex indices in CCW order;
    ``neighbors[nt, 3]`` (``neighbors[t, k]`` lies across the edge opposite ``triangles[t, k]``,
    -1 on the border); ``hull[nh]`` border vertices in CCW order (the convex hull);
    ``n_flips``: number of Lawson flips applied to Qhull's output.
    """

    x: np.ndarray
    y: np.ndarray
    triangles: np.ndarray
    neighbors: np.ndarray
    hull: np.ndarray
    n_flips: int
    _cell_start: np.ndarray
    _cell_tris: np.ndarray
    _grid: np.ndarray

    def locate(self, xt: np.ndarray, yt: np.ndarray) -> Location:
        """Region of targets ``xt[m], yt[m]`` (float64, finite)."""
        kind = np.empty(xt.size, dtype=np.int64)
        index = np.empty(xt.size, dtype=np.int64)
        K.locate(self.x, self.y, self.triangles, self.hull, self._cell_start, self._cell_tris,
                 self._grid, xt, yt, INSIDE_TOL, kind, index)
        return Location(kind, index)


def delaunay_triangulation(x: np.ndarray, y: np.ndarray) -> Triangulation:
    """Delaunay triangulation of distinct, not all collinear points ``x[n], y[n]`` (n >= 3)."""
    pts = np.column_stack((x, y))
    qh = Delaunay(pts)
    if len(qh.coplanar):
        i = int(qh.coplanar[0, 0])
        raise InterpolationInputError(
            f"x/y: point {i} ({float(x[i])!r}, {float(y[i])!r}) is too close to another point "
            "to be triangulated; points must be distinct to more than rounding"
        )
    tri, nbr = _remove_border_slivers(x, y, qh.simplices.astype(np.int64),
                                      qh.neighbors.astype(np.int64))
    area = _signed_area2(x, y, tri)
    neg = area < 0.0
    tri[neg, 1], tri[neg, 2] = tri[neg, 2].copy(), tri[neg, 1].copy()
    nbr[neg, 1], nbr[neg, 2] = nbr[neg, 2].copy(), nbr[neg, 1].copy()

    rank = np.empty(x.size, dtype=np.int64)
    rank[np.lexsort((y, x))] = np.arange(x.size)
    n_flips = K.lawson_flip(x, y, rank, tri, nbr, INCIRCLE_RTOL, 50 * tri.shape[0] + 100)
    if n_flips < 0:
        raise InterpolationInputError(
            "x/y: the Delaunay flips did not settle (degenerate, nearly cocircular geometry)"
        )
    hull = _border_loop(tri, nbr, rank)
    cell_start, cell_tris, grid = _bucket_grid(x, y, tri)
    return Triangulation(x, y, tri, nbr, hull, int(n_flips), cell_start, cell_tris, grid)


def _signed_area2(x, y, tri):
    """Twice the signed areas of triangles ``tri[nt, 3]``."""
    x1, x2, x3 = x[tri[:, 0]], x[tri[:, 1]], x[tri[:, 2]]
    y1, y2, y3 = y[tri[:, 0]], y[tri[:, 1]], y[tri[:, 2]]
    return (x2 - x1) * (y3 - y1) - (y2 - y1) * (x3 - x1)


def _remove_border_slivers(x, y, tri, nbr):
    """Drop the zero-area triangles Qhull may put on straight stretches of the border.

    Three collinear border points lift to a vertical facet of the paraboloid, which rounding can
    classify as a lower (Delaunay) facet.  Such slivers are peeled off from the border inwards;
    a sliver that never reaches the border means a degenerate triangulation and is an error.
    """
    area = _signed_area2(x, y, tri)
    e1 = (x[tri[:, 1]] - x[tri[:, 0]]) ** 2 + (y[tri[:, 1]] - y[tri[:, 0]]) ** 2
    e2 = (x[tri[:, 2]] - x[tri[:, 0]]) ** 2 + (y[tri[:, 2]] - y[tri[:, 0]]) ** 2
    sliver = np.abs(area) <= SLIVER_RTOL * np.maximum(e1, e2)
    if not sliver.any():
        return np.ascontiguousarray(tri), np.ascontiguousarray(nbr)
    alive = np.ones(tri.shape[0], dtype=bool)
    while True:
        peel = np.nonzero(sliver & alive & np.any(nbr < 0, axis=1))[0]
        if peel.size == 0:
            break
        for t in peel:
            alive[t] = False
            for nb in nbr[t][nbr[t] >= 0]:
                nbr[nb][nbr[nb] == t] = -1
            nbr[t] = -1
    if np.any(sliver & alive):
        raise InterpolationInputError(
            "x/y: degenerate (zero-area) triangles inside the triangulation; "
            "points nearly coincident or collinear to rounding?")
    new_index = np.cumsum(alive) - 1
    tri = tri[alive]
    nbr = nbr[alive]
    nbr = np.where(nbr >= 0, new_index[np.maximum(nbr, 0)], -1)
    return np.ascontiguousarray(tri), np.ascontiguousarray(nbr)


def _border_loop(tri: np.ndarray, nbr: np.ndarray, rank: np.ndarray) -> np.ndarray:
    """Border vertices in CCW order, starting at the lexicographically smallest one."""
    t, k = np.nonzero(nbr < 0)
    start = tri[t, (k + 1) % 3]
    end = tri[t, (k + 2) % 3]
    nxt = dict(zip(start.tolist(), end.tolist()))
    v0 = int(start[np.argmin(rank[start])])
    loop = [v0]
    v = nxt[v0]
    while v != v0 and len(loop) <= len(start):
        loop.append(v)
        v = nxt[v]
    if len(loop) != len(start):
        raise InterpolationInputError("x/y: the triangulation border is not a single loop")
    return np.asarray(loop, dtype=np.int64)


def _bucket_grid(x: np.ndarray, y: np.ndarray, tri: np.ndarray):
    """Uniform bucket grid over the bounding box, each cell listing the triangles overlapping it."""
    nt = tri.shape[0]
    x0, x1 = float(x.min()), float(x.max())
    y0, y1 = float(y.min()), float(y.max())
    wx, wy = x1 - x0, y1 - y0
    ncell = max(1.0, nt / 2.0)
    nbx = int(min(max(1, round(np.sqrt(ncell * wx / wy))), 4096))
    nby = int(min(max(1, round(ncell / nbx)), 4096))
    hx, hy = wx / nbx, wy / nby
    tx = x[tri]
    ty = y[tri]
    ix0 = np.clip(np.floor((tx.min(1) - x0) / hx).astype(np.int64), 0, nbx - 1)
    ix1 = np.clip(np.floor((tx.max(1) - x0) / hx).astype(np.int64), 0, nbx - 1)
    iy0 = np.clip(np.floor((ty.min(1) - y0) / hy).astype(np.int64), 0, nby - 1)
    iy1 = np.clip(np.floor((ty.max(1) - y0) / hy).astype(np.int64), 0, nby - 1)
    ncx = ix1 - ix0 + 1
    cnt = ncx * (iy1 - iy0 + 1)
    tid = np.repeat(np.arange(nt, dtype=np.int64), cnt)
    local = np.arange(int(cnt.sum()), dtype=np.int64) - np.repeat(np.cumsum(cnt) - cnt, cnt)
    cx = ix0[tid] + local % ncx[tid]
    cy = iy0[tid] + local // ncx[tid]
    cell = cy * nbx + cx
    order = np.argsort(cell, kind="stable")
    cell_tris = tid[order]
    cell_start = np.searchsorted(cell[order], np.arange(nbx * nby + 1)).astype(np.int64)
    grid = np.array([x0, y0, hx, hy, nbx, nby], dtype=np.float64)
    return cell_start, cell_tris, grid
