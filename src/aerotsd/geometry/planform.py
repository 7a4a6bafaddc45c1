"""Piecewise-linear planform of one lifting surface (one side of the symmetry plane).

Stations ``y[0] = 0 < y[1] < ... < y[n-1] = semispan`` carry the leading-edge position ``x_le`` and
the chord; between stations both are linear (trapezoidal panels, panel ``k`` spans
``y[k] <= y <= y[k+1]``). Lengths are in any consistent unit (metres in case files).

Queries at y outside [0, semispan] extrapolate the root or tip panel linearly; there is no surface
there (use :meth:`aerotsd.geometry.LiftingSurface.contains`).
"""

from __future__ import annotations

import math
import tomllib
from dataclasses import dataclass
from importlib.resources import files

import numpy as np

from .errors import GeometryError, finite_float, positive_float

__all__ = ["Planform", "agard445_planform", "f5_wing_planform"]


def _positive(value, field: str, what: str) -> float:
    return positive_float(value, field, what)


def _finite(value, field: str, what: str) -> float:
    return finite_float(value, field, f"{what} (finite)")


@dataclass(frozen=True, eq=False)
class Planform:
    """Piecewise-linear planform.

    Parameters
    ----------
    y : array_like[n], n >= 2
        Spanwise stations, strictly increasing, ``y[0] = 0`` (root).
    x_le : array_like[n]
        Streamwise leading-edge position at the stations (x aft).
    chord : array_like[n]
        Chord at the stations, > 0.

    The arrays are stored as read-only float64 copies. With ``y`` strictly increasing and the chord
    positive at every station, the chord is positive everywhere between stations and the LE and TE
    lines are single-valued in y, so a panel can neither fold back nor cross itself: these checks
    are the whole of the self-intersection test.

    Raises
    ------
    GeometryError
        ``field`` is ``"y"``, ``"x_le"`` or ``"chord"``.
    """

    y: np.ndarray
    x_le: np.ndarray
    chord: np.ndarray

    def __post_init__(self):
        arrays = {}
        for name in ("y", "x_le", "chord"):
            raw = getattr(self, name)
            try:
                a = np.array(raw, dtype=np.float64)
            except (TypeError, ValueError):
                raise GeometryError(name, f"must be a 1-D sequence of finite numbers; got {raw!r}") from None
            if a.ndim != 1:
                raise GeometryError(name, f"must be a 1-D sequence of finite numbers; got shape {a.shape}")
            bad = np.flatnonzero(~np.isfinite(a))
            if bad.size:
                raise GeometryError(name, f"must be finite at every station; got {a[bad[0]]} at index {bad[0]}")
            arrays[name] = a
        y, chord = arrays["y"], arrays["chord"]
        if y.size < 2:
            raise GeometryError("y", f"needs at least 2 stations (root and tip); got {y.size}")
        for name in ("x_le", "chord"):
            if arrays[name].size != y.size:
                raise GeometryError(name, f"must have one value per y station ({y.size}); got {arrays[name].size}")
        if y[0] != 0.0:
            raise GeometryError("y", f"must start at the root, y[0] = 0; got y[0] = {y[0]:.12g}")
        steps = np.diff(y)
        if np.any(steps <= 0.0):
            k = int(np.flatnonzero(steps <= 0.0)[0])
            raise GeometryError(
                "y", f"must be strictly increasing; y[{k}] = {y[k]:.12g} >= y[{k + 1}] = {y[k + 1]:.12g}"
            )
        if np.any(chord <= 0.0):
            k = int(np.flatnonzero(chord <= 0.0)[0])
            raise GeometryError(
                "chord", f"must be > 0 at every station; got {chord[k]:.12g} at index {k} (y = {y[k]:.12g})"
            )
        for name, a in arrays.items():
            a.flags.writeable = False
            object.__setattr__(self, name, a)

    # -- evaluation -------------------------------------------------------------------------
    def _panel(self, y: np.ndarray) -> np.ndarray:
        """Index of the panel containing y; at a kink the outboard panel; root/tip panel outside."""
        k = np.searchsorted(self.y, y, side="right") - 1
        return np.clip(k, 0, self.y.size - 2)

    def _slope(self, values: np.ndarray, y) -> np.ndarray:
        y = np.asarray(y, dtype=np.float64)
        return (np.diff(values) / np.diff(self.y))[self._panel(y)]

    def _value(self, values: np.ndarray, y) -> np.ndarray:
        y = np.asarray(y, dtype=np.float64)
        k = self._panel(y)
        out = values[k] + (np.diff(values) / np.diff(self.y))[k] * (y - self.y[k])
        return np.where(y == self.y[-1], values[-1], out)  # exact at the tip station too

    def x_le_at(self, y) -> np.ndarray:
        """Leading-edge x at stations ``y`` (any shape); length units."""
        return self._value(self.x_le, y)

    def chord_at(self, y) -> np.ndarray:
        """Chord at stations ``y`` (any shape); length units."""
        return self._value(self.chord, y)

    def x_te_at(self, y) -> np.ndarray:
        """Trailing-edge x at stations ``y`` (any shape); length units."""
        return self.x_le_at(y) + self.chord_at(y)

    def x_at(self, xc, y) -> np.ndarray:
        """Streamwise x of chord fraction ``xc`` at station ``y`` (broadcast together)."""
        return self.x_le_at(y) + np.asarray(xc, dtype=np.float64) * self.chord_at(y)

    def dx_le_dy(self, y) -> np.ndarray:
        """d x_le / dy: slope of the panel containing y (at a kink, the outboard panel's)."""
        return self._slope(self.x_le, y)

    def dchord_dy(self, y) -> np.ndarray:
        """d chord / dy: slope of the panel containing y (at a kink, the outboard panel's)."""
        return self._slope(self.chord, y)

    # -- integral properties ----------------------------------------------------------------
    @property
    def n_panels(self) -> int:
        return self.y.size - 1

    @property
    def semispan(self) -> float:
        """Tip station y[-1]; length units."""
        return float(self.y[-1])

    @property
    def area(self) -> float:
        """Area of this (one-side) surface, integral of the chord over 0 <= y <= semispan."""
        return float(np.sum(0.5 * (self.chord[1:] + self.chord[:-1]) * np.diff(self.y)))

    @property
    def aspect_ratio(self) -> float:
        """Full-span aspect ratio (2 s)^2 / (2 S) = 2 s^2 / S, S the one-side area."""
        return 2.0 * self.semispan**2 / self.area

    @property
    def panel_aspect_ratio(self) -> float:
        """Aspect ratio of the one-side panel, s^2 / S (half the full-span value; AGARD 445.6: 1.644)."""
        return self.semispan**2 / self.area

    @property
    def taper_ratio(self) -> float:
        """Tip chord / root chord."""
        return float(self.chord[-1] / self.chord[0])

    @property
    def mean_aerodynamic_chord(self) -> float:
        """(1/S) * integral of c^2 dy, exact for linear chord in each panel; length units."""
        c0, c1 = self.chord[:-1], self.chord[1:]
        return float(np.sum(np.diff(self.y) * (c0 * c0 + c0 * c1 + c1 * c1) / 3.0) / self.area)

    def sweep_deg(self, chord_fraction: float, panel: int = 0) -> float:
        """Sweep angle (deg, positive swept back) of the constant-chord-fraction line of one panel."""
        if not (isinstance(panel, (int, np.integer)) and 0 <= panel < self.n_panels):
            raise GeometryError("panel", f"must be an integer panel index 0..{self.n_panels - 1}; got {panel!r}")
        f = _finite(chord_fraction, "chord_fraction", "a chord fraction")
        dy = self.y[panel + 1] - self.y[panel]
        dx = (self.x_le[panel + 1] - self.x_le[panel]) + f * (self.chord[panel + 1] - self.chord[panel])
        return math.degrees(math.atan2(dx, dy))

    def sweep_le_deg(self, panel: int = 0) -> float:
        """Leading-edge sweep angle (deg) of one panel."""
        return self.sweep_deg(0.0, panel)

    # -- constructors -----------------------------------------------------------------------
    @classmethod
    def trapezoid(
        cls,
        root_chord: float,
        tip_chord: float,
        semispan: float,
        *,
        sweep_le_deg: float | None = None,
        tip_le_x: float | None = None,
        sweep_deg_at: tuple[float, float] | None = None,
        x_le_root: float = 0.0,
    ) -> "Planform":
        """Single trapezoidal panel.

        The sweep is given by at most one of ``sweep_le_deg`` (LE sweep, deg), ``tip_le_x`` (x of
        the tip leading edge, same frame as ``x_le_root``) or ``sweep_deg_at = (fraction, deg)``
        (sweep of a chord-fraction line, e.g. ``(0.25, 45.0)``); none of them means an unswept LE.
        """
        cr = _positive(root_chord, "root_chord", "a length")
        ct = _positive(tip_chord, "tip_chord", "a length")
        s = _positive(semispan, "semispan", "a length")
        x0 = _finite(x_le_root, "x_le_root", "a length")
        options = {"sweep_le_deg": sweep_le_deg, "tip_le_x": tip_le_x, "sweep_deg_at": sweep_deg_at}
        given = [k for k, v in options.items() if v is not None]
        if len(given) > 1:
            raise GeometryError(given[1], f"give at most one of {', '.join(options)}; got {given}")
        if tip_le_x is not None:
            x1 = _finite(tip_le_x, "tip_le_x", "a length")
        elif sweep_deg_at is not None:
            try:
                f, deg = (float(v) for v in sweep_deg_at)
            except (TypeError, ValueError):
                raise GeometryError(
                    "sweep_deg_at", f"must be a pair (chord fraction, sweep deg); got {sweep_deg_at!r}"
                ) from None
            f = _finite(f, "sweep_deg_at", "a chord fraction")
            # x_le(s) + f c_t - (x_le(0) + f c_r) = s tan(sweep of the f line)
            x1 = x0 + s * math.tan(math.radians(_sweep(deg, "sweep_deg_at"))) - f * (ct - cr)
        else:
            deg = 0.0 if sweep_le_deg is None else _sweep(sweep_le_deg, "sweep_le_deg")
            x1 = x0 + s * math.tan(math.radians(deg))
        return cls(y=np.array([0.0, s]), x_le=np.array([x0, x1]), chord=np.array([cr, ct]))

    @classmethod
    def from_aspect_ratio(
        cls, aspect_ratio: float, taper_ratio: float, sweep_le_deg: float, root_chord: float = 1.0
    ) -> "Planform":
        """Trapezoid from the full-span aspect ratio A = (2 s)^2 / (2 S), the taper ratio lambda and the
        LE sweep: semispan s = A c_r (1 + lambda) / 4, tip chord lambda c_r, root LE at x = 0."""
        ar = _positive(aspect_ratio, "aspect_ratio", "a full-span aspect ratio")
        lam = _positive(taper_ratio, "taper_ratio", "a taper ratio (tip/root chord)")
        cr = _positive(root_chord, "root_chord", "a length")
        return cls.trapezoid(cr, lam * cr, ar * cr * (1.0 + lam) / 4.0, sweep_le_deg=sweep_le_deg)

    def scaled(self, factor: float) -> "Planform":
        """All lengths (y, x_le, chord) multiplied by ``factor`` > 0, e.g. 1/c_r to nondimensionalise."""
        f = _positive(factor, "factor", "a scale factor")
        return Planform(y=self.y * f, x_le=self.x_le * f, chord=self.chord * f)

    def __repr__(self) -> str:
        return f"Planform(y={self.y.tolist()}, x_le={self.x_le.tolist()}, chord={self.chord.tolist()})"


def _sweep(deg, field: str) -> float:
    d = _finite(deg, field, "a sweep angle in degrees")
    if not -90.0 < d < 90.0:
        raise GeometryError(field, f"sweep must be in (-90, 90) deg; got {deg!r}")
    return d


def agard445_planform() -> Planform:
    """AGARD 445.6 wing planform in metres, from ``data/agard445/planform.toml`` (Yates, NASA
    TM-100492, 1987; AGARD R-765): root chord 0.5587, tip chord 0.3682, semispan 0.762, tip LE at
    x = 0.8094 (quarter-chord sweep 45 deg)."""
    text = files("aerotsd").joinpath("data/agard445/planform.toml").read_text()
    d = tomllib.loads(text)
    return Planform.trapezoid(d["root_chord"], d["tip_chord"], d["semispan"], tip_le_x=d["tip_le_x"])


def f5_wing_planform(root_chord: float = 1.0) -> Planform:
    """F-5 wing planform as given in the seed: full-span aspect ratio 3.16, taper ratio 0.28, LE
    sweep 31.9 deg; lengths in units of ``root_chord`` (semispan = 1.0112 c_r)."""
    return Planform.from_aspect_ratio(3.16, 0.28, 31.9, root_chord=root_chord)
