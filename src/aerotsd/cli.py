"""Command line: thin sub-commands over the library (`aerotsd run|bench|modes|flutter|info|schema`)."""

from __future__ import annotations

import argparse
import errno
import shutil
import sys
import tempfile
from pathlib import Path

#: exit status of an output that cannot be written (folder not writable, disk full)
RC_OUTPUT = 4


class OutputError(OSError):
    """The output folder cannot be created or written; the message says which and why."""


def check_output_folder(out: Path, need_bytes: int = 0) -> None:
    """Create ``out`` and write a probe file in it, and check ``need_bytes`` are free, before any work."""
    made = [p for p in [out, *out.parents] if not p.exists()]
    try:
        out.mkdir(parents=True, exist_ok=True)
        with tempfile.NamedTemporaryFile(dir=out, prefix=".aerotsd_probe_"):
            pass
        free = shutil.disk_usage(out).free
    except OSError as exc:
        raise OutputError(f"output folder {out}: cannot be written ({exc.strerror or exc}); choose another "
                          "with -o") from None
    finally:
        for p in made:          # leave no folder behind: a case that fails in set-up writes nothing
            try:
                p.rmdir()
            except OSError:
                pass
    if free < need_bytes:
        raise OutputError(f"output folder {out}: {free / 2**20:.1f} MiB free, the results need about "
                          f"{need_bytes / 2**20:.1f} MiB; free space or choose another folder with -o")


def _write_failure(exc: OSError, out: Path, kept: str) -> int:
    why = "disk full" if exc.errno in (errno.ENOSPC, errno.EDQUOT, errno.EFBIG) else "write failed"
    print(f"error: output {why}: {exc}\n{kept}", file=sys.stderr)
    return RC_OUTPUT


def _run(args) -> int:
    from .io.case import load_case
    from .run import run_case

    case, base = load_case(args.case)
    out = Path(args.output) if args.output else Path(case.name)
    g = case.grid
    # phi, grid and Cp arrays (float64) with a margin: a full disk is found before any work
    nodes = (2 * g.n_chord + 40) * (g.n_span + 20) * 80
    check_output_folder(out, need_bytes=8 * nodes * (6 if args.vtk else 2))
    try:
        from .progress import Progress

        res = run_case(case, base, out, log=None if args.quiet else print, progress=Progress(quiet=args.quiet))
    except OSError as exc:
        return _write_failure(exc, out, "the run finished but its results could not be saved")
    if args.vtk:
        from .io.vtk import write_run_vtk

        try:
            written = write_run_vtk(res, out)
        except OSError as exc:
            return _write_failure(exc, out, f"results.h5 was written in {out}; the ParaView files are incomplete")
        if not args.quiet:
            print("wrote " + ", ".join(str(p) for p in written) + " (ParaView)")
    if res.error:
        print(f"error: {res.error}\nresults computed up to the failure are in {out / 'results.h5'}", file=sys.stderr)
        return 3
    if not args.quiet:
        print(f"wrote {out / 'results.h5'} ({res.stats['wall_time_s']:.1f} s)")
    return 0


def _info(args) -> int:
    from .info import describe

    for path in args.files:
        print(describe(path))
    return 0


def _bench(args) -> int:
    from .bench import main_json

    print(main_json(args.iterations))
    return 0


def _modes(args) -> int:
    from .structure import MystranError, OptionalDependencyError, StructureError, compute_modes, write_modal_hdf5

    try:
        model = compute_modes(args.bdf, workdir=args.workdir, n_modes=args.n_modes)
    except (StructureError, MystranError, OptionalDependencyError) as exc:
        print(f"error: {exc}", file=sys.stderr)
        return 1
    for i, f in enumerate(model.frequencies_hz, 1):
        print(f"mode {i:3d}: {f:10.4f} Hz")
    if args.output:
        write_modal_hdf5(model, args.output)
        print(f"wrote {args.output}")
    return 0


def _flutter(args) -> int:
    import time

    from .flutter.boundary import run_flutter_case
    from .io.flutter_case import load_flutter_case
    from .structure import MystranError, OptionalDependencyError

    if args.workers < 1:
        raise ValueError(f"--workers: must be >= 1; got {args.workers}")
    case, base = load_flutter_case(args.case)
    case.resolved_points(args.mach)     # a --mach that is not a point of the case: error before any work
    if args.models:
        from .io.case import CaseError

        names = [m.name for m in case.models or []]
        bad = [m for m in args.models if m not in names]
        if bad:
            raise CaseError(f"--models: {bad} not among the case's models {names}")
        case = case.model_copy(update=dict(models=[m for m in case.models if m.name in args.models]))
    out = Path(args.output) if args.output else Path(case.name)
    check_output_folder(out, need_bytes=2**20)
    t0 = time.perf_counter()
    try:
        if args.aero == "dlm":
            from .flutter.linear import run_dlm_case

            pts = run_dlm_case(case, base, out, mach=args.mach, verbose=not args.quiet)
        else:
            from .progress import Progress

            pts = run_flutter_case(case, base, out, mach=args.mach, workers=args.workers, verbose=not args.quiet,
                                   resume=args.resume, scheduler=args.scheduler, progress=Progress(quiet=args.quiet))
    except KeyboardInterrupt:
        print(f"interrupted: the responses computed so far are in {out / 'checkpoints'}; run the same "
              "command with --resume to continue", file=sys.stderr)
        return 130
    except MystranError as exc:
        print(f"error: structure: {exc}", file=sys.stderr)
        return 1
    except OptionalDependencyError as exc:
        print(f"error: {exc}", file=sys.stderr)
        return 1
    except OSError as exc:
        return _write_failure(exc, out, f"the responses saved before are in {out / 'checkpoints'}; free space "
                                        "and run the same command with --resume to continue")
    if args.vtk:
        from .io.vtk import write_modes_vtk

        for name, mc in case.model_cases():       # a case with models: OUTDIR/<model>/modes.vtm
            try:
                p = write_modes_vtk(mc, base, (out if case.models is None else out / name) / "modes.vtm")
            except OSError as exc:
                return _write_failure(exc, out, "the flutter outputs were written; the ParaView files are incomplete")
            if not args.quiet:
                print(f"wrote {p} (splined mode shapes, ParaView)")
    failed = [p for p in pts if p.status != "ok"]
    if not args.quiet:
        h5 = "flutter_dlm.h5" if args.aero == "dlm" else "flutter.h5"
        dirs = [out / name for name, _ in case.model_cases()] if case.models is not None else [out]
        files = ", ".join(f"{d / 'flutter_boundary.csv'}, {d / h5}" for d in dirs)
        print(f"wrote {files} ({time.perf_counter() - t0:.0f} s)")
    if failed:
        print(f"error: {len(failed)} of {len(pts)} flutter point(s) failed: "
              + "; ".join(f"M {p.mach}: {p.message}" for p in failed), file=sys.stderr)
        return 3
    return 0


def _schema(args) -> int:
    from .io.schema_doc import case_reference

    text = case_reference()
    if args.output:
        Path(args.output).write_text(text)
        print(f"wrote {args.output}")
    else:
        print(text, end="")
    return 0


def _compare(args) -> int:
    from .flutter.compare import compare_models

    series = {}
    for item in args.series:
        label, sep, dirs = item.partition("=")
        if not sep or not label or not dirs:
            raise ValueError(f"series: give LABEL=DIR[,DIR...], got {item!r}")
        folders = [Path(d) for d in dirs.split(",")]
        for d in folders:
            if not ((d / "flutter.h5").exists() or (d / "flutter_boundary.csv").exists()):
                raise FileNotFoundError(f"series {label}: {d} holds no flutter.h5 or flutter_boundary.csv")
        series[label] = folders
    files = compare_models(Path(args.output), series, title=args.title)
    print("wrote " + ", ".join(str(f) for f in files))
    return 0


def build_parser() -> argparse.ArgumentParser:
    p = argparse.ArgumentParser(prog="aerotsd", description="Transonic small-disturbance aeroelastic analysis")
    sub = p.add_subparsers(dest="command", required=True)
    r = sub.add_parser("run", help="run a case file (steady or forced motion)")
    r.add_argument("case")
    r.add_argument("-o", "--output", help="output folder (default: a folder named after the case)")
    r.add_argument("-q", "--quiet", action="store_true", help="no progress or log output")
    r.add_argument("--vtk", action="store_true",
                   help="also write ParaView files: OUTDIR/solution.vtm (surface Cp, volume potential and "
                        "velocity of every block) and, for a sinusoidal motion, OUTDIR/cp_cycle.pvd")
    r.set_defaults(func=_run)
    b = sub.add_parser("bench", help="benchmark the AF step on a ~250,000-node grid")
    b.add_argument("--json", action="store_true", help="print JSON (the only format)")
    b.add_argument("--iterations", type=int, default=20)
    b.set_defaults(func=_bench)
    m = sub.add_parser("modes", help="normal modes of a NASTRAN deck with MYSTRAN (SOL 103)")
    m.add_argument("bdf")
    m.add_argument("--workdir")
    m.add_argument("-n", "--n-modes", type=int)
    m.add_argument("-o", "--output", help="write the modal model to this HDF5 file")
    m.set_defaults(func=_modes)
    fl = sub.add_parser("flutter", help="flutter boundary of a flutter case file (damping of coupled responses)")
    fl.add_argument("case")
    fl.add_argument("-o", "--output", help="output folder (default: a folder named after the case)")
    fl.add_argument("--mach", type=float, nargs="+", help="run only these Mach numbers of the case")
    fl.add_argument("--models", nargs="+", metavar="NAME", help="run only these models of a case with models")
    fl.add_argument("--workers", type=int, default=1, help="flutter points (of every model) in parallel processes")
    fl.add_argument("--resume", action="store_true",
                    help="reuse the responses an earlier (interrupted) run of the same case saved in "
                         "OUTDIR/checkpoints: finished points are kept, saved responses replayed")
    fl.add_argument("--scheduler", metavar="ADDRESS",
                    help="run the Mach points as tasks on a Dask cluster (tcp://host:8786; needs aerotsd[cluster])")
    fl.add_argument("--aero", choices=("tsd", "dlm"), default="tsd",
                    help="tsd: coupled TSD responses (default); dlm: the linear doublet-lattice k method "
                         "(subsonic points, settings flutter.dlm), a cross-check in seconds")
    fl.add_argument("-q", "--quiet", action="store_true", help="no progress or log output")
    fl.add_argument("--vtk", action="store_true",
                    help="also write OUTDIR/modes.vtm (OUTDIR/<model>/modes.vtm of a case with models): the mode "
                         "shapes splined onto every lifting surface and the structural nodes (ParaView)")
    fl.set_defaults(func=_flutter)
    c = sub.add_parser("compare", help="compare the flutter of several models or runs (KEAS against Mach, "
                                         "responses overlaid at a common speed)")
    c.add_argument("series", nargs="+", metavar="LABEL=DIR[,DIR...]",
                   help="a model's result folders (flutter.h5 or flutter_boundary.csv), points merged by Mach")
    c.add_argument("-o", "--output", required=True, help="output folder")
    c.add_argument("--title")
    c.set_defaults(func=_compare)
    i = sub.add_parser("info", help="what a results.h5, flutter.h5 or checkpoint file holds")
    i.add_argument("files", nargs="+")
    i.set_defaults(func=_info)
    sc = sub.add_parser("schema", help="print the case-file reference (every field of run and flutter cases)")
    sc.add_argument("-o", "--output", help="write it to this file (docs/case-reference.md)")
    sc.set_defaults(func=_schema)
    return p


def main(argv=None) -> int:
    args = build_parser().parse_args(argv)
    try:
        return args.func(args)
    except OutputError as exc:
        print(f"error: {exc}", file=sys.stderr)
        return RC_OUTPUT
    except (ValueError, FileNotFoundError) as exc:
        # case, geometry, grid and input errors name their field; no traceback for bad input
        print(f"error: {exc}", file=sys.stderr)
        return 2


if __name__ == "__main__":
    sys.exit(main())
