"""Readers and writers of modal models: own HDF5, CSV, F06 text (MYSTRAN and MSC layouts), GRID cards, OP2."""

import importlib.util

import h5py
import numpy as np
import pytest

from aerotsd.structure import (ModalModel, NastranResultError, OptionalDependencyError, StructureError,
                               parse_f06, read_f06_modes, read_modal_hdf5, read_modes_csv, read_op2_modes,
                               write_modal_hdf5, write_modes_csv)
from aerotsd.structure.bdf import nastran_float, read_grids


def sample_model():
    rng = np.random.default_rng(1)
    return ModalModel(frequencies_hz=[3.5, 12.25], generalized_masses=[0.7, 1.3], damping_ratios=[0.01, 0.02],
                      mode_shapes=rng.standard_normal((2, 5, 6)), node_ids=[1, 2, 5, 9, 100],
                      node_xyz=rng.standard_normal((5, 3)), length_unit="mm", mass_unit="t",
                      source="unit test", labels=("bending", "torsion"))


def test_hdf5_round_trip_is_lossless(tmp_path):
    m = sample_model()
    p = write_modal_hdf5(m, tmp_path / "modes.h5")
    r = read_modal_hdf5(p)
    for name in ("frequencies_hz", "generalized_masses", "damping_ratios", "mode_shapes", "node_ids", "node_xyz"):
        assert np.array_equal(getattr(r, name), getattr(m, name)), name
    assert (r.length_unit, r.mass_unit, r.source, r.labels) == ("mm", "t", "unit test", ("bending", "torsion"))
    # a second group in the same file leaves the first intact
    write_modal_hdf5(m.select([1]), p, group="other")
    assert read_modal_hdf5(p).n_modes == 2 and read_modal_hdf5(p, "other").n_modes == 1


def test_hdf5_missing_dataset_and_bad_values_are_named(tmp_path):
    p = write_modal_hdf5(sample_model(), tmp_path / "modes.h5")
    with h5py.File(p, "a") as f:
        del f["modal_model/mode_shapes"]
    with pytest.raises(StructureError, match="mode_shapes: dataset missing"):
        read_modal_hdf5(p)
    p2 = write_modal_hdf5(sample_model(), tmp_path / "modes2.h5")
    with h5py.File(p2, "a") as f:
        f["modal_model/generalized_masses"][1] = -2.0
    with pytest.raises(StructureError, match="generalized_masses.*mode 2"):
        read_modal_hdf5(p2)
    with pytest.raises(StructureError, match="group not found"):
        read_modal_hdf5(p2, group="nope")


def test_csv_round_trip_and_errors(tmp_path):
    m = sample_model()
    p = write_modes_csv(m, tmp_path / "m.csv")
    r = read_modes_csv(p, generalized_masses=m.generalized_masses, frequencies_hz=m.frequencies_hz)
    assert np.array_equal(r.mode_shapes[:, :, :3], m.mode_shapes[:, :, :3])   # repr() keeps every bit
    assert np.array_equal(r.node_xyz, m.node_xyz) and np.array_equal(r.node_ids, m.node_ids)
    lines = p.read_text().splitlines()
    lines[3] = lines[3].replace(lines[3].split(",")[5], "abc", 1)
    p.write_text("\n".join(lines) + "\n")
    with pytest.raises(StructureError, match=r"line 4, column 6 .*not a number"):
        read_modes_csv(p, generalized_masses=[1, 1], frequencies_hz=[1, 2])


# An F06 in MYSTRAN 18's layout (abridged from a real run: 2 modes, 3 grids, mode 1 only partly)
MYSTRAN_F06 = """
                           E I G E N V A L U E   A N A L Y S I S   S U M M A R Y   (LANCZOS  Mode 3 DGB, Shift eigen = -1.00E+00)

                                            R E A L   E I G E N V A L U E S
    MODE  EXTRACTION      EIGENVALUE           RADIANS              CYCLES            GENERALIZED         GENERALIZED
   NUMBER   ORDER                                                                        MASS              STIFFNESS

        1       1        5.871422E+04        2.423102E+02        3.856486E+01        1.000000E+00        5.871422E+04
        2       2        3.045335E+05        5.518455E+02        8.782894E+01        1.000000E+00        3.045335E+05


 >> LINK  4 END

 OUTPUT FOR EIGENVECTOR        1
 TEST PLATE

                                                         E I G E N V E C T O R
                                              (in global coordinate system at each grid)
           GRID     COORD      T1            T2            T3            R1            R2            R3
                     SYS
              1        0  0.0           0.0           0.0           0.0           0.0           0.0
              3        0  1.924612E-19  2.983063E-19  1.710921E+00  3.227069E+01 -3.627812E+00  0.0
              4        0  2.043859E-19 -1.978363E-19  1.710921E+00  3.227069E+01  3.627812E+00  0.0
                         ------------- ------------- ------------- ------------- ------------- -------------
                MAX* :    8.157929E-19  3.827797E-19  5.584132E+00  4.166073E+01  3.627812E+00  0.0

                                                    SPC Force Summary on AUTOSPC'd DOF's
                              T1             T2             T3             R1             R2             R3
 ABS AUTOSPC FORCES  :   0.000000E+00   0.000000E+00   0.000000E+00   0.000000E+00   0.000000E+00   0.000000E+00

 OUTPUT FOR EIGENVECTOR        2
 TEST PLATE

                                                         E I G E N V E C T O R
                                              (in global coordinate system at each grid)
           GRID     COORD      T1            T2            T3            R1            R2            R3
                     SYS
              1        0  0.0           0.0           0.0           0.0           0.0           0.0
              3        0  1.392090E-17  1.066955E-17 -2.747455E+00 -1.608935E+01 -5.387753E+01  0.0
              4        0  1.046882E-17 -6.654790E-18  2.747455E+00  1.608935E+01 -5.387753E+01  0.0
                         ------------- ------------- ------------- ------------- ------------- -------------
"""

# The same numbers in MSC Nastran's layout, with a page break inside mode 2's table
MSC_F06 = """1    TEST PLATE                                                    PAGE     5
                                              R E A L   E I G E N V A L U E S
   MODE    EXTRACTION      EIGENVALUE            RADIANS             CYCLES            GENERALIZED         GENERALIZED
    NO.       ORDER                                                                       MASS              STIFFNESS
        1         1        5.871422E+04        2.423102E+02        3.856486E+01        1.000000E+00        5.871422E+04
        2         2        3.045335E+05        5.518455E+02        8.782894E+01        1.000000E+00        3.045335E+05
1    TEST PLATE                                                    PAGE     6
      EIGENVALUE =  5.871422E+04
          CYCLES =  3.856486E+01         R E A L   E I G E N V E C T O R   N O .          1

      POINT ID.   TYPE          T1             T2             T3             R1             R2             R3
             1      G      0.0            0.0            0.0            0.0            0.0            0.0
             3      G      1.924612E-19   2.983063E-19   1.710921E+00   3.227069E+01  -3.627812E+00   0.0
             4      G      2.043859E-19  -1.978363E-19   1.710921E+00   3.227069E+01   3.627812E+00   0.0
1    TEST PLATE                                                    PAGE     7
      EIGENVALUE =  3.045335E+05
          CYCLES =  8.782894E+01         R E A L   E I G E N V E C T O R   N O .          2

      POINT ID.   TYPE          T1             T2             T3             R1             R2             R3
             1      G      0.0            0.0            0.0            0.0            0.0            0.0
             3      G      1.392090E-17   1.066955E-17  -2.747455E+00  -1.608935E+01  -5.387753E+01   0.0
1    TEST PLATE                                                    PAGE     8
      EIGENVALUE =  3.045335E+05
          CYCLES =  8.782894E+01         R E A L   E I G E N V E C T O R   N O .          2 (CONTINUED)

      POINT ID.   TYPE          T1             T2             T3             R1             R2             R3
             4      G      1.046882E-17  -6.654790E-18   2.747455E+00   1.608935E+01  -5.387753E+01   0.0
                            F O R C E S   O F   S I N G L E - P O I N T   C O N S T R A I N T
      POINT ID.   TYPE          T1             T2             T3             R1             R2             R3
             1      G      9.9            9.9            9.9            9.9            9.9            9.9
"""


@pytest.mark.parametrize("text", [MYSTRAN_F06, MSC_F06], ids=["mystran", "msc"])
def test_f06_layouts_give_the_same_modes(tmp_path, text):
    p = tmp_path / "run.f06"
    p.write_text(text)
    raw = parse_f06(p)
    assert raw.mode_numbers.tolist() == [1, 2] and raw.grid_ids.tolist() == [1, 3, 4]
    assert raw.eigenvectors[1, 2].tolist() == [1.046882e-17, -6.654790e-18, 2.747455, 16.08935, -53.87753, 0.0]
    assert raw.eigenvectors[0, 1, 4] == -3.627812     # sign kept
    assert not np.any(raw.eigenvectors == 9.9)        # the SPC force table is not read as an eigenvector
    m = read_f06_modes(p, node_ids=[4, 3, 1], node_xyz=[[0.1, 0.1, 0], [0, 0.1, 0], [0, 0, 0]])
    assert m.frequencies_hz == pytest.approx([38.56486, 87.82894], rel=1e-6)   # sqrt(eig)/2pi vs CYCLES
    assert m.node_xyz[1].tolist() == [0, 0.1, 0]     # coordinates matched by grid id, not position


def test_f06_missing_tables_are_named(tmp_path):
    no_vec = tmp_path / "novec.f06"
    no_vec.write_text(MYSTRAN_F06.split(" OUTPUT FOR EIGENVECTOR")[0])
    with pytest.raises(NastranResultError, match=r"EIGENVECTOR: table not found in novec.f06.*DISP") as e:
        parse_f06(no_vec)
    assert e.value.field == "EIGENVECTOR"
    no_eig = tmp_path / "noeig.f06"
    no_eig.write_text(MYSTRAN_F06.replace("R E A L   E I G E N V A L U E S", "SOMETHING ELSE"))
    with pytest.raises(NastranResultError, match="REAL EIGENVALUES: table not found"):
        parse_f06(no_eig)
    part = tmp_path / "part.f06"
    part.write_text(MYSTRAN_F06.split(" OUTPUT FOR EIGENVECTOR        2")[0])
    with pytest.raises(NastranResultError, match=r"no eigenvector table for mode\(s\) \[2\]"):
        parse_f06(part)


def test_grid_reader_formats(tmp_path):
    inc = tmp_path / "grids.inc"
    inc.write_text("GRID*   7               0               1.5-3           2.0             \n*       -3.0D+1\n")
    deck = tmp_path / "m.bdf"
    deck.write_text("SOL 103\nCEND\nBEGIN BULK\n"
                    "GRID    1               0.      1.      2.\n"          # small field
                    "GRID,2,,3.0,4.,5.E-1 $ free field with comment\n"
                    "INCLUDE 'grids.inc'\n"
                    "CQUAD4  1       1       1       2       7       7\n"
                    "ENDDATA\nGRID,99,,0.,0.,0.\n")                          # after ENDDATA: ignored
    ids, xyz = read_grids(deck)
    assert ids.tolist() == [1, 2, 7]
    assert np.allclose(xyz, [[0, 1, 2], [3, 4, 0.5], [1.5e-3, 2.0, -30.0]])
    assert nastran_float("-.5+2") == -50.0 and nastran_float("1.-3") == 1e-3
    deck.write_text("BEGIN BULK\nGRID,5,3,0.,0.,0.\nENDDATA\n")
    with pytest.raises(StructureError, match="GRID 5 uses coordinate system CP=3"):
        read_grids(deck)


@pytest.mark.skipif(importlib.util.find_spec("pyNastran") is not None, reason="pyNastran is installed")
def test_op2_without_pynastran_says_how_to_install(tmp_path):
    p = tmp_path / "x.op2"
    p.write_bytes(b"\0" * 16)
    with pytest.raises(OptionalDependencyError, match=r"pip install aerotsd\[nastran\]"):
        read_op2_modes(p, engine="pynastran")


def _op2_file(path, tables):
    """Write a minimal little-endian OP2 with the record layout described in aerotsd.structure.op2."""
    import struct

    out = bytearray()

    def rec(b):
        out.extend(struct.pack("<i", len(b)) + b + struct.pack("<i", len(b)))

    def mark(i):
        rec(struct.pack("<i", i))

    mark(3), rec(struct.pack("<3i", 12, 14, 26)), mark(7), rec(b"NASTRAN FORT TAPE ID CODE - ")
    mark(2), rec(b"XXXXXXXX"), mark(-1), mark(0)
    for name, segments in tables:
        mark(2), rec(f"{name:<8s}".encode()), mark(-1), mark(7), rec(struct.pack("<7i", 102, 0, 0, 0, 512, 0, 0))
        mark(-2), mark(1), mark(0), mark(7), rec(struct.pack("<7i", 0, 1, 12, 14, 26, 0, 1))
        k = -3
        for ident, data in segments:
            for r in (ident, data):
                mark(len(r) // 4), rec(r), mark(k), mark(1), mark(0)
                k -= 1
        mark(0)
    mark(0)
    path.write_bytes(bytes(out))
    return path


def _ident(approach, table_code, mode, eigenvalue, nwide):
    w = np.zeros(146, dtype="<i4")
    w[0], w[1], w[3], w[4], w[8], w[9] = 10 * approach + 1, table_code, 1, mode, 1, nwide
    w[5] = np.array([eigenvalue], dtype="<f4").view("<i4")[0]
    return w.tobytes()


def test_native_op2_reader_with_lama(tmp_path):
    # an MSC-style file: LAMA (7 words per mode: mode, order, eigenvalue, rad/s, Hz, M_g, K_g) and
    # one OUGV1 segment per mode (8 words per grid: 10*id + device, type, T1..R3); float32 data
    lam = [(2 * np.pi * 3.0) ** 2, (2 * np.pi * 11.0) ** 2]
    lama = np.zeros(14, dtype="<i4")
    f = lama.view("<f4")
    for k, l in enumerate(lam):
        lama[7 * k], lama[7 * k + 1] = k + 1, k + 1
        f[7 * k + 2], f[7 * k + 5] = l, 0.25 * (k + 1)
    segs = []
    for k, l in enumerate(lam):
        d = np.zeros((2, 8), dtype="<i4")
        d[:, 0], d[:, 1] = [10 * 5 + 1, 10 * 9 + 1], 1
        d.view("<f4")[:, 2:] = (k + 1) * np.arange(12, dtype="<f4").reshape(2, 6)
        segs.append((_ident(2, 7, k + 1, l, 8), d.tobytes()))
    p = _op2_file(tmp_path / "m.op2", [("LAMA", [(_ident(2, 7, 0, 0.0, 7), lama.tobytes())]), ("OUGV1", segs)])
    m = read_op2_modes(p, node_ids=[9, 5], node_xyz=[[1.0, 0, 0], [0, 2.0, 0]])
    assert m.frequencies_hz == pytest.approx([3.0, 11.0], rel=1e-6)         # float32 eigenvalues
    assert m.generalized_masses.tolist() == [0.25, 0.5]                        # from LAMA
    assert m.node_ids.tolist() == [5, 9] and m.node_xyz[0].tolist() == [0, 2.0, 0]
    assert m.mode_shapes[1, 1, 5] == 22.0
    # double-precision / other layouts are refused with the table named
    bad = _op2_file(tmp_path / "b.op2", [("OUGV1", [(_ident(2, 7, 1, 1.0, 14), bytes(56))])])
    with pytest.raises(NastranResultError, match="OUGV1: .*only real"):
        read_op2_modes(bad, generalized_masses=1.0, node_ids=[1], node_xyz=[[0, 0, 0]])
