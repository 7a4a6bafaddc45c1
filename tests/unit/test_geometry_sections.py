"""Unit tests of aerotsd.geometry.sections.

Tolerances: "exact" formulas are checked to 1e-12..1e-15 (round-off of a few flops); properties of
published sections are checked to the rounding of the published numbers (stated at each test).
"""

import numpy as np
import pytest

from aerotsd.geometry import (
    SECTIONS,
    SPEC_FORMS,
    GeometryError,
    Section,
    biconvex,
    flat_plate,
    load_table_section,
    naca4,
    naca65a,
    section_from_spec,
    table_section,
)

FINE = np.linspace(0.0, 1.0, 200_001)  # dx = 5e-6


# ------------------------------------------------------------------ NACA 4-digit
def test_naca0012_max_thickness_and_position():
    h = naca4("0012").half_thickness(FINE)
    # The 4-digit polynomial is a fit with max y_t = t/2 at x = 0.30 good to ~1e-5
    # (Abbott & von Doenhoff 1959 sec. 6.4); the closed-TE coefficient moves it by 5t*0.0021*0.3^4 ~ 5e-6.
    # 1e-4 is therefore a safe bound and 10x tighter than the 1e-3 of the brief.
    assert abs(h.max() - 0.06) < 1e-4
    # The maximum is flat (curvature ~ -0.5): a 1e-5 change in value moves it ~ 0.005 in x.
    assert abs(FINE[h.argmax()] - 0.30) < 0.01
    assert np.all(naca4("0012").camber(FINE) == 0.0)


def test_naca4_trailing_edge_closed_and_open():
    assert naca4("0012").half_thickness(1.0) == 0.0  # exactly closed
    # Open TE: 5 t (0.2969 - 0.1260 - 0.3516 + 0.2843 - 0.1015) = 5 t * 0.0021, round-off 1e-15
    assert naca4("0012", closed_te=False).half_thickness(1.0) == pytest.approx(5 * 0.12 * 0.0021, rel=1e-12)
    # Closed TE: positive just ahead of the TE and never negative
    h = naca4("0012").half_thickness(FINE)
    assert np.all(h >= 0.0) and h[-2] > 0.0


@pytest.mark.parametrize("code", ["0012", "0006", "2412"])
def test_naca4_leading_edge_radius(code):
    t = int(code[2:]) / 100
    x = 1e-6
    yt = naca4(code).half_thickness(x)
    # Near the nose y^2 = 2 r x (1 - O(sqrt x)): at x = 1e-6 the O(sqrt x) term is 0.08 %, and the
    # polynomial's radius (5*0.2969)^2/2 t^2 differs from the quoted 1.1019 t^2 by 0.02 %: 2 % is ample.
    r = yt**2 / (2 * x)
    assert r == pytest.approx(1.1019 * t**2, rel=0.02)
    assert np.isfinite(naca4(code).half_thickness(0.0)) and naca4(code).half_thickness(0.0) == 0.0


def test_naca2412_camber():
    cam = naca4("2412").camber(FINE)
    sec = naca4("2412")
    assert abs(sec.camber(0.4) - 0.02) < 1e-12  # exact formula: m at x = p
    assert cam.max() <= 0.02 + 1e-12
    assert abs(FINE[cam.argmax()] - 0.4) < 1e-12  # 0.4 lies on the grid
    assert sec.camber(0.0) == 0.0 and abs(sec.camber(1.0)) < 1e-15
    # Both parabolic arcs: the fore one is m/p^2 (2 p x - x^2)
    assert sec.camber(0.2) == pytest.approx(0.02 / 0.16 * (0.16 - 0.04), rel=1e-14)
    # Thickness is that of the 0012 (distribution independent of camber)
    np.testing.assert_array_equal(sec.half_thickness(FINE), naca4("0012").half_thickness(FINE))


@pytest.mark.parametrize("bad", ["012", "00120", "abcd", "2012", "0000", ""])
def test_naca4_bad_code(bad):
    with pytest.raises(GeometryError) as exc:
        naca4(bad)
    assert exc.value.field == "code" and "code" in str(exc.value)


# ------------------------------------------------------------------ NACA 65A
def _table():
    sec = naca65a(4.0)
    return sec.xc, sec.z_upper


def test_naca65a004_reproduces_table():
    x, h = _table()
    assert x.size == 26 and x[0] == 0.0 and x[-1] == 1.0
    np.testing.assert_allclose(naca65a(4).half_thickness(x), h, rtol=0, atol=1e-12)
    np.testing.assert_allclose(naca65a(4).camber(x), 0.0, rtol=0, atol=1e-15)
    # Spot values from the AGARD R-765 table as shipped
    assert h[list(x).index(0.4)] == 0.01997 and h[list(x).index(0.005)] == 0.00304


def test_naca65a0048_is_1p2_times_004():
    a, b = naca65a(4.0), naca65a(4.8)
    assert b.name == "NACA 65A004.8" and a.name == "NACA 65A004"
    # 4.8/4 rounds to the double nearest 1.2: the products agree to the last bit or one ulp
    np.testing.assert_allclose(b.half_thickness(FINE), 1.2 * a.half_thickness(FINE), rtol=1e-15, atol=0)
    np.testing.assert_allclose(a.scaled(1.2).half_thickness(FINE), b.half_thickness(FINE), rtol=1e-15, atol=0)


def test_naca65a004_max_thickness():
    h = naca65a(4).half_thickness(FINE)
    # The table's largest entry is 0.01997 (t/c 0.03994): 1e-3 covers the 5-digit table rounding.
    assert abs(2 * h.max() - 0.04) < 1e-3
    # Monotone interpolation: never above the largest table value, never negative
    assert h.max() <= 0.01997 + 1e-15 and h.min() >= 0.0


def test_naca65a_leading_edge_square_root():
    sec = naca65a(4)
    # Interpolation in s = sqrt(xc) makes h ~ a sqrt(xc) near the nose: h/sqrt(xc) tends to a finite,
    # non-zero limit. (Interpolating in xc would make it tend to 0.) Between 1e-12 and 1e-10 the ratio
    # changes only by the O(s) term of the cubic in s: < 1e-3 relative.
    r1 = sec.half_thickness(1e-10) / 1e-5
    r2 = sec.half_thickness(1e-12) / 1e-6
    assert r1 == pytest.approx(r2, rel=1e-3)
    # ... and is close to the ratio at the first table point, 0.00304/sqrt(0.005) = 0.0430 (10 %: the
    # end-slope estimate of the interpolant).
    assert r2 == pytest.approx(0.00304 / np.sqrt(0.005), rel=0.1)


def test_naca65a_rejects_bad_thickness():
    for bad in (0.0, -4, float("nan"), "four"):
        with pytest.raises(GeometryError) as exc:
            naca65a(bad)
        assert exc.value.field == "thickness_percent"


# ------------------------------------------------------------------ biconvex, flat plate
def test_biconvex_exact_parabola():
    t = 0.05
    sec = biconvex(t)
    np.testing.assert_allclose(sec.half_thickness(FINE), 2 * t * FINE * (1 - FINE), rtol=1e-15, atol=0)
    assert sec.half_thickness(0.5) == pytest.approx(t / 2, rel=1e-15)  # thickness t at mid-chord
    eps = 1e-8
    # LE slope d(h)/dx = 2t exactly; the one-sided difference is 2t(1 - eps): error 1e-8 + round-off
    assert (sec.half_thickness(eps) - sec.half_thickness(0.0)) / eps == pytest.approx(2 * t, rel=1e-7)
    assert np.all(sec.camber(FINE) == 0.0)


@pytest.mark.parametrize("bad", [0.0, 1.0, 5.0, -0.05, float("inf")])
def test_biconvex_rejects_bad_thickness(bad):
    with pytest.raises(GeometryError) as exc:
        biconvex(bad)
    assert exc.value.field == "thickness" and "0 < t < 1" in str(exc.value)


def test_flat_plate():
    sec = flat_plate()
    assert np.all(sec.half_thickness(FINE) == 0.0) and np.all(sec.camber(FINE) == 0.0)


# ------------------------------------------------------------------ user tables
def test_table_section_derives_camber_and_thickness():
    x = np.array([0.0, 0.1, 0.3, 0.6, 1.0])
    zu = np.array([0.0, 0.05, 0.07, 0.05, 0.0])
    zl = np.array([0.0, -0.02, -0.03, -0.02, 0.0])
    sec = table_section(x, zu, zl, name="mine")
    assert sec.name == "mine"
    np.testing.assert_allclose(sec.half_thickness(x), (zu - zl) / 2, rtol=0, atol=1e-15)
    np.testing.assert_allclose(sec.camber(x), (zu + zl) / 2, rtol=0, atol=1e-15)
    # Between points the interpolant stays within the neighbouring table values (monotone scheme)
    h = sec.half_thickness(FINE)
    assert h.min() >= 0.0 and h.max() <= 0.05 + 1e-15


@pytest.mark.parametrize(
    "x, zu, zl, field",
    [
        ([0.0, 0.5, 0.5, 1.0], [0, 1, 1, 0], [0, 0, 0, 0], "x"),  # not strictly increasing
        ([0.1, 0.5, 1.0], [0, 1, 0], [0, 0, 0], "x"),  # does not start at 0
        ([0.0, 0.5, 0.9], [0, 1, 0], [0, 0, 0], "x"),  # does not end at 1
        ([0.0, np.nan, 1.0], [0, 1, 0], [0, 0, 0], "x"),
        ([0.0, 0.5, 1.0], [0, np.inf, 0], [0, 0, 0], "z_upper"),
        ([0.0, 0.5, 1.0], [0, 1, 0], [0, 0], "z_lower"),  # wrong length
        ([0.0, 0.5, 1.0], [0, -0.1, 0], [0, 0, 0], "z_upper"),  # upper below lower
        ([0.0], [0], [0], "x"),
    ],
)
def test_table_section_validation(x, zu, zl, field):
    with pytest.raises(GeometryError) as exc:
        table_section(x, zu, zl)
    assert exc.value.field == field and str(exc.value).startswith(field)


def test_load_table_section_both_layouts(tmp_path):
    two = tmp_path / "sym.csv"
    two.write_text("# a comment\nx_over_c,half_thickness_over_c\n0,0\n0.5,0.03\n1,0\n")
    sec = load_table_section(two)
    assert sec.name == "sym"
    np.testing.assert_allclose(sec.half_thickness([0, 0.5, 1]), [0, 0.03, 0], atol=1e-15)
    three = tmp_path / "cam.csv"
    three.write_text("x,z_upper,z_lower\n0,0,0\n0.5,0.05,-0.01\n1,0,0\n")
    sec = load_table_section(three, name="cambered")
    assert sec.camber(0.5) == pytest.approx(0.02, abs=1e-15) and sec.name == "cambered"
    bad = tmp_path / "bad.csv"
    bad.write_text("x,thickness\n0,0\n1,0\n")
    with pytest.raises(GeometryError, match="header"):
        load_table_section(bad)


# ------------------------------------------------------------------ spec parser and registry
def test_section_from_spec_every_documented_form(tmp_path):
    (tmp_path / "foil.csv").write_text("x,z_upper,z_lower\n0,0,0\n0.5,0.04,-0.04\n1,0,0\n")
    cases = {
        "NACA 0012": naca4("0012"),
        "NACA 2412": naca4("2412"),
        "NACA 65A004": naca65a(4),
        "NACA 65A004.8": naca65a(4.8),
        "biconvex 5%": biconvex(0.05),
        "biconvex 0.05": biconvex(0.05),
        "flat plate": flat_plate(),
    }
    for spec, ref in cases.items():
        sec = section_from_spec(spec)
        assert type(sec) is type(ref) and sec.name == ref.name, spec
        np.testing.assert_array_equal(sec.half_thickness(FINE), ref.half_thickness(FINE))
        np.testing.assert_array_equal(sec.camber(FINE), ref.camber(FINE))
    sec = section_from_spec({"table": "foil.csv"}, base_dir=tmp_path)
    assert sec.half_thickness(0.5) == pytest.approx(0.04, abs=1e-15)
    sec = section_from_spec({"table": {"x": [0, 0.5, 1], "z_upper": [0, 0.04, 0], "z_lower": [0, -0.04, 0]}})
    assert sec.half_thickness(0.5) == pytest.approx(0.04, abs=1e-15)
    # Case and blanks do not matter
    assert section_from_spec("  naca   0012 ").name == "NACA 0012"
    assert section_from_spec("Biconvex 5.65 %").name == biconvex(0.0565).name


@pytest.mark.parametrize(
    "spec", ["NACA 23012", "NACA 65A204", "biconvex", "biconvex 5", "wedge", {"naca": "0012"}, 12, {"table": 3}]
)
def test_section_from_spec_rejects(spec):
    with pytest.raises(GeometryError) as exc:
        section_from_spec(spec, field="wing.root_section")
    assert exc.value.field == "wing.root_section"
    assert repr(spec) in str(exc.value)


def test_unknown_spec_lists_the_allowed_forms():
    with pytest.raises(GeometryError) as exc:
        section_from_spec("wedge 3%")
    msg = str(exc.value)
    assert exc.value.field == "section"
    for form in SPEC_FORMS:
        assert form.syntax in msg


def test_every_registered_kind_has_a_spec_form():
    kinds = {f.kind for f in SPEC_FORMS}
    assert kinds == set(SECTIONS), "every SECTIONS entry needs a SpecForm and vice versa"


@pytest.mark.parametrize(
    "form, spec", [(f, ex) for f in SPEC_FORMS for ex in f.examples], ids=lambda v: getattr(v, "kind", str(v))
)
def test_registry_examples_obey_the_section_contract(form, spec):
    assert form.parse(spec, None) is not None  # the example belongs to its own form
    sec = section_from_spec(spec)
    assert isinstance(sec, Section) and isinstance(sec.name, str)
    xc = FINE[:-1].reshape(-1, 1000)  # shape is preserved
    h, zc = sec.half_thickness(xc), sec.camber(xc)
    assert h.shape == xc.shape and zc.shape == xc.shape
    assert h.dtype == np.float64 and zc.dtype == np.float64
    assert np.all(np.isfinite(h)) and np.all(np.isfinite(zc))  # finite at the LE too
    assert np.all(h >= 0.0)
    outside = np.array([-1.0, -1e-12, 1.0 + 1e-12, 2.0])
    assert np.all(sec.half_thickness(outside) == 0.0) and np.all(sec.camber(outside) == 0.0)
    assert np.isnan(sec.half_thickness(np.nan))
    # scaled(): thickness x factor, camber unchanged, original untouched
    s2 = sec.scaled(2.0)
    np.testing.assert_allclose(s2.half_thickness(xc), 2.0 * h, rtol=1e-15, atol=0)
    np.testing.assert_array_equal(s2.camber(xc), zc)
    np.testing.assert_array_equal(sec.half_thickness(xc), h)


def test_scaled_rejects_negative():
    with pytest.raises(GeometryError) as exc:
        naca4("0012").scaled(-1.0)
    assert exc.value.field == "factor"
