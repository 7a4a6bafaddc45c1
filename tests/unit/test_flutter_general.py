"""Flutter of any wing (issue 11): the case-file reference covers every example field, the
pre-run step warning, the log-decrement cross-check, and the pitch-and-plunge example with the
doublet lattice (default k range) and a matched point consistent with the ISA."""

import math
from pathlib import Path

import numpy as np
import pytest
import yaml

from aerotsd.atmosphere import KNOT, RHO0, isa
from aerotsd.cli import main
from aerotsd.flutter.identify import IdentifiedMode
from aerotsd.io.schema_doc import case_reference

ROOT = Path(__file__).resolve().parents[2]
PP = ROOT / "examples" / "pitch_plunge" / "flutter.yaml"
EXAMPLES = sorted(p for p in (ROOT / "examples").glob("*/*.yaml")
                  if {"name", "flow"} <= set(yaml.safe_load(p.read_text()) or {}) or "flutter" in p.name)


def _paths(data, prefix=""):
    """Dotted paths of a YAML mapping, list items as []; a mapping value is entered only where the
    reference documents fields below it (block.faces is one field of mapping type)."""
    out = []
    for k, v in data.items():
        p = f"{prefix}{k}"
        out.append(p)
        if isinstance(v, dict):
            out += _paths(v, p + ".")
        elif isinstance(v, list) and v and isinstance(v[0], dict):
            for item in v:
                out += _paths(item, p + "[].")
    return out


@pytest.mark.parametrize("case", EXAMPLES, ids=lambda p: f"{p.parent.name}/{p.name}")
def test_every_example_field_is_in_the_reference(case):
    """Every key of every example case file (run and flutter cases) is a row of the generated
    reference, with a meaning (no empty description)."""
    ref = case_reference()
    rows = {ln.split("|")[1].strip().strip("`"): ln.split("|")[5].strip() for ln in ref.splitlines()
            if ln.startswith("| `")}
    data = yaml.safe_load(case.read_text())
    for p in _paths(data):
        parent = p.rsplit(".", 1)[0]
        if parent != p and parent in rows and not any(r.startswith(parent + ".") for r in rows):
            continue                     # a key inside a mapping-typed field (block.faces.ymin)
        assert p in rows, f"{case.name}: {p} not in the case reference"
        assert rows[p], f"{p}: no meaning in the reference"


def test_docs_reference_is_current(capsys):
    """docs/case-reference.md is the generator's output (regenerate: aerotsd schema -o docs/case-reference.md)."""
    assert main(["schema"]) == 0
    out = capsys.readouterr().out
    assert out == case_reference()
    assert (ROOT / "docs" / "case-reference.md").read_text() == out, "run: aerotsd schema -o docs/case-reference.md"


def test_inadequate_step_is_warned_before_the_run(tmp_path, capsys, monkeypatch):
    """flutter.max_time_step raised to 6 c_r/U (the issue's 5.9) is named in a warning printed
    before any point is solved; the default case gives no warning."""
    import aerotsd.flutter.boundary as B
    from aerotsd.flutter.search import FlutterPoint

    data = yaml.safe_load(PP.read_text())
    data["flutter"]["max_time_step"] = 6.0
    data["flutter"]["steps_per_period"] = 4
    data["structure"]["source"] = str(PP.parent / "modes.csv")
    case = tmp_path / "bad.yaml"
    case.write_text(yaml.safe_dump(data))
    seen = []

    def fake(case, base_dir, point, model, **kw):
        seen.append(capsys.readouterr().err)          # what was printed before the first point
        return FlutterPoint.failed(point, "not run (test)")

    monkeypatch.setattr(B, "solve_point", fake)
    rc = main(["flutter", str(case), "-o", str(tmp_path / "out"), "-q", "--mach", "0.5"])
    assert rc == 3 and seen
    assert "warning: flutter.max_time_step = 6.0" in seen[0] and "flutter.steps_per_period = 4" in seen[0]
    from aerotsd.flutter.boundary import check_time_steps, load_structure
    from aerotsd.io.flutter_case import load_flutter_case

    c, base = load_flutter_case(PP)
    assert check_time_steps(c, load_structure(c.structure, base)) == []


def _mode(f, z):
    w = 2 * math.pi * f
    return IdentifiedMode(frequency_hz=f, omega_rad_s=w, damped_frequency_hz=f * math.sqrt(1 - z * z),
                          damping_ratio=z, decay_rate=-z * w, amplitude=1.0, phase_rad=0.0)


@pytest.mark.parametrize("zeta", [0.03, -0.02, 0.002])
def test_log_decrement_check_on_two_mode_coordinates(zeta):
    """Two clean modes in both coordinates (3.9 Hz with damping zeta, 5.6 Hz at 0.08): with the
    other mode removed the log decrement gives zeta to 1e-4 (a decaying, a growing and a nearly
    neutral response; observed below 1e-9). It was None whenever no coordinate carried 90 % of the
    critical mode, i.e. always on a pitch-plunge wing."""
    from aerotsd.flutter.search import _log_decrement_check

    dt = 1e-3
    t = np.arange(1200) * dt
    m1, m2 = _mode(3.9, zeta), _mode(5.6, 0.08)

    def sig(m, ph):
        return np.exp(m.decay_rate * t) * np.cos(2 * math.pi * m.damped_frequency_hz * t + ph)

    q = np.column_stack([sig(m1, 0.3) + 0.8 * sig(m2, 1.0), 0.6 * sig(m1, 2.0) - sig(m2, 0.2)])
    z = _log_decrement_check(q, dt, (m1, m2), 0, 0.1)
    assert z == pytest.approx(zeta, abs=1e-4)


@pytest.fixture(scope="module")
def pp_dlm(tmp_path_factory):
    from aerotsd.flutter.linear import run_dlm_case
    from aerotsd.io.flutter_case import load_flutter_case

    case, base = load_flutter_case(PP)
    dlm = case.flutter.dlm.model_copy(update=dict(n_span=10, n_chord=7))
    case = case.model_copy(update=dict(flutter=case.flutter.model_copy(update=dict(dlm=dlm)),
                                       output=case.output.model_copy(update=dict(plots=False))))
    assert case.flutter.dlm.k_min is None and case.flutter.dlm.k_max is None      # no user k range
    return case, run_dlm_case(case, base, tmp_path_factory.mktemp("pp_dlm"), verbose=False)


def test_pitch_plunge_doublet_lattice_finds_flutter(pp_dlm):
    """The k range follows from the case (k of 0.08 lies in it; the former fixed [0.05, 1.2] on a
    0.5 m semichord would too, but not the issue's k = 0.02-0.03); flutter of the 5.2 Hz-branch
    between the two in-vacuo frequencies, at M 0.5 / 10 km near M a (V / a within 5 % of 0.5:
    the example's mass was chosen so; observed 0.493 on 20 x 14 boxes)."""
    case, (p1, p2) = pp_dlm
    assert p1.status == "ok" and p2.status == "ok"
    assert 3.4 < p1.flutter_frequency_hz < 5.2
    assert p1.mach_of_speed == pytest.approx(0.5, rel=0.05)
    assert p1.reduced_frequency == pytest.approx(2 * math.pi * p1.flutter_frequency_hz * 0.5 / p1.flutter_speed_m_s,
                                                 rel=1e-12)
    assert math.isnan(p1.fsi) and math.isnan(p1.freq_ratio)       # no b_s, omega_alpha in this case


def test_matched_point_is_consistent_with_the_isa(pp_dlm):
    """Acceptance 3: the matched point's Mach number, speed, density and altitude agree with the
    ISA to 1e-6 (by construction, V = M a(h), rho = rho(h)); KEAS and q follow from them; and the
    k-method speed at rho(h) is V (the root's residual: Brent to 1e-3 m in altitude, 1e-6 relative)."""
    from aerotsd.flutter.boundary import load_structure
    from aerotsd.flutter.linear import _planform
    from aerotsd.linear import BoxLattice, k_method, modal_boxes

    case, (_, p) = pp_dlm
    at = isa(p.altitude_m)
    assert p.search == "matched" and p.mach == 0.6
    assert p.flutter_speed_m_s == pytest.approx(p.mach * at.speed_of_sound_m_s, rel=1e-6)
    assert p.density == pytest.approx(at.density_kg_m3, rel=1e-6)
    assert p.mach_of_speed == pytest.approx(p.mach, rel=1e-6)
    assert p.keas == pytest.approx(p.flutter_speed_m_s * math.sqrt(p.density / RHO0) / KNOT, rel=1e-6)
    assert p.dynamic_pressure_pa == pytest.approx(0.5 * p.density * p.flutter_speed_m_s ** 2, rel=1e-6)
    assert p.dynamic_pressure_pa == pytest.approx(0.7 * at.pressure_pa * p.mach ** 2, rel=1e-6)
    model = load_structure(case.structure, PP.parent)
    lat = BoxLattice.from_planform(_planform(case), 10, 7)
    from aerotsd.flutter.linear import k_range

    lo, hi = k_range(case, case.resolved_points()[1], model)
    res = k_method(lat, modal_boxes(model, lat), model, 0.6, at.density_kg_m3, 0.5, k_values=np.geomspace(hi, lo, 40))
    assert res.speed == pytest.approx(p.flutter_speed_m_s, rel=1e-6)


def test_agard_example_steps_are_those_of_before():
    """The step bound max_time_step = 0.6 c_r/U does not bind the AGARD example (12 steps per
    91.54 Hz period) up to 368 m/s, above every speed of its subsonic and transonic searches, and
    a flutter-frequency estimate above the lowest mode leaves the record as it was: dt, dt_s and
    the number of steps are the former ``1 / (12 f_max)`` and ``ceil(3 * 12 f_max / f_min)`` exactly."""
    from types import SimpleNamespace

    from aerotsd.flutter.boundary import load_structure, response_settings
    from aerotsd.flutter.search import FlutterProblem
    from aerotsd.io.flutter_case import load_flutter_case

    case, base = load_flutter_case(ROOT / "examples" / "agard445" / "flutter.yaml")
    model = load_structure(case.structure, base)
    prob = SimpleNamespace(model=model, settings=response_settings(case.flutter, 0.96), c_ref=0.5587)
    f = model.frequencies_hz
    for v, f_est in [(172.46, None), (309.01, 14.0), (340.0, 20.0), (368.0, 9.7)]:
        dt, dt_s, n = FlutterProblem.time_step(prob, v, f_est)
        assert dt_s == 1.0 / (12 * f.max())
        assert dt == pytest.approx(dt_s * v / 0.5587, rel=1e-15)
        assert n == math.ceil(3.0 * 12 * f.max() / f.min()) == 344
    dt, _, n = FlutterProblem.time_step(prob, 400.0)           # above 368 m/s the bound takes over
    assert dt == pytest.approx(0.6, rel=1e-12) and n > 344


def test_matched_tsd_search_is_consistent_with_the_isa(monkeypatch):
    """The TSD matched search (fake responses whose damping is linear in the equivalent air speed,
    zero at 90 m/s EAS): the root is found to round-off in EAS, and the reported altitude, speed,
    density, KEAS and q agree with the ISA at that altitude to 1e-9; each response ran at V = M a(h),
    rho = rho(h) of its own altitude."""
    from types import SimpleNamespace

    import aerotsd.flutter.search as S
    from aerotsd.atmosphere import equivalent_airspeed

    calls = []

    def fake(problem, v, log=None, density=None, f_estimate=None):
        calls.append((v, density))
        eas = float(equivalent_airspeed(v, density))
        z = 0.02 * (90.0 - eas) / 10.0
        m = _mode(4.0, z)
        return S.DampingSample(v, z, 4.0, modes=(m,))

    monkeypatch.setattr(S, "response_damping", fake)
    prob = SimpleNamespace(mach=0.6, density=isa(10000.0).density_kg_m3, mass_ratio=None, steady_wall_time_s=0.0,
                           c_ref=1.0, model=SimpleNamespace(damping_ratios=np.zeros(2)))
    fp = S.find_flutter(prob, 0.0, search="matched", altitude_m=10000.0)
    at = isa(fp.altitude_m)
    assert fp.eas_m_s == pytest.approx(90.0, rel=1e-10)
    assert fp.flutter_speed_m_s == pytest.approx(0.6 * at.speed_of_sound_m_s, rel=1e-9)
    assert fp.density == pytest.approx(at.density_kg_m3, rel=1e-9)
    assert fp.keas == pytest.approx(90.0 / KNOT, rel=1e-10)
    assert fp.dynamic_pressure_pa == pytest.approx(0.7 * at.pressure_pa * 0.36, rel=1e-9)
    for v, rho in calls:
        h = S.matched_state(0.6, float(equivalent_airspeed(v, rho)))[0]
        assert v == pytest.approx(0.6 * isa(h).speed_of_sound_m_s, rel=1e-9)
        assert rho == pytest.approx(isa(h).density_kg_m3, rel=1e-9)
