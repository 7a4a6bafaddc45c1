"""Mode shapes splined by parts onto the surfaces of several blocks (seed section III.B).

A structure made of parts (horizontal tails, fuselage plates, fin, rudder) is splined part by
part: the nodes of each part, with the infinite plate spline (Harder & Desmarais 1972), to the
aerodynamic points of its own surface only, in its own block's frame. The deflection splined is
the displacement along the block's normal +z_b (global z for a horizontal block, -y for a vertical
one: multiblock/block.py), so a part rotating on a pivot or a hinge keeps its own rigid motion
without smearing it onto its neighbours. A control surface split off its surface (the rudder) is
a part of its own: the surface's cells whose node lies in the control surface's region (the
region of :meth:`~aerotsd.geometry.LiftingSurface.control_shape`) take the control surface's
spline, the others the surface's. The parts are then superposed into one shape per mode and block:
h at the surface nodes, the cell-averaged slope from h at the xi faces, and the 2 x 2 Gauss weights
of the generalised forces, as :func:`~aerotsd.aeroelastic.coupling.spline_modes` gives them for
one wing; every cell of every surface takes exactly one part.

Units: modes in SI; ``length_scale`` metres per case length unit, ``c_ref`` case length units per
root chord; the flow shapes are in root chords per unit q, the Gauss weights in m^3 per unit q.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from ..grid.sheared import WING
from ..interp import InfinitePlateSpline
from ..multiblock.block import to_block, to_global
from ..structure.errors import ModalDataError
from ..tsd.boundary import Shape, SurfaceCondition
from .coupling import _G, SplinedModes, _unique_nodes


@dataclass(frozen=True)
class StructuralPart:
    """One part of a structure: its nodes and the aerodynamic surface it lies on.

    ``control``: the part is that control surface of ``surface`` (only the cells in its region);
    ``cutout``: the part is ``surface`` without that control surface's cells; ``span_range``: the
    part's extent in the surface's span stations (planform length units; None: root to tip), used
    only to check that its nodes lie on it (a part may reach beyond the aerodynamic surface, as the
    vertical fuselage plate below the interface plane).
    """

    name: str
    surface: str
    node_ids: tuple
    control: str | None = None
    cutout: str | None = None
    span_range: tuple | None = None


def parts_from_assembly(asm) -> list[StructuralPart]:
    """The parts of an :class:`~aerotsd.structure.assembly.Assembly` (its structure description):
    every part on its case surface, a split control surface as a part of its own."""
    out = []
    for p in asm.spec.parts:
        rng = tuple(map(float, p.span.range)) if p.span.range is not None else None
        out.append(StructuralPart(p.name, p.surface, tuple(asm.part_nodes[p.name]), cutout=p.split, span_range=rng))
        if p.split is not None:
            out.append(StructuralPart(p.split, p.surface, tuple(asm.part_nodes[p.split]), control=p.split,
                                      span_range=rng))
    return out


def parts_from_structure(path) -> list[StructuralPart]:
    """The parts of a structure file (``structure.yaml`` of :mod:`aerotsd.structure.assembly`)."""
    from ..structure.assembly import build_assembly, load_structure

    spec, base = load_structure(path)
    return parts_from_assembly(build_assembly(spec, base))


@dataclass
class BlockModes:
    """Splined modes on every block of a configuration, in the order of the blocks.

    ``blocks[b]`` is the :class:`SplinedModes` of block ``names[b]`` (zero where no part moves it);
    ``owner[name]`` the part index [ni, nj] of each surface cell of that block (-1 off the
    surfaces), into ``parts``; ``excluded``: parts left without aerodynamic forces.
    """

    names: list
    blocks: list
    parts: list
    owner: dict = field(default_factory=dict)
    excluded: tuple = ()

    @property
    def condition_number(self) -> float:
        return max(m.condition_number for m in self.blocks)

    @property
    def n_modes(self) -> int:
        return self.blocks[0].gaf.shape[0]

    def block(self, name: str) -> SplinedModes:
        return self.blocks[self.names.index(name)]


def _in_control(surface, control: str, xi, ys) -> np.ndarray:
    """Cells whose node (chord fraction xi, span station ys) lies in the control surface's region,
    the predicate of LiftingSurface.control_shape."""
    cs = surface.control_surface(control)
    h = cs.hinge_fraction_at(ys)
    return (xi > h) & (ys >= cs.y_start) & (ys <= cs.y_end)


def check_part_nodes(part: StructuralPart, ps, xb, yb, zb, node_ids, c_ref: float, max_outside: float) -> None:
    """Nodes of ``part`` (block coordinates, root chords) within ``max_outside`` root chords of its
    surface ``ps`` (a PlacedSurface, planform units = c_ref root chords): out of the surface's plane,
    ahead of its leading edge or behind its trailing edge, beyond its span range."""
    pf = ps.surface.planform
    ys = ps.local_y(yb * c_ref)
    r0, r1 = part.span_range if part.span_range is not None else (0.0, pf.semispan)
    yc = np.clip(ys, 0.0, pf.semispan)
    xle = (ps.x_root + pf.x_le_at(yc) - pf.x_le[0]) / c_ref
    dx = np.maximum(xle - xb, xb - (xle + pf.chord_at(yc) / c_ref))
    dy = np.maximum(r0 - ys, ys - r1) / c_ref
    dist = np.maximum.reduce([np.maximum(dx, 0.0), np.maximum(dy, 0.0), np.abs(zb)])
    far = np.flatnonzero(dist > max_outside)
    if far.size:
        ids = np.asarray(node_ids)[far[:5]].tolist()
        raise ModalDataError(
            f"parts.{part.name}", f"{far.size} node(s) of part '{part.name}' lie more than {max_outside} root chords "
            f"from its surface '{part.surface}' (e.g. node ids {ids}, up to {dist.max():.3g} c_r away): the spline "
            "would extrapolate; check the units (length_scale), the part's surface and the block's placement")


def part_nodes(part: StructuralPart, ps, index: dict, p_all, w_all, node_ids, c_ref: float, max_outside: float,
               merge_tol: float):
    """(points [n, 2], deflections [n, modes]) of a part's nodes to spline: block coordinates
    ``p_all`` [nodes, 3] (root chords) and normal deflections ``w_all`` [modes, nodes] of every model
    node (``index``: node id -> row), the nodes checked (:func:`check_part_nodes`) and merged within
    ``merge_tol``. A node of the part missing from the model is an error naming the part."""
    miss = [i for i in part.node_ids if int(i) not in index]
    if miss:
        raise ModalDataError(f"parts.{part.name}", f"{len(miss)} node(s) of part '{part.name}' are not in the modal "
                             f"model (e.g. node ids {miss[:5]}): modes and structure description differ")
    idx = np.array([index[int(i)] for i in part.node_ids], int)
    pb = p_all[idx]
    check_part_nodes(part, ps, pb[:, 0], pb[:, 1], pb[:, 2], np.asarray(node_ids)[idx], c_ref, max_outside)
    return _unique_nodes(pb[:, :2], w_all[:, idx].T, merge_tol)


def spline_modes_by_parts(model, blocks, parts, *, c_ref: float, length_scale: float, exclude=(),
                          smoothing: float = 0.0, max_outside: float = 0.1, merge_tol: float = 5e-3) -> BlockModes:
    """Spline ``model`` (a ModalModel) part by part onto the surfaces of ``blocks`` (BlockModels of a
    prepared run, :func:`aerotsd.run.prepare`).

    ``parts``: :class:`StructuralPart` list (e.g. :func:`parts_from_structure`); ``exclude``: names of
    parts deliberately left without aerodynamic forces (their surfaces are not in the case, e.g. the
    fin of the horizontal-tail-only model); their nodes are not splined, the modal mass, damping and
    stiffness are unchanged. Every other part must lie on a surface of the case, every surface must
    take a part, and every part's nodes must be in the model and within ``max_outside`` root chords
    of its surface: otherwise an error names the part (and nodes). Nodes of the model in no part (the
    auxiliary grids of a hinge) are not splined.
    """
    m = model.to_si()
    L = float(length_scale) * float(c_ref)          # metres per root chord
    n = m.n_modes
    names = [p.name for p in parts]
    if len(set(names)) != len(names):
        raise ModalDataError("parts", f"part names must be unique; got {names}")
    unknown = sorted(set(exclude) - set(names))
    if unknown:
        raise ModalDataError("exclude", f"unknown part(s) {unknown}; parts: {names}")
    surfaces = {ps.name: bm for bm in blocks for ps in bm.surfaces}
    for p in parts:
        if p.name not in exclude and p.surface not in surfaces:
            raise ModalDataError(f"parts.{p.name}", f"part '{p.name}' lies on surface '{p.surface}', which the case "
                                 f"does not have (surfaces: {sorted(surfaces)}); list the part under exclude to leave "
                                 "it without aerodynamic forces")
    index = {int(i): k for k, i in enumerate(m.node_ids)}
    xyz = m.node_xyz / L                            # root chords, global
    out, owners = [], {}
    for bm in blocks:
        g = bm.grid
        h = np.zeros((n, g.ni, g.nj))
        slope = np.zeros((n, g.ni, g.nj))
        gaf = np.zeros((n, g.ni, g.nj))
        owner = np.full((g.ni, g.nj), -1)
        normal = to_global(bm.orientation, [0.0, 0.0, 1.0])
        w_all = m.mode_shapes[:, :, :3] @ normal    # [n_modes, n_nodes]: displacement along +z_b (m)
        p_all = to_block(bm.orientation, xyz - bm.origin)
        a_of = lambda y: np.interp(y, g.y_f, g.a_f)
        b_of = lambda y: np.interp(y, g.y_f, g.b_f)
        cond = 0.0
        for ps in bm.surfaces:
            sp = [(k, p) for k, p in enumerate(parts) if p.surface == ps.name and p.name not in exclude]
            where = f"blocks.{bm.name}.surfaces.{ps.name}"
            if not sp:
                raise ModalDataError(where, f"no structural part lies on surface '{ps.name}' (parts: "
                                     f"{ {p.name: p.surface for p in parts} })")
            plain = [p.name for _, p in sp if p.control is None]
            if len(plain) > 1:
                raise ModalDataError(where, f"parts {plain} all lie on surface '{ps.name}'; one part per surface "
                                     "(and one per control surface split off it)")
            cols = np.asarray(bm.columns[ps.name])
            ii = np.arange(g.i_le, g.i_te + 1)
            I, J = np.meshgrid(ii, cols, indexing="ij")
            XI = g.xi[I]
            YS = ps.local_y(g.y[J] * c_ref)
            for k, p in sp:
                if p.control is not None:
                    sel = _in_control(ps.surface, p.control, XI, YS)
                elif p.cutout is not None:
                    sel = ~_in_control(ps.surface, p.cutout, XI, YS)
                else:
                    sel = np.ones(I.shape, bool)
                sel &= g.surf[I, J] == WING
                clash = sel & (owner[I, J] >= 0)
                if clash.any():
                    raise ModalDataError(where, f"parts '{p.name}' and '{parts[owner[I, J][clash][0]].name}' both "
                                         "claim cells of the surface (a control surface split needs cutout on its host)")
                owner[I[sel], J[sel]] = k
                if not sel.any():
                    continue
                pts, wm = part_nodes(p, ps, index, p_all, w_all, m.node_ids, c_ref, max_outside, merge_tol)
                ci, cj = I[sel], J[sel]
                xf0, xf1 = g.xi_f[ci], g.xi_f[ci + 1]
                XN = g.a_n[cj] + g.b_n[cj] * g.xi[ci]
                XF0 = g.a_n[cj] + g.b_n[cj] * xf0
                XF1 = g.a_n[cj] + g.b_n[cj] * xf1
                xc, hx = 0.5 * (xf0 + xf1), 0.5 * (xf1 - xf0)
                yc, hy = 0.5 * (g.y_f[cj] + g.y_f[cj + 1]), 0.5 * (g.y_f[cj + 1] - g.y_f[cj])
                GY = yc[None, None, :] + _G * np.array([-1.0, 1.0])[None, :, None] * hy[None, None, :]
                GXI = xc[None, None, :] + _G * np.array([-1.0, 1.0])[:, None, None] * hx[None, None, :]
                GY, GXI = np.broadcast_arrays(GY, GXI)     # [2 (x), 2 (y), n_cells]
                GX = a_of(GY) + b_of(GY) * GXI
                Y = g.y[cj]
                tx = np.concatenate([XN, XF0, XF1, GX.ravel()])
                ty = np.concatenate([Y, Y, Y, GY.ravel()])
                ips = InfinitePlateSpline(pts[:, 0], pts[:, 1], tx, ty, smoothing=smoothing)
                cond = max(cond, ips.condition_number)
                vals, _ = ips(wm)                                       # [targets, n_modes], m per unit q
                nc = ci.size
                hN, hF0, hF1 = vals[:nc].T / L, vals[nc:2 * nc].T / L, vals[2 * nc:3 * nc].T / L
                hG = vals[3 * nc:].T.reshape((n,) + GX.shape)
                h[:, ci, cj] = hN
                slope[:, ci, cj] = (hF1 - hF0) / (XF1 - XF0)
                gaf[:, ci, cj] = (hG * b_of(GY)).sum(axis=(1, 2)) * hx * hy * L * L
            left = (owner[I, J] < 0) & (g.surf[I, J] == WING)
            if left.any():
                raise ModalDataError(where, f"{int(left.sum())} cell(s) of surface '{ps.name}' belong to none of its parts "
                                     f"{[p.name for _, p in sp]} (a split control surface without its own part?)")
        shapes = [Shape(f"mode{r + 1}", h[r], slope[r]) for r in range(n)]
        out.append(SplinedModes(shapes=shapes, gaf=gaf, condition_number=cond))
        owners[bm.name] = owner
    return BlockModes(names=[b.name for b in blocks], blocks=out, parts=list(parts), owner=owners,
                      excluded=tuple(exclude))


def modal_conditions(blocks, modes: BlockModes):
    """Surface conditions of the blocks with the splined modes as their shapes (in order) and each
    block's static slopes (alpha included) from the prepared run (``bm.bc``): one SurfaceCondition
    for one block, else a BlockConditions."""
    from ..multiblock.blockset import BlockConditions

    conds = []
    for bm, sm in zip(blocks, modes.blocks):
        c = SurfaceCondition(bm.grid, bm.bc.base_up, bm.bc.base_lo, 0.0, sm.shapes)
        c.base_up, c.base_lo = bm.bc.base_up.copy(), bm.bc.base_lo.copy()
        conds.append(c)
    return conds[0] if len(conds) == 1 else BlockConditions(conds)
