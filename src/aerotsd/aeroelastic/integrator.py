"""Time integration of the modal equations in state-space form (seed eq. 4 and eq. 6).

Seed eq. (4): ``M_g q'' + C_g q' + K_g q = Q_g(t)``; seed eq. (6): with ``x = [q, q']``,

    x' = A x + B y,   A = [[0, I], [-M^-1 K, -M^-1 C]],   B = [[0, 0], [0, M^-1]],   y = [0, Q]

so ``B y = G Q`` with ``G = [[0], [M^-1]]`` (2n x n). Shapes: ``x[2 n_modes]``,
``Q[n_modes]``; any consistent units (SI at the edges: kg m^2, N m, s; or the seed's
nondimensional time t U / c_r with correspondingly scaled matrices).

Schemes (one step from t_n to t_{n+1} = t_n + dt, given Q_n = Q(t_n) and an estimate of
Q_{n+1}; a step is a pure function of ``(x_n, Q_n, Q_{n+1}, dt)``, so the coupled solver can
repeat it within a flow step's internal iterations with each new estimate of Q_{n+1}):

* ``StateTransitionIntegrator(hold="foh")`` -- exact discretisation with a first-order hold,
  Q linear in time over the step (the XTRAN3S / CAP-TSD approach):
  ``x_{n+1} = Phi x_n + Gamma_1 Q_n + Gamma_2 (Q_{n+1} - Q_n)`` with ``Phi = e^{A dt}``,
  ``Gamma_1 = int_0^dt e^{A s} ds G``, ``Gamma_2 = int_0^dt e^{A (dt - s)} (s / dt) ds G``,
  all from one matrix exponential of an augmented matrix (Van Loan 1978, scipy.linalg.expm).
  Exact (to round-off) for free motion and for Q linear in time; second order for smooth Q.
* ``StateTransitionIntegrator(hold="zoh")`` -- Q held at Q_n over the step:
  ``x_{n+1} = Phi x_n + Gamma_1 Q_n``; exact for constant Q, first order for varying Q.
* ``DormandPrince5Integrator`` -- the 5th-order solution of the Dormand & Prince (1980) 5(4) pair
  ("RK5", the seed's "fifth-order Runge-Kutta method"), Q interpolated linearly between Q_n and
  Q_{n+1} at the stage times. Order 5 for free motion and for Q linear in time; the linear
  interpolation of Q limits it to order 2 for general Q(t). ``step_with_error`` also returns the
  embedded 4th-order error estimate (7th, FSAL stage).

:class:`StructuralTimeMarcher` keeps the accepted state and offers ``trial`` (repeatable, never
mutates the accepted state) and ``accept`` (commits a step).
"""

from __future__ import annotations

import math
from fractions import Fraction as _F

import numpy as np
from scipy.linalg import expm, solve

__all__ = [
    "ModalStateSpace", "StateTransitionIntegrator", "DormandPrince5Integrator", "StructuralTimeMarcher",
    "INTEGRATORS", "make_integrator", "integrate", "DP5_A", "DP5_B", "DP5_B_EMBEDDED", "DP5_C",
]


class ModalStateSpace:
    """Seed eq. (6) built from the matrices of seed eq. (4).

    Parameters
    ----------
    mass, damping, stiffness : (n, n) matrices, or (n,) diagonals (normal modes).
        ``mass`` must be invertible.

    Attributes: ``A`` (2n, 2n), ``B`` (2n, 2n) of the seed, ``G`` (2n, n) with B y = G Q.
    """

    def __init__(self, mass, damping, stiffness):
        M, C, K = (np.atleast_2d(np.diag(a) if np.ndim(a) == 1 else np.asarray(a, dtype=np.float64)).astype(np.float64)
                   for a in (mass, damping, stiffness))
        n = M.shape[0]
        for name, X in (("mass", M), ("damping", C), ("stiffness", K)):
            if X.shape != (n, n):
                raise ValueError(f"{name}: must be ({n}, {n}) or ({n},); got {X.shape}")
            if not np.all(np.isfinite(X)):
                raise ValueError(f"{name}: contains non-finite values")
        Minv_K = solve(M, K)
        Minv_C = solve(M, C)
        Minv = solve(M, np.eye(n))
        self.n_modes = n
        self.M, self.C, self.K = M, C, K
        Z, I = np.zeros((n, n)), np.eye(n)
        self.A = np.block([[Z, I], [-Minv_K, -Minv_C]])
        self.B = np.block([[Z, Z], [Z, Minv]])
        self.G = np.vstack([Z, Minv])

    @classmethod
    def from_modal_model(cls, model) -> "ModalStateSpace":
        """From a :class:`aerotsd.structure.ModalModel` (diagonal M_g, C_g, K_g)."""
        return cls(model.generalized_masses, model.generalized_dampings, model.generalized_stiffnesses)

    @classmethod
    def single_mode(cls, frequency_hz: float, damping_ratio: float = 0.0, mass: float = 1.0) -> "ModalStateSpace":
        """One mode: m, c = 2 zeta omega m, k = omega^2 m."""
        w = 2.0 * math.pi * frequency_hz
        return cls([mass], [2.0 * damping_ratio * w * mass], [w * w * mass])

    def rhs(self, x: np.ndarray, Q: np.ndarray) -> np.ndarray:
        """x' = A x + G Q (seed eq. 6): x (2n,), Q (n,) -> (2n,)."""
        return self.A @ x + self.G @ Q

    def state(self, q=None, qdot=None) -> np.ndarray:
        """(2n,) state [q, q'] (zeros where not given)."""
        n = self.n_modes
        x = np.zeros(2 * n)
        if q is not None:
            x[:n] = q
        if qdot is not None:
            x[n:] = qdot
        return x


class _Integrator:
    name = ""
    order = 0

    def __init__(self, system: ModalStateSpace):
        self.system = system

    def _check(self, x_n, Q_n, Q_np1, dt):
        n = self.system.n_modes
        x_n = np.asarray(x_n, dtype=np.float64)
        Q_n = np.asarray(Q_n, dtype=np.float64).reshape(n)
        Q_np1 = np.asarray(Q_np1, dtype=np.float64).reshape(n)
        if x_n.shape != (2 * n,):
            raise ValueError(f"x_n: must have shape ({2 * n},); got {x_n.shape}")
        if not (dt > 0.0 and math.isfinite(dt)):
            raise ValueError(f"dt: must be > 0 and finite; got {dt}")
        return x_n, Q_n, Q_np1, float(dt)


class StateTransitionIntegrator(_Integrator):
    """Exact state-transition step, first-order (``"foh"``) or zero-order (``"zoh"``) hold on Q.

    The transition matrices are computed once per distinct ``dt`` (cached).
    """

    def __init__(self, system: ModalStateSpace, hold: str = "foh"):
        super().__init__(system)
        if hold not in ("foh", "zoh"):
            raise ValueError(f"hold: must be 'foh' or 'zoh'; got {hold!r}")
        self.hold = hold
        self.name = f"state_transition_{hold}"
        self.order = math.inf if hold == "foh" else 1  # foh: exact for linear Q (2nd order for smooth Q)
        self._cache: dict[float, tuple[np.ndarray, np.ndarray, np.ndarray]] = {}

    def matrices(self, dt: float) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """(Phi (2n, 2n), Gamma_1 (2n, n), Gamma_2 (2n, n)) for step ``dt``.

        expm of [[A dt, G dt, 0], [0, 0, I], [0, 0, 0]] = [[Phi, Gamma_1, Gamma_2], [0, I, I], [0, 0, I]]
        (Van Loan 1978): the response to u(s) = u0 + w s / dt.
        """
        dt = float(dt)
        hit = self._cache.get(dt)
        if hit is not None:
            return hit
        A, G = self.system.A, self.system.G
        n2, n = G.shape
        E = np.zeros((n2 + 2 * n, n2 + 2 * n))
        E[:n2, :n2] = A * dt
        E[:n2, n2:n2 + n] = G * dt
        E[n2:n2 + n, n2 + n:] = np.eye(n)
        F = expm(E)
        out = (F[:n2, :n2].copy(), F[:n2, n2:n2 + n].copy(), F[:n2, n2 + n:].copy())
        if len(self._cache) > 16:
            self._cache.clear()
        self._cache[dt] = out
        return out

    def step(self, x_n, Q_n, Q_np1, dt) -> np.ndarray:
        """x_{n+1} (2n,) from x_n (2n,), Q_n, Q_{n+1} (n,), dt; inputs are not modified."""
        x_n, Q_n, Q_np1, dt = self._check(x_n, Q_n, Q_np1, dt)
        Phi, G1, G2 = self.matrices(dt)
        x = Phi @ x_n + G1 @ Q_n
        if self.hold == "foh":
            x += G2 @ (Q_np1 - Q_n)
        return x


# Dormand & Prince (1980), "A family of embedded Runge-Kutta formulae", J. Comput. Appl. Math.
# 6(1), 19-26, the 5(4) pair "RK5(4)7M"; as tabulated in Hairer, Norsett & Wanner, Solving ODEs I,
# 2nd ed., Table II.5.2 (DOPRI5). Exact rationals, converted to float64 below.
_DP5_C = [_F(0), _F(1, 5), _F(3, 10), _F(4, 5), _F(8, 9), _F(1), _F(1)]
_DP5_A = [
    [],
    [_F(1, 5)],
    [_F(3, 40), _F(9, 40)],
    [_F(44, 45), _F(-56, 15), _F(32, 9)],
    [_F(19372, 6561), _F(-25360, 2187), _F(64448, 6561), _F(-212, 729)],
    [_F(9017, 3168), _F(-355, 33), _F(46732, 5247), _F(49, 176), _F(-5103, 18656)],
    [_F(35, 384), _F(0), _F(500, 1113), _F(125, 192), _F(-2187, 6784), _F(11, 84)],
]
_DP5_B = [_F(35, 384), _F(0), _F(500, 1113), _F(125, 192), _F(-2187, 6784), _F(11, 84), _F(0)]
_DP5_BS = [_F(5179, 57600), _F(0), _F(7571, 16695), _F(393, 640), _F(-92097, 339200), _F(187, 2100), _F(1, 40)]

DP5_C = tuple(_DP5_C)
DP5_A = tuple(tuple(r) for r in _DP5_A)
DP5_B = tuple(_DP5_B)
DP5_B_EMBEDDED = tuple(_DP5_BS)


class DormandPrince5Integrator(_Integrator):
    """Explicit Runge-Kutta step of order 5 (Dormand & Prince 1980), Q linear over the step."""

    name = "rk5"
    order = 5

    def __init__(self, system: ModalStateSpace):
        super().__init__(system)
        self._c = np.array([float(v) for v in _DP5_C])
        self._a = [np.array([float(v) for v in row]) for row in _DP5_A]
        self._b = np.array([float(v) for v in _DP5_B])
        self._e = np.array([float(b - bs) for b, bs in zip(_DP5_B, _DP5_BS)])

    def _stages(self, x_n, Q_n, Q_np1, dt, n_stages):
        A, G = self.system.A, self.system.G
        dQ = Q_np1 - Q_n
        k = np.empty((n_stages, x_n.size))
        for s in range(n_stages):
            xs = x_n + dt * (self._a[s] @ k[:s]) if s else x_n
            k[s] = A @ xs + G @ (Q_n + self._c[s] * dQ)  # Q(t_n + c dt), linear in time
        return k

    def step(self, x_n, Q_n, Q_np1, dt) -> np.ndarray:
        """x_{n+1} (2n,) from x_n (2n,), Q_n, Q_{n+1} (n,), dt; inputs are not modified."""
        x_n, Q_n, Q_np1, dt = self._check(x_n, Q_n, Q_np1, dt)
        k = self._stages(x_n, Q_n, Q_np1, dt, 6)
        return x_n + dt * (self._b[:6] @ k)

    def step_with_error(self, x_n, Q_n, Q_np1, dt) -> tuple[np.ndarray, np.ndarray]:
        """(x_{n+1}, local error estimate x5 - x4), both (2n,); uses the 7th (FSAL) stage."""
        x_n, Q_n, Q_np1, dt = self._check(x_n, Q_n, Q_np1, dt)
        k = self._stages(x_n, Q_n, Q_np1, dt, 7)
        return x_n + dt * (self._b @ k), dt * (self._e @ k)


#: registry of schemes by name (case files and tests use these names)
INTEGRATORS = {
    "state_transition": lambda system: StateTransitionIntegrator(system, "foh"),
    "state_transition_zoh": lambda system: StateTransitionIntegrator(system, "zoh"),
    "rk5": DormandPrince5Integrator,
}


def make_integrator(name: str, system: ModalStateSpace):
    """An integrator from :data:`INTEGRATORS` by name."""
    try:
        return INTEGRATORS[name](system)
    except KeyError:
        raise ValueError(f"integrator: must be one of {sorted(INTEGRATORS)}; got {name!r}") from None


class StructuralTimeMarcher:
    """The accepted structural state of a coupled run, with repeatable trial steps.

    Usage in a coupled time loop::

        m = StructuralTimeMarcher(integrator, x0, Q0)
        for n in range(n_steps):
            x_pred = m.trial(m.extrapolated_force(), dt)     # predictor
            for it in range(n_internal):
                Q_est = flow(x_trial)                         # new estimate of Q_{n+1}
                x_trial = m.trial(Q_est, dt)                  # corrector, repeatable
            m.accept(Q_est, dt)

    ``trial`` never changes the accepted state; ``accept`` advances t, x, Q and the step count.
    """

    def __init__(self, integrator, x0, Q0, t0: float = 0.0):
        self.integrator = integrator
        n = integrator.system.n_modes
        self._x = np.array(x0, dtype=np.float64).reshape(2 * n)
        self._Q = np.array(Q0, dtype=np.float64).reshape(n)
        self._Q_prev: np.ndarray | None = None
        self._t = float(t0)
        self._n = 0

    @property
    def x(self) -> np.ndarray:
        """Copy of the accepted state (2n,)."""
        return self._x.copy()

    @property
    def Q(self) -> np.ndarray:
        """Copy of the generalized force (n,) at the accepted time."""
        return self._Q.copy()

    @property
    def t(self) -> float:
        return self._t

    @property
    def step_count(self) -> int:
        return self._n

    def extrapolated_force(self) -> np.ndarray:
        """Predictor for Q_{n+1}: linear extrapolation 2 Q_n - Q_{n-1} (Q_n on the first step)."""
        return self._Q.copy() if self._Q_prev is None else 2.0 * self._Q - self._Q_prev

    def trial(self, Q_np1, dt) -> np.ndarray:
        """x_{n+1} for an estimate of Q_{n+1}; the accepted state is unchanged."""
        return self.integrator.step(self._x, self._Q, Q_np1, dt)

    def accept(self, Q_np1, dt, x_np1=None) -> np.ndarray:
        """Commit the step with the final Q_{n+1} (``x_np1`` if already computed); returns x_{n+1}."""
        Q_np1 = np.array(Q_np1, dtype=np.float64).reshape(self._Q.shape)
        x_new = self.trial(Q_np1, dt) if x_np1 is None else np.array(x_np1, dtype=np.float64).reshape(self._x.shape)
        self._Q_prev, self._Q = self._Q, Q_np1
        self._x = x_new
        self._t += float(dt)
        self._n += 1
        return x_new.copy()


def integrate(integrator, x0, forces, dt: float) -> np.ndarray:
    """March with prescribed generalized forces.

    x0 : (2n,); forces : (n_steps + 1, n) samples Q(t_k) at t_k = k dt (zeros for free motion);
    returns states (n_steps + 1, 2n) with row 0 = x0.
    """
    forces = np.asarray(forces, dtype=np.float64)
    n = integrator.system.n_modes
    if forces.ndim == 1:
        forces = forces.reshape(-1, n)
    out = np.empty((forces.shape[0], 2 * n))
    out[0] = x0
    for k in range(forces.shape[0] - 1):
        out[k + 1] = integrator.step(out[k], forces[k], forces[k + 1], dt)
    return out
