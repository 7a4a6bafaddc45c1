"""Steady Cp of the combined and the horizontal-tail-only models at the flutter comparison's Mach
numbers, overlaid (seed Figs. 10 and 12, dash-dot: horizontal tail only), and the shock positions
behind the comparison: per surface side and span station, the chord fraction of the strongest
compression (largest dCp/d(x/c) where the flow ahead is supersonic, Cp below the TSD's sonic
value Cp* = -2 (1 - M^2) / ((gamma + 1) M^2)); JSON on stdout.

    python examples/tail/shock_positions.py [--mach 0.90 0.95] [-o out/tail_shocks]
"""

from __future__ import annotations

import argparse
import json
from pathlib import Path

import numpy as np

from aerotsd.io.case import load_case
from aerotsd.plotting.multiblock import plot_surface_sections
from aerotsd.run import execute, prepare

HERE = Path(__file__).resolve().parent
GAMMA = 1.4


def shocks(res, mach: float) -> dict:
    """{surface: {side: {station: x/c of the shock or None}}} of a converged run."""
    cps = -2.0 * (1.0 - mach**2) / ((GAMMA + 1.0) * mach**2)
    out = {}
    for bm in res.blocks:
        names = ("upper", "lower") if bm.orientation == "horizontal" else ("left", "right")
        for ps in bm.surfaces:
            s = res.surface_loads[ps.name]
            per = {}
            for side, cp in zip(names, (s.cp_pos, s.cp_neg)):
                st = {}
                for f in bm.sections.get(ps.name) or [0.5]:
                    j = int(np.argmin(np.abs(s.eta - f)))
                    c, x = cp[:, j], s.xc
                    g = np.diff(c) / np.diff(x)
                    ok = (c[:-1] < cps) & (g > 0.0)
                    st[f"{f:.2f}"] = None if not ok.any() else float(0.5 * (x[:-1] + x[1:])[np.argmax(np.where(ok, g, -np.inf))])
                per[side] = st
            out[ps.name] = per
    return out


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--mach", type=float, nargs="+", default=[0.90, 0.95])
    ap.add_argument("-o", "--output", default="out/tail_shocks")
    a = ap.parse_args(argv)
    outdir = Path(a.output)
    outdir.mkdir(parents=True, exist_ok=True)
    report = {}
    for M in a.mach:
        runs = {}
        for model, name in (("combined", "steady_M090.yaml"), ("ht_only", "steady_ht_only_M090.yaml")):
            case, base = load_case(HERE / name)
            d = case.model_dump()
            d["flow"]["mach"] = M
            d["name"] = f"tail_{model}_M{round(100 * M):03d}"
            d["output"]["plots"] = False
            runs[model] = execute(prepare(type(case).model_validate(d), base))
        plot_surface_sections(runs["combined"], outdir / f"cp_M{M:.3f}", overlay=runs["ht_only"],
                              overlay_label="horizontal tail only")
        report[f"{M:.2f}"] = {m: dict(CL=float(r.steady_loads.CL), converged=bool(r.steady.converged),
                                      shocks=shocks(r, M)) for m, r in runs.items()}
    print(json.dumps(report, indent=1))


if __name__ == "__main__":
    main()
