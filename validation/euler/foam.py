"""OpenFOAM Euler reference: structured O-mesh around a section, the rhoCentralFoam case, the run
(serial, niced, restartable from its last written time) and the wall-Cp extraction.

The mesh and case writers take the project's geometry objects (``aerotsd.geometry.Section``); the
case, run and extraction functions work on any polyMesh with the patches ``wall``, ``farfield`` and
(2-D only) ``frontAndBack``, so a 3-D mesh of a lifting surface can reuse them.

Units: SI inside OpenFOAM (air, T = 300 K, p = 1e5 Pa, chord 1 m); everything returned is
dimensionless (x/c, Cp).
"""

from __future__ import annotations

import json
import os
import re
import shutil
import subprocess
import time
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

GAMMA = 1.4
P_INF = 1.0e5            # Pa
T_INF = 300.0            # K
RR = 8314.47             # J/(kmol K), OpenFOAM v1912's universal gas constant
MOL_WEIGHT = 28.9        # kg/kmol
R_GAS = RR / MOL_WEIGHT
CP_GAS = GAMMA / (GAMMA - 1.0) * R_GAS      # so that Cp/Cv = 1.4
A_INF = float(np.sqrt(GAMMA * R_GAS * T_INF))


# --------------------------------------------------------------------------------------------
# Mesh
# --------------------------------------------------------------------------------------------
@dataclass(frozen=True)
class OMeshSpec:
    """Structured O-mesh: ``n_around`` wall faces (even), ``n_normal`` layers to ``r_far`` chords,
    first layer ``ds0`` chords, grown geometrically."""
    n_around: int = 256
    n_normal: int = 64
    ds0: float = 2.0e-3
    r_far: float = 40.0
    le_te_weight: float = 2.0        # extra point density at sharp or round edges
    edge_length: float = 0.03        # chord fraction over which that density decays
    curvature_weight: float = 0.4    # density ~ sqrt(curvature) at a round nose

    @property
    def cells(self) -> int:
        return self.n_around * self.n_normal


def wall_points(section, spec: OMeshSpec) -> np.ndarray:
    """Closed counter-clockwise wall loop [n_around, 2] (x/c, z/c): TE, upper surface, LE, lower.

    Points equidistribute the density 1 + a sqrt(kappa) + b (e^{-x/l} + e^{-(1-x)/l}) in arc length
    (kappa the curvature), which resolves a round nose and the corners of sharp edges.
    """
    if spec.n_around % 2:
        raise ValueError(f"mesh.n_around: must be even; got {spec.n_around}")
    beta = np.linspace(0.0, np.pi, 20001)
    x = 0.5 * (1.0 + np.cos(beta))                        # TE (x = 1) to LE (x = 0)
    zc, h = section.camber(x), section.half_thickness(x)
    out = []
    for sign in (+1.0, -1.0):
        z = zc + sign * h
        dx, dz = np.gradient(x, beta), np.gradient(z, beta)
        ddx, ddz = np.gradient(dx, beta), np.gradient(dz, beta)
        kappa = np.abs(dx * ddz - dz * ddx) / np.maximum((dx * dx + dz * dz) ** 1.5, 1e-300)
        kappa = np.minimum(kappa, 1.0e4)
        ds = np.hypot(np.diff(x), np.diff(z))
        rho = (1.0 + spec.curvature_weight * np.sqrt(kappa)
               + spec.le_te_weight * (np.exp(-x / spec.edge_length) + np.exp(-(1.0 - x) / spec.edge_length)))
        w = np.concatenate([[0.0], np.cumsum(0.5 * (rho[1:] + rho[:-1]) * ds)])
        t = np.linspace(0.0, w[-1], spec.n_around // 2 + 1)
        bt = np.interp(t, w, beta)
        xs = 0.5 * (1.0 + np.cos(bt))
        zs = section.camber(xs) + sign * section.half_thickness(xs)
        out.append(np.column_stack([xs, zs]))
    upper, lower = out
    return np.vstack([upper[:-1], lower[::-1][:-1]])      # TE, upper to LE, lower back to TE


def layer_heights(spec: OMeshSpec) -> np.ndarray:
    """Geometric layer heights [n_normal] summing to r_far, the first ds0."""
    lo, hi = 1.0 + 1e-9, 2.0
    for _ in range(200):
        q = 0.5 * (lo + hi)
        s = spec.ds0 * (q ** spec.n_normal - 1.0) / (q - 1.0)
        lo, hi = (q, hi) if s < spec.r_far else (lo, q)
    return spec.ds0 * q ** np.arange(spec.n_normal)


def o_mesh(section, spec: OMeshSpec) -> np.ndarray:
    """Node coordinates [n_normal + 1, n_around, 2] of an O-mesh marched out from the wall.

    Each layer moves along the normals of the previous one, smoothed over a number of neighbours
    that grows with the layer height relative to the local spacing (an algebraic stand-in for
    hyperbolic grid generation): orthogonal at the wall, fanning smoothly out of sharp edges,
    near-circular at the far field. Every cell is checked for positive area.
    """
    X = np.empty((spec.n_normal + 1, spec.n_around, 2))
    X[0] = wall_points(section, spec)
    for j, hj in enumerate(layer_heights(spec)):
        cur = X[j]
        t = np.roll(cur, -1, axis=0) - np.roll(cur, 1, axis=0)
        n = np.column_stack([t[:, 1], -t[:, 0]])
        n /= np.linalg.norm(n, axis=1)[:, None]
        spacing = 0.5 * np.linalg.norm(t, axis=1)
        passes = int(min(200, 2 + 4.0 * hj / np.median(spacing)))
        for _ in range(passes):
            n = 0.5 * n + 0.25 * (np.roll(n, 1, axis=0) + np.roll(n, -1, axis=0))
            n /= np.linalg.norm(n, axis=1)[:, None]
        new = cur + hj * n
        # tangential smoothing only (a Laplacian would shrink the convex layer)
        lap = 0.5 * (np.roll(new, 1, axis=0) + np.roll(new, -1, axis=0)) - new
        tt = np.roll(new, -1, axis=0) - np.roll(new, 1, axis=0)
        tt /= np.linalg.norm(tt, axis=1)[:, None]
        eps = min(0.5, 0.05 * (j + 1) / spec.n_normal * 10)
        new += eps * np.sum(lap * tt, axis=1)[:, None] * tt
        X[j + 1] = new
    area = _cell_areas(X)
    if np.any(area <= 0.0):
        j, i = np.unravel_index(np.argmin(area), area.shape)
        raise ValueError(f"mesh: folded cell at layer {j}, index {i} (area {area[j, i]:.3e}); "
                         "reduce mesh.ds0 growth or increase mesh.n_normal")
    return X


def _cell_areas(X):
    a, b = X[:-1], np.roll(X[:-1], -1, axis=1)
    c, d = np.roll(X[1:], -1, axis=1), X[1:]
    # shoelace of a -> b -> c -> d (clockwise: i runs counter-clockwise, j outward), negated
    return -0.5 * ((a[..., 0] * b[..., 1] - b[..., 0] * a[..., 1]) + (b[..., 0] * c[..., 1] - c[..., 0] * b[..., 1])
                  + (c[..., 0] * d[..., 1] - d[..., 0] * c[..., 1]) + (d[..., 0] * a[..., 1] - a[..., 0] * d[..., 1]))


def _header(cls: str, obj: str, location: str = "") -> str:
    loc = f'    location    "{location}";\n' if location else ""
    return ("FoamFile\n{\n    version     2.0;\n    format      ascii;\n"
            f"    class       {cls};\n{loc}    object      {obj};\n}}\n\n")


def write_polymesh_2d(X: np.ndarray, case: Path, span: float = 0.1) -> dict:
    """Write constant/polyMesh of the O-mesh X [nj + 1, ni, 2] (x, z) extruded one cell in y.

    Patches: wall (j = 0), farfield (j = nj), frontAndBack (empty). Faces are oriented from owner
    to neighbour (checked numerically) and internal faces are in upper-triangular order.
    Returns the mesh size.
    """
    nj1, ni, _ = X.shape
    nj = nj1 - 1
    npl = nj1 * ni
    pts = np.empty((2 * npl, 3))
    for k, y in enumerate((0.0, span)):
        pts[k * npl:(k + 1) * npl] = np.column_stack([X[..., 0].ravel(), np.full(npl, y), X[..., 1].ravel()])

    def p(i, j, k):
        return k * npl + j * ni + (i % ni)

    def c(i, j):
        return j * ni + (i % ni)

    cc = np.zeros((nj * ni, 3))
    for j in range(nj):
        for i in range(ni):
            q = [p(i, j, 0), p(i + 1, j, 0), p(i + 1, j + 1, 0), p(i, j + 1, 0)]
            cc[c(i, j)] = pts[q].mean(axis=0) + np.array([0.0, 0.5 * span, 0.0])

    internal = []
    for j in range(nj):
        for i in range(ni):                          # face at i-line i between cells i-1 and i
            a, b = sorted((c(i - 1, j), c(i, j)))
            internal.append((a, b, [p(i, j, 0), p(i, j + 1, 0), p(i, j + 1, 1), p(i, j, 1)]))
    for j in range(1, nj):
        for i in range(ni):
            internal.append((c(i, j - 1), c(i, j), [p(i, j, 0), p(i, j, 1), p(i + 1, j, 1), p(i + 1, j, 0)]))
    internal.sort(key=lambda f: (f[0], f[1]))
    wall = [(c(i, 0), [p(i, 0, 0), p(i + 1, 0, 0), p(i + 1, 0, 1), p(i, 0, 1)]) for i in range(ni)]
    far = [(c(i, nj - 1), [p(i, nj, 0), p(i + 1, nj, 0), p(i + 1, nj, 1), p(i, nj, 1)]) for i in range(ni)]
    fb = []
    for j in range(nj):
        for i in range(ni):
            fb.append((c(i, j), [p(i, j, 0), p(i + 1, j, 0), p(i + 1, j + 1, 0), p(i, j + 1, 0)]))
            fb.append((c(i, j), [p(i, j, 1), p(i, j + 1, 1), p(i + 1, j + 1, 1), p(i + 1, j, 1)]))

    def oriented(verts, towards):
        v = pts[verts]
        nrm = np.cross(v[2] - v[0], v[3] - v[1])
        return verts if np.dot(nrm, towards - v.mean(axis=0)) > 0.0 else verts[::-1]

    faces, owner, neigh = [], [], []
    for a, b, v in internal:
        faces.append(oriented(v, cc[b]))
        owner.append(a)
        neigh.append(b)
    patches = []
    for name, lst, kind in (("wall", wall, "wall"), ("farfield", far, "patch"), ("frontAndBack", fb, "empty")):
        patches.append((name, kind, len(faces), len(lst)))
        for o, v in lst:
            faces.append(oriented(v, 2.0 * pts[v].mean(axis=0) - cc[o]))
            owner.append(o)

    d = case / "constant" / "polyMesh"
    d.mkdir(parents=True, exist_ok=True)
    with open(d / "points", "w") as f:
        f.write(_header("vectorField", "points", "constant/polyMesh"))
        f.write(f"{len(pts)}\n(\n" + "".join(f"({x:.12g} {y:.12g} {z:.12g})\n" for x, y, z in pts) + ")\n")
    with open(d / "faces", "w") as f:
        f.write(_header("faceList", "faces", "constant/polyMesh"))
        f.write(f"{len(faces)}\n(\n" + "".join("4(%d %d %d %d)\n" % tuple(v) for v in faces) + ")\n")
    note = f"nPoints:{len(pts)}  nCells:{nj * ni}  nFaces:{len(faces)}  nInternalFaces:{len(internal)}"
    for name, data in (("owner", owner), ("neighbour", neigh)):
        with open(d / name, "w") as f:
            f.write(_header("labelList", name, "constant/polyMesh").replace("FoamFile\n{\n", "FoamFile\n{\n    note        \"%s\";\n" % note))
            f.write(f"{len(data)}\n(\n" + "\n".join(map(str, data)) + "\n)\n")
    with open(d / "boundary", "w") as f:
        f.write(_header("polyBoundaryMesh", "boundary", "constant/polyMesh"))
        f.write(f"{len(patches)}\n(\n")
        for name, kind, start, n in patches:
            extra = "        inGroups    List<word> 1(wall);\n" if kind == "wall" else ""
            f.write(f"    {name}\n    {{\n        type        {kind};\n{extra}"
                    f"        nFaces      {n};\n        startFace   {start};\n    }}\n")
        f.write(")\n")
    return dict(cells=nj * ni, n_around=ni, n_normal=nj, points=len(pts))


# --------------------------------------------------------------------------------------------
# Case
# --------------------------------------------------------------------------------------------
@dataclass(frozen=True)
class FlowSpec:
    mach: float
    alpha_deg: float = 0.0


@dataclass(frozen=True)
class RunSpec:
    """Local time stepping (pseudo-time, one unit per iteration), fields written every
    ``write_every`` iterations (the last two kept: the residual is their difference). The run goes
    in chunks of ``chunk`` iterations until the wall Cp changes by less than ``dcp_tol`` over one
    write interval, or the monitored quantities (e.g. shock positions, chord fractions) by less
    than ``monitor_tol`` over each of the last two intervals, but not before ``min_iterations``
    (the shock can creep while a slow mode, e.g. the circulation, is still building up), or
    ``max_iterations``."""
    max_iterations: int = 12000
    min_iterations: int = 0
    chunk: int = 1000
    write_every: int = 500
    dcp_tol: float = 5.0e-3
    monitor_tol: float = 2.0e-3
    max_co: float = 0.5
    keep_times: int = 0        # > 0: after each chunk delete all but the last keep_times written times (3-D disk use)


def free_stream_velocity(flow: FlowSpec) -> np.ndarray:
    a = np.radians(flow.alpha_deg)
    u = flow.mach * A_INF
    return np.array([u * np.cos(a), 0.0, u * np.sin(a)])


def write_case(case: Path, flow: FlowSpec, run: RunSpec, two_d: bool = True, symmetry: bool = False) -> None:
    """Fields, thermophysics (inviscid air, gamma = 1.4) and controls of a rhoCentralFoam LTS case.

    Wall: slip (U), zeroGradient (p, T). Far field: freestreamVelocity / freestreamPressure, which
    impose U at inflow and p at outflow and extrapolate the other (the subsonic characteristic
    split), T inletOutlet. ``symmetry``: a patch ``symmetry`` of type symmetryPlane (a half model).
    """
    U = free_stream_velocity(flow)
    uv = f"({U[0]:.10g} {U[1]:.10g} {U[2]:.10g})"
    empty = "    frontAndBack { type empty; }\n" if two_d else ""
    empty += "    symmetry { type symmetryPlane; }\n" if symmetry else ""
    fields = {
        "U": ("volVectorField", "[0 1 -1 0 0 0 0]", f"uniform {uv}",
              f"    wall {{ type slip; }}\n    farfield {{ type freestreamVelocity; freestreamValue uniform {uv}; value uniform {uv}; }}\n"),
        "p": ("volScalarField", "[1 -1 -2 0 0 0 0]", f"uniform {P_INF:.10g}",
              f"    wall {{ type zeroGradient; }}\n    farfield {{ type freestreamPressure; freestreamValue uniform {P_INF:.10g}; supersonic false; value uniform {P_INF:.10g}; }}\n"),
        "T": ("volScalarField", "[0 0 0 1 0 0 0]", f"uniform {T_INF:.10g}",
              f"    wall {{ type zeroGradient; }}\n    farfield {{ type inletOutlet; inletValue uniform {T_INF:.10g}; value uniform {T_INF:.10g}; }}\n"),
    }
    (case / "0").mkdir(parents=True, exist_ok=True)
    for name, (cls, dim, internal, bcs) in fields.items():
        (case / "0" / name).write_text(_header(cls, name, "0") + f"dimensions {dim};\ninternalField {internal};\n"
                                       f"boundaryField\n{{\n{bcs}{empty}}}\n")
    const = case / "constant"
    const.mkdir(exist_ok=True)
    (const / "thermophysicalProperties").write_text(_header("dictionary", "thermophysicalProperties") + f"""\
thermoType
{{
    type            hePsiThermo;
    mixture         pureMixture;
    transport       const;
    thermo          hConst;
    equationOfState perfectGas;
    specie          specie;
    energy          sensibleInternalEnergy;
}}
mixture
{{
    specie {{ molWeight {MOL_WEIGHT}; }}
    thermodynamics {{ Cp {CP_GAS:.10g}; Hf 0; }}
    transport {{ mu 0; Pr 1; }}
}}
""")
    (const / "turbulenceProperties").write_text(_header("dictionary", "turbulenceProperties") + "simulationType laminar;\n")
    sysd = case / "system"
    sysd.mkdir(exist_ok=True)
    (sysd / "controlDict").write_text(_header("dictionary", "controlDict") + f"""\
application     rhoCentralFoam;
startFrom       latestTime;
startTime       0;
stopAt          endTime;
endTime         {run.chunk};
deltaT          1;
writeControl    timeStep;
writeInterval   {run.write_every};
purgeWrite      2;
writeFormat     ascii;
writePrecision  10;
writeCompression off;
timeFormat      general;
timePrecision   8;
runTimeModifiable false;
adjustTimeStep  no;
maxCo           {run.max_co};
maxDeltaT       1;
rDeltaTSmoothingCoeff 0.02;
""")
    (sysd / "fvSchemes").write_text(_header("dictionary", "fvSchemes") + """\
fluxScheme      Kurganov;
ddtSchemes      { default localEuler; }
gradSchemes     { default Gauss linear; }
divSchemes      { default none; div(tauMC) Gauss linear; }
laplacianSchemes { default Gauss linear corrected; }
interpolationSchemes
{
    default         linear;
    reconstruct(rho) vanLeer;
    reconstruct(U)  vanLeerV;
    reconstruct(T)  vanLeer;
}
snGradSchemes   { default corrected; }
""")
    (sysd / "fvSolution").write_text(_header("dictionary", "fvSolution") + """\
solvers
{
    "(rho|rhoU|rhoE)" { solver diagonal; }
    U { solver smoothSolver; smoother GaussSeidel; nSweeps 2; tolerance 1e-09; relTol 0.01; }
    e { $U; tolerance 1e-10; relTol 0; }
}
""")


# --------------------------------------------------------------------------------------------
# Run (serial, niced, restartable)
# --------------------------------------------------------------------------------------------
DEBIAN_BASHRC = "/usr/share/openfoam/etc/bashrc"     # where Debian's package `openfoam` puts it


def foam_env() -> dict:
    """Environment of the installed OpenFOAM: its etc/bashrc (``$FOAM_BASHRC``, else
    ``$WM_PROJECT_DIR/etc/bashrc``, else Debian's location) sourced; raises if OpenFOAM is absent."""
    if shutil.which("rhoCentralFoam") is None:
        raise FileNotFoundError("rhoCentralFoam not found: install OpenFOAM (Debian package 'openfoam')")
    if os.environ.get("WM_PROJECT_VERSION"):
        return dict(os.environ)                      # already sourced
    cands = [os.environ.get("FOAM_BASHRC"), os.environ.get("WM_PROJECT_DIR") and
             os.path.join(os.environ["WM_PROJECT_DIR"], "etc", "bashrc"), DEBIAN_BASHRC]
    for rc in filter(None, cands):
        if Path(rc).exists():
            out = subprocess.run(["bash", "-c", f"source '{rc}' >/dev/null 2>&1; env -0"], capture_output=True, check=True)
            return dict(kv.split("=", 1) for kv in out.stdout.decode().split("\0") if "=" in kv)
    raise FileNotFoundError("OpenFOAM's etc/bashrc not found: set FOAM_BASHRC to its path")


def foam_version(env: dict | None = None) -> str:
    env = env or foam_env()
    return env.get("WM_PROJECT_VERSION", "unknown")


def written_times(case: Path) -> list[float]:
    ts = []
    for d in case.iterdir():
        try:
            ts.append(float(d.name))
        except ValueError:
            continue
    return sorted(ts)


def map_fields(source: Path, target: Path, env: dict | None = None) -> None:
    """Initial fields of ``target`` interpolated from the latest time of ``source`` (mapFields,
    same patches): a finer mesh starts from a coarser solution."""
    env = env or foam_env()
    with open(target / "log.mapFields", "w") as out:
        subprocess.run(["nice", "-n", "10", "mapFields", str(source), "-case", str(target), "-consistent",
                        "-sourceTime", "latestTime"], stdout=out, stderr=subprocess.STDOUT, env=env, check=True)


def set_control(case: Path, key: str, value) -> None:
    """Set one entry of system/controlDict (endTime, writeInterval, ...)."""
    cd = case / "system" / "controlDict"
    cd.write_text(re.sub(rf"^{key}\s+\S+;", f"{key:<15} {value};", cd.read_text(), flags=re.M))


def write_decompose_dict(case: Path, procs: int, split: tuple = (1, 2, 1)) -> None:
    """decomposeParDict for ``procs`` subdomains, method hierarchical (Debian's v1912 has only a
    stub of scotch); ``split`` the number of pieces along x, y, z (their product = procs)."""
    if int(np.prod(split)) != procs:
        raise ValueError(f"procs: {procs} subdomains, but split {split} makes {int(np.prod(split))}")
    (case / "system" / "decomposeParDict").write_text(_header("dictionary", "decomposeParDict") + f"""\
numberOfSubdomains {procs};
method          hierarchical;
hierarchicalCoeffs {{ n ({split[0]} {split[1]} {split[2]}); delta 0.001; order xyz; }}
""")


def _processor_times(case: Path) -> list[float]:
    p = case / "processor0"
    return written_times(p) if p.exists() else []


def run_solver(case: Path, flow: FlowSpec, run: RunSpec, env: dict | None = None, log=None,
               monitor=None, procs: int = 1, split: tuple | None = None) -> dict:
    """Run rhoCentralFoam under ``nice -n 10`` in chunks from the latest written time (restart)
    until converged (see RunSpec) or ``run.max_iterations``; appends to log.solver and adds the wall
    time to ``wall_time.json``. ``monitor(WallCp) -> array`` gives the quantities whose change also
    ends the run. Returns the last residual record.

    ``procs`` > 1: decomposed (decomposePar, hierarchical, ``split`` pieces along x, y, z; default
    all along y), run with ``mpirun --allow-run-as-root -np procs ... -parallel``, and every chunk's
    new times reconstructed (reconstructPar -newTimes) so that the residual and the extraction read
    the case directory as in a serial run."""
    env = env or foam_env()
    rec = case / "wall_time.json"
    if procs > 1 and not _processor_times(case):
        write_decompose_dict(case, procs, split or (1, procs, 1))
        with open(case / "log.decomposePar", "w") as out:
            subprocess.run(["nice", "-n", "10", "decomposePar", "-force", "-latestTime", "-case", str(case)], stdout=out,
                           stderr=subprocess.STDOUT, env=env, check=True)
    while True:
        start = int(max(written_times(case)[-1], max(_processor_times(case), default=0.0)))
        r = residual(case, flow, monitor)
        done = r["dcp_wall_max"] < run.dcp_tol or r["dmonitor"] < run.monitor_tol
        if start >= run.max_iterations or (done and start >= run.min_iterations):
            return r
        set_control(case, "endTime", min(start + run.chunk, run.max_iterations))
        t0 = time.time()
        cmd = ["nice", "-n", "10", "rhoCentralFoam", "-case", str(case)]
        if procs > 1:
            cmd = ["nice", "-n", "10", "mpirun", "--allow-run-as-root", "-np", str(procs),
                   "rhoCentralFoam", "-parallel", "-case", str(case)]
        with open(case / "log.solver", "a") as out:
            proc = subprocess.run(cmd, stdout=out, stderr=subprocess.STDOUT, env=env)
            if procs > 1 and proc.returncode == 0:
                proc = subprocess.run(["nice", "-n", "10", "reconstructPar", "-newTimes", "-case", str(case)],
                                      stdout=out, stderr=subprocess.STDOUT, env=env)
        wall = time.time() - t0
        total = json.loads(rec.read_text())["wall_time_s"] if rec.exists() else 0.0
        rec.write_text(json.dumps(dict(wall_time_s=total + wall)))
        if proc.returncode:
            raise RuntimeError(f"rhoCentralFoam failed in {case} (rc {proc.returncode}); see log.solver")
        if run.keep_times > 0:
            for t in [t for t in written_times(case) if t > 0][:-run.keep_times]:
                shutil.rmtree(case / _time_dir(case, t))
            for pdir in sorted(case.glob("processor*")):
                for t in [t for t in written_times(pdir) if t > 0][:-run.keep_times]:
                    shutil.rmtree(pdir / _time_dir(pdir, t))
        if log:
            r = residual(case, flow, monitor)
            log(f"{case.name}: iteration {r['iterations']}, drho {r['drho_rms_per_iter']:.2e}, "
                f"dCp_wall {r['dcp_wall_max']:.2e}, monitor {r['monitor']} (change {r['dmonitor']:.1e}), "
                f"wall {total + wall:.0f} s")


# --------------------------------------------------------------------------------------------
# Extraction
# --------------------------------------------------------------------------------------------
def _read_list(path: Path, kind=float) -> list:
    text = path.read_text()
    body = text[text.index("}", text.index("FoamFile")) + 1:]
    m = re.search(r"^\s*(\d+)\s*\(", body, re.M)
    n = int(m.group(1))
    items = body[m.end():]
    if kind == "vector":
        v = np.array(re.findall(r"\(([^()]*)\)", items[: items.rfind(")")])[:n], dtype=str)
        return np.array([s.split() for s in v], dtype=float)
    if kind == "face":
        return [list(map(int, s.split())) for s in re.findall(r"\d+\(([^()]*)\)", items)[:n]]
    return np.array(items.split(")")[0].split(), dtype=kind)


def read_boundary(case: Path) -> dict:
    text = (case / "constant/polyMesh/boundary").read_text()
    out = {}
    for name, body in re.findall(r"(\w+)\s*\{([^}]*)\}", text):
        n, s = re.search(r"nFaces\s+(\d+)", body), re.search(r"startFace\s+(\d+)", body)
        if n and s:
            out[name] = (int(s.group(1)), int(n.group(1)))
    return out


def read_internal_field(path: Path) -> np.ndarray:
    text = path.read_text()
    m = re.search(r"internalField\s+nonuniform\s+List<scalar>\s*(\d+)\s*\(", text)
    if m is None:
        u = re.search(r"internalField\s+uniform\s+([-+.eE\d]+)", text)
        raise ValueError(f"{path}: uniform internal field {u.group(1) if u else '?'}")
    n = int(m.group(1))
    return np.array(text[m.end(): text.index(")", m.end())].split(), dtype=float)[:n]


@dataclass
class WallCp:
    x: np.ndarray        # face-centre x/c
    y: np.ndarray        # face-centre y/c (span)
    z: np.ndarray        # face-centre z/c
    cp: np.ndarray       # owner-cell Cp (zeroGradient wall)
    meta: dict = field(default_factory=dict)


def wall_cp(case: Path, flow: FlowSpec, time_name: str | None = None) -> WallCp:
    """Cp at the wall faces (face centres; p of the owner cells, as the zeroGradient wall sees it)
    at the latest (or given) written time."""
    times = written_times(case)
    tn = time_name or _time_dir(case, times[-1])
    pts = _read_list(case / "constant/polyMesh/points", "vector")
    faces = _read_list(case / "constant/polyMesh/faces", "face")
    owner = _read_list(case / "constant/polyMesh/owner", int)
    start, n = read_boundary(case)["wall"]
    cen = np.array([pts[faces[f]].mean(axis=0) for f in range(start, start + n)])
    p = read_internal_field(case / tn / "p")
    q = 0.5 * GAMMA * P_INF * flow.mach**2
    return WallCp(x=cen[:, 0], y=cen[:, 1], z=cen[:, 2], cp=(p[owner[start:start + n]] - P_INF) / q)


def _time_dir(case: Path, t: float) -> str:
    for d in case.iterdir():
        try:
            if float(d.name) == t:
                return d.name
        except ValueError:
            pass
    raise FileNotFoundError(f"{case}: no time directory {t}")


def residual(case: Path, flow: FlowSpec, monitor=None) -> dict:
    """Convergence of the last write interval: rms change of rho per iteration / rho_inf and the
    largest change of wall Cp between the last two written times; with ``monitor``, its values at
    the last time and their largest change over each of the last two intervals (NaN = absent:
    two NaNs count as no change)."""
    times = [t for t in written_times(case) if t > 0]
    out = dict(iterations=int(times[-1]) if times else 0, drho_rms_per_iter=float("nan"),
               dcp_wall_max=float("nan"), monitor=None, dmonitor=float("inf"))
    if len(times) < 2:
        return out
    names = [_time_dir(case, t) for t in times[-3:]]
    a, b = names[-2:]
    ra, rb = read_internal_field(case / a / "rho"), read_internal_field(case / b / "rho")
    rho_inf = P_INF / (R_GAS * T_INF)
    out["drho_rms_per_iter"] = float(np.sqrt(np.mean((rb - ra) ** 2)) / rho_inf / (times[-1] - times[-2]))
    walls = [wall_cp(case, flow, n) for n in names]
    out["dcp_wall_max"] = float(np.max(np.abs(walls[-1].cp - walls[-2].cp)))
    if monitor is not None and len(walls) == 3:
        m = [np.asarray(monitor(w), float) for w in walls]
        ch = [np.where(np.isnan(u) & np.isnan(v), 0.0, np.abs(v - u)) for u, v in zip(m[:-1], m[1:])]
        out["monitor"] = [round(float(v), 5) for v in m[-1]]
        out["dmonitor"] = float(np.nan_to_num(np.max(ch), nan=np.inf))
    return out


def detach(args: list, out: Path) -> int:
    """Start ``args`` in its own session, logging to out/driver.log (appended) and its pid to
    out/driver.pid, so a driver run outlives the shell that started it."""
    out.mkdir(parents=True, exist_ok=True)
    with open(out / "driver.log", "a") as log:
        p = subprocess.Popen(args, stdout=log, stderr=subprocess.STDOUT, start_new_session=True)
    (out / "driver.pid").write_text(str(p.pid))
    print(f"started pid {p.pid}; log {out / 'driver.log'}")
    return 0
