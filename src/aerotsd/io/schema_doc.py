"""The case-file reference, generated from the pydantic schemas at call time (``aerotsd schema``).

Every field of the run case (:class:`aerotsd.io.case.Case`) and of the flutter case
(:class:`aerotsd.io.flutter_case.FlutterCase`) with its dotted path, type, default, allowed range
and meaning (the field's ``description``; for fields that have none, the short notes below). A field
added to either schema appears in the next generated reference by itself. ``docs/case-reference.md``
is this output (``aerotsd schema -o docs/case-reference.md``; a test keeps it current).
"""

from __future__ import annotations

import types
import typing
from typing import Literal, Union

from pydantic import BaseModel
from pydantic_core import PydanticUndefined

__all__ = ["field_rows", "case_reference"]

#: meanings of fields whose schema has no description (the run-case classes of io/case.py)
_NOTES = {
    "Coefficients.F": "TSD coefficient F (of the phi_x phi_xx term)",
    "Coefficients.G": "TSD coefficient G (of the phi_y^2 term)",
    "Coefficients.H": "TSD coefficient H (of the phi_x phi_y term)",
    "AspectRatio.taper_ratio": "tip chord / root chord",
    "Flow.gamma": "ratio of specific heats of the TSD equation",
    "Flow.coefficients": "TSD coefficients F, G, H: nasa_ames (CAP-TSD), classical, or {F, G, H}",
    "Trapezoid.root_chord": "root chord (the length unit of the case; a flutter case: m)",
    "Trapezoid.tip_chord": "tip chord (same unit)",
    "Trapezoid.semispan": "semispan, root to tip (same unit)",
    "Trapezoid.sweep_le_deg": "leading-edge sweep, deg",
    "AspectRatio.sweep_le_deg": "leading-edge sweep, deg",
    "AspectRatio.root_chord": "root chord (the length unit of the case)",
    "Stations.y": "spanwise stations from the root (same unit as the chords)",
    "Stations.x_le": "leading-edge x at each station (x aft)",
    "Stations.chord": "chord at each station",
    "ControlSurfaceSpec.name": "name used by run.motion.control",
    "ControlSurfaceSpec.hinge_fraction": "hinge line as a chord fraction, or (inboard, outboard) fractions",
    "ControlSurfaceSpec.y_start": "inboard end, span coordinate (the case's length unit)",
    "ControlSurfaceSpec.y_end": "outboard end",
    "Geometry.planform": "agard445, f5, or a Trapezoid / AspectRatio / Stations mapping; the root (y = 0) is a "
                         "symmetry plane (a wall) unless block.faces says otherwise",
    "Geometry.section": "airfoil: 'flat plate', 'NACA 0012' (4-digit), 'NACA 65A004', 'biconvex 0.05', or a table",
    "Geometry.tip_section": "tip airfoil (linear blend from the root); default: the root's",
    "Geometry.twist_deg": "(root, tip) twist, deg, nose up",
    "Geometry.incidence_deg": "incidence of the whole wing, deg, nose up",
    "Geometry.control_surfaces": "control surfaces (hinged trailing-edge flaps)",
    "Geometry.quasi_2d": "one spanwise cell with symmetry on both sides (2-D verification)",
    "Grid.n_chord": "cells along the chord on the wing",
    "Grid.cluster_le": "leading-edge clustering of the chordwise cells (0 uniform)",
    "Grid.cluster_te": "trailing-edge clustering",
    "Grid.x_upstream": "far field ahead of the leading edge, root chords",
    "Grid.x_downstream": "far field behind the trailing edge, root chords",
    "Grid.stretch_x": "cell growth factor off the wing in x",
    "Grid.n_span": "cells along the span on the wing",
    "Grid.cluster_tip": "tip clustering of the spanwise cells",
    "Grid.y_outboard": "far field beyond the tip, root chords",
    "Grid.stretch_y": "cell growth factor beyond the tip",
    "Grid.dz0": "first vertical cell above the wing plane, root chords",
    "Grid.z_far": "far field above and below, root chords",
    "Grid.stretch_z": "cell growth factor in z",
    "Block.orientation": "horizontal (span along y) or vertical (span along z, a fin)",
    "Block.faces": "boundary condition per face (xmin ... zmax): farfield, symmetry or antisymmetry; default: "
                   "symmetry at ymin (the root), farfield elsewhere",
    "SteadyRun.max_iter": "iterations of the steady solve, at most",
    "Motion.kind": "pitch, plunge or control (hinge rotation)",
    "Motion.law": "sinusoidal, or step (a smoothed step)",
    "Motion.control": "the control surface (geometry.control_surfaces name) of kind control",
    "Motion.mean_deg": "mean pitch or hinge angle, deg",
    "Run.kind": "steady, or forced (motion)",
    "Run.steady": "controls of the steady solve (also the start of a forced run)",
    "Run.motion": "the forced motion (kind forced)",
    "Run.time_order": "1 BDF1, 2 BDF2",
    "Run.steps_per_cycle": "time steps per motion cycle (sinusoidal law)",
    "Run.cycles": "motion cycles computed",
    "Run.harmonic_cycles": "last cycles used for the first harmonics",
    "Run.max_inner": "internal (Newton) iterations per time step, at most",
    "Run.inner_tol": "internal iterations: relative drop of the residual",
    "Case.name": "case name (the default output folder); no path separators",
    "Case.flow": "free stream",
    "Case.geometry": "the lifting surface",
    "Case.grid": "the sheared grid",
    "Case.block": "the block's orientation and face conditions",
    "Case.run": "what is run",
    "Case.output": "plots and sections",
    "FlutterCase.name": "case name (the default output folder); no path separators",
    "FlutterCase.geometry": "the lifting surface; lengths in metres",
    "FlutterCase.grid": "the sheared grid (run-case Grid)",
    "FlutterCase.block": "the block's orientation and face conditions",
    "FlutterCase.flow": "free stream apart from the Mach number (per point)",
    "FlutterCase.steady": "the steady solve at each Mach number (run-case SteadyRun)",
    "FlutterCase.structure": "the modal model; only the normal (z) displacement of a mode is splined to the "
                             "wing, and its nodes must lie within 0.1 root chord of the planform",
    "FlutterCase.flutter": "points and search controls",
    "FlutterCase.output": "plots and their title",
    "StructureSpec.source": "cupydo, agard_plate, or a modes file relative to the case: .h5/.hdf5, .csv, .f06",
    "StructureSpec.x0": "structural x of the root leading edge, m (default: the planform's)",
}

_HEADER = """# Case-file reference

Generated from the pydantic schemas by `aerotsd schema` (`aerotsd.io.schema_doc`); do not edit by
hand. Regenerate with `aerotsd schema -o docs/case-reference.md`.

A case file is YAML. Unknown keys, values out of range and missing required fields stop the run
before any work with an error naming the field (`flutter.points.0.density: ...`). Paths below are
dotted (`a.b.c`); `[]` marks the items of a list (`flutter.points[].mach`); a field whose type is
one of several mappings (`geometry.planform`) lists the fields of each. Units: a run case is
dimensionless in root chords (lengths may be given in any unit: the solver scales by the root
chord); a flutter case's geometry, modes and reference lengths are metres, masses kg, densities
kg/m^3, speeds m/s, frequencies Hz, altitudes m (geometric, ISA 1976), angles deg. Time is in
c_r/U where named so.
"""


def _type_name(tp) -> str:
    origin = typing.get_origin(tp)
    args = typing.get_args(tp)
    if tp is type(None):
        return "null"
    if origin is Literal:
        return " / ".join(repr(a) for a in args)
    if origin in (Union, types.UnionType):
        return " or ".join(_type_name(a) for a in args)
    if origin in (list, tuple, dict):
        inner = ", ".join(_type_name(a) for a in args if a is not Ellipsis)
        return f"{origin.__name__}[{inner}]"
    return getattr(tp, "__name__", str(tp))


def _models_in(tp) -> list[tuple[type, bool]]:
    """(model class, inside a list) of every pydantic model in an annotation."""
    origin = typing.get_origin(tp)
    if isinstance(tp, type) and issubclass(tp, BaseModel):
        return [(tp, False)]
    out = []
    for a in typing.get_args(tp):
        for m, inlist in _models_in(a):
            out.append((m, inlist or origin is list))
    return out


def _range(info) -> str:
    parts = []
    for m in info.metadata:
        for attr, sym in (("gt", ">"), ("ge", ">="), ("lt", "<"), ("le", "<=")):
            v = getattr(m, attr, None)
            if v is not None:
                parts.append(f"{sym} {v}")
    return ", ".join(parts)


def _default(info) -> str:
    if info.is_required():
        return "required"
    d = info.default
    if d is PydanticUndefined:
        d = info.default_factory() if info.default_factory else None
    if isinstance(d, BaseModel):
        return "(section defaults)"
    return "null" if d is None else repr(d)


def field_rows(model: type[BaseModel], prefix: str = "") -> list[dict]:
    """Rows (path, type, default, range, meaning) of every field of ``model``, nested models
    expanded (a union of models: each alternative's fields, its class named in the type)."""
    rows = []
    for name, info in model.model_fields.items():
        path = f"{prefix}{name}"
        meaning = info.description or _NOTES.get(f"{model.__name__}.{name}", "")
        rows.append(dict(path=path, type=_type_name(info.annotation), default=_default(info), range=_range(info),
                         meaning=meaning))
        for sub, inlist in _models_in(info.annotation):
            sub_rows = field_rows(sub, f"{path}[]." if inlist else f"{path}.")
            for r in sub_rows:
                if len(_models_in(info.annotation)) > 1:
                    r["type"] = f"{r['type']} ({sub.__name__})"
            rows.extend(sub_rows)
    return rows


def _table(rows) -> str:
    out = ["| field | type | default | allowed | meaning |", "|---|---|---|---|---|"]
    for r in rows:
        cells = [f"`{r['path']}`", r["type"], r["default"], r["range"], r["meaning"]]
        out.append("| " + " | ".join(str(c).replace("|", "\\|").replace("\n", " ") for c in cells) + " |")
    return "\n".join(out)


def case_reference() -> str:
    """The Markdown reference of both case schemas, from the classes as they are now."""
    from .case import Case
    from .flutter_case import FlutterCase

    return (_HEADER + "\n## Run case (`aerotsd run CASE.yaml`)\n\n" + _table(field_rows(Case))
            + "\n\n## Flutter case (`aerotsd flutter CASE.yaml`)\n\n" + (FlutterCase.__doc__ or "").strip()
            + "\n\n" + _table(field_rows(FlutterCase)) + "\n")


if __name__ == "__main__":
    print(case_reference(), end="")
