"""Flow tangency on the mean plane (notes §5.1) and the shape functions of prescribed motions.

phi_z(x, y, 0+-, t) = f+-_x + f+-_t with
f+-(x, y, t) = z+-(x, y) - alpha (x - x_ref) + sum_r q_r(t) h_r(x, y)
Slopes are cell averages (f(x_{i+1/2}) - f(x_{i-1/2})) / dx, so the round leading edge gives a
finite flux; h_r is taken at the nodes for the f_t term. Heights are in root chords.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..grid.sheared import WING, ShearedGrid


@dataclass(frozen=True)
class Shape:
    """A motion shape function on the surface nodes of a block.

    h[ni, nj]: deflection (root chords, positive +z_b) per unit generalised coordinate;
    slope[ni, nj]: its cell-averaged x-derivative; both zero off the surface.
    """

    name: str
    h: np.ndarray
    slope: np.ndarray


def _cell_average_slope(grid: ShearedGrid, zfun) -> np.ndarray:
    """(z(xi_{i+1/2}) - z(xi_{i-1/2})) / (b dxi) on surface nodes; zfun(xc[ni+1,nj], y[nj]) -> z."""
    xc = np.broadcast_to(grid.xi_f[:, None], (grid.ni + 1, grid.nj))
    z = zfun(xc, np.broadcast_to(grid.y[None, :], xc.shape))
    slope = np.diff(z, axis=0) / (grid.b_n[None, :] * grid.dxi[:, None])
    return np.where(grid.surf == WING, slope, 0.0)


def surface_slopes(grid: ShearedGrid, surface, c_ref: float) -> tuple[np.ndarray, np.ndarray]:
    """Static slopes dz+/dx, dz-/dx [ni, nj] of a LiftingSurface (planform units, scaled by c_ref)."""
    def side(k):
        return lambda xc, y: surface.surface_z(xc, y * c_ref)[k] / c_ref
    return _cell_average_slope(grid, side(0)), _cell_average_slope(grid, side(1))


def _on_surface(grid: ShearedGrid, values: np.ndarray) -> np.ndarray:
    return np.where(grid.surf == WING, values, 0.0)


def pitch_shape(grid: ShearedGrid, x_axis: float, name: str = "pitch") -> Shape:
    """Rigid pitch, nose up per radian about x = x_axis (root chords): h = -(x - x_axis)."""
    x = grid.x_nodes()
    return Shape(name, _on_surface(grid, -(x - x_axis)), _on_surface(grid, -np.ones_like(x)))


def plunge_shape(grid: ShearedGrid, name: str = "plunge") -> Shape:
    """Rigid plunge, positive up, per root chord."""
    one = np.ones((grid.ni, grid.nj))
    return Shape(name, _on_surface(grid, one), np.zeros_like(one))


def control_shape(grid: ShearedGrid, surface, control: str, c_ref: float) -> Shape:
    """Hinge rotation of a control surface, per radian, trailing edge down."""
    def z(xc, y):
        return surface.control_shape(control, xc, y * c_ref) / c_ref
    xc_n = np.broadcast_to(grid.xi[:, None], (grid.ni, grid.nj))
    h = z(xc_n, np.broadcast_to(grid.y[None, :], xc_n.shape))
    return Shape(f"control:{control}", _on_surface(grid, h), _cell_average_slope(grid, z))


def function_shape(grid: ShearedGrid, name: str, hfun) -> Shape:
    """A shape given as a function h(x, y) in root chords (e.g. a splined mode shape)."""
    def z(xc, y):
        x = grid.a_n[None, :] + grid.b_n[None, :] * xc
        return hfun(x, y)
    xc_n = np.broadcast_to(grid.xi[:, None], (grid.ni, grid.nj))
    h = z(xc_n, np.broadcast_to(grid.y[None, :], xc_n.shape))
    return Shape(name, _on_surface(grid, h), _cell_average_slope(grid, z))


class SurfaceCondition:
    """Assembles w+- = f+-_x + f+-_t on the surface of one block at a time level."""

    def __init__(self, grid: ShearedGrid, slope_up: np.ndarray, slope_lo: np.ndarray, alpha: float,
                 shapes: list[Shape] | None = None):
        self.grid = grid
        self.base_up = _on_surface(grid, slope_up - alpha)
        self.base_lo = _on_surface(grid, slope_lo - alpha)
        self.shapes = list(shapes or [])

    def evaluate(self, q: np.ndarray | None = None, qdot: np.ndarray | None = None):
        """(w_up, w_lo)[ni, nj] for generalised coordinates q and rates qdot (one per shape)."""
        wu, wl = self.base_up.copy(), self.base_lo.copy()
        if self.shapes:
            q = np.zeros(len(self.shapes)) if q is None else np.asarray(q, float)
            qdot = np.zeros(len(self.shapes)) if qdot is None else np.asarray(qdot, float)
            for s, qi, qdi in zip(self.shapes, q, qdot):
                extra = qi * s.slope + qdi * s.h
                wu += extra
                wl += extra
        return wu, wl
