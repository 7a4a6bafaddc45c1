"""Doublet-lattice influence matrix (compiled kernel, its NumPy twin, the Gauss-Legendre I1 of
before issue 11) and one k-method flutter point of the AGARD 445.6 example (280 boxes, 40 reduced
frequencies); prints JSON. Time it on an idle machine; ``--before`` also times the point with the
quadrature kernel (n_gl = 64, the former default).

    NUMBA_NUM_THREADS=2 python benchmarks/bench_dlm.py [--n-span 20] [--n-chord 14] [--mach 0.678] [--before]
"""

import argparse
import json
import tempfile
import time
from pathlib import Path

import numba
import numpy as np

from aerotsd.flutter.linear import run_dlm_case
from aerotsd.geometry.planform import agard445_planform
from aerotsd.io.flutter_case import load_flutter_case
from aerotsd.linear import BoxLattice
from aerotsd.linear import reference as R

ROOT = Path(__file__).resolve().parents[1]


def _timed(f, repeat=3):
    f()                                                  # compile / warm up
    best = float("inf")
    for _ in range(repeat):
        t0 = time.perf_counter()
        f()
        best = min(best, time.perf_counter() - t0)
    return best


def _point(n_span, n_chord, mach, n_gl):
    case, base = load_flutter_case(ROOT / "examples" / "agard445" / "flutter.yaml")
    dlm = case.flutter.dlm.model_copy(update=dict(n_span=n_span, n_chord=n_chord, n_gl=n_gl))
    case = case.model_copy(update=dict(flutter=case.flutter.model_copy(update=dict(dlm=dlm)),
                                       output=case.output.model_copy(update=dict(plots=False))))
    with tempfile.TemporaryDirectory() as d:
        run_dlm_case(case, base, d, mach=[mach], verbose=False)          # compile
        t0 = time.perf_counter()
        p = run_dlm_case(case, base, d, mach=[mach], verbose=False)[0]
        return time.perf_counter() - t0, p, case.flutter.dlm.n_k


def main(n_span: int, n_chord: int, mach: float, before: bool) -> dict:
    lat = BoxLattice.from_planform(agard445_planform(), n_span, n_chord)
    quad = BoxLattice.from_planform(agard445_planform(), n_span, n_chord, n_gl=64)
    om = 0.3 / 0.27935
    t_aic = _timed(lambda: lat.aic(mach, om))
    t_quad = _timed(lambda: quad.aic(mach, om), repeat=1)
    t0 = time.perf_counter()
    R.aic(lat.P, lat.A, lat.B, lat.dx, mach, om)
    t_ref = time.perf_counter() - t0
    t_point, p, n_k = _point(n_span, n_chord, mach, 0)
    out = dict(benchmark="dlm", boxes=lat.n, mach=mach, threads=numba.get_num_threads(), n_k=n_k,
               aic_s=round(t_aic, 4), aic_quadrature_n_gl64_s=round(t_quad, 3), aic_numpy_twin_s=round(t_ref, 3),
               flutter_point_s=round(t_point, 2), fsi=round(p.fsi, 4), freq_ratio=round(p.freq_ratio, 4))
    if before:
        tb, pb, _ = _point(n_span, n_chord, mach, 64)
        out.update(flutter_point_quadrature_s=round(tb, 2), fsi_quadrature=round(pb.fsi, 4),
                   freq_ratio_quadrature=round(pb.freq_ratio, 4))
    return out


if __name__ == "__main__":
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("--n-span", type=int, default=20)
    ap.add_argument("--n-chord", type=int, default=14)
    ap.add_argument("--mach", type=float, default=0.678)
    ap.add_argument("--before", action="store_true", help="also the point with the quadrature kernel (slow)")
    a = ap.parse_args()
    print(json.dumps(main(a.n_span, a.n_chord, a.mach, a.before)))
