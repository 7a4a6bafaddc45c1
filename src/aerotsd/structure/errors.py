"""Error types of :mod:`aerotsd.structure`.

All input and result problems raise a :class:`StructureError` (a :class:`ValueError`) whose
message names the field, mode, node, file or table concerned; a failing external solver raises
:class:`MystranError`; a missing optional package raises :class:`OptionalDependencyError`.
"""

from __future__ import annotations

__all__ = [
    "StructureError",
    "ModalDataError",
    "NastranResultError",
    "MystranError",
    "OptionalDependencyError",
]


class StructureError(ValueError):
    """Invalid structural input or result file.

    ``field`` names the offending input (a dataclass field, a file, a table);
    the message is ``"<field>: <what is wrong, where>"``.
    """

    def __init__(self, field: str, message: str):
        self.field = field
        self.message = message
        super().__init__(f"{field}: {message}")


class ModalDataError(StructureError):
    """A modal model with NaN, non-positive frequency or mass, or inconsistent shapes."""


class NastranResultError(StructureError):
    """A NASTRAN/MYSTRAN result file (F06, OP2) that lacks a table or cannot be parsed.

    ``field`` is the table name (e.g. ``"EIGENVECTOR"``, ``"LAMA"``, ``"OUGV1"``).
    """


class MystranError(RuntimeError):
    """MYSTRAN failed: non-zero exit, time-out, or a fatal message in its output.

    ``mystran_message`` holds MYSTRAN's own text (fatal lines of its F06/ERR file or stderr).
    """

    def __init__(self, message: str, mystran_message: str = "", workdir: str | None = None):
        self.mystran_message = mystran_message
        self.workdir = workdir
        full = message
        if mystran_message:
            full += "\nMYSTRAN said:\n" + mystran_message
        if workdir:
            full += f"\n(run folder kept: {workdir})"
        super().__init__(full)


class OptionalDependencyError(ImportError):
    """An optional package (pyNastran, mystran) is not installed; the message says how to get it."""
