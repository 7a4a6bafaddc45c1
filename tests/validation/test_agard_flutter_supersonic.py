"""AGARD 445.6 flutter at the supersonic points M = 1.072 and 1.141 (zero structural damping):
computed and reported, not validated (issue: "also computed and reported with their errors").

A regression guard on the time-marched steady state, the supersonic responses and the search:
the flutter points of ``examples/agard445/flutter.yaml`` must stay at the values documented in
the README (36 x 18 cells, 24 steps per period of mode 4): FSI 0.4512 / 0.5953, frequency ratio
0.5080 / 0.6731. Bound 1 %: twice the search's 0.5 % speed tolerance (the result is
deterministic; grid and time-step changes move it by 4-5.5 %, README). They are 41-48 % above the
experiment, as inviscid TSD and Euler results of the seed's literature are: the test also asserts
the index lies above the measured one by more than 30 %, so that an unexplained move towards the
experiment is looked at too. Slow: about 16 min with ``AEROTSD_FLUTTER_WORKERS=2``.
"""

import os
from pathlib import Path

import pytest
import yaml

from aerotsd.flutter.boundary import read_boundary_csv, run_flutter_case
from aerotsd.io.flutter_case import FlutterCase

pytestmark = pytest.mark.slow

ROOT = Path(__file__).resolve().parents[2]
DOCUMENTED = {1.072: (0.4512, 0.5080), 1.141: (0.5953, 0.6731)}


@pytest.fixture(scope="module")
def rows(tmp_path_factory):
    data = yaml.safe_load((ROOT / "examples" / "agard445" / "flutter.yaml").read_text())
    data["structure"]["structural_g"] = 0.0
    data["flutter"]["mach"] = list(DOCUMENTED)
    case = FlutterCase.model_validate(data)
    out = tmp_path_factory.mktemp("agard_supersonic")
    run_flutter_case(case, ROOT / "examples" / "agard445", out, workers=int(os.environ.get("AEROTSD_FLUTTER_WORKERS", 1)),
                     verbose=True)
    return {round(r["mach"], 3): r for r in read_boundary_csv(out / "flutter_boundary.csv")}


@pytest.mark.parametrize("mach", list(DOCUMENTED))
def test_supersonic_flutter_point_is_reproduced(rows, mach):
    r = rows[mach]
    assert r["status"] == "ok", r["message"]
    fsi, ratio = DOCUMENTED[mach]
    assert r["fsi"] == pytest.approx(fsi, rel=0.01), r["fsi"]
    assert r["freq_ratio"] == pytest.approx(ratio, rel=0.01), r["freq_ratio"]
    assert r["fsi_error_pct"] > 30.0, r["fsi_error_pct"]
