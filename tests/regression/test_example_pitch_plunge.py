"""The pitch-and-plunge example (examples/pitch_plunge) on its coarse grid: the general flutter
path (no FSI references, modes from a CSV file, ISA density) end to end by coupled TSD responses."""

import importlib.util
import math
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]


def _study():
    spec = importlib.util.spec_from_file_location("pp_study", ROOT / "examples" / "pitch_plunge" / "study.py")
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    return mod


@pytest.mark.slow      # 122 s: the default run keeps under 15 min (the general path runs there in test_example_tail_flutter)
def test_pitch_plunge_coarse_flutter(tmp_path):
    """Coarse grid (12 x 5 wing cells), default step bound, started 1 % below the coarse grid's
    flutter speed (COARSE_SPEED, README study) with a 2 % bracket step (three responses). Asserted: a flutter point between the in-vacuo
    frequencies, the general outputs consistent (KEAS, q, k from V, rho, f), no FSI without its
    references, and the speed within 1.5 % of the study's coarse value (the search here stops at a
    1.5 % bracket or |damping| < 0.003) and within 6 % of the doublet
    lattice (147.7 m/s on 20 x 14 boxes; the TSD's 12 % thick section flutters lower: -1.2 % on the
    default grid, -2.8 % on this one)."""
    from aerotsd.atmosphere import KNOT, RHO0
    from aerotsd.flutter.boundary import read_boundary_csv, run_flutter_case

    st = _study()
    case = st.coarse_case("coarse", guess=0.99 * COARSE_SPEED, growth=1.02, speed_rtol=0.015, damping_tol=0.003)
    p = run_flutter_case(case, ROOT / "examples" / "pitch_plunge", tmp_path, verbose=False)[0]
    assert p.status == "ok", p.message
    assert 3.4 < p.flutter_frequency_hz < 5.2
    assert p.flutter_speed_m_s == pytest.approx(COARSE_SPEED, rel=0.015)
    assert p.flutter_speed_m_s == pytest.approx(147.7, rel=0.06)
    assert p.keas == pytest.approx(p.flutter_speed_m_s * math.sqrt(p.density / RHO0) / KNOT, rel=1e-12)
    assert p.dynamic_pressure_pa == pytest.approx(0.5 * p.density * p.flutter_speed_m_s ** 2, rel=1e-12)
    assert p.reduced_frequency == pytest.approx(2 * math.pi * p.flutter_frequency_hz * 0.5 / p.flutter_speed_m_s,
                                                rel=1e-12)
    assert math.isnan(p.fsi) and p.critical_mode in (1, 2)
    assert all(s.dt <= 0.6 + 1e-12 for s in p.samples)          # the default step bound held
    row = read_boundary_csv(tmp_path / "flutter_boundary.csv")[0]
    assert row["altitude_m"] == 10000.0 and row["keas"] == pytest.approx(p.keas, rel=1e-5)


#: the coarse grid's flutter speed at the default step (examples/pitch_plunge/README.md)
COARSE_SPEED = 143.57
