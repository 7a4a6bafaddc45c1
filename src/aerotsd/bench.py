"""AF-step benchmark: node-iterations per second on a ~250,000-node sheared grid.

One node-iteration = one node through the residual plus the three sweeps (one internal
iteration of the time-accurate AF step, unsteady, second-order time differencing).
"""

from __future__ import annotations

import json
import platform
import time

import numba
import numpy as np

from . import __version__
from .geometry import agard445_planform
from .grid.sheared import GridSpec, build_sheared_grid
from .tsd.coefficients import TIME_SCHEMES, nasa_ames
from .tsd.solver import BlockSolver


def bench_grid_spec() -> GridSpec:
    return GridSpec(n_chord=40, n_span=14, x_upstream=10, x_downstream=15, z_far=10, dz0=0.02, y_outboard=1.5,
                    stretch_x=1.12, stretch_y=1.12, stretch_z=1.12)


def run_bench(iterations: int = 20, mach: float = 0.9, seed: int = 0) -> dict:
    pf = agard445_planform()
    c_r = float(pf.chord[0])
    g = build_sheared_grid(bench_grid_spec(), lambda y: pf.x_le_at(y * c_r) / c_r, lambda y: pf.chord_at(y * c_r) / c_r,
                           lambda y: pf.dx_le_dy(y * c_r), lambda y: pf.dchord_dy(y * c_r), pf.semispan / c_r)
    s = BlockSolver(g, nasa_ames(mach), name="bench")
    rng = np.random.default_rng(seed)
    s.phi[...] = 1e-3 * rng.standard_normal(s.shape)
    sch = TIME_SCHEMES[2]
    dt = 0.05
    s.reset_history()
    s.begin_step()
    s.iterate(dt, sch)  # compile / warm up
    t0 = time.perf_counter()
    for _ in range(iterations):
        s.iterate(dt, sch)
    wall = time.perf_counter() - t0
    n = g.n_nodes
    return dict(
        benchmark="af_internal_iteration",
        node_iterations_per_second=n * iterations / wall,
        seconds_per_iteration=wall / iterations,
        ns_per_node_iteration=1e9 * wall / (n * iterations),
        grid=list(g.shape), nodes=n, iterations=iterations, mach=mach,
        threads=numba.get_num_threads(), numba=numba.__version__, numpy=np.__version__,
        python=platform.python_version(), aerotsd=__version__, machine=platform.machine(),
    )


def main_json(iterations: int = 20) -> str:
    return json.dumps(run_bench(iterations), indent=2)
