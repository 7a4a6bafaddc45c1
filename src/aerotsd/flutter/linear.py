"""Linear flutter boundary of a flutter case: the doublet-lattice method and the k method
(:mod:`aerotsd.linear`) instead of coupled TSD responses (``aerotsd flutter CASE --aero dlm``).

Same case file, planform, structure (modes, damping, ``structure.x0``), points and reference
quantities as the TSD run; the lattice and the k sweep come from ``flutter.dlm``. The sweep's
reduced frequencies k = omega b_ref / U, where not set in the case, follow from it
(:func:`k_range`). A matched point (``search: matched``) iterates the ISA altitude until the
k-method flutter speed at the density there equals M a(h) (the aerodynamic matrices of each k are
computed once per Mach number and reused). Outputs in OUTDIR: ``flutter_boundary.csv`` (the
columns of the TSD run; the message column names the method), ``flutter_boundary.png``,
``vg_M0.678.png`` per Mach and ``flutter_dlm.h5`` (per Mach the k sweep: k, speed, frequency_hz,
g [n_k, n_modes]). Points at M >= 1 are written as failed (subsonic method).
"""

from __future__ import annotations

import dataclasses
import math
import time as _time
from pathlib import Path

import numpy as np

from .search import FlutterPoint, point_quantities

__all__ = ["run_dlm_case", "dlm_point", "k_range"]

#: the sweep covers speeds from SPEED_SPAN^-1 to SPEED_SPAN times the point's starting speed, over
#: the frequencies of all modes kept
SPEED_SPAN = 4.0


def _planform(case):
    from ..run import build_planform

    pf = build_planform(case.geometry.planform)
    x0 = case.structure.x0
    if x0 is not None and x0 != 0.0:      # modes given in a frame whose origin is not the root LE
        pf = dataclasses.replace(pf, x_le=pf.x_le + (x0 - float(pf.x_le[0])))
    return pf


def k_range(case, point, model) -> tuple[float, float]:
    """(k_min, k_max) of the sweep: flutter.dlm's where given, else k = omega b_ref / U over
    omega in [omega_min, omega_max] of the modes and U in [V0 / 4, 4 V0], V0 the point's starting
    speed (velocity_guess, or M a(h) at the starting altitude)."""
    d = case.flutter.dlm
    b = case.reference_semichord()
    w = 2.0 * math.pi * np.asarray(model.frequencies_hz, float)
    v0 = float(point.velocity_guess)
    k_max = d.k_max if d.k_max is not None else float(w.max()) * b / (v0 / SPEED_SPAN)
    k_min = d.k_min if d.k_min is not None else float(w.min()) * b / (v0 * SPEED_SPAN)
    if not k_min < k_max:
        k_min = k_max / (SPEED_SPAN * SPEED_SPAN)
    return k_min, k_max


def _sweep(lattice, boxes, model, mach, density, b, k_lo, k_hi, n_k, cache, g_hump=0.0):
    """The k method over n_k reduced frequencies from k_hi down to k_lo (geometric), A(k) cached."""
    from ..linear import k_method

    return k_method(lattice, boxes, model, mach, density, b, k_values=np.geomspace(k_hi, k_lo, n_k), cache=cache,
                    g_hump=g_hump)


def dlm_point(case, point, model, lattice, boxes) -> tuple[FlutterPoint, dict]:
    """k-method flutter of one point (density search or matched); never raises (a failure gives
    status "failed")."""
    from ..atmosphere import isa
    from .boundary import file_mode_number

    f, d = case.flutter, case.flutter.dlm
    t0 = _time.perf_counter()
    g = case.structure.structural_g
    method = f"doublet lattice, k method ({lattice.n} boxes)"
    if point.mach >= 1.0:
        return FlutterPoint.failed(point, f"{method}: subsonic only (M < 1)", structural_g=g), {}
    b = case.reference_semichord()
    k_lo, k_hi = k_range(case, point, model)
    derived = d.k_min is None
    cache: dict = {}

    def solve(density):
        # a derived range that no branch crosses is extended down (higher speeds) twice by SPEED_SPAN^2
        lo = k_lo
        for _ in range(3 if derived else 1):
            res = _sweep(lattice, boxes, model, point.mach, density, b, lo, k_hi, d.n_k, cache, d.g_hump)
            if math.isfinite(res.speed):
                break
            lo /= SPEED_SPAN * SPEED_SPAN      # derived range: look at higher speeds
        return res, lo

    try:
        if point.search == "matched":
            res, h, lo = _matched(point, solve)
        else:
            h = point.altitude_m
            res, lo = solve(point.density)
    except Exception as exc:   # noqa: BLE001 -- one failed point must not stop the others
        return FlutterPoint.failed(point, f"{method}: {type(exc).__name__}: {exc}", structural_g=g), {}
    if not math.isfinite(res.speed):
        fp = FlutterPoint.failed(point, f"{method}: no branch crosses g = 0 for k in [{lo:.4g}, {k_hi:.4g}]",
                                 structural_g=g)
    else:
        if point.search == "matched":
            at = isa(h)
            V, rho = point.mach * at.speed_of_sound_m_s, at.density_kg_m3
        else:
            V, rho = res.speed, point.density
        qty = point_quantities(V, rho, res.frequency_hz, b, mach=point.mach, mass_ratio=point.mass_ratio,
                               b_s=f.b_s, omega_alpha=f.omega_alpha, altitude_m=h)
        fp = FlutterPoint(mach=point.mach, density=rho, mass_ratio=point.mass_ratio, flutter_speed_m_s=V,
                          flutter_frequency_hz=res.frequency_hz, message=method, structural_g=g,
                          critical_mode=file_mode_number(res.branch + 1, case.structure.modes), search=point.search,
                          **qty)
    fp.wall_time_s = _time.perf_counter() - t0
    return fp, res.table


def _matched(point, solve, xtol: float = 1e-3):
    """Altitude h (m) where the k-method speed at rho(h) equals M a(h): the root of
    V_f(rho(h)) - M a(h), which rises with h (lower density, higher flutter speed; a(h) falls or
    is constant). Bracketed from the starting altitude in 2 km steps, then Brent to ``xtol`` m."""
    from scipy.optimize import brentq

    from ..atmosphere import Z_MAX, isa

    last = {}

    def r(h):
        at = isa(h)
        res, lo = solve(at.density_kg_m3)
        last[h] = (res, lo)
        if not math.isfinite(res.speed):
            raise ValueError(f"no flutter speed at altitude {h:.0f} m (density {at.density_kg_m3:.4g} kg/m^3)")
        return res.speed - point.mach * at.speed_of_sound_m_s

    a = float(point.altitude_m)
    fa = r(a)
    step = 2000.0 if fa < 0.0 else -2000.0       # flutters at a: go up (less dense) until it does not
    for _ in range(60):
        b = min(max(a + step, -5000.0), Z_MAX)
        fb = r(b)
        if (fb < 0.0) != (fa < 0.0):
            break
        if b in (-5000.0, Z_MAX):
            raise ValueError(f"no matched point between the altitudes {point.altitude_m:.0f} and {b:.0f} m")
        a, fa = b, fb
    h = brentq(r, min(a, b), max(a, b), xtol=xtol, rtol=1e-12)
    res, lo = last[h] if h in last else (solve(isa(h).density_kg_m3))
    return res, h, lo


def build_lattice(case, base_dir, model):
    """(lattice, ModalBoxes, description) of a flutter case: the planar half-wing lattice of a
    one-wing case (``geometry``), or the non-planar lattice of every surface of a configuration case
    (``case``) with the modes splined by parts (:mod:`aerotsd.linear.configuration`)."""
    from ..linear import BoxLattice, modal_boxes

    d = case.flutter.dlm
    if case.case is None:
        lattice = BoxLattice.from_planform(_planform(case), d.n_span, d.n_chord, n_gl=d.n_gl)
        return lattice, modal_boxes(model, lattice), f"{lattice.n} boxes"
    from ..aeroelastic.parts import parts_from_structure
    from ..linear.configuration import configuration_lattice, modal_boxes_by_parts
    from ..run import prepare

    s = case.structure
    if s.parts is None:
        raise ValueError("structure.parts: a configuration case is splined by parts")
    aero, aero_dir = case.aero_case()
    run = prepare(case.steady_case(aero.flow.mach), aero_dir)
    L = case.length_scale()
    lattice, owner = configuration_lattice(run.blocks, c_ref=run.c_ref, length_scale=L, n_span=d.n_span,
                                           n_chord=d.n_chord, n_gl=d.n_gl)
    parts = parts_from_structure(Path(base_dir or ".") / s.parts)
    boxes = modal_boxes_by_parts(model, run.blocks, lattice, owner, parts, c_ref=run.c_ref, length_scale=L,
                                 exclude=tuple(s.exclude))
    names = ", ".join(p.name for p in lattice.panels)
    return lattice, boxes, f"{lattice.n} non-planar boxes on {names}"


def run_dlm_case(case, base_dir, outdir, mach=None, verbose: bool = True) -> list[FlutterPoint]:
    """The linear boundary of every point (or those in ``mach``); writes the outputs of the module
    doc (a case with ``models``: each model into ``outdir/<model name>/``)."""
    if case.models is not None:
        out = []
        for name, mc in case.model_cases():
            out += run_dlm_case(mc, base_dir, Path(outdir) / name, mach=mach, verbose=verbose)
        from .compare import compare_models

        compare_models(outdir, [m.name for m in case.models], title=case.output.title or case.name)
        return out
    import h5py

    from .boundary import load_structure, point_summary, write_boundary_csv

    outdir = Path(outdir)
    outdir.mkdir(parents=True, exist_ok=True)
    points = case.resolved_points(mach)
    model = load_structure(case.structure, base_dir)
    d = case.flutter.dlm
    lattice, boxes, what = build_lattice(case, base_dir, model)
    if verbose:
        print(f"flutter case '{case.name}' (doublet lattice): {len(points)} point(s), {model.n_modes} modes, "
              f"{what}, {d.n_k} reduced frequencies", flush=True)
    results, tables = [], {}
    for p in points:
        fp, table = dlm_point(case, p, model, lattice, boxes)
        results.append(fp)
        tables[p.mach] = table
        if verbose:
            tail = point_summary(fp) if fp.status == "ok" else f"FAILED: {fp.message}"
            print(f"M {p.mach:.3f}: {tail} ({fp.wall_time_s:.1f} s)", flush=True)
    experiment = case.experiment_rows()
    write_boundary_csv(results, outdir / "flutter_boundary.csv", experiment)
    with h5py.File(outdir / "flutter_dlm.h5", "w") as h:
        h.attrs["method"] = f"doublet lattice, k method ({what})"
        h.attrs["units"] = "speed m/s, frequency Hz, k = omega b_ref / U, g required structural damping"
        h.attrs["b_ref_m"] = case.reference_semichord()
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
        plot_boundary(results, outdir / "flutter_boundary.png", experiment=experiment,
                      label="aerotsd (doublet lattice)", experiment_label=case.flutter.experiment_label,
                      title=case.output.title or case.name)
    return results
