"""Numba TSD residual and AF step against the slow NumPy twin in `aerotsd.tsd.reference`.

Small random state on a swept (45 deg LE), tapered (0.6) sheared grid, ~2e3 nodes: random
phi and time history, random wing slopes, wake jump from the Kutta/convection update.
"""

from __future__ import annotations

import zlib

import numpy as np
import pytest
from scipy.sparse.linalg import spsolve

from aerotsd.grid.sheared import WAKE, GridSpec, build_sheared_grid
from aerotsd.tsd import coefficients as C
from aerotsd.tsd import kernels as K
from aerotsd.tsd.reference import (reference_factored_solve, reference_factors, reference_residual,
                                   reference_wake)
from aerotsd.tsd.solver import BlockSolver, scheme

# Same float64 expressions, summed in a different order (F1^ from its definition, not from
# c0..c2; sparse LU with pivoting instead of the banded sweeps): round-off is ~1e-15 of the
# largest terms. 1e-12 leaves room for cancellation in flux differences and for the
# conditioning of the factors; a missing term or band shows at >= 1e-6.
RTOL = 1e-12

SEMISPAN, TAN_LE, TAPER = 1.5, 1.0, 0.6
SPEC = GridSpec(n_chord=6, n_span=3, x_upstream=2.0, x_downstream=3.0, stretch_x=1.3,
                y_outboard=1.0, stretch_y=1.3, dz0=0.05, z_far=1.5, stretch_z=1.3)
FACES = {
    "default": {},                                   # far field, symmetry at the root
    "farfield": {"ymin": "farfield"},
    "sym_anti": dict(xmin="symmetry", xmax="antisymmetry", ymin="antisymmetry",
                     ymax="symmetry", zmin="antisymmetry", zmax="symmetry"),
    "anti_sym": dict(xmin="antisymmetry", xmax="symmetry", ymin="symmetry",
                     ymax="antisymmetry", zmin="symmetry", zmax="antisymmetry"),
}
TIMES = {"steady": (1, True), "order1": (1, False), "order2": (2, False)}
# subsonic, transonic (supersonic pockets), supersonic stream (Cartesian type switch, the
# default there) and supersonic stream with the sheared-flux switch
MACHS = (0.5, 0.95, 1.1, "1.1-sheared")
DT = 0.05


@pytest.fixture(scope="module")
def grid():
    c = lambda y: 1.0 - (1.0 - TAPER) * y / SEMISPAN
    return build_sheared_grid(SPEC, lambda y: TAN_LE * y, c, lambda y: TAN_LE + 0.0 * y,
                              lambda y: -(1.0 - TAPER) / SEMISPAN + 0.0 * y, SEMISPAN)


def random_solver(grid, mach, faces, seed):
    sheared = isinstance(mach, str)
    sv = BlockSolver(grid, C.nasa_ames(float(str(mach).split("-")[0])), FACES[faces])
    if sheared:
        sv.cartesian_switch = False
    rng = np.random.default_rng(seed)
    amp = 0.01
    sv.phi_p[...] = amp * rng.standard_normal(sv.phi_p.shape)
    for h in sv.hist:
        h[...] = sv.phi_p + 0.3 * amp * rng.standard_normal(sv.phi_p.shape)
    sv.gam[...] = amp * rng.standard_normal(sv.gam.shape)
    for h in sv.gam_hist:
        h[...] = amp * rng.standard_normal(sv.gam.shape)
    sv.set_surface_bc(0.1 * rng.standard_normal(sv.wup.shape), 0.1 * rng.standard_normal(sv.wlo.shape))
    return sv


def rel(a, b):
    """max |a - b| / max |b|."""
    return float(np.max(np.abs(a - b)) / np.max(np.abs(b)))


def snapshot(sv):
    return [x.copy() for x in (sv.phi_p, *sv.hist, sv.gam, *sv.gam_hist, sv.wup, sv.wlo)]


@pytest.mark.parametrize("faces", list(FACES))
@pytest.mark.parametrize("time", list(TIMES))
@pytest.mark.parametrize("mach", MACHS)
def test_residual_and_af_step(grid, mach, time, faces):
    order, steady = TIMES[time]
    sch = scheme(order)
    sv = random_solver(grid, mach, faces, seed=zlib.crc32(f"{mach}-{time}-{faces}".encode()))
    before = snapshot(sv)
    R_ref = reference_residual(sv, DT, sch, steady)
    gam_ref, _ = reference_wake(sv, DT, sch, steady)
    for x, y in zip(before, snapshot(sv)):
        assert np.array_equal(x, y), "the reference must not touch the solver state"

    R = sv.compute_residual(DT, sch, steady).copy()
    wake = grid.surf == WAKE
    assert np.all(sv.gam[wake] != 0.0)
    assert rel(sv.gam[wake], gam_ref[wake]) <= RTOL
    assert rel(R, R_ref) <= RTOL

    # the state exercises the branch it is meant to
    if float(str(mach).split("-")[0]) < 0.9:
        assert not np.any(sv.Mx < 0.0), "subsonic state expected"
    else:
        assert np.any(sv.Mx < 0.0) and np.any(sv.Px > 0.0), "mixed sub/supersonic faces expected"

    dphi_ref = reference_factored_solve(sv, R, DT, sch, steady)
    dphi = sv.solve_factored(DT, sch).copy()
    assert rel(dphi, dphi_ref) <= RTOL

    # the factor product the reference claims: L_zeta L_xi L_eta dphi = s R
    s, Lx, Ly, Lz = reference_factors(sv, DT, sch, steady)
    lhs = Lz @ (Lx @ (Ly @ dphi_ref.ravel()))
    assert rel(lhs, s.ravel() * R.ravel()) <= RTOL


@pytest.mark.parametrize("time", list(TIMES))
def test_af_step_with_pseudo_time(grid, time):
    """Dual-time option: 1/s = A ctt0/(J dt^2) + 1/(J tau) in the factors and on R."""
    order, steady = TIMES[time]
    sch = scheme(order)
    sv = random_solver(grid, 0.95, "default", seed=11)
    R = sv.compute_residual(DT, sch, steady).copy()
    tau = 0.01
    dphi = sv.solve_factored(DT, sch, tau).copy()
    assert rel(dphi, reference_factored_solve(sv, R, DT, sch, steady, tau=tau)) <= RTOL


@pytest.mark.parametrize("faces", list(FACES))
@pytest.mark.parametrize("time", ["steady", "order2"])
@pytest.mark.parametrize("mach", MACHS)
def test_each_sweep(grid, mach, time, faces):
    """Each numba sweep against its sparse factor on a random right-hand side."""
    order, steady = TIMES[time]
    sch = scheme(order)
    sv = random_solver(grid, mach, faces, seed=7)
    sv.compute_residual(DT, sch, steady)
    s, Lx, Ly, Lz = reference_factors(sv, DT, sch, steady)
    g, c = grid, sv.c
    sfac = DT**2 / (c.A * sch.ctt[0])
    ct0_dt = sch.ct[0] / DT
    b = np.random.default_rng(3).standard_normal(g.shape)
    solve = lambda L, r: spsolve(L.tocsc(), r.ravel()).reshape(g.shape)

    w = b.copy()
    K.xi_sweep(w, sv.Px, sv.Mx, sv.Wx, sv.sx0, sv.sx1, g.dxi, g.J_n, sfac, c.B * ct0_dt)
    assert rel(w, solve(Lx, b)) <= RTOL
    w = b.copy()
    K.eta_sweep(w, sv.Qy, sv.sy0, sv.sy1, g.dy, g.J_n, sfac)
    assert rel(w, solve(Ly, b)) <= RTOL
    w = b.copy()
    K.zeta_sweep(w, g.z_p, g.dz, g.J_n, sfac, g.kc, g.surf, sv.gkap, c.mach, sv.kind[4], sv.kind[5],
                 sv.ff["zmin"], sv.ff["zmax"], ct0_dt)
    assert rel(w, solve(Lz, b)) <= RTOL
