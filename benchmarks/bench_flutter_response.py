"""One coupled aeroelastic response of the AGARD 445.6 flutter case at M = 0.96 (the issue's
performance figure); prints JSON. Steady solve excluded (it is done once per Mach number).

    python benchmarks/bench_flutter_response.py [--mach 0.96] [--case examples/agard445/flutter.yaml]
"""

import argparse
import json
import time
from pathlib import Path

import numba
import yaml

from aerotsd.flutter.boundary import load_structure, response_settings
from aerotsd.flutter.search import FlutterProblem
from aerotsd.io.flutter_case import FlutterCase

ROOT = Path(__file__).resolve().parents[1]


def main(case_path: Path, mach: float) -> dict:
    case = FlutterCase.model_validate(yaml.safe_load(case_path.read_text()))
    point = next(p for p in case.resolved_points([mach]))
    model = load_structure(case.structure, case_path.parent)
    t0 = time.perf_counter()
    prob = FlutterProblem.from_case(case.steady_case(mach), model, base_dir=case_path.parent, density=point.density,
                                    mass_ratio=point.mass_ratio, settings=response_settings(case.flutter, mach),
                                    x0=case.structure.x0)
    t_steady = time.perf_counter() - t0
    t0 = time.perf_counter()
    hist = prob.response(point.velocity_guess)
    wall = time.perf_counter() - t0
    dt, _, n = prob.time_step(point.velocity_guess)
    return dict(benchmark="flutter_response", case=str(case_path.relative_to(ROOT)), mach=mach,
                velocity_m_s=point.velocity_guess, grid_shape=list(prob.solver.grid.shape),
                nodes=int(prob.solver.grid.n_nodes), steps=int(n), dt_cr_over_U=float(dt),
                max_inner=case.flutter.max_inner, threads=numba.get_num_threads(),
                steady_wall_s=round(t_steady, 2), response_wall_s=round(wall, 2),
                ms_per_step=round(1e3 * wall / n, 1), recorded_steps=len(hist.t))


if __name__ == "__main__":
    ap = argparse.ArgumentParser()
    ap.add_argument("--mach", type=float, default=0.96)
    ap.add_argument("--case", type=Path, default=ROOT / "examples" / "agard445" / "flutter.yaml")
    a = ap.parse_args()
    print(json.dumps(main(a.case.resolve(), a.mach), indent=1))
