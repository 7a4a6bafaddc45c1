"""The project's own HDF5 form of a :class:`ModalModel` (lossless round trip).

Layout of the group (default ``/modal_model``)::

    attrs: format = "aerotsd-modal-model", format_version = 1, length_unit, mass_unit, source,
           labels (list of str), component_order = "T1 T2 T3 R1 R2 R3"
    frequencies_hz      (n_modes,)            float64, Hz
    generalized_masses  (n_modes,)            float64, mass * length^2
    damping_ratios      (n_modes,)            float64, viscous ratio zeta
    mode_shapes         (n_modes, n_nodes, 6) float64
    node_ids            (n_nodes,)            int64
    node_xyz            (n_nodes, 3)          float64, length unit
"""

from __future__ import annotations

from pathlib import Path

import h5py
import numpy as np

from .errors import StructureError
from .modal import ModalModel

__all__ = ["write_modal_hdf5", "read_modal_hdf5", "FORMAT_NAME", "FORMAT_VERSION"]

FORMAT_NAME = "aerotsd-modal-model"
FORMAT_VERSION = 1
_DATASETS = ("frequencies_hz", "generalized_masses", "damping_ratios", "mode_shapes", "node_ids", "node_xyz")


def write_modal_hdf5(model: ModalModel, path, group: str = "modal_model", mode: str = "a") -> Path:
    """Write ``model`` into ``group`` of the HDF5 file ``path`` (replacing that group if present).

    ``mode`` is the h5py file mode ("a" keeps other groups, "w" truncates the file).
    """
    path = Path(path)
    with h5py.File(path, mode) as f:
        if group in f:
            del f[group]
        g = f.create_group(group)
        g.attrs["format"] = FORMAT_NAME
        g.attrs["format_version"] = FORMAT_VERSION
        g.attrs["length_unit"] = model.length_unit
        g.attrs["mass_unit"] = model.mass_unit
        g.attrs["source"] = model.source
        g.attrs["labels"] = list(model.labels)
        g.attrs["component_order"] = "T1 T2 T3 R1 R2 R3"
        for name in _DATASETS:
            g.create_dataset(name, data=getattr(model, name))
    return path


def read_modal_hdf5(path, group: str = "modal_model") -> ModalModel:
    """Read a :class:`ModalModel` written by :func:`write_modal_hdf5`.

    Raises :class:`StructureError` naming the file, group or dataset that is missing or of
    another format; the data are validated by :class:`ModalModel` as on construction.
    """
    path = Path(path)
    try:
        f = h5py.File(path, "r")
    except OSError as exc:
        raise StructureError(str(path), f"cannot open as HDF5: {exc}") from None
    try:
        with f:
            data, attrs = _read_group(f, path, group)
    except (KeyError, RuntimeError, OSError, TypeError) as exc:     # h5py on a damaged file
        raise StructureError(str(path), f"damaged HDF5 file, cannot be read: {exc}") from None
    labels = tuple(s.decode() if isinstance(s, bytes) else str(s) for s in np.atleast_1d(attrs.get("labels", [])))
    return ModalModel(**data, length_unit=str(attrs.get("length_unit", "m")), mass_unit=str(attrs.get("mass_unit", "kg")),
                      source=str(attrs.get("source", "")), labels=labels)


def _read_group(f, path: Path, group: str):
    """(datasets, attributes) of the modal-model group; StructureError naming what is missing."""
    if group not in f:
        raise StructureError(f"{path.name}:/{group}", "group not found (not an aerotsd modal model file?)")
    g = f[group]
    fmt = g.attrs.get("format", "")
    if isinstance(fmt, bytes):
        fmt = fmt.decode()
    if fmt != FORMAT_NAME:
        raise StructureError(f"{path.name}:/{group}", f"attribute format is {fmt!r}, expected {FORMAT_NAME!r}")
    version = int(g.attrs.get("format_version", -1))
    if version > FORMAT_VERSION:
        raise StructureError(f"{path.name}:/{group}", f"format_version {version} is newer than this reader ({FORMAT_VERSION})")
    data = {}
    for name in _DATASETS:
        if name not in g:
            raise StructureError(f"{path.name}:/{group}/{name}", "dataset missing")
        data[name] = g[name][()]
    attrs = {k: (v.decode() if isinstance(v, bytes) else v) for k, v in g.attrs.items()}
    return data, attrs
