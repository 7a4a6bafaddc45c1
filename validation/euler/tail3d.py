"""3-D Euler reference of the horizontal + vertical tail (issue 13, the tail part).

    python validation/euler/tail3d.py stl     [--case M090] [-o DIR]       # closed wall surfaces only
    python validation/euler/tail3d.py mesh    [--case M090] [--mesh coarse]
    python validation/euler/tail3d.py run     [--case M090 ...] [--mesh coarse] [--procs 1] [--background]
    python validation/euler/tail3d.py extract [--case M090 ...] [--mesh coarse] [-o DIR]
    python validation/euler/tail3d.py feasibility [--mesh coarse] [--iterations 200]
    python validation/euler/tail3d.py status

The wall comes from the TSD's own geometry: the case file is loaded and prepared
(``aerotsd.io.case.load_case``, ``aerotsd.run.prepare``), and each block's placed surfaces
(planform, section thickness blended root to tip, root position, side) are mapped into the global
frame by the block's orientation and origin (``aerotsd.multiblock.block.to_global``). Each block's
surfaces side by side become ONE closed body (the horizontal tails and the horizontal fuselage
plate; the vertical fuselage plate and the fin): station rings are tiled across the span, a
junction where the section changes is closed by the step face between its two rings. Fuselage
plates (zero thickness in the TSD) are slabs of thickness ``plate_thickness`` whose edges follow
the neighbouring lifting surface's root section (section = min(t/2, that section's half
thickness)); the vertical plate is continued down to the horizontal plate (the TSD's stops at its
block's bottom, the interface plane z = 0.15). README.md: every choice and why.

Mesh: blockMesh background box (far field), snappyHexMesh castellated + snap, no layers (Euler).
Patches ``wall`` and ``farfield``; the ``*_half`` meshes hold y >= 0 only, with a ``symmetry``
patch (symmetryPlane) at y = 0, and write the y < 0 stations as mirror images. Case and run: ``foam.write_case`` / ``foam.run_solver``
(rhoCentralFoam, local time stepping, serial under ``nice -n 10``, restart from the latest written
time). Run directories go to out/euler_tail/<case>_<mesh>/ (not committed).
"""

from __future__ import annotations

import argparse
import csv
import io
import json
import re
import subprocess
import sys
import time
from dataclasses import dataclass, field, replace
from pathlib import Path

import numpy as np

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE))
ROOT = HERE.parents[1]

import foam  # noqa: E402
from compare import cp_star_isentropic, shock  # noqa: E402

CASES = {"M090": ROOT / "examples" / "tail" / "steady_M090.yaml",
         "M095": ROOT / "examples" / "tail" / "steady_M095.yaml"}
OUT = ROOT / "out" / "euler_tail"
REFERENCE = HERE / "reference" / "tail"

# The seed's stations (fractions of each surface's span), as in the case files.
STATIONS = {"ht_left": (0.05, 0.32, 0.57, 0.83), "ht_right": (0.05, 0.32, 0.57, 0.83),
            "fin": (0.10, 0.35, 0.61, 0.89)}


# --------------------------------------------------------------------------------------------
# Geometry: the TSD's placed surfaces in the global frame
# --------------------------------------------------------------------------------------------
@dataclass(frozen=True)
class GlobalSurface:
    """One TSD surface with what is needed to place it in the global frame (root chords)."""
    name: str
    block: str
    orientation: str
    origin: np.ndarray          # global position of the block origin
    placed: object              # aerotsd.geometry.placement.PlacedSurface (block coordinates)
    c_ref: float

    @property
    def span(self) -> float:
        return self.placed.span / self.c_ref

    @property
    def is_plate(self) -> bool:
        xc = np.linspace(0.0, 1.0, 201)
        s = self.placed.surface
        return bool(np.all(s.root_section.half_thickness(xc) == 0.0)
                    and (s.tip_section is None or np.all(s.tip_section.half_thickness(xc) == 0.0)))

    def block_y(self, eta) -> np.ndarray:
        """Block span coordinate y_b (root chords) of span fractions eta (0 root, 1 tip)."""
        p = self.placed
        return (p.y_root + p.side * np.asarray(eta, float) * p.span) / self.c_ref

    def x_le(self, eta) -> np.ndarray:
        return self.placed.x_le(self.block_y(eta) * self.c_ref) / self.c_ref

    def chord(self, eta) -> np.ndarray:
        return self.placed.chord(self.block_y(eta) * self.c_ref) / self.c_ref

    def to_global(self, xb, yb, zb) -> np.ndarray:
        from aerotsd.multiblock.block import to_global
        v = np.stack(np.broadcast_arrays(xb, yb, zb), axis=-1)
        return self.origin + to_global(self.orientation, v)


def load_tail(case_path: Path = CASES["M090"]):
    """The case, its RunResult (prepared, not run) and every surface as a GlobalSurface, per block."""
    from aerotsd.io.case import load_case
    from aerotsd.run import prepare

    case, base = load_case(case_path)
    res = prepare(case, base)
    blocks = {}
    for bm in res.blocks:
        blocks[bm.name] = [GlobalSurface(ps.name, bm.name, bm.orientation, np.asarray(bm.origin, float), ps, res.c_ref)
                           for ps in bm.surfaces]
    return case, res, blocks


# --------------------------------------------------------------------------------------------
# Closed wall bodies
# --------------------------------------------------------------------------------------------
@dataclass(frozen=True)
class BodySpec:
    """Resolution of the wall triangulation and the slab choices (lengths in root chords)."""
    n_chord: int = 64                 # chord intervals per ring (cosine-clustered at LE and TE)
    span_per_chord: float = 24.0      # span intervals per root chord of span (at least 4 per surface)
    plate_thickness: float = 0.02     # fuselage slabs
    vfus_bottom_z: float | None = 0.0  # continue the vertical plate down to this global z (None: as the TSD)
    plate_clip: float = 1.0           # slab edges: this fraction of the adjoining root section


@dataclass
class Body:
    name: str
    vertices: np.ndarray       # [n, 3] global coordinates
    triangles: np.ndarray      # [m, 3] vertex indices, outward normals (right-handed)
    parts: list = field(default_factory=list)   # surface names in span order

    def volume(self) -> float:
        a, b, c = (self.vertices[self.triangles[:, k]] for k in range(3))
        return float(np.einsum("ij,ij->i", a, np.cross(b, c)).sum() / 6.0)

    def edge_check(self) -> dict:
        """Closedness: every directed edge once and its reverse once (a closed, consistently
        oriented 2-manifold); degenerate triangles counted."""
        t = self.triangles
        e = np.concatenate([t[:, [0, 1]], t[:, [1, 2]], t[:, [2, 0]]])
        a, b, c = (self.vertices[t[:, k]] for k in range(3))
        area = 0.5 * np.linalg.norm(np.cross(b - a, c - a), axis=1)
        directed = {}
        for u, v in map(tuple, e):
            directed[(u, v)] = directed.get((u, v), 0) + 1
        dup = sum(1 for n in directed.values() if n > 1)
        unmatched = sum(1 for (u, v) in directed if (v, u) not in directed)
        return dict(triangles=len(t), duplicate_directed_edges=dup, unmatched_edges=unmatched,
                    degenerate=int(np.sum(area < 1e-14)), min_area=float(area.min()))


def _cosine(n: int) -> np.ndarray:
    return 0.5 * (1.0 - np.cos(np.linspace(0.0, np.pi, n + 1)))


def _ring(gs: GlobalSurface, eta: float, xc: np.ndarray, half_fn=None):
    """Section ring at span fraction eta in block coordinates: upper LE -> TE, then lower TE -> LE
    (LE and TE not repeated). ``half_fn(xc)``: half thickness / chord for a slab (else the surface's)."""
    p = gs.placed
    ys = eta * p.span                           # surface's own span coordinate (length units)
    if half_fn is None:
        zu, zl = p.surface.surface_z(xc, np.full_like(xc, ys))
        zu, zl = zu / gs.c_ref, zl / gs.c_ref
    else:
        c = gs.chord(eta)
        h = c * half_fn(xc)
        zu, zl = h, -h
    if abs(zu[0] - zl[0]) > 1e-9 or abs(zu[-1] - zl[-1]) > 1e-9:
        raise ValueError(f"surface {gs.name}: the section is open at the leading or trailing edge; "
                         "the STL writer needs closed (sharp) edges")
    x = gs.x_le(eta) + xc * gs.chord(eta)
    yb = np.full_like(xc, gs.block_y(eta))
    xs = np.concatenate([x, x[-2:0:-1]])
    zs = np.concatenate([zu, zl[-2:0:-1]])
    ys_ = np.concatenate([yb, yb[-2:0:-1]])
    return gs.to_global(xs, ys_, zs)


def _slab(neighbour: GlobalSurface, t_over_c: float, clip: float):
    """Half thickness / chord of a slab of thickness t/c with edges following the neighbour's root
    section (scaled by ``clip`` so that it stays inside it)."""
    sec = neighbour.placed.surface.root_section

    def f(xc):
        return np.minimum(0.5 * t_over_c, clip * sec.half_thickness(xc))
    return f


def block_body(surfaces: list[GlobalSurface], spec: BodySpec = BodySpec(), name: str = "body") -> Body:
    """One closed body of a block's surfaces side by side (sorted along the block span)."""
    xc = _cosine(spec.n_chord)
    surfaces = sorted(surfaces, key=lambda g: g.placed.y_range[0])
    lifting = [g for g in surfaces if not g.is_plate]
    if not lifting:
        raise ValueError(f"block {surfaces[0].block}: no lifting surface to shape the fuselage slab's edges")
    rings, parts = [], []
    for k, g in enumerate(surfaces):
        n = max(4, int(np.ceil(spec.span_per_chord * g.span)))
        eta = np.linspace(0.0, 1.0, n + 1)
        # traverse in increasing block y
        eta = eta if g.placed.side > 0 else eta[::-1]
        if g.is_plate:
            nb = min(lifting, key=lambda L: min(abs(L.placed.y_range[0] - g.placed.y_range[1]),
                                                abs(L.placed.y_range[1] - g.placed.y_range[0])))
            t_c = spec.plate_thickness / float(g.chord(0.0))
            half = _slab(nb, t_c, spec.plate_clip)
            # the vertical plate continued down to the horizontal one (first surface of its block)
            if k == 0 and spec.vfus_bottom_z is not None and g.orientation == "vertical":
                # vertical block: y_b = global z - origin z
                eta0 = ((spec.vfus_bottom_z - g.origin[2]) - g.placed.y_root / g.c_ref) / (g.placed.side * g.span)
                eta = np.concatenate([np.linspace(eta0, 0.0, max(2, int(np.ceil(-eta0 * g.span * spec.span_per_chord))) + 1)[:-1], eta])
            rs = [_ring(g, e, xc, half) for e in eta]
        else:
            rs = [_ring(g, e, xc) for e in eta]
        rings.extend(rs)
        parts.append(g.name)
    return _loft(rings, name, parts, spec.n_chord)


def _loft(rings: list[np.ndarray], name: str, parts: list, n: int) -> Body:
    """Closed triangulation of rings (each [2n, 3], index 0 the LE, n the TE): side quads between
    successive rings, a strip-triangulated cap at each end; coincident points merged, degenerate
    triangles dropped (junction rings that share their edges), orientation made outward."""
    m = 2 * n
    V = np.vstack(rings)
    J = len(rings)
    idx = lambda j, k: j * m + (k % m)  # noqa: E731
    tris = []
    for j in range(J - 1):
        for k in range(m):
            a, b, c, d = idx(j, k), idx(j, k + 1), idx(j + 1, k + 1), idx(j + 1, k)
            tris += [(a, b, c), (a, c, d)]

    def cap(j, reverse):
        U = lambda i: idx(j, i)                       # noqa: E731
        L = lambda i: idx(j, 0 if i == 0 else (n if i == n else m - i))  # noqa: E731
        out = []
        for i in range(n):
            t1, t2 = (U(i), U(i + 1), L(i + 1)), (U(i), L(i + 1), L(i))
            out += [t1, t2]
        return [(a, c, b) for a, b, c in out] if reverse else out
    tris += cap(0, True) + cap(J - 1, False)
    T = np.array(tris, dtype=np.int64)
    # merge coincident vertices (junction rings equal where the sections coincide)
    key = np.round(V / 1e-10).astype(np.int64)
    _, first, inv = np.unique(key, axis=0, return_index=True, return_inverse=True)
    inv = inv.ravel()
    T = inv[T]
    Vm = V[first]
    T = T[(T[:, 0] != T[:, 1]) & (T[:, 1] != T[:, 2]) & (T[:, 0] != T[:, 2])]
    a, b, c = (Vm[T[:, k]] for k in range(3))
    area = 0.5 * np.linalg.norm(np.cross(b - a, c - a), axis=1)
    T = T[area > 1e-14]
    body = Body(name, Vm, T, parts)
    if body.volume() < 0:
        body.triangles = T[:, [0, 2, 1]]
    return body


def tail_bodies(blocks: dict, spec: BodySpec = BodySpec()) -> list[Body]:
    return [block_body(surfs, spec, name) for name, surfs in blocks.items()]


def write_stl(bodies: list[Body], path: Path, solid: str = "wall") -> None:
    """ASCII STL, all bodies in one solid (one patch)."""
    buf = io.StringIO()
    buf.write(f"solid {solid}\n")
    for b in bodies:
        a, bb, c = (b.vertices[b.triangles[:, k]] for k in range(3))
        nrm = np.cross(bb - a, c - a)
        nrm /= np.linalg.norm(nrm, axis=1)[:, None]
        for i in range(len(b.triangles)):
            buf.write(f" facet normal {nrm[i, 0]:.9g} {nrm[i, 1]:.9g} {nrm[i, 2]:.9g}\n  outer loop\n")
            for p in (a[i], bb[i], c[i]):
                buf.write(f"   vertex {p[0]:.12g} {p[1]:.12g} {p[2]:.12g}\n")
            buf.write("  endloop\n endfacet\n")
    buf.write(f"endsolid {solid}\n")
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(buf.getvalue())


def read_stl(path: Path) -> np.ndarray:
    """Triangles [m, 3, 3] of an ASCII STL."""
    v = np.array(re.findall(r"vertex\s+(\S+)\s+(\S+)\s+(\S+)", Path(path).read_text()), dtype=float)
    return v.reshape(-1, 3, 3)


# --------------------------------------------------------------------------------------------
# Mesh: blockMesh box + snappyHexMesh
# --------------------------------------------------------------------------------------------
@dataclass(frozen=True)
class Mesh3DSpec:
    """Background box (root chords; the horizontal tails' root leading edge at x = 0), its cell
    size, and snappyHexMesh's refinement levels (cell size cell0 / 2^level): the wall at
    ``surface_level``, its sharp edges (leading and trailing edges, tips, junctions) at
    ``feature_level``, and distance bands around the wall."""
    box: tuple = ((-8.0, 12.0), (-8.0, 8.0), (-8.0, 9.0))
    cell0: float = 1.0
    surface_level: int = 5
    feature_level: int = 6
    bands: tuple = ((0.08, 5), (0.3, 4), (1.0, 3), (3.0, 2), (6.0, 1))   # (distance, level)
    feature_angle: float = 30.0
    half: bool = False      # y >= 0 only, a symmetryPlane at y = 0 (alpha = beta = 0: mirror flow)

    def wall_cell(self) -> float:
        return self.cell0 / 2 ** self.surface_level


MESHES = {
    "coarse": Mesh3DSpec(),
    "medium": Mesh3DSpec(surface_level=6, feature_level=7, bands=((0.05, 6), (0.15, 5), (0.5, 4), (1.5, 3), (4.0, 2), (7.0, 1))),
    "fine": Mesh3DSpec(surface_level=7, feature_level=8, bands=((0.03, 7), (0.1, 6), (0.3, 5), (1.0, 4), (2.5, 3), (5.0, 2), (8.0, 1))),
}
# the same meshes on the half domain y >= 0 (half the cells and the time; the flow at alpha = beta
# = 0 is the mirror image of itself about the fin's plane y = 0)
MESHES.update({f"{k}_half": replace(v, box=(v.box[0], (0.0, v.box[1][1]), v.box[2]), half=True)
               for k, v in list(MESHES.items())})
RUNS = {m: foam.RunSpec(min_iterations=4000, max_iterations=12000, chunk=500, write_every=250, dcp_tol=0.0, keep_times=3)
        for m in MESHES}
# a point of the flow region (not on a background cell face)
LOCATION_IN_MESH = (-3.0137, 0.5123, 2.5311)


def _dict(cls, obj, loc="system"):
    return foam._header(cls, obj, loc)


def write_mesh_dicts(case: Path, spec: Mesh3DSpec) -> None:
    (xa, xb), (ya, yb), (za, zb) = spec.box
    n = [int(round((b - a) / spec.cell0)) for a, b in spec.box]
    sysd = case / "system"
    sysd.mkdir(parents=True, exist_ok=True)
    symmetry = "\n    symmetry\n    {\n        type symmetryPlane;\n        faces ( (0 1 5 4) );\n    }" if spec.half else ""
    (sysd / "blockMeshDict").write_text(_dict("dictionary", "blockMeshDict") + f"""\
convertToMeters 1;
vertices
(
    ({xa} {ya} {za}) ({xb} {ya} {za}) ({xb} {yb} {za}) ({xa} {yb} {za})
    ({xa} {ya} {zb}) ({xb} {ya} {zb}) ({xb} {yb} {zb}) ({xa} {yb} {zb})
);
blocks ( hex (0 1 2 3 4 5 6 7) ({n[0]} {n[1]} {n[2]}) simpleGrading (1 1 1) );
edges ();
boundary
(
    farfield
    {{
        type patch;
        faces ( (0 3 2 1) (4 5 6 7) (0 4 7 3) (1 2 6 5) {"" if spec.half else "(0 1 5 4) "}(3 7 6 2) );
    }}{symmetry}
);
mergePatchPairs ();
""")
    (sysd / "surfaceFeatureExtractDict").write_text(_dict("dictionary", "surfaceFeatureExtractDict") + f"""\
wall.stl
{{
    extractionMethod    extractFromSurface;
    extractFromSurfaceCoeffs {{ includedAngle {180.0 - spec.feature_angle}; }}
    subsetFeatures {{ nonManifoldEdges yes; openEdges yes; }}
    writeObj            no;
}}
""")
    levels = " ".join(f"({d} {lv})" for d, lv in spec.bands)
    (sysd / "snappyHexMeshDict").write_text(_dict("dictionary", "snappyHexMeshDict") + f"""\
castellatedMesh true;
snap            true;
addLayers       false;
geometry
{{
    wall.stl {{ type triSurfaceMesh; name wall; regions {{ wall {{ name wall; }} }} }}
}}
castellatedMeshControls
{{
    maxLocalCells 2000000;
    maxGlobalCells 20000000;
    minRefinementCells 0;
    maxLoadUnbalance 0.10;
    nCellsBetweenLevels 3;
    features ( {{ file "wall.eMesh"; level {spec.feature_level}; }} );
    refinementSurfaces
    {{
        wall {{ level ({spec.surface_level} {spec.surface_level}); patchInfo {{ type wall; inGroups (wall); }} }}
    }}
    resolveFeatureAngle {spec.feature_angle};
    refinementRegions
    {{
        wall {{ mode distance; levels ({levels}); }}
    }}
    locationInMesh ({LOCATION_IN_MESH[0]} {LOCATION_IN_MESH[1]} {LOCATION_IN_MESH[2]});
    allowFreeStandingZoneFaces false;
}}
snapControls
{{
    nSmoothPatch 3;
    tolerance 2.0;
    nSolveIter 50;
    nRelaxIter 5;
    nFeatureSnapIter 10;
    implicitFeatureSnap false;
    explicitFeatureSnap true;
    multiRegionFeatureSnap false;
}}
addLayersControls
{{
    relativeSizes true; layers {{ }}; expansionRatio 1.0; finalLayerThickness 0.3; minThickness 0.1;
    nGrow 0; featureAngle 60; nRelaxIter 3; nSmoothSurfaceNormals 1; nSmoothNormals 3;
    nSmoothThickness 10; maxFaceThicknessRatio 0.5; maxThicknessToMedialRatio 0.3;
    minMedianAxisAngle 90; nBufferCellsNoExtrude 0; nLayerIter 50;
}}
meshQualityControls
{{
    maxNonOrtho 65;
    maxBoundarySkewness 20;
    maxInternalSkewness 4;
    maxConcave 80;
    minVol 1e-13;
    minTetQuality 1e-15;
    minArea -1;
    minTwist 0.02;
    minDeterminant 0.001;
    minFaceWeight 0.05;
    minVolRatio 0.01;
    minTriangleTwist -1;
    nSmoothScale 4;
    errorReduction 0.75;
}}
mergeTolerance 1e-6;
debug 0;
""")


def _foam(cmd: list[str], case: Path, env: dict, log: str) -> None:
    with open(case / f"log.{log}", "w") as out:
        p = subprocess.run(["nice", "-n", "10", *cmd, "-case", str(case)], stdout=out, stderr=subprocess.STDOUT, env=env)
    if p.returncode:
        raise RuntimeError(f"{cmd[0]} failed in {case} (rc {p.returncode}); see log.{log}")


def mesh_stats(case: Path) -> dict:
    """Cells, points, wall faces (from the polyMesh headers) and checkMesh's verdict."""
    d = case / "constant" / "polyMesh"
    note = re.search(r'note\s+"([^"]*)"', (d / "owner").read_text(errors="ignore")[:2000])
    out = {}
    if note:
        out.update({k: int(v) for k, v in re.findall(r"n(\w+):\s*(\d+)", note.group(1))})
    b = foam.read_boundary(case)
    out["wall_faces"] = b["wall"][1]
    out["farfield_faces"] = b["farfield"][1]
    log = case / "log.checkMesh"
    if log.exists():
        t = log.read_text()
        out["checkMesh"] = "OK" if "Mesh OK" in t else f"{len(re.findall('\\*\\*\\*', t))} failed checks"
        m = re.search(r"Mesh non-orthogonality Max:\s*(\S+)", t)
        if m:
            out["max_non_orthogonality"] = float(m.group(1))
        m = re.search(r"Max skewness = ([-+.eE\d]+)", t)
        if m:
            out["max_skewness"] = float(m.group(1))
    return out


def build_mesh(case: Path, mesh: str, bodies: list[Body], env: dict | None = None, log=print) -> dict:
    """STL, blockMesh, surfaceFeatureExtract, snappyHexMesh -overwrite, checkMesh; mesh.json."""
    env = env or foam.foam_env()
    spec = MESHES[mesh]
    write_stl(bodies, case / "constant" / "triSurface" / "wall.stl")
    write_mesh_dicts(case, spec)
    t0 = time.time()
    for cmd, name in ((["blockMesh"], "blockMesh"), (["surfaceFeatureExtract"], "surfaceFeatureExtract"),
                      (["snappyHexMesh", "-overwrite"], "snappyHexMesh")):
        log(f"{case.name}: {name}")
        _foam(cmd, case, env, name)
    with open(case / "log.checkMesh", "w") as out:     # a failed check is reported, not fatal
        subprocess.run(["nice", "-n", "10", "checkMesh", "-case", str(case)], stdout=out, stderr=subprocess.STDOUT, env=env)
    st = mesh_stats(case)
    st["mesh_wall_time_s"] = round(time.time() - t0, 1)
    st["spec"] = {k: v for k, v in spec.__dict__.items()}
    st["wall_cell"] = spec.wall_cell()
    (case / "mesh.json").write_text(json.dumps(st, indent=1))
    return st


# --------------------------------------------------------------------------------------------
# Case set-up and run
# --------------------------------------------------------------------------------------------
def case_name(key: str) -> str:
    return f"tail_{key}"


def case_dir(key: str, mesh: str) -> Path:
    return OUT / f"{case_name(key)}_{mesh}"


def flow_of(case) -> foam.FlowSpec:
    f = case.flow
    if f.beta_deg:
        raise ValueError("flow.beta_deg: the Euler tail driver takes alpha only (beta = 0)")
    return foam.FlowSpec(f.mach, f.alpha_deg)


def setup(key: str, mesh: str, log=print, body_spec: BodySpec = BodySpec()) -> Path:
    """Case directory with mesh and fields; an existing mesh and its time directories are kept."""
    d = case_dir(key, mesh)
    case, _, blocks = load_tail(CASES[key])
    run = RUNS[mesh]
    if (d / "mesh.json").exists() and (d / "system" / "controlDict").exists():
        return d
    d.mkdir(parents=True, exist_ok=True)
    sym = MESHES[mesh].half
    foam.write_case(d, flow_of(case), run, two_d=False, symmetry=sym)
    st = build_mesh(d, mesh, tail_bodies(blocks, body_spec), log=log)
    import shutil
    shutil.rmtree(d / "0", ignore_errors=True)      # snappy's cellLevel etc.; fields written anew
    foam.write_case(d, flow_of(case), run, two_d=False, symmetry=sym)
    log(f"{d.name}: mesh {st}")
    return d


def station_monitor(case_path: Path, blocks: dict, mach: float):
    """Shock positions (x/c) at every station and side: the run ends when they move less than
    RunSpec.monitor_tol over each of two successive write intervals. Takes foam.residual's
    ``foam.WallCp`` (wall-face order, as ``wall_faces``) or a WallCp3D."""
    cs = cp_star_isentropic(mach)
    geo = {}
    half = is_half(case_path)

    def f(w):
        if not isinstance(w, WallCp3D):
            if "w" not in geo:
                polys, _ = wall_faces(case_path)
                geo["w"] = WallCp3D(polys, np.zeros(len(polys)))
            g = geo["w"]
            if len(w.cp) != len(g.polys):
                raise ValueError(f"{case_path}: {len(w.cp)} wall values for {len(g.polys)} wall faces")
            w = WallCp3D(g.polys, np.asarray(w.cp), g.lo, g.hi)
        return [shock(st["x_c"], st["cp"], cs).x for st in station_cuts(w, blocks, half)]
    return f


def run(keys, mesh: str, log=print, procs: int = 1, min_iterations: int | None = None,
        max_iterations: int | None = None) -> None:
    """Each case to convergence, one after the other; ``procs`` > 1 runs decomposed with mpirun
    (foam.run_solver), the decomposition kept between sittings. ``min_iterations`` overrides
    RUNS[mesh]'s (continue a run that the shock criterion stopped while the wall Cp still moved),
    ``max_iterations`` its limit (continue one that reached it while its shocks still moved)."""
    env = foam.foam_env()
    spec = RUNS[mesh] if min_iterations is None else replace(RUNS[mesh], min_iterations=min_iterations)
    spec = spec if max_iterations is None else replace(spec, max_iterations=max_iterations)
    for key in keys:
        d = setup(key, mesh, log)
        case, _, blocks = load_tail(CASES[key])
        log(f"{d.name}: from iteration {int(foam.written_times(d)[-1])}, {procs} process(es)")
        foam.set_control(d, "writeInterval", spec.write_every)      # a feasibility run may have changed it
        cores = json.loads((d / "cores.json").read_text()) if (d / "cores.json").exists() else []
        (d / "cores.json").write_text(json.dumps(sorted(set(cores) | {procs})))
        r = foam.run_solver(d, flow_of(case), spec, env, log, station_monitor(d, blocks, case.flow.mach),
                            procs=procs)
        log(f"{d.name}: stopped at {r}")
        extract([key], mesh, log=log)


# --------------------------------------------------------------------------------------------
# Station Cp
# --------------------------------------------------------------------------------------------
def wall_faces(case: Path):
    """Wall face polygons (list of [k, 3] arrays) and owner cells."""
    pts = foam._read_list(case / "constant/polyMesh/points", "vector")
    faces = foam._read_list(case / "constant/polyMesh/faces", "face")
    owner = foam._read_list(case / "constant/polyMesh/owner", int)
    start, n = foam.read_boundary(case)["wall"]
    return [pts[faces[f]] for f in range(start, start + n)], owner[start:start + n]


@dataclass
class WallCp3D:
    polys: list            # wall face polygons ([k, 3] arrays)
    cp: np.ndarray         # owner-cell Cp
    lo: np.ndarray = None  # [n, 3] bounding box of each polygon
    hi: np.ndarray = None

    def __post_init__(self):
        if self.lo is None:
            self.lo = np.array([P.min(axis=0) for P in self.polys])
            self.hi = np.array([P.max(axis=0) for P in self.polys])


def wall_cp3d(case: Path, flow: foam.FlowSpec, time_name: str | None = None, _cache={}) -> WallCp3D:
    key = str(case)
    if key not in _cache:
        polys, owner = wall_faces(case)
        _cache[key] = (WallCp3D(polys, np.zeros(len(polys))), owner)
    w, owner = _cache[key]
    tn = time_name or foam._time_dir(case, foam.written_times(case)[-1])
    p = foam.read_internal_field(case / tn / "p")
    q = 0.5 * foam.GAMMA * foam.P_INF * flow.mach ** 2
    return WallCp3D(w.polys, (p[owner] - foam.P_INF) / q, w.lo, w.hi)


def cut_plane(w: WallCp3D, axis: int, value: float):
    """Wall faces crossed by the plane x_axis = value: index and the midpoint of the crossing segment."""
    idx, mids = [], []
    for i in np.nonzero((w.lo[:, axis] < value) & (w.hi[:, axis] >= value))[0]:
        P = w.polys[i]
        s = P[:, axis] - value
        Q = np.roll(P, -1, axis=0)
        sq = np.roll(s, -1)
        cr = (s < 0) != (sq < 0)
        if not np.any(cr):
            continue
        t = s[cr] / (s[cr] - sq[cr])
        X = P[cr] + t[:, None] * (Q[cr] - P[cr])
        idx.append(i)
        mids.append(X.mean(axis=0))
    return np.array(idx, int), np.array(mids).reshape(-1, 3)


def is_half(case: Path) -> bool:
    """Whether the case's mesh is a half model (mesh.json's spec)."""
    m = case / "mesh.json"
    return bool(m.exists() and json.loads(m.read_text())["spec"].get("half", False))


# the mirror image about y = 0 of each station side a half model lacks
MIRROR = {("ht_left", "upper"): ("ht_right", "upper"), ("ht_left", "lower"): ("ht_right", "lower"),
          ("fin", "upper"): ("fin", "lower")}


def station_cuts(w: WallCp3D, blocks: dict, half: bool = False) -> list[dict]:
    """Cp along every seed station (STATIONS), split into the block's upper and lower side.

    Horizontal block: the plane y = y_b(eta), upper z > 0. Vertical block: the plane
    z = z_origin + y_b(eta), block z_b = -y, so its upper side is y < 0 (the TSD's convention).
    x_c = (x - x_le) / c with the TSD's planform at that station. ``half``: the mesh holds y >= 0
    only; the sides at y < 0 (the left tail, the fin's upper side) are the mirror images (MIRROR)
    of those at y > 0, their points with y -> -y.
    """
    out = []
    surfs = {g.name: g for gs in blocks.values() for g in gs}
    for name, etas in STATIONS.items():
        g = surfs[name]
        for eta in etas:
            yb = float(g.block_y(eta))
            pos = g.to_global(0.0, yb, 0.0)
            axis = 1 if g.orientation == "horizontal" else 2
            idx, mid = cut_plane(w, axis, float(pos[axis]))
            xle, c = float(g.x_le(eta)), float(g.chord(eta))
            xc = (mid[:, 0] - xle) / c
            normal = mid[:, 2] - pos[2] if axis == 1 else -(mid[:, 1] - pos[1])   # block z_b
            keep = (xc > -0.02) & (xc < 1.02) & (np.abs(normal) < 0.2 * c)
            for side, sel in (("upper", normal > 0), ("lower", normal <= 0)):
                k = keep & sel
                o = np.argsort(xc[k])
                out.append(dict(surface=name, eta=eta, side=side, x_c=xc[k][o], cp=w.cp[idx[k]][o],
                                xyz=mid[k][o]))
    if half:
        by = {(c["surface"], c["eta"], c["side"]): c for c in out}
        for c in out:
            src = MIRROR.get((c["surface"], c["side"]))
            if src is not None:
                m = by[(src[0], c["eta"], src[1])]
                c.update(x_c=m["x_c"], cp=m["cp"], xyz=m["xyz"] * np.array([1.0, -1.0, 1.0]))
    return out


def write_station_csv(path: Path, meta: dict, cuts: list[dict]) -> None:
    buf = io.StringIO()
    for k, v in meta.items():
        buf.write(f"# {k}: {v}\n")
    wr = csv.writer(buf, lineterminator="\n")
    wr.writerow(["surface", "eta", "side", "x_c", "cp", "x", "y", "z"])
    for c in cuts:
        for xc, cp, p in zip(c["x_c"], c["cp"], c["xyz"]):
            wr.writerow([c["surface"], f"{c['eta']:.2f}", c["side"], f"{xc:.6f}", f"{cp:.6f}",
                         f"{p[0]:.6f}", f"{p[1]:.6f}", f"{p[2]:.6f}"])
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(buf.getvalue())


def extract(keys, mesh: str, outdir: Path = REFERENCE, log=print, note: str = "") -> list[Path]:
    env = foam.foam_env()
    paths = []
    for key in keys:
        d = case_dir(key, mesh)
        case, _, blocks = load_tail(CASES[key])
        flow = flow_of(case)
        w = wall_cp3d(d, flow)
        r = foam.residual(d, flow, station_monitor(d, blocks, flow.mach))
        st = json.loads((d / "mesh.json").read_text())
        rec = d / "wall_time.json"
        wall = json.loads(rec.read_text())["wall_time_s"] if rec.exists() else float("nan")
        sp = st["spec"]
        cores = "/".join(map(str, json.loads((d / "cores.json").read_text()))) if (d / "cores.json").exists() else "1"
        ts = [t for t in foam.written_times(d) if t > 0]
        interval = int(ts[-1] - ts[-2]) if len(ts) > 1 else 0
        meta = {
            "case": case_name(key), "geometry": f"{CASES[key].relative_to(ROOT)} (TSD case file; BodySpec {BodySpec().__dict__})",
            "mach": flow.mach, "alpha_deg": flow.alpha_deg,
            "solver": "rhoCentralFoam (Kurganov-Tadmor central flux, vanLeer reconstruction, local time stepping, "
                      f"maxCo {RUNS[mesh].max_co}), inviscid",
            "openfoam_version": foam.foam_version(env),
            "mesh": f"{mesh}: snappyHexMesh (castellated + snap, no layers) in a blockMesh box {sp['box']} c_r, "
                    f"{st.get('Cells', '?')} cells, {st['wall_faces']} wall faces, wall cell {st['wall_cell']:.4g} c_r, "
                    f"checkMesh {st.get('checkMesh', '?')}",
            "boundary": "slip wall; freestreamVelocity / freestreamPressure far field"
                        + ("; half model: symmetryPlane at y = 0, the rows of ht_left and of the fin's upper side are "
                           "the mirror images of ht_right and of its lower side" if is_half(d) else ""),
            "started_from": "uniform flow",
            "iterations": r["iterations"],
            "residual": f"rms d(rho)/rho_inf per iteration over the last {interval} = {r['drho_rms_per_iter']:.2e}; "
                        f"max |dCp| at the wall over them = {r['dcp_wall_max']:.2e}; "
                        f"largest shock movement at the stations over each of the last two = {r['dmonitor']:.1e} c",
            "wall_time_s": f"{wall:.0f} ({cores} core(s), nice 10, shared 2-core machine)",
            "columns": "surface, eta (span fraction), side (block frame: horizontal upper z > 0; vertical upper y < 0), "
                       "x_c (local chord fraction of the crossing segment's midpoint), cp ((p_cell - p_inf)/q_inf of the wall cell), "
                       "x, y, z (global, root chords)",
        }
        if note:
            meta["note"] = note
        p = outdir / f"{case_name(key)}_{mesh}.csv"
        write_station_csv(p, meta, station_cuts(w, blocks, is_half(d)))
        log(f"{d.name}: wrote {p}")
        paths.append(p)
    return paths


# --------------------------------------------------------------------------------------------
# Feasibility: seconds per iteration on one core
# --------------------------------------------------------------------------------------------
def seconds_per_iteration(log_path: Path, skip: int = 5) -> tuple[float, int]:
    """Mean ExecutionTime per iteration from a solver log, after the first ``skip`` iterations."""
    t = [float(v) for v in re.findall(r"^ExecutionTime = (\S+) s", log_path.read_text(), re.M)]
    if len(t) <= skip + 1:
        raise ValueError(f"{log_path}: too few iterations logged ({len(t)})")
    return (t[-1] - t[skip]) / (len(t) - 1 - skip), len(t)


def feasibility(mesh: str, iterations: int, key: str = "M090", log=print) -> dict:
    d = setup(key, mesh, log)
    case, _, blocks = load_tail(CASES[key])
    spec = foam.RunSpec(max_iterations=iterations, chunk=iterations, write_every=max(1, iterations // 2), dcp_tol=0.0)
    foam.set_control(d, "writeInterval", spec.write_every)
    foam.run_solver(d, flow_of(case), spec, log=log)
    spi, n = seconds_per_iteration(d / "log.solver")
    st = json.loads((d / "mesh.json").read_text())
    out = dict(mesh=mesh, cells=st.get("Cells"), wall_faces=st["wall_faces"], iterations_logged=n,
               seconds_per_iteration=spi, microseconds_per_cell_iteration=1e6 * spi / st["Cells"],
               mesh_wall_time_s=st["mesh_wall_time_s"], checkMesh=st.get("checkMesh"))
    (d / "feasibility.json").write_text(json.dumps(out, indent=1))
    return out


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("action", choices=["stl", "mesh", "run", "extract", "feasibility", "status"])
    ap.add_argument("--case", nargs="*", default=None, choices=list(CASES), help="default: both")
    ap.add_argument("--mesh", default="coarse", choices=list(MESHES))
    ap.add_argument("--iterations", type=int, default=200, help="feasibility: solver iterations")
    ap.add_argument("--procs", type=int, default=1, help="run: MPI processes (1: serial; 2: both cores)")
    ap.add_argument("--min-iterations", type=int, default=None,
                    help="run: iterations before the shock criterion may stop it (default: the mesh's)")
    ap.add_argument("--max-iterations", type=int, default=None,
                    help="run: the iteration limit (default: the mesh's)")
    ap.add_argument("-o", "--out", type=Path, default=None)
    ap.add_argument("--background", action="store_true", help="detach; log to out/euler_tail/driver.log")
    a = ap.parse_args(argv)
    keys = a.case or list(CASES)
    if a.background:
        extra = [] if a.min_iterations is None else ["--min-iterations", str(a.min_iterations)]
        extra += [] if a.max_iterations is None else ["--max-iterations", str(a.max_iterations)]
        return foam.detach([sys.executable, __file__, a.action, "--case", *keys, "--mesh", a.mesh,
                            "--iterations", str(a.iterations), "--procs", str(a.procs), *extra], OUT)
    log = lambda s: print(time.strftime("%H:%M:%S"), s, flush=True)  # noqa: E731
    if a.action == "stl":
        _, _, blocks = load_tail(CASES[keys[0]])
        bodies = tail_bodies(blocks)
        p = (a.out or OUT) / "wall.stl"
        write_stl(bodies, p)
        for b in bodies:
            log(f"{b.name} ({', '.join(b.parts)}): volume {b.volume():.5f} c_r^3, {b.edge_check()}")
        log(f"wrote {p}")
    elif a.action == "mesh":
        for k in keys:
            setup(k, a.mesh, log)
    elif a.action == "run":
        run(keys, a.mesh, log, a.procs, a.min_iterations, a.max_iterations)
    elif a.action == "extract":
        extract(keys, a.mesh, a.out or REFERENCE, log)
    elif a.action == "feasibility":
        log(json.dumps(feasibility(a.mesh, a.iterations, keys[0], log)))
    else:
        for m in MESHES:
            for k in CASES:
                d = case_dir(k, m)
                if d.exists() and foam.written_times(d):
                    log(f"{d.name}: iteration {int(foam.written_times(d)[-1])}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
