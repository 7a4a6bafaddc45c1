"""Run a validated case: geometry -> grid -> block solver -> steady / forced motion -> results.

Everything the command line does is reachable from here (`run_case`).
"""

from __future__ import annotations

import time
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from . import __version__
from .geometry import ControlSurface, LiftingSurface, Planform, agard445_planform, f5_wing_planform, section_from_spec
from .grid.sheared import GridSpec, ShearedGrid, build_sheared_grid
from .io.case import AspectRatio, Case, CaseError, Stations, Trapezoid
from .tsd.boundary import SurfaceCondition, control_shape, pitch_shape, plunge_shape, surface_slopes
from .tsd.coefficients import COEFFICIENT_SETS, custom
from .tsd.loads import compute_loads
from .tsd.march import ForcedHistory, SinusoidalMotion, SteadyControls, SteadyHistory, StepMotion, run_forced, solve_steady
from .tsd.solver import BlockSolver, SolverDivergence


@dataclass
class RunResult:
    case: Case
    grid: ShearedGrid
    solver: BlockSolver
    c_ref: float
    steady: SteadyHistory = field(default_factory=SteadyHistory)
    forced: ForcedHistory | None = None
    steady_loads: object = None
    error: str | None = None
    stats: dict = field(default_factory=dict)


def build_planform(spec) -> Planform:
    if spec == "agard445":
        return agard445_planform()
    if spec == "f5":
        return f5_wing_planform()
    if isinstance(spec, Trapezoid):
        return Planform.trapezoid(spec.root_chord, spec.tip_chord, spec.semispan, sweep_le_deg=spec.sweep_le_deg)
    if isinstance(spec, AspectRatio):
        return Planform.from_aspect_ratio(spec.aspect_ratio, spec.taper_ratio, spec.sweep_le_deg, root_chord=spec.root_chord)
    if isinstance(spec, Stations):
        return Planform(y=np.array(spec.y, float), x_le=np.array(spec.x_le, float), chord=np.array(spec.chord, float))
    raise CaseError(f"geometry.planform: unknown form {spec!r}")


def build_surface(case: Case, base_dir: Path | None = None) -> LiftingSurface:
    g = case.geometry
    pf = build_planform(g.planform)
    kw = dict(base_dir=base_dir) if base_dir is not None else {}
    root = section_from_spec(g.section, field="geometry.section", **kw)
    tip = section_from_spec(g.tip_section, field="geometry.tip_section", **kw) if g.tip_section is not None else None
    cs = tuple(ControlSurface(c.name, c.hinge_fraction, c.y_start, c.y_end) for c in g.control_surfaces)
    return LiftingSurface(planform=pf, root_section=root, tip_section=tip, twist_deg=tuple(g.twist_deg),
                          incidence_deg=g.incidence_deg, control_surfaces=cs)


def build_grid(case: Case, surface: LiftingSurface) -> tuple[ShearedGrid, float]:
    pf = surface.planform
    c_r = float(pf.chord[0])
    x0 = float(pf.x_le[0])
    spec = GridSpec(**case.grid.model_dump(), quasi_2d=case.geometry.quasi_2d)
    grid = build_sheared_grid(
        spec,
        lambda y: (pf.x_le_at(y * c_r) - x0) / c_r,
        lambda y: pf.chord_at(y * c_r) / c_r,
        lambda y: pf.dx_le_dy(y * c_r),
        lambda y: pf.dchord_dy(y * c_r),
        pf.semispan / c_r,
    )
    return grid, c_r


def coefficients(case: Case):
    f = case.flow
    if isinstance(f.coefficients, str):
        return COEFFICIENT_SETS[f.coefficients](f.mach, f.gamma)
    return custom(f.mach, f.coefficients.F, f.coefficients.G, f.coefficients.H, f.gamma)


def default_faces(case: Case) -> dict:
    faces = {"ymin": "symmetry"}
    if case.geometry.quasi_2d:
        faces["ymax"] = "symmetry"
    faces.update(case.block.faces)
    return faces


def prepare(case: Case, base_dir: Path | None = None) -> RunResult:
    """All set-up work (validated geometry, grid, solver, surface condition) before any iteration."""
    surface = build_surface(case, base_dir)
    grid, c_r = build_grid(case, surface)
    solver = BlockSolver(grid, coefficients(case), default_faces(case), name="wing")
    res = RunResult(case=case, grid=grid, solver=solver, c_ref=c_r)
    res.surface = surface
    shapes = []
    m = case.run.motion
    if case.run.kind == "forced":
        if m is None:
            raise CaseError("run.motion: required when run.kind is 'forced'")
        if m.law == "step" and (case.run.time_step is None or case.run.steps is None):
            raise CaseError("run.time_step, run.steps: required for a step motion (run.motion.law: step)")
        if m.kind == "pitch":
            shapes = [pitch_shape(grid, m.axis_x)]
        elif m.kind == "plunge":
            shapes = [plunge_shape(grid)]
        else:
            names = [c.name for c in surface.control_surfaces]
            if m.control not in names:
                raise CaseError(f"run.motion.control: '{m.control}' is not a control surface; defined: {names}")
            shapes = [control_shape(grid, surface, m.control, c_r)]
    up, lo = surface_slopes(grid, surface, c_r)
    for c in case.geometry.control_surfaces:     # static hinge rotations enter the slopes
        if c.deflection_deg:
            d = np.radians(c.deflection_deg) * control_shape(grid, surface, c.name, c_r).slope
            up, lo = up + d, lo + d
    res.bc = SurfaceCondition(grid, up, lo, np.radians(case.flow.alpha_deg), shapes)
    return res


def execute(res: RunResult, log=None) -> RunResult:
    """March the prepared case; on divergence the partial histories stay in ``res``."""
    case = res.case
    t0 = time.perf_counter()
    try:
        st = case.run.steady
        m = case.run.motion
        if case.run.kind == "forced" and m.kind != "plunge" and m.mean_deg:
            # steady state at the mean position
            res.bc.base_up += np.radians(m.mean_deg) * res.bc.shapes[0].slope
            res.bc.base_lo += np.radians(m.mean_deg) * res.bc.shapes[0].slope
        solve_steady(res.solver, res.bc, SteadyControls(**st.model_dump()),
                     history=res.steady, log=log)
        res.steady_loads = compute_loads(res.solver, None, None)
        if log:
            log(f"steady: {res.steady.iterations} iterations, rms {res.steady.rms[-1]:.3e}, "
                f"converged {res.steady.converged}, CL {res.steady_loads.CL:+.5f}, CM {res.steady_loads.CM:+.5f}")
        if case.run.kind == "forced":
            amp = m.amplitude_deg if m.kind == "plunge" else np.radians(m.amplitude_deg)
            if m.law == "sinusoidal":
                motion = SinusoidalMotion(omega=2.0 * m.reduced_frequency, amplitude=np.array([amp]), mean=np.array([0.0]))
            else:
                motion = StepMotion(amplitude=np.array([amp]), mean=np.array([0.0]), ramp=m.ramp)
            res.forced = ForcedHistory()
            run_forced(res.solver, res.bc, motion, steps_per_cycle=case.run.steps_per_cycle, n_cycles=case.run.cycles,
                       n_harmonic_cycles=case.run.harmonic_cycles, dt=case.run.time_step, n_steps=case.run.steps,
                       time_order=case.run.time_order,
                       max_inner=case.run.max_inner, inner_tol=case.run.inner_tol,
                       x_ref=m.axis_x if m.kind == "pitch" else 0.25, history=res.forced, log=log)
    except SolverDivergence as exc:
        res.error = str(exc)
    finally:
        res.stats = dict(wall_time_s=time.perf_counter() - t0, nodes=res.grid.n_nodes,
                         grid_shape=list(res.grid.shape), version=__version__,
                         steady_iterations=res.steady.iterations,
                         forced_steps=res.forced.steps if res.forced else 0)
    return res


def run_case(case: Case, base_dir: Path | None, outdir: Path, log=None) -> RunResult:
    """Prepare, march, write results.h5 and plots into ``outdir`` (also after a divergence)."""
    from .io.results import write_results

    res = prepare(case, base_dir)
    if log:
        log(f"case '{case.name}': grid {res.grid.shape} ({res.grid.n_nodes} nodes), M = {case.flow.mach}")
    execute(res, log)
    outdir.mkdir(parents=True, exist_ok=True)
    write_results(res, outdir / "results.h5")
    if case.output.plots and res.steady_loads is not None:
        from .plotting.cp import plot_case
        plot_case(res, outdir)
    return res
