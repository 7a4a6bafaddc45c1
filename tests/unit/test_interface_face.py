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


def test_index_526_works_panel_by_panel_across_a_planform_corner():
    """A plane sheared one way on each side of v = 0 (a full-span swept wing's V): the rows' u map
    has a corner between the rows at v = -0.5 and +0.5. A field smooth in (u, v) is not smooth in
    the donor indices there, and 526 on the one index lattice loses its order next to the corner.
    Panel by panel (each side's map continued across v = 0, the other side resampled on it along
    its rows) the error near the corner falls to that of the smooth parts. Measured (of the
    range): within a row of the corner 9.1e-4 -> 5.4e-5; farther out 6.2e-4 -> 5.3e-5 (the
    corner spoils the lattice's derivative estimates a few rows away). Bounds: 1e-4 and a tenth
    of the one-lattice error near the corner, and no corner effect (1.5 x the error elsewhere)."""
    from aerotsd.multiblock.interface import PlaneTransfer

    x = np.cumsum(np.r_[0.0, 0.12 * 1.05 ** np.arange(30)]) - 1.0        # stretched chordwise rows
    v = np.arange(-6.5, 7.0, 1.0) * 0.25                                  # rows either side of v = 0
    ud = x[:, None] + 1.0 * np.abs(v)[None, :]                             # 45 deg sweep each way
    vd = np.broadcast_to(v[None, :], ud.shape)
    ur, vr = np.meshgrid(np.linspace(0.3, 1.5, 25), np.linspace(-1.0, 1.0, 41), indexing="ij")
    f = lambda u, w: np.sin(0.8 * u + 0.3) * np.cos(0.6 * w) + 0.3 * u * w   # noqa: E731
    zd = f(ud, vd)
    near = np.abs(vr) < 0.25
    err = {}
    for name, breaks in (("lattice", ()), ("panels", (0.0,))):
        tr = PlaneTransfer.build(ud, vd, ur, vr, method="akima526", breaks=breaks)
        assert tr.method == "akima526-index" and tr.mask.all()
        e = np.abs(tr(zd) - f(ur, vr)) / np.ptp(zd)
        err[name] = (e[near].max(), e[~near].max())
        print(f"{name}: near the corner {err[name][0]:.1e}, elsewhere {err[name][1]:.1e}")
    assert err["panels"][0] < 1e-4 and err["panels"][0] < 0.1 * err["lattice"][0]
    assert err["panels"][0] < 1.5 * err["panels"][1]
    assert err["panels"][1] < 1e-4
