"""Verification of the TSD flow solver in its quasi-2-D limit: flat-plate lift slope and its grid
convergence (subsonic against 2 pi / beta, supersonic against Ackeret), exact up/down symmetry of symmetric sections, a captured transonic shock (position,
jump relation, discrete conservation) and the pitching flat plate against Theodorsen's theory
(M = 0.1) and Possio's (M = 0.678, compressible), with a time-step convergence check of the second-order time differencing.

Every grid is quasi-2-D: one span cell, symmetry on both span faces, chord 1, so J = 1 and x = xi.
Observed values (quiet machine, HEAD 20e8566) are quoted next to each tolerance.
"""

import numpy as np
import pytest

from aerotsd.geometry import LiftingSurface, Planform, biconvex, flat_plate, naca4
from aerotsd.grid.sheared import WAKE, WING, GridSpec, build_sheared_grid
from aerotsd.tsd import kernels as K
from aerotsd.tsd.boundary import SurfaceCondition, pitch_shape, surface_slopes
from aerotsd.tsd.coefficients import TIME_SCHEMES, nasa_ames
from aerotsd.tsd.loads import compute_loads
from aerotsd.tsd.march import SinusoidalMotion, SteadyControls, run_forced, solve_steady
from aerotsd.tsd.solver import BlockSolver
from aerotsd.tsd.theory import possio_pitch, theodorsen_pitch


@pytest.fixture(scope="module", autouse=True)
def _one_numba_thread():
    """Run this module's kernels on one thread. Quasi-2-D blocks have nj = 1, so the kernels that
    are parallel over j are serial anyway, and on the shared 2-core machine the others lose more
    to thread hand-offs than they gain: the file took 7.4 min with 2 threads at load ~5 and 35 s
    with one. Results do not depend on the thread count (no reductions across threads)."""
    import numba

    n = numba.get_num_threads()
    numba.set_num_threads(1)
    yield
    numba.set_num_threads(n)


def _one(y):
    return np.ones_like(y)


def _zero(y):
    return np.zeros_like(y)


def _grid(n_chord, far=20.0, dz0=None, cluster=0.3, stretch=1.12):
    """Quasi-2-D grid, chord 1; far field `far` chords up, down, above and below."""
    spec = GridSpec(n_chord=n_chord, n_span=1, quasi_2d=True, x_upstream=far, x_downstream=far,
                    z_far=far, dz0=0.5 / n_chord if dz0 is None else dz0, cluster_le=cluster,
                    cluster_te=cluster, stretch_x=stretch, stretch_z=stretch)
    return build_sheared_grid(spec, _zero, _one, _zero, _zero, 1.0)


def _surface(section):
    return LiftingSurface(Planform(y=np.array([0.0, 1.0]), x_le=np.array([0.0, 0.0]),
                                   chord=np.array([1.0, 1.0])), section)


def _setup(grid, mach, section, alpha_deg=0.0, shapes=()):
    solver = BlockSolver(grid, nasa_ames(mach), {"ymax": "symmetry"})
    up, lo = surface_slopes(grid, _surface(section), c_ref=1.0)
    return solver, SurfaceCondition(grid, up, lo, np.radians(alpha_deg), list(shapes))


def _steady(grid, mach, section, alpha_deg=0.0, **controls):
    solver, bc = _setup(grid, mach, section, alpha_deg)
    hist = solve_steady(solver, bc, SteadyControls(**controls))
    return solver, hist


def _surface_phi(solver):
    """phi extrapolated to z = 0+ and z = 0- [ni] (the values the loads use)."""
    g = solver.grid
    up, lo = np.empty((g.ni, g.nj)), np.empty((g.ni, g.nj))
    K.surface_values(solver.phi_p, g.z_p, g.kc, up, lo)
    return up[:, 0], lo[:, 0]


# ---------------------------------------------------------------------------------------------
# 1. Flat plate, M = 0.5: lift slope and its grid convergence
# ---------------------------------------------------------------------------------------------

M_PLATE, ALPHA_PLATE = 0.5, 0.5


def _lift_slope(grid):
    solver, _ = _steady(grid, M_PLATE, flat_plate(), ALPHA_PLATE, max_iter=1500, tol=1e-7)
    return compute_loads(solver, None, None).CL / np.radians(ALPHA_PLATE)


def test_flat_plate_lift_slope_and_grid_convergence():
    """n_chord 20/40/80 (dz0 = 0.5/n_chord), far field 40 chords.

    Observed: cl_alpha / (2 pi / beta) - 1 = -0.958 %, -0.878 %, -0.845 %; successive differences
    5.75e-3, 2.41e-3, observed order p = log2(d1/d2) = 1.26 (the leading-edge singularity keeps
    it below 2). The 2 % tolerance covers the far-field truncation, not the chord resolution: the
    steady upstream condition phi = 0 misses the 2-D vortex potential, an error of about
    -0.37 c/D (next test), so -0.9 % at 40 chords.
    """
    exact = 2.0 * np.pi / np.sqrt(1.0 - M_PLATE**2)
    cla = np.array([_lift_slope(_grid(n, far=40.0)) for n in (20, 40, 80)])
    err = cla / exact - 1.0
    assert np.all(np.abs(err) < 0.02), err
    assert abs(err[0]) > abs(err[1]) > abs(err[2]), err          # monotone convergence
    d1, d2 = cla[1] - cla[0], cla[2] - cla[1]
    assert d1 * d2 > 0.0, (d1, d2)                               # no oscillation
    order = np.log2(d1 / d2)
    # observed 1.26; >= 1 asks for at least first-order convergence of the circulation
    assert order > 1.0, order


@pytest.mark.parametrize("mach", [1.2, 1.5])
def test_supersonic_flat_plate_matches_ackeret(mach):
    """Supersonic free stream, alpha = 0.5 deg, far field 10 chords, n_chord 20/40/80, steady
    solve by time marching (method "auto"), Cartesian EO switch. Linear theory (Ackeret):
    cl_alpha = 4 / sqrt(M^2 - 1), lift at mid-chord so cm_c/4 = -cl/4; the linear TSD is that
    theory exactly, so the error is discretisation only.

    Observed cl_alpha errors +1.39/+0.85/+0.56 % (M 1.2) and +1.47/+0.82/+0.47 % (M 1.5),
    cm_c/4 -6.1/-2.9/-1.3 % and -5.6/-2.8/-1.3 %: first-order convergence, the backward
    (upwind) differences of the supersonic zone. Bounds: 1 % (cl) and 2 % (cm) on n_chord 80,
    monotone convergence, observed order of the cm error in 0.7-1.5.
    """
    exact = 4.0 / np.sqrt(mach**2 - 1.0)
    cla, cma = [], []
    for n in (20, 40, 80):
        solver, hist = _steady(_grid(n, far=10.0), mach, flat_plate(), 0.5, max_iter=6000, tol=1e-8)
        assert hist.converged, (n, hist.rms[-1])
        loads = compute_loads(solver, None, None)
        cla.append(loads.CL / np.radians(0.5))
        cma.append(loads.CM / np.radians(0.5))
    ecl = np.array(cla) / exact - 1.0
    ecm = np.array(cma) / (-exact / 4.0) - 1.0
    assert abs(ecl[2]) < 0.01 and abs(ecm[2]) < 0.02, (ecl, ecm)
    assert abs(ecl[0]) > abs(ecl[1]) > abs(ecl[2]), ecl
    assert abs(ecm[0]) > abs(ecm[1]) > abs(ecm[2]), ecm
    order = np.log2((cma[1] - cma[0]) / (cma[2] - cma[1]))
    assert 0.7 < order < 1.5, order


@pytest.mark.slow   # 64 s; the Ackeret cases stay in the default run
def test_supersonic_pitching_plate_lift_converges_in_grid():
    """Quasi-2-D flat plate pitching about mid-chord at M = 1.2, k = 0.1 (semichord), 0.5 deg,
    64 steps per cycle, 4 cycles, far field 10 chords, n_chord 20/40/80: the time-accurate
    supersonic path (Cartesian switch, upwinded phi_t) is stable and its first-harmonic lift
    converges. Observed |CL| 5.7167/5.7141/5.7110 per rad, phase -13.53/-13.09/-12.87 deg;
    bounds: successive |CL| within 0.2 %, phases within 1 deg, phase differences shrinking. (The moment
    about mid-chord, 0.227/0.180/0.159 per rad, converges only at first order: README.)"""
    amp = np.radians(0.5)
    out = []
    for n in (20, 40, 80):
        g = _grid(n, far=10.0)
        solver, bc = _setup(g, 1.2, flat_plate(), 0.0, shapes=[pitch_shape(g, 0.5)])
        assert solve_steady(solver, bc, SteadyControls(max_iter=3000, tol=1e-8)).converged
        h = run_forced(solver, bc, SinusoidalMotion(omega=0.2, amplitude=np.array([amp]), mean=np.array([0.0])),
                       steps_per_cycle=64, n_cycles=4, n_harmonic_cycles=1, max_inner=30, inner_tol=1e-6,
                       x_ref=0.5)
        out.append(h.harmonics["CL"])
    mag = np.abs(out)
    ph = np.degrees(np.angle(out))
    assert np.all(np.abs(np.diff(mag)) / mag[1:] < 2e-3), mag
    assert np.all(np.abs(np.diff(ph)) < 1.0), ph
    assert abs(ph[2] - ph[1]) < abs(ph[1] - ph[0]), ph      # |CL| changes are 0.05 %, at the time-step level


def test_flat_plate_far_field_error_is_first_order_in_distance():
    """n_chord = 20 with the far field at 10, 20, 40 chords: lift-slope error -3.44 %, -1.82 %,
    -0.96 %, i.e. error x D = -0.34, -0.36, -0.38 chords: first order in c/D (observed orders 0.92,
    0.93; band 0.8-1.2). This is what sets the far field of the test above."""
    exact = 2.0 * np.pi / np.sqrt(1.0 - M_PLATE**2)
    err = np.array([_lift_slope(_grid(20, far=far)) / exact - 1.0 for far in (10.0, 20.0, 40.0)])
    assert np.all(err < 0.0), err
    orders = np.log2(err[:-1] / err[1:])
    assert np.all((orders > 0.8) & (orders < 1.2)), (err, orders)


# ---------------------------------------------------------------------------------------------
# 2. Symmetric sections at alpha = 0: exact up/down symmetry
# ---------------------------------------------------------------------------------------------

SYMMETRIC = {"naca0012": lambda: naca4("0012"), "biconvex10": lambda: biconvex(0.10)}


@pytest.mark.parametrize("mach", [0.5, 0.8])
@pytest.mark.parametrize("name", SYMMETRIC)
def test_symmetric_section_has_symmetric_pressures(name, mach):
    """NACA 0012 and a 10 % biconvex (M = 0.8: supersonic pockets and shocks on both sides) on
    n_chord = 40, far 20: the grid is mirror-symmetric about z = 0, so upper and lower Cp may differ
    only by round-off. Tolerance 1e-12 of max |Cp| (and |CL| < 1e-12): observed 6e-14 to 4e-13 for
    Cp, |CL| <= 1.3e-14. The one-directional Thomas sweeps in zeta inject asymmetric round-off at
    every iteration and the circulation mode is weakly damped, so the asymmetry accumulates while
    the update does not vanish: with s_max = 25 it stays below 1e-12 (measured before the steady
    upstream condition phi = 0 was introduced, when larger pseudo steps let phi drift)."""
    solver, _ = _steady(_grid(40), mach, SYMMETRIC[name](), 0.0, max_iter=1500, tol=1e-6, s_max=25.0)
    g = solver.grid
    L = compute_loads(solver, None, None)
    on = slice(g.i_le, g.i_te + 1)
    cu, cl = L.cp_up[on, 0], L.cp_lo[on, 0]
    scale = np.max(np.abs(cu))
    assert scale > 0.2                                   # a real thickness flow
    assert np.max(np.abs(cu - cl)) <= 1e-12 * scale, np.max(np.abs(cu - cl)) / scale
    assert abs(L.CL) < 1e-12, L.CL


def test_symmetric_steady_residual_converges():
    """Biconvex 10 %, M = 0.5, alpha = 0, n_chord = 20: the residual falls by 1e-8.

    Steady iterations fix phi = 0 on the upstream face (the steady-type far-field condition):
    with derivative conditions only, phi + const also solved and a thickness flow had no steady
    flux balance (the residual stalled near 6e-7 while phi drifted)."""
    _, hist = _steady(_grid(20), 0.5, biconvex(0.10), 0.0, max_iter=1500, tol=1e-8)
    assert hist.converged, hist.rms[-1]


def test_steady_low_mach_default_controls():
    """Flat plate, M = 0.1, alpha = 0.5 deg, n_chord = 40, far 20, default SteadyControls: the
    default largest pseudo step is 1000 M^2 within [10, 400] (400 diverged ahead of the leading
    edge for M <= 0.3); the iteration converges by 1e-5."""
    solver, bc = _setup(_grid(40), 0.1, flat_plate(), 0.5)
    hist = solve_steady(solver, bc, SteadyControls(max_iter=3000))
    assert hist.converged


# ---------------------------------------------------------------------------------------------
# 3. Transonic NACA 0012, M = 0.80, alpha = 0
# ---------------------------------------------------------------------------------------------

M_SHOCK = 0.80
SHOCK_GRIDS = (40, 80, 160)


@pytest.fixture(scope="module")
def transonic():
    """Converged NACA 0012 at M = 0.8 on n_chord 40/80/160 (dz0 = 0.5/n, far 20).

    s_max = 25: with the default 400 the steady iteration stalls at a higher residual near the
    sonic line (rms 3e-5); 1200 iterations fix the shock to 2e-5 chord (compared with 3000).
    """
    out = {}
    for n in SHOCK_GRIDS:
        solver, _ = _steady(_grid(n), M_SHOCK, naca4("0012"), 0.0, max_iter=1200, tol=1e-12, s_max=25.0)
        out[n] = solver
    return out


def _face_velocity(solver, phi_s):
    """u = phi_x at the xi faces between surface nodes, from the surface potential: the velocity
    the EO flux of that face sees. Returns (x_face, u) over the chord."""
    g = solver.grid
    x = g.x_nodes()[:, 0]
    on = slice(g.i_le, g.i_te + 1)
    u = np.diff(phi_s[on]) / np.diff(x[on])
    return g.x_faces()[g.i_le + 1 : g.i_te + 1, 0], u


def _shock(xf, u, u_star):
    """Shock position (u crossing u*, interpolated), and u1, u2 either side of the single EO
    intermediate point (of the two faces straddling u*, the one nearer u*)."""
    a = np.nonzero((u[:-1] > u_star) & (u[1:] <= u_star))[0][-1]
    c = a + 1
    m = c if abs(u[c] - u_star) <= abs(u[a] - u_star) else a
    xs = xf[a] + (u[a] - u_star) / (u[a] - u[c]) * (xf[c] - xf[a])
    return xs, u[m - 1], u[m + 1]


def _shocks(solver):
    up, lo = _surface_phi(solver)
    us = solver.c.u_star
    return _shock(*_face_velocity(solver, up), us), _shock(*_face_velocity(solver, lo), us)


def test_transonic_shocks_at_same_place_on_both_surfaces(transonic):
    """Symmetric flow: the interpolated shock positions agree to round-off (observed <= 2e-13
    chord; tolerance 1e-10 chord), and the shock is a real one (u1 > u* > u2)."""
    for n, solver in transonic.items():
        (xu, u1, u2), (xl, _, _) = _shocks(solver)
        assert 0.3 < xu < 0.7, (n, xu)
        assert u1 > solver.c.u_star > u2, (n, u1, u2)
        assert abs(xu - xl) < 1e-10, (n, xu - xl)


def test_transonic_shock_jump_relation(transonic):
    """TSD normal-shock relation u1 + u2 = 2 u* (notes §1.3) within 5 % of the jump u1 - u2 on the
    two finest grids. u is the face velocity of the surface potential (the quantity the EO flux
    uses; the node Cp of the loads averages two faces, so it carries two intermediate values and
    is not used here).

    Observed |u1 + u2 - 2u*| / (u1 - u2): 6.8 % (n = 40), 3.3 % (80), 3.8 % (160); u* = 0.2344,
    u1 = 0.412 / 0.434, u2 = 0.068 / 0.049. The residual mismatch is physical-numerical, not a
    conservation defect: across the 3-4 cells of the captured shock the z-flux divergence (the
    Zierep re-expansion behind a shock on a curved wall) changes the x-flux by 0.0105 (n = 80) and
    0.0062 (n = 160), which vanishes only slowly with h. The 5 % bound is not robust to the
    sub-cell shock position: with uniform chord spacing (cluster 0) at n = 80 the same measure
    gives 20 %, with cluster 0.5 11 %.
    """
    for n in SHOCK_GRIDS[-2:]:
        solver = transonic[n]
        us = solver.c.u_star
        for xs, u1, u2 in _shocks(solver):
            rel = abs(u1 + u2 - 2.0 * us) / (u1 - u2)
            assert rel < 0.05, (n, xs, u1, u2, rel)


def test_transonic_shock_position_converges(transonic):
    """Shock position x_s/c = 0.4624, 0.4669, 0.4702 on n_chord 40/80/160: changes 0.45 %, 0.33 %
    of chord; the two finest differ by less than 1 % chord (the bound asked for)."""
    xs = np.array([_shocks(transonic[n])[0][0] for n in SHOCK_GRIDS])
    assert abs(xs[-1] - xs[-2]) < 0.01, xs
    assert abs(xs[-1] - xs[-2]) < abs(xs[-2] - xs[-3]), xs               # the change shrinks


def _residual_and_fluxes(solver):
    """Steady residual R [ni, nj, nk], the xi fluxes the solver used, and the z face fluxes rebuilt
    independently from phi (same formulas as the residual kernel: interior faces, far-field faces,
    and the mean-plane cut seen from above and below)."""
    g = solver.grid
    R = solver.compute_residual(1.0, TIME_SCHEMES[1], steady=True).copy()
    Fx, Fy = solver.Fx.copy(), solver.Fy.copy()
    p, J, M = solver.phi_p, g.J_n, solver.c.mach
    ni, nj, nk = g.shape
    kc = g.kc
    hz = np.diff(g.z_p)                                    # hz[f]: node spacing across z face f
    Fz = np.empty((ni, nj, nk + 1))
    Fz[:, :, 1:nk] = (p[1:-1, 1:-1, 2:-1] - p[1:-1, 1:-1, 1:-2]) / (hz[None, None, 1:nk] * J[:, :, None])
    rdx = 1.0 / (g.xi_p[2:] - g.xi_p[:-2])[:, None]
    px_top = (p[2:, 1:-1, nk] - p[:-2, 1:-1, nk]) * rdx * J
    px_bot = (p[2:, 1:-1, 1] - p[:-2, 1:-1, 1]) * rdx * J
    Fz[:, :, nk] = -M * px_top / J                         # phi_z + M phi_x = 0 at the top (steady)
    Fz[:, :, 0] = M * px_bot / J
    above, below = Fz[:, :, kc].copy(), Fz[:, :, kc].copy()
    wing, wake = g.surf == WING, g.surf == WAKE
    above[wing] = (solver.wup / J)[wing]
    below[wing] = (solver.wlo / J)[wing]
    cut = (p[1:-1, 1:-1, kc + 1] - p[1:-1, 1:-1, kc] - solver.gam) / (hz[kc] * J)
    above[wake] = below[wake] = cut[wake]
    return R, Fx, Fy, Fz, above, below


def test_x_flux_telescopes(transonic):
    """Along every xi line (j, k), sum_i (Fx[i+1] - Fx[i]) = Fx[ni] - Fx[0]: the EO flux is one
    value per face, so the x-part of the residual is conservative through the shock. Tolerance
    1e-13 of sum |Fx[i+1] - Fx[i]| on the line (observed 6e-17)."""
    solver = transonic[80]
    solver.compute_residual(1.0, TIME_SCHEMES[1], steady=True)
    Fx = solver.Fx
    d = np.diff(Fx, axis=0)
    err = np.abs(np.sum(d, axis=0) - (Fx[-1] - Fx[0]))
    assert np.all(err <= 1e-13 * np.maximum(np.sum(np.abs(d), axis=0), 1e-300)), err.max()


def test_residual_is_flux_divergence_and_sums_to_boundary_fluxes(transonic):
    """Conservation check (n_chord = 80, converged transonic flow):

    (a) node by node, R = dFx/dxi + dFy/deta + dFz/dzeta with Fz rebuilt from phi independently
        of the kernel: |difference| <= 1e-12 max|dFx/dxi| (observed 2.5e-20 against 1.4e2);
    (b) summed over the block with the cell volumes, sum R dV = sum of far-field face fluxes
        (x, y, z faces) + the wing source sum (w- - w+) dxi dy of the cut, to 1e-12 of the gross
        flux (observed 5e-18 against 8e-3);
    (c) the wing source telescopes to -2 (tau(TE) - tau(LE)) = 0 for the closed NACA 0012
        (observed 0), so the net far-field efflux equals sum R dV. It is not small
        (-4.0e-3, all through the top and bottom faces, against a gross |flux| of 7.5e-3): the
        steady far-field conditions are incompatible (see test_symmetric_steady_residual_converges);
        it is reported, not bounded, here.
    """
    solver = transonic[80]
    g = solver.grid
    R, Fx, Fy, Fz, above, below = _residual_and_fluxes(solver)
    kc = g.kc
    rx = np.diff(Fx, axis=0) / g.dxi[:, None, None]
    ry = np.diff(Fy, axis=1) / g.dy[None, :, None]
    rz = np.diff(Fz, axis=2) / g.dz[None, None, :]
    rz[:, :, kc - 1] = (below - Fz[:, :, kc - 1]) / g.dz[kc - 1]
    rz[:, :, kc] = (Fz[:, :, kc + 1] - above) / g.dz[kc]
    assert np.max(np.abs(R - (rx + ry + rz))) <= 1e-12 * np.max(np.abs(rx))

    vol = g.dxi[:, None, None] * g.dy[None, :, None] * g.dz[None, None, :]
    total = np.sum(R * vol)
    bx = np.sum((Fx[-1] - Fx[0]) * g.dy[:, None] * g.dz[None, :])
    by = np.sum((Fy[:, -1] - Fy[:, 0]) * g.dxi[:, None] * g.dz[None, :])
    bz = np.sum((Fz[:, :, -1] - Fz[:, :, 0]) * g.dxi[:, None] * g.dy[None, :])
    src = np.sum((below - above) * g.dxi[:, None] * g.dy[None, :])
    gross = np.sum(np.abs(R * vol)) + abs(bx) + abs(by) + abs(bz) + abs(src)
    assert abs(total - (bx + by + bz + src)) <= 1e-12 * gross, (total, bx, by, bz, src)
    assert abs(src) <= 1e-14, src


# ---------------------------------------------------------------------------------------------
# 4. Pitching flat plate against Theodorsen, and time-step convergence
# ---------------------------------------------------------------------------------------------

M_PITCH = 0.1
A_PITCH = np.radians(0.5)


def _march_dual_time(solver, bc, motion, steps_per_cycle, n_cycles, inner_tol, max_inner=400):
    """run_forced with its dual-time internal iterations converged to ``inner_tol`` (pseudo step
    cycled over 6 levels up to s = 10, the steady ADI sequence); first harmonics of the last cycle."""
    h = run_forced(solver, bc, motion, steps_per_cycle=steps_per_cycle, n_cycles=n_cycles, n_harmonic_cycles=1,
                   time_order=2, max_inner=max_inner, inner_tol=inner_tol, pseudo_levels=6, s_top=10.0)
    return dict(h.harmonics, inner=np.array(h.inner))


def _pitch_case(grid, k, mach=M_PITCH):
    solver, bc = _setup(grid, mach, flat_plate(), 0.0, [pitch_shape(grid, 0.25)])
    # the steady state at alpha = 0, q = 0 is phi = 0 exactly, which is the initial state
    motion = SinusoidalMotion(omega=2.0 * k, amplitude=np.array([A_PITCH]), mean=np.array([0.0]))
    return solver, bc, motion


# k = 0.1 takes three times as long (a longer period at the same steps per cycle): slow suite
@pytest.mark.parametrize("k", [pytest.param(0.1, marks=pytest.mark.slow), 0.3])
def test_pitching_flat_plate_matches_theodorsen(k):
    """M = 0.1, pitch about c/4, 0.5 deg; acceptance 3 % in magnitude, 3 deg in phase.

    Grid: n_chord = 60 with full cosine clustering at both edges (cluster 1), dz0 = 0.25/60, far
    field 30 chords, stretch 1.12; 32 steps per cycle (BDF2), 3 cycles, harmonics over the last;
    inner iterations converged to 1e-4 with the pseudo-time cycle (~60-70 per step).
    Observed (TSD / Theodorsen - 1, phase difference):
        k = 0.1: cl +0.10 % +0.03 deg, cm +2.02 % +2.11 deg
        k = 0.3: cl +0.42 % +0.05 deg, cm +1.75 % +0.50 deg
    The cm phase is the limiting quantity: it follows the steady aerodynamic-centre bias of the
    discretisation, x_ac - c/4 = -0.0065, -0.0041, -0.0024, -0.0013 c on n_chord 20/40/80/160
    (cluster 0.3, dz0 = 0.5/n: first order), which at k = 0.1, where cm is small and nearly
    imaginary, turns into +7.9 deg (n 40), +4.6 deg (80), +2.6 deg (160, cluster 0.3); cluster 1
    and a halved dz0 reduce it enough at n_chord = 60 within the time budget.
    """
    solver, bc, motion = _pitch_case(_grid(60, far=30.0, dz0=0.25 / 60, cluster=1.0), k)
    H = _march_dual_time(solver, bc, motion, steps_per_cycle=32, n_cycles=3, inner_tol=1e-4)
    tcl, tcm = theodorsen_pitch(k)
    for name, val, ref in (("cl", H["cl"][0], tcl), ("cm", H["cm"][0], tcm)):
        mag = abs(val) / abs(ref) - 1.0
        ph = np.degrees(np.angle(val / ref))
        assert abs(mag) < 0.03, (name, k, mag, ph)
        assert abs(ph) < 3.0, (name, k, mag, ph)


# k = 0.2 in the slow set (23 s; k = 0.1 keeps the compressible unsteady check in the default run)
@pytest.mark.parametrize("k", [0.1, pytest.param(0.2, marks=pytest.mark.slow)])
def test_pitching_flat_plate_matches_possio(k):
    """Compressible unsteady flow: M = 0.678 (the AGARD 445.6 point), pitch about c/4, 0.5 deg,
    against Possio's equation (aerotsd.tsd.theory, 400 panels: its own error 5e-4). k = 0.1-0.2
    spans the flutter reduced frequencies of that point (0.12-0.15 on the root semichord).
    This is where A = M^2, B = 2 M^2 and the nonreflecting far field act; at M = 0.1 they hardly
    do. Same grid, steps and bounds (3 %, 3 deg) as the Theodorsen test.
    Observed (TSD / Possio - 1, phase difference):
        k = 0.1: cl +0.73 % -0.08 deg, cm +2.17 % +1.13 deg
        k = 0.2: cl -0.13 % +0.06 deg, cm +0.81 % +0.40 deg
    """
    solver, bc, motion = _pitch_case(_grid(60, far=30.0, dz0=0.25 / 60, cluster=1.0), k, mach=0.678)
    H = _march_dual_time(solver, bc, motion, steps_per_cycle=32, n_cycles=3, inner_tol=1e-4)
    pcl, pcm = possio_pitch(0.678, k, n=400)
    for name, val, ref in (("cl", H["cl"][0], pcl), ("cm", H["cm"][0], pcm)):
        mag = abs(val) / abs(ref) - 1.0
        ph = np.degrees(np.angle(val / ref))
        assert abs(mag) < 0.03, (name, k, mag, ph)
        assert abs(ph) < 3.0, (name, k, mag, ph)


def test_pitching_time_step_convergence_is_second_order():
    """First-harmonic lift at k = 0.3 with 16, 32, 64 steps per cycle (BDF2, inner iterations
    converged to 1e-8), n_chord = 20, far 10 (self-convergence: only dt changes), 2 cycles.
    Observed |cl_32 - cl_16| = 5.10e-2, |cl_64 - cl_32| = 1.27e-2: order 2.01 (bound 1.8).
    With run_forced instead (max_inner 30, inner_tol 1e-8, never reached) the differences are
    0.184 and 0.205: no convergence in dt, the inner-iteration error dominates."""
    cls = []
    for spc in (16, 32, 64):
        solver, bc, motion = _pitch_case(_grid(20, far=10.0), 0.3)
        H = _march_dual_time(solver, bc, motion, steps_per_cycle=spc, n_cycles=2, inner_tol=1e-8)
        cls.append(H["cl"][0])
    d1, d2 = abs(cls[1] - cls[0]), abs(cls[2] - cls[1])
    order = np.log2(d1 / d2)
    assert order >= 1.8, (cls, order)


def test_run_forced_inner_iterations_reach_tolerance():
    """run_forced's internal iterations (dual time: pseudo step cycled as the steady ADI sequence)
    reach inner_tol = 1e-4 at M = 0.1 (at the physical step alone they stalled: < 10x in 30)."""
    solver, bc, motion = _pitch_case(_grid(40, far=30.0), 0.3)
    h = run_forced(solver, bc, motion, steps_per_cycle=64, n_cycles=1, n_harmonic_cycles=1,
                   time_order=2, max_inner=120, inner_tol=1e-4)
    assert max(h.inner[8:]) < 120, h.inner
