"""Infinite plate spline: kernel and operators against a direct per-vector solve."""

import numpy as np
import pytest

from aerotsd.interp import InfinitePlateSpline, infinite_plate_spline
from aerotsd.interp import reference as R
from aerotsd.interp.plate_spline import plate_kernel


def _nodes(n=80, seed=4):
    rng = np.random.default_rng(seed)
    return rng.uniform(-1.0, 3.0, n), rng.uniform(0.0, 1.5, n)


def test_kernel_matches_reference():
    """numba kernel = NumPy twin (1e-13 relative: identical formulas, log of the same r^2)."""
    xs, ys = _nodes()
    xt, yt = _nodes(50, seed=5)
    xt[:3], yt[:3] = xs[:3], ys[:3]  # r = 0 entries
    k = np.empty((50, 80))
    kx = np.empty((50, 80))
    plate_kernel(xs, ys, xt, yt, k, kx)
    rk, rkx = R.plate_kernel(xs, ys, xt, yt)
    np.testing.assert_allclose(k, rk, rtol=1e-13, atol=1e-15)
    np.testing.assert_allclose(kx, rkx, rtol=1e-13, atol=1e-15)


@pytest.mark.parametrize("smoothing", [0.0, 0.05])
def test_operator_matches_direct_solve(smoothing):
    """Precomputed matrices = solving the saddle-point system for each data vector
    (np.linalg.solve).  Tolerance 1e-9 relative: both solve a system of condition <= 1.3e5
    (printed by the test on failure), so they agree to cond * eps."""
    xs, ys = _nodes()
    xt, yt = _nodes(60, seed=6)
    ws = np.sin(xs) * ys + 0.3 * xs
    spline = InfinitePlateSpline(xs, ys, xt, yt, smoothing=smoothing)
    w, dw = spline(ws)
    rw, rdw = R.plate_spline(xs, ys, ws, xt, yt, smoothing=smoothing)
    msg = f"condition number {spline.condition_number:.3g}"
    assert np.abs(w - rw).max() <= 1e-9 * np.abs(rw).max(), msg
    assert np.abs(dw - rdw).max() <= 1e-9 * np.abs(rdw).max(), msg


def test_scaling_does_not_change_the_spline():
    """Without smoothing the spline is invariant to units and offsets: the scaled solve equals
    the unscaled direct solve of the original coordinates (1e-8: the unscaled system is the
    worse conditioned one)."""
    xs, ys = _nodes(40)
    xt, yt = _nodes(30, seed=8)
    ws = np.cos(xs + ys)
    w, dw = infinite_plate_spline(xs, ys, ws, xt, yt)
    rw, rdw = R.plate_spline(xs, ys, ws, xt, yt, scaled=False)
    np.testing.assert_allclose(w, rw, rtol=0, atol=1e-8 * np.abs(rw).max())
    np.testing.assert_allclose(dw, rdw, rtol=0, atol=1e-8 * np.abs(rdw).max())
    # metres -> millimetres with a large offset: same w, dw/dx scaled by 1e-3
    w2, dw2 = infinite_plate_spline(1e3 * xs + 5e5, 1e3 * ys, ws, 1e3 * xt + 5e5, 1e3 * yt)
    np.testing.assert_allclose(w2, w, rtol=0, atol=1e-8 * np.abs(w).max())
    np.testing.assert_allclose(1e3 * dw2, dw, rtol=0, atol=1e-8 * np.abs(dw).max())


def test_smoothing_relaxes_interpolation():
    """With smoothing the node values are no longer matched, the misfit grows with s, and the
    residual equals s F (spring law w_j = w(x_j) + s F_j, so it sums to zero by equilibrium)."""
    xs, ys = _nodes(50)
    ws = np.random.default_rng(9).standard_normal(50)
    misfit = []
    for s in (0.0, 0.01, 0.1):
        w, _ = infinite_plate_spline(xs, ys, ws, xs, ys, smoothing=s)
        misfit.append(np.abs(w - ws).max())
        assert abs(np.sum(ws - w)) <= 1e-9 * np.abs(ws).sum()  # sum F = 0
    assert misfit[0] < 1e-10 and misfit[0] < misfit[1] < misfit[2]


def test_columns_and_shapes():
    xs, ys = _nodes(30)
    gx, gy = np.meshgrid(np.linspace(0, 2, 4), np.linspace(0, 1, 3))
    spline = InfinitePlateSpline(xs, ys, gx, gy)
    assert spline.matrix_w.shape == spline.matrix_dwdx.shape == (12, 30)
    modes = np.column_stack((xs, ys, xs * ys))
    w, dw = spline(modes)
    assert w.shape == dw.shape == (3, 4, 3)
    np.testing.assert_allclose(w[..., 0], gx, rtol=0, atol=1e-10)
    np.testing.assert_allclose(dw[..., 0], 1.0, rtol=0, atol=1e-10)
    np.testing.assert_allclose(dw[..., 1], 0.0, rtol=0, atol=1e-10)
