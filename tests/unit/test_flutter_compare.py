"""The comparison of several models' flutter (aerotsd.flutter.compare): the common speed of the
responses overlaid (seed Fig. 18) and the comparison table, on synthetic points."""

import csv
import math

import numpy as np
import pytest

from aerotsd.aeroelastic.coupling import AeroelasticHistory
from aerotsd.flutter.boundary import write_flutter_h5
from aerotsd.flutter.compare import common_speed, compare_models
from aerotsd.flutter.search import DampingSample, FlutterPoint


def _point(mach, speeds, damping, v_f, keas):
    smp = []
    for v, d in zip(speeds, damping):
        t = np.linspace(0.0, 0.2, 41)
        h = AeroelasticHistory(t=list(t), q=[[math.sin(20 * x) * math.exp(-d * 100 * x), 0.1 * x] for x in t],
                               qdot=[[0.0, 0.0]] * t.size, Q=[[0.0, 0.0]] * t.size, CL=[0.0] * t.size,
                               inner=[1] * t.size)
        smp.append(DampingSample(velocity=v, damping_ratio=d, frequency_hz=20.0, history=h, density=1.225,
                                 search_value=v, n_steps=t.size))
    return FlutterPoint(mach=mach, density=1.225, mass_ratio=None, flutter_speed_m_s=v_f, flutter_frequency_hz=20.0,
                        fsi=math.nan, freq_ratio=math.nan, samples=smp, keas=keas)


def test_common_speed_is_a_speed_every_search_sampled_nearest_the_first_flutter_speed():
    a = _point(0.9, [200.0, 181.8181818, 165.2892562, 178.8], [-0.02, -0.007, 0.009, -0.004], 177.5, 345.0)
    b = _point(0.9, [200.0, 181.8181818, 165.2892562, 150.2629602], [-0.03, -0.02, -0.01, 0.01], 158.0, 307.0)
    assert common_speed([a, b]) == pytest.approx(181.8181818)        # 178.8 is a only's
    c = _point(0.9, [120.0], [0.0], 120.0, 233.0)
    assert common_speed([a, c]) is None


def test_comparison_table_and_figures(tmp_path):
    speeds = [200.0, 181.8181818, 165.2892562]
    for name, vf, keas in (("combined", 177.5, 345.0), ("ht_only", 170.0, 330.5)):
        (tmp_path / name).mkdir()
        write_flutter_h5([_point(0.9, speeds, [-0.02, -0.01, 0.01], vf, keas)], tmp_path / name / "flutter.h5")
    files = compare_models(tmp_path, ["combined", "ht_only"], title="t")
    assert {f.name for f in files} == {"comparison.csv", "comparison.png", "responses_M0.900.png"}
    rows = list(csv.DictReader((tmp_path / "comparison.csv").open()))
    assert [r["model"] for r in rows] == ["combined", "ht_only"]
    assert float(rows[1]["keas_vs_first_pct"]) == pytest.approx(100.0 * (330.5 / 345.0 - 1.0), rel=1e-5)


def test_configurations_take_the_first_flutter_of_their_families(tmp_path):
    # two configurations of two symmetry families each: a configuration's flutter is the lower
    # family's, compared with the first configuration's; the responses are overlaid by family
    speeds = [200.0, 181.8181818]
    cases = (("c_sym", 340.0), ("c_anti", 300.0), ("h_sym", 320.0), ("h_anti", 360.0))
    for name, keas in cases:
        (tmp_path / name).mkdir()
        write_flutter_h5([_point(0.9, speeds, [-0.02, 0.01], keas / 2.0, keas)], tmp_path / name / "flutter.h5")
    conf = {"c_sym": "combined", "c_anti": "combined", "h_sym": "ht", "h_anti": "ht"}
    fam = {"c_sym": (4, 7), "c_anti": (1, 2), "h_sym": (4, 7), "h_anti": (1, 2)}
    files = compare_models(tmp_path, list(conf), configurations=conf, families=fam)
    assert {f.name for f in files} >= {"comparison_configurations.csv", "responses_M0.900_c_sym.png",
                                       "responses_M0.900_c_anti.png"}
    rows = list(csv.DictReader((tmp_path / "comparison_configurations.csv").open()))
    assert [(r["configuration"], r["first_model"], float(r["keas"])) for r in rows] == [
        ("combined", "c_anti", 300.0), ("ht", "h_sym", 320.0)]
    assert float(rows[1]["keas_vs_first_pct"]) == pytest.approx(100.0 * (320.0 / 300.0 - 1.0), rel=1e-5)
