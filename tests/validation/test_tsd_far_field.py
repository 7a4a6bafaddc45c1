"""Acceptance 6 (issue 2): far-field independence of the unsteady loads.

AGARD 445.6 planform (NACA 65A004) pitching about x = 0.5 root chords at M = 0.9, k = 0.5
(k = omega c_r / 2U): doubling every far-field distance (upstream, downstream, normal, outboard)
changes the first-harmonic lift by less than 2 % (the issue's bound; nonreflecting far-field
conditions plus mild stretching). Measured: 0.011 % in magnitude, 0.004 deg in phase
(CL1 = 2.859 + 1.874i per radian).
"""

import numpy as np
import pytest

from aerotsd.io.case import Case
from aerotsd.run import execute, prepare


def _cl1(scale):
    case = Case.model_validate(dict(
        name="ff", flow=dict(mach=0.9), geometry=dict(section="NACA 65A004", planform="agard445"),
        grid=dict(n_chord=20, n_span=12, dz0=0.025, x_upstream=10 * scale, x_downstream=15 * scale,
                  z_far=10 * scale, y_outboard=1.5 * scale),
        run=dict(kind="forced", steady=dict(max_iter=800, tol=1e-5),
                 motion=dict(kind="pitch", axis_x=0.5, amplitude_deg=0.5, reduced_frequency=0.5),
                 steps_per_cycle=48, cycles=3, harmonic_cycles=1, max_inner=4, inner_tol=1e-3)))
    res = execute(prepare(case))
    assert res.error is None
    return res.forced.harmonics["CL"]


@pytest.mark.slow   # 30 s
def test_doubling_far_field_changes_first_harmonic_lift_below_2_percent():
    near, far = _cl1(1.0), _cl1(2.0)
    assert abs(near) > 1.0                       # a real unsteady lift (per radian)
    assert abs(far - near) / abs(far) < 0.02
    assert abs(np.degrees(np.angle(far / near))) < 1.0
