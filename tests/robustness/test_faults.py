"""Runs that survive faults (issue 14): a flutter sweep killed with SIGKILL in the middle of a
response and resumed, a Dask worker killed during a sweep, an output folder that cannot be
written, a full disk, and numerical divergence of forced, aeroelastic and two-block steady runs (one block: tests/unit/test_case_errors.py).

The flutter case is the tiny coarse one of the CLI tests (10 x 5 wing cells, 8 steps per period):
not accurate, but deterministic, which is what these tests need (seconds per Mach point).
"""

from __future__ import annotations

import errno
import math
import os
import re
import signal
import subprocess
import sys
import textwrap
import threading
import time
from pathlib import Path

import h5py
import numpy as np
import pytest

from aerotsd.cli import main
from aerotsd.flutter.boundary import read_boundary_csv
from aerotsd.flutter.store import checkpoint_path, read_flutter_h5

TINY = """
name: tiny
geometry: {planform: agard445, section: NACA 65A004}
grid: {n_chord: 10, n_span: 5, dz0: 0.06, x_upstream: 4, x_downstream: 5, z_far: 4, y_outboard: 1.0}
steady: {max_iter: 200}
output: {plots: false}
flutter: {points: experiment, experiment: 'data:agard445/flutter_experiment.csv', b_s: 0.27935, omega_alpha: 239.3, mach: MACH, steps_per_period: 8, periods: 2, max_inner: 2,
          growth: 1.3, max_samples: 5}
"""
ENV = dict(os.environ, NUMBA_NUM_THREADS="1", OMP_NUM_THREADS="1", OPENBLAS_NUM_THREADS="1")
_COMPUTED = re.compile(r"V\s+([\d.]+) m/s: critical mode")


def _case(tmp_path, mach="[0.96]"):
    p = tmp_path / "case.yaml"
    p.write_text(textwrap.dedent(TINY).replace("MACH", mach))
    return p


def _same_points(a, b):
    """Flutter points equal to the last bit (NaN = NaN), with the same responses."""
    assert [p.mach for p in a] == [p.mach for p in b]
    for p, q in zip(a, b):
        assert p.status == q.status
        for k in ("flutter_speed_m_s", "flutter_frequency_hz", "fsi", "freq_ratio"):
            x, y = getattr(p, k), getattr(q, k)
            assert x == y or (math.isnan(x) and math.isnan(y)), (p.mach, k, x, y)
        assert [s.velocity for s in p.samples] == [s.velocity for s in q.samples]
        for s, t in zip(p.samples, q.samples):
            if s.history is not None:
                assert np.array_equal(s.history.arrays()["q"], t.history.arrays()["q"])


def _n_saved(ck: Path) -> tuple[int, bool]:
    try:
        with h5py.File(ck, "r") as f:
            return sum(1 for k in f if k.startswith("sample_")), bool(f.attrs.get("finished", False))
    except (OSError, KeyError):
        return 0, False


# ---- kill and resume ----------------------------------------------------------------------------

@pytest.fixture(scope="module")
def uninterrupted(tmp_path_factory):
    """The tiny sweep at M = 0.96 run without interruption: (folder, log, points). Every run of
    these tests is a process with the same thread settings (ENV): bit-identity across runs holds
    for one thread count (BLAS and the structural integrator round differently with others)."""
    d = tmp_path_factory.mktemp("full")
    r = _cli(["flutter", str(_case(d)), "-o", str(d / "full")])
    assert r.returncode in (0, 3), r.stderr
    return d / "full", r.stdout, read_flutter_h5(d / "full" / "flutter.h5")


def _cli(args):
    return subprocess.run([sys.executable, "-m", "aerotsd.cli", *args], env=ENV, capture_output=True, text=True,
                          timeout=900)


def test_sigkill_mid_response_then_resume_is_bit_identical(tmp_path, capsys, uninterrupted):
    """The sweep process is killed (SIGKILL: no clean-up, no Python handler) while it computes
    its third response; ``--resume`` replays the two saved responses, computes only the rest, and
    gives the uninterrupted run's boundary and flutter.h5 to the last bit."""
    case = _case(tmp_path)
    full_dir, full_log, full = uninterrupted
    assert len(full[0].samples) >= 3, full_log          # else there is no response to interrupt

    out = tmp_path / "killed"
    ck = checkpoint_path(out, 0.96)
    proc = subprocess.Popen([sys.executable, "-m", "aerotsd.cli", "flutter", str(case), "-o", str(out), "-q"],
                            env=ENV, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    t_end = time.monotonic() + 300
    try:
        while _n_saved(ck)[0] < 2:
            assert proc.poll() is None, "the run ended before two responses were saved"
            assert time.monotonic() < t_end
            time.sleep(0.02)
        os.kill(proc.pid, signal.SIGKILL)           # the third response has started
    finally:
        proc.wait(timeout=60)
    assert proc.returncode == -signal.SIGKILL
    saved, finished = _n_saved(ck)
    assert not finished and 2 <= saved < len(full[0].samples)
    assert not (out / "flutter.h5").exists()
    with h5py.File(ck, "r") as f:
        saved_v = sorted(float(f[k].attrs["velocity"]) for k in f if k.startswith("sample_"))

    r = _cli(["flutter", str(case), "-o", str(out), "--resume"])
    assert r.returncode in (0, 3), r.stderr
    log = r.stdout
    assert log.count("(saved response)") == saved, log
    computed = [float(v) for v in _COMPUTED.findall(log)]
    assert not any(abs(v - s) < 0.006 for v in computed for s in saved_v), (computed, saved_v)  # none redone
    assert len(computed) == len(_COMPUTED.findall(full_log)) - saved
    _same_points(read_flutter_h5(out / "flutter.h5"), full)
    assert read_boundary_csv(out / "flutter_boundary.csv")[0]["fsi"] == read_boundary_csv(
        full_dir / "flutter_boundary.csv")[0]["fsi"] or math.isnan(full[0].fsi)


# ---- a Dask worker lost --------------------------------------------------------------------------

@pytest.mark.slow      # about 90 s on 2 cores (cluster start, two sweeps)
def test_dask_worker_killed_during_sweep(tmp_path, capsys):
    """Two Mach points as tasks on two worker processes; one worker is killed (SIGKILL) while it
    computes: the scheduler reruns its task on a new worker, every Mach point appears exactly once
    in flutter_boundary.csv and flutter.h5, equal to an uninterrupted run with the workers' thread
    settings (a process with ENV) to the last bit."""
    distributed = pytest.importorskip("distributed")
    case = _case(tmp_path, "[0.96, 0.901]")
    r = _cli(["flutter", str(case), "-o", str(tmp_path / "local"), "-q"])   # the thread settings of the workers
    assert r.returncode in (0, 3), r.stderr
    local = read_flutter_h5(tmp_path / "local" / "flutter.h5")
    out = tmp_path / "dask"
    killed = []
    with distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None,
                                  env={k: ENV[k] for k in ("NUMBA_NUM_THREADS", "OMP_NUM_THREADS",
                                                             "OPENBLAS_NUM_THREADS")}) as cl:
        with distributed.Client(cl) as client:
            pids = list(client.run(os.getpid).values())

            def killer():
                # as soon as a worker has saved its first response, kill one worker
                t_end = time.monotonic() + 300
                while time.monotonic() < t_end:
                    if any(_n_saved(checkpoint_path(out, m))[0] >= 1 for m in (0.96, 0.901)):
                        os.kill(pids[0], signal.SIGKILL)
                        killed.append(pids[0])
                        return
                    time.sleep(0.02)

            th = threading.Thread(target=killer)
            th.start()
            rc = main(["flutter", str(case), "-o", str(out), "-q", "--scheduler", cl.scheduler_address])
            th.join()
    assert killed, "no worker was killed"
    err = capsys.readouterr().err
    assert "worker failed" not in err, err
    rows = read_boundary_csv(out / "flutter_boundary.csv")
    assert sorted(r["mach"] for r in rows) == [0.901, 0.96]          # each point exactly once
    with h5py.File(out / "flutter.h5", "r") as f:
        assert sorted(k for k in f if k.startswith("M")) == ["M0.901", "M0.960"]
    _same_points(read_flutter_h5(out / "flutter.h5"), local)
    assert rc in (0, 3)


# ---- output that cannot be written ------------------------------------------------------------

RUN = """
name: t
flow: {mach: 0.5, alpha_deg: 1.0}
geometry: {planform: {root_chord: 1.0, tip_chord: 0.5, semispan: 2.0}, section: NACA 0012}
grid: {n_chord: 8, n_span: 4, dz0: 0.05, z_far: 4.0}
run: {steady: {max_iter: 30}}
output: {plots: false}
"""


def _run_case(tmp_path):
    p = tmp_path / "run.yaml"
    p.write_text(textwrap.dedent(RUN))
    return p


@pytest.mark.parametrize("command", ["run", "flutter"])
def test_unwritable_output_folder_stops_before_any_work(tmp_path, capsys, monkeypatch, command):
    """-o names a path below a regular file (cannot be a folder, even for root): exit 4 with the
    folder and the reason, before any computation (the set-up is never reached)."""
    import aerotsd.run as R

    (tmp_path / "afile").write_text("x")
    monkeypatch.setattr(R, "prepare", lambda *a, **k: pytest.fail("work started"))
    case = _run_case(tmp_path) if command == "run" else _case(tmp_path)
    rc = main([command, str(case), "-o", str(tmp_path / "afile" / "out"), "-q"])
    err = capsys.readouterr().err
    assert rc == 4 and "output folder" in err and "cannot be written" in err and "Traceback" not in err, err


def test_full_disk_found_before_work(tmp_path, capsys, monkeypatch):
    """A disk with less free space than the results need: a clear error before any work."""
    import shutil

    import aerotsd.run as R

    monkeypatch.setattr(shutil, "disk_usage", lambda p: shutil._ntuple_diskusage(10**9, 10**9 - 1000, 1000))
    monkeypatch.setattr(R, "prepare", lambda *a, **k: pytest.fail("work started"))
    rc = main(["run", str(_run_case(tmp_path)), "-o", str(tmp_path / "out"), "-q", "--vtk"])
    err = capsys.readouterr().err
    assert rc == 4 and "MiB free" in err and "Traceback" not in err, err


def test_disk_fills_while_writing_results(tmp_path, capsys, monkeypatch):
    """The disk fills while results.h5 is written (ENOSPC from the writer): exit 4, 'disk full'."""
    import aerotsd.io.results as IO

    def full(res, path):
        Path(path).write_bytes(b"\0" * 10)
        raise OSError(errno.ENOSPC, os.strerror(errno.ENOSPC), str(path))

    monkeypatch.setattr(IO, "write_results", full)
    rc = main(["run", str(_run_case(tmp_path)), "-o", str(tmp_path / "out"), "-q"])
    err = capsys.readouterr().err
    assert rc == 4 and "disk full" in err and "No space left" in err and "Traceback" not in err, err


# the sweep of test_disk_fills_during_sweep_keeps_checkpoints_and_resumes, in a process of its own
# (argv: the flutter command line): the third checkpoint write finds the disk full
FILLING = """
import errno, os, sys
from pathlib import Path

import aerotsd.flutter.boundary as B
from aerotsd.cli import main
from aerotsd.flutter.store import save_checkpoint

calls = []


def filling(path, stamp, samples, point=None, analysis="", spare=()):
    calls.append(len(samples))
    if len(calls) > 2:
        Path(str(path) + ".part").write_bytes(b"\\0" * 10)        # a partial write, as a full disk leaves
        raise OSError(errno.ENOSPC, os.strerror(errno.ENOSPC), str(path) + ".part")
    return save_checkpoint(path, stamp, samples, point, analysis, spare)


B.save_checkpoint = filling
sys.exit(main(sys.argv[1:]))
"""


def test_disk_fills_during_sweep_keeps_checkpoints_and_resumes(tmp_path, uninterrupted):
    """The disk fills at the third checkpoint write of a sweep: exit 4 naming the checkpoints, the
    two responses saved before are intact, and after space is freed --resume finishes the sweep
    with the uninterrupted answer to the last bit. Both sweeps run as processes with the thread
    settings of the uninterrupted one (ENV): in the test process, at `make test`'s default
    thread counts, the resumed flutter speed differed from it by 6e-12 relative (most likely
    BLAS threads: the same run at one numba thread still differed, with OMP_NUM_THREADS and
    OPENBLAS_NUM_THREADS at 1 as well it did not)."""
    case = _case(tmp_path)
    full = uninterrupted[2]
    out = tmp_path / "out"
    r = subprocess.run([sys.executable, "-c", FILLING, "flutter", str(case), "-o", str(out), "-q"], env=ENV,
                       capture_output=True, text=True, timeout=900)
    err = r.stderr
    assert r.returncode == 4 and "disk full" in err and "--resume" in err and "checkpoints" in err, err
    assert "Traceback" not in err, err
    assert _n_saved(checkpoint_path(out, 0.96)) == (2, False)
    r = _cli(["flutter", str(case), "-o", str(out), "-q", "--resume"])          # space freed
    assert r.returncode in (0, 3), r.stderr
    _same_points(read_flutter_h5(out / "flutter.h5"), full)


# ---- numerical faults ---------------------------------------------------------------------------

def _where(msg: str):
    m = re.search(r"block '(\w+)' at time step (-?\d+), internal iteration (-?\d+), grid index \(i, j, k\) = "
                  r"\((\d+), (\d+), (\d+)\)", msg)
    assert m, msg
    return m.group(1), int(m.group(2)), tuple(int(m.group(i)) for i in (4, 5, 6))


def test_forced_run_divergence_reports_where_and_keeps_history(tmp_path, capsys):
    """A wing plunging 1000 root chords at k = 1 (far outside small disturbance: the nonlinear
    flux blows up within a few steps) diverges in the forced march: exit 3, block, step and grid
    index in the message, and results.h5 keeps the steady solution and the forced history up to
    the failure (status diverged)."""
    from aerotsd.io.results import read_results

    p = tmp_path / "forced.yaml"
    p.write_text(textwrap.dedent(RUN).replace("run: {steady: {max_iter: 30}}", textwrap.dedent("""\
        run:
          kind: forced
          steady: {max_iter: 30}
          motion: {kind: plunge, amplitude_deg: 1000.0, reduced_frequency: 1.0}
          steps_per_cycle: 8
          cycles: 3
          max_inner: 2""")).replace("mach: 0.5", "mach: 0.9"))
    rc = main(["run", str(p), "-o", str(tmp_path / "out"), "-q"])
    err = capsys.readouterr().err
    assert rc == 3, err
    block, step, idx = _where(err)
    r = read_results(tmp_path / "out" / "results.h5")
    assert r["attrs"]["status"] == "diverged"
    assert block == "wing" and step >= 1
    n = r["grid/xi"].size, r["grid/y"].size, r["grid/z"].size
    assert all(0 <= i < m for i, m in zip(idx, n))
    assert r["steady/rms"].size == 30 and r["forced/t"].size == step - 1   # every step before the failure


def test_aeroelastic_divergence_reports_where_and_keeps_history():
    """A coupled response at a speed far above flutter (10 times the tiny case's) diverges: the
    flow solver stops with block, step and grid index; the response keeps every step before."""
    from aerotsd.aeroelastic.coupling import AeroelasticHistory
    from aerotsd.flutter.boundary import load_structure, response_settings
    from aerotsd.flutter.search import FlutterProblem
    from aerotsd.io.flutter_case import load_flutter_case
    from aerotsd.tsd.solver import SolverDivergence

    import tempfile

    with tempfile.TemporaryDirectory() as tmp:
        case, base = load_flutter_case(_case(Path(tmp)))
    pt = case.resolved_points()[0]
    prob = FlutterProblem.from_case(case.steady_case(pt.mach), load_structure(case.structure, base), base_dir=base,
                                    density=pt.density, settings=response_settings(case.flutter, pt.mach))
    h = AeroelasticHistory()
    with pytest.raises(SolverDivergence) as e:
        prob.response(10.0 * pt.velocity_guess, history=h)
    block, step, idx = _where(str(e.value))
    assert block == "wing" and len(h.q) >= 1 and len(h.q) == step - 1
    assert all(0 <= i < m for i, m in zip(idx, prob.grid.shape))
    assert np.all(np.isfinite(np.array(h.q)))


# the coarse two-block tail (17,744 nodes, about 2 s a run)
TAIL = (Path(__file__).resolve().parents[1] / "data" / "coarse_tail.yaml").read_text() + """\
run:
  kind: steady
  steady: {max_iter: 400, s_max: 1.0e5, restarts: 0}
output: {plots: false}
"""


def test_multiblock_steady_divergence_reports_block_and_keeps_every_block(tmp_path, capsys):
    """The two-block tail at M = 0.95 with a largest pseudo step of 1e5 (the default with
    interfaces is 10) and no restarts diverges (residual 1e6 times its first): exit 3, the message
    names the block, the iteration and a grid index inside that block's grid, and results.h5 keeps
    every block's grid and potential and the residual history of every iteration up to the
    failure (status diverged)."""
    from aerotsd.io.results import read_results

    p = tmp_path / "tail.yaml"
    p.write_text(textwrap.dedent(TAIL))
    rc = main(["run", str(p), "-o", str(tmp_path / "out"), "-q"])
    err = capsys.readouterr().err
    assert rc == 3 and "Traceback" not in err, err
    block, step, idx = _where(err)
    it = int(re.search(r"internal iteration (\d+)", err).group(1))
    assert block in ("horizontal", "vertical") and step == 0 and it >= 1       # pseudo time: no time step
    r = read_results(tmp_path / "out" / "results.h5")
    assert r["attrs"]["status"] == "diverged" and f"block '{block}'" in r["attrs"]["error"]
    shape = r[f"blocks/{block}/solution/phi"].shape
    assert all(0 <= i < m for i, m in zip(idx, shape)), (idx, shape)
    for b in ("horizontal", "vertical"):
        assert r[f"blocks/{b}/solution/phi"].shape == tuple(r[f"blocks/{b}/grid/{a}"].size for a in ("xi", "y", "z"))
    rms = np.asarray(r["steady/rms"])
    assert rms.size == it + 1 and np.all(np.isfinite(rms[:-1]))          # every iteration, the failing one last
    assert rms[-1] > 1e6 * rms[0] and "lower steady.s_max" in err
