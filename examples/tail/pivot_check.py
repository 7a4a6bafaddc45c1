"""Normal force and centre of pressure of the horizontal tails, flat plates, M = 0.5, alpha = 1 deg,
horizontal block alone: the TSD (the grid of steady_ht_only_M090.yaml) against the non-planar steady
lattice (examples/tail_lattice, horizontal panels only, boxes one, two and four times refined).
The pivot of each tail is at x = 0.5 root chords (README.md, "The tail's flutter").

    python examples/tail/pivot_check.py          # lattice only (seconds)
    python examples/tail/pivot_check.py --tsd    # and the TSD (a few minutes on one core)
    python examples/tail/pivot_check.py --k 0.6 [--tsd]

With ``--k``: both tails pitching about their pivots, k = omega c_r / (2 U) (the branch of the
horizontal tail alone flutters at k = 0.56-0.67), the first harmonics of the right tail's normal
force and pivot moment (nose up positive) per radian of pitch: the lattice's oscillatory solution
(Laschka's kernel fit) against a TSD forced run (64 steps per cycle, 3 cycles, 8 internal
iterations).
"""

import argparse
import sys
from pathlib import Path

import numpy as np

HERE = Path(__file__).resolve().parent
HORIZONTAL = ["ht_left", "plate_left", "plate_right", "ht_right"]


def _horizontal_lattice(refine: int, **kw):
    """The lattice of the horizontal panels of examples/tail_lattice, boxes ``refine`` times refined."""
    sys.path.insert(0, str(HERE.parent / "tail_lattice"))
    try:
        from run import load
    finally:
        sys.path.pop(0)
    from aerotsd.linear.nonplanar import NonplanarLattice

    panels, _ = load(refine=refine)
    return NonplanarLattice.from_panels([p for p in panels if p.name in HORIZONTAL], **kw)


def _flat_plate_case(alpha_deg: float, run: dict | None = None):
    """steady_ht_only_M090.yaml with flat-plate sections at M = 0.5 (and ``run`` if given)."""
    from aerotsd.io.case import Case, load_case
    from aerotsd.run import prepare

    case, base = load_case(HERE / "steady_ht_only_M090.yaml")
    d = case.model_dump(exclude_none=True)
    d["flow"].update(mach=0.5, alpha_deg=alpha_deg)
    for b in d["blocks"]:
        for s in b["surfaces"]:
            s["section"] = "flat plate"
            s.pop("tip_section", None)
    if run is not None:
        d["run"] = run
        d.setdefault("output", {})["plots"] = False
    return prepare(Case.model_validate(d), base)


def lattice(refine: int):
    sol = _horizontal_lattice(refine).derivatives(0.5)["alpha"]
    f, m = sol.force("ht_right"), sol.moment((0.0, 0.0, 0.0), "ht_right")
    return f[2], -m[1] / f[2]


def lattice_pitch(refine: int, k: float):
    """(normal force, pivot moment) first harmonics of the right tail per radian of pitch."""
    lat = _horizontal_lattice(refine, n_gl=0)
    om = 2.0 * k                                   # omega / U in root chords^-1
    tails = lat.index(["ht_left", "ht_right"])
    # rotation theta about +y through x = 0.5 (nose up): the normal turns (steady part) and the
    # box moves by -theta (x - 0.5) along z, with velocity i omega times that
    w = lat.rotation_normalwash(tails, (0.0, 1.0, 0.0)) \
        + np.where(tails, lat.N[:, 2] * (-1j * om) * (lat.P[:, 0] - 0.5), 0.0)
    dcp = lat.pressures(0.5, om, w)
    right = lat.index("ht_right")
    fz = (dcp * lat.area * lat.N[:, 2])[right]
    return fz.sum(), -np.sum((lat.F[right, 0] - 0.5) * fz)


def tsd_pitch(k: float):
    from aerotsd.run import execute

    run = dict(kind="forced", steady=dict(max_iter=200),
               motion=dict(kind="pitch", surfaces=["ht_left", "ht_right"], amplitude_deg=0.5, reduced_frequency=k),
               steps_per_cycle=64, cycles=3, max_inner=8)
    r = execute(_flat_plate_case(0.0, run))
    h = r.forced.harmonics
    return complex(np.ravel(h["ht_right/force"])[2]), complex(np.ravel(h["ht_right/hinge"])[0])


def tsd():
    from aerotsd.run import execute

    r = execute(_flat_plate_case(1.0))
    s = r.surface_loads["ht_right"]
    return r.steady.converged, s.force[2] / np.radians(1.0), -s.moment[1] / s.force[2]


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--tsd", action="store_true")
    ap.add_argument("--k", type=float, default=None)
    a = ap.parse_args(argv)
    if a.k is not None:
        fmt = lambda z: f"{abs(z):.4f} at {np.degrees(np.angle(z)):+.2f} deg"   # noqa: E731
        for r in (1, 2, 4):
            f, m = lattice_pitch(r, a.k)
            print(f"lattice, boxes x {r}, k {a.k}: normal force {fmt(f)}, pivot moment {fmt(m)}", flush=True)
        if a.tsd:
            f, m = tsd_pitch(a.k)
            print(f"TSD, k {a.k}: normal force {fmt(f)}, pivot moment {fmt(m)}")
        return
    for r in (1, 2, 4):
        fz, xcp = lattice(r)
        print(f"lattice, boxes x {r}: right tail normal force {fz:.4f} per rad, centre of pressure x = {xcp:.4f}")
    if a.tsd:
        ok, fz, xcp = tsd()
        print(f"TSD (converged {ok}): right tail normal force {fz:.4f} per rad, centre of pressure x = {xcp:.4f}")


if __name__ == "__main__":
    main()
