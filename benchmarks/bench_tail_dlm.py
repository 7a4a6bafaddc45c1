"""The tail's non-planar doublet lattice (examples/tail/flutter.yaml, combined model: 588 boxes on
five panels): one oscillatory influence matrix with the kernel integrals I1, I2 by Laschka's
exponential fit (n_gl = 0, the default) and by 64-point Gauss-Legendre quadrature (the former
default), and their largest difference; prints JSON. Time it on an idle machine.

    NUMBA_NUM_THREADS=2 python benchmarks/bench_tail_dlm.py [--mach 0.7] [--om 0.5]
"""

import argparse
import json
import time
from pathlib import Path

import numba
import numpy as np

from bench_dlm import _timed  # noqa: E402 -- the same best-of-n timer (this folder is on sys.path)

from aerotsd.io.flutter_case import load_flutter_case
from aerotsd.linear.configuration import configuration_lattice
from aerotsd.run import prepare

ROOT = Path(__file__).resolve().parents[1]


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--mach", type=float, default=0.7)
    ap.add_argument("--om", type=float, default=0.5, help="omega / U in 1/m (k = om * 0.8 m)")
    a = ap.parse_args()
    top, _ = load_flutter_case(ROOT / "examples" / "tail" / "flutter.yaml")
    case = dict(top.model_cases())["combined"]
    aero, folder = case.aero_case()
    run = prepare(case.steady_case(a.mach), folder)
    d = case.flutter.dlm
    lat, _ = configuration_lattice(run.blocks, c_ref=run.c_ref, length_scale=case.length_scale(), n_span=d.n_span,
                                   n_chord=d.n_chord, n_gl=0)
    t_fit = _timed(lambda: lat.aic_oscillatory(a.mach, a.om, n_gl=0))
    t_gl = _timed(lambda: lat.aic_oscillatory(a.mach, a.om, n_gl=64), repeat=1)
    D0, D64 = lat.aic_oscillatory(a.mach, a.om, n_gl=0), lat.aic_oscillatory(a.mach, a.om, n_gl=64)
    print(json.dumps(dict(benchmark="tail non-planar DLM influence matrix", boxes=int(lat.n), mach=a.mach, om=a.om,
                          threads=numba.get_num_threads(), seconds_fit=t_fit, seconds_gl64=t_gl,
                          speedup=t_gl / t_fit,
                          max_difference_rel=float(np.abs(D0 - D64).max() / np.abs(D64).max())), indent=1))


if __name__ == "__main__":
    main()
