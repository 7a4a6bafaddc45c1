"""aerotsd.structure: modal model, readers/writers, MYSTRAN driver, the AGARD 445.6 plate deck.

Units and sign conventions: see README.md in this folder.
"""

from .csv_io import read_modes_csv, write_modes_csv
from .errors import (ModalDataError, MystranError, NastranResultError, OptionalDependencyError,
                     StructureError)
from .f06 import parse_f06, read_f06_modes
from .hdf5_io import read_modal_hdf5, write_modal_hdf5
from .mac import interpolate_on_planform, mac_matrix
from .modal import COMPONENTS, ModalModel
from .mystran import compute_modes, find_mystran, mystran_available, run_mystran
from .op2 import read_op2_modes

__all__ = [
    "ModalModel", "COMPONENTS",
    "StructureError", "ModalDataError", "NastranResultError", "MystranError", "OptionalDependencyError",
    "read_modes_csv", "write_modes_csv", "read_modal_hdf5", "write_modal_hdf5",
    "parse_f06", "read_f06_modes", "read_op2_modes",
    "compute_modes", "run_mystran", "find_mystran", "mystran_available",
    "mac_matrix", "interpolate_on_planform",
]
