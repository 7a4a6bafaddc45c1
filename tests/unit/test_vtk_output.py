"""ParaView output (`aerotsd run --vtk`, :mod:`aerotsd.io.vtk`): the files read back hold the
fields of results.h5 at the right places in the global frame; ParaView itself opens them."""

import json
import shutil
import subprocess
import textwrap
from pathlib import Path

import numpy as np
import pytest

from aerotsd.cli import main
from aerotsd.grid.sheared import WING
from aerotsd.io.results import read_results
from aerotsd.io.vtk import VTKBlock, perturbation_velocity, read_vtm, write_vtm
from aerotsd.multiblock.block import rotation

meshio = pytest.importorskip("meshio")

PITCH = (Path(__file__).resolve().parents[1] / "data" / "coarse_pitch.yaml").read_text()


@pytest.fixture(scope="module")
def pitch_run(tmp_path_factory):
    d = tmp_path_factory.mktemp("vtk")
    (d / "pitch.yaml").write_text(textwrap.dedent(PITCH))
    assert main(["run", str(d / "pitch.yaml"), "-o", str(d / "out"), "-q", "--vtk"]) == 0
    return d / "out"


def _grid():
    from aerotsd.io.case import load_case
    from aerotsd.run import prepare

    import tempfile

    with tempfile.TemporaryDirectory() as tmp:
        p = Path(tmp) / "c.yaml"
        p.write_text(textwrap.dedent(PITCH))
        case, base = load_case(p)
    return prepare(case, base).grid


def test_run_vtk_reads_back_the_results(pitch_run):
    """Surface cells = the WING columns, their Cp = results.h5's (steady and first harmonic, same
    order); volume phi = results.h5's phi node by node; the surface lies in z = 0 between the
    leading and trailing edges of the planform (AGARD 445.6: tip trailing edge at 2.108 c_r)."""
    r = read_results(pitch_run / "results.h5")
    mb = read_vtm(pitch_run / "solution.vtm")
    assert list(mb) == ["wing"] and set(mb["wing"]) == {"surface", "volume"}
    surf, vol = mb["wing"]["surface"], mb["wing"]["volume"]
    on = r["grid/surf"] == WING
    assert surf.cells_dict["quad"].shape[0] == on.sum()
    for name, key in (("cp_upper", "steady/cp_up"), ("cp_lower", "steady/cp_lo"),
                      ("cp_upper_h1_re", "forced/harmonics/cp_up_re"), ("cp_lower_h1_im", "forced/harmonics/cp_lo_im")):
        np.testing.assert_array_equal(surf.cell_data[name][0], r[key][on], err_msg=name)
    np.testing.assert_allclose(surf.cell_data["delta_cp"][0], (r["steady/cp_lo"] - r["steady/cp_up"])[on], rtol=0, atol=1e-15)
    np.testing.assert_array_equal(vol.point_data["phi"], r["solution/phi"].ravel())
    assert np.all(surf.points[:, 2] == 0.0)
    assert surf.points[:, 0].min() == 0.0 and surf.points[:, 0].max() == pytest.approx(2.108, abs=0.01)
    assert surf.points[:, 1].max() == pytest.approx(0.762 / 0.559, abs=0.01)      # semispan / root chord
    x = r["grid/x_nodes"]
    assert vol.points[:, 0].min() == x.min() and vol.points[:, 0].max() == x.max()
    assert vol.point_data["velocity"].shape == (vol.points.shape[0], 3)


def test_forced_run_writes_a_cycle_as_pvd(pitch_run):
    """cp_cycle.pvd: 16 frames over one period; frame 0 = steady + Re(Cp_1 q_1) (t = 0)."""
    import xml.etree.ElementTree as ET

    root = ET.parse(pitch_run / "cp_cycle.pvd").getroot()
    sets = root.findall("Collection/DataSet")
    t = [float(s.get("timestep")) for s in sets]
    assert len(t) == 16 and t[0] == 0.0 and np.all(np.diff(t) > 0)
    assert t[-1] == pytest.approx(2 * np.pi / 0.4 * 15 / 16)
    r = read_results(pitch_run / "results.h5")
    on = r["grid/surf"] == WING
    q1 = complex(r["forced/harmonics/q1_re"], r["forced/harmonics/q1_im"])
    h = r["forced/harmonics/cp_up_re"] + 1j * r["forced/harmonics/cp_up_im"]
    f0 = read_vtm(pitch_run / sets[0].get("file"))["wing"]["surface"]
    np.testing.assert_allclose(f0.cell_data["cp_upper"][0], (r["steady/cp_up"] + np.real(h * q1))[on], rtol=0, atol=1e-14)


def test_perturbation_velocity_of_linear_fields():
    """phi = a y + c z: v = a, w = c exactly (np.gradient is exact for linear data) and u = 0;
    phi = x (physical): u = 1, v = 0 exactly on the chord, where x is linear in xi, and to the
    second-order difference error of the stretched xi spacing off it (observed < 1e-2)."""
    g = _grid()
    Y = np.broadcast_to(g.y[None, :, None], g.shape)
    Z = np.broadcast_to(g.z[None, None, :], g.shape)
    V = perturbation_velocity(g, 0.3 * Y - 0.7 * Z)
    np.testing.assert_allclose(V[..., 1], 0.3, atol=1e-12)
    np.testing.assert_allclose(V[..., 2], -0.7, atol=1e-12)
    np.testing.assert_allclose(V[..., 0], 0.0, atol=1e-12)
    X = np.broadcast_to(g.x_nodes()[:, :, None], g.shape)
    U = perturbation_velocity(g, X)
    chord = slice(g.i_le + 1, g.i_te)           # interior of the chord: both neighbours on it
    np.testing.assert_allclose(U[chord, : g.j_tip - 1, :, 0], 1.0, atol=1e-12)
    assert np.max(np.abs(U[..., 0] - 1.0)) < 1e-2 and np.max(np.abs(U[..., 2])) < 1e-12


def _two_blocks(grid, phi):
    cp = np.arange(grid.ni * grid.nj, dtype=float).reshape(grid.ni, grid.nj)
    return [VTKBlock("htail", grid, rotation("horizontal"), np.array([3.0, 0.0, 0.5]), phi, {"cp_upper": cp}),
            VTKBlock("vtail", grid, rotation("vertical"), np.array([2.0, 0.0, 0.0]), phi, {"cp_upper": -cp})]


def test_blocks_are_placed_in_the_global_frame(tmp_path):
    """A horizontal and a vertical block in one .vtm: the vertical block's span runs along +z
    (y_b = z), its surface lies in the plane y = 0, and both are shifted by their origins."""
    g = _grid()
    phi = np.random.default_rng(1).standard_normal(g.shape)
    path = write_vtm(_two_blocks(g, phi), tmp_path / "tail.vtm")
    mb = read_vtm(path)
    assert list(mb) == ["htail", "vtail"]
    h, v = mb["htail"]["surface"], mb["vtail"]["surface"]
    np.testing.assert_allclose(h.points[:, 2], 0.5)
    np.testing.assert_allclose(v.points[:, 1], 0.0, atol=1e-15)
    np.testing.assert_allclose(v.points[:, 2], h.points[:, 1])             # span along z
    np.testing.assert_allclose(v.points[:, 0] + 1.0, h.points[:, 0])       # origins 2 and 3
    vh, vv = mb["htail"]["volume"].point_data["velocity"], mb["vtail"]["volume"].point_data["velocity"]
    np.testing.assert_allclose(vv[:, 0], vh[:, 0])
    np.testing.assert_allclose(vv[:, 2], vh[:, 1])      # block v_b along global z
    np.testing.assert_allclose(vv[:, 1], -vh[:, 2])     # block w_b along global -y


def test_bad_blocks_are_named(tmp_path):
    g = _grid()
    with pytest.raises(ValueError, match="block 'b': phi has shape"):
        write_vtm([VTKBlock("b", g, phi=np.zeros((2, 2, 2)))], tmp_path / "x.vtm")
    with pytest.raises(ValueError, match="distinct"):
        write_vtm([VTKBlock("b", g), VTKBlock("b", g)], tmp_path / "x.vtm")


PV_SCRIPT = r"""
import json, sys
from paraview.simple import XMLMultiBlockDataReader
from paraview import servermanager as sm
for path in sys.argv[1:]:
  r = XMLMultiBlockDataReader(FileName=[path])
  r.UpdatePipeline()
  data = sm.Fetch(r)
  out = {}
  for i in range(data.GetNumberOfBlocks()):
    blk = data.GetBlock(i)
    name = data.GetMetaData(i).Get(data.NAME())
    for j in range(blk.GetNumberOfBlocks()):
        ds = blk.GetBlock(j)
        cd, pd = ds.GetCellData(), ds.GetPointData()
        arrs = {a.GetName(): list(a.GetRange(-1 if a.GetNumberOfComponents() > 1 else 0))
                for a in [cd.GetArray(k) for k in range(cd.GetNumberOfArrays())] + [pd.GetArray(k) for k in range(pd.GetNumberOfArrays())]}
        out[name + "/" + blk.GetMetaData(j).Get(data.NAME())] = dict(cells=ds.GetNumberOfCells(), arrays=arrs,
                                                                    bounds=list(ds.GetBounds()))
  print("JSON" + json.dumps(out))
"""


def _pvpython(tmp_path, *paths):
    """ParaView's listing of each .vtm: {block/piece: {cells, arrays: {name: [min, max]}, bounds}}."""
    (tmp_path / "list.py").write_text(PV_SCRIPT)
    proc = subprocess.run(["pvpython", "--force-offscreen-rendering", str(tmp_path / "list.py"), *map(str, paths)],
                          capture_output=True, text=True, timeout=300)
    lines = [ln for ln in proc.stdout.splitlines() if ln.startswith("JSON")]
    assert len(lines) == len(paths), proc.stdout + proc.stderr
    return [json.loads(ln[4:]) for ln in lines]


@pytest.mark.skipif(shutil.which("pvpython") is None, reason="ParaView (pvpython) not installed")
def test_paraview_opens_the_collection(tmp_path, pitch_run):
    """ParaView's own reader lists every block and field of a two-block (horizontal and vertical
    tail) collection, with the cell counts and value ranges that were written."""
    g = _grid()
    phi = np.random.default_rng(2).standard_normal(g.shape)
    path = write_vtm(_two_blocks(g, phi), tmp_path / "tail.vtm")
    got, run = _pvpython(tmp_path, path, pitch_run / "solution.vtm")
    assert sorted(got) == ["htail/surface", "htail/volume", "vtail/surface", "vtail/volume"]
    n_wing = int((g.surf == WING).sum())
    cp = np.arange(g.ni * g.nj, dtype=float).reshape(g.ni, g.nj)[g.surf == WING]
    assert got["htail/surface"]["cells"] == n_wing and got["htail/surface"]["arrays"]["cp_upper"] == [cp.min(), cp.max()]
    assert got["vtail/surface"]["arrays"]["cp_upper"] == [-cp.max(), -cp.min()]
    assert got["htail/volume"]["cells"] == (g.ni - 1) * (g.nj - 1) * (g.nk - 1)
    assert got["vtail/volume"]["arrays"]["phi"] == [phi.min(), phi.max()]
    assert set(got["htail/volume"]["arrays"]) == {"phi", "velocity"}
    # and the run's own collection
    assert {"cp_upper", "cp_lower", "delta_cp", "cp_upper_h1_re", "cp_upper_h1_im"} <= set(run["wing/surface"]["arrays"])


def test_flutter_modes_vtk(tmp_path):
    """modes.vtm of the tiny flutter case (CUPyDO modes): one surface array per mode, the
    structural nodes with their shapes; the splined deflection stays within the nodes' range
    (the spline interpolates inside the planform; 10 % allowance for its overshoot)."""
    from aerotsd.io.flutter_case import load_flutter_case
    from aerotsd.io.vtk import write_modes_vtk
    from aerotsd.structure.agard445 import cupydo_modes

    (tmp_path / "f.yaml").write_text(textwrap.dedent("""
        name: tiny
        geometry: {planform: agard445, section: NACA 65A004}
        grid: {n_chord: 10, n_span: 5, dz0: 0.06, x_upstream: 4, x_downstream: 5, z_far: 4, y_outboard: 1.0}
        flutter: {points: experiment, experiment: 'data:agard445/flutter_experiment.csv', mach: [0.96]}
        """))
    case, base = load_flutter_case(tmp_path / "f.yaml")
    mb = read_vtm(write_modes_vtk(case, base, tmp_path / "modes.vtm"))
    model = cupydo_modes().to_si()
    assert list(mb) == ["wing", "structure"]
    surf, nodes = mb["wing"]["surface"], mb["structure"]["nodes"]
    assert sorted(surf.cell_data) == [f"mode{r}_h" for r in range(1, model.n_modes + 1)]
    assert nodes.points.shape[0] == model.n_nodes
    c_r = 0.559
    for r in range(model.n_modes):
        w = model.mode_shapes[r, :, 2] / c_r
        h = surf.cell_data[f"mode{r + 1}_h"][0]
        np.testing.assert_array_equal(nodes.point_data[f"mode{r + 1}"][:, 2], model.mode_shapes[r, :, 2])
        assert np.abs(h).max() <= 1.1 * np.abs(w).max() and np.abs(h).max() >= 0.5 * np.abs(w).max()


# The coarse two-block tail (tests/data/coarse_tail.yaml), 60 pseudo-time iterations (not converged:
# these tests check placement and fields, not the flow).
TAIL = (Path(__file__).resolve().parents[1] / "data" / "coarse_tail.yaml").read_text() + """\
run: {steady: {max_iter: 60}}
output: {plots: false}
"""


@pytest.fixture(scope="module")
def tail_run(tmp_path_factory):
    d = tmp_path_factory.mktemp("vtk_tail")
    (d / "tail.yaml").write_text(textwrap.dedent(TAIL))
    assert main(["run", str(d / "tail.yaml"), "-o", str(d / "out"), "-q", "--vtk"]) == 0
    return d / "out"


def _tail_extents():
    """Semispans (root chords) of one horizontal tail and of the fin, from their planforms."""
    from aerotsd.geometry import Planform

    return (Planform.from_aspect_ratio(2.42, 0.2, 45.0, root_chord=1.0).semispan,
            Planform.from_aspect_ratio(2.63, 0.3, 43.0, root_chord=1.2).semispan)


def test_tail_vtk_places_both_blocks_in_the_global_frame(tail_run):
    """Each block's surface holds its WING cells with results.h5's Cp, its volume results.h5's phi.
    Horizontal block (its ymin face far field: the surface starts at span node j0 > 0): the
    surface lies in z = 0 and spans y = +-(0.2 + s_ht), the tip leading and trailing edges at
    x = s_ht tan 45 and that + 0.2 (s_ht = 0.726 of aspect ratio 2.42, taper 0.2).
    Vertical block (origin z = 0.15, span along global z): the surface lies in y = 0 and runs from
    z = 0.15 to 0.15 + 0.2 (fuselage strip) + s_fin, the fin tip's leading edge at x = -0.33 +
    s_fin tan 43. Tolerance 1e-12: corners are computed from the same mapping in float64."""
    s_ht, s_fin = _tail_extents()
    r = read_results(tail_run / "results.h5")
    mb = read_vtm(tail_run / "solution.vtm")
    assert list(mb) == ["horizontal", "vertical"]
    for b in mb:
        assert set(mb[b]) == {"surface", "volume"}
        surf, on = mb[b]["surface"], r[f"blocks/{b}/grid/surf"] == WING
        assert surf.cells_dict["quad"].shape[0] == on.sum()
        np.testing.assert_array_equal(surf.cell_data["cp_upper"][0], r[f"blocks/{b}/steady/cp_up"][on])
        np.testing.assert_array_equal(surf.cell_data["cp_lower"][0], r[f"blocks/{b}/steady/cp_lo"][on])
        np.testing.assert_array_equal(mb[b]["volume"].point_data["phi"], r[f"blocks/{b}/solution/phi"].ravel())
    h = mb["horizontal"]["surface"].points
    assert np.all(h[:, 2] == 0.0)
    np.testing.assert_allclose([h[:, 1].min(), h[:, 1].max()], [-(0.2 + s_ht), 0.2 + s_ht], rtol=0, atol=1e-12)
    tip = h[np.abs(h[:, 1]) > 0.2 + s_ht - 1e-12]
    np.testing.assert_allclose([tip[:, 0].min(), tip[:, 0].max()], [s_ht, s_ht + 0.2], rtol=0, atol=1e-12)
    v = mb["vertical"]["surface"].points
    assert np.all(np.abs(v[:, 1]) < 1e-12)
    np.testing.assert_allclose([v[:, 2].min(), v[:, 2].max()], [0.15, 0.35 + s_fin], rtol=0, atol=1e-12)
    top = v[v[:, 2] > 0.35 + s_fin - 1e-12]
    np.testing.assert_allclose(top[:, 0].min(), -0.33 + s_fin * np.tan(np.radians(43.0)), rtol=0, atol=1e-12)


@pytest.mark.skipif(shutil.which("pvpython") is None, reason="ParaView (pvpython) not installed")
def test_paraview_opens_the_tail_collection(tmp_path, tail_run):
    """ParaView's own reader opens the two-block tail's solution.vtm and lists both blocks (surface
    and volume each) and every field, with the cell counts written; in its bounds the vertical
    block's surface is flat in y (extent below 1e-12) and spans the fin's height in z (0.2 + s_fin
    above the interface plane z = 0.15), the horizontal one flat in z and spanning +-(0.2 + s_ht)."""
    s_ht, s_fin = _tail_extents()
    (got,) = _pvpython(tmp_path, tail_run / "solution.vtm")
    assert sorted(got) == ["horizontal/surface", "horizontal/volume", "vertical/surface", "vertical/volume"]
    r = read_results(tail_run / "results.h5")
    for b in ("horizontal", "vertical"):
        assert set(got[f"{b}/surface"]["arrays"]) == {"cp_upper", "cp_lower", "delta_cp"}
        assert set(got[f"{b}/volume"]["arrays"]) == {"phi", "velocity"}
        assert got[f"{b}/surface"]["cells"] == int((r[f"blocks/{b}/grid/surf"] == WING).sum())
        ni, nj, nk = r[f"blocks/{b}/solution/phi"].shape
        assert got[f"{b}/volume"]["cells"] == (ni - 1) * (nj - 1) * (nk - 1)
        phi = r[f"blocks/{b}/solution/phi"]
        assert got[f"{b}/volume"]["arrays"]["phi"] == [phi.min(), phi.max()]
    x0, x1, y0, y1, z0, z1 = got["vertical/surface"]["bounds"]
    assert y1 - y0 < 1e-12 and abs(z0 - 0.15) < 1e-12 and abs(z1 - (0.35 + s_fin)) < 1e-12
    x0, x1, y0, y1, z0, z1 = got["horizontal/surface"]["bounds"]
    assert z1 - z0 < 1e-12 and abs(y0 + 0.2 + s_ht) < 1e-12 and abs(y1 - 0.2 - s_ht) < 1e-12


def test_tail_forced_run_writes_every_block_harmonics_and_cycle(tmp_path):
    """The coarse tail with its horizontal tails pitching (one cycle of 8 steps: coarse, for the
    files only): solution.vtm holds each block's first-harmonic Cp (results.h5's
    forced/harmonics/<block>/cp_*), and cp_cycle.pvd 16 frames of both blocks, frame 0 = steady +
    Re(Cp_1 q_1) (t = 0) per block, to round-off (1e-14 of Cp values of order 0.1-1)."""
    import xml.etree.ElementTree as ET

    text = TAIL.replace("run: {steady: {max_iter: 60}}", textwrap.dedent("""\
        run:
          kind: forced
          steady: {max_iter: 60}
          motion: {kind: pitch, surfaces: [ht_left, ht_right], amplitude_deg: 0.5, reduced_frequency: 0.2}
          steps_per_cycle: 8
          cycles: 1
          max_inner: 3"""))
    (tmp_path / "pitch.yaml").write_text(textwrap.dedent(text))
    out = tmp_path / "out"
    assert main(["run", str(tmp_path / "pitch.yaml"), "-o", str(out), "-q", "--vtk"]) == 0
    r = read_results(out / "results.h5")
    mb = read_vtm(out / "solution.vtm")
    sets = ET.parse(out / "cp_cycle.pvd").getroot().findall("Collection/DataSet")
    assert len(sets) == 16
    f0 = read_vtm(out / sets[0].get("file"))
    assert list(f0) == ["horizontal", "vertical"]
    q1 = complex(r["forced/harmonics/q1_re"], r["forced/harmonics/q1_im"])
    for b in ("horizontal", "vertical"):
        on = r[f"blocks/{b}/grid/surf"] == WING
        hg = f"forced/harmonics/{b}/"
        surf = mb[b]["surface"]
        np.testing.assert_array_equal(surf.cell_data["cp_upper_h1_re"][0], r[hg + "cp_up_re"][on])
        np.testing.assert_array_equal(surf.cell_data["cp_lower_h1_im"][0], r[hg + "cp_lo_im"][on])
        h = r[hg + "cp_up_re"] + 1j * r[hg + "cp_up_im"]
        np.testing.assert_allclose(f0[b]["surface"].cell_data["cp_upper"][0],
                                   (r[f"blocks/{b}/steady/cp_up"] + np.real(h * q1))[on], rtol=0, atol=1e-14)
    assert np.abs(mb["horizontal"]["surface"].cell_data["delta_cp_h1_re"][0]).max() > 0.1   # the pitching tails


def _tail_flutter_helpers():
    """_coarse_cases and _rigid_tail_modes of tests/regression/test_example_tail_flutter.py: the
    tail's flutter case on a coarse grid with two rigid modes (no MYSTRAN needed)."""
    import importlib.util

    f = Path(__file__).resolve().parents[1] / "regression" / "test_example_tail_flutter.py"
    spec = importlib.util.spec_from_file_location("tail_flutter_helpers", f)
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    return mod._coarse_cases, mod._rigid_tail_modes


def test_tail_flutter_modes_vtk_splines_onto_every_block(tmp_path):
    """modes.vtm of both models of the tail's flutter case (coarse grid; mode 1 the left horizontal
    tail rotating on its pivot about the global y axis, mode 2 the rudder on its hinge). Combined
    model: blocks horizontal, vertical and the structural nodes. Mode 1 on the horizontal block is
    the rigid rotation itself, -(x - x_pivot) per radian in root chords, on every cell of the left
    tail (the plate spline reproduces linear fields: to 1e-9 of its 0.7 root-chord peak) and zero
    on the right one and on the fin; mode 2 (the rudder) moves fewer than half of the vertical
    block's cells and no cell of the horizontal block. Horizontal-tail-only model: the fin is not
    an aerodynamic surface, its block not in the file. The structural nodes: the model's, in root
    chords (global frame, 1e-12)."""
    from aerotsd.flutter.boundary import load_structure
    from aerotsd.io.flutter_case import load_flutter_case
    from aerotsd.io.vtk import write_modes_vtk

    coarse_cases, rigid_tail_modes = _tail_flutter_helpers()
    rigid_tail_modes(tmp_path / "modes.h5")
    top, base = load_flutter_case(coarse_cases(tmp_path, tmp_path / "modes.h5"))
    got = {name: read_vtm(write_modes_vtk(mc, base, tmp_path / name / "modes.vtm")) for name, mc in top.model_cases()}
    mb = got["combined"]
    assert list(mb) == ["horizontal", "vertical", "structure"]
    assert list(got["ht_only"]) == ["horizontal", "structure"]
    model = load_structure(top.structure, base).to_si()
    combined = top.model_cases()[0][1]
    L = combined.root_chord_m()                           # metres per root chord (1.6)
    nodes = mb["structure"]["nodes"]
    np.testing.assert_allclose(nodes.points, model.node_xyz / L, rtol=0, atol=1e-12)
    moved = np.abs(model.mode_shapes[0, :, 2]) > 0
    x_pivot = float(np.mean(model.node_xyz[moved, 0] + model.mode_shapes[0, moved, 2])) / L   # T3 = -(x - x_p)
    h = mb["horizontal"]["surface"]
    quads = h.cells_dict["quad"]
    centre = h.points[quads].mean(axis=1)                 # cell centres (global, root chords)
    left = centre[:, 1] < -0.2
    m1 = h.cell_data["mode1_h"][0]
    assert np.all(m1[~left] == 0.0) and np.abs(m1[left]).max() > 0.3
    # the cell value sits at the node (x_node, y_node): compare with the rigid rotation there
    from aerotsd.run import prepare

    hb = prepare(combined.steady_case(0.9), base).blocks[0]
    on = hb.grid.surf == WING
    x_node = hb.grid.x_nodes()[on]
    y_node = np.broadcast_to(hb.grid.y[None, :], on.shape)[on]
    sel = y_node < -0.2
    np.testing.assert_allclose(m1[sel], -(x_node[sel] - x_pivot), rtol=0, atol=1e-9)
    assert np.all(mb["vertical"]["surface"].cell_data["mode1_h"][0] == 0.0)
    assert np.all(h.cell_data["mode2_h"][0] == 0.0)
    v = mb["vertical"]["surface"]
    m2 = v.cell_data["mode2_h"][0]
    assert np.abs(m2).max() > 0.01 and np.count_nonzero(m2) < 0.5 * m2.size
