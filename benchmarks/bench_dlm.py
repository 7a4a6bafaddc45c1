"""Doublet-lattice influence matrix (compiled kernel and its NumPy twin) and one k-method
flutter point of the AGARD 445.6 case; prints JSON.

    python benchmarks/bench_dlm.py [--n-span 20] [--n-chord 14] [--mach 0.678]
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


def main(n_span: int, n_chord: int, mach: float) -> dict:
    lat = BoxLattice.from_planform(agard445_planform(), n_span, n_chord)
    om = 0.3 / 0.27935
    lat.aic(mach, om)                                     # compile
    t0 = time.perf_counter()
    lat.aic(mach, om)
    t_aic = time.perf_counter() - t0
    gl = np.polynomial.legendre.leggauss(lat.n_gl)
    t0 = time.perf_counter()
    R.aic(lat.P, lat.A, lat.B, lat.dx, mach, om, *gl)
    t_ref = time.perf_counter() - t0
    case, base = load_flutter_case(ROOT / "examples" / "agard445" / "flutter.yaml")
    dlm = case.flutter.dlm.model_copy(update=dict(n_span=n_span, n_chord=n_chord))
    case = case.model_copy(update=dict(flutter=case.flutter.model_copy(update=dict(dlm=dlm)),
                                       output=case.output.model_copy(update=dict(plots=False))))
    with tempfile.TemporaryDirectory() as d:
        t0 = time.perf_counter()
        p = run_dlm_case(case, base, d, mach=[mach], verbose=False)[0]
        t_point = time.perf_counter() - t0
    return dict(benchmark="dlm", boxes=lat.n, n_gl=lat.n_gl, mach=mach, threads=numba.get_num_threads(),
                aic_s=round(t_aic, 3), aic_numpy_twin_s=round(t_ref, 3), flutter_point_s=round(t_point, 1),
                n_k=case.flutter.dlm.n_k, fsi=round(p.fsi, 4), freq_ratio=round(p.freq_ratio, 4))


if __name__ == "__main__":
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("--n-span", type=int, default=20)
    ap.add_argument("--n-chord", type=int, default=14)
    ap.add_argument("--mach", type=float, default=0.678)
    a = ap.parse_args()
    print(json.dumps(main(a.n_span, a.n_chord, a.mach)))
