"""Infinite plate spline (Harder and Desmarais, J. Aircraft 9(2):189-191, 1972).

The deflection of an infinite plate under point loads F_i at the nodes (x_i, y_i):

    w(x, y) = a0 + a1 x + a2 y + sum_i F_i r_i^2 ln r_i^2,    r_i^2 = (x - x_i)^2 + (y - y_i)^2,

with sum F_i = sum x_i F_i = sum y_i F_i = 0 (force and moment equilibrium) and w(x_j, y_j) = w_j.
The 1/(16 pi D) factor of the plate solution is absorbed in F.  With ``smoothing = s > 0`` the
nodes are attached to the plate through springs, w_j = w(x_j, y_j) + s F_j: a least-squares-like
fit instead of interpolation (s is in the units of the scaled kernel, see below).

Conditioning.  The coordinates are centred at the node centroid and divided by half the larger
side of the nodes' bounding box, so the kernel entries are O(1) and the affine columns O(1).
This changes nothing in exact arithmetic (for s = 0: the kernel of scaled coordinates differs by
a multiple of r^2, which the equilibrium conditions reduce to a constant absorbed in a0) and keeps
the saddle-point matrix well scaled.  Its 1-norm condition number (``condition_number``, LAPACK's
estimate from the LU factors), observed: node grids of 1024 / 2025 / 3969 nodes 1.7e6 / 6.8e6 /
2.6e7 (~n^2); uniformly random nodes 1.3e8 / 2.4e9 / 1.2e11 for 1000 / 2000 / 4000 (driven by
the closest pair).  Unscaled millimetre coordinates with an offset give ~1e21, i.e. singular.
The LU solve is backward stable, so the fit stays far better than the condition number
suggests: the nodes are interpolated to 1e-14 (smooth data, 4000 random nodes, condition 1e11)
to 1e-11 (random data, 300 nodes) relative; rough data mean large loads F and larger residuals.

Shapes: nodes ``xs, ys[n]``; targets ``xt, yt`` of any equal shape with m points;
``matrix_w, matrix_dwdx[m, n]`` (dense: the spline is global).
"""

from __future__ import annotations

import numba
import numpy as np
from scipy.linalg import lu_factor, lu_solve
from scipy.linalg.lapack import dgecon

from .validation import (
    InterpolationInputError,
    data_values,
    scattered_points,
    target_points,
)

__all__ = ["infinite_plate_spline", "InfinitePlateSpline"]

# Targets per solve, bounding the temporary right-hand side to ~200 MB for large node sets.
_RHS_ENTRIES = 25_000_000


@numba.njit(parallel=True, cache=True, error_model="numpy")
def plate_kernel(xs, ys, xt, yt, k, kx):
    """Kernel ``k[m, n] = r^2 ln r^2`` and its x-derivative ``kx[m, n] = 2 dx (ln r^2 + 1)``
    between targets ``xt, yt[m]`` and nodes ``xs, ys[n]`` (both vanish at r = 0)."""
    m = xt.shape[0]
    n = xs.shape[0]
    for i in numba.prange(m):
        for j in range(n):
            dx = xt[i] - xs[j]
            dy = yt[i] - ys[j]
            r2 = dx * dx + dy * dy
            if r2 > 0.0:
                lg = np.log(r2)
                k[i, j] = r2 * lg
                kx[i, j] = 2.0 * dx * (lg + 1.0)
            else:
                k[i, j] = 0.0
                kx[i, j] = 0.0


class InfinitePlateSpline:
    """Infinite plate spline from nodes to targets, as two dense linear operators.

    ``InfinitePlateSpline(xs, ys, xt, yt, smoothing=0.0)``; ``matrix_w`` and ``matrix_dwdx``
    (shape (m, n)) give w and dw/dx at the targets from the node values; ``spline(ws)`` with
    ``ws`` of shape (n,) or (n, k) (k modes) returns ``(w, dw_dx)`` shaped like ``xt`` (plus k).
    Needs at least 3 distinct, not collinear nodes.
    """

    def __init__(self, xs, ys, xt, yt, smoothing: float = 0.0):
        self.xs, self.ys = scattered_points("xs", "ys", xs, ys, min_size=3)
        xt_f, yt_f, self.shape = target_points("xt", "yt", xt, yt)
        try:
            s = float(smoothing)
        except (TypeError, ValueError):
            raise InterpolationInputError(
                f"smoothing: must be a real number >= 0, got {smoothing!r}") from None
        if not np.isfinite(s) or s < 0.0:
            raise InterpolationInputError(f"smoothing: must be finite and >= 0, got {smoothing!r}")
        self.smoothing = s
        n = self.xs.size
        self.centre = (float(self.xs.mean()), float(self.ys.mean()))
        self.scale = 0.5 * max(float(np.ptp(self.xs)), float(np.ptp(self.ys)))
        u, v = self._scaled(self.xs, self.ys)
        a = np.zeros((n + 3, n + 3))
        kk = np.empty((n, n))
        plate_kernel(u, v, u, v, kk, np.empty((n, n)))
        a[:n, :n] = kk
        a[:n, :n][np.diag_indices(n)] += s
        a[:n, n] = a[n, :n] = 1.0
        a[:n, n + 1] = a[n + 1, :n] = u
        a[:n, n + 2] = a[n + 2, :n] = v
        anorm = np.abs(a).sum(axis=0).max()
        lu, piv = lu_factor(a, overwrite_a=True, check_finite=False)
        rcond, _ = dgecon(lu, anorm, norm="1")
        self.condition_number = float(np.inf if rcond == 0.0 else 1.0 / rcond)
        if not np.isfinite(self.condition_number) or self.condition_number > 1e14:
            raise InterpolationInputError(
                f"xs/ys: the spline system is singular to working precision "
                f"(condition number {self.condition_number:.3g}); nodes too close together?"
            )
        ut, vt = self._scaled(xt_f, yt_f)
        m = ut.size
        self.matrix_w = np.empty((m, n))
        self.matrix_dwdx = np.empty((m, n))
        chunk = max(1, _RHS_ENTRIES // (2 * (n + 3)))
        for i0 in range(0, m, chunk):
            sl = slice(i0, min(m, i0 + chunk))
            mc = sl.stop - sl.start
            rhs = np.zeros((n + 3, 2 * mc))
            kt = np.empty((mc, n))
            ktx = np.empty((mc, n))
            plate_kernel(u, v, ut[sl], vt[sl], kt, ktx)
            rhs[:n, :mc] = kt.T
            rhs[n, :mc] = 1.0
            rhs[n + 1, :mc] = ut[sl]
            rhs[n + 2, :mc] = vt[sl]
            rhs[:n, mc:] = ktx.T
            rhs[n + 1, mc:] = 1.0
            # A is symmetric, so rows of B A^-1 are columns of A^-1 B^T
            sol = lu_solve((lu, piv), rhs, overwrite_b=True, check_finite=False)
            self.matrix_w[sl] = sol[:n, :mc].T
            self.matrix_dwdx[sl] = sol[:n, mc:].T / self.scale

    def _scaled(self, x, y):
        return (x - self.centre[0]) / self.scale, (y - self.centre[1]) / self.scale

    def __call__(self, ws):
        wv = data_values("ws", ws, self.xs.size, allow_columns=True)
        tail = wv.shape[1:]
        return ((self.matrix_w @ wv).reshape(self.shape + tail),
                (self.matrix_dwdx @ wv).reshape(self.shape + tail))


def infinite_plate_spline(xs, ys, ws, xt, yt, smoothing: float = 0.0):
    """Infinite plate spline of node values ``ws`` (shape (n,) or (n, k)) at targets.

    Returns ``(w, dw_dx)`` shaped like ``xt`` (plus k).  See :class:`InfinitePlateSpline`.
    """
    return InfinitePlateSpline(xs, ys, xt, yt, smoothing)(ws)
