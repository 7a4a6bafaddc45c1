"""A small reader of NASTRAN OP2 files for normal modes, without pyNastran.

Scope: the tables MYSTRAN writes for SOL 103 with ``PARAM,POST,-1`` and ``DISP(PLOT) = ALL``:
real eigenvectors (OUGV1 / BOUGV1 / OUG1 / BOUGV1, SORT1, single precision, 8 words per grid) and,
when present (MSC/NX files), the real eigenvalue table LAMA (7 words per mode). MYSTRAN's OP2 has no
LAMA and no grid geometry, so pass ``generalized_masses`` (MYSTRAN normalises to 1) and the deck.
For anything else (GEOM1, double precision, SORT2, complex) use pyNastran
(``engine="pynastran"``, see :mod:`.nastran`) or the F06 reader (:mod:`.f06`).

File layout read here (little-endian Fortran unformatted records, each framed by its byte count):
a header, then per table ``[2] [name(8 bytes)] [-1] [7] [trailer(7 words)] [-2] [1] [0]`` followed by
``[n] [record] [-k] [1] [0]`` segments (a 7-word header record, then identification records of
146 words and data records, alternating), closed by ``[0]``. The integer records in brackets are markers (word counts or
segment numbers). Identification words used (0-based): 0 approach_code*10 + device_code
(approach 2 = real eigenvalues), 1 table_code (7 = eigenvector), 3 subcase, 4 mode number,
5 eigenvalue (float), 8 format code (1 = real), 9 number of words per grid.
"""

from __future__ import annotations

import struct
from pathlib import Path

import numpy as np

from .errors import NastranResultError, StructureError
from .modal import ModalModel

__all__ = ["read_op2_records", "read_op2_tables", "read_op2_modes"]

_EIGENVECTOR_TABLES = ("OUGV1", "BOUGV1", "OUG1", "BOUGV1S")


def read_op2_records(path) -> list[bytes]:
    """All Fortran records of a little-endian OP2 file, in order."""
    path = Path(path)
    try:
        buf = path.read_bytes()
    except OSError as exc:
        raise StructureError(str(path), f"cannot read OP2 file: {exc}") from None
    recs, pos = [], 0
    while pos + 4 <= len(buf):
        (n,) = struct.unpack_from("<i", buf, pos)
        end = pos + 4 + n
        if n < 0 or end + 4 > len(buf) or struct.unpack_from("<i", buf, end)[0] != n:
            raise NastranResultError("OP2", f"{path.name}: bad record framing at byte {pos} (not a little-endian "
                                     "OP2 file, or truncated)")
        recs.append(buf[pos + 4:end])
        pos = end + 4
    return recs


def read_op2_tables(path) -> dict[str, list[tuple[bytes, bytes]]]:
    """Tables of an OP2 file: name -> list of (identification record, data record) pairs.

    Several tables with the same name (MYSTRAN writes one OUGV1 per mode) are concatenated.
    """
    recs = read_op2_records(path)
    tables: dict[str, list[tuple[bytes, bytes]]] = {}
    starts = [i for i in range(2, len(recs))
              if len(recs[i]) == 8 and recs[i - 1] == struct.pack("<i", 2) and recs[i - 2] == struct.pack("<i", 0)]
    for k, s in enumerate(starts):
        name = recs[s].decode("latin-1").strip()
        stop = starts[k + 1] - 1 if k + 1 < len(starts) else len(recs)
        body = [r for r in recs[s + 1:stop] if len(r) != 4]
        # body = [7-word trailer, 7-word header record, ident (146 words), data, ident, data, ...];
        # pair each 146-word identification record with the record that follows it
        pairs, j = [], 0
        while j < len(body) - 1:
            if len(body[j]) == 4 * 146:
                pairs.append((body[j], body[j + 1]))
                j += 2
            else:
                j += 1
        tables.setdefault(name, []).extend(pairs)
    return tables


def _eigenvectors(tables, path):
    name = next((t for t in _EIGENVECTOR_TABLES if t in tables), None)
    if name is None:
        raise NastranResultError("OUGV1/BOUGV1", f"no eigenvector table in {Path(path).name} (tables: "
                                 f"{sorted(tables) or 'none'}); request DISP(PLOT) = ALL with PARAM,POST,-1")
    modes: dict[int, tuple[float, np.ndarray, np.ndarray]] = {}
    for ident, data in tables[name]:
        iw = np.frombuffer(ident, "<i4")
        fw = np.frombuffer(ident, "<f4")
        approach, table_code, fmt, nwide = iw[0] // 10, iw[1] % 1000, iw[8], iw[9]
        if approach != 2 or table_code != 7:
            continue  # not a real-eigenvector segment
        if fmt != 1 or nwide != 8:
            raise NastranResultError(name, f"{Path(path).name}: format code {fmt}, {nwide} words per grid; only real "
                                     "single-precision SORT1 eigenvectors (1, 8) are read here; use engine='pynastran'")
        if len(data) % 32:
            raise NastranResultError(name, f"{Path(path).name}: data record of {len(data)} bytes is not 8 words per grid")
        di = np.frombuffer(data, "<i4").reshape(-1, 8)
        df = np.frombuffer(data, "<f4").reshape(-1, 8)
        modes[int(iw[4])] = (float(fw[5]), di[:, 0] // 10, df[:, 2:].astype(np.float64))
    if not modes:
        raise NastranResultError(name, f"{Path(path).name}: table {name} holds no real eigenvectors")
    return name, modes


def _lama(tables):
    if "LAMA" not in tables:
        return None
    rows = []
    for _ident, data in tables["LAMA"]:
        if len(data) % 28:
            continue
        iw = np.frombuffer(data, "<i4").reshape(-1, 7)
        fw = np.frombuffer(data, "<f4").reshape(-1, 7)
        for a, b in zip(iw, fw):
            rows.append((int(a[0]), float(b[2]), float(b[5])))  # mode, eigenvalue, generalized mass
    return {m: (lam, gm) for m, lam, gm in rows} or None


def read_op2_modes(path, *, generalized_masses=None, node_ids=None, node_xyz=None, bdf_path=None,
                   n_modes: int | None = None, length_unit: str = "m", mass_unit: str = "kg",
                   engine: str = "native") -> ModalModel:
    """Normal modes from an OP2 file.

    Parameters
    ----------
    path : OP2 of a SOL 103 run.
    generalized_masses : (n_modes,) or scalar, needed when the file has no LAMA table (MYSTRAN: 1.0).
    node_ids, node_xyz or bdf_path : grid coordinates (OP2 geometry is not read by this reader).
    engine : "native" (this module, no extra package) or "pynastran" (:mod:`.nastran`).

    Raises :class:`NastranResultError` naming a missing table (OUGV1/BOUGV1, LAMA).
    """
    if engine == "pynastran":
        from .nastran import read_op2_modes as _pyn

        return _pyn(path, generalized_masses=generalized_masses, node_ids=node_ids, node_xyz=node_xyz,
                    bdf_path=bdf_path, n_modes=n_modes, length_unit=length_unit, mass_unit=mass_unit)
    if engine != "native":
        raise StructureError("engine", f"must be 'native' or 'pynastran'; got {engine!r}")
    tables = read_op2_tables(path)
    name, modes = _eigenvectors(tables, path)
    order = sorted(modes)
    gids = modes[order[0]][1].astype(np.int64)
    for m in order[1:]:
        if not np.array_equal(modes[m][1], gids):
            raise NastranResultError(name, f"{Path(path).name}: mode {m} lists other grids than mode {order[0]}")
    phi = np.stack([modes[m][2] for m in order])
    lam = np.array([modes[m][0] for m in order])
    lama = _lama(tables)
    if lama is not None:
        gm = np.array([lama[m][1] if m in lama else np.nan for m in order])
    elif generalized_masses is not None:
        gm = np.broadcast_to(np.asarray(generalized_masses, dtype=np.float64), lam.shape).copy()
    else:
        raise NastranResultError("LAMA", f"no eigenvalue table in {Path(path).name} (MYSTRAN writes none): pass "
                                 "generalized_masses (MYSTRAN normalises to 1) or read the F06")
    if bdf_path is not None:
        from .bdf import read_grids

        node_ids, node_xyz = read_grids(bdf_path)
    if node_ids is None or node_xyz is None:
        raise NastranResultError("GEOM1", f"grid coordinates are not read from {Path(path).name}: pass bdf_path "
                                 "or node_ids and node_xyz")
    pos = {int(g): i for i, g in enumerate(np.asarray(node_ids))}
    missing = [int(g) for g in gids if int(g) not in pos]
    if missing:
        raise StructureError("node_ids", f"grid(s) {missing[:5]} of {Path(path).name} have no coordinates")
    xyz = np.asarray(node_xyz, dtype=np.float64)[[pos[int(g)] for g in gids]]
    n = lam.size if n_modes is None else int(n_modes)
    freq = np.sign(lam) * np.sqrt(np.abs(lam)) / (2.0 * np.pi)
    return ModalModel(frequencies_hz=freq[:n], generalized_masses=gm[:n], mode_shapes=phi[:n], node_ids=gids,
                      node_xyz=xyz, length_unit=length_unit, mass_unit=mass_unit,
                      source=f"OP2 {Path(path).name} ({name}, single precision)")
