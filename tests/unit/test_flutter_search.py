"""Flutter search: zero-crossing logic, identification, FSI formula, CSV, case errors, a coarse CLI run."""

import math
import textwrap

import h5py
import numpy as np
import pytest

from aerotsd.cli import main
from aerotsd.flutter.boundary import CSV_COLUMNS, read_boundary_csv, write_boundary_csv
from aerotsd.flutter import search as S
from aerotsd.flutter.identify import IdentificationError, IdentifiedMode
from aerotsd.flutter.search import (DampingSample, FlutterPoint, FlutterSearchError, _tracked_root,
                                    find_zero_crossing, flutter_speed_index, frequency_ratio, identify_coupled_modes,
                                    load_experiment, split_unloaded)

V0 = 331.7
AGARD_TABLE = "data:agard445/flutter_experiment.csv"
B_S, OMEGA_ALPHA = 0.27935, 239.3        # the AGARD example's references (examples/agard445/flutter.yaml)


def _damping(v):
    """Smooth, non-linear damping(V), positive below V0, negative above; exact root V0."""
    return 0.03 * (1.0 - (v / V0) ** 2) + 0.004 * (v / V0 - 1.0) ** 2


@pytest.mark.parametrize("guess", [150.0, 300.0, V0, 400.0, 700.0])
def test_zero_crossing_exact_root(guess):
    # with tight tolerances the Illinois iteration converges to the root to round-off of the
    # interpolation; 1e-9 relative leaves a margin of ~1e4 over double-precision round-off
    root, ev = find_zero_crossing(_damping, guess, f_tol=1e-14, x_rtol=1e-13, max_evals=60, max_bracket=12)
    assert abs(root - V0) <= 1e-9 * V0, (root, len(ev))


@pytest.mark.parametrize("guess", [250.0, 309.0, 360.0])
def test_zero_crossing_default_tolerances(guess):
    # defaults stop at |damping| < 1e-3 or a 0.5 % bracket; the interpolated root is then within the
    # final bracket and, for this function (|d zeta / dV| = 0.06 / V0 at the root, curvature 0.06 / V0^2),
    # linear interpolation over <= 2 % of V0 errs by < 0.1 % of V0
    root, ev = find_zero_crossing(_damping, guess)
    assert abs(root - V0) <= 1e-3 * V0
    assert len(ev) <= 10
    xs = [x for x, _ in ev]
    assert xs[0] == guess and (xs[1] == pytest.approx(guess * 1.1) or xs[1] == pytest.approx(guess / 1.1))


def test_zero_crossing_bracket_limit_and_failure():
    with pytest.raises(FlutterSearchError, match="no zero crossing") as ei:
        find_zero_crossing(lambda v: 0.01, 100.0, growth=1.2, max_bracket=5)
    assert len(ei.value.samples) == 6                           # guess + 5 expansions
    assert ei.value.samples[-1][0] == pytest.approx(100.0 * 1.2**5)
    with pytest.raises(FlutterSearchError, match="failed"):
        find_zero_crossing(lambda v: math.nan if v > 120 else 0.01, 100.0, growth=1.3)


def test_zero_crossing_bracket_steps_past_a_far_secant_zero():
    # damping falling slowly from 200 m/s down to its root at 77 m/s (as the combined tail at
    # M = 0.95): geometric steps of 1.1 need 11 to cross it (200 / 1.1^11 = 70.1), more than
    # max_bracket = 8; aiming at the secant's zero, at most 1.1^2 per step, crosses in 6. The first
    # step is always the growth factor; the linear function's root comes out exact
    f = lambda v: (77.0 - v) / 1000.0                              # noqa: E731
    root, ev = find_zero_crossing(f, 200.0, growth=1.1, max_bracket=8)
    xs = [x for x, _ in ev]
    assert xs[1] == pytest.approx(200.0 / 1.1)
    ratios = [xs[i] / xs[i + 1] for i in range(len(xs) - 1)]
    assert all(1.1 - 1e-12 <= r <= 1.21 + 1e-12 for r in ratios[:6])
    bracket = next(i for i, (_, fx) in enumerate(ev) if fx > 0.0)
    assert bracket == 6                                          # 6 steps, against 11
    assert root == pytest.approx(77.0, rel=1e-12)


def _mode(f, z, a=1.0, excitation=0.5):
    w = 2 * math.pi * f
    return IdentifiedMode(frequency_hz=f, omega_rad_s=w, damped_frequency_hz=f, damping_ratio=z, decay_rate=-z * w,
                          amplitude=a, phase_rad=0.0, excitation=excitation)


def test_tracked_root_follows_one_mode():
    # below flutter the least damped mode is a 98 Hz one; the zero crossing must interpolate the
    # 13-14 Hz mode: zeta 0.02 at 300 m/s -> -0.01 at 330 m/s gives 320 m/s exactly (linear data)
    s1 = DampingSample(300.0, 0.005, 98.0, modes=(_mode(13.0, 0.02), _mode(98.0, 0.005)))
    s2 = DampingSample(330.0, -0.01, 14.5, modes=(_mode(14.5, -0.01), _mode(98.0, 0.006)))
    v, f = _tracked_root([s1, s2])
    assert v == pytest.approx(320.0, rel=1e-12)
    assert f == pytest.approx(13.0 + (2.0 / 3.0) * 1.5, rel=1e-12)


def test_identify_coupled_modes_exact_signal():
    # noise-free sums of damped sinusoids are exactly the pencil's model: poles to round-off
    # (1e-6 relative leaves a wide margin for the SVD of a 4-channel Hankel matrix)
    dt = 1.0 / 2400.0
    t = np.arange(900) * dt
    modes = [(13.6, 0.011), (37.0, 0.09), (51.2, 0.03), (97.5, 0.02)]
    rng = np.random.default_rng(1)
    amps = rng.uniform(0.2, 1.0, (4, 4))
    q = np.zeros((t.size, 4))
    for k, (f, z) in enumerate(modes):
        w = 2 * math.pi * f
        q += amps[k] * np.exp(-z * w * t)[:, None] * np.cos(w * math.sqrt(1 - z * z) * t[:, None] + k)
    found, a = identify_coupled_modes(q, dt, order=8, skip_fraction=0.1)
    assert len(found) == 4 and a.shape == (4, 4)
    for m, (f, z) in zip(found, modes):
        assert m.frequency_hz == pytest.approx(f, rel=1e-6)
        assert m.damping_ratio == pytest.approx(z, rel=1e-6)


def test_fsi_formula_reproduces_the_table():
    # the table's fsi (4 decimals, from the original inch-pound data) against V and mu as printed
    # (SI, 5 significant digits): agreement to one unit in the 4th decimal (the largest difference
    # is 0.7e-4 at M = 0.499, 0.954 and 1.141, beyond the 0.5e-4 of rounding alone)
    rows = load_experiment(AGARD_TABLE)
    assert len(rows) == 7
    for r in rows:
        fsi = flutter_speed_index(r["velocity_m_s"], r["mass_ratio_mu"], B_S, OMEGA_ALPHA)
        assert abs(fsi - r["fsi"]) <= 1.0e-4, r
    assert frequency_ratio(OMEGA_ALPHA / (2 * math.pi), OMEGA_ALPHA) == pytest.approx(1.0, rel=1e-15)


def test_boundary_csv_columns(tmp_path):
    ok = FlutterPoint(mach=0.96, density=0.06339, mass_ratio=225.82, flutter_speed_m_s=310.0,
                      flutter_frequency_hz=13.8, fsi=float(flutter_speed_index(310.0, 225.82, B_S, OMEGA_ALPHA)),
                      freq_ratio=float(frequency_ratio(13.8, OMEGA_ALPHA)))
    bad = FlutterPoint(mach=1.141, density=0.07834, mass_ratio=182.74, flutter_speed_m_s=math.nan,
                       flutter_frequency_hz=math.nan, fsi=math.nan, freq_ratio=math.nan, status="failed",
                       message="FlutterSearchError: no zero crossing")
    p = write_boundary_csv([ok, bad], tmp_path / "flutter_boundary.csv", load_experiment(AGARD_TABLE))
    header = p.read_text().splitlines()[0].split(",")
    assert tuple(header[:6]) == CSV_COLUMNS == ("mach", "fsi", "freq_ratio", "flutter_speed_m_s",
                                                "flutter_frequency_hz", "mass_ratio")
    rows = read_boundary_csv(p)
    assert rows[0]["status"] == "ok" and rows[0]["fsi"] == pytest.approx(ok.fsi, rel=1e-5)   # 6 digits written
    assert rows[0]["fsi_experiment"] == 0.3076
    assert rows[0]["fsi_error_pct"] == pytest.approx(100 * (ok.fsi / 0.3076 - 1), abs=1e-4)
    assert rows[1]["status"] == "failed" and math.isnan(rows[1]["fsi"]) and "no zero crossing" in rows[1]["message"]


GOOD = """
name: t
geometry: {planform: agard445, section: NACA 65A004}
grid: {n_chord: 8, n_span: 4}
structure: {source: cupydo}
flutter: {points: experiment, experiment: 'data:agard445/flutter_experiment.csv', b_s: 0.27935, omega_alpha: 239.3, mach: [0.96]}
"""


def _flutter(tmp_path, text, capsys, *extra):
    p = tmp_path / "case.yaml"
    p.write_text(textwrap.dedent(text))
    rc = main(["flutter", str(p), "-o", str(tmp_path / "out"), "-q", *extra])
    return rc, capsys.readouterr().err


@pytest.mark.parametrize("patch, field", [
    ("flutter: {points: experiment, experiment: 'data:agard445/flutter_experiment.csv', b_s: 0.27935, omega_alpha: 239.3, mach: [0.95]}", "flutter.mach"),              # not a table row
    ("flutter: {points: experiment, experiment: 'data:agard445/flutter_experiment.csv', b_s: 0.27935, omega_alpha: 239.3, bogus: 1}", "flutter.bogus"),                 # unknown key
    ("flutter: {points: [{mach: 0.9, density: -1.0, velocity_guess: 300}]}", "flutter.points.0.density"),
    ("flutter: {points: [{mach: 0.9, density: 0.1}]}", "flutter.points.0.velocity_guess"),
    ("flutter: {points: exp}", "flutter.points"),
    ("flutter: {points: experiment, experiment: 'data:agard445/flutter_experiment.csv', b_s: 0.27935, omega_alpha: 239.3, steps_per_period: 2}", "flutter.steps_per_period"),
    ("structure: {source: modes.txt}", "structure.source"),                       # unknown kind
    ("structure: {source: missing.h5}", "structure.source"),                      # file not found
    ("structure: {source: modes.csv}", "generalized_masses"),                     # CSV needs masses
    ("structure: {source: cupydo, structural_g: -0.01}", "structure.structural_g"),
    ("structure: {source: cupydo, modes: [0, 1]}", "structure.modes"),
])
def test_bad_flutter_case_names_field(tmp_path, capsys, patch, field):
    key = patch.split(":")[0]
    (tmp_path / "modes.csv").write_text("id,x,y,z,dx,dy,dz\n1,0,0,0,0,0,1\n")
    lines = [ln for ln in GOOD.strip().splitlines() if not ln.startswith(key + ":")]
    rc, err = _flutter(tmp_path, "\n".join(lines + [patch]), capsys)
    assert rc == 2
    assert field in err, err
    assert "Traceback" not in err
    assert not (tmp_path / "out").exists()     # stopped before any work


@pytest.mark.parametrize("extra, field", [(("--mach", "0.9"), "--mach"), (("--workers", "0"), "--workers")])
def test_bad_flutter_options(tmp_path, capsys, extra, field):
    rc, err = _flutter(tmp_path, GOOD, capsys, *extra)
    assert rc == 2 and field in err and not (tmp_path / "out").exists()


def test_flutter_cli_coarse_end_to_end(tmp_path, capsys):
    # a tiny grid and few, long steps: not accurate, it checks the pipeline and the outputs (~5 s)
    text = """
    name: tiny
    geometry: {planform: agard445, section: NACA 65A004}
    grid: {n_chord: 10, n_span: 5, dz0: 0.06, x_upstream: 4, x_downstream: 5, z_far: 4, y_outboard: 1.0}
    steady: {max_iter: 200}
    flutter: {points: experiment, experiment: 'data:agard445/flutter_experiment.csv', b_s: 0.27935, omega_alpha: 239.3, mach: [0.96, 0.499], steps_per_period: 8, periods: 2, max_inner: 2,
              growth: 1.3, max_samples: 5}
    """
    rc, err = _flutter(tmp_path, text, capsys, "--mach", "0.96")
    out = tmp_path / "out"
    for name in ("flutter_boundary.csv", "flutter_boundary.png", "damping_M0.960.png", "flutter.h5"):
        assert (out / name).stat().st_size > 0, name
    rows = read_boundary_csv(out / "flutter_boundary.csv")
    assert len(rows) == 1 and rows[0]["mach"] == 0.96
    assert rc in (0, 3) and rows[0]["status"] in ("ok", "failed")     # coarse: a failed search is allowed
    if rows[0]["status"] == "ok":
        assert rows[0]["fsi"] == pytest.approx(float(flutter_speed_index(rows[0]["flutter_speed_m_s"], 225.82, B_S,
                                                                                OMEGA_ALPHA)),
                                               rel=1e-5)
    with h5py.File(out / "flutter.h5") as f:
        g = f["M0.960"]
        s = g["sample_00"]
        assert s["q"].shape == (s.attrs["n_steps"], 4) and s.attrs["velocity"] == pytest.approx(309.01)
        assert "case_yaml" in f.attrs


def test_problem_restores_the_steady_state():
    # the saved steady state is put back before every response: two responses at the same speed
    # are identical (same arithmetic from the same state), and the state after restore() is the
    # steady one bit for bit
    from aerotsd.flutter.search import FlutterProblem, ResponseSettings
    from aerotsd.io.flutter_case import FlutterCase
    from aerotsd.structure.agard445 import cupydo_modes

    case = FlutterCase.model_validate(dict(
        name="tiny", geometry=dict(planform="agard445", section="NACA 65A004"), steady=dict(max_iter=100),
        flutter=dict(points=[dict(mach=0.96, density=0.06339, velocity_guess=309.0)]),
        grid=dict(n_chord=8, n_span=4, dz0=0.08, x_upstream=3, x_downstream=4, z_far=3, y_outboard=1.0)))
    p = FlutterProblem.from_case(case.steady_case(0.96), cupydo_modes(), density=0.06339, mass_ratio=225.82,
                                 settings=ResponseSettings(steps_per_period=6, periods=0.6, max_inner=2, max_time_step=5.0))
    phi0, gam0 = p.solver.phi.copy(), p.solver.gam.copy()
    dt1, dts1, n1 = p.time_step(300.0)
    dt2, dts2, n2 = p.time_step(150.0)
    assert n1 == n2 and dts1 == dts2 and dt1 == pytest.approx(2 * dt2, rel=1e-15)   # dt in c_r/U scales with V
    assert dts1 == pytest.approx(1.0 / (6 * 97.67), rel=1e-4)                      # 6 steps per 97.67 Hz period
    h1 = p.response(300.0).arrays()
    h2 = p.response(300.0).arrays()
    assert np.array_equal(h1["q"], h2["q"]) and np.array_equal(h1["Q"], h2["Q"])
    assert not np.array_equal(p.solver.phi, phi0)
    p.restore()
    assert np.array_equal(p.solver.phi, phi0) and np.array_equal(p.solver.gam, gam0)


def test_find_flutter_tracks_the_mode_going_unstable(monkeypatch):
    # two modes: a 98 Hz one lightly damped at every speed (least damped below flutter) and a
    # 13-15 Hz one whose damping falls linearly through zero at V0. Interpolating the critical
    # damping would mix the two; tracking the mode that goes unstable makes the problem linear, so
    # the root and frequency are exact to round-off (1e-10 relative) after few responses
    from types import SimpleNamespace

    import aerotsd.flutter.search as S

    def fake(problem, v, log=None, **kw):
        z = 0.02 * (V0 - v) / 50.0
        f = 13.0 + 0.01 * (v - 250.0)
        modes = (_mode(f, z), _mode(98.0, 0.004))
        crit = min(modes, key=lambda m: m.damping_ratio)
        return DampingSample(v, crit.damping_ratio, crit.frequency_hz, modes=modes)

    monkeypatch.setattr(S, "response_damping", fake)
    prob = SimpleNamespace(mach=0.96, density=0.06339, mass_ratio=225.82, steady_wall_time_s=0.0, c_ref=0.5587,
                           model=SimpleNamespace(damping_ratios=np.zeros(2)))
    fp = S.find_flutter(prob, 250.0, b_s=B_S, omega_alpha=OMEGA_ALPHA)
    assert fp.flutter_speed_m_s == pytest.approx(V0, rel=1e-10)
    assert fp.flutter_frequency_hz == pytest.approx(13.0 + 0.01 * (V0 - 250.0), rel=1e-10)
    assert fp.fsi == pytest.approx(float(flutter_speed_index(V0, 225.82, B_S, OMEGA_ALPHA)), rel=1e-10)
    assert len(fp.samples) <= 6


def test_structure_frequencies_override_keeps_shapes_and_masses():
    """structure.frequencies_hz on a cupydo/plate/HDF5 source replaces the natural frequencies
    (e.g. Yates' FE values) and keeps mode shapes and generalised masses exactly."""
    from aerotsd.flutter.boundary import load_structure
    from aerotsd.io.flutter_case import StructureSpec
    from aerotsd.structure.agard445 import cupydo_modes

    yates = [9.5992, 38.1650, 48.3482, 91.5448]
    base = cupydo_modes()
    m = load_structure(StructureSpec(source="cupydo", frequencies_hz=yates))
    assert np.array_equal(m.frequencies_hz, yates)
    assert np.array_equal(m.generalized_masses, base.generalized_masses)
    assert np.array_equal(m.mode_shapes, base.mode_shapes)
    with pytest.raises(ValueError, match="structure.frequencies_hz"):
        load_structure(StructureSpec(source="cupydo", frequencies_hz=yates[:3]))


class _DivergingProblem:
    """Stands in for FlutterProblem: a two-mode response q(t) that stops with SolverDivergence
    after ``stop`` steps (the flow blowing up), as a strongly unstable response does."""

    def __init__(self, zeta, stop, blow_up=None):
        from types import SimpleNamespace

        from aerotsd.flutter.search import ResponseSettings

        self.zeta, self.stop, self.mach, self.blow_up = zeta, stop, 0.678, blow_up
        self.settings = ResponseSettings(steps_per_period=12, periods=3.0)
        self.density = 0.1
        self.model = SimpleNamespace(frequencies_hz=np.array([9.6, 38.17]), n_modes=2)

    def time_step(self, velocity, f_estimate=None):
        dt_s = 1.0 / (12 * 38.17)
        return 0.4, dt_s, int(math.ceil(3.0 * 12 * 38.17 / 9.6))

    def response(self, velocity, log=None, history=None, **kw):
        from aerotsd.tsd.solver import SolverDivergence

        _, dt_s, n = self.time_step(velocity)
        for k in range(min(self.stop, n)):
            t = (k + 1) * dt_s
            w1, w2 = 2 * math.pi * 19.9, 2 * math.pi * 26.0
            a = math.exp(-self.zeta * w1 * t) * math.sin(w1 * math.sqrt(1 - self.zeta**2) * t)
            b = 0.3 * math.exp(-0.2 * w2 * t) * math.sin(w2 * math.sqrt(1 - 0.04) * t)
            if self.blow_up is not None and k >= self.blow_up:   # non-modal growth before the divergence
                a *= math.exp(0.5 * (k - self.blow_up))
            history.t.append(t)
            history.q.append(np.array([a + b, 0.4 * a - b]))
        if self.stop < n:
            raise SolverDivergence("wing", self.stop, -1, (1, 2, 3), 1e45, "reduce the time step")
        return history


@pytest.mark.parametrize("zeta, stop, kept", [(-0.05, 100, True), (0.02, 100, False), (-0.05, 30, False)])
def test_diverged_response_keeps_the_growth_it_shows(zeta, stop, kept):
    # a response that grows until the flow diverges (step 100 of 143) is still an unstable sample:
    # its record before the blow-up gives the growing 19.9 Hz mode, damping -0.05 to 1e-6
    # (noise-free exponentials); a decaying record that diverges, or a divergence before one
    # period of the lowest mode (30 < 48 steps), gives no damping and says why
    from aerotsd.flutter.search import response_damping

    smp = response_damping(_DivergingProblem(zeta, stop), 250.0)
    assert len(smp.history.q) == stop                  # the steps before the divergence are kept
    if kept:
        assert smp.error is None and "flow diverged" in smp.note
        assert smp.damping_ratio == pytest.approx(zeta, abs=1e-6)
        assert smp.frequency_hz == pytest.approx(19.9, rel=1e-6)
    else:
        assert math.isnan(smp.damping_ratio) and "flow diverged" in smp.error


def test_diverged_response_leaves_out_the_blow_up():
    # a fast-growing response (damping -0.15) passes 10x its first-period maximum near step 100,
    # then a non-modal blow-up (x e^0.5 per step from step 110) precedes the divergence at step 135:
    # the record is cut at the 10x crossing, so the identified damping is the modal -0.15 (1e-6,
    # noise-free); the record without the cut (90 % of the steps) gives a wrong pole
    from aerotsd.flutter import search as S

    smp = S.response_damping(_DivergingProblem(-0.15, 135, blow_up=110), 250.0)
    assert smp.error is None and smp.damping_ratio == pytest.approx(-0.15, abs=1e-6)
    q = np.array(smp.history.q)[:int(0.9 * 135)]
    modes, _ = S.identify_coupled_modes(q, 1.0 / (12 * 38.17), order=6, skip_fraction=0.1)
    assert abs(min(m.damping_ratio for m in modes) + 0.15) > 0.05


class _UnloadedModeProblem(_DivergingProblem):
    """A response of two modes: a 9.6 Hz one exactly at the in-vacuo mode 1 with the damping
    ``zeta_u`` (a mode the air does not load) and a 20.5 Hz one, damping +0.004, that the air has
    moved away from every in-vacuo frequency."""

    def __init__(self, zeta_u, tol):
        import dataclasses

        super().__init__(0.0, 10**9)
        self.zeta_u = zeta_u
        self.settings = dataclasses.replace(self.settings, unloaded_damping_tol=tol)

    def response(self, velocity, log=None, history=None, **kw):
        _, dt_s, n = self.time_step(velocity)
        for k in range(n):
            t = (k + 1) * dt_s
            a = _damped(9.6, self.zeta_u, t)
            b = _damped(20.5, 0.004, t)
            history.t.append(t)
            history.q.append(np.array([a + 0.5 * b, 0.2 * a - b]))
        return history


def _damped(f, z, t):
    w = 2 * math.pi * f
    return math.exp(-z * w * t) * math.sin(w * math.sqrt(1 - z * z) * t)


def test_split_unloaded_within_tolerance_of_an_in_vacuo_mode():
    # passed over: within 2.5e-3 of an in-vacuo mode in damping ratio AND 5e-3 in relative
    # frequency (the 63.55 Hz mode: a mode of the tails that the air barely loads, 0.32 % above its 63.35 Hz);
    # kept: the same frequency with damping moved by 3e-3, or zero damping 0.6 % off in frequency
    # (a flutter mode at its crossing)
    f0, z0 = [10.2186, 22.2852, 27.3953, 63.3472], [0.0, 0.0, 0.01, 0.0]
    modes = (_mode(10.22, 8e-5), _mode(22.2852, 3e-3), _mode(22.42, 0.0), _mode(27.35, 0.0102), _mode(24.2, 0.0047),
             _mode(63.55, -3e-4))
    loaded, unloaded = split_unloaded(modes, f0, z0, 2.5e-3, 5e-3)
    assert [m.frequency_hz for m in unloaded] == [10.22, 27.35, 63.55]
    assert [m.frequency_hz for m in loaded] == [22.2852, 22.42, 24.2]
    assert split_unloaded(modes, f0, z0, 2.5e-3, 2.5e-3)[1] == unloaded[:2]     # the 63.55 Hz one needs 5e-3
    assert split_unloaded(modes, f0, z0, 0.0, 5e-3) == (modes, ())
    # a well-excited mode growing at -2.3e-3, 0.4 % below its 55.17 Hz (a one-mode instability of a
    # transonic tail): within the symmetric tolerance, kept with a growth tolerance of 5e-4
    grow = (_mode(54.95, -2.3e-3), _mode(63.55, -3e-4))
    assert split_unloaded(grow, [55.1663, 63.3472], 0.0, 2.5e-3, 5e-3)[0] == ()
    assert split_unloaded(grow, [55.1663, 63.3472], 0.0, 2.5e-3, 5e-3, 5e-4) == (grow[:1], grow[1:])


@pytest.mark.parametrize("zeta_u", [-2e-4, 1e-4])
def test_response_passes_over_the_unloaded_mode(zeta_u):
    # the least damped identified mode is the unloaded 9.6 Hz one, at zero damping +- noise: with
    # the default tolerance the critical mode is the loaded 20.5 Hz one (+0.004 to 1e-6,
    # noise-free), the other kept in ``unloaded``; with the test off the search would see the
    # unloaded mode's sign
    from aerotsd.flutter.search import response_damping

    smp = response_damping(_UnloadedModeProblem(zeta_u, 2.5e-3), 250.0)
    assert smp.frequency_hz == pytest.approx(20.5, rel=1e-6)
    assert smp.damping_ratio == pytest.approx(0.004, abs=1e-6)
    assert len(smp.unloaded) == 1 and smp.unloaded[0].frequency_hz == pytest.approx(9.6, rel=1e-6)
    off = response_damping(_UnloadedModeProblem(zeta_u, 0.0), 250.0)
    assert off.frequency_hz == pytest.approx(9.6, rel=1e-6) and off.damping_ratio == pytest.approx(zeta_u, abs=1e-6)


def test_tracked_root_finds_the_mode_passed_over_when_stable():
    # a mode passed over as unloaded at 300 m/s (zeta 0.001 at its in-vacuo frequency) goes
    # unstable at 330 m/s: the root interpolates that mode, 0.001 -> -0.002 gives 310 m/s
    s1 = DampingSample(300.0, 0.03, 31.0, modes=(_mode(31.0, 0.03),), unloaded=(_mode(13.68, 0.001),))
    s2 = DampingSample(330.0, -0.002, 13.9, modes=(_mode(13.9, -0.002), _mode(31.0, 0.03)))
    v, f = _tracked_root([s1, s2])
    assert v == pytest.approx(310.0, rel=1e-12)
    assert f == pytest.approx(13.68 + (0.22 / 3.0), rel=1e-12)


def test_find_flutter_takes_the_less_damped_of_two_coalescing_modes(monkeypatch):
    # two modes 0.1-0.3 Hz apart near the flutter frequency (as the combined tail's 22.6 and 22.7
    # Hz modes at M = 0.85): A goes unstable at V0 = 300 m/s (zeta linear in V, its frequency
    # falling with V), B stays at 22.57 Hz, zeta 0.05. On the stable side B is the nearer in
    # frequency to A's unstable frequency; interpolating B's damping put the root 3.7 m/s too high
    # and kept the regula falsi on one side. Taking the less damped of the modes within 2 % finds
    # A: the root is exact (A is linear) and the search stops at its fourth response
    from types import SimpleNamespace

    import aerotsd.flutter.search as S

    v0 = 300.0

    def fake(problem, v, log=None, **kw):
        modes = (_mode(22.59 + 0.015 * (v0 - v), 0.004 * (v0 - v)), _mode(22.57, 0.05))
        crit = min(modes, key=lambda m: m.damping_ratio)
        return DampingSample(v, crit.damping_ratio, crit.frequency_hz, modes=modes)

    monkeypatch.setattr(S, "response_damping", fake)
    prob = SimpleNamespace(mach=0.85, density=1.225, mass_ratio=None, steady_wall_time_s=0.0, c_ref=1.6,
                           model=SimpleNamespace(damping_ratios=np.zeros(2)))
    fp = S.find_flutter(prob, 280.0, growth=1.1)
    assert fp.flutter_speed_m_s == pytest.approx(v0, rel=1e-10)
    assert fp.flutter_frequency_hz == pytest.approx(22.59, rel=1e-10)
    assert len(fp.samples) == 4
    s1 = DampingSample(297.0, 0.012, 22.635, modes=(_mode(22.635, 0.012), _mode(22.57, 0.05)))
    s2 = DampingSample(308.0, -0.032, 22.47, modes=(_mode(22.47, -0.032), _mode(22.57, 0.05)))
    assert _tracked_root([s1, s2])[0] == pytest.approx(v0, rel=1e-10)
    assert _tracked_root([s1, s2], ambiguity=0.0)[0] == pytest.approx(297.0 + 11.0 * 0.05 / 0.082, rel=1e-10)


def test_tracking_prefers_a_kept_mode_to_a_passed_over_one():
    # the horizontal tail alone at M = 0.90: unstable at 200 m/s on 21.90 Hz (-0.0054); at 181.8 m/s
    # the flutter branch is at 22.47 Hz (+0.039) and an unloaded 22.33 Hz mode (+0.00003, passed
    # over) lies nearer. Interpolating the unloaded one put the root at 181.9 m/s; the kept one's
    # puts it where the branch crosses
    s1 = DampingSample(181.82, 0.010, 51.58, modes=(_mode(17.96, 0.22), _mode(22.47, 0.039), _mode(51.58, 0.010)),
                       unloaded=(_mode(22.33, 3e-5),))
    s2 = DampingSample(200.0, -0.0054, 21.90, modes=(_mode(21.90, -0.0054), _mode(22.85, 0.0049)))
    assert _tracked_root([s1, s2])[0] == pytest.approx(181.82 + 18.18 * 0.039 / 0.0444, rel=1e-10)
    # with no kept mode near, the passed-over one is the tracked one (the flutter mode passed over
    # on the stable side as unloaded)
    s1b = DampingSample(181.82, 0.010, 51.58, modes=(_mode(51.58, 0.010),), unloaded=(_mode(22.33, 0.002),))
    assert _tracked_root([s1b, s2])[0] == pytest.approx(181.82 + 18.18 * 0.002 / 0.0074, rel=1e-10)


def test_tracking_takes_the_less_damped_of_modes_within_8_percent():
    # the combined tail's antisymmetric family at M = 0.90: unstable at 150 m/s on 21.75 Hz
    # (-0.0098); at 135.66 m/s a 21.11 Hz pole at +0.172 lies 3 % nearer than the 20.25 Hz mode at
    # +0.0058. Interpolating the heavily damped one put every new speed within 0.5 % of 150 m/s
    s1 = DampingSample(135.66, 0.0058, 20.25, modes=(_mode(15.17, 0.326), _mode(20.25, 0.0058), _mode(21.11, 0.172)))
    s2 = DampingSample(150.0, -0.0098, 21.75, modes=(_mode(21.75, -0.0098),))
    assert _tracked_root([s1, s2])[0] == pytest.approx(135.66 + 14.34 * 0.0058 / 0.0156, rel=1e-10)
    assert _tracked_root([s1, s2], ambiguity=0.02)[0] == pytest.approx(135.66 + 14.34 * 0.172 / 0.1818, rel=1e-10)


# ---- results files and checkpoints ------------------------------------------------------------

def _sample(v, z, f, n=5, **kw):
    from aerotsd.aeroelastic.coupling import AeroelasticHistory

    rng = np.random.default_rng(int(v))
    h = AeroelasticHistory(t=list(np.arange(n) * 1e-3), q=list(rng.normal(size=(n, 2))),
                           qdot=list(rng.normal(size=(n, 2))), Q=list(rng.normal(size=(n, 2))),
                           CL=list(rng.normal(size=n)), inner=list(rng.integers(1, 12, n)), wall_time=1.5)
    m = IdentifiedMode(frequency_hz=f, omega_rad_s=2 * math.pi * f, damped_frequency_hz=f * 0.999,
                       damping_ratio=z, decay_rate=-z * 2 * math.pi * f, amplitude=0.7, phase_rad=0.3,
                       excitation=0.37)
    return DampingSample(v, z, f, modes=(m, _mode(98.0, 0.004, excitation=0.004)), history=h, dt=0.4, dt_s=1e-3, n_steps=n,
                         wall_time_s=2.0, **kw)


def test_flutter_h5_round_trip(tmp_path):
    # everything a point and its responses carry comes back exactly (float64 attributes, JSON
    # floats written with repr), so post-processing and resuming see what the run saw
    from aerotsd.flutter.boundary import write_flutter_h5
    from aerotsd.flutter.store import read_flutter_h5

    s1 = _sample(300.0, 0.01, 13.1, log_decrement_damping=0.011, unloaded=(_mode(22.28, 1e-5, 0.3),))
    s2 = _sample(330.0, -0.02, 14.2, note="flow diverged: ...; identified from the first 200 steps")
    s3 = DampingSample(400.0, math.nan, math.nan, error="flow diverged: residual 1e45")
    pt = FlutterPoint(mach=0.96, density=0.06339, mass_ratio=225.82, flutter_speed_m_s=310.0,
                      flutter_frequency_hz=13.5, fsi=0.31, freq_ratio=0.36, samples=[s1, s2, s3], wall_time_s=12.0)
    bad = FlutterPoint(mach=1.141, density=0.07834, mass_ratio=None, flutter_speed_m_s=math.nan,
                       flutter_frequency_hz=math.nan, fsi=math.nan, freq_ratio=math.nan, status="failed",
                       message="FlutterSearchError: no zero crossing")
    back = read_flutter_h5(write_flutter_h5([pt, bad], tmp_path / "f.h5"))
    assert [p.mach for p in back] == [0.96, 1.141]
    p, b = back
    assert (p.flutter_speed_m_s, p.fsi, p.wall_time_s, p.status) == (310.0, 0.31, 12.0, "ok")
    assert b.status == "failed" and b.mass_ratio is None and "no zero crossing" in b.message
    for got, want in zip(p.samples, pt.samples):
        assert got.velocity == want.velocity and got.modes == want.modes and got.unloaded == want.unloaded
        assert (got.error, got.note, got.log_decrement_damping) == (want.error, want.note, want.log_decrement_damping)
        assert math.isnan(want.damping_ratio) == math.isnan(got.damping_ratio)
        if want.history is None:
            assert got.history is None
        else:
            for k, v in want.history.arrays().items():
                assert np.array_equal(got.history.arrays()[k], v), k


def test_find_flutter_replays_saved_responses(monkeypatch):
    # a search fed its own saved responses asks for the same speeds and computes none of them
    from types import SimpleNamespace

    import aerotsd.flutter.search as S
    from aerotsd.flutter.store import cached_sample

    calls = []

    def fake(problem, v, log=None, **kw):
        calls.append(v)
        z = 0.02 * (V0 - v) / 50.0
        return DampingSample(v, z, 13.0 + 0.01 * (v - 250.0), modes=(_mode(13.0 + 0.01 * (v - 250.0), z),))

    monkeypatch.setattr(S, "response_damping", fake)
    prob = SimpleNamespace(mach=0.96, density=0.06339, mass_ratio=225.82, steady_wall_time_s=0.0, c_ref=0.5587,
                           settings=S.ResponseSettings(),
                           model=SimpleNamespace(damping_ratios=np.zeros(1), frequencies_hz=np.array([9.6])))
    seen = []
    first = S.find_flutter(prob, 250.0, on_sample=lambda smp: seen.append(len(smp)))
    n = len(calls)
    assert seen == list(range(1, n + 1))              # called after every response
    again = S.find_flutter(prob, 250.0, replay=lambda v: cached_sample(first.samples, v))
    assert len(calls) == n
    assert again.flutter_speed_m_s == first.flutter_speed_m_s
    part = S.find_flutter(prob, 250.0, replay=lambda v: cached_sample(first.samples[:2], v))
    assert len(calls) == 2 * n - 2 and part.flutter_speed_m_s == first.flutter_speed_m_s


def test_flutter_cli_resume_after_interruption(tmp_path, capsys):
    # an uninterrupted run; the same run cut after two responses (its checkpoint truncated) and
    # resumed: the two saved responses are replayed, the rest recomputed, and the flutter point is
    # the same to the last bit (the computation is deterministic); resuming a finished run
    # recomputes nothing; a checkpoint of another case is not used
    import h5py

    from aerotsd.flutter.store import checkpoint_path, load_checkpoint, save_checkpoint

    text = textwrap.dedent("""
    name: tiny
    geometry: {planform: agard445, section: NACA 65A004}
    grid: {n_chord: 10, n_span: 5, dz0: 0.06, x_upstream: 4, x_downstream: 5, z_far: 4, y_outboard: 1.0}
    steady: {max_iter: 200}
    output: {plots: false}
    flutter: {points: experiment, experiment: 'data:agard445/flutter_experiment.csv', b_s: 0.27935, omega_alpha: 239.3, mach: [0.96], steps_per_period: 8, periods: 2, max_inner: 2,
              growth: 1.3, max_samples: 5}
    """)
    case = tmp_path / "case.yaml"
    case.write_text(text)
    out = tmp_path / "out"

    def run(*extra):
        rc = main(["flutter", str(case), "-o", str(out), *extra])
        return rc, capsys.readouterr().out, read_boundary_csv(out / "flutter_boundary.csv")[0]

    rc, log, full = run()
    ck = checkpoint_path(out, 0.96)
    with h5py.File(ck) as f:
        stamp = str(f.attrs["fingerprint"])
    samples, done, why = load_checkpoint(ck, stamp)
    assert done is not None and why == "" and len(samples) >= 3, log
    save_checkpoint(ck, stamp, samples[:2])                       # as if stopped after two responses
    rc2, log2, resumed = run("--resume")
    assert "2 saved response(s)" in log2 and log2.count("(saved response)") == 2, log2
    assert log2.count("critical mode") == log.count("critical mode") - 2
    assert rc2 == rc and resumed["status"] == full["status"]
    for k in ("flutter_speed_m_s", "flutter_frequency_hz", "fsi"):
        assert resumed[k] == full[k] or (math.isnan(resumed[k]) and math.isnan(full[k])), k
    rc3, log3, again = run("--resume")
    assert "not recomputed" in log3 and "critical mode" not in log3 and "steady" not in log3, log3
    # another identification setting: the finished point is searched again on its saved responses,
    # identified anew, and no response is computed
    case.write_text(text.replace("max_samples: 5", "max_samples: 5, min_excitation: 0.0079"))
    rc5, log5, _ = run("--resume")
    assert "identified again" in log5 and "critical mode" not in log5 and "(saved response)" in log5, log5
    case.write_text(text.replace("max_iter: 200", "max_iter: 201"))
    rc4, log4, _ = run("--resume")
    assert "fingerprint differs" in log4 and log4.count("critical mode") == log.count("critical mode"), log4


def test_flutter_interrupt_says_how_to_resume(tmp_path, capsys, monkeypatch):
    # Ctrl-C during a run: no traceback, exit status 130, and the way to continue
    import aerotsd.flutter.boundary as B

    def interrupted(*a, **k):
        raise KeyboardInterrupt

    monkeypatch.setattr(B, "run_flutter_case", interrupted)
    rc, err = _flutter(tmp_path, GOOD, capsys)
    assert rc == 130 and "--resume" in err and "checkpoints" in err and "Traceback" not in err


def test_flutter_h5_of_earlier_versions_reads(tmp_path):
    # files written before the full mode record kept frequency, damping and amplitude only: the
    # rest follows from them (omega = 2 pi f, decay = -zeta omega; phase unknown: NaN)
    import json

    from aerotsd.flutter.store import read_sample

    with h5py.File(tmp_path / "old.h5", "w") as f:
        g = f.create_group("sample_00")
        for k, v in dict(velocity=300.0, damping_ratio=0.01, frequency_hz=13.0, dt=0.4, dt_s=1e-3,
                         wall_time_s=2.0, n_steps=5, log_decrement_damping=math.nan, error="").items():
            g.attrs[k] = v
        g.attrs["modes"] = json.dumps([dict(frequency_hz=13.0, damping_ratio=0.01, amplitude=0.5)])
        s = read_sample(g)
    m = s.modes[0]
    assert s.history is None and s.note is None and s.log_decrement_damping is None
    assert m.omega_rad_s == pytest.approx(2 * math.pi * 13.0, rel=1e-15)
    assert m.decay_rate == pytest.approx(-0.01 * 2 * math.pi * 13.0, rel=1e-15)
    assert m.damped_frequency_hz == pytest.approx(13.0 * math.sqrt(1 - 1e-4), rel=1e-15)
    assert math.isnan(m.phase_rad) and m.amplitude == 0.5


def test_critical_mode_by_the_pole_fit_not_a_leaking_projection():
    # three coordinates: a growing 23.6 Hz flutter mode mostly in coordinate 3, a large decaying
    # 22.3 Hz mode (2 Hz away, 8 times its amplitude) in coordinate 1; with equal stiffnesses the
    # in-vacuo mode carrying the flutter mode is 3. Over the 0.2 s record a projection on 23.6 Hz
    # alone sees the neighbour's leakage in coordinate 1 as the larger
    from types import SimpleNamespace

    from aerotsd.aeroelastic.coupling import AeroelasticHistory
    from aerotsd.flutter.search import ResponseSettings, _critical_mode

    dt = 1.0 / 1200.0
    t = np.arange(240) * dt
    fl, nb = (np.array([_damped(f, z, tk) for tk in t]) for f, z in ((23.6, -0.004), (22.3, 0.01)))
    q = np.column_stack([8.0 * nb + 0.2 * fl, 0.1 * nb, 0.6 * fl])
    modes, _ = identify_coupled_modes(q, dt, order=6, skip_fraction=0.0)
    crit = min(modes, key=lambda m: m.damping_ratio)
    assert crit.frequency_hz == pytest.approx(23.6, rel=1e-6)
    smp = DampingSample(250.0, crit.damping_ratio, crit.frequency_hz, modes=modes, dt_s=dt,
                        history=AeroelasticHistory(t=list(t), q=list(q)))
    problem = SimpleNamespace(settings=ResponseSettings(skip_fraction=0.0),
                              model=SimpleNamespace(generalized_stiffnesses=np.ones(3)))
    assert _critical_mode(problem, [smp]) == 3
    z = np.exp(-2j * math.pi * 23.6 * t)
    assert int(np.argmax(np.abs(z @ q))) == 0           # what the projection alone would say


def test_replayed_response_is_split_again_with_the_current_tolerances():
    # a response saved when its 63.55 Hz mode counted as loaded (and critical, -3e-4) is, replayed
    # under the default tolerances, a sample whose critical mode is the 23.9 Hz one (+0.004)
    from types import SimpleNamespace

    from aerotsd.flutter.search import ResponseSettings, reclassify

    saved = DampingSample(200.0, -3e-4, 63.55, modes=(_mode(23.9, 0.004), _mode(63.55, -3e-4)))
    problem = SimpleNamespace(settings=ResponseSettings(),
                              model=SimpleNamespace(frequencies_hz=np.array([22.2852, 63.3472]), damping_ratios=None))
    s = reclassify(problem, saved)
    assert (s.frequency_hz, s.damping_ratio) == (23.9, 0.004)
    assert [m.frequency_hz for m in s.unloaded] == [63.55]


# ---- weakly excited modes and round-off coordinates --------------------------------------------

def _two_mode_record(n=900, dt=1e-3, a2=1e-3, z2=-0.02, roundoff=0.0, seed=3):
    """q: (n, 3) coordinates, channel 0 a well-excited stable 20 Hz mode (zeta 0.02), channel 1 a
    weakly excited 47 Hz mode (amplitude a2, zeta z2), channel 2 round-off noise of size
    ``roundoff`` (a symmetric mode of a mirror-symmetric model excited antisymmetrically)."""
    t = np.arange(n) * dt
    w1, w2 = 2 * math.pi * 20.0, 2 * math.pi * 47.0
    q = np.zeros((n, 3))
    q[:, 0] = np.exp(-0.02 * w1 * t) * np.cos(w1 * math.sqrt(1 - 0.02**2) * t)
    q[:, 1] = a2 * np.exp(-z2 * w2 * t) * np.cos(w2 * math.sqrt(1 - z2**2) * t) + 0.002 * q[:, 0]
    q[:, 2] = roundoff * np.random.default_rng(seed).standard_normal(n)
    return q, dt


def test_excitation_is_each_modes_share_of_the_record():
    # one mode per channel, unit weights: the excitation is the mode's envelope over the root-sum-
    # square of the channels' peaks, so 1 for a one-mode record and the amplitude ratio for a weak one
    t = np.arange(1200) * 1e-3
    w1, w2 = 2 * math.pi * 20.0, 2 * math.pi * 47.0
    q = np.column_stack([np.cos(w1 * t), 0.01 * np.cos(w2 * t)])
    modes, amps = identify_coupled_modes(q, 1e-3, order=4, skip_fraction=0.0)
    assert [round(m.frequency_hz, 6) for m in modes] == [20.0, 47.0]
    assert modes[0].excitation == pytest.approx(1.0 / math.hypot(1.0, 0.01), rel=1e-6)
    assert modes[1].excitation == pytest.approx(0.01 / math.hypot(1.0, 0.01), rel=1e-6)
    # physical weights (sqrt(M) omega) scale each channel's share: the 47 Hz one counts 2.35 times more
    modes_w, _ = identify_coupled_modes(q, 1e-3, order=4, skip_fraction=0.0, weights=np.array([20.0, 47.0]))
    assert modes_w[1].excitation == pytest.approx(0.47 / math.hypot(20.0, 0.47), rel=1e-6)
    with pytest.raises(IdentificationError, match="weights"):
        identify_coupled_modes(q, 1e-3, order=4, weights=np.ones(3))


def test_roundoff_coordinate_is_left_out_of_the_pencil():
    # a channel of 1e-13 noise, scaled to 1 as every channel is, puts white noise with a real
    # channel's weight into the stacked Hankel matrix; below channel_floor it is left out and its
    # residues are zero, and the other modes come out as from the clean record
    clean, dt = _two_mode_record(roundoff=0.0)
    noisy, _ = _two_mode_record(roundoff=1e-13)
    ref, _ = identify_coupled_modes(clean[:, :2], dt, order=6, skip_fraction=0.0)
    got, amps = identify_coupled_modes(noisy, dt, order=6, skip_fraction=0.0, channel_floor=1e-6)
    assert np.all(amps[:, 2] == 0.0)
    assert [m.frequency_hz for m in got] == pytest.approx([m.frequency_hz for m in ref], rel=1e-9)
    assert [m.damping_ratio for m in got] == pytest.approx([m.damping_ratio for m in ref], rel=1e-6)
    every, _ = identify_coupled_modes(noisy, dt, order=6, skip_fraction=0.0, channel_floor=0.0)
    assert any(abs(m.frequency_hz - r.frequency_hz) > 1e-3 or abs(m.damping_ratio - r.damping_ratio) > 1e-4
               for m, r in zip(every, ref)) or len(every) != len(ref)     # the noise channel does change them


def test_split_weak_passes_over_modes_below_the_excitation():
    strong, weak, old = _mode(20.0, 0.02, excitation=0.3), _mode(47.0, -0.02, excitation=0.002), _mode(60.0, 0.01,
                                                                                                      excitation=math.nan)
    from aerotsd.flutter.search import split_weak

    assert split_weak((strong, weak, old), 8e-3) == ((strong, old), (weak,))   # NaN (an earlier file): kept
    assert split_weak((strong, weak, old), 0.0) == ((strong, weak, old), ())


class _RecordProblem(_DivergingProblem):
    """A problem whose response is a fixed record (``_two_mode_record``) of three coordinates."""

    def __init__(self, q, dt):
        from types import SimpleNamespace

        from aerotsd.flutter.search import ResponseSettings

        self.q, self.dt, self.mach, self.density = q, dt, 0.9, 0.1
        self.settings = ResponseSettings(skip_fraction=0.0, extra_order=0)
        self.model = SimpleNamespace(frequencies_hz=np.array([20.5, 47.5, 63.0]), n_modes=3,
                                     generalized_masses=np.ones(3))

    def time_step(self, velocity, f_estimate=None):
        return 0.1, self.dt, len(self.q)

    def response(self, velocity, log=None, history=None, **kw):
        for k, row in enumerate(self.q):
            history.t.append(k * self.dt)
            history.q.append(row)
        return history


def test_response_passes_over_a_weakly_excited_growing_mode():
    # a 47 Hz mode that grows (zeta -0.005, 3.8 times over the record) to 0.1 % of the record: noise
    # of the size seen on the transonic tail; the critical mode is the well-excited stable one, the
    # weak one is kept aside
    q, dt = _two_mode_record(a2=2.5e-4, z2=-0.005, roundoff=1e-13)
    smp = S.response_damping(_RecordProblem(q, dt), 100.0)
    assert smp.frequency_hz == pytest.approx(20.0, rel=1e-6) and smp.damping_ratio == pytest.approx(0.02, rel=1e-4)
    assert [round(m.frequency_hz, 3) for m in smp.unloaded] == [47.0]
    # excitation: its end envelope 2.5e-4 exp(0.005 omega 0.9 s) = 9.45e-4 weighted by omega (47.5
    # against 20.5 Hz) over the 20 Hz channel's unit peak (the weights' 2 pi cancels)
    assert smp.unloaded[0].excitation == pytest.approx(9.45e-4 * 47.5 / 20.5, rel=0.02)
    assert smp.unloaded[0].damping_ratio == pytest.approx(-0.005, rel=1e-3)
    # the same mode holding 5 % of the record is excited enough to judge: it is the critical one
    q, dt = _two_mode_record(a2=1.3e-2, z2=-0.005, roundoff=1e-13)
    smp = S.response_damping(_RecordProblem(q, dt), 100.0)
    assert smp.frequency_hz == pytest.approx(47.0, rel=1e-6) and smp.damping_ratio == pytest.approx(-0.005, rel=1e-4)
    assert smp.modes[-1].excitation > 0.03


def test_samples_csv_lists_every_response_with_its_critical_mode(tmp_path):
    import csv

    from aerotsd.atmosphere import KNOT, RHO0
    from aerotsd.flutter.boundary import SAMPLE_COLUMNS, write_samples_csv

    s1 = _sample(300.0, 0.01, 13.1, density=0.5, unloaded=(_mode(22.28, 1e-5, 0.3),))
    s2 = DampingSample(400.0, math.nan, math.nan, error="flow diverged: residual 1e45")
    pt = FlutterPoint(mach=0.96, density=0.5, mass_ratio=None, flutter_speed_m_s=310.0, flutter_frequency_hz=13.5,
                      fsi=math.nan, freq_ratio=math.nan, samples=[s1, s2])
    rows = list(csv.DictReader(write_samples_csv([pt], tmp_path / "samples.csv").open()))
    assert tuple(rows[0]) == SAMPLE_COLUMNS and len(rows) == 2
    r = rows[0]
    assert float(r["velocity_m_s"]) == 300.0 and float(r["damping_ratio"]) == 0.01
    assert float(r["keas"]) == pytest.approx(300.0 * math.sqrt(0.5 / RHO0) / KNOT, abs=0.005)
    assert float(r["dynamic_pressure_pa"]) == pytest.approx(0.5 * 0.5 * 300.0**2, abs=0.05)
    assert float(r["excitation"]) == 0.37 and (r["modes"], r["passed_over"]) == ("2", "1")  # the 13.1 Hz mode's
    assert rows[1]["error"].startswith("flow diverged") and math.isnan(float(rows[1]["damping_ratio"]))


def test_several_modes_excited_each_as_if_alone():
    # excite_mode (1, 2) gives each mode the initial velocity it gets when excited alone (a
    # mirror-symmetric model needs one symmetric and one antisymmetric mode excited: otherwise one
    # family stays at round-off and its flutter is never seen); a mode outside the model is refused
    from pydantic import ValidationError

    from aerotsd.flutter.search import FlutterProblem, ResponseSettings
    from aerotsd.io.flutter_case import FlutterCase
    from aerotsd.structure.agard445 import cupydo_modes

    d = dict(name="tiny", geometry=dict(planform="agard445", section="NACA 65A004"), steady=dict(max_iter=20),
             flutter=dict(points=[dict(mach=0.96, density=0.06339, velocity_guess=309.0)]),
             grid=dict(n_chord=8, n_span=4, dz0=0.08, x_upstream=3, x_downstream=4, z_far=3, y_outboard=1.0))
    case = FlutterCase.model_validate(d)

    def q0dot(excite):
        return FlutterProblem.from_case(case.steady_case(0.96), cupydo_modes(), density=0.06339,
                                        settings=ResponseSettings(excite_mode=excite)).q0dot

    one, two, both = q0dot(1), q0dot(2), q0dot((1, 2))
    assert np.count_nonzero(one) == 1 and np.count_nonzero(two) == 1
    assert np.array_equal(both, one + two)
    with pytest.raises(ValueError, match="excite_mode: must be in 1..4"):
        q0dot((1, 5))
    assert FlutterCase.model_validate({**d, "flutter": {**d["flutter"], "excite_mode": [3, 4]}}).flutter.excite_mode == [3, 4]
    with pytest.raises(ValidationError, match="excite_mode"):
        FlutterCase.model_validate({**d, "flutter": {**d["flutter"], "excite_mode": [3, 3]}})


# ---- symmetry families as models, the speed sweep, re-identification on resume -----------------

def _dip(v):
    """Damping with three crossings: unstable between 80 and 140 (a transonic dip) and above 210."""
    return 1e-4 * (v - 80.0) * (v - 140.0) * (v - 210.0) / -1e3


def test_sweep_finds_the_lowest_crossing_a_guess_misses():
    calls = []

    def f(v):
        calls.append(v)
        return _dip(v)

    root, _ = find_zero_crossing(f, 200.0, growth=1.1, f_tol=1e-9, x_rtol=1e-9, max_evals=60)
    assert root == pytest.approx(210.0, rel=1e-6)               # from 200 the upper crossing only
    calls.clear()
    root, ev = find_zero_crossing(f, 200.0, growth=1.1, f_tol=1e-9, x_rtol=1e-9, max_evals=60,
                                  sweep=[60.0, 100.0, 150.0, 200.0])
    assert root == pytest.approx(80.0, rel=1e-6)
    assert calls[:2] == [60.0, 100.0] and max(calls) <= 100.0   # the sweep stops at its first unstable speed
    assert len(calls) == len(set(calls))                         # no speed computed twice
    # first sweep speed unstable: the bracket steps down from it; all stable: from the guess
    root, _ = find_zero_crossing(f, 200.0, growth=1.1, f_tol=1e-9, x_rtol=1e-9, max_evals=60, sweep=[100.0])
    assert root == pytest.approx(80.0, rel=1e-6)
    root, _ = find_zero_crossing(f, 200.0, growth=1.1, f_tol=1e-9, x_rtol=1e-9, max_evals=60, sweep=[60.0, 70.0])
    assert root == pytest.approx(210.0, rel=1e-6)


def test_sweep_must_ascend_and_belongs_to_a_density_search():
    from pydantic import ValidationError

    from aerotsd.io.flutter_case import FlutterPointSpec

    assert FlutterPointSpec(mach=0.9, density=1.2, velocity_guess=200.0, sweep=[80, 100]).sweep == [80.0, 100.0]
    for bad in ([100, 80], [80, 80], [-1.0, 50], []):
        with pytest.raises(ValidationError, match="sweep"):
            FlutterPointSpec(mach=0.9, density=1.2, velocity_guess=200.0, sweep=bad)
    with pytest.raises(ValidationError, match="sweep"):
        FlutterPointSpec(mach=0.9, search="matched", altitude_m=3000.0, sweep=[80, 100])


def _models_case(**model_extra):
    from aerotsd.io.flutter_case import FlutterCase

    m = dict(name="sym", case="c.yaml", modes=[2, 4], excite_mode=4) | model_extra
    return FlutterCase.model_validate(dict(name="two", structure=dict(source="m.h5", parts="p.yaml"),
                                           flutter=dict(points=[dict(mach=0.5, density=1.2, velocity_guess=100.0)],
                                                        excite_mode=1),
                                           models=[m, dict(name="all", case="c.yaml")]))


def test_models_keep_their_own_modes_and_excitation():
    from pydantic import ValidationError

    from aerotsd.flutter.boundary import file_mode_number, response_settings
    from aerotsd.io.flutter_case import excited_positions

    (n1, c1), (n2, c2) = _models_case().model_cases()
    assert (c1.structure.modes, c1.flutter.excite_mode) == ([2, 4], 4)
    assert (c2.structure.modes, c2.flutter.excite_mode) == (None, 1)
    # excite_mode is numbered as in the modes file: mode 4 is the second of the modes kept
    assert response_settings(c1.flutter, 0.5, c1.structure.modes).excite_mode == 2
    assert excited_positions([2, 4, 7], [7, 2]) == (3, 1) and excited_positions(None, [3, 4]) == (3, 4)
    assert file_mode_number(2, [2, 4]) == 4 and file_mode_number(0, [2, 4]) == 0 and file_mode_number(3, None) == 3
    with pytest.raises(ValidationError, match=r"models\[0\] \(sym\): excite_mode \[3\] not among the modes kept"):
        _models_case(excite_mode=3)
    with pytest.raises(ValidationError, match="modes"):
        _models_case(modes=[2, 2])


def test_analysis_settings_leave_the_responses_fingerprint_alone():
    from aerotsd.flutter.store import analysis_stamp, fingerprint, legacy_fingerprint
    from aerotsd.io.flutter_case import FlutterCase, flutter_case_to_yaml

    base = dict(name="tiny", geometry=dict(planform="agard445", section="NACA 65A004"),
                flutter=dict(points=[dict(mach=0.96, density=0.06339, velocity_guess=309.0)]))
    pt = FlutterCase.model_validate(base).flutter.points[0]

    def stamps(**flutter):
        c = FlutterCase.model_validate({**base, "flutter": {**base["flutter"], **flutter}})
        t = flutter_case_to_yaml(c)
        return fingerprint(t, pt), analysis_stamp(t, pt), legacy_fingerprint(t, pt)

    ref = stamps()
    for k, v in (("min_excitation", 0.01), ("extra_order", 10), ("growth", 1.2), ("max_samples", 20),
                 ("unloaded_growth_tol", 5e-4)):
        got = stamps(**{k: v})
        assert got[0] == ref[0] and got[1] != ref[1], k          # same responses, read differently
    assert stamps(extra_order=10)[2] == ref[2]                   # added since: not in an earlier file's stamp
    assert stamps(min_excitation=0.01)[2] != ref[2]              # earlier files stamped their settings
    assert stamps(steps_per_period=16)[0] != ref[0]              # other responses
    swept = pt.model_copy(update=dict(sweep=[100.0, 200.0]))
    t = flutter_case_to_yaml(FlutterCase.model_validate(base))
    assert fingerprint(t, swept) == ref[0] and analysis_stamp(t, swept) != ref[1]


def test_finished_checkpoint_with_other_analysis_is_searched_again(tmp_path):
    from aerotsd.flutter.store import load_checkpoint, save_checkpoint

    s = _sample(300.0, 0.01, 13.1)
    pt = FlutterPoint(mach=0.96, density=0.5, mass_ratio=None, flutter_speed_m_s=310.0, flutter_frequency_hz=13.5,
                      fsi=math.nan, freq_ratio=math.nan, samples=[s])
    ck = save_checkpoint(tmp_path / "M0.960.h5", "abc", [s], pt, analysis="one")
    samples, done, why = load_checkpoint(ck, "abc", "one")
    assert done is not None and why == ""
    samples, done, why = load_checkpoint(ck, "abc", "two")
    assert done is None and len(samples) == 1 and "identified again" in why
    assert load_checkpoint(ck, "old", "one", legacy="abc")[1] is not None
    assert load_checkpoint(ck, "xyz", "one")[0] == []
    # a resumed search that took another path keeps the responses it did not ask for as spares:
    # they are offered to the next resume, not part of the point
    from aerotsd.flutter.store import unused_samples

    other = _sample(250.0, 0.02, 12.9)
    assert unused_samples([s, other], [s]) == [other]
    ck = save_checkpoint(tmp_path / "M0.960.h5", "abc", [s], pt, analysis="one", spare=[other])
    samples, done, _ = load_checkpoint(ck, "abc", "one")
    assert [x.velocity for x in done.samples] == [300.0]
    assert [x.velocity for x in load_checkpoint(ck, "abc", "two")[0]] == [300.0, 250.0]
    save_checkpoint(ck, "abc", [s], None, spare=[other])
    assert [x.velocity for x in load_checkpoint(ck, "abc")[0]] == [300.0, 250.0]


def test_replayed_response_is_identified_again_from_its_record():
    # a response saved when min_excitation passed its weak growing 47 Hz mode over is, replayed
    # with min_excitation 0, identified from its record: that mode is then the critical one
    q, dt = _two_mode_record(a2=2.5e-4, z2=-0.005, roundoff=1e-13)
    prob = _RecordProblem(q, dt)
    saved = S.response_damping(prob, 100.0)
    assert saved.frequency_hz == pytest.approx(20.0, rel=1e-6)
    prob.settings = S.ResponseSettings(skip_fraction=0.0, extra_order=0, min_excitation=0.0)
    again = S.reidentify(prob, saved)
    assert again.frequency_hz == pytest.approx(47.0, rel=1e-6) and again.damping_ratio == pytest.approx(-0.005, rel=1e-3)
    assert again.unloaded == ()
    fresh = S.response_damping(prob, 100.0)
    assert (fresh.frequency_hz, fresh.damping_ratio) == (again.frequency_hz, again.damping_ratio)
