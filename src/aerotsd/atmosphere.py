"""The U.S. Standard Atmosphere 1976 (ISA) up to 86 km geometric altitude, and its inverse.

Temperature is piecewise linear in geopotential altitude H (layers below); pressure follows from
hydrostatics, p = p_b (T_b / T)^(g0 / (R L)) in a layer with lapse rate L, p = p_b exp(-g0 (H - H_b)
/ (R T_b)) in an isothermal one; density rho = p / (R T), speed of sound a = sqrt(gamma R T).
Geopotential H = r0 z / (r0 + z) from geometric altitude z. Constants: NOAA/NASA/USAF, U.S. Standard
Atmosphere 1976 (NOAA-S/T 76-1562), Tables 1-4: g0 = 9.80665 m/s^2, R = R* / M0 = 8.31432 /
0.0289644 J/(kg K), r0 = 6 356 766 m, gamma = 1.4, sea level 288.15 K and 101 325 Pa.

Equivalent air speed EAS = V sqrt(rho / rho0) (rho0 the sea-level density); knots are 1852 m / 3600 s.
Everything is SI (m, K, Pa, kg/m^3, m/s); altitudes are geometric unless named geopotential.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

__all__ = ["G0", "R_AIR", "GAMMA", "R_EARTH", "T0", "P0", "RHO0", "A0", "KNOT", "Atmosphere", "isa",
           "altitude_from_pressure", "altitude_from_density", "equivalent_airspeed", "Z_MAX"]

G0 = 9.80665
R_AIR = 8.31432 / 0.0289644
GAMMA = 1.4
R_EARTH = 6356766.0
T0 = 288.15
P0 = 101325.0
RHO0 = P0 / (R_AIR * T0)
A0 = math.sqrt(GAMMA * R_AIR * T0)
KNOT = 1852.0 / 3600.0

#: base geopotential altitude (m) and lapse rate (K/m) of each layer (US 1976, Table 4)
_H_BASE = np.array([0.0, 11000.0, 20000.0, 32000.0, 47000.0, 51000.0, 71000.0, 84852.0])
_LAPSE = np.array([-6.5e-3, 0.0, 1.0e-3, 2.8e-3, 0.0, -2.8e-3, -2.0e-3])


def _bases():
    T, p = [T0], [P0]
    for i, L in enumerate(_LAPSE):
        dH = _H_BASE[i + 1] - _H_BASE[i]
        Tb, pb = T[-1], p[-1]
        if L == 0.0:
            p.append(pb * math.exp(-G0 * dH / (R_AIR * Tb)))
        else:
            p.append(pb * (Tb / (Tb + L * dH)) ** (G0 / (R_AIR * L)))
        T.append(Tb + L * dH)
    return np.array(T), np.array(p)


_T_BASE, _P_BASE = _bases()
#: highest geometric altitude of the model (86 km)
Z_MAX = R_EARTH * _H_BASE[-1] / (R_EARTH - _H_BASE[-1])


@dataclass(frozen=True)
class Atmosphere:
    """The standard atmosphere at one geometric altitude (m)."""

    altitude_m: float
    temperature_k: float
    pressure_pa: float
    density_kg_m3: float
    speed_of_sound_m_s: float


def _check_z(z: float) -> float:
    z = float(z)
    if not (math.isfinite(z) and -5000.0 <= z <= Z_MAX):
        raise ValueError(f"altitude: must be within -5000 .. {Z_MAX:.0f} m (ISA 1976), got {z}")
    return z


def isa(altitude_m: float) -> Atmosphere:
    """The ISA 1976 at geometric altitude ``altitude_m`` (-5 km to 86 km; below 0 the first layer
    is extended)."""
    z = _check_z(altitude_m)
    H = R_EARTH * z / (R_EARTH + z)
    i = int(np.clip(np.searchsorted(_H_BASE, H, side="right") - 1, 0, _LAPSE.size - 1))
    L, Tb, pb, dH = _LAPSE[i], _T_BASE[i], _P_BASE[i], H - _H_BASE[i]
    T = Tb + L * dH
    p = pb * math.exp(-G0 * dH / (R_AIR * Tb)) if L == 0.0 else pb * (Tb / T) ** (G0 / (R_AIR * L))
    return Atmosphere(altitude_m=z, temperature_k=float(T), pressure_pa=float(p), density_kg_m3=float(p / (R_AIR * T)),
                      speed_of_sound_m_s=math.sqrt(GAMMA * R_AIR * T))


def altitude_from_pressure(pressure_pa: float) -> float:
    """Geometric altitude (m) at which the ISA pressure is ``pressure_pa`` (exact inverse per layer)."""
    p = float(pressure_pa)
    p_top = isa(Z_MAX).pressure_pa
    p_bot = isa(-5000.0).pressure_pa
    if not (math.isfinite(p) and p_top <= p <= p_bot):
        raise ValueError(f"pressure: must be within {p_top:.4g} .. {p_bot:.6g} Pa (ISA 1976 from -5 to 86 km), got {p}")
    i = int(np.clip(np.searchsorted(-_P_BASE, -p, side="right") - 1, 0, _LAPSE.size - 1))
    L, Tb, pb = _LAPSE[i], _T_BASE[i], _P_BASE[i]
    if L == 0.0:
        H = _H_BASE[i] - R_AIR * Tb / G0 * math.log(p / pb)
    else:
        H = _H_BASE[i] + Tb / L * ((p / pb) ** (-R_AIR * L / G0) - 1.0)
    return float(R_EARTH * H / (R_EARTH - H))


def altitude_from_density(density: float, tol: float = 1e-12) -> float:
    """Geometric altitude (m) at which the ISA density is ``density`` (density decreases
    monotonically with altitude; bisection to ``tol`` relative in density)."""
    rho = float(density)
    lo, hi = -5000.0, Z_MAX
    r_lo, r_hi = isa(lo).density_kg_m3, isa(hi).density_kg_m3
    if not (math.isfinite(rho) and r_hi <= rho <= r_lo):
        raise ValueError(f"density: must be within {r_hi:.4g} .. {r_lo:.5g} kg/m^3 (ISA 1976), got {rho}")
    for _ in range(200):
        mid = 0.5 * (lo + hi)
        r = isa(mid).density_kg_m3
        if abs(r - rho) <= tol * rho:
            return mid
        lo, hi = (mid, hi) if r > rho else (lo, mid)
    return 0.5 * (lo + hi)


def equivalent_airspeed(velocity, density):
    """EAS = V sqrt(rho / rho0) in m/s (divide by KNOT for KEAS)."""
    return np.asarray(velocity, float) * np.sqrt(np.asarray(density, float) / RHO0)
