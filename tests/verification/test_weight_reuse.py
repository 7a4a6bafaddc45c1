"""The 760 ghost plane with reused weights (``interfaces[].weight_reuse``) against the method as
published at every exchange, on the coarse tail of test_tail_symmetry.py at M = 0.90.

Akima's derivative estimates are weighted means of primary estimates (linear in the donor
values) with weights 1/(VOLF DISF) from the data; reusing the weights for a number of exchanges
makes those exchanges linear and about five times cheaper. The bounds:

* steady: the converged states have the same ghost planes (the weights are the final data's), so
  the loads agree to the iteration's convergence level: Cp within 1e-5 of the peak suction (the
  steady run converges to a 1e-5 drop of the residual; measured 2.5e-7 to 3.7e-7) and in the
  same number of iterations;
* forced pitch of the all-moving tails (examples/tail/pitch_M090.yaml), the weights recomputed at
  the first exchange of every time step and reused in its internal iterations: the hinge
  moment's first harmonic within 1e-3 relative (measured 2.4e-4 at 32 steps per cycle and 8
  internal iterations), against a change of 1.8 % from 32 to 64 steps per cycle
  (test_tail_time_order.py): far below the time discretisation error.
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


def _case(reuse: int, forced: bool = False) -> Case:
    d = coarse_tail().model_dump(exclude_none=True)
    for itf in d["interfaces"]:
        itf["weight_reuse"] = reuse
    if forced:
        run = yaml.safe_load((ROOT / "examples" / "tail" / "pitch_M090.yaml").read_text())["run"]
        d["run"].update(kind="forced", motion=run["motion"], steps_per_cycle=16, cycles=2, harmonic_cycles=1,
                        max_inner=8)
    return Case.model_validate(d)


def test_steady_tail_with_reused_weights_is_the_same_solution():
    a, b = (execute(prepare(_case(n))) for n in (1, 12))
    assert a.steady.converged and b.steady.converged
    assert abs(len(a.steady.rms) - len(b.steady.rms)) <= 2
    for name, s in a.surface_loads.items():
        m = b.surface_loads[name]
        cs, cm = (np.concatenate([x.cp_pos, x.cp_neg]) for x in (s, m))
        peak = max(np.abs(np.concatenate([v.cp_pos, v.cp_neg])).max() for v in a.surface_loads.values())
        print(name, f"max |dCp| {np.abs(cm - cs).max() / peak:.2e} of the peak")
        assert np.abs(cm - cs).max() <= 1e-5 * peak


@pytest.mark.parametrize("reuse", [12])
def test_pitching_tail_with_reused_weights_keeps_the_hinge_moment(reuse):
    a, b = (execute(prepare(_case(n, forced=True))) for n in (1, reuse))
    assert a.error is None and b.error is None
    for key in ("ht_right/hinge", "CL"):
        ha, hb = complex(a.forced.harmonics[key]), complex(b.forced.harmonics[key])
        print(key, ha, hb, f"relative change {abs(hb - ha) / abs(ha):.2e}")
        assert abs(hb - ha) <= 1e-3 * abs(ha)
