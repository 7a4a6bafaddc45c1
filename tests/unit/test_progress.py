"""Progress reporting (:mod:`aerotsd.progress`): one line per stage in a log, nothing when quiet,
a live bar on a terminal."""

import io

from aerotsd.progress import SILENT, Progress


class _TTY(io.StringIO):
    def isatty(self):
        return True


def test_log_gets_one_line_per_stage():
    out = io.StringIO()
    p = Progress(stream=out)
    assert not p.interactive                     # a StringIO is not a terminal
    with p.stage("steady", total=200, unit="iterations") as st:
        for _ in range(200):
            st.advance(note="rms 1.0e-05")
    got = list(p.track([0.5, 0.9], "flutter points", unit="Mach points", note=lambda m: f"M {m}"))
    lines = out.getvalue().splitlines()
    assert got == [0.5, 0.9] and len(lines) == 2
    assert lines[0].startswith("steady: 200/200 iterations in ") and lines[0].endswith("[rms 1.0e-05]")
    assert lines[1].startswith("flutter points: 2/2 Mach points in ") and lines[1].endswith("[M 0.9]")


def test_quiet_prints_nothing():
    out = io.StringIO()
    for p in (Progress(quiet=True, stream=out), SILENT):
        with p.stage("steady", total=3) as st:
            st.advance(3)
        assert list(p.track("ab", "x")) == ["a", "b"]
    assert out.getvalue() == ""


def test_terminal_gets_a_bar():
    out = _TTY()
    p = Progress(stream=out)
    assert p.interactive
    with p.stage("forced", total=4, unit="cycles") as st:
        for _ in range(4):
            st.advance()
    text = out.getvalue()
    assert "forced" in text and "4/4" in text
