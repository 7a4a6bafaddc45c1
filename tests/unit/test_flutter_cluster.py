"""Flutter sweeps on a Dask cluster (``aerotsd flutter --scheduler``): a local two-process cluster
gives the in-process answer, and an unreachable scheduler is a clear error."""

import math
import textwrap

import pytest

from aerotsd.cli import main
from aerotsd.flutter.boundary import read_boundary_csv

distributed = pytest.importorskip("distributed")

CASE = """
name: tiny
geometry: {planform: agard445, section: NACA 65A004}
grid: {n_chord: 10, n_span: 5, dz0: 0.06, x_upstream: 4, x_downstream: 5, z_far: 4, y_outboard: 1.0}
steady: {max_iter: 200}
output: {plots: false}
flutter: {points: experiment, experiment: 'data:agard445/flutter_experiment.csv', b_s: 0.27935, omega_alpha: 239.3, mach: [0.96, 0.901], steps_per_period: 8, periods: 2, max_inner: 2,
          growth: 1.3, max_samples: 5}
"""


def _case(tmp_path):
    p = tmp_path / "case.yaml"
    p.write_text(textwrap.dedent(CASE))
    return p


@pytest.mark.slow      # 118 s (a local Dask cluster): the default run keeps under 15 minutes
def test_cluster_run_matches_the_local_run(tmp_path, capsys):
    # the same two points as tasks on two worker processes: the same flutter points to the last
    # bit (the computation is deterministic and does not depend on the process it runs in), and
    # the workers leave their checkpoints in the (here local, shared) output folder
    case = _case(tmp_path)
    rc_local = main(["flutter", str(case), "-o", str(tmp_path / "local"), "-q"])
    with distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None) as cl:
        rc = main(["flutter", str(case), "-o", str(tmp_path / "dask"), "-q", "--scheduler", cl.scheduler_address])
    assert rc == rc_local
    local = read_boundary_csv(tmp_path / "local" / "flutter_boundary.csv")
    dask = read_boundary_csv(tmp_path / "dask" / "flutter_boundary.csv")
    assert [r["mach"] for r in dask] == [r["mach"] for r in local] == [0.901, 0.96]
    for a, b in zip(local, dask):
        assert a["status"] == b["status"]
        for k in ("flutter_speed_m_s", "flutter_frequency_hz", "fsi", "freq_ratio"):
            assert a[k] == b[k] or (math.isnan(a[k]) and math.isnan(b[k])), (a["mach"], k)
    assert sorted(p.name for p in (tmp_path / "dask" / "checkpoints").iterdir()) == ["M0.901.h5", "M0.960.h5"]


def test_unreachable_scheduler_is_a_clear_error(tmp_path, capsys):
    rc = main(["flutter", str(_case(tmp_path)), "-o", str(tmp_path / "out"), "-q", "--scheduler",
               "tcp://127.0.0.1:9"])
    err = capsys.readouterr().err
    assert rc == 2 and "--scheduler" in err and "cannot connect" in err and "Traceback" not in err, err
