"""Flutter boundary of a flutter case: every point searched, CSV + plots + HDF5 of every response.

Mach points run in parallel processes (``concurrent.futures.ProcessPoolExecutor``, spawn start:
numba's thread pool does not survive a fork) with ``os.cpu_count() // workers`` numba threads
each; ``workers = 1`` runs in this process. A point that fails (steady or unsteady divergence,
no zero crossing within the bracket limit) is written as ``status = failed`` with the reason and
the other points still run.

Outputs in OUTDIR: ``flutter_boundary.csv`` (columns ``mach,fsi,freq_ratio,flutter_speed_m_s,
flutter_frequency_hz,mass_ratio`` then status, density, the general outputs (EAS, KEAS, dynamic
pressure, reduced frequency, critical mode, altitude), the case's experiment table row and the
errors), ``damping_M0.960.png`` per Mach, ``flutter_boundary.png`` (FSI and frequency ratio
against Mach where the case gives their references, else speed and frequency; the case's
experiment table overlaid) and ``flutter.h5`` (resolved case, every sample's histories; read back by
``store.read_flutter_h5``). ``checkpoints/M0.960.h5``: each point's responses as they finish, which
``resume`` replays (an interrupted run loses at most the response it was computing).
"""

from __future__ import annotations

import dataclasses

import csv
import math
import os
import sys
import tempfile
import time as _time
from concurrent.futures import ProcessPoolExecutor
from multiprocessing import get_context
from pathlib import Path

import numpy as np

from .search import FlutterPoint, FlutterProblem, ResponseSettings, find_flutter, inner_note
from .store import (analysis_stamp, cached_sample, checkpoint_path, fingerprint, legacy_fingerprint, load_checkpoint,
                    save_checkpoint, unused_samples, write_point_group)

__all__ = ["CSV_COLUMNS", "load_structure", "check_time_steps", "response_settings", "solve_point", "run_flutter_case", "write_boundary_csv", "write_samples_csv",
           "write_flutter_h5", "read_boundary_csv"]

#: the leading columns of flutter_boundary.csv, in this order
CSV_COLUMNS = ("mach", "fsi", "freq_ratio", "flutter_speed_m_s", "flutter_frequency_hz", "mass_ratio")
_EXTRA_COLUMNS = ("status", "density_kg_m3", "search", "altitude_m", "eas_m_s", "keas", "dynamic_pressure_pa",
                  "reduced_frequency", "critical_mode", "mach_of_speed", "fsi_experiment", "fsi_error_pct", "freq_ratio_experiment",
                  "freq_ratio_error_pct", "flutter_speed_experiment_m_s", "structural_g", "n_samples",
                  "wall_time_s", "mean_response_time_s", "message")


def worker_pool(workers: int) -> ProcessPoolExecutor:
    """Spawned worker processes that end when this process ends, however it ends (a killed parent
    otherwise leaves its workers computing and writing checkpoints that a new run also writes)."""
    return ProcessPoolExecutor(max_workers=workers, mp_context=get_context("spawn"),
                               initializer=_exit_with_parent, initargs=(os.getpid(),))


def _exit_with_parent(parent: int, poll_s: float = 1.0) -> None:
    """Worker initializer: a daemon thread ends the worker once ``parent`` is gone."""
    import threading

    def watch():
        while os.getppid() == parent:
            _time.sleep(poll_s)
        os._exit(1)

    threading.Thread(target=watch, daemon=True, name="exit-with-parent").start()


def load_structure(spec, base_dir: Path | None = None):
    """The :class:`~aerotsd.structure.ModalModel` of a ``structure`` section, damping set from g."""
    from ..structure import compute_modes, read_f06_modes, read_modal_hdf5, read_modes_csv
    from ..structure.agard445 import cupydo_modes, write_agard445_deck

    base = Path(base_dir) if base_dir is not None else Path.cwd()
    modes = None if spec.modes is None else [m - 1 for m in spec.modes]
    if spec.source == "cupydo":
        model = cupydo_modes()
    elif spec.source == "agard_plate":
        p = spec.plate
        with tempfile.TemporaryDirectory(prefix="aerotsd_plate_") as tmp:
            deck = write_agard445_deck(Path(tmp) / "agard445_plate.bdf", p.n_chord, p.n_span, n_modes=p.n_modes,
                                       material=p.material, mass=p.mass)
            model = compute_modes(deck, workdir=Path(tmp) / "run")
        modes = modes if modes is not None else list(range(min(4, model.n_modes)))
    else:
        path = base / spec.source
        suffix = path.suffix.lower()
        if suffix in (".h5", ".hdf5"):
            model = read_modal_hdf5(path)
        elif suffix == ".csv":
            model = read_modes_csv(path, generalized_masses=spec.generalized_masses,
                                   frequencies_hz=spec.frequencies_hz,
                                   generalized_stiffnesses=spec.generalized_stiffnesses,
                                   length_unit=spec.length_unit, mass_unit=spec.mass_unit)
        else:
            model = read_f06_modes(path, bdf_path=base / spec.bdf, length_unit=spec.length_unit,
                                   mass_unit=spec.mass_unit)
    if modes is not None:
        if max(modes) >= model.n_modes:
            raise ValueError(f"structure.modes: mode {max(modes) + 1} requested, the model has {model.n_modes}")
        model = model.select(modes)
    if spec.frequencies_hz is not None and suffix_of(spec.source) != ".csv":
        # frequencies replaced, shapes and generalised masses kept (e.g. Yates' FE frequencies)
        if len(spec.frequencies_hz) != model.n_modes:
            raise ValueError(f"structure.frequencies_hz: {len(spec.frequencies_hz)} values for {model.n_modes} modes")
        model = dataclasses.replace(model, frequencies_hz=np.asarray(spec.frequencies_hz, float),
                                    source=model.source + "; frequencies replaced by structure.frequencies_hz")
    return model.with_damping(structural_g=spec.structural_g)


def file_mode_number(position: int, kept) -> int:
    """The modes-file number of the mode at 1-based ``position`` among the modes kept
    (structure.modes; None: all kept); 0 (no mode) stays 0."""
    return int(kept[position - 1]) if kept is not None and position > 0 else int(position)


def suffix_of(source: str) -> str:
    return Path(source).suffix.lower() if source not in ("cupydo", "agard_plate") else ""


def response_settings(f, mach: float, kept=None) -> ResponseSettings:
    """Response settings of the ``flutter`` section ``f`` at Mach number ``mach``; ``kept``: the
    mode numbers kept (structure.modes; the excited modes are numbered as in the modes file)."""
    from ..io.flutter_case import excited_positions

    steps = f.steps_per_period
    if mach >= 1.0 and f.steps_per_period_supersonic is not None:
        steps = f.steps_per_period_supersonic
    return ResponseSettings(steps_per_period=steps, periods=f.periods, max_time_step=f.max_time_step,
                            max_inner=f.max_inner,
                            inner_tol=f.inner_tol, q_tol=f.q_tol, time_order=f.time_order, integrator=f.integrator,
                            perturbation=f.perturbation,
                            excite_mode=excited_positions(kept, f.excite_mode), skip_fraction=f.skip_fraction, extra_order=f.extra_order,
                            unloaded_damping_tol=f.unloaded_damping_tol,
                            unloaded_frequency_tol=f.unloaded_frequency_tol,
                            unloaded_growth_tol=f.unloaded_growth_tol,
                            min_excitation=f.min_excitation, channel_floor=f.channel_floor,
                            confirm_window=f.confirm_window, confirm_damping_tol=f.confirm_damping_tol,
                            pseudo_levels=f.pseudo_levels, s_top=f.s_top)


def _set_threads(n: int | None) -> None:
    if n:
        import numba

        numba.set_num_threads(max(1, min(int(n), numba.config.NUMBA_NUM_THREADS)))


def solve_point(case, base_dir, point, model, *, threads: int | None = None, verbose: bool = True,
                checkpoint: Path | None = None, resume: bool = False, progress=None) -> FlutterPoint:
    """Steady solve + flutter search of one point; never raises: failures give status "failed".
    ``progress`` (:class:`aerotsd.progress.Progress`, in-process only) shows the steady iterations
    and the steps of every computed response.

    ``checkpoint``: file saved after every response and at the end (:mod:`.store`); with
    ``resume`` a finished point is taken from it and the saved responses of an unfinished one are
    replayed instead of recomputed.
    """
    _set_threads(threads)
    log = (lambda s: print(s, flush=True)) if verbose else None
    t0 = _time.perf_counter()
    f = case.flutter
    s = case.structure
    stamp, saved = None, []
    if checkpoint is not None:
        from ..io.flutter_case import flutter_case_to_yaml

        text = flutter_case_to_yaml(case)
        stamp, analysis = fingerprint(text, point), analysis_stamp(text, point)
        if resume:
            saved, done, why = load_checkpoint(checkpoint, stamp, analysis, legacy_fingerprint(text, point))
            if done is not None:
                if log:
                    log(f"M {point.mach:.3f}: finished in {checkpoint.name} ({done.status}): not recomputed")
                return done
            if log and saved:
                log(f"M {point.mach:.3f}: {len(saved)} saved response(s) in {checkpoint.name} are replayed")
            if log and why and why != "no checkpoint":
                log(f"M {point.mach:.3f}: {why}")
    replay = (lambda v: cached_sample(saved, v)) if saved else None
    on_sample = (lambda smp: save_checkpoint(checkpoint, stamp, smp, analysis=analysis,
                                             spare=unused_samples(saved, smp))) if checkpoint is not None else None
    try:
        rho = point.density
        if rho is None:                       # matched search: start at the ISA density of its altitude
            from ..atmosphere import isa

            rho = isa(point.altitude_m).density_kg_m3
        parts = None
        if s.parts is not None:
            from ..aeroelastic.parts import parts_from_structure

            parts = parts_from_structure(Path(base_dir or ".") / s.parts)
        aero_base = base_dir if case.case is None else (Path(base_dir or ".") / case.case).parent
        prob = FlutterProblem.from_case(case.steady_case(point.mach), model, base_dir=aero_base, density=rho,
                                        mass_ratio=point.mass_ratio, settings=response_settings(f, point.mach, s.modes), x0=s.x0,
                                        parts=parts, length_scale=case.length_scale(), exclude=tuple(s.exclude),
                                        progress=progress)
        levels = prob.pseudo_levels
        if log and levels and f.max_inner < levels:
            log(f"M {point.mach:.3f}: warning: max_inner = {f.max_inner} is less than one cycle of the "
                f"{levels} dual-time pseudo steps: the internal iterations do not converge")
        if log:
            st = prob.run.steady
            log(f"M {point.mach:.3f}: steady {st.iterations} iterations ({prob.steady_wall_time_s:.1f} s, "
                f"converged {st.converged}); dt {prob.time_step(point.velocity_guess)[0]:.3f} c_r/U, "
                f"{prob.time_step(point.velocity_guess)[2]} steps per response")
        fp = find_flutter(prob, point.velocity_guess, growth=f.growth, max_bracket=f.max_bracket,
                          damping_tol=f.damping_tol, speed_rtol=f.speed_rtol, max_samples=f.max_samples,
                          b_s=f.b_s, omega_alpha=f.omega_alpha, b_ref=case.reference_semichord(),
                          structural_g=s.structural_g, search=point.search, altitude_m=point.altitude_m, log=log,
                          replay=replay, on_sample=on_sample, progress=progress, sweep=point.sweep or ())
        fp.critical_mode = file_mode_number(fp.critical_mode, s.modes)
    except Exception as exc:   # noqa: BLE001 -- one failed point must not stop the others
        fp = FlutterPoint.failed(point, f"{type(exc).__name__}: {exc}", samples=getattr(exc, "samples", []),
                                 structural_g=s.structural_g)
        if log:
            log(f"M {point.mach:.3f}: FAILED: {fp.message}")
    fp.wall_time_s = _time.perf_counter() - t0
    note = inner_note(fp.samples, f.max_inner)
    if log and note:
        log(f"M {point.mach:.3f}: note: {note}")
    if checkpoint is not None:
        save_checkpoint(checkpoint, stamp, fp.samples, fp, analysis, spare=unused_samples(saved, fp.samples))
    if log and fp.status == "ok":
        log(f"M {point.mach:.3f}: {point_summary(fp)} ({len(fp.samples)} responses, {fp.wall_time_s:.0f} s)")
    return fp


def point_summary(fp: FlutterPoint) -> str:
    """One line: speed, KEAS, q, frequency, k, critical mode; altitude, FSI and ratio where known."""
    txt = (f"flutter at {fp.flutter_speed_m_s:.2f} m/s ({fp.keas:.1f} KEAS, q {fp.dynamic_pressure_pa:.0f} Pa), "
           f"{fp.flutter_frequency_hz:.3f} Hz, k {fp.reduced_frequency:.4f}, mode {fp.critical_mode}")
    if math.isfinite(fp.altitude_m):
        txt += f", altitude {fp.altitude_m:.1f} m (V / a = {fp.mach_of_speed:.4f})"
    if math.isfinite(fp.fsi):
        txt += f", FSI {fp.fsi:.4f}"
    if math.isfinite(fp.freq_ratio):
        txt += f", freq. ratio {fp.freq_ratio:.4f}"
    return txt


#: guidelines of the pre-run check (study: examples/pitch_plunge/README.md, examples/agard445/README.md)
MIN_STEPS_PER_PERIOD = 8


def check_time_steps(case, model, points=None) -> list[str]:
    """Warnings, before any run, for a step the studies call inadequate: a step above 0.6 c_r/U at a
    point's starting speed (``flutter.max_time_step`` raised above its default) or fewer than
    8 steps per period of the highest mode (``flutter.steps_per_period``), each naming the field."""
    f = case.flutter
    c_r = case.root_chord_m()
    fmax = float(np.max(model.frequencies_hz))
    default_max = type(f).model_fields["max_time_step"].default
    out = []
    for p in points if points is not None else case.resolved_points():
        steps = f.steps_per_period_supersonic if p.mach >= 1.0 and f.steps_per_period_supersonic else f.steps_per_period
        field = "steps_per_period_supersonic" if steps is not f.steps_per_period else "steps_per_period"
        dt = min(1.0 / (steps * fmax), f.max_time_step * c_r / p.velocity_guess) * p.velocity_guess / c_r
        if dt > default_max * (1 + 1e-9):
            out.append(f"flutter.max_time_step = {f.max_time_step}: the step at M {p.mach:.3f} and the starting "
                       f"speed {p.velocity_guess:.1f} m/s is {dt:.2f} c_r/U, above {default_max} c_r/U, where the "
                       "time-step error of the flutter speed grows as dt^2 (examples/pitch_plunge/README.md)")
        if steps < MIN_STEPS_PER_PERIOD:
            out.append(f"flutter.{field} = {steps}: fewer than {MIN_STEPS_PER_PERIOD} steps per period of the "
                       f"highest mode ({fmax:.2f} Hz)")
    return list(dict.fromkeys(out))


def _experiment_row(rows, mach):
    for r in rows:
        if abs(r["mach"] - mach) <= 5e-4:
            return r
    return None


def _fmt(v):
    if v is None:
        return "nan"
    if isinstance(v, str):
        return v
    return "nan" if not math.isfinite(v) else f"{v:.6g}"


def write_boundary_csv(points: list[FlutterPoint], path: Path, experiment=()) -> Path:
    """flutter_boundary.csv: CSV_COLUMNS first, then status, general outputs, the ``experiment``
    table row at the same Mach (rows of :meth:`FlutterCase.experiment_rows`) and errors %."""
    path = Path(path)
    nan = math.nan
    with path.open("w", newline="") as fh:
        w = csv.writer(fh)
        w.writerow(CSV_COLUMNS + _EXTRA_COLUMNS)
        for p in points:
            e = _experiment_row(experiment, p.mach) or {}
            fe = e.get("fsi", nan)
            re_ = e.get("freq_ratio", nan)
            rt = [s.wall_time_s for s in p.samples if s.history is not None]
            w.writerow([_fmt(v) for v in (
                p.mach, p.fsi, p.freq_ratio, p.flutter_speed_m_s, p.flutter_frequency_hz, p.mass_ratio, p.status,
                p.density, p.search, p.altitude_m, p.eas_m_s, p.keas, p.dynamic_pressure_pa, p.reduced_frequency,
                float(p.critical_mode), p.mach_of_speed,
                fe, 100.0 * (p.fsi / fe - 1.0), re_, 100.0 * (p.freq_ratio / re_ - 1.0),
                e.get("velocity_m_s", nan), p.structural_g, float(len(p.samples)), p.wall_time_s,
                float(np.mean(rt)) if rt else math.nan)] + [p.message.replace("\n", " ")])
    return path


def read_boundary_csv(path) -> list[dict]:
    """Rows of flutter_boundary.csv; numbers as floats (NaN for a failed point), text as str."""
    with Path(path).open() as fh:
        rows = list(csv.DictReader(fh))
    out = []
    for r in rows:
        d = {}
        for k, v in r.items():
            try:
                d[k] = float(v)
            except ValueError:
                d[k] = v
        out.append(d)
    return out


def write_flutter_h5(points: list[FlutterPoint], path: Path, case=None) -> Path:
    """flutter.h5: /M0.960/attrs (the flutter point), /M0.960/sample_00/{t, q, qdot, Q, CL, inner} with the
    sample's velocity, damping, frequency, time step and identified modes (velocity m/s, t s, q per mode)."""
    import h5py

    from .. import __version__

    path = Path(path)
    with h5py.File(path, "w") as f:
        f.attrs["aerotsd_version"] = __version__
        f.attrs["units"] = "velocity m/s, density kg/m^3, frequency Hz, t s, q generalised coordinates (m/m)"
        if case is not None:
            from ..io.flutter_case import flutter_case_to_yaml

            f.attrs["case_yaml"] = flutter_case_to_yaml(case)
        for p in points:
            write_point_group(f.create_group(f"M{p.mach:.3f}"), p)
    return path


def _collect(points, futures) -> list[FlutterPoint]:
    """Results of the futures (local processes or Dask tasks), in point order; a crashed worker or
    a lost task fails its point only."""
    results = []
    for p, fu in zip(points, futures):
        try:
            results.append(fu.result())
        except Exception as exc:   # noqa: BLE001
            results.append(FlutterPoint.failed(p, f"worker failed: {type(exc).__name__}: {exc}"))
    return results


def _run_on_cluster(scheduler: str, tasks, base_dir, verbose, resume) -> list[FlutterPoint]:
    """Each task (case, point, model, checkpoint) as one Dask task (``distributed``); results come
    back to this process."""
    try:
        from distributed import Client
    except ImportError as exc:
        from ..structure.errors import OptionalDependencyError

        raise OptionalDependencyError(f"--scheduler needs the Dask 'distributed' package ({exc}); "
                                      "pip install aerotsd[cluster]") from None
    try:
        client = Client(scheduler, timeout="10s")
    except (OSError, TimeoutError) as exc:
        raise ValueError(f"--scheduler: cannot connect to the Dask scheduler at {scheduler!r}: {exc}") from None
    with client:
        if verbose:
            print(f"Dask scheduler {scheduler}: {len(client.scheduler_info().get('workers', {}))} worker(s); "
                  "the points' logs go to the workers' output", flush=True)
        futs = [client.submit(solve_point, c, base_dir, p, model, verbose=verbose, checkpoint=ck, resume=resume,
                              pure=False) for c, p, model, ck in tasks]
        return _collect([t[1] for t in tasks], futs)


def run_flutter_case(case, base_dir, outdir, *, mach: list[float] | None = None, workers: int = 1,
                     verbose: bool = True, resume: bool = False, scheduler: str | None = None,
                     progress=None) -> list[FlutterPoint]:
    """Search every flutter point of ``case`` (restricted to ``mach``) and write the outputs to ``outdir``.

    Every response is checkpointed in ``outdir/checkpoints``; ``resume`` reuses those of an earlier
    (interrupted) run of the same case instead of recomputing them. ``scheduler``: address of a
    Dask scheduler (``tcp://host:8786``): the points run as tasks on its workers instead of local
    processes (``workers`` is then unused; case, structure files and ``outdir`` must be at the same
    paths on the workers, e.g. a shared file system, for checkpoints to be kept). A case with
    ``models`` writes each model into ``outdir/<model name>/`` and returns all their points; the
    points of all models share the workers (one task per model and Mach number).
    """
    runs = ([(mc, Path(outdir) / name) for name, mc in case.model_cases()] if case.models is not None
            else [(case, Path(outdir))])
    tasks, plan = [], []
    for c, od in runs:
        points = c.resolved_points(mach)
        model = load_structure(c.structure, base_dir)
        for msg in check_time_steps(c, model, points):      # also when quiet: before any work
            print(f"warning: {msg}", file=sys.stderr, flush=True)
        od.mkdir(parents=True, exist_ok=True)
        plan.append((c, od, len(points), model))
        tasks += [(c, p, model, checkpoint_path(od, p.mach)) for p in points]
    workers = max(1, min(int(workers), len(tasks)))
    threads = max(1, (os.cpu_count() or 1) // workers)
    if workers == 1:
        import numba

        threads = numba.get_num_threads()       # in this process: as configured (NUMBA_NUM_THREADS)
    if verbose:
        for c, _, n, model in plan:
            modes = f", {model.n_modes} modes ({', '.join(f'{v:.2f}' for v in model.frequencies_hz)} Hz)"
            print(f"flutter case '{c.name}': {n} point(s){modes}, g = {c.structure.structural_g}; "
                  + (f"Dask scheduler {scheduler}" if scheduler else f"{workers} worker(s) x {threads} thread(s)"),
                  flush=True)
    if scheduler is not None:
        results = _run_on_cluster(scheduler, tasks, base_dir, verbose, resume)
    elif workers == 1:
        from ..progress import SILENT

        track = (progress or SILENT).track(tasks, "flutter points", unit="Mach points", note=lambda t: f"M {t[1].mach:.3f}")
        results = [solve_point(c, base_dir, p, model, verbose=verbose, checkpoint=ck, resume=resume, progress=progress)
                   for c, p, model, ck in track]
    else:
        with worker_pool(workers) as ex:
            futs = [ex.submit(solve_point, c, base_dir, p, model, threads=threads, verbose=verbose, checkpoint=ck,
                              resume=resume) for c, p, model, ck in tasks]
            results = _collect([t[1] for t in tasks], futs)
    out, k = [], 0
    for c, od, n, _ in plan:
        _write_outputs(c, results[k:k + n], od)
        out += results[k:k + n]
        k += n
    if case.models is not None:
        from .compare import compare_models

        files = compare_models(outdir, [m.name for m in case.models], title=case.output.title or case.name,
                               configurations={m.name: m.configuration or m.name for m in case.models},
                               families={m.name: tuple(m.modes) if m.modes is not None else None for m in case.models})
        if verbose:
            print("wrote " + ", ".join(str(f) for f in files), flush=True)
    return out


#: the columns of samples.csv, one row per response
SAMPLE_COLUMNS = ("mach", "sample", "velocity_m_s", "density_kg_m3", "keas", "dynamic_pressure_pa", "damping_ratio",
                  "frequency_hz", "excitation", "log_decrement_damping", "modes", "passed_over", "inner_mean",
                  "inner_at_max", "wall_time_s", "error")


def write_samples_csv(points, path) -> Path:
    """samples.csv: every response of every point in the order computed, with its critical mode
    (damping ratio, frequency, excitation: its share of the record), the logarithmic-decrement
    check, the numbers of modes kept and passed over, the internal iterations and the wall time."""
    from ..atmosphere import KNOT, equivalent_airspeed

    path = Path(path)
    with path.open("w", newline="") as fh:
        w = csv.writer(fh)
        w.writerow(SAMPLE_COLUMNS)
        for p in points:
            for k, s in enumerate(p.samples):
                crit = (min(s.modes, key=lambda m: abs(m.frequency_hz - s.frequency_hz))   # the critical mode
                        if s.modes and math.isfinite(s.frequency_hz) else None)
                rho = s.density if math.isfinite(s.density) else p.density
                w.writerow([f"{p.mach:.4f}", k, f"{s.velocity:.4f}", f"{rho:.6g}",
                            f"{float(equivalent_airspeed(s.velocity, rho)) / KNOT:.2f}", f"{0.5 * rho * s.velocity ** 2:.1f}",
                            f"{s.damping_ratio:+.6f}", f"{s.frequency_hz:.4f}",
                            f"{math.nan if crit is None else crit.excitation:.5f}",
                            f"{math.nan if s.log_decrement_damping is None else s.log_decrement_damping:+.6f}",
                            len(s.modes), len(s.unloaded), f"{s.inner_mean:.2f}", f"{s.inner_at_max:.3f}",
                            f"{s.wall_time_s:.1f}", s.error or s.note or ""])
    return path


def _write_outputs(case, results, outdir) -> None:
    """flutter_boundary.csv, samples.csv, flutter.h5 and the plots of one case's points."""
    experiment = case.experiment_rows()
    write_boundary_csv(results, outdir / "flutter_boundary.csv", experiment)
    write_samples_csv(results, outdir / "samples.csv")
    write_flutter_h5(results, outdir / "flutter.h5", case)
    if case.output.plots:
        from ..plotting.flutter import plot_boundary, plot_damping

        for p in results:
            if p.samples:
                plot_damping(p, outdir / f"damping_M{p.mach:.3f}.png")
        plot_boundary(results, outdir / "flutter_boundary.png", experiment=experiment,
                      experiment_label=case.flutter.experiment_label, title=case.output.title or case.name)
