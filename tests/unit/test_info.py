"""`aerotsd info FILE`: the case, version, status, convergence and headline numbers of a file."""

import textwrap
from pathlib import Path

import h5py
import pytest

from aerotsd.cli import main
from aerotsd.flutter.boundary import write_flutter_h5
from aerotsd.flutter.search import DampingSample, FlutterPoint
from aerotsd.flutter.store import save_checkpoint
from aerotsd.io.flutter_case import FlutterPointSpec

STEADY = """
name: wing
flow: {mach: 0.5, alpha_deg: 1.0}
geometry: {planform: {root_chord: 1.0, tip_chord: 0.5, semispan: 2.0}, section: NACA 0012}
grid: {n_chord: 8, n_span: 4, dz0: 0.05, z_far: 4.0}
run: {steady: {max_iter: 20}}
output: {plots: false}
"""


def test_info_of_a_results_file(tmp_path, capsys):
    (tmp_path / "c.yaml").write_text(textwrap.dedent(STEADY))
    assert main(["run", str(tmp_path / "c.yaml"), "-o", str(tmp_path / "out"), "-q"]) == 0
    capsys.readouterr()
    assert main(["info", str(tmp_path / "out" / "results.h5")]) == 0
    out = capsys.readouterr().out
    with h5py.File(tmp_path / "out" / "results.h5") as f:
        cl, rms = float(f["steady"].attrs["CL"]), f["steady/rms"][()]
    assert "case      wing: steady run, M = 0.5" in out and "status    ok" in out
    assert "20 iterations" in out and f"rms {rms[0]:.3e} -> {rms[-1]:.3e}" in out
    assert f"CL {cl:+.5f}" in out and cl > 0.01                # 1 deg incidence lifts


def test_info_of_flutter_files(tmp_path, capsys):
    pt = FlutterPointSpec(mach=0.96, density=0.06, mass_ratio=225.0, velocity_guess=300.0)
    ok = FlutterPoint.failed(pt, "")
    ok.status, ok.flutter_speed_m_s, ok.flutter_frequency_hz, ok.fsi, ok.freq_ratio = "ok", 301.5, 13.2, 0.3101, 0.3656
    ok.samples = [DampingSample(300.0, 0.01, 13.0, dt=0.1, dt_s=1e-3, n_steps=10)] * 3
    bad = FlutterPoint.failed(FlutterPointSpec(mach=1.141, density=0.08, velocity_guess=400.0), "no zero crossing")
    write_flutter_h5([ok, bad], tmp_path / "flutter.h5")
    save_checkpoint(tmp_path / "M0.960.h5", "x", ok.samples[:2])
    assert main(["info", str(tmp_path / "flutter.h5"), str(tmp_path / "M0.960.h5")]) == 0
    out = capsys.readouterr().out
    assert "2 point(s), 1 ok, 1 failed" in out
    assert "M 0.960  ok      V_f   301.50 m/s  f_f  13.20 Hz  FSI 0.3101  freq. ratio 0.3656  (3 responses)" in out
    assert "M 1.141  failed  (0 responses) no zero crossing" in out
    assert "unfinished, 2 response(s) saved" in out


def test_info_of_other_files_is_a_clear_error(tmp_path, capsys):
    (tmp_path / "x.yaml").write_text("name: x\n")
    with h5py.File(tmp_path / "other.h5", "w") as f:
        f.create_group("something")
    for name, words in (("x.yaml", "not a readable HDF5 file"), ("other.h5", "not an aerotsd results"),
                        ("missing.h5", "no such file")):
        assert main(["info", str(tmp_path / name)]) == 2
        err = capsys.readouterr().err
        assert words in err and "Traceback" not in err, err


# the coarse two-block tail at M = 0.8
TWO_BLOCKS = (Path(__file__).resolve().parents[1] / "data" / "coarse_tail.yaml").read_text().replace(
    "mach: 0.95", "mach: 0.8") + """\
run: {steady: {max_iter: 20}}
output: {plots: false}
"""


def test_info_of_a_multiblock_results_file(tmp_path, capsys):
    """Every block's grid and residual drop, as results.h5 holds them (run_stats, steady attrs)."""
    (tmp_path / "c.yaml").write_text(textwrap.dedent(TWO_BLOCKS))
    assert main(["run", str(tmp_path / "c.yaml"), "-o", str(tmp_path / "out"), "-q"]) == 0
    capsys.readouterr()
    assert main(["info", str(tmp_path / "out" / "results.h5")]) == 0
    out = capsys.readouterr().out
    with h5py.File(tmp_path / "out" / "results.h5") as f:
        shapes = {b: f[f"blocks/{b}/solution/phi"].shape for b in ("horizontal", "vertical")}
        drop = f["steady"].attrs["residual_drop_per_block"]
    assert "grid      " + ", ".join(f"{b} {' x '.join(map(str, s))}" for b, s in shapes.items()) in out, out
    assert f"residual drop per block: horizontal {drop[0]:.1e}, vertical {drop[1]:.1e}" in out
    assert "surface   fin (block vertical)" in out


def test_info_flutter_point_without_index_gives_keas(tmp_path, capsys):
    """A point of a case without b_s and omega_alpha (NaN index and ratio): its KEAS, no 'FSI nan'."""
    import math

    pt = FlutterPointSpec(mach=0.9, density=1.225, velocity_guess=200.0)
    p = FlutterPoint.failed(pt, "")
    p.status, p.flutter_speed_m_s, p.flutter_frequency_hz, p.keas = "ok", 177.5, 14.78, 345.1
    p.fsi = p.freq_ratio = math.nan
    write_flutter_h5([p], tmp_path / "flutter.h5")
    assert main(["info", str(tmp_path / "flutter.h5")]) == 0
    out = capsys.readouterr().out
    assert "M 0.900  ok      V_f   177.50 m/s  f_f  14.78 Hz  345.1 KEAS  (0 responses)" in out and "nan" not in out
