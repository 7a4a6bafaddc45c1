"""A plate-and-beam finite-element model of a configuration of lifting surfaces, written as a
NASTRAN SOL 103 bulk-data deck (MYSTRAN).

Each *part* is a structured CQUAD4 mesh on the planform of one of the case's lifting surfaces,
placed in the global frame exactly as the aerodynamics places it (block orientation and origin,
surface root and side: the same geometry objects), scaled to metres by ``length_scale``. A
surface with a control surface may be *split*: the control surface becomes its own part with its
own nodes, joined to the rest along the hinge line. Parts meet by *merging* coincident nodes
(continuous structure), by *joints* (coincident node pairs tied in translation, free about an axis
with a torsional spring: an all-moving surface's pivot, a control surface's hinge), and carry
*edge beams* (CBAR) and lumped masses (CONM2). One node (or one edge) is clamped.

Sizing rule (documented with the example that uses it): a plate's thickness is ``factor`` times
the local aerofoil thickness (``thickness: aerofoil``), or ``factor`` times a thickness ratio of
the reference length (``thickness: {ratio: r}``, for flat-plate aerodynamic surfaces), never below
``minimum_thickness``; each element gets the area means of t and t^3 (PSHELL T and 12I/T^3, as
the AGARD 445.6 plate). A joint's torsional spring is ``k = I_axis (2 pi f)^2`` from a stated
frequency f of the rigid moving part rotating about the axis on a fixed support, I_axis the
moving part's lumped mass moment of inertia about the axis.

Joint mechanics in the deck (MYSTRAN supports RBE2, MPC, CELAS2 between grid components, no
scalar points):
- translations of each pair tied by RBE2 (CM = 123, the moving node dependent);
- a *pivot* (one pair) ties also the two rotations normal to the axis: RBE2 components when the
  axis is a basic axis, else two MPC equations;
- the spring acts on the relative rotation about the axis, e.(w_b - w_a): through CELAS2 between
  the two nodes' rotation component when the axis is a basic axis, else through two auxiliary
  grids whose T1 equals e.w of either node (MPC) and a CELAS2 between them (no mass, no other
  stiffness: their other components are removed by MYSTRAN's AUTOSPC);
- a *hinge* (a line of pairs) is free about the hinge line at every pair (bearings) and carries
  the spring at one pair (the actuator).

Units: SI (m, kg, N, s). Ids: the nodes of part k (1-based, in order) are 100000 k + local index
(a CQUAD4 takes its first corner's id); CBAR 10000000 + 10000 (beam) + n, CONM2 20000001 + n, joint
elements 30000001 + n, PBAR 40000001 + beam, auxiliary grids 90000001 + n.

Lumped mass (MYSTRAN's default): a quarter of each CQUAD4's mass at each corner, half a CBAR's at
each end; :meth:`Assembly.mass_properties` sums the same lumps, so
it equals MYSTRAN's GRID POINT WEIGHT GENERATOR (PARAM GRDPNT) to its printed digits.
"""

from __future__ import annotations

import itertools
import math
from dataclasses import dataclass, field
from pathlib import Path
from typing import Literal

import numpy as np
import yaml
from scipy.spatial import cKDTree
from pydantic import BaseModel, ConfigDict, Field, ValidationError

from .errors import StructureError

__all__ = ["StructureSpec", "PlacedPart", "Assembly", "build_assembly", "load_structure",
           "surfaces_from_case", "parse_weight_summary"]


# ---------------------------------------------------------------------------------------------
# input schema (structure YAML)
class _M(BaseModel):
    model_config = ConfigDict(extra="forbid")


class Stations(_M):
    """Mesh stations along one direction: ``n`` cells, uniform between ``breaks`` (each break is a
    node line), or explicit ``stations``; ``range`` overrides the extent (span: planform length
    units, may reach beyond the surface's root or tip; chord: fractions)."""

    n: int | None = Field(None, ge=1, le=400)
    breaks: list[float] = []
    stations: list[float] | None = None
    range: tuple[float, float] | None = None


class Material(_M):
    E: float = Field(gt=0.0, description="Young's modulus, Pa")
    nu: float = Field(gt=-1.0, lt=0.5)
    rho: float = Field(gt=0.0, description="density, kg/m^3")


class Orthotropy(_M):
    """Equivalent-plate orthotropy of the lifting surfaces: E1 = E along the mid-chord line."""

    E2_ratio: float = Field(gt=0.0, le=1.0, description="E2 / E1 (across the mid-chord line)")
    G12_ratio: float = Field(gt=0.0, le=1.0, description="G12 / E1")


class PartSpec(_M):
    name: str
    surface: str = Field(description="name of the case's lifting surface the part lies on")
    chord: Stations = Stations(n=8)
    span: Stations = Stations(n=8)
    thickness: Literal["aerofoil"] | dict = "aerofoil"
    split: str | None = Field(None, description="control surface of the surface made a part of its own "
                                                "(named after the control surface)")


class BeamSpec(_M):
    name: str
    part: str
    edge: Literal["root", "tip", "le", "te"]
    box: tuple[float, float, float] = Field(description="rectangular tube: width in the part's plane, height "
                                                        "along its normal, wall; case length units")


class JointSpec(_M):
    name: str
    kind: Literal["pivot", "hinge"]
    moving: str = Field(description="the part that rotates")
    fixed: str = Field(description="the part it is attached to")
    xi: float | None = Field(None, description="pivot: chord fraction of the moving part's root node "
                                               "(default: the case surface's pivot)")
    y: float = Field(0.0, description="pivot: span station of that node (planform units)")
    axis: tuple[float, float, float] | None = Field(None, description="pivot axis, global (default: the "
                                                                      "block's y_b)")
    actuator_y: float | None = Field(None, description="hinge: span station of the spring (default: mid-hinge)")
    frequency_hz: float = Field(gt=0.0, description="rigid rotation frequency setting the spring")


class MassSpec(_M):
    name: str
    part: str
    xi: float
    y: float
    mass: float = Field(gt=0.0)


class ClampSpec(_M):
    """The clamped node (all six components): a part's node at (xi, y), or every node of one of its
    edges (``edge``: root, tip, le, te)."""

    part: str
    xi: float | None = None
    y: float | None = None
    edge: Literal["root", "tip", "le", "te"] | None = None


class StructureSpec(_M):
    case: str = Field(description="the aerodynamic case file (relative to this file)")
    length_scale: float = Field(gt=0.0, description="metres per case length unit")
    material: Material
    thickness_factor: float = Field(gt=0.0)
    minimum_thickness: float = Field(0.0, ge=0.0, description="m")
    orthotropy: Orthotropy | None = Field(None, description="MAT8 for the parts of aerofoil thickness, fibres "
                                                             "along each surface's mid-chord line")
    n_modes: int = Field(29, ge=1)
    parts: list[PartSpec]
    merge: list[tuple[str, str]] = []
    beams: list[BeamSpec] = []
    joints: list[JointSpec] = []
    masses: list[MassSpec] = []
    clamp: ClampSpec


def load_structure(path) -> tuple[StructureSpec, Path]:
    """Read and validate a structure YAML file; errors name the field."""
    path = Path(path)
    try:
        data = yaml.safe_load(path.read_text())
    except (OSError, yaml.YAMLError) as exc:
        raise StructureError(str(path), f"cannot read structure file: {exc}") from None
    try:
        return StructureSpec.model_validate(data), path.parent
    except ValidationError as exc:
        e = exc.errors()[0]
        raise StructureError(".".join(str(p) for p in e["loc"]) or str(path), e["msg"]) from None


# ---------------------------------------------------------------------------------------------
# the aerodynamic geometry
@dataclass(frozen=True)
class PlacedPart:
    """A lifting surface placed in the global frame (case length units): root LE ``origin``,
    chordwise unit vector ``e_x``, spanwise ``e_s`` (the side included)."""

    name: str
    surface: object          # geometry.LiftingSurface
    origin: np.ndarray
    e_x: np.ndarray
    e_s: np.ndarray
    pivot: float | None = None

    @property
    def normal(self) -> np.ndarray:
        n = np.cross(self.e_x, self.e_s)
        return n / np.linalg.norm(n)

    def point(self, xi, y) -> np.ndarray:
        """Global points (case units) of chord fractions xi at span stations y (broadcast), [..., 3]."""
        pf = self.surface.planform
        xi, y = np.broadcast_arrays(np.asarray(xi, float), np.asarray(y, float))
        xl = pf.x_le_at(y) - pf.x_le[0] + xi * pf.chord_at(y)
        return self.origin + xl[..., None] * self.e_x + y[..., None] * self.e_s


def surfaces_from_case(case_path) -> dict[str, PlacedPart]:
    """Every lifting surface of a case, placed in the global frame (case length units), built with
    the aerodynamics' own objects (planform, sections, block orientation)."""
    from ..geometry import ControlSurface, LiftingSurface, section_from_spec
    from ..io.case import load_case
    from ..multiblock.block import to_global
    from ..run import block_specs, build_planform

    case, base = load_case(case_path)
    out = {}
    for b in block_specs(case):
        origin = np.asarray(b.origin, float)
        for s in b.surfaces:
            where = f"blocks.{b.name}.surfaces.{s.name}"
            root = section_from_spec(s.section, field=f"{where}.section", base_dir=base)
            tip = (section_from_spec(s.tip_section, field=f"{where}.tip_section", base_dir=base)
                   if s.tip_section is not None else None)
            cs = tuple(ControlSurface(c.name, c.hinge_fraction, c.y_start, c.y_end) for c in s.control_surfaces)
            ls = LiftingSurface(planform=build_planform(s.planform), root_section=root, tip_section=tip,
                                twist_deg=tuple(s.twist_deg), incidence_deg=s.incidence_deg, control_surfaces=cs)
            side = 1.0 if s.side == "right" else -1.0
            out[s.name] = PlacedPart(
                name=s.name, surface=ls,
                origin=origin + to_global(b.orientation, [s.root[0], s.root[1], 0.0]),
                e_x=to_global(b.orientation, [1.0, 0.0, 0.0]), e_s=side * to_global(b.orientation, [0.0, 1.0, 0.0]),
                pivot=s.pivot)
    return out


# ---------------------------------------------------------------------------------------------
def _stations(st: Stations, lo: float, hi: float, where: str) -> np.ndarray:
    if st.range is not None:
        lo, hi = map(float, st.range)
    if st.stations is not None:
        v = np.array(sorted(st.stations), float)
        if v.size < 2:
            raise StructureError(where, "needs at least 2 stations")
        return v
    pts = [lo] + sorted(b for b in st.breaks if lo < b < hi) + [hi]
    n = st.n or 8
    L = hi - lo
    out = [lo]
    for a, b in zip(pts[:-1], pts[1:]):
        k = max(1, int(round(n * (b - a) / L)))
        out += list(np.linspace(a, b, k + 1)[1:])
    return np.array(out)


@dataclass
class _Mesh:
    name: str
    part: PlacedPart
    xi: np.ndarray           # chord fractions (ni)
    y: np.ndarray            # span stations, planform units (nj)
    ids: np.ndarray          # (nj, ni) node ids, 0 where the part has no node
    elements: list = field(default_factory=list)   # (eid, (4 node ids), T, 12I/T^3, area, centroid)
    cells: list = field(default_factory=list)      # (j, i) of each element


@dataclass
class Assembly:
    """The model: nodes (id -> global xyz, m), CQUAD4 / CBAR elements, joints, masses, clamp."""

    spec: StructureSpec
    nodes: dict
    meshes: dict
    quads: list              # (eid, pid, (n1..n4), T, R, mass)
    bars: list               # (eid, pid, (na, nb), v, mass)
    pbars: dict              # pid -> (A, I1, I2, J)
    joints: list             # dicts: name, kind, pairs, axis, k, actuator, inertia
    conm2: list              # (eid, node, mass)
    clamp_nodes: list
    aux: dict = field(default_factory=dict)       # aux grid id -> xyz
    theta: dict = field(default_factory=dict)     # element id -> THETA of an orthotropic (MAT8) element
    part_nodes: dict = field(default_factory=dict)

    # ----- mass ----------------------------------------------------------------------------
    def node_masses(self) -> dict:
        """Lumped translational mass at each node (kg), as MYSTRAN lumps it."""
        m = dict.fromkeys(self.nodes, 0.0)
        for _, _, ns, _, _, me in self.quads:
            for n in ns:
                m[n] += me / 4.0
        for _, _, ns, _, me in self.bars:
            for n in ns:
                m[n] += me / 2.0
        for _, n, me in self.conm2:
            m[n] += me
        return m

    def mass_properties(self) -> tuple[float, np.ndarray]:
        """Total mass (kg) and centre of gravity (m, global) of the lumped masses."""
        m = self.node_masses()
        ids = np.array(list(m))
        w = np.array([m[i] for i in ids])
        xyz = np.array([self.nodes[i] for i in ids])
        M = float(w.sum())
        return M, (w[:, None] * xyz).sum(axis=0) / M

    def part_masses(self) -> dict:
        """Plate mass of every part and mass of every beam line (kg)."""
        out = {name: sum(self.spec.material.rho * T * area for _, _, T, _, area, _ in m.elements)
               for name, m in self.meshes.items()}
        for k, b in enumerate(self.spec.beams):
            out[f"beam {b.name}"] = sum(me for eid, _, _, _, me in self.bars if (eid - _BAR0) // 10000 == k)
        for _, n, me in self.conm2:
            out["lumped masses"] = out.get("lumped masses", 0.0) + me
        return out

    def energy_shares(self, model) -> list[dict]:
        """Share of each part in every mode's kinetic energy, sum over its nodes of m |phi_T|^2 (the
        lumped masses; a node merged into two parts counts in both, so shares may sum above 1)."""
        nm = self.node_masses()
        index = {int(n): k for k, n in enumerate(model.node_ids)}
        out = []
        for phi in np.asarray(model.mode_shapes):
            e2 = np.sum(phi[:, :3] ** 2, axis=1)
            tot = sum(nm[n] * e2[index[n]] for n in nm if n in index) or 1.0
            out.append({p: sum(nm[n] * e2[index[n]] for n in ids if n in index) / tot
                        for p, ids in self.part_nodes.items()})
        return out

    def consistent_mass_properties(self) -> tuple[float, np.ndarray]:
        """Mass and CG with each element's mass at its area centroid (not lumped), for comparison."""
        num, M = np.zeros(3), 0.0
        for mesh in self.meshes.values():
            for eid, ns, T, R, area, c in mesh.elements:
                me = self.spec.material.rho * T * area
                M += me
                num += me * c
        for _, _, (a, b), _, me in self.bars:
            M += me
            num += me * 0.5 * (np.asarray(self.nodes[a]) + np.asarray(self.nodes[b]))
        for _, n, me in self.conm2:
            M += me
            num += me * np.asarray(self.nodes[n])
        return M, num / M

    # ----- deck ----------------------------------------------------------------------------
    def write_bdf(self, path, n_modes: int | None = None, *, half: str | None = None,
                  plane_axis: int = 1, title: str = "ASSEMBLY") -> Path:
        """Write the SOL 103 deck.

        ``half`` = "symmetric" or "antisymmetric" writes the half model on the positive side of the
        plane x_k = 0 (k = ``plane_axis``, a basic axis; default y): nodes with x_k < 0 and what they
        carry are dropped; what lies in the plane (plates, beams, masses, springs) keeps half its
        mass and stiffness (plate T / 2 with 12I/T^3 x 4, so membrane, bending and mass all halve);
        the plane's nodes get the symmetry (no translation across, no rotation about in-plane axes)
        or antisymmetry conditions. The model must be mirror symmetric about that plane.
        """
        global _CONT
        _CONT = itertools.count(1)          # continuation labels: the same deck for the same model
        nm = n_modes or self.spec.n_modes
        tol = 1e-9 * max(1.0, float(np.ptp(np.array(list(self.nodes.values())), axis=0).max()))
        k = int(plane_axis)
        if half not in (None, "symmetric", "antisymmetric"):
            raise StructureError("half", f"must be 'symmetric', 'antisymmetric' or None; got {half!r}")
        keep = {n for n, p in self.nodes.items() if half is None or p[k] > -tol}
        on_plane = set() if half is None else {n for n in keep if abs(self.nodes[n][k]) <= tol}

        def inplane(ns):
            return bool(on_plane) and all(n in on_plane for n in ns)

        joints = [j for j in self.joints if all(a in keep and b in keep for a, b in j["pairs"])]
        mpc = any(j.get("mpc") for j in joints)
        out = ["$ written by aerotsd.structure.assembly: plates, beams, joints; SI units"
               + (f"; {half} half model" if half else ""),
               "SOL 103", "CEND", f"TITLE = {title}", "ECHO = NONE", "METHOD = 1", "SPC = 1"]
        if mpc:
            out.append("MPC = 2")
        out += ["DISP = ALL", "BEGIN BULK", f"EIGRL   1                       {nm:<8d}", "PARAM   GRDPNT  0"]
        mat = self.spec.material
        out.append(_free("MAT1", [1, mat.E, None, mat.nu, mat.rho]))
        if self.spec.orthotropy is not None:
            o = self.spec.orthotropy
            out.append(_free("MAT8", [2, mat.E, o.E2_ratio * mat.E, mat.nu, o.G12_ratio * mat.E, None, None, mat.rho]))
        for nid in sorted(keep):
            out.append(_free("GRID", [nid, None, *self.nodes[nid]]))
        for j in joints:
            for nid in j["aux"]:
                out.append(_free("GRID", [nid, None, *self.aux[nid]]))
        for eid, pid, ns, T, R, _ in self.quads:
            if not all(n in keep for n in ns):
                continue
            if inplane(ns):
                T, R = 0.5 * T, 4.0 * R
            mid = 2 if eid in self.theta else 1
            out.append(_free("PSHELL", [pid, mid, T, mid, R]))
            out.append(_free("CQUAD4", [eid, pid, *ns] + ([float(self.theta[eid])] if eid in self.theta else [])))
        used = set()
        for eid, pid, (a, b), v, _ in self.bars:
            if a in keep and b in keep:
                half_bar = inplane((a, b))
                used.add((pid, half_bar))
                out.append(_free("CBAR", [eid, pid + (_HALF if half_bar else 0), a, b, *v]))
        for pid, half_bar in sorted(used):
            f = 0.5 if half_bar else 1.0
            out.append(_free("PBAR", [pid + (_HALF if half_bar else 0), 1, *(f * v for v in self.pbars[pid])]))
        for eid, n, me in self.conm2:
            if n in keep:
                out.append(_free("CONM2", [eid, n, None, me * (0.5 if n in on_plane else 1.0)]))
        eid = _JOINT0 - 1
        for j in joints:
            f = 0.5 if inplane(j["actuator"]) else 1.0
            for card in j["cards"]:
                eid += 1
                out.append(card(eid, f=f))
        if half is not None:
            t = k + 1
            others = [c for c in (1, 2, 3) if c != t]
            comps = {"symmetric": sorted([t] + [c + 3 for c in others]), "antisymmetric": sorted(others + [t + 3])}
            dep = self.dependent_components()
            for n in sorted(on_plane - set(self.clamp_nodes)):
                c = "".join(str(v) for v in comps[half] if v not in dep.get(n, ()))
                if c:
                    out.append(f"SPC1    1       {c:<8s}{n:<8d}")
        for n in self.clamp_nodes:
            out.append(f"SPC1    1       123456  {n:<8d}")
        out.append("ENDDATA")
        path = Path(path)
        path.write_text("\n".join(out) + "\n")
        return path

    def dependent_components(self) -> dict:
        """Node -> components made dependent by the joints' RBE2 / MPC (no SPC may touch them)."""
        dep: dict = {}
        for j in self.joints:
            for n, comps in j["dependent"]:
                dep.setdefault(n, set()).update(comps)
        return dep

    def write_parts(self, path) -> Path:
        """Part -> node ids (YAML), for splining by parts and symmetry classification."""
        path = Path(path)
        path.write_text(yaml.safe_dump({k: [int(i) for i in v] for k, v in self.part_nodes.items()},
                                       default_flow_style=True, width=100))
        return path


def _fmt(v) -> str:
    if v is None:
        return ""
    if isinstance(v, (int, np.integer)):
        return str(int(v))
    return f"{float(v):.9E}"


_CONT = itertools.count(1)
_BAR0, _CONM0, _JOINT0, _PBAR0, _AUX0, _HALF = 10_000_000, 20_000_001, 30_000_001, 40_000_001, 90_000_001, 5_000_000


def _label() -> str:
    return f"+M{next(_CONT):X}"


def _free(name: str, fields: list) -> str:
    """Free-field card; a continuation line per 8 further data fields."""
    f = [_fmt(v) for v in fields]
    lines, k, head = [], 0, name
    while True:
        chunk = f[k:k + 8]
        k += 8
        if k >= len(f):
            lines.append(",".join([head] + chunk))
            return "\n".join(lines)
        lab = _label()
        lines.append(",".join([head] + chunk + [lab]))
        head = lab


# ---------------------------------------------------------------------------------------------
_GAUSS: dict = {}


def _gauss_mean_thickness(tfun, xi0, xi1, y0, y1, chord, n=4):
    """Area means of t and t^3 over one (xi, y) cell; the Jacobian is c(y) (times constants)."""
    g, w = _GAUSS[n] if n in _GAUSS else _GAUSS.setdefault(n, np.polynomial.legendre.leggauss(n))
    xi = 0.5 * (xi0 + xi1) + 0.5 * (xi1 - xi0) * g
    y = 0.5 * (y0 + y1) + 0.5 * (y1 - y0) * g
    X, Y = np.meshgrid(xi, y)
    t = tfun(X, Y)
    wt = (w[None, :] * w[:, None]) * chord(Y)
    mt = float(np.sum(wt * t) / np.sum(wt))
    mt3 = float(np.sum(wt * t ** 3) / np.sum(wt))
    return mt, (mt3 / mt ** 3 if mt > 0 else 1.0)


def _box(b, h, t):
    if not (0 < 2 * t < min(b, h)):
        raise StructureError("beams.box", f"need 0 < 2 wall < min(width, height); got {(b, h, t)}")
    A = b * h - (b - 2 * t) * (h - 2 * t)
    I1 = (b * h ** 3 - (b - 2 * t) * (h - 2 * t) ** 3) / 12.0    # bending along the normal (plane 1 holds v)
    I2 = (h * b ** 3 - (h - 2 * t) * (b - 2 * t) ** 3) / 12.0
    Am = (b - t) * (h - t)
    J = 4.0 * Am ** 2 * t / (2.0 * ((b - t) + (h - t)))        # Bredt, thin wall
    return A, I1, I2, J


def build_assembly(spec: StructureSpec, base_dir=".") -> Assembly:
    """Mesh every part on its case surface, merge, add beams, joints, masses and the clamp."""
    base_dir = Path(base_dir)
    surfaces = surfaces_from_case(base_dir / spec.case)
    L = spec.length_scale
    rho = spec.material.rho
    nodes: dict[int, tuple] = {}
    theta: dict[int, float] = {}        # orthotropic elements: THETA (deg) from edge G1->G2 to the fibres
    meshes: dict[str, _Mesh] = {}
    quads = []
    names = [p.name for p in spec.parts] + [p.split for p in spec.parts if p.split]
    if len(set(names)) != len(names):
        raise StructureError("parts", f"part names must be unique (a split part takes the control surface's "
                                      f"name); got {names}")
    k_part = 0

    def new_mesh(name, placed, xi, y, keep):
        nonlocal k_part
        k_part += 1
        if xi.size * y.size >= 100000 or k_part > 99:
            raise StructureError(f"parts.{name}", f"at most 99 parts of fewer than 100000 nodes each; got part "
                                                  f"{k_part} with {xi.size} x {y.size} nodes")
        ids = np.zeros((y.size, xi.size), np.int64)
        used = np.zeros_like(ids, bool)
        used[:-1, :-1] |= keep
        used[1:, :-1] |= keep
        used[:-1, 1:] |= keep
        used[1:, 1:] |= keep
        pts = placed.point(xi[None, :], y[:, None]) * L
        for j in range(y.size):
            for i in range(xi.size):
                if used[j, i]:
                    nid = 100000 * k_part + j * xi.size + i + 1
                    ids[j, i] = nid
                    nodes[nid] = tuple(float(v) for v in pts[j, i])
        return _Mesh(name=name, part=placed, xi=xi, y=y, ids=ids)

    for p in spec.parts:
        where = f"parts.{p.name}"
        if p.surface not in surfaces:
            raise StructureError(f"{where}.surface", f"part '{p.name}' cannot be mapped to a surface: the case "
                                                     f"has no surface '{p.surface}' (it has: {sorted(surfaces)})")
        placed = surfaces[p.surface]
        ls = placed.surface
        s = ls.planform.semispan
        breaks_x, breaks_y = list(p.chord.breaks), list(p.span.breaks)
        cs = None
        if p.split is not None:
            try:
                cs = ls.control_surface(p.split)
            except Exception:
                have = [c.name for c in ls.control_surfaces] or "none"
                raise StructureError(f"{where}.split", f"surface '{p.surface}' has no control surface "
                                                       f"'{p.split}' (it has: {have})") from None
            if isinstance(cs.hinge_fraction, tuple):
                raise StructureError(f"{where}.split", "a tapered hinge fraction is not supported by the mesher")
            breaks_x.append(cs.hinge_fraction)
            breaks_y += [cs.y_start, cs.y_end]
        xi = _stations(p.chord.model_copy(update={"breaks": breaks_x}), 0.0, 1.0, f"{where}.chord")
        y = _stations(p.span.model_copy(update={"breaks": breaks_y}), 0.0, s, f"{where}.span")
        # thickness law (metres)
        if p.thickness == "aerofoil":
            def tfun(X, Y, ls=ls):
                zu, zl = ls.surface_z(X, np.clip(Y, 0.0, ls.planform.semispan))
                return np.maximum(spec.thickness_factor * (zu - zl) * L, spec.minimum_thickness)
        elif isinstance(p.thickness, dict) and set(p.thickness) == {"ratio"}:
            t0 = max(spec.thickness_factor * float(p.thickness["ratio"]) * L, spec.minimum_thickness)

            def tfun(X, Y, t0=t0):
                return np.full(np.shape(X), t0)
        else:
            raise StructureError(f"{where}.thickness", f"must be 'aerofoil' or {{ratio: r}}; got {p.thickness!r}")
        ortho = spec.orthotropy is not None and p.thickness == "aerofoil"
        pf = ls.planform
        mid_angle = math.degrees(math.atan2(s, pf.x_le[-1] - pf.x_le[0] + 0.5 * (pf.chord[-1] - pf.chord[0])))
        ncell = (y.size - 1, xi.size - 1)
        in_cs = np.zeros(ncell, bool)
        if cs is not None:
            xc = 0.5 * (xi[:-1] + xi[1:])
            yc = 0.5 * (y[:-1] + y[1:])
            in_cs = (xc[None, :] > cs.hinge_fraction) & (yc[:, None] > cs.y_start) & (yc[:, None] < cs.y_end)
        for name, keep in ((p.name, ~in_cs), (p.split, in_cs)):
            if name is None:
                continue
            mesh = new_mesh(name, placed, xi, y, keep)
            chord = lambda Y, pf=ls.planform: pf.chord_at(Y) * L
            for j in range(ncell[0]):
                for i in range(ncell[1]):
                    if not keep[j, i]:
                        continue
                    ns = (mesh.ids[j, i], mesh.ids[j, i + 1], mesh.ids[j + 1, i + 1], mesh.ids[j + 1, i])
                    T, R = _gauss_mean_thickness(tfun, xi[i], xi[i + 1], y[j], y[j + 1], chord)
                    P = np.array([nodes[n] for n in ns])
                    d1, d2 = P[2] - P[0], P[3] - P[1]
                    area = 0.5 * float(np.linalg.norm(np.cross(d1, d2)))
                    cen = _quad_centroid(P)
                    mesh.elements.append((mesh.ids[j, i], ns, T, R, area, cen))
                    mesh.cells.append((j, i))
                    quads.append((mesh.ids[j, i], mesh.ids[j, i], ns, T, R, rho * T * area))
                    if ortho:
                        theta[mesh.ids[j, i]] = mid_angle
            meshes[name] = mesh

    def part(name, where):
        if name not in meshes:
            raise StructureError(where, f"no part '{name}' (parts: {sorted(meshes)})")
        return meshes[name]

    def node_at(mesh, xi, y, where):
        i = np.flatnonzero(np.abs(mesh.xi - xi) < 1e-9)
        j = np.flatnonzero(np.abs(mesh.y - y) < 1e-9)
        if i.size == 0 or j.size == 0 or mesh.ids[j[0], i[0]] == 0:
            raise StructureError(where, f"part '{mesh.name}' has no node at chord fraction {xi:g}, span station "
                                        f"{y:g} (chord stations {np.round(mesh.xi, 4).tolist()}, span stations "
                                        f"{np.round(mesh.y, 4).tolist()})")
        return int(mesh.ids[j[0], i[0]])

    tol = 1e-6 * L

    def coincident(nid, mesh, where):
        p = np.asarray(nodes[nid])
        cand = [int(n) for n in mesh.ids.ravel() if n and np.linalg.norm(np.asarray(nodes[n]) - p) < tol]
        if not cand:
            raise StructureError(where, f"part '{mesh.name}' has no node at ({p[0]:.6g}, {p[1]:.6g}, {p[2]:.6g}) m "
                                        f"(coincident with node {nid}) within {tol:.1e} m: give the parts common "
                                        "mesh stations there")
        return cand[0]

    # merge coincident nodes of continuous parts (the second part's node takes the first's id)
    for a, b in spec.merge:
        where = f"merge.{a}+{b}"
        ma, mb = part(a, where), part(b, where)
        ida = np.array([int(n) for n in ma.ids.ravel() if n])
        tree = cKDTree(np.array([nodes[n] for n in ida]))
        n_merged = 0
        for j, i in zip(*np.nonzero(mb.ids)):
            nb = int(mb.ids[j, i])
            d, k = tree.query(nodes[nb])
            if d < tol:
                mb.ids[j, i] = ida[k]
                del nodes[nb]
                n_merged += 1
        if n_merged == 0:
            raise StructureError(where, f"parts '{a}' and '{b}' share no node within {tol:.1e} m: give them "
                                        "common mesh stations along their junction")
    # element node ids are read back from the meshes (merged ids already in place)
    elem_nodes = {}
    for mesh in meshes.values():
        new_elems = []
        for (eid, _, T, R, area, cen), (j, i) in zip(mesh.elements, mesh.cells):
            ns2 = (int(mesh.ids[j, i]), int(mesh.ids[j, i + 1]), int(mesh.ids[j + 1, i + 1]), int(mesh.ids[j + 1, i]))
            new_elems.append((eid, ns2, T, R, area, cen))
            elem_nodes[eid] = ns2
        mesh.elements = new_elems
    quads = [(eid, pid, elem_nodes[eid], T, R, me) for eid, pid, _, T, R, me in quads]

    # edge beams
    bars, pbars = [], {}
    for k, bsp in enumerate(spec.beams):
        where = f"beams.{bsp.name}"
        mesh = part(bsp.part, where)
        pid = _PBAR0 + k
        pbars[pid] = _box(*(L * v for v in bsp.box))
        line = [int(n) for n in _edge(mesh.ids, bsp.edge) if n]
        v = mesh.part.normal
        for m, (a, b) in enumerate(zip(line[:-1], line[1:])):
            Lb = float(np.linalg.norm(np.asarray(nodes[b]) - np.asarray(nodes[a])))
            bars.append((_BAR0 + 10000 * k + m, pid, (a, b), tuple(float(c) for c in v),
                         rho * pbars[pid][0] * Lb))

    conm2 = []
    for k, msp in enumerate(spec.masses):
        where = f"masses.{msp.name}"
        conm2.append((_CONM0 + k, node_at(part(msp.part, where), msp.xi, msp.y, where), msp.mass))

    asm = Assembly(spec=spec, nodes=nodes, meshes=meshes, quads=quads, bars=bars, pbars=pbars, joints=[],
                   conm2=conm2, clamp_nodes=[], theta=theta)
    masses = asm.node_masses()
    aux_id = [_AUX0 - 1]

    def inertia(mesh, p0, e):
        ids = {int(n) for n in mesh.ids.ravel() if n}
        I = 0.0
        for n in ids:
            r = np.asarray(nodes[n]) - p0
            d = r - np.dot(r, e) * e
            I += masses[n] * float(np.dot(d, d))
        return I

    for jsp in spec.joints:
        where = f"joints.{jsp.name}"
        mv, fx = part(jsp.moving, where), part(jsp.fixed, where)
        if jsp.kind == "pivot":
            xi = jsp.xi if jsp.xi is not None else mv.part.pivot
            if xi is None:
                raise StructureError(f"{where}.xi", f"give xi: the case gives surface '{mv.part.name}' no pivot")
            a = node_at(mv, xi, jsp.y, f"{where} (pivot node)")
            b = coincident(a, fx, f"{where} (pivot node on the fixed part)")
            e = np.asarray(jsp.axis if jsp.axis is not None else mv.part.e_s, float)   # default: along y_b
            e = e / np.linalg.norm(e)
            pairs, act = [(b, a)], (b, a)
        else:
            host = next((p for p in spec.parts if p.split == jsp.moving), None)
            if host is None or host.name != jsp.fixed:
                raise StructureError(where, f"a hinge joins a split control surface to its part: '{jsp.moving}' is not "
                                            f"split from '{jsp.fixed}'")
            cs = mv.part.surface.control_surface(jsp.moving)
            i = int(np.flatnonzero(np.abs(mv.xi - cs.hinge_fraction) < 1e-9)[0])
            js = [j for j in range(mv.y.size) if mv.ids[j, i] and cs.y_start - 1e-9 <= mv.y[j] <= cs.y_end + 1e-9]
            pairs = [(int(fx.ids[j, i]), int(mv.ids[j, i])) for j in js]
            p0, p1 = np.asarray(nodes[pairs[0][1]]), np.asarray(nodes[pairs[-1][1]])
            e = (p1 - p0) / np.linalg.norm(p1 - p0)
            ya = jsp.actuator_y if jsp.actuator_y is not None else 0.5 * (cs.y_start + cs.y_end)
            act = pairs[int(np.argmin([abs(mv.y[j] - ya) for j in js]))]
        p0 = np.asarray(nodes[act[1]])
        I = inertia(mv, p0, e)
        kspring = I * (2 * math.pi * jsp.frequency_hz) ** 2
        cards, dependent = [], []
        basic = int(np.argmax(np.abs(e))) if np.max(np.abs(e)) > 1 - 1e-12 else None
        use_mpc = False
        for (fa, mb) in pairs:
            if jsp.kind == "pivot" and basic is not None:
                cm = "123" + "".join(str(c) for c in (4, 5, 6) if c != basic + 4)
            else:
                cm = "123"
            cards.append(lambda eid, f=1.0, fa=fa, mb=mb, cm=cm: _free("RBE2", [eid, fa, int(cm), mb]))
            dependent.append((mb, {int(c) for c in cm}))
            if jsp.kind == "pivot" and basic is None:
                use_mpc = True
                n = mv.part.normal
                for d in (np.cross(e, n), n):
                    d = d / np.linalg.norm(d)
                    cards.append(lambda eid, f=1.0, fa=fa, mb=mb, d=d: _mpc_rel(mb, fa, d))
                    dependent.append((mb, {4 + int(np.argmax(np.abs(d)))}))
        fa, mb = act
        if basic is not None:
            c = basic + 4
            cards.append(lambda eid, fa=fa, mb=mb, c=c, k=kspring, f=1.0: _free("CELAS2", [eid, f * k, mb, c, fa, c]))
        else:
            use_mpc = True
            ga, gb = aux_id[0] + 1, aux_id[0] + 2
            aux_id[0] += 2
            asm.aux[ga] = nodes[fa]
            asm.aux[gb] = nodes[mb]
            cards.append(lambda eid, f=1.0, g=ga, n=fa, e=e: _mpc_axis(g, n, e))
            cards.append(lambda eid, f=1.0, g=gb, n=mb, e=e: _mpc_axis(g, n, e))
            cards.append(lambda eid, ga=ga, gb=gb, k=kspring, f=1.0: _free("CELAS2", [eid, f * k, gb, 1, ga, 1]))
        aux_ids = [aux_id[0] - 1, aux_id[0]] if basic is None else []
        asm.joints.append(dict(name=jsp.name, kind=jsp.kind, pairs=pairs, axis=e, k=kspring, inertia=I, aux=aux_ids,
                               actuator=act, frequency_hz=jsp.frequency_hz, cards=cards, mpc=use_mpc,
                               dependent=dependent))

    where = "clamp"
    c = spec.clamp
    mesh = part(c.part, where)
    if c.edge is not None and (c.xi is None and c.y is None):
        asm.clamp_nodes = [int(n) for n in _edge(mesh.ids, c.edge) if n]
    elif c.edge is None and c.xi is not None and c.y is not None:
        asm.clamp_nodes = [node_at(mesh, c.xi, c.y, where)]
    else:
        raise StructureError(where, "give either xi and y (one node) or edge (root, tip, le, te)")
    asm.part_nodes = {name: sorted({int(n) for n in m.ids.ravel() if n}) for name, m in meshes.items()}
    return asm


def _edge(ids: np.ndarray, edge: str) -> np.ndarray:
    """Node ids along one edge of a structured part mesh (0 where the part has no node)."""
    return {"root": ids[0, :], "tip": ids[-1, :], "le": ids[:, 0], "te": ids[:, -1]}[edge]


def _mpc_axis(g: int, n: int, e) -> str:
    """MPC: T1 of auxiliary grid g equals e . (R1, R2, R3) of node n."""
    terms = [(g, 1, 1.0)] + [(n, 4 + c, -float(e[c])) for c in range(3) if abs(e[c]) > 1e-14]
    return _mpc(terms)


def _mpc_rel(mb: int, fa: int, d) -> str:
    """MPC: d . (w_mb - w_fa) = 0, dependent the largest component of mb."""
    c0 = int(np.argmax(np.abs(d)))
    terms = [(mb, 4 + c0, float(d[c0]))] + [(mb, 4 + c, float(d[c])) for c in range(3) if c != c0 and abs(d[c]) > 1e-14]
    terms += [(fa, 4 + c, -float(d[c])) for c in range(3) if abs(d[c]) > 1e-14]
    return _mpc(terms)


def _mpc(terms) -> str:
    """MPC card, SID 2: two terms on the first line (fields 3-8), two per continuation (fields 3-8)."""
    f = [_fmt(v) for t in terms for v in t]
    groups = [f[k:k + 6] for k in range(0, len(f), 6)]
    lines, head = [], "MPC,2"
    for g, grp in enumerate(groups):
        if g == len(groups) - 1:
            lines.append(",".join([head] + grp))
        else:
            lab = _label()
            lines.append(",".join([head] + grp + ["", lab]))
            head = lab + ","
    return "\n".join(lines)


def _quad_centroid(P) -> np.ndarray:
    """Area centroid of a planar quadrilateral (two triangles)."""
    c, a = np.zeros(3), 0.0
    for tri in ((0, 1, 2), (0, 2, 3)):
        A = 0.5 * float(np.linalg.norm(np.cross(P[tri[1]] - P[tri[0]], P[tri[2]] - P[tri[0]])))
        c += A * P[list(tri)].mean(axis=0)
        a += A
    return c / a


def parse_weight_summary(f06_path) -> tuple[float, np.ndarray]:
    """Total mass and C.G. of MYSTRAN's GRID POINT WEIGHT GENERATOR (PARAM GRDPNT) in an F06."""
    from .errors import NastranResultError

    text = Path(f06_path).read_text(errors="replace")
    k = text.find("W E I G H T   G E N E R A T O R")
    if k < 0:
        raise NastranResultError("GRID POINT WEIGHT GENERATOR", f"not in {Path(f06_path).name}; add PARAM GRDPNT 0")
    block = text[k:k + 3000]
    try:
        mass = float(block.split("Total mass =", 1)[1].split()[0])
        cg = [float(v) for v in block.split("C.G. location :", 1)[1].split()[:3]]
    except (IndexError, ValueError):
        raise NastranResultError("GRID POINT WEIGHT GENERATOR", "cannot read Total mass / C.G. location") from None
    return mass, np.array(cg)
