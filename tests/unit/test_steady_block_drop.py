"""The multiblock steady convergence test (``aerotsd.tsd.march._steady_loop``): every block's
residual against its own largest one, not its first.

A block that starts at rest (a flat-plate fin in a lifting case: nothing loads it until the
interface brings the horizontal block's flow) has a first residual at round-off; against it the
drop could never reach the tolerance. A scripted solver (block residual histories given) checks
the rule without the flow solver.
"""

import numpy as np

from aerotsd.tsd.march import SteadyControls, SteadyHistory, _steady_loop
from aerotsd.tsd.solver import IterationInfo


class Scripted:
    """``iterate`` returns the next row of ``block_rms``; the state is the iteration count."""

    name = "scripted"

    def __init__(self, block_rms, spike_at=None):
        self.rows = np.asarray(block_rms, float)
        self.n = 0
        self.spike_at = spike_at     # one blow-up (1e9 in every block) the first time this row comes

    def iterate(self, dt, sch, steady=True):
        b = self.rows[min(self.n, len(self.rows) - 1)]
        if self.n == self.spike_at:
            b, self.spike_at = np.full_like(b, 1e9), None
        self.n += 1
        rms = float(np.sqrt(np.mean(b**2)))
        return IterationInfo(rms=rms, max=rms, argmax=(0, 0, 0), dphi=0.0, block="a", block_rms=tuple(b))

    def get_state(self):
        return self.n

    def set_state(self, n):
        self.n = n


def _run(rows, tol=1e-6, max_iter=None, spike_at=None):
    c = SteadyControls(tol=tol, max_iter=max_iter or len(rows), cycle=1)
    h = SteadyHistory()
    _steady_loop(Scripted(rows, spike_at), c, h, np.ones(1), None, None)
    return h


def _histories(n=200):
    it = np.arange(n, dtype=float)
    a = 0.85**it                                               # loaded from the start
    b = np.where(it < 5, 1e-18, 1e-2 * 0.85**np.maximum(it - 5, 0))   # at rest, loaded at iteration 5
    return np.column_stack((a, b))


def test_a_block_loaded_later_converges_against_its_peak():
    rows = _histories()
    h = _run(rows)
    assert h.converged
    k = h.iterations - 1
    # stopped at the first iteration where both blocks are below tol times their peaks (1 and 1e-2)
    ok = (rows[:, 0] < 1e-6) & (rows[:, 1] < 1e-6 * 1e-2)
    assert k == int(np.argmax(ok)), (k, int(np.argmax(ok)))
    assert max(h.block_drop) < 1e-6


def test_a_block_never_loaded_needs_tol_squared_of_the_largest():
    n = 200
    rows = np.column_stack((0.85 ** np.arange(n, dtype=float), np.full(n, 1e-18)))
    h = _run(rows)
    assert h.converged and h.iterations - 1 == int(np.argmax(rows[:, 0] < 1e-6))
    rows[:, 1] = 1e-9                       # above tol^2 (1e-12) of the other block's peak: not converged
    assert not _run(rows).converged


def test_a_blow_up_is_no_reference():
    """Residuals of a blow-up that triggers a restart do not raise a block's peak: after it the
    drop is still measured against the true peaks (against the blow-up's 1e9 the loop would stop
    at once)."""
    rows = _histories()
    h = _run(rows, max_iter=300, spike_at=30)
    assert len(h.restarts) == 1 and h.converged
    # the restart goes back to the lowest residual (iteration 29, the script's row 29 next), so
    # the script's rows lag the loop's iterations by one from there
    ok = (rows[:, 0] < 1e-6) & (rows[:, 1] < 1e-6 * 1e-2)
    assert h.iterations - 1 == int(np.argmax(ok)) + 1, (h.iterations, int(np.argmax(ok)))
