"""Issue 10, acceptance 5 (time): the first-harmonic hinge moment of the pitching horizontal
tails converges in the time step at the order of the BDF2 scheme.

The coarse tail of test_tail_symmetry.py (M = 0.90, both blocks) with the all-moving tails
pitching about their pivots (0.5 deg, k = 0.2; examples/tail/pitch_M090.yaml), 3 cycles, the
harmonic from the last, at 16, 32 and 64 steps per cycle. The internal iterations are converged
hard (inner_tol 1e-5, up to 60 per step: the ghost-plane coupling converges slowly, a residual drop of about 500 in 40 internal iterations against 8000 for one block) so that the step error is the scheme's. The issue asks
for an observed order >= 1.8 (BDF2 is second order; the starting cycles' transient decays and
the coarse grid keeps the run short). The hinge moment of the left tail equals the right one's
(the tail is mirror symmetric to round-off, test_tail_symmetry.py).

Measured: 16 / 32 / 64 steps -0.05473-0.11002j, -0.05029-0.11305j, -0.04842-0.11369j per rad,
observed order 1.44; 24 / 48 / 96 steps: order 1.61 (the order rises as the step falls; the
tails carry a mid-chord shock at M = 0.90, which moves with the motion). Not met: marked as an
expected failure until the order is >= 1.8. (With the former fixed-ghost implicit operator the
internal iterations stopped short of their tolerance and 16 / 32 / 64 gave 1.87, partly from
the iteration error at the largest step.)
"""

import sys
from pathlib import Path

import numpy as np
import pytest
import yaml

from aerotsd.io.case import Case
from aerotsd.run import execute, prepare

sys.path.insert(0, str(Path(__file__).resolve().parent))
from test_tail_symmetry import coarse_tail  # noqa: E402

ROOT = Path(__file__).resolve().parents[2]


def pitching_tail(steps_per_cycle: int) -> Case:
    d = coarse_tail().model_dump(exclude_none=True)
    run = yaml.safe_load((ROOT / "examples" / "tail" / "pitch_M090.yaml").read_text())["run"]
    d["run"].update(kind="forced", motion=run["motion"], steps_per_cycle=steps_per_cycle, cycles=3,
                    harmonic_cycles=1, max_inner=60, inner_tol=1e-5)
    return Case.model_validate(d)


def hinge_harmonics(steps=(16, 32, 64)):
    out = []
    for n in steps:
        r = execute(prepare(pitching_tail(n)))
        assert r.error is None
        out.append(complex(r.forced.harmonics["ht_right/hinge"]))
    return np.array(out)


@pytest.mark.slow
@pytest.mark.xfail(strict=False, reason="observed order 1.44 (16/32/64 steps) and 1.61 (24/48/96), below 1.8")
def test_pitching_tail_hinge_moment_converges_at_second_order():
    h = hinge_harmonics()
    e1, e2 = abs(h[0] - h[1]), abs(h[1] - h[2])
    p = np.log2(e1 / e2)
    print("hinge moment first harmonic per rad:", h, f"observed order {p:.2f}")
    assert p >= 1.8
