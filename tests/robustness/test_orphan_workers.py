"""A flutter sweep's worker processes end with their parent, however it ends (a killed parent of
a plain process pool leaves its workers computing and writing the checkpoints a new run writes)."""

import os
import signal
import subprocess
import sys
import textwrap
import time

import pytest

SCRIPT = """
import os, sys, time
from concurrent.futures import ProcessPoolExecutor
from multiprocessing import get_context


def task(path):
    with open(path, "w") as f:
        f.write(str(os.getpid()))
    time.sleep(120)


if __name__ == "__main__":
    if sys.argv[2] == "watched":
        from aerotsd.flutter.boundary import worker_pool
        pool = worker_pool(1)
    else:
        pool = ProcessPoolExecutor(1, mp_context=get_context("spawn"))
    pool.submit(task, sys.argv[1])
    time.sleep(120)
"""


def _alive(pid: int) -> bool:
    try:
        with open(f"/proc/{pid}/status") as f:
            return not any(line.startswith("State:") and "Z" in line.split()[1] for line in f)
    except FileNotFoundError:
        return False


def _worker_after_parent_killed(tmp_path, kind: str, wait_s: float) -> tuple[int, bool]:
    script = tmp_path / "sweep.py"
    script.write_text(textwrap.dedent(SCRIPT))
    pidfile = tmp_path / f"worker_{kind}.pid"
    parent = subprocess.Popen([sys.executable, str(script), str(pidfile), kind])
    t0 = time.monotonic()
    while not (pidfile.exists() and pidfile.read_text()):
        assert time.monotonic() - t0 < 120, "the worker never started"
        time.sleep(0.2)
    worker = int(pidfile.read_text())
    parent.send_signal(signal.SIGKILL)
    parent.wait()
    t0 = time.monotonic()
    while _alive(worker) and time.monotonic() - t0 < wait_s:
        time.sleep(0.2)
    return worker, _alive(worker)


@pytest.mark.skipif(not os.path.isdir("/proc"), reason="needs /proc")
def test_workers_end_when_the_parent_is_killed(tmp_path):
    """SIGKILL to the parent: the watched worker is gone within 5 s (its watch polls each second);
    a plain pool's worker, the control, is still running after the same 5 s."""
    worker, alive = _worker_after_parent_killed(tmp_path, "watched", 5.0)
    assert not alive, f"worker {worker} outlived its parent"
    worker, alive = _worker_after_parent_killed(tmp_path, "plain", 5.0)
    try:
        assert alive, "the control worker ended by itself: the test cannot tell the watch works"
    finally:
        if _alive(worker):
            os.kill(worker, signal.SIGKILL)
