"""Coefficients of the TSD equation and of the time differencing, each with its source.

TSD conservation form (seed eq. 1; Batina, J. Aircraft 25(7) 1988)::

    d/dt(-A phi_t - B phi_x) + d/dx(E phi_x + F phi_x^2 + G phi_y^2)
        + d/dy(phi_y + H phi_x phi_y) + d/dz(phi_z) = 0

with A = M^2, B = 2 M^2, E = 1 - M^2. The seed prints f2 = phi_y (1 + H phi_y); the correct
NASA Ames form is phi_y (1 + H phi_x) (notes §1.2: only that form yields G and H below).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np


@dataclass(frozen=True)
class TSDCoefficients:
    mach: float
    gamma: float
    A: float
    B: float
    E: float
    F: float
    G: float
    H: float
    name: str

    @property
    def u_star(self) -> float:
        """Sonic perturbation velocity u* = -E/(2F) = (1-M^2)/((gamma+1) M^2) (notes §1.3)."""
        return -self.E / (2.0 * self.F)

    @property
    def cp_star(self) -> float:
        """TSD critical pressure coefficient Cp* = -2 u*."""
        return -2.0 * self.u_star


def _base(mach: float, gamma: float) -> dict:
    if not np.isfinite(mach) or mach <= 0.0:
        raise ValueError(f"flow.mach: must be a finite number > 0, got {mach}")
    if not 1.0 < gamma < 2.0:
        raise ValueError(f"flow.gamma: must lie in (1, 2), got {gamma}")
    return dict(mach=mach, gamma=gamma, A=mach**2, B=2.0 * mach**2, E=1.0 - mach**2)


def nasa_ames(mach: float, gamma: float = 1.4) -> TSDCoefficients:
    """NASA Ames coefficients (seed section II.A; derivation notes §1.2)."""
    b = _base(mach, gamma)
    m2 = mach**2
    return TSDCoefficients(**b, F=-0.5 * (gamma + 1.0) * m2, G=0.5 * (gamma - 3.0) * m2,
                           H=-(gamma - 1.0) * m2, name="nasa_ames")


def classical(mach: float, gamma: float = 1.4) -> TSDCoefficients:
    """Classical TSD: G = H = 0 (e.g. the linear-in-crossflow form of LTRAN/early XTRAN3S)."""
    b = _base(mach, gamma)
    return TSDCoefficients(**b, F=-0.5 * (gamma + 1.0) * mach**2, G=0.0, H=0.0, name="classical")


def custom(mach: float, F: float, G: float, H: float, gamma: float = 1.4) -> TSDCoefficients:
    """User-chosen nonlinear coefficients (F < 0 required for the Engquist-Osher split)."""
    if not F < 0.0:
        raise ValueError(f"flow.coefficients.F: must be < 0 (concave flux), got {F}")
    return TSDCoefficients(**_base(mach, gamma), F=F, G=G, H=H, name="custom")


COEFFICIENT_SETS = {"nasa_ames": nasa_ames, "classical": classical}


@dataclass(frozen=True)
class TimeScheme:
    """Backward-difference time derivatives (notes §3.1).

    ct, ctt: coefficients of phi^{n+1}, phi^n, phi^{n-1}, phi^{n-2} in dt*phi_t and dt^2*phi_tt.
    """

    order: int
    ct: np.ndarray
    ctt: np.ndarray


TIME_SCHEMES = {
    # first order: D_t = (phi^{n+1} - phi^n)/dt, D_tt = (phi^{n+1} - 2 phi^n + phi^{n-1})/dt^2
    1: TimeScheme(1, np.array([1.0, -1.0, 0.0, 0.0]), np.array([1.0, -2.0, 1.0, 0.0])),
    # second order backward: D_t = (3, -4, 1)/(2 dt); D_tt = (2, -5, 4, -1)/dt^2
    2: TimeScheme(2, np.array([1.5, -2.0, 0.5, 0.0]), np.array([2.0, -5.0, 4.0, -1.0])),
}
