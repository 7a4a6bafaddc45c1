"""Multiblock benchmark: the ghost-plane exchange against an AF iteration of the tail (issue 10).

Builds examples/tail/steady_M090.yaml (two blocks, the default grid), takes a few warm-up
iterations, then times, per call: one multiblock AF iteration (``BlockSet.iterate``: both
exchanges, then one AF iteration per block), the AF iterations of the blocks alone, and each
interface's exchange separately (760 into the horizontal block, 526 into the vertical one).
Each is timed ``repeats`` times over ``n`` calls, interleaved, and the fastest repeat is kept
(the least disturbed by other load), in wall-clock and in process CPU time. Prints JSON with the
times and the exchange fractions of a multiblock iteration (issue 10's performance target:
under 10 %). Run on an idle machine;
the thread count is numba's (set NUMBA_NUM_THREADS).

    python benchmarks/bench_multiblock.py [--weight-reuse N]

``--weight-reuse N`` overrides the case's ``interfaces[].weight_reuse`` (760: one set of Akima's
weights for N exchanges); the calls per repeat are then a multiple of N, so that each average
holds the same share of exchanges that recompute the weights.
"""

import json
import os
import platform
import sys
import time
from pathlib import Path

import numba

from aerotsd.io.case import load_case
from aerotsd.run import prepare
from aerotsd.tsd.coefficients import TIME_SCHEMES

ROOT = Path(__file__).resolve().parents[1]
DT = 0.05


def _per_call(f, n: int) -> tuple[float, float]:
    """Wall-clock and process CPU seconds per call (CPU time is not inflated by preemption on a
    loaded machine; with several threads it sums them)."""
    t0, c0 = time.perf_counter(), time.process_time()
    for _ in range(n):
        f()
    return (time.perf_counter() - t0) / n, (time.process_time() - c0) / n


def main(n: int = 10, repeats: int = 5, weight_reuse: int | None = None) -> dict:
    case, base = load_case(ROOT / "examples" / "tail" / "steady_M090.yaml")
    t0 = time.perf_counter()
    res = prepare(case, base)
    t_prep = time.perf_counter() - t0
    bs = res.solver
    if weight_reuse is not None:
        for itf in res.interfaces:
            itf.weight_reuse = int(weight_reuse)
    reuse = max(itf.weight_reuse for itf in res.interfaces)
    n = reuse * -(-n // reuse)
    bs.set_surface_bc(*res.conditions.evaluate())
    sch = TIME_SCHEMES[1]
    for _ in range(3):                       # compile / load every kernel, leave the start state
        bs.iterate(DT, sch, steady=True)

    def af_blocks():
        for b in bs.blocks:
            b.iterate(DT, sch, steady=True)

    jobs = {"multiblock_iteration": lambda: bs.iterate(DT, sch, steady=True), "af_blocks": af_blocks}
    names = {}
    for itf in res.interfaces:
        key = f"{itf.receiver.name}.{itf.face} <- {itf.donor.name}.{itf.donor_face} ({itf.method})"
        names[key] = itf.method
        jobs[key] = itf.exchange
    best = {k: float("inf") for k in jobs}
    cpu = dict(best)
    for _ in range(repeats):
        for k, f in jobs.items():
            w, c = _per_call(f, n)
            best[k], cpu[k] = min(best[k], w), min(cpu[k], c)

    def summary(t):
        t = dict(t)
        t_it, t_af = t.pop("multiblock_iteration"), t.pop("af_blocks")
        t_ex = sum(t.values())
        return dict(multiblock_iteration_s=t_it, af_blocks_s=t_af, exchange_s=t, exchange_total_s=t_ex,
                    exchange_fraction_of_iteration={**{names[k]: v / t_it for k, v in t.items()}, "total": t_ex / t_it})

    return dict(
        benchmark="multiblock exchange vs AF iteration (tail, default grid)",
        nodes={b.name: b.grid.n_nodes for b in bs.blocks},
        interface_points={f"{i.receiver.name}.{i.face}": int(i.transfer.mask.sum()) for i in res.interfaces},
        prepare_s=t_prep,
        **summary(best),
        cpu=summary(cpu),
        weight_reuse=reuse, calls_per_repeat=n, repeats=repeats, threads=numba.get_num_threads(),
        machine=dict(cpus=os.cpu_count(), load_average=os.getloadavg(), python=sys.version.split()[0],
                     platform=platform.platform()))


if __name__ == "__main__":
    import argparse

    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--weight-reuse", type=int, default=None)
    print(json.dumps(main(weight_reuse=ap.parse_args().weight_reuse), indent=2))
