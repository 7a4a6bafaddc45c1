"""Issue 4, acceptance 3 and 4: splined modes, generalised forces and the coupled loop's limits."""

import numpy as np
import pytest

from aerotsd.aeroelastic.coupling import aeroelastic_response, generalized_forces, spline_modes
from aerotsd.flutter.identify import matrix_pencil
from aerotsd.grid.sheared import WING, GridSpec, build_sheared_grid
from aerotsd.structure import ModalModel
from aerotsd.structure.errors import ModalDataError
from aerotsd.tsd.boundary import SurfaceCondition
from aerotsd.tsd.coefficients import nasa_ames
from aerotsd.tsd.loads import compute_loads
from aerotsd.tsd.march import SteadyControls, solve_steady
from aerotsd.tsd.solver import BlockSolver

C_REF = 0.5      # m: root chord of the test wing
X_PITCH = 0.3    # m


def _grid():
    spec = GridSpec(n_chord=10, n_span=6, x_upstream=3, x_downstream=4, z_far=3, dz0=0.05, y_outboard=1.0,
                    stretch_x=1.3, stretch_y=1.3, stretch_z=1.3)
    return build_sheared_grid(spec, lambda y: 0.5 * y, lambda y: 1 - 0.3 * y, lambda y: 0.5 + 0 * y,
                              lambda y: -0.3 + 0 * y, 1.2)


def _model(grid, xy=None):
    """Three modes at structural nodes on the planform: rigid pitch, plunge, a smooth bending."""
    if xy is None:
        rng = np.random.default_rng(1)
        y = rng.uniform(0, grid.semispan, 120)
        xi = rng.uniform(0, 1, 120)
        x = 0.5 * y + (1 - 0.3 * y) * xi
        xy = np.column_stack([x, y]) * C_REF
    n = xy.shape[0]
    shapes = np.zeros((3, n, 6))
    shapes[0, :, 2] = -(xy[:, 0] - X_PITCH)          # pitch, nose up per rad
    shapes[1, :, 2] = 1.0                            # plunge per m
    shapes[2, :, 2] = (xy[:, 1] / C_REF) ** 2 * 0.01
    return ModalModel(frequencies_hz=np.array([10.0, 4.0, 20.0]), generalized_masses=np.array([1e-3, 1.0, 1e-2]),
                      mode_shapes=shapes, node_ids=np.arange(1, n + 1),
                      node_xyz=np.column_stack([xy, np.zeros(n)]))


def test_pitch_mode_gives_exact_pitch_slope_and_spline_reproduces_nodes():
    g = _grid()
    sm = spline_modes(_model(g), g, C_REF)
    on = g.surf == WING
    # a linear deflection is reproduced exactly by the plate spline (its affine part): slope -1
    # and h = -(x - x_p)/c_r at every surface node, to the spline's conditioning (1e-9)
    x = g.x_nodes()
    assert np.allclose(sm.shapes[0].slope[on], -1.0, atol=1e-9)
    assert np.allclose(sm.shapes[0].h[on], (-(x * C_REF - X_PITCH) / C_REF)[on], atol=1e-9)
    assert np.allclose(sm.shapes[1].h[on], 1.0 / C_REF, atol=1e-9)
    # structural nodes placed at aerodynamic nodes: the splined bending mode equals the data there
    ii, jj = np.nonzero(on)
    pick = np.random.default_rng(2).choice(ii.size, 40, replace=False)
    xy = np.column_stack([x[ii[pick], jj[pick]], g.y[jj[pick]]]) * C_REF
    sm2 = spline_modes(_model(g, xy), g, C_REF, merge_tol=1e-9)
    want = (xy[:, 1] / C_REF) ** 2 * 0.01 / C_REF
    assert np.allclose(sm2.shapes[2].h[ii[pick], jj[pick]], want, rtol=1e-8, atol=1e-12)


def test_generalised_force_of_plunge_is_the_lift():
    """2x2 Gauss integration: for h = 1 the generalised force is q_inf * integral of dCp = q_inf CL S."""
    g = _grid()
    s = BlockSolver(g, nasa_ames(0.5))
    z = np.zeros((g.ni, g.nj))
    solve_steady(s, SurfaceCondition(g, z, z, np.radians(1.0)), SteadyControls(max_iter=300))
    L = compute_loads(s, None, None)
    sm = spline_modes(_model(g), g, C_REF)
    Q = generalized_forces(L.dcp, sm.gaf, q_inf=1000.0)
    area = np.sum(g.b_n[:g.j_tip] * g.dy[:g.j_tip]) * C_REF**2
    assert Q[1] == pytest.approx(1000.0 * L.CL * area, rel=1e-9)


def test_nodes_far_outside_the_planform_are_refused():
    g = _grid()
    xy = np.array([[0.1, 0.1], [0.2, 0.3], [0.3, 0.2], [5.0, 0.2]])  # the last is 10 chords aft
    with pytest.raises(ModalDataError, match="outside the planform"):
        spline_modes(_model(g, xy), g, C_REF)


def test_coupled_loop_without_air_reproduces_in_vacuo_modes():
    """Aerodynamics off (and the zero-density limit): free vibration at the natural frequency,
    no damping (state-transition integrator: exact for free vibration; tolerance 1e-4 as issue 4)."""
    g = _grid()
    s = BlockSolver(g, nasa_ames(0.5))
    z = np.zeros((g.ni, g.nj))
    sm = spline_modes(_model(g), g, C_REF)
    bc = SurfaceCondition(g, z, z, 0.0, sm.shapes)
    model = _model(g)
    for aero, rho in ((False, 1.0), (True, 1e-9)):
        h = aeroelastic_response(s, bc, sm, model, velocity=100.0, density=rho, c_ref=C_REF, dt=0.5,
                                 n_steps=200, q0dot=np.array([0.0, 0.0, 1e-3]), max_inner=3, aero=aero)
        a = h.arrays()
        dt_s = a["t"][1] - a["t"][0]
        mode = matrix_pencil(a["q"][:, 2], dt_s, n_modes=1).modes[0]
        assert mode.frequency_hz == pytest.approx(20.0, rel=1e-4)
        assert abs(mode.damping_ratio) < 1e-4
        assert np.abs(a["q"][:, :2]).max() < 1e-12 if not aero else True
