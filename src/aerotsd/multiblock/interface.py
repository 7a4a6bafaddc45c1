"""Block interfaces: the ghost ("imaginary") plane of one block filled from a neighbour's nodes.

Seed section II.C: two blocks share an interface plane (a face of each); each block's ghost
plane lies one spacing outside its face, at the neighbour's first node plane, and is filled by
interpolating the neighbour's nodes on that plane with Akima's methods: TOMS 760 where the
donor plane is a rectangular grid in the interface coordinates (the vertical block's bottom
plane), TOMS 526 where it is irregular (a swept, sheared donor). Both geometries are fixed, so
each transfer is set up once (526: one sparse matrix; 760: all geometry precomputed).

Coverage. A receiver is filled from the donor only where it lies inside the donor's node
region, at least ``margin`` donor cells in from its border (a polygon test against the ring of
donor nodes; the outline of a sheared plane need not be convex). Elsewhere the face acts as far
field (the ghost is extrapolated from the interior, as on a far-field face). So no receiver
depends on a triangle spanning a concave part of the donor outline, where 526's weights are
large, nor on Akima's extrapolation beyond the hull, which grows quadratically: with every
receiver in a donor cell the 526 weights stay bounded (max row sum of |W| reported as
``amplification``; about 1-2 where 526 is stable, against ~10 at the hull of a sheared plane).

Panels. A sheared plane's index-to-position map has a corner between the two rows either side
of a planform junction (the fuselage plate against a swept tail) or of a mirror plane: a field
smooth in space is not smooth in the donor's indices there, and 526 on the one index lattice
loses its order next to it (3.0e-4 against 1.8e-4 of the range on the tail's plane, 1.6 against
2.7 in observed order). So 526 works panel by panel: each panel's map is continued across its
ends, the neighbour's values are resampled onto the continued rows along their own rows, and
the receivers in the panel's span range are interpolated on that regular lattice.

Mirror symmetry. On a structured plane many neighbour distances and circumcircle tests tie, and
526's tie-breaks (nearest points, the diagonal of each cell) are not mirror symmetric, so a
symmetric field came back asymmetric by the interpolation error. When both planes and the
coverage are mirror images of themselves (the tail about the fin's plane), the 526 matrix W is
replaced by (W + R W D) / 2, R and D the reflections of receivers and donor nodes: an
interpolant as accurate as W that commutes with the reflection, so symmetric data give
symmetric ghost planes to round-off.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import scipy.sparse as sp
from matplotlib.path import Path as _Path

from ..interp import Akima526Operator, Akima760Operator
from ..grid.sheared import shear_S
from .block import to_global

AXIS_OF_FACE = {"xmin": (0, 0), "xmax": (0, 1), "ymin": (1, 0), "ymax": (1, 1), "zmin": (2, 0), "zmax": (2, 1)}


class InterfaceError(ValueError):
    """An interface that cannot be built; the message names the blocks and faces."""


def _is_tensor(u: np.ndarray, v: np.ndarray, rtol: float = 1e-12) -> bool:
    """True when u[i, j] depends on i only and v[i, j] on j only (a rectangular grid)."""
    su = np.ptp(u) or 1.0
    sv = np.ptp(v) or 1.0
    return bool(np.all(np.abs(u - u[:, :1]) <= rtol * su) and np.all(np.abs(v - v[:1, :]) <= rtol * sv))


def _rows_in_v(vd: np.ndarray, rtol: float = 1e-12) -> bool:
    """True when v[i, j] depends on j only and increases with it (every face plane of a sheared block)."""
    sv = np.ptp(vd) or 1.0
    return bool(np.all(np.abs(vd - vd[:1, :]) <= rtol * sv) and np.all(np.diff(vd[0]) > 0))


def index_coordinates(ud, vd, uq, vq):
    """Fractional donor indices (I, J) of points (uq, vq) inside a plane whose v depends on j only
    and whose u increases with i on every row: the exact inverse of the bilinear cell map."""
    v = vd[0]
    j = np.clip(np.searchsorted(v, vq, side="right") - 1, 0, v.size - 2)
    t = (vq - v[j]) / (v[j + 1] - v[j])
    line = (1.0 - t)[:, None] * ud[:, j].T + t[:, None] * ud[:, j + 1].T          # [m, n1]
    i = np.array([np.clip(np.searchsorted(row, q, side="right") - 1, 0, row.size - 2) for row, q in zip(line, uq)])
    r = np.arange(uq.size)
    s = (uq - line[r, i]) / (line[r, i + 1] - line[r, i])
    return i + s, j + t


# monomial coefficients of the cubic through (0, y0), (1, y1), (2, y2), (3, y3): c = _V4INV @ y
_V4INV = np.linalg.inv(np.vander(np.arange(4.0), 4, increasing=True))


def _invert_cubic4(y: np.ndarray, target: np.ndarray, s: np.ndarray, iterations: int = 12) -> np.ndarray:
    """s in [0, 3] with p(s) = target, p the cubic through (k, y[:, k]), k = 0..3 (increasing
    data); Newton from ``s``, kept inside the window."""
    c = y @ _V4INV.T
    for _ in range(iterations):
        p = c[:, 0] + s * (c[:, 1] + s * (c[:, 2] + s * c[:, 3]))
        dp = c[:, 1] + s * (2.0 * c[:, 2] + 3.0 * s * c[:, 3])
        s = np.clip(s - (p - target) / np.where(dp > 0, dp, np.inf), 0.0, 3.0)
    return s


def smooth_index_coordinates(ud, vd, uq, vq):
    """Fractional donor indices (I, J) of points (uq, vq) for a plane as in
    :func:`index_coordinates`, from the local cubic through four nodes of the index-to-position
    map in each direction instead of the bilinear cell map.

    The donor's nodes lie on a smooth (stretched, sheared) map of the indices, while the
    bilinear inverse treats it as piecewise linear: on a plane stretched by a ratio r per cell
    it places a point up to about (r - 1) / 8 of a cell off, an O(h^2) error in the data
    interpolated in index coordinates whatever the interpolation's order. The cubic inverse is
    exact for maps cubic in the indices (error O(h^4) on smooth ones). Planes with fewer than
    four nodes in a direction keep the bilinear inverse.
    """
    ud, vd = np.asarray(ud, float), np.asarray(vd, float)
    uq, vq = np.asarray(uq, float), np.asarray(vq, float)
    i0, j0 = index_coordinates(ud, vd, uq, vq)
    n1, n2 = ud.shape
    if n1 < 4 or n2 < 4 or uq.size == 0:
        return i0, j0
    w = np.clip(np.floor(j0).astype(int) - 1, 0, n2 - 4)            # 4-column window of each point
    cols = w[:, None] + np.arange(4)
    t = _invert_cubic4(vd[0][cols], vq, j0 - w)
    lag = np.stack([t ** 0, t, t * t, t ** 3], axis=1) @ _V4INV        # [m, 4] Lagrange weights at t
    row = np.einsum("mk,imk->mi", lag, ud[:, cols])                    # [m, n1] u along I at J = w + t
    if np.any(np.diff(row, axis=1) <= 0):
        return i0, j0
    ic = np.clip(np.floor(i0).astype(int) - 1, 0, n1 - 4)
    r = np.arange(uq.size)
    s = _invert_cubic4(row[r[:, None], ic[:, None] + np.arange(4)], uq, i0 - ic)
    return ic + s, w + t


def _ring(u: np.ndarray, v: np.ndarray, m: int) -> np.ndarray:
    """Closed outline [n, 2] of a structured node plane (u, v)[n1, n2] shrunk by m index rows."""
    u, v = u[m:u.shape[0] - m, m:u.shape[1] - m], v[m:v.shape[0] - m, m:v.shape[1] - m]
    if u.shape[0] < 2 or u.shape[1] < 2:
        return np.zeros((0, 2))
    pts = [np.column_stack((u[:, 0], v[:, 0])), np.column_stack((u[-1, 1:], v[-1, 1:])),
           np.column_stack((u[-2::-1, -1], v[-2::-1, -1])), np.column_stack((u[0, -2:0:-1], v[0, -2:0:-1]))]
    return np.concatenate(pts)


def coverage(ud, vd, ur, vr, margin: int = 1) -> np.ndarray:
    """Receivers (ur, vr)[m1, m2] inside the donor node region (ud, vd)[n1, n2], ``margin`` cells in."""
    ring = _ring(np.asarray(ud, float), np.asarray(vd, float), margin)
    if ring.shape[0] < 3:
        return np.zeros(np.shape(ur), dtype=bool)
    inside = _Path(ring, closed=False).contains_points(np.column_stack((np.ravel(ur), np.ravel(vr))))
    return inside.reshape(np.shape(ur))


@dataclass
class PlaneTransfer:
    """Interpolation from a donor node plane (u_d, v_d)[n1, n2] to the covered receivers."""

    method: str
    operator: object
    shape: tuple            # receiver plane shape
    mask: np.ndarray        # [shape] receivers filled from the donor
    flip: tuple = (False, False)   # 760: donor axes reversed to make them increasing

    @classmethod
    def build(cls, ud, vd, ur, vr, method: str = "auto", ncp: int = 4, margin: int = 1,
              mask: np.ndarray | None = None, breaks=()) -> "PlaneTransfer":
        """``breaks``: v positions between donor rows where the rows' u map has a corner (panel
        junctions, mirror planes); 526 in index coordinates then works panel by panel."""
        ud, vd, ur, vr = (np.asarray(a, float) for a in (ud, vd, ur, vr))
        mask = coverage(ud, vd, ur, vr, margin) if mask is None else np.asarray(mask, bool)
        tensor = _is_tensor(ud, vd)
        if method == "auto":
            method = "akima760" if tensor else "akima526"
        uq, vq = ur[mask], vr[mask]
        flip = (False, False)
        if method == "akima760":
            if not tensor:
                raise InterfaceError("interface.method: akima760 needs a rectangular donor plane; use akima526")
            xu, yv = ud[:, 0], vd[0, :]
            flip = (bool(xu[-1] < xu[0]), bool(yv[-1] < yv[0]))
            op = Akima760Operator(xu[::-1] if flip[0] else xu, yv[::-1] if flip[1] else yv, uq, vq)
        elif method == "akima526":
            index = _rows_in_v(vd)
            if index:   # 526 in the donor's index coordinates (see the module docstring)
                w = _index_526(ud, vd, uq, vq, ncp, breaks)
            else:
                w = _scattered_526(ud, vd, uq, vq, ncp, pad_u=3.0 * max(np.max(np.abs(np.diff(ud, axis=0))), 1e-12),
                                   pad_v=3.0 * max(np.max(np.abs(np.diff(vd, axis=1))), 1e-12))
            for axis in (0, 1):
                perms = _mirror_permutations(ud, vd, ur, vr, mask, axis)
                if perms is not None:           # impose the planes' mirror symmetry (docstring)
                    pr, pd = perms
                    w = (0.5 * (w + w[pr][:, pd])).tocsr()
            op = _Linear(w)
            method = "akima526-index" if index else "akima526"
        else:
            raise InterfaceError(f"interface.method: must be auto, akima760 or akima526, got '{method}'")
        return cls(method=method, operator=op, shape=ur.shape, mask=mask, flip=flip)

    @property
    def amplification(self) -> float:
        """Max over receivers of sum |w| (1 for an interpolant with positive weights)."""
        if self.method.startswith("akima526"):
            return float(np.abs(self.operator.matrix).sum(axis=1).max()) if self.mask.any() else 0.0
        return float("nan")

    def __call__(self, values: np.ndarray, reuse: bool = False) -> np.ndarray:
        """Ghost values [shape]; NaN where a receiver is not covered. ``reuse`` (760): with the
        data-dependent weights of the last call without it (:class:`Akima760Operator`); the
        526 transfer is linear and ignores it."""
        z = np.asarray(values, float)
        out = np.full(self.shape, np.nan)
        if not self.mask.any():
            return out
        if self.method == "akima760":
            zz = z[::-1] if self.flip[0] else z
            zz = zz[:, ::-1] if self.flip[1] else zz
            out[self.mask] = np.asarray(self.operator(np.ascontiguousarray(zz), reuse=reuse)).ravel()
        else:
            out[self.mask] = self.operator(z.ravel())
        return out


def _scattered_526(su, sv, tu, tv, ncp: int, pad_u: float, pad_v: float) -> sp.csr_matrix:
    """526 matrix [m, n1 * n2] from the donor nodes (su, sv)[n1, n2] to the points (tu, tv), using
    only the donor nodes within (pad_u, pad_v) of the points' box (the triangulation's cost grows fast)."""
    keep = np.ones(su.shape, bool)
    if tu.size:
        keep = ((su >= tu.min() - pad_u) & (su <= tu.max() + pad_u)
                & (sv >= tv.min() - pad_v) & (sv <= tv.max() + pad_v))
    w = Akima526Operator(su[keep], sv[keep], tu, tv, ncp=ncp).matrix.tocoo()
    cols = np.flatnonzero(keep.ravel())[w.col]
    return sp.csr_matrix((w.data, (w.row, cols)), shape=(tu.size, su.size))


def _lagrange(nodes: np.ndarray, q: float) -> np.ndarray:
    """Weights of the polynomial through ``nodes`` evaluated at q."""
    w = np.ones(nodes.size)
    for a in range(nodes.size):
        for b in range(nodes.size):
            if a != b:
                w[a] *= (q - nodes[b]) / (nodes[a] - nodes[b])
    return w


def _panels(v: np.ndarray, breaks) -> list:
    """(first row, end row, v_lo, v_hi) of each run of rows between the break positions."""
    cuts = sorted(float(b) for b in breaks if v[0] < b < v[-1])
    edges = [0] + [int(np.searchsorted(v, b)) for b in cuts] + [v.size]
    bounds = [-np.inf] + cuts + [np.inf]
    return [(a, b, lo, hi) for a, b, lo, hi in zip(edges[:-1], edges[1:], bounds[:-1], bounds[1:]) if b > a]


_EXT = 4    # rows continued beyond a panel's end (the 526 stencil and the receivers' padding)


def _continued_panel(ud: np.ndarray, v: np.ndarray, r0: int, r1: int, lo: int, hi: int):
    """The panel of rows r0..r1-1 continued smoothly over rows lo..hi-1: node positions U[n1, hi - lo]
    (outside rows from the cubic in v through the panel's end rows) and the matrix R that samples
    donor values at them (identity inside; outside, the cubic along each actual row in u)."""
    n1, n2 = ud.shape
    U = ud[:, lo:hi].copy()
    rows, cols, vals = [], [], []
    for j in range(lo, hi):
        jj = j - lo
        if r0 <= j < r1:
            rows.append(np.arange(n1) * (hi - lo) + jj)
            cols.append(np.arange(n1) * n2 + j)
            vals.append(np.ones(n1))
            continue
        ends = np.arange(r0, min(r0 + 4, r1)) if j < r0 else np.arange(max(r1 - 4, r0), r1)
        U[:, jj] = ud[:, ends] @ _lagrange(v[ends], v[j])
        row = ud[:, j]
        for i in range(n1):
            s = int(np.clip(np.searchsorted(row, U[i, jj]) - 2, 0, n1 - 4))
            rows.append(np.full(4, i * (hi - lo) + jj))
            cols.append((s + np.arange(4)) * n2 + j)
            vals.append(_lagrange(row[s:s + 4], U[i, jj]))
    R = sp.csr_matrix((np.concatenate(vals), (np.concatenate(rows), np.concatenate(cols))),
                      shape=(n1 * (hi - lo), n1 * n2))
    return U, R


def _index_526(ud, vd, uq, vq, ncp: int, breaks=()) -> sp.csr_matrix:
    """526 in the donor's index coordinates, panel by panel.

    The index-to-position map of a sheared plane has a corner between the two rows either side
    of a panel junction (or a mirror plane): a field smooth in (u, v) is not smooth in the
    indices there, and 526's cubic-order estimates lose their order. Each panel's map is
    therefore continued smoothly across its ends (the cubic through its end rows), the
    neighbour's values are sampled on the continued rows by the cubic along their own rows,
    and 526 interpolates on that regular lattice the receivers lying in the panel's v range.
    Without breaks this is 526 on the donor's own index lattice.
    """
    n2 = ud.shape[1]
    v = vd[0]
    rows, cols, vals = [], [], []
    for r0, r1, v_lo, v_hi in _panels(v, breaks):
        sel = np.flatnonzero((vq >= v_lo) & (vq < v_hi))
        if sel.size == 0:
            continue
        lo, hi = max(r0 - _EXT, 0), min(r1 + _EXT, n2)
        U, R = _continued_panel(ud, v, r0, r1, lo, hi)
        iq, jq = smooth_index_coordinates(U, np.broadcast_to(v[lo:hi], U.shape), uq[sel], vq[sel])
        I, J = np.meshgrid(np.arange(U.shape[0], dtype=float), np.arange(U.shape[1], dtype=float), indexing="ij")
        w = (_scattered_526(I, J, iq, jq, ncp, pad_u=3.0, pad_v=3.0) @ R).tocoo()
        rows.append(sel[w.row])
        cols.append(w.col)
        vals.append(w.data)
    if not rows:
        return sp.csr_matrix((uq.size, ud.size))
    return sp.csr_matrix((np.concatenate(vals), (np.concatenate(rows), np.concatenate(cols))),
                         shape=(uq.size, ud.size))


class _Linear:
    """A transfer that is one sparse matrix on the donor plane's values (526)."""

    def __init__(self, matrix):
        self.matrix = sp.csr_matrix(matrix)
        self.matrix.sort_indices()

    def __call__(self, z):
        return self.matrix @ z


def _mirror_permutations(ud, vd, ur, vr, mask, axis: int, rtol: float = 1e-10):
    """Index permutations (covered receivers, donor nodes) of the reflection that reverses plane
    axis ``axis`` when both node planes (and the coverage) are mirror images of themselves about
    one line; None otherwise."""
    c, o = (ud, vd) if axis == 0 else (vd, ud)
    cr, orr = (ur, vr) if axis == 0 else (vr, ur)
    rev = (lambda a: a[::-1]) if axis == 0 else (lambda a: a[:, ::-1])
    scale = max(np.ptp(c), np.ptp(o), 1e-300)
    mid = 0.5 * (c.max() + c.min())
    tol = rtol * scale
    sym = (np.abs(c + rev(c) - 2.0 * mid).max() <= tol and np.abs(o - rev(o)).max() <= tol
           and np.abs(cr + rev(cr) - 2.0 * mid).max() <= tol and np.abs(orr - rev(orr)).max() <= tol
           and np.array_equal(mask, rev(mask)))
    if not sym:
        return None
    ids = np.arange(mask.size).reshape(mask.shape)
    pos = np.full(mask.size, -1)
    pos[ids[mask]] = np.arange(int(mask.sum()))
    pr = pos[rev(ids)[mask]]
    pd = rev(np.arange(ud.size).reshape(ud.shape)).ravel()
    return pr, pd


def face_plane(solver, face: str, ghost: bool = False) -> np.ndarray:
    """Global coordinates [n1, n2, 3] of the node plane next to ``face`` (or of its ghost plane).

    The solver carries ``orientation`` and ``origin`` (global position of its block origin);
    the plane's index order is that of the face (the two other block axes in order).
    """
    g = solver.grid
    axis, hi = AXIS_OF_FACE[face]
    y = g.y
    if axis == 1:
        j = -1 if hi else 0
        if ghost:
            # ghost row: the mapping extended linearly through the boundary face
            f = -1 if hi else 0
            a = 2.0 * g.a_f[f] - g.a_n[j]
            b = 2.0 * g.b_f[f] - g.b_n[j]
            yv = g.y_p[-1 if hi else 0]
        else:
            a, b, yv = g.a_n[j], g.b_n[j], g.y[j]
        xx = a + g.xi + (b - 1.0) * shear_S(g.xi, g.shear_length)                  # [ni]
        X = np.broadcast_to(xx[:, None], (g.ni, g.nk))
        Y = np.full((g.ni, g.nk), yv)
        Z = np.broadcast_to(g.z[None, :], (g.ni, g.nk))
    elif axis == 2:
        X = g.x_nodes()
        Y = np.broadcast_to(y[None, :], X.shape)
        zv = (g.z_p[-1] if hi else g.z_p[0]) if ghost else g.z[-1 if hi else 0]
        Z = np.full(X.shape, zv)
    else:
        xi0 = (g.xi_p[-1] if hi else g.xi_p[0]) if ghost else g.xi[-1 if hi else 0]
        xx = g.x_at(np.array([xi0]))[0]                                               # [nj]
        X = np.broadcast_to(xx[:, None], (g.nj, g.nk))
        Y = np.broadcast_to(y[:, None], (g.nj, g.nk))
        Z = np.broadcast_to(g.z[None, :], (g.nj, g.nk))
    local = np.stack(np.broadcast_arrays(X, Y, Z), axis=-1)
    return to_global(solver.orientation, local) + np.asarray(solver.origin, float)


def face_position(solver, face: str) -> float:
    """Global coordinate of a boundary face's plane along its normal axis."""
    g = solver.grid
    axis, hi = AXIS_OF_FACE[face]
    if axis == 0:
        raise InterfaceError(f"block '{solver.name}': face {face}: x faces cannot be interfaces (sheared in x)")
    local = np.zeros(3)
    local[axis] = (g.y_f if axis == 1 else g.z_f)[-1 if hi else 0]
    p = to_global(solver.orientation, local) + np.asarray(solver.origin, float)
    n = np.abs(to_global(solver.orientation, np.eye(3)[axis]))
    return float(p[int(np.argmax(n))])


def align_ghost(solver, face: str, coordinate: float) -> None:
    """Put the ghost node of ``face`` at the global ``coordinate`` along the face normal (the
    neighbour's first node plane), so the interface fluxes use the true node distance."""
    g = solver.grid
    axis, hi = AXIS_OF_FACE[face]
    e = to_global(solver.orientation, np.eye(3)[axis])
    k = int(np.argmax(np.abs(e)))
    local = (coordinate - float(np.asarray(solver.origin, float)[k])) / e[k]
    arr = g.y_p if axis == 1 else g.z_p
    f = (g.y_f if axis == 1 else g.z_f)[-1 if hi else 0]
    if (local - f) * (1 if hi else -1) <= 0:
        raise InterfaceError(f"block '{solver.name}': face {face}: the neighbour's node plane is not outside the face")
    arr[-1 if hi else 0] = local


def face_values(solver, face: str) -> np.ndarray:
    """phi on the node plane next to ``face``, in the face's index order."""
    axis, hi = AXIS_OF_FACE[face]
    idx = [slice(None)] * 3
    idx[axis] = -1 if hi else 0
    return solver.phi[tuple(idx)]


def outward_normal(solver, face: str) -> np.ndarray:
    axis, hi = AXIS_OF_FACE[face]
    n = np.zeros(3)
    n[axis] = 1.0 if hi else -1.0
    return to_global(solver.orientation, n)


def _donor_mirrors(donor, donor_face: str) -> list:
    """(plane index axis, high end, sign, global axis, face coordinate) of each symmetry or
    antisymmetry face of ``donor`` bordering the node plane next to ``donor_face``."""
    from ..tsd.solver import FACES

    axis_d, _ = AXIS_OF_FACE[donor_face]
    out = []
    for pos, a in enumerate(b for b in range(3) if b != axis_d):
        if a == 0:
            continue
        for hi in (0, 1):
            name = FACES[2 * a + hi]
            kind = donor.faces[name]
            if kind in ("symmetry", "antisymmetry"):
                k = int(np.argmax(np.abs(to_global(donor.orientation, np.eye(3)[a]))))
                out.append((pos, hi, 1.0 if kind == "symmetry" else -1.0, k, face_position(donor, name)))
    return out


class Interface:
    """Fill ``receiver``'s ghost plane on ``face`` from ``donor``'s nodes next to ``donor_face``.

    Both faces must lie in one global plane and face each other. ``method``: auto (760 for a
    rectangular donor plane, else 526), akima760 or akima526. ``weight_reuse`` (760): exchanges
    that use one set of Akima's data-dependent weights, recomputed at the first exchange after
    :meth:`begin_step` and every ``weight_reuse`` exchanges (1: the method as published at every
    exchange). In between the exchange is linear in the donor values; a converged steady state
    has the same ghost plane either way (the weights are then those of the final data).
    """

    def __init__(self, receiver, face: str, donor, donor_face: str, method: str = "auto", margin: int = 1,
                 ncp: int = 4, weight_reuse: int = 12):
        self.receiver, self.face, self.donor, self.donor_face = receiver, face, donor, donor_face
        if int(weight_reuse) < 1:
            raise InterfaceError(f"interface {receiver.name}.{face}: weight_reuse must be >= 1, got {weight_reuse}")
        self.weight_reuse, self._since = int(weight_reuse), 0
        where = f"interface {receiver.name}.{face} <- {donor.name}.{donor_face}"
        nr, nd = outward_normal(receiver, face), outward_normal(donor, donor_face)
        if not np.allclose(nr, -nd, atol=1e-12):
            raise InterfaceError(f"{where}: the faces do not face each other (outward normals {nr} and {nd})")
        self.receiver_normal = nr
        ax = int(np.argmax(np.abs(nr)))
        inplane = [a for a in range(3) if a != ax]
        # the two faces must be one plane; the ghost plane then sits at the donor's node plane
        fr, fd = face_position(receiver, face), face_position(donor, donor_face)
        if abs(fr - fd) > 1e-9 * max(1.0, abs(fr)):
            raise InterfaceError(f"{where}: the faces are not one plane (global {'xyz'[ax]} = {fr:.6g} and {fd:.6g})")
        plane_d = face_plane(donor, donor_face)
        align_ghost(receiver, face, float(np.mean(plane_d[..., ax])))
        plane_r = face_plane(receiver, face, ghost=True)
        # a symmetry face of the donor next to the plane: its mirror image extends the donor plane
        self._mirrors = _donor_mirrors(donor, donor_face)
        plane_d = self._extend(plane_d, coordinates=True)
        ur, vr = plane_r[..., inplane[0]], plane_r[..., inplane[1]]
        ud, vd = plane_d[..., inplane[0]], plane_d[..., inplane[1]]
        self.points = (ur, vr)
        self.transfer = PlaneTransfer.build(ud, vd, ur, vr, method=method, ncp=ncp, margin=margin,
                                            breaks=self._breaks(inplane[1]))
        if not self.transfer.mask.any():
            raise InterfaceError(f"{where}: no ghost-plane point lies inside the donor's node plane "
                                 "(the blocks do not overlap on the interface)")

    def _breaks(self, v_axis: int) -> tuple:
        """Global v positions where the donor plane's rows change panel: the planform junctions of
        a z face's span rows and the mirror faces whose images extend the plane (``_extend``)."""
        out = []
        if AXIS_OF_FACE[self.donor_face][0] == 2:
            for yb in getattr(self.donor.grid, "breaks", ()):
                p = to_global(self.donor.orientation, np.array([0.0, yb, 0.0])) + np.asarray(self.donor.origin, float)
                out.append(float(p[v_axis]))
        out += [f for pos, hi, sign, k, f in self._mirrors if pos == 1 and k == v_axis]
        return tuple(sorted(out))

    @property
    def method(self) -> str:
        return self.transfer.method

    @property
    def covered(self) -> float:
        return float(self.transfer.mask.mean())

    def _extend(self, a: np.ndarray, coordinates: bool = False) -> np.ndarray:
        """Donor plane data (values, or global coordinates [..., 3]) with two mirrored rows added
        beyond each symmetry (antisymmetry) face of the donor that borders the plane."""
        for pos, hi, sign, k, f in self._mirrors:
            rows = np.take(a, [-1, -2] if hi else [1, 0], axis=pos)
            if coordinates:
                rows = rows.copy()
                rows[..., k] = 2.0 * f - rows[..., k]
            else:
                rows = sign * rows
            a = np.concatenate((a, rows) if hi else (rows, a), axis=pos)
        return a

    def begin_step(self) -> None:
        """A new time step: the next exchange recomputes the 760 weights."""
        self._since = 0

    def exchange(self) -> None:
        reuse = 0 < self._since < self.weight_reuse
        self._since = self._since + 1 if reuse else 1
        new = self.transfer(self._extend(face_values(self.donor, self.donor_face)), reuse=reuse)
        self.receiver.set_ghost(self.face, new, self.transfer.mask)
