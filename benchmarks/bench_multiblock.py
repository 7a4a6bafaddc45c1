"""Multiblock benchmark: the ghost-plane exchange against an AF iteration of the tail (issue 10).

Builds examples/tail/steady_M090.yaml (two blocks, the default grid), takes a few warm-up
iterations, then times ``n`` steady AF iterations of each block and ``n`` exchanges (both
interfaces: 760 into the horizontal block, 526 into the vertical one) separately. Prints JSON.
Run on an idle machine (numba threads spin).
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


def main(n: int = 20) -> dict:
    case, base = load_case(ROOT / "examples" / "tail" / "steady_M090.yaml")
    t0 = time.perf_counter()
    res = prepare(case, base)
    t_prep = time.perf_counter() - t0
    bs = res.solver
    bs.set_surface_bc(*res.conditions.evaluate())
    sch = TIME_SCHEMES[1]
    for _ in range(3):
        bs.iterate(0.05, sch, steady=True)
    t0 = time.perf_counter()
    for _ in range(n):
        bs.exchange()
    t_ex = (time.perf_counter() - t0) / n
    per_itf = {}
    for itf in res.interfaces:
        t0 = time.perf_counter()
        for _ in range(n):
            itf.exchange()
        per_itf[f"{itf.receiver.name}.{itf.face} ({itf.method})"] = (time.perf_counter() - t0) / n
    t0 = time.perf_counter()
    for _ in range(n):
        for b in bs.blocks:
            b.iterate(0.05, sch, steady=True)
    t_af = (time.perf_counter() - t0) / n
    return dict(benchmark="multiblock exchange vs AF iteration (tail, default grid)",
                nodes={b.name: b.grid.n_nodes for b in bs.blocks}, prepare_s=t_prep,
                exchange_s=t_ex, exchange_by_interface_s=per_itf, af_iteration_s=t_af,
                exchange_fraction=t_ex / (t_ex + t_af), threads=numba.get_num_threads(),
                machine=dict(cpus=os.cpu_count(), python=sys.version.split()[0], platform=platform.platform()))


if __name__ == "__main__":
    print(json.dumps(main(), indent=2))
