"""Acceptance 2 (issue 2): 3-D flat plates at M = 0.5 against linear lifting-surface theory, and a
supersonic delta wing against exact conical-flow theory.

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


@pytest.mark.slow      # 45 s; the default suite keeps the 2-D Ackeret checks of the supersonic zone
def test_supersonic_delta_wing_matches_stewart():
    """Delta wing with subsonic leading edges at M = 1.2: exact linear theory (Stewart 1946,
    conical flow) CL_alpha = 2 pi tan(eps) / E(k), k^2 = 1 - (beta tan eps)^2, E the complete
    elliptic integral of the second kind. Apex half-angle tan(eps) = 0.553 (LE sweep 61.1 deg),
    beta tan(eps) = 0.367: 3.068 per rad. The planform needs a tip chord, so the delta is
    cropped at 5 % of the root chord (about -0.5 % of lift with the conical load
    1/sqrt(1 - eta^2) near the tip). This is the sheared grid's hard supersonic case: its xi
    lines are time-like there (tan^2 61 deg = 3.3 > M^2 - 1 = 0.44).

    Observed: 2.985 (-2.7 %) on 24 x 16 cells, 2.995 (-2.4 %) on 36 x 24; tolerance 4 %, the 3-D
    subsonic test's, covering grid, far field and the crop."""
    from scipy.special import ellipe

    mach, taper, tan_eps = 1.2, 0.05, 0.553
    semispan = tan_eps * (1.0 - taper)          # LE from the apex, TE unswept at x = 1
    sweep = float(np.degrees(np.arctan((1.0 - taper) / semispan)))
    case = Case.model_validate(dict(
        name="delta", flow=dict(mach=mach, alpha_deg=ALPHA),
        geometry=dict(section="flat plate", planform=dict(root_chord=1.0, tip_chord=taper, semispan=semispan,
                                                          sweep_le_deg=sweep)),
        grid=dict(n_chord=24, n_span=16, dz0=0.5 / 24, x_upstream=5, x_downstream=10, z_far=10, y_outboard=1.5),
        run=dict(kind="steady", steady=dict(max_iter=6000, tol=1e-6))))
    res = execute(prepare(case))
    assert res.error is None and res.steady.converged
    beta = np.sqrt(mach**2 - 1.0)
    exact = 2.0 * np.pi * tan_eps / ellipe(1.0 - (beta * tan_eps) ** 2)
    cla = res.steady_loads.CL / np.radians(ALPHA)
    assert cla == pytest.approx(exact, rel=0.04)
