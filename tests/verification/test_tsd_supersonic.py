"""Supersonic free streams on the swept sheared grid (AGARD 445.6 planform, M = 1.072, 1.141).

There the constant-xi lines are time-like (tan^2 Lambda ~ 0.55-1.1 > M^2 - 1 = 0.15-0.30): the
EO split and the phi_t switch use the Cartesian flux part (`BlockSolver.cartesian_switch`) and the
steady state is reached by time marching (`SteadyControls.method = "auto"` -> "time"). Before
both, the steady solve diverged near the tip at M = 1.072 and time marching stalled at 1e-3.
"""

import numpy as np
import pytest

from aerotsd.io.case import Case
from aerotsd.run import execute, prepare
from aerotsd.tsd.march import SteadyControls, solve_steady


def _agard(mach, n_chord=16, n_span=8, **steady):
    case = Case.model_validate(dict(
        name="sup", flow=dict(mach=mach), geometry=dict(planform="agard445", section="NACA 65A004"),
        grid=dict(n_chord=n_chord, n_span=n_span, dz0=0.5 / n_chord, x_upstream=5, x_downstream=10, z_far=8),
        run=dict(kind="steady", steady=dict(max_iter=4000, tol=1e-5, **steady))))
    return prepare(case)


@pytest.mark.parametrize("mach", [1.072, 1.141])
def test_supersonic_thickness_flow_converges_symmetric(mach):
    """Observed on this 16 x 8 grid: converged by 1e-5 in 1000-1600 internal iterations;
    upper and lower Cp equal to <= 1e-12 of max |Cp| (the problem is mirror-symmetric)."""
    res = execute(_agard(mach))
    assert res.error is None and res.steady.converged, res.steady.rms[-1]
    loads = res.steady_loads
    assert np.abs(loads.cp_up - loads.cp_lo).max() <= 1e-12 * np.abs(loads.cp_up).max()
    assert abs(loads.CL) < 1e-12


@pytest.mark.slow      # 30-45 s: two marches to a steady state at M = 1.141
def test_time_step_is_halved_when_internal_iterations_stall():
    """A step of 4 c_r/U is far too large for the factorisation at M = 1.141 (internal
    iterations stall); the march halves it until they converge and still reaches the steady
    state, to the same solution as a march at 0.25 (|dphi| <= 1e-4 of max |phi|)."""
    a = _agard(1.141)
    h = solve_steady(a.solver, a.bc, SteadyControls(max_iter=6000, tol=1e-6, method="time", time_step=4.0))
    assert h.converged and h.time_step < 4.0
    b = _agard(1.141)
    hb = solve_steady(b.solver, b.bc, SteadyControls(max_iter=6000, tol=1e-6, method="time", time_step=0.25))
    assert hb.converged
    assert np.abs(a.solver.phi - b.solver.phi).max() <= 1e-4 * np.abs(b.solver.phi).max()
