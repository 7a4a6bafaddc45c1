"""Numba kernels of Akima's TOMS 526 method (akima.md section 2.1).

Shapes: sources ``x[n], y[n], z[n]``; neighbour lists ``nbr[n, ncp]``; derivative data
``d[n, 5]`` holding (zx, zy, zxx, zxy, zyy); targets ``xt[m], yt[m]`` with regions ``kind[m]``,
``index[m]`` (see :mod:`aerotsd.interp.triangulation`); evaluation weights ``vert[m, 3]``
(source indices, -1 unused) and ``w[m, 3, 6]`` on (z, zx, zy, zxx, zxy, zyy) at those sources.
NumPy twins are in :mod:`aerotsd.interp.reference`.

``error_model="numpy"`` throughout: divisions do not test for zero (the inputs are validated and
every divisor is non-degenerate geometry), which lets LLVM optimise the loops (2-3x on 760).
"""

from __future__ import annotations

import numba
import numpy as np

from ._tri_kernels import INSIDE, RECTANGLE

# |n_z| <= PAIR_RTOL * |a||b| counts as n_z = 0 (pair skipped, akima.md 2.1(c)): the sine of the
# angle between the two neighbour directions is below rounding of the coordinates.
PAIR_RTOL = 1e-10


# --------------------------------------------------------------------------------------------
# Neighbour selection (IDCLDP, akima.md 2.1(b))
# --------------------------------------------------------------------------------------------
@numba.njit(parallel=True, cache=True, error_model="numpy")
def select_neighbours(cand, d2, ncp, rtol, out):
    """Pick ``ncp`` nearest of the candidates ``cand[n, k]`` (distances ``d2[n, k]``).

    Candidates of a row are scanned in increasing index; the current farthest member (latest index
    among equal distances) is replaced only by a candidate nearer by more than ``rtol`` (relative),
    so that ties -- equal to within rounding -- keep the earlier point, as in Akima's IDCLDP.
    The result ``out[n, ncp]`` is sorted by distance, then index.  ``cand`` rows must be sorted by
    index and must not contain the point itself.
    """
    n, k = cand.shape
    for i in numba.prange(n):
        mem = np.empty(ncp, dtype=np.int64)
        md = np.empty(ncp, dtype=np.float64)
        cnt = 0
        for q in range(k):
            j = cand[i, q]
            if j < 0:
                continue
            dj = d2[i, q]
            if cnt < ncp:
                mem[cnt] = j
                md[cnt] = dj
                cnt += 1
                continue
            far = 0
            for r in range(1, ncp):
                if md[r] > md[far] or (md[r] == md[far] and mem[r] > mem[far]):
                    far = r
            if dj < md[far] * (1.0 - rtol):
                mem[far] = j
                md[far] = dj
        # insertion sort by (distance, index)
        for a in range(1, ncp):
            jm = mem[a]
            dm = md[a]
            b = a - 1
            while b >= 0 and (md[b] > dm or (md[b] == dm and mem[b] > jm)):
                mem[b + 1] = mem[b]
                md[b + 1] = md[b]
                b -= 1
            mem[b + 1] = jm
            md[b + 1] = dm
        for a in range(ncp):
            out[i, a] = mem[a]


# --------------------------------------------------------------------------------------------
# Partial derivatives by the vector-product formula (IDPDRV, akima.md 2.1(c))
# --------------------------------------------------------------------------------------------
@numba.njit(parallel=True, cache=True, error_model="numpy")
def pdrv_coefficients(x, y, nbr, cx, cy):
    """Coefficients of zx and zy as linear functions of z, ``cx, cy[n, ncp + 1]``.

    ``zx[i] = cx[i, 0] z[i] + sum_p cx[i, p + 1] z[nbr[i, p]]`` (same for zy).  From
    N = sum over pairs of sign(n_z) (a x b) with a = P_p - P_i, b = P_q - P_i (3-D, third component
    z - z_i): zx = -N_x/N_z, zy = -N_y/N_z.
    """
    n, ncp = nbr.shape
    for i in numba.prange(n):
        nzs = 0.0
        for c in range(ncp + 1):
            cx[i, c] = 0.0
            cy[i, c] = 0.0
        for p in range(ncp):
            ax = x[nbr[i, p]] - x[i]
            ay = y[nbr[i, p]] - y[i]
            for q in range(p + 1, ncp):
                bx = x[nbr[i, q]] - x[i]
                by = y[nbr[i, q]] - y[i]
                nz = ax * by - ay * bx
                if abs(nz) <= PAIR_RTOL * np.sqrt((ax * ax + ay * ay) * (bx * bx + by * by)):
                    continue
                s = 1.0 if nz > 0.0 else -1.0
                nzs += s * nz
                # N_x += s (ay dz_q - dz_p by);  N_y += s (dz_p bx - ax dz_q)
                cx[i, q + 1] -= s * ay
                cx[i, p + 1] += s * by
                cy[i, p + 1] -= s * bx
                cy[i, q + 1] += s * ax
        tx = 0.0
        ty = 0.0
        for c in range(1, ncp + 1):
            cx[i, c] /= nzs
            cy[i, c] /= nzs
            tx += cx[i, c]
            ty += cy[i, c]
        cx[i, 0] = -tx
        cy[i, 0] = -ty


@numba.njit(cache=True, error_model="numpy")
def _normal_sum(x, y, f, nbr, i):
    """(N_x, N_y, N_z) for field f at point i: sum of upward a x b over neighbour pairs."""
    ncp = nbr.shape[1]
    sx = 0.0
    sy = 0.0
    sz = 0.0
    for p in range(ncp):
        jp = nbr[i, p]
        a1 = x[jp] - x[i]
        a2 = y[jp] - y[i]
        a3 = f[jp] - f[i]
        for q in range(p + 1, ncp):
            jq = nbr[i, q]
            b1 = x[jq] - x[i]
            b2 = y[jq] - y[i]
            b3 = f[jq] - f[i]
            n1 = a2 * b3 - a3 * b2
            n2 = a3 * b1 - a1 * b3
            n3 = a1 * b2 - a2 * b1
            if abs(n3) <= PAIR_RTOL * np.sqrt((a1 * a1 + a2 * a2) * (b1 * b1 + b2 * b2)):
                continue
            if n3 < 0.0:
                n1, n2, n3 = -n1, -n2, -n3
            sx += n1
            sy += n2
            sz += n3
    return sx, sy, sz


@numba.njit(parallel=True, cache=True, error_model="numpy")
def pdrv_direct(x, y, z, nbr, d):
    """Derivative estimates ``d[n, 5] = (zx, zy, zxx, zxy, zyy)`` computed from z directly.

    First derivatives from the normal sums of z; second derivatives from the normal sums of the
    zx and zy fields; zxy is the mean of d(zx)/dy and d(zy)/dx (akima.md 2.1(c)).
    """
    n = x.shape[0]
    for i in numba.prange(n):
        sx, sy, sz = _normal_sum(x, y, z, nbr, i)
        d[i, 0] = -sx / sz
        d[i, 1] = -sy / sz
    zx = d[:, 0].copy()
    zy = d[:, 1].copy()
    for i in numba.prange(n):
        ax, ay, az = _normal_sum(x, y, zx, nbr, i)
        bx, by, bz = _normal_sum(x, y, zy, nbr, i)
        d[i, 2] = -ax / az
        d[i, 3] = -(ay + bx) / (2.0 * az)
        d[i, 4] = -by / bz


# --------------------------------------------------------------------------------------------
# The quintic on a triangle (IDPTIP, akima.md 2.1(d)) and the extrapolation (2.1(e))
# --------------------------------------------------------------------------------------------
@numba.njit(cache=True, error_model="numpy")
def _quintic_coefficients(g, loc, p):
    """Coefficients ``p[6, 6]`` (p[j, k] of u^j v^k) from local data ``loc[3, 6]``.

    ``loc[k] = (z, zu, zv, zuu, zuv, zvv)`` at vertex k; ``g = (|u|^2, |v|^2, u.v)`` of the edge
    vectors u = P2 - P1, v = P3 - P1.  Steps 1-5 of akima.md 2.1(d).
    """
    uu, vv, uv = g[0], g[1], g[2]
    p[:, :] = 0.0
    # 1. Taylor data at P1
    p[0, 0] = loc[0, 0]
    p[1, 0] = loc[0, 1]
    p[0, 1] = loc[0, 2]
    p[2, 0] = 0.5 * loc[0, 3]
    p[1, 1] = loc[0, 4]
    p[0, 2] = 0.5 * loc[0, 5]
    # 2. quintic Hermite along v = 0 (to P2) and u = 0 (to P3)
    h1 = loc[1, 0] - p[0, 0] - p[1, 0] - p[2, 0]
    h2 = loc[1, 1] - p[1, 0] - loc[0, 3]
    h3 = loc[1, 3] - loc[0, 3]
    p[3, 0] = 10.0 * h1 - 4.0 * h2 + 0.5 * h3
    p[4, 0] = -15.0 * h1 + 7.0 * h2 - h3
    p[5, 0] = 6.0 * h1 - 3.0 * h2 + 0.5 * h3
    h1 = loc[2, 0] - p[0, 0] - p[0, 1] - p[0, 2]
    h2 = loc[2, 2] - p[0, 1] - loc[0, 5]
    h3 = loc[2, 5] - loc[0, 5]
    p[0, 3] = 10.0 * h1 - 4.0 * h2 + 0.5 * h3
    p[0, 4] = -15.0 * h1 + 7.0 * h2 - h3
    p[0, 5] = 6.0 * h1 - 3.0 * h2 + 0.5 * h3
    # 3. cubic normal derivative on the edges through P1
    p[4, 1] = 5.0 * uv / uu * p[5, 0]
    p[1, 4] = 5.0 * uv / vv * p[0, 5]
    # 4. cross terms from P2 and P3
    h1 = loc[1, 2] - p[0, 1] - p[1, 1] - p[4, 1]
    h2 = loc[1, 4] - p[1, 1] - 4.0 * p[4, 1]
    p[2, 1] = 3.0 * h1 - h2
    p[3, 1] = -2.0 * h1 + h2
    h1 = loc[2, 1] - p[1, 0] - p[1, 1] - p[1, 4]
    h2 = loc[2, 4] - p[1, 1] - 4.0 * p[1, 4]
    p[1, 2] = 3.0 * h1 - h2
    p[1, 3] = -2.0 * h1 + h2
    # 5. third edge P2P3
    h2 = 0.5 * loc[1, 5] - p[0, 2] - p[1, 2]
    h3 = 0.5 * loc[2, 3] - p[2, 0] - p[2, 1]
    e1 = (vv - uv) / ((vv - uv) + (uu - uv))
    e2 = 1.0 - e1
    g1 = 5.0 * e1 - 2.0
    g2 = 1.0 - g1
    h1 = 5.0 * (e1 * (p[5, 0] - p[4, 1]) + e2 * (p[0, 5] - p[1, 4])) + (p[4, 1] + p[1, 4])
    p[2, 2] = h1 + g1 * h2 + g2 * h3
    p[3, 2] = h2 - p[2, 2]
    p[2, 3] = h3 - p[2, 2]


@numba.njit(cache=True, error_model="numpy")
def _horner(p, u, v):
    """sum_{j+k<=5} p[j, k] u^j v^k, nested in v then u."""
    s = 0.0
    for j in range(5, -1, -1):
        r = 0.0
        for k in range(5 - j, -1, -1):
            r = r * v + p[j, k]
        s = s * u + r
    return s


@numba.njit(cache=True, error_model="numpy")
def _triangle_frame(x, y, tri, t, xt, yt):
    """Vertices, affine map (a, b, c, d), edge metrics g and local (u, v) of a target."""
    i1, i2, i3 = tri[t, 0], tri[t, 1], tri[t, 2]
    a = x[i2] - x[i1]
    c = y[i2] - y[i1]
    b = x[i3] - x[i1]
    d = y[i3] - y[i1]
    det = a * d - b * c
    dx = xt - x[i1]
    dy = yt - y[i1]
    u = (d * dx - b * dy) / det
    v = (a * dy - c * dx) / det
    g = np.array([a * a + c * c, b * b + d * d, a * b + c * d])
    return i1, i2, i3, a, b, c, d, g, u, v


@numba.njit(cache=True, error_model="numpy")
def _quintic_hermite(v):
    """Quintic Hermite basis on [0, 1]: value, slope, curvature at 0, then at 1."""
    v2 = v * v
    v3 = v2 * v
    v4 = v3 * v
    v5 = v4 * v
    return (1.0 - 10.0 * v3 + 15.0 * v4 - 6.0 * v5,
            v - 6.0 * v3 + 8.0 * v4 - 3.0 * v5,
            0.5 * v2 - 1.5 * v3 + 1.5 * v4 - 0.5 * v5,
            10.0 * v3 - 15.0 * v4 + 6.0 * v5,
            -4.0 * v3 + 7.0 * v4 - 3.0 * v5,
            0.5 * v3 - v4 + 0.5 * v5)


@numba.njit(cache=True, error_model="numpy")
def _rectangle_local_weights(u, v):
    """Weights ``wl[2, 6]`` of z = P0(v) + u P1(v) + u^2 P2(v) on the local data (z, zu, zv, zuu,
    zuv, zvv) of the two segment ends (akima.md 2.1(e), the 526 form of P2)."""
    h00, h01, h02, h10, h11, h12 = _quintic_hermite(v)
    v2 = v * v
    c00 = 1.0 - 3.0 * v2 + 2.0 * v2 * v
    c01 = v - 2.0 * v2 + v2 * v
    c10 = 3.0 * v2 - 2.0 * v2 * v
    c11 = -v2 + v2 * v
    s = 3.0 * v2 - 2.0 * v2 * v
    wl = np.zeros((2, 6))
    wl[0, 0] = h00
    wl[0, 2] = h01
    wl[0, 5] = h02
    wl[1, 0] = h10
    wl[1, 2] = h11
    wl[1, 5] = h12
    wl[0, 1] = u * c00
    wl[0, 4] = u * c01
    wl[1, 1] = u * c10
    wl[1, 4] = u * c11
    wl[0, 3] = 0.5 * u * u * (1.0 - s)
    wl[1, 3] = 0.5 * u * u * s
    return wl


@numba.njit(cache=True, error_model="numpy")
def _segment_frame(x, y, hull, k, xt, yt):
    """Ends, scaled tangent (ex, ey), scaled outward normal (nx, ny) and local (u, v) of a
    target beyond border segment k.  u along the outward normal and v along the segment, both in
    units of the segment length L, so d/du = L n.grad and d/dv = L e.grad."""
    nh = hull.shape[0]
    i1 = hull[k]
    i2 = hull[(k + 1) % nh]
    ex = x[i2] - x[i1]
    ey = y[i2] - y[i1]
    nx = ey
    ny = -ex
    l2 = ex * ex + ey * ey
    dx = xt - x[i1]
    dy = yt - y[i1]
    v = (dx * ex + dy * ey) / l2
    u = (dx * nx + dy * ny) / l2
    return i1, i2, ex, ey, nx, ny, u, v


@numba.njit(cache=True, error_model="numpy")
def _to_xy_weights(wl, a, b, c, d, out):
    """Chain rule: weights ``wl[6]`` on (z, zu, zv, zuu, zuv, zvv), with u-direction (a, c) and
    v-direction (b, d), to weights ``out[6]`` on (z, zx, zy, zxx, zxy, zyy)."""
    out[0] = wl[0]
    out[1] = a * wl[1] + b * wl[2]
    out[2] = c * wl[1] + d * wl[2]
    out[3] = a * a * wl[3] + a * b * wl[4] + b * b * wl[5]
    out[4] = 2.0 * a * c * wl[3] + (a * d + b * c) * wl[4] + 2.0 * b * d * wl[5]
    out[5] = c * c * wl[3] + c * d * wl[4] + d * d * wl[5]


@numba.njit(cache=True, error_model="numpy")
def _to_local(d5, zv, a, b, c, d, out):
    """Local data ``out[6] = (z, zu, zv, zuu, zuv, zvv)`` from (zx, zy, zxx, zxy, zyy) ``d5``."""
    zx, zy, zxx, zxy, zyy = d5[0], d5[1], d5[2], d5[3], d5[4]
    out[0] = zv
    out[1] = a * zx + c * zy
    out[2] = b * zx + d * zy
    out[3] = a * a * zxx + 2.0 * a * c * zxy + c * c * zyy
    out[4] = a * b * zxx + (a * d + b * c) * zxy + c * d * zyy
    out[5] = b * b * zxx + 2.0 * b * d * zxy + d * d * zyy


@numba.njit(parallel=True, cache=True, error_model="numpy")
def eval_weights(x, y, tri, hull, kind, index, xt, yt, vert, w):
    """Weights ``w[m, 3, 6]`` of each target on the data (z, zx, zy, zxx, zxy, zyy) of its
    sources ``vert[m, 3]`` (-1 where unused).  The quintic is linear in its 18 local data, so
    its weights are the quintic of each unit datum."""
    for it in numba.prange(xt.shape[0]):
        for r in range(3):
            vert[it, r] = -1
            for s in range(6):
                w[it, r, s] = 0.0
        k = index[it]
        if kind[it] == INSIDE:
            i1, i2, i3, a, b, c, d, g, u, v = _triangle_frame(x, y, tri, k, xt[it], yt[it])
            vert[it, 0] = i1
            vert[it, 1] = i2
            vert[it, 2] = i3
            loc = np.zeros((3, 6))
            p = np.empty((6, 6))
            wl = np.empty((3, 6))
            for r in range(3):
                for s in range(6):
                    loc[r, s] = 1.0
                    _quintic_coefficients(g, loc, p)
                    wl[r, s] = _horner(p, u, v)
                    loc[r, s] = 0.0
            for r in range(3):
                _to_xy_weights(wl[r], a, b, c, d, w[it, r])
        elif kind[it] == RECTANGLE:
            i1, i2, ex, ey, nx, ny, u, v = _segment_frame(x, y, hull, k, xt[it], yt[it])
            vert[it, 0] = i1
            vert[it, 1] = i2
            wl = _rectangle_local_weights(u, v)
            # local (u, v) = (normal, tangent): u-direction L n = (nx, ny), v-direction L e
            for r in range(2):
                _to_xy_weights(wl[r], nx, ex, ny, ey, w[it, r])
        else:
            i0 = hull[k]
            vert[it, 0] = i0
            dx = xt[it] - x[i0]
            dy = yt[it] - y[i0]
            w[it, 0, 0] = 1.0
            w[it, 0, 1] = dx
            w[it, 0, 2] = dy
            w[it, 0, 3] = 0.5 * dx * dx
            w[it, 0, 4] = dx * dy
            w[it, 0, 5] = 0.5 * dy * dy


@numba.njit(parallel=True, cache=True, error_model="numpy")
def eval_direct(x, y, z, d, tri, hull, kind, index, xt, yt, zt):
    """Values ``zt[m]`` from the data ``z[n]`` and derivatives ``d[n, 5]`` directly: the 21
    coefficients of the quintic are formed from the data, then evaluated."""
    for it in numba.prange(xt.shape[0]):
        k = index[it]
        if kind[it] == INSIDE:
            i1, i2, i3, a, b, c, dd, g, u, v = _triangle_frame(x, y, tri, k, xt[it], yt[it])
            loc = np.empty((3, 6))
            _to_local(d[i1], z[i1], a, b, c, dd, loc[0])
            _to_local(d[i2], z[i2], a, b, c, dd, loc[1])
            _to_local(d[i3], z[i3], a, b, c, dd, loc[2])
            p = np.empty((6, 6))
            _quintic_coefficients(g, loc, p)
            zt[it] = _horner(p, u, v)
        elif kind[it] == RECTANGLE:
            i1, i2, ex, ey, nx, ny, u, v = _segment_frame(x, y, hull, k, xt[it], yt[it])
            l1 = np.empty(6)
            l2 = np.empty(6)
            _to_local(d[i1], z[i1], nx, ex, ny, ey, l1)
            _to_local(d[i2], z[i2], nx, ex, ny, ey, l2)
            h00, h01, h02, h10, h11, h12 = _quintic_hermite(v)
            p0 = h00 * l1[0] + h01 * l1[2] + h02 * l1[5] + h10 * l2[0] + h11 * l2[2] + h12 * l2[5]
            v2 = v * v
            v3 = v2 * v
            p1 = ((1.0 - 3.0 * v2 + 2.0 * v3) * l1[1] + (v - 2.0 * v2 + v3) * l1[4]
                  + (3.0 * v2 - 2.0 * v3) * l2[1] + (v3 - v2) * l2[4])
            p2 = 0.5 * l1[3] + (l2[3] - l1[3]) * (1.5 * v2 - v3)
            zt[it] = p0 + u * (p1 + u * p2)
        else:
            i0 = hull[k]
            dx = xt[it] - x[i0]
            dy = yt[it] - y[i0]
            zt[it] = (z[i0] + dx * d[i0, 0] + dy * d[i0, 1]
                      + 0.5 * dx * dx * d[i0, 2] + dx * dy * d[i0, 3] + 0.5 * dy * dy * d[i0, 4])
