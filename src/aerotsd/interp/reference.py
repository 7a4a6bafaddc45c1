"""Slow, obvious NumPy twins of the numba kernels, for tests only.

Each function restates the mathematics as directly as possible and, where it can, differently
from the fast kernel (the quintic as a 21x21 linear system of its defining conditions, the 760
estimates as exact polynomial fits), so that agreement to round-off checks both.
"""

from __future__ import annotations

from itertools import combinations

import numpy as np
from numpy.polynomial import polynomial as P

from .triangulation import INCIRCLE_RTOL, INSIDE, INSIDE_TOL, RECTANGLE, WEDGE

# ---------------------------------------------------------------------------------------------
# Triangulation
# ---------------------------------------------------------------------------------------------


def _incircle(pa, pb, pc, pd):
    m = np.array([[*(p - pd), np.sum((p - pd) ** 2)] for p in (pa, pb, pc)])
    perm = np.abs(m[:, 2]) @ np.array([
        abs(m[1, 0] * m[2, 1]) + abs(m[2, 0] * m[1, 1]),
        abs(m[2, 0] * m[0, 1]) + abs(m[0, 0] * m[2, 1]),
        abs(m[0, 0] * m[1, 1]) + abs(m[1, 0] * m[0, 1]),
    ])
    return np.linalg.det(m), perm


def brute_force_delaunay(x, y):
    """All Delaunay triangles by the empty-circle test over every triple, O(n^4).

    Cocircular sets (>= 4 points on an empty circle) are triangulated by the documented
    tie-break: the fan from their lexicographically smallest point.  Returns a set of sorted
    vertex triples.
    """
    pts = np.column_stack((x, y))
    n = len(pts)
    order = np.lexsort((y, x))
    rank = np.empty(n, dtype=int)
    rank[order] = np.arange(n)
    out = set()
    for i, j, k in combinations(range(n), 3):
        a, b, c = pts[i], pts[j], pts[k]
        area = (b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0])
        if abs(area) <= 1e-10 * np.linalg.norm(b - a) * np.linalg.norm(c - a):
            continue  # collinear to rounding: no triangle
        if area < 0:
            b, c = c, b
        on = [i, j, k]
        empty = True
        for q in range(n):
            if q in (i, j, k):
                continue
            det, perm = _incircle(a, b, c, pts[q])
            if det > INCIRCLE_RTOL * perm:
                empty = False
                break
            if det >= -INCIRCLE_RTOL * perm:
                on.append(q)
        if not empty:
            continue
        if len(on) > 3:
            s = np.array(on)
            lo = s[np.argmin(rank[s])]
            if lo not in (i, j, k):
                continue
            centre = pts[s].mean(axis=0)
            ang = np.arctan2(pts[s, 1] - centre[1], pts[s, 0] - centre[0])
            ring = list(s[np.argsort(ang)])
            pos = ring.index(lo)
            ring = ring[pos:] + ring[:pos]
            others = sorted(ring.index(v) for v in (i, j, k) if v != lo)
            if others[1] - others[0] != 1:
                continue
        out.add(tuple(sorted((i, j, k))))
    return out


def locate(tri, xt, yt):
    """Region (kind[m], index[m]) of every target by testing every triangle and border piece."""
    x, y = tri.x, tri.y
    t = tri.triangles
    kind = np.empty(len(xt), dtype=np.int64)
    index = np.empty(len(xt), dtype=np.int64)
    x1, x2, x3 = x[t[:, 0]], x[t[:, 1]], x[t[:, 2]]
    y1, y2, y3 = y[t[:, 0]], y[t[:, 1]], y[t[:, 2]]
    area = (x2 - x1) * (y3 - y1) - (y2 - y1) * (x3 - x1)
    h = tri.hull
    b1, b2 = h, np.roll(h, -1)
    for it, (px, py) in enumerate(zip(xt, yt)):
        l1 = ((x2 - px) * (y3 - py) - (y2 - py) * (x3 - px)) / area
        l2 = ((px - x1) * (y3 - y1) - (py - y1) * (x3 - x1)) / area
        l3 = ((x2 - x1) * (py - y1) - (y2 - y1) * (px - x1)) / area
        lm = np.minimum(np.minimum(l1, l2), l3)
        if lm.max() >= -INSIDE_TOL:
            kind[it], index[it] = INSIDE, int(np.argmax(lm))
            continue
        ex, ey = x[b2] - x[b1], y[b2] - y[b1]
        s = ((px - x[b1]) * ex + (py - y[b1]) * ey) / (ex * ex + ey * ey)
        sc = np.clip(s, 0.0, 1.0)
        d2 = (x[b1] + sc * ex - px) ** 2 + (y[b1] + sc * ey - py) ** 2
        k = int(np.argmin(d2))
        if 0.0 < s[k] < 1.0:
            kind[it], index[it] = RECTANGLE, k
        else:
            kind[it], index[it] = WEDGE, (k if s[k] <= 0.0 else (k + 1) % len(h))
    return kind, index


# ---------------------------------------------------------------------------------------------
# TOMS 526
# ---------------------------------------------------------------------------------------------


def nearest_neighbours(x, y, ncp, rtol=1e-10):
    """Akima's IDCLDP rule over all points: scan in index order, replace the farthest member only
    by a point nearer by more than ``rtol`` (relative); return rows sorted by (distance, index).
    (Without the collinear replacement.)"""
    n = len(x)
    nbr = np.empty((n, ncp), dtype=np.int64)
    for i in range(n):
        mem = []
        for j in range(n):
            if j == i:
                continue
            dj = (x[j] - x[i]) ** 2 + (y[j] - y[i]) ** 2
            if len(mem) < ncp:
                mem.append((dj, j))
                continue
            far = max(range(ncp), key=lambda r: mem[r])
            if dj < mem[far][0] * (1.0 - rtol):
                mem[far] = (dj, j)
        nbr[i] = [j for _, j in sorted(mem)]
    return nbr


def pdrv(x, y, z, nbr, pair_rtol=1e-10):
    """(zx, zy, zxx, zxy, zyy) at every point by the vector-product formula, ``d[n, 5]``."""

    def gradient(f):
        g = np.empty((len(x), 2))
        for i in range(len(x)):
            total = np.zeros(3)
            for p, q in combinations(nbr[i], 2):
                a = np.array([x[p] - x[i], y[p] - y[i], f[p] - f[i]])
                b = np.array([x[q] - x[i], y[q] - y[i], f[q] - f[i]])
                nrm = np.cross(a, b)
                if abs(nrm[2]) <= pair_rtol * np.linalg.norm(a[:2]) * np.linalg.norm(b[:2]):
                    continue
                total += nrm if nrm[2] > 0 else -nrm
            g[i] = -total[:2] / total[2]
        return g

    g = gradient(z)
    gx = gradient(g[:, 0])
    gy = gradient(g[:, 1])
    return np.column_stack((g, gx[:, 0], 0.5 * (gx[:, 1] + gy[:, 0]), gy[:, 1]))


_MONO = [(j, k) for j in range(6) for k in range(6 - j)]


def _mono_deriv_row(u, v, du, dv):
    """Row of d^(du+dv)/du^du dv^dv of every monomial u^j v^k at (u, v)."""
    row = np.zeros(len(_MONO))
    for c, (j, k) in enumerate(_MONO):
        if j < du or k < dv:
            continue
        fj = np.prod(np.arange(j - du + 1, j + 1))
        fk = np.prod(np.arange(k - dv + 1, k + 1))
        row[c] = fj * fk * u ** (j - du) * v ** (k - dv)
    return row


def _edge_quartic_row(p0, p1, alpha, beta):
    """t^4 coefficient of (alpha d/du + beta d/dv) f along (u, v) = p0 + t (p1 - p0)."""
    row = np.zeros(len(_MONO))
    uu = np.array([p0[0], p1[0] - p0[0]])
    vv = np.array([p0[1], p1[1] - p0[1]])
    for c, (j, k) in enumerate(_MONO):
        poly = np.zeros(1)
        if j > 0:
            poly = P.polyadd(poly, alpha * j * P.polymul(P.polypow(uu, j - 1), P.polypow(vv, k)))
        if k > 0:
            poly = P.polyadd(poly, beta * k * P.polymul(P.polypow(uu, j), P.polypow(vv, k - 1)))
        row[c] = poly[4] if len(poly) > 4 else 0.0
    return row


def quintic_value(xv, yv, data, xt, yt):
    """Akima's quintic on the triangle ``xv, yv[3]`` (CCW) at (xt, yt) by solving its 21 defining
    conditions: z and all first and second derivatives at the vertices (``data[3, 6]`` =
    z, zx, zy, zxx, zxy, zyy), and a cubic normal derivative along each edge."""
    a, b = xv[1] - xv[0], xv[2] - xv[0]
    c, d = yv[1] - yv[0], yv[2] - yv[0]
    jac = np.array([[a, b], [c, d]])
    rows, rhs = [], []
    for (uu, vv), dat in zip(((0, 0), (1, 0), (0, 1)), data):
        z, zx, zy, zxx, zxy, zyy = dat
        hess = np.array([[zxx, zxy], [zxy, zyy]])
        grad_uv = jac.T @ np.array([zx, zy])
        hess_uv = jac.T @ hess @ jac
        for (du, dv), val in (((0, 0), z), ((1, 0), grad_uv[0]), ((0, 1), grad_uv[1]),
                              ((2, 0), hess_uv[0, 0]), ((1, 1), hess_uv[0, 1]),
                              ((0, 2), hess_uv[1, 1])):
            rows.append(_mono_deriv_row(uu, vv, du, dv))
            rhs.append(val)
    corners = [(0.0, 0.0), (1.0, 0.0), (0.0, 1.0)]
    for e0, e1 in ((0, 1), (1, 2), (2, 0)):
        exy = np.array([xv[e1] - xv[e0], yv[e1] - yv[e0]])
        normal = np.array([-exy[1], exy[0]])
        alpha, beta = np.linalg.solve(jac, normal)
        rows.append(_edge_quartic_row(corners[e0], corners[e1], alpha, beta))
        rhs.append(0.0)
    coef = np.linalg.solve(np.array(rows), np.array(rhs))
    ut, vt = np.linalg.solve(jac, [xt - xv[0], yt - yv[0]])
    return float(_mono_deriv_row(ut, vt, 0, 0) @ coef)


def _hermite(order, v, left, right):
    """Polynomial of degree 2*order+1 on [0, 1] matching derivatives 0..order at both ends."""
    deg = 2 * order + 1
    rows, rhs = [], []
    for t0, vals in ((0.0, left), (1.0, right)):
        for dd in range(order + 1):
            rows.append([np.prod(np.arange(p - dd + 1, p + 1)) * t0 ** (p - dd) if p >= dd else 0.0
                         for p in range(deg + 1)])
            rhs.append(vals[dd])
    coef = np.linalg.solve(np.array(rows, dtype=float), np.array(rhs, dtype=float))
    return float(P.polyval(v, coef))


def evaluate(tri, kind, index, z, d, xt, yt):
    """TOMS 526 values at the targets from z[n], d[n, 5] and the located regions."""
    x, y = tri.x, tri.y
    data = np.column_stack((z, d))
    out = np.empty(len(xt))
    h = tri.hull
    for it, (px, py) in enumerate(zip(xt, yt)):
        k = index[it]
        if kind[it] == INSIDE:
            v = tri.triangles[k]
            out[it] = quintic_value(x[v], y[v], data[v], px, py)
        elif kind[it] == RECTANGLE:
            i1, i2 = h[k], h[(k + 1) % len(h)]
            e = np.array([x[i2] - x[i1], y[i2] - y[i1]])
            length = np.linalg.norm(e)
            tang = e / length
            nrm = np.array([tang[1], -tang[0]])
            r = np.array([px - x[i1], py - y[i1]])
            u, v = r @ nrm / length, r @ tang / length

            def local(i):
                g = data[i, 1:3]
                hs = np.array([[data[i, 3], data[i, 4]], [data[i, 4], data[i, 5]]])
                return (data[i, 0], length * g @ nrm, length * g @ tang,
                        length ** 2 * nrm @ hs @ nrm, length ** 2 * nrm @ hs @ tang,
                        length ** 2 * tang @ hs @ tang)

            z1, zu1, zv1, zuu1, zuv1, zvv1 = local(i1)
            z2, zu2, zv2, zuu2, zuv2, zvv2 = local(i2)
            p0 = _hermite(2, v, (z1, zv1, zvv1), (z2, zv2, zvv2))
            p1 = _hermite(1, v, (zu1, zuv1), (zu2, zuv2))
            p2 = zuu1 / 2 + (zuu2 - zuu1) * (1.5 * v ** 2 - v ** 3)
            out[it] = p0 + u * p1 + u ** 2 * p2
        else:
            i0 = h[k]
            dx, dy = px - x[i0], py - y[i0]
            zz, zx, zy, zxx, zxy, zyy = data[i0]
            out[it] = (zz + zx * dx + zy * dy
                       + 0.5 * zxx * dx ** 2 + zxy * dx * dy + 0.5 * zyy * dy ** 2)
    return out


# ---------------------------------------------------------------------------------------------
# TOMS 760
# ---------------------------------------------------------------------------------------------


def _combine(estimates, eps_rtol=1e-12, values=None):
    """Akima's weighted mean of (estimate, VOLF, DISF, sum z^2) tuples; ``values``: primary
    estimates (of other data) to average with these tuples' weights instead."""
    pes = np.array([pe for pe, *_ in estimates] if values is None else values)
    inf = [vf <= eps_rtol * sz for _, vf, _, sz in estimates]
    if any(inf):
        return float(np.mean(pes[np.array(inf)]))
    w = np.array([1.0 / (vf * df) for _, vf, df, _ in estimates])
    return float(np.dot(w, pes) / w.sum())


def rg_pdrv(xe, ye, ze, nx, ny, weights_from=None):
    """TOMS 760 estimates ``zx, zy, zxy[nx, ny]`` on the (supplemented) grid ``xe, ye, ze``,
    each primary estimate as the derivative of an exact polynomial fit. ``weights_from``: data
    (shaped as ``ze``) whose fits give the weights; the primary estimates are still those of ``ze``."""
    if weights_from is not None:
        fits = _rg_fits(xe, ye, np.asarray(weights_from, float), nx, ny)
        prim = _rg_fits(xe, ye, ze, nx, ny)
        out = [np.empty((nx, ny)) for _ in range(3)]
        for (i, j), ests in fits.items():
            for k in range(3):
                out[k][i, j] = _combine(ests[k], values=[e[0] for e in prim[i, j][k]])
        return tuple(out)
    out = [np.empty((nx, ny)) for _ in range(3)]
    for (i, j), ests in _rg_fits(xe, ye, ze, nx, ny).items():
        for k in range(3):
            out[k][i, j] = _combine(ests[k])
    return tuple(out)


def _rg_fits(xe, ye, ze, nx, ny):
    """{(i, j): (zx, zy, zxy tuples of (primary estimate, VOLF, DISF, sum z^2) per stencil)}."""
    stencils = [(-3, -2, -1), (-2, -1, 1), (-1, 1, 2), (1, 2, 3)]
    res = {}

    def usable(i, n0):
        return [[i] + [i + o for o in s] for s in stencils if all(0 <= i + o < n0 for o in s)]

    for i in range(nx):
        for j in range(ny):
            xsets = usable(i, len(xe))
            ysets = usable(j, len(ye))
            lines_x, lines_y, ex, ey = [], [], [], []
            for sx in xsets:
                t, f = xe[sx] - xe[i], ze[sx, j]
                cubic = np.polyfit(t, f, 3)
                b, a = np.polyfit(t, f, 1)
                lines_x.append((a, b))
                ex.append((cubic[2], np.sum((f - a - b * t) ** 2), np.sum(t ** 2), np.sum(f ** 2)))
            for sy in ysets:
                t, f = ye[sy] - ye[j], ze[i, sy]
                cubic = np.polyfit(t, f, 3)
                b, a = np.polyfit(t, f, 1)
                lines_y.append((a, b))
                ey.append((cubic[2], np.sum((f - a - b * t) ** 2), np.sum(t ** 2), np.sum(f ** 2)))
            exy = []
            for sx, (axx, bxx) in zip(xsets, lines_x):
                for sy, (ayy, byy) in zip(ysets, lines_y):
                    tx, ty = xe[sx] - xe[i], ye[sy] - ye[j]
                    f = ze[np.ix_(sx, sy)]
                    sx_, sy_ = np.abs(tx).max(), np.abs(ty).max()   # O(1) Vandermonde
                    vand = np.array([[(a / sx_) ** p * (b / sy_) ** q for p in range(4)
                                      for q in range(4)] for a in tx for b in ty])
                    cf = np.linalg.solve(vand, f.ravel())
                    pe = cf[1 * 4 + 1] / (sx_ * sy_)   # coefficient of x y = d2f/dxdy at node
                    b00 = 0.5 * (axx + ayy)
                    X, Y = np.meshgrid(tx, ty, indexing="ij")
                    b11 = (np.sum(X * Y * f) - b00 * np.sum(X * Y) - bxx * np.sum(X * X * Y)
                           - byy * np.sum(X * Y * Y)) / np.sum(X * X * Y * Y)
                    res_ = f - b00 - bxx * X - byy * Y - b11 * X * Y
                    exy.append((pe, np.sum(res_ ** 2), np.sum(tx ** 2) * np.sum(ty ** 2),
                                np.sum(f ** 2)))
            res[i, j] = (ex, ey, exy)
    return res


def rg_evaluate(xd, yd, z, zx, zy, zxy, xt, yt):
    """TOMS 760 values: bicubic by solving the 16 Hermite conditions of the cell; outside,
    cubic along and linear across the grid, or bilinear Taylor beyond a corner."""
    out = np.empty(len(xt))
    nx, ny = len(xd), len(yd)

    def cubic(t, t0, t1, f0, f1, d0, d1):
        return _hermite(1, (t - t0) / (t1 - t0), (f0, d0 * (t1 - t0)), (f1, d1 * (t1 - t0)))

    for it, (px, py) in enumerate(zip(xt, yt)):
        inx = xd[0] <= px <= xd[-1]
        iny = yd[0] <= py <= yd[-1]
        i = min(max(np.searchsorted(xd, px, side="right") - 1, 0), nx - 2)
        j = min(max(np.searchsorted(yd, py, side="right") - 1, 0), ny - 2)
        if inx and iny:
            hx, hy = xd[i + 1] - xd[i], yd[j + 1] - yd[j]
            rows, rhs = [], []
            for a in (0, 1):
                for b in (0, 1):
                    for du, dv, f in ((0, 0, z), (1, 0, zx), (0, 1, zy), (1, 1, zxy)):
                        rows.append([(p if du else 1) * (a ** (p - du) if p >= du else 0)
                                     * (q if dv else 1) * (b ** (q - dv) if q >= dv else 0)
                                     for p in range(4) for q in range(4)])
                        rhs.append(f[i + a, j + b] * hx ** du * hy ** dv)
            c = np.linalg.solve(np.array(rows, float), np.array(rhs))
            u, v = (px - xd[i]) / hx, (py - yd[j]) / hy
            out[it] = sum(c[p * 4 + q] * u ** p * v ** q for p in range(4) for q in range(4))
        elif iny:
            ib = 0 if px < xd[0] else nx - 1
            val = cubic(py, yd[j], yd[j + 1], z[ib, j], z[ib, j + 1], zy[ib, j], zy[ib, j + 1])
            slope = cubic(py, yd[j], yd[j + 1], zx[ib, j], zx[ib, j + 1], zxy[ib, j],
                          zxy[ib, j + 1])
            out[it] = val + (px - xd[ib]) * slope
        elif inx:
            jb = 0 if py < yd[0] else ny - 1
            val = cubic(px, xd[i], xd[i + 1], z[i, jb], z[i + 1, jb], zx[i, jb], zx[i + 1, jb])
            slope = cubic(px, xd[i], xd[i + 1], zy[i, jb], zy[i + 1, jb], zxy[i, jb],
                          zxy[i + 1, jb])
            out[it] = val + (py - yd[jb]) * slope
        else:
            ib = 0 if px < xd[0] else nx - 1
            jb = 0 if py < yd[0] else ny - 1
            dx, dy = px - xd[ib], py - yd[jb]
            out[it] = z[ib, jb] + dx * zx[ib, jb] + dy * zy[ib, jb] + dx * dy * zxy[ib, jb]
    return out


# ---------------------------------------------------------------------------------------------
# Infinite plate spline
# ---------------------------------------------------------------------------------------------


def plate_kernel(xs, ys, xt, yt):
    """``r^2 ln r^2`` and its x-derivative between targets (rows) and nodes (columns)."""
    dx = xt[:, None] - xs[None, :]
    dy = yt[:, None] - ys[None, :]
    r2 = dx * dx + dy * dy
    with np.errstate(divide="ignore", invalid="ignore"):
        lg = np.where(r2 > 0, np.log(np.where(r2 > 0, r2, 1.0)), 0.0)
    return r2 * lg, np.where(r2 > 0, 2 * dx * (lg + 1), 0.0)


def plate_spline(xs, ys, ws, xt, yt, smoothing=0.0, scaled=True):
    """Harder-Desmarais spline solved directly for one data vector: (w, dw/dx) at targets.

    ``scaled``: work in the coordinates of :class:`InfinitePlateSpline` (centroid, half the
    larger bounding-box side), in which ``smoothing`` is defined; else in the given ones."""
    cx, cy, length = 0.0, 0.0, 1.0
    if scaled:
        cx, cy = xs.mean(), ys.mean()
        length = 0.5 * max(np.ptp(xs), np.ptp(ys))
    xs, ys = (xs - cx) / length, (ys - cy) / length
    xt, yt = (xt - cx) / length, (yt - cy) / length
    n = len(xs)
    k, _ = plate_kernel(xs, ys, xs, ys)
    a = np.zeros((n + 3, n + 3))
    a[:n, :n] = k + smoothing * np.eye(n)
    p = np.column_stack((np.ones(n), xs, ys))
    a[:n, n:] = p
    a[n:, :n] = p.T
    sol = np.linalg.solve(a, np.concatenate((ws, np.zeros(3))))
    f, c = sol[:n], sol[n:]
    kt, ktx = plate_kernel(xs, ys, xt, yt)
    return kt @ f + c[0] + c[1] * xt + c[2] * yt, (ktx @ f + c[1]) / length
