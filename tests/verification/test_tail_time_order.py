"""Issue 10, acceptance 5 (time): the first-harmonic hinge moment of the pitching horizontal
tails converges in the time step at the order of the BDF2 scheme.

The coarse tail of test_tail_symmetry.py (both blocks) with the all-moving tails pitching about
their pivots (0.5 deg, k = 0.2; examples/tail/pitch_M090.yaml), 3 cycles, the harmonic from the
last. The internal iterations are converged to 1e-8 (up to 200-300 per step: the ghost-plane
coupling converges slowly, a residual drop of about 500 in 40 internal iterations against 8000
for one block), so that the step error is the scheme's: with the 60 iterations of the former test
(never at its 1e-5) the 16-step harmonic was off by 9e-4 per rad, half the 32-to-64 difference.
The issue asks for an observed order >= 1.8 (BDF2 is second order). The hinge moment of the left
tail equals the right one's (the tail is mirror symmetric to round-off, test_tail_symmetry.py).

Measured (per rad, right tail), the internal iterations converged:
- M = 0.5 (no shock), 16 / 32 / 64 steps per cycle: 0.013180-0.045638j, 0.013327-0.044934j,
  0.013333-0.044753j, observed order 1.99.
- M = 0.90 (a mid-chord shock on the tails, moving with them): 16 / 32 / 64 / 128 / 256 steps
  -0.054512-0.110828j, -0.050311-0.113024j, -0.048479-0.113640j, -0.047878-0.113530j,
  -0.047732-0.113523j; observed order 1.29, 1.66 and 2.07 on the successive triples. The shock's
  motion across the grid (the Engquist-Osher switch is not smooth) delays the asymptotic range:
  second order is reached from 64 steps per cycle on. The default 16-64 steps of a forced case are
  therefore converged to about 4 % (16) and 0.5 % (64) in the transonic hinge moment.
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


def pitching_tail(steps_per_cycle: int, mach: float = 0.90, max_inner: int = 200) -> Case:
    d = coarse_tail().model_dump(exclude_none=True)
    run = yaml.safe_load((ROOT / "examples" / "tail" / "pitch_M090.yaml").read_text())["run"]
    d["flow"]["mach"] = mach
    d["run"].update(kind="forced", motion=run["motion"], steps_per_cycle=steps_per_cycle, cycles=3,
                    harmonic_cycles=1, max_inner=max_inner, inner_tol=1e-8)
    return Case.model_validate(d)


def hinge_harmonics(steps, **kw):
    out = []
    for n in steps:
        r = execute(prepare(pitching_tail(n, **kw)))
        assert r.error is None
        out.append(complex(r.forced.harmonics["ht_right/hinge"]))
    return np.array(out)


def observed_order(h):
    e1, e2 = abs(h[0] - h[1]), abs(h[1] - h[2])
    return float(np.log2(e1 / e2))


@pytest.mark.slow   # about 7 minutes
def test_pitching_tail_hinge_moment_second_order_subsonic():
    h = hinge_harmonics((16, 32, 64), mach=0.5, max_inner=300)
    p = observed_order(h)
    print("M = 0.5 hinge moment first harmonic per rad:", h, f"observed order {p:.2f}")
    assert p >= 1.8          # measured 1.99


@pytest.mark.slow   # about 14 minutes
def test_pitching_tail_hinge_moment_second_order_m090():
    h = hinge_harmonics((64, 128, 256), mach=0.90)
    p = observed_order(h)
    print("M = 0.90 hinge moment first harmonic per rad:", h, f"observed order {p:.2f}")
    assert p >= 1.8          # measured 2.07 (1.29 on 16 / 32 / 64 steps, 1.66 on 32 / 64 / 128)
