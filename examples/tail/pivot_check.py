"""Normal force and centre of pressure of the horizontal tails, flat plates, M = 0.5, alpha = 1 deg,
horizontal block alone: the TSD (the grid of steady_ht_only_M090.yaml) against the non-planar steady
lattice (examples/tail_lattice, horizontal panels only, boxes one, two and four times refined).
The pivot of each tail is at x = 0.5 root chords (README.md, "The tail's flutter").

    python examples/tail/pivot_check.py          # lattice only (seconds)
    python examples/tail/pivot_check.py --tsd    # and the TSD (a few minutes on one core)
"""

import argparse
import sys
from pathlib import Path

import numpy as np

HERE = Path(__file__).resolve().parent
HORIZONTAL = ["ht_left", "plate_left", "plate_right", "ht_right"]


def lattice(refine: int):
    sys.path.insert(0, str(HERE.parent / "tail_lattice"))
    try:
        from run import load
    finally:
        sys.path.pop(0)
    from aerotsd.linear.nonplanar import NonplanarLattice

    panels, _ = load(refine=refine)
    sol = NonplanarLattice.from_panels([p for p in panels if p.name in HORIZONTAL]).derivatives(0.5)["alpha"]
    f, m = sol.force("ht_right"), sol.moment((0.0, 0.0, 0.0), "ht_right")
    return f[2], -m[1] / f[2]


def tsd():
    from aerotsd.io.case import Case, load_case
    from aerotsd.run import execute, prepare

    case, base = load_case(HERE / "steady_ht_only_M090.yaml")
    d = case.model_dump(exclude_none=True)
    d["flow"].update(mach=0.5, alpha_deg=1.0)
    for b in d["blocks"]:
        for s in b["surfaces"]:
            s["section"] = "flat plate"
            s.pop("tip_section", None)
    r = execute(prepare(Case.model_validate(d), base))
    s = r.surface_loads["ht_right"]
    return r.steady.converged, s.force[2] / np.radians(1.0), -s.moment[1] / s.force[2]


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--tsd", action="store_true")
    a = ap.parse_args(argv)
    for r in (1, 2, 4):
        fz, xcp = lattice(r)
        print(f"lattice, boxes x {r}: right tail normal force {fz:.4f} per rad, centre of pressure x = {xcp:.4f}")
    if a.tsd:
        ok, fz, xcp = tsd()
        print(f"TSD (converged {ok}): right tail normal force {fz:.4f} per rad, centre of pressure x = {xcp:.4f}")


if __name__ == "__main__":
    main()
