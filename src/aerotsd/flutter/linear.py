"""Linear flutter boundary of a flutter case: the doublet-lattice method and the k method
(:mod:`aerotsd.linear`) instead of coupled TSD responses (``aerotsd flutter CASE --aero dlm``).

Same case file, planform, structure (modes, damping, ``structure.x0``), points and reference
quantities as the TSD run; the lattice and the k sweep come from ``flutter.dlm``. Outputs in
OUTDIR: ``flutter_boundary.csv`` (the columns of the TSD run; the message column names the method),
``flutter_boundary.png``, ``vg_M0.678.png`` per Mach and ``flutter_dlm.h5`` (per Mach the k sweep:
k, speed, frequency_hz, g [n_k, n_modes]). Points at M >= 1 are written as failed (subsonic method).
"""

from __future__ import annotations

import dataclasses
import math
import time as _time
from pathlib import Path

import numpy as np

from .search import FlutterPoint, flutter_speed_index, frequency_ratio, load_experiment

__all__ = ["run_dlm_case", "dlm_point"]


def _planform(case):
    from ..run import build_planform

    pf = build_planform(case.geometry.planform)
    x0 = case.structure.x0
    if x0 is not None and x0 != 0.0:      # modes given in a frame whose origin is not the root LE
        pf = dataclasses.replace(pf, x_le=pf.x_le + (x0 - float(pf.x_le[0])))
    return pf


def dlm_point(case, point, model, lattice, boxes) -> tuple[FlutterPoint, dict]:
    """k-method flutter of one point; never raises (a failure gives status "failed")."""
    from ..linear import k_method

    f, d = case.flutter, case.flutter.dlm
    t0 = _time.perf_counter()
    g = case.structure.structural_g
    method = f"doublet lattice, k method ({d.n_span} x {d.n_chord} boxes)"
    if point.mach >= 1.0:
        return FlutterPoint.failed(point, f"{method}: subsonic only (M < 1)", structural_g=g), {}
    try:
        res = k_method(lattice, boxes, model, point.mach, point.density, f.b_s,
                       k_values=np.geomspace(d.k_max, d.k_min, d.n_k))
    except Exception as exc:   # noqa: BLE001 -- one failed point must not stop the others
        return FlutterPoint.failed(point, f"{method}: {type(exc).__name__}: {exc}", structural_g=g), {}
    if not math.isfinite(res.speed):
        fp = FlutterPoint.failed(point, f"{method}: no branch crosses g = 0 for k in [{d.k_min}, {d.k_max}]",
                                 structural_g=g)
    else:
        fsi = (float(flutter_speed_index(res.speed, point.mass_ratio, f.b_s, f.omega_alpha))
               if point.mass_ratio else math.nan)
        fp = FlutterPoint(mach=point.mach, density=point.density, mass_ratio=point.mass_ratio,
                          flutter_speed_m_s=res.speed, flutter_frequency_hz=res.frequency_hz, fsi=fsi,
                          freq_ratio=float(frequency_ratio(res.frequency_hz, f.omega_alpha)), message=method,
                          structural_g=g)
    fp.wall_time_s = _time.perf_counter() - t0
    return fp, res.table


def run_dlm_case(case, base_dir, outdir, mach=None, verbose: bool = True) -> list[FlutterPoint]:
    """The linear boundary of every point (or those in ``mach``); writes the outputs of the module doc."""
    import h5py

    from ..linear import BoxLattice, modal_boxes
    from .boundary import load_structure, write_boundary_csv

    outdir = Path(outdir)
    outdir.mkdir(parents=True, exist_ok=True)
    points = case.resolved_points(mach)
    model = load_structure(case.structure, base_dir)
    d = case.flutter.dlm
    lattice = BoxLattice.from_planform(_planform(case), d.n_span, d.n_chord, n_gl=d.n_gl)
    boxes = modal_boxes(model, lattice)
    if verbose:
        print(f"flutter case '{case.name}' (doublet lattice): {len(points)} point(s), {model.n_modes} modes, "
              f"{lattice.n} boxes, {d.n_k} reduced frequencies {d.k_max}..{d.k_min}", flush=True)
    results, tables = [], {}
    for p in points:
        fp, table = dlm_point(case, p, model, lattice, boxes)
        results.append(fp)
        tables[p.mach] = table
        if verbose:
            tail = (f"flutter at {fp.flutter_speed_m_s:.2f} m/s, {fp.flutter_frequency_hz:.2f} Hz, FSI {fp.fsi:.4f}, "
                    f"freq. ratio {fp.freq_ratio:.4f}" if fp.status == "ok" else f"FAILED: {fp.message}")
            print(f"M {p.mach:.3f}: {tail} ({fp.wall_time_s:.0f} s)", flush=True)
    write_boundary_csv(results, outdir / "flutter_boundary.csv")
    with h5py.File(outdir / "flutter_dlm.h5", "w") as h:
        h.attrs["method"] = f"doublet lattice, k method ({d.n_span} x {d.n_chord} boxes)"
        h.attrs["units"] = "speed m/s, frequency Hz, k = omega b_s / U, g required structural damping"
        for m, t in tables.items():
            g = h.create_group(f"M{m:.3f}")
            for key, v in t.items():
                g.create_dataset(key, data=v)
    if case.output.plots:
        from ..plotting.flutter import plot_boundary, plot_vg

        for fp in results:
            t = tables.get(fp.mach)
            if t:
                plot_vg(t, outdir / f"vg_M{fp.mach:.3f}.png", fp.mach, fp.flutter_speed_m_s)
        plot_boundary(results, outdir / "flutter_boundary.png", experiment=load_experiment(),
                      label="aerotsd (doublet lattice)")
    return results
