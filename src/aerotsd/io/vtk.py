"""ParaView output: the lifting surface and the volume of every block in the global frame.

Each block becomes two VTK XML unstructured-grid pieces written by meshio, collected in one
``.vtm`` multiblock file (one entry per block, with ``surface`` and ``volume`` data sets); a
time series is a ``.pvd`` collection of such ``.vtm`` files. ParaView opens both directly.

surface: the mean-plane cut z = 0 of the block's lifting surface (the thin-surface boundary
    condition of the TSD equation sits there). One quad per surface cell, corners at the cell
    faces (xi_f, y_f) of the sheared mapping, so a cell value (Cp at the node) covers exactly the
    node's control volume. Cell data: the arrays given per block (``cp_upper``, ``cp_lower``,
    ``delta_cp``, first-harmonic ``*_re``/``*_im``, ...), each [ni, nj] on the block grid.
volume: one hexahedron per cell between nodes; point data ``phi`` (disturbance potential, U c_r)
    and ``velocity`` (perturbation velocity u, v, w in U, global components):
    u = J phi_xi, v = phi_eta + xi_y phi_xi, w = phi_zeta (grid README), one-sided across the
    mean plane so that neither the wing nor the wake jump is differenced.

Global frame: p_global = origin + scale * (p_block @ Q), Q the block's orientation matrix
(:mod:`aerotsd.multiblock.block`: rows are the block axes in global components).
"""

from __future__ import annotations

import xml.etree.ElementTree as ET
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from ..grid.sheared import WING, ShearedGrid, shear_S

__all__ = ["VTKBlock", "write_vtm", "write_pvd", "surface_mesh", "volume_mesh", "perturbation_velocity",
           "blocks_of_run", "write_run_vtk", "read_vtm", "write_modes_vtk"]


@dataclass
class VTKBlock:
    """One block for ParaView: grid, orientation Q [3, 3], global origin [3], potential phi[ni, nj, nk]
    (or None: surface only) and surface arrays name -> [ni, nj] (real; shown on the WING cells)."""

    name: str
    grid: ShearedGrid
    orientation: np.ndarray = field(default_factory=lambda: np.eye(3))
    origin: np.ndarray = field(default_factory=lambda: np.zeros(3))
    phi: np.ndarray | None = None
    surface: dict = field(default_factory=dict)
    scale: float = 1.0

    def to_global(self, p_block: np.ndarray) -> np.ndarray:
        Q = np.asarray(self.orientation, float)
        return np.asarray(self.origin, float) + self.scale * (np.asarray(p_block, float) @ Q)


def _check(b: VTKBlock) -> None:
    g = b.grid
    if np.shape(b.orientation) != (3, 3):
        raise ValueError(f"block '{b.name}': orientation must be a 3 x 3 matrix, got shape {np.shape(b.orientation)}")
    if np.shape(b.origin) != (3,):
        raise ValueError(f"block '{b.name}': origin must have 3 components, got shape {np.shape(b.origin)}")
    if b.phi is not None and np.shape(b.phi) != g.shape:
        raise ValueError(f"block '{b.name}': phi has shape {np.shape(b.phi)}, the grid {g.shape}")
    for k, v in b.surface.items():
        if np.shape(v) != (g.ni, g.nj):
            raise ValueError(f"block '{b.name}': surface array '{k}' has shape {np.shape(v)}, expected {(g.ni, g.nj)}")


def surface_mesh(b: VTKBlock):
    """meshio.Mesh of the block's WING cells (quads at the cell faces) with the surface arrays."""
    import meshio

    g = b.grid
    ia, ib = g.i_le, g.i_te + 1            # WING node columns ia..ib-1, faces ia..ib
    j0, nj = g.j0, g.j_tip                 # surface span nodes j0..j0+nj-1, faces j0..j0+nj
    jf = slice(j0, j0 + nj + 1)
    xi_f = g.xi_f[ia:ib + 1]
    # corners on the span faces: x = a_f + xi + (b_f - 1) S(xi) (the mapping at the span faces)
    S = shear_S(xi_f, g.shear_length)
    X = g.a_f[None, jf] + xi_f[:, None] + (g.b_f[None, jf] - 1.0) * S[:, None]   # [nI+1, nJ+1]
    Y = np.broadcast_to(g.y_f[None, jf], X.shape)
    pts = b.to_global(np.stack([X.ravel(), Y.ravel(), np.zeros(X.size)], axis=1))
    nI = ib - ia
    ii, jj = np.meshgrid(np.arange(nI), np.arange(nj), indexing="ij")
    p0 = (ii * (nj + 1) + jj).ravel()
    quads = np.stack([p0, p0 + nj + 1, p0 + nj + 2, p0 + 1], axis=1)   # counter-clockwise seen from +z_b
    on = g.surf[ia:ib, j0:j0 + nj] == WING
    keep = on.ravel()
    cell_data = {k: [np.asarray(v, float)[ia:ib, j0:j0 + nj].ravel()[keep]] for k, v in b.surface.items()}
    return meshio.Mesh(pts, [("quad", quads[keep])], cell_data=cell_data)


def perturbation_velocity(grid: ShearedGrid, phi: np.ndarray) -> np.ndarray:
    """(u, v, w)[ni, nj, nk, 3] in block components: u = J phi_xi, v = phi_eta + xi_y phi_xi,
    w = phi_zeta; second-order differences (np.gradient), one-sided at the mean plane."""
    phi = np.asarray(phi, float)
    kc = grid.kc
    d = np.empty(phi.shape + (3,))
    for sl in (slice(0, kc), slice(kc, grid.nk)):
        part = phi[:, :, sl]
        ax = [grid.xi, grid.y, grid.z[sl]]
        for a in range(3):
            if part.shape[a] >= 2:
                d[:, :, sl, a] = np.gradient(part, ax[a], axis=a, edge_order=1 if part.shape[a] < 3 else 2)
            else:
                d[:, :, sl, a] = 0.0
    u = grid.J_n[:, :, None] * d[..., 0]
    v = d[..., 1] + grid.xiy_n[:, :, None] * d[..., 0]
    return np.stack([u, v, d[..., 2]], axis=-1)


def volume_mesh(b: VTKBlock):
    """meshio.Mesh of the block's nodes (hexahedra between them) with phi and the velocity."""
    import meshio

    g = b.grid
    ni, nj, nk = g.shape
    X = np.broadcast_to(g.x_nodes()[:, :, None], (ni, nj, nk))
    Y = np.broadcast_to(g.y[None, :, None], (ni, nj, nk))
    Z = np.broadcast_to(g.z[None, None, :], (ni, nj, nk))
    pts = b.to_global(np.stack([X.ravel(), Y.ravel(), Z.ravel()], axis=1))
    idx = np.arange(ni * nj * nk).reshape(ni, nj, nk)
    c = idx[:-1, :-1, :-1].ravel()
    sj, sk = nk, 1
    si = nj * nk
    hexa = np.stack([c, c + si, c + si + sj, c + sj, c + sk, c + si + sk, c + si + sj + sk, c + sj + sk], axis=1)
    vel = perturbation_velocity(g, b.phi).reshape(-1, 3) @ np.asarray(b.orientation, float)
    point_data = {"phi": np.asarray(b.phi, float).ravel(), "velocity": vel}
    return meshio.Mesh(pts, [("hexahedron", hexa)], point_data=point_data)


def _write_mesh(mesh, path: Path) -> None:
    import meshio

    try:
        meshio.write(path, mesh, file_format="vtu")
    except OSError as exc:
        raise OSError(f"cannot write {path}: {exc.strerror or exc}") from None


def write_vtm(blocks: list[VTKBlock], path, *, volume: bool = True) -> Path:
    """Write every block (``surface`` and, with ``volume`` and phi given, ``volume``) as .vtu pieces
    in ``<path stem>/`` and the .vtm collection at ``path``; returns ``path``."""
    path = Path(path)
    if path.suffix != ".vtm":
        path = path.with_suffix(".vtm")
    names = [b.name for b in blocks]
    if len(set(names)) != len(names):
        raise ValueError(f"block names must be distinct, got {names}")
    for b in blocks:
        _check(b)
    folder = path.with_suffix("")
    folder.mkdir(parents=True, exist_ok=True)
    root = ET.Element("VTKFile", type="vtkMultiBlockDataSet", version="1.0", byte_order="LittleEndian")
    mb = ET.SubElement(root, "vtkMultiBlockDataSet")
    for n, b in enumerate(blocks):
        eb = ET.SubElement(mb, "Block", index=str(n), name=b.name)
        pieces = [("surface", surface_mesh(b))]
        if volume and b.phi is not None:
            pieces.append(("volume", volume_mesh(b)))
        for m, (kind, mesh) in enumerate(pieces):
            f = folder / f"{b.name}_{kind}.vtu"
            _write_mesh(mesh, f)
            ET.SubElement(eb, "DataSet", index=str(m), name=kind, file=f"{folder.name}/{f.name}")
    ET.indent(root)
    path.write_text('<?xml version="1.0"?>\n' + ET.tostring(root, encoding="unicode") + "\n")
    return path


def write_pvd(frames: list[tuple[float, list[VTKBlock]]], path, *, volume: bool = False) -> Path:
    """A time series: one .vtm per (time, blocks) frame and the .pvd collection at ``path``."""
    path = Path(path).with_suffix(".pvd")
    folder = path.with_suffix("")
    folder.mkdir(parents=True, exist_ok=True)
    root = ET.Element("VTKFile", type="Collection", version="0.1", byte_order="LittleEndian")
    col = ET.SubElement(root, "Collection")
    for n, (t, blocks) in enumerate(frames):
        f = write_vtm(blocks, folder / f"frame_{n:04d}.vtm", volume=volume)
        ET.SubElement(col, "DataSet", timestep=repr(float(t)), part="0", file=f"{folder.name}/{f.name}")
    ET.indent(root)
    path.write_text('<?xml version="1.0"?>\n' + ET.tostring(root, encoding="unicode") + "\n")
    return path


def read_vtm(path) -> dict[str, dict]:
    """{block: {piece: meshio.Mesh}} of a .vtm written by :func:`write_vtm` (for tests and scripts)."""
    import meshio

    path = Path(path)
    out: dict[str, dict] = {}
    for blk in ET.parse(path).getroot().iter("Block"):
        out[blk.get("name")] = {ds.get("name"): meshio.read(path.parent / ds.get("file")) for ds in blk.iter("DataSet")}
    return out


# ---- a run: every block ---------------------------------------------------------------------------

def _harmonic_keys(res, b: int) -> tuple[str, str] | None:
    """Keys of block ``b``'s first-harmonic Cp (upper, lower) in the forced harmonics, if any:
    ``cp_up`` of a one-block run, ``<block>/cp_up`` of a configuration."""
    h = res.forced.harmonics if res.forced is not None else {}
    name = res.blocks[b].name if hasattr(res, "blocks") else None
    for keys in (("cp_up", "cp_lo"), (f"{name}/cp_up", f"{name}/cp_lo")):
        if keys[0] in h and keys[1] in h:
            return keys
    return None


def _steady_block_loads(res, b: int):
    return res.block_loads[b] if getattr(res, "block_loads", None) else res.steady_loads


def _surface_arrays(res, b: int = 0) -> dict:
    """Steady Cp of block ``b`` and, for a sinusoidal run, its first-harmonic Cp."""
    arr = {}
    L = _steady_block_loads(res, b)
    if L is not None:
        arr.update(cp_upper=L.cp_up, cp_lower=L.cp_lo, delta_cp=L.cp_lo - L.cp_up)
    keys = _harmonic_keys(res, b)
    if keys is not None:
        h = res.forced.harmonics
        for side, k in zip(("upper", "lower"), keys):
            arr[f"cp_{side}_h1_re"], arr[f"cp_{side}_h1_im"] = np.real(h[k]), np.imag(h[k])
        d = h[keys[1]] - h[keys[0]]
        arr["delta_cp_h1_re"], arr["delta_cp_h1_im"] = np.real(d), np.imag(d)
    return arr


def blocks_of_run(res) -> list[VTKBlock]:
    """Every block of a run result, placed by its orientation and origin (root chords), with its
    steady Cp and, for a sinusoidal forced run, the first-harmonic Cp per unit motion."""
    from ..multiblock.block import rotation

    return [VTKBlock(name=bm.name, grid=bm.grid, orientation=rotation(bm.orientation), origin=bm.origin,
                     phi=bm.solver.phi, surface=_surface_arrays(res, b)) for b, bm in enumerate(res.blocks)]


def write_run_vtk(res, outdir, *, frames_per_cycle: int = 16) -> list[Path]:
    """``outdir/solution.vtm`` (surface and volume of every block) and, for a sinusoidal forced
    run, ``outdir/cp_cycle.pvd``: one cycle of every block's surface Cp rebuilt from its first
    harmonic, Cp(t) = Cp_steady + Re(Cp_1 q_1 e^{i omega t}) (q_1 the motion's first harmonic)."""
    outdir = Path(outdir)
    blocks = blocks_of_run(res)
    paths = [write_vtm(blocks, outdir / "solution.vtm")]
    m = res.case.run.motion
    keys = [_harmonic_keys(res, b) for b in range(len(blocks))]
    loads = [_steady_block_loads(res, b) for b in range(len(blocks))]
    if (m is not None and m.law == "sinusoidal" and all(k is not None for k in keys)
            and all(L is not None for L in loads)):
        h = res.forced.harmonics
        omega = 2.0 * m.reduced_frequency
        q1 = complex(h.get("q1", 1.0))
        frames = []
        for n in range(frames_per_cycle):
            t = 2.0 * np.pi / omega * n / frames_per_cycle
            e = q1 * np.exp(1j * omega * t)
            fr = []
            for b, (ku, kl), L in zip(blocks, keys, loads):
                up = L.cp_up + np.real(h[ku] * e)
                lo = L.cp_lo + np.real(h[kl] * e)
                fr.append(VTKBlock(name=b.name, grid=b.grid, orientation=b.orientation, origin=b.origin,
                                   surface=dict(cp_upper=up, cp_lower=lo, delta_cp=lo - up)))
            frames.append((t, fr))
        paths.append(write_pvd(frames, outdir / "cp_cycle.pvd"))
    return paths


# ---- flutter: splined mode shapes ----------------------------------------------------------------

def write_modes_vtk(case, base_dir, path) -> Path:
    """``modes.vtm`` of a one-model flutter case: every block's lifting surfaces with each mode
    splined onto them (cell data ``mode1_h`` ... : deflection along the block's z_b in root chords
    per unit generalised coordinate, as the flow sees it) and the structural nodes (block
    ``structure``, point data ``mode1`` ... : T1 T2 T3 in metres per unit coordinate, coordinates
    in root chords), all in the global frame. One wing (``geometry``): splined as one surface;
    a configuration (``case`` with ``structure.parts``): by parts onto every block, as the
    flutter search does (:class:`aerotsd.flutter.search.FlutterProblem`)."""
    import meshio

    from ..flutter.boundary import load_structure
    from ..multiblock.block import rotation
    from ..run import prepare

    if getattr(case, "models", None) is not None:
        raise ValueError("write_modes_vtk: one model at a time (FlutterCase.model_cases)")
    s = case.structure
    steady = case.steady_case(case.resolved_points()[0].mach)
    aero_base = base_dir if case.case is None else (Path(base_dir or ".") / case.case).parent
    run = prepare(steady, aero_base)
    model = load_structure(s, base_dir).to_si()
    if s.parts is not None:
        from ..aeroelastic.parts import parts_from_structure, spline_modes_by_parts

        parts = parts_from_structure(Path(base_dir or ".") / s.parts)
        bm = spline_modes_by_parts(model, run.blocks, parts, c_ref=float(run.c_ref), length_scale=case.length_scale(),
                                   exclude=tuple(s.exclude))
        blocks = [VTKBlock(name=b.name, grid=b.grid, orientation=rotation(b.orientation), origin=b.origin,
                           surface={f"mode{r + 1}_h": sh.h for r, sh in enumerate(sm.shapes)})
                  for b, sm in zip(run.blocks, bm.blocks)]
        nodes = model.node_xyz / (case.length_scale() * float(run.c_ref))        # global, root chords
        shapes = [model.mode_shapes[r, :, :3] for r in range(model.n_modes)]
    else:
        from ..aeroelastic.coupling import spline_modes

        surface, grid, c_r = run.surface, run.grid, run.c_ref
        x0 = s.x0 if s.x0 is not None else float(surface.planform.x_le[0])
        sm = spline_modes(model, grid, c_r, x0)
        Q = rotation(run.blocks[0].orientation)
        blocks = [VTKBlock(name="wing", grid=grid, orientation=Q,
                           surface={f"mode{r + 1}_h": sh.h for r, sh in enumerate(sm.shapes)})]
        xyz = np.column_stack([(model.node_xyz[:, 0] - x0) / c_r, model.node_xyz[:, 1] / c_r, model.node_xyz[:, 2] / c_r])
        nodes = blocks[0].to_global(xyz)
        shapes = [model.mode_shapes[r, :, :3] @ Q for r in range(model.n_modes)]
    path = write_vtm(blocks, path, volume=False)
    # the structural nodes as a point cloud beside the surfaces, in the same frame
    cloud = meshio.Mesh(nodes, [("vertex", np.arange(len(nodes))[:, None])],
                        point_data={f"mode{r + 1}": v for r, v in enumerate(shapes)})
    folder = path.with_suffix("")
    _write_mesh(cloud, folder / "structure_nodes.vtu")
    root = ET.parse(path).getroot()
    mb = root.find("vtkMultiBlockDataSet")
    eb = ET.SubElement(mb, "Block", index=str(len(mb)), name="structure")
    ET.SubElement(eb, "DataSet", index="0", name="nodes", file=f"{folder.name}/structure_nodes.vtu")
    ET.indent(root)
    path.write_text('<?xml version="1.0"?>\n' + ET.tostring(root, encoding="unicode") + "\n")
    return path
