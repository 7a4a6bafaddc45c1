"""The window check of the response identification (flutter.confirm_window, split_unconfirmed).

A pole the matrix pencil adds to fit what no pole describes (the non-exponential decay of a
stronger mode, a start-up transient) moves or vanishes when the identified window changes; a
physical pole is the same in the record's later part. Only growing modes are checked: they are
the ones that make a false crossing. Tested: the rule itself, a synthetic record whose weak growing mode
must be kept, and a response of the tail (tests/data/flutter/PROVENANCE.md) whose short record
shows a spurious growing pole that a record 2.7 times longer proves absent.
"""

import math
from pathlib import Path
from types import SimpleNamespace

import numpy as np
import pytest

from aerotsd.flutter.identify import IdentifiedMode
from aerotsd.flutter.search import (CONFIRM_FREQUENCY_TOL, DampingSample, ResponseSettings, identify_response,
                                    split_unconfirmed)

DATA = Path(__file__).resolve().parents[1] / "data" / "flutter" / "tail_ht_only_sym_M095_V80.npz"


def _mode(f, z, e=1.0):
    w = 2 * math.pi * f
    return IdentifiedMode(frequency_hz=f, omega_rad_s=w, damped_frequency_hz=f * math.sqrt(1 - z * z),
                          damping_ratio=z, decay_rate=-z * w, amplitude=1.0, phase_rad=0.0, excitation=e)


def test_a_mode_is_confirmed_by_the_same_pole_in_the_later_window():
    modes = (_mode(15.72, -0.066), _mode(16.17, 0.031), _mode(27.07, 0.018))
    late = (_mode(16.16, 0.0325), _mode(19.46, -0.055), _mode(27.11, 0.0177))
    ok, unresolved = split_unconfirmed(modes, late, 0.01)
    assert [m.frequency_hz for m in ok] == [16.17, 27.07]
    # 15.72 Hz: its neighbour in frequency (16.16, 2.8 % away) differs by 0.099 in damping
    assert [m.frequency_hz for m in unresolved] == [15.72]
    # a growing mode is confirmed by a growing pole within the bounds, not by a decaying one
    assert split_unconfirmed((_mode(19.8, -0.009),), (_mode(19.9, -0.012),), 0.01)[0]
    assert not split_unconfirmed((_mode(19.8, -0.009),), (_mode(19.9, +0.002),), 0.01)[0]
    # the frequency bound: 3 % (the tracking of a search moves further between speeds)
    f = 20.0 * (1 + 0.99 * CONFIRM_FREQUENCY_TOL)
    assert split_unconfirmed((_mode(20.0, -1e-3),), (_mode(f, 0.0),), 0.01)[0]
    assert not split_unconfirmed((_mode(20.0, -1e-3),), (_mode(20.0 * (1 + 1.01 * CONFIRM_FREQUENCY_TOL), 0.0),),
                                 0.01)[0]
    # decaying modes are kept unchecked: two coalescing modes a short record does not separate the
    # same way in every window (the combined tail's symmetric 19.4 / 19.8 Hz pair at M = 0.90)
    # cannot make a false crossing
    assert split_unconfirmed((_mode(19.38, 3e-4), _mode(19.78, 0.057)), (_mode(40.7, 0.02),), 0.01) == \
        ((_mode(19.38, 3e-4), _mode(19.78, 0.057)), ())


def _problem(freqs, masses=None, **settings):
    f = np.asarray(freqs, float)
    model = SimpleNamespace(frequencies_hz=f, n_modes=len(f), damping_ratios=np.zeros(len(f)),
                            generalized_masses=np.ones(len(f)) if masses is None else np.asarray(masses, float))
    return SimpleNamespace(settings=ResponseSettings(**settings), model=model)


def _identify(problem, q, dt_s):
    smp = DampingSample(velocity=1.0, damping_ratio=math.nan, frequency_hz=math.nan, dt=0.0, dt_s=dt_s,
                        n_steps=len(q), density=1.0, search_value=1.0)
    return identify_response(problem, smp, q)


def test_a_weak_growing_mode_is_kept():
    # a dominant stable 20 Hz mode (zeta 0.02) and a growing 47 Hz one (zeta -0.01) holding 1 % of
    # the record at its start: both poles are the record's own, in every window; the check keeps the
    # growing one critical, to 1e-4 in damping (the clean record's identification error is below it)
    dt, n = 1e-3, 900
    t = np.arange(n) * dt
    w1, w2 = 2 * math.pi * 20.0, 2 * math.pi * 47.0
    q = np.zeros((n, 2))
    q[:, 0] = np.exp(-0.02 * w1 * t) * np.cos(w1 * math.sqrt(1 - 0.02**2) * t)
    q[:, 1] = 0.01 * np.exp(0.01 * w2 * t) * np.cos(w2 * math.sqrt(1 - 1e-4) * t) + 0.05 * q[:, 0]
    for cw in (None, 0.3):
        smp = _identify(_problem([20.5, 46.0], extra_order=2, confirm_window=cw), q, dt)
        assert smp.frequency_hz == pytest.approx(47.0, rel=1e-4)
        assert smp.damping_ratio == pytest.approx(-0.01, abs=1e-4)


def test_the_tail_records_spurious_growing_pole_is_passed_over():
    d = np.load(DATA)
    q, dt_s = d["q"], float(d["dt_s"])
    f, m = d["frequencies_hz"], d["generalized_masses"]
    # the truth, from the long record: the modal-energy norm (sqrt(M) omega q) decays steadily, to
    # under 5 % of its first-period peak after 15 periods of the lowest mode: no mode grows
    w = np.sqrt(m) * 2 * math.pi * f
    T = 1.0 / f[0]
    t = np.arange(len(q)) * dt_s
    peaks = [np.sqrt(((q[(t >= i * T) & (t < (i + 1) * T)] * w) ** 2).sum(axis=1)).max() for i in range(15)]
    assert peaks[-1] < 0.05 * peaks[0]
    assert all(b < a for a, b in zip(peaks, peaks[1:]))
    short = q[:380]                                    # the case's 6-period record
    settings = dict(extra_order=10, unloaded_growth_tol=5e-4)
    # premise: without the check the short record's pencil reports a pole beside the dominant
    # 16.2 Hz one (zeta +0.03) growing at zeta < -0.05: a flutter that is not there
    plain = _identify(_problem(f, m, **settings), short, dt_s)
    assert plain.damping_ratio < -0.05 and abs(plain.frequency_hz - 15.7) < 0.1
    # with it, for later windows of 15-30 % less, the critical mode is a decaying one, and the
    # spurious pole is among the passed-over modes
    for cw in (0.15, 0.2, 0.3):
        smp = _identify(_problem(f, m, confirm_window=cw, **settings), short, dt_s)
        assert smp.damping_ratio > 0.0
        assert any(abs(u.frequency_hz - plain.frequency_hz) < 1e-9 for u in smp.unloaded)


def test_a_change_of_the_identification_rules_reidentifies_saved_records(monkeypatch):
    # the analysis stamp of a checkpoint holds the identification revision: a resumed search run
    # by a package whose rules changed identifies its saved records again
    from aerotsd.flutter import store

    text = "flutter: {confirm_window: 0.2, extra_order: 10}\n"
    a = store.analysis_stamp(text)
    monkeypatch.setattr(store, "IDENTIFICATION_REVISION", store.IDENTIFICATION_REVISION + 1)
    assert store.analysis_stamp(text) != a
    monkeypatch.setattr(store, "IDENTIFICATION_REVISION", 1)      # before the revision: the old stamp
    vals = [None if k != "confirm_window" and k != "extra_order" else {"confirm_window": 0.2, "extra_order": 10}[k]
            for _, k in store.ANALYSIS_SETTINGS]
    import hashlib
    import json
    assert store.analysis_stamp(text) == hashlib.sha256(json.dumps(vals).encode()).hexdigest()
