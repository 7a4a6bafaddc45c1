"""Sheared grid: faces at the surface edges, stretching, metrics (grid/README.md grammar)."""

import numpy as np
import pytest

from aerotsd.grid.sheared import WAKE, WING, GridSpec, build_sheared_grid
from aerotsd.grid.stretching import GridError, geometric_extension


def test_geometric_extension_sums_exactly():
    w = geometric_extension(0.01, 10.0, 1.15)
    assert w.sum() == pytest.approx(10.0, rel=1e-12)
    r = w[1:] / w[:-1]
    assert np.allclose(r, r[0]) and r[0] <= 1.15 + 1e-12


def _grid():
    spec = GridSpec(n_chord=10, n_span=5, x_upstream=4, x_downstream=5, z_far=4, dz0=0.05, y_outboard=1.0)
    return build_sheared_grid(spec, lambda y: 0.6 * y, lambda y: 1 - 0.4 * y, lambda y: 0.6 + 0 * y,
                              lambda y: -0.4 + 0 * y, 1.2)


def test_surface_edges_are_faces():
    g = _grid()
    assert g.xi_f[g.i_le] == 0.0 and g.xi_f[g.i_te + 1] == pytest.approx(1.0, abs=1e-15)
    assert g.y_f[0] == 0.0 and g.y_f[g.j_tip] == pytest.approx(1.2, rel=1e-14)
    assert g.z_f[g.kc] == 0.0 and np.allclose(g.z, -g.z[::-1])   # mean plane midway, symmetric
    assert (g.surf[g.i_le:g.i_te + 1, :g.j_tip] == WING).all()
    assert (g.surf[g.i_te + 1:, :g.j_tip] == WAKE).all()
    assert (g.surf[:, g.j_tip:] == 0).all()


def test_metrics_and_discrete_gcl():
    g = _grid()
    # on the chord: the plain shear, J = 1/c(y), xi_y = -(x_le' + xi c')/c exactly
    j, i = 2, g.i_le + 3
    c = 1 - 0.4 * g.y[j]
    assert g.J_n[i, j] == pytest.approx(1 / c, rel=1e-12)
    assert g.xiy_n[i, j] == pytest.approx(-(0.6 - 0.4 * g.xi[i]) / c, rel=1e-12)
    # discrete GCL: d(xi_y/J)/dxi + d(1/J)/deta = 0 in every cell, on and off the chord
    gcl = np.diff(g.xiy_x / g.J_x, axis=0) / g.dxi[:, None] + np.diff(1 / g.J_y, axis=1) / g.dy[None, :]
    assert np.abs(gcl).max() < 1e-12
    # modified shear: far downstream the xi spacing is the root-chord spacing (grid lines do not fan
    # out behind a tapered wing): x_xi -> 1 within exp(-d/L)
    assert abs(1 / g.J_n[-1, 0] - 1) < 1e-2 and abs(1 / g.J_n[-1, g.j_tip - 1] - 1) < 1e-2
    # smooth beyond the tip: chord stays positive and the slope decays
    assert (g.b_n > 0).all() and abs(g.db_f[-1]) < abs(g.db_f[g.j_tip])


def test_grid_errors_name_field():
    with pytest.raises(GridError, match="grid.n_chord"):
        GridSpec(n_chord=3).check()
    with pytest.raises(GridError, match="grid.stretch_z"):
        GridSpec(stretch_z=2.0).check()
