"""TSD against Euler for the 2-D cases: shock position and jump on both surfaces, both TSD
coefficient sets, from the committed reference CSVs (no OpenFOAM needed).

    python validation/euler/table.py [--json validation/euler/reference/tsd_vs_euler.json]

prints the markdown tables of validation/euler/README.md (mesh study, then TSD vs Euler).
"""

from __future__ import annotations

import argparse
import json
import math
import sys
from pathlib import Path

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE))


from compare import (CASES, REFERENCE, cp_star_isentropic, cp_star_tsd, read_reference, run_tsd,  # noqa: E402
                     shock)

MESH_ORDER = ("coarse", "medium", "fine")


def euler_shocks(path: Path) -> dict:
    ref = read_reference(path)
    m = float(ref.meta["mach"])
    cs = cp_star_isentropic(m)
    up, lo = shock(ref.x_up, ref.cp_up, cs), shock(ref.x_lo, ref.cp_lo, cs)
    return dict(up=up.__dict__, lo=lo.__dict__, meta=ref.meta)


def tsd_shocks(case, coefficients: str, n_chord: int | None = None) -> dict:
    r = run_tsd(case, coefficients, n_chord)
    cs = cp_star_tsd(case.mach)
    return dict(up=shock(r.x, r.cp_up, cs).__dict__, lo=shock(r.x, r.cp_lo, cs).__dict__,
                iterations=r.iterations, rms=r.rms, wall_time_s=r.wall_time_s)


def reference_mesh(name: str) -> str | None:
    """The mesh of the table's Euler column: medium (the mesh of the study's middle level) where
    it was run, else coarse."""
    for m in ("medium", "coarse"):
        if (REFERENCE / f"{name}_{m}.csv").exists():
            return m
    return None


def fx(sh: dict) -> str:
    """Shock position, or 'TE' / 'none' (see compare.shock)."""
    return fmt(sh["x"]) if sh["kind"] == "shock" else {"te": "TE", "none": "none"}[sh["kind"]]


def fmt(v, nd=3):
    return "-" if v is None or (isinstance(v, float) and math.isnan(v)) else f"{v:.{nd}f}"


def main(argv=None) -> int:
    ap = argparse.ArgumentParser()
    ap.add_argument("--json", type=Path, default=None)
    a = ap.parse_args(argv)
    out = {"study": {}, "cases": {}}
    print("| mesh | cells | shock x/c (upper) | jump | Cp min | iterations | wall time (s) |")
    print("|---|---|---|---|---|---|---|")
    for m in MESH_ORDER:
        p = REFERENCE / f"naca0012_M0.80_a0_{m}.csv"
        if p.exists():
            e = euler_shocks(p)
            out["study"][m] = e
            cells = e["meta"]["mesh"].split("=")[1].split()[0]
            print(f"| {m} | {cells} | {fmt(e['up']['x'], 4)} | {fmt(e['up']['jump'])} | {fmt(e['up']['cp_min'])} "
                  f"| {e['meta']['iterations']} | {e['meta']['wall_time_s'].split()[0]} |")
    print()
    print("| case | Euler mesh | surface | Euler x_s | TSD x_s (NASA Ames) | TSD x_s (classical) "
          "| dx_s (Ames - Euler) | Euler jump | TSD jump (Ames) | TSD jump (classical) |")
    print("|---|---|---|---|---|---|---|---|---|---|")
    for c in CASES:
        mesh = reference_mesh(c.name)
        if mesh is None:
            continue
        e = euler_shocks(REFERENCE / f"{c.name}_{mesh}.csv")
        t = {k: tsd_shocks(c, k) for k in ("nasa_ames", "classical")}
        out["cases"][c.name] = dict(mesh=mesh, euler=e, tsd=t)
        for s, label in (("up", "upper"), ("lo", "lower")):
            if c.alpha_deg == 0.0 and s == "lo":
                continue
            ex, ax, cx = e[s]["x"], t["nasa_ames"][s]["x"], t["classical"][s]["x"]
            print(f"| {c.name} | {mesh} | {label if c.alpha_deg else 'both'} | {fx(e[s])} | {fx(t['nasa_ames'][s])} "
                  f"| {fx(t['classical'][s])} | "
                  f"{fmt(ax - ex if not (math.isnan(ax) or math.isnan(ex)) else float('nan'), 3)} | "
                  f"{fmt(e[s]['jump'])} | {fmt(t['nasa_ames'][s]['jump'])} | {fmt(t['classical'][s]['jump'])} |")
    if a.json:
        a.json.write_text(json.dumps(out, indent=1, default=float))
    return 0


if __name__ == "__main__":
    sys.exit(main())
