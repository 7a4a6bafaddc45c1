"""Compiled kernels of the TSD residual and the approximate-factorisation (AF) sweeps.

Pure functions over arrays (shapes in each docstring); orchestration lives in `solver.py`, the
slow NumPy twin in `reference.py`. Index conventions (see `grid/README.md`):

* nodes (i, j, k), ``ni x nj x nk``; padded arrays (suffix ``_p``) carry one ghost layer, so
  node (i, j, k) is ``phi_p[i+1, j+1, k+1]``;
* face f of a direction lies between nodes f-1 and f (f = 0 and f = n are boundary faces);
* face kinds: FARFIELD, SYMMETRY, ANTISYMMETRY, INTERFACE (ghost plane filled from outside);
  `GHOST_GAIN` is d(phi_ghost)/d(phi_boundary) used in the implicit operators.

Transformed conservation law (notes §2.2), per unit computational volume::

    R = -(A/J) phi_tt + d/dxi(F1^ - B phi_t) + d/deta(F2^) + d/dzeta(phi_zeta / J)
    F1^ = E J u + F J^2 u^2 + G phi_y^2 + (xi_y/J) phi_y (1 + H J u),   u = phi_xi
    F2^ = phi_y (1 + H phi_x) / J,   phi_y = xi_y phi_xi + phi_eta,  phi_x = J phi_xi

F1^ is a concave quadratic in u (c2 < 0); its Engquist-Osher split (notes §4.2-4.3) is
applied to the whole sheared flux, so the type switch sees the sweep terms. At supersonic free
streams (``cart``) only the Cartesian part E J u + F J^2 u^2 is split and the sweep terms stay
central: there the constant-xi lines of a swept grid are time-like (tan^2 Lambda > M^2 - 1), the
whole-flux switch calls the flow subsonic and the time march stalls or diverges.
"""

from __future__ import annotations

import numba as nb
import numpy as np
from numba import prange

FARFIELD, SYMMETRY, ANTISYMMETRY, INTERFACE = 0, 1, 2, 3
OPEN, WING, WAKE = 0, 1, 2

_JIT = dict(parallel=True, cache=True, fastmath=False, error_model="numpy")


@nb.njit(cache=True, inline="always")
def _ghost_gain(kind):
    """d(ghost)/d(interior node) assumed by the implicit operator at a boundary face. An interface
    ghost is fixed in the residual (filled from the neighbour) but moves with the neighbour's
    next update, which the AF factors do not see: taking half the interior correction (0.5)
    speeds the coupled iteration six times over a fixed ghost (0) on the pitching tail (residual
    drop in 40 internal iterations: 0 -> 470, 0.35 -> 2200, 0.5 -> 4200, 0.75 -> 450, 1 diverges);
    the converged state does not depend on it."""
    if kind == SYMMETRY:
        return 1.0
    if kind == ANTISYMMETRY:
        return -1.0
    if kind == INTERFACE:
        return 0.5
    return 2.0  # far field as linear extrapolation


@nb.njit(**_JIT)
def time_derivatives(phi_p, h1, h2, h3, ct, ctt, dt, phit_p, phitt_p):
    """phi_t and phi_tt on padded arrays from the backward-difference coefficients.

    ct[4], ctt[4]: coefficients of phi^{n+1}, phi^n, phi^{n-1}, phi^{n-2} (notes §3.1).
    """
    n0 = phi_p.shape[0]
    for i in prange(n0):
        for j in range(phi_p.shape[1]):
            for k in range(phi_p.shape[2]):
                a, b, c, d = phi_p[i, j, k], h1[i, j, k], h2[i, j, k], h3[i, j, k]
                phit_p[i, j, k] = (ct[0] * a + ct[1] * b + ct[2] * c + ct[3] * d) / dt
                phitt_p[i, j, k] = (ctt[0] * a + ctt[1] * b + ctt[2] * c + ctt[3] * d) / (dt * dt)


@nb.njit(**_JIT)
def x_fluxes(phi_p, phit_p, xi_p, y_p, J_x, xiy_x, E, F, G, H, B, mach, kind0, kind1, ct0_dt,
             cart, Fx, Px, Mx, Wx, sx0, sx1):
    """Engquist-Osher xi-fluxes (with the -B phi_t part) and their Jacobian coefficients.

    Numerical flux at face f (notes §4.2, coefficients of face f throughout, so a uniform
    stream is preserved where the metrics vary): F_f = g_f(u_f) - gm_f(u_f) + gm_f(u_{f-1}),
    gm_f(v) = c2_f (max(v, u*_f) - u*_f)^2 the supersonic part, u*_f = -c1_f / (2 c2_f).
    Upstream of face 0: the free stream (u = 0) for supersonic inflow; otherwise u_0 itself.
    J_x[ni+1, nj]: J at the xi faces. Out: Fx[ni+1, nj, nk]; Px[f] = slope of the face's own (non-carried) part at u_f over h_f,
    max(a_f(u_f), 0)/h_f for the whole-flux split (0 on boundary faces);
    Mx[f] = min(a_{f+1}(u_f), 0)/h_f, the carried part of face f+1 (Mx[ni] = 0);
    Wx[f] weight of the upstream node in the face phi_t (1 upwind, 0.5 central);
    sx0, sx1[nj, nk] derivative of the boundary-face flux by its interior node.
    ``cart`` (supersonic free streams): the split and the phi_t switch follow the Cartesian part
    E J u + F J^2 u^2 alone (CAP-TSD's E + 2 F phi_x < 0); the sweep terms stay central.
    """
    ni = phi_p.shape[0] - 2
    nj = phi_p.shape[1] - 2
    nk = phi_p.shape[2] - 2
    sub = mach < 1.0
    for j in prange(nj):
        uprev = np.zeros(nk)
        rdy = 1.0 / (y_p[j + 2] - y_p[j])
        hprev = 1.0
        for f in range(ni + 1):
            h = xi_p[f + 1] - xi_p[f]
            J = J_x[f, j]
            xy = xiy_x[f, j]
            c2 = F * J * J + (G + H) * xy * xy
            # the part that is split: the whole flux (default) or its Cartesian part (cart)
            c2s = F * J * J if cart else c2
            for k in range(nk):
                u = (phi_p[f + 1, j + 1, k + 1] - phi_p[f, j + 1, k + 1]) / h
                peL = (phi_p[f, j + 2, k + 1] - phi_p[f, j, k + 1]) * rdy
                peR = (phi_p[f + 1, j + 2, k + 1] - phi_p[f + 1, j, k + 1]) * rdy
                pe = 0.5 * (peL + peR)
                c1 = E * J + xy * xy / J + (2.0 * G + H) * xy * pe
                c0 = G * pe * pe + (xy / J) * pe
                g = c0 + (c1 + c2 * u) * u
                a = c1 + 2.0 * c2 * u
                if f == 0:
                    up = 0.0 if (kind0 == FARFIELD and not sub) else u
                else:
                    up = uprev[k]
                c1s = E * J if cart else c1
                gm = 0.0
                gmc = 0.0
                if c2s < 0.0:
                    us = -c1s / (2.0 * c2s)
                    if u > us:
                        gm = c2s * (u - us) * (u - us)
                    if up > us:
                        gmc = c2s * (up - us) * (up - us)
                as_ = c1s + 2.0 * c2s * u          # slope of the split part at u_f
                ac = c1s + 2.0 * c2s * up          # ... at the upstream state
                asub = a - min(as_, 0.0)           # slope of the face's own (non-carried) part
                w = 1.0 if as_ < 0.0 else 0.5
                Wx[f, j, k] = w
                flux = g - gm + gmc - B * (w * phit_p[f, j + 1, k + 1] + (1.0 - w) * phit_p[f + 1, j + 1, k + 1])
                if f >= 1:
                    Mx[f - 1, j, k] = min(ac, 0.0) / hprev
                if f == 0:
                    Px[f, j, k] = 0.0
                    if kind0 == FARFIELD and sub:
                        # upstream nonreflecting M phi_t - (1-M) phi_x = 0 (notes §5.3) as a flux
                        flux = mach * (1.0 - mach) * phit_p[1, j + 1, k + 1]
                        sx0[j, k] = mach * (1.0 - mach) * ct0_dt
                    else:
                        gg = _ghost_gain(ANTISYMMETRY if kind0 == FARFIELD else kind0)
                        slope = max(asub, 0.0) if kind0 == FARFIELD else a
                        sx0[j, k] = slope * (1.0 - gg) / h - B * ct0_dt * (w * gg + 1.0 - w)
                elif f == ni:
                    Px[f, j, k] = 0.0
                    Mx[f, j, k] = 0.0
                    if kind1 == FARFIELD and sub:
                        # downstream nonreflecting M phi_t + (1+M) phi_x = 0
                        flux = -mach * (1.0 + mach) * phit_p[ni, j + 1, k + 1]
                        sx1[j, k] = -mach * (1.0 + mach) * ct0_dt
                    else:
                        gg = _ghost_gain(kind1)
                        sx1[j, k] = max(asub, 0.0) * (gg - 1.0) / h - B * ct0_dt * (w + (1.0 - w) * gg)
                else:
                    Px[f, j, k] = max(asub, 0.0) / h
                Fx[f, j, k] = flux
                uprev[k] = u
            hprev = h


@nb.njit(**_JIT)
def y_fluxes(phi_p, phit_p, xi_p, y_p, J_y, xiy_y, H, mach, kind0, kind1, ff0, ff1, ct0_dt, Fy, Qy, sy0, sy1):
    """Spanwise fluxes F2^ = phi_y (1 + H phi_x)/J at eta faces, and Jacobian coefficients.

    J_y[ni, nj+1]: J at the eta faces. Out: Fy[ni, nj+1, nk]; Qy[ni, nj+1, nk] = (1 + H phi_x)/(J h); sy0, sy1[ni, nk].
    phi_xi at a face is the mean of the central differences at its two nodes.
    ff0, ff1[ni, nk] (int8): 1 where an interface face is not covered by its neighbour, treated
    there as far field.
    """
    ni = phi_p.shape[0] - 2
    nj = phi_p.shape[1] - 2
    nk = phi_p.shape[2] - 2
    for i in prange(ni):
        rdx = 1.0 / (xi_p[i + 2] - xi_p[i])
        for g in range(nj + 1):
            h = y_p[g + 1] - y_p[g]
            J = J_y[i, g]
            xy = xiy_y[i, g]
            for k in range(nk):
                pL = phi_p[i + 1, g, k + 1]
                pR = phi_p[i + 1, g + 1, k + 1]
                pe = (pR - pL) / h
                pxL = (phi_p[i + 2, g, k + 1] - phi_p[i, g, k + 1]) * rdx
                pxR = (phi_p[i + 2, g + 1, k + 1] - phi_p[i, g + 1, k + 1]) * rdx
                pxi = 0.5 * (pxL + pxR)
                px = J * pxi
                q = (1.0 + H * px) / J
                flux = (xy * pxi + pe) * q
                Qy[i, g, k] = q / h
                if g == 0:
                    if kind0 == FARFIELD or ff0[i, k]:
                        # -phi_y + M (phi_t + phi_x) = 0 on an outer face facing -y
                        flux = mach * (phit_p[i + 1, 1, k + 1] + J * pxR) / J
                        sy0[i, k] = mach * ct0_dt / J
                    else:
                        sy0[i, k] = q / h * (1.0 - _ghost_gain(kind0))
                        if kind0 == SYMMETRY:
                            flux = 0.0  # phi_y = 0 exactly (a mirror ghost alone gives phi_eta = 0)
                    Qy[i, g, k] = 0.0
                elif g == nj:
                    if kind1 == FARFIELD or ff1[i, k]:
                        flux = -mach * (phit_p[i + 1, nj, k + 1] + J * pxL) / J
                        sy1[i, k] = -mach * ct0_dt / J
                    else:
                        sy1[i, k] = q / h * (_ghost_gain(kind1) - 1.0)
                        if kind1 == SYMMETRY:
                            flux = 0.0
                    Qy[i, g, k] = 0.0
                Fy[i, g, k] = flux


@nb.njit(cache=True, inline="always")
def _z_flux(phi_p, phit_p, xi_p, z_p, J, i, j, kf, nk, kc, surf_ij, gam_ij, wup, wlo, upper,
            mach, kind0, kind1, rdx):
    """Flux phi_zeta/J through z face kf, seen from the node above (upper=True) or below."""
    if kf == kc:
        if surf_ij == WING:
            return (wup if upper else wlo) / J
        jump = gam_ij if surf_ij == WAKE else 0.0
        return (phi_p[i + 1, j + 1, kc + 1] - phi_p[i + 1, j + 1, kc] - jump) / ((z_p[kc + 1] - z_p[kc]) * J)
    if kf == 0 and kind0 == FARFIELD:
        px = (phi_p[i + 2, j + 1, 1] - phi_p[i, j + 1, 1]) * rdx * J
        return mach * (phit_p[i + 1, j + 1, 1] + px) / J
    if kf == nk and kind1 == FARFIELD:
        px = (phi_p[i + 2, j + 1, nk] - phi_p[i, j + 1, nk]) * rdx * J
        return -mach * (phit_p[i + 1, j + 1, nk] + px) / J
    return (phi_p[i + 1, j + 1, kf + 1] - phi_p[i + 1, j + 1, kf]) / ((z_p[kf + 1] - z_p[kf]) * J)


@nb.njit(**_JIT)
def residual(phi_p, phit_p, phitt_p, Fx, Fy, xi_p, z_p, dxi, dy, dz, J_n, A, mach, kz0_, kz1_, ffz0, ffz1, kc,
             surf, gam, wup, wlo, R):
    """Residual R[ni, nj, nk] of the TSD equation (time terms included through phi_t, phi_tt).

    surf[ni, nj] (OPEN/WING/WAKE), gam[ni, nj] wake jump, wup/wlo[ni, nj] prescribed
    phi_z = f_x + f_t on the upper/lower side of the mean plane (notes §5.1).
    ffz0, ffz1[ni, nj] (int8): 1 where an interface z face is not covered (far field there).
    """
    ni, nj, nk = R.shape
    for i in prange(ni):
        rdx = 1.0 / (xi_p[i + 2] - xi_p[i])
        for j in range(nj):
            J = J_n[i, j]
            sij = surf[i, j]
            gij = gam[i, j]
            wu = wup[i, j]
            wl = wlo[i, j]
            kz0 = FARFIELD if ffz0[i, j] else kz0_
            kz1 = FARFIELD if ffz1[i, j] else kz1_
            fbot = _z_flux(phi_p, phit_p, xi_p, z_p, J, i, j, 0, nk, kc, sij, gij, wu, wl, True,
                           mach, kz0, kz1, rdx)
            for k in range(nk):
                ftop = _z_flux(phi_p, phit_p, xi_p, z_p, J, i, j, k + 1, nk, kc, sij, gij, wu, wl,
                               False, mach, kz0, kz1, rdx)
                if k == kc:  # the node above the cut sees its own side of the cut
                    fbot = _z_flux(phi_p, phit_p, xi_p, z_p, J, i, j, kc, nk, kc, sij, gij, wu, wl,
                                   True, mach, kz0, kz1, rdx)
                rx = (Fx[i + 1, j, k] - Fx[i, j, k]) / dxi[i]
                ry = (Fy[i, j + 1, k] - Fy[i, j, k]) / dy[j]
                rz = (ftop - fbot) / dz[k]
                R[i, j, k] = -(A / J) * phitt_p[i + 1, j + 1, k + 1] + rx + ry + rz
                fbot = ftop


@nb.njit(**_JIT)
def xi_sweep(rhs, Px, Mx, Wx, sx0, sx1, dxi, J_n, sfac, Bt):
    """Solve L_xi x = rhs along every xi line, in place (rhs[ni, nj, nk] -> x; rhs already s R).

    L_xi = I - s (d/dxi)(EO Jacobian - B phi_t part), s = J sfac; bands i-2 .. i+1 (notes §4.2):
    dF_f = Px[f] (d_f - d_{f-1}) + Mx[f-1] (d_{f-1} - d_{f-2}) - B ct0/dt (phi_t face weights);
    banded LU without pivoting (lower-triangular in supersonic zones).
    """
    ni, nj, nk = rhs.shape
    for j in prange(nj):
        d = np.empty((ni, nk))
        c = np.empty((ni, nk))
        for i in range(ni):
            s = J_n[i, j] * sfac
            sd = s / dxi[i]
            for k in range(nk):
                # right face i+1, left face i
                if i < ni - 1:
                    Pr = Px[i + 1, j, k]
                    wr = Wx[i + 1, j, k]   # supersonic face: phi_t upwinded
                    cu = -sd * (Pr - Bt * (1.0 - wr))
                    dd = -Pr + Mx[i, j, k] - Bt * wr
                else:
                    cu = 0.0
                    dd = sx1[j, k]
                if i > 0:
                    Pl = Px[i, j, k]
                    wl = Wx[i, j, k]
                    dd -= Pl - Bt * (1.0 - wl)
                    b1 = -sd * (-(Mx[i, j, k] if i < ni - 1 else 0.0) + Pl - Mx[i - 1, j, k] + Bt * wl)
                    b2 = -sd * Mx[i - 1, j, k]
                else:
                    dd -= sx0[j, k]
                    b1 = 0.0
                    b2 = 0.0
                dg = 1.0 - sd * dd
                r = rhs[i, j, k]
                if i >= 2:
                    fct = b2 / d[i - 2, k]
                    b1 -= fct * c[i - 2, k]
                    r -= fct * rhs[i - 2, j, k]
                if i >= 1:
                    fct = b1 / d[i - 1, k]
                    dg -= fct * c[i - 1, k]
                    r -= fct * rhs[i - 1, j, k]
                d[i, k] = dg
                c[i, k] = cu
                rhs[i, j, k] = r
        for k in range(nk):
            rhs[ni - 1, j, k] /= d[ni - 1, k]
        for i in range(ni - 2, -1, -1):
            for k in range(nk):
                rhs[i, j, k] = (rhs[i, j, k] - c[i, k] * rhs[i + 1, j, k]) / d[i, k]


@nb.njit(**_JIT)
def eta_sweep(rhs, Qy, sy0, sy1, dy, J_n, sfac):
    """Solve L_eta x = rhs along every eta line in place; L_eta = I - s d/deta (a2 d/deta)."""
    ni, nj, nk = rhs.shape
    for i in prange(ni):
        d = np.empty((nj, nk))
        c = np.empty((nj, nk))
        for j in range(nj):
            sd = J_n[i, j] * sfac / dy[j]
            for k in range(nk):
                qr = Qy[i, j + 1, k]
                ql = Qy[i, j, k]
                dg = 1.0 + sd * (qr + ql)
                if j == 0:
                    dg += sd * sy0[i, k]
                if j == nj - 1:
                    dg -= sd * sy1[i, k]
                r = rhs[i, j, k]
                if j > 0:
                    fct = -sd * ql / d[j - 1, k]
                    dg -= fct * c[j - 1, k]
                    r -= fct * rhs[i, j - 1, k]
                d[j, k] = dg
                c[j, k] = -sd * qr
                rhs[i, j, k] = r
        for k in range(nk):
            rhs[i, nj - 1, k] /= d[nj - 1, k]
        for j in range(nj - 2, -1, -1):
            for k in range(nk):
                rhs[i, j, k] = (rhs[i, j, k] - c[j, k] * rhs[i, j + 1, k]) / d[j, k]


@nb.njit(**_JIT)
def zeta_sweep(rhs, z_p, dz, J_n, sfac, kc, surf, gkap, mach, kz0_, kz1_, ffz0, ffz1, ct0_dt):
    """Solve L_zeta x = rhs along every zeta line in place; the wing cut decouples the sides.

    The wake jump enters implicitly: on a WAKE column, Gamma = kappa * (upstream Gamma), ending
    at the surface jump of the last WING column (Kutta), gkap[ni, nj] = kappa (1 when steady).
    Columns are solved in increasing i at each j, so the upstream increment is known.
    """
    ni, nj, nk = rhs.shape
    z1, z2 = z_p[kc + 1], z_p[kc + 2]
    l1, l2 = z_p[kc], z_p[kc - 1]
    au2 = -z1 / (z2 - z1)      # phi(0+) = au1 phi_kc + au2 phi_kc+1
    au1 = 1.0 - au2
    al2 = -l1 / (l2 - l1)      # phi(0-) = al1 phi_kc-1 + al2 phi_kc-2
    al1 = 1.0 - al2
    for j in prange(nj):
        d = np.empty(nk)
        c = np.empty(nk)
        dgam = 0.0
        for i in range(ni):
            J = J_n[i, j]
            s = J * sfac
            sij = surf[i, j]
            kz0 = FARFIELD if ffz0[i, j] else kz0_
            kz1 = FARFIELD if ffz1[i, j] else kz1_
            if sij == WAKE:
                dgam *= gkap[i, j]
                qc = 1.0 / ((z_p[kc + 1] - z_p[kc]) * J)
                rhs[i, j, kc] += s / dz[kc] * qc * dgam
                rhs[i, j, kc - 1] -= s / dz[kc - 1] * qc * dgam
            for k in range(nk):
                sd = s / dz[k]
                qr = 0.0
                ql = 0.0
                dg = 1.0
                if k < nk - 1:
                    qr = 1.0 / ((z_p[k + 2] - z_p[k + 1]) * J)
                    if k + 1 == kc and sij == WING:
                        qr = 0.0
                elif kz1 == FARFIELD:
                    dg += sd * mach * ct0_dt / J
                else:
                    dg += sd * (1.0 - _ghost_gain(kz1)) / ((z_p[k + 2] - z_p[k + 1]) * J)
                if k > 0:
                    ql = 1.0 / ((z_p[k + 1] - z_p[k]) * J)
                    if k == kc and sij == WING:
                        ql = 0.0
                elif kz0 == FARFIELD:
                    dg += sd * mach * ct0_dt / J
                else:
                    dg += sd * (1.0 - _ghost_gain(kz0)) / ((z_p[k + 1] - z_p[k]) * J)
                dg += sd * (qr + ql)
                r = rhs[i, j, k]
                if k > 0:
                    fct = -sd * ql / d[k - 1]
                    dg -= fct * c[k - 1]
                    r -= fct * rhs[i, j, k - 1]
                d[k] = dg
                c[k] = -sd * qr
                rhs[i, j, k] = r
            rhs[i, j, nk - 1] /= d[nk - 1]
            for k in range(nk - 2, -1, -1):
                rhs[i, j, k] = (rhs[i, j, k] - c[k] * rhs[i, j, k + 1]) / d[k]
            if sij == WING:
                dgam = (au1 * rhs[i, j, kc] + au2 * rhs[i, j, kc + 1]
                        - al1 * rhs[i, j, kc - 1] - al2 * rhs[i, j, kc - 2])
            elif sij == OPEN:
                dgam = 0.0


@nb.njit(**_JIT)
def scaled_copy(R, J_n, sfac, out):
    """out = s R with s = J sfac at every node (the right-hand side of the AF step)."""
    ni, nj, nk = R.shape
    for i in prange(ni):
        for j in range(nj):
            s = J_n[i, j] * sfac
            for k in range(nk):
                out[i, j, k] = s * R[i, j, k]


@nb.njit(**_JIT)
def add_update(phi_p, dphi):
    """phi += dphi on the interior of a padded array."""
    ni, nj, nk = dphi.shape
    for i in prange(ni):
        for j in range(nj):
            for k in range(nk):
                phi_p[i + 1, j + 1, k + 1] += dphi[i, j, k]


@nb.njit(**_JIT)
def surface_values(phi_p, z_p, kc, out_up, out_lo):
    """phi extrapolated linearly to z = 0+ and z = 0- from the two nodes each side [ni, nj]."""
    ni = phi_p.shape[0] - 2
    nj = phi_p.shape[1] - 2
    z1, z2 = z_p[kc + 1], z_p[kc + 2]
    l1, l2 = z_p[kc], z_p[kc - 1]
    for i in prange(ni):
        for j in range(nj):
            a = phi_p[i + 1, j + 1, kc + 1]
            b = phi_p[i + 1, j + 1, kc + 2]
            out_up[i, j] = a - z1 * (b - a) / (z2 - z1)
            a = phi_p[i + 1, j + 1, kc]
            b = phi_p[i + 1, j + 1, kc - 1]
            out_lo[i, j] = a - l1 * (b - a) / (l2 - l1)


@nb.njit(**_JIT)
def convect_wake(gam, jump, surf, xphys, hist1, hist2, hist3, ct, dt, steady, gkap):
    """Wake jump transport Gamma_t + Gamma_x = 0, implicit upwind in x (notes §5.2).

    gam[ni, nj] updated in place on WAKE cells; a wake cell's upstream value is the surface
    jump of a WING cell (Kutta condition) or the previous wake cell. xphys[ni, nj] node x.
    hist*: Gamma at earlier time levels; steady: Gamma_x = 0 (dt -> infinity).
    gkap[ni, nj] out: d(Gamma_i)/d(Gamma_upstream), used by the implicit zeta sweep.
    """
    ni, nj = gam.shape
    for j in prange(nj):
        for i in range(1, ni):
            if surf[i, j] != WAKE:
                continue
            up = jump[i - 1, j] if surf[i - 1, j] == WING else gam[i - 1, j]
            if steady:
                gam[i, j] = up
                gkap[i, j] = 1.0
            else:
                rdx = 1.0 / (xphys[i, j] - xphys[i - 1, j])
                past = (ct[1] * hist1[i, j] + ct[2] * hist2[i, j] + ct[3] * hist3[i, j]) / dt
                gam[i, j] = (up * rdx - past) / (ct[0] / dt + rdx)
                gkap[i, j] = rdx / (ct[0] / dt + rdx)
