"""Run a validated case: configuration -> blocks (grid, surfaces, faces) -> interfaces -> march.

One path for one block or many: a case's ``geometry`` + ``grid`` + ``block`` is shorthand for a
configuration of one horizontal block with one surface; ``blocks`` + ``interfaces`` spell a
configuration out. Each block is an ordinary TSD block in its own coordinates, placed in the
global frame by its orientation and origin (multiblock/block.py); interfaces fill ghost planes
with Akima's methods inside every internal iteration (multiblock/blockset.py). Everything the
command line does is reachable from here (`run_case`).
"""

from __future__ import annotations

import time
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from . import __version__
from .geometry import ControlSurface, LiftingSurface, Planform, agard445_planform, f5_wing_planform, section_from_spec
from .geometry.placement import BlockPlanform, PlacedSurface
from .grid.sheared import WING, GridSpec, ShearedGrid, build_sheared_grid
from .grid.stretching import clustered_unit
from .io.case import AspectRatio, BlockSpec, Case, CaseError, Stations, SurfaceSpec, Trapezoid
from .multiblock.block import local_incidence, to_global
from .multiblock.blockset import BlockConditions, BlockSet
from .multiblock.interface import Interface, InterfaceError
from .tsd.boundary import Shape, SurfaceCondition, surface_slopes
from .tsd.coefficients import COEFFICIENT_SETS, custom
from .tsd.loads import Loads, compute_loads
from .tsd.march import ForcedHistory, SinusoidalMotion, SteadyControls, SteadyHistory, StepMotion, run_forced, solve_steady
from .tsd.solver import BlockSolver, SolverDivergence


@dataclass
class BlockModel:
    """One block of a configuration: placement, grid, solver, its surfaces and their columns."""

    name: str
    orientation: str
    origin: np.ndarray                 # global position of the block origin (root chords)
    grid: ShearedGrid
    solver: BlockSolver
    planform: BlockPlanform
    columns: dict                      # surface name -> span node indices j
    bc: SurfaceCondition | None = None
    sections: dict = field(default_factory=dict)   # surface name -> span fractions for plots

    empty: bool = False                # no surface: the grid follows a mapping planform

    @property
    def surfaces(self) -> list[PlacedSurface]:
        return [] if self.empty else self.planform.surfaces

    def surface(self, name: str) -> PlacedSurface:
        return next(s for s in self.surfaces if s.name == name)


@dataclass
class RunResult:
    case: Case
    blocks: list
    solver: object                      # BlockSolver (one block) or BlockSet
    c_ref: float
    interfaces: list = field(default_factory=list)
    steady: SteadyHistory = field(default_factory=SteadyHistory)
    forced: ForcedHistory | None = None
    steady_loads: object = None         # one block: its Loads; several: ConfigurationLoads
    block_loads: list | None = None     # Loads of every block (steady)
    surface_loads: dict | None = None   # SurfaceLoads of every surface (steady)
    error: str | None = None
    stats: dict = field(default_factory=dict)
    pivots: dict = field(default_factory=dict)   # pivot x (block coordinates) of each all-moving surface
    conditions: object = None           # SurfaceCondition (one block) or BlockConditions
    control_shapes: dict = field(default_factory=dict)   # (block, surface, control) -> Shape, for hinge moments

    # the one-block view (single-wing cases, the flutter chain)
    @property
    def grid(self) -> ShearedGrid:
        return self.blocks[0].grid

    @property
    def bc(self) -> SurfaceCondition:
        return self.blocks[0].bc

    @property
    def surface(self) -> LiftingSurface:
        return self.blocks[0].planform.surfaces[0].surface

    @property
    def multiblock(self) -> bool:
        return len(self.blocks) > 1


def build_planform(spec) -> Planform:
    if spec == "agard445":
        return agard445_planform()
    if spec == "f5":
        return f5_wing_planform()
    if isinstance(spec, Trapezoid):
        return Planform.trapezoid(spec.root_chord, spec.tip_chord, spec.semispan, sweep_le_deg=spec.sweep_le_deg)
    if isinstance(spec, AspectRatio):
        return Planform.from_aspect_ratio(spec.aspect_ratio, spec.taper_ratio, spec.sweep_le_deg, root_chord=spec.root_chord)
    if isinstance(spec, Stations):
        return Planform(y=np.array(spec.y, float), x_le=np.array(spec.x_le, float), chord=np.array(spec.chord, float))
    raise CaseError(f"geometry.planform: unknown form {spec!r}")


def _lifting_surface(g, base_dir: Path | None, where: str) -> LiftingSurface:
    pf = build_planform(g.planform)
    kw = dict(base_dir=base_dir) if base_dir is not None else {}
    root = section_from_spec(g.section, field=f"{where}.section", **kw)
    tip = section_from_spec(g.tip_section, field=f"{where}.tip_section", **kw) if g.tip_section is not None else None
    cs = tuple(ControlSurface(c.name, c.hinge_fraction, c.y_start, c.y_end) for c in g.control_surfaces)
    return LiftingSurface(planform=pf, root_section=root, tip_section=tip, twist_deg=tuple(g.twist_deg),
                          incidence_deg=g.incidence_deg, control_surfaces=cs)


def build_surface(case: Case, base_dir: Path | None = None) -> LiftingSurface:
    """The lifting surface of a one-wing case (``geometry``)."""
    return _lifting_surface(case.geometry, base_dir, "geometry")


def block_specs(case: Case) -> list[BlockSpec]:
    """The blocks of a case; the one-wing shorthand becomes one horizontal block."""
    if case.blocks is not None:
        return list(case.blocks)
    g = case.geometry
    faces = {"ymin": "symmetry"}
    if g.quasi_2d:
        faces["ymax"] = "symmetry"
    faces.update(case.block.faces)
    surf = SurfaceSpec(name="wing", planform=g.planform, section=g.section, tip_section=g.tip_section,
                       twist_deg=g.twist_deg, incidence_deg=g.incidence_deg, control_surfaces=g.control_surfaces,
                       n_span=case.grid.n_span, sections=list(case.output.sections))
    return [BlockSpec(name="wing", orientation=case.block.orientation, surfaces=[surf], grid=case.grid, faces=faces)]


def coefficients(case: Case):
    f = case.flow
    if isinstance(f.coefficients, str):
        return COEFFICIENT_SETS[f.coefficients](f.mach, f.gamma)
    return custom(f.mach, f.coefficients.F, f.coefficients.G, f.coefficients.H, f.gamma)


def flow_direction(case: Case) -> np.ndarray:
    """Unit free-stream direction in the global frame (x aft, y right, z up); beta > 0: wind from +y."""
    a, b = np.radians(case.flow.alpha_deg), np.radians(case.flow.beta_deg)
    return np.array([np.cos(a) * np.cos(b), -np.sin(b), np.sin(a) * np.cos(b)])


def _face_kinds(case: Case, spec: BlockSpec) -> dict:
    faces = {"ymin": "symmetry"}
    faces.update(spec.faces)
    for itf in case.interfaces:
        for f in itf.faces:
            b, face = f.split(".")
            if b == spec.name:
                if spec.faces.get(face, "interface") != "interface":
                    raise CaseError(f"blocks.{b}.faces.{face}: is '{spec.faces[face]}' but the face is an "
                                    f"interface ({' - '.join(itf.faces)})")
                faces[face] = "interface"
    for face, kind in faces.items():
        if kind == "interface" and not any(f"{spec.name}.{face}" in itf.faces for itf in case.interfaces):
            raise CaseError(f"blocks.{spec.name}.faces.{face}: 'interface' but no entry of interfaces joins it")
    return faces


def _interface_plane(case: Case, spec: BlockSpec, c_ref: float) -> float | None:
    """Height (block z, root chords) of the plane of this block's zmax interface: the partner
    block's face plane there, from the partner's origin and orientation."""
    for itf in case.interfaces:
        for me, other in ((0, 1), (1, 0)):
            b, face = itf.faces[me].split(".")
            if b != spec.name or face != "zmax":
                continue
            ob, oface = itf.faces[other].split(".")
            partner = next(p for p in case.blocks if p.name == ob)
            if oface not in ("ymin", "zmin"):
                raise CaseError(f"interfaces: {itf.faces[me]} (a top face) can join only a bottom face "
                                f"(ymin of a vertical block or zmin of a horizontal one); got {itf.faces[other]}")
            # the partner's face plane passes through its origin (its root face / lower face at 0)
            e_z = to_global(spec.orientation, [0.0, 0.0, 1.0])
            return float(np.dot(np.asarray(partner.origin, float) - np.asarray(spec.origin, float), e_z)) / c_ref
    return None


def _place(sspecs, surfaces: list[LiftingSurface], c_ref: float, n_span_total: int) -> list[PlacedSurface]:
    spans = np.array([s.planform.semispan for s in surfaces])
    out = []
    for ss, ls, sp in zip(sspecs, surfaces, spans):
        n = ss.n_span if ss.n_span is not None else max(2, int(round(n_span_total * sp / spans.sum())))
        out.append(PlacedSurface(name=ss.name, surface=ls, x_root=float(ss.root[0]), y_root=float(ss.root[1]),
                                 side=1 if ss.side == "right" else -1, n_span=n))
    return out


def build_block(case: Case, spec: BlockSpec, c_ref: float, base_dir: Path | None, coeffs) -> BlockModel:
    where = f"blocks.{spec.name}" if case.blocks is not None else "geometry"
    empty = not spec.surfaces
    sspecs = [spec.mapping] if empty else spec.surfaces
    surfaces = [_lifting_surface(s, base_dir, f"{where}.surfaces.{s.name}" if case.blocks is not None else where)
                for s in sspecs]
    placed = _place(sspecs, surfaces, c_ref, spec.grid.n_span)
    bp = BlockPlanform(placed, c_ref, block=spec.name)
    faces = _face_kinds(case, spec)
    gspec = GridSpec(**spec.grid.model_dump(), quasi_2d=case.geometry.quasi_2d if case.geometry else False)
    one = len(placed) == 1 and placed[0].side == 1 and placed[0].y_root == 0.0
    inboard = spec.y_inboard if spec.y_inboard is not None else (
        0.0 if faces.get("ymin") in ("symmetry", "interface", "antisymmetry") else spec.grid.y_outboard)
    if faces.get("ymin") in ("symmetry", "interface", "antisymmetry") and inboard == 0.0 and abs(bp.y_lo) > 1e-12:
        raise CaseError(f"{where}: the ymin face ({faces['ymin']}) lies at y_b = 0, but the lowest surface edge "
                        f"is at y_b = {bp.y_lo * c_ref:.6g}; place a root there or make ymin far field")
    z_top = _interface_plane(case, spec, c_ref) if case.blocks is not None else None
    open_below = faces.get("zmin") == "interface"
    if open_below and not empty:
        raise CaseError(f"{where}: a block whose zmin face is an interface starts at that plane and can hold no "
                        "surface (give a mapping instead of surfaces)")
    grid = build_sheared_grid(gspec, bp.x_le, bp.chord, bp.dx_le, bp.dchord, bp.y_hi - bp.y_lo,
                              span_faces=None if one else bp.span_faces(spec.grid.cluster_tip, clustered_unit),
                              inboard=inboard, z_top=z_top, open_below=open_below,
                              breaks=() if one else tuple(bp.edges[1:-1]))
    if empty:
        grid.surf[...] = 0
    origin = np.asarray(spec.origin, float) / c_ref
    solver = BlockSolver(grid, coeffs, faces, name=spec.name, orientation=spec.orientation, origin=origin)
    cols = {} if empty else bp.surface_columns(grid.y)
    sections = {s.name: list(s.sections) if s.sections is not None else list(case.output.sections)
                for s in spec.surfaces}
    return BlockModel(name=spec.name, orientation=spec.orientation, origin=origin, grid=grid, solver=solver,
                      planform=bp, columns=cols, sections=sections, empty=empty)


def _column_mask(grid: ShearedGrid, cols) -> np.ndarray:
    m = np.zeros((grid.ni, grid.nj), bool)
    m[:, cols] = True
    return m & (grid.surf == WING)


def block_slopes(bm: BlockModel, c_ref: float) -> tuple[np.ndarray, np.ndarray]:
    """Static slopes dz+/dx, dz-/dx [ni, nj] of every surface of a block (cell averages)."""
    g = bm.grid
    up, lo = np.zeros((g.ni, g.nj)), np.zeros((g.ni, g.nj))
    for ps in bm.surfaces:
        cols = bm.columns[ps.name]
        if ps.side == 1 and ps.y_root == 0.0 and len(bm.surfaces) == 1:
            u, lw = surface_slopes(g, ps.surface, c_ref)
        else:
            u, lw = _placed_slopes(g, ps, c_ref)
        m = _column_mask(g, cols)
        up, lo = np.where(m, u, up), np.where(m, lw, lo)
    return up, lo


def _placed_slopes(g: ShearedGrid, ps: PlacedSurface, c_ref: float):
    xc = np.broadcast_to(g.xi_f[:, None], (g.ni + 1, g.nj))
    ys = ps.local_y(np.broadcast_to(g.y[None, :], xc.shape) * c_ref)
    zu, zl = ps.surface.surface_z(xc, ys)
    d = g.b_n[None, :] * g.dxi[:, None] * c_ref
    return np.diff(zu, axis=0) / d, np.diff(zl, axis=0) / d


def surface_shape(bm: BlockModel, ps: PlacedSurface, c_ref: float, kind: str, axis_x: float = 0.25,
                  control: str | None = None) -> Shape:
    """Motion shape of one surface on its block (zero elsewhere): pitch about x = axis_x (root chords),
    plunge, or a control-surface rotation (TE down, per radian)."""
    g = bm.grid
    m = _column_mask(g, bm.columns[ps.name])
    x = g.x_nodes()
    if kind == "pitch":
        return Shape(f"pitch:{ps.name}", np.where(m, -(x - axis_x), 0.0), np.where(m, -1.0, 0.0))
    if kind == "plunge":
        return Shape(f"plunge:{ps.name}", np.where(m, 1.0, 0.0), np.zeros((g.ni, g.nj)))
    # control surface: z = shape(xc, y_s) / c_ref per radian; slope as a cell average
    ys = ps.local_y(np.broadcast_to(g.y[None, :], (g.ni, g.nj)) * c_ref)
    xcn = np.broadcast_to(g.xi[:, None], (g.ni, g.nj))
    h = ps.surface.control_shape(control, xcn, ys) / c_ref
    xf = np.broadcast_to(g.xi_f[:, None], (g.ni + 1, g.nj))
    hf = ps.surface.control_shape(control, xf, ps.local_y(np.broadcast_to(g.y[None, :], xf.shape) * c_ref)) / c_ref
    slope = np.diff(hf, axis=0) / (g.b_n[None, :] * g.dxi[:, None])
    return Shape(f"control:{control}", np.where(m, h, 0.0), np.where(m, slope, 0.0))


def _motion_shapes(case: Case, blocks: list[BlockModel], c_ref: float, pivots: dict) -> list[list[Shape]]:
    """One shape per block for the case's motion (a single generalised coordinate)."""
    m = case.run.motion
    all_names = [ps.name for bm in blocks for ps in bm.surfaces]
    chosen = m.surfaces if m.surfaces is not None else all_names
    unknown = [n for n in chosen if n not in all_names]
    if unknown:
        raise CaseError(f"run.motion.surfaces: unknown surface(s) {unknown}; defined: {all_names}")
    if m.kind == "control":
        owners = [(bm, ps) for bm in blocks for ps in bm.surfaces
                  if m.control in [c.name for c in ps.surface.control_surfaces]]
        if not owners:
            names = [c.name for bm in blocks for ps in bm.surfaces for c in ps.surface.control_surfaces]
            raise CaseError(f"run.motion.control: '{m.control}' is not a control surface; defined: {names}")
    shapes = []
    for bm in blocks:
        g = bm.grid
        h, slope = np.zeros((g.ni, g.nj)), np.zeros((g.ni, g.nj))
        for ps in bm.surfaces:
            if m.kind == "control":
                if m.control not in [c.name for c in ps.surface.control_surfaces]:
                    continue
                s = surface_shape(bm, ps, c_ref, "control", control=m.control)
            elif ps.name in chosen:
                pv = pivots.get(ps.name)
                s = surface_shape(bm, ps, c_ref, m.kind, axis_x=pv if pv is not None else m.axis_x)
            else:
                continue
            h, slope = h + s.h, slope + s.slope
        shapes.append([Shape(m.kind, h, slope)])
    return shapes


def _pivots(case: Case, blocks: list[BlockModel], c_ref: float, x0: float) -> dict:
    """Pivot x (block, root chords) of every all-moving surface."""
    out = {}
    for bs, bm in zip(block_specs(case), blocks):
        for ss in bs.surfaces:
            if ss.pivot is not None:
                ps = bm.surface(ss.name)
                out[ss.name] = (ps.x_root + ss.pivot * float(ps.surface.planform.chord[0])) / c_ref - x0
    return out


def _build_interfaces(case: Case, blocks: list[BlockModel]) -> list[Interface]:
    by = {b.name: b.solver for b in blocks}
    out = []
    for itf in case.interfaces:
        (ba, fa), (bb, fb) = (f.split(".") for f in itf.faces)
        try:
            kw = dict(margin=itf.margin, weight_reuse=itf.weight_reuse)
            out.append(Interface(by[ba], fa, by[bb], fb, method=itf.methods[0], **kw))
            out.append(Interface(by[bb], fb, by[ba], fa, method=itf.methods[1], **kw))
        except InterfaceError as exc:
            raise CaseError(f"interfaces ({' - '.join(itf.faces)}): {exc}") from None
    return out


def _check_layout(case: Case, blocks: list[BlockModel], interfaces: list[Interface]) -> None:
    """Before any work: surfaces inside their blocks, blocks not overlapping, interfaces covering
    the face wherever the surfaces are near."""
    if len(blocks) < 2:
        return
    boxes = []
    for bm in blocks:
        g = bm.grid
        lo = np.array([g.x_faces().min(), g.y_f[0], g.z_f[0]])
        hi = np.array([g.x_faces().max(), g.y_f[-1], g.z_f[-1]])
        corners = np.array([[a, b, c] for a in (lo[0], hi[0]) for b in (lo[1], hi[1]) for c in (lo[2], hi[2])])
        glob = to_global(bm.orientation, corners) + bm.origin
        boxes.append((bm.name, glob.min(axis=0), glob.max(axis=0), bm))
    # overlap: the boxes of two blocks may touch (share an interface plane) but not interpenetrate
    tol = 1e-9
    for i in range(len(boxes)):
        for j in range(i + 1, len(boxes)):
            (na, la, ha, _), (nb, lb, hb, _) = boxes[i], boxes[j]
            depth = np.minimum(ha, hb) - np.maximum(la, lb)
            if np.all(depth > tol):
                raise CaseError(f"blocks '{na}' and '{nb}' overlap (by {depth.min():.4g} root chords in the "
                                "thinnest direction); blocks may only touch at interface planes")
    # uncovered receivers near a surface: the interface does not reach where the flow is disturbed
    for itf in interfaces:
        mask = itf.transfer.mask
        if mask.all():
            continue
        ur, vr = itf.points
        near = np.zeros(mask.shape, bool)
        for bm in blocks:
            g = bm.grid
            wing = g.surf == WING
            if not wing.any():
                continue
            x = g.x_nodes()[wing]
            yb = np.broadcast_to(g.y[None, :], wing.shape)[wing]
            pts = to_global(bm.orientation, np.column_stack((x, yb, np.zeros_like(x)))) + bm.origin
            ax = int(np.argmax(np.abs(itf.receiver_normal)))
            inpl = [a for a in range(3) if a != ax]
            pu, pv = pts[:, inpl[0]], pts[:, inpl[1]]
            near |= (ur > pu.min() - 1.0) & (ur < pu.max() + 1.0) & (vr > pv.min() - 1.0) & (vr < pv.max() + 1.0)
        bad = near & ~mask
        if bad.any():
            idx = tuple(int(v) for v in np.argwhere(bad)[0])
            raise CaseError(f"interface {itf.receiver.name}.{itf.face} <- {itf.donor.name}.{itf.donor_face}: "
                            f"{int(bad.sum())} ghost-plane points within one root chord of a lifting surface lie "
                            f"outside the donor's node plane (first at index {idx}, ({ur[idx]:.3f}, {vr[idx]:.3f}));"
                            " extend the donor block there")


def prepare(case: Case, base_dir: Path | None = None) -> RunResult:
    """All set-up work (geometry, blocks, interfaces, surface conditions) before any iteration."""
    specs = block_specs(case)
    first = _lifting_surface(specs[0].surfaces[0], base_dir, "geometry")
    c_ref = case.reference.chord or float(first.planform.chord[0])
    # one-wing shorthand: the root leading edge is the origin, as always
    x0 = float(first.planform.x_le[0]) / c_ref if case.blocks is None else 0.0
    coeffs = coefficients(case)
    blocks = [build_block(case, s, c_ref, base_dir, coeffs) for s in specs]
    interfaces = _build_interfaces(case, blocks)
    _check_layout(case, blocks, interfaces)
    solver = blocks[0].solver if len(blocks) == 1 else BlockSet([b.solver for b in blocks], interfaces)
    res = RunResult(case=case, blocks=blocks, solver=solver, c_ref=c_ref, interfaces=interfaces)
    res.pivots = _pivots(case, blocks, c_ref, x0)
    m = case.run.motion
    shapes = [[] for _ in blocks]
    if case.run.kind == "forced":
        if m is None:
            raise CaseError("run.motion: required when run.kind is 'forced'")
        if m.law == "step" and (case.run.time_step is None or case.run.steps is None):
            raise CaseError("run.time_step, run.steps: required for a step motion (run.motion.law: step)")
        shapes = _motion_shapes(case, blocks, c_ref, res.pivots)
    direction = flow_direction(case)
    for bm, sh in zip(blocks, shapes):
        up, lo = block_slopes(bm, c_ref)
        for bs in (b for b in specs if b.name == bm.name):
            for ss in bs.surfaces:
                ps = bm.surface(ss.name)
                for c in ss.control_surfaces:     # static hinge rotations enter the slopes
                    if c.deflection_deg:
                        d = np.radians(c.deflection_deg) * surface_shape(bm, ps, c_ref, "control", control=c.name).slope
                        up, lo = up + d, lo + d
        bm.bc = SurfaceCondition(bm.grid, up, lo, local_incidence(bm.orientation, direction), sh)
    res.conditions = bm.bc if len(blocks) == 1 else BlockConditions([b.bc for b in blocks])
    return res


# ---- loads of a configuration ----------------------------------------------------------------

@dataclass
class SurfaceLoads:
    """Loads of one surface per unit dynamic pressure, in root chords (c_ref): forces / c_ref^2,
    moments / c_ref^3, global frame (x aft, y right, z up); Cp on the +z_b / -z_b sides (upper /
    lower of a horizontal surface, left / right of a vertical one, z_b = -y)."""

    name: str
    block: str
    cols: np.ndarray          # span node indices on the block
    eta: np.ndarray           # span fraction (root 0, tip 1) of each column
    xc: np.ndarray            # chord fraction of the chordwise nodes [n_c]
    cp_pos: np.ndarray        # [n_c, n_s] Cp on the +z_b side
    cp_neg: np.ndarray        # [n_c, n_s] Cp on the -z_b side
    cn: np.ndarray            # section normal-force coefficient (along +z_b, local chord)
    area: float
    force: np.ndarray         # [3] global
    moment: np.ndarray        # [3] about the global origin
    hinge: float | None       # pivot moment (nose up positive) of an all-moving surface
    controls: dict            # hinge moment of each control surface (TE down positive)
    normal: np.ndarray        # [3] global direction of +z_b

    @property
    def CN(self) -> float:
        """Normal-force coefficient (along +z_b) on the surface's own area."""
        return float(np.dot(self.force, self.normal) / self.area)

    @property
    def rolling_moment(self) -> float:
        """M_x about the x axis through the global origin (x points aft: positive lifts the right side)."""
        return float(self.moment[0])


def surface_loads(res: RunResult, block_loads: list[Loads]) -> dict:
    out = {}
    c_ref = res.c_ref
    for bm, L in zip(res.blocks, block_loads):
        g = bm.grid
        normal = to_global(bm.orientation, [0.0, 0.0, 1.0])
        x = g.x_nodes()
        dA = g.b_n[None, :] * g.dxi[:, None] * g.dy[None, :]
        dcp = np.where(g.surf == WING, L.cp_lo - L.cp_up, 0.0)
        sl = slice(g.i_le, g.i_te + 1)
        for ps in bm.surfaces:
            cols = bm.columns[ps.name]
            d = dcp[:, cols] * dA[:, cols]
            pts = np.stack(np.broadcast_arrays(x[:, cols], g.y[None, cols], 0.0), axis=-1)
            r = to_global(bm.orientation, pts) + bm.origin
            F = d[..., None] * normal
            force = F.sum(axis=(0, 1))
            moment = np.cross(r, F).sum(axis=(0, 1))
            pv = res.pivots.get(ps.name)
            hinge = None if pv is None else float(np.sum(d * (-(x[:, cols] - pv))))
            ctr = {}
            for c in ps.surface.control_surfaces:
                key = (bm.name, ps.name, c.name)
                if key not in res.control_shapes:     # built once: forced runs call this every step
                    res.control_shapes[key] = surface_shape(bm, ps, c_ref, "control", control=c.name)
                ctr[c.name] = float(np.sum(d * res.control_shapes[key].h[:, cols]))
            eta = np.abs(g.y[cols] * c_ref - ps.y_root) / ps.span
            cn = np.sum(dcp[:, cols] * g.dxi[:, None], axis=0)
            out[ps.name] = SurfaceLoads(name=ps.name, block=bm.name, cols=cols, eta=eta, xc=g.xi[sl],
                                        cp_pos=L.cp_up[sl][:, cols], cp_neg=L.cp_lo[sl][:, cols], cn=cn,
                                        area=float(np.sum(g.b_n[cols] * g.dy[cols])),
                                        force=force, moment=moment, hinge=hinge, controls=ctr, normal=normal)
    return out


def _surface_fields(sl: dict) -> dict:
    """Per-surface loads of one step for the harmonics: force, moment, pivot and control hinges."""
    fields = {}
    for name, s in sl.items():
        fields[f"{name}/force"] = s.force
        fields[f"{name}/moment"] = s.moment
        if s.hinge is not None:
            fields[f"{name}/hinge"] = np.array(s.hinge)
        for c, v in s.controls.items():
            fields[f"{name}/{c}_hinge"] = np.array(v)
    return fields


def block_record(res: RunResult, x_ref: float = 0.25):
    """record(solver, dt, scheme) for run_forced on one block: its CL, CM, section loads and Cp
    and, when it holds several surfaces (the horizontal tails alone), each surface's loads as
    :func:`configuration_record` gives them."""
    several = sum(len(b.surfaces) for b in res.blocks) > 1

    def record(solver, dt, sch):
        L = compute_loads(solver, dt, sch, x_ref=x_ref)
        fields = dict(cl=L.cl, cm=L.cm, cp_up=L.cp_up, cp_lo=L.cp_lo)
        if several:
            fields.update(_surface_fields(surface_loads(res, [L])))
        return L.CL, L.CM, fields
    return record


def configuration_record(res: RunResult, x_ref: float = 0.25):
    """record(solver, dt, scheme) for run_forced on several blocks: CL (global lift over the reference
    area), CM, and per-surface loads and Cp for the harmonics."""
    area = res.case.reference.area / res.c_ref**2 if res.case.reference.area else sum(
        float(np.sum(b.grid.b_n[b.grid.js] * b.grid.dy[b.grid.js])) for b in res.blocks if b.orientation == "horizontal" and not b.empty) or 1.0

    def record(solver, dt, sch):
        bl = [compute_loads(b.solver, dt, sch, x_ref=x_ref) for b in res.blocks]
        sl = surface_loads(res, bl)
        lift = sum(s.force[2] for s in sl.values())
        pitch = sum(s.moment[1] for s in sl.values())
        fields = _surface_fields(sl)
        for b, L in zip(res.blocks, bl):
            fields[f"{b.name}/cp_up"] = L.cp_up
            fields[f"{b.name}/cp_lo"] = L.cp_lo
        return lift / area, (pitch + x_ref * lift) / area, fields
    return record


def _rms_note(h: SteadyHistory) -> str:
    if not h.rms:
        return ""
    return f"rms {h.rms[-1]:.2e}" + (", converged" if h.converged else "")


def execute(res: RunResult, log=None, progress=None) -> RunResult:
    """March the prepared case; on divergence the partial histories stay in ``res``. ``progress``
    (an :class:`aerotsd.progress.Progress`) shows the steady iterations and the forced cycles."""
    from .progress import SILENT

    progress = progress or SILENT
    case = res.case
    t0 = time.perf_counter()
    cond = res.conditions
    try:
        st = case.run.steady
        m = case.run.motion
        if case.run.kind == "forced" and m.kind != "plunge" and m.mean_deg:
            # steady state at the mean position
            for bm in res.blocks:
                bm.bc.base_up += np.radians(m.mean_deg) * bm.bc.shapes[0].slope
                bm.bc.base_lo += np.radians(m.mean_deg) * bm.bc.shapes[0].slope
        h = res.steady
        with progress.stage("steady", total=st.max_iter, unit="iterations", count=lambda: h.iterations,
                            note=lambda: _rms_note(h)):
            solve_steady(res.solver, cond, SteadyControls(**st.model_dump()), history=h, log=log)
        _steady_loads(res)
        if log:
            log(f"steady: {res.steady.iterations} iterations, rms {res.steady.rms[-1]:.3e}, "
                f"converged {res.steady.converged}, CL {res.steady_loads.CL:+.5f}, CM {res.steady_loads.CM:+.5f}")
            if res.steady.block_drop:
                log("  residual drop per block: " + ", ".join(
                    f"{b.name} {d:.1e}" for b, d in zip(res.blocks, res.steady.block_drop)))
        if case.run.kind == "forced":
            amp = m.amplitude_deg if m.kind == "plunge" else np.radians(m.amplitude_deg)
            if m.law == "sinusoidal":
                motion = SinusoidalMotion(omega=2.0 * m.reduced_frequency, amplitude=np.array([amp]), mean=np.array([0.0]))
            else:
                motion = StepMotion(amplitude=np.array([amp]), mean=np.array([0.0]), ramp=m.ramp)
            res.forced = fh = ForcedHistory()
            x_ref = m.axis_x if m.kind == "pitch" else 0.25
            shown = (dict(total=case.run.cycles, unit="cycles", count=lambda: fh.steps // case.run.steps_per_cycle)
                     if m.law == "sinusoidal" else dict(total=case.run.steps, unit="steps", count=lambda: fh.steps))
            with progress.stage("forced", note=lambda: f"CL {fh.CL[-1]:+.5f}" if fh.CL else "", **shown):
                run_forced(res.solver, cond, motion, steps_per_cycle=case.run.steps_per_cycle, n_cycles=case.run.cycles,
                           n_harmonic_cycles=case.run.harmonic_cycles, dt=case.run.time_step, n_steps=case.run.steps,
                           time_order=case.run.time_order,
                           max_inner=case.run.max_inner, inner_tol=case.run.inner_tol,
                           x_ref=x_ref, history=res.forced, log=log,
                           record=(configuration_record if res.multiblock else block_record)(res, x_ref))
    except SolverDivergence as exc:
        res.error = str(exc)
    finally:
        res.stats = dict(wall_time_s=time.perf_counter() - t0, nodes=sum(b.grid.n_nodes for b in res.blocks),
                         grid_shape=list(res.grid.shape), version=__version__,
                         steady_iterations=res.steady.iterations, steady_restarts=len(res.steady.restarts),
                         forced_steps=res.forced.steps if res.forced else 0,
                         blocks={b.name: dict(grid_shape=list(b.grid.shape), nodes=b.grid.n_nodes) for b in res.blocks})
    return res


@dataclass
class ConfigurationLoads:
    CL: float
    CM: float
    surfaces: dict


def _steady_loads(res: RunResult) -> None:
    res.block_loads = [compute_loads(b.solver, None, None) for b in res.blocks]
    res.surface_loads = surface_loads(res, res.block_loads)
    if not res.multiblock:
        res.steady_loads = res.block_loads[0]
    else:
        CL, CM, _ = configuration_record(res)(res.solver, None, None)
        res.steady_loads = ConfigurationLoads(CL=CL, CM=CM, surfaces=res.surface_loads)


def run_case(case: Case, base_dir: Path | None, outdir: Path, log=None, progress=None) -> RunResult:
    """Prepare, march, write results.h5 and plots into ``outdir`` (also after a divergence);
    ``progress``: see :func:`execute`."""
    from .io.results import write_results

    res = prepare(case, base_dir)
    if log:
        shapes = ", ".join(f"{b.name} {b.grid.shape}" for b in res.blocks)
        log(f"case '{case.name}': grid {shapes} ({sum(b.grid.n_nodes for b in res.blocks)} nodes), M = {case.flow.mach}")
        for itf in res.interfaces:
            log(f"  interface {itf.receiver.name}.{itf.face} <- {itf.donor.name}.{itf.donor_face}: {itf.method}, "
                f"{100 * itf.covered:.0f} % of the face covered")
    execute(res, log, progress)
    outdir.mkdir(parents=True, exist_ok=True)
    write_results(res, outdir / "results.h5")
    if case.output.plots and res.steady_loads is not None:
        from .plotting.cp import plot_case
        plot_case(res, outdir)
    return res
