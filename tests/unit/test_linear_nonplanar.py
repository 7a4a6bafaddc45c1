"""Non-planar steady lattice (aerotsd.linear.nonplanar): the compiled kernel against its NumPy twin,
the planar limit against the planar doublet lattice and the vortex-lattice reference, rotation
to a fin in sideslip, the symmetries of a full-span tail, the end-plate limit (reflection
principle), convergence with box count, and bad input.

Observed values are quoted next to each tolerance.
"""

from dataclasses import replace
from pathlib import Path

import numpy as np
import pytest
import yaml

from aerotsd.geometry.planform import Planform, agard445_planform
from aerotsd.linear import BoxLattice
from aerotsd.linear import nonplanar_reference as R
from aerotsd.linear.nonplanar import NonplanarLattice, Panel, interference_derivatives, panels_from_dicts

TAIL = Path(__file__).resolve().parents[2] / "examples" / "tail_lattice" / "tail_panels.yaml"


def _tail(scale=1.0):
    """The example tail's panels (box counts times ``scale``, at least 1) and its groups."""
    data = yaml.safe_load(TAIL.read_text())
    panels = [replace(p, n_span=max(1, round(p.n_span * scale)), n_chord=max(1, round(p.n_chord * scale)))
              for p in panels_from_dicts(data["panels"])]
    return panels, data


def _wing(pf, n_span, n_chord, rotate=False, **kw):
    """Full-span wing of planform ``pf`` as a right and a left panel (root at y = 0), or rotated
    by +90 deg about x (right -> up, left -> down: a fin and its mirror)."""
    yt = pf.semispan
    cr, ct, xt = float(pf.chord_at(0.0)), float(pf.chord_at(yt)), float(pf.x_le_at(yt))
    tips = ((xt, 0.0, yt), (xt, 0.0, -yt)) if rotate else ((xt, yt, 0.0), (xt, -yt, 0.0))
    return [Panel(nm, (0.0, 0.0, 0.0), cr, tip, ct, n_span, n_chord, **kw) for nm, tip in zip(("a", "b"), tips)]


RECT6 = Planform(y=np.array([0.0, 3.0]), x_le=np.array([0.0, 0.0]), chord=np.array([1.0, 1.0]))


@pytest.mark.parametrize("mach", [0.0, 0.5])
def test_compiled_aic_matches_numpy_twin(mach):
    """The example tail at half its box counts (98 boxes, six panels of three orientations, shared
    edges and a T-junction): numba kernel against the NumPy twin to 1e-12 relative (observed 2e-17)."""
    lat = NonplanarLattice.from_panels(_tail(0.5)[0])
    D = lat.aic(mach)
    Dr = R.aic(lat.P, lat.A, lat.B, lat.N, lat.dx, mach)
    err = np.max(np.abs(D - Dr)) / np.max(np.abs(Dr))
    print(f"n = {lat.n}, relative difference {err:.2e}")
    assert err < 1e-12


@pytest.mark.parametrize("planform", [RECT6, agard445_planform()], ids=["rect_AR6", "agard445"])
def test_planar_wing_is_the_planar_doublet_lattice_at_k0(planform):
    """A full-span planar wing (right and left panels, no symmetry plane) against the planar DLM
    (half wing with its image, omega = 0) on the same 24 x 10 boxes at M = 0.5: the right panel's
    dCp equal to 1e-10 relative (the same horseshoes summed in another order; observed 4e-15), and
    the rectangle of aspect ratio 6 within 3 % of the vortex-lattice 4.63 per rad of the planar
    test (observed 4.695, +1.4 %: the first-order discretisation error, test_convergence...)."""
    panels = _wing(planform, 24, 10)
    d = NonplanarLattice.from_panels(panels).derivatives(0.5)["alpha"]
    bl = BoxLattice.from_planform(planform, 24, 10)
    ref = np.real(bl.pressures(0.5, 0.0, -np.ones((bl.n, 1)))[:, 0])
    right = d.lattice.index("a")
    err = np.max(np.abs(d.dcp[right] - ref)) / np.max(np.abs(ref))
    cla = d.force()[2] / d.lattice.area.sum()
    print(f"CL_alpha {cla:.4f}, planar DLM {np.sum(ref * bl.area) / np.sum(bl.area):.4f}, dCp diff {err:.1e}")
    assert err < 1e-10
    # the left panel (normal -z) carries the mirror load: dCp of opposite sign on its own normal
    assert np.allclose(d.dcp[d.lattice.index("b")], -d.dcp[right], rtol=0, atol=1e-12 * np.abs(ref).max())
    if planform is RECT6:
        assert cla == pytest.approx(4.63, rel=0.03)


def test_fin_in_sideslip_is_the_rotated_wing():
    """The AGARD 445.6 planform (swept, tapered) as a full-span wing at alpha and the same panels
    rotated by +90 deg about x (a fin and its mirror, normals -y / +y) at the same sideslip: the
    normalwash is the same (-sin beta on the upper fin), so dCp equal and the force and moment
    vectors rotated (y -> z, z -> -y), to 1e-12 relative (observed ~1e-15)."""
    pf = agard445_planform()
    a = 0.03
    wing = NonplanarLattice.from_panels(_wing(pf, 10, 6)).steady(0.678, alpha=a)
    fin = NonplanarLattice.from_panels(_wing(pf, 10, 6, rotate=True)).steady(0.678, beta=a)
    Rx = np.array([[1.0, 0.0, 0.0], [0.0, 0.0, -1.0], [0.0, 1.0, 0.0]])    # +90 deg about x
    scale = np.abs(wing.force()).max()
    print("wing force", wing.force(), "fin force", fin.force())
    assert np.allclose(fin.dcp, wing.dcp, rtol=0, atol=1e-12 * np.abs(wing.dcp).max())
    assert np.allclose(fin.force("a"), Rx @ wing.force("a"), rtol=0, atol=1e-12 * scale)
    p = (0.3, 0.0, 0.0)
    assert np.allclose(fin.moment(p, "a"), Rx @ wing.moment(p, "a"), rtol=0, atol=1e-12 * scale)
    assert fin.force()[1] < 0.0          # beta > 0 (wind from the right) pushes the fin to -y


def test_symmetric_tail_mirrors_and_has_no_side_force_at_zero_sideslip():
    """The example tail (symmetric about the x-z plane) at alpha = 2 deg, beta = 0: side force,
    rolling and yawing moments zero to 1e-12 of the lift (observed ~1e-16), the fin and the
    vertical plate unloaded, left and right tails' forces and box loads mirror images (the left
    panels' normals are -z: dCp opposite). At beta = 2 deg, alpha = 0: the tails' lifts
    antisymmetric (total lift zero to 1e-12), the fin side force negative."""
    panels, g = _tail(0.75)
    lat = NonplanarLattice.from_panels(panels)
    s = lat.steady(0.5, alpha=np.radians(2.0))
    L = s.force()[2]
    print("lift / q", L, "side force", s.force()[1], "roll", s.moment()[0])
    assert abs(s.force()[1]) < 1e-12 * L and abs(s.moment()[0]) < 1e-12 * L and abs(s.moment()[2]) < 1e-12 * L
    vert = lat.index(["fin", "plate_vertical"])
    assert np.max(np.abs(s.dcp[vert])) < 1e-12 * np.max(np.abs(s.dcp))
    for a, b in (("ht_right", "ht_left"), ("plate_right", "plate_left")):
        fa, fb = s.force(a), s.force(b)
        assert np.allclose(fa, fb, rtol=1e-12, atol=1e-14 * L)
        assert np.allclose(s.dcp[lat.index(b)], -s.dcp[lat.index(a)], rtol=1e-11, atol=1e-14)
    t = lat.steady(0.5, beta=np.radians(2.0))
    print("beta: tail lifts", t.force("ht_right")[2], t.force("ht_left")[2], "fin side force", t.force("fin")[1])
    assert abs(t.force()[2]) < 1e-12 * abs(t.force("ht_right")[2])
    assert t.force("ht_right")[2] == pytest.approx(-t.force("ht_left")[2], rel=1e-10)
    assert t.force("fin")[1] < 0.0
    # the per-radian derivatives are the finite-angle solutions over the angle, to O(angle^2)
    d = lat.derivatives(0.5)
    b = np.radians(2.0)
    assert np.allclose(d["beta"].dcp * np.sin(b), t.dcp, rtol=0, atol=1e-12 * np.abs(t.dcp).max())
    assert np.allclose(d["alpha"].force() * np.sin(np.radians(2.0)), s.force(), rtol=0, atol=1e-12 * L)


def test_end_plate_limit_is_the_reflected_fin():
    """Reflection principle (the method of images; e.g. Katz & Plotkin, Low-Speed Aerodynamics,
    2nd ed., Cambridge 2001, ground effect and wall interference by images): a fin standing on
    an infinite impermeable plane carries the load of the wing of twice its span, so the
    end-plate effect of a growing horizontal plate must tend to it. Rectangular fin, span 1,
    chord 1, 8 x 6 boxes, M = 0.5, on a plate of width W (x from -W/4 to 1 + W/4) with boxes of
    the fin's size: the side force's shortfall against the mirrored fin (same boxes) falls with
    W, observed 5.4 / 2.1 / 1.0 % at W = 2 / 4 / 8 (bound 1.5 % at W = 8: the plate's
    truncation, about 1 / W); the isolated fin carries 61 % of the mirrored one."""
    ns, nc = 8, 6
    up = Panel("fin", (0.0, 0.0, 0.0), 1.0, (0.0, 0.0, 1.0), 1.0, ns, nc)
    down = Panel("image", (0.0, 0.0, 0.0), 1.0, (0.0, 0.0, -1.0), 1.0, ns, nc)
    ref = NonplanarLattice.from_panels([up, down]).derivatives(0.5)["beta"].force("fin")[1]
    iso = NonplanarLattice.from_panels([up]).derivatives(0.5)["beta"].force("fin")[1]
    short = []
    for W in (2, 4, 8):
        L = W // 4 if W >= 4 else 1
        c = 1.0 + 2.0 * L
        plate = [Panel(nm, (-L, 0.0, 0.0), c, (-L, sgn * W / 2, 0.0), c, ns * W // 2, int(nc * c))
                 for nm, sgn in (("right", 1.0), ("left", -1.0))]
        f = NonplanarLattice.from_panels([up] + plate).derivatives(0.5)["beta"].force("fin")[1]
        short.append(1.0 - f / ref)
    print(f"mirrored {ref:.4f}, isolated {iso:.4f}; shortfall at W = 2, 4, 8: {np.round(short, 4)}")
    assert iso / ref == pytest.approx(0.61, abs=0.02)
    assert short[0] > short[1] > short[2] > 0.0
    assert short[2] < 0.015


def test_lift_slope_converges_at_first_order():
    """Rectangular wing of aspect ratio 6 at M = 0.5, boxes 6 x 2, 12 x 4, 24 x 8, 48 x 16 per
    side: the observed order of CL_alpha is first (the lattice's error is set by the edge
    singularities of the loading), observed 0.87 then 0.94; bound 0.85-1.15 on the finest pair.
    The Richardson value from the two finest is within 0.5 % of the vortex-lattice 4.63
    (observed 4.629)."""
    cl = []
    for ns, nc in ((6, 2), (12, 4), (24, 8), (48, 16)):
        d = NonplanarLattice.from_panels(_wing(RECT6, ns, nc)).derivatives(0.5)["alpha"]
        cl.append(d.force()[2] / d.lattice.area.sum())
    cl = np.array(cl)
    dd = np.diff(cl)
    p = np.log2(dd[:-1] / dd[1:])
    rich = cl[-1] + dd[-1] / (2.0 ** p[-1] - 1.0)
    print(f"CL_alpha {np.round(cl, 4)}, orders {np.round(p, 3)}, Richardson {rich:.4f}")
    assert 0.85 < p[-1] < 1.15
    assert rich == pytest.approx(4.63, rel=0.005)


def test_rotated_all_moving_wing_is_angle_of_attack_and_hinge_moment():
    """Rotating every panel of a wing by delta about +y (nose up) is the same normalwash as
    alpha = delta (to round-off); the hinge moment about the y axis through the centre of
    pressure vanishes and about another axis is the lift times the arm."""
    lat = NonplanarLattice.from_panels(_wing(agard445_planform(), 8, 5))
    dl = 0.02
    w = lat.rotation_normalwash(["a", "b"], (0.0, 1.0, 0.0), dl)
    assert np.allclose(w, lat.freestream_normalwash(dl, 0.0), rtol=0, atol=dl**3 / 5.0)   # sin(delta) - delta
    s = lat.steady(0.5, extra=w)
    L = s.force()[2]
    xcp = -s.moment((0.0, 0.0, 0.0))[1] / L
    assert abs(s.hinge_moment((xcp, 0.0, 0.0), (0.0, 1.0, 0.0), ["a", "b"])) < 1e-12 * L
    assert s.hinge_moment((xcp + 0.1, 0.0, 0.0), (0.0, 1.0, 0.0), ["a", "b"]) == pytest.approx(0.1 * L, rel=1e-12)


def test_example_tail_geometry_and_continuous_lattice():
    """The example's panels have the seed's parameters (aspect ratios by the full-span formula, as the TSD tail's,
    taper, leading-edge sweeps, fin root 0.33 ahead) to 1e-6, and every shared edge (tail root /
    plate edge, plate halves on y = 0, vertical plate top / fin root) has coinciding box edges; a fin root with 5 boxes on the plate's 8 is reported."""
    panels, g = _tail()
    by = {p.name: p for p in panels}
    ht, fin = by["ht_right"], by["fin"]
    s_ht = 2 * ht.area
    b_ht = 2 * ht.span_length
    assert b_ht**2 / s_ht == pytest.approx(2.42, rel=1e-6)
    assert (2 * fin.span_length)**2 / (2 * fin.area) == pytest.approx(2.63, rel=1e-6)   # full-span formula
    assert ht.tip_chord / ht.root_chord == pytest.approx(0.20) and fin.tip_chord / fin.root_chord == pytest.approx(0.30)
    assert np.degrees(np.arctan2(ht.tip_le[0] - ht.root_le[0], ht.span_length)) == pytest.approx(45.0, abs=1e-4)
    assert np.degrees(np.arctan2(fin.tip_le[0] - fin.root_le[0], fin.span_length)) == pytest.approx(43.0, abs=1e-4)
    assert fin.root_chord == pytest.approx(1.2 * ht.root_chord) and fin.root_le[0] == pytest.approx(ht.root_le[0] - 0.33)
    np.testing.assert_allclose(by["ht_left"].normal, [0, 0, -1]) and np.testing.assert_allclose(fin.normal, [0, -1, 0])
    edges = NonplanarLattice.from_panels(panels).shared_edges()
    pairs = {frozenset((a, b)) for a, _, b, _, _ in edges}
    assert pairs == {frozenset(p) for p in (("ht_right", "plate_right"), ("ht_left", "plate_left"),
                                            ("plate_right", "plate_left"), ("plate_vertical", "fin"))}
    assert max(m for *_, m in edges) < 1e-12
    coarse = [replace(p, n_chord=5) if p.name == "fin" else p for p in panels]
    mis = {frozenset((a, b)): m for a, _, b, _, m in NonplanarLattice.from_panels(coarse).shared_edges()}
    # 5 boxes on the fin root against 8 on the plate top (chord 1.2): the worst box edge, 0.6 on
    # the plate, is 0.12 from the fin's 0.48 and 0.72
    assert mis[frozenset(("plate_vertical", "fin"))] == pytest.approx(0.12, abs=1e-12)


def test_rudder_as_a_chordwise_panel():
    """A tapered swept fin split at 70 % chord into fin and rudder panels (7 + 3 boxes) is the
    same lattice as the whole fin with 10 chordwise boxes: side force in sideslip equal to 1e-12
    relative (observed ~1e-16). Rudder rotated by delta about its hinge line (+z, trailing edge to
    +y): side force along -y, below the whole fin rotated by the same angle (observed 0.70
    of it), and a hinge moment about the hinge line that opposes the rotation (negative)."""
    cr, ct, h, sweep = 1.2, 0.36, 2.0, 0.9
    whole = [Panel("fin", (0.0, 0.0, 0.0), cr, (sweep, 0.0, h), ct, 8, 10)]
    split = [Panel("fin", (0.0, 0.0, 0.0), 0.7 * cr, (sweep, 0.0, h), 0.7 * ct, 8, 7),
             Panel("rudder", (0.7 * cr, 0.0, 0.0), 0.3 * cr, (sweep + 0.7 * ct, 0.0, h), 0.3 * ct, 8, 3)]
    a = NonplanarLattice.from_panels(whole).derivatives(0.5)["beta"].force()
    lat = NonplanarLattice.from_panels(split)
    b = lat.derivatives(0.5)["beta"].force()
    assert np.allclose(a, b, rtol=0, atol=1e-12 * abs(a[1]))
    dl = np.radians(1.0)
    hinge_dir = (0.7 * ct + sweep - 0.7 * cr, 0.0, h)     # the rudder's leading edge, root -> tip
    s = lat.steady(0.5, extra=lat.rotation_normalwash("rudder", hinge_dir, dl))
    t = lat.steady(0.5, extra=lat.rotation_normalwash(["fin", "rudder"], hinge_dir, dl))
    hm = s.hinge_moment((0.7 * cr, 0.0, 0.0), hinge_dir, "rudder")
    print("rudder side force", s.force()[1], "whole fin", t.force()[1], "hinge moment", hm)
    assert s.force()[1] < 0.0 and 0.3 < s.force()[1] / t.force()[1] < 0.9
    assert hm < 0.0


@pytest.mark.parametrize("kw, field", [
    (dict(root_chord=0.0), "root_chord"), (dict(tip_chord=np.nan), "tip_chord"),
    (dict(n_span=0), "n_span"), (dict(n_chord=2.5), "n_chord"),
    (dict(tip_le=(1.0, 0.0)), "tip_le"), (dict(tip_le=(1.0, 0.0, 0.0)), "root_le and tip_le"),
    (dict(span_spacing="log"), "span_spacing"), (dict(chord_spacing=[0.0, 0.7, 0.5, 1.0]), "chord_spacing")])
def test_bad_panel_is_a_clear_error(kw, field):
    base = dict(name="p", root_le=(0.0, 0.0, 0.0), root_chord=1.0, tip_le=(0.5, 2.0, 0.0), tip_chord=0.5,
                n_span=4, n_chord=3)
    with pytest.raises(ValueError, match=field):
        Panel(**{**base, **kw})


def test_bad_lattice_input_is_a_clear_error():
    lat = NonplanarLattice.from_panels(_wing(RECT6, 2, 2))
    with pytest.raises(ValueError, match="mach"):
        lat.aic(1.2)
    with pytest.raises(ValueError, match="'fin'"):
        lat.steady(0.5, 0.1).force("fin")
    with pytest.raises(ValueError, match="extra"):
        lat.steady(0.5, extra=np.zeros(3))
    with pytest.raises(ValueError, match="names must be unique"):
        NonplanarLattice.from_panels([_wing(RECT6, 2, 2)[0]] * 2)
    with pytest.raises(ValueError, match="'rudder'"):
        interference_derivatives(_wing(RECT6, 2, 2), 0.5, fin="rudder", horizontal_block="a", horizontal_tails="b")
    with pytest.raises(ValueError, match="box mask"):
        lat.rotation_normalwash(np.ones(3, dtype=bool), (0.0, 1.0, 0.0))
    with pytest.raises(ValueError, match=r"panels\[0\]: unknown field"):
        panels_from_dicts([dict(name="x", root_le=[0, 0, 0], root_chord=1, tip_le=[0, 1, 0], tip_chord=1, span=3)])


# --- oscillatory kernel (k > 0) ------------------------------------------------------------------

def _t_tail(n=3):
    """Small T-tail: swept tapered fin, a horizontal tail on its tip (non-coplanar pairs of every kind)."""
    return [Panel("fin", (0.0, 0.0, 0.0), 1.0, (0.3, 0.0, 1.0), 0.7, n, n),
            Panel("hr", (0.2, 0.0, 1.0), 0.7, (0.5, 0.8, 1.0), 0.5, n, n),
            Panel("hl", (0.2, 0.0, 1.0), 0.7, (0.5, -0.8, 1.0), 0.5, n, n)]


@pytest.mark.filterwarnings("ignore::RuntimeWarning")    # the twin evaluates both branches of np.where
def test_compiled_oscillatory_aic_matches_numpy_twin():
    """The example tail at half its counts (104 boxes), M = 0.5, omega / U = 0.6: the compiled
    increment against the NumPy twin to 1e-12 relative (observed 5e-16)."""
    lat = NonplanarLattice.from_panels(_tail(0.5)[0])
    D = lat.aic_oscillatory(0.5, 0.6)
    Dr = lat.aic(0.5) + R.aic_increment(lat.P, lat.A, lat.B, lat.N, lat.dx, 0.5, 0.6,
                                        *np.polynomial.legendre.leggauss(64))
    err = np.max(np.abs(D - Dr)) / np.max(np.abs(Dr))
    print(f"relative difference {err:.1e}")
    assert err < 1e-12


def test_oscillatory_planar_limit_is_the_planar_doublet_lattice():
    """AGARD 445.6 full span (right and left panels), 6 x 4 boxes, M = 0.678, omega / U = 0.8,
    pitch about x = 0.3 (normalwash along each panel's normal): the right panel's dCp equal to the
    planar DLM's (half wing with image) to 1e-12 relative (observed 2e-15): the coplanar pairs take
    the planar method's parabolic finite-part integral."""
    pf = agard445_planform()
    lat = NonplanarLattice.from_panels(_wing(pf, 6, 4))
    bl = BoxLattice.from_planform(pf, 6, 4, n_gl=64)   # the quadrature form of I1, as the non-planar module
    om = 0.8
    w = lat.N[:, 2] * (-1.0 - 1j * om * (lat.P[:, 0] - 0.3))
    dcp = lat.pressures(0.678, om, w)
    ref = bl.pressures(0.678, om, (-1.0 - 1j * om * (bl.P[:, 0] - 0.3))[:, None])[:, 0]
    err = np.max(np.abs(dcp[lat.index("a")] - ref)) / np.max(np.abs(ref))
    print(f"relative difference {err:.1e}")
    assert err < 1e-12


def test_oscillatory_fin_is_the_rotated_wing():
    """The AGARD planform as a wing and rotated by +90 deg about x (a fin and its mirror), the same
    pitching normalwash along the normals, M = 0.678, omega / U = 0.8: dCp equal to 1e-12 of its
    largest value (observed ~1e-15)."""
    pf = agard445_planform()
    out = []
    for rot in (False, True):
        lat = NonplanarLattice.from_panels(_wing(pf, 6, 4, rotate=rot))
        sgn = np.where(lat.panel_of == 0, 1.0, -1.0)
        out.append(lat.pressures(0.678, 0.8, sgn * (-1.0 - 0.8j * (lat.P[:, 0] - 0.3))))
    assert np.max(np.abs(out[0] - out[1])) < 1e-12 * np.max(np.abs(out[0]))


@pytest.mark.filterwarnings("ignore::scipy.integrate.IntegrationWarning")
@pytest.mark.parametrize("om", [0.0, 0.8])
def test_nonplanar_line_integrals_against_quadrature(om):
    """Small T-tail (27 boxes), M = 0.6: the non-coplanar entries of every fourth row (fin and
    both tails receiving) against adaptive quadrature of
    the exact kernel along the doublet line. om = 0: the steady kernel (K10 T1 + K20 T2) / r1^2
    integrates to the Biot-Savart horseshoe D0 (this fixes the signs and the K20 form), to 1e-9
    of the largest entry (observed 1e-13). om = 0.8: the parabolic / quartic approximation of the
    increment within 1e-4 of the largest increment (observed 3e-6: 3 x 3 boxes per panel)."""
    from scipy.integrate import quad

    M = 0.6
    gl = np.polynomial.legendre.leggauss(64)
    lat = NonplanarLattice.from_panels(_t_tail())
    P, A, B, N, dx = lat.P, lat.A, lat.B, lat.N, lat.dx
    D = lat.aic(M) if om == 0.0 else lat.aic_oscillatory(M, om) - lat.aic(M)
    b2 = 1.0 - M * M
    worst = 0.0
    for i in range(0, lat.n, 4):
        for j in range(lat.n):
            mid = 0.5 * (A[j] + B[j])
            sv = B[j] - A[j]
            sv[0] = 0.0
            L = np.linalg.norm(sv)
            sh, e, tl = sv / L, 0.5 * L, (B[j, 0] - A[j, 0]) / L
            d = P[i] - mid
            yb, zb, a, b = d @ sh, d @ N[j], d @ N[i], sh @ N[i]
            if abs(zb) <= 1e-9 * e:
                continue

            def f(eta):
                x0 = d[0] - eta * tl
                r1 = np.sqrt((yb - eta) ** 2 + zb**2)
                if om == 0.0:
                    Rr = np.sqrt(x0**2 + b2 * r1**2)
                    p1, p2 = -(1.0 + x0 / Rr), 2.0 + (x0 / Rr) * (2.0 + b2 * r1**2 / Rr**2)
                else:
                    p1, p2 = (v[0] for v in R.kernel_increments(np.array([x0]), np.array([r1]), M, om, *gl))
                return (p1 * (N[i] @ N[j]) + p2 * zb * (a - b * eta) / r1**2) / r1**2

            re = quad(lambda t: np.real(f(t)), -e, e, limit=200, epsabs=1e-13)[0]
            im = quad(lambda t: np.imag(f(t)), -e, e, limit=200, epsabs=1e-13)[0] if om else 0.0
            worst = max(worst, abs(D[i, j] + dx[j] / (8.0 * np.pi) * (re + 1j * im)))
    worst /= np.max(np.abs(D))
    print(f"largest difference / largest entry {worst:.1e}")
    assert worst < (1e-9 if om == 0.0 else 1e-4)


def test_oscillatory_tends_to_steady_at_small_frequency():
    """Small T-tail at M = 0.5 in sideslip (normalwash n_y): as omega / U -> 0 the fin's complex
    side force tends to the steady one at first order (the quasi-steady imaginary part grows as
    omega): relative difference 2.26e-3 / 2.26e-4 / 2.26e-5 at om = 1e-2 / 1e-3 / 1e-4 (observed);
    bounds 5e-3 / 5e-4 / 5e-5 and a ratio of 8-12 per decade."""
    lat = NonplanarLattice.from_panels(_t_tail())
    steady = lat.derivatives(0.5)["beta"]
    w = lat.N[:, 1]
    f0 = steady.force("fin")[1]
    diffs = []
    for om in (1e-2, 1e-3, 1e-4):
        dcp = lat.pressures(0.5, om, w)
        f = np.sum((dcp * lat.area * lat.N[:, 1])[lat.index("fin")])
        diffs.append(abs(f - f0) / abs(f0))
    print("relative difference", np.array(diffs))
    assert diffs[0] < 5e-3 and diffs[1] < 5e-4 and diffs[2] < 5e-5
    assert 8.0 < diffs[0] / diffs[1] < 12.0 and 8.0 < diffs[1] / diffs[2] < 12.0


def _plated_fin_shortfall(ns, nc, widths, om, mach=0.5):
    """Oscillating fin (span 1, chord 1, pitch about x = 0.25) on plates of the given widths
    against the fin with its mirror image: [(|1 - Y / Y_image|, phase of Y / Y_image in deg)]."""
    up = Panel("fin", (0.0, 0.0, 0.0), 1.0, (0.0, 0.0, 1.0), 1.0, ns, nc)
    down = Panel("image", (0.0, 0.0, 0.0), 1.0, (0.0, 0.0, -1.0), 1.0, ns, nc)

    def side(panels):
        lat = NonplanarLattice.from_panels(panels)
        w = lat.N[:, 1] * (1.0 + 1j * om * (lat.P[:, 0] - 0.25))     # the same motion along y for every vertical box
        return np.sum((lat.pressures(mach, om, w) * lat.area)[lat.index("fin")])

    ref = side([up, down])
    out = []
    for W in widths:
        L = W // 4 if W >= 4 else 1
        c = 1.0 + 2.0 * L
        plate = [Panel(nm, (-L, 0.0, 0.0), c, (-L, sgn * W / 2, 0.0), c, ns * W // 2, int(nc * c))
                 for nm, sgn in (("right", 1.0), ("left", -1.0))]
        r = side([up] + plate) / ref
        out.append((abs(1.0 - r), np.degrees(np.angle(r))))
    return np.array(out)


def test_oscillating_fin_on_a_plate_tends_to_its_image():
    """The reflection principle holds for oscillatory flow too: a fin pitching at omega / U = 0.5
    (M = 0.5) on a growing plate tends to the fin with its mirror image. The fin-plate pairs are
    perpendicular (T1 = 0), so this tests the K2 part of the non-planar kernel against the planar
    kernel of the image. 4 x 3 boxes, W = 2 / 4: shortfall 4.9 / 2.0 %, phase 1.7 / 0.8 deg
    (observed; the steady shortfall is 5.8 / 2.6 %); bounds: below 3 % and 1 deg at W = 4, and at
    most half the W = 2 values."""
    s = _plated_fin_shortfall(4, 3, (2, 4), 0.5)
    print("shortfall, phase (deg):", s.round(4).tolist())
    assert s[1, 0] < 0.03 and abs(s[1, 1]) < 1.0
    assert s[1, 0] < 0.5 * s[0, 0] and abs(s[1, 1]) < 0.5 * abs(s[0, 1])


@pytest.mark.slow
def test_oscillating_fin_on_a_plate_tends_to_its_image_fine():
    """As above on 8 x 6 boxes, W = 2 / 4 / 8 (up to 1968 boxes, minutes): observed shortfall
    4.5 / 1.6 / 0.73 %, phase 1.58 / 0.65 / 0.27 deg; bounds 1 % and 0.4 deg at W = 8, falling."""
    s = _plated_fin_shortfall(8, 6, (2, 4, 8), 0.5)
    print("shortfall, phase (deg):", s.round(4).tolist())
    assert s[2, 0] < 0.01 and abs(s[2, 1]) < 0.4
    assert np.all(np.diff(s[:, 0]) < 0.0) and np.all(np.diff(np.abs(s[:, 1])) < 0.0)


def test_kernel_integral_series_exact_at_zero_frequency_and_within_the_fit_error():
    """I1, I2 by Laschka's exponential fit (production doublet lattice) against 400-point
    Gauss-Legendre quadrature in theta = atan u, both signs of u1. At k1 = 0 the series forms are
    exact (I1 = F(u1), 3 I2 = 2 F(u1) - u1 (1 + u1^2)^{-3/2}: no fit enters), to 1e-13. For k1 > 0
    the error is that of the fit of F (largest 1.3e-3, at u = 15) carried by k1 through the sums and
    doubled by the reflection 2 Re I(0) for u1 < 0: observed up to 2.7e-3 (I1) and 1.7e-2 (I2, at
    u1 = -20, k1 = 2) for k1 <= 2; bounds 6e-3 and 2.5e-2. (The influence matrix it builds differs
    from the quadrature form's by 4e-4 of its largest entry: next test.)"""
    gl_x, gl_w = np.polynomial.legendre.leggauss(400)
    u = np.array([-20.0, -5.0, -1.3, -0.2, 0.0, 0.1, 0.7, 2.0, 10.0, 40.0])

    def quadrature(k1):
        th1 = np.arctan(u)[:, None]
        half = 0.5 * (0.5 * np.pi - th1)
        th = half * gl_x + 0.5 * (0.5 * np.pi + th1)
        ph = np.exp(-1j * k1 * np.tan(th))
        return (half[:, 0] * np.sum(gl_w * np.cos(th) * ph, -1), half[:, 0] * np.sum(gl_w * np.cos(th) ** 3 * ph, -1))

    i1, i2 = R.i12_series(u, np.zeros_like(u))
    f = 1.0 - u / np.sqrt(1.0 + u**2)
    exact2 = (2.0 * f - u / (1.0 + u**2) ** 1.5) / 3.0
    assert np.max(np.abs(i1 - f)) < 1e-13 and np.max(np.abs(i2 - exact2)) < 1e-13
    for k1 in (0.05, 0.5, 2.0):
        q1, q2 = quadrature(k1)
        s1, s2 = R.i12_series(u, np.full_like(u, k1))
        print(f"k1 {k1}: |dI1| {np.max(np.abs(s1 - q1)):.1e}, |dI2| {np.max(np.abs(s2 - q2)):.1e}")
        assert np.max(np.abs(s1 - q1)) < 6e-3 and np.max(np.abs(s2 - q2)) < 2.5e-2


@pytest.mark.filterwarnings("ignore::RuntimeWarning")    # the twin evaluates both branches of np.where
def test_compiled_series_increment_matches_numpy_twin_and_quadrature_form():
    """n_gl = 0 (exponential fit): the compiled increment against the NumPy twin to 1e-12 relative
    (observed 6e-16); the whole matrix within 2e-3 of its largest entry of the 64-point quadrature
    form (observed 3.7e-4 at omega / U = 0.6), the fit's accuracy."""
    lat = NonplanarLattice.from_panels(_tail(0.5)[0], n_gl=0)
    D = lat.aic_oscillatory(0.5, 0.6)
    Dr = lat.aic(0.5) + R.aic_increment(lat.P, lat.A, lat.B, lat.N, lat.dx, 0.5, 0.6, None, None)
    assert np.max(np.abs(D - Dr)) / np.max(np.abs(Dr)) < 1e-12
    Dg = lat.aic_oscillatory(0.5, 0.6, n_gl=64)
    err = np.max(np.abs(D - Dg)) / np.max(np.abs(Dg))
    print(f"series against quadrature {err:.1e}")
    assert err < 2e-3
    with pytest.raises(ValueError, match="n_gl"):
        NonplanarLattice.from_panels(_tail(0.5)[0], n_gl=8)
