"""Grid and time-step studies of the pitch-and-plunge example (README.md): the M = 0.5 point
(constant density, ISA 10 km) searched on a grid and with a step bound; prints one JSON line per run.

    python examples/pitch_plunge/study.py --grid coarse --max-time-step 0.6 0.3 0.15 [--guess 140]

Grids: coarse (12 x 5 wing cells, far field 5-6 root chords: the test suite's version), medium
(24 x 10), fine (36 x 15, the case file's). ``--max-time-step`` values are flutter.max_time_step
in c_r/U (the step is the smaller of it and 12 steps per 5.2 Hz period, 0.016 s = 2.4 c_r/U here).
"""

import argparse
import json
import tempfile
import time
from pathlib import Path

import yaml

from aerotsd.flutter.boundary import run_flutter_case
from aerotsd.io.flutter_case import FlutterCase

HERE = Path(__file__).resolve().parent
GRIDS = {
    "coarse": dict(n_chord=12, n_span=5, dz0=0.5 / 12, x_upstream=5.0, x_downstream=6.0, z_far=5.0, y_outboard=1.0),
    "medium": dict(n_chord=24, n_span=10, dz0=0.5 / 24),
    "fine": dict(n_chord=36, n_span=15, dz0=0.5 / 36),        # the case file's
}


def coarse_case(grid: str = "coarse", max_time_step: float | None = None, guess: float | None = None,
                **flutter) -> FlutterCase:
    """The example's M = 0.5 point on ``grid``, with flutter-section overrides."""
    data = yaml.safe_load((HERE / "flutter.yaml").read_text())
    data["grid"].update(GRIDS[grid])
    data["structure"]["source"] = str(HERE / "modes.csv")
    pt = dict(data["flutter"]["points"][0])
    if guess:
        pt["velocity_guess"] = guess
    data["flutter"]["points"] = [pt]
    if max_time_step is not None:
        data["flutter"]["max_time_step"] = max_time_step
    data["flutter"].update(flutter)
    data["output"] = dict(plots=False)
    return FlutterCase.model_validate(data)


def main():
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("--grid", choices=sorted(GRIDS), default="coarse")
    ap.add_argument("--max-time-step", type=float, nargs="+", default=[0.6])
    ap.add_argument("--guess", type=float, help="starting speed, m/s (default M a(10 km))")
    ap.add_argument("--growth", type=float, default=1.1)
    a = ap.parse_args()
    for mts in a.max_time_step:
        case = coarse_case(a.grid, mts, a.guess, growth=a.growth)
        t0 = time.perf_counter()
        with tempfile.TemporaryDirectory() as d:
            p = run_flutter_case(case, HERE, d, verbose=False)[0]
        s = p.samples[-1] if p.samples else None
        print(json.dumps(dict(grid=a.grid, max_time_step=mts, dt=None if s is None else round(s.dt, 4),
                              steps=None if s is None else s.n_steps, status=p.status,
                              flutter_speed_m_s=round(p.flutter_speed_m_s, 3),
                              flutter_frequency_hz=round(p.flutter_frequency_hz, 4),
                              reduced_frequency=round(p.reduced_frequency, 5), responses=len(p.samples),
                              wall_s=round(time.perf_counter() - t0, 1), message=p.message)), flush=True)


if __name__ == "__main__":
    main()
