"""Several blocks joined by interfaces, marched as one solution.

A `BlockSet` offers the solver interface the marches of :mod:`aerotsd.tsd.march` use
(`iterate`, `begin_step`, `reset_history`, `set_surface_bc`, states, steady residual), so steady,
time-marched and forced runs of one block or many take the same path. Every internal iteration
first exchanges all ghost planes (seed section II.C), then makes one AF iteration in each
block with the same physical and pseudo time step: the blocks advance as one solution, the
ghost planes lagged by one internal iteration and converged by the iterations themselves.
"""

from __future__ import annotations

import numpy as np

from ..tsd.solver import IterationInfo


class BlockSet:
    def __init__(self, blocks, interfaces=()):
        self.blocks = list(blocks)
        self.interfaces = list(interfaces)
        self.c = self.blocks[0].c
        self.name = "+".join(b.name for b in self.blocks)

    @property
    def steady_upstream(self) -> bool:
        return self.blocks[0].steady_upstream

    @steady_upstream.setter
    def steady_upstream(self, value: bool) -> None:
        for b in self.blocks:
            b.steady_upstream = value

    @property
    def step_count(self) -> int:
        return self.blocks[0].step_count

    @property
    def n_nodes(self) -> int:
        return sum(b.grid.n_nodes for b in self.blocks)

    def block(self, name: str):
        for b in self.blocks:
            if b.name == name:
                return b
        raise KeyError(name)

    def exchange(self) -> None:
        for itf in self.interfaces:
            itf.exchange()

    def set_surface_bc(self, wup, wlo) -> None:
        """Per-block lists of the prescribed phi_z on each side of the mean planes."""
        for b, u, lo in zip(self.blocks, wup, wlo):
            b.set_surface_bc(u, lo)

    def begin_step(self) -> None:
        for b in self.blocks:
            b.begin_step()
        for itf in self.interfaces:
            itf.begin_step()

    def reset_history(self) -> None:
        for b in self.blocks:
            b.reset_history()

    def get_state(self):
        return [b.get_state() for b in self.blocks]

    def set_state(self, state) -> None:
        for b, s in zip(self.blocks, state):
            b.set_state(s)

    def iterate(self, dt: float, scheme, steady: bool = False, tau: float | None = None) -> IterationInfo:
        """One AF iteration per block in turn (Gauss-Seidel), each block's ghost planes filled first
        from its neighbours' newest values; the RMS over all nodes of all blocks."""
        infos = []
        for b in self.blocks:
            for itf in self.interfaces:
                if itf.receiver is b:
                    itf.exchange()
            infos.append(b.iterate(dt, scheme, steady=steady, tau=tau))
        n = np.array([b.grid.n_nodes for b in self.blocks], float)
        rms = float(np.sqrt(np.sum(n * np.array([i.rms for i in infos]) ** 2) / n.sum()))
        worst = int(np.argmax([i.max for i in infos]))
        return IterationInfo(rms=rms, max=infos[worst].max, argmax=infos[worst].argmax,
                             dphi=max(i.dphi for i in infos), block=self.blocks[worst].name,
                             block_rms=tuple(i.rms for i in infos))

    def steady_rms(self) -> float:
        self.exchange()
        n = np.array([b.grid.n_nodes for b in self.blocks], float)
        r = np.array([b.steady_rms() for b in self.blocks])
        return float(np.sqrt(np.sum(n * r * r) / n.sum()))


class BlockConditions:
    """The surface conditions of the blocks of a BlockSet; ``evaluate`` gives per-block lists."""

    def __init__(self, conditions):
        self.conditions = list(conditions)

    def evaluate(self, q=None, qdot=None):
        pairs = [c.evaluate(q, qdot) for c in self.conditions]
        return [p[0] for p in pairs], [p[1] for p in pairs]
