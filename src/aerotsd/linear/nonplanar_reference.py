"""Slow, obvious NumPy twin of the non-planar lattice's influence matrix (``nonplanar_kernels.aic``,
steady, and ``nonplanar_kernels.aic_increment``, the oscillatory increment: second section).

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


# --- oscillatory increment (k > 0) ---------------------------------------------------------------
#
# D = D0 + D1, D0 the steady horseshoe above, D1 the increment of the non-planar kernel of Landahl
# (AIAA J. 5(5), 1967) in the form of Albano & Rodden (1969, eqs. 6-9), e^{i omega t}:
#
#   D1_ij = -(dx_j / 8 pi) int_{-e}^{e} [P1 T1 + P2 T2] / r1^2 d eta,
#   P1 = K1 e^{-i om x0} - K10,   P2 = K2 e^{-i om x0} - K20,   om = omega / U,
#   K1 = -I1 - (M r1 / R) e^{-i k1 u1} / sqrt(1 + u1^2),
#   K2 = 3 I2 + i k1 M^2 r1^2 e^{-i k1 u1} / (R^2 sqrt(1 + u1^2))
#        + (M r1 / R) [(1 + u1^2) beta^2 r1^2 / R^2 + 2 + M r1 u1 / R] e^{-i k1 u1} / (1 + u1^2)^{3/2},
#   I_n = int_{u1}^inf e^{-i k1 u} (1 + u^2)^{-(2n+1)/2} du (Gauss-Legendre in theta = atan u),
#   K10 = -(1 + x0 / R),   K20 = 2 + (x0 / R)(2 + beta^2 r1^2 / R^2)   (the steady kernel, whose
#   integral is the horseshoe D0: tested against Biot-Savart),
#   T1 = n_r . n_s,   T2 = (r . n_r)(r . n_s) / r1^2,   r the (y, z) offset of the receiving point,
#
# eta along the sending line from its mid-point (direction s), r1^2 = (ybar - eta)^2 + zbar^2 with
# ybar = (P - mid) . s, zbar = (P - mid) . n_s. As Rodden, Giesing & Kalman (J. Aircraft 9(1),
# 1972): P1 by a parabola through eta = -e, 0, e and P2 by a quartic through eta = -e, -e/2, 0,
# e/2, e, integrated exactly (arctan / log forms); a coplanar receiving point (zbar = 0: T2 = 0)
# takes the planar finite-part formula of the planar lattice (reference.py), so that the planar
# limit is that method to round-off.

# quartic through xi = -1, -1/2, 0, 1/2, 1: coefficients c_k of xi^k = QUARTIC @ values
QUARTIC = np.linalg.inv(np.vander(np.array([-1.0, -0.5, 0.0, 0.5, 1.0]), 5, increasing=True))
COPLANAR = 1e-9     # |zbar| below this fraction of the half line e: coplanar


def i12_series(u1, k1):
    """(I1, I2)(u1, k1) = int_u1^inf e^{-i k1 u} (1 + u^2)^{-3/2, -5/2} du by Laschka's exponential
    fit F(u) = 1 - u / sqrt(1 + u^2) ~ sum a_n e^{-n c u} (u >= 0; ``reference.LASCHKA_A``), the
    production form of the doublet lattice (Rodden, Giesing & Kalman 1972). With -F' = (1 + u^2)^{-3/2},
    parts give I1 = e^{-i k1 u1} [F(u1) - i k1 S1], and from (1 + u^2)^{-5/2} =
    [d/du (u (1 + u^2)^{-3/2}) + 2 (1 + u^2)^{-3/2}] / 3
        3 I2 = 2 I1 - e^{-i k1 u1} u1 (1 + u1^2)^{-3/2} + i k1 K,
        K = int_u1^inf e^{-i k1 u} u (1 + u^2)^{-3/2} du = e^{-i k1 u1} [u1 F(u1) + S1 - i k1 (u1 S1 + S2)],
    S_m = sum a_n e^{-n c u1} / (n c + i k1)^m. For u1 < 0 (even integrands) I(u1) = 2 Re I(0) - conj I(-u1)."""
    from .reference import LASCHKA_A, LASCHKA_C

    u1, k1 = np.broadcast_arrays(np.asarray(u1, float), np.asarray(k1, float))
    n = np.arange(1, LASCHKA_A.size + 1)

    def pos(u, k):
        sn = n * LASCHKA_C + 1j * k[..., None]
        t = LASCHKA_A * np.exp(-n * LASCHKA_C * u[..., None]) / sn
        s1, s2 = t.sum(axis=-1), (t / sn).sum(axis=-1)
        ex = np.exp(-1j * k * u)
        f = 1.0 - u / np.sqrt(1.0 + u**2)
        i1 = ex * (f - 1j * k * s1)
        kk = ex * (u * f + s1 - 1j * k * (u * s1 + s2))
        return i1, (2.0 * i1 - ex * u / (1.0 + u**2) ** 1.5 + 1j * k * kk) / 3.0

    a1, a2 = pos(np.abs(u1), k1)
    z1, z2 = pos(np.zeros_like(u1), k1)
    neg = u1 < 0.0
    return (np.where(neg, 2.0 * z1.real - np.conj(a1), a1), np.where(neg, 2.0 * z2.real - np.conj(a2), a2))


def kernel_increments(x0, r1, mach: float, om: float, gl_x, gl_w):
    """(P1, P2) of the module section above at offsets x0 and radial distances r1 (arrays); at
    r1 = 0 (coplanar, on the line) P1 is its limit -2 (e^{-i om x0} - 1) for x0 > 0, 0 behind,
    and P2 is 0 (its T2 factor vanishes there). The integrals I1, I2 by ``gl_x, gl_w``
    Gauss-Legendre points in theta = atan u, or (``gl_x`` None or empty) by :func:`i12_series`."""
    x0 = np.asarray(x0, dtype=float)
    r1 = np.asarray(r1, dtype=float)
    zero = r1 < 1e-12
    r = np.where(zero, 1.0, r1)
    b2 = 1.0 - mach**2
    R = np.sqrt(x0**2 + b2 * r**2)
    u1 = (mach * R - x0) / (b2 * r)
    k1 = om * r
    if gl_x is None or len(gl_x) == 0:
        i1, i2 = i12_series(u1, k1)
    else:
        th1 = np.arctan(u1)[..., None]
        half = 0.5 * (0.5 * np.pi - th1)
        th = half * gl_x + 0.5 * (0.5 * np.pi + th1)
        ph = np.exp(-1j * k1[..., None] * np.tan(th))
        i1 = half[..., 0] * np.sum(gl_w * np.cos(th) * ph, axis=-1)
        i2 = half[..., 0] * np.sum(gl_w * np.cos(th) ** 3 * ph, axis=-1)
    e1 = np.exp(-1j * k1 * u1)
    s = np.sqrt(1.0 + u1**2)
    k1v = -i1 - (mach * r / R) * e1 / s
    k2v = (3.0 * i2 + 1j * k1 * mach**2 * r**2 * e1 / (R**2 * s)
           + (mach * r / R) * ((1.0 + u1**2) * b2 * r**2 / R**2 + 2.0 + mach * r * u1 / R) * e1 / s**3)
    ex = np.exp(-1j * om * x0)
    p1 = k1v * ex + (1.0 + x0 / R)
    p2 = k2v * ex - (2.0 + (x0 / R) * (2.0 + b2 * r**2 / R**2))
    p1 = np.where(zero, np.where(x0 > 0.0, -2.0 * (ex - 1.0), 0.0), p1)
    p2 = np.where(zero, 0.0, p2)
    return p1, p2


def _j(t, c):
    """J0..J3 of int t^n / (t^2 + c^2) dt and L0..L5 of int t^n / (t^2 + c^2)^2 dt at t (c > 0)."""
    q = t * t + c * c
    J0 = np.arctan(t / c) / c
    J1 = 0.5 * np.log(q)
    J2 = t - c * c * J0
    J3 = 0.5 * t * t - c * c * J1
    L0 = t / (2.0 * c * c * q) + np.arctan(t / c) / (2.0 * c**3)
    L1 = -0.5 / q
    L2 = J0 - c * c * L0
    L3 = J1 - c * c * L1
    L4 = J2 - c * c * L2
    L5 = J3 - c * c * L3
    return (J0, J1, J2), (L0, L1, L2, L3, L4, L5)


def aic_increment(P, A, B, N, dx, mach: float, om: float, gl_x, gl_w) -> np.ndarray:
    """D1 [n, n] (complex): the oscillatory increment of the non-planar lattice (section above)."""
    from math import comb

    n = len(dx)
    mid = 0.5 * (A + B)
    sv = B - A
    sv[:, 0] = 0.0
    L = np.linalg.norm(sv, axis=1)
    sh = sv / L[:, None]
    e = 0.5 * L
    tl = (B[:, 0] - A[:, 0]) / L
    d = P[:, None, :] - mid[None, :, :]                        # [i, j, 3]
    yb = np.einsum("ijk,jk->ij", d, sh)
    zb = np.einsum("ijk,jk->ij", d, N)
    a = np.einsum("ijk,ik->ij", d, N)                          # (P - mid) . n_r
    b = np.einsum("jk,ik->ij", sh, N)                          # s . n_r
    T1 = N @ N.T                                               # n_r . n_s [i, j]
    E = np.broadcast_to(e[None, :], (n, n))
    xi = np.array([-1.0, -0.5, 0.0, 0.5, 1.0])
    eta = E[..., None] * xi                                    # [i, j, 5]
    x0 = d[..., 0][..., None] - eta * tl[None, :, None]
    r1 = np.sqrt((yb[..., None] - eta) ** 2 + zb[..., None] ** 2)
    p1, p2 = kernel_increments(x0, r1, mach, om, gl_x, gl_w)
    A2 = (p1[..., 0] - 2.0 * p1[..., 2] + p1[..., 4]) / (2.0 * E**2)
    B1 = (p1[..., 4] - p1[..., 0]) / (2.0 * E)
    C0 = p1[..., 2]
    cop = np.abs(zb) <= COPLANAR * E
    # coplanar: finite-part integral of the parabola over (ybar - eta)^2 (reference.aic)
    with np.errstate(divide="ignore", invalid="ignore"):
        fp = ((yb**2 * A2 + yb * B1 + C0) * 2.0 * E / (yb**2 - E**2)
              + (0.5 * B1 + yb * A2) * np.log((yb - E) ** 2 / (yb + E) ** 2) + 2.0 * E * A2)
    # non-coplanar: exact integrals of the parabola and of the quartic x (a - b eta)
    c = np.where(cop, 1.0, np.abs(zb))
    t1, t2 = -E - yb, E - yb
    (J0a, J1a, J2a), La = _j(t1, c)
    (J0b, J1b, J2b), Lb = _j(t2, c)
    q0, q1, q2 = A2 * yb**2 + B1 * yb + C0, 2.0 * A2 * yb + B1, A2
    it1 = q0 * (J0b - J0a) + q1 * (J1b - J1a) + q2 * (J2b - J2a)
    ck = np.einsum("kq,ijq->ijk", QUARTIC, p2) / E[..., None] ** np.arange(5)   # of eta^k
    dk = np.zeros(ck.shape[:2] + (6,), dtype=complex)
    dk[..., :5] += a[..., None] * ck
    dk[..., 1:] -= b[..., None] * ck
    it2 = np.zeros((n, n), dtype=complex)
    for m in range(6):
        Dm = sum(dk[..., k] * comb(k, m) * yb ** (k - m) for k in range(m, 6))
        it2 += Dm * (Lb[m] - La[m])
    it2 *= np.where(cop, 0.0, zb)
    integral = np.where(cop, T1 * fp, T1 * it1 + it2)
    return -(dx[None, :] / (8.0 * np.pi)) * integral
