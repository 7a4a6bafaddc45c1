"""Akima's rectangular-grid surface fitting with bicubic accuracy (ACM TOMS 760, Akima 1996).

Implemented from the mathematics (akima.md section 2.3 and Akima 1996), not from the Fortran:

1. at every grid node, zx (zy) is the weighted mean of four primary estimates, each the slope at
   the node of the Lagrange cubic through the node and three others of its row (column); weights
   1/(VOLF DISF) with VOLF the residual of a least-squares line and DISF the squared spread;
   zxy likewise from the 16 tensor combinations of an x- and a y-stencil;
2. in each grid cell the bicubic Hermite patch of z, zx, zy, zxy at its corners;
3. outside the grid: cubic along the grid direction and linear across it, or the bilinear Taylor
   form beyond a corner.

Because the weights depend on z, the method is not one matrix (akima.md section 2.5), but all of
the geometry is fixed: :class:`Akima760Operator` precomputes the stencils, the Lagrange
coefficients and the per-target Hermite weights (a sparse matrix on z, zx, zy, zxy), and each
call only estimates the derivatives (one numba kernel), at the nodes the targets' cells use,
and applies that matrix.

Grids with fewer than four lines in a direction are supplemented with virtual lines at the same
spacing as the last interval, their values from the polynomial through the real ones
(akima.md 2.3(a), "supplementing small grids").
"""

from __future__ import annotations

import numpy as np
import scipy.sparse as sp

from ._akima760_kernels import N_W, rg_interpolate, rg_pdrv
from .validation import (
    InterpolationInputError,
    as_vector,
    check_finite,
    kernel_ready,
    target_points,
)

__all__ = ["akima760", "Akima760Operator", "GridAxis"]

# Index offsets of the four primary-estimate stencils (akima.md 2.3(a)).
STENCILS = np.array([[-3, -2, -1], [-2, -1, 1], [-1, 1, 2], [1, 2, 3]], dtype=np.int64)


class GridAxis:
    """Geometry of one axis of the grid: stencils, supplementing and target Hermite weights.

    Attributes: ``coords[n]`` (strictly increasing); ``ext[n0]`` with n0 = max(4, n) including
    the virtual lines; ``supplement[n0 - n, n]`` Lagrange weights of the virtual values;
    ``idx, off, g[n, 4, 3]`` stencil indices (into ``ext``; -1 when unusable), offsets and
    derivative weights of the Lagrange cubic (akima.md 2.3(a)); ``fit[n, 4, 7]`` the stencils'
    line-fit geometry (``_akima760_kernels.FIT_FIELDS``).
    """

    def __init__(self, name: str, coords):
        c = as_vector(name, coords, min_size=2)
        steps = np.diff(c)
        if np.any(steps <= 0.0):
            k = int(np.argmax(steps <= 0.0))
            raise InterpolationInputError(
                f"{name}: must be strictly increasing; {name}[{k + 1}] = {float(c[k + 1])!r} "
                f"is not greater than {name}[{k}] = {float(c[k])!r}"
            )
        self.name = name
        self.coords = c
        n = c.size
        n0 = max(4, n)
        h = c[-1] - c[-2]
        ext = np.concatenate((c, c[-1] + h * np.arange(1, n0 - n + 1)))
        self.ext = ext
        # value at a virtual line = polynomial of degree n-1 through the n real values
        sup = np.ones((n0 - n, n))
        for k in range(n):
            for m in range(n):
                if m != k:
                    sup[:, k] *= (ext[n:] - c[m]) / (c[k] - c[m])
        self.supplement = sup

        i = np.arange(n)[:, None, None]
        idx = i + STENCILS[None, :, :]
        ok = np.all((idx >= 0) & (idx < n0), axis=2)
        idx = np.where(ok[:, :, None], idx, -1)
        # unusable stencils get harmless dummy offsets (1, 2, 3); their coefficients are zeroed
        off = np.where(ok[:, :, None], ext[np.clip(idx, 0, n0 - 1)] - c[:, None, None],
                       np.array([1.0, 2.0, 3.0]))
        o1, o2, o3 = off[..., 0], off[..., 1], off[..., 2]
        cof = np.stack((o2 * o3 / ((o1 - o2) * (o1 - o3)),
                        o3 * o1 / ((o2 - o3) * (o2 - o1)),
                        o1 * o2 / ((o3 - o1) * (o3 - o2))), axis=-1)
        self.idx = np.ascontiguousarray(idx)
        self.off = np.ascontiguousarray(off)
        # primary estimate sum_k g_k (z_k - z_i): g_k = c_k / x_k
        self.g = np.ascontiguousarray(np.where(ok[:, :, None], cof / off, 0.0))
        # the stencil's least-squares line through (0, o1, o2, o3): fixed geometry (FIT_FIELDS)
        xm = 0.25 * (o1 + o2 + o3)
        sxx = xm * xm + (o1 - xm) ** 2 + (o2 - xm) ** 2 + (o3 - xm) ** 2
        s2 = o1 * o1 + o2 * o2 + o3 * o3
        self.fit = np.ascontiguousarray(np.stack(
            ((o1 - xm) / sxx, (o2 - xm) / sxx, (o3 - xm) / sxx, xm, o1 + o2 + o3, s2, 1.0 / s2),
            axis=-1))

    @property
    def size(self) -> int:
        return self.coords.size

    def hermite_weights(self, t: np.ndarray):
        """1-D weights of targets ``t[m]``: nodes ``node[m, 2]``, weights on the value ``wv[m, 2]``
        and on the derivative ``wd[m, 2]`` along this axis.

        Inside ``[coords[0], coords[-1]]``: the cubic Hermite basis of the cell.  Outside: the
        boundary node alone, value weight 1 and derivative weight ``t - coords[end]`` (linear).
        """
        c = self.coords
        n = c.size
        cell = np.clip(np.searchsorted(c, t, side="right") - 1, 0, n - 2)
        h = c[cell + 1] - c[cell]
        u = (t - c[cell]) / h
        u2 = u * u
        u3 = u2 * u
        node = np.column_stack((cell, cell + 1))
        wv = np.column_stack((1.0 - 3.0 * u2 + 2.0 * u3, 3.0 * u2 - 2.0 * u3))
        wd = np.column_stack((h * (u - 2.0 * u2 + u3), h * (u3 - u2)))
        for side, end in ((t < c[0], 0), (t > c[-1], n - 1)):
            node[side] = end
            wv[side] = (1.0, 0.0)
            wd[side, 0] = t[side] - c[end]
            wd[side, 1] = 0.0
        return node, wv, wd


class Akima760Operator:
    """TOMS 760 for a fixed grid and fixed targets.

    ``Akima760Operator(xd, yd, xi, yi)``: grid lines ``xd[nx]``, ``yd[ny]`` (strictly increasing,
    at least 2 each); targets ``xi, yi`` of any equal shape.  ``op(zd)`` with
    ``zd[nx, ny] = z(xd[i], yd[j])`` returns the values shaped like ``xi``.  ``evaluation`` is the
    sparse (m, 4 nx ny) matrix acting on the stacked, C-ordered (z, zx, zy, zxy).

    ``op(zd, reuse=True)`` keeps the data-dependent weights of Akima's derivative estimates from
    the last call without ``reuse`` (akima.md 2.3(a): each estimate is a weighted mean of primary
    estimates, weights 1/(VOLF DISF) computed from the data) and applies them to the primary
    estimates of ``zd``: a linear map of ``zd``, the same values as ``op(zd)`` when ``zd`` is the
    data the weights came from, and about a quarter of the time.
    """

    def __init__(self, xd, yd, xi, yi):
        self.x_axis = GridAxis("xd", xd)
        self.y_axis = GridAxis("yd", yd)
        self.xt, self.yt, self.shape = target_points("xi", "yi", xi, yi)
        nx, ny = self.x_axis.size, self.y_axis.size
        m = self.xt.size
        ndx, wvx, wdx = self.x_axis.hermite_weights(self.xt)
        ndy, wvy, wdy = self.y_axis.hermite_weights(self.yt)
        self._hermite = tuple(np.ascontiguousarray(a) for a in (ndx.astype(np.int64), wvx, wdx,
                                                                 ndy.astype(np.int64), wvy, wdy))
        nodes = (ndx[:, :, None] * ny + ndy[:, None, :]).reshape(m, 4)
        nn = nx * ny
        blocks = [
            (wvx[:, :, None] * wvy[:, None, :], 0),   # z
            (wdx[:, :, None] * wvy[:, None, :], 1),   # zx
            (wvx[:, :, None] * wdy[:, None, :], 2),   # zy
            (wdx[:, :, None] * wdy[:, None, :], 3),   # zxy
        ]
        vals = np.concatenate([b.reshape(m, 4) for b, _ in blocks], axis=1)
        cols = np.concatenate([nodes + f * nn for _, f in blocks], axis=1)
        rows = np.repeat(np.arange(m), 16)
        self.evaluation = sp.csr_matrix((vals.ravel(), (rows, cols.ravel())), shape=(m, 4 * nn))
        self.evaluation.sum_duplicates()
        self.evaluation.eliminate_zeros()
        # nodes whose derivatives some target uses (corners of the targets' cells): a call
        # estimates only these; the others have no entry in ``evaluation``
        self.used = np.unique(self.evaluation.indices[self.evaluation.indices >= nn] % nn).astype(np.int64)
        self._all = np.arange(nn, dtype=np.int64)
        # scratch of the compiled call: estimates (zero at unused nodes) and column-stencil sums
        self._scratch = (np.zeros((nx, ny)), np.zeros((nx, ny)), np.zeros((nx, ny)),
                         np.empty((max(4, nx), ny, 4, 4)), np.zeros((self.used.size, N_W)))
        self.weights_set = False     # a call without reuse has stored the weights

    @property
    def grid_shape(self) -> tuple[int, int]:
        return self.x_axis.size, self.y_axis.size

    def _check_zd(self, zd) -> np.ndarray:
        try:
            z = np.asarray(zd, dtype=np.float64)
        except (TypeError, ValueError) as exc:
            raise InterpolationInputError(f"zd: must be an array of real numbers ({exc})") from None
        if z.shape != self.grid_shape:
            raise InterpolationInputError(
                f"zd: must have shape (len(xd), len(yd)) = {self.grid_shape} with "
                f"zd[i, j] = z(xd[i], yd[j]); got {z.shape}"
            )
        check_finite("zd", z)
        return kernel_ready(z)

    def _extended(self, z: np.ndarray) -> np.ndarray:
        """Data on the grid supplemented to at least 4 lines per direction (akima.md 2.3(a))."""
        ax, ay = self.x_axis, self.y_axis
        if ax.supplement.shape[0]:
            z = np.vstack((z, ax.supplement @ z))
        if ay.supplement.shape[0]:
            z = np.hstack((z, z @ ay.supplement.T))
        return kernel_ready(z)

    def derivatives(self, zd) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Akima's estimates ``(zx, zy, zxy)``, each of shape (nx, ny), at the grid nodes."""
        z = self._check_zd(zd)
        return self._derivatives(z, self._all)

    def _derivatives(self, z, nodes):
        """Estimates at the flat node indices ``nodes`` (zero elsewhere)."""
        nx, ny = self.grid_shape
        ze = self._extended(z)
        zx = np.zeros((nx, ny))
        zy = np.zeros((nx, ny))
        zxy = np.zeros((nx, ny))
        ax, ay = self.x_axis, self.y_axis
        rg_pdrv(ze, nx, ny, nodes, ax.idx, ax.off, ax.g, ax.fit, ay.idx, ay.off, ay.g, ay.fit, zx, zy, zxy,
                self._scratch[3], np.empty((nodes.size, N_W)))
        return zx, zy, zxy

    def __call__(self, zd, reuse: bool = False) -> np.ndarray:
        """Values at the targets; the same as ``evaluation`` applied to the stacked (z, zx, zy,
        zxy), in one compiled kernel. ``reuse``: with the weights of the last call without it
        (the first call computes them in any case)."""
        z = self._check_zd(zd)
        nx, ny = self.grid_shape
        ax, ay = self.x_axis, self.y_axis
        out = np.empty(self.xt.size)
        reuse = bool(reuse and self.weights_set)
        rg_interpolate(self._extended(z), nx, ny, self.used, ax.idx, ax.off, ax.g, ax.fit,
                       ay.idx, ay.off, ay.g, ay.fit, *self._hermite, out, *self._scratch, reuse)
        self.weights_set = True
        return out.reshape(self.shape)


def akima760(xd, yd, zd, xi, yi) -> np.ndarray:
    """Akima (1996) bicubic-accuracy interpolation of rectangular-grid data at target points.

    Parameters
    ----------
    xd : array_like, shape (nx,), strictly increasing, nx >= 2
    yd : array_like, shape (ny,), strictly increasing, ny >= 2
    zd : array_like, shape (nx, ny), ``zd[i, j] = z(xd[i], yd[j])``
    xi, yi : array_like, any equal shape
        Targets; outside the grid the surface is extrapolated (Akima 1996).

    Returns
    -------
    ndarray, shape of ``xi``
    """
    return Akima760Operator(xd, yd, xi, yi)(zd)
