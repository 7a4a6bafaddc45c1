"""Unit tests of aerotsd.geometry.planform.

Exact geometric identities are checked to round-off (1e-12 relative); published AGARD 445.6 numbers
to the rounding with which they are published (stated at each assertion).
"""

import math
import tomllib
from importlib.resources import files

import numpy as np
import pytest

from aerotsd.geometry import GeometryError, Planform, agard445_planform, f5_wing_planform


def _agard_toml():
    return tomllib.loads(files("aerotsd").joinpath("data/agard445/planform.toml").read_text())


# ------------------------------------------------------------------ AGARD 445.6
def test_agard445_planform_properties():
    p = agard445_planform()
    d = _agard_toml()
    assert p.semispan == d["semispan"]
    np.testing.assert_array_equal(p.chord, [d["root_chord"], d["tip_chord"]])
    # Trapezoid area, exact up to round-off
    assert p.area == pytest.approx(0.5 * (0.5587 + 0.3682) * 0.762, rel=1e-14)
    # Yates (1987) gives 1.644 (3 decimals; it also quotes 1.65): computed 1.6442
    assert abs(p.panel_aspect_ratio - 1.644) <= 0.002
    assert p.aspect_ratio == pytest.approx(2 * p.panel_aspect_ratio, rel=1e-15)  # full span = 2 x panel
    assert abs(p.taper_ratio - d["taper_ratio"]) <= 0.0005  # 0.659 published to 3 decimals
    # Quarter-chord sweep 45 deg; the chords and offset are given to 0.1 mm (0.01 deg of sweep),
    # they give 44.992 deg; 0.1 deg is the tolerance of the brief.
    assert abs(p.sweep_deg(0.25) - 45.0) <= 0.1
    assert abs(p.sweep_le_deg() - 46.73) <= 0.005  # derived value, rounded to 0.01 deg
    assert abs(p.sweep_deg(0.5) - d["sweep_half_chord_deg"]) <= 0.01  # 43.15, rounded to 0.01 deg
    assert abs(p.sweep_deg(1.0) - d["sweep_te_deg"]) <= 0.05  # 39.1, rounded to 0.1 deg


# ------------------------------------------------------------------ F-5 and from_aspect_ratio
@pytest.mark.parametrize("root_chord", [1.0, 0.6])
def test_f5_wing_from_aspect_ratio(root_chord):
    p = f5_wing_planform(root_chord)
    # Constructed from these numbers: equal to round-off
    assert p.aspect_ratio == pytest.approx(3.16, rel=1e-13)
    assert p.taper_ratio == pytest.approx(0.28, rel=1e-13)
    assert p.sweep_le_deg() == pytest.approx(31.9, rel=1e-13)
    assert p.chord[0] == root_chord and p.x_le[0] == 0.0
    assert p.semispan == pytest.approx(3.16 * 1.28 / 4 * root_chord, rel=1e-15)


def test_trapezoid_sweep_options_agree():
    cr, ct, s = 2.0, 1.0, 3.0
    a = Planform.trapezoid(cr, ct, s, sweep_deg_at=(0.25, 30.0))
    assert a.sweep_deg(0.25) == pytest.approx(30.0, rel=1e-13)
    b = Planform.trapezoid(cr, ct, s, sweep_le_deg=a.sweep_le_deg())
    c = Planform.trapezoid(cr, ct, s, tip_le_x=a.x_le[1])
    np.testing.assert_allclose(b.x_le, a.x_le, rtol=1e-14)
    np.testing.assert_array_equal(c.x_le, a.x_le)
    assert Planform.trapezoid(cr, ct, s).sweep_le_deg() == 0.0  # no sweep given: unswept LE
    d = Planform.trapezoid(cr, ct, s, sweep_le_deg=10.0, x_le_root=0.5)
    assert d.x_le[0] == 0.5 and d.sweep_le_deg() == pytest.approx(10.0, rel=1e-13)


def test_trapezoid_rejects_conflicting_or_bad_sweep():
    with pytest.raises(GeometryError) as exc:
        Planform.trapezoid(1.0, 0.5, 2.0, sweep_le_deg=10.0, tip_le_x=0.3)
    assert exc.value.field == "tip_le_x"
    with pytest.raises(GeometryError) as exc:
        Planform.trapezoid(1.0, 0.5, 2.0, sweep_le_deg=90.0)
    assert exc.value.field == "sweep_le_deg"
    with pytest.raises(GeometryError) as exc:
        Planform.trapezoid(-1.0, 0.5, 2.0)
    assert exc.value.field == "root_chord"
    with pytest.raises(GeometryError) as exc:
        Planform.from_aspect_ratio(3.0, 0.0, 20.0)
    assert exc.value.field == "taper_ratio"


def test_trapezoid_mean_aerodynamic_chord():
    cr, lam = 2.0, 0.4
    p = Planform.trapezoid(cr, lam * cr, 5.0, sweep_le_deg=35.0)
    # Classical trapezoid MAC (2/3) c_r (1 + l + l^2) / (1 + l), round-off only
    assert p.mean_aerodynamic_chord == pytest.approx(2 / 3 * cr * (1 + lam + lam**2) / (1 + lam), rel=1e-14)


# ------------------------------------------------------------------ cranked planform
@pytest.fixture
def cranked():
    # Two panels: LE slopes 0.5 then 1.0, chord slopes -0.5 then -0.5
    return Planform(y=[0.0, 1.0, 3.0], x_le=[0.0, 0.5, 2.5], chord=[2.0, 1.5, 0.5])


def test_cranked_values_and_panel_slopes(cranked):
    p = cranked
    y = np.array([0.0, 0.5, 1.0, 2.0, 3.0])
    np.testing.assert_allclose(p.x_le_at(y), [0.0, 0.25, 0.5, 1.5, 2.5], rtol=0, atol=1e-15)
    np.testing.assert_allclose(p.chord_at(y), [2.0, 1.75, 1.5, 1.0, 0.5], rtol=0, atol=1e-15)
    np.testing.assert_array_equal(p.x_le_at(p.y), p.x_le)  # exact at the stations, tip included
    np.testing.assert_array_equal(p.chord_at(p.y), p.chord)
    # Derivatives are panel slopes; at the kink y = 1 the outboard panel's; at the tip the last panel's
    np.testing.assert_array_equal(p.dx_le_dy(y), [0.5, 0.5, 1.0, 1.0, 1.0])
    np.testing.assert_array_equal(p.dchord_dy(y), [-0.5] * 5)
    # ... and equal the difference quotient of the values inside each panel (round-off 1e-15)
    for a, b in ((0.1, 0.9), (1.2, 2.8)):
        assert p.dx_le_dy(a) == pytest.approx((p.x_le_at(b) - p.x_le_at(a)) / (b - a), rel=1e-13)
    assert p.sweep_le_deg(0) == pytest.approx(math.degrees(math.atan(0.5)), rel=1e-14)
    assert p.sweep_le_deg(1) == pytest.approx(45.0, rel=1e-14)
    assert p.sweep_deg(1.0, panel=1) == pytest.approx(math.degrees(math.atan(0.5)), rel=1e-14)
    with pytest.raises(GeometryError) as exc:
        p.sweep_le_deg(2)
    assert exc.value.field == "panel"


def test_cranked_integrals(cranked):
    p = cranked
    assert p.area == pytest.approx(0.5 * (2.0 + 1.5) * 1.0 + 0.5 * (1.5 + 0.5) * 2.0, rel=1e-15)
    # MAC = (1/S) int c^2 dy, against a composite Simpson rule (exact for quadratics on each panel)
    yy = np.concatenate([np.linspace(0, 1, 11), np.linspace(1, 3, 21)[1:]])
    c2 = p.chord_at(yy) ** 2
    simpson = 0.0
    for seg in (slice(0, 11), slice(10, 31)):
        y_s, f_s = yy[seg], c2[seg]
        h = y_s[1] - y_s[0]
        simpson += h / 3 * (f_s[0] + f_s[-1] + 4 * f_s[1:-1:2].sum() + 2 * f_s[2:-1:2].sum())
    assert p.mean_aerodynamic_chord == pytest.approx(simpson / p.area, rel=1e-13)
    assert p.aspect_ratio == pytest.approx(2 * 3.0**2 / p.area, rel=1e-15)
    assert p.taper_ratio == 0.25


def test_vectorised_shapes_and_extrapolation(cranked):
    y = np.linspace(-0.5, 3.5, 12).reshape(3, 4)
    for f in (cranked.x_le_at, cranked.chord_at, cranked.dx_le_dy, cranked.dchord_dy, cranked.x_te_at):
        out = f(y)
        assert out.shape == y.shape and out.dtype == np.float64
    # Outside [0, s] the root/tip panels continue linearly
    assert cranked.x_le_at(-0.5) == pytest.approx(-0.25, abs=1e-15)
    assert cranked.x_le_at(3.5) == pytest.approx(3.0, abs=1e-15)
    x = cranked.x_at(np.array([[0.0], [0.25], [1.0]]), np.array([0.0, 2.0]))
    np.testing.assert_allclose(x, [[0.0, 1.5], [0.5, 1.75], [2.0, 2.5]], atol=1e-15)


def test_scaled(cranked):
    q = cranked.scaled(2.0)
    np.testing.assert_array_equal(q.y, 2 * cranked.y)
    assert q.area == pytest.approx(4 * cranked.area, rel=1e-15)
    assert q.aspect_ratio == pytest.approx(cranked.aspect_ratio, rel=1e-15)
    assert q.sweep_le_deg(1) == pytest.approx(cranked.sweep_le_deg(1), rel=1e-15)
    with pytest.raises(GeometryError) as exc:
        cranked.scaled(0.0)
    assert exc.value.field == "factor"


def test_arrays_are_read_only_copies():
    y = np.array([0.0, 1.0])
    p = Planform(y=y, x_le=[0.0, 0.2], chord=[1.0, 0.5])
    y[1] = 5.0
    assert p.semispan == 1.0
    with pytest.raises(ValueError):
        p.chord[0] = 3.0


# ------------------------------------------------------------------ validation
@pytest.mark.parametrize(
    "kwargs, field, words",
    [
        (dict(y=[0.0, 1.0], x_le=[0.0, 0.2], chord=[1.0, -0.1]), "chord", "> 0"),
        (dict(y=[0.0, 1.0], x_le=[0.0, 0.2], chord=[1.0, 0.0]), "chord", "> 0"),
        (dict(y=[0.0, 1.0, 1.0], x_le=[0, 0, 0], chord=[1, 1, 1]), "y", "strictly increasing"),
        (dict(y=[0.0, 2.0, 1.0], x_le=[0, 0, 0], chord=[1, 1, 1]), "y", "strictly increasing"),
        (dict(y=[0.0, 1.0], x_le=[0.0, np.nan], chord=[1.0, 0.5]), "x_le", "finite"),
        (dict(y=[0.0, np.nan], x_le=[0.0, 0.0], chord=[1.0, 0.5]), "y", "finite"),
        (dict(y=[0.1, 1.0], x_le=[0.0, 0.2], chord=[1.0, 0.5]), "y", "y[0] = 0"),
        (dict(y=[0.0, 1.0], x_le=[0.0, 0.2, 0.3], chord=[1.0, 0.5]), "x_le", "one value per y station"),
        (dict(y=[0.0], x_le=[0.0], chord=[1.0]), "y", "at least 2"),
        (dict(y=[[0.0, 1.0]], x_le=[0.0, 0.2], chord=[1.0, 0.5]), "y", "1-D"),
        (dict(y=[0.0, 1.0], x_le=[0.0, 0.2], chord=["a", 0.5]), "chord", "finite numbers"),
    ],
)
def test_planform_validation_names_the_field(kwargs, field, words):
    with pytest.raises(GeometryError) as exc:
        Planform(**kwargs)
    assert exc.value.field == field
    assert str(exc.value).startswith(f"{field}:") and words in str(exc.value)
    assert isinstance(exc.value, ValueError)
