"""Driver of the 2-D Euler references: mesh, case, run (background, restartable), extraction.

    python validation/euler/euler2d.py run [CASE ...] [--mesh medium] [--background]
    python validation/euler/euler2d.py extract [CASE ...] [--mesh medium]
    python validation/euler/euler2d.py status

Run directories go to out/euler/<case>_<mesh>/ (not committed); `extract` writes
validation/euler/reference/<case>_<mesh>.csv. A run that is interrupted continues from its last
written iteration when started again (controlDict startFrom latestTime); a finished one is skipped.
One process, serial OpenFOAM under `nice -n 10`, cases one after the other.
"""

from __future__ import annotations

import argparse
import json
import sys
import time
from pathlib import Path

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE))
ROOT = HERE.parents[1]

import foam  # noqa: E402
from compare import CASE_BY_NAME, CASES, REFERENCE, Case2D, cp_star_isentropic, shock, write_reference  # noqa: E402

# Three meshes of refinement ratio 1.5 in both directions (the mesh study); medium for all cases.
# The first layer is about the chord-wise spacing at mid-chord: Euler needs no thin wall layer,
# and local time stepping converges at the pace of the smallest cells.
MESHES = {
    "coarse": foam.OMeshSpec(n_around=128, n_normal=32, ds0=7.5e-3),
    "medium": foam.OMeshSpec(n_around=192, n_normal=48, ds0=5.0e-3),
    "fine": foam.OMeshSpec(n_around=288, n_normal=72, ds0=3.33e-3),
}
RUNS = {"coarse": foam.RunSpec(min_iterations=4000, max_iterations=12000),
        "medium": foam.RunSpec(min_iterations=5000, max_iterations=9000),
        "fine": foam.RunSpec(min_iterations=2000, max_iterations=6000)}
# Initial fields: uniform flow, except the fine mesh of the study, mapped from the converged medium
# solution of the same flow. (Mapping from another Mach number or incidence is not used: the
# stagnation state and the circulation then adjust over thousands of iterations while the shock
# hardly moves, which the shock criterion would take for convergence.)
START_FROM = {("naca0012_M0.80_a0", "fine"): ("naca0012_M0.80_a0", "medium")}
STUDY_CASE = "naca0012_M0.80_a0"
OUT = ROOT / "out" / "euler"


def case_dir(case: Case2D, mesh: str) -> Path:
    return OUT / f"{case.name}_{mesh}"


def setup(case: Case2D, mesh: str) -> Path:
    from aerotsd.geometry import section_from_spec

    d = case_dir(case, mesh)
    run = RUNS[mesh]
    if (d / "system" / "controlDict").exists():
        return d
    X = foam.o_mesh(section_from_spec(case.section), MESHES[mesh])
    size = foam.write_polymesh_2d(X, d)
    foam.write_case(d, foam.FlowSpec(case.mach, case.alpha_deg), run)
    src = START_FROM.get((case.name, mesh))
    if src is not None and case_dir(CASE_BY_NAME[src[0]], src[1]).exists():
        foam.map_fields(case_dir(CASE_BY_NAME[src[0]], src[1]), d)
        (d / "started_from.txt").write_text(f"{src[0]} {src[1]}\n")
    (d / "mesh.json").write_text(json.dumps(dict(size, spec=MESHES[mesh].__dict__)))
    return d


def shock_monitor(case: Case2D):
    """Shock positions on the upper and lower surface (x/c; NaN where none): the run ends when
    they move less than RunSpec.monitor_tol per write interval."""
    cs = cp_star_isentropic(case.mach)

    def f(w):
        n = len(w.x)
        return [shock(w.x[:n // 2], w.cp[:n // 2], cs).x, shock(w.x[n // 2:], w.cp[n // 2:], cs).x]
    return f


def run(cases, mesh: str, log=print) -> None:
    env = foam.foam_env()
    for c in cases:
        d = setup(c, mesh)
        log(f"{d.name}: from iteration {int(foam.written_times(d)[-1])}")
        r = foam.run_solver(d, foam.FlowSpec(c.mach, c.alpha_deg), RUNS[mesh], env, log, shock_monitor(c))
        log(f"{d.name}: stopped at {r}")
        extract([c], mesh, log)


def extract(cases, mesh: str, log=print) -> None:
    env = foam.foam_env()
    for c in cases:
        d = case_dir(c, mesh)
        flow = foam.FlowSpec(c.mach, c.alpha_deg)
        w = foam.wall_cp(d, flow)
        r = foam.residual(d, flow, shock_monitor(c))
        size = json.loads((d / "mesh.json").read_text())
        wall = json.loads((d / "wall_time.json").read_text())["wall_time_s"]
        spec = size["spec"]
        meta = {
            "case": c.name, "section": c.section, "mach": c.mach, "alpha_deg": c.alpha_deg,
            "solver": "rhoCentralFoam (Kurganov-Tadmor central flux, vanLeer reconstruction, local time stepping, maxCo 0.5), inviscid",
            "openfoam_version": foam.foam_version(env),
            "mesh": f"{mesh}: structured O-mesh {size['n_around']} x {size['n_normal']} = {size['cells']} hexahedra, "
                    f"first layer {spec['ds0']} c, far field {spec['r_far']} c",
            "boundary": "slip wall; freestreamVelocity / freestreamPressure far field",
            "started_from": ((d / "started_from.txt").read_text().strip() + " (mapFields)")
                            if (d / "started_from.txt").exists() else "uniform flow",
            "iterations": r["iterations"],
            "residual": f"rms d(rho)/rho_inf per iteration over the last {RUNS[mesh].write_every} = {r['drho_rms_per_iter']:.2e}; "
                        f"max |dCp| at the wall over them = {r['dcp_wall_max']:.2e}; "
                        f"largest shock movement over each of the last two = {r['dmonitor']:.1e} c",
            "wall_time_s": f"{wall:.0f} (one core, nice 10, shared 2-core machine)",
            "columns": "x_c, z_c: wall face centre / chord; cp: (p_cell - p_inf)/q_inf of the wall cell",
        }
        side = _sides(w)
        write_reference(REFERENCE / f"{c.name}_{mesh}.csv", meta, w.x, w.z, w.cp, side)
        log(f"{d.name}: wrote reference ({r})")


def _sides(w) -> list[str]:
    """Wall faces in mesh order run TE -> upper -> LE -> lower -> TE: the first half is upper."""
    n = len(w.x)
    return ["upper" if i < n // 2 else "lower" for i in range(n)]


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("action", choices=["run", "extract", "status", "all"])
    ap.add_argument("cases", nargs="*", help=f"case names (default all): {', '.join(CASE_BY_NAME)}")
    ap.add_argument("--mesh", default="medium", choices=list(MESHES))
    ap.add_argument("--background", action="store_true", help="detach; log to out/euler/driver.log")
    a = ap.parse_args(argv)
    cases = [CASE_BY_NAME[n] for n in a.cases] if a.cases else list(CASES)
    if a.background:
        return foam.detach([sys.executable, __file__, a.action, *a.cases, "--mesh", a.mesh], OUT)
    log = lambda s: print(time.strftime("%H:%M:%S"), s, flush=True)  # noqa: E731
    if a.action == "run":
        run(cases, a.mesh, log)
    elif a.action == "extract":
        extract(cases, a.mesh, log)
    elif a.action == "all":
        # the whole set: the study case on three meshes, then every case on the medium mesh
        study = [CASE_BY_NAME[STUDY_CASE]]
        run(study, "medium", log)
        run(study, "coarse", log)
        run(study, "fine", log)
        others = [c for c in cases if c.name != STUDY_CASE]
        run(others, "coarse", log)      # every case on the coarse mesh first (about 5 min each)
        run(others, "medium", log)
    else:
        for m in MESHES:
            for c in CASES:
                d = case_dir(c, m)
                if d.exists():
                    ts = foam.written_times(d)
                    log(f"{d.name}: iteration {int(ts[-1])}, "
                        f"{foam.residual(d, foam.FlowSpec(c.mach, c.alpha_deg), shock_monitor(c))}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
