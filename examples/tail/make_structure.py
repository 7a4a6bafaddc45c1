"""Write the tail's NASTRAN deck from structure/structure.yaml, solve it with MYSTRAN, classify and plot the modes.

    python examples/tail/make_structure.py [-o OUTDIR] [--no-solve]

Writes OUTDIR/tail_structure.bdf (+ tail_structure_parts.yaml, node ids of every part), and with
MYSTRAN OUTDIR/modes.h5 (the same as `aerotsd modes tail_structure.bdf -n 29 -o modes.h5`),
OUTDIR/modes.csv (frequency, symmetry by the horizontal tails), structure_vs_aero.png (Fig. 15) and
mode-shape figures (Figs. 16-17) on the structure (modes_*.png) and splined by parts onto the
aerodynamic surfaces (splined_*.png; alone, from an existing modes.h5: --splined-only). Every number
of the tail lives in structure/structure.yaml.
"""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path

import numpy as np

from aerotsd.structure.assembly import build_assembly, load_structure

HERE = Path(__file__).resolve().parent


def aero_points(case_path) -> dict:
    """Aerodynamic surface grid points (global, case units) of every surface, from the case's blocks."""
    from aerotsd.io.case import load_case
    from aerotsd.multiblock.block import to_global
    from aerotsd.run import block_specs, build_block, coefficients

    case, base = load_case(case_path)
    c_ref = case.reference.chord or 1.0
    out = {}
    for spec in block_specs(case):
        bm = build_block(case, spec, c_ref, base, coefficients(case))
        g = bm.grid
        for ps in bm.surfaces:
            cols = bm.columns[ps.name]
            xc = 0.5 * (g.xi_f[:-1] + g.xi_f[1:])
            xc = xc[(xc > 0) & (xc < 1)]
            yb = g.y[cols] * c_ref
            X = ps.x_le(yb)[None, :] + xc[:, None] * ps.chord(yb)[None, :]
            Y = np.broadcast_to(yb[None, :], X.shape)
            pts = np.stack([X, Y, np.zeros_like(X)], axis=-1).reshape(-1, 3)
            out[ps.name] = bm.origin * c_ref + to_global(bm.orientation, pts)
    return out


def splined_figures(model, sym, structure_path, out: Path) -> list[Path]:
    """Figs. 16-17 on the aerodynamic surfaces: the first six antisymmetric and symmetric modes
    splined by parts onto the case's blocks (aerotsd.aeroelastic.parts)."""
    from aerotsd.aeroelastic.parts import parts_from_structure, spline_modes_by_parts
    from aerotsd.io.case import load_case
    from aerotsd.plotting.structure import plot_splined_modes
    from aerotsd.run import prepare

    spec, base = load_structure(structure_path)
    case, cbase = load_case(base / spec.case)
    res = prepare(case, cbase)
    bm = spline_modes_by_parts(model, res.blocks, parts_from_structure(structure_path), c_ref=res.c_ref,
                               length_scale=spec.length_scale)
    paths = []
    for kind in ("antisymmetric", "symmetric"):
        modes = [k for k, s in enumerate(sym) if s.kind == kind][:6]
        paths.append(plot_splined_modes(res.blocks, bm, model.frequencies_hz, modes, out / f"splined_{kind}.png",
                                        length=spec.length_scale * res.c_ref, labels=[sym[k].kind for k in modes],
                                        title=f"{kind} modes splined by parts onto the aerodynamic surfaces"))
    return paths


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("-s", "--structure", default=str(HERE / "structure" / "structure.yaml"))
    ap.add_argument("-o", "--outdir", default=str(HERE / "structure"))
    ap.add_argument("--no-solve", action="store_true")
    ap.add_argument("--splined-only", action="store_true", help="only the splined-mode figures, from OUTDIR/modes.h5")
    args = ap.parse_args(argv)
    out = Path(args.outdir)
    out.mkdir(parents=True, exist_ok=True)
    if args.splined_only:
        from aerotsd.structure import read_modal_hdf5
        from aerotsd.structure.symmetry import classify_symmetry

        spec, base = load_structure(args.structure)
        asm = build_assembly(spec, base)
        model = read_modal_hdf5(out / "modes.h5")
        sym = classify_symmetry(model, asm.part_nodes["ht_left"], asm.part_nodes["ht_right"])
        for p in splined_figures(model, sym, Path(args.structure), out):
            print(f"wrote {p}")
        return 0
    spec, base = load_structure(args.structure)
    asm = build_assembly(spec, base)
    deck = asm.write_bdf(out / "tail_structure.bdf", title="TAIL: HORIZONTAL AND VERTICAL TAILS, FUSELAGE PLATES")
    summary_parts = {k: round(v, 3) for k, v in asm.part_masses().items()}
    asm.write_parts(out / "tail_structure_parts.yaml")
    M, cg = asm.mass_properties()
    Mc, cgc = asm.consistent_mass_properties()
    summary = {"deck": deck.name, "nodes": len(asm.nodes), "cquad4": len(asm.quads), "cbar": len(asm.bars),
               "mass_kg": M, "cg_m": cg.tolist(), "cg_consistent_m": cgc.tolist(), "part_masses_kg": summary_parts,
               "joints": [{"name": j["name"], "inertia_kg_m2": j["inertia"], "stiffness_N_m_per_rad": j["k"],
                           "frequency_hz": j["frequency_hz"]} for j in asm.joints]}
    if not args.no_solve:
        from dataclasses import replace

        from aerotsd.structure import read_f06_modes, write_modal_hdf5
        from aerotsd.structure.assembly import parse_weight_summary
        from aerotsd.structure.mystran import run_mystran
        from aerotsd.structure.symmetry import classify_symmetry

        run = run_mystran(deck, out / "mystran")
        m_gpwg, cg_gpwg = parse_weight_summary(run.f06)           # MYSTRAN's GRID POINT WEIGHT GENERATOR
        summary["mystran_mass_kg"], summary["mystran_cg_m"] = m_gpwg, cg_gpwg.tolist()
        model = read_f06_modes(run.f06, bdf_path=run.deck).select(range(spec.n_modes))   # as `aerotsd modes`
        model = replace(model, source=f"MYSTRAN SOL 103 of {deck.name}")
        write_modal_hdf5(model, out / "modes.h5", mode="w")
        sym = classify_symmetry(model, asm.part_nodes["ht_left"], asm.part_nodes["ht_right"])
        shares = asm.energy_shares(model)
        rows = ["mode,frequency_hz,symmetry,index,kinetic_energy_shares"]
        for k, (f, s) in enumerate(zip(model.frequencies_hz, sym)):
            top = sorted(shares[k].items(), key=lambda kv: -kv[1])[:3]
            rows.append(f"{k + 1},{f:.4f},{s.kind},{s.index:+.4f}," + " ".join(f"{p}:{v:.2f}" for p, v in top))
        (out / "modes.csv").write_text("\n".join(rows) + "\n")
        summary["frequencies_hz"] = [round(float(f), 3) for f in model.frequencies_hz]
        summary["symmetry"] = [s.kind for s in sym]
        from aerotsd.plotting.structure import plot_mode_shapes, plot_structure_vs_aero

        struct = {p: np.array([asm.nodes[n] for n in ids]) for p, ids in asm.part_nodes.items()}
        aero = {k: v * spec.length_scale for k, v in aero_points(base / spec.case).items()}
        plot_structure_vs_aero(struct, aero, out / "structure_vs_aero.png")
        for kind in ("antisymmetric", "symmetric"):
            modes = [k for k, s in enumerate(sym) if s.kind == kind][:6]
            plot_mode_shapes(model, asm, modes, out / f"modes_{kind}.png",
                             title=f"{kind} modes (by the horizontal tails)", labels=[sym[k].kind for k in modes])
        splined_figures(model, sym, Path(args.structure), out)
    (out / "summary.json").write_text(json.dumps(summary, indent=1))
    print(json.dumps(summary, indent=1))
    return 0


if __name__ == "__main__":
    sys.exit(main())
