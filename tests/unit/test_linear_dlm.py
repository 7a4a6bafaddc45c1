"""Doublet-lattice method (aerotsd.linear): compiled kernel against its NumPy twin, the kernel
against Possio's 2-D kernel, steady lift against vortex-lattice values, the 2-D limit against
Possio, and the k method on a structure without air.

Observed values are quoted next to each tolerance.
"""

import numpy as np
import pytest
from scipy.integrate import quad

from aerotsd.geometry.planform import Planform, agard445_planform
from aerotsd.linear import BoxLattice, k_method, modal_boxes
from aerotsd.linear import reference as R
from aerotsd.linear.dlm import aero_matrix
from aerotsd.structure import ModalModel
from aerotsd.tsd.theory import possio_kernel, possio_pitch

GL = np.polynomial.legendre.leggauss(160)


def _rect(semispan, chord=1.0):
    return Planform(y=np.array([0.0, semispan]), x_le=np.array([0.0, 0.0]), chord=np.array([chord, chord]))


@pytest.mark.parametrize("n_gl", [0, 64])
@pytest.mark.parametrize("om", [0.0, 0.8, 6.0])
def test_compiled_aic_matches_numpy_twin(om, n_gl):
    """AGARD 445.6 planform, 5 x 4 boxes, M = 0.678, I1 by the exponential fit (n_gl = 0: the kept
    geometry path of the k method) and by quadrature: agree to 1e-12 relative (observed 1.9e-15)."""
    lat = BoxLattice.from_planform(agard445_planform(), 5, 4, n_gl=n_gl)
    D = lat.aic(0.678, om)
    gl = np.polynomial.legendre.leggauss(n_gl) if n_gl else (None, None)
    Dr = R.aic(lat.P, lat.A, lat.B, lat.dx, 0.678, om, *gl)
    assert np.max(np.abs(D - Dr)) < 1e-12 * np.max(np.abs(Dr))


def test_kept_geometry_matches_the_direct_kernel(monkeypatch):
    """The fit path of the k method (steady part and frequency-independent kernel geometry kept per
    Mach number, `kernels.fit_geometry` / `aic_fit`) gives the influence matrix of the direct kernel
    (`kernels.aic`, everything per call) to round-off: 1e-13 of the largest entry (observed 7e-16
    on 20 x 14 boxes), at two Mach numbers in turn (the kept geometry is replaced) and after the
    box arrays are moved in place (it is recomputed). The direct kernel, used where the geometry
    would exceed GEOMETRY_CACHE_BYTES, is tested against the NumPy twin here too."""
    from aerotsd.linear import dlm, kernels as K

    lat = BoxLattice.from_planform(agard445_planform(), 10, 7)

    def direct(mach, om):
        D = np.empty((lat.n, lat.n), dtype=complex)
        z = np.zeros(0)
        K.aic(lat.P, lat.A, lat.B, lat.dx, mach, om, z, z, K.LASCHKA_A, K.LASCHKA_C, D)
        return D

    for mach, om in [(0.678, 0.0), (0.678, 0.2), (0.678, 6.0), (0.9, 1.1), (0.678, 1.1)]:
        Dd = direct(mach, om)
        assert np.max(np.abs(lat.aic(mach, om) - Dd)) < 1e-13 * np.max(np.abs(Dd)), (mach, om)
        assert lat._geometry[0][0] == mach
    lat.P[:, 0] += 0.05
    Dd = direct(0.678, 1.1)
    assert np.max(np.abs(lat.aic(0.678, 1.1) - Dd)) < 1e-13 * np.max(np.abs(Dd))
    monkeypatch.setattr(dlm, "GEOMETRY_CACHE_BYTES", 0)
    small = BoxLattice.from_planform(agard445_planform(), 5, 4)
    D = small.aic(0.678, 0.8)
    assert small._geometry is None
    Dr = R.aic(small.P, small.A, small.B, small.dx, 0.678, 0.8)
    assert np.max(np.abs(D - Dr)) < 1e-12 * np.max(np.abs(Dr))


@pytest.mark.parametrize("om", [0.3 / 0.27935, 4.0])
def test_exponential_fit_kernel_matches_quadrature(om):
    """The fast I1 (Laschka's 11-term fit) against 200-point quadrature: the AGARD 10 x 7 box
    influence matrix at M = 0.678 to 1e-3 of its largest entry (the fit's own accuracy; observed
    3.5e-4 on 20 x 14 boxes at k = 0.3 on b_s), and I1 (of magnitude up to 2) pointwise within 5e-3
    absolute on |u1| <= 20, k1 <= 5 (observed 4.1e-3 at k1 = 5, where the fit's error of
    1 - u / sqrt(1 + u^2) is multiplied by k1)."""
    lat = BoxLattice.from_planform(agard445_planform(), 10, 7)
    ref = BoxLattice.from_planform(agard445_planform(), 10, 7, n_gl=200)
    D, Dq = lat.aic(0.678, om), ref.aic(0.678, om)
    assert np.max(np.abs(D - Dq)) < 1e-3 * np.max(np.abs(Dq))
    u, k = np.meshgrid(np.linspace(-20, 20, 81), np.linspace(0.0, 5.0, 11))
    th = np.arctan(u)[..., None]
    x, w = np.polynomial.legendre.leggauss(400)
    t = 0.5 * (0.5 * np.pi - th) * x + 0.5 * (0.5 * np.pi + th)
    i1 = 0.5 * (0.5 * np.pi - th[..., 0]) * np.sum(w * np.cos(t) * np.exp(-1j * k[..., None] * np.tan(t)), axis=-1)
    assert np.max(np.abs(R.i1_series(u, k) - i1)) < 5e-3


def test_kernel_steady_limit():
    """K1(omega -> 0) = -(1 + x0 / R) (observed 1e-9 at omega/U = 1e-9)."""
    x0 = np.array([0.05, 0.5, -0.3, 2.0, 0.01])
    y0 = np.array([0.02, 0.3, 0.1, 1.0, 1e-3])
    assert np.allclose(R.landahl_k1(x0, y0, 0.678, 1e-9, *GL), R.steady_k1(x0, y0, 0.678), atol=1e-7)


@pytest.mark.filterwarnings("ignore::scipy.integrate.IntegrationWarning")  # slow decay; the value is asserted
@pytest.mark.parametrize("x0", [0.3, 1.0, -0.5])
def test_kernel_integrates_to_possio_over_the_span(x0):
    """A line of doublets across an infinite span is a 2-D doublet: (1/8 pi) FP int K1 / y^2 dy
    equals Possio's kernel / 2 (semichord units, M = 0.678, k = 0.2; dCp = -2 dpsi). Observed
    agreement 3e-5 relative, the truncation of the span integral at |y| = 400 (bound 1e-3)."""
    mach, k = 0.678, 0.2
    gl = np.polynomial.legendre.leggauss(400)
    f = lambda y: R.landahl_k1(np.array([x0]), np.array([y]), mach, k, *gl)[0]  # noqa: E731
    f0 = -2.0 * np.exp(-1j * k * x0) if x0 > 0 else 0.0
    Lmax = 400.0
    g = lambda y: (f(y) - f0) / y**2  # noqa: E731
    re = quad(lambda y: g(y).real, 1e-9, Lmax, limit=400)[0]
    im = quad(lambda y: g(y).imag, 1e-9, Lmax, limit=400)[0]
    F = (2.0 * (re + 1j * im) - 2.0 * f0 / Lmax) / (8.0 * np.pi)
    ref = possio_kernel(mach, k, [x0])[0] / 2.0
    assert abs(F - ref) < 1e-3 * abs(ref), (F, ref)


@pytest.mark.parametrize("planform, reference", [(_rect(3.0), 4.63), (agard445_planform(), 3.08)])
def test_steady_lift_slope_matches_vortex_lattice(planform, reference):
    """M = 0.5, 24 x 10 boxes: the vortex-lattice references of the TSD 3-D test (4.63 for the
    rectangular wing of aspect ratio 6, 3.08 for AGARD 445.6). Bound 3 %; observed +1.4 % (rectangle)."""
    lat = BoxLattice.from_planform(planform, 24, 10)
    dcp = lat.pressures(0.5, 0.0, -np.ones((lat.n, 1)))[:, 0]
    cla = float(np.real(np.sum(dcp * lat.area) / np.sum(lat.area)))
    assert cla == pytest.approx(reference, rel=0.03)


@pytest.mark.parametrize("k", [0.1, 0.2])
def test_high_aspect_ratio_root_section_tends_to_possio(k):
    """Rectangular wing of semispan 10 chords, pitch about c/4 at M = 0.678: the root section's cl
    against Possio (2-D). Bound 3 % and 1.5 deg (aspect ratio 20 and 10 chordwise boxes);
    observed +2.4 % / +0.4 %, 0.9 / 0.1 deg (k = 0.1 / 0.2 on the semichord)."""
    lat = BoxLattice.from_planform(_rect(10.0), 30, 10)
    om = 2.0 * k
    w = -1.0 - 1j * om * (lat.P[:, 0] - 0.25)
    dcp = lat.pressures(0.678, om, w[:, None])[:, 0]
    root = lat.P[:, 1] == lat.P[:, 1].min()
    cl = np.sum(dcp[root] * lat.dx[root])
    ref = possio_pitch(0.678, k)[0]
    assert abs(abs(cl) / abs(ref) - 1.0) < 0.03, (cl, ref)
    assert abs(np.degrees(np.angle(cl / ref))) < 1.5, (cl, ref)


def _two_mode_model():
    """Plunge and pitch of a rigid rectangular panel (semispan 2, chord 1), nodes on a 5 x 5 grid."""
    x, y = np.meshgrid(np.linspace(0.0, 1.0, 5), np.linspace(0.0, 2.0, 5))
    xyz = np.column_stack([x.ravel(), y.ravel(), np.zeros(x.size)])
    shapes = np.zeros((2, x.size, 6))
    shapes[0, :, 2] = 0.1
    shapes[1, :, 2] = -(x.ravel() - 0.4) * 0.1
    return ModalModel(frequencies_hz=np.array([5.0, 12.0]), generalized_masses=np.array([2.0, 0.5]),
                      mode_shapes=shapes, node_ids=np.arange(1, x.size + 1), node_xyz=xyz)


def test_k_method_without_air_gives_in_vacuo_modes():
    """Density 0: every branch sits at its natural frequency with g = 0 (to 1e-12), no flutter."""
    model = _two_mode_model()
    lat = BoxLattice.from_planform(_rect(2.0), 4, 4)
    res = k_method(lat, modal_boxes(model, lat), model, 0.5, 0.0, 0.5, k_values=[0.5, 0.2, 0.1])
    assert np.isnan(res.speed)
    assert np.allclose(res.table["frequency_hz"], [5.0, 12.0], rtol=1e-12)
    assert np.allclose(res.table["g"], 0.0, atol=1e-12)


def test_plunge_generalised_force_is_lift():
    """Rigid plunge h = 0.1 m per unit q: A[0, 0] (k -> 0 steady part of h_x = 0) is 0.1 times the
    integrated pressure of the same solve, i.e. the lift per unit q_inf (to round-off)."""
    model = _two_mode_model()
    lat = BoxLattice.from_planform(_rect(2.0), 4, 4)
    boxes = modal_boxes(model, lat)
    assert np.allclose(boxes.h[:, 0], 0.1, atol=1e-9) and np.allclose(boxes.dhdx[:, 0], 0.0, atol=1e-6)
    A = aero_matrix(lat, boxes, 0.5, 0.3, 0.5)
    dcp = lat.pressures(0.5, 0.6, boxes.dhdx + 1j * 0.6 * boxes.h)
    assert A[0, 0] == pytest.approx(0.1 * np.sum(dcp[:, 0] * lat.area), rel=1e-9)


@pytest.mark.parametrize("kw, field", [(dict(n_span=0), "n_span"), (dict(n_chord=2.5), "n_chord")])
def test_lattice_rejects_bad_sizes(kw, field):
    with pytest.raises(ValueError, match=field):
        BoxLattice.from_planform(agard445_planform(), **kw)


def test_aic_rejects_supersonic_mach():
    lat = BoxLattice.from_planform(agard445_planform(), 2, 2)
    with pytest.raises(ValueError, match="mach"):
        lat.aic(1.07, 0.5)


def test_modes_outside_the_planform_are_an_error():
    """Nodes in millimetres on a lattice in metres: the spline would extrapolate, so the same
    ModalDataError as the TSD coupling names node_xyz."""
    from dataclasses import replace

    from aerotsd.structure.errors import ModalDataError

    model = _two_mode_model()
    model = replace(model, node_xyz=model.node_xyz * 1000.0)
    lat = BoxLattice.from_planform(_rect(2.0), 4, 4)
    with pytest.raises(ModalDataError, match="node_xyz"):
        modal_boxes(model, lat)
