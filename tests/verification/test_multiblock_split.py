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
from aerotsd.multiblock.blockset import BlockConditions, BlockSet
from aerotsd.multiblock.interface import Interface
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
    g2 = build_sheared_grid(replace(spec, n_chord=11, n_span=6, cluster_le=0.2), _zero, _one, _zero, _zero, 2.0)
    upper = replace(g2, z_f=g.z_f[K:].copy(), kc=1, surf=np.zeros_like(g2.surf))
    A = BlockSolver(lower, nasa_ames(M), {"zmax": "interface"}, name="lower")
    B = BlockSolver(upper, nasa_ames(M), {"zmin": "interface"}, name="upper")
    # each ghost plane is put at the neighbour's first node plane by the interface
    to_lower = Interface(A, "zmax", B, "zmin", method="akima760")
    to_upper = Interface(B, "zmin", A, "zmax", method="akima760")
    assert lower.z_p[-1] == pytest.approx(g.z[K], abs=1e-14) and upper.z_p[0] == pytest.approx(g.z[K - 1], abs=1e-14)
    za, zb = np.zeros((lower.ni, lower.nj)), np.zeros((upper.ni, upper.nj))
    hist = solve_steady(BlockSet([A, B], [to_lower, to_upper]),
                        BlockConditions([SurfaceCondition(lower, za, za, ALPHA), SurfaceCondition(upper, zb, zb, 0.0)]),
                        SteadyControls(max_iter=3000))
    assert hist.converged
    cl_split = compute_loads(A, None, None).CL
    assert cl_split == pytest.approx(cl_single, rel=5e-3)
