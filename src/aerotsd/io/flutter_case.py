"""Flutter case files (``aerotsd flutter``): YAML validated by pydantic; errors name the field.

Geometry, grid, block and steady controls are the classes of :mod:`aerotsd.io.case`; the Mach
number is per flutter point. Lengths of a flutter case are metres (the planform too), masses kg.
Examples: ``examples/agard445/flutter.yaml``, ``examples/pitch_plunge/flutter.yaml``; every field
is listed in docs/case-reference.md (``aerotsd schema``).
"""

from __future__ import annotations

import re
from pathlib import Path
from typing import Literal

import yaml
from pydantic import Field, PositiveInt, PrivateAttr, field_validator, model_validator

from .case import (Block, Case, CaseError, Coefficients, Geometry, Grid, SteadyRun, _Model, check_name,
                   read_case_file)

__all__ = ["FlutterCase", "FlutterFlow", "ModelSpec", "StructureSpec", "PlateSpec", "FlutterSpec", "FlutterPointSpec",
           "load_flutter_case", "flutter_case_to_yaml", "CaseError"]

_MODE_FILE_SUFFIXES = (".h5", ".hdf5", ".csv", ".f06")
_MACH_MATCH = 5e-4     # a requested Mach number matches a table row within this


class FlutterFlow(_Model):
    alpha_deg: float = Field(0.0, ge=-10.0, le=10.0, description="angle of attack, deg (small disturbance)")
    gamma: float = Field(1.4, gt=1.0, lt=2.0, description="ratio of specific heats of the TSD equation")
    coefficients: Literal["nasa_ames", "classical"] | Coefficients = Field(
        "nasa_ames", description="TSD coefficients F, G, H: nasa_ames (CAP-TSD), classical, or {F, G, H}")


class PlateSpec(_Model):
    """The AGARD 445.6 plate deck (``write_agard445_deck``) whose modes MYSTRAN computes."""

    n_chord: int = Field(30, ge=2, le=998, description="plate elements along the chord")
    n_span: int = Field(42, ge=2, le=500, description="plate elements along the span")
    n_modes: int = Field(6, ge=1, le=50, description="modes computed (EIGRL ND)")
    material: Literal["orthotropic", "isotropic"] = Field("orthotropic", description="plate material model")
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
    plate: PlateSpec = Field(PlateSpec(), description="source agard_plate: the plate deck")
    generalized_masses: list[float] | None = Field(None, description="per mode kept, in mass_unit length_unit^2 "
                                                   "/ length_unit^2 of the file's shapes (.csv: required)")
    generalized_stiffnesses: list[float] | None = Field(None, description=".csv: per mode, instead of frequencies_hz")
    frequencies_hz: list[float] | None = Field(None, description="in-vacuo frequencies, Hz, per mode kept (.csv: "
                                               "or generalized_stiffnesses; other sources: replace theirs)")
    bdf: str | None = Field(None, description=".f06 source: the deck with the GRID cards (path relative to the case)")
    length_unit: str = Field("m", description="length unit of the modes file (m, mm, in, ft)")
    mass_unit: str = Field("kg", description="mass unit of the modes file")
    x0: float | None = Field(None, description="structural x of the root leading edge, m; default: the "
                                               "planform's (geometry lengths are metres in a flutter case)")
    parts: str | None = Field(None, description="structure description (aerotsd.structure.assembly YAML, relative "
                                                "to the case file): the modes are splined by its parts, each onto "
                                                "its own surface (required with case)")
    length_scale: float | None = Field(None, gt=0.0, description="metres per length unit of the aerodynamic case "
                                                                 "(default: the structure description's)")
    exclude: list[str] = Field([], description="parts left without aerodynamic forces (their surfaces are not in "
                                               "the case, e.g. the fin of a horizontal-tail-only model)")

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
    """One flutter point. ``search: density``: the speed is varied at this Mach number and density
    (give density, or altitude_m for the ISA density there); ``search: matched``: the ISA altitude is
    varied at this Mach number with V = M a(h), rho = rho(h), started from altitude_m."""

    mach: float = Field(gt=0.0, lt=2.0, description="free-stream Mach number")
    search: Literal["density", "matched"] = Field("density", description="density: speed varied at fixed "
                                                  "density; matched: ISA altitude varied at fixed Mach number")
    density: float | None = Field(None, gt=0.0, description="free-stream density, kg/m^3 (search density; "
                                  "default: the ISA density at altitude_m)")
    altitude_m: float | None = Field(None, ge=-5000.0, le=86000.0, description="ISA 1976 geometric altitude, m "
                                     "(search density: of the density; matched: the start of the search)")
    mass_ratio: float | None = Field(None, gt=0.0, description="mu (enters the flutter speed index only)")
    velocity_guess: float | None = Field(None, gt=0.0, description="start of the speed bracket, m/s (search "
                                         "density; default M a(altitude_m))")
    sweep: list[float] | None = Field(None, description="speeds sampled first, m/s, ascending (search density): "
                                      "the first unstable one and the stable one below bracket the point (the "
                                      "lowest crossing they resolve); when all are stable the bracket starts at "
                                      "velocity_guess")

    @field_validator("sweep")
    @classmethod
    def _ascending(cls, v):
        if v is not None and (not v or min(v) <= 0.0 or any(b <= a for a, b in zip(v, v[1:]))):
            raise ValueError(f"must be positive speeds in ascending order; got {v}")
        return v

    @model_validator(mode="after")
    def _state(self):
        if self.sweep is not None and self.search != "density":
            raise ValueError("sweep: only with search: density (speeds at constant density)")
        if self.search == "matched":
            if self.altitude_m is None:
                raise ValueError("altitude_m: required for search: matched (the starting altitude, m)")
            if self.density is not None:
                raise ValueError("density: not with search: matched (the density follows from the altitude)")
        else:
            if self.density is None and self.altitude_m is None:
                raise ValueError("density: give density (kg/m^3) or altitude_m (ISA)")
            if self.density is not None and self.altitude_m is not None:
                raise ValueError("altitude_m: give density or altitude_m, not both")
            if self.velocity_guess is None and self.altitude_m is None:
                raise ValueError("velocity_guess: required with density (m/s)")
        return self

    def resolved(self) -> "FlutterPointSpec":
        """Density and velocity_guess filled in from the ISA where they follow from the altitude."""
        from ..atmosphere import isa

        if self.altitude_m is None:
            return self
        at = isa(self.altitude_m)
        upd = {}
        if self.search == "density":
            upd["density"] = at.density_kg_m3
        if self.velocity_guess is None:
            upd["velocity_guess"] = self.mach * at.speed_of_sound_m_s
        return self.model_copy(update=upd)


class DLMSpec(_Model):
    """Linear cross-check ``aerotsd flutter --aero dlm`` (:mod:`aerotsd.flutter.linear`)."""

    n_span: int = Field(20, ge=1, le=200, description="spanwise strips of boxes over the semispan; a configuration "
                        "case (case, models): strips per root chord of span on every surface")
    n_chord: int = Field(14, ge=1, le=100, description="chordwise boxes per strip")
    k_max: float | None = Field(None, gt=0.0, description="highest reduced frequency omega b_ref / U of the k "
                                "sweep (default: from the case, see aerotsd.flutter.linear.k_range)")
    k_min: float | None = Field(None, gt=0.0, description="lowest (the highest speed; default: from the case)")
    n_k: int = Field(40, ge=4, le=2000, description="reduced frequencies of the sweep (geometric)")
    g_hump: float = Field(5e-3, ge=0.0, le=0.1, description="a branch whose required structural damping g crosses "
                          "zero but peaks below this value before falling back (a mode the air barely moves, or one "
                          "borrowing g where the flutter branch passes its frequency) is not reported as flutter: "
                          "any structural damping above it (built-up structures: g = 0.01-0.03) keeps it stable; "
                          "0 reports every crossing")
    n_gl: int = Field(0, ge=0, le=2000, description="kernel integral I1: 0 = Laschka's exponential fit (the "
                      "production DLM), else Gauss-Legendre points (>= 16; 64: influence matrix to 1e-4)")

    @model_validator(mode="after")
    def _range(self):
        if 0 < self.n_gl < 16:
            raise ValueError(f"n_gl: must be 0 (exponential fit) or >= 16 Gauss points, got {self.n_gl}")
        if self.k_min is not None and self.k_max is not None and not self.k_min < self.k_max:
            raise ValueError(f"k_min: must be below k_max = {self.k_max}, got {self.k_min}")
        return self


class FlutterSpec(_Model):
    """Flutter points and search controls (see :mod:`aerotsd.flutter.search`)."""

    points: Literal["experiment"] | list[FlutterPointSpec] = Field(
        description="the flutter points, or experiment: the rows of the experiment table (Mach, density, speed)")
    experiment: str | None = Field(None, description="experiment table (CSV: mach, rho_kg_m3, velocity_m_s and "
                                   "optional mass_ratio_mu, fsi, freq_ratio, frequency_hz): a path relative to the "
                                   "case, or data:NAME/FILE.csv shipped in the package; overlaid on the plots")
    experiment_label: str = Field("experiment", description="legend label of the experiment table")
    mach: list[float] | None = Field(None, description="with points: experiment, the table rows to run")
    velocity_guess_factor: float = Field(1.0, gt=0.1, le=10.0,
                                         description="with points: experiment, guess = factor * measured speed")
    steps_per_period: int = Field(12, ge=4, le=1000, description="time steps per period of the highest mode")
    max_time_step: float = Field(0.6, gt=0.0, le=20.0, description="largest time step, c_r/U (the step is the "
                                 "smaller of this and the steps_per_period bound; study in examples/pitch_plunge)")
    steps_per_period_supersonic: int | None = Field(
        None, ge=4, le=1000, description="the same for M >= 1 (default: steps_per_period); the upwinded "
                                         "supersonic time terms are first order and need finer steps")
    periods: float = Field(3.0, gt=0.5, le=100.0, description="record length, periods of the lowest mode (or of "
                           "the flutter-frequency estimate if lower)")
    max_inner: int = Field(12, ge=1, le=100, description="internal (Newton) iterations per time step, at most")
    inner_tol: float = Field(1e-3, gt=0.0, lt=1.0, description="internal iterations: relative drop of the residual")
    q_tol: float = Field(1e-6, gt=0.0, lt=1.0, description="internal iterations: relative change of the "
                         "generalised coordinates")
    pseudo_levels: int | None = Field(None, ge=0, le=50, description="dual-time pseudo steps per cycle of the "
                                                                   "internal iterations (default: the coupling's)")
    s_top: float | None = Field(None, gt=0.0, description="largest pseudo step (default: the coupling's)")
    time_order: Literal[1, 2] = Field(2, description="flow time discretisation: 1 BDF1, 2 BDF2")
    integrator: Literal["state_transition", "state_transition_zoh", "rk5"] = Field(
        "state_transition", description="structural integrator (seed eq. 6)")
    perturbation: float = Field(1e-4, gt=0.0, le=0.05, description="peak deflection of the excited mode, root chords")
    excite_mode: PositiveInt | list[PositiveInt] = Field(
        1, description="mode (or modes) given the initial velocity, numbered as in the modes file (one of "
        "structure.modes when given); a mirror-symmetric model excited in antisymmetric modes only shows no "
        "symmetric flutter (those coordinates stay at round-off): excite one of each, e.g. [3, 4], or search each "
        "symmetry family as its own model (models[].modes)")

    @field_validator("excite_mode")
    @classmethod
    def _distinct_modes(cls, v):
        if isinstance(v, list) and (not v or len(set(v)) != len(v)):
            raise ValueError(f"give one mode or a list of distinct modes; got {v}")
        return v
    skip_fraction: float = Field(0.1, ge=0.0, lt=0.9, description="start of the record left out of the "
                                 "identification (start-up transient)")
    extra_order: int = Field(2, ge=0, le=200, description="poles beyond two per mode kept in the identification's "
                             "matrix pencil (aerodynamic lags, transients); choose it where the critical damping no "
                             "longer changes with it")
    unloaded_damping_tol: float = Field(2.5e-3, ge=0.0, lt=0.1, description="an identified mode within this of an "
                                        "in-vacuo mode's damping ratio, and within unloaded_frequency_tol of its "
                                        "frequency, is one the air does not load: not taken as critical (0: every "
                                        "mode is); the lattice's g_hump is twice it")
    unloaded_frequency_tol: float = Field(5e-3, ge=0.0, lt=0.1, description="... and this in relative frequency")
    unloaded_growth_tol: float | None = Field(None, ge=0.0, lt=0.1, description="... and at most this below the "
                                              "in-vacuo damping (default: unloaded_damping_tol): a mode growing "
                                              "faster is the air's (negative aerodynamic damping), never passed over")
    min_excitation: float = Field(8e-3, ge=0.0, lt=0.5, description="an identified mode whose share of the "
                                  "response (its envelope over the record's, in modal energy units) is below this "
                                  "is too weakly excited to judge: not taken as critical (0: every mode is)")
    channel_floor: float = Field(1e-6, ge=0.0, lt=0.1, description="generalised coordinates whose peak (in modal "
                                 "energy units) is below this times the largest hold round-off only and are left "
                                 "out of the identification (0: every coordinate is used)")
    confirm_window: float | None = Field(None, gt=0.0, lt=0.8, description="identify the record again without "
                                         "this fraction of its identified window (the later part only): a growing mode "
                                         "not found there again (within 3 % in frequency and confirm_damping_tol in "
                                         "damping ratio) is not resolved by the record (e.g. a pole the pencil puts "
                                         "beside a stronger one) and is not taken as critical (default: no check)")
    confirm_damping_tol: float = Field(0.01, gt=0.0, lt=0.5, description="... damping-ratio tolerance of that check")
    growth: float = Field(1.1, gt=1.0, le=3.0, description="bracket expansion factor per step")
    max_bracket: int = Field(8, ge=1, le=50, description="bracket expansion steps, at most")
    damping_tol: float = Field(1e-3, gt=0.0, lt=0.5, description="refinement stops at |damping ratio| below this")
    speed_rtol: float = Field(5e-3, gt=0.0, lt=0.5, description="... or at a bracket narrower than this, relative")
    max_samples: int = Field(14, ge=2, le=100, description="responses per point, at most")
    b_s: float | None = Field(None, gt=0.0, description="reference semichord of the flutter speed index, m "
                              "(no index without it)")
    omega_alpha: float | None = Field(None, gt=0.0, description="reference torsion frequency of the flutter speed "
                                      "index and frequency ratio, rad/s (none without it)")
    b_ref: float | None = Field(None, gt=0.0, description="reference semichord of the reduced frequency "
                                "k = omega b_ref / V, m (default: b_s, else half the root chord)")
    dlm: DLMSpec = Field(DLMSpec(), description="the doublet-lattice cross-check (--aero dlm)")

    @field_validator("points")
    @classmethod
    def _some_points(cls, v):
        if isinstance(v, list) and not v:
            raise ValueError("must list at least one flutter point (or be 'experiment')")
        return v

    @field_validator("mach")
    @classmethod
    def _some_mach(cls, v):
        if v is not None and not v:
            raise ValueError("must list at least one Mach number of the experiment table (or be left out)")
        return v

    @model_validator(mode="after")
    def _experiment_rows(self):
        if self.points == "experiment" and self.experiment is None:
            raise ValueError("experiment: points: experiment needs an experiment table (flutter.experiment)")
        if self.mach is not None and self.points != "experiment":
            raise ValueError("mach: only with points: experiment (list the points instead)")
        return self


class Output(_Model):
    plots: bool = Field(True, description="write the PNG plots")
    title: str | None = Field(None, description="title of the boundary plot (default: the case name)")


class ModelSpec(_Model):
    """One aeroelastic model of a flutter case with several: its configuration case file and the
    parts it leaves without aerodynamic forces; the structure (modes, damping) is the case's."""

    name: str = Field(description="model name (its output folder under OUTDIR)")
    case: str = Field(description="aerodynamic case file of the model (relative to the flutter case file)")
    exclude: list[str] = Field([], description="parts left without aerodynamic forces (replaces structure.exclude)")
    modes: list[int] | None = Field(None, description="mode numbers kept, 1-based (replaces structure.modes), e.g. "
                                                      "one symmetry family of a mirror-symmetric configuration")
    excite_mode: PositiveInt | list[PositiveInt] | None = Field(
        None, description="mode (or modes) given the initial velocity (replaces flutter.excite_mode)")
    configuration: str | None = Field(None, description="the configuration this model is one symmetry family of "
                                      "(default: its name): OUTDIR/comparison_configurations.csv gives each "
                                      "configuration's first flutter over its models")

    @field_validator("name")
    @classmethod
    def _name(cls, v):
        return check_name(v)

    @field_validator("modes")
    @classmethod
    def _modes(cls, v):
        return StructureSpec._modes(v)

    @field_validator("excite_mode")
    @classmethod
    def _excite(cls, v):
        return FlutterSpec._distinct_modes(v)


def _check_excited(kept, excite, where: str) -> None:
    """The excited modes must be among the modes kept (file numbering)."""
    if kept is None:
        return
    missing = [m for m in ([excite] if isinstance(excite, int) else excite) if m not in kept]
    if missing:
        raise ValueError(f"{where}: excite_mode {missing} not among the modes kept {list(kept)} (modes are numbered "
                         "as in the modes file)")


def excited_positions(kept, excite):
    """The 1-based positions among the kept modes of the excited modes (file numbering; ``kept``
    None: all modes kept, the numbers are the positions)."""
    nums = (excite,) if isinstance(excite, int) else tuple(excite)
    if kept is None:
        return nums[0] if len(nums) == 1 and isinstance(excite, int) else nums
    pos = tuple(list(kept).index(m) + 1 for m in nums)
    return pos[0] if isinstance(excite, int) else pos


class FlutterCase(_Model):
    name: str
    geometry: Geometry | None = Field(None, description="one wing (lengths in metres); or give case")
    case: str | None = Field(None, description="aerodynamic case file of a configuration (relative to this file): "
                                               "its blocks, interfaces, incidence and steady controls are used, "
                                               "the Mach number is the point's; lengths in its units "
                                               "(structure.length_scale metres each); needs structure.parts")
    grid: Grid = Grid()
    block: Block = Block()
    flow: FlutterFlow = FlutterFlow()
    steady: SteadyRun = SteadyRun()
    structure: StructureSpec = StructureSpec()
    flutter: FlutterSpec
    models: list[ModelSpec] | None = Field(None, description="several models of one structure (e.g. a combined "
                                                             "tail and its horizontal tail alone), each with its "
                                                             "case file; searched one after the other, outputs in "
                                                             "OUTDIR/<model name>/")
    output: Output = Output()
    _base_dir: Path | None = PrivateAttr(None)

    @field_validator("name")
    @classmethod
    def _name(cls, v):
        return check_name(v)

    @model_validator(mode="after")
    def _one_configuration(self):
        if self.models is not None:
            if self.geometry is not None or self.case is not None:
                raise ValueError("models: each model gives its case; no geometry or case beside models")
            names = [m.name for m in self.models]
            if not names or len(set(names)) != len(names):
                raise ValueError(f"models: needs distinct model names; got {names}")
            if self.structure.parts is None:
                raise ValueError("structure.parts: required with models (the structure description whose parts "
                                 "are splined onto each model's surfaces)")
            for i, m in enumerate(self.models):
                _check_excited(m.modes if m.modes is not None else self.structure.modes,
                               m.excite_mode if m.excite_mode is not None else self.flutter.excite_mode,
                               f"models[{i}] ({m.name})")
            return self
        _check_excited(self.structure.modes, self.flutter.excite_mode, "flutter")
        if (self.geometry is None) == (self.case is None):
            raise ValueError("geometry: give geometry (one wing) or case (a configuration file), not both")
        if self.case is not None and self.structure.parts is None:
            raise ValueError("structure.parts: required with case (the structure description whose parts are "
                             "splined onto the case's surfaces)")
        return self

    def model_cases(self) -> list[tuple[str, "FlutterCase"]]:
        """(model name, the one-model flutter case) of every model; a case without models is its own."""
        if self.models is None:
            return [(self.name, self)]
        out = []
        for m in self.models:
            st = dict(exclude=list(m.exclude)) | ({} if m.modes is None else dict(modes=list(m.modes)))
            fl = {} if m.excite_mode is None else dict(excite_mode=m.excite_mode)
            c = self.model_copy(update=dict(name=f"{self.name}_{m.name}", case=m.case, models=None,
                                            structure=self.structure.model_copy(update=st),
                                            flutter=self.flutter.model_copy(update=fl)))
            c._base_dir = self._base_dir
            out.append((m.name, c))
        return out

    def aero_case(self) -> tuple[Case, Path]:
        """The configuration case file named by ``case`` and its folder."""
        from .case import load_case

        path = Path(self._base_dir or ".") / self.case
        try:
            return load_case(path)
        except CaseError as exc:
            raise CaseError(f"case: {exc}") from None

    def length_scale(self) -> float:
        """Metres per length unit of the aerodynamics: structure.length_scale, else the structure
        description's, else 1 (a one-wing flutter case is in metres)."""
        s = self.structure
        if s.length_scale is not None:
            return float(s.length_scale)
        if s.parts is not None:
            from ..structure.assembly import load_structure

            spec, _ = load_structure(Path(self._base_dir or ".") / s.parts)
            return float(spec.length_scale)
        return 1.0

    def root_chord_m(self) -> float:
        """The reference (root) chord c_r in metres: the wing's, or the configuration case's
        reference.chord (else its first surface's root chord) times the length scale."""
        from ..run import build_planform

        if self.geometry is not None:
            return float(build_planform(self.geometry.planform).chord[0])
        aero, _ = self.aero_case()
        from ..run import block_specs

        c = aero.reference.chord or float(build_planform(block_specs(aero)[0].surfaces[0].planform).chord[0])
        return float(c) * self.length_scale()

    def experiment_rows(self) -> list[dict]:
        """Rows of the case's experiment table (none without one); CaseError naming flutter.experiment."""
        e = self.flutter.experiment
        if e is None:
            return []
        from ..flutter.search import load_experiment

        path = e if e.startswith("data:") else (Path(self._base_dir or ".") / e)
        try:
            rows = load_experiment(path)
        except (OSError, ValueError, IndexError) as exc:
            raise CaseError(f"flutter.experiment: cannot read the table {e!r}: {exc}") from None
        if rows and "mach" not in rows[0]:
            raise CaseError(f"flutter.experiment: the table {e!r} has no mach column")
        return rows

    def resolved_points(self, mach: list[float] | None = None) -> list[FlutterPointSpec]:
        """Flutter points in order, density and speed guess resolved (ISA); ``mach`` restricts them
        (each must match one, else CaseError)."""
        f = self.flutter
        if f.points == "experiment":
            rows = self.experiment_rows()
            if f.mach is not None:
                table = [r["mach"] for r in rows]
                for m in f.mach:
                    if not any(abs(m - t) <= _MACH_MATCH for t in table):
                        raise CaseError(f"flutter.mach: {m} is not a Mach number of the experiment table {table}")
                rows = [r for r in rows if any(abs(r["mach"] - m) <= _MACH_MATCH for m in f.mach)]
            missing = [c for c in ("rho_kg_m3", "velocity_m_s") if rows and c not in rows[0]]
            if missing:
                raise CaseError(f"flutter.experiment: points: experiment needs the columns {missing} in the table")
            pts = [FlutterPointSpec(mach=r["mach"], density=r["rho_kg_m3"], mass_ratio=r.get("mass_ratio_mu"),
                                    velocity_guess=f.velocity_guess_factor * r["velocity_m_s"]) for r in rows]
        else:
            pts = [p.resolved() for p in f.points]
        if mach:
            for m in mach:
                if not any(abs(p.mach - m) <= _MACH_MATCH for p in pts):
                    raise CaseError(f"--mach: {m} is not a flutter point of the case (Mach {[p.mach for p in pts]})")
            pts = [p for p in pts if any(abs(p.mach - m) <= _MACH_MATCH for m in mach)]
        return pts

    def reference_semichord(self) -> float:
        """b_ref of the reduced frequency (m): flutter.b_ref, else flutter.b_s, else half the root chord."""
        f = self.flutter
        if f.b_ref is not None:
            return f.b_ref
        if f.b_s is not None:
            return f.b_s
        return 0.5 * self.root_chord_m()

    def steady_case(self, mach: float) -> Case:
        """The :class:`~aerotsd.io.case.Case` of the steady solve at ``mach``: a configuration case
        (``case``) at that Mach number, steady, its own steady controls unless ``steady`` is given."""
        if self.case is not None:
            aero, _ = self.aero_case()
            d = aero.model_dump()
            d["flow"]["mach"] = mach
            steady = self.steady.model_dump() if "steady" in self.model_fields_set else d["run"]["steady"]
            d["run"] = dict(kind="steady", steady=steady)
            d["output"]["plots"] = False
            return Case.model_validate(d)
        return Case.model_validate(dict(
            name=f"{self.name}_M{mach:.3f}", flow=dict(mach=mach, **self.flow.model_dump()),
            geometry=self.geometry.model_dump(), grid=self.grid.model_dump(), block=self.block.model_dump(),
            run=dict(kind="steady", steady=self.steady.model_dump()), output=dict(plots=False)))


def load_flutter_case(path: str | Path) -> tuple[FlutterCase, Path]:
    """Read and validate a flutter case file; returns the case and its folder (for relative files).

    A modes file named in ``structure.source`` (or ``structure.bdf``) must exist, relative to
    the case folder.
    """
    try:
        case, folder = read_case_file(path, FlutterCase, "flutter case", "name, geometry, structure, flutter, ...")
    except CaseError as exc:
        # a model validator's "section: Value error, field: ..." becomes "section.field: ..."
        raise CaseError(re.sub(r"^(\s+)([\w.]+): Value error, (\w+): ", r"\1\2.\3: ", str(exc),
                               flags=re.MULTILINE)) from None
    case._base_dir = folder
    p = Path(path)
    s = case.structure
    for key, val in (("source", s.source if s.source not in ("cupydo", "agard_plate") else None), ("bdf", s.bdf),
                     ("parts", s.parts)):
        if val is not None and not (p.parent / val).is_file():
            raise CaseError(f"{p}: invalid flutter case:\n  structure.{key}: file not found: {p.parent / val}")
    where = [("case", case.case)] + [(f"models.{m.name}.case", m.case) for m in case.models or []]
    for key, val in where:
        if val is not None and not (p.parent / val).is_file():
            raise CaseError(f"{p}: invalid flutter case:\n  {key}: file not found: {p.parent / val}")
    try:
        case.resolved_points()
    except CaseError as exc:
        raise CaseError(f"{p}: invalid flutter case:\n  {exc}") from None
    return case, p.parent


def flutter_case_to_yaml(case: FlutterCase) -> str:
    """The fully resolved flutter case (defaults filled in)."""
    return yaml.safe_dump(case.model_dump(mode="json"), sort_keys=False)
