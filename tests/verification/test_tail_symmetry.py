"""Issue 10, acceptance 3: symmetry of the horizontal + vertical tail at alpha = beta = 0.

The tail is symmetric about the fin's plane y = 0 (mirrored span faces in the horizontal block,
a vertical block symmetric in z_b = -y). Both transfers keep a symmetric field symmetric to
round-off: TOMS 760 by construction, TOMS 526 through its reflection-averaged matrix
(multiblock/interface.py; with the plain 526 matrix, whose lattice triangulation splits every
cell along the same diagonal, left and right differed by 1.2e-3 of the peak Cp). Bound: 1e-12
of the peak Cp after 1200 iterations (measured 1.9e-15). The fin's interference makes the upper and lower horizontal-tail Cp differ (reported); without the
vertical block the biconvex tails at zero incidence have upper = lower Cp to round-off.
A coarse version of examples/tail/steady_M090.yaml (M = 0.90), marched 100 time steps (the
combined model's steady march converges slowly; symmetry holds at every iterate).
"""

from pathlib import Path

import numpy as np
import yaml

from aerotsd.io.case import Case
from aerotsd.run import execute, prepare

ROOT = Path(__file__).resolve().parents[2]


def coarse_tail(mach=0.9, vertical=True):
    d = yaml.safe_load((ROOT / "examples" / "tail" / "steady_M090.yaml").read_text())
    if not vertical:
        d["blocks"], d["interfaces"] = d["blocks"][:1], []
    for b in d["blocks"]:
        b["grid"].update(n_chord=16, stretch_x=1.25, stretch_y=1.25, stretch_z=1.25)
        for s in b["surfaces"]:
            s["n_span"] = max(2, s["n_span"] // 2)
    d["flow"]["mach"] = mach
    d["run"]["steady"]["max_iter"] = 1200 if vertical else 3000
    if not vertical:
        d["run"]["steady"].update(method="pseudo")      # one block: the pseudo-time iteration converges
    return Case.model_validate(d)


def test_tail_symmetry_and_interference():
    res = execute(prepare(coarse_tail()))
    # symmetry is a property of every iterate: 100 time steps (a residual drop of about 100)
    assert res.error is None and res.steady.rms[-1] < 0.05 * res.steady.rms[0]
    L = res.surface_loads
    left, right, fin = L["ht_left"], L["ht_right"], L["fin"]
    peak = np.abs(right.cp_pos).max()
    # left columns run tip -> root, right root -> tip
    asym = max(np.abs(left.cp_pos[:, ::-1] - right.cp_pos).max(), np.abs(left.cp_neg[:, ::-1] - right.cp_neg).max())
    fin_lr = np.abs(fin.cp_pos - fin.cp_neg).max()
    print(f"left - right horizontal-tail Cp {asym / peak:.2e} of the peak; fin sides {fin_lr / peak:.2e}")
    assert asym <= 1e-12 * peak and fin_lr <= 1e-12 * peak
    interference = np.abs(right.cp_pos - right.cp_neg).max()
    print(f"upper - lower horizontal-tail Cp: max {interference:.4f} (peak |Cp| {peak:.3f})")
    assert interference > 1e-3 * peak          # the fin's interference is seen

    alone = execute(prepare(coarse_tail(vertical=False)))
    assert alone.steady.converged
    r = alone.surface_loads["ht_right"]
    assert np.abs(r.cp_pos - r.cp_neg).max() <= 1e-10 * np.abs(r.cp_pos).max()
