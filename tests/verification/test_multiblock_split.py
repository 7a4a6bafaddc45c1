"""Multiblock verification: a block split at a z plane above the wing, the two halves on
non-matching grids (the upper one coarser in x and y) joined by ghost planes filled with Akima's
rectangular-grid method (TOMS 760), reproduces the single-block lift.

Rectangular wing, aspect ratio 4, flat plate, M = 0.5, alpha = 1 deg. Tolerance 0.5 %: the upper
half's coarser x-y grid and the interpolation of the ghost planes (cubic, O(h^3)); measured
0.022 %. Seed section II.C and Fig. 1 (here both blocks horizontal, the simplest interface).
"""

from dataclasses import replace

import numpy as np
import pytest

from aerotsd.grid.sheared import GridSpec, build_sheared_grid
from aerotsd.multiblock.interface import Interface
from aerotsd.multiblock.march import solve_steady_multiblock
from aerotsd.tsd.boundary import SurfaceCondition
from aerotsd.tsd.coefficients import nasa_ames
from aerotsd.tsd.loads import compute_loads
from aerotsd.tsd.march import SteadyControls, solve_steady
from aerotsd.tsd.solver import BlockSolver

M, ALPHA = 0.5, np.radians(1.0)


def _zero(y):
    return 0.0 * y


def _one(y):
    return 1.0 + 0.0 * y


def test_split_block_with_760_interfaces_reproduces_single_block_lift():
    spec = GridSpec(n_chord=16, n_span=8, x_upstream=5, x_downstream=6, z_far=5, dz0=0.04, y_outboard=1.0,
                    stretch_x=1.2, stretch_y=1.2, stretch_z=1.2)
    g = build_sheared_grid(spec, _zero, _one, _zero, _zero, 2.0)
    single = BlockSolver(g, nasa_ames(M))
    z = np.zeros((g.ni, g.nj))
    solve_steady(single, SurfaceCondition(g, z, z, ALPHA), SteadyControls(max_iter=1500))
    cl_single = compute_loads(single, None, None).CL

    K = int(np.searchsorted(g.z_f, 0.3))                 # split plane, 0.39 chords above the wing
    lower = replace(g, z_f=g.z_f[:K + 1].copy(), surf=g.surf.copy())
    lower.z_p[-1] = g.z[K]                               # its ghost plane: the upper block's first plane
    g2 = build_sheared_grid(replace(spec, n_chord=11, n_span=6, cluster_le=0.2), _zero, _one, _zero, _zero, 2.0)
    upper = replace(g2, z_f=g.z_f[K:].copy(), kc=1, surf=np.zeros_like(g2.surf))
    upper.z_p[0] = g.z[K - 1]
    A = BlockSolver(lower, nasa_ames(M), {"zmax": "interface"}, name="lower")
    B = BlockSolver(upper, nasa_ames(M), {"zmin": "interface"}, name="upper")
    xa, xb = lower.x_nodes(), upper.x_nodes()
    ya, yb = np.broadcast_to(lower.y, xa.shape), np.broadcast_to(upper.y, xb.shape)
    to_lower = Interface(A, "zmax", (xa, ya), B, lambda s: s.phi[:, :, 0], (xb, yb))
    to_upper = Interface(B, "zmin", (xb, yb), A, lambda s: s.phi[:, :, -1], (xa, ya))
    assert to_lower.transfer.method == to_upper.transfer.method == "akima760"   # rectangular planes
    za, zb = np.zeros((lower.ni, lower.nj)), np.zeros((upper.ni, upper.nj))
    hist = solve_steady_multiblock([A, B], [SurfaceCondition(lower, za, za, ALPHA), SurfaceCondition(upper, zb, zb, 0.0)],
                                   [to_lower, to_upper], SteadyControls(max_iter=3000))
    assert all(h.converged for h in hist)
    cl_split = compute_loads(A, None, None).CL
    assert cl_split == pytest.approx(cl_single, rel=5e-3)
