"""Observed order of accuracy on Franke's function as the data are refined.

The order is the slope of a least-squares line through (log h, log max-error); each test states
the theoretical order, the slopes observed, and why the tolerance is that wide (max-norm errors
sample the worst point of each data set, so per-refinement rates scatter by a few tenths)."""

import numpy as np

from aerotsd.interp import Akima526Operator, akima760, infinite_plate_spline


def franke(x, y):
    """Franke (1979) test function on [0, 1]^2."""
    return (0.75 * np.exp(-((9 * x - 2) ** 2 + (9 * y - 2) ** 2) / 4)
            + 0.75 * np.exp(-((9 * x + 1) ** 2) / 49 - (9 * y + 1) / 10)
            + 0.5 * np.exp(-((9 * x - 7) ** 2 + (9 * y - 3) ** 2) / 4)
            - 0.2 * np.exp(-((9 * x - 4) ** 2) - (9 * y - 7) ** 2))


def _targets(lo, hi, m=41):
    g = np.linspace(lo, hi, m)
    X, Y = np.meshgrid(g, g)
    return X.ravel(), Y.ravel()


def _order(hs, errors):
    return np.polyfit(np.log(hs), np.log(errors), 1)[0]


def _grid(m, jitter=0.0, seed=0):
    h = 1.0 / (m - 1)
    X, Y = np.meshgrid(np.linspace(0, 1, m), np.linspace(0, 1, m), indexing="ij")
    rng = np.random.default_rng(seed)
    return (X.ravel() + jitter * h * rng.uniform(-1, 1, m * m),
            Y.ravel() + jitter * h * rng.uniform(-1, 1, m * m)), h


def _526_errors(ms, jitter):
    xt, yt = _targets(0.1, 0.9)
    hs, errs = [], []
    for m in ms:
        (x, y), h = _grid(m, jitter)
        zi = Akima526Operator(x, y, xt, yt)(franke(x, y))
        hs.append(h)
        errs.append(np.abs(zi - franke(xt, yt)).max())
    return hs, errs


def test_526_second_order_on_scattered_data():
    """Jittered grid (30 % of h), m = 32, 64, 128.  Theory: the derivative estimates are exact
    only for planes, so the surface is O(h^2).  Observed per-step rates 1.58, 1.90 (approaching
    2 from below), fit 1.74; asserted 2 +/- 0.4."""
    order = _order(*_526_errors([32, 64, 128], jitter=0.3))
    assert 1.6 <= order <= 2.4, order


def test_526_third_order_on_a_uniform_grid():
    """Uniform grid, NCP = 4: the four neighbours are the axis neighbours, the vector-product
    formula becomes central differences (O(h^2) first and second derivatives), so the error is
    h * O(h^2) = O(h^3).  Observed rates 3.06, 3.00, fit 3.03; asserted 3 +/- 0.3."""
    order = _order(*_526_errors([32, 64, 128], jitter=0.0))
    assert 2.7 <= order <= 3.3, order


def test_760_fourth_order():
    """Theory: every primary estimate is exact for cubics (O(h^3) derivatives) and the bicubic
    patch is O(h^4).  m = 21 .. 161: observed rates 4.32, 3.71, 4.47, fit 4.12; asserted
    4 +/- 0.5."""
    xt, yt = _targets(0.1, 0.9)
    hs, errs = [], []
    for m in (21, 41, 81, 161):
        a = np.linspace(0, 1, m)
        zi = akima760(a, a, franke(a[:, None], a[None, :]), xt, yt)
        hs.append(1.0 / (m - 1))
        errs.append(np.abs(zi - franke(xt, yt)).max())
    order = _order(hs, errs)
    assert 3.5 <= order <= 4.5, order


def test_plate_spline_fourth_order_in_the_interior():
    """Uniform node grids m = 9 .. 39, error on [0.25, 0.75]^2 away from the boundary layer.
    Theory: r^2 ln r^2 in 2-D has approximation order h^4 on grids (Buhmann 1990); the boundary
    lowers it near the edges only.  Observed rates 3.47, 3.69, 3.90, 4.66 (pre-asymptotic, rising
    towards 4), fit 3.89; asserted 4 +/- 0.5."""
    xt, yt = _targets(0.25, 0.75, m=21)
    hs, errs = [], []
    for m in (9, 13, 19, 27, 39):
        (x, y), h = _grid(m)
        w, _ = infinite_plate_spline(x, y, franke(x, y), xt, yt)
        hs.append(h)
        errs.append(np.abs(w - franke(xt, yt)).max())
    order = _order(hs, errs)
    assert 3.5 <= order <= 4.5, order
