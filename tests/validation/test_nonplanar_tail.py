"""The thin-plate tail (examples/tail_lattice) by the non-planar steady lattice at M = 0.5: the
three interference quantities of the TSD tail's acceptance (fin side-force slope in sideslip with
and without the horizontal block, the horizontal tails' rolling moment due to sideslip, their
lift slope), their discretisation error, and the linear-theory facts the TSD comparison rests on.

Signs and normalisation (aerotsd.linear.nonplanar.interference_derivatives): per radian; side
force along +y over q S_fin (beta > 0 is wind from the right, so CY_beta < 0); rolling moment
about the x axis (x aft, positive right side up) through the plane of symmetry over
q S_ht b_ht; lift along +z over q S_ht. S_ht = 0.8712 (both tails, plate excluded),
b_ht = 1.952 (tip to tip), S_fin = 1.6001 (fin above the vertical plate), root-chord units.
"""

import importlib.util
from pathlib import Path

import numpy as np
import pytest

from aerotsd.linear.nonplanar import NonplanarLattice, interference_derivatives

_spec = importlib.util.spec_from_file_location(
    "tail_lattice_run", Path(__file__).resolve().parents[2] / "examples" / "tail_lattice" / "run.py")
_run = importlib.util.module_from_spec(_spec)
_spec.loader.exec_module(_run)
load = _run.load

KEYS = ("CY_beta_fin", "CY_beta_fin_isolated", "Cl_beta_ht", "CL_alpha_ht")


def test_tail_quantities_are_converged_to_a_few_percent():
    """Default boxes (344) against twice the counts each way (1376): every quantity changes by
    less than 6 % (observed 2.6 / 2.5 / 5.0 / 1.1 % for the four in KEYS). The error is first
    order (slow test below): the default counts sit 5.6 / 5.2 / 11 / 2.4 % from the Richardson
    limit, the doubled counts half as far; compare the TSD with the limits, not with the default
    counts, against a 5 % band. The horizontal block raises the fin's side-force slope a little
    (end-plate effect, observed ratio 1.035 / 1.034: the vertical plate's foot stands 0.15 above
    the horizontal plate, as in the TSD tail)."""
    panels, g = load()
    a = interference_derivatives(panels, 0.5, fin=g["fin"], horizontal_block=g["horizontal_block"],
                                 horizontal_tails=g["horizontal_tails"], roll_point=g["roll_point"])
    panels2, _ = load(refine=2)
    b = interference_derivatives(panels2, 0.5, fin=g["fin"], horizontal_block=g["horizontal_block"],
                                 horizontal_tails=g["horizontal_tails"], roll_point=g["roll_point"])
    for k in KEYS + ("end_plate_ratio",):
        print(f"{k:22s} {a[k]: .5f}  refined {b[k]: .5f}  ({b[k] / a[k] - 1.0:+.2%})")
    for k in KEYS:
        assert abs(b[k] / a[k] - 1.0) < 0.06, k
    assert a["CY_beta_fin"] < a["CY_beta_fin_isolated"] < 0.0
    assert 1.01 < b["end_plate_ratio"] < 1.1
    assert b["CL_alpha_ht"] > 0.0 and b["Cl_beta_ht"] != 0.0


def test_vertical_block_does_not_change_the_lift_at_zero_sideslip():
    """Linear theory, configuration symmetric about the fin's plane: at alpha the fin and the
    vertical plate carry no load, so the horizontal tails' lift slope is the same with and without
    them (to 1e-10 relative; the TSD with thickness need not agree, a thin plate at M = 0.5 should)."""
    panels, g = load()
    full = NonplanarLattice.from_panels(panels).derivatives(0.5)["alpha"]
    hor = NonplanarLattice.from_panels([p for p in panels if p.name in g["horizontal_block"]]).derivatives(0.5)["alpha"]
    lf, lh = full.force(g["horizontal_tails"])[2], hor.force(g["horizontal_tails"])[2]
    print(f"tails' lift / q per rad: with fin {lf:.10f}, without {lh:.10f}")
    assert lf == pytest.approx(lh, rel=1e-10)


@pytest.mark.slow
def test_tail_quantities_converge_at_first_order():
    """Box counts x1, x2, x4 (344, 1376, 5504 boxes): observed order of each quantity between 0.7
    and 1.4 (first order, as the planar lattice's lift slope), and the x4 value within 3 % of the
    Richardson limit (observed 1.4 / 1.3 / 2.7 / 0.6 %). The printed limits are the lattice's numbers for the TSD comparison."""
    res = []
    for r in (1, 2, 4):
        panels, g = load(refine=r)
        res.append(interference_derivatives(panels, 0.5, fin=g["fin"], horizontal_block=g["horizontal_block"],
                                            horizontal_tails=g["horizontal_tails"], roll_point=g["roll_point"]))
    for k in KEYS:
        v = np.array([q[k] for q in res])
        p = np.log2((v[1] - v[0]) / (v[2] - v[1]))
        lim = v[2] + (v[2] - v[1]) / (2.0**p - 1.0)
        print(f"{k:22s} {np.round(v, 5)}  order {p:.2f}  Richardson {lim:.5f}")
        assert 0.7 < p < 1.4, k
        assert abs(v[2] / lim - 1.0) < 0.03, k
