"""Unit tests of aerotsd.geometry.surface (LiftingSurface, ControlSurface).

The quantities are closed-form combinations of planform and section values: checked to round-off
(1e-14 relative or absolute on O(1) lengths) unless stated.
"""

import numpy as np
import pytest

from aerotsd.geometry import (
    ControlSurface,
    GeometryError,
    LiftingSurface,
    Planform,
    agard445_planform,
    biconvex,
    flat_plate,
    naca4,
    naca65a,
)

XC = np.linspace(0.0, 1.0, 101)


@pytest.fixture
def wing():
    return Planform.trapezoid(2.0, 1.0, 4.0, sweep_le_deg=30.0)


def test_biconvex_root_to_tip_blends_linearly(wing):
    surf = LiftingSurface(wing, biconvex(0.0565), tip_section=biconvex(0.04))
    y = np.linspace(0.0, wing.semispan, 9)[:, None]
    zu, zl = surf.surface_z(XC[None, :], y)
    assert zu.shape == (9, 101)
    eta = y / wing.semispan
    t = 0.0565 + (0.04 - 0.0565) * eta  # t/c linear from root to tip
    expected = wing.chord_at(y) * 2 * t * XC * (1 - XC)
    np.testing.assert_allclose(zu, expected, rtol=1e-14, atol=1e-16)
    np.testing.assert_allclose(zl, -expected, rtol=1e-14, atol=1e-16)
    # Root and tip are exactly the root and tip sections
    np.testing.assert_allclose(
        surf.surface_z(XC, 0.0)[0], 2.0 * biconvex(0.0565).half_thickness(XC), rtol=1e-15, atol=0
    )
    np.testing.assert_allclose(
        surf.surface_z(XC, wing.semispan)[0], 1.0 * biconvex(0.04).half_thickness(XC), rtol=1e-15, atol=0
    )


def test_incidence_and_twist_rotate_about_the_axis(wing):
    surf = LiftingSurface(wing, flat_plate(), twist_deg=(1.0, -2.0), incidence_deg=3.0, twist_axis=0.4)
    y = np.array([0.0, 1.0, 4.0])[:, None]
    zu, zl = surf.surface_z(XC[None, :], y)
    theta = np.radians(3.0 + 1.0 + (-2.0 - 1.0) * y / 4.0)
    x = wing.x_at(XC[None, :], y)
    x_axis = wing.x_at(0.4, y)
    np.testing.assert_allclose(zu, -theta * (x - x_axis), rtol=0, atol=1e-14)
    np.testing.assert_array_equal(zu, zl)
    # Nose up: the leading edge rises, the trailing edge drops (theta > 0 at all three stations)
    assert np.all(zu[:, 0] > 0) and np.all(zu[:, -1] < 0)
    assert np.all(surf.surface_z(0.4, y.ravel())[0] == 0.0)  # the axis does not move
    np.testing.assert_allclose(surf.theta(4.0), np.radians(1.0), rtol=1e-15)


def test_thickness_camber_and_rotation_superpose(wing):
    sec = naca4("2412")
    base = LiftingSurface(wing, sec)
    rot = LiftingSurface(wing, sec, incidence_deg=2.0)
    y = 1.5
    c = wing.chord_at(y)
    zu0, zl0 = base.surface_z(XC, y)
    np.testing.assert_allclose(zu0, c * (sec.camber(XC) + sec.half_thickness(XC)), rtol=1e-15, atol=0)
    np.testing.assert_allclose(zl0, c * (sec.camber(XC) - sec.half_thickness(XC)), rtol=1e-15, atol=0)
    zu, zl = rot.surface_z(XC, y)
    np.testing.assert_allclose(zu - zu0, -np.radians(2.0) * (XC - 0.25) * c, rtol=0, atol=1e-15)
    np.testing.assert_allclose(zu - zl, zu0 - zl0, rtol=0, atol=1e-15)


def test_section_part_is_zero_off_the_surface(wing):
    surf = LiftingSurface(wing, naca65a(4))
    zu, zl = surf.surface_z(np.array([-0.1, 1.1, 0.5, 0.5]), np.array([1.0, 1.0, -0.1, 4.1]))
    assert np.all(zu == 0.0) and np.all(zl == 0.0)
    zu, zl = surf.surface_z(0.0, 1.0)
    assert np.isfinite(zu) and zu == 0.0  # finite at the round leading edge


def test_agard445_root_thickness():
    p = agard445_planform()
    surf = LiftingSurface(p, "NACA 65A004")  # a spec string is accepted
    xc = np.linspace(0, 1, 20001)
    zu, zl = surf.surface_z(xc, 0.0)
    # 4 % of the 0.5587 m root chord. The table's maximum t/c is 0.03994 (0.15 % low, 5-digit
    # rounding), so 2e-3 relative: the table, not the code, sets this tolerance.
    assert (zu - zl).max() == pytest.approx(0.04 * 0.5587, rel=2e-3)


def test_control_shape(wing):
    flap = ControlSurface("flap", 0.7, 1.0, 3.0)
    surf = LiftingSurface(wing, naca4("0012"), control_surfaces=(flap,))
    y = np.array([0.5, 1.0, 2.0, 3.0, 3.5])[:, None]
    z = surf.control_shape("flap", XC[None, :], y)
    c = wing.chord_at(y)
    inside = (y >= 1.0) & (y <= 3.0)
    # Zero ahead of (and on) the hinge and outside the span
    assert np.all(z[:, XC <= 0.7] == 0.0)
    assert np.all(z[~inside[:, 0], :] == 0.0)
    # Behind the hinge: -(x - x_hinge), i.e. dz/dx = -1 (TE down for a positive rotation)
    aft = XC > 0.7
    np.testing.assert_allclose(z[inside[:, 0]][:, aft], (-(XC[aft] - 0.7) * c)[inside[:, 0]], rtol=0, atol=1e-15)
    x = wing.x_at(XC[None, :], y)
    slope = np.diff(z[2, aft]) / np.diff(x[2, aft])
    np.testing.assert_allclose(slope, -1.0, rtol=1e-12)
    assert z[2, -1] < 0.0


def test_control_shape_tapered_hinge_fraction(wing):
    tab = ControlSurface("aileron", (0.6, 0.8), 2.0, 4.0)
    surf = LiftingSurface(wing, flat_plate(), control_surfaces=(tab,))
    np.testing.assert_allclose(tab.hinge_fraction_at([2.0, 3.0, 4.0]), [0.6, 0.7, 0.8], rtol=1e-15)
    z = surf.control_shape("aileron", XC, 3.0)
    assert np.all(z[XC <= 0.7] == 0.0)
    np.testing.assert_allclose(z[XC > 0.7], -(XC[XC > 0.7] - 0.7) * wing.chord_at(3.0), rtol=1e-13)


def test_contains(wing):
    surf = LiftingSurface(wing, flat_plate())
    m = surf.contains(np.array([-0.01, 0.0, 0.5, 1.0, 1.01]), np.array([[0.0], [4.0], [4.01], [-0.01]]))
    assert m.shape == (4, 5) and m.dtype == bool
    np.testing.assert_array_equal(m[:2], [[False, True, True, True, False]] * 2)
    assert not m[2:].any()


def test_defaults_and_immutability(wing):
    surf = LiftingSurface(wing, "NACA 0012")
    assert surf.tip_section is None and surf.twist_deg == (0.0, 0.0) and surf.incidence_deg == 0.0
    assert surf.twist_axis == 0.25 and surf.control_surfaces == ()
    with pytest.raises(AttributeError):
        surf.incidence_deg = 1.0


@pytest.mark.parametrize(
    "kwargs, field",
    [
        (dict(root_section="wedge"), "root_section"),
        (dict(root_section=3.0), "root_section"),
        (dict(tip_section="NACA 65A204"), "tip_section"),
        (dict(twist_deg=(1.0,)), "twist_deg"),
        (dict(twist_deg=(1.0, np.nan)), "twist_deg"),
        (dict(incidence_deg="up"), "incidence_deg"),
        (
            dict(control_surfaces=(ControlSurface("f", 0.7, 0.0, 1.0), ControlSurface("f", 0.8, 1.0, 2.0))),
            "control_surfaces",
        ),
        (dict(control_surfaces=(ControlSurface("f", 0.7, 0.0, 5.0),)), "control_surfaces"),
    ],
)
def test_lifting_surface_validation(wing, kwargs, field):
    kwargs = {"root_section": flat_plate(), **kwargs}
    with pytest.raises(GeometryError) as exc:
        LiftingSurface(wing, **kwargs)
    assert exc.value.field == field and field in str(exc.value)


@pytest.mark.parametrize(
    "args, field",
    [
        (("", 0.7, 0.0, 1.0), "name"),
        (("f", 1.0, 0.0, 1.0), "hinge_fraction"),
        (("f", (0.7, -0.1), 0.0, 1.0), "hinge_fraction"),
        (("f", (0.7, 0.8, 0.9), 0.0, 1.0), "hinge_fraction"),
        (("f", 0.7, -1.0, 1.0), "y_start"),
        (("f", 0.7, 1.0, 1.0), "y_end"),
    ],
)
def test_control_surface_validation(args, field):
    with pytest.raises(GeometryError) as exc:
        ControlSurface(*args)
    assert exc.value.field == field


def test_unknown_control_surface_lists_the_names(wing):
    surf = LiftingSurface(wing, flat_plate(), control_surfaces=(ControlSurface("flap", 0.7, 0.0, 1.0),))
    with pytest.raises(GeometryError) as exc:
        surf.control_shape("rudder", XC, 0.5)
    assert exc.value.field == "name" and "flap" in str(exc.value)
