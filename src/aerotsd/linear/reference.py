"""Slow, obvious NumPy twin of the doublet-lattice influence matrix (``kernels.aic``).

Planar lifting surface z = 0, half wing with its mirror image (symmetric motion), e^{i omega t}.
Normalwash w_i / U = sum_j D_ij dCp_j, dCp = Cp_lower - Cp_upper (Albano & Rodden, AIAA J. 7(2),
1969; the planar kernel of Landahl, AIAA J. 5(5), 1967; the parabolic numerator of Rodden,
Giesing & Kalman, AGARD CP-80, 1971):

* D0 steady: the horseshoe vortex of strength dx_j / 2 on the box's quarter-chord line, evaluated
  in Prandtl-Glauert coordinates (x / beta, y);
* D1 unsteady increment: -(dx_j / 8 pi) FP int_{-e}^{e} P(eta) / (ybar - eta)^2 d eta with
  P = K1 e^{-i omega x0 / U} - K1(omega = 0), P fitted by a parabola through the line's ends and
  midpoint, the finite-part integral taken exactly;
* K1 = -I1(u1, k1) - (M r1 / R) e^{-i k1 u1} / sqrt(1 + u1^2), I1 = int_{u1}^{inf}
  e^{-i k1 u} (1 + u^2)^{-3/2} du, u1 = (M R - x0) / (beta^2 r1), R^2 = x0^2 + beta^2 r1^2,
  k1 = omega r1 / U, r1 = |y0|; I1 by Gauss-Legendre in theta = atan(u) (``landahl_k1``), or, as
  in the production DLM (Rodden, Taylor & McIntosh, J. Aircraft 35(5), 1998), by integrating by
  parts and fitting 1 - u / sqrt(1 + u^2) ~ sum_{n=1}^{11} a_n e^{-n c u} (Laschka 1963, c = 0.372):
  I1 = e^{-i k1 u1} [1 - u1 / sqrt(1 + u1^2) - i k1 sum a_n e^{-n c u1} / (n c + i k1)] for u1 >= 0
  and I1(u1) = 2 Re I1(0) - Re I1(-u1) + i Im I1(-u1) for u1 < 0 (``landahl_k1_series``; exact
  at k1 = 0, tested against the quadrature).
"""

from __future__ import annotations

import numpy as np


def landahl_k1(x0, y0, mach: float, om: float, gl_x: np.ndarray, gl_w: np.ndarray) -> np.ndarray:
    """K1 e^{-i om x0} of the planar kernel (om = omega / U); the limit at r1 = 0 is -2 (x0 > 0), 0."""
    x0 = np.asarray(x0, dtype=float)
    b2 = 1.0 - mach**2
    r1 = np.abs(np.asarray(y0, dtype=float))
    zero = r1 < 1e-12
    r1 = np.where(zero, 1.0, r1)
    R = np.sqrt(x0**2 + b2 * r1**2)
    u1 = (mach * R - x0) / (b2 * r1)
    k1 = om * r1
    th1 = np.arctan(u1)[..., None]
    th = 0.5 * (0.5 * np.pi - th1) * gl_x + 0.5 * (0.5 * np.pi + th1)
    f = np.cos(th) * np.exp(-1j * k1[..., None] * np.tan(th))
    i1 = 0.5 * (0.5 * np.pi - th1[..., 0]) * np.sum(f * gl_w, axis=-1)
    k = -i1 - (mach * r1 / R) * np.exp(-1j * k1 * u1) / np.sqrt(1.0 + u1**2)
    k = np.where(zero, np.where(x0 > 0.0, -2.0, 0.0), k)
    return k * np.exp(-1j * om * x0)


LASCHKA_A = np.array([0.24186198, -2.7918027, 24.991079, -111.59196, 271.43549, -305.75288, -41.18363,
                      545.98537, -644.78155, 328.72755, -64.279511])
LASCHKA_C = 0.372


def i1_series(u1, k1) -> np.ndarray:
    """I1(u1, k1) by the exponential fit (module doc), any sign of u1."""
    u1, k1 = np.broadcast_arrays(np.asarray(u1, float), np.asarray(k1, float))
    n = np.arange(1, LASCHKA_A.size + 1)

    def pos(u, k):
        s = np.sum(LASCHKA_A * np.exp(-n * LASCHKA_C * u[..., None]) / (n * LASCHKA_C + 1j * k[..., None]), axis=-1)
        return np.exp(-1j * k * u) * (1.0 - u / np.sqrt(1.0 + u**2) - 1j * k * s)

    a = pos(np.abs(u1), k1)
    neg = 2.0 * pos(np.zeros_like(u1), k1).real - a.real + 1j * a.imag
    return np.where(u1 >= 0.0, a, neg)


def landahl_k1_series(x0, y0, mach: float, om: float) -> np.ndarray:
    """``landahl_k1`` with I1 from :func:`i1_series` instead of the quadrature."""
    x0 = np.asarray(x0, dtype=float)
    b2 = 1.0 - mach**2
    r1 = np.abs(np.asarray(y0, dtype=float))
    zero = r1 < 1e-12
    r1 = np.where(zero, 1.0, r1)
    R = np.sqrt(x0**2 + b2 * r1**2)
    u1 = (mach * R - x0) / (b2 * r1)
    k1 = om * r1
    k = -i1_series(u1, k1) - (mach * r1 / R) * np.exp(-1j * k1 * u1) / np.sqrt(1.0 + u1**2)
    k = np.where(zero, np.where(x0 > 0.0, -2.0, 0.0), k)
    return k * np.exp(-1j * om * x0)


def steady_k1(x0, y0, mach: float) -> np.ndarray:
    """K1 at omega = 0: -(1 + x0 / R)."""
    R = np.sqrt(np.asarray(x0) ** 2 + (1.0 - mach**2) * np.asarray(y0) ** 2)
    return -(1.0 + np.asarray(x0) / np.maximum(R, 1e-300))


def _segment(P, A, B):
    """w (z-velocity) at planar points P of a unit vortex A -> B, 1/(4 pi) included."""
    r0, r1, r2 = B - A, P - A, P - B
    cz = r1[..., 0] * r2[..., 1] - r1[..., 1] * r2[..., 0]
    n1, n2 = np.linalg.norm(r1, axis=-1), np.linalg.norm(r2, axis=-1)
    dot = (r0[..., 0] * r1[..., 0] + r0[..., 1] * r1[..., 1]) / n1 \
        - (r0[..., 0] * r2[..., 0] + r0[..., 1] * r2[..., 1]) / n2
    with np.errstate(divide="ignore", invalid="ignore"):
        return np.where(np.abs(cz) > 1e-14, dot / cz, 0.0) / (4.0 * np.pi)


def _trailing(P, A, sign):
    """w at P of a unit semi-infinite vortex along +x from A (sign +1 outgoing, -1 incoming)."""
    dx, dy = P[..., 0] - A[..., 0], P[..., 1] - A[..., 1]
    r = np.sqrt(dx**2 + dy**2)
    with np.errstate(divide="ignore", invalid="ignore"):
        return sign * np.where(np.abs(dy) > 1e-14, (1.0 + dx / r) / dy, 0.0) / (4.0 * np.pi)


def horseshoe(P, A, B):
    """w at P of the unit horseshoe +inf -> A -> B -> +inf (planar)."""
    return _trailing(P, A, -1.0) + _segment(P, A, B) + _trailing(P, B, 1.0)


def aic(P, A, B, dx, mach: float, om: float, gl_x=None, gl_w=None) -> np.ndarray:
    """D[n, n] of boxes with collocation points P, doublet lines A -> B and chords dx (module doc);
    I1 by Gauss-Legendre (gl_x, gl_w) or, without them, by the exponential fit."""
    k1f = (lambda x, y: landahl_k1(x, y, mach, om, gl_x, gl_w)) if gl_x is not None and len(gl_x) else \
        (lambda x, y: landahl_k1_series(x, y, mach, om))
    beta = np.sqrt(1.0 - mach**2)
    n = len(dx)
    D = np.zeros((n, n), dtype=complex)
    sc = np.array([1.0 / beta, 1.0])
    for image in (False, True):
        a, b = (B * [1.0, -1.0], A * [1.0, -1.0]) if image else (A, B)   # the image line still runs +y
        D += horseshoe(P[:, None, :] * sc, (a * sc)[None], (b * sc)[None]) * (0.5 * dx)[None, :]
        if om == 0.0:
            continue
        mid = 0.5 * (a + b)
        e = (0.5 * (b[:, 1] - a[:, 1]))[None, :]
        tan_l = ((b[:, 0] - a[:, 0]) / (b[:, 1] - a[:, 1]))[None, :]
        xb = P[:, None, 0] - mid[None, :, 0]
        yb = P[:, None, 1] - mid[None, :, 1]
        Pm, P0, Pp = (k1f(xb - s * e * tan_l, yb - s * e)
                      - steady_k1(xb - s * e * tan_l, yb - s * e, mach) for s in (-1.0, 0.0, 1.0))
        qa = (Pm - 2.0 * P0 + Pp) / (2.0 * e**2)
        qb = (Pp - Pm) / (2.0 * e)
        fp = (yb**2 * qa + yb * qb + P0) * 2.0 * e / (yb**2 - e**2) \
            + (0.5 * qb + yb * qa) * np.log((yb - e) ** 2 / (yb + e) ** 2) + 2.0 * e * qa
        D -= (dx[None, :] / (8.0 * np.pi)) * fp
    return D
