"""Slow, obvious NumPy twin of the non-planar steady lattice's influence matrix
(``nonplanar_kernels.aic``).

Steady (k = 0) limit of the doublet lattice on surfaces of any orientation: a horseshoe vortex on
each box's quarter-chord line A -> B with trailing legs from A and B to downstream infinity along
+x (Albano & Rodden, AIAA J. 7(2), 1969, eqs. 21-23 at omega = 0; Rodden, Giesing & Kalman,
J. Aircraft 9(1), 1972, for the non-planar geometry). Compressibility by Prandtl-Glauert: the
incompressible Biot-Savart law is evaluated in (x / beta, y, z), beta = sqrt(1 - M^2); the
normals have no x component (chords along +x), so the normalwash is unchanged by the stretch.

    w_i / U = sum_j D_ij dCp_j,   D_ij = (dx_j / 2) v(P_i; A_j, B_j) . n_i,

v the velocity of the unit horseshoe (Biot-Savart, 1 / (4 pi) included), dCp_j the pressure jump
pushing along n_j (Cp on the -n side minus Cp on the +n side), Gamma_j / U = dCp_j dx_j / 2.
A point on a vortex line or its extension gets no velocity from that line (the finite segment's
field vanishes on its extension; on the line itself it is the principal value 0).
"""

from __future__ import annotations

import numpy as np

# |r1 x r2| below this fraction of |r1| |r2| (sine of the angle at P): P on the line
COLLINEAR = 1e-12


def segment(P, A, B):
    """Velocity [..., 3] at P of a unit vortex segment A -> B (Biot-Savart)."""
    r0, r1, r2 = B - A, P - A, P - B
    c = np.cross(r1, r2)
    c2 = np.sum(c * c, axis=-1)
    n1, n2 = np.linalg.norm(r1, axis=-1), np.linalg.norm(r2, axis=-1)
    ok = c2 > (COLLINEAR * n1 * n2) ** 2
    with np.errstate(divide="ignore", invalid="ignore"):
        f = (np.sum(r0 * r1, axis=-1) / n1 - np.sum(r0 * r2, axis=-1) / n2) / (4.0 * np.pi * c2)
    return np.where(ok[..., None], f[..., None] * c, 0.0)


def trailing(P, A, sign):
    """Velocity at P of a unit semi-infinite vortex from A to +inf along +x (sign +1; -1: inbound)."""
    r = P - A
    e = np.zeros_like(r)
    e[..., 0] = 1.0
    c = np.cross(e, r)
    c2 = np.sum(c * c, axis=-1)
    nr = np.linalg.norm(r, axis=-1)
    ok = c2 > (COLLINEAR * nr) ** 2
    with np.errstate(divide="ignore", invalid="ignore"):
        f = sign * (1.0 + r[..., 0] / nr) / (4.0 * np.pi * c2)
    return np.where(ok[..., None], f[..., None] * c, 0.0)


def horseshoe(P, A, B):
    """Velocity at P of the unit horseshoe +inf -> A -> B -> +inf."""
    return trailing(P, A, -1.0) + segment(P, A, B) + trailing(P, B, 1.0)


def aic(P, A, B, N, dx, mach: float) -> np.ndarray:
    """D[n, n] (module doc) of boxes: collocation P[n, 3], vortex lines A -> B [n, 3], unit
    normals N[n, 3] at the collocation points, box chords dx[n]; Mach number ``mach`` < 1."""
    sc = np.array([1.0 / np.sqrt(1.0 - mach**2), 1.0, 1.0])
    v = horseshoe((P * sc)[:, None, :], (A * sc)[None], (B * sc)[None])
    return np.einsum("ijk,ik->ij", v, N) * (0.5 * np.asarray(dx))[None, :]
