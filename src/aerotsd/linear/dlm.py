"""Doublet-lattice method (DLM) for a planar half wing, and linear flutter by the k method.

The linear frequency-domain counterpart of the TSD solver, used as a cross-check: same planform,
same modes (splined with the infinite plate spline), same generalised-force definition
Q_rs = q_inf int dCp_s h_r dS. Boxes: ``n_span`` strips x ``n_chord`` equal chordwise boxes; a
pressure doublet on each box's quarter-chord line, the normalwash imposed at its three-quarter
chord mid-span point (influence matrix: `reference.py`, compiled in `kernels.py`). With the
exponential fit (``n_gl = 0``) the part of the kernel that does not depend on the frequency (the
steady horseshoes; per kernel point u1, R and the fit's e^{-c |u1|}) is computed once per Mach
number and kept on the lattice; each omega then adds only its phases and the fit's terms.

Flutter (k method): for each reduced frequency k = omega b / U the modal equations
[-omega^2 M + (1 + i g) K - q_inf A(k)] q = 0 with q_inf = rho (omega b / k)^2 / 2 become the
eigenproblem K^{-1} (M + rho b^2 A / (2 k^2)) q = lambda q, lambda = (1 + i g) / omega^2; a branch
whose required damping g crosses zero (rising with speed U = omega b / k) flutters there.
Branches are followed from high k (the in-vacuo modes) by nearest eigenvalue; the crossing is
refined by bisection in k.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from . import kernels as K

__all__ = ["BoxLattice", "modal_boxes", "KMethodResult", "k_method"]

#: largest k-independent kernel geometry kept per lattice (376 bytes per box pair: up to 845 boxes);
#: larger lattices compute every influence matrix from scratch (`kernels.aic`, the same values)
GEOMETRY_CACHE_BYTES = 256 * 2**20


@dataclass
class BoxLattice:
    """Boxes of a planar half wing (root at y = 0), in the planform's length unit."""

    P: np.ndarray      # [n, 2] collocation points (3/4 chord of the box, mid-span)
    F: np.ndarray      # [n, 2] force points (1/4 chord, mid-span)
    A: np.ndarray      # [n, 2] inboard end of the doublet line
    B: np.ndarray      # [n, 2] outboard end
    dx: np.ndarray     # [n] box chord at mid-span
    area: np.ndarray   # [n]
    planform: object = None   # the Planform the boxes were made on (node checks, root chord)
    n_gl: int = 0      # I1: 0 = the exponential fit (reference.py); else Gauss-Legendre points (64: AIC to 1e-4)
    _geometry: tuple | None = field(default=None, init=False, repr=False, compare=False)   # see _fit_geometry

    @classmethod
    def from_planform(cls, planform, n_span: int = 20, n_chord: int = 14, n_gl: int = 0) -> "BoxLattice":
        for name, v, lo in (("n_span", n_span, 1), ("n_chord", n_chord, 1), ("n_gl", n_gl, 0)):
            if int(v) != v or v < lo:
                raise ValueError(f"{name}: must be an integer >= {lo}, got {v}")
        if 0 < n_gl < 16:
            raise ValueError(f"n_gl: must be 0 (exponential fit) or >= 16 Gauss points, got {n_gl}")
        y = np.linspace(0.0, planform.semispan, n_span + 1)
        ya, yb = y[:-1], y[1:]
        ym = 0.5 * (ya + yb)
        s, c = np.meshgrid(np.arange(n_span), np.arange(n_chord), indexing="ij")
        s, c = s.ravel(), c.ravel()
        f = c / n_chord
        df = 1.0 / n_chord

        def xat(frac, yy):
            return planform.x_le_at(yy) + frac * planform.chord_at(yy)

        return cls(P=np.column_stack([xat(f + 0.75 * df, ym[s]), ym[s]]),
                   F=np.column_stack([xat(f + 0.25 * df, ym[s]), ym[s]]),
                   A=np.column_stack([xat(f + 0.25 * df, ya[s]), ya[s]]),
                   B=np.column_stack([xat(f + 0.25 * df, yb[s]), yb[s]]),
                   dx=df * planform.chord_at(ym[s]),
                   area=0.5 * df * (planform.chord_at(ya[s]) + planform.chord_at(yb[s])) * (yb[s] - ya[s]),
                   planform=planform, n_gl=int(n_gl))

    @property
    def n(self) -> int:
        return self.dx.size

    def aic(self, mach: float, om: float) -> np.ndarray:
        """Influence matrix D (w/U = D dCp) at Mach ``mach`` and omega/U = ``om`` (1/length)."""
        if not (np.isfinite(mach) and 0.0 <= mach < 1.0):
            raise ValueError(f"mach: the subsonic doublet lattice needs 0 <= M < 1, got {mach}")
        if not (np.isfinite(om) and om >= 0.0):
            raise ValueError(f"omega/U: must be >= 0, got {om}")
        D = np.empty((self.n, self.n), dtype=np.complex128)
        geo = self._fit_geometry(float(mach))
        if geo is None:                      # quadrature, or a lattice too large to keep its geometry
            x, w = np.polynomial.legendre.leggauss(self.n_gl) if self.n_gl else (np.zeros(0), np.zeros(0))
            K.aic(self.P, self.A, self.B, self.dx, float(mach), float(om), x, w, K.LASCHKA_A, K.LASCHKA_C, D)
            return D
        P, A, B, dx, D0, G, idx, W, r1 = geo
        if om == 0.0:
            D[:] = D0
            return D
        T = np.empty((r1.size, K.N_TERMS), dtype=np.complex128)
        TK = np.empty((r1.size, 2))
        K.fit_table(r1, float(om), K.LASCHKA_A, K.LASCHKA_C, T, TK)
        K.aic_fit(A, B, P, dx, float(om), D0, G, idx, W, T, TK, D)
        return D

    def _fit_geometry(self, mach: float):
        """The k-independent part of the fit kernel at Mach ``mach`` (`kernels.fit_geometry`: steady
        matrix, per point u1, F, the K1 coefficients, the distinct r1 and each point's index into
        them), kept for the last Mach number and these box arrays; None for the quadrature or where
        it would exceed GEOMETRY_CACHE_BYTES."""
        n = self.n
        if self.n_gl or n * n * (6 * (K.N_GEOM + 2) + 5) * 8 > GEOMETRY_CACHE_BYTES:
            return None
        key = (mach, hash(tuple(np.ascontiguousarray(a).tobytes() for a in (self.P, self.A, self.B, self.dx))))
        if self._geometry is not None and self._geometry[0] == key:
            return self._geometry[1]
        D0 = np.empty((n, n))
        G = np.empty((n, n, 2, 3, K.N_GEOM))
        R1 = np.empty((n, n, 2, 3))
        W = np.empty((n, n, 2, 2))
        P, A, B, dx = (np.ascontiguousarray(a, dtype=float) for a in (self.P, self.A, self.B, self.dx))
        K.fit_geometry(P, A, B, dx, mach, K.LASCHKA_C, D0, G, R1, W)
        r1 = np.unique(R1)
        geo = (P, A, B, dx, D0, G, np.searchsorted(r1, R1).astype(np.int32), W, r1)
        self._geometry = (key, geo)
        return geo

    def pressures(self, mach: float, om: float, w: np.ndarray) -> np.ndarray:
        """dCp [n, m] for normalwash columns w [n, m] (w/U at the collocation points)."""
        return np.linalg.solve(self.aic(mach, om), w)


@dataclass
class ModalBoxes:
    """Mode r at the boxes: deflection and slope at the collocation points, deflection at the force points."""

    h: np.ndarray       # [n, m]
    dhdx: np.ndarray    # [n, m]
    hf: np.ndarray      # [n, m]


def modal_boxes(model, lattice: BoxLattice, *, component: str = "T3", max_outside: float = 0.1,
                merge_tol: float = 5e-3, step: float = 1e-4) -> ModalBoxes:
    """Spline the (SI) modes of ``model`` to the boxes with the infinite plate spline, as
    :func:`~aerotsd.aeroelastic.coupling.spline_modes` does for the TSD grid (same node checks and
    merging; ``max_outside``, ``merge_tol`` and the central-difference ``step`` of the slopes in
    root chords). The lattice must be in metres."""
    from ..aeroelastic.coupling import _unique_nodes, check_nodes_on_planform
    from ..interp.plate_spline import InfinitePlateSpline

    m = model.to_si()
    pf = lattice.planform
    c = float(pf.chord[0])
    xs, ys = m.node_xyz[:, 0] / c, m.node_xyz[:, 1] / c
    check_nodes_on_planform(xs, ys, lambda y: pf.x_le_at(y * c) / c, lambda y: pf.chord_at(y * c) / c,
                            pf.semispan / c, m.node_ids, max_outside)
    pts, wm = _unique_nodes(m.node_xyz[:, :2], m.component(component).T, merge_tol * c)
    n, h = lattice.n, step * c
    P, F = lattice.P, lattice.F
    tx = np.concatenate([P[:, 0] - h, P[:, 0] + h, P[:, 0], F[:, 0]])
    ty = np.concatenate([P[:, 1], P[:, 1], P[:, 1], F[:, 1]])
    ips = InfinitePlateSpline(pts[:, 0], pts[:, 1], tx, ty)
    v = np.stack([np.asarray(ips(wm[:, r])[0]) for r in range(m.n_modes)], axis=1)
    return ModalBoxes(h=v[2 * n:3 * n], dhdx=(v[n:2 * n] - v[:n]) / (2.0 * h), hf=v[3 * n:])


def aero_matrix(lattice: BoxLattice, boxes: ModalBoxes, mach: float, k: float, b_ref: float) -> np.ndarray:
    """A[r, s](k) = sum_boxes dCp_s h_r dS (Q = q_inf A q), k = omega b_ref / U."""
    om = k / b_ref
    dcp = lattice.pressures(mach, om, boxes.dhdx + 1j * om * boxes.h)
    return (boxes.hf * lattice.area[:, None]).T @ dcp


#: crossings of g = 0 refined: those whose interpolated speed is within this factor of the lowest
CANDIDATE_SPAN = 1.1


@dataclass
class KMethodResult:
    speed: float                 # flutter speed (m/s), nan if no crossing
    frequency_hz: float
    branch: int                  # index of the branch (in-vacuo mode order) that flutters
    k: float
    table: dict = field(default_factory=dict)   # k, and per branch speed, frequency_hz, g [n_k, n_modes]


def k_method(lattice: BoxLattice, boxes: ModalBoxes, model, mach: float, density: float, b_ref: float,
             k_values=None, rtol: float = 1e-4, cache: dict | None = None, g_hump: float = 0.0) -> KMethodResult:
    """Linear flutter of ``model`` (SI, structural damping from its damping ratios as g = 2 zeta).

    A crossing of g = 0 counts only if the branch then rises above ``g_hump`` before it falls back
    below zero: a mode the air barely moves (a fin mode of a model whose fin carries no air loads)
    has g ~ 0 at every speed, and its round-off or a hump of 1e-4 is not a flutter mechanism any
    structural damping would leave unstable.

    ``cache`` (optional dict, per lattice and Mach number): the aerodynamic matrices A(k) already
    computed, reused (they do not depend on the density). The crossing of g = 0 between two k of
    the sweep is refined by regula falsi (Illinois) on g(ln k) along the branch, to |g| < 1e-8 or
    a bracket narrower than ``rtol`` relative.
    """
    m = model.to_si()
    Mg = np.diag(m.generalized_masses)
    Kg = np.diag(m.generalized_stiffnesses * (1.0 + 2j * m.damping_ratios))
    ks = np.geomspace(1.2, 0.05, 60) if k_values is None else np.sort(np.asarray(k_values, float))[::-1]
    cache = {} if cache is None else cache

    def eig(k):
        k = float(k)
        if k not in cache:
            cache[k] = aero_matrix(lattice, boxes, mach, k, b_ref)
        return np.linalg.eigvals(np.linalg.solve(Kg, Mg + 0.5 * density * (b_ref / k) ** 2 * cache[k]))

    def follow(lam, prev):
        out, used = np.empty_like(prev), set()
        for r, p in enumerate(prev):
            d = np.abs(lam - p)
            d[list(used)] = np.inf
            j = int(np.argmin(d))
            used.add(j)
            out[r] = lam[j]
        return out

    lams = [None] * ks.size
    lam0 = eig(ks[0])
    lams[0] = lam0[np.argsort(-lam0.real)]          # in-vacuo order at the highest k
    for i in range(1, ks.size):
        lams[i] = follow(eig(ks[i]), lams[i - 1])
    L = np.array(lams)
    with np.errstate(invalid="ignore"):      # Re lambda < 0: no real frequency (NaN)
        om = 1.0 / np.sqrt(L.real)
    g = L.imag / L.real
    U = om * b_ref / ks[:, None]
    table = dict(k=ks, speed=U, frequency_hz=om / (2.0 * np.pi), g=g)
    cands = []                                   # the first crossing of every branch
    for r in range(L.shape[1]):
        for i in range(ks.size - 1):
            if g[i, r] < 0.0 <= g[i + 1, r] and np.isfinite(U[i + 1, r]):
                j = i + 1
                while j + 1 < ks.size and g[j + 1, r] >= 0.0:
                    j += 1
                if np.nanmax(g[i + 1:j + 1, r]) <= g_hump:
                    continue                         # a hump below g_hump: not flutter
                w = -g[i, r] / (g[i + 1, r] - g[i, r])
                cands.append((float(U[i, r] + w * (U[i + 1, r] - U[i, r])), r, i))
                break
    if not cands:
        return KMethodResult(np.nan, np.nan, -1, np.nan, table)

    def refine(r, i):
        """Regula falsi (Illinois) in x = ln k on branch r: ga < 0 at k_i, gb >= 0 at k_i+1."""
        xa, xb, la, lb = np.log(ks[i]), np.log(ks[i + 1]), L[i, r], L[i + 1, r]
        ga, gb = g[i, r], g[i + 1, r]
        x_best, l_best = (xa, la) if abs(ga) <= abs(gb) else (xb, lb)
        side = 0
        for _ in range(60):
            if abs(xb - xa) < rtol:
                break
            xm = (xa * gb - xb * ga) / (gb - ga)
            lam = eig(np.exp(xm))
            ref = la + (lb - la) * (xm - xa) / (xb - xa)            # the branch, interpolated
            lt = lam[np.argmin(np.abs(lam - ref))]
            gm = lt.imag / lt.real
            x_best, l_best = xm, lt
            if abs(gm) < 1e-8:
                break
            if gm < 0.0:
                xa, la, ga = xm, lt, gm
                if side == -1:
                    gb *= 0.5
                side = -1
            else:
                xb, lb, gb = xm, lt, gm
                if side == 1:
                    ga *= 0.5
                side = 1
        kf = float(np.exp(x_best))
        omf = 1.0 / np.sqrt(l_best.real)
        return KMethodResult(speed=float(omf * b_ref / kf), frequency_hz=float(omf / (2 * np.pi)), branch=r,
                             k=kf, table=table)

    # refine every crossing whose interpolated speed is within CANDIDATE_SPAN of the lowest (two
    # branches can cross within a percent of each other: the sweep's interpolation cannot order them)
    lowest = min(c[0] for c in cands)
    found = [refine(r, i) for u, r, i in sorted(cands) if u <= CANDIDATE_SPAN * lowest]
    best = min(found, key=lambda f: f.speed)
    best.table["crossings"] = np.array([[f.speed, f.frequency_hz, f.branch + 1] for f in found])
    return best
