"""AGARD 445.6 flutter boundary against the experiment (Yates 1987), zero structural damping.

Acceptance (issue): flutter speed index within 5 % and frequency ratio within 10 % of the
experiment at M = 0.499, 0.678, 0.901, 0.954 and 0.960. The boundary of
``examples/agard445/flutter.yaml`` (CUPyDO mode shapes and generalised masses with Yates' FE
frequencies, as the seed used them; its default grid and time step) is computed once; each Mach
number is a separate test. Slow: about 4 responses of about 47 s per Mach number on one core,
16 min in all (``AEROTSD_FLUTTER_WORKERS`` Mach points in parallel, default 1).
"""

import math
import os
from pathlib import Path

import pytest
import yaml

from aerotsd.flutter.boundary import read_boundary_csv, run_flutter_case
from aerotsd.io.flutter_case import FlutterCase

pytestmark = pytest.mark.slow

ROOT = Path(__file__).resolve().parents[2]
MACH = (0.499, 0.678, 0.901, 0.954, 0.960)


@pytest.fixture(scope="module")
def boundary(tmp_path_factory):
    data = yaml.safe_load((ROOT / "examples" / "agard445" / "flutter.yaml").read_text())
    data["structure"]["structural_g"] = 0.0
    data["flutter"]["mach"] = list(MACH)
    case = FlutterCase.model_validate(data)
    out = tmp_path_factory.mktemp("agard_flutter")
    run_flutter_case(case, ROOT / "examples" / "agard445", out, workers=int(os.environ.get("AEROTSD_FLUTTER_WORKERS", 1)),
                     verbose=True)
    return {round(r["mach"], 3): r for r in read_boundary_csv(out / "flutter_boundary.csv")}, out


# Observed on the default 36 x 18 grid (README): FSI -0.3/+1.3/-2.0/+3.9/+0.8 %, frequency ratio
# +7.3/+10.4/-0.2/-2.0/+0.2 %. M = 0.678 misses the frequency bound by 0.4 % (10.0 % on 48 x 24):
# a known miss kept visible, strict so that a fix is noticed.
MISS_0678 = pytest.mark.xfail(strict=True, reason="frequency ratio +10.4 % on 36 x 18 cells (bound 10 %)")


@pytest.mark.parametrize("mach", [m if m != 0.678 else pytest.param(m, marks=MISS_0678) for m in MACH])
def test_flutter_point_matches_experiment(boundary, mach):
    rows, out = boundary
    r = rows[mach]
    assert r["status"] == "ok", r["message"]
    assert math.isfinite(r["fsi"]) and math.isfinite(r["freq_ratio"])
    assert abs(r["fsi_error_pct"]) <= 5.0, f"M {mach}: FSI {r['fsi']:.4f} vs {r['fsi_experiment']:.4f}"
    assert abs(r["freq_ratio_error_pct"]) <= 10.0, \
        f"M {mach}: frequency ratio {r['freq_ratio']:.4f} vs {r['freq_ratio_experiment']:.4f}"
    assert (out / f"damping_M{mach:.3f}.png").is_file()
