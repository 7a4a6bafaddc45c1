"""Sheared (swept, tapered) TSD grid of one block, in block coordinates nondimensional by c_r.

Mapping (naming grammar in `README.md`), a "modified" shearing (notes §2.3)::

    x = a(y) + xi + (b(y) - 1) S(xi),   eta = y,   zeta = z
    S(xi) = xi on the chord [0, 1], S' = exp(-d / L_s) at a distance d outside it
    a = x_le(y), b = c(y) on the surface; smooth exponential blend beyond the tip
    J = xi_x = 1 / x_xi = 1 / (1 + (b - 1) S'),  xi_y = -x_eta / x_xi = -(a' + b' S) J

On the chord this is the plain shear x = a + b xi; ahead and behind, the xi spacing relaxes
to the root-chord spacing, so a tapered wing's grid lines do not fan out far downstream.

Faces are primary: the leading edge (xi = 0), trailing edge (xi = 1), tip (y = s), root
(y = 0) and mean plane (z = 0) are faces, so every surface boundary lies midway between nodes.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from .stretching import GridError, clustered_unit, faces_with_extensions, geometric_extension, nodes_of

# Surface kinds on the mean-plane cut (z = 0), one per (i, j) column.
OPEN, WING, WAKE = 0, 1, 2


@dataclass(frozen=True)
class GridSpec:
    """Grid parameters. Distances in root chords except where stated.

    x distances are in local chords (xi units) because the grid is sheared.
    """

    n_chord: int = 40
    cluster_le: float = 0.5
    cluster_te: float = 0.3
    x_upstream: float = 10.0
    x_downstream: float = 15.0
    stretch_x: float = 1.15
    n_span: int = 16
    cluster_tip: float = 0.3
    y_outboard: float = 1.5          # beyond the tip, in semispans
    stretch_y: float = 1.15
    dz0: float = 0.02                # first cell height each side of the mean plane
    z_far: float = 10.0
    stretch_z: float = 1.15
    quasi_2d: bool = False           # spanwise-uniform: surface over the whole span, no tip
    tip_blend: float | None = None   # blend length beyond the tip (root chords); None: max(c_tip, 0.3 s)
    shear_length: float = 1.0        # decay of the shear ahead of / behind the chord (chords)

    def check(self) -> None:
        """Raise GridError naming the field for a grid too small for the stencil."""
        if self.n_chord < 4:
            raise GridError("n_chord", f"needs >= 4 chordwise cells for the 4-point stencil, got {self.n_chord}")
        if self.n_span < 1:
            raise GridError("n_span", f"needs >= 1 spanwise cell, got {self.n_span}")
        for name in ("x_upstream", "x_downstream", "z_far", "dz0"):
            if getattr(self, name) <= 0:
                raise GridError(name, f"must be > 0, got {getattr(self, name)}")
        if not self.quasi_2d and self.y_outboard <= 0:
            raise GridError("y_outboard", f"must be > 0 for a finite wing, got {self.y_outboard}")
        for name in ("stretch_x", "stretch_y", "stretch_z"):
            r = getattr(self, name)
            if not 1.0 <= r <= 1.5:
                raise GridError(name, f"must lie in [1, 1.5] (larger ratios reflect waves), got {r}")
        if not self.shear_length > 0:
            raise GridError("shear_length", f"must be > 0, got {self.shear_length}")
        if self.dz0 * 2 >= self.z_far:
            raise GridError("dz0", "first cell height must be well below z_far")


@dataclass
class ShearedGrid:
    """Faces, nodes, widths and metrics of one sheared block (nondimensional).

    Shapes: ni, nj, nk nodes. Padded node arrays (`*_p`) carry one ghost node each side, the
    mirror of the boundary node about the boundary face.
    """

    xi_f: np.ndarray   # [ni+1] xi faces
    y_f: np.ndarray    # [nj+1] span faces
    z_f: np.ndarray    # [nk+1] normal faces
    a_f: np.ndarray    # [nj+1] x_le at span faces
    b_f: np.ndarray    # [nj+1] chord at span faces
    da_f: np.ndarray   # [nj+1] a'(y) at span faces
    db_f: np.ndarray   # [nj+1] b'(y) at span faces
    a_n: np.ndarray    # [nj] x_le at nodes
    b_n: np.ndarray    # [nj] chord at nodes
    semispan: float
    i_le: int          # first node on the surface (xi_f[i_le] = 0)
    i_te: int          # last node on the surface (xi_f[i_te + 1] = 1)
    j_tip: int         # number of span nodes on the surface
    kc: int            # index of the mean-plane face (nodes kc-1 below, kc above)
    surf: np.ndarray = field(repr=False)  # [ni, nj] int8: OPEN, WING or WAKE
    shear_length: float = 1.0             # L_s: decay length of the shear outside the chord (xi units)
    j0: int = 0        # first span node on the surface (0: the root lies on the ymin face)
    breaks: tuple = ()  # span faces where a'(y) or b'(y) jumps (junctions of planform panels)

    # derived in __post_init__
    def __post_init__(self):
        self.xi = nodes_of(self.xi_f)
        self.y = nodes_of(self.y_f)
        self.z = nodes_of(self.z_f)
        self.ni, self.nj, self.nk = self.xi.size, self.y.size, self.z.size
        self.dxi = np.diff(self.xi_f)
        self.dy = np.diff(self.y_f)
        self.dz = np.diff(self.z_f)
        self.xi_p = _pad(self.xi, self.xi_f)
        self.y_p = _pad(self.y, self.y_f)
        self.z_p = _pad(self.z, self.z_f)
        # metric derivatives at nodes from face values, and the node value of S' as the cell mean
        # of S: together they give the discrete GCL d(xi_y/J)/dxi + d(1/J)/deta = 0 exactly
        self.da_n = np.diff(self.a_f) / self.dy
        self.db_n = np.diff(self.b_f) / self.dy
        S_f = shear_S(self.xi_f, self.shear_length)
        S_n = shear_S(self.xi, self.shear_length)
        dS_n = np.diff(S_f) / self.dxi                       # [ni]
        dS_f = shear_dS(self.xi_f, self.shear_length)        # [ni+1]
        self.S_n = S_n
        # x_xi and J at nodes [ni, nj], xi faces [ni+1, nj], eta faces [ni, nj+1]
        self.J_n = 1.0 / (1.0 + (self.b_n[None, :] - 1.0) * dS_n[:, None])
        self.J_x = 1.0 / (1.0 + (self.b_n[None, :] - 1.0) * dS_f[:, None])
        self.J_y = 1.0 / (1.0 + (self.b_f[None, :] - 1.0) * dS_n[:, None])
        # xi_y = -x_eta J at x-faces [ni+1, nj], at nodes [ni, nj], at y-faces [ni, nj+1]
        self.xiy_x = -(self.da_n[None, :] + S_f[:, None] * self.db_n[None, :]) * self.J_x
        self.xiy_n = -(self.da_n[None, :] + S_n[:, None] * self.db_n[None, :]) * self.J_n
        self.xiy_y = -(self.da_f[None, :] + S_n[:, None] * self.db_f[None, :]) * self.J_y

    @property
    def js(self) -> slice:
        """Span nodes on the surface."""
        return slice(self.j0, self.j0 + self.j_tip)

    @property
    def shape(self) -> tuple[int, int, int]:
        return (self.ni, self.nj, self.nk)

    @property
    def n_nodes(self) -> int:
        return self.ni * self.nj * self.nk

    def x_at(self, xi: np.ndarray) -> np.ndarray:
        """Physical x [len(xi), nj] of points at given xi on the span node lines."""
        S = shear_S(np.asarray(xi, float), self.shear_length)
        return self.a_n[None, :] + np.asarray(xi, float)[:, None] + (self.b_n[None, :] - 1.0) * S[:, None]

    def x_nodes(self) -> np.ndarray:
        """Physical x of the nodes [ni, nj] (the same for every k)."""
        return self.x_at(self.xi)

    def x_faces(self) -> np.ndarray:
        """Physical x of the xi faces [ni+1, nj]."""
        return self.x_at(self.xi_f)


def shear_S(xi: np.ndarray, L: float) -> np.ndarray:
    """S(xi): xi on [0, 1]; outside, S' decays as exp(-d/L) (value and slope continuous)."""
    xi = np.asarray(xi, float)
    up = np.minimum(xi, 0.0)
    down = np.maximum(xi - 1.0, 0.0)
    return (np.clip(xi, 0.0, 1.0) - L * (1.0 - np.exp(up / L)) + L * (1.0 - np.exp(-down / L)))


def shear_dS(xi: np.ndarray, L: float) -> np.ndarray:
    """S'(xi)."""
    xi = np.asarray(xi, float)
    return np.exp(np.minimum(xi, 0.0) / L) * np.exp(-np.maximum(xi - 1.0, 0.0) / L)


def _pad(nodes: np.ndarray, faces: np.ndarray) -> np.ndarray:
    """Nodes with a ghost each side, mirrored about the boundary faces."""
    return np.concatenate(([2 * faces[0] - nodes[0]], nodes, [2 * faces[-1] - nodes[-1]]))


def _blend(y, s, f_s, df_s, L):
    """Exponential blend beyond the tip: value and slope continuous at y = s, constant far out."""
    t = np.maximum(y - s, 0.0)
    e = np.exp(-t / L)
    return f_s + df_s * L * (1.0 - e), df_s * e


def _blend_chord(y, s, c_s, dc_s, L, c_far=1.0):
    """Chord of the mapping beyond the tip: value and slope continuous at y = s, tending to
    c_far (the root chord) far outboard, so J -> 1 and the outboard grid is not compressed:
    b = c_s + dc_s t e^{-t/L} + (c_far - c_s)(1 - e^{-t/L})^2,  t = y - s."""
    t = np.maximum(y - s, 0.0)
    e = np.exp(-t / L)
    b = c_s + dc_s * t * e + (c_far - c_s) * (1.0 - e) ** 2
    db = dc_s * e * (1.0 - t / L) + 2.0 * (c_far - c_s) * (1.0 - e) * e / L
    return b, db


def build_sheared_grid(spec: GridSpec, x_le, chord, dx_le, dchord, semispan: float, *,
                       span_faces: np.ndarray | None = None, inboard: float = 0.0,
                       z_top: float | None = None, open_below: bool = False,
                       breaks: tuple = ()) -> ShearedGrid:
    """Build a sheared grid around the lifting surfaces of one block.

    ``x_le, chord, dx_le, dchord`` are vectorised callables of y on the surface span, all in root
    chords. By default the surface spans [0, semispan] with its root on the ymin face (symmetry or
    interface) and ``spec.n_span`` cells clustered at the tip. ``span_faces`` gives the surface's
    span faces instead (e.g. several panels side by side, each boundary a face; ``semispan`` is
    then their extent) and ``inboard`` a far-field extension below the lowest face (full-span
    blocks). Beyond either end, x_le and chord are blended exponentially to constants (the
    "modified" shearing, smooth at the tip; notes §2.3) with blend length ``spec.tip_blend``
    (default: the larger of the end chord and 0.3 times the span); the chord of the mapping tends
    to the root chord far outboard. ``z_top``: the zmax face at this height (an interface plane
    above the surface, root chords) instead of the symmetric far field ``spec.z_far``.
    ``open_below``: the block starts at its zmin face z = 0 (an interface plane below it) and
    holds no surface (its mean-plane index is a placeholder). ``breaks``: the span positions of
    panel junctions (the mapping is not smooth there; kept for the interface transfers).
    """
    spec.check()
    if semispan <= 0:
        raise GridError("semispan", f"must be > 0, got {semispan}")
    # xi faces: clustered on the chord, geometric up- and downstream
    core = clustered_unit(spec.n_chord, spec.cluster_le, spec.cluster_te)
    xi_f = faces_with_extensions(core, spec.x_upstream, spec.x_downstream, spec.stretch_x)
    # span faces
    if span_faces is None:
        ycore = semispan * clustered_unit(spec.n_span, 0.0, spec.cluster_tip)
    else:
        ycore = np.asarray(span_faces, float)
        if ycore.ndim != 1 or ycore.size < 2 or np.any(np.diff(ycore) <= 0):
            raise GridError("span_faces", "must be a strictly increasing list of at least 2 faces")
    y_lo, y_hi = float(ycore[0]), float(ycore[-1])
    span = y_hi - y_lo
    if spec.quasi_2d:
        y_f = ycore
    else:
        y_f = faces_with_extensions(ycore, inboard * span, spec.y_outboard * span, spec.stretch_y)
    # normal faces: symmetric about z = 0, or cut at an interface plane z_top above it
    wz = geometric_extension(spec.dz0, spec.z_far, spec.stretch_z)
    zup = np.concatenate(([0.0], np.cumsum(wz)))
    if open_below:
        z_f = zup
    elif z_top is None:
        z_f = np.concatenate((-zup[::-1], zup[1:]))
    else:
        if not 2.0 * spec.dz0 < z_top < spec.z_far:
            raise GridError("z_top", f"the interface plane must lie between 2 dz0 and z_far, got {z_top}")
        wt = geometric_extension(spec.dz0, z_top, spec.stretch_z)
        z_f = np.concatenate((-zup[::-1], np.cumsum(wt)))
    kc = 2 if open_below else wz.size

    def end(y0):
        yy = np.array([y0])
        return (float(x_le(yy)[0]), float(dx_le(yy)[0]), float(chord(yy)[0]), float(dchord(yy)[0]))

    a_hi, da_hi, c_hi, dc_hi = end(y_hi)
    a_lo, da_lo, c_lo, dc_lo = end(y_lo)
    L_hi = spec.tip_blend if spec.tip_blend is not None else max(c_hi, 0.3 * span)
    L_lo = spec.tip_blend if spec.tip_blend is not None else max(c_lo, 0.3 * span)

    def ab(y):
        y = np.asarray(y, dtype=float)
        yc = np.clip(y, y_lo, y_hi)
        a, da = np.asarray(x_le(yc), float), np.asarray(dx_le(yc), float)
        b, db = np.asarray(chord(yc), float), np.asarray(dchord(yc), float)
        ao, dao = _blend(y, y_hi, a_hi, da_hi, L_hi)
        bo, dbo = _blend_chord(y, y_hi, c_hi, dc_hi, L_hi)
        a, b = np.where(y <= y_hi, a, ao), np.where(y <= y_hi, b, bo)
        da, db = np.where(y <= y_hi, da, dao), np.where(y <= y_hi, db, dbo)
        if inboard > 0.0:   # mirror of the outboard blend below the lowest surface face
            ai, dai = _blend(-y, -y_lo, a_lo, -da_lo, L_lo)
            bi, dbi = _blend_chord(-y, -y_lo, c_lo, -dc_lo, L_lo)
            low = y < y_lo
            a, b = np.where(low, ai, a), np.where(low, bi, b)
            da, db = np.where(low, -dai, da), np.where(low, -dbi, db)
        return a, b, da, db

    a_f, b_f, da_f, db_f = ab(y_f)
    a_n, b_n, _, _ = ab(nodes_of(y_f))
    if np.any(b_f <= 0) or np.any(b_n <= 0):
        raise GridError("planform", "local chord of the sheared mapping is not positive")
    ni, nj = xi_f.size - 1, y_f.size - 1
    i_le = int(np.searchsorted(xi_f, 0.0))
    i_te = int(np.searchsorted(xi_f, 1.0)) - 1
    j0 = int(np.searchsorted(y_f, y_lo))
    j_tip = ycore.size - 1
    surf = np.zeros((ni, nj), dtype=np.int8)
    if not open_below:
        surf[i_le : i_te + 1, j0 : j0 + j_tip] = WING
        surf[i_te + 1 :, j0 : j0 + j_tip] = WAKE
    return ShearedGrid(xi_f=xi_f, y_f=y_f, z_f=z_f, a_f=a_f, b_f=b_f, da_f=da_f, db_f=db_f,
                       a_n=a_n, b_n=b_n, semispan=span, i_le=i_le, i_te=i_te, j_tip=j_tip, kc=kc,
                       surf=surf, shear_length=spec.shear_length, j0=j0,
                       breaks=tuple(float(b) for b in breaks))
