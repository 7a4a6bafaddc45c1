"""Doublet lattice on non-planar surfaces (T-tails, cruciform and full-span tails): steady, and
oscillatory with the non-planar kernel.

The k = 0 limit of the doublet-lattice method is a vortex lattice: a horseshoe vortex on each
box's quarter-chord line with trailing legs to downstream infinity along +x, the normalwash
imposed at the box's three-quarter-chord mid-span point (influence matrix:
`nonplanar_reference.py`, compiled in `nonplanar_kernels.py`); subsonic compressibility by
Prandtl-Glauert. For k > 0, :meth:`NonplanarLattice.aic_oscillatory` adds the increment of
Landahl's non-planar kernel (parabolic K1 and quartic K2 numerators, Rodden, Giesing & Kalman
1972); on coplanar boxes it is the planar lattice (`dlm.py`) to round-off. No symmetry plane is
assumed: a configuration lists all its panels.

Frame and signs (global, the TSD's): x aft (the free stream's direction), y right (span), z up.

* A panel is a flat trapezoid given by its root leading-edge point, root chord, tip leading-edge
  point and tip chord, chords along +x. Its span direction s is root -> tip with the x component
  removed, its unit normal n = e_x x s (right-hand rule): a horizontal panel spanning +y has
  n = +z, one spanning -y (a left tail given root -> tip) has n = -z, a vertical panel spanning +z
  has n = -y. The bound vortex of every box runs along +s, so a positive circulation pushes along
  +n for either choice; forces and moments in the global frame do not depend on it.
* dCp of a box is the pressure jump that pushes along its n: Cp(-n side) - Cp(+n side). The box
  force per unit dynamic pressure is dCp * area * n, applied at the quarter-chord mid-span point.
* Free stream: unit vector V = (cos a cos b, -sin b, sin a cos b) for angle of attack a and
  sideslip b (the aircraft convention in these axes: b > 0 is wind from the right, nose left).
  Normalwash w_i / U = -V . n_i plus any prescribed w (``extra``; e.g. an all-moving tail rotated
  by delta about a hinge axis h: -delta e_x . (h x n), :meth:`NonplanarLattice.rotation_normalwash`).
* Moments are vectors in the global frame about a given point: the rolling moment is the x
  component (positive right side up for a frame with x aft); a hinge moment is the component
  along the hinge axis.

Panels that share an edge (a tail root on a fuselage plate's edge, a fin root on a plate's top
edge) give a continuous lattice when their box edges along it coincide: same chords and chord
fractions there (the user's choice of counts and spacing; :meth:`NonplanarLattice.shared_edges`
reports the mismatch).
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from . import nonplanar_kernels as NK
from . import nonplanar_reference as NR
from .kernels import LASCHKA_A, LASCHKA_C

__all__ = ["Panel", "NonplanarLattice", "SteadySolution", "panels_from_dicts", "interference_derivatives"]

_SPACINGS = ("uniform", "cosine", "cosine-root", "cosine-tip")


def _check_mach(mach):
    if not (isinstance(mach, (int, float, np.floating)) and np.isfinite(mach) and 0.0 <= mach < 1.0):
        raise ValueError(f"mach: the subsonic lattice needs 0 <= M < 1, got {mach}")


def _fractions(spec, n: int, field_name: str) -> np.ndarray:
    """Box-edge fractions 0 = f_0 < ... < f_n = 1 from a spacing name or an explicit sequence."""
    t = np.linspace(0.0, 1.0, n + 1)
    if isinstance(spec, str):
        if spec == "uniform":
            return t
        if spec == "cosine":
            return 0.5 * (1.0 - np.cos(np.pi * t))
        if spec == "cosine-root":      # fine at the root
            return 1.0 - np.cos(0.5 * np.pi * t)
        if spec == "cosine-tip":       # fine at the tip
            return np.sin(0.5 * np.pi * t)
        raise ValueError(f"{field_name}: must be one of {', '.join(_SPACINGS)} or a list of fractions, got {spec!r}")
    f = np.asarray(spec, dtype=float)
    if (f.ndim != 1 or f.size != n + 1 or not np.all(np.isfinite(f)) or f[0] != 0.0 or f[-1] != 1.0
            or np.any(np.diff(f) <= 0.0)):
        raise ValueError(f"{field_name}: an explicit spacing must be {n + 1} strictly increasing fractions "
                         f"from 0 to 1 (one more than the box count), got {spec!r}")
    return f


@dataclass(frozen=True)
class Panel:
    """One flat trapezoidal lifting panel (module doc for the frame and the normal).

    Parameters
    ----------
    name : str
    root_le, tip_le : 3 floats
        Leading-edge points of the root and tip chords (global frame).
    root_chord, tip_chord : float > 0
        Chords along +x.
    n_span, n_chord : int >= 1
        Box counts root -> tip and leading -> trailing edge.
    span_spacing, chord_spacing : str or sequence
        'uniform', 'cosine' (fine at both ends), 'cosine-root', 'cosine-tip', or the n + 1 box-edge
        fractions 0 ... 1 (span: along root -> tip; chord: of the local chord).
    """

    name: str
    root_le: tuple
    root_chord: float
    tip_le: tuple
    tip_chord: float
    n_span: int = 8
    n_chord: int = 6
    span_spacing: object = "uniform"
    chord_spacing: object = "uniform"

    def __post_init__(self):
        where = f"panel {self.name!r}"
        if not isinstance(self.name, str) or not self.name:
            raise ValueError(f"panel name: must be a non-empty string, got {self.name!r}")
        for f in ("root_le", "tip_le"):
            v = np.asarray(getattr(self, f), dtype=float)
            if v.shape != (3,) or not np.all(np.isfinite(v)):
                raise ValueError(f"{where}: {f} must be 3 finite coordinates (x, y, z), got {getattr(self, f)!r}")
            object.__setattr__(self, f, tuple(float(c) for c in v))
        for f in ("root_chord", "tip_chord"):
            v = getattr(self, f)
            try:
                x = float(v)
            except (TypeError, ValueError):
                x = np.nan
            if isinstance(v, (bool, str)) or not (np.isfinite(x) and x > 0):
                raise ValueError(f"{where}: {f} must be a finite number > 0, got {v!r}")
            object.__setattr__(self, f, x)
        for f in ("n_span", "n_chord"):
            v = getattr(self, f)
            if isinstance(v, bool) or not isinstance(v, (int, np.integer)) or v < 1:
                raise ValueError(f"{where}: {f} must be an integer >= 1, got {v!r}")
        if self.span_length <= 1e-12 * max(self.root_chord, self.tip_chord):
            raise ValueError(f"{where}: root_le and tip_le must differ in y or z (a panel has span "
                             f"across the stream), got {self.root_le} and {self.tip_le}")
        _fractions(self.span_spacing, self.n_span, f"{where}: span_spacing")
        _fractions(self.chord_spacing, self.n_chord, f"{where}: chord_spacing")

    @property
    def span_vector(self) -> np.ndarray:
        """root -> tip leading-edge vector with its x component removed."""
        d = np.subtract(self.tip_le, self.root_le)
        d[0] = 0.0
        return d

    @property
    def span_length(self) -> float:
        return float(np.linalg.norm(self.span_vector))

    @property
    def normal(self) -> np.ndarray:
        """n = e_x x s (unit)."""
        s = self.span_vector / self.span_length
        return np.array([0.0, -s[2], s[1]])

    @property
    def area(self) -> float:
        return 0.5 * (self.root_chord + self.tip_chord) * self.span_length


def panels_from_dicts(items) -> list[Panel]:
    """Panels from a list of mappings (e.g. a YAML file), each with the :class:`Panel` fields."""
    out = []
    for i, d in enumerate(items):
        if not isinstance(d, dict):
            raise ValueError(f"panels[{i}]: must be a mapping of Panel fields, got {type(d).__name__}")
        unknown = set(d) - set(Panel.__dataclass_fields__)
        if unknown:
            raise ValueError(f"panels[{i}]: unknown field(s) {sorted(unknown)}; allowed: "
                             f"{', '.join(Panel.__dataclass_fields__)}")
        missing = {"name", "root_le", "root_chord", "tip_le", "tip_chord"} - set(d)
        if missing:
            raise ValueError(f"panels[{i}]: missing field(s) {sorted(missing)}")
        out.append(Panel(**d))
    return out


@dataclass
class NonplanarLattice:
    """Boxes of a set of panels in the global frame (module doc)."""

    panels: list
    P: np.ndarray        # [n, 3] collocation points (3/4 chord, mid-span)
    F: np.ndarray        # [n, 3] force points (1/4 chord, mid-span)
    A: np.ndarray        # [n, 3] root-side end of the bound vortex
    B: np.ndarray        # [n, 3] tip-side end
    N: np.ndarray        # [n, 3] unit normals
    dx: np.ndarray       # [n] box chord at mid-span
    area: np.ndarray     # [n]
    corners: np.ndarray  # [n, 4, 3] root LE, root TE, tip TE, tip LE of each box
    panel_of: np.ndarray  # [n] index into panels
    n_gl: int = 64       # I1, I2: Gauss-Legendre points (>= 16), or 0 = Laschka's exponential fit
    _aic: dict = field(default_factory=dict, repr=False)

    @classmethod
    def from_panels(cls, panels, n_gl: int = 64) -> "NonplanarLattice":
        if int(n_gl) != n_gl or 0 < n_gl < 16 or n_gl < 0:
            raise ValueError(f"n_gl: must be 0 (exponential fit) or an integer >= 16 (Gauss points), got {n_gl}")
        panels = list(panels)
        if not panels:
            raise ValueError("panels: at least one panel is needed")
        names = [p.name for p in panels]
        if len(set(names)) != len(names):
            raise ValueError(f"panels: names must be unique, got {names}")
        parts = []
        for k, p in enumerate(panels):
            eta = _fractions(p.span_spacing, p.n_span, "span_spacing")
            frac = _fractions(p.chord_spacing, p.n_chord, "chord_spacing")
            r0, d = np.asarray(p.root_le), np.subtract(p.tip_le, p.root_le)
            ex = np.array([1.0, 0.0, 0.0])

            def point(e, f, p=p, r0=r0, d=d):      # e, f broadcast; returns [..., 3]
                c = p.root_chord + e * (p.tip_chord - p.root_chord)
                return r0 + e[..., None] * d + (f * c)[..., None] * ex

            s, c = np.meshgrid(np.arange(p.n_span), np.arange(p.n_chord), indexing="ij")
            s, c = s.ravel(), c.ravel()
            ea, eb = eta[s], eta[s + 1]
            em = 0.5 * (ea + eb)
            fa, fb = frac[c], frac[c + 1]
            df = fb - fa
            cha = p.root_chord + ea * (p.tip_chord - p.root_chord)
            chb = p.root_chord + eb * (p.tip_chord - p.root_chord)
            chm = p.root_chord + em * (p.tip_chord - p.root_chord)
            parts.append(dict(
                P=point(em, fa + 0.75 * df), F=point(em, fa + 0.25 * df),
                A=point(ea, fa + 0.25 * df), B=point(eb, fa + 0.25 * df),
                N=np.tile(p.normal, (s.size, 1)), dx=df * chm,
                area=0.5 * df * (cha + chb) * (eb - ea) * p.span_length,
                corners=np.stack([point(ea, fa), point(ea, fb), point(eb, fb), point(eb, fa)], axis=1),
                panel_of=np.full(s.size, k)))
        cat = {key: np.concatenate([q[key] for q in parts]) for key in parts[0]}
        return cls(panels=panels, n_gl=int(n_gl), **cat)

    @property
    def n(self) -> int:
        return self.dx.size

    def index(self, names=None) -> np.ndarray:
        """Box mask of the named panels (all if None); an unknown name is an error."""
        if names is None:
            return np.ones(self.n, dtype=bool)
        if isinstance(names, str):
            names = [names]
        known = [p.name for p in self.panels]
        idx = []
        for nm in names:
            if nm not in known:
                raise ValueError(f"panel name {nm!r}: not in this lattice (panels: {', '.join(known)})")
            idx.append(known.index(nm))
        return np.isin(self.panel_of, idx)

    def aic(self, mach: float) -> np.ndarray:
        """Steady D [n, n] with w / U = D dCp at Mach number ``mach`` (0 <= M < 1); cached."""
        _check_mach(mach)
        key = float(mach)
        if key not in self._aic:
            D = np.empty((self.n, self.n))
            NK.aic(self.P, self.A, self.B, self.N, self.dx, key, D)
            self._aic = {key: D}          # keep one Mach number
        return self._aic[key]

    def aic_oscillatory(self, mach: float, om: float, n_gl: int | None = None) -> np.ndarray:
        """Complex D [n, n] at Mach ``mach`` and omega / U = ``om`` (1/length), e^{i omega t}: the
        steady horseshoes plus the increment of the non-planar kernel (Landahl; parabolic K1 and
        quartic K2 numerators after Rodden, Giesing & Kalman 1972: `nonplanar_reference.py`);
        the kernel integrals I1, I2 by ``n_gl`` Gauss-Legendre points (default: the lattice's
        ``n_gl``), or for 0 by Laschka's exponential fit. om = 0 gives :meth:`aic`."""
        if not (np.isfinite(om) and om >= 0.0):
            raise ValueError(f"om: omega / U must be finite and >= 0, got {om}")
        n_gl = self.n_gl if n_gl is None else n_gl
        if int(n_gl) != n_gl or n_gl < 0 or 0 < n_gl < 16:
            raise ValueError(f"n_gl: must be 0 (exponential fit) or an integer >= 16, got {n_gl}")
        D = self.aic(mach).astype(np.complex128)
        if om > 0.0:
            x, w = np.polynomial.legendre.leggauss(int(n_gl)) if n_gl else (np.zeros(0), np.zeros(0))
            NK.aic_increment(self.P, self.A, self.B, self.N, self.dx, float(mach), float(om), x, w,
                             LASCHKA_A, LASCHKA_C, NR.QUARTIC, NR.COPLANAR, D)
        return D

    def pressures(self, mach: float, om: float, w: np.ndarray) -> np.ndarray:
        """Complex dCp [n] or [n, m] for normalwash amplitudes w / U at omega / U = ``om``."""
        w = np.asarray(w)
        if w.shape[0] != self.n:
            raise ValueError(f"w: needs {self.n} rows (one per box), got shape {w.shape}")
        return np.linalg.solve(self.aic_oscillatory(mach, om), w)

    def freestream_normalwash(self, alpha: float, beta: float) -> np.ndarray:
        """-V . n [n] of the unit free stream at angle of attack ``alpha`` and sideslip ``beta`` (rad)."""
        for nm, v in (("alpha", alpha), ("beta", beta)):
            if not np.isfinite(v):
                raise ValueError(f"{nm}: must be finite (radians), got {v}")
        V = np.array([np.cos(alpha) * np.cos(beta), -np.sin(beta), np.sin(alpha) * np.cos(beta)])
        return -self.N @ V

    def rotation_normalwash(self, panels, axis, angle: float = 1.0) -> np.ndarray:
        """w / U [n] of the named panels (or a boolean box mask [n]) rotated by ``angle`` (rad,
        right-hand about ``axis``, small), free stream along +x: the normal turns by
        angle * (axis x n), so w = -angle e_x . (axis x n). An all-moving tail is its panels, a
        rudder a panel of its own behind the fin's (chordwise-adjacent panels). The hinge point
        does not enter the steady normalwash (it sets the hinge moment only)."""
        a = np.asarray(axis, dtype=float)
        if a.shape != (3,) or not np.all(np.isfinite(a)) or np.linalg.norm(a) == 0.0:
            raise ValueError(f"axis: must be 3 finite components, not all zero, got {axis!r}")
        a = a / np.linalg.norm(a)
        w = -angle * np.cross(a, self.N)[:, 0]
        if isinstance(panels, np.ndarray) and panels.dtype == bool:
            if panels.shape != (self.n,):
                raise ValueError(f"panels: a box mask needs shape ({self.n},), got {panels.shape}")
            mask = panels
        else:
            mask = self.index(panels)
        return np.where(mask, w, 0.0)

    def solve(self, mach: float, w: np.ndarray) -> np.ndarray:
        """dCp [n] or [n, m] for normalwash w / U [n] or [n, m]."""
        w = np.asarray(w, dtype=float)
        if w.shape[0] != self.n:
            raise ValueError(f"w: needs {self.n} rows (one per box), got shape {w.shape}")
        return np.linalg.solve(self.aic(mach), w)

    def steady(self, mach: float, alpha: float = 0.0, beta: float = 0.0, extra=None) -> "SteadySolution":
        """Solution at (alpha, beta) in radians plus an optional prescribed normalwash ``extra`` [n]."""
        w = self.freestream_normalwash(alpha, beta)
        if extra is not None:
            e = np.asarray(extra, dtype=float)
            if e.shape != (self.n,):
                raise ValueError(f"extra: needs shape ({self.n},) (one w/U per box), got {e.shape}")
            w = w + e
        return SteadySolution(self, self.solve(mach, w))

    def derivatives(self, mach: float) -> dict:
        """Per-radian solutions at alpha = beta = 0 (linear): {'alpha': SteadySolution, 'beta': ...};
        d(-V . n)/d alpha = -n_z, d/d beta = +n_y."""
        d = self.solve(mach, np.column_stack([-self.N[:, 2], self.N[:, 1]]))
        return dict(alpha=SteadySolution(self, d[:, 0]), beta=SteadySolution(self, d[:, 1]))

    def shared_edges(self, tol: float = 1e-9) -> list:
        """[(panel a, edge a, panel b, edge b, mismatch)] for every pair of root/tip edges that
        coincide (same leading- and trailing-edge points to ``tol``); mismatch is the largest
        distance between their box-edge points along the chord (0: a continuous lattice)."""
        edges = []
        for p in self.panels:
            fr = _fractions(p.chord_spacing, p.n_chord, "chord_spacing")
            for nm, le, c in (("root", p.root_le, p.root_chord), ("tip", p.tip_le, p.tip_chord)):
                le = np.asarray(le)
                edges.append((p.name, nm, le, le + [c, 0, 0], le + np.outer(fr * c, [1.0, 0.0, 0.0])))
        out = []
        for i in range(len(edges)):
            for j in range(i + 1, len(edges)):
                a, b = edges[i], edges[j]
                if a[0] == b[0]:
                    continue
                if np.linalg.norm(a[2] - b[2]) <= tol and np.linalg.norm(a[3] - b[3]) <= tol:
                    pa, pb = a[4], b[4]
                    d = np.abs(pa[:, None, 0] - pb[None, :, 0])
                    mis = max(d.min(axis=1).max(), d.min(axis=0).max())
                    out.append((a[0], a[1], b[0], b[1], float(mis)))
        return out


@dataclass
class SteadySolution:
    """dCp of every box of ``lattice``; loads per unit dynamic pressure (areas x dCp)."""

    lattice: NonplanarLattice
    dcp: np.ndarray      # [n]

    def box_forces(self) -> np.ndarray:
        """[n, 3] force / q_inf of each box, global frame."""
        return (self.dcp * self.lattice.area)[:, None] * self.lattice.N

    def force(self, panels=None) -> np.ndarray:
        """Force / q_inf [3] of the named panels (all if None)."""
        return self.box_forces()[self.lattice.index(panels)].sum(axis=0)

    def moment(self, point=(0.0, 0.0, 0.0), panels=None) -> np.ndarray:
        """Moment / q_inf [3] about ``point`` of the named panels; [0] is the rolling moment about
        the x axis through the point."""
        m = self.lattice.index(panels)
        r = self.lattice.F[m] - np.asarray(point, dtype=float)
        return np.cross(r, self.box_forces()[m]).sum(axis=0)

    def hinge_moment(self, point, axis, panels) -> float:
        """Moment / q_inf of the named panels about the axis through ``point`` along ``axis``."""
        a = np.asarray(axis, dtype=float)
        if a.shape != (3,) or not np.all(np.isfinite(a)) or np.linalg.norm(a) == 0.0:
            raise ValueError(f"axis: must be 3 finite components, not all zero, got {axis!r}")
        return float(self.moment(point, panels) @ (a / np.linalg.norm(a)))

    def panel_forces(self) -> dict:
        return {p.name: self.force(p.name) for p in self.lattice.panels}


def interference_derivatives(panels, mach: float, *, fin, horizontal_block, horizontal_tails,
                             roll_point=(0.0, 0.0, 0.0)) -> dict:
    """The tail's interference quantities per radian at Mach ``mach`` (TSD cross-check):

    * ``CY_beta_fin``: fin side force / (q S_fin) per rad of sideslip, full configuration;
    * ``CY_beta_fin_isolated``: the same without the ``horizontal_block`` panels;
    * ``end_plate_ratio``: their ratio (the end-plate effect of the horizontal surfaces);
    * ``Cl_beta_ht``: rolling moment of the ``horizontal_tails`` about the x axis through
      ``roll_point`` / (q S_ht b_ht) per rad of sideslip (S_ht, b_ht: their area and the distance
      between their outermost tips), full configuration;
    * ``CL_alpha_ht``: their lift (z force) / (q S_ht) per rad of alpha, full configuration.

    ``fin``, ``horizontal_block`` and ``horizontal_tails`` are panel names (str or list);
    areas are the named panels' planform areas.
    """
    panels = list(panels)
    names = lambda v: [v] if isinstance(v, str) else list(v)   # noqa: E731
    fin, hb, ht = names(fin), names(horizontal_block), names(horizontal_tails)
    by = {p.name: p for p in panels}
    for nm in fin + hb + ht:
        if nm not in by:
            raise ValueError(f"panel name {nm!r}: not among the panels ({', '.join(by)})")
    s_fin = sum(by[n].area for n in fin)
    s_ht = sum(by[n].area for n in ht)
    tips = [by[n].tip_le[1] for n in ht] + [by[n].root_le[1] for n in ht]
    b_ht = max(tips) - min(tips)
    full = NonplanarLattice.from_panels(panels)
    d = full.derivatives(mach)
    iso = NonplanarLattice.from_panels([p for p in panels if p.name not in hb])
    di = iso.derivatives(mach)
    cy = d["beta"].force(fin)[1] / s_fin
    cyi = di["beta"].force(fin)[1] / s_fin
    return dict(CY_beta_fin=float(cy), CY_beta_fin_isolated=float(cyi), end_plate_ratio=float(cy / cyi),
                Cl_beta_ht=float(d["beta"].moment(roll_point, ht)[0] / (s_ht * b_ht)),
                CL_alpha_ht=float(d["alpha"].force(ht)[2] / s_ht),
                S_fin=float(s_fin), S_ht=float(s_ht), b_ht=float(b_ht), n_boxes=int(full.n))
