"""Multiblock cases: one schema for one block or many; bad layouts are errors naming the block
and face before any iteration (issue 10, "Bad input")."""

import copy

import numpy as np
import pytest
import yaml

from aerotsd.io.case import Case, CaseError
from aerotsd.run import prepare

GRID = dict(n_chord=8, x_upstream=3.0, x_downstream=4.0, z_far=3.0, dz0=0.04, y_outboard=1.0,
            stretch_x=1.3, stretch_y=1.3, stretch_z=1.3)
HT = dict(planform=dict(aspect_ratio=2.42, taper_ratio=0.2, sweep_le_deg=45.0), section="biconvex 5%", n_span=3)


def _tail(**over):
    d = dict(
        name="t", flow=dict(mach=0.8),
        blocks=[
            dict(name="horizontal", surfaces=[
                dict(HT, name="ht_left", root=[0.0, -0.2], side="left", pivot=0.5),
                dict(name="hfus", planform=dict(root_chord=1.0, tip_chord=1.0, semispan=0.4), root=[0.0, -0.2], n_span=2),
                dict(HT, name="ht_right", root=[0.0, 0.2], pivot=0.5)],
                grid=dict(GRID, x_upstream=6.0, x_downstream=7.0, y_outboard=2.0), faces=dict(ymin="farfield")),
            dict(name="vertical", orientation="vertical", origin=[0.0, 0.0, 0.15], surfaces=[
                dict(name="vfus", planform=dict(root_chord=1.2, tip_chord=1.2, semispan=0.2), root=[-0.33, 0.0], n_span=2),
                dict(name="fin", planform=dict(aspect_ratio=2.63, taper_ratio=0.3, sweep_le_deg=43.0, root_chord=1.2),
                     section="biconvex 5%", root=[-0.33, 0.2], n_span=3,
                     control_surfaces=[dict(name="rudder", hinge_fraction=0.75, y_start=0.05, y_end=0.87)])],
                grid=dict(GRID, x_upstream=4.0, x_downstream=5.0, z_far=2.5))],
        interfaces=[dict(faces=["horizontal.zmax", "vertical.ymin"])])
    d.update(over)
    return d


def test_tail_layout_builds_with_the_seed_methods():
    res = prepare(Case.model_validate(_tail()))
    assert [i.method for i in res.interfaces] == ["akima760", "akima526-index"]
    # the interface plane is one plane: each ghost plane sits on the other block's first node plane
    h, v = (b.solver for b in res.blocks)
    assert h.grid.z_f[-1] == pytest.approx(0.15, abs=1e-12)
    assert h.grid.z_p[-1] == pytest.approx(0.15 + v.grid.y[0], abs=1e-12)
    assert v.grid.y_p[0] == pytest.approx(h.grid.z[-1] - 0.15, abs=1e-12)
    # 526 weights bounded: every receiver inside the donor plane (1 for a convex combination)
    assert res.interfaces[1].transfer.amplification < 2.0
    # a field symmetric in y: both ghost planes are symmetric to round-off (760 by construction,
    # 526 by the reflection-averaged matrix; without it 8.9e-3 of the largest |phi|)
    for b in (h, v):
        X = b.grid.x_nodes()[:, :, None]
        Y = (b.grid.y[None, :, None] if b.orientation == "horizontal" else -b.grid.z[None, None, :])
        Z = (b.grid.z[None, None, :] if b.orientation == "horizontal" else b.origin[2] + b.grid.y[None, :, None])
        b.phi[...] = np.cos(X) * np.exp(-Y * Y) * (1.0 + Z)
    for itf in res.interfaces:
        itf.exchange()
    gh, gv = h.ghost["zmax"], v.ghost["ymin"]
    assert np.allclose(gh, gh[:, ::-1], rtol=0, atol=1e-13, equal_nan=True) and np.isfinite(gh).any()
    asym = np.nanmax(np.abs(gv - gv[:, ::-1])) / np.nanmax(np.abs(gv))
    assert asym < 1e-13 and np.isfinite(gv).any()
    # symmetric layout: mirrored span faces, so left and right columns match exactly
    y = h.grid.y
    assert np.array_equal(y, -y[::-1])
    cols = res.blocks[0].columns
    assert np.array_equal(y[cols["ht_left"]], -y[cols["ht_right"]][::-1])
    # a vertical surface's incidence is the sideslip
    side = Case.model_validate(_tail(flow=dict(mach=0.8, beta_deg=2.0)))
    bc = prepare(side).blocks[1].bc
    on = bc.grid.surf == 1
    d = (bc.base_up - res.blocks[1].bc.base_up)[on]
    assert np.allclose(d, -np.radians(2.0), rtol=1e-12)          # fin: incidence = beta
    assert np.array_equal(prepare(side).blocks[0].bc.base_up, res.blocks[0].bc.base_up)   # tails: none


def test_single_wing_case_is_the_one_block_shorthand():
    d = dict(name="w", flow=dict(mach=0.5), geometry=dict(planform="agard445"), grid=GRID)
    res = prepare(Case.model_validate(d))
    assert len(res.blocks) == 1 and res.solver is res.blocks[0].solver and res.grid.j0 == 0


@pytest.mark.parametrize("mutate, message", [
    (lambda d: d["interfaces"][0].update(faces=["horizontal.zmax", "vertical.ymax"]), "vertical.ymax"),
    (lambda d: d["blocks"][1].update(origin=[40.0, 0.0, 0.15]), "donor's node plane"),
    (lambda d: d.update(blocks=[d["blocks"][0], dict(d["blocks"][0], name="twin", origin=[0.5, 0.0, 0.3], surfaces=[
        dict(s, name=s["name"] + "_2") for s in d["blocks"][0]["surfaces"]])], interfaces=[]), "overlap"),
    (lambda d: d["blocks"][0]["surfaces"][1].update(root=[0.0, -0.15]), "must adjoin"),
    (lambda d: d["blocks"][0]["surfaces"][1].update(planform=dict(root_chord=0.9, tip_chord=0.9, semispan=0.4)),
     "continuous"),
    (lambda d: [d["blocks"][1]["surfaces"][k].update(root=[-0.33, r]) for k, r in ((0, 0.1), (1, 0.3))],
     "lowest surface edge"),
    (lambda d: d["blocks"][0]["faces"].update(zmax="farfield"), "interface"),
    (lambda d: d.update(interfaces=[dict(faces=["horizontal.zmax", "nose.ymin"])]), "no block named 'nose'"),
])
def test_bad_layouts_are_errors_naming_block_and_face(mutate, message):
    d = copy.deepcopy(_tail())
    mutate(d)
    with pytest.raises((CaseError, ValueError)) as exc:
        prepare(Case.model_validate(d))
    assert message in str(exc.value)


def test_example_tail_cases_validate():
    from pathlib import Path
    from aerotsd.io.flutter_case import FlutterCase
    root = Path(__file__).resolve().parents[2] / "examples" / "tail"
    for p in sorted(root.glob("*.yaml")):
        d = yaml.safe_load(p.read_text())
        (FlutterCase if "models" in d else Case).model_validate(d)


def test_interface_faces_must_face_each_other():
    from aerotsd.multiblock.interface import Interface, InterfaceError
    res = prepare(Case.model_validate(_tail()))
    h, v = (b.solver for b in res.blocks)
    with pytest.raises(InterfaceError, match="do not face each other"):
        Interface(h, "zmax", v, "ymax")


def test_one_block_with_several_surfaces_records_their_harmonics():
    """The horizontal tails alone (one block: both tails and the plate between) pitching about
    their pivots: the forced run records each surface's loads as on several blocks (the pivot
    moments of the horizontal tails among the harmonics), the single block's CL and Cp as before.
    At alpha = beta = 0 the flow is mirror-symmetric: the left and right pivot moments are equal to
    1e-12 of their size (round-off) and not zero; the plate does not pivot."""
    from pathlib import Path

    from aerotsd.run import execute

    data = yaml.safe_load((Path(__file__).resolve().parents[1] / "data" / "coarse_tail.yaml").read_text())
    data["blocks"] = data["blocks"][:1]
    del data["interfaces"]
    data["run"] = dict(kind="forced", steady=dict(max_iter=60),
                       motion=dict(kind="pitch", surfaces=["ht_left", "ht_right"], amplitude_deg=0.5,
                                   reduced_frequency=0.2), steps_per_cycle=8, cycles=1, max_inner=3)
    data["output"] = dict(plots=False)
    res = execute(prepare(Case.model_validate(data)))
    assert res.error is None
    h = res.forced.harmonics
    assert {"CL", "cp_up", "ht_left/hinge", "ht_right/hinge", "hfus/force"} <= set(h)
    assert "hfus/hinge" not in h
    left, right = complex(np.ravel(h["ht_left/hinge"])[0]), complex(np.ravel(h["ht_right/hinge"])[0])
    assert abs(right) > 0.0 and abs(left - right) <= 1e-12 * abs(right)
