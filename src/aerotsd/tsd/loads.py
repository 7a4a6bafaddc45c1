"""Surface pressures and loads of one block (notes §1.3, §6).

Cp+- = -2 (phi+-_x + phi+-_t) with phi+- extrapolated to z = 0+-; phi_x from face values
(linear interpolation between nodes), so the cell sums of dCp telescope to the trailing-edge jump.
Section coefficients use the local chord; CL and CM the reference area and chord (root chord = 1).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..grid.sheared import WING, ShearedGrid
from . import kernels as K
from .coefficients import TimeScheme


@dataclass
class Loads:
    cp_up: np.ndarray     # [ni, nj] upper-surface Cp (all columns; meaningful on WING)
    cp_lo: np.ndarray     # [ni, nj]
    cl: np.ndarray        # [n_span] section lift coefficient on the surface stations
    cm: np.ndarray        # [n_span] section moment about x_ref, nose up, local chord
    CL: float
    CM: float

    @property
    def dcp(self) -> np.ndarray:
        return self.cp_lo - self.cp_up


def _surface_phi(phi_p, grid):
    up = np.empty((grid.ni, grid.nj))
    lo = np.empty((grid.ni, grid.nj))
    K.surface_values(phi_p, grid.z_p, grid.kc, up, lo)
    return up, lo


def _faces(ps: np.ndarray, grid: ShearedGrid) -> np.ndarray:
    """Surface phi at xi faces [ni+1, nj], interpolated linearly between nodes."""
    xi = grid.xi
    w = (grid.xi_f[1:-1] - xi[:-1]) / (xi[1:] - xi[:-1])
    pf = np.empty((grid.ni + 1, grid.nj))
    pf[1:-1] = ps[:-1] + w[:, None] * (ps[1:] - ps[:-1])
    pf[0], pf[-1] = ps[0], ps[-1]
    return pf


def _phi_x_pair(up: np.ndarray, lo: np.ndarray, grid: ShearedGrid):
    """J dphi/dxi on both sides; at the leading-edge face the field is continuous, so both sides
    take the mean there (the jump starts from zero: no spurious circulation ahead of the edge)."""
    fu, fl = _faces(up, grid), _faces(lo, grid)
    le = grid.i_le
    js = grid.js
    mean = 0.5 * (fu[le, js] + fl[le, js])
    fu[le, js] = mean
    fl[le, js] = mean
    scale = grid.J_n / grid.dxi[:, None]
    return np.diff(fu, axis=0) * scale, np.diff(fl, axis=0) * scale


def compute_loads(solver, dt: float | None, scheme: TimeScheme | None, x_ref: float = 0.25,
                  s_ref: float | None = None, c_ref: float = 1.0) -> Loads:
    """Loads of the current state; dt/scheme None gives the steady pressure (phi_t = 0)."""
    g = solver.grid
    up, lo = _surface_phi(solver.phi_p, g)
    pxu, pxl = _phi_x_pair(up, lo, g)
    cpu, cpl = -2.0 * pxu, -2.0 * pxl
    if dt is not None:
        lev = [(up, lo)] + [_surface_phi(h, g) for h in solver.hist]
        ptu = sum(c * a for c, (a, _) in zip(scheme.ct, lev)) / dt
        ptl = sum(c * b for c, (_, b) in zip(scheme.ct, lev)) / dt
        cpu -= 2.0 * ptu
        cpl -= 2.0 * ptl
    on = g.surf == WING
    dcp = np.where(on, cpl - cpu, 0.0)
    js = g.js
    b = g.b_n[js]
    dxi = g.dxi[:, None]
    cl = np.sum(dcp[:, js] * dxi, axis=0)
    x = g.x_nodes()[:, js]
    cm = -np.sum(dcp[:, js] * (x - x_ref) * b[None, :] * dxi, axis=0) / b**2
    dy = g.dy[js]
    area = float(np.sum(b * dy)) if s_ref is None else s_ref
    CL = float(np.sum(cl * b * dy) / area)
    CM = float(np.sum(cm * b**2 * dy) / (area * c_ref))
    return Loads(cp_up=cpu, cp_lo=cpl, cl=cl, cm=cm, CL=CL, CM=CM)


class HarmonicAccumulator:
    """First harmonic X1 = (2/N) sum x_n exp(-i omega t_n) over whole cycles of uniform samples."""

    def __init__(self, omega: float):
        self.omega = omega
        self.sums: dict[str, np.ndarray] = {}
        self.n = 0

    def add(self, t: float, **values) -> None:
        e = np.exp(-1j * self.omega * t)
        for k, v in values.items():
            v = np.asarray(v, dtype=float)
            if k in self.sums:
                self.sums[k] = self.sums[k] + v * e
            else:
                self.sums[k] = v * e
        self.n += 1

    def result(self) -> dict[str, np.ndarray]:
        return {k: 2.0 * s / self.n for k, s in self.sums.items()}
