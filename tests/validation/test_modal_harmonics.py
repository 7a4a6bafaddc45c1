"""Generalised aerodynamic forces of a prescribed modal motion against the doublet lattice.

``aerotsd.aeroelastic.coupling.forced_modal_harmonics`` marches the TSD flow with one mode moving,
q = a sin(omega t), and returns column s of A(k) in Q = q_inf A(k) q from the first harmonics of
the generalised forces; ``aerotsd.linear.dlm.aero_matrix`` gives the same matrix from the doublet
lattice. The AGARD 445.6 wing (the first two of the four modes: bending, torsion) at M = 0.5,
k = 0.2 on b_s, on a coarse TSD grid (16 x 8 wing cells) and the flutter case's default lattice.

Measured (32 steps per cycle, 2 cycles; 64 and 3 change the ratios by under 1 %): |A_TSD| /
|A_DLM| = 1.004 (bending force of bending), 0.970 (bending force of torsion), 1.033 (torsion
force of bending), 1.079 (torsion of torsion), phases within 1.1 deg. Bounds: 10 % in magnitude
and 3 deg in phase, for what separates the two models here: the TSD's coarse grid and the
section's thickness (4 %), which the lattice has not. A wrong mode shape, harmonic, sign or unit
would miss them by far more.
"""

from pathlib import Path

import numpy as np
import pytest
import yaml

from aerotsd.aeroelastic.coupling import forced_modal_harmonics
from aerotsd.flutter.boundary import load_structure
from aerotsd.flutter.linear import build_lattice
from aerotsd.flutter.search import FlutterProblem
from aerotsd.io.flutter_case import load_flutter_case
from aerotsd.linear.dlm import aero_matrix

ROOT = Path(__file__).resolve().parents[2]
MACH, K = 0.5, 0.2


@pytest.fixture(scope="module")
def matrices(tmp_path_factory):
    d = yaml.safe_load((ROOT / "examples" / "agard445" / "flutter.yaml").read_text())
    d["grid"].update(n_chord=16, n_span=8, dz0=0.04)
    d["structure"]["modes"] = [1, 2]
    d["structure"]["frequencies_hz"] = d["structure"]["frequencies_hz"][:2]
    path = tmp_path_factory.mktemp("agard") / "flutter.yaml"
    path.write_text(yaml.safe_dump(d))
    case, base = load_flutter_case(path)
    model = load_structure(case.structure, base)
    b = case.reference_semichord()
    prob = FlutterProblem.from_case(case.steady_case(MACH), model, base_dir=base, density=1.0, x0=case.structure.x0)
    m = prob.model
    A_tsd = np.zeros((2, 2), complex)
    for s in range(2):
        peak = float(np.max(np.abs(m.component("T3")[s])))
        prob.restore()
        h = forced_modal_harmonics(prob.solver, prob.bc, prob.modes, mode=s, k=K, b_ref=b, velocity=200.0,
                                   density=1.0, c_ref=prob.c_ref, amplitude=1e-3 * prob.c_ref / peak,
                                   steps_per_cycle=32, cycles=2)
        A_tsd[:, s] = h.A
        assert h.inner.max() <= 8 and np.all(np.isfinite(h.A))
    lattice, boxes, _ = build_lattice(case, base, model)
    return A_tsd, aero_matrix(lattice, boxes, MACH, K, b)


def test_tsd_generalised_forces_match_the_doublet_lattice(matrices):
    A_tsd, A_dlm = matrices
    ratio = np.abs(A_tsd) / np.abs(A_dlm)
    phase = np.degrees(np.angle(A_tsd / A_dlm))
    print("magnitude ratio\n", np.round(ratio, 3), "\nphase difference (deg)\n", np.round(phase, 2))
    assert np.all(np.abs(ratio - 1.0) < 0.10)
    assert np.all(np.abs(phase) < 3.0)
