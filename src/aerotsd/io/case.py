"""Case files: YAML validated by pydantic; every error names the field and what is allowed."""

from __future__ import annotations

import math
from pathlib import Path
from typing import Literal

import yaml
from pydantic import BaseModel, ConfigDict, Field, ValidationError, field_validator, model_validator


class CaseError(ValueError):
    """A case file that cannot be run; the message names the field(s)."""


class _Model(BaseModel):
    model_config = ConfigDict(extra="forbid", frozen=True)


class Coefficients(_Model):
    F: float
    G: float
    H: float


class Flow(_Model):
    mach: float = Field(gt=0.0, lt=2.0, description="free-stream Mach number")
    alpha_deg: float = Field(0.0, ge=-10.0, le=10.0, description="angle of attack (small disturbance)")
    beta_deg: float = Field(0.0, ge=-10.0, le=10.0, description="sideslip, positive with the wind from the "
                                                               "right (+y): the incidence of vertical surfaces")
    gamma: float = Field(1.4, gt=1.0, lt=2.0)
    coefficients: Literal["nasa_ames", "classical"] | Coefficients = "nasa_ames"


#: smallest tip chord and semispan as a fraction of the root chord (smaller ones make coincident grid
#: faces: a fuzzed tip_chord of 1e-300 was accepted and divided by zero in the grid set-up)
MIN_PLANFORM_RATIO = 1e-3


class Trapezoid(_Model):
    root_chord: float = Field(gt=0.0)
    tip_chord: float = Field(gt=0.0, description="at least 1e-3 root chords (crop a pointed tip)")
    semispan: float = Field(gt=0.0, description="at least 1e-3 root chords")
    sweep_le_deg: float = Field(0.0, gt=-80.0, lt=80.0)

    @field_validator("tip_chord", "semispan")
    @classmethod
    def _not_vanishing(cls, v, info):
        c = info.data.get("root_chord")
        if c is not None and v < MIN_PLANFORM_RATIO * c:
            raise ValueError(f"must be at least {MIN_PLANFORM_RATIO:g} of root_chord ({c:g}), got {v:g}")
        return v


class AspectRatio(_Model):
    aspect_ratio: float = Field(gt=0.0, description="full-span aspect ratio")
    taper_ratio: float = Field(ge=MIN_PLANFORM_RATIO, le=1.0)
    sweep_le_deg: float = Field(0.0, gt=-80.0, lt=80.0)
    root_chord: float = Field(1.0, gt=0.0)


class Stations(_Model):
    y: list[float]
    x_le: list[float]
    chord: list[float]


class ControlSurfaceSpec(_Model):
    name: str
    hinge_fraction: float | tuple[float, float]
    y_start: float
    y_end: float
    deflection_deg: float = Field(0.0, ge=-30.0, le=30.0, description="static hinge rotation, TE down")


class _SurfaceShape(_Model):
    """Planform, sections, twist and control surfaces of one lifting surface."""

    planform: Literal["agard445", "f5"] | Trapezoid | AspectRatio | Stations = Field(
        description="agard445, f5, or a form: trapezoid (root_chord, tip_chord, semispan, sweep_le_deg), "
                    "aspect ratio (aspect_ratio, taper_ratio, sweep_le_deg, root_chord) or stations (y, x_le, chord)")
    section: str | dict = Field("flat plate", description="root section (e.g. 'NACA 0012', 'biconvex 5%', a table)")
    tip_section: str | dict | None = Field(None, description="tip section; thickness and camber blend linearly")
    twist_deg: tuple[float, float] = Field((0.0, 0.0), description="twist at root and tip, deg, nose up")
    incidence_deg: float = Field(0.0, description="incidence added to the twist, deg, nose up")
    control_surfaces: list[ControlSurfaceSpec] = Field([], description="control surfaces (hinge, span range)")


class Geometry(_SurfaceShape):
    quasi_2d: bool = False


class Grid(_Model):
    n_chord: int = Field(40, ge=4, le=1000)
    cluster_le: float = Field(0.5, ge=0.0, le=1.0)
    cluster_te: float = Field(0.3, ge=0.0, le=1.0)
    x_upstream: float = Field(10.0, ge=0.1, description="root chords (as every grid length)")
    x_downstream: float = Field(15.0, ge=0.1)
    stretch_x: float = Field(1.15, ge=1.0, le=1.5)
    n_span: int = Field(16, ge=1, le=500)
    cluster_tip: float = Field(0.3, ge=0.0, le=1.0)
    y_outboard: float = Field(1.5, ge=0.1)
    stretch_y: float = Field(1.15, ge=1.0, le=1.5)
    dz0: float = Field(0.02, ge=1e-4)
    z_far: float = Field(10.0, ge=0.1)
    stretch_z: float = Field(1.15, ge=1.0, le=1.5)
    tip_blend: float | None = Field(None, ge=1e-3, description="length over which the sheared mapping blends to "
                                    "constants beyond each tip (root chords); default max(tip chord, 0.3 block span)")


FaceName = Literal["xmin", "xmax", "ymin", "ymax", "zmin", "zmax"]


class Block(_Model):
    orientation: Literal["horizontal", "vertical"] = "horizontal"
    faces: dict[FaceName, Literal["farfield", "symmetry", "antisymmetry"]] = {}


class SurfaceSpec(_SurfaceShape):
    """A lifting surface of a block, placed in the block's plane (lengths in case units)."""

    name: str = Field(description="unique name across the case (loads, plots, modes refer to it)")
    root: tuple[float, float] = Field((0.0, 0.0), description="block (x, y_b) of the root leading edge")
    side: Literal["right", "left"] = Field("right", description="right: spans toward +y_b; left: toward -y_b "
                                                                 "(a mirror image)")
    n_span: int | None = Field(None, ge=1, le=500, description="span cells on this surface (default: a share "
                                                               "of the block grid's n_span by span)")
    pivot: float | None = Field(None, ge=0.0, le=1.0, description="all-moving surface: pivot axis at this "
                                                                  "fraction of the root chord, along y_b")
    sections: list[float] | None = Field(None, description="span fractions (root 0, tip 1) for Cp plots")


class BlockSpec(_Model):
    """One TSD block: orientation, origin in the global frame, grid, face kinds, surfaces."""

    name: str = Field(description="block name (interfaces and results refer to it)")
    orientation: Literal["horizontal", "vertical"] = Field("horizontal", description="horizontal: y_b = y, z_b = z; "
                                                                                     "vertical: y_b = z, z_b = -y")
    origin: tuple[float, float, float] = Field((0.0, 0.0, 0.0), description="global position of the block "
                                                                            "origin (case length units)")
    surfaces: list[SurfaceSpec] = Field([], description="lifting surfaces in the block's plane (none: an "
                                                         "empty block, whose grid follows `mapping`)")
    mapping: SurfaceSpec | None = Field(None, description="empty block: the planform its sheared grid follows "
                                                          "(no surface is made of it)")
    grid: Grid = Field(Grid(), description="the block's sheared grid (distances in root chords)")
    faces: dict[FaceName, Literal["farfield", "symmetry", "antisymmetry", "interface"]] = Field(
        {}, description="boundary kind of each face (default: ymin symmetry, others far field; interfaces set theirs)")
    y_inboard: float | None = Field(None, ge=0.0, description="far-field extension below the lowest surface "
                                                              "edge, in spans (default: y_outboard when the "
                                                              "ymin face is not symmetry or interface, else 0)")

    @field_validator("name")
    @classmethod
    def _name(cls, v):
        if not v or "." in v or "/" in v:
            raise ValueError("must be a non-empty name without '.' or '/'")
        return v

    @model_validator(mode="after")
    def _surfaces_or_mapping(self):
        if bool(self.surfaces) == (self.mapping is not None):
            raise ValueError(f"block '{self.name}': give surfaces, or (an empty block) a mapping, not both or neither")
        return self


class InterfaceSpec(_Model):
    """Two faces ``block.face`` sharing one plane; each block's ghost plane is filled from the other."""

    faces: tuple[str, str] = Field(description="the two faces, 'block.face' each (e.g. horizontal.zmax)")
    methods: tuple[Literal["auto", "akima760", "akima526"], Literal["auto", "akima760", "akima526"]] = Field(
        ("auto", "auto"), description="method filling the first / second face's ghost plane; auto: 760 for a "
                                      "rectangular donor plane, else 526")
    margin: int = Field(1, ge=0, le=5, description="receivers must lie this many donor cells inside the "
                                                   "donor plane; outside, the face is far field")
    weight_reuse: int = Field(12, ge=1, le=100, description="760 ghost planes: exchanges that use one set of "
                              "Akima's data-dependent derivative weights, recomputed at the first exchange of "
                              "every time step and then every weight_reuse exchanges (1: the method as "
                              "published at every exchange). In between the exchange is linear in the donor "
                              "values and about four times cheaper; a converged steady state is the same, a "
                              "forced response changes by about 2e-4 (tests/verification/test_weight_reuse.py)")

    @field_validator("faces")
    @classmethod
    def _faces(cls, v):
        for f in v:
            parts = f.split(".")
            if len(parts) != 2 or parts[1] not in ("xmin", "xmax", "ymin", "ymax", "zmin", "zmax"):
                raise ValueError(f"'{f}': must be 'block.face' with face one of xmin, xmax, ymin, ymax, zmin, zmax")
        return v


class Reference(_Model):
    chord: float | None = Field(None, gt=0.0, description="reference length c_r (default: the root chord "
                                                          "of the first surface)")
    area: float | None = Field(None, gt=0.0, description="reference area for CL (default: the surfaces' area)")


class SteadyRun(_Model):
    max_iter: int = Field(3000, ge=1)
    tol: float = Field(1e-5, gt=0.0, lt=1.0, description="relative drop of the RMS residual")
    s_max: float | None = Field(None, gt=0.0, description="largest pseudo step s = J dt^2/A; default 1000 M^2 in [10, 400]")
    method: Literal["auto", "pseudo", "time"] = Field(
        "auto", description="pseudo-time iteration or time marching to the steady state; auto: time for M >= 1")
    time_step: float = Field(0.5, gt=0.0, le=5.0, description="method time: physical step in c_r/U")
    inner: int = Field(12, ge=1, le=100, description="method time: internal iterations per step")
    restarts: int = Field(4, ge=0, le=20, description="method pseudo: on a blow-up (residual 1000 times its lowest) "
                                                      "go back to the lowest-residual state with s_max halved, at most "
                                                      "this many times")


class Motion(_Model):
    kind: Literal["pitch", "plunge", "control"]
    surfaces: list[str] | None = Field(None, description="surfaces that move (default: all); pitch is about "
                                                         "each surface's pivot where it has one, else axis_x")
    law: Literal["sinusoidal", "step"] = "sinusoidal"
    ramp: float = Field(1.0, gt=0.0, description="step law: duration of the smoothed step (c_r/U)")
    axis_x: float = Field(0.25, description="pitch axis x from the root leading edge, in root chords")
    control: str | None = None
    amplitude_deg: float = Field(0.1, description="pitch or hinge amplitude (deg); plunge: root chords")
    mean_deg: float = 0.0
    reduced_frequency: float | None = Field(None, gt=0.0, description="k = omega c_r / (2 U), sinusoidal law")

    @field_validator("reduced_frequency")
    @classmethod
    def _k(cls, v, info):
        if v is None and info.data.get("law", "sinusoidal") == "sinusoidal":
            raise ValueError("required for the sinusoidal law")
        return v


class Run(_Model):
    kind: Literal["steady", "forced"] = "steady"
    steady: SteadyRun = SteadyRun()
    motion: Motion | None = None
    time_order: Literal[1, 2] = 2
    steps_per_cycle: int = Field(64, ge=8)
    cycles: int = Field(3, ge=1)
    harmonic_cycles: int = Field(1, ge=1)
    time_step: float | None = Field(None, gt=0.0, description="step law: time step (c_r/U)")
    steps: int | None = Field(None, ge=1, description="step law: number of time steps")
    max_inner: int = Field(6, ge=1)
    inner_tol: float = Field(1e-3, gt=0.0)

    @field_validator("harmonic_cycles")
    @classmethod
    def _hc(cls, v, info):
        cyc = info.data.get("cycles", 3)
        if v > cyc:
            raise ValueError(f"must not exceed run.cycles ({cyc})")
        return v


class Output(_Model):
    sections: list[float] = Field([0.18, 0.51, 0.72], description="semispan fractions for Cp plots")
    plots: bool = True


class Case(_Model):
    """A run case: one wing (``geometry`` + ``grid`` + ``block``, the one-block shorthand) or a
    configuration of ``blocks`` joined by ``interfaces``."""

    name: str
    flow: Flow
    geometry: Geometry | None = None
    grid: Grid = Grid()
    block: Block = Block()
    blocks: list[BlockSpec] | None = Field(None, description="the blocks of a configuration (instead of geometry)")
    interfaces: list[InterfaceSpec] = Field([], description="pairs of block faces sharing a plane (ghost planes)")
    reference: Reference = Field(Reference(), description="reference length and area of the loads")
    run: Run = Run()
    output: Output = Output()

    @field_validator("name")
    @classmethod
    def _name(cls, v):
        return check_name(v)

    @model_validator(mode="after")
    def _one_form(self):
        if (self.geometry is None) == (self.blocks is None):
            raise ValueError("geometry / blocks: give either geometry (one wing) or blocks (a configuration), "
                             "not both or neither")
        if self.blocks is not None:
            names = [b.name for b in self.blocks]
            dup = sorted({n for n in names if names.count(n) > 1})
            if dup:
                raise ValueError(f"blocks: block names must be unique; repeated: {dup}")
            sn = [s.name for b in self.blocks for s in b.surfaces]
            dup = sorted({n for n in sn if sn.count(n) > 1})
            if dup:
                raise ValueError(f"blocks.surfaces: surface names must be unique; repeated: {dup}")
            for itf in self.interfaces:
                for f in itf.faces:
                    b = f.split(".")[0]
                    if b not in names:
                        raise ValueError(f"interfaces.faces: '{f}': no block named '{b}'; blocks: {names}")
        elif self.interfaces:
            raise ValueError("interfaces: need blocks")
        return self


def check_name(v: str) -> str:
    """A case name is used as a folder name: non-empty, no path separators."""
    if not v or any(c in v for c in "/\\"):
        raise ValueError("must be a non-empty name without path separators")
    return v


def _format(err: ValidationError) -> str:
    """One line per error, ``  dotted.field: message (got ...)``; of a union (points: "experiment"
    or a list) only the branch that matches the input's type is reported."""
    errs = err.errors()
    locs = [tuple(str(p) for p in e["loc"]) for e in errs]
    lines = []
    for e, loc in zip(errs, locs):
        b = next((i for i, p in enumerate(loc) if p.startswith(("literal[", "list["))), None)
        if b is not None and any(o[:b] == loc[:b] and o != loc for o in locs):
            # a union: keep the branch of the input's type (a string -> the literal, else the list);
            # the input at the union is that of its literal branch's error (a leaf error's input is
            # the leaf value)
            union = next((x.get("input") for x, o in zip(errs, locs)
                          if o[:b] == loc[:b] and len(o) > b and o[b].startswith("literal[")), None)
            text = isinstance(union if union is not None else e.get("input"), str)
            if loc[b].startswith("literal[") != text:
                continue
        name = ".".join(p for p in loc if not p.startswith(("literal[", "list[", "function-", "Trapezoid",
                                                               "AspectRatio", "Stations", "Coefficients")))
        msg = "unknown key (not allowed here)" if e["type"] == "extra_forbidden" else e["msg"]
        got = e["type"] != "missing" and not isinstance(e.get("input"), dict)
        if not name:        # a check of the whole case: its message names the fields
            lines.append(f"  {msg.removeprefix('Value error, ')}")
            continue
        lines.append(f"  {name}: {msg}" + (f" (got {e['input']!r})" if got else ""))
    return "\n".join(lines)


_YAML_LOADER = getattr(yaml, "CSafeLoader", yaml.SafeLoader)     # libyaml when built with it: same documents


def _non_finite(data, path=()) -> list[tuple[str, float]]:
    """(dotted field, value) of every NaN or infinite number in the parsed YAML ``data``."""
    if isinstance(data, float):
        return [] if math.isfinite(data) else [(".".join(map(str, path)) or "(document)", data)]
    items = data.items() if isinstance(data, dict) else enumerate(data) if isinstance(data, list) else ()
    return [b for k, v in items for b in _non_finite(v, path + (k,))]


def read_case_file(path: str | Path, model, kind: str = "case", sections: str = "name, flow, geometry, ..."):
    """Read a YAML case file and validate it against the pydantic ``model``; errors name the field."""
    p = Path(path)
    if not p.is_file():
        raise CaseError(f"case file not found: {p}")
    try:
        data = yaml.load(p.read_text(encoding="utf-8"), Loader=_YAML_LOADER)
    except UnicodeDecodeError as exc:
        raise CaseError(f"{p}: not a text (UTF-8) file: byte {exc.start} is {exc.object[exc.start:exc.start + 1]!r}; "
                        "a case file is YAML text") from None
    except yaml.YAMLError as exc:
        raise CaseError(f"{p}: not valid YAML: {exc}") from None
    except RecursionError:
        raise CaseError(f"{p}: not valid YAML: nested too deeply") from None
    if not isinstance(data, dict):
        raise CaseError(f"{p}: the case must be a mapping of sections ({sections})")
    bad = _non_finite(data)
    if bad:
        raise CaseError(f"{p}: invalid {kind}:\n" + "\n".join(f"  {k}: must be a finite number (got {v!r})"
                                                             for k, v in bad))
    try:
        return model.model_validate(data), p.parent
    except ValidationError as exc:
        raise CaseError(f"{p}: invalid {kind}:\n{_format(exc)}") from None


def load_case(path: str | Path) -> tuple[Case, Path]:
    """Read and validate a case file; returns the case and its folder (for relative files)."""
    return read_case_file(path, Case)


def case_to_yaml(case: Case) -> str:
    """The fully resolved case (defaults filled in), as stored in every results file."""
    return yaml.safe_dump(case.model_dump(mode="json"), sort_keys=False)
