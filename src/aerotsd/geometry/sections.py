"""Airfoil sections: half-thickness and camber distributions in chord fractions.

Every section maps chord fractions ``xc`` (any shape, float64) to

* ``half_thickness(xc)`` = (t/2)/c >= 0, the thickness ordinate over chord;
* ``camber(xc)`` = z_c/c, the mean-line ordinate over chord;

both exactly 0 outside 0 <= xc <= 1 (NaN in gives NaN out). The upper and lower surfaces in the
small-disturbance sense are ``camber +- half_thickness`` at the same chord fraction: thickness is
added vertically, not normal to the mean line as in Abbott & von Doenhoff's construction, which is
the consistent order for the TSD mean-plane tangency condition.

Values are finite everywhere, including the leading edge; the slope of a round leading edge is
singular (~ 1/sqrt(xc)), which the solver handles with cell-averaged slopes (differences of these
functions between cell faces).

String and dict specifications (as in case files) go through :func:`section_from_spec`, which is
driven by the :data:`SPEC_FORMS` table over the :data:`SECTIONS` registry.
"""

from __future__ import annotations

import copy
import re
from dataclasses import dataclass
from functools import lru_cache
from importlib.resources import files
from pathlib import Path
from typing import Any, Callable

import numpy as np
from scipy.interpolate import PchipInterpolator

from .errors import GeometryError, finite_float

__all__ = [
    "Section",
    "NACA4Section",
    "TableSection",
    "BiconvexSection",
    "FlatPlateSection",
    "naca4",
    "naca65a",
    "biconvex",
    "flat_plate",
    "table_section",
    "load_table_section",
    "section_from_spec",
    "SECTIONS",
    "SPEC_FORMS",
    "SpecForm",
]


# --------------------------------------------------------------------------------------------
# Base class
# --------------------------------------------------------------------------------------------
class Section:
    """Base class of all sections.

    Subclasses implement ``_raw_half_thickness`` and ``_raw_camber`` for chord fractions already
    restricted to [0, 1]; this class applies the thickness scale, the zero outside [0, 1], the
    non-negativity of the half-thickness (round-off only) and NaN propagation.

    Attributes
    ----------
    name : str
        Human-readable designation, e.g. ``"NACA 0012"``.
    thickness_scale : float
        Factor applied to the thickness distribution (1 for the section as constructed).
    """

    name: str
    thickness_scale: float

    def __init__(self, name: str, thickness_scale: float = 1.0):
        self.name = name
        self.thickness_scale = float(thickness_scale)

    # -- to implement -----------------------------------------------------------------------
    def _raw_half_thickness(self, xc: np.ndarray) -> np.ndarray:
        raise NotImplementedError

    def _raw_camber(self, xc: np.ndarray) -> np.ndarray:
        raise NotImplementedError

    # -- public API -------------------------------------------------------------------------
    def half_thickness(self, xc: np.ndarray) -> np.ndarray:
        """Half-thickness over chord, (t/2)/c, at chord fractions ``xc``.

        Parameters
        ----------
        xc : array_like, any shape
            Chord fraction (x - x_le)/c; dimensionless.

        Returns
        -------
        ndarray, float64, shape of ``xc``
            >= 0 on [0, 1], exactly 0 outside.
        """
        xc, inside, q = _domain(xc)
        h = np.maximum(self.thickness_scale * self._raw_half_thickness(q), 0.0)
        return _outside_zero(xc, inside, h)

    def camber(self, xc: np.ndarray) -> np.ndarray:
        """Mean-line ordinate over chord, z_c/c, at chord fractions ``xc`` (shape of ``xc``);
        exactly 0 outside [0, 1]."""
        xc, inside, q = _domain(xc)
        return _outside_zero(xc, inside, self._raw_camber(q))

    def scaled(self, factor: float) -> "Section":
        """The same section with its thickness multiplied by ``factor`` (>= 0); camber unchanged.

        E.g. ``naca65a(4).scaled(1.2)`` is the 65A004.8 thickness distribution.
        """
        factor = _finite_float(factor, "factor", "a finite number >= 0")
        if factor < 0.0:
            raise GeometryError("factor", f"thickness scale factor must be >= 0; got {factor!r}")
        new = copy.copy(self)
        new.thickness_scale = self.thickness_scale * factor
        new.name = f"{self.name} (thickness x{factor:g})"
        return new

    def __repr__(self) -> str:
        return f"<{type(self).__name__} {self.name!r}>"


def _domain(xc) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """xc as float64, the mask 0 <= xc <= 1, and xc with points outside replaced by 0."""
    xc = np.asarray(xc, dtype=np.float64)
    inside = (xc >= 0.0) & (xc <= 1.0)
    return xc, inside, np.where(inside, xc, 0.0)


def _outside_zero(xc: np.ndarray, inside: np.ndarray, values: np.ndarray) -> np.ndarray:
    out = np.where(inside, values, 0.0)
    return np.where(np.isnan(xc), np.nan, out)


def _finite_float(value, field: str, allowed: str) -> float:
    return finite_float(value, field, allowed)



# --------------------------------------------------------------------------------------------
# NACA 4-digit
# --------------------------------------------------------------------------------------------
# Thickness polynomial, Abbott & von Doenhoff (1959), Theory of Wing Sections, sec. 6.4:
#   y_t/c = (t/0.2) (0.29690 sqrt(x) - 0.12600 x - 0.35160 x^2 + 0.28430 x^3 - 0.10150 x^4),
# leading-edge radius r_t = 1.1019 t^2. The last coefficient -0.1015 leaves a finite trailing
# edge (y_t(1)/c = 0.0105 t); the common closed-TE variant uses -0.1036, with which the five
# coefficients sum to zero (it is not in Abbott & von Doenhoff).
_NACA4_A = (0.2969, -0.1260, -0.3516, 0.2843)
_NACA4_A4_OPEN = -0.1015
_NACA4_A4_CLOSED = -0.1036


class NACA4Section(Section):
    """NACA 4-digit section (Abbott & von Doenhoff 1959, sec. 6.4).

    Parameters
    ----------
    m : float
        Maximum camber over chord (first digit / 100).
    p : float
        Chord fraction of maximum camber (second digit / 10); ignored when m = 0.
    t : float
        Thickness ratio t/c (last two digits / 100).
    closed_te : bool
        Use the closed-trailing-edge coefficient -0.1036 instead of -0.1015.
    """

    def __init__(self, m: float, p: float, t: float, closed_te: bool = True, name: str = ""):
        super().__init__(name or f"NACA 4-digit m={m:g} p={p:g} t={t:g}")
        self.m, self.p, self.t = float(m), float(p), float(t)
        self.closed_te = bool(closed_te)

    def _raw_half_thickness(self, xc):
        a0, a1, a2, a3 = _NACA4_A
        a4 = _NACA4_A4_CLOSED if self.closed_te else _NACA4_A4_OPEN
        poly = a0 * np.sqrt(xc) + xc * (a1 + xc * (a2 + xc * (a3 + xc * a4)))
        h = 5.0 * self.t * poly
        if self.closed_te:
            # The coefficients sum to zero exactly, the floating-point sum only to ~1e-17.
            h = np.where(xc == 1.0, 0.0, h)
        return h

    def _raw_camber(self, xc):
        m, p = self.m, self.p
        if m == 0.0:
            return np.zeros_like(xc)
        # Abbott & von Doenhoff (1959) sec. 6.4: two parabolic arcs meeting at x = p.
        fore = m / p**2 * (2.0 * p * xc - xc**2)
        aft = m / (1.0 - p) ** 2 * ((1.0 - 2.0 * p) + 2.0 * p * xc - xc**2)
        return np.where(xc <= p, fore, aft)


def naca4(code: str, closed_te: bool = True) -> NACA4Section:
    """NACA 4-digit section from its designation, e.g. ``"0012"`` or ``"2412"``.

    Digit 1: maximum camber in % chord; digit 2: its position in tenths of chord; digits 3-4:
    thickness in % chord (Abbott & von Doenhoff 1959, sec. 6.4). ``closed_te`` selects the
    closed-trailing-edge thickness coefficient (-0.1036) instead of the original (-0.1015).
    """
    code = str(code).strip()
    if not re.fullmatch(r"\d{4}", code):
        raise GeometryError("code", f"NACA 4-digit code must be four digits like '0012' or '2412'; got {code!r}")
    m, p, t = int(code[0]) / 100.0, int(code[1]) / 10.0, int(code[2:]) / 100.0
    if m > 0.0 and p == 0.0:
        raise GeometryError(
            "code", f"a cambered NACA 4-digit section needs a camber position digit 1-9; got {code!r}"
        )
    if t == 0.0:
        raise GeometryError("code", f"thickness digits must be 01-99 (use 'flat plate' for zero); got {code!r}")
    return NACA4Section(m, p, t, closed_te=closed_te, name=f"NACA {code}")


# --------------------------------------------------------------------------------------------
# Tabulated sections (user tables and the NACA 65A series)
# --------------------------------------------------------------------------------------------
class TableSection(Section):
    """Section defined by ordinates at chord stations.

    Half-thickness and camber are interpolated in s = sqrt(xc) with a monotone piecewise cubic
    (Fritsch-Carlson PCHIP, scipy's ``PchipInterpolator``): a round nose, h ~ sqrt(xc), becomes
    h ~ s, which a cubic in s represents well; the monotone scheme adds no wiggles and keeps the
    interpolant between neighbouring table values (so h >= 0). Table points are reproduced
    exactly (to round-off).

    Attributes
    ----------
    xc, z_upper, z_lower : ndarray[n]
        The table as given (over chord), read-only, before ``thickness_scale`` (for
        ``naca65a(4.8)`` these are the 65A004 ordinates, scaled on evaluation by 1.2).
    """

    def __init__(self, xc: np.ndarray, z_upper: np.ndarray, z_lower: np.ndarray, name: str = "table"):
        super().__init__(name)
        self.xc, self.z_upper, self.z_lower = xc, z_upper, z_lower
        s = np.sqrt(xc)
        self._h = PchipInterpolator(s, 0.5 * (z_upper - z_lower), extrapolate=False)
        self._c = PchipInterpolator(s, 0.5 * (z_upper + z_lower), extrapolate=False)

    def _raw_half_thickness(self, xc):
        return self._h(np.sqrt(xc))

    def _raw_camber(self, xc):
        return self._c(np.sqrt(xc))


def _table_array(values, field: str) -> np.ndarray:
    try:
        a = np.array(values, dtype=np.float64)
    except (TypeError, ValueError):
        raise GeometryError(field, "must be a 1-D sequence of finite numbers") from None
    if a.ndim != 1:
        raise GeometryError(field, f"must be a 1-D sequence of finite numbers; got shape {a.shape}")
    bad = np.flatnonzero(~np.isfinite(a))
    if bad.size:
        raise GeometryError(field, f"must be finite; got {a[bad[0]]:.12g} at index {bad[0]}")
    return a


def table_section(xc, z_upper, z_lower, name: str = "table") -> TableSection:
    """Section from user ordinates (over chord) at common chord stations.

    Parameters
    ----------
    xc : array_like[n], n >= 2
        Chord fractions, strictly increasing from 0 to 1 (end values within 1e-9, then set exactly).
    z_upper, z_lower : array_like[n]
        Upper and lower surface ordinates over chord, finite, ``z_upper >= z_lower``.
    name : str
        Designation used in messages and outputs.

    Camber = (z_upper + z_lower)/2 and half-thickness = (z_upper - z_lower)/2 are interpolated as
    described in :class:`TableSection`.
    """
    xc = _table_array(xc, "x")
    zu = _table_array(z_upper, "z_upper")
    zl = _table_array(z_lower, "z_lower")
    if xc.size < 2:
        raise GeometryError("x", f"needs at least 2 stations from 0 to 1; got {xc.size}")
    for f, a in (("z_upper", zu), ("z_lower", zl)):
        if a.shape != xc.shape:
            raise GeometryError(f, f"must have one value per x station ({xc.size}); got {a.size}")
    if abs(xc[0]) > 1e-9 or abs(xc[-1] - 1.0) > 1e-9:
        raise GeometryError("x", f"must run from 0 to 1 (chord fractions); got {xc[0]:.12g} .. {xc[-1]:.12g}")
    xc[0], xc[-1] = 0.0, 1.0
    steps = np.diff(xc)
    if np.any(steps <= 0.0):
        k = int(np.flatnonzero(steps <= 0.0)[0])
        raise GeometryError(
            "x", f"must be strictly increasing; x[{k}] = {xc[k]:.12g} >= x[{k + 1}] = {xc[k + 1]:.12g}"
        )
    if np.any(zu < zl):
        k = int(np.flatnonzero(zu < zl)[0])
        raise GeometryError("z_upper", f"must be >= z_lower at every station; not at x = {xc[k]:.12g}")
    for a in (xc, zu, zl):
        a.flags.writeable = False
    return TableSection(xc, zu, zl, name=name)


_TABLE_X_COLUMNS = ("x", "xc", "x_over_c")
_TABLE_H_COLUMNS = ("half_thickness", "half_thickness_over_c")


def load_table_section(path: str | Path, name: str | None = None) -> TableSection:
    """Read a section table from a CSV file with a header row ('#' starts a comment line).

    Columns: an x column (``x``, ``xc`` or ``x_over_c``) and either ``z_upper`` and ``z_lower``,
    or one half-thickness column (``half_thickness`` or ``half_thickness_over_c``) for a symmetric
    section (the layout of the shipped ``data/agard445/naca65a004.csv``). Values over chord.
    """
    path = Path(path)
    try:
        lines = [ln for ln in path.read_text().splitlines() if ln.strip() and not ln.lstrip().startswith("#")]
    except OSError as exc:
        raise GeometryError("table", f"cannot read section table file {str(path)!r}: {exc.strerror}") from None
    header = [h.strip().lower() for h in lines[0].split(",")] if lines else []
    try:
        data = np.array([[float(v) for v in ln.split(",")] for ln in lines[1:]], dtype=np.float64)
    except ValueError:
        raise GeometryError("table", f"{str(path)!r}: every row after the header must be numbers") from None
    if data.ndim != 2 or data.shape[1] != len(header):
        raise GeometryError("table", f"{str(path)!r}: every row must have the {len(header)} header columns")
    col = {h: data[:, k] for k, h in enumerate(header)}
    xname = next((h for h in _TABLE_X_COLUMNS if h in col), None)
    hname = next((h for h in _TABLE_H_COLUMNS if h in col), None)
    if xname is None or not ({"z_upper", "z_lower"} <= col.keys() or hname):
        raise GeometryError(
            "table",
            f"{str(path)!r}: header must have an x column ({', '.join(_TABLE_X_COLUMNS)}) and either "
            f"z_upper,z_lower or one of {', '.join(_TABLE_H_COLUMNS)}; got {header}",
        )
    if {"z_upper", "z_lower"} <= col.keys():
        zu, zl = col["z_upper"], col["z_lower"]
    else:
        zu, zl = col[hname], -col[hname]
    return table_section(col[xname], zu, zl, name=name or path.stem)


@lru_cache(maxsize=1)
def _naca65a004() -> TableSection:
    # Ordinates of AGARD R-765 (AD-A199 433), shipped with provenance in data/agard445/.
    path = files("aerotsd").joinpath("data/agard445/naca65a004.csv")
    with path.open("r") as fh:  # works for zipped installs too
        text = fh.read()
    rows = [ln for ln in text.splitlines() if ln.strip() and not ln.startswith("#")][1:]
    x, h = np.array([[float(v) for v in ln.split(",")] for ln in rows]).T
    return table_section(x, h, -h, name="NACA 65A004")


def naca65a(thickness_percent: float) -> Section:
    """Symmetric NACA 65A0xx section from the shipped NACA 65A004 ordinates (AGARD R-765),
    thickness scaled linearly: ``naca65a(4.8)`` is 4.8/4 = 1.2 x the 65A004 ordinates (the F-5
    wing's 65A004.8). The table's trailing-edge value is 0.00009 (not closed).

    Parameters
    ----------
    thickness_percent : float
        Maximum thickness in % chord, > 0.
    """
    t = _finite_float(thickness_percent, "thickness_percent", "a thickness in % chord, > 0")
    if t <= 0.0:
        raise GeometryError("thickness_percent", f"must be > 0 (% chord); got {thickness_percent!r}")
    base = _naca65a004()
    out = copy.copy(base)
    out.thickness_scale = t / 4.0
    whole, _, frac = f"{t:g}".partition(".")
    out.name = f"NACA 65A0{whole.zfill(2)}" + (f".{frac}" if frac else "")
    return out


# --------------------------------------------------------------------------------------------
# Biconvex and flat plate
# --------------------------------------------------------------------------------------------
class BiconvexSection(Section):
    """Symmetric parabolic-arc (biconvex) section: half_thickness = 2 t xc (1 - xc), so the
    maximum thickness is t at mid-chord and the LE/TE half-angle slope is 2t."""

    def __init__(self, thickness: float, name: str = ""):
        super().__init__(name or f"biconvex {100.0 * thickness:g}%")
        self.thickness = float(thickness)

    def _raw_half_thickness(self, xc):
        return 2.0 * self.thickness * xc * (1.0 - xc)

    def _raw_camber(self, xc):
        return np.zeros_like(xc)


def biconvex(thickness: float) -> BiconvexSection:
    """Parabolic-arc section with thickness ratio ``thickness`` = t/c, 0 < t < 1 (a fraction,
    not a percentage: 5 % is 0.05)."""
    t = _finite_float(thickness, "thickness", "a thickness ratio t/c with 0 < t < 1")
    if not 0.0 < t < 1.0:
        raise GeometryError(
            "thickness", f"must be a thickness ratio t/c with 0 < t < 1 (5 % is 0.05); got {thickness!r}"
        )
    return BiconvexSection(t)


class FlatPlateSection(Section):
    """Zero thickness, zero camber."""

    def __init__(self):
        super().__init__("flat plate")

    def _raw_half_thickness(self, xc):
        return np.zeros_like(xc)

    def _raw_camber(self, xc):
        return np.zeros_like(xc)


def flat_plate() -> FlatPlateSection:
    """Flat plate: zero thickness and camber."""
    return FlatPlateSection()


# --------------------------------------------------------------------------------------------
# Registry and specification parser
# --------------------------------------------------------------------------------------------
SECTIONS: dict[str, Callable[..., Section]] = {
    "naca4": naca4,
    "naca65a": naca65a,
    "biconvex": biconvex,
    "flat_plate": flat_plate,
    "table": table_section,
}
"""Registry: section kind -> constructor. Each kind has at least one entry in :data:`SPEC_FORMS`."""


@dataclass(frozen=True)
class SpecForm:
    """One accepted form of a section specification.

    ``parse(spec, base_dir)`` returns the keyword arguments for ``SECTIONS[kind]`` when ``spec`` is of
    this form, else None; it raises :class:`GeometryError` when the form matches but a value is bad.
    """

    kind: str
    syntax: str
    examples: tuple
    parse: Callable[[Any, Path | None], dict | None]


def _norm(spec) -> str | None:
    return " ".join(spec.lower().split()) if isinstance(spec, str) else None


def _parse_naca4(spec, base_dir):
    m = re.fullmatch(r"naca ?(\d{4})", _norm(spec) or "")
    return {"code": m.group(1)} if m else None


def _parse_naca65a(spec, base_dir):
    m = re.fullmatch(r"naca ?65a-?(\d)(\d{2}(?:\.\d+)?)", _norm(spec) or "")
    if not m:
        return None
    if m.group(1) != "0":
        raise GeometryError(
            "section", f"only symmetric NACA 65A0xx sections are available (design lift digit 0); got {spec!r}"
        )
    return {"thickness_percent": float(m.group(2))}


def _parse_biconvex(spec, base_dir):
    m = re.fullmatch(r"biconvex ?([0-9]*\.?[0-9]+(?:e[-+]?\d+)?) ?(%?)", _norm(spec) or "")
    if not m:
        return None
    t = float(m.group(1)) / (100.0 if m.group(2) else 1.0)
    return {"thickness": t}


def _parse_flat_plate(spec, base_dir):
    return {} if re.fullmatch(r"flat[ _-]?plate", _norm(spec) or "") else None


def _parse_table(spec, base_dir):
    if not (isinstance(spec, dict) and "table" in spec):
        return None
    extra = set(spec) - {"table", "name"}
    if extra:
        raise GeometryError(
            "section", f"a table section takes the keys 'table' and optional 'name'; got extra {sorted(extra)}"
        )
    table, name = spec["table"], spec.get("name")
    if isinstance(table, (str, Path)):
        path = Path(table)
        if not path.is_absolute() and base_dir is not None:
            path = Path(base_dir) / path
        s = load_table_section(path, name=name)
        return {"xc": s.xc, "z_upper": s.z_upper, "z_lower": s.z_lower, "name": s.name}
    if isinstance(table, dict):
        keys = set(table)
        if keys != {"x", "z_upper", "z_lower"}:
            raise GeometryError(
                "section.table", f"an inline table needs exactly the keys x, z_upper, z_lower; got {sorted(keys)}"
            )
        return {"xc": table["x"], "z_upper": table["z_upper"], "z_lower": table["z_lower"], "name": name or "table"}
    raise GeometryError(
        "section.table", f"must be a CSV file name or a mapping with x, z_upper, z_lower; got {table!r}"
    )


SPEC_FORMS: tuple[SpecForm, ...] = (
    SpecForm(
        "naca4",
        "'NACA dddd' (4-digit, e.g. 'NACA 0012', 'NACA 2412')",
        ("NACA 0012", "NACA 2412", "naca0012"),
        _parse_naca4,
    ),
    SpecForm(
        "naca65a",
        "'NACA 65A0tt[.t]' (symmetric 65A series, e.g. 'NACA 65A004', 'NACA 65A004.8')",
        ("NACA 65A004", "NACA 65A004.8", "NACA 65A010"),
        _parse_naca65a,
    ),
    SpecForm(
        "biconvex",
        "'biconvex P%' or 'biconvex t' (e.g. 'biconvex 5%', 'biconvex 0.05')",
        ("biconvex 5%", "biconvex 0.05", "Biconvex 5.65 %"),
        _parse_biconvex,
    ),
    SpecForm("flat_plate", "'flat plate'", ("flat plate", "flat-plate", "Flat Plate"), _parse_flat_plate),
    SpecForm(
        "table",
        "{'table': 'file.csv'} or {'table': {'x': [...], 'z_upper': [...], 'z_lower': [...]}}",
        ({"table": {"x": [0.0, 0.5, 1.0], "z_upper": [0.0, 0.05, 0.0], "z_lower": [0.0, -0.03, 0.0]}},),
        _parse_table,
    ),
)
"""Accepted specification forms, tried in order by :func:`section_from_spec`."""


def section_from_spec(spec: str | dict, *, base_dir: str | Path | None = None, field: str = "section") -> Section:
    """Build a section from a case-file specification.

    Accepted forms (case and extra blanks ignored): see :data:`SPEC_FORMS`, i.e. ``"NACA 0012"``,
    ``"NACA 2412"``, ``"NACA 65A004"``, ``"NACA 65A004.8"``, ``"biconvex 5%"``, ``"biconvex 0.05"``,
    ``"flat plate"``, ``{"table": "file.csv"}``, ``{"table": {"x": [...], "z_upper": [...],
    "z_lower": [...]}}`` (optional ``"name"`` key).

    Parameters
    ----------
    spec : str or dict
    base_dir : path, optional
        Directory against which a relative table file name is resolved (the case file's folder);
        if None, relative names are taken as given.
    field : str
        Name of the case-file field, used in error messages.

    Raises
    ------
    GeometryError
        With ``.field = field``: unknown form (message lists the allowed forms) or bad value.
    """
    for form in SPEC_FORMS:
        try:
            kwargs = form.parse(spec, None if base_dir is None else Path(base_dir))
            if kwargs is not None:
                return SECTIONS[form.kind](**kwargs)
        except GeometryError as exc:
            raise GeometryError(field, f"{spec!r}: {exc}") from None
    allowed = "; ".join(f.syntax for f in SPEC_FORMS)
    raise GeometryError(field, f"unknown section specification {spec!r}; allowed forms: {allowed}")
