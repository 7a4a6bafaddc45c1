"""Issue 10, acceptance 6: interface fidelity on the tail's real interface planes.

The planes are those of examples/tail/steady_M090.yaml as built by ``aerotsd.run.prepare`` (no
solve): the vertical block's bottom node plane (rectangular) fills the horizontal block's top
ghost plane by TOMS 760; the horizontal block's top node plane (sheared) fills the vertical
block's bottom ghost plane by TOMS 526 in the donor's index coordinates.

The field. The potential of a lifting element: a horseshoe vortex of vanishing span, i.e. a
line of z-doublets trailing downstream from (x0, y0, z0),

    phi = L (z - z0) / ((y - y0)^2 + (z - z0)^2) (1 + (x - x0) / r),   r = |x - x0|,

the leading term of any lifting surface's potential beyond its span (a harmonic field with the
wake's step from 0 upstream to 2 L (z - z0) / d^2 downstream, d the distance from the
trailing line). The element sits at the left horizontal
tail's mid-semispan (x0, y0) = (0.75, -0.75) c_r, a depth L below the interface plane z = 0.15,
so on the plane the field varies on the length scale L: L = 1 c_r is the chord scale, the
scale of the potential a tail induces at a chord's distance. It is sampled on the donor plane's
nodes, transferred as in every exchange (``transfer(_extend(values))``; the tail's donor planes
border no symmetry face, so ``_extend`` adds nothing here), and compared with the exact field at
the covered ghost points; error = max |ghost - exact| / range of the donor values.

Measured (default grid; refinement r: n_chord and n_span times r, dz0 / r, stretch ratios
to the power 1 / r; r = 0.71, 1, 1.41, and 2 outside the test):

- 760, L = 1 c_r: 3.1e-3, 8.1e-4, 3.3e-4, 1.1e-4 (observed order 3.2 between r = 0.71 and
  1.41, 3.1 from 1.41 to 2: the bicubic Hermite patch on Akima's third-order derivative
  estimates); L = 4 c_r: 8.4e-5 on the default grid. The largest errors lie where the
  vertical block's spacing across the fin plane has grown to about 0.3 c_r (|y| ~ 1.5, beyond
  the horizontal tails' mid-span): 1e-4 of the range needs the field to vary on about 4 c_r
  there, h / L <= 0.08.
- 526, one index lattice, L = 1 c_r: 5.4e-3, 3.1e-3, 1.7e-3, 6.1e-4 (observed order 1.7, then
  2.9); L = 4 c_r: 1.9e-3 on the default grid. The error was spread over the whole plane (median
  1.6e-4 against 8.5e-7 for 760): the receivers' index coordinates were the inverse of the
  bilinear cell map, while the donor's nodes lie on the smooth (geometrically stretched, sheared)
  map of the indices, so each receiver was placed up to ~(r_stretch - 1) / 8 of a cell off, an
  O(h^2) error that no interpolation order removes. With the local cubic inverse of the node
  positions (``smooth_index_coordinates``) the error dropped to 3.0e-4 (L = 1) and 2.3e-4
  (L = 4), median 1.3e-5, largest next to the junctions of the fuselage plate and the tails
  (y = -0.2), where the index-to-position map has a corner.
- 526 panel by panel (the transfer since it was measured: the map of each panel continued
  across the junctions, ``multiblock/interface.py``): L = 1 c_r: 6.1e-4, 1.8e-4, 9.3e-5, 3.8e-5
  (observed order 2.7, then 2.6); L = 4: 3.8e-4, 1.7e-4, 5.8e-5, 2.4e-5; L = 6: 1.7e-4, 9.4e-5,
  3.2e-5, 1.7e-5; median 6.6e-6 on the default grid, weights still bounded (max row sum of |W|
  1.65). Its largest errors now lie in the coarse outer cells (beyond the tips, far downstream).

So acceptance 6's 1e-4 of the range holds in both directions on the default grid for fields on
the 6-chord scale (760 3.4e-5, 526 9.4e-5; at 8 chords 6.2e-6 and 7.3e-5), and for the
chord-scale field on the grid refined by 1.41 for 526 (9.3e-5) and by 2 for 760 (1.1e-4): the
limit is the third-order error in the donors' spacing, h / L <= ~0.1 where the spacing is
largest.

Tolerances: 1.5x the measured values (the grid is the case's own, so its details may shift
with the case), the observed orders with a margin of about 0.5 below the measured ones;
acceptance 6's 1e-4 of the range is asserted in both directions at L = 8 c_r (margin 1.4 for
526) and for 760 at L = 4 c_r.
"""

from pathlib import Path

import numpy as np
import pytest
import yaml

from aerotsd.io.case import Case
from aerotsd.interp import Akima526Operator
from aerotsd.multiblock.interface import face_plane, face_values, index_coordinates, smooth_index_coordinates
from aerotsd.plotting.multiblock import interface_potential_panels, plot_interface_potentials
from aerotsd.run import prepare

ROOT = Path(__file__).resolve().parents[2]
Z_PLANE = 0.15          # the interface plane of the tail case (examples/tail/README.md)


def tail(r: float = 1.0) -> Case:
    """The tail case with its grids refined by r (spacings / r, stretch ratios ** (1 / r))."""
    d = yaml.safe_load((ROOT / "examples" / "tail" / "steady_M090.yaml").read_text())
    for b in d["blocks"]:
        g = b["grid"]
        g.update(n_chord=int(round(g["n_chord"] * r)), dz0=g["dz0"] / r,
                 **{k: g[k] ** (1.0 / r) for k in ("stretch_x", "stretch_y", "stretch_z")})
        for s in b["surfaces"]:
            s["n_span"] = max(1, int(round(s["n_span"] * r)))
    return Case.model_validate(d)


def lifting_element(L: float, x0: float = 0.75, y0: float = -0.75):
    """phi at global points p[..., 3]: trailing doublet line from (x0, y0, Z_PLANE - L)."""
    def phi(p):
        x, y, z = p[..., 0] - x0, p[..., 1] - y0, p[..., 2] - (Z_PLANE - L)
        q = y * y + z * z
        return L * z / q * (1.0 + x / np.sqrt(x * x + q))
    return phi


def transfer_error(itf, phi) -> float:
    """max |ghost - exact| over the covered ghost points / range of the donor's values."""
    zd = phi(face_plane(itf.donor, itf.donor_face))
    ghost = itf.transfer(itf._extend(zd))
    m = itf.transfer.mask
    exact = phi(face_plane(itf.receiver, itf.face, ghost=True))
    return float(np.abs(ghost[m] - exact[m]).max() / np.ptp(zd))


@pytest.fixture(scope="module")
def grids():
    return {r: prepare(tail(r)).interfaces for r in (0.7071, 1.0, 1.4142)}


def _by_method(itfs):
    return {i.method: i for i in itfs}


def test_both_directions_on_the_default_grid(grids):
    itf = _by_method(grids[1.0])
    assert set(itf) == {"akima760", "akima526-index"}
    e760, e526 = (transfer_error(itf[m], lifting_element(1.0)) for m in ("akima760", "akima526-index"))
    print(f"L = 1 c_r: 760 {e760:.2e}, 526 {e526:.2e} of the range")
    assert 0.0 < e760 <= 1.2e-3           # measured 8.1e-4
    assert 0.0 < e526 <= 2.7e-4           # measured 1.8e-4 (3.0e-4 on one lattice, 3.05e-3 bilinear)
    # acceptance 6's 1e-4 of the range: 760 for a field on the 4-chord scale (measured 8.4e-5)
    assert transfer_error(itf["akima760"], lifting_element(4.0)) <= 1e-4


def test_both_directions_meet_the_acceptance_on_a_smooth_field(grids):
    """Acceptance 6's 1e-4 of the range, both directions, on the default grid, for the lifting
    element 8 chords below the plane (measured 760 6.2e-6, 526 7.3e-5; at 6 chords 3.4e-5 and
    9.4e-5)."""
    itf = _by_method(grids[1.0])
    for m in ("akima760", "akima526-index"):
        assert transfer_error(itf[m], lifting_element(8.0)) <= 1e-4, m


def test_observed_order_under_refinement(grids):
    """Log-log slope of the error against the spacing (proportional to 1 / r), r = 0.71 -> 1.41."""
    phi = lifting_element(1.0)
    orders = {}
    for m in ("akima760", "akima526-index"):
        e = [transfer_error(_by_method(grids[r])[m], phi) for r in (0.7071, 1.0, 1.4142)]
        assert e[0] > e[1] > e[2]
        orders[m] = np.log(e[0] / e[2]) / np.log(1.4142 / 0.7071)
    print(f"observed orders: {orders}")
    assert orders["akima760"] >= 2.7        # measured 3.2
    assert orders["akima526-index"] >= 2.2  # measured 2.7 (1.56 on one lattice)


def test_760_exchange_estimates_only_used_nodes(grids):
    """The 760 transfer estimates derivatives only at the donor nodes the covered receivers'
    cells use (76 % of them on the tail); the ghost values equal those of the evaluation matrix
    applied to the estimates at every node, to round-off (1e-14 of the range; the compiled
    transfer sums the Hermite terms in another order)."""
    t = _by_method(grids[1.0])["akima760"]
    zd = lifting_element(1.0)(face_plane(t.donor, t.donor_face))
    tr = t.transfer
    op = tr.operator
    assert op.used.size < zd.size
    z = zd[::-1] if tr.flip[0] else zd
    z = np.ascontiguousarray(z[:, ::-1] if tr.flip[1] else z)
    full = op.evaluation @ np.concatenate([z.ravel()] + [d.ravel() for d in op.derivatives(z)])
    assert np.abs(tr(zd)[tr.mask] - full).max() <= 1e-14 * np.ptp(zd)


def test_fig9_panels_and_plot_on_the_analytic_field(grids, tmp_path):
    """Seed Fig. 9 with the analytic field in the donor planes: exchange() fills the ghost
    planes; the panels hold the donor's values and the ghost planes, within the errors above."""
    itfs = grids[1.0]
    phi = lifting_element(1.0)

    class Res:
        interfaces = itfs
    for itf in itfs:
        face_values(itf.donor, itf.donor_face)[...] = phi(face_plane(itf.donor, itf.donor_face))
    for itf in itfs:
        itf.exchange()
    panels = interface_potential_panels(Res, exact=phi)
    for itf, d in zip(itfs, panels):
        np.testing.assert_array_equal(d["zd"], phi(face_plane(itf.donor, itf.donor_face)))
        assert np.isnan(d["zr"][~itf.transfer.mask]).all()
        assert d["max_err"] == pytest.approx(transfer_error(itf, phi), rel=1e-12)
    path = plot_interface_potentials(Res, tmp_path / "fig9.png", exact=phi)
    assert path.stat().st_size > 10_000


def test_smooth_index_coordinates_invert_a_cubic_map_exactly():
    """On a plane whose node positions are cubic in each index (stretched in I and J, sheared
    with J), the cubic inverse recovers the fractional indices of random points to round-off
    (1e-10 cells: Newton on cubics), the bilinear inverse only to O(stretching) (> 1e-3 here)."""
    rng = np.random.default_rng(7)
    n1, n2 = 14, 11

    def xy(i, j):
        return i + 0.02 * i * i - 4e-4 * i ** 3 + 0.4 * j + 0.01 * j * j, j + 0.03 * j * j - 1e-3 * j ** 3

    I, J = np.meshgrid(np.arange(n1, dtype=float), np.arange(n2, dtype=float), indexing="ij")
    ud, vd = xy(I, J)
    vd = np.broadcast_to(vd[:1, :], vd.shape)               # v depends on j only
    iq, jq = rng.uniform(0, n1 - 1, 200), rng.uniform(0, n2 - 1, 200)
    uq, vq = xy(iq, jq)
    si, sj = smooth_index_coordinates(ud, vd, uq, vq)
    assert np.abs(si - iq).max() < 1e-10 and np.abs(sj - jq).max() < 1e-10
    bi, bj = index_coordinates(ud, vd, uq, vq)
    assert max(np.abs(bi - iq).max(), np.abs(bj - jq).max()) > 1e-3


def test_526_with_smooth_index_coordinates_on_the_tail(grids):
    """The same 526 operator (donor index coordinates, ncp = 4) with the receivers placed by the
    cubic inverse: 3.2e-4 of the range at L = 1 c_r, 2.4e-4 at L = 4 c_r (against 3.05e-3 and
    1.9e-3 with the bilinear inverse); the weights stay bounded (max row sum of |W| 1.65, as
    before). Remaining error: the corners of the index-to-position map at the junctions of the
    fuselage plate and the tails, which the transfer now treats panel by panel (module docstring)."""
    itf = _by_method(grids[1.0])["akima526-index"]
    pd, pr = face_plane(itf.donor, itf.donor_face), face_plane(itf.receiver, itf.face, ghost=True)
    m = itf.transfer.mask
    n1, n2 = pd.shape[:2]
    I, J = np.meshgrid(np.arange(n1, dtype=float), np.arange(n2, dtype=float), indexing="ij")
    ops = {}
    for name, inverse in (("cubic", smooth_index_coordinates), ("bilinear", index_coordinates)):
        iq, jq = inverse(pd[..., 0], pd[..., 1], pr[..., 0][m], pr[..., 1][m])
        ops[name] = Akima526Operator(I.ravel(), J.ravel(), iq, jq, ncp=4)
    assert np.abs(ops["cubic"].matrix).sum(axis=1).max() < 2.0
    for L, tol in ((1.0, 4.8e-4), (4.0, 3.6e-4)):
        phi = lifting_element(L)
        zd, exact = phi(pd), phi(pr)[m]
        e = {k: np.abs(op(zd.ravel()) - exact).max() / np.ptp(zd) for k, op in ops.items()}
        print(f"526, L = {L}: cubic inverse {e['cubic']:.2e}, bilinear {e['bilinear']:.2e}")
        assert e["cubic"] <= tol and e["cubic"] < 0.2 * e["bilinear"]

