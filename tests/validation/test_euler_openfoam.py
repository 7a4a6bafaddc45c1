"""Slow: recompute one 2-D Euler reference with OpenFOAM (skipped when it is not installed).

NACA 0012, M = 0.80, alpha = 0 on the coarse O-mesh of the mesh study (128 x 32 cells), from
uniform flow, with the driver of validation/euler, against the committed CSV. The solver is
deterministic, so with the same OpenFOAM version the wall Cp is reproduced to its print precision;
the tolerances (shock position 2e-3 chord, a fifth of the coarse cell at mid-chord; rms Cp 5e-3)
leave room for another version or compiler, and would fail on a changed mesh, boundary condition
or thermophysical set-up (each moves the shock by more than a cell).
"""

import shutil
import sys
from pathlib import Path

import numpy as np
import pytest

ROOT = Path(__file__).resolve().parents[2]
sys.path.insert(0, str(ROOT / "validation" / "euler"))

pytestmark = [pytest.mark.slow,
              pytest.mark.skipif(shutil.which("rhoCentralFoam") is None, reason="OpenFOAM not installed")]


def test_coarse_naca0012_reproduces_reference(tmp_path):
    import compare
    import euler2d
    import foam

    euler2d.OUT = tmp_path
    c = compare.CASE_BY_NAME["naca0012_M0.80_a0"]
    d = euler2d.setup(c, "coarse")
    r = foam.run_solver(d, foam.FlowSpec(c.mach, c.alpha_deg), euler2d.RUNS["coarse"], monitor=euler2d.shock_monitor(c))
    ref = compare.read_reference(compare.REFERENCE / "naca0012_M0.80_a0_coarse.csv")
    assert r["iterations"] == int(ref.meta["iterations"])
    w = foam.wall_cp(d, foam.FlowSpec(c.mach, c.alpha_deg))
    n = len(w.x)
    o = np.argsort(w.x[: n // 2])
    x, cp = w.x[: n // 2][o], w.cp[: n // 2][o]
    np.testing.assert_allclose(x, ref.x_up, atol=2e-6)
    assert np.sqrt(np.mean((cp - ref.cp_up) ** 2)) < 5e-3
    cs = compare.cp_star_isentropic(c.mach)
    assert abs(compare.shock(x, cp, cs).x - compare.shock(ref.x_up, ref.cp_up, cs).x) < 2e-3
