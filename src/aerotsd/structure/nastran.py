"""NASTRAN OP2 results through pyNastran: the ONE module that imports pyNastran (lazily).

pyNastran is an optional extra (``pip install aerotsd[nastran]``). pyNastran 1.4.1 pins
``numpy < 2``; installed with ``--no-deps`` its OP2 reader works under numpy 2.0-2.3 (with
deprecation warnings) but fails to import under numpy >= 2.4 (``np.in1d`` and ``np.chararray``
were removed from the numpy namespace). When pyNastran is missing or broken, this module raises
:class:`OptionalDependencyError` saying so; the F06 reader (:mod:`.f06`) needs no extra package
and is what the MYSTRAN driver uses; :mod:`.op2` reads the eigenvector tables of simple OP2
files without pyNastran (``aerotsd.structure.read_op2_modes`` uses it by default, and this module
with ``engine="pynastran"``).

Tables used: eigenvectors (OUGV1 / BOUGV1), eigenvalues with generalized masses (LAMA), grid
geometry (GEOM1) if the file has it. MYSTRAN's OP2 has OUGV1 only (single precision): pass
``generalized_masses`` (MYSTRAN normalises to M_g = 1) and the grids (``bdf_path``).
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from .errors import NastranResultError, OptionalDependencyError, StructureError
from .modal import ModalModel

__all__ = ["read_op2_modes", "import_pynastran_op2"]

_HINT = ("Reading OP2 files needs pyNastran: `pip install aerotsd[nastran]` (pyNastran 1.4 requires numpy < 2, "
         "so use a separate environment), or read the F06 file instead with aerotsd.structure.read_f06_modes.")


def import_pynastran_op2():
    """Return pyNastran's ``read_op2_geom`` function, or raise OptionalDependencyError."""
    try:
        from pyNastran.op2.op2_geom import read_op2_geom
    except ImportError as exc:
        raise OptionalDependencyError(f"pyNastran is not installed ({exc}). {_HINT}") from None
    except AttributeError as exc:  # pyNastran 1.4 under numpy >= 2.4
        raise OptionalDependencyError(f"pyNastran is installed but does not work with numpy {np.__version__} "
                                      f"({exc}). {_HINT}") from None
    return read_op2_geom


def read_op2_modes(path, *, generalized_masses=None, node_ids=None, node_xyz=None, bdf_path=None,
                   subcase: int | None = None, n_modes: int | None = None, length_unit: str = "m",
                   mass_unit: str = "kg") -> ModalModel:
    """Read normal modes from a NASTRAN/MYSTRAN OP2 file with pyNastran.

    Parameters
    ----------
    path : OP2 file of a SOL 103 run (``PARAM,POST,-1`` and ``DISP(PLOT) = ALL``).
    generalized_masses : (n_modes,) used when the file has no LAMA table.
    node_ids, node_xyz or bdf_path : grid coordinates when the file has no GEOM1 table.
    subcase : which subcase (default: the first with eigenvectors).

    Raises :class:`NastranResultError` naming a missing table (OUGV1/BOUGV1, LAMA, GEOM1),
    :class:`OptionalDependencyError` without a working pyNastran.
    """
    read_op2_geom = import_pynastran_op2()
    path = Path(path)
    if not path.is_file():
        raise StructureError(str(path), "OP2 file not found")
    try:
        op2 = read_op2_geom(str(path), debug=None, build_dataframe=False)
    except Exception as exc:  # pyNastran raises many types on malformed files
        raise NastranResultError("OP2", f"pyNastran could not read {path.name}: {type(exc).__name__}: {exc}") from None
    if not op2.eigenvectors:
        raise NastranResultError("OUGV1/BOUGV1", f"no eigenvector table in {path.name} (request DISP(PLOT) = ALL "
                                 "with PARAM,POST,-1 in a SOL 103 run)")
    key = subcase if subcase is not None else sorted(op2.eigenvectors)[0]
    if key not in op2.eigenvectors:
        raise NastranResultError("OUGV1/BOUGV1", f"no eigenvectors for subcase {key} in {path.name}; "
                                 f"found {sorted(op2.eigenvectors)}")
    ev = op2.eigenvectors[key]
    phi = np.asarray(ev.data, dtype=np.float64)                  # (n_modes, n_nodes, 6)
    gids = np.asarray(ev.node_gridtype[:, 0], dtype=np.int64)
    lam = np.asarray(ev.eigns, dtype=np.float64)
    if op2.eigenvalues:
        lama = next(iter(op2.eigenvalues.values()))
        gm = np.asarray(lama.generalized_mass, dtype=np.float64)
        lam = np.asarray(lama.eigenvalues, dtype=np.float64)
    elif generalized_masses is not None:
        gm = np.broadcast_to(np.asarray(generalized_masses, dtype=np.float64), lam.shape).copy()
    else:
        raise NastranResultError("LAMA", f"no eigenvalue table in {path.name} (MYSTRAN writes none): "
                                 "pass generalized_masses (MYSTRAN normalises to 1) or read the F06")
    if getattr(op2, "nodes", None):
        ids_all = np.array(sorted(op2.nodes), dtype=np.int64)
        xyz_all = np.array([op2.nodes[i].get_position() for i in ids_all], dtype=np.float64)
    elif bdf_path is not None:
        from .bdf import read_grids

        ids_all, xyz_all = read_grids(bdf_path)
    elif node_ids is not None and node_xyz is not None:
        ids_all, xyz_all = np.asarray(node_ids, np.int64), np.asarray(node_xyz, np.float64)
    else:
        raise NastranResultError("GEOM1", f"no grid geometry in {path.name}: pass bdf_path or node_ids/node_xyz")
    pos = {int(g): i for i, g in enumerate(ids_all)}
    missing = [int(g) for g in gids if int(g) not in pos]
    if missing:
        raise StructureError("node_ids", f"grid(s) {missing[:5]} of {path.name} have no coordinates")
    n = lam.size if n_modes is None else int(n_modes)
    freq = np.sign(lam) * np.sqrt(np.abs(lam)) / (2.0 * np.pi)
    return ModalModel(frequencies_hz=freq[:n], generalized_masses=gm[:n], mode_shapes=phi[:n], node_ids=gids,
                      node_xyz=xyz_all[[pos[int(g)] for g in gids]], length_unit=length_unit, mass_unit=mass_unit,
                      source=f"OP2 {path.name} (pyNastran)")
