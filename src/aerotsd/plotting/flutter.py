"""Flutter plots: damping and frequency versus speed at one Mach number; the flutter boundary."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def _near(sample, f_ref, match=0.25):
    near = [m for m in sample.modes if abs(m.frequency_hz - f_ref) <= match * f_ref]
    return min(near, key=lambda m: abs(m.frequency_hz - f_ref)) if near else None


def plot_damping(point, path: Path) -> Path:
    """Damping ratio (left) and frequency (right) of the identified modes against speed (m/s).

    Open grey markers: every identified mode; filled: the critical (least damped) mode of each response;
    line: the flutter mode (in each response the mode nearest the flutter frequency, within 25 %);
    crosses: the log-decrement cross-check; squares: damping from a record cut short by a flow
    divergence (``DampingSample.note``); dashed: the flutter speed (if found).
    """
    fig, (ax1, ax2) = plt.subplots(1, 2, figsize=(10, 4))
    samples = sorted((s for s in point.samples if s.history is not None), key=lambda s: s.velocity)
    allm = [(s.velocity, m) for s in samples for m in s.modes]
    if allm:
        ax1.plot([v for v, _ in allm], [m.damping_ratio for _, m in allm], "o", mfc="none", color="0.6", ms=4,
                 label="identified modes")
        ax2.plot([v for v, _ in allm], [m.frequency_hz for _, m in allm], "o", mfc="none", color="0.6", ms=4,
                 label="identified modes")
    ok = [s for s in samples if math.isfinite(s.damping_ratio)]
    ax1.plot([s.velocity for s in ok], [s.damping_ratio for s in ok], "o", color="C0", ms=5, label="critical mode")
    ax2.plot([s.velocity for s in ok], [s.frequency_hz for s in ok], "o", color="C0", ms=5, label="critical mode")
    if math.isfinite(point.flutter_frequency_hz):
        tr = [(s.velocity, _near(s, point.flutter_frequency_hz)) for s in ok]
        tr = [(v, m) for v, m in tr if m is not None]
        ax1.plot([v for v, _ in tr], [m.damping_ratio for _, m in tr], "-", color="C0", label="flutter mode")
        ax2.plot([v for v, _ in tr], [m.frequency_hz for _, m in tr], "-", color="C0", label="flutter mode")
    ld = [(s.velocity, s.log_decrement_damping) for s in ok if s.log_decrement_damping is not None]
    if ld:
        ax1.plot(*zip(*ld), "x", color="C3", label="log decrement")
    cut = [(s.velocity, s.damping_ratio) for s in ok if s.note]
    if cut:
        ax1.plot(*zip(*cut), "s", mfc="none", color="C3", ms=8, label="record cut short (flow diverged)")
    ax1.axhline(0.0, color="k", lw=0.8)
    for ax in (ax1, ax2):
        if math.isfinite(point.flutter_speed_m_s):
            ax.axvline(point.flutter_speed_m_s, color="C1", ls="--", lw=1, label="flutter speed")
        ax.set_xlabel("speed V (m/s)")
        ax.grid(alpha=0.3)
    ax1.set_ylabel("damping ratio")
    ax2.set_ylabel("frequency (Hz)")
    ax1.set_ylim(*damping_limits([s.damping_ratio for s in ok]))
    ax1.legend(fontsize=8)
    ax2.legend(fontsize=8)
    title = f"M = {point.mach:.3f}, rho = {point.density:.4g} kg/m^3"
    if math.isfinite(point.flutter_speed_m_s):
        title += f": flutter {point.flutter_speed_m_s:.1f} m/s, {point.flutter_frequency_hz:.2f} Hz"
    else:
        title += f": {point.status}"
    fig.suptitle(title)
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)
    return Path(path)


def damping_limits(values, floor: float = 0.005) -> tuple[float, float]:
    """Damping axis scaled to the data: 10 % margins around the finite values and zero, at least
    +-``floor`` (a critical mode with |damping| of 1e-3 stays visible), at most -0.3 below."""
    v = [x for x in values if math.isfinite(x)] + [0.0]
    lo, hi = max(min(v), -0.3), max(v)
    span = max(hi - lo, 2 * floor)
    return lo - 0.1 * span - (floor if lo > -floor else 0.0), hi + 0.1 * span + (floor if hi < floor else 0.0)


def plot_boundary(points, path: Path, experiment=None, label: str = "aerotsd (TSD)",
                  experiment_label: str = "experiment", title: str | None = None) -> Path:
    """Flutter boundary against Mach: speed index (top) and frequency ratio (bottom) where the
    points have them (the case gives b_s and omega_alpha), else flutter speed and frequency; the
    rows of an ``experiment`` table (same columns) overlaid; ``title`` from the case."""
    fig, (a1, a2) = plt.subplots(2, 1, figsize=(6, 7), sharex=True)
    pts = sorted((p for p in points if p.status == "ok"), key=lambda p: p.mach)
    index = bool(pts) and all(math.isfinite(p.fsi) for p in pts)
    if not pts:
        index = bool(experiment) and "fsi" in experiment[0]
    keys = (("fsi", "freq_ratio"), ("fsi", "freq_ratio")) if index else \
        (("flutter_speed_m_s", "flutter_frequency_hz"), ("velocity_m_s", "frequency_hz"))
    if experiment:
        m = [r["mach"] for r in experiment]
        for ax, k in zip((a1, a2), keys[1]):
            if k in experiment[0]:
                ax.plot(m, [r[k] for r in experiment], "ks--", mfc="none", label=experiment_label)
    if pts:
        m = [p.mach for p in pts]
        for ax, k in zip((a1, a2), keys[0]):
            ax.plot(m, [getattr(p, k) for p in pts], "o-", color="C0", label=label)
    failed = [p.mach for p in points if p.status != "ok"]
    for k, mf in enumerate(failed):
        for ax in (a1, a2):
            ax.axvline(mf, color="C3", ls=":", lw=1, label="no result (CSV message)" if k == 0 else None)
    if index:
        a1.set_ylabel(r"flutter speed index $V / (b_s \omega_\alpha \sqrt{\mu})$")
        a2.set_ylabel(r"frequency ratio $\omega_f / \omega_\alpha$")
    else:
        a1.set_ylabel("flutter speed (m/s)")
        a2.set_ylabel("flutter frequency (Hz)")
    return finish_mach_plot(fig, (a1, a2), path, title)


def finish_mach_plot(fig, axes, path: Path, title: str | None = None) -> Path:
    """Mach number on the x axis, grids, legends where there are labels, the title; saved and closed."""
    axes[-1].set_xlabel("Mach number")
    for ax in axes:
        ax.grid(alpha=0.3)
        if ax.get_legend_handles_labels()[0]:
            ax.legend(fontsize=8)
    if title:
        axes[0].set_title(title, fontsize=10)
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)
    return Path(path)



def plot_vg(table: dict, path: Path, mach: float, speed: float = math.nan) -> Path:
    """V-g diagram of a k-method sweep: required damping g (left) and frequency (right) of each
    branch against speed; the flutter speed as a vertical line."""
    fig, (a1, a2) = plt.subplots(1, 2, figsize=(10, 4))
    U, f, g = table["speed"], table["frequency_hz"], table["g"]
    for r in range(U.shape[1]):
        a1.plot(U[:, r], g[:, r], ".-", ms=3, label=f"branch {r + 1}")
        a2.plot(U[:, r], f[:, r], ".-", ms=3, label=f"branch {r + 1}")
    a1.axhline(0.0, color="k", lw=0.8)
    for ax in (a1, a2):
        if math.isfinite(speed):
            ax.axvline(speed, color="C3", ls=":", lw=1, label=f"flutter {speed:.1f} m/s")
        ax.set_xlabel("speed (m/s)")
        ax.set_xlim(0.0, 2.0 * speed if math.isfinite(speed) else None)
        ax.grid(alpha=0.3)
        ax.legend(fontsize=8)
    a1.set_ylim(*damping_limits(list(g[np.isfinite(U) & (U <= (2.0 * speed if math.isfinite(speed) else np.inf))]
                                    .ravel()) if np.size(g) else [0.0], floor=0.02))
    a1.set_ylabel("required structural damping g")
    a2.set_ylabel("frequency (Hz)")
    fig.suptitle(f"doublet lattice, k method: M = {mach:.3f}", fontsize=10)
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)
    return Path(path)
