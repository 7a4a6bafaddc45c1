"""Issue 12, linear cross-check: the doublet lattice of a configuration case (the tail of
examples/tail/, both blocks), its boxes and the modes splined onto them by parts.

Rigid motions of single parts (test_aeroelastic_parts.rigid_modes) have exactly known splined
shapes (the plate spline reproduces a linear field): a horizontal tail rotating about its pivot,
the rudder about its hinge. The normal displacement h_n of a box is the rigid displacement along
the box's normal n; the left tail's boxes have n = -z (n = e_x x span direction), so this fixes the
sign convention between the block frame and the lattice. The tail is mirror symmetric about the
fin's plane, so the left and the right tail's pitch modes have equal self terms of the
generalised-force matrix and opposite couplings with the rudder: a sign slip on either side breaks
it.
"""

import sys
from pathlib import Path

import numpy as np
import pytest

sys.path.insert(0, str(Path(__file__).resolve().parent))
from test_aeroelastic_parts import TAIL, _hinge_axis, _pivot, coarse_tail, rigid_modes  # noqa: E402

from aerotsd.aeroelastic.parts import parts_from_assembly  # noqa: E402
from aerotsd.linear.configuration import configuration_lattice, modal_boxes_by_parts  # noqa: E402
from aerotsd.linear.dlm import aero_matrix  # noqa: E402
from aerotsd.run import prepare  # noqa: E402
from aerotsd.structure.assembly import build_assembly, load_structure  # noqa: E402
from aerotsd.structure.errors import ModalDataError  # noqa: E402


@pytest.fixture(scope="module")
def tail():
    spec, base = load_structure(TAIL / "structure" / "structure.yaml")
    asm = build_assembly(spec, base)
    res = prepare(coarse_tail())
    L = spec.length_scale
    lat, own = configuration_lattice(res.blocks, c_ref=res.c_ref, length_scale=L, n_span=8, n_chord=8)
    return res, asm, L, lat, own


def test_panels_tile_the_surfaces_with_matching_edges(tail):
    """One panel per straight surface segment, boxes matching along the shared edges (mismatch 0),
    the lattice's area the surfaces' (m^2, to round-off); normals +-z on the horizontal block, -y
    (its +z_b) on the vertical one."""
    res, asm, L, lat, own = tail
    names = [p.name for p in lat.panels]
    assert names == ["ht_left", "hfus", "ht_right", "vfus", "fin"]
    shared = lat.shared_edges(tol=1e-9)
    assert len(shared) == 3 and all(m < 1e-12 for *_, m in shared)
    area = sum(ps.surface.planform.area for bm in res.blocks for ps in bm.surfaces) * L * L
    assert lat.area.sum() == pytest.approx(area, rel=1e-12)
    hor = own.block == 0
    assert np.all(np.abs(lat.N[hor, 2]) == 1.0) and np.all(lat.N[~hor] == [0.0, -1.0, 0.0])
    assert np.all((own.xi > 0.0) & (own.xi < 1.0))


def test_pivot_rotation_on_the_lattice_is_exact_on_that_tail_alone(tail):
    res, asm, L, lat, own = tail
    p0 = _pivot(asm, "ht_left_pivot")
    e = np.array([0.0, 1.0, 0.0])
    b = modal_boxes_by_parts(rigid_modes(asm, [("ht_left", e, p0)]), res.blocks, lat, own, parts_from_assembly(asm),
                             c_ref=res.c_ref, length_scale=L)
    on = own.surface == "ht_left"
    exact = lambda X: np.sum(np.cross(e, X - p0) * lat.N, axis=1)        # rigid displacement along n (m)
    assert on.sum() >= 40
    assert np.allclose(b.h[on, 0], exact(lat.P)[on], atol=1e-9)
    assert np.allclose(b.hf[on, 0], exact(lat.F)[on], atol=1e-9)
    assert np.allclose(b.dhdx[on, 0], -lat.N[on, 2], atol=1e-7)          # nose up: dz/dx = -1 along z
    assert np.all(b.h[~on] == 0.0) and np.all(b.dhdx[~on] == 0.0) and np.all(b.hf[~on] == 0.0)


def test_rudder_rotation_on_the_lattice_is_exact_on_the_rudder_boxes_alone(tail):
    res, asm, L, lat, own = tail
    vb = res.blocks[1]
    fin = vb.surface("fin")
    e, p0, _ = _hinge_axis(vb, fin, res.c_ref)
    p0 = p0 * L * res.c_ref
    b = modal_boxes_by_parts(rigid_modes(asm, [("rudder", e, p0)]), res.blocks, lat, own, parts_from_assembly(asm),
                             c_ref=res.c_ref, length_scale=L)
    cs = fin.surface.control_surface("rudder")
    rud = (own.surface == "fin") & (own.xi > cs.hinge_fraction) & (own.ys >= cs.y_start) & (own.ys <= cs.y_end)
    assert rud.sum() >= 6
    exact = np.sum(np.cross(e, lat.P - p0) * lat.N, axis=1)
    assert np.allclose(b.h[rud, 0], exact[rud], atol=1e-9)
    assert np.all(b.h[~rud] == 0.0)


def test_generalised_forces_of_the_mirror_tails_are_mirror_images(tail):
    """Modes: left tail pitch, right tail pitch (both nose up about +y through their pivots), the
    rudder on its hinge. M = 0.7, k = 0.3 (b_ref = 0.8 m): A00 = A11 and A01 = A10 (mirror images),
    A02 = -A12 and A20 = -A21 (the rudder's motion is antisymmetric), to 1e-9 of the largest entry;
    the pitch self terms are not zero (the tails are in the air)."""
    res, asm, L, lat, own = tail
    vb = res.blocks[1]
    e, p0, _ = _hinge_axis(vb, vb.surface("fin"), res.c_ref)
    y = np.array([0.0, 1.0, 0.0])
    model = rigid_modes(asm, [("ht_left", y, _pivot(asm, "ht_left_pivot")),
                              ("ht_right", y, _pivot(asm, "ht_right_pivot")),
                              ("rudder", e, p0 * L * res.c_ref)])
    b = modal_boxes_by_parts(model, res.blocks, lat, own, parts_from_assembly(asm), c_ref=res.c_ref, length_scale=L)
    A = aero_matrix(lat, b, 0.7, 0.3, 0.8)
    s = np.abs(A).max()
    print(f"A00 {A[0, 0]:.4e}, A01 {A[0, 1]:.4e}, A02 {A[0, 2]:.4e}")
    assert abs(A[0, 0]) > 0.1 * s
    for a, c in ((A[0, 0], A[1, 1]), (A[0, 1], A[1, 0]), (A[0, 2], -A[1, 2]), (A[2, 0], -A[2, 1])):
        assert abs(a - c) < 1e-9 * s


def test_parts_that_do_not_fit_the_lattice_are_named(tail):
    res, asm, L, lat, own = tail
    model = rigid_modes(asm, [("ht_left", np.array([0.0, 1.0, 0.0]), _pivot(asm, "ht_left_pivot"))])
    parts = parts_from_assembly(asm)
    with pytest.raises(ModalDataError, match="exclude"):
        modal_boxes_by_parts(model, res.blocks, lat, own, parts, c_ref=res.c_ref, length_scale=L, exclude=("wing",))
    with pytest.raises(ModalDataError, match=r"parts\.\w+: \d+ node\(s\) of part .* more than 0.1 root chords"):
        modal_boxes_by_parts(model, res.blocks, lat, own, parts, c_ref=res.c_ref, length_scale=2.0 * L)
