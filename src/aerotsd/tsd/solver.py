"""Block solver: Batina's time-accurate approximate factorisation with internal Newton iterations.

Per internal iteration m (notes §3.2)::

    update wake jump Gamma (Kutta + convection), fill ghost layers
    R(phi^(m))                       residual with time terms
    L_zeta L_xi L_eta dphi = s R     s = J dt^2 / (A c_tt0); zeta solved first
    phi^(m+1) = phi^(m) + dphi

Steady solutions use the same AF step with the time terms of the residual switched off
(phi^n = phi^(m) every iteration) and a cycled pseudo time step, as ADI relaxation.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..grid.sheared import ShearedGrid
from . import kernels as K
from .coefficients import TIME_SCHEMES, TSDCoefficients, TimeScheme

FACES = ("xmin", "xmax", "ymin", "ymax", "zmin", "zmax")
KINDS = {"farfield": K.FARFIELD, "symmetry": K.SYMMETRY, "antisymmetry": K.ANTISYMMETRY,
         "interface": K.INTERFACE}


class SolverDivergence(RuntimeError):
    """The iteration produced NaN or a growing residual; carries where it happened."""

    def __init__(self, block: str, step: int, iteration: int, index: tuple, residual: float, hint: str):
        self.block, self.step, self.iteration, self.index, self.residual = block, step, iteration, index, residual
        super().__init__(
            f"solution diverged in block '{block}' at time step {step}, internal iteration {iteration}, "
            f"grid index (i, j, k) = {index}, residual {residual:.3e}. Hint: {hint}")


@dataclass
class IterationInfo:
    rms: float          # RMS residual before the update
    max: float          # max |R| before the update
    argmax: tuple       # (i, j, k) of max |R|
    dphi: float         # max |dphi| of the update
    block: str | None = None   # the block of max |R| (several blocks)
    block_rms: tuple = ()      # RMS residual of each block (several blocks)


class BlockSolver:
    """State and AF iteration of one block (block coordinates, nondimensional by c_r)."""

    def __init__(self, grid: ShearedGrid, coeffs: TSDCoefficients, faces: dict[str, str] | None = None,
                 name: str = "block", orientation: str = "horizontal", origin=(0.0, 0.0, 0.0)):
        self.grid, self.c, self.name = grid, coeffs, name
        # placement in the global frame (multiblock/block.py): x_global = origin + Q^T x_block
        self.orientation, self.origin = orientation, np.asarray(origin, dtype=float)
        faces = dict(faces or {})
        unknown = set(faces) - set(FACES)
        if unknown:
            raise ValueError(f"block.faces: unknown face(s) {sorted(unknown)}; allowed {list(FACES)}")
        default = {"xmin": "farfield", "xmax": "farfield", "ymin": "symmetry", "ymax": "farfield",
                   "zmin": "farfield", "zmax": "farfield"}
        default.update(faces)
        for f, kind in default.items():
            if kind not in KINDS:
                raise ValueError(f"block.faces.{f}: unknown kind '{kind}'; allowed {list(KINDS)}")
        self.faces = default
        self.kind = np.array([KINDS[default[f]] for f in FACES], dtype=np.int64)
        # steady iterations fix phi = 0 on a far-field upstream face (notes §5.3, steady-type
        # condition): with only derivative conditions phi + const would also solve, and a thickness
        # source would have no steady balance
        self.steady_upstream = False
        # supersonic free stream: the EO split and the phi_t switch on the Cartesian flux part
        # (kernels.x_fluxes `cart`); subsonic: on the whole sheared flux (notes §4.3)
        self.cartesian_switch = bool(coeffs.mach >= 1.0)
        ni, nj, nk = grid.shape
        self.shape = (ni, nj, nk)
        pshape = (ni + 2, nj + 2, nk + 2)
        self.phi_p = np.zeros(pshape)
        self.hist = [np.zeros(pshape) for _ in range(3)]      # phi^n, phi^{n-1}, phi^{n-2}
        self.phit_p = np.zeros(pshape)
        self.phitt_p = np.zeros(pshape)
        self.Fx = np.zeros((ni + 1, nj, nk))
        self.Px = np.zeros((ni + 1, nj, nk))
        self.Mx = np.zeros((ni + 1, nj, nk))
        self.Wx = np.zeros((ni + 1, nj, nk))
        self.sx0 = np.zeros((nj, nk))
        self.sx1 = np.zeros((nj, nk))
        self.Fy = np.zeros((ni, nj + 1, nk))
        self.Qy = np.zeros((ni, nj + 1, nk))
        self.sy0 = np.zeros((ni, nk))
        self.sy1 = np.zeros((ni, nk))
        self.R = np.zeros((ni, nj, nk))
        self.work = np.zeros((ni, nj, nk))
        self.gam = np.zeros((ni, nj))
        self.gkap = np.zeros((ni, nj))
        self.gam_hist = [np.zeros((ni, nj)) for _ in range(3)]
        self.wup = np.zeros((ni, nj))
        self.wlo = np.zeros((ni, nj))
        self.phi_up = np.zeros((ni, nj))
        self.phi_lo = np.zeros((ni, nj))
        self.xphys = grid.x_nodes()
        # ghost planes of interface faces, filled from outside (multiblock exchange)
        self.ghost = {f: None for f in FACES if default[f] == "interface"}
        self.ghost_mask = {f: None for f in self.ghost}   # False: not covered, far field there
        # per-node far-field flags of the y and z faces (int8; 1 on uncovered interface nodes)
        self.ff = {f: np.zeros((ni, nk) if f[0] == "y" else (ni, nj), dtype=np.int8) for f in FACES[2:]}
        self.step_count = 0

    # ---- state access ---------------------------------------------------------------------
    @property
    def phi(self) -> np.ndarray:
        """Interior view phi[ni, nj, nk]."""
        return self.phi_p[1:-1, 1:-1, 1:-1]

    def set_surface_bc(self, wup: np.ndarray, wlo: np.ndarray) -> None:
        """Prescribed phi_z = f_x + f_t on the upper/lower side of the mean plane [ni, nj]."""
        self.wup[...] = wup
        self.wlo[...] = wlo

    def set_ghost(self, face: str, values: np.ndarray, mask: np.ndarray | None = None) -> None:
        """Fill the ghost plane of an interface face (shape of that face's node plane); where
        ``mask`` is False the neighbour does not cover the face and the ghost is extrapolated
        from the interior as on a far-field face."""
        if face not in self.ghost:
            raise ValueError(f"block '{self.name}': face {face} is not an interface face")
        self.ghost[face] = np.asarray(values, dtype=float)
        self.ghost_mask[face] = None if mask is None or np.all(mask) else np.asarray(mask, bool)
        self.ff[face][...] = 0 if self.ghost_mask[face] is None else ~self.ghost_mask[face]

    def get_state(self):
        """A copy of the iterated state (potential with ghosts, wake jump)."""
        return self.phi_p.copy(), self.gam.copy()

    def set_state(self, state) -> None:
        self.phi_p[...] = state[0]
        self.gam[...] = state[1]

    def steady_rms(self) -> float:
        """RMS of the steady residual (time terms off) of the current state; phi and the wake
        jump are unchanged (scratch arrays are rewritten by the next iteration)."""
        gam = self.gam.copy()
        R = self.compute_residual(1.0, TIME_SCHEMES[1], steady=True)
        rms = float(np.sqrt(np.mean(R * R)))
        self.gam[...] = gam
        return rms

    @property
    def n_nodes(self) -> int:
        return self.grid.n_nodes

    @property
    def kind_effective(self) -> np.ndarray:
        """Face kinds as the kernels see them (upstream Dirichlet during steady iterations)."""
        if self.steady_upstream and self.kind[0] == K.FARFIELD:
            k = self.kind.copy()
            k[0] = K.ANTISYMMETRY
            return k
        return self.kind

    # ---- ghost layers ---------------------------------------------------------------------
    def fill_ghosts(self) -> None:
        """Ghost layers from each face kind: mirror, antimirror, interface plane or extrapolation."""
        p = self.phi_p
        sup = self.c.mach >= 1.0
        kinds = self.kind_effective
        for axis, (lo, hi) in enumerate(((0, 1), (2, 3), (4, 5))):
            for face_id, g, b, b2 in ((lo, 0, 1, 2), (hi, -1, -2, -3)):
                kind = kinds[face_id]
                sl = [slice(None)] * 3
                sb, sb2 = list(sl), list(sl)
                sl[axis], sb[axis], sb2[axis] = g, b, b2
                sl, sb, sb2 = tuple(sl), tuple(sb), tuple(sb2)
                if kind == K.SYMMETRY:
                    p[sl] = p[sb]
                elif kind == K.ANTISYMMETRY or (kind == K.FARFIELD and sup and face_id == 0):
                    p[sl] = -p[sb]
                elif kind == K.INTERFACE:
                    gh = self.ghost[FACES[face_id]]
                    if gh is None:
                        raise RuntimeError(f"block '{self.name}': interface face {FACES[face_id]} has no ghost plane yet")
                    inner = [slice(1, -1)] * 3
                    inner[axis] = g
                    mask = self.ghost_mask[FACES[face_id]]
                    if mask is None:
                        p[tuple(inner)] = gh
                    else:       # uncovered part of the face: far field (extrapolated ghost, far-field fluxes)
                        ib, ib2 = list(inner), list(inner)
                        ib[axis], ib2[axis] = b, b2
                        p[tuple(inner)] = np.where(mask, gh, 2.0 * p[tuple(ib)] - p[tuple(ib2)])
                    # edges of the ghost plane: extrapolated from it
                else:
                    p[sl] = 2.0 * p[sb] - p[sb2]

    # ---- one internal iteration -----------------------------------------------------------
    def begin_step(self) -> None:
        """Shift the time levels: phi^{n-2} <- phi^{n-1} <- phi^n <- current."""
        h = self.hist
        h[2][...] = h[1]
        h[1][...] = h[0]
        h[0][...] = self.phi_p
        g = self.gam_hist
        g[2][...] = g[1]
        g[1][...] = g[0]
        g[0][...] = self.gam
        self.step_count += 1

    def reset_history(self) -> None:
        """Every time level equal to the current state (start of an unsteady run)."""
        for h in self.hist:
            h[...] = self.phi_p
        for g in self.gam_hist:
            g[...] = self.gam

    def update_wake(self, dt: float, scheme: TimeScheme, steady: bool) -> None:
        g = self.grid
        K.surface_values(self.phi_p, g.z_p, g.kc, self.phi_up, self.phi_lo)
        jump = self.phi_up - self.phi_lo
        h = self.gam_hist
        K.convect_wake(self.gam, jump, g.surf, self.xphys, h[0], h[1], h[2], scheme.ct, dt, steady, self.gkap)

    def compute_residual(self, dt: float, scheme: TimeScheme, steady: bool) -> np.ndarray:
        g, c = self.grid, self.c
        self.update_wake(dt, scheme, steady)
        self.fill_ghosts()
        if steady:
            self.phit_p[...] = 0.0
            self.phitt_p[...] = 0.0
        else:
            h = self.hist
            K.time_derivatives(self.phi_p, h[0], h[1], h[2], scheme.ct, scheme.ctt, dt,
                               self.phit_p, self.phitt_p)
        ct0_dt = scheme.ct[0] / dt
        kd = self.kind_effective
        K.x_fluxes(self.phi_p, self.phit_p, g.xi_p, g.y_p, g.J_x, g.xiy_x, c.E, c.F, c.G, c.H, c.B,
                   c.mach, kd[0], kd[1], ct0_dt, self.cartesian_switch, self.Fx, self.Px, self.Mx, self.Wx,
                   self.sx0, self.sx1)
        ff = self.ff
        K.y_fluxes(self.phi_p, self.phit_p, g.xi_p, g.y_p, g.J_y, g.xiy_y, c.H, c.mach, kd[2], kd[3],
                   ff["ymin"], ff["ymax"], ct0_dt, self.Fy, self.Qy, self.sy0, self.sy1)
        K.residual(self.phi_p, self.phit_p, self.phitt_p, self.Fx, self.Fy, g.xi_p, g.z_p, g.dxi, g.dy,
                   g.dz, g.J_n, c.A, c.mach, kd[4], kd[5], ff["zmin"], ff["zmax"], g.kc, g.surf, self.gam,
                   self.wup, self.wlo, self.R)
        return self.R

    def solve_factored(self, dt: float, scheme: TimeScheme, tau: float | None = None) -> np.ndarray:
        """dphi from L_zeta L_xi L_eta dphi = s R (R must be current); returns the work array.

        ``tau`` adds a pseudo-time term to the implicit operator only (dual time stepping):
        1/s = A c_tt0 / (J dt^2) + 1/(J tau). The converged step does not depend on it.
        """
        g, c = self.grid, self.c
        sfac = 1.0 / (c.A * scheme.ctt[0] / (dt * dt) + (0.0 if tau is None else 1.0 / tau))
        Bt = c.B * scheme.ct[0] / dt
        ct0_dt = scheme.ct[0] / dt
        w = self.work
        K.scaled_copy(self.R, g.J_n, sfac, w)   # s R; s varies along xi lines off the chord
        # zeta first: with the wing/wake cut's abrupt change of z-coupling at the trailing edge,
        # the order xi-eta-zeta leaves a factorisation error that grows an odd-even TE mode.
        K.zeta_sweep(w, g.z_p, g.dz, g.J_n, sfac, g.kc, g.surf, self.gkap, c.mach, self.kind[4], self.kind[5],
                     self.ff["zmin"], self.ff["zmax"], ct0_dt)
        K.xi_sweep(w, self.Px, self.Mx, self.Wx, self.sx0, self.sx1, g.dxi, g.J_n, sfac, Bt)
        K.eta_sweep(w, self.Qy, self.sy0, self.sy1, g.dy, g.J_n, sfac)
        return w

    def iterate(self, dt: float, scheme: TimeScheme, steady: bool = False, tau: float | None = None) -> IterationInfo:
        """One AF internal iteration; raises SolverDivergence on NaN."""
        R = self.compute_residual(dt, scheme, steady)
        rms = float(np.sqrt(np.mean(R * R)))
        if not np.isfinite(rms):
            bad = np.argwhere(~np.isfinite(R))
            idx = tuple(int(v) for v in bad[0]) if bad.size else (-1, -1, -1)
            raise SolverDivergence(self.name, self.step_count, -1, idx, rms,
                                   "reduce the time step or the pseudo-time step range")
        am = int(np.argmax(np.abs(R)))
        idx = tuple(int(v) for v in np.unravel_index(am, R.shape))
        rmax = float(abs(R.flat[am]))
        dphi = self.solve_factored(dt, scheme, tau)
        dmax = float(np.max(np.abs(dphi)))
        if not np.isfinite(dmax):
            raise SolverDivergence(self.name, self.step_count, -1, idx, rmax,
                                   "reduce the time step (the factored operator is singular or unstable)")
        K.add_update(self.phi_p, dphi)
        return IterationInfo(rms=rms, max=rmax, argmax=idx, dphi=dmax)


def scheme(order: int) -> TimeScheme:
    try:
        return TIME_SCHEMES[order]
    except KeyError:
        raise ValueError(f"run.time_order: must be one of {sorted(TIME_SCHEMES)}, got {order}") from None
