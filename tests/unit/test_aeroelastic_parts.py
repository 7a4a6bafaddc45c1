"""Issue 12, coupling on several blocks: modes splined by parts onto the tail's surfaces, the
generalised forces summed over the blocks, and the coupled multiblock loop without air.

The tail of examples/tail/ (two blocks) on a coarse grid, with the node set of its structure
(examples/tail/structure/structure.yaml, built by aerotsd.structure.assembly) and mode shapes made
here as rigid motions of single parts, so the exact splined shape is known:

* the infinite plate spline reproduces a linear deflection exactly (its affine part), so a rigid
  rotation of a part splined on that part alone is exact on the part's cells, to the spline's
  round-off (condition number about 3e6 here: tolerance 1e-9), and exactly zero elsewhere (the
  other parts' nodes do not move);
* a horizontal tail rotating nose up about its pivot (axis y through half its root chord):
  slope -1, h = -(x - x_pivot) on that tail;
* the rudder rotating about its hinge line (75 % chord, sweep Lambda_h) trailing edge down: the
  normal deflection is the perpendicular distance to the hinge line, h = cos(Lambda_h) times the
  x-distance the case's control-surface shape uses (-(x - x_hinge(y))), and the slope is
  -cos(Lambda_h), on the rudder's cells alone.
"""

from pathlib import Path

import numpy as np
import pytest
import yaml

from aerotsd.aeroelastic.coupling import aeroelastic_response, configuration_forces
from aerotsd.aeroelastic.parts import StructuralPart, modal_conditions, parts_from_assembly, spline_modes_by_parts
from aerotsd.flutter.identify import matrix_pencil
from aerotsd.grid.sheared import WING
from aerotsd.io.case import Case
from aerotsd.multiblock.block import to_global
from aerotsd.multiblock.blockset import BlockConditions
from aerotsd.run import prepare, surface_shape
from aerotsd.structure import ModalModel
from aerotsd.structure.assembly import build_assembly, load_structure
from aerotsd.structure.errors import ModalDataError
from aerotsd.tsd.boundary import SurfaceCondition

ROOT = Path(__file__).resolve().parents[2]
TAIL = ROOT / "examples" / "tail"


def coarse_tail(vertical=True, n_chord=12, stretch=1.3):
    d = yaml.safe_load((TAIL / "steady_M090.yaml").read_text())
    if not vertical:
        d["blocks"], d["interfaces"] = d["blocks"][:1], []
    for b in d["blocks"]:
        b["grid"].update(n_chord=n_chord, stretch_x=stretch, stretch_y=stretch, stretch_z=stretch)
        for s in b["surfaces"]:
            s["n_span"] = max(2, s["n_span"] // 2)
    return Case.model_validate(d)


@pytest.fixture(scope="module")
def tail():
    spec, base = load_structure(TAIL / "structure" / "structure.yaml")
    asm = build_assembly(spec, base)
    return prepare(coarse_tail()), asm, spec.length_scale


def rigid_modes(asm, motions, freqs=None):
    """ModalModel on the assembly's nodes (and the hinge's auxiliary grids, in no part): mode r
    rotates the nodes of part motions[r][0] by one radian about the axis motions[r][1] (global unit
    vector) through the point motions[r][2] (m); every other node still."""
    aux = dict(asm.aux)
    ids = np.array(sorted(asm.nodes) + sorted(aux))
    xyz = np.array([asm.nodes[i] if i in asm.nodes else aux[i] for i in ids])
    pos = {int(i): k for k, i in enumerate(ids)}
    sh = np.zeros((len(motions), ids.size, 6))
    for r, (part, e, p0) in enumerate(motions):
        for nid in asm.part_nodes[part]:
            k = pos[nid]
            sh[r, k, :3] = np.cross(e, xyz[k] - p0)
            sh[r, k, 3:] = e
    f = np.asarray(freqs if freqs is not None else 10.0 * (1 + np.arange(len(motions))), float)
    return ModalModel(frequencies_hz=f, generalized_masses=np.ones(len(motions)), mode_shapes=sh, node_ids=ids,
                      node_xyz=xyz)


def _pivot(asm, name):
    j = next(j for j in asm.joints if j["name"] == name)
    return np.asarray(asm.nodes[j["actuator"][1]])


def _hinge_axis(bm, ps, c_ref):
    """Unit vector along the rudder's hinge line (root to tip) in the global frame, from the case's
    planform and control surface, and cos of the hinge sweep."""
    cs = ps.surface.control_surface("rudder")
    pf = ps.surface.planform
    ys = np.array([cs.y_start, cs.y_end])
    xh = pf.x_le_at(ys) + cs.hinge_fraction * pf.chord_at(ys)
    tan = (xh[1] - xh[0]) / (ys[1] - ys[0])
    cos = 1.0 / np.hypot(1.0, tan)
    e_b = np.array([tan * cos, ps.side * cos, 0.0])
    p_b = np.array([ps.x_root + xh[0] - pf.x_le[0], ps.y_root + ps.side * ys[0], 0.0]) / c_ref
    return to_global(bm.orientation, e_b), to_global(bm.orientation, p_b) + bm.origin, cos


def _on(bm, name):
    g = bm.grid
    m = np.zeros((g.ni, g.nj), bool)
    m[:, bm.columns[name]] = True
    return m & (g.surf == WING)


def test_pivot_rotation_of_one_tail_gives_the_pitch_slope_on_that_tail_alone(tail):
    res, asm, L = tail
    p0 = _pivot(asm, "ht_left_pivot")
    model = rigid_modes(asm, [("ht_left", np.array([0.0, 1.0, 0.0]), p0)])     # nose up about +y
    bm = spline_modes_by_parts(model, res.blocks, parts_from_assembly(asm), c_ref=res.c_ref, length_scale=L)
    hb = res.blocks[0]
    on = _on(hb, "ht_left")
    s = bm.block("horizontal").shapes[0]
    x = hb.grid.x_nodes()
    xp = p0[0] / (L * res.c_ref)
    assert on.sum() > 20
    assert np.allclose(s.slope[on], -1.0, atol=1e-9)
    assert np.allclose(s.h[on], -(x - xp)[on], atol=1e-9)
    # nothing on the other surfaces of the block, nor on the vertical block (exactly zero)
    assert np.all(s.h[~on] == 0.0) and np.all(s.slope[~on] == 0.0)
    assert np.all(bm.block("horizontal").gaf[0][~on] == 0.0)
    v = bm.block("vertical")
    assert np.all(v.shapes[0].h == 0.0) and np.all(v.shapes[0].slope == 0.0) and np.all(v.gaf == 0.0)


def test_rudder_rotation_gives_the_hinge_slope_on_the_rudder_alone(tail):
    res, asm, L = tail
    vb = res.blocks[1]
    fin = vb.surface("fin")
    e, p0, cos = _hinge_axis(vb, fin, res.c_ref)
    model = rigid_modes(asm, [("rudder", e, p0 * L * res.c_ref)])
    bm = spline_modes_by_parts(model, res.blocks, parts_from_assembly(asm), c_ref=res.c_ref, length_scale=L)
    s = bm.block("vertical").shapes[0]
    ctrl = surface_shape(vb, fin, res.c_ref, "control", control="rudder")
    g = vb.grid
    xi = np.broadcast_to(g.xi[:, None], (g.ni, g.nj))
    ys = fin.local_y(np.broadcast_to(g.y[None, :], (g.ni, g.nj)) * res.c_ref)
    cs = fin.surface.control_surface("rudder")
    rudder = _on(vb, "fin") & (xi > cs.hinge_fraction) & (ys >= cs.y_start) & (ys <= cs.y_end)
    assert rudder.sum() > 6
    assert np.allclose(s.slope[rudder], -cos, atol=1e-9)
    assert np.allclose(s.h[rudder], cos * ctrl.h[rudder], atol=1e-9)
    assert np.all(s.h[~rudder] == 0.0) and np.all(s.slope[~rudder] == 0.0)
    # the owner map: the rudder's cells are the rudder part's, the rest of the fin the fin's
    names = [p.name for p in bm.parts]
    own = bm.owner["vertical"]
    assert np.all(own[rudder] == names.index("rudder"))
    assert np.all(own[_on(vb, "fin") & ~rudder] == names.index("fin"))
    h = bm.block("horizontal")
    assert np.all(h.shapes[0].h == 0.0) and np.all(h.gaf == 0.0)


def test_generalised_forces_are_summed_over_every_surface_of_every_block(tail, monkeypatch):
    """A uniform unit normal deflection of every part (a translation along each block's normal,
    which the spline reproduces exactly): Q = q_inf sum over blocks of sum dCp dA L^2 (the 2 x 2
    Gauss weights of a constant integrate b(y) exactly), for any pressure field; checked with
    random dCp on both blocks (round-off: 1e-10 relative)."""
    res, asm, L = tail
    ids = np.array(sorted(asm.nodes))
    xyz = np.array([asm.nodes[i] for i in ids])
    pos = {int(i): k for k, i in enumerate(ids)}
    sh = np.zeros((2, ids.size, 6))
    for p in asm.part_nodes:
        r = 0 if p in ("ht_left", "ht_right", "hfus") else 1
        n = [0.0, 0.0, 1.0] if r == 0 else [0.0, -1.0, 0.0]       # +z_b of the part's block, 1 m
        for nid in asm.part_nodes[p]:
            sh[r, pos[nid], :3] = n
    model = ModalModel(frequencies_hz=[5.0, 7.0], generalized_masses=[1.0, 1.0], mode_shapes=sh, node_ids=ids,
                       node_xyz=xyz)
    bm = spline_modes_by_parts(model, res.blocks, parts_from_assembly(asm), c_ref=res.c_ref, length_scale=L)
    rng = np.random.default_rng(3)
    want = []
    for b, m in zip(res.blocks, bm.blocks):
        g = b.grid
        dcp = np.where(g.surf == WING, rng.normal(size=(g.ni, g.nj)), 0.0)
        b.solver._test_dcp = dcp
        want.append(np.sum(dcp * g.b_n[None, :] * g.dxi[:, None] * g.dy[None, :]) * (L * res.c_ref) ** 2)
    from aerotsd.aeroelastic import coupling

    class Pressures:                      # the loads of a block with the given dCp
        def __init__(self, dcp):
            self.dcp, self.CL = dcp, 0.0
    monkeypatch.setattr(coupling, "compute_loads", lambda s, dt, sch: Pressures(s._test_dcp))
    Q, _ = configuration_forces(res.solver, bm, 1000.0, None, None)
    assert Q == pytest.approx(1000.0 * np.array(want), rel=1e-10)


def test_horizontal_tail_only_model_leaves_the_fin_out_and_splines_the_same_shapes(tail):
    res, asm, L = tail
    parts = parts_from_assembly(asm)
    model = rigid_modes(asm, [("ht_right", np.array([0.0, 1.0, 0.0]), _pivot(asm, "ht_right_pivot")),
                              ("fin", np.array([1.0, 0.0, 0.0]), np.zeros(3))])
    alone = prepare(coarse_tail(vertical=False))
    with pytest.raises(ModalDataError, match="part 'vfus' lies on surface 'vfus', which the case does not have"):
        spline_modes_by_parts(model, alone.blocks, parts, c_ref=alone.c_ref, length_scale=L)
    bm1 = spline_modes_by_parts(model, alone.blocks, parts, c_ref=alone.c_ref, length_scale=L,
                                exclude=("vfus", "fin", "rudder"))
    bm2 = spline_modes_by_parts(model, res.blocks, parts, c_ref=res.c_ref, length_scale=L)
    # splining by parts is local: the horizontal block's shapes do not depend on the fin being there
    for r in range(2):
        assert np.array_equal(bm1.blocks[0].shapes[r].h, bm2.block("horizontal").shapes[r].h)
        assert np.array_equal(bm1.blocks[0].gaf, bm2.block("horizontal").gaf)
    assert np.all(bm1.blocks[0].shapes[1].h == 0.0)       # the fin's rotation has no force on the tails
    assert np.any(bm2.block("vertical").shapes[1].h != 0.0)


def test_bad_parts_and_far_nodes_are_named(tail):
    res, asm, L = tail
    parts = parts_from_assembly(asm)
    model = rigid_modes(asm, [("ht_left", np.array([0.0, 1.0, 0.0]), _pivot(asm, "ht_left_pivot"))])
    # wrong units: the nodes in metres read as case units lie 0.6 c_r off the tails
    with pytest.raises(ModalDataError, match=r"parts\.\w+: .* node\(s\) of part '\w+' lie more than 0.1 root chords"):
        spline_modes_by_parts(model, res.blocks, parts, c_ref=res.c_ref, length_scale=1.0)
    # one node of the right tail lifted 0.5 c_r off its plane: named
    nid = asm.part_nodes["ht_right"][40]
    xyz = model.node_xyz.copy()
    k = int(np.flatnonzero(model.node_ids == nid)[0])
    xyz[k, 2] += 0.5 * L
    moved = ModalModel(frequencies_hz=model.frequencies_hz, generalized_masses=model.generalized_masses,
                       mode_shapes=model.mode_shapes, node_ids=model.node_ids, node_xyz=xyz)
    with pytest.raises(ModalDataError, match=rf"part 'ht_right' .* node ids \[{nid}\]"):
        spline_modes_by_parts(moved, res.blocks, parts, c_ref=res.c_ref, length_scale=L)
    # a part on an unknown surface, an unknown excluded part, a surface without a part
    bad = parts + [StructuralPart("keel", "keel_surface", (1,))]
    with pytest.raises(ModalDataError, match="part 'keel' lies on surface 'keel_surface'"):
        spline_modes_by_parts(model, res.blocks, bad, c_ref=res.c_ref, length_scale=L)
    with pytest.raises(ModalDataError, match=r"exclude: unknown part\(s\) \['tailcone'\]"):
        spline_modes_by_parts(model, res.blocks, parts, c_ref=res.c_ref, length_scale=L, exclude=("tailcone",))
    with pytest.raises(ModalDataError, match="no structural part lies on surface 'hfus'"):
        spline_modes_by_parts(model, res.blocks, [p for p in parts if p.name != "hfus"], c_ref=res.c_ref,
                              length_scale=L)
    # a part whose nodes the modes lack
    short = [StructuralPart(p.name, p.surface, p.node_ids + ((999999,) if p.name == "fin" else ()), p.control,
                            p.cutout, p.span_range) for p in parts]
    with pytest.raises(ModalDataError, match=r"node\(s\) of part 'fin' are not in the modal model .*999999"):
        spline_modes_by_parts(model, res.blocks, short, c_ref=res.c_ref, length_scale=L)


def test_coupled_multiblock_loop_without_air_reproduces_the_in_vacuo_modes():
    """Zero dynamic pressure (density 0): the two-block tail flow is marched with both blocks'
    surfaces moving in the modes (a pivot rotation of the left tail, 10 Hz, on the horizontal block;
    the rudder's hinge rotation, 12 Hz, on the vertical one) and the generalised forces summed over
    the blocks, while the structure must vibrate freely. The state-transition integrator is exact
    for free vibration, so frequency and damping of both modes over 50 cycles of the lowest are
    those in vacuo to the identification's round-off: tolerance 1e-4 (issue 12), as for one wing.
    Coarse grid, 4 steps per period of the highest mode (enough for the pencil: above Nyquist)."""
    spec, base = load_structure(TAIL / "structure" / "structure.yaml")
    asm = build_assembly(spec, base)
    L = spec.length_scale
    res = prepare(coarse_tail(n_chord=8, stretch=1.5))
    vb = res.blocks[1]
    e, p0, _ = _hinge_axis(vb, vb.surface("fin"), res.c_ref)
    model = rigid_modes(asm, [("ht_left", np.array([0.0, 1.0, 0.0]), _pivot(asm, "ht_left_pivot")),
                              ("rudder", e, p0 * L * res.c_ref)], freqs=[10.0, 12.0])
    modes = spline_modes_by_parts(model, res.blocks, parts_from_assembly(asm), c_ref=res.c_ref, length_scale=L)
    bc = modal_conditions(res.blocks, modes)
    assert isinstance(bc, BlockConditions)
    U, c_m = 250.0, L * res.c_ref
    dt_s = 1.0 / (4 * 12.0)
    n = int(round(50 / 10.0 / dt_s))
    h = aeroelastic_response(res.solver, bc, modes, model, velocity=U, density=0.0, c_ref=c_m, dt=dt_s * U / c_m,
                             n_steps=n, q0dot=np.array([1e-3, 1e-3]), max_inner=2)
    a = h.arrays()
    assert np.all(a["Q"] == 0.0)
    for r, f in enumerate((10.0, 12.0)):
        mode = matrix_pencil(a["q"][:, r], dt_s, n_modes=1).modes[0]
        assert mode.frequency_hz == pytest.approx(f, rel=1e-4)
        assert abs(mode.damping_ratio) < 1e-4
    # the flow was marched with the surfaces moving: both blocks carry a disturbance
    for b in res.solver.blocks:
        assert b.step_count == n and np.abs(b.phi_p).max() > 0.0
