"""Command line: thin sub-commands over the library (`aerotsd run|bench|modes|flutter|schema`)."""

from __future__ import annotations

import argparse
import sys
from pathlib import Path


def _run(args) -> int:
    from .io.case import load_case
    from .run import run_case

    case, base = load_case(args.case)
    out = Path(args.output) if args.output else Path(case.name)
    res = run_case(case, base, out, log=None if args.quiet else print)
    if res.error:
        print(f"error: {res.error}\nresults computed up to the failure are in {out / 'results.h5'}", file=sys.stderr)
        return 3
    if not args.quiet:
        print(f"wrote {out / 'results.h5'} ({res.stats['wall_time_s']:.1f} s)")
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
    out = Path(args.output) if args.output else Path(case.name)
    t0 = time.perf_counter()
    try:
        if args.aero == "dlm":
            from .flutter.linear import run_dlm_case

            pts = run_dlm_case(case, base, out, mach=args.mach, verbose=not args.quiet)
        else:
            pts = run_flutter_case(case, base, out, mach=args.mach, workers=args.workers, verbose=not args.quiet,
                                   resume=args.resume, scheduler=args.scheduler)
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
    failed = [p for p in pts if p.status != "ok"]
    if not args.quiet:
        h5 = "flutter_dlm.h5" if args.aero == "dlm" else "flutter.h5"
        print(f"wrote {out / 'flutter_boundary.csv'}, {out / h5} ({time.perf_counter() - t0:.0f} s)")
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


def build_parser() -> argparse.ArgumentParser:
    p = argparse.ArgumentParser(prog="aerotsd", description="Transonic small-disturbance aeroelastic analysis")
    sub = p.add_subparsers(dest="command", required=True)
    r = sub.add_parser("run", help="run a case file (steady or forced motion)")
    r.add_argument("case")
    r.add_argument("-o", "--output", help="output folder (default: a folder named after the case)")
    r.add_argument("-q", "--quiet", action="store_true")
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
    fl.add_argument("--workers", type=int, default=1, help="Mach points in parallel processes")
    fl.add_argument("--resume", action="store_true",
                    help="reuse the responses an earlier (interrupted) run of the same case saved in "
                         "OUTDIR/checkpoints: finished points are kept, saved responses replayed")
    fl.add_argument("--scheduler", metavar="ADDRESS",
                    help="run the Mach points as tasks on a Dask cluster (tcp://host:8786; needs aerotsd[cluster])")
    fl.add_argument("--aero", choices=("tsd", "dlm"), default="tsd",
                    help="tsd: coupled TSD responses (default); dlm: the linear doublet-lattice k method "
                         "(subsonic points, settings flutter.dlm), a cross-check in seconds")
    fl.add_argument("-q", "--quiet", action="store_true")
    fl.set_defaults(func=_flutter)
    sc = sub.add_parser("schema", help="print the case-file reference (every field of run and flutter cases)")
    sc.add_argument("-o", "--output", help="write it to this file (docs/case-reference.md)")
    sc.set_defaults(func=_schema)
    return p


def main(argv=None) -> int:
    args = build_parser().parse_args(argv)
    try:
        return args.func(args)
    except (ValueError, FileNotFoundError) as exc:
        # case, geometry, grid and input errors name their field; no traceback for bad input
        print(f"error: {exc}", file=sys.stderr)
        return 2


if __name__ == "__main__":
    sys.exit(main())
