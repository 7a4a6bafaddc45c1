"""Build and apply times of the aerotsd.interp operators; prints JSON.

    .venv/bin/python benchmarks/bench_interp.py [--sources 10000] [--targets 10000] [--repeat 50]

Cases: Akima526Operator (scattered sources in the unit square), Akima760Operator (a square grid
of about the same number of nodes), InfinitePlateSpline (same scattered sources, and a
structural-size set of 1000 nodes), all to targets scattered over a box 10 % larger than the
data (so some are extrapolated).  Build = constructor (warm numba cache, compiled beforehand);
apply = one call on new data.  Also reports the plate-spline condition numbers for a few thousand
nodes, with scaled and with raw (millimetre, offset) coordinates.  The record carries the
versions, thread counts and load average (the machine may be shared).
"""

from __future__ import annotations

import argparse
import json
import os
import platform
import statistics
import sys
import time

import numba
import numpy as np
import scipy
from scipy.linalg import lu_factor
from scipy.linalg.lapack import dgecon

import aerotsd
from aerotsd.interp import Akima526Operator, Akima760Operator, InfinitePlateSpline
from aerotsd.interp.plate_spline import plate_kernel


def _times(fn, repeat):
    out = []
    for _ in range(repeat):
        t0 = time.perf_counter()
        fn()
        out.append(time.perf_counter() - t0)
    return out


def _summary(seconds, unit):
    scale = {"s": 1.0, "ms": 1e3}[unit]
    return {f"min_{unit}": round(min(seconds) * scale, 4),
            f"median_{unit}": round(statistics.median(seconds) * scale, 4),
            "repeats": len(seconds)}


def _bench(name, ctor, apply, build_repeat, apply_repeat, **info):
    """Time ``ctor()`` build_repeat times and ``apply(op)`` apply_repeat times."""
    build_t = []
    for _ in range(build_repeat):
        t0 = time.perf_counter()
        op = ctor()
        build_t.append(time.perf_counter() - t0)
    apply_t = _times(lambda: apply(op), apply_repeat)
    return op, {"operator": name, **info, "build": _summary(build_t, "s"),
                "apply": _summary(apply_t, "ms")}


def _warm_up():
    """Compile (or load from cache) every kernel on a tiny problem."""
    rng = np.random.default_rng(0)
    x, y = rng.random(30), rng.random(30)
    Akima526Operator(x, y, x, y)(x)
    Akima760Operator(np.arange(5.0), np.arange(6.0), x, y)(np.ones((5, 6)))
    InfinitePlateSpline(x, y, x, y)(x)


def _condition(xs, ys, scaled):
    """1-norm condition estimate of the plate-spline saddle-point matrix."""
    if scaled:
        return InfinitePlateSpline(xs, ys, xs[:1], ys[:1]).condition_number
    n = xs.size
    a = np.zeros((n + 3, n + 3))
    k = np.empty((n, n))
    plate_kernel(xs, ys, xs, ys, k, np.empty((n, n)))
    a[:n, :n] = k
    a[:n, n], a[:n, n + 1], a[:n, n + 2] = 1.0, xs, ys
    a[n:, :n] = a[:n, n:].T
    anorm = np.abs(a).sum(axis=0).max()
    rcond, _ = dgecon(lu_factor(a)[0], anorm, norm="1")
    return float(1.0 / rcond) if rcond > 0 else float("inf")


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--sources", type=int, default=10_000)
    ap.add_argument("--targets", type=int, default=10_000)
    ap.add_argument("--repeat", type=int, default=50, help="apply repetitions")
    ap.add_argument("--skip-conditioning", action="store_true")
    args = ap.parse_args(argv)

    rng = np.random.default_rng(2024)
    ns, nt = args.sources, args.targets
    xs, ys = rng.random(ns), rng.random(ns)
    xt, yt = rng.uniform(-0.05, 1.05, nt), rng.uniform(-0.05, 1.05, nt)
    _warm_up()
    cases = []

    z = np.sin(3.0 * xs) * np.cos(2.0 * ys)
    op, rec = _bench("Akima526Operator", lambda: Akima526Operator(xs, ys, xt, yt),
                     lambda o: o(z), 5, args.repeat, n_source=ns, n_target=nt, ncp=4)
    rec["matrix_nnz"] = int(op.matrix.nnz)
    cases.append(rec)

    m = int(round(np.sqrt(ns)))
    xd = yd = np.linspace(0.0, 1.0, m)
    zd = np.sin(3.0 * xd[:, None]) * np.cos(2.0 * yd[None, :])
    op, rec = _bench("Akima760Operator", lambda: Akima760Operator(xd, yd, xt, yt),
                     lambda o: o(zd), 5, args.repeat, n_source=m * m, grid=[m, m], n_target=nt)
    # one numba thread: the figure that does not depend on other processes' load
    threads = numba.get_num_threads()
    numba.set_num_threads(1)
    rec["apply_1_thread"] = _summary(_times(lambda: op(zd), args.repeat), "ms")
    numba.set_num_threads(threads)
    cases.append(rec)

    for nips in (ns, 1000):
        w = np.sin(3.0 * xs[:nips]) * ys[:nips]
        op, rec = _bench("InfinitePlateSpline",
                         lambda: InfinitePlateSpline(xs[:nips], ys[:nips], xt, yt),
                         lambda o: o(w), 1, max(5, args.repeat // 5), n_source=nips, n_target=nt)
        rec["condition_number"] = float(f"{op.condition_number:.3g}")
        modes = np.repeat(w[:, None], 29, axis=1)
        rec["apply_29_modes"] = _summary(_times(lambda: op(modes), 3), "ms")
        cases.append(rec)
        del op

    conditioning = []
    if not args.skip_conditioning:
        for n in (1000, 2000, 4000):
            r = np.random.default_rng(n)
            k = int(round(np.sqrt(n)))
            gx, gy = np.meshgrid(np.linspace(0, 1, k), np.linspace(0, 1, k))
            for kind, (px, py) in (("random", (r.random(n), r.random(n))),
                                   ("grid", (gx.ravel(), gy.ravel()))):
                conditioning.append({
                    "n": int(px.size), "nodes": kind,
                    "scaled": float(f"{_condition(px, py, True):.3g}"),
                    "raw_mm_offset": float(f"{_condition(1e3 * px + 5e4, 1e3 * py, False):.3g}"),
                })

    record = {
        "benchmark": "interp",
        "versions": {"python": sys.version.split()[0], "numpy": np.__version__,
                     "scipy": scipy.__version__, "numba": numba.__version__,
                     "aerotsd": aerotsd.__version__},
        "threads": {"numba": numba.get_num_threads(), "numba_layer": numba.threading_layer(),
                    "cpu_count": os.cpu_count(),
                    "OMP_NUM_THREADS": os.environ.get("OMP_NUM_THREADS"),
                    "OPENBLAS_NUM_THREADS": os.environ.get("OPENBLAS_NUM_THREADS")},
        "machine": {"platform": platform.platform(), "processor": platform.processor()},
        "load_average_1_5_15": [round(v, 2) for v in os.getloadavg()],
        "cases": cases,
        "plate_spline_conditioning": conditioning,
    }
    print(json.dumps(record, indent=2))


if __name__ == "__main__":
    main()
