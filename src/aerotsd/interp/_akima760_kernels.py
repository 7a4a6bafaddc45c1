"""Numba kernel of Akima's TOMS 760 derivative estimation (akima.md section 2.3(a)).

Shapes: extended grid data ``ze[n0x, n0y]`` (``ze[i, j] = z(x_i, y_j)``, supplemented to at least
4 points per axis); per axis and real node ``i``: stencil indices ``idx[n, 4, 3]`` into the
extended axis (-1 when the stencil is unusable), offsets ``off[n, 4, 3] = x_k - x_i`` and
derivative weights ``g[n, 4, 3] = c_k / x_k`` of the Lagrange cubic (primary estimate
``sum_k g_k (z_k - z_i)``) and the stencil's fixed line-fit geometry ``fit[n, 4, 7]`` (see
:data:`FIT_FIELDS`); outputs ``zx, zy, zxy[nx, ny]``.
The NumPy twin is :func:`aerotsd.interp.reference.rg_pdrv`.

Akima's estimate is a weighted mean of primary estimates that are linear in the data, with
weights 1/(VOLF DISF) that are not. ``rg_pdrv`` stores the normalised weights of each listed node
(``wts[m, :]``: 4 for zx, 4 for zy, 16 for zxy, in the order of the usable stencils, see
:data:`W_ZX`); ``rg_pdrv_reuse`` applies stored weights to new data (primary estimates only: a
linear map, about a quarter of the time).

``error_model="numpy"`` throughout: divisions do not test for zero (the inputs are validated and
every divisor is non-degenerate geometry), which lets LLVM optimise the loops (2-3x on 760).
"""

from __future__ import annotations

import numba
import numpy as np

# VOLF <= EPSLN_RTOL * sum(z^2) over the stencil: data on a line to rounding, "infinite weight".
EPSLN_RTOL = 1e-12
# LLVM may contract, reassociate and use reciprocals (round-off only); NaN and inf semantics kept
_FAST = {"contract", "reassoc", "arcp", "nsz"}
# fit[n, s, :]: slope weights (x_k - xm) / Sxx of the least-squares line through the node
# (offset 0) and the stencil's three points (k = 1..3), the mean offset xm, sum x_k, sum x_k^2
# and its inverse
FIT_FIELDS = ("c1", "c2", "c3", "xm", "s1", "s2", "1/s2")
# columns of the stored weights: zx in W_ZX:W_ZX+4, zy in W_ZY:W_ZY+4, zxy in W_ZXY:W_ZXY+16
W_ZX, W_ZY, W_ZXY, N_W = 0, 4, 8, 24
# Nodes are processed in this many blocks (per-block scratch arrays; enough blocks to balance).
_BLOCKS = 256


@numba.njit(cache=True, error_model="numpy", fastmath=_FAST)
def _combine(pe, volf, wd, eps, cnt, wts, m, base):
    """Akima's weighted mean: weights 1/(VOLF DISF); estimates with VOLF <= EPSLN have infinite
    weight, and then the result is the plain mean of those alone. The normalised weights go to
    ``wts[m, base:base + cnt]``."""
    ninf = 0
    sw = 0.0
    for k in range(cnt):
        if volf[k] <= eps[k]:
            ninf += 1
        elif ninf == 0:
            sw += 1.0 / (volf[k] * wd[k])
    out = 0.0
    for k in range(cnt):
        if ninf > 0:
            w = 1.0 / ninf if volf[k] <= eps[k] else 0.0
        else:
            w = 1.0 / (volf[k] * wd[k] * sw)
        wts[m, base + k] = w
        out += w * pe[k]
    return out


@numba.njit(cache=True, error_model="numpy", fastmath=_FAST)
def _first(d1, d2, d3, z00, z1, z2, z3, i, s, off, g, fit, pe, volf, wd, eps, cnt):
    """Append the primary estimate of 1-D stencil ``s`` of node ``i`` (values z1..z3, their
    differences d_k = z_k - z00 from the node's value); return the stencil's least-squares line
    (a - z00, b) through the node and the three points, from its fixed geometry ``fit``."""
    pe[cnt] = g[i, s, 0] * d1 + g[i, s, 1] * d2 + g[i, s, 2] * d3
    b = fit[i, s, 0] * d1 + fit[i, s, 1] * d2 + fit[i, s, 2] * d3
    a = 0.25 * (d1 + d2 + d3) - b * fit[i, s, 3]
    r1 = d1 - a - b * off[i, s, 0]
    r2 = d2 - a - b * off[i, s, 1]
    r3 = d3 - a - b * off[i, s, 2]
    volf[cnt] = a * a + r1 * r1 + r2 * r2 + r3 * r3
    wd[cnt] = fit[i, s, 5]
    eps[cnt] = EPSLN_RTOL * (z00 * z00 + z1 * z1 + z2 * z2 + z3 * z3)
    return a, b


@numba.njit(parallel=True, cache=True, error_model="numpy", fastmath=_FAST)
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


@numba.njit(parallel=True, cache=True, error_model="numpy", fastmath=_FAST)
def rg_pdrv(ze, nx, ny, nodes, xidx, xoff, xg, xfit, yidx, yoff, yg, yfit, zx, zy, zxy, sums, wts):
    """Estimates ``zx, zy, zxy[nx, ny]`` at the real grid nodes listed in ``nodes[m]`` (flat
    C-order indices i ny + j; other entries of the outputs are not written), akima.md 2.3(a),
    RGPD3P. A node's estimates depend only on the data, not on which other nodes are listed.

    Every fit works on differences from the node value z00 (the residuals do not change). For
    zxy each of the 16 (x-stencil, y-stencil) combinations needs sums over its 3 x 3 inner
    points. They are assembled from the column-stencil sums of each row (computed once per
    call, relative to the row's value at the node's column) shifted to z00, so that all sums
    are of local differences and the expanded residual keeps its accuracy. Scalars only in the
    node loop: an array view there costs an atomic reference count that the threads contend for.
    ``sums[n0x, ny, 4, 4]`` is scratch (kept by the caller: a fresh one each call costs page faults);
    ``wts[m, N_W]`` receives each node's normalised weights.
    """
    _column_stencil_sums(ze, ny, yidx, yoff, yg, sums)
    nn = nodes.size
    nb = min(nn, _BLOCKS)
    for blk in numba.prange(nb):
        pe = np.empty(16)
        volf = np.empty(16)
        wd = np.empty(16)
        eps = np.empty(16)
        er = np.empty((4, 3))   # x-stencil values relative to the node
        ec = np.empty((4, 3))   # y-stencil values relative to the node
        ax = np.empty(4)
        bx = np.empty(4)
        ay = np.empty(4)
        by = np.empty(4)
        rs = np.empty((4, 3))   # per x-stencil: sum e, sum o e, sum e^2 over its row points
        cs = np.empty((4, 3))   # the same per y-stencil over its column points
        for m in range(blk * nn // nb, (blk + 1) * nn // nb):
            node = nodes[m]
            i = node // ny
            j = node - i * ny
            z00 = ze[i, j]
            cnt = 0
            for s in range(4):
                if xidx[i, s, 0] >= 0:
                    z1 = ze[xidx[i, s, 0], j]
                    z2 = ze[xidx[i, s, 1], j]
                    z3 = ze[xidx[i, s, 2], j]
                    er[s, 0] = z1 - z00
                    er[s, 1] = z2 - z00
                    er[s, 2] = z3 - z00
                    ax[s], bx[s] = _first(er[s, 0], er[s, 1], er[s, 2], z00, z1, z2, z3, i, s,
                                          xoff, xg, xfit, pe, volf, wd, eps, cnt)
                    cnt += 1
            zx[i, j] = _combine(pe, volf, wd, eps, cnt, wts, m, W_ZX)
            cnt = 0
            for t in range(4):
                if yidx[j, t, 0] >= 0:
                    z1 = ze[i, yidx[j, t, 0]]
                    z2 = ze[i, yidx[j, t, 1]]
                    z3 = ze[i, yidx[j, t, 2]]
                    ec[t, 0] = z1 - z00
                    ec[t, 1] = z2 - z00
                    ec[t, 2] = z3 - z00
                    ay[t], by[t] = _first(ec[t, 0], ec[t, 1], ec[t, 2], z00, z1, z2, z3, j, t,
                                          yoff, yg, yfit, pe, volf, wd, eps, cnt)
                    cnt += 1
            zy[i, j] = _combine(pe, volf, wd, eps, cnt, wts, m, W_ZY)
            # zxy: the 16 combinations of an x- and a y-stencil (4 x 4 points each). Sums over
            # each stencil's points on the node's row (column) first: (sum e, sum o e, sum e^2)
            for s in range(4):
                if xidx[i, s, 0] >= 0:
                    rs[s, 0] = er[s, 0] + er[s, 1] + er[s, 2]
                    rs[s, 1] = xoff[i, s, 0] * er[s, 0] + xoff[i, s, 1] * er[s, 1] + xoff[i, s, 2] * er[s, 2]
                    rs[s, 2] = er[s, 0] * er[s, 0] + er[s, 1] * er[s, 1] + er[s, 2] * er[s, 2]
            for t in range(4):
                if yidx[j, t, 0] >= 0:
                    cs[t, 0] = ec[t, 0] + ec[t, 1] + ec[t, 2]
                    cs[t, 1] = yoff[j, t, 0] * ec[t, 0] + yoff[j, t, 1] * ec[t, 1] + yoff[j, t, 2] * ec[t, 2]
                    cs[t, 2] = ec[t, 0] * ec[t, 0] + ec[t, 1] * ec[t, 1] + ec[t, 2] * ec[t, 2]
            cnt = 0
            for s in range(4):
                if xidx[i, s, 0] < 0:
                    continue
                x1 = xfit[i, s, 4]
                x2 = xfit[i, s, 5]
                for t in range(4):
                    if yidx[j, t, 0] < 0:
                        continue
                    y1 = yfit[j, t, 4]
                    y2 = yfit[j, t, 5]
                    g0 = sums[i, j, t, 3]   # y-primary estimate at the node itself
                    # column-stencil sums of the 3 inner rows (relative to each row's own value)
                    est = 0.0
                    s0 = 0.0
                    s0o = 0.0
                    s1 = 0.0
                    s1o = 0.0
                    s2 = 0.0
                    s0e = 0.0
                    for p in range(3):
                        ip = xidx[i, s, p]
                        o = xoff[i, s, p]
                        a0 = sums[ip, j, t, 0]
                        a1 = sums[ip, j, t, 1]
                        est += xg[i, s, p] * (sums[ip, j, t, 3] - g0)
                        s0 += a0
                        s0o += o * a0
                        s1 += a1
                        s1o += o * a1
                        s2 += sums[ip, j, t, 2]
                        s0e += er[s, p] * a0
                    # ... shifted to the node value: sums of z, x z, y z, x y z, z^2 (inner 9)
                    sz = s0 + 3.0 * rs[s, 0]
                    sxz = s0o + 3.0 * rs[s, 1]
                    syz = s1 + y1 * rs[s, 0]
                    sxyz = s1o + y1 * rs[s, 1]
                    szz = s2 + 2.0 * s0e + 3.0 * rs[s, 2]
                    # plane from the 1-D line fits, then the least-squares xy coefficient
                    c0 = 0.5 * (ax[s] + ay[t])
                    b10 = bx[s]
                    b01 = by[t]
                    b11 = (sxyz - c0 * x1 * y1 - b10 * x2 * y1 - b01 * x1 * y2) * (xfit[i, s, 6] * yfit[j, t, 6])
                    # squared residuals: the node, its row and column (7 points) ...
                    vf = (c0 * c0 + rs[s, 2] - 2.0 * (c0 * rs[s, 0] + b10 * rs[s, 1])
                          + 3.0 * c0 * c0 + 2.0 * c0 * b10 * x1 + b10 * b10 * x2
                          + cs[t, 2] - 2.0 * (c0 * cs[t, 0] + b01 * cs[t, 1])
                          + 3.0 * c0 * c0 + 2.0 * c0 * b01 * y1 + b01 * b01 * y2)
                    # ... and the 9 inner points: sum (z - c0 - b10 x - b01 y - b11 x y)^2
                    saa = 3.0 * c0 * c0 + 2.0 * c0 * b01 * y1 + b01 * b01 * y2
                    sab = 3.0 * c0 * b10 + (c0 * b11 + b01 * b10) * y1 + b01 * b11 * y2
                    sbb = 3.0 * b10 * b10 + 2.0 * b10 * b11 * y1 + b11 * b11 * y2
                    vin = (szz - 2.0 * (c0 * sz + b10 * sxz + b01 * syz + b11 * sxyz)
                           + 3.0 * saa + 2.0 * x1 * sab + x2 * sbb)
                    pe[cnt] = est
                    volf[cnt] = vf + vin
                    wd[cnt] = x2 * y2
                    # sum of z^2 over the 16 points, from the shifted sums
                    zsum = sz + rs[s, 0] + cs[t, 0]
                    zsq = szz + rs[s, 2] + cs[t, 2]
                    eps[cnt] = EPSLN_RTOL * (zsq + 2.0 * z00 * zsum + 16.0 * z00 * z00)
                    cnt += 1
            zxy[i, j] = _combine(pe, volf, wd, eps, cnt, wts, m, W_ZXY)


@numba.njit(parallel=True, cache=True, error_model="numpy", fastmath=_FAST)
def _column_primary(ze, ny, yidx, yg, sums):
    """``sums[r, j, t, 3]`` of :func:`_column_stencil_sums` alone (the y-primary estimates)."""
    n0x = ze.shape[0]
    for r in numba.prange(n0x):
        for j in range(ny):
            zrj = ze[r, j]
            for t in range(4):
                if yidx[j, t, 0] < 0:
                    continue
                a4 = 0.0
                for q in range(3):
                    a4 += yg[j, t, q] * (ze[r, yidx[j, t, q]] - zrj)
                sums[r, j, t, 3] = a4


@numba.njit(parallel=True, cache=True, error_model="numpy", fastmath=_FAST)
def rg_pdrv_reuse(ze, nx, ny, nodes, xidx, xg, yidx, yg, zx, zy, zxy, sums, wts):
    """The estimates of :func:`rg_pdrv` with its stored weights ``wts[m, N_W]`` (from earlier data)
    applied to the primary estimates of ``ze``: linear in ``ze``; equal to ``rg_pdrv`` when the
    weights came from the same data."""
    _column_primary(ze, ny, yidx, yg, sums)
    nn = nodes.size
    for m in numba.prange(nn):
        node = nodes[m]
        i = node // ny
        j = node - i * ny
        z00 = ze[i, j]
        acc = 0.0
        cnt = 0
        for s in range(4):
            if xidx[i, s, 0] >= 0:
                pe = 0.0
                for p in range(3):
                    pe += xg[i, s, p] * (ze[xidx[i, s, p], j] - z00)
                acc += wts[m, W_ZX + cnt] * pe
                cnt += 1
        zx[i, j] = acc
        acc = 0.0
        cnt = 0
        for t in range(4):
            if yidx[j, t, 0] >= 0:
                acc += wts[m, W_ZY + cnt] * sums[i, j, t, 3]
                cnt += 1
        zy[i, j] = acc
        acc = 0.0
        cnt = 0
        for s in range(4):
            if xidx[i, s, 0] < 0:
                continue
            for t in range(4):
                if yidx[j, t, 0] < 0:
                    continue
                g0 = sums[i, j, t, 3]
                est = 0.0
                for p in range(3):
                    est += xg[i, s, p] * (sums[xidx[i, s, p], j, t, 3] - g0)
                acc += wts[m, W_ZXY + cnt] * est
                cnt += 1
        zxy[i, j] = acc


@numba.njit(parallel=True, cache=True, error_model="numpy", fastmath=_FAST)
def rg_interpolate(ze, nx, ny, nodes, xidx, xoff, xg, xfit, yidx, yoff, yg, yfit,
                   ix, wvx, wdx, iy, wvy, wdy, out, zx, zy, zxy, sums, wts, reuse):
    """TOMS 760 values ``out[m]`` at fixed targets: the estimates at ``nodes`` (:func:`rg_pdrv`,
    or with ``reuse`` :func:`rg_pdrv_reuse` on the weights in ``wts``), then the bicubic Hermite
    form of each target's cell, from its corner indices ``ix, iy[m, 2]`` and 1-D value and
    derivative weights ``wv, wd[m, 2]`` per axis (akima.md 2.3(b)). One kernel: no serial NumPy
    work between the parallel regions. ``zx, zy, zxy[nx, ny]`` (zero outside ``nodes``),
    ``sums`` and ``wts[nodes.size, N_W]`` are the caller's scratch."""
    if reuse:
        rg_pdrv_reuse(ze, nx, ny, nodes, xidx, xg, yidx, yg, zx, zy, zxy, sums, wts)
    else:
        rg_pdrv(ze, nx, ny, nodes, xidx, xoff, xg, xfit, yidx, yoff, yg, yfit, zx, zy, zxy, sums, wts)
    for m in numba.prange(out.size):
        acc = 0.0
        for a in range(2):
            i = ix[m, a]
            for b in range(2):
                j = iy[m, b]
                acc += (wvx[m, a] * (wvy[m, b] * ze[i, j] + wdy[m, b] * zy[i, j])
                        + wdx[m, a] * (wvy[m, b] * zx[i, j] + wdy[m, b] * zxy[i, j]))
        out[m] = acc
