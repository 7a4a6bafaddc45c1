"""The generalised aerodynamic forces of the tail, mode by mode: the TSD against the doublet lattice.

    python examples/tail/gaf_check.py [--model ht_only] [--mach 0.5] [--k 0.6] [--modes 1 2 3 4 5 6]
                                      [--flat] [--velocity 200] [-o out/tail_gaf.json]

For each listed mode the TSD flow (the model's case and grid of ``flutter.yaml``) is marched with
that mode prescribed, q(t) = a sin(omega t), k = omega b_ref / U (b_ref half the root chord), 64
steps per cycle, 3 cycles, 8 internal iterations, the other modes held at zero
(``aerotsd.aeroelastic.coupling.forced_modal_harmonics``); the first harmonics of all the listed
modes' generalised forces over the last cycle give column s of A(k), Q = q_inf A(k) q. The
doublet lattice (``flutter.dlm`` boxes, the same modes splined by the same parts) gives
``aero_matrix`` at the same k and Mach number. Printed: every entry A[r, s] of both, the ratio
of their magnitudes and the phase difference; JSON with both matrices. ``--flat``: flat-plate
sections on every surface (the lattice has no thickness). The amplitude a gives the moving mode's
largest translation 1e-3 root chords.
"""

from __future__ import annotations

import argparse
import json
import time
from pathlib import Path

import numpy as np

HERE = Path(__file__).resolve().parent


def _flat(case):
    d = case.model_dump(exclude_none=True)
    for b in d.get("blocks") or []:
        for s in b.get("surfaces") or []:
            s["section"] = "flat plate"
            s.pop("tip_section", None)
    return type(case).model_validate(d)


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--model", default="ht_only")
    ap.add_argument("--mach", type=float, default=0.5)
    ap.add_argument("--k", type=float, default=0.6)
    ap.add_argument("--modes", type=int, nargs="+", default=[1, 2, 3, 4, 5, 6])
    ap.add_argument("--velocity", type=float, default=200.0)
    ap.add_argument("--density", type=float, default=1.225)
    ap.add_argument("--flat", action="store_true")
    ap.add_argument("-o", "--output", type=Path, default=Path("out/tail_gaf.json"))
    a = ap.parse_args(argv)

    from aerotsd.aeroelastic.coupling import forced_modal_harmonics
    from aerotsd.aeroelastic.parts import parts_from_structure
    from aerotsd.flutter.boundary import load_structure
    from aerotsd.flutter.linear import build_lattice
    from aerotsd.flutter.search import FlutterProblem
    from aerotsd.io.flutter_case import load_flutter_case
    from aerotsd.linear.dlm import aero_matrix

    fcase, base = load_flutter_case(HERE / "flutter.yaml")
    case = dict(fcase.model_cases())[a.model]
    model = load_structure(case.structure, base)
    modes = [m - 1 for m in a.modes]
    b_ref = case.reference_semichord()

    steady = case.steady_case(a.mach)
    if a.flat:
        steady = _flat(steady)
    parts = parts_from_structure(base / case.structure.parts)
    aero_base = (base / case.case).parent
    t0 = time.time()
    prob = FlutterProblem.from_case(steady, model, base_dir=aero_base, density=a.density, parts=parts,
                                    length_scale=case.length_scale(), exclude=tuple(case.structure.exclude))
    print(f"{a.model}, M = {a.mach}, k = {a.k}{' (flat plates)' if a.flat else ''}: steady {time.time() - t0:.0f} s")
    m_si = prob.model
    A_tsd = np.zeros((len(modes), len(modes)), complex)
    for c, s in enumerate(modes):
        peak = float(np.max(np.linalg.norm(m_si.mode_shapes[s, :, :3], axis=1)))
        prob.restore()
        t1 = time.time()
        h = forced_modal_harmonics(prob.solver, prob.bc, prob.modes, mode=s, k=a.k, b_ref=b_ref, velocity=a.velocity,
                                   density=a.density, c_ref=prob.c_ref, amplitude=1e-3 * prob.c_ref / peak)
        A_tsd[:, c] = h.A[modes]
        print(f"  mode {s + 1} ({m_si.frequencies_hz[s]:.2f} Hz): {time.time() - t1:.0f} s, "
              f"internal iterations {h.inner.mean():.1f} on average", flush=True)

    lattice, boxes, desc = build_lattice(case, base, model)
    A_dlm = aero_matrix(lattice, boxes, a.mach, a.k, b_ref)[np.ix_(modes, modes)]
    print(f"doublet lattice: {desc}")
    print("\n  r  s   |A| TSD     |A| DLM     ratio   phase TSD - DLM (deg)")
    for r in range(len(modes)):
        for c in range(len(modes)):
            t, d = A_tsd[r, c], A_dlm[r, c]
            print(f" {modes[r] + 1:2d} {modes[c] + 1:2d}  {abs(t):10.4e}  {abs(d):10.4e}  {abs(t) / abs(d):6.3f}  "
                  f"{np.degrees(np.angle(t / d)):+7.1f}")
    a.output.parent.mkdir(parents=True, exist_ok=True)
    a.output.write_text(json.dumps(dict(model=a.model, mach=a.mach, k=a.k, flat=a.flat, modes=a.modes,
                                        tsd=[[[z.real, z.imag] for z in row] for row in A_tsd],
                                        dlm=[[[z.real, z.imag] for z in row] for row in A_dlm]), indent=1))
    print(f"wrote {a.output}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
