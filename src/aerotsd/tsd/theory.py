"""Exact linear 2-D unsteady aerodynamics of an oscillating flat plate, for verification.

Both functions return cl/alpha and cm/alpha (moment about the quarter chord, nose up) of a flat
plate pitching about x/b = ``a`` (a = -1 leading edge, +1 trailing edge), alpha = alpha0 e^{ikt},
reduced frequency k = omega b / U on the semichord b.

* :func:`theodorsen_pitch` incompressible flow (Theodorsen, NACA Report 496, 1935).
* :func:`possio_pitch` subsonic compressible flow: Possio's integral equation (Possio, 1938; the
  kernel in the form of Bisplinghoff, Ashley & Halfman, *Aeroelasticity*, 1955, section 5-7),
  solved by collocation.

Possio, as derived here (lengths on b, time on b/U, beta^2 = 1 - M^2). The acceleration potential
psi = p'/(rho U^2) satisfies the linearised equation of phi. Its fundamental solution is
``G(x, z) = i/(4 beta) e^{i lam x} H0^(2)(kM r / beta^2)``, r^2 = x^2 + beta^2 z^2,
lam = k M^2 / beta^2 (outgoing for e^{+ikt}). A doublet layer psi = int dpsi G_z dxi, with
dpsi = psi(0+) - psi(0-) = -dCp/2, and phi = -int_{-inf}^x e^{ik(s-x)} psi ds give the downwash

    w(x) = PV int_{-1}^{1} dpsi(xi) K(x - xi) dxi,
    K(x0) = beta^2 G'(x0) - i k (1 + M^2) G(x0) - k^2 int_{-inf}^{x0} e^{ik(s-x0)} G(s) ds,

G on z = 0 (the z-derivatives eliminated with the field equation and integrated by parts along x).
K ~ beta / (2 pi x0) near 0. Collocation: n equal panels, the pressure of each lumped at its
quarter point and the downwash imposed at its three-quarter point (the 2-D doublet-lattice rule:
exact steady lift, Kutta condition built in). Error O(1/n): at M = 0.01 against Theodorsen,
cl to 3e-5 and cm to 1.1e-3 / 5e-4 (n = 200 / 400; ``tests/unit/test_tsd_theory.py``).
"""

from __future__ import annotations

import numpy as np
from scipy.integrate import quad
from scipy.special import hankel2, hankel2e

__all__ = ["theodorsen_pitch", "possio_pitch", "possio_kernel"]


def theodorsen_pitch(k: float, a: float = -0.5) -> tuple[complex, complex]:
    """cl/alpha and cm_{c/4}/alpha of incompressible pitch about x/b = a (e^{ikt}, k > 0)."""
    C = hankel2(1, k) / (hankel2(1, k) + 1j * hankel2(0, k))
    cl = np.pi * (1j * k + a * k * k) + 2.0 * np.pi * C * (1.0 + (0.5 - a) * 1j * k)
    cm = (np.pi / 2.0) * (-(0.5 - a) * 1j * k + (1.0 / 8.0 + a * a) * k * k) \
        + np.pi * (a + 0.5) * C * (1.0 + (0.5 - a) * 1j * k)
    return complex(cl), complex(cm)


def _check(mach: float, k: float) -> None:
    if not (np.isfinite(mach) and 0.0 < mach < 1.0):
        raise ValueError(f"mach: Possio's equation needs 0 < M < 1, got {mach}")
    if not (np.isfinite(k) and k > 0.0):
        raise ValueError(f"k: reduced frequency must be > 0, got {k}")


def _cquad(f, a: float, b: float) -> complex:
    re = quad(lambda s: f(s).real, a, b, limit=200)[0]
    im = quad(lambda s: f(s).imag, a, b, limit=200)[0]
    return re + 1j * im


def possio_kernel(mach: float, k: float, x0) -> np.ndarray:
    """Possio's kernel K(x0) (module docstring) at the points x0 (semichords, x0 != 0)."""
    _check(mach, k)
    b2 = 1.0 - mach**2
    beta = np.sqrt(b2)
    lam = k * mach**2 / b2
    c = k * mach / b2
    pre = 1j / (4.0 * beta)

    def G(s):
        return pre * np.exp(1j * lam * s) * hankel2(0, c * abs(s))

    def dG(s):
        return pre * np.exp(1j * lam * s) * (1j * lam * hankel2(0, c * abs(s))
                                             - np.sign(s) * c * hankel2(1, c * abs(s)))

    x0 = np.asarray(x0, dtype=float)
    xs = np.sort(x0.ravel())
    T = max(1.0, 1.0 - xs[0])
    # J(x) = int_{-inf}^{x} e^{iks} G(s) ds. Tail s < -T: G(-t) e^{-ikt} = pre h(ct) e^{-i Om t},
    # h = H0^(2) e^{+i.} slowly varying, Om = k/(1 - M): Fourier-weighted quadrature (QAWF).
    om = k / (1.0 - mach)
    tail = 0.0j
    for part, fun in ((1.0, lambda t: hankel2e(0, c * t).real), (1j, lambda t: hankel2e(0, c * t).imag)):
        cr = quad(fun, T, np.inf, weight="cos", wvar=om, limlst=200)[0]
        sr = quad(fun, T, np.inf, weight="sin", wvar=om, limlst=200)[0]
        tail += part * (cr - 1j * sr)
    f = lambda s: np.exp(1j * k * s) * G(s)  # noqa: E731
    J = np.empty(xs.size, dtype=complex)
    acc, prev = pre * tail, -T
    for n, x in enumerate(xs):
        acc += _cquad(f, prev, 0.0) + _cquad(f, 0.0, x) if prev < 0.0 < x else _cquad(f, prev, x)
        J[n] = acc
        prev = x
    I = np.exp(-1j * k * xs) * J
    K = b2 * np.array([dG(s) for s in xs]) - 1j * k * (1.0 + mach**2) * np.array([G(s) for s in xs]) - k * k * I
    return K[np.searchsorted(xs, x0)]


def possio_pitch(mach: float, k: float, a: float = -0.5, n: int = 400) -> tuple[complex, complex]:
    """cl/alpha and cm_{c/4}/alpha of compressible pitch about x/b = a, 0 < M < 1 (n panels)."""
    _check(mach, k)
    if n < 4:
        raise ValueError(f"n: need at least 4 panels, got {n}")
    h = 2.0 / n
    xi = -1.0 + (np.arange(n) + 0.25) * h      # pressure points
    xc = -1.0 + (np.arange(n) + 0.75) * h      # downwash points
    m = np.arange(-(n - 1), n)
    Km = possio_kernel(mach, k, (m + 0.5) * h)  # xc_i - xi_j = (i - j + 1/2) h
    A = Km[np.subtract.outer(np.arange(n), np.arange(n)) + (n - 1)] * h
    w = -1.0 - 1j * k * (xc - a)                # upwash of z = -alpha (x - a): z_t + z_x
    dcp = -2.0 * np.linalg.solve(A, w)
    cl = 0.5 * h * np.sum(dcp)
    cm = -0.25 * h * np.sum(dcp * (xi + 0.5))
    return complex(cl), complex(cm)
