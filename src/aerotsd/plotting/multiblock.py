"""Plots of multiblock results (seed Figs. 8-14): interface grids, interface potentials, Cp of every
surface at its span stations (with an optional second result overlaid), Cp contours of all surfaces."""

from __future__ import annotations

from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from ..multiblock.interface import face_plane, face_values  # noqa: E402


def plot_interface_points(res, path: Path) -> Path:
    """Fig. 8: the node planes on each side of every interface, in the interface plane."""
    pairs = res.interfaces[::2]
    fig, axes = plt.subplots(1, 2 * len(pairs), figsize=(6.5 * len(pairs) * 2, 4.5), squeeze=False)
    for n, itf in enumerate(pairs):
        for m, (solver, face) in enumerate(((itf.donor, itf.donor_face), (itf.receiver, itf.face))):
            ax = axes[0][2 * n + m]
            p = face_plane(solver, face)
            ur, vr = _inplane(p, itf)
            ax.plot(ur, vr, ",", color="k")
            ax.plot(ur.ravel(), vr.ravel(), ".", ms=1.5, color="C0")
            ax.set_title(f"grid points on {solver.name}.{face}")
            _limits(ax, res, itf)
            ax.set_aspect("equal")
            ax.set_xlabel("x / c_r")
            ax.set_ylabel("y / c_r")
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)
    return path


def _window(res, itf, pad: float = 0.75):
    """Axis limits of an interface view: the extent of every lifting surface projected on the
    interface plane, ``pad`` root chords around it."""
    from ..multiblock.block import to_global
    from ..grid.sheared import WING

    ax = int(np.argmax(np.abs(itf.receiver_normal)))
    a, b = [k for k in range(3) if k != ax]
    pts = []
    for bm in getattr(res, "blocks", []):
        g = bm.grid
        on = g.surf == WING
        if on.any():
            X = g.x_nodes()[on]
            Y = np.broadcast_to(g.y[None, :], on.shape)[on]
            loc = np.stack((X, Y, np.zeros_like(X)), axis=-1)
            pts.append(to_global(bm.orientation, loc) + bm.origin)
    if not pts:
        return None
    P = np.concatenate(pts)
    return ((P[:, a].min() - pad, P[:, a].max() + pad), (P[:, b].min() - pad, P[:, b].max() + pad))


def _limits(ax, res, itf):
    w = _window(res, itf)
    if w is not None:
        ax.set_xlim(*w[0])
        ax.set_ylim(*w[1])


def _inplane(p, itf):
    ax = int(np.argmax(np.abs(itf.receiver_normal)))
    a, b = [k for k in range(3) if k != ax]
    return p[..., a], p[..., b]


def interface_potential_panels(res, exact=None) -> list[dict]:
    """The data of Fig. 9, one dict per interface direction: the donor's interface nodes
    ``ud, vd`` and potential ``zd``; the receiver's ghost-plane points ``ur, vr`` and ghost values
    ``zr`` (NaN where the donor does not cover them). With ``exact`` (a function of global
    coordinates [..., 3]), also ``err``, the ghost values minus ``exact`` at the ghost points
    divided by the range of ``zd``, and its maximum ``max_err`` over the covered points."""
    out = []
    for itf in res.interfaces:
        pd = face_plane(itf.donor, itf.donor_face)
        ud, vd = _inplane(pd, itf)
        zd = np.array(face_values(itf.donor, itf.donor_face))
        ur, vr = itf.points
        zr = np.where(itf.transfer.mask, itf.receiver.ghost[itf.face], np.nan)
        d = dict(title_d=f"{itf.donor.name}.{itf.donor_face}: interface nodes",
                 title_r=f"{itf.receiver.name}.{itf.face}: ghost plane ({itf.method})",
                 ud=ud, vd=vd, zd=zd, ur=ur, vr=vr, zr=zr)
        if exact is not None:
            d["err"] = (zr - exact(face_plane(itf.receiver, itf.face, ghost=True))) / max(np.ptp(zd), 1e-300)
            d["max_err"] = float(np.nanmax(np.abs(d["err"])))
        out.append(d)
    return out


def plot_interface_potentials(res, path: Path, exact=None) -> Path:
    """Fig. 9: for each direction, the donor's potential on its interface nodes beside the
    interpolated ghost plane of the receiver (same colour scale); with ``exact`` (a function of
    global coordinates, e.g. an analytic field sampled on the donor planes) a third panel shows
    the ghost plane's error against it, relative to the donor's range."""
    panels = interface_potential_panels(res, exact)
    n, ncol = len(panels), 2 if exact is None else 3
    fig, axes = plt.subplots(n, ncol, figsize=(5.5 * ncol, 4.2 * n), squeeze=False)
    for r, d in enumerate(panels):
        lo, hi = np.nanmin(d["zd"]), np.nanmax(d["zd"])
        levels = np.linspace(lo, hi, 25) if hi > lo else 25
        for c, (u, v, z, t) in enumerate(((d["ud"], d["vd"], d["zd"], d["title_d"]),
                                          (d["ur"], d["vr"], d["zr"], d["title_r"]))):
            ax = axes[r][c]
            cs = ax.contourf(u, v, z, levels=levels, cmap="viridis")
            ax.set_title(t)
        fig.colorbar(cs, ax=axes[r][:2].tolist(), label="phi / (U c_r)")
        if exact is not None:
            ax = axes[r][2]
            es = ax.contourf(d["ur"], d["vr"], d["err"], levels=21, cmap="RdBu_r")
            ax.set_title(f"(ghost - exact) / range, max {d['max_err']:.1e}")
            fig.colorbar(es, ax=ax)
        for ax in axes[r]:
            _limits(ax, res, res.interfaces[r])
            ax.set_aspect("equal")
            ax.set_xlabel("x / c_r")
            ax.set_ylabel("y / c_r")
    fig.savefig(path, dpi=120)
    plt.close(fig)
    return path


def plot_surface_sections(res, path_prefix: Path, overlay=None, overlay_label: str = "") -> list[Path]:
    """Figs. 10-13: Cp on both sides of every surface at its span stations; ``overlay``, another
    RunResult (e.g. the horizontal-tail-only model), dash-dot."""
    out = []
    for bm in res.blocks:
        for ps in bm.surfaces:
            s = res.surface_loads[ps.name]
            fr = bm.sections.get(ps.name) or [0.5]
            fig, axes = plt.subplots(1, len(fr), figsize=(4.0 * len(fr), 3.5), squeeze=False)
            names = ("upper", "lower") if bm.orientation == "horizontal" else ("left", "right")
            for ax, f in zip(axes[0], fr):
                j = int(np.argmin(np.abs(s.eta - f)))
                ax.plot(s.xc, s.cp_pos[:, j], "-", color="C0", label=names[0])
                ax.plot(s.xc, s.cp_neg[:, j], "--", color="C1", label=names[1])
                if overlay is not None and ps.name in (overlay.surface_loads or {}):
                    o = overlay.surface_loads[ps.name]
                    jo = int(np.argmin(np.abs(o.eta - f)))
                    ax.plot(o.xc, o.cp_pos[:, jo], "-.", color="k", lw=0.9, label=overlay_label or "overlay")
                    ax.plot(o.xc, o.cp_neg[:, jo], "-.", color="0.5", lw=0.9)
                ax.set_title(f"{ps.name}: {100 * f:.0f} % span (node {100 * s.eta[j]:.1f} %)")
                ax.set_xlabel("x / c")
                ax.set_ylabel("Cp")
                ax.invert_yaxis()
                ax.grid(alpha=0.3)
            axes[0][0].legend(fontsize=8)
            fig.suptitle(f"{res.case.name}: steady Cp, M = {res.case.flow.mach}")
            fig.tight_layout()
            p = Path(f"{path_prefix}_{ps.name}.png")
            fig.savefig(p, dpi=120)
            plt.close(fig)
            out.append(p)
    return out


def plot_cp_contours(res, path: Path) -> Path:
    """Fig. 14: Cp contours on the upper horizontal surfaces and the left side of the vertical ones,
    unfolded into one view (the vertical surfaces drawn above the horizontal ones, at x and z)."""
    fig, ax = plt.subplots(figsize=(8, 6))
    allv = np.concatenate([res.surface_loads[ps.name].cp_pos.ravel() for bm in res.blocks for ps in bm.surfaces])
    levels = np.linspace(np.percentile(allv, 1), np.percentile(allv, 99), 21)
    cs = None
    for bm in res.blocks:
        g = bm.grid
        sl = slice(g.i_le, g.i_te + 1)
        x = g.x_nodes()[sl]
        for ps in bm.surfaces:
            s = res.surface_loads[ps.name]
            cols = s.cols
            X = x[:, cols]
            Y = np.broadcast_to(g.y[cols][None, :], X.shape) + (bm.origin[2] if bm.orientation == "vertical" else 0.0)
            offset = 0.0 if bm.orientation == "horizontal" else 2.5
            cs = ax.contourf(Y + offset if bm.orientation == "vertical" else Y, X, s.cp_pos, levels=levels,
                             cmap="RdBu_r", extend="both")
    ax.invert_yaxis()
    ax.set_aspect("equal")
    ax.set_xlabel("y / c_r (horizontal surfaces, upper side); 2.5 + z / c_r (vertical surfaces, left side)")
    ax.set_ylabel("x / c_r")
    if cs is not None:
        fig.colorbar(cs, label="Cp")
    ax.set_title(f"{res.case.name}: steady Cp, M = {res.case.flow.mach}")
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)
    return path


def plot_multiblock(res, outdir: Path, overlay=None, overlay_label: str = "") -> list[Path]:
    paths = plot_surface_sections(res, outdir / "cp", overlay=overlay, overlay_label=overlay_label)
    paths.append(plot_cp_contours(res, outdir / "cp_contours.png"))
    if res.interfaces:
        paths.append(plot_interface_points(res, outdir / "interface_points.png"))
        paths.append(plot_interface_potentials(res, outdir / "interface_potentials.png"))
    return paths
