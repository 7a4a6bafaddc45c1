"""The TSD tail against the Euler reference at the seed's stations (issue 13, acceptance 2 and 3).

    python validation/euler/tail_compare.py [--mesh coarse] [--mach 0.90 0.95] [--plot DIR]
        [--json validation/euler/reference/tail/tsd_vs_euler_tail[_<mesh>].json]

For each Mach number with a committed Euler CSV (``reference/tail/tail_<M>_<mesh>.csv``, written
by ``tail3d.py extract``) the TSD tail of ``examples/tail/steady_M0xx.yaml`` is run (NASA Ames
coefficients, the case's own grid) and compared station by station, side by side:

- rms Cp difference: the Euler wall-cell Cp, interpolated linearly in x/c onto the TSD's chordwise
  nodes inside the range the Euler cut covers, minus the TSD's Cp there (the TSD's Cp at a station
  interpolated linearly in span between its two nearest span nodes);
- shock position: ``compare.shock`` on each model's own Cp with its own critical value (isentropic
  for Euler, -2 u* for the TSD), as in the 2-D table;
- the interference signature: max over x/c of |Cp_upper - Cp_lower| on the horizontal tails at
  the station next to the fin (5 % span), against the Euler mesh's own asymmetry at that station
  (max |Cp_left tail - Cp_right tail| of the mirror-image stations, zero in exact flow): present
  when it is three times larger;
- cost: the Euler run's wall time (CSV header) against the TSD run's, measured here.

The JSON holds every number; the tables go to stdout in the README's form.
"""

from __future__ import annotations

import argparse
import csv
import json
import sys
import time
from pathlib import Path

import numpy as np

HERE = Path(__file__).resolve().parent
ROOT = HERE.parents[1]
sys.path.insert(0, str(HERE))

from compare import cp_star_isentropic, cp_star_tsd, shock  # noqa: E402
from tail3d import CASES, REFERENCE, STATIONS  # noqa: E402   (the driver's cases and stations)
SIDES = ("upper", "lower")      # block frame: +z_b and -z_b (the fin's upper side is y < 0)


def read_euler(path: Path) -> tuple[dict, dict]:
    """(header, {(surface, eta, side): (x_c, cp)}) of a station CSV."""
    meta, rows = {}, []
    for line in path.read_text().splitlines():
        if line.startswith("# "):
            k, _, v = line[2:].partition(": ")
            meta[k] = v
        elif line.strip():
            rows.append(line)
    data = {}
    for r in csv.DictReader(rows):
        key = (r["surface"], round(float(r["eta"]), 2), r["side"])
        data.setdefault(key, ([], []))
        data[key][0].append(float(r["x_c"]))
        data[key][1].append(float(r["cp"]))
    return meta, {k: (np.array(x), np.array(c)) for k, (x, c) in data.items()}


def tsd_station(sl, eta: float, side: str) -> tuple[np.ndarray, np.ndarray]:
    """TSD Cp at span fraction eta (linear between the two nearest span nodes) on one side. A
    surface's span nodes run with the block's y: eta falls along them on the left tail."""
    cp = sl.cp_pos if side == "upper" else sl.cp_neg
    e = np.asarray(sl.eta, float)
    if e[0] > e[-1]:
        e, cp = e[::-1], cp[:, ::-1]
    j = int(np.clip(np.searchsorted(e, eta) - 1, 0, e.size - 2))
    t = float(np.clip((eta - e[j]) / (e[j + 1] - e[j]), 0.0, 1.0))
    return np.asarray(sl.xc, float), (1.0 - t) * cp[:, j] + t * cp[:, j + 1]


def run_tsd(mach: float):
    from aerotsd.io.case import load_case
    from aerotsd.run import execute, prepare

    case, base = load_case(CASES[f"M{round(100 * mach):03d}"])
    t0 = time.time()
    res = execute(prepare(case, base))
    return res, time.time() - t0


def _finite(v) -> float | None:
    return None if v is None or not np.isfinite(v) else float(v)


def compare_mach(mach: float, euler: dict, res) -> dict:
    cs_e, cs_t = cp_star_isentropic(mach), cp_star_tsd(mach)
    out = {}
    for name, etas in STATIONS.items():
        for eta in etas:
            for side in SIDES:
                xe, ce = euler[(name, eta, side)]
                xt, ct = tsd_station(res.surface_loads[name], eta, side)
                inside = (xt >= xe.min()) & (xt <= xe.max())
                diff = np.interp(xt[inside], xe, ce) - ct[inside]
                se, st = shock(xe, ce, cs_e), shock(xt, ct, cs_t)
                out[f"{name} {eta:.2f} {side}"] = dict(
                    rms_dcp=float(np.sqrt(np.mean(diff ** 2))), max_dcp=float(np.abs(diff).max()),
                    n_euler=int(xe.size), x_shock_euler=_finite(se.x), x_shock_tsd=_finite(st.x),
                    kind_euler=se.kind if not np.isfinite(se.x) else "shock",
                    kind_tsd=st.kind if not np.isfinite(st.x) else "shock",
                    dx_shock=_finite(st.x - se.x) if np.isfinite(st.x) and np.isfinite(se.x) else None)
    return out


def interference(mach: float, euler: dict, res) -> dict:
    """Upper - lower Cp on the horizontal tails next to the fin, and the Euler mesh's asymmetry."""
    eta = STATIONS["ht_right"][0]
    grid = np.linspace(0.02, 0.98, 97)

    def on(x, c):
        o = np.argsort(x)
        return np.interp(grid, x[o], c[o])

    out = {}
    for tail in ("ht_left", "ht_right"):
        e = on(*euler[(tail, eta, "upper")]) - on(*euler[(tail, eta, "lower")])
        t = on(*tsd_station(res.surface_loads[tail], eta, "upper")) - on(*tsd_station(res.surface_loads[tail], eta, "lower"))
        out[tail] = dict(euler=float(np.abs(e).max()), tsd=float(np.abs(t).max()))
    noise = max(float(np.abs(on(*euler[("ht_left", eta, s)]) - on(*euler[("ht_right", eta, s)])).max()) for s in SIDES)
    out["euler_left_right"] = noise
    out["present_in_euler"] = bool(min(out[t]["euler"] for t in ("ht_left", "ht_right")) > 3.0 * noise)
    out["present_in_tsd"] = bool(min(out[t]["tsd"] for t in ("ht_left", "ht_right")) > 1e-3)
    return out


def plot(mach: float, euler: dict, res, path: Path) -> Path:
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, axes = plt.subplots(2, 4, figsize=(16, 7))
    for r, name in enumerate(("ht_right", "fin")):
        for ax, eta in zip(axes[r], STATIONS[name]):
            for side, col in zip(SIDES, ("C0", "C1")):
                xe, ce = euler[(name, eta, side)]
                ax.plot(xe, ce, "o", ms=2.5, color=col, label=f"Euler {side}")
                ax.plot(*tsd_station(res.surface_loads[name], eta, side), "-", color=col, label=f"TSD {side}")
            ax.set_title(f"{name} {100 * eta:.0f} % span")
            ax.invert_yaxis()
            ax.grid(alpha=0.3)
            ax.set_xlabel("x / c")
            ax.set_ylabel("Cp")
    axes[0][0].legend(fontsize=7)
    fig.suptitle(f"tail, M = {mach:.2f}: TSD (lines) against Euler (points); fin upper = y < 0 side")
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--mesh", default="coarse")
    ap.add_argument("--mach", type=float, nargs="+", default=[0.90, 0.95])
    ap.add_argument("--json", type=Path, default=None,
                    help="default: reference/tail/tsd_vs_euler_tail.json (coarse), tsd_vs_euler_tail_<mesh>.json")
    ap.add_argument("--plot", type=Path, default=None)
    ap.add_argument("--reference", type=Path, default=REFERENCE, help="folder of the Euler station CSVs")
    a = ap.parse_args(argv)
    tag = "" if a.mesh == "coarse" else f"_{a.mesh}"
    a.json = a.json or REFERENCE / f"tsd_vs_euler_tail{tag}.json"
    report = {}
    for mach in a.mach:
        path = a.reference / f"tail_M{round(100 * mach):03d}_{a.mesh}.csv"
        if not path.exists():
            print(f"M = {mach:.2f}: no Euler reference {path} (run tail3d.py run / extract)")
            continue
        meta, euler = read_euler(path)
        res, wall = run_tsd(mach)
        stations = compare_mach(mach, euler, res)
        report[f"{mach:.2f}"] = dict(euler_csv=path.name, euler_mesh=meta.get("mesh", ""),
                                     euler_iterations=meta.get("iterations"), euler_residual=meta.get("residual"),
                                     euler_wall_time=meta.get("wall_time_s"), tsd_wall_time_s=round(wall, 1),
                                     tsd_converged=bool(res.steady.converged), stations=stations,
                                     interference=interference(mach, euler, res))
        if a.plot is not None:
            a.plot.mkdir(parents=True, exist_ok=True)
            plot(mach, euler, res, a.plot / f"tail_euler_M{round(100 * mach):03d}{tag}.png")
    if not report:
        return 1
    a.json.parent.mkdir(parents=True, exist_ok=True)
    a.json.write_text(json.dumps(report, indent=1) + "\n")
    for m, r in report.items():
        print(f"\nM = {m} (Euler: {r['euler_mesh'].split(':')[0]} mesh, {r['euler_iterations']} iterations, "
              f"{r['euler_wall_time']} s; TSD {r['tsd_wall_time_s']} s)\n")
        print("| station | side | rms dCp | max dCp | Euler x_s | TSD x_s | dx_s (TSD - Euler) |")
        print("|---|---|---|---|---|---|---|")
        for k, s in r["stations"].items():
            name, eta, side = k.split()
            if name == "ht_left":
                continue
            fmt = lambda v: "-" if v is None else f"{v:.3f}"   # noqa: E731
            print(f"| {name} {100 * float(eta):.0f} % | {side} | {s['rms_dcp']:.3f} | {s['max_dcp']:.3f} | "
                  f"{fmt(s['x_shock_euler']) if s['x_shock_euler'] is not None else s['kind_euler']} | "
                  f"{fmt(s['x_shock_tsd']) if s['x_shock_tsd'] is not None else s['kind_tsd']} | {fmt(s['dx_shock'])} |")
        i = r["interference"]
        print(f"\ninterference (5 % span, max |Cp_upper - Cp_lower|): Euler {i['ht_right']['euler']:.3f} / "
              f"{i['ht_left']['euler']:.3f} (mesh asymmetry {i['euler_left_right']:.3f}), TSD {i['ht_right']['tsd']:.3f} / "
              f"{i['ht_left']['tsd']:.3f}; present: Euler {i['present_in_euler']}, TSD {i['present_in_tsd']}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
