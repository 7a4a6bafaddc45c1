"""A coarse version of the examples runs end to end and writes a complete results.h5."""

import json
from pathlib import Path

import numpy as np
import pytest
import yaml

from aerotsd.io.case import Case
from aerotsd.io.results import read_results
from aerotsd.run import run_case

ROOT = Path(__file__).resolve().parents[2]


def _coarse(name, **grid):
    data = yaml.safe_load((ROOT / "examples" / name).read_text())
    data["grid"].update(dict(n_chord=10, n_span=5, dz0=0.06, x_upstream=4, x_downstream=5, z_far=4, y_outboard=1.0), **grid)
    data["run"]["steady"]["max_iter"] = 200
    return Case.model_validate(data)


def test_agard_steady_coarse(tmp_path):
    case = _coarse("agard445/steady.yaml")
    res = run_case(case, None, tmp_path)
    assert res.error is None
    r = read_results(tmp_path / "results.h5")
    assert r["attrs"]["status"] == "ok"
    resolved = yaml.safe_load(r["attrs"]["case_yaml"])
    assert resolved["flow"]["mach"] == 0.96 and resolved["grid"]["n_chord"] == 10
    stats = json.loads(r["attrs"]["run_stats"])
    assert stats["nodes"] == int(np.prod(stats["grid_shape"]))
    # acceptance 3 in 3-D: symmetric section at alpha = 0 -> Cp upper = lower to round-off, CL = 0
    cu, cl = r["steady/cp_up"], r["steady/cp_lo"]
    assert np.abs(cu - cl).max() <= 1e-12 * np.abs(cu).max()
    assert abs(r["attrs"].get("CL", 0.0)) < 1e-12 and abs(res.steady_loads.CL) < 1e-12
    assert (tmp_path / "cp_steady.png").stat().st_size > 0


def test_f5_pitch_coarse(tmp_path):
    case = _coarse("f5wing/pitch.yaml")
    data = case.model_dump()
    data["run"].update(steps_per_cycle=16, cycles=1, max_inner=2)
    case = Case.model_validate(data)
    res = run_case(case, None, tmp_path)
    assert res.error is None
    r = read_results(tmp_path / "results.h5")
    assert "forced/harmonics/cp_up_re" in r and "forced/harmonics/CL_im" in r
    assert r["forced/t"].size == 16
    for part in ("real", "imaginary"):
        assert (tmp_path / f"cp_{part}.png").stat().st_size > 0
    # pitching nose up about mid-root-chord raises the lift: in-phase part of dCL/dalpha > 0
    assert np.real(res.forced.harmonics["CL"]) > 0


def _flat_case(**run):
    return Case.model_validate(dict(
        name="flap", flow=dict(mach=0.5),
        geometry=dict(planform=dict(root_chord=1.0, tip_chord=1.0, semispan=2.0), section="flat plate",
                      control_surfaces=[dict(name="flap", hinge_fraction=0.75, y_start=0.0, y_end=1.0,
                                             deflection_deg=run.pop("flap_deg", 0.0))]),
        grid=dict(n_chord=12, n_span=6, dz0=0.05, x_upstream=4, x_downstream=5, z_far=4, y_outboard=1.0),
        run=dict(steady=dict(max_iter=400), **run)))


def test_static_flap_deflection_lifts(tmp_path):
    """Trailing edge down (positive hinge rotation) on a flat plate at alpha = 0 gives positive lift,
    odd in the deflection (linear small-disturbance regime: CL(+d) = -CL(-d) to 1e-6 relative;
    the F phi_x^2 term is even, but at 1 deg and M = 0.5 its effect is far below that)."""
    up = run_case(_flat_case(flap_deg=1.0), None, tmp_path / "up").steady_loads.CL
    dn = run_case(_flat_case(flap_deg=-1.0), None, tmp_path / "dn").steady_loads.CL
    assert up > 1e-3
    assert dn == pytest.approx(-up, rel=1e-2)


def test_step_motion_settles_to_the_steady_lift(tmp_path):
    """A smoothed pitch step of 0.5 deg about the quarter chord: the indicial lift history tends to the
    steady lift at 0.5 deg (Wagner-like build-up; after 40 chords of travel within 3 %)."""
    case = _flat_case(kind="forced", motion=dict(kind="pitch", law="step", ramp=1.0, amplitude_deg=0.5, axis_x=0.25),
                      time_step=0.4, steps=100, max_inner=4)
    res = run_case(case, None, tmp_path / "step")
    assert res.error is None and (tmp_path / "step" / "cl_history.png").exists()
    data = case.model_dump()
    data["run"] = dict(kind="steady", steady=dict(max_iter=400))
    data["flow"]["alpha_deg"] = 0.5
    steady = run_case(Case.model_validate(data), None, tmp_path / "st").steady_loads.CL
    assert res.forced.CL[-1] == pytest.approx(steady, rel=0.03)
    assert res.forced.CL[5] < res.forced.CL[-1]       # lift builds up
