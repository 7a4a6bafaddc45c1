"""AGARD 445.6 flutter by the doublet-lattice k method (``aerotsd flutter --aero dlm``): the
linear cross-check of the TSD boundary, on the example case (CUPyDO shapes and generalised
masses, Yates' FE frequencies, g = 0; experiment Yates 1987).

Observed on the default 20 x 14 lattice (M 0.499 / 0.678 / 0.901; I1 by Laschka's fit, the
crossing by regula falsi): FSI 0.4480 / 0.4278 / 0.3719 (+0.5 / +2.5 / +0.5 %), frequency ratio
0.5896 / 0.5362 / 0.4321 (+10.1 / +13.6 / +2.3 %). The TSD run of the same case gives FSI
0.4445 / 0.4229 / 0.3625 and ratio 0.5742 / 0.5213 / 0.4215: within 0.8-1.2 % of the DLM in index
and 2.7-2.9 % in frequency at M 0.499-0.678, where both are linear potential flow. Linear theory with this structure therefore puts the M = 0.678 frequency
even higher than the TSD does.
"""

from pathlib import Path

import h5py
import numpy as np
import pytest

from aerotsd.flutter.boundary import read_boundary_csv
from aerotsd.flutter.linear import run_dlm_case
from aerotsd.io.flutter_case import load_flutter_case

CASE = Path(__file__).resolve().parents[2] / "examples" / "agard445" / "flutter.yaml"


def _run(tmp_path, mach, n_span, n_chord, n_k=30, plots=False):
    case, base = load_flutter_case(CASE)
    dlm = case.flutter.dlm.model_copy(update=dict(n_span=n_span, n_chord=n_chord, n_k=n_k))
    case = case.model_copy(update=dict(flutter=case.flutter.model_copy(update=dict(dlm=dlm)),
                                       output=case.output.model_copy(update=dict(plots=plots))))
    return run_dlm_case(case, base, tmp_path, mach=mach, verbose=False)


@pytest.fixture(scope="module")
def coarse(tmp_path_factory):
    out = tmp_path_factory.mktemp("dlm")
    return out, _run(out, [0.499, 0.678, 0.901, 1.072], 14, 10, plots=True)


def test_dlm_flutter_speed_index_within_5_percent(coarse):
    """14 x 10 boxes: FSI within the TSD acceptance bound (5 %) of the experiment at the subsonic
    points where linear theory holds (observed -0.3 / +1.8 / 0.0 % at M 0.499 / 0.678 / 0.901;
    frequency ratio 0.5926 / 0.5389 / 0.4341)."""
    _, pts = coarse
    for p in pts[:3]:
        assert p.status == "ok", p.message
        exp = {0.499: 0.4459, 0.678: 0.4174, 0.901: 0.3700}[p.mach]
        assert p.fsi == pytest.approx(exp, rel=0.05), (p.mach, p.fsi)


def test_dlm_outputs_and_supersonic_point(coarse):
    """The CSV has the TSD run's columns (message naming the method), the HDF5 one k sweep per
    Mach, the plots exist, and M = 1.072 is a failed point that says why."""
    out, pts = coarse
    rows = read_boundary_csv(out / "flutter_boundary.csv")
    assert [r["mach"] for r in rows] == [0.499, 0.678, 0.901, 1.072]
    assert rows[1]["fsi"] == pytest.approx(pts[1].fsi, rel=1e-5)
    assert "doublet lattice" in rows[1]["message"]
    assert rows[3]["status"] == "failed" and "subsonic only" in rows[3]["message"]
    with h5py.File(out / "flutter_dlm.h5") as h:
        g = h["M0.678"]
        assert g["g"].shape == (30, 4) and g["speed"].shape == (30, 4) and np.all(np.diff(g["k"][()]) < 0)
    for name in ("flutter_boundary.png", "vg_M0.678.png"):
        assert (out / name).stat().st_size > 10_000


def test_dlm_lattice_convergence(coarse, tmp_path):
    """M = 0.678: 14 x 10 -> 20 x 14 boxes moves the index by 0.7 % and the frequency ratio by
    0.5 % (observed); bound 1.5 % each."""
    _, pts = coarse
    fine = _run(tmp_path, [0.678], 20, 14)[0]
    assert fine.fsi == pytest.approx(pts[1].fsi, rel=0.015)
    assert fine.freq_ratio == pytest.approx(pts[1].freq_ratio, rel=0.015)


def test_cli_aero_dlm(tmp_path, capsys):
    """``aerotsd flutter CASE --aero dlm``: rc 0 and the CSV for a subsonic point; a supersonic
    one gives rc 3 and says the method is subsonic only; a bad dlm setting is a case error."""
    from aerotsd.cli import main

    case = tmp_path / "case.yaml"
    case.write_text("name: tiny\ngeometry: {planform: agard445}\noutput: {plots: false}\n"
                    "flutter: {points: experiment, experiment: 'data:agard445/flutter_experiment.csv', b_s: 0.27935, omega_alpha: 239.3, dlm: {n_span: 6, n_chord: 4, n_k: 12}}\n")
    assert main(["flutter", str(case), "-o", str(tmp_path / "a"), "-q", "--aero", "dlm", "--mach", "0.678"]) == 0
    row = read_boundary_csv(tmp_path / "a" / "flutter_boundary.csv")[0]
    assert row["status"] == "ok" and 0.35 < row["fsi"] < 0.5
    assert main(["flutter", str(case), "-o", str(tmp_path / "b"), "-q", "--aero", "dlm", "--mach", "1.141"]) == 3
    assert "subsonic only" in capsys.readouterr().err
    case.write_text("name: tiny\ngeometry: {planform: agard445}\n"
                    "flutter: {points: experiment, experiment: 'data:agard445/flutter_experiment.csv', b_s: 0.27935, omega_alpha: 239.3, dlm: {k_min: 2.0, k_max: 1.0}}\n")
    assert main(["flutter", str(case), "-o", str(tmp_path / "c"), "-q", "--aero", "dlm"]) == 2
    assert "k_min" in capsys.readouterr().err
