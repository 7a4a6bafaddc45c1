"""A minimal NASTRAN bulk-data reader: the GRID cards only (ids and coordinates).

MYSTRAN's F06 output carries no grid coordinates, so :func:`aerotsd.structure.mystran.compute_modes`
takes them from the deck. Small-field (8 columns), large-field (``GRID*``, 16 columns, continuation
``*``) and free-field (comma separated) cards are read; ``INCLUDE`` files are followed relative to
the including file; NASTRAN's shorthand reals (``1.5-3`` = 1.5e-3) are understood.
Coordinates must be in the basic system (CP blank or 0) and displacements output in it (CD blank
or 0); other systems raise :class:`StructureError` naming the grid (not supported here).
"""

from __future__ import annotations

import re
from pathlib import Path

import numpy as np

from .errors import StructureError

__all__ = ["read_grids", "nastran_float"]

_SHORT_EXP = re.compile(r"^([-+]?(?:\d+\.?\d*|\.\d+))([-+]\d+)$")


def nastran_float(text: str, default: float = 0.0) -> float:
    """Parse a NASTRAN real field ("1.5", "1.5E-3", "1.5D-3", "1.5-3"); blank -> ``default``."""
    s = text.strip().upper().replace("D", "E")
    if not s:
        return default
    m = _SHORT_EXP.match(s)
    if m:
        s = f"{m.group(1)}E{m.group(2)}"
    return float(s)


def _fields_small(line: str) -> list[str]:
    line = line.rstrip("\n")[:72]
    return [line[i:i + 8] for i in range(0, max(len(line), 8), 8)]


def _fields_large(line: str) -> list[str]:
    line = line.rstrip("\n")[:72]
    head = line[:8]
    body = line[8:]
    return [head] + [body[i:i + 16] for i in range(0, len(body), 16)]


def _bulk_lines(path: Path, seen: set):
    """Yield (path, line_no, text) of the bulk-data section, following INCLUDE."""
    path = path.resolve()
    if path in seen:
        raise StructureError(str(path), "INCLUDE loop")
    seen.add(path)
    try:
        text = path.read_text(errors="replace").splitlines()
    except OSError as exc:
        raise StructureError(str(path), f"cannot read deck: {exc}") from None
    has_begin = any(t.strip().upper().startswith("BEGIN") and "BULK" in t.upper() for t in text)
    in_bulk = not has_begin  # an included file holds bulk data only
    for i, raw in enumerate(text, start=1):
        line = raw.split("$", 1)[0].rstrip()
        up = line.strip().upper()
        if not in_bulk:
            if up.startswith("BEGIN") and "BULK" in up:
                in_bulk = True
            continue
        if up.startswith("ENDDATA"):
            return
        if up.startswith("INCLUDE"):
            name = line.strip()[7:].strip().strip("'\"")
            yield from _bulk_lines((path.parent / name), seen)
            continue
        if up:
            yield path, i, line


def read_grids(bdf_path) -> tuple[np.ndarray, np.ndarray]:
    """Read the GRID cards of a bulk-data deck.

    Returns ``(node_ids[n], node_xyz[n, 3])`` sorted by id, coordinates in the deck's length unit.
    Raises :class:`StructureError` for a grid with CP or CD != 0, a repeated id, or an unreadable
    field (naming the file, line and field).
    """
    lines = list(_bulk_lines(Path(bdf_path), set()))
    ids: dict[int, tuple[float, float, float]] = {}
    k = 0
    while k < len(lines):
        path, lno, line = lines[k]
        k += 1
        name = line.split(",", 1)[0][:8].strip().upper()
        if name not in ("GRID", "GRID*"):
            continue
        if "," in line:
            fields = [f.strip() for f in line.split(",")]
            # a free-field continuation starts with '+' or ',' on the next line
            while k < len(lines) and lines[k][2].lstrip()[:1] in ("+", "*", ",") and len(fields) < 9:
                fields += [f.strip() for f in lines[k][2].split(",")[1:]]
                k += 1
        elif name == "GRID*" or line[:8].strip().endswith("*"):
            fields = _fields_large(line)[:5]
            if k < len(lines) and lines[k][2][:1] == "*":
                fields += _fields_large(lines[k][2])[1:5]
                k += 1
        else:
            fields = _fields_small(line)
        fields = [f.strip() for f in fields] + [""] * 9
        where = f"{path.name}, line {lno}"
        try:
            gid = int(fields[1])
            cp = int(fields[2] or 0)
            xyz = tuple(nastran_float(fields[j]) for j in (3, 4, 5))
            cd = int(fields[6] or 0)
        except ValueError:
            raise StructureError(where, f"cannot read GRID card: {line.strip()!r}") from None
        if cp != 0 or cd != 0:
            raise StructureError(where, f"GRID {gid} uses coordinate system CP={cp}, CD={cd}; only the basic "
                                 "system (0 or blank) is supported by aerotsd's deck reader")
        if gid in ids:
            raise StructureError(where, f"GRID {gid} defined twice")
        ids[gid] = xyz
    if not ids:
        raise StructureError(str(bdf_path), "no GRID cards found in the bulk data")
    order = sorted(ids)
    return np.array(order, dtype=np.int64), np.array([ids[i] for i in order], dtype=np.float64)
