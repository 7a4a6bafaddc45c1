"""The 3-D Euler tail's wall (validation/euler/tail3d.py; pure Python, OpenFOAM not needed).

The STL bodies are built from the TSD's own geometry objects (examples/tail/steady_M090.yaml,
loaded and prepared as a run would). Checked against numbers derived here from the seed's data
(examples/tail/README.md), not from the writer:
- each body is a closed, consistently oriented 2-manifold (every directed edge once, its reverse
  once; no degenerate triangle) with positive volume;
- its extreme points are the planform's corners: spans from the full-span aspect-ratio form
  s = A c_r (1 + taper) / 4 (0.726 and 1.0257), leading edges from the sweep, the fin's root
  leading edge at x = -0.33, z = 0.35 and its root chord 1.2; these are exact vertices of the
  triangulation, so the tolerance is the STL's print precision (1e-9 c_r) plus round-off;
- the volume equals the integral of the biconvex section areas (2/3) tau c^2 over the span plus the
  slabs' within 0.3 %: the triangulation is piecewise linear on 64 cosine-spaced chord and 24 per
  chord span intervals, whose error (second order; measured 0.02 % and 0.04 %) is far below what a
  wrong thickness law (root 5.65 % against tip 4 %: 15 % of the volume) or a missing slab (26 %)
  would give;
- cut at the seed's stations like the Euler wall, the bodies give the section height of the TSD
  surface at that station (upper and lower side in the block frame, the fin's upper side y < 0),
  within 2e-4 c_r (the chord-wise linear interpolation error of the cosine-spaced rings at a 4 %
  section is below 1e-4).
"""

import sys
from pathlib import Path

import numpy as np
from scipy.integrate import trapezoid
import pytest

ROOT = Path(__file__).resolve().parents[2]
sys.path.insert(0, str(ROOT / "validation" / "euler"))

import tail3d  # noqa: E402

TOL = 1e-8
T_PLATE = tail3d.BodySpec().plate_thickness


@pytest.fixture(scope="module")
def tail():
    _, _, blocks = tail3d.load_tail(tail3d.CASES["M090"])
    bodies = {b.name: b for b in tail3d.tail_bodies(blocks)}
    return blocks, bodies


def _biconvex_area(tau, c):
    return 2.0 / 3.0 * tau * c ** 2


def test_bodies_closed_and_oriented(tail):
    _, bodies = tail
    assert set(bodies) == {"horizontal", "vertical"}
    for b in bodies.values():
        chk = b.edge_check()
        assert chk["unmatched_edges"] == 0 and chk["duplicate_directed_edges"] == 0, (b.name, chk)
        assert chk["degenerate"] == 0, (b.name, chk)
        assert b.volume() > 0.0


def test_horizontal_body_where_the_seed_puts_it(tail):
    _, bodies = tail
    V = bodies["horizontal"].vertices
    s = 2.42 * 1.0 * (1.0 + 0.20) / 4.0                     # 0.726
    y_tip = 0.2 + s
    assert abs(V[:, 1].max() - y_tip) < TOL and abs(V[:, 1].min() + y_tip) < TOL
    tip = V[np.abs(np.abs(V[:, 1]) - y_tip) < 1e-9]
    x_le_tip = s * np.tan(np.radians(45.0))
    assert abs(tip[:, 0].min() - x_le_tip) < TOL
    assert abs(tip[:, 0].max() - (x_le_tip + 0.2)) < TOL       # tip chord = taper x root chord
    assert abs(V[:, 0].min()) < TOL and abs(V[:, 0].max() - 1.0) < TOL
    # root thickness 5.65 % of c_r = 1 at mid-chord; mirror image left / right
    assert abs(V[:, 2].max() - 0.0565 / 2) < 1e-6
    mirrored = np.round(V * [1, -1, 1], 9)
    assert set(map(tuple, mirrored)) == set(map(tuple, np.round(V, 9)))
    # the fuselage slab between the tails: thickness T_PLATE
    mid = V[np.abs(V[:, 1]) < 0.1]
    assert abs(mid[:, 2].max() - T_PLATE / 2) < 1e-9


def test_vertical_body_where_the_seed_puts_it(tail):
    _, bodies = tail
    V = bodies["vertical"].vertices
    s = 2.63 * 1.2 * (1.0 + 0.30) / 4.0                     # 1.0257
    z_root, z_tip = 0.15 + 0.2, 0.15 + 0.2 + s
    assert abs(V[:, 2].max() - z_tip) < TOL
    assert abs(V[:, 2].min() - 0.0) < TOL                    # vertical slab down to the horizontal plate
    root = V[np.abs(V[:, 2] - z_root) < 1e-9]
    assert abs(root[:, 0].min() + 0.33) < TOL and abs(root[:, 0].max() - (-0.33 + 1.2)) < TOL
    assert abs(np.abs(root[:, 1]).max() - 0.05 * 1.2 / 2) < 1e-6     # fin root 5 %: its plane is y = 0
    tip = V[np.abs(V[:, 2] - z_tip) < 1e-9]
    x_le_tip = -0.33 + s * np.tan(np.radians(43.0))
    assert abs(tip[:, 0].min() - x_le_tip) < TOL
    assert abs(tip[:, 0].max() - (x_le_tip + 0.36)) < TOL
    assert abs(np.abs(tip[:, 1]).max() - 0.04 * 0.36 / 2) < 1e-6


def test_volumes_match_the_section_laws(tail):
    _, bodies = tail
    y = np.linspace(0.0, 1.0, 20001)

    def panel(s, cr, lam, tau_r, tau_t):
        c = cr * (1.0 - (1.0 - lam) * y)
        return trapezoid(_biconvex_area(tau_r + (tau_t - tau_r) * y, c), y) * s

    def slab(c, tau, width):                         # min(t/2, biconvex half thickness) over the chord
        x = np.linspace(0.0, 1.0, 200001)
        return 2.0 * trapezoid(np.minimum(T_PLATE / 2, 2 * tau * c * x * (1 - x)), x) * c * width

    horizontal = 2 * panel(0.726, 1.0, 0.2, 0.0565, 0.04) + slab(1.0, 0.0565, 0.4)
    vertical = panel(1.0257, 1.2, 0.3, 0.05, 0.04) + slab(1.2, 0.05, 0.35)
    for name, exact in (("horizontal", horizontal), ("vertical", vertical)):
        v = bodies[name].volume()
        assert abs(v / exact - 1.0) < 3e-3, (name, v, exact)


def test_station_cuts_give_the_tsd_section(tail, tmp_path):
    """The STL triangles as a 'wall' (cp := z or y of the triangle centroid, i.e. a known field):
    the station cut must find the TSD surface's height at its x/c, on the right side."""
    blocks, bodies = tail
    p = tmp_path / "wall.stl"
    tail3d.write_stl(list(bodies.values()), p)
    tri = tail3d.read_stl(p)
    assert len(tri) == sum(len(b.triangles) for b in bodies.values())
    w = tail3d.WallCp3D(list(tri), np.zeros(len(tri)))
    cuts = tail3d.station_cuts(w, blocks)
    surfs = {g.name: g for gs in blocks.values() for g in gs}
    assert {(c["surface"], c["eta"], c["side"]) for c in cuts} == {
        (n, e, sd) for n, es in tail3d.STATIONS.items() for e in es for sd in ("upper", "lower")}
    for c in cuts:
        g = surfs[c["surface"]]
        ps = g.placed
        inner = (c["x_c"] > 0.02) & (c["x_c"] < 0.98)
        assert inner.sum() >= 40, (c["surface"], c["eta"], c["side"])
        zu, zl = ps.surface.surface_z(c["x_c"][inner], np.full(inner.sum(), c["eta"] * ps.span))
        want = zu if c["side"] == "upper" else zl
        xyz = c["xyz"][inner]
        zb = xyz[:, 2] if g.orientation == "horizontal" else -xyz[:, 1]      # block z_b
        np.testing.assert_allclose(zb, want, atol=2e-4)


@pytest.mark.slow
@pytest.mark.skipif(__import__("shutil").which("snappyHexMesh") is None, reason="OpenFOAM not installed")
@pytest.mark.parametrize("mesh, cells", [("coarse", (50_000, 200_000)), ("coarse_half", (25_000, 100_000))])
def test_coarse_mesh_snaps_to_the_tsd_surface(tail, tmp_path, mesh, cells):
    """Slow (about a minute): the coarse snappyHexMesh mesh has the patches wall and farfield and
    its wall, cut at the stations, lies on the TSD surface within 5e-4 c_r (measured 1.5e-4; a
    castellated, unsnapped wall would sit up to half a wall cell, 0.016 c_r, off it). The half
    model (y >= 0, measured 43 % of the cells, 8e-5 c_r off) adds the patch symmetry; its y < 0
    stations are the mirror images of the y > 0 ones."""
    import foam

    blocks, bodies = tail
    d = tmp_path / "case"
    d.mkdir()
    half = tail3d.MESHES[mesh].half
    foam.write_case(d, foam.FlowSpec(0.9), tail3d.RUNS[mesh], two_d=False, symmetry=half)
    st = tail3d.build_mesh(d, mesh, list(bodies.values()), log=lambda s: None)
    assert set(foam.read_boundary(d)) >= {"wall", "farfield"} | ({"symmetry"} if half else set())
    assert cells[0] < st["Cells"] < cells[1]
    polys, _ = tail3d.wall_faces(d)
    if half:
        assert min(p[:, 1].min() for p in polys) >= 0.0
    cuts = tail3d.station_cuts(tail3d.WallCp3D(polys, np.zeros(len(polys))), blocks, half=half)
    surfs = {g.name: g for gs in blocks.values() for g in gs}
    for c in cuts:
        g = surfs[c["surface"]]
        inner = (c["x_c"] > 0.02) & (c["x_c"] < 0.98)
        assert inner.sum() >= 10
        zu, zl = g.placed.surface.surface_z(c["x_c"][inner], np.full(inner.sum(), c["eta"] * g.placed.span))
        xyz = c["xyz"][inner]
        zb = xyz[:, 2] if g.orientation == "horizontal" else -xyz[:, 1]
        np.testing.assert_allclose(zb, zu if c["side"] == "upper" else zl, atol=5e-4)
