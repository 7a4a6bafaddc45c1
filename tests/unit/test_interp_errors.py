"""Bad input gets an InterpolationInputError (a ValueError) naming the argument, not an answer."""

import numpy as np
import pytest

from aerotsd.interp import (
    Akima526Operator,
    Akima760Operator,
    InfinitePlateSpline,
    InterpolationInputError,
    akima526,
    akima760,
    infinite_plate_spline,
)

RNG = np.random.default_rng(0)
X, Y = RNG.random(12), RNG.random(12)
Z = X + Y
XD, YD = np.arange(5.0), np.arange(4.0)
ZD = np.add.outer(XD, YD)
NAN = np.nan


def _with(a, i, v):
    b = np.array(a, dtype=float)
    b[i] = v
    return b


CASES_526 = {
    "too few points": (dict(x=X[:3], y=Y[:3], z=Z[:3]), r"x/y: this method needs at least 4"),
    "collinear": (dict(x=np.arange(6.0), y=2 * np.arange(6.0) + 1, z=np.ones(6)), r"x/y: .*line"),
    "duplicate": (dict(x=_with(X, 5, X[2]), y=_with(Y, 5, Y[2])),
                  r"x/y: points must be distinct.* 2 and 5"),
    "nan x": (dict(x=_with(X, 3, NAN)), r"x: must be finite.*x\[3\]"),
    "inf y": (dict(y=_with(Y, 1, np.inf)), r"y: must be finite"),
    "nan z": (dict(z=_with(Z, 0, NAN)), r"z: must be finite"),
    "nan xi": (dict(xi=[0.5, NAN]), r"xi: must be finite"),
    "x/y lengths": (dict(y=Y[:-1]), r"x/y: must have equal lengths; x has 12, y has 11"),
    "z length": (dict(z=Z[:-2]), r"z: must have shape \(12,\), got \(10,\)"),
    "xi/yi shapes": (dict(yi=[0.5, 0.5, 0.1]), r"xi/yi: must have the same shape"),
    "2-d x": (dict(x=X.reshape(3, 4)), r"x: must be one-dimensional"),
    "ncp too small": (dict(ncp=1), r"ncp: must satisfy 2 <= ncp"),
    "ncp too large": (dict(ncp=12), r"ncp: must satisfy 2 <= ncp <= min\(25, n - 1\) = 11"),
    "ncp not int": (dict(ncp=4.0), r"ncp: must be an integer"),
    "not numbers": (dict(x=["a"] * 12), r"x: must be an array of real numbers"),
}


@pytest.mark.parametrize("case", CASES_526)
def test_akima526_bad_input(case):
    change, pattern = CASES_526[case]
    args = dict(x=X, y=Y, z=Z, xi=[0.5, 0.2], yi=[0.5, 0.1], ncp=4) | change
    with pytest.raises(InterpolationInputError, match=pattern):
        akima526(**args)


def test_akima526_operator_checks_data():
    op = Akima526Operator(X, Y, [0.5], [0.5])
    with pytest.raises(InterpolationInputError, match=r"z: must have shape \(12,\) or \(12, k\)"):
        op(Z[:5])
    with pytest.raises(InterpolationInputError, match=r"z: must be finite"):
        op(_with(Z, 4, NAN))


def test_points_equal_to_rounding_are_rejected():
    """Points one ulp apart pass the exact-duplicate check but cannot be triangulated apart."""
    x = np.array([0.0, 1.0, 0.0, 1.0, 0.5, np.nextafter(0.5, 1.0)])
    y = np.array([0.0, 0.0, 1.0, 1.0, 0.5, 0.5])
    with pytest.raises(InterpolationInputError, match=r"x/y"):
        akima526(x, y, x, [0.3], [0.3])


CASES_760 = {
    "one line": (dict(xd=[1.0], zd=ZD[:1]), r"xd: needs at least 2 values"),
    "decreasing xd": (dict(xd=XD[::-1]),
                      r"xd: must be strictly increasing; xd\[1\] = 3.0 is not greater than "
                      r"xd\[0\] = 4.0"),
    "repeated yd": (dict(yd=[0.0, 1.0, 1.0, 2.0]), r"yd: must be strictly increasing; yd\[2\]"),
    "nan yd": (dict(yd=_with(YD, 2, NAN)), r"yd: must be finite"),
    "zd shape": (dict(zd=ZD.T),
                 r"zd: must have shape \(len\(xd\), len\(yd\)\) = \(5, 4\).*got \(4, 5\)"),
    "nan zd": (dict(zd=_with(ZD, (1, 2), NAN)), r"zd: must be finite.*zd\[1, 2\] = nan"),
    "nan xi": (dict(xi=[NAN, 1.0]), r"xi: must be finite"),
    "xi/yi shapes": (dict(yi=[[1.0, 2.0]]), r"xi/yi: must have the same shape"),
}


@pytest.mark.parametrize("case", CASES_760)
def test_akima760_bad_input(case):
    change, pattern = CASES_760[case]
    args = dict(xd=XD, yd=YD, zd=ZD, xi=[0.5, 1.5], yi=[0.5, 2.5]) | change
    with pytest.raises(InterpolationInputError, match=pattern):
        akima760(**args)


def test_akima760_operator_checks_data():
    op = Akima760Operator(XD, YD, [1.0], [1.0])
    with pytest.raises(InterpolationInputError, match=r"zd: must have shape"):
        op(ZD[:, :3])


CASES_IPS = {
    "too few nodes": (dict(xs=X[:2], ys=Y[:2], ws=Z[:2]), r"xs/ys: this method needs at least 3"),
    "collinear": (dict(xs=np.arange(5.0), ys=np.zeros(5), ws=np.ones(5)), r"xs/ys: .*line"),
    "duplicate": (dict(xs=_with(X, 7, X[0]), ys=_with(Y, 7, Y[0])),
                  r"xs/ys: points must be distinct"),
    "nan ws": (dict(ws=_with(Z, 2, NAN)), r"ws: must be finite"),
    "ws length": (dict(ws=Z[:4]), r"ws: must have shape \(12,\) or \(12, k\), got \(4,\)"),
    "xt/yt": (dict(yt=[0.1]), r"xt/yt: must have the same shape"),
    "negative smoothing": (dict(smoothing=-1e-3), r"smoothing: must be finite and >= 0"),
    "nan smoothing": (dict(smoothing=NAN), r"smoothing: must be finite and >= 0"),
    "text smoothing": (dict(smoothing="lots"), r"smoothing: must be a real number"),
}


@pytest.mark.parametrize("case", CASES_IPS)
def test_plate_spline_bad_input(case):
    change, pattern = CASES_IPS[case]
    args = dict(xs=X, ys=Y, ws=Z, xt=[0.5, 0.2], yt=[0.5, 0.4]) | change
    with pytest.raises(InterpolationInputError, match=pattern):
        infinite_plate_spline(**args)


def test_errors_are_value_errors():
    assert issubclass(InterpolationInputError, ValueError)
    with pytest.raises(ValueError):
        InfinitePlateSpline(X[:2], Y[:2], [0.0], [0.0])
