"""Compiled influence matrix of the non-planar lattice (steady horseshoes and the oscillatory
increment); the formulas and their sources are
in `nonplanar_reference.py` (the NumPy twin, tested against this to round-off)."""

from __future__ import annotations

import math

import numba as nb
import numpy as np
from numba import prange

from .nonplanar_reference import COLLINEAR

_JIT = dict(parallel=True, cache=True, fastmath=False, error_model="numpy")
_FOUR_PI = 4.0 * math.pi


@nb.njit(cache=True, inline="always")
def _segment(px, py, pz, ax, ay, az, bx, by, bz, nx, ny, nz):
    """n . velocity at P of a unit segment A -> B."""
    r1x, r1y, r1z = px - ax, py - ay, pz - az
    r2x, r2y, r2z = px - bx, py - by, pz - bz
    cx = r1y * r2z - r1z * r2y
    cy = r1z * r2x - r1x * r2z
    cz = r1x * r2y - r1y * r2x
    c2 = cx * cx + cy * cy + cz * cz
    n1 = math.sqrt(r1x * r1x + r1y * r1y + r1z * r1z)
    n2 = math.sqrt(r2x * r2x + r2y * r2y + r2z * r2z)
    if c2 <= (COLLINEAR * n1 * n2) ** 2:
        return 0.0
    r0x, r0y, r0z = bx - ax, by - ay, bz - az
    f = ((r0x * r1x + r0y * r1y + r0z * r1z) / n1 - (r0x * r2x + r0y * r2y + r0z * r2z) / n2) / (_FOUR_PI * c2)
    return f * (cx * nx + cy * ny + cz * nz)


@nb.njit(cache=True, inline="always")
def _trailing(px, py, pz, ax, ay, az, sign, nx, ny, nz):
    """n . velocity at P of a unit semi-infinite vortex from A along +x (sign -1: inbound)."""
    rx, ry, rz = px - ax, py - ay, pz - az
    # e_x x r = (0, -rz, ry)
    c2 = ry * ry + rz * rz
    nr = math.sqrt(rx * rx + c2)
    if c2 <= (COLLINEAR * nr) ** 2:
        return 0.0
    f = sign * (1.0 + rx / nr) / (_FOUR_PI * c2)
    return f * (ry * nz - rz * ny)


@nb.njit(**_JIT)
def aic(P, A, B, N, dx, mach, D):
    """D[n, n] (out, float64): w_i / U = sum_j D_ij dCp_j for collocation points P[n, 3], vortex
    lines A -> B [n, 3], unit normals N[n, 3] and box chords dx[n], at Mach number ``mach`` < 1."""
    n = dx.size
    ib = 1.0 / math.sqrt(1.0 - mach * mach)
    for i in prange(n):
        px, py, pz = P[i, 0] * ib, P[i, 1], P[i, 2]
        nx, ny, nz = N[i, 0], N[i, 1], N[i, 2]
        for j in range(n):
            ax, ay, az = A[j, 0] * ib, A[j, 1], A[j, 2]
            bx, by, bz = B[j, 0] * ib, B[j, 1], B[j, 2]
            w = (_trailing(px, py, pz, ax, ay, az, -1.0, nx, ny, nz)
                 + _segment(px, py, pz, ax, ay, az, bx, by, bz, nx, ny, nz)
                 + _trailing(px, py, pz, bx, by, bz, 1.0, nx, ny, nz))
            D[i, j] = 0.5 * dx[j] * w


@nb.njit(cache=True, inline="always")
def _i12_series(u1, k1, la, lc):
    """(I1, I2) of `nonplanar_reference.i12_series` (exponential fit; both signs of u1)."""
    ua = abs(u1)
    e = math.exp(-lc * ua)
    en = 1.0
    s1 = 0.0j
    s2 = 0.0j
    z1 = 0.0j
    z2 = 0.0j
    for n in range(la.size):
        en *= e
        sn = complex((n + 1) * lc, k1)
        t = la[n] / sn
        s1 += t * en
        s2 += t / sn * en
        z1 += t
        z2 += t / sn
    f = 1.0 - ua / math.sqrt(1.0 + ua * ua)
    ex = complex(math.cos(k1 * ua), -math.sin(k1 * ua))
    i1 = ex * (f - 1j * k1 * s1)
    kk = ex * (ua * f + s1 - 1j * k1 * (ua * s1 + s2))
    i2 = (2.0 * i1 - ex * ua / (1.0 + ua * ua) ** 1.5 + 1j * k1 * kk) / 3.0
    if u1 >= 0.0:
        return i1, i2
    j1 = 1.0 - 1j * k1 * z1
    j2 = (2.0 * j1 + 1j * k1 * (z1 - 1j * k1 * z2)) / 3.0
    return 2.0 * j1.real - i1.conjugate(), 2.0 * j2.real - i2.conjugate()


@nb.njit(cache=True, inline="always")
def _increments(x0, r1, mach, om, gl_x, gl_w, la, lc):
    """(P1, P2) of `nonplanar_reference.kernel_increments` at one point (gl_x empty: the series)."""
    ex = complex(math.cos(om * x0), -math.sin(om * x0))
    if r1 < 1e-12:
        if x0 > 0.0:
            return -2.0 * (ex - 1.0), 0.0j
        return 0.0j, 0.0j
    b2 = 1.0 - mach * mach
    R = math.sqrt(x0 * x0 + b2 * r1 * r1)
    u1 = (mach * R - x0) / (b2 * r1)
    k1 = om * r1
    if gl_x.size == 0:
        i1, i2 = _i12_series(u1, k1, la, lc)
    else:
        th1 = math.atan(u1)
        half = 0.5 * (0.5 * math.pi - th1)
        mid = 0.5 * (0.5 * math.pi + th1)
        s1 = 0.0j
        s2 = 0.0j
        for q in range(gl_x.size):
            th = half * gl_x[q] + mid
            ph = -k1 * math.tan(th)
            c = math.cos(th)
            z = gl_w[q] * c * complex(math.cos(ph), math.sin(ph))
            s1 += z
            s2 += z * c * c
        i1 = half * s1
        i2 = half * s2
    ph = -k1 * u1
    e1 = complex(math.cos(ph), math.sin(ph))
    s = math.sqrt(1.0 + u1 * u1)
    k1v = -i1 - (mach * r1 / R) * e1 / s
    k2v = (3.0 * i2 + 1j * k1 * mach * mach * r1 * r1 * e1 / (R * R * s)
           + (mach * r1 / R) * ((1.0 + u1 * u1) * b2 * r1 * r1 / (R * R) + 2.0 + mach * r1 * u1 / R) * e1 / (s * s * s))
    p1 = k1v * ex + (1.0 + x0 / R)
    p2 = k2v * ex - (2.0 + (x0 / R) * (2.0 + b2 * r1 * r1 / (R * R)))
    return p1, p2


@nb.njit(**_JIT)
def aic_increment(P, A, B, N, dx, mach, om, gl_x, gl_w, la, lc, quartic, coplanar, D):
    """D[n, n] (in/out, complex) += the oscillatory increment D1 of `nonplanar_reference.aic_increment`
    (``quartic`` [5, 5] = nonplanar_reference.QUARTIC, ``coplanar`` = its COPLANAR; ``gl_x`` empty:
    I1, I2 by the exponential fit ``la``, ``lc`` = kernels.LASCHKA_A, LASCHKA_C)."""
    n = dx.size
    binom = np.array([[1.0, 0.0, 0.0, 0.0, 0.0, 0.0], [1.0, 1.0, 0.0, 0.0, 0.0, 0.0],
                      [1.0, 2.0, 1.0, 0.0, 0.0, 0.0], [1.0, 3.0, 3.0, 1.0, 0.0, 0.0],
                      [1.0, 4.0, 6.0, 4.0, 1.0, 0.0], [1.0, 5.0, 10.0, 10.0, 5.0, 1.0]])
    xi = np.array([-1.0, -0.5, 0.0, 0.5, 1.0])
    for i in prange(n):
        p1 = np.empty(5, dtype=np.complex128)
        p2 = np.empty(5, dtype=np.complex128)
        ck = np.empty(5, dtype=np.complex128)
        dk = np.empty(6, dtype=np.complex128)
        La = np.empty(6)
        Lb = np.empty(6)
        for j in range(n):
            mx, my, mz = 0.5 * (A[j, 0] + B[j, 0]), 0.5 * (A[j, 1] + B[j, 1]), 0.5 * (A[j, 2] + B[j, 2])
            sy, sz = B[j, 1] - A[j, 1], B[j, 2] - A[j, 2]
            L = math.sqrt(sy * sy + sz * sz)
            sy, sz = sy / L, sz / L
            e = 0.5 * L
            tl = (B[j, 0] - A[j, 0]) / L
            dxp, dyp, dzp = P[i, 0] - mx, P[i, 1] - my, P[i, 2] - mz
            yb = dyp * sy + dzp * sz
            zb = dxp * N[j, 0] + dyp * N[j, 1] + dzp * N[j, 2]
            T1 = N[i, 0] * N[j, 0] + N[i, 1] * N[j, 1] + N[i, 2] * N[j, 2]
            cop = abs(zb) <= coplanar * e
            for q in range(5):
                if cop and (q == 1 or q == 3):
                    continue
                eta = e * xi[q]
                x0 = dxp - eta * tl
                r1 = math.sqrt((yb - eta) ** 2 + zb * zb)
                p1[q], p2[q] = _increments(x0, r1, mach, om, gl_x, gl_w, la, lc)
            a2 = (p1[0] - 2.0 * p1[2] + p1[4]) / (2.0 * e * e)
            b1 = (p1[4] - p1[0]) / (2.0 * e)
            c0 = p1[2]
            if cop:
                fp = ((yb * yb * a2 + yb * b1 + c0) * 2.0 * e / (yb * yb - e * e)
                      + (0.5 * b1 + yb * a2) * math.log((yb - e) ** 2 / (yb + e) ** 2) + 2.0 * e * a2)
                D[i, j] -= dx[j] / (8.0 * math.pi) * T1 * fp
                continue
            c = abs(zb)
            c2 = c * c
            a = dxp * N[i, 0] + dyp * N[i, 1] + dzp * N[i, 2]
            b = sy * N[i, 1] + sz * N[i, 2]
            J0a = J1a = J2a = J0b = J1b = J2b = 0.0
            for side in range(2):
                t = -e - yb if side == 0 else e - yb
                qq = t * t + c2
                at = math.atan(t / c)
                J0 = at / c
                J1 = 0.5 * math.log(qq)
                J2 = t - c2 * J0
                J3 = 0.5 * t * t - c2 * J1
                Lv = La if side == 0 else Lb
                Lv[0] = t / (2.0 * c2 * qq) + at / (2.0 * c2 * c)
                Lv[1] = -0.5 / qq
                Lv[2] = J0 - c2 * Lv[0]
                Lv[3] = J1 - c2 * Lv[1]
                Lv[4] = J2 - c2 * Lv[2]
                Lv[5] = J3 - c2 * Lv[3]
                if side == 0:
                    J0a, J1a, J2a = J0, J1, J2
                else:
                    J0b, J1b, J2b = J0, J1, J2
            q0 = a2 * yb * yb + b1 * yb + c0
            q1 = 2.0 * a2 * yb + b1
            it1 = q0 * (J0b - J0a) + q1 * (J1b - J1a) + a2 * (J2b - J2a)
            ek = 1.0
            for k in range(5):
                acc = 0.0j
                for q in range(5):
                    acc += quartic[k, q] * p2[q]
                ck[k] = acc / ek
                ek *= e
            for k in range(6):
                dk[k] = 0.0j
            for k in range(5):
                dk[k] += a * ck[k]
                dk[k + 1] -= b * ck[k]
            it2 = 0.0j
            for m in range(6):
                Dm = 0.0j
                for k in range(m, 6):
                    Dm += dk[k] * binom[k, m] * yb ** (k - m)
                it2 += Dm * (Lb[m] - La[m])
            D[i, j] -= dx[j] / (8.0 * math.pi) * (T1 * it1 + zb * it2)
