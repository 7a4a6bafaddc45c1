"""Plain-CSV mode shapes (the layout of ``data/agard445/cupydo_agard_modes.csv``).

Layout: one header line, then one row per node::

    node_id, x, y, z, dX_mode1, dY_mode1, dZ_mode1, dX_mode2, ...

Translations only: the rotations R1 R2 R3 of the resulting model are set to 0 (stated in its
``source``). The file carries no generalized masses: pass them, and either the frequencies or the
generalized stiffnesses (e.g. from the report that published the modes).
"""

from __future__ import annotations

import csv
from pathlib import Path

import numpy as np

from .errors import ModalDataError, StructureError
from .modal import ModalModel

__all__ = ["read_modes_csv", "write_modes_csv"]


def read_modes_csv(path, *, generalized_masses, frequencies_hz=None, generalized_stiffnesses=None,
                   damping_ratios=None, length_unit: str = "m", mass_unit: str = "kg",
                   source: str | None = None) -> ModalModel:
    """Read node coordinates and translational mode shapes from a CSV file.

    Parameters
    ----------
    path : CSV file (header line, then ``id, x, y, z`` and 3 columns per mode).
    generalized_masses : (n_modes,) M_g of the modes as scaled in the file.
    frequencies_hz or generalized_stiffnesses : (n_modes,) exactly one of them.
    damping_ratios : (n_modes,) or scalar zeta, default 0.

    Returns a :class:`ModalModel` with ``mode_shapes[:, :, 3:] = 0``.
    Raises :class:`StructureError` naming the file, line and column on malformed input.
    """
    path = Path(path)
    if (frequencies_hz is None) == (generalized_stiffnesses is None):
        raise ModalDataError("frequencies_hz", "give exactly one of frequencies_hz or generalized_stiffnesses")
    try:
        with path.open(newline="") as fh:
            rows = [r for r in csv.reader(fh, skipinitialspace=True) if r and not r[0].lstrip().startswith("#")]
    except OSError as exc:
        raise StructureError(str(path), f"cannot read CSV file: {exc}") from None
    except UnicodeDecodeError as exc:
        raise StructureError(str(path), f"not a text file: undecodable byte at offset {exc.start}") from None
    except csv.Error as exc:
        raise StructureError(str(path), f"not a readable CSV file: {exc}") from None
    if len(rows) < 2:
        raise StructureError(str(path), "CSV file needs a header line and at least one node row")
    header, body = rows[0], rows[1:]
    ncol = len(header)
    if ncol < 7 or (ncol - 4) % 3:
        raise StructureError(str(path), f"header has {ncol} columns; expected id, x, y, z and 3 per mode")
    data = np.empty((len(body), ncol))
    for i, row in enumerate(body):
        if len(row) != ncol:
            raise StructureError(str(path), f"line {i + 2} has {len(row)} columns, header has {ncol}")
        try:
            data[i] = [float(v) for v in row]
        except ValueError:
            bad = next(j for j, v in enumerate(row) if not _is_float(v))
            raise StructureError(str(path), f"line {i + 2}, column {bad + 1} ({header[bad]!r}): "
                                 f"not a number: {row[bad]!r}") from None
    n_modes = (ncol - 4) // 3
    phi = np.zeros((n_modes, len(body), 6))
    for k in range(n_modes):
        phi[k, :, :3] = data[:, 4 + 3 * k:7 + 3 * k]
    kw = dict(mode_shapes=phi, node_ids=data[:, 0], node_xyz=data[:, 1:4], damping_ratios=damping_ratios,
              length_unit=length_unit, mass_unit=mass_unit,
              source=source or f"CSV {path.name} (translations only; rotations set to 0)")
    if frequencies_hz is None:
        return ModalModel.from_stiffness(generalized_masses, generalized_stiffnesses, **kw)
    return ModalModel(frequencies_hz=frequencies_hz, generalized_masses=generalized_masses, **kw)


def write_modes_csv(model: ModalModel, path) -> Path:
    """Write the translations of ``model`` in the layout read by :func:`read_modes_csv`."""
    path = Path(path)
    header = ["node_id", "x", "y", "z"] + [f"d{c}_mode{k + 1}" for k in range(model.n_modes) for c in "XYZ"]
    with path.open("w", newline="") as fh:
        w = csv.writer(fh)
        w.writerow(header)
        for j in range(model.n_nodes):
            vals = [int(model.node_ids[j])] + [repr(float(v)) for v in model.node_xyz[j]]
            vals += [repr(float(v)) for k in range(model.n_modes) for v in model.mode_shapes[k, j, :3]]
            w.writerow(vals)
    return path


def _is_float(s: str) -> bool:
    try:
        float(s)
        return True
    except ValueError:
        return False
