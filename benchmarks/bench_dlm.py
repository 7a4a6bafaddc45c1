"""Doublet-lattice influence matrix (compiled kernel, its NumPy twin, the Gauss-Legendre I1 of
before issue 11) and one k-method flutter point of the AGARD 445.6 example (280 boxes, 40 reduced
frequencies); prints JSON, wall time (``*_s``) and process CPU time (``*_cpu_s``, less disturbed by
other load; it adds up the threads). Time it on an idle machine. ``direct`` is the influence
matrix computed whole for every frequency (``kernels.aic``, the path before the frequency-independent
geometry was kept per Mach number, still used for lattices too large to keep it); ``--before``
also times the point with the direct kernel and with the quadrature kernel (n_gl = 64, the
former default).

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
from aerotsd.linear import BoxLattice, dlm
from aerotsd.linear import kernels as K
from aerotsd.linear import reference as R

ROOT = Path(__file__).resolve().parents[1]


def _timed(f, repeat=3):
    """Best wall time of ``repeat`` calls after a warm-up call."""
    return _timed_cpu(f, repeat)[0]


def _timed_cpu(f, repeat=3):
    """(best wall, best process CPU) of ``repeat`` calls after a warm-up call."""
    f()                                                  # compile / warm up
    wall = cpu = float("inf")
    for _ in range(repeat):
        t0, c0 = time.perf_counter(), time.process_time()
        f()
        wall, cpu = min(wall, time.perf_counter() - t0), min(cpu, time.process_time() - c0)
    return wall, cpu


def _point(n_span, n_chord, mach, n_gl, direct=False):
    """(wall, CPU, point, n_k) of one k-method point; ``direct``: no kept kernel geometry."""
    case, base = load_flutter_case(ROOT / "examples" / "agard445" / "flutter.yaml")
    d = case.flutter.dlm.model_copy(update=dict(n_span=n_span, n_chord=n_chord, n_gl=n_gl))
    case = case.model_copy(update=dict(flutter=case.flutter.model_copy(update=dict(dlm=d)),
                                       output=case.output.model_copy(update=dict(plots=False))))
    keep = dlm.GEOMETRY_CACHE_BYTES
    dlm.GEOMETRY_CACHE_BYTES = 0 if direct else keep
    try:
        with tempfile.TemporaryDirectory() as tmp:
            run_dlm_case(case, base, tmp, mach=[mach], verbose=False)          # compile
            t0, c0 = time.perf_counter(), time.process_time()
            p = run_dlm_case(case, base, tmp, mach=[mach], verbose=False)[0]
            return time.perf_counter() - t0, time.process_time() - c0, p, case.flutter.dlm.n_k
    finally:
        dlm.GEOMETRY_CACHE_BYTES = keep


def main(n_span: int, n_chord: int, mach: float, before: bool) -> dict:
    lat = BoxLattice.from_planform(agard445_planform(), n_span, n_chord)
    quad = BoxLattice.from_planform(agard445_planform(), n_span, n_chord, n_gl=64)
    om = 0.3 / 0.27935
    z, D = np.zeros(0), np.empty((lat.n, lat.n), dtype=complex)
    t_aic, c_aic = _timed_cpu(lambda: lat.aic(mach, om))
    t_dir, c_dir = _timed_cpu(lambda: K.aic(lat.P, lat.A, lat.B, lat.dx, mach, om, z, z, K.LASCHKA_A, K.LASCHKA_C, D))
    t_quad = _timed(lambda: quad.aic(mach, om), repeat=1)
    t0 = time.perf_counter()
    R.aic(lat.P, lat.A, lat.B, lat.dx, mach, om)
    t_ref = time.perf_counter() - t0
    t_point, c_point, p, n_k = _point(n_span, n_chord, mach, 0)
    out = dict(benchmark="dlm", boxes=lat.n, mach=mach, threads=numba.get_num_threads(), n_k=n_k,
               aic_s=round(t_aic, 4), aic_cpu_s=round(c_aic, 4), aic_direct_s=round(t_dir, 4),
               aic_direct_cpu_s=round(c_dir, 4), aic_quadrature_n_gl64_s=round(t_quad, 3),
               aic_numpy_twin_s=round(t_ref, 3), flutter_point_s=round(t_point, 2),
               flutter_point_cpu_s=round(c_point, 2), fsi=round(p.fsi, 4), freq_ratio=round(p.freq_ratio, 4))
    if before:
        td, cd, pd, _ = _point(n_span, n_chord, mach, 0, direct=True)
        tb, _, pb, _ = _point(n_span, n_chord, mach, 64)
        out.update(flutter_point_direct_s=round(td, 2), flutter_point_direct_cpu_s=round(cd, 2),
                   fsi_direct=round(pd.fsi, 4), freq_ratio_direct=round(pd.freq_ratio, 4),
                   flutter_point_quadrature_s=round(tb, 2), fsi_quadrature=round(pb.fsi, 4),
                   freq_ratio_quadrature=round(pb.freq_ratio, 4))
    return out


if __name__ == "__main__":
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("--n-span", type=int, default=20)
    ap.add_argument("--n-chord", type=int, default=14)
    ap.add_argument("--mach", type=float, default=0.678)
    ap.add_argument("--before", action="store_true",
                    help="also the point with the direct kernel and with the quadrature kernel (slow)")
    a = ap.parse_args()
    print(json.dumps(main(a.n_span, a.n_chord, a.mach, a.before)))
