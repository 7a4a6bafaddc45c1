"""Slow, obvious NumPy twin of the TSD residual and of the AF step, for tests only.

Written from the equations in the `kernels` docstrings and the notes (§2-§5), vectorised over
the whole grid one direction at a time; it never calls a numba kernel. Differences from the
fast path on purpose: F1^ is evaluated from its definition (not from c0, c1, c2), its
supersonic EO part from the vertex form ``a^2 / (4 c2)``, the surface extrapolation from
Lagrange weights, and the AF factors are assembled as sparse matrices (face-flux Jacobian
times a divergence matrix, the wake-jump chain as an explicit matrix) and solved by
`scipy.sparse.linalg.spsolve`.

State is read from a `BlockSolver` (phi_p interior, hist, gam, gam_hist, wup, wlo, grid,
coefficients, face kinds) and never written: where `BlockSolver.compute_residual`
updates ``gam``, ``gkap``, the ghost layers and its work arrays in place, these functions work
on copies. Interface faces are not supported (their ghost edges depend on fill history).

Shapes: nodes ``ni x nj x nk``; padded arrays ``(ni+2) x (nj+2) x (nk+2)``; xi/eta/zeta face
arrays have ``ni+1`` / ``nj+1`` / ``nk+1`` along their own direction.
"""

from __future__ import annotations

import numpy as np
import scipy.sparse as sp
from scipy.sparse.linalg import spsolve

from .kernels import ANTISYMMETRY, FARFIELD, INTERFACE, SYMMETRY, WAKE, WING

# d(phi_ghost)/d(phi_boundary node) per face kind; far field = linear extrapolation
GAIN = {SYMMETRY: 1.0, ANTISYMMETRY: -1.0, FARFIELD: 2.0}


# ---------------------------------------------------------------------------------------------
# state: ghosts, time derivatives, wake jump
# ---------------------------------------------------------------------------------------------

def _kinds(solver) -> list[int]:
    kinds = [int(k) for k in solver.kind_effective]
    if INTERFACE in kinds:
        raise NotImplementedError("reference: interface faces are not supported")
    return kinds


def _ghosted(solver) -> np.ndarray:
    """Copy of phi_p [ni+2, nj+2, nk+2] with ghost layers from the face kinds.

    Axes are filled in order x, y, z, each over its whole plane (so later axes fill corners
    from the ghosts of earlier ones). Supersonic free stream: phi = 0 on the upstream face.
    """
    p = solver.phi_p.copy()
    kinds = _kinds(solver)
    sup = solver.c.mach >= 1.0
    for axis in range(3):
        v = np.moveaxis(p, axis, 0)                       # view
        for side, (g, b, b2) in enumerate(((0, 1, 2), (-1, -2, -3))):
            kind = kinds[2 * axis + side]
            if kind == FARFIELD and sup and axis == 0 and side == 0:
                kind = ANTISYMMETRY
            if kind == SYMMETRY:
                v[g] = v[b]
            elif kind == ANTISYMMETRY:
                v[g] = -v[b]
            else:
                v[g] = 2.0 * v[b] - v[b2]
    return p


def _time_terms(solver, p, dt, scheme, steady):
    """phi_t, phi_tt [padded] by backward differences over phi^{n+1}, phi^n, phi^{n-1}, phi^{n-2}."""
    if steady:
        return np.zeros_like(p), np.zeros_like(p)
    levels = [p, *solver.hist]
    phit = sum(c * q for c, q in zip(scheme.ct, levels)) / dt
    phitt = sum(c * q for c, q in zip(scheme.ctt, levels)) / dt**2
    return phit, phitt


def _surface_weights(grid):
    """Lagrange weights of linear extrapolation to z = 0: upper (kc, kc+1), lower (kc-1, kc-2)."""
    z, kc = grid.z, grid.kc
    z1, z2 = z[kc], z[kc + 1]
    l1, l2 = z[kc - 1], z[kc - 2]
    return (z2 / (z2 - z1), -z1 / (z2 - z1)), (l2 / (l2 - l1), -l1 / (l2 - l1))


def reference_wake(solver, dt, scheme, steady):
    """Wake jump after the Kutta/convection update: (gam[ni, nj], gkap[ni, nj]), copies.

    Kutta: the first wake cell's upstream value is the extrapolated surface jump of the last
    wing cell. Gamma_t + Gamma_x = 0 implicit backward in x (steady: Gamma_x = 0); gkap is
    d(Gamma_i)/d(Gamma_upstream). Non-wake entries of gam are left as they are.
    """
    g = solver.grid
    kc = g.kc
    phi = solver.phi_p[1:-1, 1:-1, 1:-1]
    (u1, u2), (l1, l2) = _surface_weights(g)
    jump = (u1 * phi[:, :, kc] + u2 * phi[:, :, kc + 1]) - (l1 * phi[:, :, kc - 1] + l2 * phi[:, :, kc - 2])
    gam = solver.gam.copy()
    gkap = np.zeros_like(gam)
    x = g.x_nodes()
    for i in range(1, g.ni):                               # marches downstream, vector over j
        wake = g.surf[i] == WAKE
        up = np.where(g.surf[i - 1] == WING, jump[i - 1], gam[i - 1])
        if steady:
            gam[i, wake] = up[wake]
            gkap[i, wake] = 1.0
            continue
        rdx = 1.0 / (x[i] - x[i - 1])
        past = sum(c * h[i] for c, h in zip(scheme.ct[1:], solver.gam_hist)) / dt
        # (ct0 G + past dt)/dt + (G - up) rdx = 0
        diag = scheme.ct[0] / dt + rdx
        gam[i, wake] = ((up * rdx - past) / diag)[wake]
        gkap[i, wake] = (rdx / diag)[wake]
    return gam, gkap


# ---------------------------------------------------------------------------------------------
# face fluxes and their Jacobian coefficients
# ---------------------------------------------------------------------------------------------

def _x_faces(solver, p, phit, ct0_dt):
    """xi-face EO fluxes Fx[ni+1, nj, nk] and their derivatives.

    Returns Fx, Pf, Mf (slopes of the own and the carried part over h, zero on boundary faces), w (weight of the
    upstream node in the phi_t face value), sx0, sx1 [nj, nk] (boundary-face flux by its node).
    """
    g, c = solver.grid, solver.c
    kinds = _kinds(solver)
    mach, sub = c.mach, c.mach < 1.0
    ni = g.ni
    h = np.diff(g.xi_p)[:, None, None]
    u = np.diff(p[:, 1:-1, 1:-1], axis=0) / h                           # phi_xi at faces
    pe_n = (p[:, 2:, 1:-1] - p[:, :-2, 1:-1]) / (g.y_p[2:] - g.y_p[:-2])[None, :, None]
    pe = 0.5 * (pe_n[:-1] + pe_n[1:])                                   # phi_eta at faces
    J = g.J_x[:, :, None]
    xy = g.xiy_x[:, :, None]
    px, py = J * u, xy * u + pe                                         # phi_x, phi_y
    # F1^ = f1 + (xi_y/J) f2 (notes §2.2) and a = dF1^/dphi_xi at fixed phi_eta
    F1 = c.E * px + c.F * px**2 + c.G * py**2 + (xy / J) * py * (1.0 + c.H * px)
    a = c.E * J + 2.0 * c.F * J * px + 2.0 * c.G * xy * py + (xy / J) * (xy * (1.0 + c.H * px) + c.H * J * py)
    c2 = c.F * J**2 + (c.G + c.H) * xy**2                              # F1^ = ... + c2 u^2
    if solver.cartesian_switch:
        # supersonic free stream: split only the Cartesian part E phi_x + F phi_x^2 (CAP-TSD)
        c2 = c.F * J**2 * np.ones_like(a)
        a_split = c.E * J + 2.0 * c.F * J * px
    else:
        a_split = a
    sup = a_split < 0.0
    c2s = np.where(c2 < 0.0, c2, -1.0)
    # EO supersonic part g_-(u) = g(u) - g(u*) = c2 (u - u*)^2 = a^2/(4 c2) past the vertex
    gm = np.where(sup & (c2 < 0.0), a_split**2 / (4.0 * c2s), 0.0)
    a_own = a - np.minimum(a_split, 0.0)                               # slope of F1^ - g_-
    w = np.where(sup, 1.0, 0.5)                                        # upwind / central phi_t
    phit_face = w * phit[:-1, 1:-1, 1:-1] + (1.0 - w) * phit[1:, 1:-1, 1:-1]
    # the carried part uses face f's own coefficients at the upstream state u_{f-1};
    # upstream of face 0: the free stream (0) for supersonic inflow, else u_0 (central flux)
    u0 = np.zeros_like(u[:1]) if (kinds[0] == FARFIELD and not sub) else u[:1]
    u_up = np.concatenate((u0, u[:-1]))
    a_up = a_split + 2.0 * c2 * (u_up - u)                              # split slope at u_{f-1}
    gm_in = np.where((a_up < 0.0) & (c2 < 0.0), a_up**2 / (4.0 * c2s), 0.0)
    Fx = F1 - gm + gm_in - c.B * phit_face
    # boundary faces (notes §5.3 as fluxes: E phi_x - B phi_t with phi_x from the condition)
    if kinds[0] == FARFIELD and sub:     # M phi_t - (1-M) phi_x = 0
        Fx[0] = mach * (1.0 - mach) * phit[1, 1:-1, 1:-1]
        sx0 = np.full(Fx.shape[1:], mach * (1.0 - mach) * ct0_dt)
    else:                                # ghost-based (supersonic inflow: phi = 0 antimirror)
        gg = GAIN[ANTISYMMETRY if kinds[0] == FARFIELD else kinds[0]]
        slope = np.maximum(a_own[0], 0.0) if kinds[0] == FARFIELD else a[0]
        sx0 = slope * (1.0 - gg) / h[0] - c.B * ct0_dt * (w[0] * gg + 1.0 - w[0])
    if kinds[1] == FARFIELD and sub:     # M phi_t + (1+M) phi_x = 0
        Fx[ni] = -mach * (1.0 + mach) * phit[ni, 1:-1, 1:-1]
        sx1 = np.full(Fx.shape[1:], -mach * (1.0 + mach) * ct0_dt)
    else:
        gg = GAIN[kinds[1]]
        sx1 = np.maximum(a_own[ni], 0.0) * (gg - 1.0) / h[ni] - c.B * ct0_dt * (w[ni] + (1.0 - w[ni]) * gg)
    Pf = np.maximum(a_own, 0.0) / h
    Pf[[0, ni]] = 0.0
    # Mf[f] = carried coefficient of face f+1, min(a_{f+1}(u_f), 0)/h_f; Mf[ni] = 0
    Mf = np.zeros_like(a)
    Mf[:-1] = np.minimum(a_up[1:], 0.0) / h[:-1]
    return Fx, Pf, Mf, w, sx0, sx1


def _y_faces(solver, p, phit, ct0_dt):
    """eta-face fluxes Fy[ni, nj+1, nk] = phi_y (1 + H phi_x)/J; Qy = a2/h (0 on boundary
    faces); sy0, sy1 [ni, nk] boundary-face flux by its node."""
    g, c = solver.grid, solver.c
    kinds = _kinds(solver)
    nj = g.nj
    h = np.diff(g.y_p)[None, :, None]
    pe = np.diff(p[1:-1, :, 1:-1], axis=1) / h
    pxi_n = (p[2:, :, 1:-1] - p[:-2, :, 1:-1]) / (g.xi_p[2:] - g.xi_p[:-2])[:, None, None]
    pxi = 0.5 * (pxi_n[:, :-1] + pxi_n[:, 1:])
    J = g.J_y[:, :, None]
    xy = g.xiy_y[:, :, None]
    a2 = (1.0 + c.H * J * pxi) / J
    Fy = (xy * pxi + pe) * a2
    Qy = a2 / h
    # lateral far field phi_y -+ M (phi_t + phi_x) = 0 on faces facing -y / +y
    sides = ((0, 1, +1.0, kinds[2], lambda q, gg: q * (1.0 - gg)),
             (nj, nj, -1.0, kinds[3], lambda q, gg: q * (gg - 1.0)))
    s_out = []
    for f, n, sign, kind, dflux in sides:
        Jb = g.J_y[:, f][:, None]
        if kind == FARFIELD:
            Fy[:, f] = sign * c.mach * (phit[1:-1, n, 1:-1] + Jb * pxi_n[:, n]) / Jb
            s_out.append(np.full((g.ni, g.nk), sign * c.mach * ct0_dt / Jb))
        else:
            s_out.append(dflux(Qy[:, f], GAIN[kind]))
            if kind == SYMMETRY:
                Fy[:, f] = 0.0   # symmetry plane: phi_y = 0 (notes §5.3)
    Qy[:, [0, nj]] = 0.0
    return Fy, Qy, s_out[0], s_out[1]


def _z_faces(solver, p, phit, gam):
    """zeta-face fluxes phi_zeta/J: (Fbot, Ftop)[ni, nj, nk] as seen from each node.

    The mean-plane face kc (nodes kc-1 below, kc above) is two-sided: on WING columns the
    prescribed slopes wup/J (from above) and wlo/J (from below); on WAKE columns the flux
    across the cut of the jump, (phi_kc - phi_kc-1 - Gamma)/(dz J). Top/bottom far field:
    phi_z +- M (phi_t + phi_x) = 0.
    """
    g, c = solver.grid, solver.c
    kinds = _kinds(solver)
    kc, nk = g.kc, g.nk
    J = g.J_n[:, :, None]
    hz = np.diff(g.z_p)[None, None, :]
    Fz = np.diff(p[1:-1, 1:-1, :], axis=2) / (hz * J)                   # [ni, nj, nk+1]
    px_n = (p[2:, 1:-1, 1:-1] - p[:-2, 1:-1, 1:-1]) / (g.xi_p[2:] - g.xi_p[:-2])[:, None, None] * J
    if kinds[4] == FARFIELD:
        Fz[:, :, 0] = c.mach * (phit[1:-1, 1:-1, 1] + px_n[:, :, 0]) / J[:, :, 0]
    if kinds[5] == FARFIELD:
        Fz[:, :, nk] = -c.mach * (phit[1:-1, 1:-1, nk] + px_n[:, :, -1]) / J[:, :, 0]
    wake = g.surf == WAKE
    wing = g.surf == WING
    Fz[:, :, kc] -= np.where(wake, gam, 0.0) / (hz[0, 0, kc] * J[:, :, 0])
    Fbot, Ftop = Fz[:, :, :-1].copy(), Fz[:, :, 1:].copy()
    Jw = J[:, :, 0] * np.ones(wing.shape)
    Fbot[:, :, kc] = np.where(wing, solver.wup / Jw, Fbot[:, :, kc])
    Ftop[:, :, kc - 1] = np.where(wing, solver.wlo / Jw, Ftop[:, :, kc - 1])
    return Fbot, Ftop


def reference_residual(solver, dt, scheme, steady):
    """TSD residual R[ni, nj, nk] (notes §3.1) of the solver's state, without touching it.

    R = -(A/J) phi_tt + delta_xi(F1^_EO - B phi_t) + delta_eta F2^ + delta_zeta(phi_zeta/J),
    after the wake-jump update (`reference_wake`) and the ghost fill, as in
    `BlockSolver.compute_residual` (which does both in place; here they are copies).
    """
    g, c = solver.grid, solver.c
    gam, _ = reference_wake(solver, dt, scheme, steady)
    p = _ghosted(solver)
    phit, phitt = _time_terms(solver, p, dt, scheme, steady)
    ct0_dt = scheme.ct[0] / dt
    Fx = _x_faces(solver, p, phit, ct0_dt)[0]
    Fy = _y_faces(solver, p, phit, ct0_dt)[0]
    Fbot, Ftop = _z_faces(solver, p, phit, gam)
    J = g.J_n[:, :, None]
    return (-(c.A / J) * phitt[1:-1, 1:-1, 1:-1]
            + np.diff(Fx, axis=0) / g.dxi[:, None, None]
            + np.diff(Fy, axis=1) / g.dy[None, :, None]
            + (Ftop - Fbot) / g.dz[None, None, :])


# ---------------------------------------------------------------------------------------------
# approximate factorisation as explicit sparse matrices
# ---------------------------------------------------------------------------------------------

def _face_jacobian(shape, axis, terms):
    """Sparse d(face flux)/d(phi): rows faces (shape with n+1 along axis), columns nodes.

    terms: (offset, coef) pairs; coef[face array] multiplies phi at node f + offset
    (face f lies between nodes f-1 and f). Entries outside the grid are dropped.
    """
    n = shape[axis]
    fshape = list(shape)
    fshape[axis] = n + 1
    idx = np.indices(fshape)
    rows, cols, vals = [], [], []
    for off, coef in terms:
        node = idx[axis] + off
        ok = (node >= 0) & (node < n)
        nidx = list(idx)
        nidx[axis] = node
        rows.append(np.ravel_multi_index(tuple(q[ok] for q in idx), fshape))
        cols.append(np.ravel_multi_index(tuple(q[ok] for q in nidx), shape))
        vals.append(np.broadcast_to(coef, fshape)[ok])
    N = int(np.prod(shape))
    return sp.csr_matrix((np.concatenate(vals), (np.concatenate(rows), np.concatenate(cols))),
                         shape=(int(np.prod(fshape)), N))


def _divergence(shape, axis, width):
    """Sparse (F_{n+1} - F_n)/width_n: rows nodes, columns faces along `axis`."""
    n = shape[axis]
    fshape = list(shape)
    fshape[axis] = n + 1
    idx = np.indices(shape)
    w = np.broadcast_to(np.expand_dims(width, [d for d in range(3) if d != axis]), shape)
    rows, cols, vals = [], [], []
    for off, sgn in ((1, 1.0), (0, -1.0)):
        fidx = list(idx)
        fidx[axis] = idx[axis] + off
        rows.append(np.ravel_multi_index(tuple(idx), shape).ravel())
        cols.append(np.ravel_multi_index(tuple(fidx), fshape).ravel())
        vals.append((sgn / w).ravel())
    N = int(np.prod(shape))
    return sp.csr_matrix((np.concatenate(vals), (np.concatenate(rows), np.concatenate(cols))),
                         shape=(N, int(np.prod(fshape))))


def _boundary_only(fshape, axis, f, values):
    """Face array that is `values` on face plane f along `axis` and 0 elsewhere."""
    out = np.zeros(fshape)
    np.moveaxis(out, axis, 0)[f] = values
    return out


def reference_factors(solver, dt, scheme, steady=False, tau=None):
    """AF factors at the solver's state: (s[ni, nj, nk], L_xi, L_eta, L_zeta), sparse N x N.

    Each factor is I - s D_d with D_d = (divergence) x (Jacobian of the direction's face
    fluxes at the current state); the zeta factor also carries the implicit wake coupling
    d(R)/d(Gamma) d(Gamma)/d(phi) (Kutta jump of the last wing column carried downstream with
    gkap). Jacobian simplifications of the fast operator, reproduced here: each direction
    linearises only its own differences (phi_eta in F1^, phi_xi and (1 + H phi_x) in F2^
    frozen), with frozen switch weights w; ghosts enter through d(ghost)/d(boundary node)
    only; the supersonic EO part leaving boundary face 0 and entering boundary face ni is not
    differentiated; far-field terms keep only their phi_t derivative by their own node.
    `steady` only selects gkap (1 in steady flow), as in `BlockSolver.update_wake`; `tau` as
    in `reference_factored_solve`.
    """
    g, c = solver.grid, solver.c
    shape = g.shape
    ni, nj, nk = shape
    kc = g.kc
    N = g.n_nodes
    kinds = _kinds(solver)
    p = _ghosted(solver)
    ct0_dt = scheme.ct[0] / dt
    zero_t = np.zeros_like(p)                   # the Jacobians do not depend on phi_t itself
    _, Pf, Mf, w, sx0, sx1 = _x_faces(solver, p, zero_t, ct0_dt)
    _, Qy, sy0, sy1 = _y_faces(solver, p, zero_t, ct0_dt)
    _, gkap = reference_wake(solver, dt, scheme, steady)
    Bt = c.B * ct0_dt
    # s = J dt^2 / (A ctt0), with an optional pseudo-time term: 1/s = A ctt0/(J dt^2) + 1/(J tau)
    inv_sfac = c.A * scheme.ctt[0] / dt**2 + (0.0 if tau is None else 1.0 / tau)
    s = (g.J_n / inv_sfac)[:, :, None] * np.ones(shape)
    S = sp.diags(s.ravel())
    I = sp.identity(N, format="csr")

    # xi: interior face f, F_f = F1^(u_f) - g_-(u_f) + g_-(u_{f-1}) - B phi_t(face)
    fsx = (ni + 1, nj, nk)
    interior = np.ones(fsx)
    interior[[0, ni]] = 0.0
    M_up = np.concatenate((np.zeros_like(Mf[:1]), Mf[:-1]))          # Mf of face f-1
    dF_right = interior * (Pf - Bt * (1.0 - w)) + _boundary_only(fsx, 0, 0, sx0)
    dF_left = interior * (-Pf - Bt * w + M_up) + _boundary_only(fsx, 0, ni, sx1)
    dF_left2 = interior * (-M_up)
    Dx = _divergence(shape, 0, g.dxi) @ _face_jacobian(
        shape, 0, [(0, dF_right), (-1, dF_left), (-2, dF_left2)])
    Lx = I - S @ Dx

    # eta: F2^ linear in phi_eta with a2 = Qy h
    fsy = (ni, nj + 1, nk)
    dG_right = Qy + _boundary_only(fsy, 1, 0, sy0)
    dG_left = -Qy + _boundary_only(fsy, 1, nj, sy1)
    Dy = _divergence(shape, 1, g.dy) @ _face_jacobian(shape, 1, [(0, dG_right), (-1, dG_left)])
    Ly = I - S @ Dy

    # zeta: phi_zeta/J; wing cut faces are prescribed (no phi dependence)
    fsz = (ni, nj, nk + 1)
    hz = np.diff(g.z_p)
    q = np.ones(fsz) / (hz[None, None, :] * g.J_n[:, :, None])
    q[:, :, kc] *= (g.surf != WING)
    q[:, :, [0, nk]] = 0.0
    dz_end = []
    for f, kind, sign in ((0, kinds[4], 1.0), (nk, kinds[5], -1.0)):
        if kind == FARFIELD:
            dz_end.append(sign * c.mach * ct0_dt / g.J_n * np.ones((ni, nj)))
        else:
            dz_end.append(sign * (1.0 - GAIN[kind]) / (hz[f] * g.J_n) * np.ones((ni, nj)))
    dH_right = q + _boundary_only(fsz, 2, 0, dz_end[0])
    dH_left = -q + _boundary_only(fsz, 2, nk, dz_end[1])
    Divz = _divergence(shape, 2, g.dz)
    Dz = Divz @ _face_jacobian(shape, 2, [(0, dH_right), (-1, dH_left)])
    # wake: face kc flux has -Gamma q on WAKE columns; Gamma_i = gkap_i Gamma_{i-1}, starting
    # from the extrapolated jump of the last wing column (dense chain over columns)
    (u1, u2), (l1, l2) = _surface_weights(g)
    node = np.arange(N).reshape(shape)
    jump_lin = np.zeros((ni, nj, N))
    for i in range(ni):
        for j in range(nj):
            for k, wk in ((kc, u1), (kc + 1, u2), (kc - 1, -l1), (kc - 2, -l2)):
                jump_lin[i, j, node[i, j, k]] += wk
    Gam = np.zeros((ni, nj, N))
    for i in range(1, ni):
        up = np.where((g.surf[i - 1] == WING)[:, None], jump_lin[i - 1],
                      np.where((g.surf[i - 1] == WAKE)[:, None], Gam[i - 1], 0.0))
        Gam[i] = np.where((g.surf[i] == WAKE)[:, None], gkap[i][:, None] * up, 0.0)
    face_kc = np.ravel_multi_index((*np.indices((ni, nj)), np.full((ni, nj), kc)), fsz).ravel()
    dF_dGam = sp.csr_matrix((np.where(g.surf == WAKE, -1.0 / (hz[kc] * g.J_n), 0.0).ravel(),
                             (face_kc, np.arange(ni * nj))), shape=(int(np.prod(fsz)), ni * nj))
    Lz = I - S @ (Dz + Divz @ dF_dGam @ sp.csr_matrix(Gam.reshape(ni * nj, N)))

    return s, Lx, Ly, Lz


def reference_factored_solve(solver, R, dt, scheme, steady=False, tau=None, order=("zeta", "xi", "eta")):
    """dphi[ni, nj, nk] of the AF step, the factors solved in ``order`` on s R (notes §3.2).

    The default order is that of `BlockSolver.solve_factored` (zeta first):
    L_eta^-1 L_xi^-1 L_zeta^-1 (s R), i.e. L_zeta L_xi L_eta dphi = s R (s = J dt^2/(A ctt0) per
    node; J varies along xi off the chord, so s R is formed before the first factor). Factors from `reference_factors`, each solved over
    the whole grid by a sparse direct solve. ``tau``: pseudo-time term of the implicit operator,
    1/s = A ctt0/(J dt^2) + 1/(J tau).
    """
    s, Lx, Ly, Lz = reference_factors(solver, dt, scheme, steady, tau)
    L = {"xi": Lx, "eta": Ly, "zeta": Lz}
    r = s.ravel() * np.asarray(R, dtype=float).ravel()
    for name in order:
        r = spsolve(sp.csc_matrix(L[name]), r)
    return r.reshape(solver.grid.shape)
