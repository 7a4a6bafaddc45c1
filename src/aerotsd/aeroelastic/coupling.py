"""Modal aeroelastic coupling of one TSD block or several (seed section II.B; eqs. 3-6).

* Mode shapes are splined from the structural nodes to the block's surface with the infinite
  plate spline: deflection h at the nodes, cell-averaged slope dh/dx from h at the xi faces
  (the same cell averages the flow tangency uses), and h at the 2 x 2 Gauss points of every
  aerodynamic cell for the generalised forces.
* Generalised forces (seed eq. 5): Q_r = q_inf * sum over cells of dCp_cell * int h_r dS, the
  integral by 2 x 2 Gauss quadrature on the cell (dS = b(y) dxi dy c_r^2 on the sheared grid).
* Time integration: the flow in c_r/U units, the structure in seconds (state space eq. 6). Each
  flow time step runs internal iterations; in each one the structural step is re-taken with the
  latest generalised force (StructuralTimeMarcher.trial), so the structure is converged inside
  the step together with the flow and does not lag it. The step is accepted when both the flow
  residual and the generalised coordinates have converged (or at max_inner).
* Several blocks (a BlockSet, its BlockConditions and the BlockModes of aeroelastic/parts.py):
  the same loop; the surface conditions are set per block, and the generalised forces are summed
  over every surface of every block.

Units: structural model in SI (m, kg, s); mode shapes in m per unit generalised coordinate.
"""

from __future__ import annotations

import time as _time
from dataclasses import dataclass, field

import numpy as np

from ..grid.sheared import WING, ShearedGrid
from ..interp import InfinitePlateSpline
from ..structure.errors import ModalDataError
from ..tsd.boundary import Shape, SurfaceCondition
from ..tsd.coefficients import TIME_SCHEMES
from ..tsd.loads import compute_loads
from ..tsd.march import ForcedHistory, SinusoidalMotion, pseudo_tau, run_forced
from .integrator import ModalStateSpace, StructuralTimeMarcher, make_integrator

_G = 1.0 / np.sqrt(3.0)   # 2-point Gauss abscissae on [-1, 1], weights 1


@dataclass
class SplinedModes:
    """Mode shapes on one block: flow shapes (root chords) and Gauss weights of the forces."""

    shapes: list            # [Shape] per mode; h in root chords per unit q
    gaf: np.ndarray         # [n_modes, ni, nj]: int h_r dS over each surface cell (m^3 per unit q)
    condition_number: float


def _unique_nodes(xy: np.ndarray, w: np.ndarray, tol: float):
    """Merge nodes closer than ``tol`` in the planform (upper and lower skins, coincident nodes):
    mean deflection per bin of size tol. Nearly coincident nodes make the spline singular."""
    key = np.floor(xy / tol).astype(np.int64)
    _, inv = np.unique(key, axis=0, return_inverse=True)
    inv = inv.ravel()
    counts = np.bincount(inv)
    xym = np.stack([np.bincount(inv, weights=xy[:, d]) / counts for d in range(2)], axis=1)
    wm = np.stack([np.bincount(inv, weights=w[:, r]) / counts for r in range(w.shape[1])], axis=1)
    return xym, wm


def check_nodes_on_planform(xs, ys, x_le_of, chord_of, semispan: float, node_ids, max_outside: float) -> None:
    """Structural nodes (xs, ys, in root chords) must lie within ``max_outside`` of the planform
    (leading edge x_le_of(y), chord chord_of(y), root at y = 0): else the spline would extrapolate."""
    yc = np.clip(ys, 0.0, semispan)
    dx = np.maximum(x_le_of(yc) - xs, xs - (x_le_of(yc) + chord_of(yc)))
    dist = np.maximum(np.maximum(dx, 0.0), np.maximum(np.maximum(-ys, ys - semispan), 0.0))
    far = np.nonzero(dist > max_outside)[0]
    if far.size:
        ids = np.asarray(node_ids)[far[:5]].tolist()
        raise ModalDataError(
            "node_xyz", f"{far.size} structural node(s) lie more than {max_outside} root chords outside "
            f"the planform (e.g. node ids {ids}, up to {dist.max():.2f} c_r): the spline would extrapolate; "
            "check units and the planform origin")


def spline_modes(model, grid: ShearedGrid, c_ref: float, x0: float = 0.0, *, surface=None,
                 component: str = "T3", smoothing: float = 0.0, max_outside: float = 0.1,
                 merge_tol: float = 5e-3) -> SplinedModes:
    """Spline the modes of ``model`` (SI) onto the surface of a horizontal block.

    ``x0``: planform x of the root leading edge (grid x = 0). Structural nodes farther than
    ``max_outside`` root chords outside the planform make the spline extrapolate: an error names them.
    Nodes closer than ``merge_tol`` root chords are merged (mean deflection).
    """
    m = model.to_si()
    xyz = m.node_xyz
    w = m.component(component).T                              # [n_nodes, n_modes]
    xs = (xyz[:, 0] - x0) / c_ref
    ys = xyz[:, 1] / c_ref
    a_of = lambda y: np.interp(y, grid.y_f, grid.a_f)
    b_of = lambda y: np.interp(y, grid.y_f, grid.b_f)
    check_nodes_on_planform(xs, ys, a_of, b_of, grid.semispan, m.node_ids, max_outside)
    pts, wm = _unique_nodes(np.column_stack([xs, ys]), w, merge_tol)

    js = np.arange(grid.j_tip)
    ia, ib = grid.i_le, grid.i_te + 1
    xi_f = grid.xi_f[ia:ib + 1]
    xi_n = grid.xi[ia:ib]
    yj = grid.y[js]
    # targets: nodes, xi faces, Gauss points
    XN = grid.a_n[js][None, :] + grid.b_n[js][None, :] * xi_n[:, None]
    XF = grid.a_n[js][None, :] + grid.b_n[js][None, :] * xi_f[:, None]
    xc = 0.5 * (xi_f[1:] + xi_f[:-1])
    hx = 0.5 * (xi_f[1:] - xi_f[:-1])
    ycn = 0.5 * (grid.y_f[js + 1] + grid.y_f[js])
    hy = 0.5 * (grid.y_f[js + 1] - grid.y_f[js])
    gx = np.stack([xc - _G * hx, xc + _G * hx])               # [2, nI]
    gy = np.stack([ycn - _G * hy, ycn + _G * hy])             # [2, nJ]
    GXI = gx[:, None, :, None] * np.ones((2, 2, 1, js.size))  # [2, 2, nI, nJ]
    GY = gy[None, :, None, :] * np.ones((2, 2, xc.size, 1))
    GX = a_of(GY) + b_of(GY) * GXI
    targets_x = np.concatenate([XN.ravel(), XF.ravel(), GX.ravel()])
    targets_y = np.concatenate([np.broadcast_to(yj, XN.shape).ravel(), np.broadcast_to(yj, XF.shape).ravel(), GY.ravel()])
    ips = InfinitePlateSpline(pts[:, 0], pts[:, 1], targets_x, targets_y, smoothing=smoothing)
    nN, nF = XN.size, XF.size
    shapes = []
    gaf = np.zeros((m.n_modes, grid.ni, grid.nj))
    for r in range(m.n_modes):
        vals, _ = ips(wm[:, r])
        hN = vals[:nN].reshape(XN.shape) / c_ref
        hF = vals[nN:nN + nF].reshape(XF.shape) / c_ref
        hG = vals[nN + nF:].reshape(GX.shape)                 # m per unit q
        h = np.zeros((grid.ni, grid.nj))
        slope = np.zeros((grid.ni, grid.nj))
        h[ia:ib, :grid.j_tip] = hN
        slope[ia:ib, :grid.j_tip] = np.diff(hF, axis=0) / (np.diff(XF, axis=0))
        on = grid.surf == WING
        shapes.append(Shape(f"mode{r + 1}", np.where(on, h, 0.0), np.where(on, slope, 0.0)))
        # int h dS on each cell: 2 x 2 Gauss, dS = b(y) dxi dy c_r^2 (sheared cell)
        integrand = hG * b_of(GY)
        gaf[r, ia:ib, :grid.j_tip] = integrand.sum(axis=(0, 1)) * hx[:, None] * hy[None, :] * c_ref**2
    return SplinedModes(shapes=shapes, gaf=gaf, condition_number=ips.condition_number)


@dataclass
class AeroelasticHistory:
    t: list = field(default_factory=list)        # s
    q: list = field(default_factory=list)        # generalised coordinates
    qdot: list = field(default_factory=list)     # 1/s
    Q: list = field(default_factory=list)        # generalised forces (N m per unit q)
    CL: list = field(default_factory=list)
    inner: list = field(default_factory=list)
    wall_time: float = 0.0

    def arrays(self) -> dict:
        return {k: np.array(getattr(self, k)) for k in ("t", "q", "qdot", "Q", "CL", "inner")}


def generalized_forces(dcp: np.ndarray, gaf: np.ndarray, q_inf: float) -> np.ndarray:
    """Q_r = q_inf sum_cells dCp * int h_r dS (seed eq. 5, 2 x 2 Gauss weights in ``gaf``)."""
    return q_inf * np.tensordot(gaf, dcp, axes=([1, 2], [0, 1]))


def block_solvers(solver) -> list:
    """The block solvers of a BlockSolver (itself) or a BlockSet (its blocks)."""
    return list(getattr(solver, "blocks", [solver]))


def block_gafs(modes) -> list:
    """The Gauss weights [n_modes, ni, nj] of every block: SplinedModes (one block) or BlockModes."""
    return [m.gaf for m in getattr(modes, "blocks", [modes])]


def configuration_forces(solver, modes, q_inf: float, dt, scheme, aero: bool = True):
    """(Q summed over every surface of every block, Loads of every block) of the current state;
    ``dt``/``scheme`` None: the steady pressures. ``aero=False``: Q = 0 (the loads still computed)."""
    solvers, gafs = block_solvers(solver), block_gafs(modes)
    if len(solvers) != len(gafs):
        raise ValueError(f"modes: splined on {len(gafs)} block(s), the solver has {len(solvers)}")
    loads = [compute_loads(s, dt, scheme) for s in solvers]
    Q = sum(generalized_forces(L.dcp, gf, q_inf) for L, gf in zip(loads, gafs))
    return (Q if aero else np.zeros_like(Q)), loads


def aeroelastic_response(solver, bc: SurfaceCondition, modes: SplinedModes, model, *, velocity: float,
                         density: float, c_ref: float, dt: float, n_steps: int, q0dot: np.ndarray,
                         integrator: str = "state_transition", time_order: int = 2, max_inner: int = 8,
                         inner_tol: float = 1e-3, q_tol: float = 1e-6, aero: bool = True,
                         pseudo_levels: int = 6, s_top: float = 10.0,
                         history: AeroelasticHistory | None = None, log=None) -> AeroelasticHistory:
    """March the coupled system from the solver's current (steady) state.

    One block: ``solver`` a BlockSolver, ``bc`` a SurfaceCondition carrying the static surface
    condition and the mode shapes (``modes.shapes``) in order, ``modes`` its SplinedModes. Several:
    ``solver`` a BlockSet, ``bc`` its BlockConditions (each block's condition with that block's
    shapes of the modes, in order), ``modes`` the BlockModes; the generalised forces are summed over
    the blocks, ``CL`` in the history is the first block's.
    ``dt`` is the flow time step in c_r/U; the structure steps dt c_r / U seconds.
    ``q0dot`` initial modal velocities (1/s). ``aero=False`` switches the aerodynamic forces off.
    """
    h = history if history is not None else AeroelasticHistory()
    sys = ModalStateSpace.from_modal_model(model.to_si())
    integ = make_integrator(integrator, sys)
    n = sys.n_modes
    U = float(velocity)
    q_inf = 0.5 * density * U * U
    dt_s = dt * c_ref / U
    sch = TIME_SCHEMES[time_order]
    Q0, _ = configuration_forces(solver, modes, q_inf, None, None, aero)
    marcher = StructuralTimeMarcher(integ, np.concatenate([np.zeros(n), np.asarray(q0dot, float)]), Q0)
    solver.reset_history()
    t0 = _time.perf_counter()
    for step in range(n_steps):
        solver.begin_step()
        Q_est = marcher.extrapolated_force()
        x = marcher.trial(Q_est, dt_s)
        r0 = None
        for m in range(max_inner):
            solver.set_surface_bc(*bc.evaluate(x[:n], x[n:] * c_ref / U))
            info = solver.iterate(dt, sch, tau=pseudo_tau(solver, m, pseudo_levels, s_top))
            r0 = info.rms if r0 is None else r0
            Q_est, loads = configuration_forces(solver, modes, q_inf, dt, sch, aero)
            x_new = marcher.trial(Q_est, dt_s)
            dq = np.max(np.abs(x_new[:n] - x[:n])) / max(np.max(np.abs(x_new[:n])), 1e-30)
            x = x_new
            if m > 0 and info.rms <= inner_tol * r0 and dq <= q_tol:
                break
        x = marcher.accept(Q_est, dt_s, x)
        h.t.append(marcher.t)
        h.q.append(x[:n].copy())
        h.qdot.append(x[n:].copy())
        h.Q.append(Q_est.copy())
        h.CL.append(loads[0].CL)
        h.inner.append(m + 1)
        if log and step % 100 == 0:
            log(f"  step {step:5d}  t {marcher.t:.4f} s  q {np.array2string(x[:n], precision=3)}  inner {m + 1}")
    h.wall_time = _time.perf_counter() - t0
    return h


@dataclass
class ModalHarmonics:
    """First harmonics of the generalised forces for a prescribed harmonic motion of one mode."""

    mode: int                    # the moving mode (0-based)
    k: float                     # reduced frequency omega b / U
    frequency_hz: float
    A: np.ndarray                # [n_modes] complex: Q_hat / (q_inf q_hat) (Q = q_inf A q; aero_matrix's units)
    history: ForcedHistory       # the forced run (flow time in c_r / U)

    @property
    def inner(self) -> np.ndarray:
        """Internal iterations used in each step."""
        return np.asarray(self.history.inner)


def forced_modal_harmonics(solver, bc, modes, *, mode: int, k: float, b_ref: float, velocity: float,
                           density: float, c_ref: float, amplitude: float, steps_per_cycle: int = 64,
                           cycles: int = 3, time_order: int = 2, max_inner: int = 8, inner_tol: float = 1e-3,
                           pseudo_levels: int = 6, s_top: float = 10.0) -> ModalHarmonics:
    """March the flow from the solver's current (steady) state with mode ``mode`` prescribed,
    q(t) = amplitude sin(omega t), omega = k U / b_ref, the others held at zero (``run_forced``),
    and return the generalised aerodynamic forces' first harmonics over the last cycle: column
    ``mode`` of the matrix A(k) of Q = q_inf A(k) q, the transfer the doublet lattice's
    ``aero_matrix`` gives (seed eq. 5 for the forces).

    ``amplitude`` in units of q (small: the motion is linear); lengths in m, as the modes.
    """
    n = block_gafs(modes)[0].shape[0]
    if not 0 <= mode < n:
        raise ValueError(f"mode: must be in 0..{n - 1}, got {mode}")
    q_inf = 0.5 * density * velocity * velocity
    a = np.zeros(n)
    a[mode] = amplitude
    motion = SinusoidalMotion(omega=k * c_ref / b_ref, amplitude=a, mean=np.zeros(n))   # flow time c_r / U

    def record(s, dt, sch):
        Q, loads = configuration_forces(s, modes, q_inf, dt, sch)
        return loads[0].CL, loads[0].CM, dict(Q=Q)

    h = run_forced(solver, bc, motion, steps_per_cycle=steps_per_cycle, n_cycles=cycles, time_order=time_order,
                   max_inner=max_inner, inner_tol=inner_tol, pseudo_levels=pseudo_levels, s_top=s_top,
                   record=record)
    return ModalHarmonics(mode=mode, k=k, frequency_hz=k * velocity / b_ref / (2.0 * np.pi),
                          A=h.harmonics["Q"] / q_inf, history=h)
