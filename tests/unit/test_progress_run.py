"""Progress of the solver's long work through a :class:`~aerotsd.progress.Progress` passed in:
steady iterations and forced cycles of `aerotsd run`, steady solve and responses of `aerotsd
flutter`; a log gets one line per stage with the counts of the histories, ``--quiet`` nothing,
a terminal live bars (nested: the inner stages' lines above the outer bar)."""

import io
import re
import textwrap
import time
from pathlib import Path

import yaml

from aerotsd.cli import main
from aerotsd.progress import Progress

DATA = Path(__file__).resolve().parents[1] / "data"


def _forced(mach=0.8, motion=None, cycles=2):
    """The coarse pitching wing (tests/data/coarse_pitch.yaml), 40 steady iterations and
    ``cycles`` cycles of 8 steps."""
    d = yaml.safe_load((DATA / "coarse_pitch.yaml").read_text())
    d["flow"]["mach"] = mach
    d["run"].update(steady=dict(max_iter=40), steps_per_cycle=8, cycles=cycles)
    d["run"]["motion"].update(motion or {})
    return yaml.safe_dump(d)


FORCED = _forced()

# one response of 6 steps on a 8 x 4 wing grid: too short to identify (the point fails in the
# search), which is all these tests need (seconds)
FLUTTER = """
name: tiny
geometry: {planform: agard445, section: NACA 65A004}
grid: {n_chord: 8, n_span: 4, dz0: 0.08, x_upstream: 3, x_downstream: 4, z_far: 3, y_outboard: 1.0}
steady: {max_iter: 30}
output: {plots: false}
flutter: {points: [{mach: 0.96, density: 0.06339, velocity_guess: 309.0}], steps_per_period: 6, periods: 1.0,
          max_inner: 2, max_time_step: 5.0, max_samples: 2, max_bracket: 1}
"""

LINE = re.compile(r"^(?P<name>.+): (?P<done>\d+)/(?P<total>\d+) (?P<unit>[\w ]+?) in [\d.]+ s(?: \[(?P<note>[^]]*)\])?"
                  r"(?:, stopped \((?P<stopped>\w+)\))?$")


def _lines(text):
    out = []
    for ln in text.splitlines():
        m = LINE.match(ln)
        assert m, ln
        out.append(m.groupdict())
    return out


def _case(tmp_path, text, name="case.yaml"):
    p = tmp_path / name
    p.write_text(textwrap.dedent(text))
    return p


def test_run_logs_one_line_per_stage_with_the_history_counts(tmp_path):
    """A forced run in a log: exactly two lines, the steady stage (its iteration count and last
    residual, those of the history) and the forced stage (2 of 2 cycles, the last CL)."""
    from aerotsd.io.case import load_case
    from aerotsd.run import run_case

    case, base = load_case(_case(tmp_path, FORCED))
    buf = io.StringIO()
    res = run_case(case, base, tmp_path / "out", progress=Progress(stream=buf))
    steady, forced = _lines(buf.getvalue())
    assert steady["name"] == "steady" and steady["unit"] == "iterations"
    assert int(steady["done"]) == res.steady.iterations and int(steady["total"]) == 40
    assert steady["note"].startswith(f"rms {res.steady.rms[-1]:.2e}")
    assert forced["name"] == "forced" and (forced["done"], forced["total"], forced["unit"]) == ("2", "2", "cycles")
    assert forced["note"] == f"CL {res.forced.CL[-1]:+.5f}" and res.forced.steps == 16
    assert steady["stopped"] is None and forced["stopped"] is None


def test_cli_run_quiet_prints_nothing_and_log_gets_the_stages(tmp_path, capsys):
    """`aerotsd run -q`: no byte on stdout or stderr; without -q (stderr not a terminal) the two
    stage lines on stderr, and the run's log on stdout."""
    p = _case(tmp_path, FORCED)
    assert main(["run", str(p), "-o", str(tmp_path / "q"), "-q"]) == 0
    out, err = capsys.readouterr()
    assert out == "" and err == ""
    assert main(["run", str(p), "-o", str(tmp_path / "v")]) == 0
    out, err = capsys.readouterr()
    assert [d["name"] for d in _lines(err)] == ["steady", "forced"]
    assert "wrote" in out and "steady:" in out            # the log (stdout) is unchanged


def test_diverging_stage_says_it_stopped(tmp_path, capsys):
    """A plunge of 1000 root chords diverges in the forced march: its stage line gives the steps
    done before (0 of 3 cycles) and says it stopped, by SolverDivergence."""
    text = _forced(mach=0.9, motion=dict(kind="plunge", amplitude_deg=1000.0), cycles=3)
    assert main(["run", str(_case(tmp_path, text)), "-o", str(tmp_path / "out")]) == 3
    steady, forced = _lines(capsys.readouterr().err.split("error:")[0])
    assert steady["stopped"] is None
    assert forced["name"] == "forced" and forced["total"] == "3" and forced["stopped"] == "SolverDivergence"


def test_flutter_logs_steady_responses_and_points(tmp_path, capsys):
    """`aerotsd flutter` in-process: the steady stage, one line per computed response (its steps
    = the record length the search used, as flutter.h5 keeps it) and the sweep's line; -q: no
    progress (stdout empty, stderr only the case's warnings and the failed point's error)."""
    from aerotsd.flutter.store import read_flutter_h5

    p = _case(tmp_path, FLUTTER)
    main(["flutter", str(p), "-o", str(tmp_path / "q"), "-q"])
    out, err = capsys.readouterr()
    assert out == "" and all(ln.startswith(("warning:", "error:")) for ln in err.splitlines()), err
    main(["flutter", str(p), "-o", str(tmp_path / "v")])
    err = capsys.readouterr().err
    steady, *resp, points = _lines("\n".join(ln for ln in err.splitlines() if not ln.startswith(("warning:", "error:"))))
    assert steady["name"] == "steady" and (steady["done"], steady["total"]) == ("30", "30")
    (pt,) = read_flutter_h5(tmp_path / "v" / "flutter.h5")
    assert len(resp) == len(pt.samples) >= 1
    for r, smp in zip(resp, pt.samples):
        assert r["name"] == f"response M 0.960 V {smp.velocity:.2f} m/s" and r["unit"] == "steps"
        assert int(r["done"]) == int(r["total"]) == smp.n_steps == len(smp.history.t)
        assert r["note"] == f"inner {smp.history.inner[-1]}"
    assert (points["done"], points["total"], points["unit"], points["note"]) == ("1", "1", "Mach points", "M 0.960")


class _TTY(io.StringIO):
    def isatty(self):
        return True


def test_terminal_nests_stages_and_polls_counts():
    """On a terminal an inner stage inside an outer one shares its live display (rich allows one):
    the inner stage, driven by a count that another loop advances, is polled while it runs and
    leaves its summary line; the outer bar ends at 2/2."""
    buf = _TTY()
    p = Progress(stream=buf, poll_s=0.01)
    seen = []
    for item in p.track(["a", "b"], "outer", unit="items"):
        work = []
        with p.stage(f"inner {item}", total=5, unit="steps", count=lambda: len(work),
                     note=lambda: f"at {len(work)}") as st:
            for k in range(5):
                work.append(k)
                time.sleep(0.03)
                seen.append(st.done)
        assert st.done == 5
    text = buf.getvalue()
    assert "inner a: 5/5 steps in" in text and "inner b: 5/5 steps in" in text and "[at 5]" in text
    assert "outer" in text and "2/2" in text
    assert any(0 < d < 5 for d in seen)          # the poller updated the count while the loop ran


def test_quiet_never_calls_the_counts_and_a_failing_count_does_not_stop_work():
    calls = []
    q = Progress(quiet=True, stream=io.StringIO())
    with q.stage("s", total=1, count=lambda: calls.append(1) or 1):
        pass
    assert calls == [] and q.stream.getvalue() == ""
    buf = io.StringIO()
    with Progress(stream=buf).stage("s", total=3, count=lambda: 1 / 0, note=lambda: [][0]) as st:
        st.advance(2)
    assert buf.getvalue().startswith("s: 2/3 steps in ")


def test_library_default_is_silent(tmp_path, capsys):
    """run_case without a Progress (nor a log) reports nothing: the library's default is SILENT."""
    from aerotsd.io.case import load_case
    from aerotsd.run import run_case

    case, base = load_case(_case(tmp_path, FORCED))
    run_case(case, base, tmp_path / "out")
    assert capsys.readouterr() == ("", "")
