"""Frequency and damping identification from a sampled response (e.g. a generalized coordinate q(t)).

Matrix pencil (default): Hua & Sarkar (1990), "Matrix pencil method for estimating parameters of
exponentially damped/undamped sinusoids in noise", IEEE Trans. ASSP 38(5), 814-824. The signal
``y_k = sum_i R_i z_i^k`` (``z_i = exp(s_i dt)``) fills a Hankel matrix Y, (N - L) x (L + 1), with
pencil parameter L (N/3 by default, within Hua & Sarkar's recommended N/3..N/2). Its SVD gives the
model order M (the number of singular values above the noise floor, see :func:`matrix_pencil`),
and the poles are the eigenvalues of ``pinv(V1) V2`` where V1, V2 are the first M right singular
vectors without their last / first row ("SVD-filtered" pencil, their eq. 32-35). Residues R_i
follow by linear least squares on the Vandermonde system. For a real signal poles come in
conjugate pairs; each pair is reported once, with ``amplitude = 2 |R_i|``.

For each pole ``s = sigma + i omega_d``: natural circular frequency ``omega = |s|``, damping ratio
``zeta = -sigma / |s|``, damped frequency ``omega_d``.

Logarithmic decrement (cross-check, one dominant mode): successive peaks of the signal,
``delta = ln(a_k / a_{k+1})`` fitted over all peaks, ``zeta = delta / sqrt(4 pi^2 + delta^2)``;
frequency from the mean peak spacing (damped period).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np
from scipy.signal import find_peaks

__all__ = ["IdentifiedMode", "IdentificationResult", "matrix_pencil", "logarithmic_decrement", "IdentificationError"]


class IdentificationError(ValueError):
    """Unusable input for identification (too short, non-finite, no oscillation found)."""


@dataclass(frozen=True)
class IdentifiedMode:
    """One damped sinusoid ``amplitude * exp(-zeta omega t) * cos(omega_d t + phase)``.

    frequency_hz, omega_rad_s : natural (undamped) frequency |s| in Hz and rad/s.
    damped_frequency_hz : Im(s) / 2 pi.
    damping_ratio : zeta = -Re(s) / |s| (negative for a growing, i.e. unstable, response).
    decay_rate : Re(s) in 1/s.
    amplitude : at t = 0 (signal units); phase_rad : at t = 0.
    excitation : of a multi-channel identification, the mode's share of the record in physical
        units (:func:`aerotsd.flutter.search.identify_coupled_modes`); NaN where not computed.
    """

    frequency_hz: float
    omega_rad_s: float
    damped_frequency_hz: float
    damping_ratio: float
    decay_rate: float
    amplitude: float
    phase_rad: float
    excitation: float = math.nan


@dataclass(frozen=True)
class IdentificationResult:
    """Identified modes sorted by frequency, with the evidence used.

    modes : oscillatory modes (one per conjugate pole pair).
    real_poles : (k,) real poles s (1/s), e.g. an offset or a monotonic drift, with
    real_amplitudes (k,).
    model_order : M, the number of poles kept.
    singular_values : of the Hankel matrix (matrix pencil), empty for the log decrement.
    residual_rms : RMS of signal minus reconstruction.
    method : "matrix_pencil" or "logarithmic_decrement".
    """

    modes: tuple[IdentifiedMode, ...]
    model_order: int
    singular_values: np.ndarray
    residual_rms: float
    method: str
    dt: float
    real_poles: np.ndarray = field(default_factory=lambda: np.zeros(0))
    real_amplitudes: np.ndarray = field(default_factory=lambda: np.zeros(0))

    def dominant(self) -> IdentifiedMode:
        """The mode of largest amplitude."""
        if not self.modes:
            raise IdentificationError("no oscillatory mode identified")
        return max(self.modes, key=lambda m: m.amplitude)


def _mode_from_pole(s: complex, residue: complex, real_signal: bool) -> IdentifiedMode:
    w = abs(s)
    return IdentifiedMode(frequency_hz=w / (2 * math.pi), omega_rad_s=w, damped_frequency_hz=s.imag / (2 * math.pi),
                          damping_ratio=-s.real / w if w > 0 else 0.0, decay_rate=float(s.real),
                          amplitude=(2.0 if real_signal else 1.0) * abs(residue), phase_rad=float(np.angle(residue)))


def _check_signal(signal, dt, min_len):
    y = np.asarray(signal)
    if y.ndim != 1:
        raise IdentificationError(f"signal: must be 1-D (n_samples,); got shape {y.shape}")
    if y.size < min_len:
        raise IdentificationError(f"signal: needs at least {min_len} samples; got {y.size}")
    if not np.all(np.isfinite(y)):
        raise IdentificationError("signal: contains NaN or inf")
    if not (dt > 0 and math.isfinite(dt)):
        raise IdentificationError(f"dt: must be > 0; got {dt}")
    return y


def matrix_pencil(signal, dt: float, *, n_modes: int | None = None, order: int | None = None,
                  pencil_parameter: int | None = None, noise_factor: float = 5.0, rtol: float = 1e-9,
                  max_order: int = 40) -> IdentificationResult:
    """Identify damped sinusoids in a uniformly sampled signal by the matrix pencil method.

    Parameters
    ----------
    signal : (N,) samples y(t_k), t_k = k dt (real or complex).
    dt : sample interval (s).
    n_modes : number of oscillatory modes expected (sets order = 2 n_modes for a real signal), or
    order : model order M (poles) directly; if neither, M is chosen from the singular values:
        those above ``max(rtol * s_max, noise_factor * median(s))`` (the median singular value
        estimates the noise floor, most singular values of a noisy Hankel matrix being noise).
    pencil_parameter : L, default N // 3.
    max_order : cap on the automatic order.

    Cost: an SVD of the (N - L) x (L + 1) Hankel matrix, O(N^3); decimate long records first
    (``signal[::k], k * dt``; some 10-20 samples per period of the fastest mode are plenty).

    Returns an :class:`IdentificationResult`; modes with Im(s) > 0 (one per pair), sorted by frequency.
    """
    y = _check_signal(signal, dt, 8)
    real_signal = not np.iscomplexobj(y)
    N = y.size
    L = N // 3 if pencil_parameter is None else int(pencil_parameter)
    if not 2 <= L <= N - 2:
        raise IdentificationError(f"pencil_parameter: must be in 2..{N - 2}; got {L}")
    rows = N - L
    Y = np.lib.stride_tricks.sliding_window_view(y, L + 1)[:rows]  # (N - L, L + 1) Hankel
    _, sv, Vh = np.linalg.svd(Y, full_matrices=False)
    if order is None and n_modes is not None:
        order = 2 * int(n_modes) if real_signal else int(n_modes)
    if order is None:
        thresh = max(rtol * sv[0], noise_factor * float(np.median(sv)))
        order = int(np.sum(sv > thresh))
        order = max(1, min(order, max_order))
    if not 1 <= order <= min(L, rows):
        raise IdentificationError(f"order: must be in 1..{min(L, rows)}; got {order}")
    V = Vh[:order].conj().T                                       # (L + 1, M) right singular vectors
    V1, V2 = V[:-1], V[1:]
    z = np.linalg.eigvals(np.linalg.pinv(V1) @ V2)                # poles z = exp(s dt)
    z = z[np.abs(z) > 0]
    s = np.log(z.astype(complex)) / dt
    Z = z[None, :] ** np.arange(N)[:, None]                       # (N, M) Vandermonde
    R, *_ = np.linalg.lstsq(Z, y.astype(complex), rcond=None)
    resid = y - (Z @ R)
    if real_signal:
        resid = resid.real
    rms = float(np.sqrt(np.mean(np.abs(resid) ** 2)))

    tol_real = 1e-9 / dt
    modes, real_poles, real_amps = [], [], []
    for sk, rk in zip(s, R):
        if real_signal and abs(sk.imag) <= tol_real:
            real_poles.append(sk.real)
            real_amps.append(rk.real)
        elif not real_signal or sk.imag > 0:
            modes.append(_mode_from_pole(complex(sk), complex(rk), real_signal))
    modes.sort(key=lambda m: m.frequency_hz)
    return IdentificationResult(modes=tuple(modes), model_order=int(order), singular_values=sv, residual_rms=rms,
                                method="matrix_pencil", dt=float(dt), real_poles=np.array(real_poles),
                                real_amplitudes=np.array(real_amps))


def logarithmic_decrement(signal, dt: float, *, remove_mean: bool = True, min_peaks: int = 3,
                          prominence: float | None = None) -> IdentificationResult:
    """Damping and frequency of a single dominant mode from its successive positive peaks.

    Peaks are located to sub-sample accuracy by a parabola through the three samples around each
    maximum; ``ln(peak)`` is fitted linearly against peak time (slope = -zeta omega) and the damped
    period is the mean peak spacing. Returns an :class:`IdentificationResult` with one mode.
    """
    y = _check_signal(signal, dt, 2 * min_peaks + 1).astype(np.float64)
    if remove_mean:
        y = y - y.mean()
    idx, _ = find_peaks(y, prominence=prominence if prominence is not None else 0.05 * np.max(np.abs(y)))
    idx = idx[(idx > 0) & (idx < y.size - 1)]
    idx = idx[y[idx] > 0]
    if idx.size < min_peaks:
        raise IdentificationError(f"signal: found {idx.size} positive peaks, need {min_peaks} (too short or not oscillating)")
    ym, y0, yp = y[idx - 1], y[idx], y[idx + 1]
    den = ym - 2 * y0 + yp
    off = np.where(den != 0, 0.5 * (ym - yp) / np.where(den != 0, den, 1.0), 0.0)
    tp = (idx + off) * dt
    ap = y0 - 0.25 * (ym - yp) * off
    if np.any(ap <= 0):
        raise IdentificationError("signal: non-positive interpolated peak")
    slope, intercept = np.polyfit(tp, np.log(ap), 1)
    period = float(np.mean(np.diff(tp)))
    wd = 2 * math.pi / period
    delta = -slope * period                                       # log decrement per cycle
    zeta = delta / math.sqrt(4 * math.pi**2 + delta**2)
    w = wd / math.sqrt(max(1.0 - zeta**2, 1e-300))
    fit = np.exp(intercept + slope * tp)
    rms = float(np.sqrt(np.mean((ap - fit) ** 2)))
    mode = IdentifiedMode(frequency_hz=w / (2 * math.pi), omega_rad_s=w, damped_frequency_hz=wd / (2 * math.pi),
                          damping_ratio=float(zeta), decay_rate=float(slope), amplitude=float(math.exp(intercept)),
                          phase_rad=float(-wd * tp[0] % (2 * math.pi)))
    return IdentificationResult(modes=(mode,), model_order=2, singular_values=np.zeros(0), residual_rms=rms,
                                method="logarithmic_decrement", dt=float(dt))
