"""ISA 1976 (aerotsd.atmosphere) against the published U.S. Standard Atmosphere 1976 tables."""

import math

import pytest

from aerotsd.atmosphere import (A0, KNOT, P0, RHO0, altitude_from_density, altitude_from_pressure,
                                equivalent_airspeed, isa)

# U.S. Standard Atmosphere 1976 (NOAA-S/T 76-1562), Table I (geometric altitude): T (K), p (Pa),
# rho (kg/m^3), a (m/s), printed to 5-6 significant digits
TABLE = [
    (0.0, 288.150, 1.01325e5, 1.2250, 340.294),
    (1000.0, 281.651, 8.98763e4, 1.1117, 336.435),
    (5000.0, 255.676, 5.40482e4, 0.73643, 320.545),
    (10000.0, 223.252, 2.64999e4, 0.41351, 299.532),
    (11000.0, 216.774, 2.26999e4, 0.36480, 295.154),
    (20000.0, 216.650, 5.52929e3, 0.088910, 295.069),
    (30000.0, 226.509, 1.19703e3, 0.018410, 301.709),
    (50000.0, 270.650, 7.97790e1, 1.0269e-3, 329.799),
]


@pytest.mark.parametrize("z, T, p, rho, a", TABLE)
def test_isa_matches_the_1976_table(z, T, p, rho, a):
    """T, p, rho, a to the table's printed digits: 2e-5 relative for T and a (6 digits), 5e-5 for
    p and rho (5 digits: half a unit in the last place is up to 5e-5 of 1.0269)."""
    at = isa(z)
    assert at.temperature_k == pytest.approx(T, rel=2e-5)
    assert at.speed_of_sound_m_s == pytest.approx(a, rel=2e-5)
    assert at.pressure_pa == pytest.approx(p, rel=5e-5)
    assert at.density_kg_m3 == pytest.approx(rho, rel=5e-5)


@pytest.mark.parametrize("z", [-2000.0, 0.0, 3456.7, 11000.0, 15000.0, 25000.0, 47500.0, 80000.0])
def test_inverse_altitudes(z):
    """altitude_from_pressure is the exact inverse (1e-6 m); altitude_from_density to 1e-4 m."""
    at = isa(z)
    assert altitude_from_pressure(at.pressure_pa) == pytest.approx(z, abs=1e-6)
    assert altitude_from_density(at.density_kg_m3) == pytest.approx(z, abs=1e-4)


def test_sea_level_constants_and_eas():
    assert (P0, round(RHO0, 4), round(A0, 3)) == (101325.0, 1.225, 340.294)
    at = isa(10000.0)
    eas = float(equivalent_airspeed(200.0, at.density_kg_m3))
    assert eas == pytest.approx(200.0 * math.sqrt(at.density_kg_m3 / RHO0), rel=1e-15)
    assert KNOT == pytest.approx(0.514444, rel=1e-6)


def test_out_of_range_names_the_field():
    with pytest.raises(ValueError, match="altitude"):
        isa(90000.0)
    with pytest.raises(ValueError, match="pressure"):
        altitude_from_pressure(2.0e5)
