"""The 2-D comparison: the case list, quasi-2-D TSD runs of the same sections, the shock measure
applied to both, and the reference-CSV reader/writer.

Shock measure (the same for the Euler and the TSD Cp): on one surface, the last downstream
crossing of Cp from below the critical value to above it (a compression through sonic speed),
interpolated linearly; the jump is max Cp in the 8 % chord after it minus min Cp in the 8 % chord
before it; "TE" when the flow is supersonic up to the trailing edge (the shock stands at or behind
it), "none" when there is no shock on the chord. A crossing with a jump below 0.1 is not counted (the Euler wall Cp carries wiggles of
about +-0.03 that cross a flat sonic plateau), and the next one upstream is tried. The critical value is each model's own: the isentropic Cp* for Euler, the TSD's
-2 u* = -2 (1 - M^2) / ((gamma + 1) M^2) for the TSD.
"""

from __future__ import annotations

import csv
import io
from dataclasses import dataclass
from pathlib import Path

import numpy as np

GAMMA = 1.4
HERE = Path(__file__).resolve().parent
REFERENCE = HERE / "reference"
JUMP_WINDOW = 0.08
MIN_JUMP = 0.1


@dataclass(frozen=True)
class Case2D:
    name: str
    section: str          # case-file section specification, e.g. "NACA 0012", "biconvex 5%"
    mach: float
    alpha_deg: float = 0.0


CASES = (
    Case2D("naca0012_M0.80_a0", "NACA 0012", 0.80, 0.0),
    Case2D("naca0012_M0.80_a1", "NACA 0012", 0.80, 1.0),
    Case2D("naca0012_M0.75_a0", "NACA 0012", 0.75, 0.0),
    Case2D("naca0012_M0.75_a1", "NACA 0012", 0.75, 1.0),
    Case2D("biconvex5_M0.90_a0", "biconvex 5%", 0.90, 0.0),
    Case2D("biconvex5_M0.95_a0", "biconvex 5%", 0.95, 0.0),
    Case2D("biconvex4_M0.90_a0", "biconvex 4%", 0.90, 0.0),
    Case2D("biconvex4_M0.95_a0", "biconvex 4%", 0.95, 0.0),
)
CASE_BY_NAME = {c.name: c for c in CASES}


def cp_star_isentropic(mach: float, gamma: float = GAMMA) -> float:
    """Critical pressure coefficient of the Euler equations (isentropic flow)."""
    r = (2.0 + (gamma - 1.0) * mach**2) / (gamma + 1.0)
    return 2.0 / (gamma * mach**2) * (r ** (gamma / (gamma - 1.0)) - 1.0)


def cp_star_tsd(mach: float, gamma: float = GAMMA) -> float:
    """The TSD's critical Cp, -2 u* (aerotsd.tsd.coefficients.TSDCoefficients.cp_star)."""
    return 2.0 * (mach**2 - 1.0) / ((gamma + 1.0) * mach**2)


@dataclass(frozen=True)
class Shock:
    x: float          # chord fraction; NaN when there is no compression through sonic on the chord
    jump: float       # Cp rise across it (> 0); NaN likewise
    cp_min: float     # lowest Cp on the surface (peak suction)
    kind: str = "shock"   # "shock"; "te": none on the chord, supersonic at the trailing edge; "none"


def shock(x: np.ndarray, cp: np.ndarray, cp_star: float, window: float = JUMP_WINDOW,
          min_jump: float = MIN_JUMP) -> Shock:
    """Shock on one surface from Cp at stations x (any order); see the module docstring."""
    o = np.argsort(x)
    x, cp = np.asarray(x, float)[o], np.asarray(cp, float)[o]
    sup = cp < cp_star
    idx = np.nonzero(sup[:-1] & ~sup[1:])[0]
    none = Shock(np.nan, np.nan, float(cp.min()), "te" if cp[-1] < cp_star else "none")
    if idx.size == 0:
        return none
    for a in idx[::-1]:
        xs = x[a] + (cp_star - cp[a]) / (cp[a + 1] - cp[a]) * (x[a + 1] - x[a])
        # the bracketing points always count (a coarse 3-D station cut can be sparser than the window)
        k = np.arange(x.size)
        before = ((x >= xs - window) & (x <= xs)) | (k == a)
        after = ((x >= xs) & (x <= xs + window)) | (k == a + 1)
        jump = float(cp[after].max() - cp[before].min())
        if jump >= min_jump:
            return Shock(float(xs), jump, float(cp.min()))
    return none


# --------------------------------------------------------------------------------------------
# TSD
# --------------------------------------------------------------------------------------------
TSD_GRID = dict(n_chord=80, cluster_le=0.3, cluster_te=0.3, x_upstream=20.0, x_downstream=20.0,
                z_far=20.0, dz0=0.5 / 80, stretch_x=1.12, stretch_z=1.12, n_span=1)
TSD_STEADY = dict(max_iter=1200, tol=1e-12, s_max=25.0)


def tsd_case(case: Case2D, coefficients: str = "nasa_ames", n_chord: int | None = None):
    """The quasi-2-D TSD case file of a 2-D case (chord 1, one span cell, symmetry both sides);
    grid and steady controls as the shock tests of tests/verification/test_tsd_2d.py."""
    from aerotsd.io.case import Case

    grid = dict(TSD_GRID)
    if n_chord is not None:
        grid.update(n_chord=n_chord, dz0=0.5 / n_chord)
    return Case.model_validate(dict(
        name=f"{case.name}_{coefficients}",
        flow=dict(mach=case.mach, alpha_deg=case.alpha_deg, coefficients=coefficients),
        geometry=dict(planform=dict(root_chord=1.0, tip_chord=1.0, semispan=1.0), section=case.section,
                      quasi_2d=True),
        grid=grid, run=dict(kind="steady", steady=TSD_STEADY), output=dict(plots=False)))


@dataclass
class TSDResult:
    x: np.ndarray
    cp_up: np.ndarray
    cp_lo: np.ndarray
    iterations: int
    rms: float
    wall_time_s: float


def run_tsd(case: Case2D, coefficients: str = "nasa_ames", n_chord: int | None = None) -> TSDResult:
    from aerotsd.grid.sheared import WING
    from aerotsd.run import execute, prepare

    res = execute(prepare(tsd_case(case, coefficients, n_chord)))
    if res.error:
        raise RuntimeError(f"TSD {case.name} ({coefficients}): {res.error}")
    g = res.grid
    on = g.surf[:, 0] == WING
    x = g.x_nodes()[on, 0]
    return TSDResult(x=x, cp_up=res.steady_loads.cp_up[on, 0], cp_lo=res.steady_loads.cp_lo[on, 0],
                     iterations=res.steady.iterations, rms=float(res.steady.rms[-1]),
                     wall_time_s=res.stats["wall_time_s"])


# --------------------------------------------------------------------------------------------
# Reference CSVs
# --------------------------------------------------------------------------------------------
def write_reference(path: Path, meta: dict, x, z, cp, side) -> None:
    """CSV with '# key: value' header lines, then x,z,cp,side (side: upper | lower)."""
    buf = io.StringIO()
    for k, v in meta.items():
        buf.write(f"# {k}: {v}\n")
    w = csv.writer(buf, lineterminator="\n")
    w.writerow(["x_c", "z_c", "cp", "side"])
    for row in sorted(zip(side, x, z, cp), key=lambda r: (r[0] != "upper", r[1])):
        w.writerow([f"{row[1]:.6f}", f"{row[2]:.6f}", f"{row[3]:.6f}", row[0]])
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(buf.getvalue())


@dataclass
class Reference:
    meta: dict
    x_up: np.ndarray
    cp_up: np.ndarray
    x_lo: np.ndarray
    cp_lo: np.ndarray


def read_reference(path: Path) -> Reference:
    meta, rows = {}, []
    for line in Path(path).read_text().splitlines():
        if line.startswith("#"):
            k, _, v = line[1:].partition(":")
            meta[k.strip()] = v.strip()
        elif line and not line.startswith("x_c"):
            rows.append(line.split(","))
    x = np.array([float(r[0]) for r in rows])
    cp = np.array([float(r[2]) for r in rows])
    up = np.array([r[3] == "upper" for r in rows])
    return Reference(meta, x[up], cp[up], x[~up], cp[~up])
