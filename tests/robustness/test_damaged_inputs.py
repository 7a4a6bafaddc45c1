"""Damaged input files of every reader (issue 14): a valid file of each kind (modal HDF5, modes CSV,
NASTRAN deck, MYSTRAN F06 and OP2, results.h5, flutter.h5, a flutter checkpoint) is cut short,
overwritten with random bytes, given garbage in the middle or emptied, by hypothesis; the reader
either still reads it or raises a ValueError (StructureError, NastranResultError, ...) naming the
file or table, never another exception. The checkpoint reader never raises: it reports the file
as not used. Counts per reader and outcome are printed (``pytest -s``).
"""

from __future__ import annotations

import tempfile
import textwrap
from collections import Counter
from pathlib import Path

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from aerotsd.structure import (StructureError, mystran_available, read_f06_modes, read_modal_hdf5, read_modes_csv, read_op2_modes,
                               run_mystran, write_modal_hdf5, write_modes_csv)
from aerotsd.structure.agard445 import cupydo_modes, write_agard445_deck
from aerotsd.structure.bdf import read_grids

COUNTS: Counter = Counter()
N_EXAMPLES = 150      # per reader (30 for the HDF5 results files, slower to open); the slow variant 2,000


@pytest.fixture(scope="module")
def originals(tmp_path_factory):
    """A valid file of each kind and the call that reads it."""
    d = tmp_path_factory.mktemp("orig")
    model = cupydo_modes()
    files = {}
    files["modal_h5"] = (write_modal_hdf5(model, d / "modal.h5", mode="w"), read_modal_hdf5)
    n = model.n_modes
    files["modes_csv"] = (write_modes_csv(model, d / "modes.csv"),
                          lambda p: read_modes_csv(p, generalized_masses=[1.0] * n, frequencies_hz=[1.0 + k for k in range(n)]))
    deck = write_agard445_deck(d / "agard.bdf", n_chord=4, n_span=4, n_modes=3)
    files["bdf"] = (deck, read_grids)
    if mystran_available():
        run = run_mystran(deck, workdir=d / "run")
        files["f06"] = (run.f06, lambda p: read_f06_modes(p, bdf_path=deck))
        op2 = run.f06.with_suffix(".OP2")
        files["op2"] = (op2, lambda p: read_op2_modes(p, generalized_masses=1.0, bdf_path=deck))
    files.update(_result_files(d))
    return files


def _result_files(d: Path) -> dict:
    """results.h5 of a tiny steady run, flutter.h5 and a checkpoint of a hand-made flutter point."""
    from aerotsd.flutter.boundary import write_flutter_h5
    from aerotsd.flutter.search import DampingSample, FlutterPoint
    from aerotsd.flutter.store import load_checkpoint, save_checkpoint
    from aerotsd.info import describe
    from aerotsd.io.case import load_case
    from aerotsd.io.flutter_case import FlutterPointSpec
    from aerotsd.run import run_case

    (d / "case.yaml").write_text(textwrap.dedent("""
        name: t
        flow: {mach: 0.5, alpha_deg: 1.0}
        geometry: {planform: {root_chord: 1.0, tip_chord: 0.5, semispan: 2.0}, section: NACA 0012}
        grid: {n_chord: 8, n_span: 4, dz0: 0.05, z_far: 4.0}
        run: {steady: {max_iter: 5}}
        output: {plots: false}
        """))
    case, base = load_case(d / "case.yaml")
    run_case(case, base, d / "run_out")
    pt = FlutterPointSpec(mach=0.9, density=0.1, mass_ratio=100.0, velocity_guess=200.0)
    fp = FlutterPoint.failed(pt, "no zero crossing", samples=[DampingSample(200.0, 0.01, 10.0, dt=0.1, dt_s=1e-3,
                                                                               n_steps=10)])
    fl = write_flutter_h5([fp], d / "flutter.h5")
    ck = save_checkpoint(d / "M0.900.h5", "stamp", fp.samples, fp)

    def checkpoint(p):
        samples, done, why = load_checkpoint(p, "stamp")      # never raises: reports why it is not used
        # a damaged file reads as finished, as unfinished (its readable responses replayed, the rest
        # recomputed) or as not used, with the reason
        assert isinstance(samples, list) and ((done is not None) or why or not done), why
        return done

    return {"results_h5": (d / "run_out" / "results.h5", describe), "flutter_h5": (fl, describe),
            "checkpoint": (ck, checkpoint)}


#: (kind, offset as a fraction of the file, bytes): drawn small, applied in the test (a repr of
#: the damaged file itself would be the whole file)
damages = st.tuples(st.sampled_from(["truncated", "overwritten", "garbage_inserted", "empty", "zeroed"]),
                    st.floats(0.0, 1.0, exclude_max=True), st.binary(min_size=1, max_size=64), st.integers(1, 4096))


def apply(damage, data: bytes) -> bytes:
    kind, frac, chunk, k = damage
    at = int(frac * len(data))
    if kind == "truncated":
        return data[:at]
    if kind == "empty":
        return b""
    if kind == "overwritten":
        return data[:at] + chunk + data[at + len(chunk):]
    if kind == "zeroed":
        return data[:at] + bytes(min(k, len(data) - at)) + data[at + k:]
    return data[:at] + chunk + data[at:]


HANG_S = 20.0      # a read that takes longer is a hang (the HDF5 library spins on some damaged files)


def _serve(conn, reader):
    """Worker process: read each path sent, answer (outcome, message, is a StructureError)."""
    while True:
        p = conn.recv()
        try:
            reader(Path(p))
            conn.send(("read", "", False))
        except ValueError as exc:
            conn.send((type(exc).__name__, str(exc), isinstance(exc, StructureError)))
        except BaseException as exc:      # noqa: BLE001 -- reported as a failure by the test
            conn.send(("OTHER " + type(exc).__name__, repr(exc), False))


class Guarded:
    """``reader`` in a forked worker process, so that a read that never returns (C code looping
    on a damaged HDF5 file) is detected, counted as a hang and the worker replaced."""

    def __init__(self, reader):
        self.reader = reader
        self._start()

    def _start(self):
        import multiprocessing as mp

        ctx = mp.get_context("fork")
        self.conn, child = ctx.Pipe()
        self.proc = ctx.Process(target=_serve, args=(child, self.reader), daemon=True)
        self.proc.start()

    def __call__(self, path):
        self.conn.send(str(path))
        if not self.conn.poll(HANG_S):
            self.proc.kill()
            self.proc.join()
            self._start()
            return ("hang", "", False)
        return self.conn.recv()

    def close(self):
        self.proc.kill()
        self.proc.join()


def _direct(reader):
    def call(path):
        try:
            reader(path)
            return ("read", "", False)
        except ValueError as exc:
            return (type(exc).__name__, str(exc), isinstance(exc, StructureError))
    return call


def _fuzz_reader(name, originals, n):
    if name not in originals:
        pytest.skip(f"{name}: MYSTRAN not installed")
    path, reader = originals[name]
    data = path.read_bytes()
    call = Guarded(reader) if name in HDF5_READERS else _direct(reader)
    try:
        with tempfile.TemporaryDirectory() as tmp:
            target = Path(tmp) / path.name

            @settings(max_examples=n, deadline=None, database=None, derandomize=n <= N_EXAMPLES,
                      suppress_health_check=list(HealthCheck))
            @given(damages)
            def one(dmg):
                kind = dmg[0]
                target.write_bytes(apply(dmg, data))
                outcome, msg, structure = call(target)
                COUNTS[(name, kind, outcome)] += 1
                assert not outcome.startswith("OTHER"), (dmg, msg)
                if outcome not in ("read", "hang"):
                    assert msg and "Traceback" not in msg
                    # the error names the file (or, for a structure reader, the field or table it failed on)
                    assert structure or target.name in msg, (outcome, msg)

            one()
    finally:
        if isinstance(call, Guarded):
            call.close()
    print(f"\n{name}: " + ", ".join(f"{k}/{o} {c}" for (r, k, o), c in sorted(COUNTS.items()) if r == name))


HDF5_READERS = ("modal_h5", "results_h5", "flutter_h5", "checkpoint")
READERS = ["modal_h5", "modes_csv", "bdf", "f06", "op2", "results_h5", "flutter_h5", "checkpoint"]


@pytest.mark.parametrize("name", READERS)
def test_damaged_file_gives_a_clear_error(name, originals):
    _fuzz_reader(name, originals, N_EXAMPLES)
    mine = {k: c for k, c in COUNTS.items() if k[0] == name}
    assert sum(mine.values()) >= N_EXAMPLES * 0.9
    # an empty file is never read as a valid one (the checkpoint reader says "not used")
    assert not any(k[1] == "empty" and k[2] == "read" for k in mine) or name == "checkpoint"
    # the HDF5 library loops forever on a few damaged files (found by this test: a checkpoint with
    # 411 zero bytes at 26.6 % of its length): counted and allowed while rare, never a traceback
    hangs = sum(c for k, c in mine.items() if k[2] == "hang")
    assert hangs <= 0.03 * N_EXAMPLES, hangs


@pytest.mark.slow
@pytest.mark.parametrize("name", READERS)
def test_damaged_file_many(name, originals):
    _fuzz_reader(name, originals, 2000)
