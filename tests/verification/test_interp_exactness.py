"""Exact reproduction, interpolation of the data, and smoothness of the three interpolators."""

import numpy as np
import pytest

from aerotsd.interp import akima526, akima760, infinite_plate_spline
from aerotsd.interp.akima526 import _Geometry526


def _scattered(n=120, seed=0):
    rng = np.random.default_rng(seed)
    return rng.uniform(-2.0, 3.0, n), rng.uniform(10.0, 12.0, n)


def _sheared_grid():
    X, Y = np.meshgrid(np.linspace(0.0, 4.0, 9), np.linspace(0.0, 2.0, 6), indexing="ij")
    return (X + 0.6 * Y).ravel(), Y.ravel()


SETS = {"scattered": _scattered, "sheared grid": _sheared_grid}


def _around(x, y, m=600, seed=1):
    """Targets inside and up to one half-width outside the data."""
    rng = np.random.default_rng(seed)
    wx, wy = np.ptp(x), np.ptp(y)
    return (rng.uniform(x.min() - 0.5 * wx, x.max() + 0.5 * wx, m),
            rng.uniform(y.min() - 0.5 * wy, y.max() + 0.5 * wy, m))


# ---------------------------------------------------------------------------------------------
# TOMS 526
# ---------------------------------------------------------------------------------------------


@pytest.mark.parametrize("name", SETS)
def test_526_reproduces_linear_functions(name):
    """The vector-product derivatives are exact for planes and the quintic and the extrapolation
    reproduce planes: exact to 1e-10 relative (round-off, amplified by the offsets y ~ 10)."""
    x, y = SETS[name]()
    xt, yt = _around(x, y)
    f = lambda a, b: 3.0 - 1.7 * a + 0.4 * b
    zi = akima526(x, y, f(x, y), xt, yt)
    ref = f(xt, yt)
    assert np.abs(zi - ref).max() <= 1e-10 * np.abs(ref).max()


@pytest.mark.parametrize("name", SETS)
def test_526_interpolates_data(name):
    """At the data points the surface takes the data values (1e-12 relative: round-off of the
    quintic's coefficient sums at a vertex)."""
    x, y = SETS[name]()
    z = np.random.default_rng(3).standard_normal(x.size)
    assert np.abs(akima526(x, y, z, x, y) - z).max() <= 1e-12 * np.abs(z).max()


def test_526_quintic_reproduces_cubics_with_exact_derivatives():
    """Given exact derivatives, Akima's quintic reproduces any cubic (its normal derivative is
    quadratic, hence satisfies the cubic-normal condition): 1e-11 relative."""
    x, y = _scattered(60)
    xt, yt = _around(x, y, m=400)
    c = np.random.default_rng(4).standard_normal(10)
    xc, yc = x.mean(), y.mean()

    def cubic(a, b):
        u, v = a - xc, b - yc
        return (c[0] + c[1] * u + c[2] * v + c[3] * u * u + c[4] * u * v + c[5] * v * v
                + c[6] * u ** 3 + c[7] * u * u * v + c[8] * u * v * v + c[9] * v ** 3)

    u, v = x - xc, y - yc
    d = np.column_stack((
        c[1] + 2 * c[3] * u + c[4] * v + 3 * c[6] * u * u + 2 * c[7] * u * v + c[8] * v * v,
        c[2] + c[4] * u + 2 * c[5] * v + c[7] * u * u + 2 * c[8] * u * v + 3 * c[9] * v * v,
        2 * c[3] + 6 * c[6] * u + 2 * c[7] * v,
        c[4] + 2 * c[7] * u + 2 * c[8] * v,
        2 * c[5] + 2 * c[8] * u + 6 * c[9] * v,
    ))
    g = _Geometry526(x, y, xt, yt, 4)
    inside = g.location.kind == 0
    zi = g.evaluate(cubic(x, y), d)
    ref = cubic(xt, yt)
    assert np.abs(zi[inside] - ref[inside]).max() <= 1e-11 * np.abs(ref).max()


# One-sided 6-point first derivative, exact for polynomials of degree <= 5.
_ONE_SIDED = np.array([-137.0, 300.0, -300.0, 200.0, -75.0, 12.0]) / 60.0


def _one_sided_slopes(f, p, n, h):
    """Values and derivatives along n[k] at p[k] from the + and the - side, for probes k.

    Along a line each piece of the surface (quintic, extrapolation rectangle, Taylor wedge) is a
    polynomial of degree <= 5, so each one-sided slope is exact up to round-off while the six
    points of a side stay in one piece."""
    k = np.concatenate((np.arange(6), -np.arange(6))) * h
    px = p[:, 0:1] + k[None, :] * n[:, 0:1]
    py = p[:, 1:2] + k[None, :] * n[:, 1:2]
    v = f(px, py)
    return v[:, 0], v[:, 6], v[:, :6] @ _ONE_SIDED / h, -(v[:, 6:] @ _ONE_SIDED) / h


def test_526_surface_is_c1_across_edges_and_the_hull():
    """Values and normal derivatives agree across triangle edges, across the hull, and between
    extrapolation rectangles and wedges (Akima's condition (iii) and the 2.1(e) construction).

    Jittered grid; step h = 1e-4 of the spacing keeps the 6 points of each side in one piece,
    even in the thin triangles along the jittered border.  Round-off of the slopes
    ~ 20 eps |z| / h, observed <= 1e-11 of the slope scale: tolerance 1e-8.  A broken C1
    condition gives jumps of O(1) (O(h^2)-accurate stencils, by comparison, give ~1e-5 here)."""
    m = 8
    a = np.linspace(0.0, 1.0, m)
    X, Y = np.meshgrid(a, a, indexing="ij")
    rng = np.random.default_rng(6)
    x = X.ravel() + rng.uniform(-0.2, 0.2, m * m) / m
    y = Y.ravel() + rng.uniform(-0.2, 0.2, m * m) / m
    z = rng.standard_normal(x.size)
    tri = _Geometry526(x, y, [0.0], [0.0], 4).triangulation
    f = lambda a, b: akima526(x, y, z, a, b)
    h = 1e-4 / m
    probes = []
    for t in range(tri.triangles.shape[0]):               # every edge, interior and hull
        for r in range(3):
            i, j = tri.triangles[t, r], tri.triangles[t, (r + 1) % 3]
            e = np.array([x[j] - x[i], y[j] - y[i]])
            p = np.array([x[i], y[i]]) + 0.37 * e
            probes.append((p, np.array([e[1], -e[0]]) / np.linalg.norm(e)))
    hull = tri.hull
    for k in range(len(hull)):                             # rectangle / wedge boundaries
        i, j = hull[k], hull[(k + 1) % len(hull)]
        e = np.array([x[j] - x[i], y[j] - y[i]]) / np.hypot(x[j] - x[i], y[j] - y[i])
        probes.append((np.array([x[j], y[j]]) + 0.5 * np.array([e[1], -e[0]]), e))
    p, n = (np.array(v) for v in zip(*probes))
    vp, vm, sp, sm = _one_sided_slopes(f, p, n, h)
    scale = max(np.abs(sp).max(), np.abs(sm).max())
    assert np.abs(vp - vm).max() <= 1e-12 * np.abs(z).max()   # C0
    assert np.abs(sp - sm).max() <= 1e-8 * scale               # C1


# ---------------------------------------------------------------------------------------------
# TOMS 760
# ---------------------------------------------------------------------------------------------


def _uneven_grid():
    rng = np.random.default_rng(8)
    return np.cumsum(rng.uniform(0.5, 1.5, 9)), 100.0 + np.cumsum(rng.uniform(0.2, 0.6, 11))


def _bicubic(c, x0, y0):
    return lambda a, b: sum(c[p, q] * (a - x0) ** p * (b - y0) ** q
                            for p in range(4) for q in range(4))


def test_760_reproduces_bicubics_inside_the_grid():
    """Every primary estimate is exact for bicubic data and the cell patch is bicubic:
    exact to 1e-10 relative (round-off of the weighted means and of the offset y ~ 100)."""
    xd, yd = _uneven_grid()
    f = _bicubic(np.random.default_rng(9).standard_normal((4, 4)), xd.mean(), yd.mean())
    rng = np.random.default_rng(10)
    xt, yt = rng.uniform(xd[0], xd[-1], 800), rng.uniform(yd[0], yd[-1], 800)
    zi = akima760(xd, yd, f(xd[:, None], yd[None, :]), xt, yt)
    ref = f(xt, yt)
    assert np.abs(zi - ref).max() <= 1e-10 * np.abs(ref).max()


def test_760_extrapolation_is_linear_across_the_border():
    """Outside the grid the surface is cubic along and linear across the border, bilinear
    beyond a corner: polynomials of that form are reproduced exactly (1e-10 relative)."""
    xd, yd = _uneven_grid()
    rng = np.random.default_rng(11)
    c = rng.standard_normal((4, 4))
    p, q = np.meshgrid(np.arange(4), np.arange(4), indexing="ij")

    def below(lo, hi, width, m):
        return np.r_[rng.uniform(lo - width, lo, m), rng.uniform(hi, hi + width, m)]

    cases = {  # name: (degree mask of the polynomial, targets)
        "beyond x": (p <= 1, (below(xd[0], xd[-1], 3.0, 200), rng.uniform(yd[0], yd[-1], 400))),
        "beyond y": (q <= 1, (rng.uniform(xd[0], xd[-1], 400), below(yd[0], yd[-1], 2.0, 200))),
        "corners": ((p <= 1) & (q <= 1), (below(xd[0], xd[-1], 3.0, 200),
                                          below(yd[0], yd[-1], 2.0, 200)[::-1])),
    }
    for name, (mask, (xt, yt)) in cases.items():
        f = _bicubic(np.where(mask, c, 0.0), xd.mean(), yd.mean())
        zi = akima760(xd, yd, f(xd[:, None], yd[None, :]), xt, yt)
        ref = f(xt, yt)
        assert np.abs(zi - ref).max() <= 1e-10 * np.abs(ref).max(), name
    # and a full bicubic is not reproduced there (the test can fail)
    f = _bicubic(c, xd.mean(), yd.mean())
    xt, yt = cases["beyond x"][1]
    assert np.abs(akima760(xd, yd, f(xd[:, None], yd[None, :]), xt, yt) - f(xt, yt)).max() > 1e-3


def test_760_interpolates_data():
    xd, yd = _uneven_grid()
    zd = np.random.default_rng(12).standard_normal((xd.size, yd.size))
    X, Y = np.meshgrid(xd, yd, indexing="ij")
    assert np.abs(akima760(xd, yd, zd, X, Y) - zd).max() <= 1e-12 * np.abs(zd).max()


# ---------------------------------------------------------------------------------------------
# Infinite plate spline
# ---------------------------------------------------------------------------------------------


def test_plate_spline_interpolates_and_reproduces_planes():
    """Nodes are interpolated and planes reproduced with dw/dx = slope.  1e-10 relative: the
    backward-stable LU solve leaves node residuals of ~eps |A| |F| (observed 7e-12 for these
    random data at condition 2.7e6; 1e-14 for the plane, whose loads F vanish)."""
    xs, ys = _scattered(300, seed=13)
    xt, yt = _around(xs, ys, m=300, seed=14)
    ws = np.random.default_rng(15).standard_normal(xs.size)
    w, _ = infinite_plate_spline(xs, ys, ws, xs, ys)
    assert np.abs(w - ws).max() <= 1e-10 * np.abs(ws).max()
    plane = 2.0 - 0.8 * xs + 1.5 * ys
    w, dw = infinite_plate_spline(xs, ys, plane, xt, yt)
    ref = 2.0 - 0.8 * xt + 1.5 * yt
    assert np.abs(w - ref).max() <= 1e-10 * np.abs(ref).max()
    assert np.abs(dw + 0.8).max() <= 1e-10 * 0.8


def test_plate_spline_slope_is_derivative_of_deflection():
    """dw/dx equals a central difference of w to 1e-6 relative.  Step 1e-5 of the node spread:
    truncation h^2 w''' and round-off eps w / h are both < 1e-8 of the slope scale; targets are
    kept away from the nodes, where w''' of r^2 ln r^2 is singular."""
    xs, ys = _scattered(200, seed=16)
    ws = np.sin(xs) * np.cos(ys) + np.random.default_rng(17).normal(0, 0.1, xs.size)
    xt, yt = _around(xs, ys, m=400, seed=18)
    d2 = (xt[:, None] - xs[None, :]) ** 2 + (yt[:, None] - ys[None, :]) ** 2
    keep = np.sqrt(d2.min(axis=1)) > 0.02
    xt, yt = xt[keep], yt[keep]
    h = 1e-5 * np.ptp(xs)
    _, dw = infinite_plate_spline(xs, ys, ws, xt, yt)
    wp, _ = infinite_plate_spline(xs, ys, ws, xt + h, yt)
    wm, _ = infinite_plate_spline(xs, ys, ws, xt - h, yt)
    fd = (wp - wm) / (2 * h)
    assert np.abs(dw - fd).max() <= 1e-6 * np.abs(dw).max()
