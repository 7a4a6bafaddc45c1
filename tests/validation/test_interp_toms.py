"""Validation against the published test tables of ACM TOMS 526 and 760 (tests/data/akima/)."""

from pathlib import Path

import numpy as np
import pytest

from aerotsd.interp import Akima526Operator, akima526, akima760

DATA = Path(__file__).resolve().parent.parent / "data" / "akima"


def _read(name):
    # header line after the comment lines names the columns
    lines = [ln for ln in (DATA / name).read_text().splitlines() if not ln.startswith("#")]
    return np.array([[float(v) for v in ln.split(",")] for ln in lines[1:]])


@pytest.fixture(scope="module")
def toms526():
    d = _read("toms526_data.csv")
    e = _read("toms526_expected.csv")
    return d[:, 1], d[:, 2], d[:, 3], e[:, 0], e[:, 1], e[:, 2]


@pytest.fixture(scope="module")
def toms760():
    d = _read("toms760_data.csv")
    e = _read("toms760_expected.csv")
    xd, yd = np.unique(d[:, 0]), np.unique(d[:, 1])
    # the file lists x fastest; zd[i, j] = z(xd[i], yd[j])
    zd = d[:, 2].reshape(yd.size, xd.size).T
    assert np.array_equal(d[:, 0].reshape(yd.size, xd.size).T, np.repeat(xd[:, None], yd.size, 1))
    return xd, yd, zd, e[:, 0], e[:, 1], e[:, 2]


def test_toms526_published_table(toms526):
    """All 30 published values of the TOMS 526 test (NCP = 4).

    Tolerance 0.005: the table is printed to 2 decimals, so a correct implementation is within
    half a unit of the last digit (observed maximum 0.0046)."""
    x, y, z, xi, yi, expected = toms526
    assert expected.size == 30
    zi = akima526(x, y, z, xi, yi, ncp=4)
    err = np.abs(zi - expected)
    k = err.argmax()
    assert err.max() <= 0.005, f"max deviation {err.max():.4f} at ({xi[k]}, {yi[k]})"
    # the operator form gives the same table
    op = Akima526Operator(x, y, xi, yi, ncp=4)
    assert np.abs(op(z) - expected).max() <= 0.005


def test_toms526_ncp_matters(toms526):
    """The table discriminates: NCP = 3 misses it (so the test above can fail)."""
    x, y, z, xi, yi, expected = toms526
    assert np.abs(akima526(x, y, z, xi, yi, ncp=3) - expected).max() > 0.005


def test_toms760_published_table(toms760):
    """All 437 published values of the TOMS 760 test, including the extrapolated ring.

    Tolerance 1e-3: the table is printed to 3 decimals (observed maximum 5.0e-4, i.e. the
    rounding of the table plus the single precision of the original run)."""
    xd, yd, zd, xi, yi, expected = toms760
    assert expected.size == 437
    zi = akima760(xd, yd, zd, xi, yi)
    err = np.abs(zi - expected)
    k = err.argmax()
    assert err.max() <= 1e-3, f"max deviation {err.max():.2e} at ({xi[k]}, {yi[k]})"
    # the ring of 19 x 23 - 17 x 21 = 80 targets outside the grid exercises the extrapolation
    outside = (xi < xd[0]) | (xi > xd[-1]) | (yi < yd[0]) | (yi > yd[-1])
    assert outside.sum() == 80
    assert err[outside].max() <= 1e-3
