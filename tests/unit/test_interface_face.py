"""An interface face with a ghost plane filled from outside behaves as the interior of a larger block.

Split a converged block at a z plane: the lower part with an 'interface' top face whose ghost
plane holds the upper part's first plane gives the same residual at every node as the whole block
(same stencil, same values): round-off (1e-13 relative to the residual scale of the flux terms).
"""

from dataclasses import replace

import numpy as np

from aerotsd.grid.sheared import GridSpec, build_sheared_grid
from aerotsd.tsd.boundary import SurfaceCondition
from aerotsd.tsd.coefficients import TIME_SCHEMES, nasa_ames
from aerotsd.tsd.march import SteadyControls, solve_steady
from aerotsd.tsd.solver import BlockSolver


def test_interface_ghost_plane_reproduces_the_undivided_block():
    spec = GridSpec(n_chord=10, n_span=5, x_upstream=3, x_downstream=4, z_far=3, dz0=0.05, y_outboard=1.0)
    g = build_sheared_grid(spec, lambda y: 0.5 * y, lambda y: 1 - 0.3 * y, lambda y: 0.5 + 0 * y,
                           lambda y: -0.3 + 0 * y, 1.2)
    whole = BlockSolver(g, nasa_ames(0.8))
    slope = np.where(g.surf == 1, 0.04 * (1 - 2 * g.xi[:, None]), 0.0)
    solve_steady(whole, SurfaceCondition(g, slope, -slope, np.radians(1.0)), SteadyControls(max_iter=150))
    sch = TIME_SCHEMES[1]
    R_whole = whole.compute_residual(0.1, sch, steady=True).copy()

    K = g.nk - 4                                       # split above the wing, below the top
    sub = replace(g, z_f=g.z_f[: K + 1].copy(), surf=g.surf.copy())
    sub.z_p[-1] = g.z[K]                               # the ghost plane is the neighbour block's plane
    part = BlockSolver(sub, nasa_ames(0.8), {"zmax": "interface"})
    part.phi[...] = whole.phi[:, :, :K]
    part.gam[...] = whole.gam
    part.wup[...], part.wlo[...] = whole.wup, whole.wlo
    part.set_ghost("zmax", whole.phi[:, :, K])
    R_part = part.compute_residual(0.1, sch, steady=True)
    scale = np.abs(whole.Fx).max()
    assert np.abs(R_part - R_whole[:, :, :K]).max() <= 1e-12 * scale / g.dz.min()
    assert np.abs(R_whole[:, :, :K]).max() > 0          # not trivially zero


def test_uncovered_interface_face_is_far_field():
    """Where the neighbour does not cover an interface face, the face is far field: a top face
    marked interface but covered nowhere gives the far-field face's residual and AF update, node
    for node (round-off), on a sheared tapered block at M = 0.8 (the far-field face path is
    itself checked against the NumPy twin in test_tsd_reference.py)."""
    spec = GridSpec(n_chord=10, n_span=5, x_upstream=3, x_downstream=4, z_far=3, dz0=0.05, y_outboard=1.0)
    g = build_sheared_grid(spec, lambda y: 0.5 * y, lambda y: 1 - 0.3 * y, lambda y: 0.5 + 0 * y,
                           lambda y: -0.3 + 0 * y, 1.2)
    far = BlockSolver(g, nasa_ames(0.8))
    itf = BlockSolver(g, nasa_ames(0.8), {"zmax": "interface", "ymax": "interface"})
    slope = np.where(g.surf == 1, 0.04 * (1 - 2 * g.xi[:, None]), 0.0)
    solve_steady(far, SurfaceCondition(g, slope, -slope, np.radians(1.0)), SteadyControls(max_iter=60))
    itf.phi_p[...] = far.phi_p
    itf.gam[...], itf.wup[...], itf.wlo[...] = far.gam, far.wup, far.wlo
    itf.set_ghost("zmax", np.full((g.ni, g.nj), 7.0), np.zeros((g.ni, g.nj), bool))
    itf.set_ghost("ymax", np.full((g.ni, g.nk), 7.0), np.zeros((g.ni, g.nk), bool))
    sch = TIME_SCHEMES[2]
    for s in (far, itf):
        s.reset_history()
    Ra = far.compute_residual(0.2, sch, steady=False).copy()
    Rb = itf.compute_residual(0.2, sch, steady=False).copy()
    assert np.abs(Rb - Ra).max() <= 1e-13 * np.abs(Ra).max() and np.abs(Ra).max() > 0
    da = far.solve_factored(0.2, sch).copy()
    db = itf.solve_factored(0.2, sch)
    assert np.abs(db - da).max() <= 1e-13 * np.abs(da).max()
