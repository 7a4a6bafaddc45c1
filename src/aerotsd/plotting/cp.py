"""Plots of results objects: surface Cp at span stations (steady; real/imaginary first harmonic)."""

from __future__ import annotations

from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402


def _station_columns(grid, fractions):
    """Span node index and actual fraction of each requested semispan fraction."""
    y = grid.y[: grid.j_tip] / grid.semispan
    return [(int(np.argmin(np.abs(y - f))), f, float(y[np.argmin(np.abs(y - f))])) for f in fractions]


def plot_sections(grid, cp_up, cp_lo, fractions, title, ylabel, path: Path, invert=True):
    cols = _station_columns(grid, fractions)
    fig, axes = plt.subplots(1, len(cols), figsize=(4.2 * len(cols), 3.6), squeeze=False)
    sl = slice(grid.i_le, grid.i_te + 1)
    xc = grid.xi[sl]
    for ax, (j, f, fa) in zip(axes[0], cols):
        ax.plot(xc, cp_up[sl, j], "-", label="upper")
        ax.plot(xc, cp_lo[sl, j], "--", label="lower")
        ax.set_title(f"{100 * f:.0f} % semispan (node at {100 * fa:.1f} %)")
        ax.set_xlabel("x/c")
        ax.set_ylabel(ylabel)
        ax.grid(alpha=0.3)
        if invert:
            ax.invert_yaxis()
    axes[0][0].legend()
    fig.suptitle(title)
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)


def plot_case(res, outdir: Path) -> list[Path]:
    case = res.case
    if case.blocks is not None:     # a configuration: every surface of every block
        from .multiblock import plot_multiblock
        return plot_multiblock(res, outdir)
    fr = case.output.sections if not case.geometry.quasi_2d else [0.5]
    paths = []
    L = res.steady_loads
    p = outdir / "cp_steady.png"
    plot_sections(res.grid, L.cp_up, L.cp_lo, fr, f"{case.name}: steady Cp, M = {case.flow.mach}", "Cp", p)
    paths.append(p)
    if res.forced is not None and res.forced.harmonics:
        h = res.forced.harmonics
        unit = "per rad" if case.run.motion.kind != "plunge" else "per c_r"
        for part, fn in (("real", np.real), ("imaginary", np.imag)):
            p = outdir / f"cp_{part}.png"
            plot_sections(res.grid, fn(h["cp_up"]), fn(h["cp_lo"]), fr,
                          f"{case.name}: first-harmonic Cp, {part} part ({unit}), k = {case.run.motion.reduced_frequency}",
                          f"Cp {part} ({unit})", p, invert=False)
            paths.append(p)
    if res.forced is not None and res.forced.t:
        fig, ax = plt.subplots(figsize=(6, 3.5))
        ax.plot(res.forced.t, res.forced.CL)
        ax.set_xlabel("t U / c_r")
        ax.set_ylabel("CL")
        ax.grid(alpha=0.3)
        fig.tight_layout()
        p = outdir / "cl_history.png"
        fig.savefig(p, dpi=120)
        plt.close(fig)
        paths.append(p)
    return paths
