"""Acceptance 2 (issue 2): 3-D flat plates at M = 0.5 against linear lifting-surface theory.

Reference lift slopes (per radian, on the planform area): 4.63 for a rectangular wing of full-span
aspect ratio 6 and 3.08 for the AGARD 445.6 planform, both vortex-lattice values extrapolated in
panel density (issue 2; the Helmbold-DATCOM formula over-predicts the rectangular wing by ~7 %).
Tolerance 4 %: the issue's, covering the grid (24 chordwise x 16 spanwise cells) and far-field
(10 chords) truncation of a thin-surface TSD model against an inviscid lifting-surface method.
Measured: 4.720 (+1.95 %, rectangular), 3.108 (+0.90 %, AGARD).
"""

import numpy as np
import pytest

from aerotsd.io.case import Case
from aerotsd.run import execute, prepare

ALPHA = 0.5


def _lift_slope(planform):
    case = Case.model_validate(dict(
        name="cla", flow=dict(mach=0.5, alpha_deg=ALPHA),
        geometry=dict(section="flat plate", planform=planform),
        grid=dict(n_chord=24, n_span=16, dz0=0.5 / 24, x_upstream=10, x_downstream=10, z_far=10,
                  y_outboard=1.5, cluster_le=0.3, cluster_te=0.3, stretch_x=1.12, stretch_y=1.12, stretch_z=1.12),
        run=dict(kind="steady", steady=dict(max_iter=1500, tol=2e-5))))
    res = execute(prepare(case))
    assert res.error is None and res.steady.converged
    return res.steady_loads.CL / np.radians(ALPHA)


@pytest.mark.parametrize("planform, reference", [
    (dict(root_chord=1.0, tip_chord=1.0, semispan=3.0), 4.63),   # rectangular, full-span AR 6
    ("agard445", 3.08),
])
def test_flat_plate_lift_slope(planform, reference):
    cla = _lift_slope(planform)
    assert cla == pytest.approx(reference, rel=0.04)
