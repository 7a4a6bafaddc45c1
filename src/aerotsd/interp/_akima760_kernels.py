"""Numba kernel of Akima's TOMS 760 derivative estimation (akima.md section 2.3(a)).

Shapes: extended grid data ``ze[n0x, n0y]`` (``ze[i, j] = z(x_i, y_j)``, supplemented to at least
4 points per axis); per axis and real node ``i``: stencil indices ``idx[n, 4, 3]`` into the
extended axis (-1 when the stencil is unusable), offsets ``off[n, 4, 3] = x_k - x_i`` and
Lagrange coefficients ``cof[n, 4, 3]``; outputs ``zx, zy, zxy[nx, ny]``.
The NumPy twin is :func:`aerotsd.interp.reference.rg_pdrv`.
"""

from __future__ import annotations

import numba
import numpy as np

# VOLF <= EPSLN_RTOL * sum(z^2) over the stencil: data on a line to rounding, "infinite weight".
EPSLN_RTOL = 1e-12


@numba.njit(cache=True)
def _line_fit(o1, o2, o3, z0, z1, z2, z3):
    """Least-squares line z = a + b x through (0, z0), (o1, z1), (o2, z2), (o3, z3).

    Returns (a, b, VOLF) with VOLF the sum of squared residuals."""
    xm = 0.25 * (o1 + o2 + o3)
    zm = 0.25 * (z0 + z1 + z2 + z3)
    sxx = xm * xm + (o1 - xm) ** 2 + (o2 - xm) ** 2 + (o3 - xm) ** 2
    sxz = (-xm) * (z0 - zm) + (o1 - xm) * (z1 - zm) + (o2 - xm) * (z2 - zm) + (o3 - xm) * (z3 - zm)
    b = sxz / sxx
    a = zm - b * xm
    r0 = z0 - a
    r1 = z1 - a - b * o1
    r2 = z2 - a - b * o2
    r3 = z3 - a - b * o3
    return a, b, r0 * r0 + r1 * r1 + r2 * r2 + r3 * r3


@numba.njit(cache=True)
def _combine(pe, volf, wd, eps, cnt):
    """Akima's weighted mean: weights 1/(VOLF DISF); estimates with VOLF <= EPSLN have infinite
    weight, and then the result is the plain mean of those alone."""
    ninf = 0
    sinf = 0.0
    sw = 0.0
    swp = 0.0
    for k in range(cnt):
        if volf[k] <= eps[k]:
            ninf += 1
            sinf += pe[k]
        else:
            w = 1.0 / (volf[k] * wd[k])
            sw += w
            swp += w * pe[k]
    if ninf > 0:
        return sinf / ninf
    return swp / sw


@numba.njit(parallel=True, cache=True)
def rg_pdrv(ze, nx, ny, xidx, xoff, xcof, yidx, yoff, ycof, zx, zy, zxy):
    """Estimates ``zx, zy, zxy[nx, ny]`` at the real grid nodes (akima.md 2.3(a), RGPD3P)."""
    for node in numba.prange(nx * ny):
        i = node // ny
        j = node % ny
        z00 = ze[i, j]
        pe = np.empty(16)
        volf = np.empty(16)
        wd = np.empty(16)
        eps = np.empty(16)
        ax = np.zeros(4)
        bx = np.zeros(4)
        ay = np.zeros(4)
        by = np.zeros(4)
        # zx: four stencils along the row
        cnt = 0
        for s in range(4):
            if xidx[i, s, 0] < 0:
                continue
            o = xoff[i, s]
            c = xcof[i, s]
            z1 = ze[xidx[i, s, 0], j]
            z2 = ze[xidx[i, s, 1], j]
            z3 = ze[xidx[i, s, 2], j]
            pe[cnt] = c[0] * (z1 - z00) / o[0] + c[1] * (z2 - z00) / o[1] + c[2] * (z3 - z00) / o[2]
            ax[s], bx[s], volf[cnt] = _line_fit(o[0], o[1], o[2], z00, z1, z2, z3)
            wd[cnt] = o[0] * o[0] + o[1] * o[1] + o[2] * o[2]
            eps[cnt] = EPSLN_RTOL * (z00 * z00 + z1 * z1 + z2 * z2 + z3 * z3)
            cnt += 1
        zx[i, j] = _combine(pe, volf, wd, eps, cnt)
        # zy: four stencils along the column
        cnt = 0
        for t in range(4):
            if yidx[j, t, 0] < 0:
                continue
            o = yoff[j, t]
            c = ycof[j, t]
            z1 = ze[i, yidx[j, t, 0]]
            z2 = ze[i, yidx[j, t, 1]]
            z3 = ze[i, yidx[j, t, 2]]
            pe[cnt] = c[0] * (z1 - z00) / o[0] + c[1] * (z2 - z00) / o[1] + c[2] * (z3 - z00) / o[2]
            ay[t], by[t], volf[cnt] = _line_fit(o[0], o[1], o[2], z00, z1, z2, z3)
            wd[cnt] = o[0] * o[0] + o[1] * o[1] + o[2] * o[2]
            eps[cnt] = EPSLN_RTOL * (z00 * z00 + z1 * z1 + z2 * z2 + z3 * z3)
            cnt += 1
        zy[i, j] = _combine(pe, volf, wd, eps, cnt)
        # zxy: the 16 combinations of an x- and a y-stencil
        cnt = 0
        xs = np.zeros(4)
        ys = np.zeros(4)
        ii = np.empty(4, dtype=np.int64)
        jj = np.empty(4, dtype=np.int64)
        ii[0] = i
        jj[0] = j
        for s in range(4):
            if xidx[i, s, 0] < 0:
                continue
            for t in range(4):
                if yidx[j, t, 0] < 0:
                    continue
                for k in range(3):
                    xs[k + 1] = xoff[i, s, k]
                    ys[k + 1] = yoff[j, t, k]
                    ii[k + 1] = xidx[i, s, k]
                    jj[k + 1] = yidx[j, t, k]
                est = 0.0
                for p in range(1, 4):
                    zp0 = ze[ii[p], j]
                    for q in range(1, 4):
                        dzz = ze[ii[p], jj[q]] - zp0 - ze[i, jj[q]] + z00
                        est += xcof[i, s, p - 1] * ycof[j, t, q - 1] * dzz / (xs[p] * ys[q])
                b00 = 0.5 * (ax[s] + ay[t])
                b10 = bx[s]
                b01 = by[t]
                sx = xs[1] + xs[2] + xs[3]
                sy = ys[1] + ys[2] + ys[3]
                sxx = xs[1] ** 2 + xs[2] ** 2 + xs[3] ** 2
                syy = ys[1] ** 2 + ys[2] ** 2 + ys[3] ** 2
                sxyz = 0.0
                szz = 0.0
                for p in range(4):
                    for q in range(4):
                        zpq = ze[ii[p], jj[q]]
                        sxyz += xs[p] * ys[q] * zpq
                        szz += zpq * zpq
                b11 = (sxyz - b00 * sx * sy - b10 * sxx * sy - b01 * sx * syy) / (sxx * syy)
                v = 0.0
                for p in range(4):
                    for q in range(4):
                        r = (ze[ii[p], jj[q]] - b00 - b10 * xs[p] - b01 * ys[q]
                             - b11 * xs[p] * ys[q])
                        v += r * r
                pe[cnt] = est
                volf[cnt] = v
                wd[cnt] = sxx * syy
                eps[cnt] = EPSLN_RTOL * szz
                cnt += 1
        zxy[i, j] = _combine(pe, volf, wd, eps, cnt)
