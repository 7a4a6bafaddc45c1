"""Lifting surfaces placed side by side in one block's plane: the block's composite planform.

A block holds one or more surfaces in its plane z_b = 0 (e.g. the left horizontal tail, the
horizontal fuselage plate and the right horizontal tail). Each surface is a LiftingSurface in its
own frame (root at y_s = 0, span along +y_s) placed at its root leading edge (x_root, y_root) in
block coordinates and spanning toward +y_b (``side = +1``) or -y_b (``side = -1``, a mirror
image): y_b = y_root + side y_s, x_b = x_root + x_le(y_s) - x_le(0). The surfaces must tile one
span interval without gaps, with the leading edge and the chord continuous at each junction
(the sheared grid maps one chord line across the block; a jump there would fold it).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .errors import GeometryError
from .surface import LiftingSurface


@dataclass(frozen=True)
class PlacedSurface:
    name: str
    surface: LiftingSurface
    x_root: float       # block x of the root leading edge (length units)
    y_root: float       # block y of the root (length units)
    side: int = 1       # +1: spans toward +y_b; -1: toward -y_b
    n_span: int = 8     # span cells of the block grid on this surface

    @property
    def span(self) -> float:
        return float(self.surface.planform.semispan)

    @property
    def y_range(self) -> tuple[float, float]:
        a, b = self.y_root, self.y_root + self.side * self.span
        return (min(a, b), max(a, b))

    def local_y(self, y_b) -> np.ndarray:
        """Surface station y_s of block stations y_b (length units)."""
        return self.side * (np.asarray(y_b, float) - self.y_root)

    def x_le(self, y_b) -> np.ndarray:
        pf = self.surface.planform
        return self.x_root + pf.x_le_at(self.local_y(y_b)) - pf.x_le[0]

    def chord(self, y_b) -> np.ndarray:
        return self.surface.planform.chord_at(self.local_y(y_b))

    def dx_le(self, y_b) -> np.ndarray:
        return self.side * self.surface.planform.dx_le_dy(self.local_y(y_b))

    def dchord(self, y_b) -> np.ndarray:
        return self.side * self.surface.planform.dchord_dy(self.local_y(y_b))


class BlockPlanform:
    """The composite planform of a block's surfaces, in block coordinates scaled by ``c_ref``.

    Callables x_le(y), chord(y), dx_le(y), dchord(y) of the block span y (root chords), as the
    sheared grid takes them; at a junction the slopes are the mean of the two sides.
    """

    def __init__(self, surfaces: list[PlacedSurface], c_ref: float, block: str = "block"):
        if not surfaces:
            raise GeometryError(f"blocks.{block}.surfaces", "a block needs at least one lifting surface")
        self.c_ref = float(c_ref)
        self.surfaces = sorted(surfaces, key=lambda s: s.y_range[0])
        tol = 1e-9 * max(s.span for s in self.surfaces)
        for a, b in zip(self.surfaces[:-1], self.surfaces[1:]):
            ya, yb = a.y_range[1], b.y_range[0]
            where = f"blocks.{block}.surfaces: '{a.name}' and '{b.name}'"
            if abs(ya - yb) > tol:
                raise GeometryError(where, f"must adjoin in span (one ends at y = {ya:.6g}, the next starts at "
                                           f"{yb:.6g}); gaps and overlaps are not supported in one block")
            for what, fa, fb in (("leading edge x", a.x_le, b.x_le), ("chord", a.chord, b.chord)):
                va, vb = float(fa(np.array([ya]))[0]), float(fb(np.array([yb]))[0])
                if abs(va - vb) > 1e-6 * max(abs(va), abs(vb), 1.0):
                    raise GeometryError(where, f"the {what} must be continuous at their junction y = {ya:.6g} "
                                               f"({va:.6g} against {vb:.6g})")
        self.y_lo = self.surfaces[0].y_range[0] / self.c_ref
        self.y_hi = self.surfaces[-1].y_range[1] / self.c_ref
        self.edges = np.array([s.y_range[0] for s in self.surfaces] + [self.surfaces[-1].y_range[1]]) / self.c_ref

    def _pick(self, y) -> np.ndarray:
        y = np.asarray(y, float)
        k = np.searchsorted(self.edges, y, side="right") - 1
        return np.clip(k, 0, len(self.surfaces) - 1)

    def _eval(self, attr: str, y, scale: float, mean_at_junctions: bool):
        y = np.asarray(y, float)
        k = self._pick(y)
        yd = y * self.c_ref
        out = np.empty_like(y)
        for i, s in enumerate(self.surfaces):
            sel = k == i
            if np.any(sel):
                out[sel] = getattr(s, attr)(yd[sel]) / scale
        if mean_at_junctions and len(self.surfaces) > 1:
            for i in range(1, len(self.surfaces)):
                at = np.abs(y - self.edges[i]) <= 1e-12 * max(1.0, abs(self.edges[i]))
                if np.any(at):
                    a = getattr(self.surfaces[i - 1], attr)(yd[at]) / scale
                    b = getattr(self.surfaces[i], attr)(yd[at]) / scale
                    out[at] = 0.5 * (a + b)
        return out

    def x_le(self, y):
        return self._eval("x_le", y, self.c_ref, False)

    def chord(self, y):
        return self._eval("chord", y, self.c_ref, False)

    def dx_le(self, y):
        return self._eval("dx_le", y, 1.0, True)

    def dchord(self, y):
        return self._eval("dchord", y, 1.0, True)

    def span_faces(self, cluster_tip: float, clustered_unit) -> np.ndarray:
        """Span faces across the surfaces (root chords): each surface's cells clustered at the
        outer ends of the block's span (the tips), uniform at junctions; left surfaces mirror
        right ones exactly."""
        parts = []
        n_s = len(self.surfaces)
        for i, s in enumerate(self.surfaces):
            lo_end, hi_end = i == 0, i == n_s - 1
            # in the surface's own span (root -> tip): the tip is clustered if it is an outer end
            tip_outer = hi_end if s.side > 0 else lo_end
            u = clustered_unit(s.n_span, 0.0, cluster_tip if tip_outer else 0.0)
            y = (s.y_root + s.side * s.span * u) / self.c_ref
            parts.append(np.sort(y))
        faces = [parts[0]]
        for p in parts[1:]:
            faces.append(p[1:])
        out = np.concatenate(faces)
        out[0], out[-1] = self.y_lo, self.y_hi
        return out

    def surface_columns(self, y_nodes) -> dict:
        """Span node indices of each surface: {name: array of j}."""
        y = np.asarray(y_nodes, float)
        return {s.name: np.nonzero((y > s.y_range[0] / self.c_ref) & (y < s.y_range[1] / self.c_ref))[0]
                for s in self.surfaces}
