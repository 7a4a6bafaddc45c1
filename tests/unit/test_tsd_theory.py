"""The exact linear references of aerotsd.tsd.theory checked in their limits, so that the TSD
comparisons against them (tests/verification/test_tsd_2d.py) rest on a verified reference.

Observed values (n = 200 panels unless stated) are quoted next to each tolerance.
"""

import numpy as np
import pytest

from aerotsd.tsd.theory import possio_kernel, possio_pitch, theodorsen_pitch


@pytest.mark.parametrize("k", [0.1, 0.3])
def test_possio_tends_to_theodorsen_at_low_mach(k):
    """M = 0.01: Possio -> Theodorsen up to O(M^2) = 1e-4 and the O(1/n) collocation error.
    Observed: cl 2.7e-5 / 1.5e-4 in magnitude, 0.005 / 0.014 deg; cm 1.1e-3 in magnitude,
    0.012 / 0.010 deg (k = 0.1 / 0.3). Bounds 3e-3 and 0.05 deg."""
    pl, pm = possio_pitch(0.01, k, n=200)
    tl, tm = theodorsen_pitch(k)
    for p, t in ((pl, tl), (pm, tm)):
        assert abs(abs(p) / abs(t) - 1.0) < 3e-3, (k, p, t)
        assert abs(np.degrees(np.angle(p / t))) < 0.05, (k, p, t)


@pytest.mark.parametrize("mach", [0.5, 0.7])
def test_possio_steady_limit_is_prandtl_glauert(mach):
    """k -> 0: cl -> 2 pi / beta, cm_{c/4} -> 0; the unsteady correction is linear in k
    (observed |cl| / (2 pi / beta) - 1 = -2.1e-4 / -3.1e-4 at k = 1e-4, ten times that at 1e-3,
    M = 0.5 / 0.7; |cm| = 2.1e-3 / 3.2e-3 at k = 1e-3)."""
    errs = []
    for k in (1e-3, 1e-4):
        cl, cm = possio_pitch(mach, k, n=100)
        errs.append(abs(cl) / (2.0 * np.pi / np.sqrt(1.0 - mach**2)) - 1.0)
        assert abs(cm) < 5.0 * k, (mach, k, cm)
    assert abs(errs[1]) < 1e-3, errs
    assert 5.0 < errs[0] / errs[1] < 20.0, errs   # linear in k: ratio 10


def test_possio_collocation_converges_first_order():
    """Self-convergence in the panel count at M = 0.678, k = 0.2 (the flutter-relevant point of
    the verification test): differences 2.0e-3 and 1.0e-3 in cl from n = 100 -> 200 -> 400,
    ratio 2.00 (first order) within [1.6, 2.5]."""
    cl = [possio_pitch(0.678, 0.2, n=n)[0] for n in (100, 200, 400)]
    d1, d2 = abs(cl[1] - cl[0]), abs(cl[2] - cl[1])
    assert 1.6 < d1 / d2 < 2.5, (cl, d1, d2)


def test_possio_kernel_is_cauchy_near_zero():
    """K(x0) x0 -> beta / (2 pi) as x0 -> 0 (the steady compressible vortex kernel): to 1e-3 at
    x0 = +-1e-4 (observed 3.9e-4; the remainder is O(x0 log x0))."""
    mach, k = 0.678, 0.2
    beta = np.sqrt(1.0 - mach**2)
    x0 = np.array([-1e-4, 1e-4])
    r = possio_kernel(mach, k, x0) * x0 / (beta / (2.0 * np.pi))
    assert np.all(np.abs(r - 1.0) < 1e-3), r


@pytest.mark.parametrize("mach, k, field", [(1.0, 0.1, "mach"), (0.0, 0.1, "mach"),
                                            (0.5, 0.0, "k"), (0.5, np.nan, "k")])
def test_possio_rejects_bad_input(mach, k, field):
    with pytest.raises(ValueError, match=field):
        possio_pitch(mach, k)
