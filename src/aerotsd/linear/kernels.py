"""Compiled doublet-lattice influence matrix; the formulas and their sources are in `reference.py`
(the NumPy twin, tested against this to round-off)."""

from __future__ import annotations

import math

import numba as nb
import numpy as np
from numba import prange

_JIT = dict(parallel=True, cache=True, fastmath=False, error_model="numpy")

#: Laschka's 11-term fit 1 - u / sqrt(1 + u^2) ~ sum a_n e^{-n c u}, c = 0.372 (see reference.py)
LASCHKA_A = np.array([0.24186198, -2.7918027, 24.991079, -111.59196, 271.43549, -305.75288, -41.18363,
                      545.98537, -644.78155, 328.72755, -64.279511])
LASCHKA_C = 0.372
#: its number of terms, a compile-time constant of `aic_fit` (the series loop unrolled)
N_TERMS = LASCHKA_A.size


@nb.njit(cache=True, inline="always")
def _segment(px, py, ax, ay, bx, by):
    r0x, r0y = bx - ax, by - ay
    r1x, r1y = px - ax, py - ay
    r2x, r2y = px - bx, py - by
    cz = r1x * r2y - r1y * r2x
    if abs(cz) <= 1e-14:
        return 0.0
    n1 = math.sqrt(r1x * r1x + r1y * r1y)
    n2 = math.sqrt(r2x * r2x + r2y * r2y)
    dot = (r0x * r1x + r0y * r1y) / n1 - (r0x * r2x + r0y * r2y) / n2
    return dot / cz / (4.0 * math.pi)


@nb.njit(cache=True, inline="always")
def _trailing(px, py, ax, ay, sign):
    dx, dy = px - ax, py - ay
    if abs(dy) <= 1e-14:
        return 0.0
    r = math.sqrt(dx * dx + dy * dy)
    return sign * (1.0 + dx / r) / dy / (4.0 * math.pi)


@nb.njit(cache=True, inline="always")
def _box_ends(A, B, j, image):
    """Ends (ax, ay, bx, by) of box j's doublet line, or of its mirror image in y = 0 (reversed)."""
    if image == 0:
        return A[j, 0], A[j, 1], B[j, 0], B[j, 1]
    return B[j, 0], -B[j, 1], A[j, 0], -A[j, 1]


@nb.njit(cache=True, inline="always")
def _horseshoe(px, py, ax, ay, bx, by, beta):
    """Steady horseshoe of unit strength in Prandtl-Glauert coordinates (x / beta, y)."""
    return (_trailing(px / beta, py, ax / beta, ay, -1.0)
            + _segment(px / beta, py, ax / beta, ay, bx / beta, by)
            + _trailing(px / beta, py, bx / beta, by, 1.0))


@nb.njit(cache=True, inline="always")
def _i1_series(u1, k1, la, lc, eph):
    """I1(u1, k1) by the exponential fit: for u1 >= 0 e^{-i k1 u1} [F(u1) - i k1 sum a_n e^{-n c u1} /
    (n c + i k1)], F = 1 - u1 / sqrt(1 + u1^2); for u1 < 0 2 Re I1(0) - Re I1(-u1) + i Im I1(-u1)
    (both sums in one loop, sharing 1 / (n c + i k1)); eph = e^{-i k1 u1}, computed by the caller."""
    ua = abs(u1)
    e = math.exp(-lc * ua)
    en = 1.0
    s = 0.0j
    s0 = 0.0j
    k1s = k1 * k1
    for n in range(la.size):
        en *= e
        nc = (n + 1) * lc
        g = la[n] / (nc * nc + k1s)            # a_n / (n c + i k1) = g (n c - i k1)
        t = complex(g * nc, -g * k1)
        s += t * en
        s0 += t
    f = 1.0 - ua / math.sqrt(1.0 + ua * ua)
    ez = eph if u1 >= 0.0 else eph.conjugate()     # e^{-i k1 |u1|} from the caller's e^{-i k1 u1}
    a = ez * (f - 1j * k1 * s)
    if u1 >= 0.0:
        return a
    return complex(2.0 * (1.0 - 1j * k1 * s0).real - a.real, a.imag)


@nb.njit(cache=True, inline="always")
def _increment(x0, y0, mach, om, gl_x, gl_w, la, lc):
    """K1 e^{-i om x0} - K1(om = 0) of the planar kernel; I1 by Gauss-Legendre (gl_x.size > 0) or
    by the exponential fit a_n, c (gl_x empty)."""
    b2 = 1.0 - mach * mach
    r1 = abs(y0)
    if r1 < 1e-12:
        if x0 > 0.0:
            return -2.0 * (complex(math.cos(om * x0), -math.sin(om * x0)) - 1.0)
        return 0.0j
    R = math.sqrt(x0 * x0 + b2 * r1 * r1)
    u1 = (mach * R - x0) / (b2 * r1)
    k1 = om * r1
    ph = -k1 * u1
    eph = complex(math.cos(ph), math.sin(ph))
    if gl_x.size == 0:
        i1 = _i1_series(u1, k1, la, lc, eph)
    else:
        th1 = math.atan(u1)
        half = 0.5 * (0.5 * math.pi - th1)
        mid = 0.5 * (0.5 * math.pi + th1)
        s = 0.0j
        for q in range(gl_x.size):
            th = half * gl_x[q] + mid
            ph = -k1 * math.tan(th)
            s += gl_w[q] * math.cos(th) * complex(math.cos(ph), math.sin(ph))
        i1 = half * s
    k = -i1 - (mach * r1 / R) * eph / math.sqrt(1.0 + u1 * u1)
    k0 = -(1.0 + x0 / R)
    return k * complex(math.cos(om * x0), -math.sin(om * x0)) - k0


@nb.njit(**_JIT)
def aic(P, A, B, dx, mach, om, gl_x, gl_w, la, lc, D):
    """D[n, n] (out, complex) of boxes: collocation P[n, 2], doublet lines A -> B [n, 2], chords dx[n];
    I1 by Gauss-Legendre nodes/weights gl_x, gl_w [n_gl], or (n_gl = 0) by the fit la [n_terms], lc."""
    n = dx.size
    beta = math.sqrt(1.0 - mach * mach)
    for i in prange(n):
        px, py = P[i, 0], P[i, 1]
        for j in range(n):
            acc = 0.0j
            for image in range(2):
                ax, ay, bx, by = _box_ends(A, B, j, image)
                acc += 0.5 * dx[j] * _horseshoe(px, py, ax, ay, bx, by, beta)   # strength dx / 2
                if om == 0.0:
                    continue
                e = 0.5 * (by - ay)
                tl = (bx - ax) / (by - ay)
                xb = px - 0.5 * (ax + bx)
                yb = py - 0.5 * (ay + by)
                pm = _increment(xb + e * tl, yb + e, mach, om, gl_x, gl_w, la, lc)
                p0 = _increment(xb, yb, mach, om, gl_x, gl_w, la, lc)
                pp = _increment(xb - e * tl, yb - e, mach, om, gl_x, gl_w, la, lc)
                qa = (pm - 2.0 * p0 + pp) / (2.0 * e * e)
                qb = (pp - pm) / (2.0 * e)
                fp = ((yb * yb * qa + yb * qb + p0) * 2.0 * e / (yb * yb - e * e)
                      + (0.5 * qb + yb * qa) * math.log((yb - e) ** 2 / (yb + e) ** 2) + 2.0 * e * qa)
                acc -= dx[j] / (8.0 * math.pi) * fp
            D[i, j] = acc


# --- the k method's path: the k-independent part of every kernel point once per lattice and Mach
# number (`fit_geometry`), then per omega only what depends on it (`fit_table`, `aic_fit`). Same
# formulas and operations as `aic` with the fit (n_gl = 0), regrouped: equal to round-off.

#: points of a pair (i, j): [image][pm, p0, pp]; per point in G: u1, F(|u1|), (M r1 / R) / sqrt(1 + u1^2),
#: e^{-c |u1|}, K1(om = 0) = -(1 + x0 / R)
N_GEOM = 5


@nb.njit(cache=True, inline="always")
def _fit_point(x0, y0, mach, lc, g):
    """The k-independent quantities of `_increment` (fit) at (x0, y0) into g[N_GEOM]; returns r1,
    or -1 where r1 < 1e-12 (the limit -2 (e^{-i om x0} - 1), x0 > 0: g[1] = 1, else g[1] = 0)."""
    b2 = 1.0 - mach * mach
    r1 = abs(y0)
    if r1 < 1e-12:
        g[0] = 0.0
        g[1] = 1.0 if x0 > 0.0 else 0.0
        g[2] = 0.0
        g[3] = 0.0
        g[4] = 0.0
        return -1.0
    R = math.sqrt(x0 * x0 + b2 * r1 * r1)
    u1 = (mach * R - x0) / (b2 * r1)
    ua = abs(u1)
    g[0] = u1
    g[1] = 1.0 - ua / math.sqrt(1.0 + ua * ua)
    g[2] = (mach * r1 / R) / math.sqrt(1.0 + u1 * u1)
    g[3] = math.exp(-lc * ua)
    g[4] = -(1.0 + x0 / R)
    return r1


@nb.njit(**_JIT)
def fit_geometry(P, A, B, dx, mach, lc, D0, G, R1, W):
    """Once per lattice and Mach: D0[n, n] (out, real) the steady horseshoes of `aic`; per pair,
    image and parabola point G[n, n, 2, 3, N_GEOM] (out, `_fit_point`) and R1[n, n, 2, 3] (out, r1 or
    -1); per pair and image W[n, n, 2, 2] (out): 2 e / (ybar^2 - e^2) and ln((ybar - e)^2 / (ybar + e)^2)."""
    n = dx.size
    beta = math.sqrt(1.0 - mach * mach)
    for i in prange(n):
        px, py = P[i, 0], P[i, 1]
        for j in range(n):
            acc = 0.0
            for image in range(2):
                ax, ay, bx, by = _box_ends(A, B, j, image)
                acc += 0.5 * dx[j] * _horseshoe(px, py, ax, ay, bx, by, beta)   # strength dx / 2
                e = 0.5 * (by - ay)
                tl = (bx - ax) / (by - ay)
                xb = px - 0.5 * (ax + bx)
                yb = py - 0.5 * (ay + by)
                R1[i, j, image, 0] = _fit_point(xb + e * tl, yb + e, mach, lc, G[i, j, image, 0])
                R1[i, j, image, 1] = _fit_point(xb, yb, mach, lc, G[i, j, image, 1])
                R1[i, j, image, 2] = _fit_point(xb - e * tl, yb - e, mach, lc, G[i, j, image, 2])
                W[i, j, image, 0] = 2.0 * e / (yb * yb - e * e)
                W[i, j, image, 1] = math.log((yb - e) ** 2 / (yb + e) ** 2)
            D0[i, j] = acc


@nb.njit(cache=True)
def fit_table(r1, om, la, lc, T, TK):
    """Per distinct r1 [m] (-1: the r1 = 0 limit) at omega/U = om: T[m, N_TERMS] (out) the fit's
    terms a_n / (n c + i k1), TK[m, 2] (out) k1 = om r1 and 2 Re(1 - i k1 sum a_n / (n c + i k1))."""
    k1s_all = r1 * om
    for m in range(r1.size):
        k1 = k1s_all[m]
        k1s = k1 * k1
        s0 = 0.0j
        for n in range(la.size):
            nc = (n + 1) * lc
            g = la[n] / (nc * nc + k1s)
            t = complex(g * nc, -g * k1)
            T[m, n] = t
            s0 += t
        TK[m, 0] = k1
        TK[m, 1] = 2.0 * (1.0 - 1j * k1 * s0).real


@nb.njit(cache=True, inline="always")
def _fit_eval(g, r, T, TK, emx):
    """K1 e^{-i om x0} - K1(om = 0) of `_increment` (fit) from the point's g[N_GEOM], its r1 index r
    (TK[r, 0] < 0: r1 = 0) and emx = e^{-i om x0}. Products and quotients of a complex and a real
    number are written out by parts: the same values as numba's complex arithmetic (which promotes
    the real factor), with half the operations."""
    k1 = TK[r, 0]
    if k1 < 0.0:                           # r1 = -1 (om > 0)
        return -2.0 * (emx - 1.0) * g[1]
    u1 = g[0]
    e = g[3]
    en = 1.0
    sr = 0.0
    si = 0.0
    for n in range(N_TERMS):             # T[:, :N_TERMS]
        en *= e
        t = T[r, n]
        sr += t.real * en
        si += t.imag * en
    ph = -k1 * u1
    c = math.cos(ph)
    sn = math.sin(ph)
    # a = ez (F - i k1 s), ez = eph (u1 >= 0) or its conjugate
    br = g[1] + k1 * si
    bi = -k1 * sr
    szn = sn if u1 >= 0.0 else -sn
    ar = c * br - szn * bi
    ai = c * bi + szn * br
    if u1 >= 0.0:
        i1r = ar
    else:
        i1r = TK[r, 1] - ar
    kr = -i1r - g[2] * c
    ki = -ai - g[2] * sn
    return complex(kr * emx.real - ki * emx.imag - g[4], kr * emx.imag + ki * emx.real)


@nb.njit(cache=True, inline="always")
def _emx(om, x):
    """e^{-i om x}."""
    return complex(math.cos(om * x), -math.sin(om * x))


@nb.njit(**_JIT)
def aic_fit(A, B, P, dx, om, D0, G, IDX, W, T, TK, D):
    """D[n, n] (out, complex) = D0 + the oscillatory increment of `aic` (fit) at omega/U = om > 0,
    from `fit_geometry`'s D0, G, W, the r1 index IDX[n, n, 2, 3] into `fit_table`'s T, TK."""
    n = dx.size
    for i in prange(n):
        px = P[i, 0]
        for j in range(n):
            ax, ay, bx, by = A[j, 0], A[j, 1], B[j, 0], B[j, 1]
            e = 0.5 * (by - ay)
            tl = (bx - ax) / (by - ay)
            xb = px - 0.5 * (ax + bx)
            em_m = _emx(om, xb + e * tl)      # the image's pp
            em_0 = _emx(om, xb)
            em_p = _emx(om, xb - e * tl)      # the image's pm
            accr = D0[i, j]
            acci = 0.0
            for image in range(2):
                if image == 0:
                    ea, eb = em_m, em_p
                else:
                    ea, eb = em_p, em_m
                pm = _fit_eval(G[i, j, image, 0], IDX[i, j, image, 0], T, TK, ea)
                p0 = _fit_eval(G[i, j, image, 1], IDX[i, j, image, 1], T, TK, em_0)
                pp = _fit_eval(G[i, j, image, 2], IDX[i, j, image, 2], T, TK, eb)
                if image == 0:
                    yb = P[i, 1] - 0.5 * (ay + by)
                else:
                    yb = P[i, 1] - 0.5 * (-by + -ay)
                # the parabola qa eta^2 + qb eta + p0 and its finite-part integral of `aic`, by parts
                d2 = 2.0 * e * e
                d1 = 2.0 * e
                qar = (pm.real - 2.0 * p0.real + pp.real) / d2
                qai = (pm.imag - 2.0 * p0.imag + pp.imag) / d2
                qbr = (pp.real - pm.real) / d1
                qbi = (pp.imag - pm.imag) / d1
                w0 = W[i, j, image, 0]
                w1 = W[i, j, image, 1]
                fr = ((yb * yb * qar + yb * qbr + p0.real) * w0 + (0.5 * qbr + yb * qar) * w1 + 2.0 * e * qar)
                fi = ((yb * yb * qai + yb * qbi + p0.imag) * w0 + (0.5 * qbi + yb * qai) * w1 + 2.0 * e * qai)
                c8 = dx[j] / (8.0 * math.pi)
                accr -= c8 * fr
                acci -= c8 * fi
            D[i, j] = complex(accr, acci)
