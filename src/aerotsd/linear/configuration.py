"""The doublet lattice of a configuration case: non-planar boxes on every surface of every block,
the modes splined onto them by parts (the linear cross-check of a multiblock flutter run).

Panels: each straight segment of each surface's planform (between its break stations) becomes a
flat :class:`~aerotsd.linear.nonplanar.Panel` in the global frame, in metres: block point
(x_root + x_le(y_s) - x_le(0), y_root + side y_s, 0) mapped by the block's orientation and origin
(:mod:`aerotsd.multiblock.block`). Every panel has ``n_chord`` uniform chordwise boxes, so boxes
match along shared edges of equal chord (a tail root on the fuselage plate's edge, the fin root
on the vertical plate's top); the strips are about 1 / ``n_span`` root chords wide (at least 2
per segment), so a surface gets the same boxes in every configuration that holds it.

Modes: as :func:`~aerotsd.aeroelastic.parts.spline_modes_by_parts` does for the TSD grid, each
part's nodes are splined (infinite plate spline, Harder & Desmarais 1972) in its block's frame
onto the boxes of its own surface only (a control surface's part onto the boxes whose collocation
point lies in its region), the deflection being the displacement along the block's normal +z_b.
The lattice's box normal n is +-z_b (n = e_x x span direction, :mod:`.nonplanar`), so
h_n = (n . z_b) h_zb: the normalwash w / U = dh_n/dx + i (omega / U) h_n and the generalised
force Q_rs = q sum_boxes h_n,r dCp_s dS take the same form as on one planar wing (:mod:`.dlm`).
"""

from __future__ import annotations

import numpy as np

from ..interp import InfinitePlateSpline
from ..multiblock.block import to_block, to_global
from ..structure.errors import ModalDataError
from .dlm import ModalBoxes
from .nonplanar import NonplanarLattice, Panel

__all__ = ["BoxOwner", "configuration_lattice", "modal_boxes_by_parts"]


class BoxOwner:
    """Per box of a configuration lattice: block, surface, collocation chord fraction and span station."""

    def __init__(self, block, surface, xi, ys):
        self.block = np.asarray(block)       # [n] block index
        self.surface = np.asarray(surface)   # [n] surface names
        self.xi = np.asarray(xi, float)      # [n] chord fraction of the collocation point
        self.ys = np.asarray(ys, float)      # [n] span station y_s (case length units)


def configuration_lattice(blocks, *, c_ref: float, length_scale: float, n_span: int, n_chord: int, n_gl: int = 0):
    """(NonplanarLattice in metres, BoxOwner) of the surfaces of ``blocks`` (BlockModels of
    :func:`aerotsd.run.prepare`); ``c_ref`` case length units per root chord, ``length_scale``
    metres per case length unit; ``n_gl`` the kernel integrals' Gauss points (0: exponential fit)."""
    L = float(length_scale)
    surfaces = [(b, bm, ps) for b, bm in enumerate(blocks) for ps in bm.surfaces]
    if not surfaces:
        raise ValueError("blocks: no lifting surface in the configuration")
    width = float(c_ref) / int(n_span)
    panels, tags = [], []

    def glob(bm, xb, yb):          # block point (case units) -> global metres
        o = np.asarray(bm.origin, float) * c_ref
        return tuple(L * (o + to_global(bm.orientation, np.array([xb, yb, 0.0]))))

    for b, bm, ps in surfaces:
        pf = ps.surface.planform
        ys = np.asarray(pf.y, float)
        for k in range(ys.size - 1):
            ya, yb = ys[k], ys[k + 1]
            ra = ps.y_root + ps.side * ya
            rb = ps.y_root + ps.side * yb
            xa = ps.x_root + float(pf.x_le[k]) - float(pf.x_le[0])
            xb = ps.x_root + float(pf.x_le[k + 1]) - float(pf.x_le[0])
            name = ps.name if ys.size == 2 else f"{ps.name}.{k + 1}"
            panels.append(Panel(name=name, root_le=glob(bm, xa, ra), root_chord=L * float(pf.chord[k]),
                                tip_le=glob(bm, xb, rb), tip_chord=L * float(pf.chord[k + 1]),
                                n_span=max(2, int(round((yb - ya) / width))), n_chord=int(n_chord)))
            tags.append((b, bm, ps))
    lat = NonplanarLattice.from_panels(panels, n_gl=n_gl)
    blk, names = np.empty(lat.n, int), np.empty(lat.n, dtype=object)
    xi, ysta = np.empty(lat.n), np.empty(lat.n)
    for k, (b, bm, ps) in enumerate(tags):
        sel = np.flatnonzero(lat.panel_of == k)
        p = to_block(bm.orientation, lat.P[sel] / L - np.asarray(bm.origin, float) * c_ref)
        ysta[sel] = ps.local_y(p[:, 1])
        xi[sel] = (p[:, 0] - ps.x_le(p[:, 1])) / ps.chord(p[:, 1])
        blk[sel], names[sel] = b, ps.name
    return lat, BoxOwner(blk, names, xi, ysta)


def modal_boxes_by_parts(model, blocks, lattice: NonplanarLattice, owner: BoxOwner, parts, *, c_ref: float,
                         length_scale: float, exclude=(), max_outside: float = 0.1, merge_tol: float = 5e-3,
                         step: float = 1e-4) -> ModalBoxes:
    """The (SI) modes of ``model`` at the boxes of a :func:`configuration_lattice`, part by part
    (module doc). Same checks as the TSD's spline by parts (a part on a surface the case lacks, a
    surface without a part, nodes off their surface: errors naming the part); ``merge_tol`` and the
    central-difference ``step`` of the slopes in root chords."""
    from ..aeroelastic.parts import _in_control, part_nodes

    m = model.to_si()
    Lc = float(length_scale) * float(c_ref)          # metres per root chord
    names = [p.name for p in parts]
    unknown = sorted(set(exclude) - set(names))
    if unknown:
        raise ModalDataError("exclude", f"unknown part(s) {unknown}; parts: {names}")
    have = {ps.name for bm in blocks for ps in bm.surfaces}
    for p in parts:
        if p.name not in exclude and p.surface not in have:
            raise ModalDataError(f"parts.{p.name}", f"part '{p.name}' lies on surface '{p.surface}', which the case "
                                 f"does not have (surfaces: {sorted(have)}); list the part under exclude")
    index = {int(i): k for k, i in enumerate(m.node_ids)}
    xyz = m.node_xyz / Lc                                       # root chords, global
    n, nm = lattice.n, m.n_modes
    h, dhdx, hf = np.zeros((n, nm)), np.zeros((n, nm)), np.zeros((n, nm))
    taken = np.zeros(n, bool)
    d = step                                                    # root chords
    for b, bm in enumerate(blocks):
        zb = to_global(bm.orientation, [0.0, 0.0, 1.0])
        w_all = m.mode_shapes[:, :, :3] @ zb                    # [modes, nodes] along +z_b (m)
        p_all = to_block(bm.orientation, xyz - bm.origin)
        for ps in bm.surfaces:
            on = np.flatnonzero((owner.block == b) & (owner.surface == ps.name))
            sp = [p for p in parts if p.surface == ps.name and p.name not in exclude]
            if not sp:
                raise ModalDataError(f"blocks.{bm.name}.surfaces.{ps.name}",
                                     f"no structural part lies on surface '{ps.name}'")
            for p in sp:
                if p.control is not None:
                    sel = _in_control(ps.surface, p.control, owner.xi[on], owner.ys[on])
                elif p.cutout is not None:
                    sel = ~_in_control(ps.surface, p.cutout, owner.xi[on], owner.ys[on])
                else:
                    sel = np.ones(on.size, bool)
                ib = on[sel]
                if ib.size == 0:
                    continue
                if taken[ib].any():
                    raise ModalDataError(f"parts.{p.name}", f"part '{p.name}' claims boxes of surface '{ps.name}' "
                                         "another part has (a control surface split needs cutout on its host)")
                taken[ib] = True
                pts, wm = part_nodes(p, ps, index, p_all, w_all, m.node_ids, c_ref, max_outside, merge_tol)
                P = to_block(bm.orientation, lattice.P[ib] / Lc - bm.origin)
                F = to_block(bm.orientation, lattice.F[ib] / Lc - bm.origin)
                tx = np.concatenate([P[:, 0] - d, P[:, 0] + d, P[:, 0], F[:, 0]])
                ty = np.concatenate([P[:, 1], P[:, 1], P[:, 1], F[:, 1]])
                v, _ = InfinitePlateSpline(pts[:, 0], pts[:, 1], tx, ty)(wm)     # [targets, modes] (m)
                k = ib.size
                sgn = (lattice.N[ib] @ zb)[:, None]                 # n . z_b = +-1
                dhdx[ib] = sgn * (v[k:2 * k] - v[:k]) / (2.0 * d * Lc)
                h[ib] = sgn * v[2 * k:3 * k]
                hf[ib] = sgn * v[3 * k:]
    if not taken.all():
        bad = sorted(set(owner.surface[~taken]))
        raise ModalDataError("parts", f"{int((~taken).sum())} box(es) of surface(s) {bad} belong to no part")
    return ModalBoxes(h=h, dhdx=dhdx, hf=hf)
