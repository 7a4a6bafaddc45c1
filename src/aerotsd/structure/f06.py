"""Read normal modes from a NASTRAN-style F06 text file (MYSTRAN's, and MSC/NX Nastran's layout).

Why text: MYSTRAN's OP2 for SOL 103 holds the eigenvectors only (OUGV1, single precision); it has
no LAMA table (no generalized masses) and no grid geometry, and pyNastran 1.4 does not import
under numpy >= 2.4. The F06 has both tables at 7 significant digits: the
``R E A L   E I G E N V A L U E S`` table (mode, order, eigenvalue, rad/s, Hz, generalized mass,
generalized stiffness) and one ``E I G E N V E C T O R`` table per mode (grid, coord system or
point type, T1 T2 T3 R1 R2 R3). Grid coordinates are not in the F06: they come from the deck
(:func:`aerotsd.structure.bdf.read_grids`) or are passed in.

Eigenvector components are printed in each grid's output (CD) system; :func:`read_f06_modes`
rejects a non-zero system in the MYSTRAN layout (it cannot rotate them without the deck's frames).
"""

from __future__ import annotations

import re
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from .errors import NastranResultError, StructureError
from .modal import ModalModel

__all__ = ["F06Modes", "parse_f06", "read_f06_modes"]

# Fortran drops the E of a three-digit exponent: MYSTRAN prints 2.650876-152 for 2.650876E-152
_FLOAT = r"[-+]?(?:\d+\.?\d*|\.\d+)(?:[EeDd][-+]?\d+|[-+]\d{3})?"
_EIG_ROW = re.compile(rf"^\s*(\d+)\s+(\d+)\s+({_FLOAT})\s+({_FLOAT})\s+({_FLOAT})\s+({_FLOAT})\s+({_FLOAT})\s*$")
_VEC_ROW = re.compile(rf"^\s*(\d+)\s+(\d+|[GSE])\s+({_FLOAT})\s+({_FLOAT})\s+({_FLOAT})\s+({_FLOAT})\s+({_FLOAT})\s+({_FLOAT})\s*$")
_SPACED_TITLE = re.compile(r"(?:[A-Z] ){4,}[A-Z]")
_MYSTRAN_VEC_START = re.compile(r"OUTPUT FOR EIGENVECTOR\s+(\d+)")
_MSC_VEC_TITLE = re.compile(r"R E A L\s+E I G E N V E C T O R\s+N O \.\s+(\d+)")
_EIGVAL_TITLE = "R E A L   E I G E N V A L U E S"


@dataclass(frozen=True)
class F06Modes:
    """Raw normal-mode tables of an F06 file.

    mode_numbers : (n_modes,) mode numbers of the eigenvalue table.
    eigenvalues : (n_modes,) omega^2 in (rad/s)^2.
    frequencies_hz : (n_modes,) the CYCLES column.
    generalized_masses, generalized_stiffnesses : (n_modes,).
    grid_ids : (n_grids,) grids of the eigenvector tables, in print order.
    eigenvectors : (n_modes, n_grids, 6) T1 T2 T3 R1 R2 R3.
    output_systems : (n_grids,) coordinate system id of each grid (MYSTRAN), -1 if not printed.
    """

    mode_numbers: np.ndarray
    eigenvalues: np.ndarray
    frequencies_hz: np.ndarray
    generalized_masses: np.ndarray
    generalized_stiffnesses: np.ndarray
    grid_ids: np.ndarray
    eigenvectors: np.ndarray
    output_systems: np.ndarray


def _f(s: str) -> float:
    s = s.replace("D", "E").replace("d", "e")
    if "E" not in s and "e" not in s and len(s) > 4 and s[-4] in "+-" and s[-3:].isdigit():
        s = s[:-4] + "E" + s[-4:]
    return float(s)


def parse_f06(path) -> F06Modes:
    """Parse the eigenvalue and eigenvector tables of an F06 file.

    Raises :class:`NastranResultError` naming the missing table ("REAL EIGENVALUES" or
    "EIGENVECTOR") or the mode whose eigenvector lacks grids.
    """
    path = Path(path)
    try:
        lines = path.read_text(errors="replace").splitlines()
    except OSError as exc:
        raise StructureError(str(path), f"cannot read F06 file: {exc}") from None

    eig: dict[int, tuple[float, float, float, float]] = {}
    vecs: dict[int, dict[int, tuple[int, list[float]]]] = {}
    in_eig = False
    current: int | None = None
    pending: int | None = None
    for line in lines:
        if _EIGVAL_TITLE in line:
            in_eig, current = True, None
            continue
        if in_eig:
            m = _EIG_ROW.match(line)
            if m:
                mode = int(m.group(1))
                lam, _rad, cyc, gm, gk = (_f(m.group(i)) for i in range(3, 8))
                eig[mode] = (lam, cyc, gm, gk)
                continue
            if line.strip() and not any(w in line.upper() for w in ("MODE", "NUMBER", "NO.", "ORDER", "MASS")):
                in_eig = False
        m = _MYSTRAN_VEC_START.search(line)
        if m:
            pending, current = int(m.group(1)), None
            continue
        if _SPACED_TITLE.search(line):
            m = _MSC_VEC_TITLE.search(line)
            if m:
                current = int(m.group(1))
            elif "E I G E N V E C T O R" in line:
                current = pending
            else:
                current = None
            continue
        if current is None:
            continue
        if line.strip().startswith("---"):
            current = None  # MYSTRAN: end of the table, MAX/MIN lines follow
            continue
        m = _VEC_ROW.match(line)
        if m:
            gid = int(m.group(1))
            sys_ = int(m.group(2)) if m.group(2).isdigit() else -1
            vecs.setdefault(current, {})[gid] = (sys_, [_f(m.group(i)) for i in range(3, 9)])

    if not eig:
        raise NastranResultError("REAL EIGENVALUES", f"table not found in {path.name} (not a normal-modes run, "
                                 "or the run stopped before the eigensolution; check its messages)")
    if not vecs:
        raise NastranResultError("EIGENVECTOR", f"table not found in {path.name}; request the mode shapes with "
                                 "DISP = ALL (or DISP(PRINT) = ALL) in the case control")
    modes = sorted(eig)
    missing = [k for k in modes if k not in vecs]
    if missing:
        raise NastranResultError("EIGENVECTOR", f"no eigenvector table for mode(s) {missing} in {path.name} "
                                 f"(found for {sorted(vecs)})")
    grid_ids = np.array(list(vecs[modes[0]].keys()), dtype=np.int64)
    phi = np.empty((len(modes), grid_ids.size, 6))
    systems = np.array([vecs[modes[0]][g][0] for g in grid_ids], dtype=np.int64)
    for k, mode in enumerate(modes):
        table = vecs[mode]
        if len(table) != grid_ids.size or any(g not in table for g in grid_ids):
            raise NastranResultError("EIGENVECTOR", f"mode {mode} in {path.name} lists {len(table)} grids, "
                                     f"mode {modes[0]} lists {grid_ids.size}")
        phi[k] = [table[g][1] for g in grid_ids]
    a = np.array([eig[k] for k in modes])
    return F06Modes(mode_numbers=np.array(modes, dtype=np.int64), eigenvalues=a[:, 0], frequencies_hz=a[:, 1],
                    generalized_masses=a[:, 2], generalized_stiffnesses=a[:, 3], grid_ids=grid_ids,
                    eigenvectors=phi, output_systems=systems)


def read_f06_modes(path, *, node_ids=None, node_xyz=None, bdf_path=None, n_modes: int | None = None,
                   length_unit: str = "m", mass_unit: str = "kg", damping_ratios=None) -> ModalModel:
    """Read a :class:`ModalModel` from an F06 file.

    Parameters
    ----------
    path : the F06 file of a SOL 103 run with DISP = ALL.
    node_ids, node_xyz : (n,) and (n, 3) grid coordinates, or
    bdf_path : the deck, whose GRID cards give them (one of the two is needed).
    n_modes : keep the first ``n_modes`` modes (default all printed).

    Frequencies are sqrt(eigenvalue)/2 pi (a non-positive eigenvalue gives a non-positive frequency,
    which :class:`ModalModel` rejects naming the mode: rigid-body modes are not accepted).
    """
    raw = parse_f06(path)
    if np.any(raw.output_systems > 0):
        g = raw.grid_ids[np.argmax(raw.output_systems > 0)]
        raise NastranResultError("EIGENVECTOR", f"grid {g} in {Path(path).name} is output in coordinate system "
                                 f"{raw.output_systems.max()}; only the basic system is supported")
    if bdf_path is not None:
        from .bdf import read_grids

        node_ids, node_xyz = read_grids(bdf_path)
    if node_ids is None or node_xyz is None:
        raise StructureError("node_xyz", "give the grid coordinates (node_ids and node_xyz) or bdf_path")
    node_ids = np.asarray(node_ids, dtype=np.int64)
    node_xyz = np.asarray(node_xyz, dtype=np.float64)
    pos = {int(g): i for i, g in enumerate(node_ids)}
    missing = [int(g) for g in raw.grid_ids if int(g) not in pos]
    if missing:
        raise StructureError("node_ids", f"grid(s) {missing[:5]} of {Path(path).name} have no coordinates")
    xyz = node_xyz[[pos[int(g)] for g in raw.grid_ids]]
    lam = raw.eigenvalues
    freq = np.sign(lam) * np.sqrt(np.abs(lam)) / (2.0 * np.pi)
    sel = slice(None) if n_modes is None else slice(0, int(n_modes))
    if n_modes is not None and n_modes > lam.size:
        raise NastranResultError("REAL EIGENVALUES", f"{n_modes} modes requested, {Path(path).name} has {lam.size}")
    return ModalModel(frequencies_hz=freq[sel], generalized_masses=raw.generalized_masses[sel],
                      mode_shapes=raw.eigenvectors[sel], node_ids=raw.grid_ids, node_xyz=xyz,
                      damping_ratios=None if damping_ratios is None else np.broadcast_to(
                          np.asarray(damping_ratios, float), (len(freq[sel]),)),
                      length_unit=length_unit, mass_unit=mass_unit, source=f"F06 {Path(path).name}")
