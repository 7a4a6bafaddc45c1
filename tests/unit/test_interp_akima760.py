"""TOMS 760: numba derivative kernel and sparse Hermite evaluation against NumPy twins.

Tolerance 1e-12 relative: the twins compute the same quantities in float64 by exact polynomial
fits and 16x16 Hermite solves instead of closed forms; they differ by round-off only."""

import numpy as np
import pytest

from aerotsd.interp import Akima760Operator, akima760
from aerotsd.interp import reference as R

RTOL = 1e-12


def _grid(nx, ny, seed=0):
    rng = np.random.default_rng(seed)
    xd = np.cumsum(rng.uniform(0.3, 1.3, nx))
    yd = np.cumsum(rng.uniform(0.2, 1.2, ny)) - 3.0
    return xd, yd, rng.standard_normal((nx, ny))


# (9, 11): every stencil pattern; 3 and 2: the supplementing of small grids
SHAPES = [(9, 11), (5, 4), (3, 6), (2, 5), (4, 2), (2, 2)]


@pytest.mark.parametrize("shape", SHAPES)
def test_derivatives_match_reference(shape):
    xd, yd, zd = _grid(*shape)
    op = Akima760Operator(xd, yd, [0.0], [0.0])
    got = op.derivatives(zd)
    ref = R.rg_pdrv(op.x_axis.ext, op.y_axis.ext, op._extended(zd), *shape)
    for g, r in zip(got, ref):
        assert np.abs(g - r).max() <= RTOL * max(1.0, np.abs(r).max())


@pytest.mark.parametrize("shape", SHAPES)
def test_evaluation_matches_reference(shape):
    """Cells, the four sides and the four corner regions outside the grid."""
    xd, yd, zd = _grid(*shape, seed=1)
    rng = np.random.default_rng(2)
    xt = rng.uniform(xd[0] - 2, xd[-1] + 2, 400)
    yt = rng.uniform(yd[0] - 2, yd[-1] + 2, 400)
    op = Akima760Operator(xd, yd, xt, yt)
    zx, zy, zxy = op.derivatives(zd)
    ref = R.rg_evaluate(xd, yd, zd, zx, zy, zxy, xt, yt)
    assert np.abs(op(zd) - ref).max() <= RTOL * np.abs(ref).max()


def test_small_grid_supplement_reproduces_polynomial():
    """A 3-line direction is supplemented from the quadratic through its values, so a quadratic
    in x has exact x-derivatives (1e-12: round-off of the Lagrange weights)."""
    xd = np.array([0.0, 0.7, 1.9])
    yd = np.linspace(0.0, 1.0, 5)
    X, Y = np.meshgrid(xd, yd, indexing="ij")
    zd = 1.0 + 2.0 * X - 3.0 * X ** 2 + Y
    zx, _, _ = Akima760Operator(xd, yd, [0.0], [0.0]).derivatives(zd)
    np.testing.assert_allclose(zx, 2.0 - 6.0 * X, rtol=0, atol=1e-12)


def test_infinite_weight_branch():
    """Where a stencil's data are on a line (VOLF <= EPSLN) the plain mean of such estimates
    is taken: on a grid that is flat for x <= 4 and curved beyond, zx at x = 2 is exactly 0,
    though the curved stencil (x = 3, 4, 5) alone would give a nonzero slope."""
    xd = np.arange(10.0)
    yd = np.arange(5.0)
    zd = np.where(xd[:, None] > 4, (xd[:, None] - 4) ** 2, 0.0) + 0 * yd[None, :]
    zx, zy, zxy = Akima760Operator(xd, yd, [0.0], [0.0]).derivatives(zd)
    assert np.all(zx[:3] == 0.0)
    assert np.all(zy == 0.0) and np.all(zxy == 0.0)


def test_function_equals_operator_and_keeps_shape():
    xd, yd, zd = _grid(6, 7, seed=3)
    gx, gy = np.meshgrid(np.linspace(xd[0], xd[-1], 4), np.linspace(yd[0], yd[-1], 3))
    op = Akima760Operator(xd, yd, gx, gy)
    out = op(zd)
    assert out.shape == (3, 4)
    np.testing.assert_array_equal(out, akima760(xd, yd, zd, gx, gy))
    # the geometry is reused: a second data set through the same operator
    np.testing.assert_array_equal(op(2.0 * zd), 2.0 * out)  # positively homogeneous, exactly


def test_call_estimates_only_the_used_nodes_and_is_unchanged():
    """A call estimates derivatives only at the corners of the targets' cells (``used``); the
    result equals the evaluation matrix applied to the estimates at every node (each node's
    estimates depend on the data alone, and the matrix has no entry elsewhere) to round-off
    (1e-14 of the data's range: the compiled call sums the 16 Hermite terms in another order).
    Targets in a corner of a 30 x 25 grid and beyond its side, so most nodes are unused."""
    xd, yd, zd = _grid(30, 25, seed=4)
    rng = np.random.default_rng(5)
    xt = rng.uniform(xd[0] - 1.0, xd[8], 300)
    yt = rng.uniform(yd[3], yd[10], 300)
    op = Akima760Operator(xd, yd, xt, yt)
    assert 0 < op.used.size < 0.3 * zd.size
    zx, zy, zxy = op.derivatives(zd)
    full = op.evaluation @ np.concatenate((zd.ravel(), zx.ravel(), zy.ravel(), zxy.ravel()))
    assert np.abs(op(zd) - full).max() <= 1e-14 * np.ptp(zd)


@pytest.mark.parametrize("shape", [(9, 11), (5, 4), (3, 6)])
def test_reused_weights_match_reference(shape):
    """``op(z, reuse=True)`` keeps the weights of the last fresh call: on the same data it is the
    fresh result; on new data it is Akima's mean of the new data's primary estimates with the
    old data's weights (the NumPy twin with ``weights_from``), and it is linear in the data."""
    xd, yd, z1 = _grid(*shape, seed=3)
    z2 = np.random.default_rng(4).standard_normal(z1.shape)
    rng = np.random.default_rng(5)
    xt = rng.uniform(xd[0], xd[-1], 300)
    yt = rng.uniform(yd[0], yd[-1], 300)
    op = Akima760Operator(xd, yd, xt, yt)
    fresh = op(z1)
    assert np.abs(op(z1, reuse=True) - fresh).max() <= RTOL * np.abs(fresh).max()
    got = op(z2, reuse=True)
    zx, zy, zxy = R.rg_pdrv(op.x_axis.ext, op.y_axis.ext, op._extended(z2), *shape,
                            weights_from=op._extended(z1))
    ref = R.rg_evaluate(xd, yd, z2, zx, zy, zxy, xt, yt)
    assert np.abs(got - ref).max() <= RTOL * np.abs(ref).max()
    assert np.abs(got - op(z2)).max() > 1e-3 * np.abs(ref).max()     # the weights do matter
    op(z1)                                                               # weights of z1 again
    lin = op(2.0 * z1 - 3.0 * z2, reuse=True)
    assert np.abs(lin - (2.0 * fresh - 3.0 * op(z2, reuse=True))).max() <= 1e-11 * np.abs(lin).max()


def test_reuse_before_any_weights_computes_them():
    xd, yd, z = _grid(6, 7, seed=6)
    a = Akima760Operator(xd, yd, [1.0], [0.5])
    b = Akima760Operator(xd, yd, [1.0], [0.5])
    assert a(z, reuse=True)[0] == b(z)[0]
