"""Issue 10, acceptance 4: the tail's interference against an independent linear method.

The thin-plate tail (every section a flat plate) of examples/tail/steady_M090.yaml at M = 0.5,
by the TSD in its two blocks and by the non-planar steady doublet lattice
(`aerotsd.linear.nonplanar`, examples/tail_lattice/tail_panels.yaml: the same geometry, the
vertical plate from the interface plane z = 0.15 to the fin root, as the TSD has it):

- the fin's side-force slope in sideslip, CY_beta = F_y / (q S_fin beta), with the horizontal
  block and without it (the vertical block alone, far field below its foot): the end-plate effect;
- the horizontal tails' rolling moment due to sideslip, Cl_beta = M_x / (q S_ht b_ht beta) about
  the x axis through the origin (the fin's sidewash on the tails);
- their lift slope CL_alpha = F_z / (q S_ht alpha).

The issue's band is 5 %. Both methods converge at first order in their cell or box size (the
lattice's edges and junctions, the TSD's fin foot and tips), so both enter as the Richardson
limits of their default, twice and four times refined counts: the lattice's boxes
(tests/validation/test_nonplanar_tail.py, observed order 0.95-1.0), the TSD's cells (n_chord and
every surface's n_span times r, the wall spacing dz0 over r, the stretching ratios kept), at
alpha or beta = 1 deg (linear at M = 0.5).

Measured, TSD limit against lattice limit (TSD default grid in brackets): CY_beta_fin -2.348 vs
-2.335 (+0.6 %; default +3.9 %), CY_beta_fin_isolated -2.277 vs -2.262 (+0.7 %; +4.2 %),
CL_alpha_ht 3.322 vs 3.308 (+0.4 %; +2.3 %), end-plate ratio 1.031 vs 1.032 (-0.1 %), Cl_beta_ht
-0.1082 vs -0.1063 (+1.8 %; default -0.1158, +8.9 %). TSD Cl_beta_ht on the three grids:
-0.11580, -0.11241, -0.11053 (observed order 0.86). 18 minutes here with two other jobs on the
machine (the four-times refined TSD grids have 1.0 and 0.76 million cells in the two blocks).
On the default grid the rolling moment is the one quantity outside the band: it is the fin's
sidewash on the tails, which crosses the interface plane at the vertical plate's foot, and
refining only the cells there (the horizontal plate's span cells, the vertical plate's, dz0 in either block) moves it
by 1.1 % at most: the default grid's 9 % is the whole grid's first-order error (the chordwise
and spanwise cells of the tails and fin), not the junction's.
"""

from pathlib import Path
import json
import sys

import numpy as np
import pytest
import yaml

from aerotsd.io.case import Case
from aerotsd.run import execute, prepare

ROOT = Path(__file__).resolve().parents[2]
MACH = 0.5
ANGLE = 1.0     # deg
REFINE = (1, 2, 4)   # grid refinement factors of both methods' Richardson limits


def _lattice():
    sys.path.insert(0, str(ROOT / "examples" / "tail_lattice"))
    try:
        from run import load
    finally:
        sys.path.pop(0)
    from aerotsd.linear.nonplanar import interference_derivatives

    out = []
    for r in REFINE:
        panels, groups = load(refine=r)
        out.append(interference_derivatives(panels, MACH, **groups))
    return richardson(out, (0.8, 1.2)), out[2]


KEYS = ("CY_beta_fin", "CY_beta_fin_isolated", "Cl_beta_ht", "CL_alpha_ht")


def richardson(out, order_band):
    """Limits of KEYS from values on grids refined 1, 2, 4 times, at the observed order (asserted
    within ``order_band``: the measured order of the method, so that the extrapolation is in its
    asymptotic range)."""
    lim = {}
    for k in KEYS:
        a, b, c = (o[k] for o in out)
        p = np.log2((a - b) / (b - c))
        assert order_band[0] < p < order_band[1], (k, p)
        lim[k] = c - (b - c) / (2.0**p - 1.0)
    return lim


def refined(d: dict, r: int) -> dict:
    """The case's grids with r times the chordwise and every surface's spanwise cells and the
    wall spacing over r (stretching ratios kept: the far field's cells grow as before)."""
    for b in d["blocks"]:
        b["grid"]["n_chord"] *= r
        b["grid"]["dz0"] /= r
        for s in b["surfaces"]:
            s["n_span"] *= r
    return d


def tail_case(alpha=0.0, beta=0.0, vertical_only=False, refine=1):
    d = yaml.safe_load((ROOT / "examples" / "tail" / "steady_M090.yaml").read_text())
    d["flow"].update(mach=MACH, alpha_deg=alpha, beta_deg=beta)
    for b in d["blocks"]:
        for s in b["surfaces"]:
            s["section"] = "flat plate"
            s.pop("tip_section", None)
    d["run"]["steady"] = dict(method="pseudo", max_iter=4000, tol=1e-6)
    if refine > 1:
        # the refined grids blow up at the default largest pseudo step; each restart halves it
        # (the steady state does not depend on it), and four were not always enough; after
        # restarts the flat-plate fin of the lifting case converges more slowly
        d["run"]["steady"].update(restarts=8, max_iter=8000)
    refined(d, refine)
    if vertical_only:
        d["blocks"] = [d["blocks"][1]]
        d["blocks"][0]["faces"] = dict(ymin="farfield")
        d["interfaces"] = []
    return Case.model_validate(d)


def tsd_derivatives(s_fin, s_ht, b_ht, refine=1):
    rad = np.radians(ANGLE)
    side = execute(prepare(tail_case(beta=ANGLE, refine=refine)))
    alone = execute(prepare(tail_case(beta=ANGLE, vertical_only=True, refine=refine)))
    lift = execute(prepare(tail_case(alpha=ANGLE, refine=refine)))
    for r in (side, alone, lift):
        assert r.error is None and r.steady.converged, r.steady.rms[-1:]
    ht = ("ht_left", "ht_right")
    return dict(
        CY_beta_fin=side.surface_loads["fin"].force[1] / (s_fin * rad),
        CY_beta_fin_isolated=alone.surface_loads["fin"].force[1] / (s_fin * rad),
        Cl_beta_ht=sum(side.surface_loads[n].rolling_moment for n in ht) / (s_ht * b_ht * rad),
        CL_alpha_ht=sum(lift.surface_loads[n].force[2] for n in ht) / (s_ht * rad),
    )


@pytest.mark.slow
def test_tail_interference_against_the_nonplanar_lattice():
    lim, fine = _lattice()
    grids = [tsd_derivatives(fine["S_fin"], fine["S_ht"], fine["b_ht"], refine=r) for r in REFINE]
    # the TSD's observed orders: 0.8-0.9 (fin foot, tips: first order, as the lattice)
    tsd = richardson(grids, (0.6, 1.4))
    for d in (tsd, lim, grids[0]):
        d["end_plate_ratio"] = d["CY_beta_fin"] / d["CY_beta_fin_isolated"]
    rows = {k: dict(tsd=float(tsd[k]), lattice=float(lim[k]), diff=float(tsd[k] / lim[k] - 1.0),
                    tsd_grids=[float(g[k]) for g in grids] if k in KEYS else None,
                    tsd_default_diff=float(grids[0][k] / lim[k] - 1.0)) for k in tsd}
    print(json.dumps(rows, indent=1))
    for k in rows:
        assert abs(rows[k]["diff"]) < 0.05, (k, rows[k])                  # the band
