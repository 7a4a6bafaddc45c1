"""Akima's bivariate interpolation of irregularly distributed data (ACM TOMS 526, Akima 1978).

Implemented from the mathematics (akima.md section 2.1 and Akima 1978), not from the Fortran:

1. Delaunay triangulation of the sources with a deterministic cocircular tie-break
   (:mod:`aerotsd.interp.triangulation`);
2. for every source its ``ncp`` nearest other sources (ties: the earlier index wins), with the
   farthest replaced by the nearest non-collinear source if all are collinear (IDCLDP);
3. first and second partial derivatives by Akima's vector-product formula (IDPDRV);
4. on each triangle the quintic of Akima 1978 (21 coefficients; C1 across edges);
5. outside the convex hull Akima's extrapolation: semi-infinite rectangles beyond each border
   segment and Taylor wedges at each border vertex.

For fixed source and target geometry every step after the geometry is linear in z, so
:class:`Akima526Operator` assembles the whole method as one sparse matrix
(akima.md section 2.5): ``W = E [I; Dx; Dy; Dx Dx; (Dx Dy + Dy Dx)/2; Dy Dy]``.
"""

from __future__ import annotations

import numpy as np
import scipy.sparse as sp
from scipy.spatial import cKDTree

from . import _akima526_kernels as K
from .triangulation import Location, Triangulation, delaunay_triangulation
from .validation import (
    InterpolationInputError,
    data_values,
    scattered_points,
    target_points,
)

__all__ = ["akima526", "Akima526Operator", "nearest_neighbours"]

# Largest NCP accepted (the original IDCLDP limit; akima.md 2.1(b)); Akima recommends 3 to 5.
NCP_MAX = 25
# Distances equal to within this relative amount are ties, decided by the lower index.
TIE_RTOL = 1e-10
# Extra KD-tree candidates beyond ncp + 1 per point, so that ties can be decided by index.
_EXTRA_CANDIDATES = 16


def _check_ncp(ncp, n: int) -> int:
    if isinstance(ncp, bool) or not isinstance(ncp, (int, np.integer)):
        raise InterpolationInputError(f"ncp: must be an integer, got {ncp!r}")
    hi = min(NCP_MAX, n - 1)
    if not 2 <= ncp <= hi:
        raise InterpolationInputError(
            f"ncp: must satisfy 2 <= ncp <= min({NCP_MAX}, n - 1) = {hi} for n = {n} points, "
            f"got {ncp}"
        )
    return int(ncp)


def nearest_neighbours(x: np.ndarray, y: np.ndarray, ncp: int) -> np.ndarray:
    """The ``ncp`` nearest other points of every point, ``nbr[n, ncp]`` (akima.md 2.1(b)).

    Ties (distances equal to within ``TIE_RTOL``) keep the lower index.  If a point and all its
    neighbours are collinear, the farthest neighbour is replaced by the nearest point off that
    line (which then ends the row).  Rows are otherwise sorted by distance, then index; the order
    does not affect the estimates.
    """
    n = x.size
    pts = np.column_stack((x, y))
    kq = min(n, ncp + 1 + _EXTRA_CANDIDATES)
    _, idx = cKDTree(pts).query(pts, k=kq)
    idx = np.asarray(idx, dtype=np.int64).reshape(n, kq)
    rows = np.arange(n)[:, None]
    cand = np.where(idx == rows, -1, idx)
    cand.sort(axis=1)
    safe = np.maximum(cand, 0)
    d2 = (x[safe] - x[:, None]) ** 2 + (y[safe] - y[:, None]) ** 2
    d2[cand < 0] = np.inf
    nbr = np.empty((n, ncp), dtype=np.int64)
    K.select_neighbours(cand, d2, ncp, TIE_RTOL, nbr)

    if kq < n:
        # rows whose tie at the ncp-th distance may reach beyond the candidates: redo exactly
        far = np.max(np.where(np.isfinite(d2), d2, -np.inf), axis=1)
        dn = (x[nbr[:, -1]] - x) ** 2 + (y[nbr[:, -1]] - y) ** 2
        for i in np.nonzero(far <= dn * (1.0 + 2 * TIE_RTOL))[0]:
            _reselect_row(x, y, i, ncp, nbr)

    for i in np.nonzero(_neighbour_area(x, y, nbr) == 0.0)[0]:
        _replace_collinear(x, y, i, nbr)
    return nbr


def _neighbour_area(x, y, nbr):
    """Sum over neighbour pairs of |n_z|, shape (n,); pairs with |n_z| <= PAIR_RTOL |a||b| count
    zero, so 0 flags a point whose neighbours are all collinear with it."""
    dx = x[nbr] - x[:, None]
    dy = y[nbr] - y[:, None]
    p, q = np.triu_indices(nbr.shape[1], 1)
    nz = np.abs(dx[:, p] * dy[:, q] - dy[:, p] * dx[:, q])
    rr = np.hypot(dx[:, p], dy[:, p]) * np.hypot(dx[:, q], dy[:, q])
    return np.where(nz > K.PAIR_RTOL * rr, nz, 0.0).sum(axis=1)


def _reselect_row(x, y, i, ncp, nbr):
    """Neighbour selection of point i over all points (used only for wide ties)."""
    d2all = (x - x[i]) ** 2 + (y - y[i]) ** 2
    others = np.delete(np.arange(x.size), i)
    out = np.empty((1, ncp), dtype=np.int64)
    K.select_neighbours(others[None, :], d2all[others][None, :], ncp, TIE_RTOL, out)
    nbr[i] = out[0]


def _replace_collinear(x, y, i, nbr):
    """Replace the farthest neighbour of point i by the nearest point off their common line."""
    j0 = nbr[i, 0]
    ex, ey = x[j0] - x[i], y[j0] - y[i]
    rx, ry = x - x[i], y - y[i]
    cross = np.abs(rx * ey - ry * ex)
    off = cross > K.PAIR_RTOL * np.hypot(rx, ry) * np.hypot(ex, ey)
    d2 = np.where(off, rx * rx + ry * ry, np.inf)
    j = int(np.argmin(d2))
    if not np.isfinite(d2[j]):
        raise InterpolationInputError("x/y: points must not all lie on one straight line")
    nbr[i, -1] = j


class _Geometry526:
    """Everything of TOMS 526 that depends only on the source and target coordinates."""

    def __init__(self, x, y, xi, yi, ncp):
        self.x, self.y = scattered_points("x", "y", x, y, min_size=4)
        self.xt, self.yt, self.shape = target_points("xi", "yi", xi, yi)
        self.ncp = _check_ncp(ncp, self.x.size)
        self.triangulation: Triangulation = delaunay_triangulation(self.x, self.y)
        self.neighbours = nearest_neighbours(self.x, self.y, self.ncp)
        self.location: Location = self.triangulation.locate(self.xt, self.yt)

    def derivatives(self, z: np.ndarray) -> np.ndarray:
        """Estimates ``d[n, 5] = (zx, zy, zxx, zxy, zyy)`` at the sources."""
        d = np.empty((self.x.size, 5))
        K.pdrv_direct(self.x, self.y, z, self.neighbours, d)
        return d

    def evaluate(self, z: np.ndarray, d: np.ndarray) -> np.ndarray:
        """Values at the targets from data ``z[n]`` and derivatives ``d[n, 5]``; shape of xi."""
        tri = self.triangulation
        zt = np.empty(self.xt.size)
        K.eval_direct(self.x, self.y, z, d, tri.triangles, tri.hull, self.location.kind,
                      self.location.index, self.xt, self.yt, zt)
        return zt.reshape(self.shape)


def akima526(x, y, z, xi, yi, ncp: int = 4) -> np.ndarray:
    """Akima (1978) interpolation of scattered data ``z(x, y)`` at target points.

    Parameters
    ----------
    x, y, z : array_like, shape (n,)
        Distinct, not all collinear source points (n >= 4) and their values.
    xi, yi : array_like, any equal shape
        Target points; outside the convex hull the surface is extrapolated (Akima 1978).
    ncp : int
        Number of nearest points for the derivative estimates, 2 <= ncp <= min(25, n - 1).

    Returns
    -------
    ndarray, shape of ``xi``
    """
    g = _Geometry526(x, y, xi, yi, ncp)
    zv = data_values("z", z, g.x.size)
    return g.evaluate(zv, g.derivatives(zv))


class Akima526Operator:
    """TOMS 526 for fixed source and target geometry, as one sparse matrix.

    ``Akima526Operator(x, y, xi, yi, ncp=4)`` builds ``matrix`` (scipy CSR, shape (m, n), m the
    number of targets); ``op(z)`` with ``z`` of shape (n,) or (n, k) returns the interpolated
    values, shaped like ``xi`` (plus the trailing k).  Same arguments and results as
    :func:`akima526`.
    """

    def __init__(self, x, y, xi, yi, ncp: int = 4):
        self._geometry = g = _Geometry526(x, y, xi, yi, ncp)
        n = g.x.size
        tri = g.triangulation
        m = g.xt.size
        vert = np.empty((m, 3), dtype=np.int64)
        w = np.empty((m, 3, 6))
        K.eval_weights(g.x, g.y, tri.triangles, tri.hull, g.location.kind, g.location.index,
                       g.xt, g.yt, vert, w)
        dx, dy = self.derivative_matrices()
        d_all = sp.vstack([sp.identity(n, format="csr"), dx, dy, dx @ dx,
                           0.5 * (dx @ dy + dy @ dx), dy @ dy], format="csr")
        rows = np.repeat(np.arange(m), 18).reshape(m, 3, 6)
        cols = vert[:, :, None] + n * np.arange(6)[None, None, :]
        used = np.broadcast_to(vert[:, :, None] >= 0, w.shape)
        e = sp.csr_matrix((w[used], (rows[used], cols[used])), shape=(m, 6 * n))
        self.matrix: sp.csr_matrix = (e @ d_all).tocsr()
        self.matrix.sum_duplicates()

    @property
    def shape(self) -> tuple[int, int]:
        return self.matrix.shape

    @property
    def triangulation(self) -> Triangulation:
        return self._geometry.triangulation

    @property
    def location(self) -> Location:
        return self._geometry.location

    @property
    def neighbours(self) -> np.ndarray:
        return self._geometry.neighbours

    def derivative_matrices(self) -> tuple[sp.csr_matrix, sp.csr_matrix]:
        """Sparse ``Dx, Dy`` (shape (n, n)) with ``zx = Dx z`` and ``zy = Dy z`` (IDPDRV)."""
        g = self._geometry
        n, ncp = g.neighbours.shape
        cx = np.empty((n, ncp + 1))
        cy = np.empty((n, ncp + 1))
        K.pdrv_coefficients(g.x, g.y, g.neighbours, cx, cy)
        cols = np.column_stack((np.arange(n), g.neighbours))
        rows = np.repeat(np.arange(n), ncp + 1)
        dx = sp.csr_matrix((cx.ravel(), (rows, cols.ravel())), shape=(n, n))
        dy = sp.csr_matrix((cy.ravel(), (rows, cols.ravel())), shape=(n, n))
        return dx, dy

    def __call__(self, z) -> np.ndarray:
        g = self._geometry
        zv = data_values("z", z, g.x.size, allow_columns=True)
        out = self.matrix @ zv
        return out.reshape(g.shape + zv.shape[1:])
