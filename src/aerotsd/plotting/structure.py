"""Structure plots: structural nodes against aerodynamic points (seed Fig. 15), mode shapes on the
structure and splined onto the aerodynamic surfaces (Figs. 16-17)."""

from __future__ import annotations

from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

__all__ = ["plot_structure_vs_aero", "plot_mode_shapes", "plot_splined_modes"]


def _equal_3d(ax, pts):
    lo, hi = pts.min(axis=0), pts.max(axis=0)
    c, r = 0.5 * (lo + hi), 0.5 * float(np.max(hi - lo))
    ax.set_xlim(c[0] - r, c[0] + r)
    ax.set_ylim(c[1] - r, c[1] + r)
    ax.set_zlim(c[2] - r, c[2] + r)


def plot_structure_vs_aero(struct: dict, aero: dict, path, *, title: str = "structural nodes and aerodynamic points") -> Path:
    """Two views (plan x-y, side x-z) and a 3-D view: ``struct`` part -> (n, 3) node positions,
    ``aero`` surface -> (m, 3) aerodynamic points, the same length unit."""
    fig = plt.figure(figsize=(13, 5))
    allp = np.concatenate(list(struct.values()) + list(aero.values()))
    views = [(1, "x", "y", 0, 1), (2, "x", "z", 0, 2)]
    colors = plt.rcParams["axes.prop_cycle"].by_key()["color"]
    for pos, xl, yl, a, b in views:
        ax = fig.add_subplot(1, 3, pos)
        for k, (name, p) in enumerate(aero.items()):
            ax.plot(p[:, a], p[:, b], ".", ms=1.5, color="0.6", label="aerodynamic points" if k == 0 else None)
        for k, (name, p) in enumerate(struct.items()):
            ax.plot(p[:, a], p[:, b], "o", ms=2.5, mfc="none", color=colors[k % len(colors)], label=name)
        ax.set_xlabel(f"{xl} (m)")
        ax.set_ylabel(f"{yl} (m)")
        ax.set_aspect("equal")
        ax.invert_yaxis() if (a, b) == (0, 1) else None
    fig.axes[0].legend(fontsize=7, loc="best")
    ax = fig.add_subplot(1, 3, 3, projection="3d")
    for name, p in aero.items():
        ax.scatter(p[:, 0], p[:, 1], p[:, 2], s=0.5, color="0.6")
    for k, (name, p) in enumerate(struct.items()):
        ax.scatter(p[:, 0], p[:, 1], p[:, 2], s=4, color=colors[k % len(colors)])
    _equal_3d(ax, allp)
    ax.set_xlabel("x")
    ax.set_ylabel("y")
    ax.set_zlabel("z")
    fig.suptitle(title)
    fig.tight_layout()
    path = Path(path)
    fig.savefig(path, dpi=130)
    plt.close(fig)
    return path


def plot_mode_shapes(model, assembly, modes, path, *, scale: float = 0.15, title: str = "", labels=None) -> Path:
    """Deformed CQUAD4 meshes of the chosen modes (0-based) of ``model`` (nodes of ``assembly``),
    coloured by the displacement magnitude; each mode scaled so its largest translation is
    ``scale`` of the model size."""
    from mpl_toolkits.mplot3d.art3d import Poly3DCollection

    modes = list(modes)
    n = max(len(modes), 1)
    cols = min(3, n)
    rows = (n + cols - 1) // cols
    fig = plt.figure(figsize=(4.6 * cols, 4.2 * rows))
    index = {int(i): k for k, i in enumerate(model.node_ids)}
    xyz = np.asarray(model.node_xyz)
    size = float(np.ptp(xyz, axis=0).max())
    cmap = plt.get_cmap("viridis")
    for p, m in enumerate(modes):
        ax = fig.add_subplot(rows, cols, p + 1, projection="3d")
        u = model.mode_shapes[m][:, :3]
        amp = float(np.max(np.linalg.norm(u, axis=1))) or 1.0
        d = xyz + u * (scale * size / amp)
        mag = np.linalg.norm(u, axis=1) / amp
        polys, colors = [], []
        for _, _, ns, _, _, _ in assembly.quads:
            k = [index[int(i)] for i in ns]
            polys.append(d[k])
            colors.append(cmap(float(np.mean(mag[k]))))
        pc = Poly3DCollection(polys, facecolors=colors, edgecolors="k", linewidths=0.1)
        ax.add_collection3d(pc)
        _equal_3d(ax, d)
        ax.set_axis_off()
        lab = f" {labels[p]}" if labels else ""
        ax.set_title(f"mode {m + 1}: {model.frequencies_hz[m]:.2f} Hz{lab}", fontsize=9)
        ax.view_init(elev=28, azim=35)          # from behind and above: both horizontal tails in view
    fig.suptitle(title)
    fig.tight_layout()
    path = Path(path)
    fig.savefig(path, dpi=120)
    plt.close(fig)
    return path


def plot_splined_modes(blocks, modes, frequencies_hz, which, path, *, length: float = 1.0, scale: float = 0.15,
                       title: str = "", labels=None) -> Path:
    """Mode shapes splined onto the aerodynamic surfaces (seed Figs. 16-17): every surface cell of
    every block (``blocks``: BlockModels of a prepared run; ``modes``: their BlockModes) displaced
    along its block's normal by the splined h at its node and the cell's slope, coloured by |h|; ``which``: 0-based modes;
    each scaled so its largest |h| is ``scale`` of the configuration's size; ``length``: metres per
    root chord (axes in metres)."""
    from mpl_toolkits.mplot3d.art3d import Poly3DCollection

    from ..grid.sheared import WING
    from ..multiblock.block import to_global

    which = list(which)
    n = max(len(which), 1)
    cols = min(3, n)
    rows = (n + cols - 1) // cols
    fig = plt.figure(figsize=(4.6 * cols, 4.2 * rows))
    cmap = plt.get_cmap("viridis")
    cells = []              # (corners [4, 3] root chords, block, i, j, x of the corners less the node's)
    for b, bm in enumerate(blocks):
        g = bm.grid
        for i, j in zip(*np.nonzero(g.surf == WING)):
            xs = [(g.xi_f[i], g.y_f[j]), (g.xi_f[i + 1], g.y_f[j]), (g.xi_f[i + 1], g.y_f[j + 1]), (g.xi_f[i], g.y_f[j + 1])]
            pts = np.array([[np.interp(y, g.y_f, g.a_f) + np.interp(y, g.y_f, g.b_f) * xi, y, 0.0] for xi, y in xs])
            dx = g.b_n[j] * (np.array([xs[k][0] for k in range(4)]) - g.xi[i])
            cells.append((to_global(bm.orientation, pts) + bm.origin, b, i, j, dx))
    allp = np.concatenate([c[0] for c in cells])
    size = float(np.ptp(allp, axis=0).max())
    normals = [to_global(bm.orientation, [0.0, 0.0, 1.0]) for bm in blocks]
    for p, m in enumerate(which):
        ax = fig.add_subplot(rows, cols, p + 1, projection="3d")
        hmax = max(float(np.max(np.abs(sm.shapes[m].h))) for sm in modes.blocks) or 1.0
        polys, colors = [], []
        for corners, b, i, j, dx in cells:
            sh = modes.blocks[b].shapes[m]
            h = (sh.h[i, j] + sh.slope[i, j] * dx) / hmax      # along the chord with the cell's slope
            polys.append((corners + scale * size * h[:, None] * normals[b]) * length)
            colors.append(cmap(min(1.0, abs(float(sh.h[i, j])) / hmax)))
        ax.add_collection3d(Poly3DCollection(polys, facecolors=colors, edgecolors="none"))
        _equal_3d(ax, allp * length)
        ax.set_axis_off()
        lab = f" {labels[p]}" if labels else ""
        ax.set_title(f"mode {m + 1}: {frequencies_hz[m]:.2f} Hz{lab}", fontsize=9)
        ax.view_init(elev=28, azim=35)
    fig.suptitle(title)
    fig.tight_layout()
    path = Path(path)
    fig.savefig(path, dpi=120)
    plt.close(fig)
    return path
