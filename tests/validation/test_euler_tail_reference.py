"""The TSD tail against the committed 3-D Euler references (issue 13, acceptance 2; no OpenFOAM).

Each committed station CSV (``validation/euler/reference/tail/tail_M0xx_<mesh>.csv``, OpenFOAM
rhoCentralFoam, provenance in its header and PROVENANCE.md) is compared with the TSD tail of
``examples/tail/steady_M0xx.yaml`` solved here, by ``validation/euler/tail_compare.py``:

- the header records solver, version, mesh, residual, iterations and wall time;
- every station of the seed (horizontal tails 5, 32, 57, 83 %; fin 10, 35, 61, 89 %) is present on
  both sides of both tails and the fin;
- mirror images: the flow at alpha = beta = 0 is symmetric about the fin's plane, so the left and
  right tails' comparisons must agree (rms dCp within 0.02: the Euler mesh's own left-right
  asymmetry is up to 0.02 in Cp, the TSD's is round-off); this checks that both tails' TSD
  stations are taken at the same span (the left tail's span nodes run tip to root);
- agreement: rms Cp difference at every station under 0.15 at M = 0.90 (measured 0.014-0.089 on the
  coarse Euler mesh) and 0.25 at M = 0.95 (the TSD's shocks sit at different chordwise positions,
  so the difference is dominated by the shock offset): a regression bound on the recorded agreement,
  not a claim of accuracy; the README's table gives the numbers;
- the interference signature: the upper and lower horizontal-tail Cp differ next to the fin in both
  models (Euler: three times the mesh's left-right asymmetry; TSD: 0.05, against round-off for the
  horizontal tail alone, ``tests/verification/test_tail_symmetry.py``).
"""

import importlib.util
import math
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
EULER = ROOT / "validation" / "euler"
CSVS = sorted((EULER / "reference" / "tail").glob("tail_M0*_*.csv"))
RMS_BOUND = {0.90: 0.15, 0.95: 0.25}


def _module():
    spec = importlib.util.spec_from_file_location("tail_compare", EULER / "tail_compare.py")
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    return mod


@pytest.fixture(scope="module")
def tc():
    return _module()


# M = 0.90 in the default run (about 30 s), the others with the slow tests (`make validate`)
CASES = [pytest.param(p, id=p.stem, marks=() if p.stem == "tail_M090_coarse" else pytest.mark.slow) for p in CSVS]


@pytest.mark.parametrize("path", CASES)
def test_tsd_tail_against_euler(tc, path):
    mach = int(path.stem.split("_")[1][1:]) / 100.0
    meta, euler = tc.read_euler(path)
    for key in ("solver", "openfoam_version", "mesh", "residual", "iterations", "wall_time_s"):
        assert meta.get(key), f"{path.name}: header lacks {key}"
    for name, etas in tc.STATIONS.items():
        surfaces = ("ht_left", "ht_right") if name == "ht_right" else (name,)
        for s in surfaces:
            for eta in etas:
                for side in tc.SIDES:
                    assert len(euler[(s, eta, side)][0]) >= 10, (s, eta, side)
    res, _ = tc.run_tsd(mach)
    assert res.steady.converged
    st = tc.compare_mach(mach, euler, res)
    worst = max(v["rms_dcp"] for v in st.values())
    assert worst < RMS_BOUND[mach], f"M = {mach}: largest station rms dCp {worst:.3f}"
    for eta in tc.STATIONS["ht_right"]:
        for side in tc.SIDES:
            a, b = st[f"ht_left {eta:.2f} {side}"], st[f"ht_right {eta:.2f} {side}"]
            assert abs(a["rms_dcp"] - b["rms_dcp"]) < 0.02, (eta, side, a["rms_dcp"], b["rms_dcp"])
            xa, xb = a["x_shock_tsd"], b["x_shock_tsd"]
            assert (xa is None) == (xb is None) and (xa is None or math.isclose(xa, xb, abs_tol=1e-9)), (eta, side)
    itf = tc.interference(mach, euler, res)
    assert itf["present_in_euler"], itf
    for tail in ("ht_left", "ht_right"):
        assert itf[tail]["tsd"] > 0.05, itf
    assert abs(itf["ht_left"]["tsd"] - itf["ht_right"]["tsd"]) < 1e-9
