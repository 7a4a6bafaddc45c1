"""TOMS 526: numba kernels against their NumPy twins, and the sparse operator against the direct
evaluation.

Tolerance 1e-12 relative to the data scale throughout: both sides evaluate the same formulas in
float64 in a different order (or, for the quintic, by solving its 21x21 defining system), so they
differ by a few hundred ulps at most; any error in a formula is O(1)."""

import numpy as np
import pytest

from aerotsd.interp import Akima526Operator, akima526
from aerotsd.interp import reference as R
from aerotsd.interp.akima526 import nearest_neighbours

RTOL = 1e-12


def _field(x, y):
    return np.sin(3.0 * x) * np.cos(2.0 * y) + x * y - 0.5 * y ** 3


def _random_set(n=60, seed=2):
    rng = np.random.default_rng(seed)
    return rng.random(n) * 2.0, rng.random(n)


def _sheared_grid(nx=8, ny=6, shear=0.4):
    X, Y = np.meshgrid(np.linspace(0, 2, nx), np.linspace(0, 1, ny), indexing="ij")
    return (X + shear * Y).ravel(), Y.ravel()


def _targets(x, y, m=400, margin=0.4, seed=5):
    rng = np.random.default_rng(seed)
    return (rng.uniform(x.min() - margin, x.max() + margin, m),
            rng.uniform(y.min() - margin, y.max() + margin, m))


SETS = {"random": _random_set, "sheared grid": _sheared_grid}


@pytest.mark.parametrize("name", SETS)
@pytest.mark.parametrize("ncp", [3, 4, 6])
def test_neighbours_match_reference(name, ncp):
    """KD-tree candidates + numba scan equal Akima's scan over all points, ties by index."""
    x, y = SETS[name]()
    np.testing.assert_array_equal(nearest_neighbours(x, y, ncp), R.nearest_neighbours(x, y, ncp))


def test_neighbour_ties_keep_lower_index():
    """On a uniform grid the 4 diagonal neighbours tie; with ncp = 5 the fifth is the lowest
    index among them (Akima: the maximum is replaced only by a strictly smaller distance)."""
    X, Y = np.meshgrid(0.1 * np.arange(5), 0.1 * np.arange(5), indexing="ij")
    x, y = X.ravel(), Y.ravel()
    centre = 12  # (0.2, 0.2)
    nbr = nearest_neighbours(x, y, 5)[centre]
    assert sorted(nbr[:4].tolist()) == [7, 11, 13, 17]
    assert nbr[4] == 6  # the diagonal neighbours are 6, 8, 16, 18


def test_wide_ties_beyond_the_kdtree_candidates():
    """A centre point with 30 equidistant neighbours (more than the KD-tree candidates): the
    exact re-selection keeps the 4 lowest indices, as the all-points scan does."""
    ang = np.random.default_rng(1).permutation(30) * (2 * np.pi / 30)
    x = np.r_[0.0, np.cos(ang), 3.0 * np.cos(ang[:5])]
    y = np.r_[0.0, np.sin(ang), 3.0 * np.sin(ang[:5])]
    nbr = nearest_neighbours(x, y, 4)
    assert nbr[0].tolist() == [1, 2, 3, 4]
    np.testing.assert_array_equal(nbr, R.nearest_neighbours(x, y, 4))


def test_collinear_neighbours_are_replaced():
    """A point whose nearest neighbours all lie on its line gets the nearest point off it."""
    x = np.array([0.0, 1.0, 2.0, 3.0, 4.0, 2.0])
    y = np.array([0.0, 0.0, 0.0, 0.0, 0.0, 5.0])
    nbr = nearest_neighbours(x, y, 3)
    assert 5 in nbr[2]  # point (2, 0): neighbours 1, 3 and, instead of 0 or 4, the point (2, 5)
    assert np.isfinite(akima526(x, y, x + 2 * y, [2.0], [1.0])).all()


@pytest.mark.parametrize("name", SETS)
def test_derivatives_match_reference(name):
    x, y = SETS[name]()
    op = Akima526Operator(x, y, [0.5], [0.5])
    z = _field(x, y)
    d = op._geometry.derivatives(z)
    ref = R.pdrv(x, y, z, op.neighbours)
    assert np.abs(d - ref).max() <= RTOL * np.abs(ref).max()
    # the sparse derivative rows give the same first derivatives
    dx, dy = op.derivative_matrices()
    assert np.abs(dx @ z - ref[:, 0]).max() <= RTOL * np.abs(ref).max()
    assert np.abs(dy @ z - ref[:, 1]).max() <= RTOL * np.abs(ref).max()


@pytest.mark.parametrize("name", SETS)
def test_evaluation_matches_reference(name):
    """Direct kernel and sparse operator against the 21x21-system quintic, the Hermite
    rectangles and the Taylor wedges, inside and outside the hull."""
    x, y = SETS[name]()
    xt, yt = _targets(x, y)
    z = _field(x, y)
    op = Akima526Operator(x, y, xt, yt)
    g = op._geometry
    assert len(np.unique(op.location.kind)) == 3  # inside, rectangles and wedges all exercised
    d = R.pdrv(x, y, z, op.neighbours)
    ref = R.evaluate(op.triangulation, op.location.kind, op.location.index, z, d, xt, yt)
    scale = np.abs(ref).max()
    assert np.abs(g.evaluate(z, g.derivatives(z)) - ref).max() <= RTOL * scale
    assert np.abs(op(z) - ref).max() <= RTOL * scale


@pytest.mark.parametrize("name", SETS)
def test_operator_equals_direct_evaluation(name):
    """The one sparse matrix equals the direct path (derivatives, then the quintic) to 1e-12."""
    x, y = SETS[name]()
    xt, yt = _targets(x, y, m=1000)
    op = Akima526Operator(x, y, xt, yt, ncp=5)
    for seed in range(3):
        z = np.random.default_rng(seed).standard_normal(x.size)
        direct = akima526(x, y, z, xt, yt, ncp=5)
        assert np.abs(op(z) - direct).max() <= RTOL * np.abs(direct).max()


def test_operator_sparsity_bound():
    """Each row couples at most 3 (1 + ncp + ncp^2) sources (akima.md 2.5)."""
    x, y = _random_set(200)
    xt, yt = _targets(x, y, m=300)
    op = Akima526Operator(x, y, xt, yt, ncp=4)
    assert op.matrix.shape == (300, 200)
    assert np.diff(op.matrix.indptr).max() <= 3 * (1 + 4 + 16)


def test_shapes_and_columns():
    """Targets keep their shape; several data columns are interpolated at once."""
    x, y = _random_set()
    gx, gy = np.meshgrid(np.linspace(0, 2, 7), np.linspace(0, 1, 5))
    op = Akima526Operator(x, y, gx, gy)
    z = np.column_stack((_field(x, y), x - y))
    out = op(z)
    assert out.shape == (5, 7, 2)
    np.testing.assert_allclose(out[..., 1], gx - gy, rtol=0, atol=1e-12)
    np.testing.assert_allclose(out[..., 0], akima526(x, y, z[:, 0], gx, gy), rtol=0, atol=1e-12)
