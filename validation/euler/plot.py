"""Cp of every 2-D case, Euler (committed CSVs) against the quasi-2-D TSD (NASA Ames set; the
classical set is identical in 2-D): validation/euler/cp_2d.png.

    python validation/euler/plot.py [-o validation/euler/cp_2d.png]
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE))

import matplotlib  # noqa: E402

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

from compare import CASES, REFERENCE, cp_star_isentropic, read_reference, run_tsd  # noqa: E402
from table import reference_mesh  # noqa: E402


def main(argv=None) -> int:
    ap = argparse.ArgumentParser()
    ap.add_argument("-o", type=Path, default=HERE / "cp_2d.png")
    a = ap.parse_args(argv)
    cases = [c for c in CASES if reference_mesh(c.name)]
    fig, axes = plt.subplots(2, 4, figsize=(16, 7.5), squeeze=False)
    for ax, c in zip(axes.ravel(), cases):
        mesh = reference_mesh(c.name)
        ref = read_reference(REFERENCE / f"{c.name}_{mesh}.csv")
        t = run_tsd(c, "nasa_ames")
        ax.plot(ref.x_up, ref.cp_up, "k-", lw=1.2, label="Euler upper")
        ax.plot(ref.x_lo, ref.cp_lo, "k--", lw=1.2, label="Euler lower")
        ax.plot(t.x, t.cp_up, "r-", lw=1.0, label="TSD upper")
        ax.plot(t.x, t.cp_lo, "r--", lw=1.0, label="TSD lower")
        ax.axhline(cp_star_isentropic(c.mach), color="0.6", lw=0.6)
        ax.invert_yaxis()
        ax.set_title(f"{c.section}, M = {c.mach:.2f}, alpha = {c.alpha_deg:g} deg (Euler {mesh})", fontsize=9)
        ax.set_xlabel("x/c")
        ax.set_ylabel("Cp")
        ax.grid(alpha=0.3)
    for ax in axes.ravel()[len(cases):]:
        ax.set_visible(False)
    axes[0, 0].legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(a.o, dpi=90)
    print(a.o)
    return 0


if __name__ == "__main__":
    sys.exit(main())
