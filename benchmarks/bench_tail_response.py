"""One coupled aeroelastic response of the tail (examples/tail/flutter.yaml, model combined or ht_only)
at M = 0.90 on the case's grid, 29 MYSTRAN modes splined by parts (the issue's performance figure:
goal under 5 minutes on 2 cores); prints JSON. Needs structure/modes.h5 (python
examples/tail/make_structure.py). The response starts from the undisturbed flow unless --steady
(the cost per step does not depend on the start; the tail's steady march takes far longer than a
response and is done once per Mach number).

    python benchmarks/bench_tail_response.py [--model combined|ht_only] [--speed 150] [--steady]
"""

import argparse
import json
import time
from pathlib import Path

import numba

from aerotsd.aeroelastic.parts import parts_from_structure
from aerotsd.flutter.boundary import load_structure, response_settings
from aerotsd.flutter.search import FlutterProblem
from aerotsd.io.flutter_case import load_flutter_case
from aerotsd.run import execute, prepare

ROOT = Path(__file__).resolve().parents[1]


def main(case_path: Path, model_name: str, mach: float, speed: float, steady: bool) -> dict:
    top, base = load_flutter_case(case_path)
    case = dict(top.model_cases())[model_name]
    point = case.resolved_points([mach])[0]
    model = load_structure(case.structure, base)
    t0 = time.perf_counter()
    run = prepare(case.steady_case(mach), (base / case.case).parent)
    if steady:
        execute(run)
    t_prep = time.perf_counter() - t0
    prob = FlutterProblem(run, model, density=point.density, settings=response_settings(case.flutter, mach),
                          parts=parts_from_structure(base / case.structure.parts), length_scale=case.length_scale(),
                          exclude=tuple(case.structure.exclude))
    t0 = time.perf_counter()
    hist = prob.response(speed)
    wall = time.perf_counter() - t0
    dt, _, n = prob.time_step(speed)
    return dict(benchmark="tail_response", case=str(case_path), model=model_name, mach=mach, velocity_m_s=speed,
                from_steady=steady, grid_shapes=[list(b.grid.shape) for b in run.blocks],
                nodes=int(sum(b.grid.n_nodes for b in run.blocks)), modes=model.n_modes, steps=int(n),
                dt_cr_over_U=float(dt), max_inner=case.flutter.max_inner, inner_mean=float(sum(hist.inner) / len(hist.inner)),
                threads=numba.get_num_threads(), prepare_wall_s=round(t_prep, 2), response_wall_s=round(wall, 2),
                ms_per_step=round(1e3 * wall / n, 1), recorded_steps=len(hist.t))


if __name__ == "__main__":
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--case", type=Path, default=ROOT / "examples" / "tail" / "flutter.yaml")
    ap.add_argument("--model", default="combined")
    ap.add_argument("--mach", type=float, default=0.90)
    ap.add_argument("--speed", type=float, default=150.0, help="m/s (sea-level density: also the EAS)")
    ap.add_argument("--steady", action="store_true", help="start from the steady flow (slow)")
    a = ap.parse_args()
    print(json.dumps(main(a.case, a.model, a.mach, a.speed, a.steady)))
