"""`aerotsd modes MODEL.bdf`: SOL 103 with MYSTRAN from the command line."""

import pytest

from aerotsd.cli import main
from aerotsd.structure import mystran_available, read_modal_hdf5
from aerotsd.structure.agard445 import write_agard445_deck

pytestmark = pytest.mark.skipif(not mystran_available(), reason="MYSTRAN executable not installed")


def test_modes_command_writes_the_modal_model(tmp_path, capsys):
    deck = write_agard445_deck(tmp_path / "agard.bdf", n_chord=10, n_span=14)
    rc = main(["modes", str(deck), "-n", "4", "-o", str(tmp_path / "modes.h5")])
    out = capsys.readouterr().out
    assert rc == 0 and "mode   1" in out
    model = read_modal_hdf5(tmp_path / "modes.h5")
    # coarse plate: first bending within 5 % of Yates' 9.60 Hz (the validation test has the full check)
    assert model.n_modes == 4 and model.frequencies_hz[0] == pytest.approx(9.60, rel=0.05)


def test_modes_command_reports_mystran_failure(tmp_path, capsys):
    deck = write_agard445_deck(tmp_path / "agard.bdf", n_chord=4, n_span=4)
    text = deck.read_text().splitlines()
    (tmp_path / "broken.bdf").write_text("\n".join(ln for ln in text if not ln.startswith("MAT8")) + "\n")
    rc = main(["modes", str(tmp_path / "broken.bdf"), "--workdir", str(tmp_path / "run")])
    err = capsys.readouterr().err
    assert rc == 1 and "error:" in err and "Traceback" not in err
