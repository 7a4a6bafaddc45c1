"""Triangulation: Delaunay property, the documented cocircular tie-break, point location."""

import numpy as np
import pytest

from aerotsd.interp import reference as R
from aerotsd.interp.triangulation import INSIDE, RECTANGLE, WEDGE, delaunay_triangulation


def _triangle_set(tri, perm=None):
    t = tri.triangles if perm is None else perm[tri.triangles]
    return {tuple(sorted(v)) for v in t.tolist()}


def _grid(nx, ny, shear=0.0, angle=0.0, dx=1.0, dy=0.7):
    X, Y = np.meshgrid(dx * np.arange(nx), dy * np.arange(ny), indexing="ij")
    x, y = X.ravel() + shear * Y.ravel(), Y.ravel()
    c, s = np.cos(angle), np.sin(angle)
    return c * x - s * y, s * x + c * y


POINT_SETS = {
    "random": lambda: tuple(np.random.default_rng(7).random((2, 40))),
    "grid": lambda: _grid(6, 5),
    "rotated grid": lambda: _grid(5, 5, angle=0.4),
    "sheared grid": lambda: _grid(6, 4, shear=0.35),
    "12-gon": lambda: (np.cos(np.arange(12) * np.pi / 6), np.sin(np.arange(12) * np.pi / 6)),
}


@pytest.mark.parametrize("name", POINT_SETS)
def test_matches_brute_force_delaunay_with_tie_break(name):
    """Equal to the O(n^4) empty-circle triangulation, cocircular sets fanned from their
    lexicographically smallest point (exact set equality: any wrong diagonal fails)."""
    x, y = POINT_SETS[name]()
    tri = delaunay_triangulation(x, y)
    assert _triangle_set(tri) == R.brute_force_delaunay(x, y)
    # CCW and proper
    t = tri.triangles
    area = ((x[t[:, 1]] - x[t[:, 0]]) * (y[t[:, 2]] - y[t[:, 0]])
            - (y[t[:, 1]] - y[t[:, 0]]) * (x[t[:, 2]] - x[t[:, 0]]))
    assert np.all(area > 0)


def test_grid_cells_split_lower_left_to_upper_right():
    """The documented tie-break on an axis-aligned grid: every cell's diagonal joins its
    (min x, min y) and (max x, max y) corners."""
    x, y = _grid(7, 6, dx=0.1, dy=0.3)  # 0.1 steps: coordinates are not exact binary fractions
    tri = delaunay_triangulation(x, y)
    for t in tri.triangles:
        tx, ty = x[t], y[t]
        # the triangle's hypotenuse has positive slope: its two ends differ in both coordinates
        ends = [(i, j) for i in range(3) for j in range(i + 1, 3)
                if abs(tx[i] - tx[j]) > 1e-9 and abs(ty[i] - ty[j]) > 1e-9]
        assert len(ends) == 1
        i, j = ends[0]
        assert (tx[j] - tx[i]) * (ty[j] - ty[i]) > 0


@pytest.mark.parametrize("name", ["grid", "rotated grid", "12-gon"])
def test_independent_of_input_order(name):
    """Permuting the input points yields the same triangles (the tie-break uses geometry only,
    not Qhull's or the input's order)."""
    x, y = POINT_SETS[name]()
    ref = _triangle_set(delaunay_triangulation(x, y))
    for seed in range(3):
        perm = np.random.default_rng(seed).permutation(x.size)
        tri = delaunay_triangulation(x[perm], y[perm])
        assert _triangle_set(tri, perm) == ref


def test_hull_is_ccw_convex_border():
    x, y = POINT_SETS["random"]()
    tri = delaunay_triangulation(x, y)
    h = tri.hull
    hx, hy = x[h], y[h]
    ex, ey = np.roll(hx, -1) - hx, np.roll(hy, -1) - hy
    turn = ex * np.roll(ey, -1) - ey * np.roll(ex, -1)
    assert np.all(turn > 0)  # strictly convex, counter-clockwise
    # signed area of the border equals the summed triangle areas (one closed loop, no holes)
    t = tri.triangles
    area_t = 0.5 * np.sum((x[t[:, 1]] - x[t[:, 0]]) * (y[t[:, 2]] - y[t[:, 0]])
                          - (y[t[:, 1]] - y[t[:, 0]]) * (x[t[:, 2]] - x[t[:, 0]]))
    area_h = 0.5 * np.sum(hx * np.roll(hy, -1) - np.roll(hx, -1) * hy)
    assert area_h == pytest.approx(area_t, rel=1e-12)


@pytest.mark.parametrize("name", ["random", "sheared grid"])
def test_locate_matches_brute_force(name):
    """Bucket-grid location (numba) equals testing every triangle and border piece (NumPy)."""
    x, y = POINT_SETS[name]()
    tri = delaunay_triangulation(x, y)
    rng = np.random.default_rng(11)
    lo, hi = min(x.min(), y.min()) - 1.0, max(x.max(), y.max()) + 1.0
    xt, yt = rng.uniform(lo, hi, 500), rng.uniform(lo, hi, 500)
    loc = tri.locate(xt, yt)
    kind, index = R.locate(tri, xt, yt)
    assert set(np.unique(loc.kind)) == {INSIDE, RECTANGLE, WEDGE}
    np.testing.assert_array_equal(loc.kind, kind)
    np.testing.assert_array_equal(loc.index, index)
