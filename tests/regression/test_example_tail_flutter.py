"""The tail's flutter case (examples/tail/flutter.yaml: the combined and the horizontal-tail-only
models) on a coarse grid: the case file wires each configuration (the two-block or the one-block
case file, modes splined by the parts of structure/structure.yaml) into the flutter search, which
starts and computes a response of each.

The modes are two rigid motions on the structure's nodes (the MYSTRAN modes need MYSTRAN; the
wiring does not): the left horizontal tail on its pivot (10 Hz) and the rudder on its hinge
(14 Hz), written to a modal HDF5 file the case reads. Asserted: the case files validate and name
their inputs; one response of each model runs its steps with the structure moving; the combined
model's rudder mode feels the fin's air loads (a generalised force), the horizontal-tail-only
model's none at all (exactly zero: the fin is not an aerodynamic surface there, seed), while its
left tail keeps its generalised-force weights; the mass, damping and stiffness of both models are
the same; a second response of the combined model from the restored state of both blocks repeats the
first bit for bit (the search and --resume rely on it).
"""

import sys
from pathlib import Path

import h5py
import numpy as np
import pytest
import yaml

ROOT = Path(__file__).resolve().parents[2]
TAIL = ROOT / "examples" / "tail"
sys.path.insert(0, str(ROOT / "tests" / "unit"))


def _coarse_cases(tmp_path, model_file):
    for name in ("steady_M090.yaml", "steady_ht_only_M090.yaml"):
        d = yaml.safe_load((TAIL / name).read_text())
        for b in d["blocks"]:
            b["grid"].update(n_chord=8, stretch_x=1.5, stretch_y=1.5, stretch_z=1.5)
            for s in b["surfaces"]:
                s["n_span"] = max(2, s["n_span"] // 2)
        d["run"]["steady"].update(max_iter=40)
        (tmp_path / name).write_text(yaml.safe_dump(d))
    d = yaml.safe_load((TAIL / "flutter.yaml").read_text())
    d["structure"].update(source=str(model_file), parts=str(TAIL / "structure" / "structure.yaml"))
    d["flutter"].update(steps_per_period=8, periods=1.0, max_inner=2, excite_mode=2)
    # one model per configuration, all modes of the rigid-mode file (the case's families are the
    # MYSTRAN modes')
    firsts = {}
    for m in d["models"]:
        firsts.setdefault(m["configuration"], {k: v for k, v in m.items() if k not in ("modes", "excite_mode",
                                                                                       "configuration")})
    d["models"] = [dict(m, name=conf) for conf, m in firsts.items()]
    (tmp_path / "flutter.yaml").write_text(yaml.safe_dump(d))
    return tmp_path / "flutter.yaml"


def _rigid_tail_modes(path):
    """Write the two rigid modes (left tail on its pivot, 10 Hz; rudder on its hinge, 14 Hz) on the
    structure's nodes to ``path``; returns the structure description."""
    from test_aeroelastic_parts import _hinge_axis, _pivot, rigid_modes

    from aerotsd.run import prepare
    from aerotsd.structure import write_modal_hdf5
    from aerotsd.structure.assembly import build_assembly, load_structure as load_assembly

    spec, base = load_assembly(TAIL / "structure" / "structure.yaml")
    asm = build_assembly(spec, base)
    # the rudder's hinge from the case geometry (any block grid will do)
    res0 = prepare(yaml_case(TAIL / "steady_M090.yaml"))
    vb = res0.blocks[1]
    e, p0, _ = _hinge_axis(vb, vb.surface("fin"), res0.c_ref)
    write_modal_hdf5(rigid_modes(asm, [("ht_left", np.array([0.0, 1.0, 0.0]), _pivot(asm, "ht_left_pivot")),
                                       ("rudder", e, p0 * spec.length_scale * res0.c_ref)], freqs=[10.0, 14.0]),
                     path, mode="w")
    return spec


def test_tail_flutter_cases_run_a_response_of_each_model(tmp_path):
    from aerotsd.flutter.boundary import load_structure, response_settings
    from aerotsd.flutter.search import FlutterProblem, response_damping
    from aerotsd.aeroelastic.parts import parts_from_structure
    from aerotsd.io.flutter_case import load_flutter_case

    spec = _rigid_tail_modes(tmp_path / "modes.h5")
    top, folder = load_flutter_case(_coarse_cases(tmp_path, tmp_path / "modes.h5"))
    assert [n for n, _ in top.model_cases()] == ["combined", "ht_only"]
    Q, models = {}, {}
    for name, case in top.model_cases():
        assert case.length_scale() == spec.length_scale and case.root_chord_m() == pytest.approx(1.6)
        model = load_structure(case.structure, folder)
        pt = case.resolved_points([0.9])[0]
        prob = FlutterProblem.from_case(case.steady_case(0.9), model, base_dir=folder, density=pt.density,
                                        settings=response_settings(case.flutter, 0.9),
                                        parts=parts_from_structure(folder / case.structure.parts),
                                        length_scale=case.length_scale(), exclude=tuple(case.structure.exclude))
        smp = response_damping(prob, pt.velocity_guess)
        a = smp.history.arrays()
        assert len(a["q"]) == smp.n_steps > 10 and np.abs(a["q"][:, 1]).max() > 0.0
        Q[name], models[name] = a["Q"], model
        if name == "combined":      # every block's flow state is restored: the same response again, bit for bit
            again = prob.response(pt.velocity_guess).arrays()
            assert np.array_equal(again["q"], a["q"]) and np.array_equal(again["Q"], a["Q"])
        assert np.abs(prob.modes.block("horizontal").gaf[0]).max() > 0.0    # the left tail is in the air
    assert np.abs(Q["combined"][:, 1]).max() > 0.0          # the rudder feels the fin's air
    assert np.all(Q["ht_only"][:, 1] == 0.0)                # no fin, no air on the rudder
    m1, m2 = models.values()
    assert np.array_equal(m1.generalized_stiffnesses, m2.generalized_stiffnesses)
    assert np.array_equal(m1.generalized_masses, m2.generalized_masses)
    assert np.array_equal(m1.damping_ratios, m2.damping_ratios)


def yaml_case(path):
    from aerotsd.io.case import Case

    d = yaml.safe_load(Path(path).read_text())
    for b in d["blocks"]:
        b["grid"].update(n_chord=8, stretch_x=1.5, stretch_y=1.5, stretch_z=1.5)
    return Case.model_validate(d)


def test_tail_flutter_command_writes_both_models(tmp_path):
    """`aerotsd flutter flutter.yaml -o OUT --mach 0.9` on the coarse copy: two responses per model
    (one bracket step), then the outputs of each model in its folder (the search stops without a
    zero crossing on these rigid modes: exit status 3, the points written as failed). With
    `--workers 2` the two models' points run side by side, one task per model and Mach number in
    spawned processes, and give the same responses to round-off: bit for bit when the numba cache
    is warm, within 1e-15 of the peak when the parent compiled the kernels in this run and the
    workers loaded them (measured; the bound is 1e-12)."""
    from test_aeroelastic_parts import _pivot, rigid_modes

    from aerotsd.cli import main
    from aerotsd.flutter.boundary import read_boundary_csv
    from aerotsd.structure import write_modal_hdf5
    from aerotsd.structure.assembly import build_assembly, load_structure as load_assembly

    spec, base = load_assembly(TAIL / "structure" / "structure.yaml")
    asm = build_assembly(spec, base)
    write_modal_hdf5(rigid_modes(asm, [("ht_left", np.array([0.0, 1.0, 0.0]), _pivot(asm, "ht_left_pivot"))]),
                     tmp_path / "modes.h5", mode="w")
    path = _coarse_cases(tmp_path, tmp_path / "modes.h5")
    d = yaml.safe_load(path.read_text())
    d["flutter"].update(excite_mode=1, max_bracket=1, max_samples=2)
    path.write_text(yaml.safe_dump(d))
    rc = main(["flutter", str(path), "-o", str(tmp_path / "out"), "--mach", "0.9", "-q"])
    assert rc in (0, 3)
    for m in ("combined", "ht_only"):
        rows = read_boundary_csv(tmp_path / "out" / m / "flutter_boundary.csv")
        assert len(rows) == 1 and rows[0]["mach"] == pytest.approx(0.9)
        assert (tmp_path / "out" / m / "flutter.h5").is_file()
    # the models compared: one row per model and Mach number, the KEAS plot
    import csv

    rows = list(csv.DictReader((tmp_path / "out" / "comparison.csv").open()))
    assert [r["model"] for r in rows] == ["combined", "ht_only"] and (tmp_path / "out" / "comparison.png").is_file()
    rc2 = main(["flutter", str(path), "-o", str(tmp_path / "out2"), "--mach", "0.9", "-q", "--workers", "2"])
    assert rc2 == rc
    for m in ("combined", "ht_only"):
        a = read_boundary_csv(tmp_path / "out" / m / "flutter_boundary.csv")[0]
        b = read_boundary_csv(tmp_path / "out2" / m / "flutter_boundary.csv")[0]
        assert a["status"] == b["status"] and a["n_samples"] == b["n_samples"]
        assert (tmp_path / "out2" / m / "checkpoints" / "M0.900.h5").is_file()
        with h5py.File(tmp_path / "out" / m / "flutter.h5") as f1, h5py.File(tmp_path / "out2" / m / "flutter.h5") as f2:
            for k in f1["M0.900"]:
                x1, x2 = f1["M0.900"][k]["q"][()], f2["M0.900"][k]["q"][()]
                assert np.abs(x2 - x1).max() <= 1e-12 * np.abs(x1).max(), (m, k)


def test_tail_flutter_case_errors_name_the_field(tmp_path):
    from aerotsd.io.case import CaseError
    from aerotsd.io.flutter_case import load_flutter_case

    d = yaml.safe_load((TAIL / "flutter.yaml").read_text())
    d["structure"]["source"] = str(tmp_path / "modes.h5")
    (tmp_path / "modes.h5").write_bytes(b"")
    d["structure"]["parts"] = str(TAIL / "structure" / "structure.yaml")
    i = next(k for k, m in enumerate(d["models"]) if m["case"] == "steady_ht_only_M090.yaml")
    for m in d["models"]:
        m["case"] = str(TAIL / m["case"])
    d["models"][i]["case"] = "missing.yaml"

    def load(dd):
        (tmp_path / "f.yaml").write_text(yaml.safe_dump(dd))
        return load_flutter_case(tmp_path / "f.yaml")
    with pytest.raises(CaseError, match=f"models.{d['models'][i]['name']}.case: file not found"):
        load(d)
    d["models"][i]["case"] = str(TAIL / "steady_ht_only_M090.yaml")
    load(d)
    with pytest.raises(CaseError, match="models: needs distinct model names"):
        load({**d, "models": [d["models"][0], d["models"][0]]})
    with pytest.raises(CaseError, match="models: each model gives its case"):
        load({**d, "case": str(TAIL / "steady_M090.yaml")})
    with pytest.raises(CaseError, match="structure.parts: required with models"):
        load({**d, "structure": {k: v for k, v in d["structure"].items() if k != "parts"}})
    one = {k: v for k, v in d.items() if k != "models"}
    with pytest.raises(CaseError, match="geometry: give geometry .* or case"):
        load(one)
    with pytest.raises(CaseError, match="structure.parts: required with case"):
        load({**one, "case": str(TAIL / "steady_M090.yaml"),
              "structure": {k: v for k, v in d["structure"].items() if k != "parts"}})


@pytest.mark.slow      # 35 s; the lattice of a multiblock case stays in tests/unit/test_linear_configuration.py
def test_tail_doublet_lattice_cross_check_runs_both_models(tmp_path):
    """`aerotsd flutter flutter.yaml --aero dlm --mach 0.5` on the tail (coarse lattice, rigid modes:
    the left tail on its pivot, the rudder on its hinge): each model gets its non-planar lattice
    (the horizontal-tail-only model without the fin's and the vertical plate's boxes) and its outputs,
    and the two are compared; --models runs one of them only."""
    import csv

    import h5py

    from aerotsd.cli import main

    _rigid_tail_modes(tmp_path / "modes.h5")
    path = _coarse_cases(tmp_path, tmp_path / "modes.h5")
    d = yaml.safe_load(path.read_text())
    d["flutter"]["dlm"] = dict(n_span=6, n_chord=4, n_k=8)
    path.write_text(yaml.safe_dump(d))
    rc = main(["flutter", str(path), "-o", str(tmp_path / "out"), "--aero", "dlm", "--mach", "0.5", "-q"])
    assert rc in (0, 3)
    boxes = {}
    for m in ("combined", "ht_only"):
        with h5py.File(tmp_path / "out" / m / "flutter_dlm.h5") as f:
            boxes[m] = int(str(f.attrs["method"]).split("(")[1].split()[0])
            assert f["M0.500/g"].shape[1] == 2
    # horizontal block: 2 x (6 x 0.726 -> 4 strips) + 0.4 x 6 -> 2 strips; vertical: 2 + 6 strips; 4 chordwise
    assert boxes == {"combined": (4 + 2 + 4 + 2 + 6) * 4, "ht_only": (4 + 2 + 4) * 4}
    rows = list(csv.DictReader((tmp_path / "out" / "comparison.csv").open()))
    assert [r["model"] for r in rows] == ["combined", "ht_only"]
    rc = main(["flutter", str(path), "-o", str(tmp_path / "one"), "--aero", "dlm", "--mach", "0.5", "-q",
               "--models", "ht_only"])
    assert rc in (0, 3) and not (tmp_path / "one" / "combined").exists() and (tmp_path / "one" / "ht_only").is_dir()


def test_tail_families_are_the_structures_symmetry_classes():
    """The case's models: per configuration one model of the symmetric and one of the
    antisymmetric modes of structure/modes.csv (the classification by the left and right
    horizontal tails), together every mode once, each excited in a mode of its own family."""
    import csv

    from aerotsd.io.flutter_case import FlutterCase

    d = yaml.safe_load((TAIL / "flutter.yaml").read_text())
    case = FlutterCase.model_validate(d)
    kind = {int(r["mode"]): r["symmetry"] for r in csv.DictReader((TAIL / "structure" / "modes.csv").open())}
    by_conf = {}
    for m in case.models:
        fam = {kind[k] for k in m.modes}
        assert len(fam) == 1 and kind[m.excite_mode] in fam, m.name
        by_conf.setdefault(m.configuration, []).append((fam.pop(), sorted(m.modes)))
    assert set(by_conf) == {"combined", "ht_only"}
    for conf, fams in by_conf.items():
        assert sorted(f for f, _ in fams) == ["antisymmetric", "symmetric"], conf
        assert sorted(k for _, ms in fams for k in ms) == sorted(kind), conf
