"""Verification of the structural time integrators (seed eq. 6): exactness, observed order, repeatability."""

import math

import numpy as np
import pytest

from aerotsd.aeroelastic.integrator import (DP5_A, DP5_B, DP5_B_EMBEDDED, DP5_C, INTEGRATORS,
                                            DormandPrince5Integrator, ModalStateSpace,
                                            StateTransitionIntegrator, StructuralTimeMarcher, integrate,
                                            make_integrator)
from aerotsd.flutter.identify import matrix_pencil

F_HZ = 1.0


def free_response(t, f_hz, zeta, q0=1.0):
    """Analytic q(t) of m q'' + c q' + k q = 0 with q(0) = q0, q'(0) = 0."""
    w = 2 * math.pi * f_hz
    wd = w * math.sqrt(1 - zeta**2)
    return q0 * np.exp(-zeta * w * t) * (np.cos(wd * t) + zeta * w / wd * np.sin(wd * t))


def ramp_response(t, m, c, k, a, b):
    """Analytic q(t) for Q(t) = a + b t from rest (underdamped)."""
    w = math.sqrt(k / m)
    zeta = c / (2 * math.sqrt(k * m))
    wd = w * math.sqrt(1 - zeta**2)
    qp0, dqp = a / k - c * b / k**2, b / k          # particular solution q_p = (a + b t)/k - c b / k^2
    A = -qp0
    B = (-dqp + zeta * w * A) / wd                  # q(0) = 0, q'(0) = 0
    return (a + b * t) / k - c * b / k**2 + np.exp(-zeta * w * t) * (A * np.cos(wd * t) + B * np.sin(wd * t))


def test_dp5_tableau_order_conditions():
    # Butcher tableau consistency and the order-5 conditions (Hairer-Norsett-Wanner Table II.5.2):
    # exact rationals, so equality is exact.
    for c, row in zip(DP5_C, DP5_A):
        assert sum(row) == c
    b, c = DP5_B, DP5_C
    for q in range(1, 6):  # sum b_i c_i^(q-1) = 1/q, quadrature order 5
        assert sum(bi * ci ** (q - 1) for bi, ci in zip(b, c)) == 1 / __import__("fractions").Fraction(q)
    assert sum(DP5_B_EMBEDDED) == 1
    # the 7th stage is the 5th-order solution (FSAL property)
    assert tuple(DP5_A[6]) == tuple(DP5_B[:6])


def test_seed_eq6_matrices():
    M, C, K = np.diag([2.0, 3.0]), np.diag([0.1, 0.2]), np.diag([8.0, 27.0])
    s = ModalStateSpace(M, C, K)
    assert np.allclose(s.A, [[0, 0, 1, 0], [0, 0, 0, 1], [-4, 0, -0.05, 0], [0, -9, 0, -0.2 / 3]])
    y = np.array([0, 0, 1.0, 2.0])                   # y = [0, Q]
    assert np.allclose(s.B @ y, s.G @ y[2:])
    assert np.allclose(s.rhs(np.array([1.0, 0, 0, 0]), np.array([0.0, 6.0])), [0, 0, -4, 2])


@pytest.mark.parametrize("name", sorted(INTEGRATORS))
@pytest.mark.parametrize("zeta", [0.0, 0.02])
def test_free_vibration_keeps_frequency_and_damping_50_cycles(name, zeta):
    # Acceptance 1: no load, 50 cycles at 40 steps per cycle. The frequency and damping identified
    # from q(t) (matrix pencil, noiseless, so identification error ~1e-10) must be within 1e-4
    # (relative for f, absolute for zeta) of the exact values. RK5 errors here are ~3e-8;
    # the state transition is exact to round-off.
    sys = ModalStateSpace.single_mode(F_HZ, zeta)
    integ = make_integrator(name, sys)
    n_per = 40
    dt = 1.0 / (F_HZ * n_per)
    X = integrate(integ, sys.state(q=[1.0]), np.zeros((50 * n_per + 1, 1)), dt)
    r = matrix_pencil(X[::4, 0], 4 * dt, n_modes=1)
    (mode,) = r.modes
    assert abs(mode.frequency_hz / F_HZ - 1) < 1e-4
    assert abs(mode.damping_ratio - zeta) < 1e-4
    # and the end state against the analytic solution (same budget, in amplitude)
    assert abs(X[-1, 0] - free_response(50.0, F_HZ, zeta)) < 1e-4


def test_state_transition_is_exact_for_free_motion():
    # Phi = expm(A dt) is the exact flow: round-off only (1e-12 after 200 steps of a unit amplitude)
    sys = ModalStateSpace.single_mode(F_HZ, 0.05)
    dt = 0.37  # large, irregular step: exactness does not depend on it
    X = integrate(StateTransitionIntegrator(sys), sys.state(q=[1.0]), np.zeros((201, 1)), dt)
    t = dt * np.arange(201)
    assert np.max(np.abs(X[:, 0] - free_response(t, F_HZ, 0.05))) < 1e-12


def test_first_order_hold_exact_for_linear_ramp():
    # FOH assumes Q linear over the step, so a ramp force is integrated exactly (round-off, 1e-12
    # relative to the static deflection) for any dt; ZOH is not (its error is O(dt)).
    m, c, k, a, b = 2.0, 0.3, 50.0, 1.5, 4.0
    sys = ModalStateSpace([m], [c], [k])
    dt = 0.21
    t = dt * np.arange(101)
    Q = (a + b * t)[:, None]
    X = integrate(StateTransitionIntegrator(sys, "foh"), sys.state(), Q, dt)
    ref = ramp_response(t, m, c, k, a, b)
    scale = np.max(np.abs(ref))
    assert np.max(np.abs(X[:, 0] - ref)) < 1e-12 * scale
    # velocity too (second state component)
    Xz = integrate(StateTransitionIntegrator(sys, "zoh"), sys.state(), Q, dt)
    assert np.max(np.abs(Xz[:, 0] - ref)) > 1e-3 * scale


def test_rk5_exact_order_for_ramp_is_also_5():
    # With Q linear in time the linear interpolation of Q is exact, so RK5 keeps order 5.
    # 32..96 steps per period (errors 1e-9..1e-10, above round-off): observed 4.91; from 16 steps
    # the fit is still pre-asymptotic (4.72), hence this range.
    m, c, k, a, b = 1.0, 0.2, (2 * math.pi) ** 2, 1.0, 2.0
    sys = ModalStateSpace([m], [c], [k])
    errs, dts = [], []
    for n in (32, 48, 64, 96):
        dt = 1.0 / n
        t = dt * np.arange(5 * n + 1)
        X = integrate(DormandPrince5Integrator(sys), sys.state(), (a + b * t)[:, None], dt)
        errs.append(abs(X[-1, 0] - ramp_response(t[-1], m, c, k, a, b)))
        dts.append(dt)
    slope = np.polyfit(np.log(dts), np.log(errs), 1)[0]
    assert abs(slope - 5.0) < 0.3


def _observed_order(integ_factory, force, n_list, t_end, exact):
    errs, dts = [], []
    for n in n_list:
        dt = t_end / n
        t = dt * np.arange(n + 1)
        X = integrate(integ_factory(), np.zeros(2) if force is not None else np.array([1.0, 0.0]),
                      np.zeros((n + 1, 1)) if force is None else force(t)[:, None], dt)
        errs.append(abs(X[-1, 0] - exact))
        dts.append(dt)
    return np.polyfit(np.log(dts), np.log(errs), 1)[0], errs


def test_rk5_observed_order_free_vibration():
    # Dormand-Prince 5: global error ~ dt^5. Fit over 16..64 steps per period (errors 4e-5..4e-8,
    # far above round-off); slope 5 +/- 0.3 (observed 4.93).
    sys = ModalStateSpace.single_mode(F_HZ, 0.02)
    slope, errs = _observed_order(lambda: DormandPrince5Integrator(sys), None, [80, 120, 160, 240, 320], 5.0,
                                  free_response(5.0, F_HZ, 0.02))
    assert abs(slope - 5.0) < 0.3, (slope, errs)


def test_hold_orders_for_smooth_forcing():
    # Sinusoidal force: FOH is a trapezoid-like hold, order 2; ZOH order 1 (+/- 0.15; observed 2.00
    # and 1.02 over 80..640 steps in 3 s). Reference: FOH with 16x finer steps.
    sys = ModalStateSpace.single_mode(F_HZ, 0.05)
    wf = 2 * math.pi * 0.7

    def force(t):
        return np.sin(wf * t)

    t_end = 3.0
    nf = 16 * 640
    dtf = t_end / nf
    ref = integrate(StateTransitionIntegrator(sys, "foh"), np.zeros(2), force(dtf * np.arange(nf + 1))[:, None], dtf)[-1, 0]
    s_foh, _ = _observed_order(lambda: StateTransitionIntegrator(sys, "foh"), force, [80, 160, 320, 640], t_end, ref)
    s_zoh, _ = _observed_order(lambda: StateTransitionIntegrator(sys, "zoh"), force, [80, 160, 320, 640], t_end, ref)
    assert abs(s_foh - 2.0) < 0.15
    assert abs(s_zoh - 1.0) < 0.15


@pytest.mark.parametrize("name", sorted(INTEGRATORS))
def test_step_is_pure_and_repeatable(name):
    # The coupled solver repeats a step with new estimates of Q_{n+1}: the step must not mutate x_n,
    # must give identical results for identical input, and accept() must equal step() with the final Q.
    M, C, K = [1.0, 2.0], [0.1, 0.05], [40.0, 300.0]
    sys = ModalStateSpace(M, C, K)
    integ = make_integrator(name, sys)
    x0 = np.array([0.1, -0.2, 0.3, 0.0])
    marcher = StructuralTimeMarcher(integ, x0, Q0=[0.5, 0.0])
    dt = 0.01
    keep = marcher.x
    trials = [marcher.trial(np.array([0.5, 0.1 * k]), dt) for k in range(4)]
    assert np.array_equal(marcher.x, keep) and marcher.t == 0.0 and marcher.step_count == 0
    if name == "state_transition_zoh":                     # ZOH holds Q_n: Q_{n+1} is unused by design
        assert np.array_equal(trials[0], trials[3])
    else:                                                  # the estimate of Q_{n+1} matters
        assert not np.allclose(trials[0], trials[3])
    again = marcher.trial(np.array([0.5, 0.3]), dt)
    assert np.array_equal(again, trials[3])
    x1 = marcher.accept(np.array([0.5, 0.3]), dt)
    assert np.array_equal(x1, integ.step(x0, [0.5, 0.0], [0.5, 0.3], dt))
    assert marcher.step_count == 1 and marcher.t == pytest.approx(dt)
    assert np.allclose(marcher.extrapolated_force(), [0.5, 0.6])   # 2 Q_1 - Q_0
    # input arrays are not modified by step()
    xin = x0.copy()
    integ.step(xin, np.array([1.0, 1.0]), np.array([2.0, 2.0]), dt)
    assert np.array_equal(xin, x0)


def test_rk5_embedded_error_estimate_scales_as_dt5():
    # local error estimate x5 - x4 of the 4th-order embedded solution is O(dt^5): halving dt
    # divides it by ~32 (accept 25..40: the local estimate is asymptotic, not exact)
    sys = ModalStateSpace.single_mode(F_HZ, 0.0)
    integ = DormandPrince5Integrator(sys)
    x0 = np.array([1.0, 0.0])
    e1 = np.linalg.norm(integ.step_with_error(x0, [0.0], [0.0], 0.02)[1])
    e2 = np.linalg.norm(integ.step_with_error(x0, [0.0], [0.0], 0.01)[1])
    assert 25 < e1 / e2 < 40


def test_multimode_from_modal_model_matches_single_modes():
    # a diagonal two-mode system integrates as two independent single modes
    from aerotsd.structure import ModalModel

    mm = ModalModel(frequencies_hz=[2.0, 7.0], generalized_masses=[1.5, 0.5], damping_ratios=[0.01, 0.03],
                    mode_shapes=np.zeros((2, 1, 6)), node_ids=[1], node_xyz=[[0.0, 0.0, 0.0]])
    sys = ModalStateSpace.from_modal_model(mm)
    dt = 0.004
    X = integrate(StateTransitionIntegrator(sys), sys.state(q=[1.0, 1.0]), np.zeros((501, 2)), dt)
    t = dt * np.arange(501)
    assert np.allclose(X[:, 0], free_response(t, 2.0, 0.01), atol=1e-12)
    assert np.allclose(X[:, 1], free_response(t, 7.0, 0.03), atol=1e-12)


def test_bad_step_input_raises():
    integ = StateTransitionIntegrator(ModalStateSpace.single_mode(1.0))
    with pytest.raises(ValueError, match="dt"):
        integ.step(np.zeros(2), [0.0], [0.0], 0.0)
    with pytest.raises(ValueError, match="x_n"):
        integ.step(np.zeros(3), [0.0], [0.0], 0.1)
    with pytest.raises(ValueError, match="integrator"):
        make_integrator("euler", integ.system)
