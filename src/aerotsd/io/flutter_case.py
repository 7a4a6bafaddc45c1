"""Flutter case files (``aerotsd flutter``): YAML validated by pydantic; errors name the field.

Geometry, grid, block and steady controls are the classes of :mod:`aerotsd.io.case`; the Mach
number is per flutter point. Example: ``examples/agard445/flutter.yaml``.
"""

from __future__ import annotations

from pathlib import Path
from typing import Literal

import yaml
from pydantic import Field, field_validator, model_validator

from .case import (Block, Case, CaseError, Coefficients, Geometry, Grid, SteadyRun, _Model, check_name,
                   read_case_file)

__all__ = ["FlutterCase", "FlutterFlow", "StructureSpec", "PlateSpec", "FlutterSpec", "FlutterPointSpec",
           "load_flutter_case", "flutter_case_to_yaml", "CaseError"]

_MODE_FILE_SUFFIXES = (".h5", ".hdf5", ".csv", ".f06")
_MACH_MATCH = 5e-4     # a requested Mach number matches a table row within this


class FlutterFlow(_Model):
    alpha_deg: float = Field(0.0, ge=-10.0, le=10.0, description="angle of attack (small disturbance)")
    gamma: float = Field(1.4, gt=1.0, lt=2.0)
    coefficients: Literal["nasa_ames", "classical"] | Coefficients = "nasa_ames"


class PlateSpec(_Model):
    """The AGARD 445.6 plate deck (``write_agard445_deck``) whose modes MYSTRAN computes."""

    n_chord: int = Field(30, ge=2, le=998)
    n_span: int = Field(42, ge=2, le=500)
    n_modes: int = Field(6, ge=1, le=50, description="modes computed (EIGRL ND)")
    material: Literal["orthotropic", "isotropic"] = "orthotropic"
    mass: Literal["measured", "nominal"] = Field(
        "measured", description="measured: density scaled to the measured panel mass 1.8628 kg; nominal: 381.98 kg/m^3")


class StructureSpec(_Model):
    """Modal model. ``source``: "cupydo" (the public 4-mode set), "agard_plate" (MYSTRAN on the
    plate deck) or a path (relative to the case file) to a modes file: .h5/.hdf5 (aerotsd
    modal HDF5), .csv (needs generalized_masses and frequencies_hz or generalized_stiffnesses),
    .f06 (needs bdf, the deck with the GRID cards)."""

    source: str = "cupydo"
    structural_g: float = Field(0.0, ge=0.0, le=1.0, description="structural damping g (zeta = g / 2)")
    modes: list[int] | None = Field(None, description="mode numbers kept, 1-based (default: 4 for agard_plate, "
                                                      "all otherwise)")
    plate: PlateSpec = PlateSpec()
    generalized_masses: list[float] | None = None
    generalized_stiffnesses: list[float] | None = None
    frequencies_hz: list[float] | None = None
    bdf: str | None = None
    length_unit: str = "m"
    mass_unit: str = "kg"
    x0: float | None = Field(None, description="structural x of the root leading edge, m; default: the "
                                               "planform's (geometry lengths are metres in a flutter case)")

    @field_validator("source")
    @classmethod
    def _source(cls, v):
        if v in ("cupydo", "agard_plate") or Path(v).suffix.lower() in _MODE_FILE_SUFFIXES:
            return v
        raise ValueError(f"must be 'cupydo', 'agard_plate' or a path to a {'/'.join(_MODE_FILE_SUFFIXES)} file")

    @field_validator("modes")
    @classmethod
    def _modes(cls, v):
        if v is not None and (not v or min(v) < 1 or len(set(v)) != len(v)):
            raise ValueError("must be distinct mode numbers >= 1 (1 = first mode)")
        return v

    @model_validator(mode="after")
    def _file_inputs(self):
        suffix = Path(self.source).suffix.lower()
        if suffix == ".csv":
            if self.generalized_masses is None:
                raise ValueError("generalized_masses: required for a .csv source")
            if (self.frequencies_hz is None) == (self.generalized_stiffnesses is None):
                raise ValueError("frequencies_hz: give exactly one of frequencies_hz or generalized_stiffnesses "
                                 "for a .csv source")
        if suffix == ".f06" and self.bdf is None:
            raise ValueError("bdf: required for a .f06 source (the deck with the GRID cards)")
        return self


class FlutterPointSpec(_Model):
    mach: float = Field(gt=0.0, lt=2.0)
    density: float = Field(gt=0.0, description="free-stream density, kg/m^3")
    mass_ratio: float | None = Field(None, gt=0.0, description="mu (enters the flutter speed index only)")
    velocity_guess: float = Field(gt=0.0, description="start of the speed bracket, m/s")


class DLMSpec(_Model):
    """Linear cross-check ``aerotsd flutter --aero dlm`` (:mod:`aerotsd.flutter.linear`)."""

    n_span: int = Field(20, ge=1, le=200, description="spanwise strips of boxes")
    n_chord: int = Field(14, ge=1, le=100, description="chordwise boxes per strip")
    k_max: float = Field(1.2, gt=0.0, description="highest reduced frequency omega b_s / U of the k sweep")
    k_min: float = Field(0.05, gt=0.0, description="lowest (the highest speed)")
    n_k: int = Field(40, ge=4, le=2000, description="reduced frequencies of the sweep (geometric)")
    n_gl: int = Field(64, ge=16, le=2000, description="Gauss points of the kernel integral")

    @model_validator(mode="after")
    def _range(self):
        if not self.k_min < self.k_max:
            raise ValueError(f"k_min: must be below k_max = {self.k_max}, got {self.k_min}")
        return self


class FlutterSpec(_Model):
    """Flutter points and search controls (see :mod:`aerotsd.flutter.search`)."""

    points: Literal["experiment"] | list[FlutterPointSpec] = "experiment"
    mach: list[float] | None = Field(None, description="with points: experiment, the table rows to run")
    velocity_guess_factor: float = Field(1.0, gt=0.1, le=10.0,
                                         description="with points: experiment, guess = factor * measured speed")
    steps_per_period: int = Field(12, ge=4, le=1000, description="time steps per period of the highest mode")
    steps_per_period_supersonic: int | None = Field(
        None, ge=4, le=1000, description="the same for M >= 1 (default: steps_per_period); the upwinded "
                                         "supersonic time terms are first order and need finer steps")
    periods: float = Field(3.0, gt=0.5, le=100.0, description="record length, periods of the lowest mode")
    max_inner: int = Field(12, ge=1, le=100)
    inner_tol: float = Field(1e-3, gt=0.0, lt=1.0)
    q_tol: float = Field(1e-6, gt=0.0, lt=1.0)
    pseudo_levels: int | None = Field(None, ge=0, le=50, description="dual-time pseudo steps per cycle of the "
                                                                   "internal iterations (default: the coupling's)")
    s_top: float | None = Field(None, gt=0.0, description="largest pseudo step (default: the coupling's)")
    time_order: Literal[1, 2] = 2
    integrator: Literal["state_transition", "state_transition_zoh", "rk5"] = "state_transition"
    perturbation: float = Field(1e-4, gt=0.0, le=0.05, description="peak deflection of the excited mode, root chords")
    excite_mode: int = Field(1, ge=1)
    skip_fraction: float = Field(0.1, ge=0.0, lt=0.9)
    growth: float = Field(1.1, gt=1.0, le=3.0, description="bracket expansion factor per step")
    max_bracket: int = Field(8, ge=1, le=50)
    damping_tol: float = Field(1e-3, gt=0.0, lt=0.5)
    speed_rtol: float = Field(5e-3, gt=0.0, lt=0.5)
    max_samples: int = Field(14, ge=2, le=100)
    b_s: float = Field(0.27935, gt=0.0, description="reference semichord of the flutter speed index, m")
    omega_alpha: float = Field(239.3, gt=0.0, description="reference torsion frequency, rad/s")
    dlm: DLMSpec = DLMSpec()

    @field_validator("points")
    @classmethod
    def _some_points(cls, v):
        if isinstance(v, list) and not v:
            raise ValueError("must list at least one flutter point (or be 'experiment')")
        return v

    @field_validator("mach")
    @classmethod
    def _mach_rows(cls, v, info):
        if v is None:
            return v
        if not v:
            raise ValueError("must list at least one Mach number of the experiment table (or be left out)")
        if info.data.get("points", "experiment") != "experiment":
            raise ValueError("only with points: experiment (list the points instead)")
        from ..flutter.search import load_experiment

        table = [r["mach"] for r in load_experiment()]
        for m in v:
            if not any(abs(m - t) <= _MACH_MATCH for t in table):
                raise ValueError(f"{m} is not a Mach number of the experiment table {table}")
        return v


class Output(_Model):
    plots: bool = True


class FlutterCase(_Model):
    name: str
    geometry: Geometry
    grid: Grid = Grid()
    block: Block = Block()
    flow: FlutterFlow = FlutterFlow()
    steady: SteadyRun = SteadyRun()
    structure: StructureSpec = StructureSpec()
    flutter: FlutterSpec = FlutterSpec()
    output: Output = Output()

    @field_validator("name")
    @classmethod
    def _name(cls, v):
        return check_name(v)

    def resolved_points(self, mach: list[float] | None = None) -> list[FlutterPointSpec]:
        """Flutter points in order; ``mach`` restricts them (each must match one, else CaseError)."""
        f = self.flutter
        if f.points == "experiment":
            from ..flutter.search import load_experiment

            rows = load_experiment()
            if f.mach is not None:
                rows = [r for r in rows if any(abs(r["mach"] - m) <= _MACH_MATCH for m in f.mach)]
            pts = [FlutterPointSpec(mach=r["mach"], density=r["rho_kg_m3"], mass_ratio=r["mass_ratio_mu"],
                                    velocity_guess=f.velocity_guess_factor * r["velocity_m_s"]) for r in rows]
        else:
            pts = list(f.points)
        if mach:
            for m in mach:
                if not any(abs(p.mach - m) <= _MACH_MATCH for p in pts):
                    raise CaseError(f"--mach: {m} is not a flutter point of the case (Mach {[p.mach for p in pts]})")
            pts = [p for p in pts if any(abs(p.mach - m) <= _MACH_MATCH for m in mach)]
        return pts

    def steady_case(self, mach: float) -> Case:
        """The :class:`~aerotsd.io.case.Case` of the steady solve at ``mach``."""
        return Case.model_validate(dict(
            name=f"{self.name}_M{mach:.3f}", flow=dict(mach=mach, **self.flow.model_dump()),
            geometry=self.geometry.model_dump(), grid=self.grid.model_dump(), block=self.block.model_dump(),
            run=dict(kind="steady", steady=self.steady.model_dump()), output=dict(plots=False)))


def load_flutter_case(path: str | Path) -> tuple[FlutterCase, Path]:
    """Read and validate a flutter case file; returns the case and its folder (for relative files).

    A modes file named in ``structure.source`` (or ``structure.bdf``) must exist, relative to
    the case folder.
    """
    case, folder = read_case_file(path, FlutterCase, "flutter case", "name, geometry, structure, flutter, ...")
    p = Path(path)
    s = case.structure
    for key, val in (("source", s.source if s.source not in ("cupydo", "agard_plate") else None), ("bdf", s.bdf)):
        if val is not None and not (p.parent / val).is_file():
            raise CaseError(f"{p}: invalid flutter case:\n  structure.{key}: file not found: {p.parent / val}")
    return case, p.parent


def flutter_case_to_yaml(case: FlutterCase) -> str:
    """The fully resolved flutter case (defaults filled in)."""
    return yaml.safe_dump(case.model_dump(mode="json"), sort_keys=False)
