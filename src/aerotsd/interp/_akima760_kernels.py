"""Numba kernel of Akima's TOMS 760 derivative estimation (akima.md section 2.3(a)).

Shapes: extended grid data ``ze[n0x, n0y]`` (``ze[i, j] = z(x_i, y_j)``, supplemented to at least
4 points per axis); per axis and real node ``i``: stencil indices ``idx[n, 4, 3]`` into the
extended axis (-1 when the stencil is unusable), offsets ``off[n, 4, 3] = x_k - x_i`` and
derivative weights ``g[n, 4, 3] = c_k / x_k`` of the Lagrange cubic (primary estimate
``sum_k g_k (z_k - z_i)``); outputs ``zx, zy, zxy[nx, ny]``.
The NumPy twin is :func:`aerotsd.interp.reference.rg_pdrv`.

``error_model="numpy"`` throughout: divisions do not test for zero (the inputs are validated and
every divisor is non-degenerate geometry), which lets LLVM optimise the loops (2-3x on 760).
"""

from __future__ import annotations

import numba
import numpy as np

# VOLF <= EPSLN_RTOL * sum(z^2) over the stencil: data on a line to rounding, "infinite weight".
EPSLN_RTOL = 1e-12
# Nodes are processed in this many blocks (per-block scratch arrays; enough blocks to balance).
_BLOCKS = 256


@numba.njit(cache=True, error_model="numpy")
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


@numba.njit(cache=True, error_model="numpy")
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


@numba.njit(cache=True, error_model="numpy")
def _first(zl, z00, off, g, pe, volf, wd, eps, cnt):
    """Append the primary estimate of one 1-D stencil (values ``zl[3]``); store its line fit."""
    pe[cnt] = g[0] * (zl[0] - z00) + g[1] * (zl[1] - z00) + g[2] * (zl[2] - z00)
    aa, bb, vf = _line_fit(off[0], off[1], off[2], z00, zl[0], zl[1], zl[2])
    volf[cnt] = vf
    wd[cnt] = off[0] * off[0] + off[1] * off[1] + off[2] * off[2]
    eps[cnt] = EPSLN_RTOL * (z00 * z00 + zl[0] * zl[0] + zl[1] * zl[1] + zl[2] * zl[2])
    return aa, bb


@numba.njit(parallel=True, cache=True, error_model="numpy")
def _column_stencil_sums(ze, ny, yidx, yoff, yg, sums):
    """``sums[r, j, t, :]`` over the 3 points q of y-stencil t at (row r, column j), relative to
    that row's own value d_q = z[r, j_q] - z[r, j]: (sum d, sum y_q d, sum d^2, sum g_q d).
    The last is the y-primary estimate of stencil t at (r, j)."""
    n0x = ze.shape[0]
    for r in numba.prange(n0x):
        for j in range(ny):
            zrj = ze[r, j]
            for t in range(4):
                if yidx[j, t, 0] < 0:
                    continue
                a1 = 0.0
                a2 = 0.0
                a3 = 0.0
                a4 = 0.0
                for q in range(3):
                    d = ze[r, yidx[j, t, q]] - zrj
                    a1 += d
                    a2 += yoff[j, t, q] * d
                    a3 += d * d
                    a4 += yg[j, t, q] * d
                sums[r, j, t, 0] = a1
                sums[r, j, t, 1] = a2
                sums[r, j, t, 2] = a3
                sums[r, j, t, 3] = a4


@numba.njit(parallel=True, cache=True, error_model="numpy")
def rg_pdrv(ze, nx, ny, nodes, xidx, xoff, xg, yidx, yoff, yg, zx, zy, zxy):
    """Estimates ``zx, zy, zxy[nx, ny]`` at the real grid nodes listed in ``nodes[m]`` (flat
    C-order indices i ny + j; other entries of the outputs are not written), akima.md 2.3(a),
    RGPD3P. A node's estimates depend only on the data, not on which other nodes are listed.

    For zxy each of the 16 (x-stencil, y-stencil) combinations needs sums over its 3 x 3 inner
    points.  They are assembled from the column-stencil sums of each row (computed once per
    call, relative to the row's value at the node's column) shifted to the node value z00, so
    that all sums are of local differences and the expanded residual keeps its accuracy.
    """
    sums = np.empty((ze.shape[0], ny, 4, 4))
    _column_stencil_sums(ze, ny, yidx, yoff, yg, sums)
    nn = nodes.size
    nb = min(nn, _BLOCKS)
    for blk in numba.prange(nb):
        pe = np.empty(16)
        volf = np.empty(16)
        wd = np.empty(16)
        eps = np.empty(16)
        zr = np.empty((4, 3))   # row values of the x-stencils
        zc = np.empty((4, 3))   # column values of the y-stencils
        ax = np.empty(4)
        bx = np.empty(4)
        ay = np.empty(4)
        by = np.empty(4)
        for m in range(blk * nn // nb, (blk + 1) * nn // nb):
            node = nodes[m]
            i = node // ny
            j = node - i * ny
            z00 = ze[i, j]
            cnt = 0
            for s in range(4):
                if xidx[i, s, 0] >= 0:
                    for k in range(3):
                        zr[s, k] = ze[xidx[i, s, k], j]
                    ax[s], bx[s] = _first(zr[s], z00, xoff[i, s], xg[i, s], pe, volf, wd, eps, cnt)
                    cnt += 1
            zx[i, j] = _combine(pe, volf, wd, eps, cnt)
            cnt = 0
            for t in range(4):
                if yidx[j, t, 0] >= 0:
                    for k in range(3):
                        zc[t, k] = ze[i, yidx[j, t, k]]
                    ay[t], by[t] = _first(zc[t], z00, yoff[j, t], yg[j, t], pe, volf, wd, eps, cnt)
                    cnt += 1
            zy[i, j] = _combine(pe, volf, wd, eps, cnt)
            # zxy: the 16 combinations of an x- and a y-stencil (4 x 4 points each)
            cnt = 0
            for s in range(4):
                if xidx[i, s, 0] < 0:
                    continue
                xo = xoff[i, s]
                gx = xg[i, s]
                x1 = xo[0] + xo[1] + xo[2]
                x2 = xo[0] * xo[0] + xo[1] * xo[1] + xo[2] * xo[2]
                for t in range(4):
                    if yidx[j, t, 0] < 0:
                        continue
                    yo = yoff[j, t]
                    y1 = yo[0] + yo[1] + yo[2]
                    y2 = yo[0] * yo[0] + yo[1] * yo[1] + yo[2] * yo[2]
                    g0 = sums[i, j, t, 3]   # y-primary estimate at the node itself
                    est = 0.0
                    sz = 0.0
                    sxz = 0.0
                    syz = 0.0
                    sxyz = 0.0
                    szz = 0.0
                    for p in range(3):
                        ip = xidx[i, s, p]
                        e = zr[s, p] - z00           # row value relative to the node
                        c1 = sums[ip, j, t, 0] + 3.0 * e
                        c2 = sums[ip, j, t, 1] + y1 * e
                        est += gx[p] * (sums[ip, j, t, 3] - g0)
                        sz += c1
                        sxz += xo[p] * c1
                        syz += c2
                        sxyz += xo[p] * c2
                        szz += sums[ip, j, t, 2] + e * (2.0 * sums[ip, j, t, 0] + 3.0 * e)
                    # plane from the 1-D line fits, then the least-squares xy coefficient
                    c0 = 0.5 * (ax[s] + ay[t]) - z00
                    b10 = bx[s]
                    b01 = by[t]
                    b11 = (sxyz - c0 * x1 * y1 - b10 * x2 * y1 - b01 * x1 * y2) / (x2 * y2)
                    # residuals: the 7 points on the node's row and column directly ...
                    vf = c0 * c0
                    zsum = sz
                    zsq = szz
                    for p in range(3):
                        e = zr[s, p] - z00
                        rr = e - c0 - b10 * xo[p]
                        vf += rr * rr
                        zsum += e
                        zsq += e * e
                        e = zc[t, p] - z00
                        rr = e - c0 - b01 * yo[p]
                        vf += rr * rr
                        zsum += e
                        zsq += e * e
                    # ... and the 9 inner points from their sums
                    vin = szz - 2.0 * (c0 * sz + b10 * sxz + b01 * syz + b11 * sxyz)
                    for q in range(3):
                        al = c0 + b01 * yo[q]
                        be = b10 + b11 * yo[q]
                        vin += 3.0 * al * al + 2.0 * al * be * x1 + be * be * x2
                    pe[cnt] = est
                    volf[cnt] = vf + vin
                    wd[cnt] = x2 * y2
                    # sum of z^2 over the 16 points, from the shifted sums
                    eps[cnt] = EPSLN_RTOL * (zsq + 2.0 * z00 * zsum + 16.0 * z00 * z00)
                    cnt += 1
            zxy[i, j] = _combine(pe, volf, wd, eps, cnt)
