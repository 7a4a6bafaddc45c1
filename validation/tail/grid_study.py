"""Grid study of the tail's section Cp at the seed's stations (issue 10, acceptance 5).

    python validation/tail/grid_study.py CASE.yaml --refine 0.7 1 1.4 -o OUT.json

Every grid count of every block times r (n_chord, n_span of each surface), dz0 / r and the
stretch ratios to the power 1 / r; each run steady. Per surface and station (the case's
``sections``), Cp on both sides interpolated to the station's span fraction and to 41 chord
fractions 0.025 .. 0.975; the JSON holds them with the largest differences between successive
grids and the observed order p = log(d_01 / d_12) / log(r_1 / r_0) where the refinement ratios
are equal.
"""

from __future__ import annotations

import argparse
import json
import time
from pathlib import Path

import numpy as np
import yaml

from aerotsd.io.case import Case
from aerotsd.run import execute, prepare

XC = np.linspace(0.025, 0.975, 41)


def refined(d: dict, r: float) -> dict:
    d = json.loads(json.dumps(d))
    for b in d["blocks"]:
        g = b["grid"]
        g["n_chord"] = int(round(g.get("n_chord", 40) * r))
        g["dz0"] = g.get("dz0", 0.02) / r
        for k in ("stretch_x", "stretch_y", "stretch_z"):
            g[k] = g.get(k, 1.15) ** (1.0 / r)
        for s in b.get("surfaces", []):
            if "n_span" in s:
                s["n_span"] = max(2, int(round(s["n_span"] * r)))
    return d


def station_cp(res) -> dict:
    out = {}
    for bm in res.blocks:
        for ps in bm.surfaces:
            s = res.surface_loads[ps.name]
            for eta in bm.sections.get(ps.name, []):
                row = {}
                for side, cp in (("pos", s.cp_pos), ("neg", s.cp_neg)):
                    at = np.array([np.interp(eta, s.eta, cp[i]) if s.eta[0] < s.eta[-1]
                                   else np.interp(eta, s.eta[::-1], cp[i][::-1]) for i in range(cp.shape[0])])
                    row[side] = np.interp(XC, s.xc, at).tolist()
                out[f"{ps.name}@{eta:.2f}"] = row
    return out


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("case")
    ap.add_argument("--refine", type=float, nargs="+", default=[0.7, 1.0, 1.4])
    ap.add_argument("-o", "--output", default="grid_study.json")
    a = ap.parse_args(argv)
    base = yaml.safe_load(Path(a.case).read_text())
    runs = []
    for r in a.refine:
        t0 = time.perf_counter()
        res = execute(prepare(Case.model_validate(refined(base, r))))
        runs.append(dict(refine=r, nodes=sum(b.grid.n_nodes for b in res.blocks), converged=res.steady.converged,
                         iterations=res.steady.iterations, block_drop=list(res.steady.block_drop),
                         wall_s=time.perf_counter() - t0, CL=res.steady_loads.CL, cp=station_cp(res)))
        print(f"r = {r}: {runs[-1]['nodes']} nodes, {res.steady.iterations} iterations, "
              f"{runs[-1]['wall_s']:.0f} s, CL {res.steady_loads.CL:+.5f}", flush=True)
        Path(a.output).write_text(json.dumps(dict(case=base["name"], runs=runs), indent=1))
    diffs = {}
    for key in runs[0]["cp"]:
        d = [max(np.abs(np.subtract(runs[n + 1]["cp"][key][s], runs[n]["cp"][key][s])).max() for s in ("pos", "neg"))
             for n in range(len(runs) - 1)]
        diffs[key] = dict(max_dcp=d)
        if len(d) >= 2 and d[1] > 0:
            diffs[key]["order"] = float(np.log(d[0] / d[1]) / np.log(a.refine[1] / a.refine[0]))
    Path(a.output).write_text(json.dumps(dict(case=base["name"], runs=runs, differences=diffs), indent=1))
    for k, v in diffs.items():
        print(k, ", ".join(f"{x:.4f}" for x in v["max_dcp"]), f"order {v.get('order', float('nan')):.2f}")


if __name__ == "__main__":
    main()
