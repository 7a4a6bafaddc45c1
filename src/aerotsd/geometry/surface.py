"""Lifting surface: planform + sections + twist/incidence + control surfaces.

Conventions (see README.md in this folder): x aft, y out along the span, z up; positive incidence
and twist nose up; positive hinge rotation trailing edge down. Heights are in planform length units.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .errors import GeometryError, finite_float
from .planform import Planform
from .sections import Section, section_from_spec

__all__ = ["ControlSurface", "LiftingSurface", "GeometryError"]


def _finite(value, field: str, what: str) -> float:
    return finite_float(value, field, f"{what} (finite)")


@dataclass(frozen=True)
class ControlSurface:
    """Trailing-edge control surface hinged on a chord-fraction line.

    Parameters
    ----------
    name : str
        Unique name on its lifting surface (e.g. ``"flap"``).
    hinge_fraction : float or (float, float)
        Hinge chord fraction, 0 <= h < 1: constant, or (value at y_start, value at y_end) with the
        fraction linear in y between them. A constant fraction on a trapezoidal panel is a straight
        hinge line; a varying fraction on a tapered panel gives a slightly curved one.
    y_start, y_end : float
        Spanwise extent, 0 <= y_start < y_end <= semispan (planform length units).
    """

    name: str
    hinge_fraction: float | tuple[float, float]
    y_start: float
    y_end: float

    def __post_init__(self):
        if not (isinstance(self.name, str) and self.name.strip()):
            raise GeometryError("name", f"control surface name must be a non-empty string; got {self.name!r}")
        h = self.hinge_fraction
        if isinstance(h, (tuple, list, np.ndarray)):
            if len(h) != 2:
                raise GeometryError("hinge_fraction", f"must be a chord fraction or a pair (root, tip); got {h!r}")
            h = tuple(_finite(v, "hinge_fraction", "a chord fraction in [0, 1)") for v in h)
            values = h
        else:
            h = _finite(h, "hinge_fraction", "a chord fraction in [0, 1)")
            values = (h,)
        if not all(0.0 <= v < 1.0 for v in values):
            raise GeometryError("hinge_fraction", f"must be chord fractions in [0, 1); got {self.hinge_fraction!r}")
        y0 = _finite(self.y_start, "y_start", "a span station")
        y1 = _finite(self.y_end, "y_end", "a span station")
        if y0 < 0.0:
            raise GeometryError("y_start", f"must be >= 0 (root); got {y0!r}")
        if not y1 > y0:
            raise GeometryError("y_end", f"must be > y_start = {y0!r}; got {y1!r}")
        object.__setattr__(self, "hinge_fraction", h)
        object.__setattr__(self, "y_start", y0)
        object.__setattr__(self, "y_end", y1)

    def hinge_fraction_at(self, y) -> np.ndarray:
        """Hinge chord fraction at stations ``y`` (shape of y); held constant outside the span."""
        y = np.asarray(y, dtype=np.float64)
        if isinstance(self.hinge_fraction, tuple):
            h0, h1 = self.hinge_fraction
            eta = np.clip((y - self.y_start) / (self.y_end - self.y_start), 0.0, 1.0)
            return h0 + (h1 - h0) * eta
        return np.full_like(y, self.hinge_fraction)


@dataclass(frozen=True)
class LiftingSurface:
    """One lifting surface in its own mean plane z = 0.

    Parameters
    ----------
    planform : Planform
    root_section : Section (or a spec accepted by :func:`section_from_spec`)
    tip_section : Section, spec or None
        None: the root section everywhere. Otherwise half-thickness and camber (over chord) blend
        linearly in y from root (y = 0) to tip (y = semispan).
    twist_deg : (float, float)
        Twist at root and tip, deg, positive nose up, linear in y.
    incidence_deg : float
        Incidence added to the twist, deg, positive nose up.
    twist_axis : float
        Chord fraction of the rotation axis of twist and incidence.
    control_surfaces : tuple of ControlSurface
        Names unique, spans within [0, semispan].
    """

    planform: Planform
    root_section: Section
    tip_section: Section | None = None
    twist_deg: tuple[float, float] = (0.0, 0.0)
    incidence_deg: float = 0.0
    twist_axis: float = 0.25
    control_surfaces: tuple[ControlSurface, ...] = ()

    def __post_init__(self):
        if not isinstance(self.planform, Planform):
            raise GeometryError("planform", f"must be a Planform; got {type(self.planform).__name__}")
        for field in ("root_section", "tip_section"):
            sec = getattr(self, field)
            if sec is None and field == "tip_section":
                continue
            if isinstance(sec, (str, dict)):
                object.__setattr__(self, field, section_from_spec(sec, field=field))
            elif not isinstance(sec, Section):
                raise GeometryError(field, f"must be a Section or a section specification; got {sec!r}")
        tw = self.twist_deg
        if not (isinstance(tw, (tuple, list, np.ndarray)) and len(tw) == 2):
            raise GeometryError("twist_deg", f"must be a pair (root, tip) in degrees; got {tw!r}")
        object.__setattr__(self, "twist_deg", tuple(_finite(v, "twist_deg", "an angle in degrees") for v in tw))
        object.__setattr__(self, "incidence_deg", _finite(self.incidence_deg, "incidence_deg", "an angle in degrees"))
        object.__setattr__(self, "twist_axis", _finite(self.twist_axis, "twist_axis", "a chord fraction"))
        cs = tuple(self.control_surfaces)
        names = set()
        for c in cs:
            if not isinstance(c, ControlSurface):
                raise GeometryError("control_surfaces", f"must contain ControlSurface objects; got {c!r}")
            if c.name in names:
                raise GeometryError("control_surfaces", f"names must be unique; {c.name!r} appears twice")
            names.add(c.name)
            if c.y_end > self.planform.semispan * (1.0 + 1e-12):
                raise GeometryError(
                    "control_surfaces",
                    f"{c.name!r}: y_end must be <= semispan = {self.planform.semispan!r}; got {c.y_end!r}",
                )
        object.__setattr__(self, "control_surfaces", cs)

    # ---------------------------------------------------------------------------------------
    def contains(self, xc, y) -> np.ndarray:
        """True where (xc, y) lies on the surface: 0 <= xc <= 1 and 0 <= y <= semispan (broadcast)."""
        xc = np.asarray(xc, dtype=np.float64)
        y = np.asarray(y, dtype=np.float64)
        return (xc >= 0.0) & (xc <= 1.0) & (y >= 0.0) & (y <= self.planform.semispan)

    def theta(self, y) -> np.ndarray:
        """Local nose-up rotation, rad: radians(incidence + twist(y)), twist linear root -> tip."""
        y = np.asarray(y, dtype=np.float64)
        t0, t1 = self.twist_deg
        return np.radians(self.incidence_deg + t0 + (t1 - t0) * y / self.planform.semispan)

    def surface_z(self, xc, y) -> tuple[np.ndarray, np.ndarray]:
        """Upper and lower surface heights at chord fractions ``xc`` and stations ``y``.

        z_upper/lower = c(y) (camber +- half_thickness) - theta(y) (x - x_axis(y)),
        with x - x_axis = (xc - twist_axis) c(y) (small angles).

        Parameters
        ----------
        xc, y : array_like, broadcast together
            Chord fraction (dimensionless) and span station (planform length units).

        Returns
        -------
        z_upper, z_lower : ndarray, broadcast shape, planform length units
            The thickness/camber part is 0 off the surface (xc outside [0, 1] or y outside
            [0, semispan]); the rotation part is the linear field everywhere, so callers mask with
            :meth:`contains`. Control-surface deflections are not included (see :meth:`control_shape`).
        """
        xc, y = np.broadcast_arrays(np.asarray(xc, dtype=np.float64), np.asarray(y, dtype=np.float64))
        c = self.planform.chord_at(y)
        h = self.root_section.half_thickness(xc)
        zc = self.root_section.camber(xc)
        if self.tip_section is not None:
            eta = np.clip(y / self.planform.semispan, 0.0, 1.0)
            h = (1.0 - eta) * h + eta * self.tip_section.half_thickness(xc)
            zc = (1.0 - eta) * zc + eta * self.tip_section.camber(xc)
        on_span = (y >= 0.0) & (y <= self.planform.semispan)
        h = np.where(on_span, c * h, 0.0)
        zc = np.where(on_span, c * zc, 0.0)
        rigid = -self.theta(y) * (xc - self.twist_axis) * c
        return zc + h + rigid, zc - h + rigid

    def control_surface(self, name: str) -> ControlSurface:
        """The control surface called ``name``."""
        for c in self.control_surfaces:
            if c.name == name:
                return c
        have = [c.name for c in self.control_surfaces] or "none"
        raise GeometryError("name", f"no control surface {name!r}; this surface has: {have}")

    def control_shape(self, name: str, xc, y) -> np.ndarray:
        """Surface displacement per radian of hinge rotation (trailing edge down positive).

        z = -(x - x_hinge(y)) where x > x_hinge(y) and y_start <= y <= y_end, else 0; with
        x - x_hinge = (xc - h(y)) c(y). Planform length units per radian, broadcast shape of
        (xc, y). Like the rotation part of :meth:`surface_z` it is not cut at xc = 1: mask with
        :meth:`contains`.
        """
        cs = self.control_surface(name)
        xc, y = np.broadcast_arrays(np.asarray(xc, dtype=np.float64), np.asarray(y, dtype=np.float64))
        h = cs.hinge_fraction_at(y)
        active = (xc > h) & (y >= cs.y_start) & (y <= cs.y_end)
        return np.where(active, -(xc - h) * self.planform.chord_at(y), 0.0)
