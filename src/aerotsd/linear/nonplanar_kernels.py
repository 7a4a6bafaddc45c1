"""Compiled influence matrix of the non-planar steady lattice; the formulas and their sources are
in `nonplanar_reference.py` (the NumPy twin, tested against this to round-off)."""

from __future__ import annotations

import math

import numba as nb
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
