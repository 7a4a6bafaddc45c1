"""Acceptance 7 (issue 2): a vertical block holding the same planform gives the same loads, mapped.

The flow solver runs in block coordinates; only the orientation maps the global flow in and the
loads out. A fin (vertical block) in a sideslipping stream must give the side force that the
horizontal block gives as lift, rotated: tolerance round-off (1e-12), as the same discrete problem
is solved.
"""

import numpy as np
import pytest

from aerotsd.grid.sheared import GridSpec, build_sheared_grid
from aerotsd.multiblock.block import local_incidence, rotation, to_block, to_global
from aerotsd.tsd.boundary import SurfaceCondition
from aerotsd.tsd.coefficients import nasa_ames
from aerotsd.tsd.loads import compute_loads
from aerotsd.tsd.march import SteadyControls, solve_steady
from aerotsd.tsd.solver import BlockSolver


def _wing_force(orientation, flow_dir):
    spec = GridSpec(n_chord=8, n_span=4, x_upstream=3, x_downstream=4, z_far=3, dz0=0.05, y_outboard=1.0,
                    stretch_x=1.3, stretch_y=1.3, stretch_z=1.3)
    g = build_sheared_grid(spec, lambda y: 0.5 * y, lambda y: 1 - 0.3 * y, lambda y: 0.5 + 0 * y,
                           lambda y: -0.3 + 0 * y, 1.0)
    s = BlockSolver(g, nasa_ames(0.5))
    z = np.zeros((g.ni, g.nj))
    bc = SurfaceCondition(g, z, z, local_incidence(orientation, flow_dir))
    solve_steady(s, bc, SteadyControls(max_iter=300))
    L = compute_loads(s, None, None)
    return to_global(orientation, [0.0, 0.0, L.CL])


def test_rotations_are_proper():
    for o in ("horizontal", "vertical"):
        Q = rotation(o)
        assert np.allclose(Q @ Q.T, np.eye(3), atol=1e-15)
        assert np.isclose(np.linalg.det(Q), 1.0)
    # vertical block: span along +z, normal along -y (architecture note)
    assert np.allclose(to_global("vertical", [0, 1, 0]), [0, 0, 1])
    assert np.allclose(to_global("vertical", [0, 0, 1]), [0, -1, 0])
    v = np.array([0.3, -0.2, 0.9])
    assert np.allclose(to_block("vertical", to_global("vertical", v)), v)


def test_vertical_block_matches_horizontal_mapped():
    a = np.radians(1.0)
    f_h = _wing_force("horizontal", [np.cos(a), 0.0, np.sin(a)])
    # the same incidence seen by a fin: flow towards -y (z_b = -y), i.e. sideslip
    f_v = _wing_force("vertical", [np.cos(a), -np.sin(a), 0.0])
    assert abs(f_h[2]) > 1e-3  # the horizontal wing lifts
    # fin side force along -y equals the wing lift: same discrete problem, mapped
    assert f_v[1] == pytest.approx(-f_h[2], rel=1e-12)
    assert abs(f_v[2]) < 1e-15 and abs(f_h[1]) < 1e-15


def test_given_mode_shape_motion_equals_the_built_in_pitch():
    """A motion given as a mode shape h(x, y) (boundary.function_shape) with h = -(x - x_p) is the
    rigid pitch: the same deflection and cell-averaged slope, to round-off."""
    from aerotsd.tsd.boundary import function_shape, pitch_shape

    spec = GridSpec(n_chord=8, n_span=4, x_upstream=3, x_downstream=4, z_far=3, dz0=0.05, y_outboard=1.0)
    g = build_sheared_grid(spec, lambda y: 0.5 * y, lambda y: 1 - 0.3 * y, lambda y: 0.5 + 0 * y,
                           lambda y: -0.3 + 0 * y, 1.0)
    a, b = function_shape(g, "mode", lambda x, y: -(x - 0.3)), pitch_shape(g, 0.3)
    assert np.allclose(a.h, b.h, atol=1e-14) and np.allclose(a.slope, b.slope, atol=1e-12)
    assert np.abs(a.slope).max() == pytest.approx(1.0)
