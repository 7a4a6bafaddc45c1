"""ModalModel: validation with errors that name field, mode and node; derived matrices; units."""

import math

import numpy as np
import pytest

from aerotsd.structure import ModalDataError, ModalModel
from aerotsd.structure.agard445 import cupydo_modes


def make(**over):
    kw = dict(frequencies_hz=[2.0, 5.0, 9.0], generalized_masses=[1.0, 2.0, 0.5],
              mode_shapes=np.arange(3 * 4 * 6, dtype=float).reshape(3, 4, 6) / 10,
              node_ids=[10, 11, 12, 13], node_xyz=np.arange(12, dtype=float).reshape(4, 3))
    kw.update(over)
    return ModalModel(**kw)


def test_valid_model_and_derived_matrices():
    m = make(damping_ratios=[0.01, 0.02, 0.0])
    assert (m.n_modes, m.n_nodes) == (3, 4)
    w = 2 * math.pi * np.array([2.0, 5.0, 9.0])
    M, C, K = m.matrices()
    assert np.allclose(np.diag(K), w**2 * [1.0, 2.0, 0.5])          # K = omega^2 M
    assert np.allclose(np.diag(C), 2 * np.array([0.01, 0.02, 0]) * w * [1.0, 2.0, 0.5])  # C = 2 zeta omega M
    assert np.allclose(m.component("T3"), m.mode_shapes[:, :, 2])
    assert m.mode_shapes.dtype == np.float64 and not m.mode_shapes.flags.writeable


@pytest.mark.parametrize("field,value,words", [
    ("frequencies_hz", [2.0, -5.0, 9.0], ["frequencies_hz", "> 0", "mode 2"]),
    ("frequencies_hz", [2.0, 5.0, 0.0], ["frequencies_hz", "mode 3"]),
    ("frequencies_hz", [np.nan, 5.0, 9.0], ["frequencies_hz", "not finite", "mode 1"]),
    ("generalized_masses", [1.0, 2.0, 0.0], ["generalized_masses", "> 0", "mode 3"]),
    ("generalized_masses", [-1.0, 2.0, 1.0], ["generalized_masses", "mode 1"]),
    ("damping_ratios", [0.0, -0.1, 0.0], ["damping_ratios", "mode 2"]),
    ("node_ids", [10, 11, 11, 13], ["node_ids", "distinct", "11"]),
    ("node_xyz", np.zeros((3, 3)), ["node_xyz", "shape"]),
    ("generalized_masses", [1.0, 2.0], ["generalized_masses", "shape"]),
])
def test_invalid_input_names_field_and_mode(field, value, words):
    with pytest.raises(ModalDataError) as exc:
        make(**{field: value})
    msg = str(exc.value)
    for w in words:
        assert w in msg, msg
    assert isinstance(exc.value, ValueError) and exc.value.field == field


def test_nan_mode_shape_names_mode_node_and_component():
    phi = np.ones((3, 4, 6))
    phi[1, 2, 4] = np.nan
    with pytest.raises(ModalDataError, match=r"mode_shapes: .*mode 2, node id 12, component R2"):
        make(mode_shapes=phi)


def test_from_stiffness_and_structural_damping():
    m = ModalModel.from_stiffness([2.0], [2.0 * (2 * math.pi * 3.0) ** 2], mode_shapes=np.ones((1, 1, 6)),
                                  node_ids=[1], node_xyz=[[0, 0, 0]])
    assert m.frequencies_hz[0] == pytest.approx(3.0, rel=1e-14)
    assert m.with_damping(structural_g=0.04).damping_ratios[0] == pytest.approx(0.02)   # zeta = g / 2
    with pytest.raises(ModalDataError, match="generalized_stiffnesses.*mode 1"):
        ModalModel.from_stiffness([1.0], [-1.0], mode_shapes=np.ones((1, 1, 6)), node_ids=[1], node_xyz=[[0, 0, 0]])


def test_to_si_keeps_physics():
    # a point mass of 1 lbf-s^2/in moving 1 in per unit q: M_g = 1 lbf-s^2/in * in^2.
    # In SI: M_g = 175.1268 kg * (0.0254 m)^2, phi = 0.0254 m; the frequency is unchanged.
    m = ModalModel(frequencies_hz=[4.0], generalized_masses=[1.0], mode_shapes=[[[0, 0, 1.0, 0.5, 0, 0]]],
                   node_ids=[7], node_xyz=[[10.0, 0.0, 0.0]], length_unit="in", mass_unit="lbf-s2/in")
    s = m.to_si()
    assert s.generalized_masses[0] == pytest.approx(175.12683524647636 * 0.0254**2, rel=1e-12)
    assert s.mode_shapes[0, 0, 2] == pytest.approx(0.0254) and s.mode_shapes[0, 0, 3] == 0.5   # rotations stay rad
    assert s.node_xyz[0, 0] == pytest.approx(0.254) and s.frequencies_hz[0] == 4.0


def test_select_and_mass_normalisation():
    m = make()
    sub = m.select([2, 0])
    assert np.array_equal(sub.frequencies_hz, [9.0, 2.0])
    n = m.mass_normalized()
    assert np.allclose(n.generalized_masses, 1.0)
    assert np.allclose(n.mode_shapes[1], m.mode_shapes[1] / math.sqrt(2.0))
    with pytest.raises(ModalDataError, match="modes"):
        m.select([3])


def test_cupydo_modes_match_published_frequencies():
    # structure.md: M_q, K_q give 9.54, 40.35, 50.22, 97.67 Hz (quoted to 0.01 Hz, hence abs=0.006)
    m = cupydo_modes()
    assert m.n_modes == 4 and m.n_nodes == 1591
    assert np.allclose(m.frequencies_hz, [9.54, 40.35, 50.22, 97.67], atol=0.006)
    assert np.all(m.mode_shapes[:, :, 3:] == 0.0)        # translations only
    # the root (y = 0) is clamped in that model: normal deflection there ~0 relative to the tip
    root = m.node_xyz[:, 1] < 1e-9
    assert np.max(np.abs(m.component("T3")[:, root])) < 1e-3 * np.max(np.abs(m.component("T3")))
