"""Time marching of one block: steady solutions and prescribed (forced) motions.

Steady, method "pseudo": the AF step with the residual's time terms off and a pseudo time step
cycled geometrically between s_min and s_max (s = J dt^2 / A), the classical ADI parameter sequence.
Steady, method "time": time-accurate marching (BDF1, dual-time internal iterations) of the body at
rest until the steady residual has dropped by ``tol``. Needed at supersonic free streams on a
swept sheared grid: there the constant-xi lines are time-like (tan^2 Lambda > M^2 - 1, notes §4.3),
the steady operator is indefinite and the pseudo-time iteration, which keeps only the implicit
side of the phi_tt / phi_xt terms, diverges; the time-dependent problem is well posed and its
transients convect out. "auto": "time" for M >= 1, else "pseudo".
Unsteady: time-accurate AF with internal Newton iterations until the residual drops by
``inner_tol`` (or ``max_inner`` iterations), first- or second-order backward time differencing.
"""

from __future__ import annotations

import time as _time
from dataclasses import dataclass, field

import numpy as np

from .boundary import SurfaceCondition
from .coefficients import TIME_SCHEMES
from .loads import HarmonicAccumulator, compute_loads
from .solver import BlockSolver, SolverDivergence


@dataclass
class SteadyControls:
    max_iter: int = 3000
    tol: float = 1e-5              # stop when the RMS residual has dropped by this factor
    s_min: float | None = None     # default: (dz0 / 2)^2, the finest cell
    s_max: float | None = None     # default: 1000 M^2 within [10, 400] (larger diverges at low Mach)
    cycle: int = 8
    growth_limit: float = 1e6      # residual growth over the initial one that counts as divergence
    restarts: int = 4              # method "pseudo": s_max halvings on a blow-up (_steady_loop)
    method: str = "auto"           # "pseudo", "time" or "auto" (time for M >= 1)
    time_step: float = 0.5         # method "time": physical step in c_r/U
    inner: int = 12                # method "time": internal iterations per step (two dual-time cycles)
    check: int = 5                 # method "time": steady residual evaluated every `check` steps

    def resolved_method(self, mach: float) -> str:
        if self.method not in ("auto", "pseudo", "time"):
            raise ValueError(f"steady.method: must be 'auto', 'pseudo' or 'time', got {self.method!r}")
        if self.method == "auto":
            return "time" if mach >= 1.0 else "pseudo"
        return self.method


@dataclass
class SteadyHistory:
    rms: list = field(default_factory=list)
    max: list = field(default_factory=list)
    converged: bool = False
    iterations: int = 0
    wall_time: float = 0.0
    time_step: float | None = None   # method "time": the final step (halved while inner iterations stall)
    block_drop: tuple = ()           # several blocks: each block's residual over its largest (_steady_loop)
    restarts: list = field(default_factory=list)   # pseudo: (iteration, back to, s_max factor) per restart


def _grid_extremes(solver) -> tuple[float, float]:
    """(smallest dz, largest J) over the blocks of a solver (one BlockSolver or a BlockSet)."""
    grids = [b.grid for b in getattr(solver, "blocks", [solver])]
    return min(float(np.min(np.abs(g.dz))) for g in grids), max(float(np.max(g.J_n)) for g in grids)


# Largest pseudo step s = J tau with interface faces: a ghost plane given from outside acts on
# the block as a Dirichlet plane, lagged one iteration. On the tail at M = 0.9 (coarse grid,
# 900 iterations) the residual fell by 2.5e4 with s_max = 10, 1.4e4 with 25, 7e2 with 50, and
# stalled at the horizontal block's outflow face next to the tip wakes with 80 and more; a single
# block with a fixed ghost plane 0.15 c above the wing diverges with the default s_max.
S_MAX_INTERFACE = 10.0


def steady_dt_cycle(solver: BlockSolver, c: SteadyControls) -> np.ndarray:
    dz_min, j_max = _grid_extremes(solver)
    s_min = c.s_min if c.s_min is not None else (0.5 * dz_min) ** 2
    s_max = c.s_max if c.s_max is not None else float(np.clip(1000.0 * solver.c.mach**2, 10.0, 400.0))
    if c.s_max is None and getattr(solver, "interfaces", None):
        s_max = min(s_max, S_MAX_INTERFACE)
    s = np.geomspace(s_min, s_max, c.cycle)
    return np.sqrt(s * solver.c.A / j_max)


def solve_steady(solver: BlockSolver, bc: SurfaceCondition, controls: SteadyControls | None = None,
                 history: SteadyHistory | None = None, log=None) -> SteadyHistory:
    """Converge the steady flow for the surface condition ``bc`` at rest."""
    c = controls or SteadyControls()
    h = history if history is not None else SteadyHistory()
    solver.set_surface_bc(*bc.evaluate())
    sch = TIME_SCHEMES[1]
    t0 = _time.perf_counter()
    if c.resolved_method(solver.c.mach) == "time":
        try:
            _time_march_loop(solver, c, h, sch, log)
        finally:
            h.wall_time = _time.perf_counter() - t0
        return h
    dts = steady_dt_cycle(solver, c)
    solver.steady_upstream = True
    try:
        _steady_loop(solver, c, h, dts, sch, log)
    finally:
        solver.steady_upstream = False
    h.wall_time = _time.perf_counter() - t0
    return h


def steady_residual(solver: BlockSolver) -> float:
    """RMS of the steady residual (time terms off) of the current state; phi and the wake jump are
    unchanged (scratch arrays are rewritten by the next iteration)."""
    return solver.steady_rms()


def _time_march_loop(solver, c, h, sch, log):
    """Method "time": BDF1 steps of ``c.time_step`` at rest; h.rms holds the steady residual of
    every ``c.check``-th step, h.iterations counts internal iterations.

    The step is halved (the steady state does not depend on it) when the internal iterations
    stall (residual drop less than 3 per step, two steps running: a step too large for the
    factorisation on this grid), and when the march diverges (NaN, or a steady residual 1000 times
    the initial one): then from the best state so far.
    """
    solver.reset_history()
    r_first = steady_residual(solver)
    if r_first == 0.0:           # already steady (e.g. a flat plate at zero incidence)
        h.converged = True
        return
    n_steps = max(c.max_iter // c.inner, 1)
    dt, slow = c.time_step, 0
    best = [r_first, solver.get_state()]

    def halve(n, why):
        nonlocal dt, slow
        if dt <= c.time_step / 64:
            return False
        dt, slow = 0.5 * dt, 0
        solver.reset_history()
        if log:
            log(f"  step {n + 1:5d}  {why}: time step halved to {dt:.4g}")
        return True

    def restore():
        solver.set_state(best[1])

    for n in range(n_steps):
        solver.begin_step()
        try:
            for m in range(c.inner):
                info = solver.iterate(dt, sch, tau=pseudo_tau(solver, m, 6, 10.0))
                if m == 0:
                    r_in = info.rms
        except SolverDivergence:
            restore()
            if not halve(n, "diverged"):
                raise
            continue
        finally:
            h.iterations += c.inner
        slow = slow + 1 if info.rms > 0.3 * r_in else 0
        if slow >= 2:
            halve(n, "internal iterations stall")
        h.time_step = dt
        if (n + 1) % c.check and n != n_steps - 1:
            continue
        rms = steady_residual(solver)
        h.rms.append(rms)
        h.max.append(info.max)
        if not np.isfinite(rms) or rms > 1e3 * r_first:
            restore()
            if not halve(n, "steady residual grows"):
                raise SolverDivergence(solver.name, n, c.inner, info.argmax, rms, "lower steady.time_step")
            continue
        if rms < best[0]:
            best = [rms, solver.get_state()]
        if log and (n + 1) % (10 * c.check) == 0:
            log(f"  step {n + 1:5d}  steady rms {rms:.3e}  (iterations {h.iterations})")
        if rms < c.tol * r_first:
            h.converged = True
            break
    solver.reset_history()


# Pseudo-time restarts: a residual RESTART_GROWTH times the lowest one so far is an instability
# of the largest pseudo steps (a mode amplified every cycle: horizontal tail alone at M = 0.5 with
# s_max = 100 fell to 4e-5 in 120 iterations, then grew fivefold per cycle at the tip's leading
# edge; with s_max = 10 it converged in 188); the healthy cycle swings the residual by 1.3 at most.
RESTART_GROWTH = 1e3


def _steady_loop(solver, c, h, dts, sch, log):
    """Pseudo-time iterations until the RMS residual has dropped by ``c.tol``; with several
    blocks, until it has in every block, each against its own largest residual so far (a block
    that starts at rest, its first residual at round-off, is loaded later through its interfaces),
    counted at least ``c.tol`` times the largest of all blocks' (a block the others never load
    then needs only a residual below tol^2 of theirs).

    On a blow-up (residual RESTART_GROWTH times its lowest, or a non-finite update) the iteration
    goes back to the state of the lowest residual with the largest pseudo step halved (the steady
    state does not depend on it), at most ``c.restarts`` times; then it stops with the error.
    """
    r_first = None
    b_peak = None
    best = None                  # (rms, iteration, state, block peaks) of the lowest residual so far
    s_scale, restarts = 1.0, 0
    s_min = float(dts[0])

    def restart(it, rms, argmax):
        nonlocal dts, s_scale, restarts
        if best is None or restarts >= c.restarts:
            return False
        restarts += 1
        s_scale *= 0.5
        # pseudo steps dt ~ sqrt(s): halving s_max rescales the top of the cycle by 1/sqrt(2)
        dts = np.geomspace(s_min, max(float(dts[-1]) / np.sqrt(2.0), s_min), c.cycle)
        solver.set_state(best[2])
        h.restarts.append((it, best[1], s_scale))
        if log:
            log(f"  iter {it:5d}  rms {rms:.3e} at {argmax}: grew {rms / best[0]:.0f}-fold over its lowest; "
                f"back to iteration {best[1]}, largest pseudo step x{s_scale:g}")
        return True

    for it in range(c.max_iter):
        try:
            info = solver.iterate(float(dts[it % c.cycle]), sch, steady=True)
        except SolverDivergence as e:
            if restart(it, float("inf"), e.index):
                continue
            raise
        h.rms.append(info.rms)
        h.max.append(info.max)
        h.iterations = it + 1
        r_first = info.rms if r_first is None else r_first
        if best is not None and not info.rms <= RESTART_GROWTH * best[0]:
            if restart(it, info.rms, info.argmax):
                b_peak = best[3]        # the blow-up's residuals are no reference
                continue
        if info.block_rms:
            b = np.array(info.block_rms)
            b_peak = b if b_peak is None else np.maximum(b_peak, b)
            ref = np.maximum(b_peak, c.tol * b_peak.max())
            h.block_drop = tuple(float(v) for v in b / np.where(ref > 0, ref, 1.0))
        if r_first > 0 and not info.rms <= c.growth_limit * r_first:
            raise SolverDivergence(info.block or solver.name, 0, it, info.argmax, info.rms,
                                   "lower steady.s_max (the largest pseudo time step)")
        if best is None or info.rms < best[0]:
            best = (info.rms, it, solver.get_state(), b_peak)
        if log and it % 100 == 0:
            log(f"  iter {it:5d}  rms {info.rms:.3e}  max {info.max:.3e} at {info.argmax}")
        done = max(h.block_drop) < c.tol if info.block_rms else info.rms < c.tol * r_first
        if done or info.rms == 0.0:
            h.converged = True
            break


def pseudo_tau(solver: BlockSolver, m: int, levels: int, s_top: float) -> float | None:
    """Pseudo-time parameter of internal iteration m: the cycle (dz_min/2)^2 .. s_top (in s = J tau)."""
    if levels <= 0:
        return None
    dz_min, j_max = _grid_extremes(solver)
    s = np.geomspace((0.5 * dz_min) ** 2, s_top, levels)[m % levels]
    return float(s / j_max)


@dataclass
class SinusoidalMotion:
    """q_r(t) = mean_r + amplitude_r sin(omega t), one entry per shape of the surface condition."""

    omega: float
    amplitude: np.ndarray
    mean: np.ndarray

    def __call__(self, t: float):
        s, c = np.sin(self.omega * t), np.cos(self.omega * t)
        return self.mean + self.amplitude * s, self.amplitude * self.omega * c


@dataclass
class StepMotion:
    """A smoothed step: q_r(t) = mean_r + amplitude_r (1 - cos(pi t / ramp)) / 2 for t < ramp, then
    mean_r + amplitude_r (a ramp of finite duration avoids an impulsive start, notes §10.11)."""

    amplitude: np.ndarray
    mean: np.ndarray
    ramp: float

    def __call__(self, t: float):
        if t >= self.ramp:
            return self.mean + self.amplitude, np.zeros_like(self.amplitude)
        w = np.pi / self.ramp
        return (self.mean + self.amplitude * 0.5 * (1.0 - np.cos(w * t)),
                self.amplitude * 0.5 * w * np.sin(w * t))


@dataclass
class ForcedHistory:
    t: list = field(default_factory=list)
    q: list = field(default_factory=list)
    CL: list = field(default_factory=list)
    CM: list = field(default_factory=list)
    inner: list = field(default_factory=list)
    rms: list = field(default_factory=list)
    harmonics: dict = field(default_factory=dict)
    wall_time: float = 0.0
    steps: int = 0


def run_forced(solver: BlockSolver, bc: SurfaceCondition, motion, *, steps_per_cycle: int | None = None,
               n_cycles: int | None = None, n_harmonic_cycles: int = 1, dt: float | None = None,
               n_steps: int | None = None, time_order: int = 2, max_inner: int = 10,
               inner_tol: float = 1e-3, x_ref: float = 0.25, history: ForcedHistory | None = None,
               pseudo_levels: int = 6, s_top: float = 10.0, log=None, record=None) -> ForcedHistory:
    """March a prescribed motion (SinusoidalMotion or StepMotion) from the current (steady) state.

    Sinusoidal: ``steps_per_cycle`` x ``n_cycles`` steps; the first harmonics (complex,
    e^{i omega t} convention) of CL, CM, section cl, cm and the surface Cp over the last
    ``n_harmonic_cycles`` cycles are divided by the first harmonic of the coordinate with the
    largest amplitude (the first of equal ones): transfer functions per unit motion (per radian
    for pitch).
    Step: ``n_steps`` steps of ``dt`` (c_r/U); histories only.
    Internal iterations (dual time): the implicit operator gets a pseudo-time term 1/(J tau) with
    s = J tau cycled geometrically from (dz_min/2)^2 to ``s_top`` over ``pseudo_levels``
    iterations (the steady ADI sequence); at the physical step alone the AF iteration barely
    reduces the residual where A = M^2 is small. The converged step does not depend on tau.
    ``record(solver, dt, scheme) -> (CL, CM, fields)`` gives the loads of a step (default: the
    single block's `compute_loads`); ``fields`` (a dict of arrays) go into the harmonics.
    """
    if record is None:
        def record(s, dt_, sch_):
            L = compute_loads(s, dt_, sch_, x_ref=x_ref)
            return L.CL, L.CM, dict(cl=L.cl, cm=L.cm, cp_up=L.cp_up, cp_lo=L.cp_lo)
    h = history if history is not None else ForcedHistory()
    sch = TIME_SCHEMES[time_order]
    periodic = isinstance(motion, SinusoidalMotion)
    if periodic:
        if n_harmonic_cycles > n_cycles:
            raise ValueError("run.harmonic_cycles: must not exceed run.cycles")
        dt = 2.0 * np.pi / motion.omega / steps_per_cycle
        nsteps = steps_per_cycle * n_cycles
        first_harm = nsteps - steps_per_cycle * n_harmonic_cycles
        acc = HarmonicAccumulator(motion.omega)
    else:
        if dt is None or n_steps is None:
            raise ValueError("run.time_step and run.steps: required for a step motion")
        nsteps, first_harm, acc = n_steps, n_steps, None
        steps_per_cycle = max(n_steps // 10, 1)   # log interval
    solver.reset_history()
    t0 = _time.perf_counter()
    for n in range(nsteps):
        t = (n + 1) * dt
        solver.begin_step()
        q, qdot = motion(t)
        solver.set_surface_bc(*bc.evaluate(q, qdot))
        r0 = None
        m = 0
        for m in range(max_inner):
            info = solver.iterate(dt, sch, tau=pseudo_tau(solver, m, pseudo_levels, s_top))
            if r0 is None:
                r0 = info.rms
            elif info.rms <= inner_tol * r0:
                break
        CL, CM, fields = record(solver, dt, sch)
        h.t.append(t)
        h.q.append(np.array(q, dtype=float))
        h.CL.append(CL)
        h.CM.append(CM)
        h.inner.append(m + 1)
        h.rms.append(info.rms)
        h.steps = n + 1
        if n >= first_harm:
            acc.add(t, q=q, CL=CL, CM=CM, **fields)
        if log and n % steps_per_cycle == 0:
            log(f"  step {n:5d}  t {t:8.3f}  CL {CL:+.5f}  inner {m + 1}")
    if acc is not None:
        res = acc.result()
        q1 = res.pop("q")[int(np.argmax(np.abs(motion.amplitude)))]
        h.harmonics = {k: v / q1 for k, v in res.items()}
        h.harmonics["q1"] = q1
    h.wall_time = _time.perf_counter() - t0
    return h
