"""TSD against the committed 2-D Euler references (validation/euler; OpenFOAM not needed).

The CSVs hold the wall Cp of converged inviscid rhoCentralFoam solutions (provenance in
validation/euler/reference/PROVENANCE.md). These tests check the claims of the table in
validation/euler/README.md: the Euler shock position is mesh-converged, the TSD numbers in the
table are what the solver gives now (two cases recomputed on the table's grid), the NASA Ames
shock of NACA 0012 at M = 0.80 lies within 5 % chord of Euler (acceptance 1 of issue 13), and the
two coefficient sets coincide in two dimensions (G and H multiply phi_y only).
"""

import json
import sys
from pathlib import Path

import numpy as np
import pytest

ROOT = Path(__file__).resolve().parents[2]
sys.path.insert(0, str(ROOT / "validation" / "euler"))

import compare  # noqa: E402

TABLE = json.loads((compare.REFERENCE / "tsd_vs_euler.json").read_text())


@pytest.fixture(scope="module", autouse=True)
def _one_numba_thread():
    """Quasi-2-D blocks: one thread is faster on the shared machine (see test_tsd_2d.py)."""
    import numba

    n = numba.get_num_threads()
    numba.set_num_threads(1)
    yield
    numba.set_num_threads(n)


def _euler(name, mesh=None):
    mesh = mesh or TABLE["cases"][name]["mesh"]
    ref = compare.read_reference(compare.REFERENCE / f"{name}_{mesh}.csv")
    cs = compare.cp_star_isentropic(float(ref.meta["mach"]))
    return ref, compare.shock(ref.x_up, ref.cp_up, cs), compare.shock(ref.x_lo, ref.cp_lo, cs)


def test_reference_headers_record_provenance():
    """Every CSV names its solver, OpenFOAM version, mesh size, residual level and wall time, and
    its Cp rows cover the whole chord on both surfaces."""
    for p in sorted(compare.REFERENCE.glob("*.csv")):
        ref = compare.read_reference(p)
        for key in ("solver", "openfoam_version", "mesh", "residual", "wall_time_s", "iterations"):
            assert ref.meta.get(key), (p.name, key)
        assert "rhoCentralFoam" in ref.meta["solver"] and ref.meta["openfoam_version"].startswith("v")
        for x in (ref.x_up, ref.x_lo):
            assert x.min() < 0.01 and x.max() > 0.99 and np.all(np.diff(x) > 0), p.name


def test_euler_shock_converges_on_three_meshes():
    """NACA 0012, M = 0.80, alpha = 0, O-meshes 128 x 32, 192 x 48, 288 x 72 (ratio 1.5): the shock
    moves by less than 1 % chord between the two finest (issue 13, acceptance 1), and by less
    there than between the two coarsest (the change shrinks)."""
    xs = np.array([_euler("naca0012_M0.80_a0", m)[1].x for m in ("coarse", "medium", "fine")])
    assert abs(xs[2] - xs[1]) < 0.01, xs
    assert abs(xs[2] - xs[1]) < abs(xs[1] - xs[0]), xs


def test_symmetric_euler_references_are_symmetric():
    """At alpha = 0 the upper and lower shocks of the Euler solution coincide to a fraction of a
    cell (the O-mesh is symmetric to round-off, the flow to the residual level): tolerance 5e-3
    chord, a quarter of the coarse mid-chord cell. Observed: <= 4e-4 except the weak shock of
    NACA 0012 at M = 0.75 (2.5e-3; it oscillates by about 0.01 chord over the last iterations)."""
    for name in TABLE["cases"]:
        if compare.CASE_BY_NAME[name].alpha_deg == 0.0:
            _, up, lo = _euler(name)
            if np.isnan(up.x):
                assert np.isnan(lo.x), name
            else:
                assert abs(up.x - lo.x) < 5e-3, (name, up.x, lo.x)


def test_table_euler_columns_match_the_csvs():
    """The Euler shock numbers in the README table are those of the committed CSVs (to 1e-9)."""
    for name, row in TABLE["cases"].items():
        _, up, lo = _euler(name)
        for got, tab in ((up, row["euler"]["up"]), (lo, row["euler"]["lo"])):
            np.testing.assert_allclose([got.x, got.jump], [tab["x"], tab["jump"]], atol=1e-9, equal_nan=True)


@pytest.fixture(scope="module")
def naca_m080():
    c = compare.CASE_BY_NAME["naca0012_M0.80_a0"]
    return {k: compare.run_tsd(c, k) for k in ("nasa_ames", "classical")}


def test_coefficient_sets_coincide_in_2d(naca_m080):
    """In quasi-2-D flow phi_y = 0, so G and H (the only difference between the NASA Ames and the
    classical sets) drop out: the wall Cp agrees to round-off (1e-12)."""
    a, c = naca_m080["nasa_ames"], naca_m080["classical"]
    np.testing.assert_allclose(a.cp_up, c.cp_up, rtol=0, atol=1e-12)
    np.testing.assert_allclose(a.cp_lo, c.cp_lo, rtol=0, atol=1e-12)


def test_nasa_ames_naca0012_m080_shock_against_euler(naca_m080):
    """The table's TSD shock (n_chord 80, as tests/verification/test_tsd_2d.py) is what the solver
    gives (1e-6 chord: the run is deterministic, the margin is for round-off of another BLAS), and
    lies within 5 % chord of the Euler shock (acceptance 1)."""
    r = naca_m080["nasa_ames"]
    s = compare.shock(r.x, r.cp_up, compare.cp_star_tsd(0.80))
    row = TABLE["cases"]["naca0012_M0.80_a0"]
    assert abs(s.x - row["tsd"]["nasa_ames"]["up"]["x"]) < 1e-6
    assert abs(s.jump - row["tsd"]["nasa_ames"]["up"]["jump"]) < 1e-6
    _, e, _ = _euler("naca0012_M0.80_a0")
    assert abs(s.x - e.x) < 0.05, (s.x, e.x)
