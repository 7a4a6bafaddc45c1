"""Steady marching of several blocks joined by interfaces: exchange ghost planes, then one AF
iteration per block, with the same pseudo-time cycle in every block (ghost planes lagged by one
iteration, converged by the iteration itself)."""

from __future__ import annotations

from ..tsd.coefficients import TIME_SCHEMES
from ..tsd.march import SteadyControls, SteadyHistory, steady_dt_cycle
from ..tsd.solver import SolverDivergence


def solve_steady_multiblock(solvers, bcs, interfaces, controls: SteadyControls | None = None, log=None):
    c = controls or SteadyControls()
    hist = [SteadyHistory() for _ in solvers]
    for s, bc in zip(solvers, bcs):
        s.set_surface_bc(*bc.evaluate())
        s.steady_upstream = True
    # one pseudo-time cycle for all blocks: the first block's (the finest cells set s_min)
    dts = min((steady_dt_cycle(s, c) for s in solvers), key=lambda d: d[0])
    sch = TIME_SCHEMES[1]
    r_ref = 0.0      # the largest first residual over the blocks (a block may start at rest)
    try:
        for it in range(c.max_iter):
            for itf in interfaces:
                itf.exchange()
            rms = []
            for b, s in enumerate(solvers):
                info = s.iterate(float(dts[it % c.cycle]), sch, steady=True)
                hist[b].rms.append(info.rms)
                hist[b].iterations = it + 1
                rms.append(info.rms)
                if r_ref and info.rms > c.growth_limit * r_ref:
                    raise SolverDivergence(s.name, 0, it, info.argmax, info.rms, "lower steady.s_max")
            if it == 0:
                r_ref = max(rms)
            done = r_ref > 0 and max(rms) < c.tol * r_ref
            if log and it % 100 == 0:
                log(f"  iter {it:5d}  rms " + " ".join(f"{h.rms[-1]:.3e}" for h in hist))
            if done:
                for h in hist:
                    h.converged = True
                break
    finally:
        for s in solvers:
            s.steady_upstream = False
    return hist
