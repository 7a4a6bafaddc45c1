"""Bad input stops before any work with an error naming the field (issue 2, 'Bad input')."""

import textwrap

import numpy as np
import pytest

from aerotsd.cli import main

GOOD = """
name: t
flow: {mach: 0.5}
geometry: {planform: {root_chord: 1.0, tip_chord: 0.5, semispan: 2.0}, section: NACA 0012}
grid: {n_chord: 8, n_span: 4}
"""


def _run(tmp_path, text, capsys):
    p = tmp_path / "case.yaml"
    p.write_text(textwrap.dedent(text))
    rc = main(["run", str(p), "-o", str(tmp_path / "out"), "-q"])
    return rc, capsys.readouterr().err


@pytest.mark.parametrize("patch, field", [
    ("flow: {mach: 0.5, bogus: 1}", "flow.bogus"),                                   # unknown key
    ("flow: {mach: 0.0}", "flow.mach"),                                              # Mach <= 0
    ("flow: {mach: -0.3}", "flow.mach"),
    ("grid: {n_chord: 2, n_span: 4}", "grid.n_chord"),                               # too small for the stencil
    ("geometry: {planform: {root_chord: -1.0, tip_chord: 0.5, semispan: 2.0}}", "root_chord"),  # negative chord
    ("geometry: {planform: {root_chord: 1.0, tip_chord: 0.5, semispan: 2.0}, section: NACA 9z12}", "geometry.section"),
    ("geometry: {planform: {y: [0, 1, 0.5], x_le: [0, 0, 0], chord: [1, 1, 1]}}", "y"),  # crosses itself
])
def test_bad_case_names_field(tmp_path, capsys, patch, field):
    key = patch.split(":")[0]
    lines = [ln for ln in GOOD.strip().splitlines() if not ln.startswith(key + ":")]
    rc, err = _run(tmp_path, "\n".join(lines + [patch]), capsys)
    assert rc == 2
    assert field in err, err
    assert "Traceback" not in err
    assert not (tmp_path / "out").exists()  # stopped before any work


def test_missing_file(tmp_path, capsys):
    rc = main(["run", str(tmp_path / "nope.yaml")])
    assert rc == 2 and "not found" in capsys.readouterr().err


DIVERGING = """
name: div
flow: {mach: 0.1, alpha_deg: 0.5}
geometry: {planform: {root_chord: 1.0, tip_chord: 1.0, semispan: 1.0}, section: flat plate, quasi_2d: true}
grid: {n_chord: 40, n_span: 1, dz0: 0.0125, x_upstream: 20, x_downstream: 20, z_far: 20,
       cluster_le: 0.3, cluster_te: 0.3, stretch_x: 1.12, stretch_z: 1.12}
run:
  kind: steady
  steady: {max_iter: 400, s_max: 400, restarts: 0}
"""


def test_diverging_run_reports_where_and_keeps_results(tmp_path, capsys):
    """A pseudo time step far too large for M = 0.1 (the default would be 10), no restarts, makes
    the AF iteration diverge: the run stops with the step,
    iteration, block and grid index and a hint, and results.h5 keeps the residual history."""
    from aerotsd.io.results import read_results

    rc, err = _run(tmp_path, DIVERGING, capsys)
    assert rc == 3
    for word in ("block 'wing'", "internal iteration", "grid index (i, j, k)", "Hint"):
        assert word in err
    assert "Traceback" not in err
    r = read_results(tmp_path / "out" / "results.h5")
    assert r["attrs"]["status"] == "diverged" and "diverged" in r["attrs"]["error"]
    assert r["steady/rms"].size > 10           # the history up to the failure


def test_pseudo_step_restarts_recover_the_steady_solution(tmp_path, capsys):
    """The same too-large pseudo step with the default restarts: each blow-up (residual 1000 times
    its lowest) goes back to the lowest-residual state with s_max halved; three halvings (400 to
    50) converge, to the lift of a run started with s_max = 50 (both converged to a 1e-5 residual
    drop: CL to 1e-4 relative)."""
    import json

    from aerotsd.io.results import read_results

    runs = {}
    for tag, steady in (("restarted", "max_iter: 1000, s_max: 400"), ("direct", "max_iter: 1000, s_max: 50")):
        text = DIVERGING.replace("max_iter: 400, s_max: 400, restarts: 0", steady)
        p = tmp_path / f"{tag}.yaml"
        p.write_text(textwrap.dedent(text))
        assert main(["run", str(p), "-o", str(tmp_path / tag), "-q"]) == 0
        runs[tag] = read_results(tmp_path / tag / "results.h5")
    stats = json.loads(runs["restarted"]["attrs"]["run_stats"])
    assert stats["steady_restarts"] == 3
    assert json.loads(runs["direct"]["attrs"]["run_stats"])["steady_restarts"] == 0
    cl = {k: float(np.asarray(r["steady/cl"]).sum()) for k, r in runs.items()}
    assert abs(cl["restarted"] - cl["direct"]) < 1e-4 * abs(cl["direct"])
