"""Identification of frequency and damping: matrix pencil (Hua & Sarkar 1990) and log decrement."""

import math

import numpy as np
import pytest

from aerotsd.flutter.identify import IdentificationError, logarithmic_decrement, matrix_pencil

DT = 1.0 / 200.0
T = np.arange(0.0, 3.0, DT)
FREQS = (5.0, 13.0)          # Hz
ZETAS = (0.02, 0.05)
AMPS = (1.0, 0.6)


def damped(t, f, zeta, a=1.0, phase=0.3):
    w = 2 * math.pi * f
    return a * np.exp(-zeta * w * t) * np.cos(w * math.sqrt(1 - zeta**2) * t + phase)


def two_mode_signal():
    return sum(damped(T, f, z, a) for f, z, a in zip(FREQS, ZETAS, AMPS))


def test_matrix_pencil_exact_on_noiseless_signal():
    # noiseless: poles recovered to ~1e-9 (round-off in the SVD and eigen-solve), so 1e-7 is a
    # tight bound that any formula error (log, scaling by dt, conjugate handling) would break
    r = matrix_pencil(two_mode_signal(), DT)
    assert r.model_order == 4
    assert len(r.modes) == 2
    for m, f, z, a in zip(r.modes, FREQS, ZETAS, AMPS):
        assert m.frequency_hz == pytest.approx(f, rel=1e-7)
        assert m.omega_rad_s == pytest.approx(2 * math.pi * f, rel=1e-7)
        assert m.damping_ratio == pytest.approx(z, abs=1e-7)
        assert m.amplitude == pytest.approx(a, rel=1e-6)
        assert m.phase_rad == pytest.approx(0.3, abs=1e-6)
        assert m.damped_frequency_hz == pytest.approx(f * math.sqrt(1 - z**2), rel=1e-7)
    assert r.residual_rms < 1e-9


@pytest.mark.parametrize("seed", range(20))
def test_matrix_pencil_two_modes_with_one_percent_noise(seed):
    # Acceptance 2: white noise of standard deviation 1 % of the peak signal (seeded RNG);
    # automatic model order; damping ratios within 0.002 and frequencies within 0.5 %.
    # (observed worst over these 20 seeds: 0.0014 in zeta, 0.17 % in frequency, both on the
    # faster-decaying 13 Hz mode.)
    y = two_mode_signal()
    rng = np.random.default_rng(seed)
    y = y + 0.01 * np.max(np.abs(y)) * rng.standard_normal(y.size)
    r = matrix_pencil(y, DT)
    strongest = sorted(sorted(r.modes, key=lambda m: -m.amplitude)[:2], key=lambda m: m.frequency_hz)
    assert len(strongest) == 2
    for m, f, z in zip(strongest, FREQS, ZETAS):
        assert abs(m.frequency_hz / f - 1) < 0.005
        assert abs(m.damping_ratio - z) < 0.002


def test_matrix_pencil_growing_response_has_negative_damping():
    # an unstable (fluttering) response: zeta < 0 must come out with its sign
    y = damped(T, 8.0, -0.01)
    (m,) = matrix_pencil(y, DT, n_modes=1).modes
    assert m.damping_ratio == pytest.approx(-0.01, abs=1e-8)


def test_matrix_pencil_offset_is_a_real_pole():
    # a constant offset is a real pole at s = 0, reported apart from the oscillatory modes
    y = 0.5 + damped(T, 6.0, 0.03)
    r = matrix_pencil(y, DT)
    assert r.model_order == 3 and len(r.modes) == 1
    assert r.real_poles.size == 1 and abs(r.real_poles[0]) < 1e-6
    assert r.real_amplitudes[0] == pytest.approx(0.5, rel=1e-6)


def test_log_decrement_cross_check():
    # single mode, 50 samples per cycle: parabolic peak interpolation leaves ~1e-4 bias in zeta
    # and ~1e-5 in frequency, hence tolerances 5e-4 and 1e-4 (relative)
    t = np.arange(0, 4, 1 / 200.0)
    y = damped(t, 4.0, 0.03)
    (m,) = logarithmic_decrement(y, 1 / 200.0).modes
    assert m.damping_ratio == pytest.approx(0.03, abs=5e-4)
    assert m.frequency_hz == pytest.approx(4.0, rel=1e-4)
    # agrees with the matrix pencil on the same record
    (mp,) = matrix_pencil(y, 1 / 200.0, n_modes=1).modes
    assert abs(m.damping_ratio - mp.damping_ratio) < 5e-4


def test_bad_input_raises():
    with pytest.raises(IdentificationError, match="NaN"):
        matrix_pencil(np.array([1.0, np.nan] * 10), 0.1)
    with pytest.raises(IdentificationError, match="samples"):
        matrix_pencil(np.ones(4), 0.1)
    with pytest.raises(IdentificationError, match="peaks"):
        logarithmic_decrement(np.linspace(0, 1, 100), 0.01)
    with pytest.raises(IdentificationError, match="dt"):
        matrix_pencil(np.ones(40), 0.0)
