"""Flutter search from coupled time responses (seed section II.B): damping versus speed, zero crossing.

At one Mach number and density the flutter speed is the speed at which the least damped
aeroelastic mode has zero damping. Each speed is one coupled time response
(:func:`~aerotsd.aeroelastic.coupling.aeroelastic_response`) started from the converged steady
flow with an initial modal velocity; the modes of the generalised-coordinate histories are
identified by a multi-channel matrix pencil, and the critical (least damped) one is kept.

Why the steady flow is computed once: in c_r/U time units and with the surface condition
w = f_x + f_t (seed eq. 1-2) the steady TSD problem at fixed Mach number does not contain U;
only the generalised forces (q_inf = rho U^2 / 2) and the structural time scale (dt_s = dt c_r / U)
change with the speed. :class:`FlutterProblem` converges it once and restores the saved flow
state (phi, wake jump Gamma and every time level) before every response.

Time step and record length (:meth:`FlutterProblem.time_step`): the structural step is
``dt_s = 1 / (steps_per_period f_max)`` seconds, ``f_max`` the highest in-vacuo frequency of the
modes kept, i.e. ``dt = dt_s U / c_r`` in c_r/U; the record is ``periods / f_min`` seconds
(``f_min`` the lowest in-vacuo frequency; a bending-torsion flutter mode lies above it, so it gets
at least that many periods). The number of steps ``periods * steps_per_period * f_max / f_min`` is
independent of the speed and the Mach number.

Safe step (:meth:`FlutterProblem.time_step`): the step is also bounded in flow time,
``dt <= max_time_step`` c_r/U (default 0.6: examples/pitch_plunge/README.md has the study), since a
wing fluttering at a low reduced frequency has structural periods of hundreds of c_r/U; the record
covers ``periods`` periods of the lowest of f_min and the flutter-frequency estimate (the critical
frequency of the previous response of the search).

Reference quantities come from the case: flutter speed index ``fsi = V / (b_s omega_alpha
sqrt(mu))`` and frequency ratio ``omega_f / omega_alpha`` only where b_s, omega_alpha (and mu) are
given; always the true and equivalent air speed, dynamic pressure, frequency, reduced frequency
``k = omega_f b_ref / V`` and the critical mode. A matched point (``search = "matched"``) holds the
Mach number and varies the ISA altitude: each response is at V = M a(h), rho = rho(h), the search
variable being the equivalent air speed (monotone in h at fixed M).
"""

from __future__ import annotations

import csv
import inspect
import math
import re
import time as _time
from dataclasses import dataclass, field
from importlib import resources

import numpy as np

from ..aeroelastic.coupling import AeroelasticHistory, SplinedModes, aeroelastic_response, block_solvers, spline_modes
from ..aeroelastic.parts import modal_conditions, spline_modes_by_parts
from ..progress import SILENT
from ..tsd.boundary import SurfaceCondition
from ..tsd.solver import SolverDivergence
from .identify import IdentificationError, IdentifiedMode, logarithmic_decrement

__all__ = [
    "ResponseSettings", "FlutterProblem", "DampingSample", "FlutterPoint", "FlutterSearchError",
    "response_damping", "find_flutter", "find_zero_crossing", "identify_coupled_modes", "split_weak",
    "flutter_speed_index", "frequency_ratio", "load_experiment", "point_quantities", "matched_state", "inner_note",
]


# ---- reference quantities ----------------------------------------------------------------------

def load_experiment(path) -> list[dict]:
    """Rows of an experiment table (CSV, ``#`` comment lines, a header line) as dicts of floats.
    ``path``: a file, or ``data:NAME/FILE.csv`` for a table shipped in the package's data folder."""
    if isinstance(path, str) and path.startswith("data:"):
        fh = resources.files("aerotsd").joinpath("data", *path[5:].split("/")).open()
    else:
        fh = open(path)
    with fh:
        rows = [r for r in csv.reader(fh) if r and not r[0].lstrip().startswith("#")]
    head = [h.strip() for h in rows[0]]
    return [dict(zip(head, map(float, r))) for r in rows[1:]]


def flutter_speed_index(velocity, mass_ratio, b_s: float, omega_alpha: float):
    """V / (b_s omega_alpha sqrt(mu)); V in m/s, b_s in m, omega_alpha in rad/s."""
    return np.asarray(velocity, float) / (b_s * omega_alpha * np.sqrt(np.asarray(mass_ratio, float)))


def frequency_ratio(frequency_hz, omega_alpha: float):
    """omega_f / omega_alpha with omega_f = 2 pi f (f in Hz, omega_alpha in rad/s)."""
    return 2.0 * math.pi * np.asarray(frequency_hz, float) / omega_alpha


def point_quantities(velocity: float, density: float, frequency_hz: float, b_ref: float, *, mach: float,
                     mass_ratio: float | None = None, b_s: float | None = None, omega_alpha: float | None = None,
                     altitude_m: float | None = None) -> dict:
    """The general outputs of a flutter point (SI): EAS (m/s) and KEAS, dynamic pressure (Pa),
    reduced frequency k = omega_f b_ref / V; fsi and freq_ratio only with their references (else NaN);
    at a known ISA altitude its speed of sound and the Mach number of the speed, V / a(h)."""
    from ..atmosphere import KNOT, equivalent_airspeed, isa

    nan = math.nan
    eas = float(equivalent_airspeed(velocity, density))
    a = isa(altitude_m).speed_of_sound_m_s if altitude_m is not None and math.isfinite(altitude_m) else nan
    return dict(eas_m_s=eas, keas=eas / KNOT, dynamic_pressure_pa=0.5 * density * velocity ** 2,
                reduced_frequency=2.0 * math.pi * frequency_hz * b_ref / velocity,
                fsi=float(flutter_speed_index(velocity, mass_ratio, b_s, omega_alpha))
                if (mass_ratio and b_s and omega_alpha) else nan,
                freq_ratio=float(frequency_ratio(frequency_hz, omega_alpha)) if omega_alpha else nan,
                speed_of_sound_m_s=a, mach_of_speed=velocity / a if math.isfinite(a) else nan,
                altitude_m=nan if altitude_m is None else float(altitude_m))


# ---- results ------------------------------------------------------------------------------------

class FlutterSearchError(RuntimeError):
    """No flutter point: no zero crossing within the bracket limit, a diverged response, or no mode."""

    def __init__(self, message: str, samples=()):
        super().__init__(message)
        self.samples = list(samples)


@dataclass
class DampingSample:
    """One coupled response at one speed and the critical mode identified in it.

    velocity (m/s); damping_ratio and frequency_hz of the critical (least damped) mode;
    modes: all aeroelastic modes kept (IdentifiedMode, amplitude = largest normalised residue over
    the generalised coordinates); history: the response; dt in c_r/U, dt_s in s;
    log_decrement_damping: cross-check, the logarithmic decrement of the coordinate where the critical
    mode is largest after the other identified modes are subtracted (None if that signal has too
    few peaks); density (kg/m^3) of the response (varies in a matched search); search_value: the
    variable of the search (V, or the EAS of a matched search); inner_mean: mean internal iterations
    per step, inner_at_max: fraction of steps that used all max_inner of them (not converged
    earlier: a stalled inner iteration when large); error: set when the response failed (damping is then NaN);
    note: set when the damping comes from a record cut short (the flow diverged after the
    response had grown: identified from the steps before, kept only if it shows growth).
    unloaded: identified modes passed over, as the air's (:func:`split_unloaded`) or as too weakly
    excited to judge (:func:`split_weak`): not in ``modes``, not critical.
    """

    velocity: float
    damping_ratio: float
    frequency_hz: float
    modes: tuple = ()
    history: AeroelasticHistory | None = None
    dt: float = math.nan
    dt_s: float = math.nan
    n_steps: int = 0
    wall_time_s: float = 0.0
    log_decrement_damping: float | None = None
    error: str | None = None
    note: str | None = None
    density: float = math.nan
    search_value: float = math.nan
    inner_mean: float = math.nan
    inner_at_max: float = math.nan
    unloaded: tuple = ()


@dataclass
class FlutterPoint:
    """Flutter point at one Mach number and density.

    flutter_speed_m_s, flutter_frequency_hz: zero of the critical damping, linearly interpolated
    between the two closest samples of opposite sign; fsi = V / (b_s omega_alpha sqrt(mu)) (NaN
    without a mass ratio or the references); freq_ratio = omega_f / omega_alpha (NaN without
    omega_alpha); eas_m_s, keas, dynamic_pressure_pa, reduced_frequency (omega_f b_ref / V),
    critical_mode (1-based; TSD: the in-vacuo mode whose coordinate, weighted by sqrt(K_r), carries
    most of the flutter mode in the unstable response nearest flutter; doublet lattice: the in-vacuo
    mode the fluttering k-method branch starts from), altitude_m (ISA; the
    flutter altitude of a matched search), speed_of_sound_m_s and mach_of_speed = V / a (where the
    altitude is known), search ("density" or "matched"); samples: every response, in the order
    computed. status "ok" or "failed" (then message says why and the speed is NaN).
    """

    mach: float
    density: float
    mass_ratio: float | None
    flutter_speed_m_s: float
    flutter_frequency_hz: float
    fsi: float
    freq_ratio: float
    samples: list = field(default_factory=list)
    status: str = "ok"
    message: str = ""
    structural_g: float = 0.0
    wall_time_s: float = 0.0
    steady_wall_time_s: float = 0.0
    eas_m_s: float = math.nan
    keas: float = math.nan
    dynamic_pressure_pa: float = math.nan
    reduced_frequency: float = math.nan
    critical_mode: int = 0
    altitude_m: float = math.nan
    speed_of_sound_m_s: float = math.nan
    mach_of_speed: float = math.nan
    search: str = "density"

    @classmethod
    def failed(cls, point, message: str, *, samples=(), structural_g: float = 0.0) -> "FlutterPoint":
        """The failed point of a flutter point spec (mach, density, mass_ratio): NaN results, the reason."""
        nan = math.nan
        rho = nan if point.density is None else point.density
        return cls(mach=point.mach, density=rho, mass_ratio=point.mass_ratio, flutter_speed_m_s=nan,
                   flutter_frequency_hz=nan, fsi=nan, freq_ratio=nan, samples=list(samples), status="failed",
                   message=message, structural_g=structural_g, search=getattr(point, "search", "density"),
                   altitude_m=nan if getattr(point, "altitude_m", None) is None else point.altitude_m)


# ---- identification -----------------------------------------------------------------------------

def identify_coupled_modes(q: np.ndarray, dt_s: float, *, order: int, skip_fraction: float = 0.1,
                           min_amplitude: float = 0.02, f_range: tuple[float, float] = (0.0, math.inf),
                           max_samples: int = 2000, weights=None, channel_floor: float = 0.0):
    """Modes common to all generalised coordinates by a multi-channel matrix pencil.

    The single-signal pencil of :func:`~aerotsd.flutter.identify.matrix_pencil` (Hua & Sarkar
    1990) with the Hankel matrices of the channels stacked (same poles in every channel): each
    coordinate ``q[:, r]`` (after the first ``skip_fraction`` of the record, the start-up transient)
    is scaled by its largest magnitude, the stacked Hankel matrix (pencil L = N/3) is reduced to
    its ``order`` dominant right singular vectors, the poles are the eigenvalues of pinv(V1) V2 and
    the residues follow per channel by least squares.

    q : (n_steps, n_modes) generalised coordinates; dt_s : sample interval (s).
    weights : (n_modes,) physical weight of each coordinate, sqrt(M_r) omega_r for the modal
        energy (default 1). A channel whose weighted peak is below ``channel_floor`` times the
        largest is left out (its residues zero): it holds round-off only, e.g. the symmetric modes
        of a mirror-symmetric model excited antisymmetrically, and scaled to 1 it would put noise
        into the pencil with the weight of a real channel.
    Kept: oscillatory poles whose normalised amplitude (the largest envelope 2 |R| e^(sigma t) over
    the window, largest over the channels: a growing mode is measured at the end of the record)
    is at least ``min_amplitude`` and whose frequency lies in ``f_range`` (Hz). Each mode's
    ``excitation`` is its envelope in physical units, root-sum-square over the channels of
    envelope x peak x weight, over the same sum of the channels' weighted peaks: the mode's share
    of the record (1 for a record of one mode).
    Returns (modes sorted by frequency, amplitudes (n_kept, n_channels) normalised).
    """
    q = np.asarray(q, float)
    if q.ndim == 1:
        q = q[:, None]
    n0 = int(skip_fraction * q.shape[0])
    y = q[n0:]
    k = max(1, int(math.ceil(y.shape[0] / max_samples)))
    y, dt = y[::k], dt_s * k
    N, nc = y.shape
    if not np.all(np.isfinite(y)):
        raise IdentificationError("q: contains NaN or inf")
    L = N // 3
    if L < order + 1 or N - L < order:
        raise IdentificationError(f"q: {N} samples are too few for model order {order}")
    scale = np.max(np.abs(y), axis=0)
    w = np.ones(nc) if weights is None else np.asarray(weights, float)
    if w.shape != (nc,):
        raise IdentificationError(f"weights: {w.shape[0] if w.ndim else 1} for {nc} channels")
    peak = scale * w
    use = (peak > 0.0) & (peak >= channel_floor * peak.max())
    if not use.any():
        raise IdentificationError("q: every coordinate is zero")
    size = math.sqrt(float(np.sum(peak[use] ** 2)))
    y, scale, peak, cols = y[:, use], scale[use], peak[use], np.flatnonzero(use)
    nc = y.shape[1]
    yn = y / scale
    H = np.vstack([np.lib.stride_tricks.sliding_window_view(yn[:, c], L + 1)[:N - L] for c in range(nc)])
    _, _, Vh = np.linalg.svd(H, full_matrices=False)
    V = Vh[:order].conj().T
    z = np.linalg.eigvals(np.linalg.pinv(V[:-1]) @ V[1:])
    z = z[np.abs(z) > 0]
    s = np.log(z.astype(complex)) / dt
    Z = z[None, :] ** np.arange(N)[:, None]
    R, *_ = np.linalg.lstsq(Z, yn.astype(complex), rcond=None)    # (n_poles, n_channels)
    modes, amps = [], []
    for sk, rk in zip(s, R):
        if sk.imag <= 1e-9 / dt:
            continue                                               # real pole or the conjugate twin
        a = 2.0 * np.abs(rk) * math.exp(min(max(sk.real, 0.0) * (N - 1) * dt, 700.0))   # envelope peak in the window
        om = abs(sk)
        f = om / (2 * math.pi)
        if a.max() < min_amplitude or not f_range[0] <= f <= f_range[1]:
            continue
        c = int(np.argmax(a))
        modes.append(IdentifiedMode(frequency_hz=f, omega_rad_s=om, damped_frequency_hz=sk.imag / (2 * math.pi),
                                    damping_ratio=-sk.real / om, decay_rate=float(sk.real), amplitude=float(a.max()),
                                    phase_rad=float(np.angle(rk[c])),
                                    excitation=math.sqrt(float(np.sum((a * peak) ** 2))) / size))
        full = np.zeros(q.shape[1])
        full[cols] = a
        amps.append(full)
    order_ = np.argsort([m.frequency_hz for m in modes])
    return (tuple(modes[i] for i in order_),
            np.array([amps[i] for i in order_]) if amps else np.zeros((0, q.shape[1])))


def split_unloaded(modes, frequencies_hz, damping_ratios, damping_tol: float,
                   frequency_tol: float, growth_tol: float | None = None) -> tuple[tuple, tuple]:
    """(loaded, unloaded) identified modes: a mode is unloaded when some in-vacuo mode r has
    -growth_tol <= zeta - zeta_r <= damping_tol (``growth_tol`` None: damping_tol) and
    |f / f_r - 1| <= frequency_tol,
    i.e. the air has moved neither its damping nor its frequency by more. Such a mode (one the air
    barely touches: a fin mode of a model whose fin carries no air loads, an in-plane mode) sits
    near its structural damping at every speed; as the least damped mode it would make the search
    cross zero on noise. The doublet-lattice k method passes over the same branches (``g_hump`` =
    2 ``damping_tol``: g = 2 zeta). A flutter mode at its crossing (zeta near zero) is passed over
    only if its frequency is also within ``frequency_tol`` of an in-vacuo one, which coalescence
    flutter shifts by much more; then the root still follows it (:func:`_tracked_mode`). A
    smaller ``growth_tol`` keeps a clearly growing mode: negative aerodynamic damping near an
    in-vacuo frequency (a one-mode instability) is the air's, not noise."""
    if damping_tol <= 0.0 or frequency_tol <= 0.0 or not len(modes):
        return tuple(modes), ()
    growth_tol = damping_tol if growth_tol is None else growth_tol
    f0 = np.asarray(frequencies_hz, float)
    z0 = np.broadcast_to(np.asarray(damping_ratios, float), f0.shape)
    loaded, unloaded = [], []
    for m in modes:
        dz = m.damping_ratio - z0
        near = (np.abs(m.frequency_hz / f0 - 1.0) <= frequency_tol) & (dz <= damping_tol) & (dz >= -growth_tol)
        (unloaded if near.any() else loaded).append(m)
    return tuple(loaded), tuple(unloaded)


# ---- the problem at one Mach number -------------------------------------------------------------

@dataclass
class ResponseSettings:
    """How each coupled response is run and analysed.

    steps_per_period : flow (and structural) steps per period of the highest in-vacuo mode kept.
    max_time_step : largest flow step in c_r/U (the step is the smaller of the two bounds).
    periods : record length in periods of the lowest in-vacuo mode (or of the flutter-frequency
        estimate, if lower).
    max_inner, inner_tol, q_tol, time_order, integrator : passed to ``aeroelastic_response``.
    perturbation : initial velocity of mode ``excite_mode`` (1-based; or of each of a tuple of
        modes) such that, undamped, its largest normal deflection (one wing; splined by parts: its
        largest translation) would reach ``perturbation`` root chords.
    skip_fraction : start of the record left out of the identification (start-up transient).
    extra_order : poles beyond 2 per structural mode in the pencil (aerodynamic lags, transients).
    min_amplitude : smallest normalised modal amplitude accepted as an aeroelastic mode.
    unloaded_damping_tol, unloaded_frequency_tol : an identified mode within these of an in-vacuo
        mode in damping ratio and in relative frequency is one the air does not load and is passed
        over (:func:`split_unloaded`; 0 keeps every mode).
    min_excitation : an identified mode holding less of the record than this is passed over as
        well (:func:`split_weak`; 0 keeps every mode).
    channel_floor : coordinates whose weighted peak is below this times the largest are left out
        of the identification (round-off; :func:`identify_coupled_modes`).
    confirm_window, confirm_damping_tol : growing modes not found again in the later part of the
        record are passed over (:func:`split_unconfirmed`; None: no check).
    pseudo_levels, s_top : dual-time pseudo steps of the internal iterations (None: the
        defaults of ``aeroelastic_response``); max_inner should cover the pseudo-step cycle.
    """

    steps_per_period: int = 12
    periods: float = 3.0
    max_time_step: float = 0.6
    max_inner: int = 12
    inner_tol: float = 1e-3
    q_tol: float = 1e-6
    time_order: int = 2
    integrator: str = "state_transition"
    perturbation: float = 1e-4
    excite_mode: int | tuple[int, ...] = 1
    skip_fraction: float = 0.1
    extra_order: int = 2
    min_amplitude: float = 0.02
    unloaded_damping_tol: float = 2.5e-3
    unloaded_frequency_tol: float = 5e-3
    unloaded_growth_tol: float | None = None
    min_excitation: float = 8e-3
    channel_floor: float = 1e-6
    confirm_window: float | None = None
    confirm_damping_tol: float = 0.01
    pseudo_levels: int | None = None
    s_top: float | None = None


_STATE_ARRAYS = ("phi_p", "phit_p", "phitt_p", "gam", "gkap", "wup", "wlo", "phi_up", "phi_lo")
_STATE_LISTS = ("hist", "gam_hist")


def _save_state(solver) -> dict:
    st = {k: getattr(solver, k).copy() for k in _STATE_ARRAYS}
    st.update({k: [a.copy() for a in getattr(solver, k)] for k in _STATE_LISTS})
    st["step_count"] = solver.step_count
    return st


def _restore_state(solver, st: dict) -> None:
    for k in _STATE_ARRAYS:
        getattr(solver, k)[...] = st[k]
    for k in _STATE_LISTS:
        for a, b in zip(getattr(solver, k), st[k]):
            a[...] = b
    solver.step_count = st["step_count"]


class FlutterProblem:
    """One Mach number and density: converged steady flow (saved), splined modes, settings.

    Build with :meth:`from_case` (geometry -> grid -> steady solve) or :meth:`from_run` (an
    already converged :class:`~aerotsd.run.RunResult`). ``model`` is the structural
    :class:`~aerotsd.structure.ModalModel` with its damping already set (``with_damping``).
    density in kg/m^3; mass_ratio (optional) only enters the flutter speed index.

    ``parts`` (a list of :class:`~aerotsd.aeroelastic.parts.StructuralPart`): the modes are splined
    by parts onto every surface of every block of the run (one block or several;
    :func:`~aerotsd.aeroelastic.parts.spline_modes_by_parts`), ``exclude`` naming parts left without
    aerodynamic forces; ``length_scale``: metres per case length unit (default 1: the case in
    metres). Without parts the single wing of a one-block run is splined as one surface (``x0``).
    ``c_ref`` is the root chord in metres.
    """

    def __init__(self, run, model, *, density: float, mass_ratio: float | None = None,
                 settings: ResponseSettings | None = None, x0: float | None = None, parts=None,
                 length_scale: float | None = None, exclude=()):
        self.run = run
        self.solver = run.solver
        self.grid = run.grid
        self.length_scale = 1.0 if length_scale is None else float(length_scale)
        self.c_ref = float(run.c_ref) * self.length_scale
        self.mach = float(run.solver.c.mach)
        self.density = float(density)
        self.mass_ratio = None if mass_ratio is None else float(mass_ratio)
        self.settings = settings or ResponseSettings()
        self.model = model.to_si()
        s = self.settings
        excited = (s.excite_mode,) if isinstance(s.excite_mode, int) else tuple(s.excite_mode)
        if not excited or not all(1 <= m <= self.model.n_modes for m in excited):
            raise ValueError(f"excite_mode: must be in 1..{self.model.n_modes}; got {s.excite_mode}")
        if parts is not None:
            self.modes = spline_modes_by_parts(self.model, run.blocks, parts, c_ref=float(run.c_ref),
                                               length_scale=self.length_scale, exclude=exclude)
            self.bc = modal_conditions(run.blocks, self.modes)
            peaks = [float(np.max(np.linalg.norm(self.model.mode_shapes[m - 1, :, :3], axis=1))) for m in excited]
        else:
            if getattr(run, "multiblock", False):
                raise ValueError("parts: a run of several blocks is splined by parts (structure.parts)")
            if x0 is None:
                surf = getattr(run, "surface", None)
                x0 = float(surf.planform.x_le[0]) if surf is not None else 0.0
            self.modes: SplinedModes = spline_modes(self.model, self.grid, self.c_ref, x0)
            bc = SurfaceCondition(self.grid, run.bc.base_up, run.bc.base_lo, 0.0, self.modes.shapes)
            bc.base_up, bc.base_lo = run.bc.base_up.copy(), run.bc.base_lo.copy()   # static slopes, alpha included
            self.bc = bc
            peaks = [float(np.max(np.abs(self.model.component("T3")[m - 1]))) for m in excited]
        for m, peak_m in zip(excited, peaks):
            if peak_m == 0.0:
                raise ValueError(f"excite_mode: mode {m} has no translation at any node")
        self._state = [_save_state(b) for b in block_solvers(self.solver)]
        self.q0dot = np.zeros(self.model.n_modes)
        for m, peak_m in zip(excited, peaks):
            self.q0dot[m - 1] = self.model.omegas[m - 1] * s.perturbation * self.c_ref / peak_m     # 1/s
        self.steady_wall_time_s = float(getattr(run, "stats", {}).get("wall_time_s", 0.0))

    @classmethod
    def from_run(cls, run, model, **kw) -> "FlutterProblem":
        """From a prepared and executed (steady-converged) RunResult."""
        if getattr(run, "error", None):
            raise FlutterSearchError(f"steady solution failed: {run.error}")
        return cls(run, model, **kw)

    @classmethod
    def from_case(cls, case, model, *, base_dir=None, log=None, progress=None, **kw) -> "FlutterProblem":
        """Prepare and converge the steady flow of ``case`` (an :class:`aerotsd.io.case.Case`);
        ``progress`` (:class:`aerotsd.progress.Progress`) shows its iterations."""
        from ..run import execute, prepare

        run = execute(prepare(case, base_dir), log=log, progress=progress)
        return cls.from_run(run, model, **kw)

    @property
    def pseudo_levels(self) -> int | None:
        """Dual-time pseudo steps per cycle of the internal iterations (the coupling's default if unset)."""
        if self.settings.pseudo_levels is not None:
            return self.settings.pseudo_levels
        p = inspect.signature(aeroelastic_response).parameters.get("pseudo_levels")
        return None if p is None else p.default

    def restore(self) -> None:
        """Put the saved steady flow state back into the solver."""
        for b, st in zip(block_solvers(self.solver), self._state):
            _restore_state(b, st)

    def time_step(self, velocity: float, f_estimate: float | None = None) -> tuple[float, float, int]:
        """(dt in c_r/U, dt_s in s, number of steps) for ``velocity`` (m/s); ``f_estimate`` (Hz): the
        flutter-frequency estimate (module docstring)."""
        f = self.model.frequencies_hz
        s = self.settings
        dt_s = min(1.0 / (s.steps_per_period * float(f.max())), s.max_time_step * self.c_ref / velocity)
        f_rec = float(f.min()) if not f_estimate or not math.isfinite(f_estimate) else min(float(f.min()), f_estimate)
        n = int(math.ceil(s.periods / (f_rec * dt_s) - 1e-9))
        return dt_s * velocity / self.c_ref, dt_s, n

    def response(self, velocity: float, log=None, history: AeroelasticHistory | None = None,
                 density: float | None = None, f_estimate: float | None = None) -> AeroelasticHistory:
        """Coupled response at ``velocity`` (m/s) and ``density`` (default: the problem's) from the
        restored steady state; ``history`` (optional) is filled step by step, so it keeps the steps
        before a divergence."""
        dt, _, n = self.time_step(velocity, f_estimate)
        s = self.settings
        kw = {k: getattr(s, k) for k in ("pseudo_levels", "s_top") if getattr(s, k) is not None}
        self.restore()
        rho = self.density if density is None else float(density)
        return aeroelastic_response(self.solver, self.bc, self.modes, self.model, velocity=velocity,
                                    density=rho, c_ref=self.c_ref, dt=dt, n_steps=n, q0dot=self.q0dot,
                                    integrator=s.integrator, time_order=s.time_order, max_inner=s.max_inner,
                                    inner_tol=s.inner_tol, q_tol=s.q_tol, log=log, history=history, **kw)


#: a diverged response is identified while its largest coordinate stays below this multiple of its
#: first-period maximum (the linear part of the growth)
GROWTH_CUT = 10.0


#: a point whose responses used all max_inner internal iterations in more than this fraction of
#: their steps gets a note (the tolerances inner_tol, q_tol were not met there)
INNER_STALL_FRACTION = 0.5


def inner_note(samples, max_inner: int) -> str | None:
    """The note on the internal iterations of a point's responses, or None if they met their
    tolerances in at least half of the steps."""
    f = [s.inner_at_max for s in samples if math.isfinite(s.inner_at_max)]
    if not f or max(f) <= INNER_STALL_FRACTION:
        return None
    return (f"internal iterations: {100 * max(f):.0f} % of the steps of a response used all flutter.max_inner = "
            f"{max_inner} without meeting flutter.inner_tol / q_tol (the step was accepted as it was); raise "
            "max_inner or check the convergence with a step study")


def response_damping(problem: FlutterProblem, velocity: float, log=None, *, density: float | None = None,
                     f_estimate: float | None = None, progress=None) -> DampingSample:
    """Run one response at ``velocity`` (m/s) and ``density`` (default: the problem's) and return its
    critical (least damped) mode; ``f_estimate`` sets the record (:meth:`FlutterProblem.time_step`);
    ``progress`` (:class:`aerotsd.progress.Progress`) shows its steps.

    A diverged flow solution or an unidentifiable record gives a sample with NaN damping and
    ``error`` set (no exception). Exception: when the flow diverges after at least one period of
    the lowest mode, the steps before are identified (up to 90 % of them, and while the largest
    coordinate stays under ``GROWTH_CUT`` times its first-period maximum), and a critical mode with
    negative damping (the growth that made the flow diverge) is kept as an unstable sample, with
    ``note`` saying so.
    """
    s = problem.settings
    dt, dt_s, n = problem.time_step(velocity, f_estimate)
    t0 = _time.perf_counter()
    rho = problem.density if density is None else float(density)
    smp = DampingSample(velocity=float(velocity), damping_ratio=math.nan, frequency_hz=math.nan, dt=dt, dt_s=dt_s,
                        n_steps=n, density=rho, search_value=float(velocity))
    h = AeroelasticHistory()
    diverged = None
    try:
        with (progress or SILENT).stage(f"response M {problem.mach:.3f} V {velocity:.2f} m/s", total=n, unit="steps",
                                        count=lambda: len(h.t), note=lambda: f"inner {h.inner[-1]}" if h.inner else ""):
            problem.response(velocity, history=h, density=rho, f_estimate=f_estimate)
    except SolverDivergence as exc:
        diverged = f"flow diverged: {exc}"
    smp.history, smp.wall_time_s = h, _time.perf_counter() - t0
    if h.inner:
        inner = np.asarray(h.inner)
        smp.inner_mean, smp.inner_at_max = float(inner.mean()), float(np.mean(inner >= s.max_inner))
    identify_response(problem, smp, h.arrays()["q"], diverged)
    if smp.error:
        return smp
    crit = min(smp.modes, key=lambda m: m.damping_ratio)
    if log:
        ld = "" if smp.log_decrement_damping is None else f" (log dec {smp.log_decrement_damping:+.4f})"
        cut = "" if smp.note is None else f"; flow diverged at step {len(h.q) + 1}, identified before it"
        un = f", {len(smp.unloaded)} unloaded mode(s) passed over" if smp.unloaded else ""
        log(f"  M {problem.mach:.3f}  V {velocity:7.2f} m/s: critical mode {crit.frequency_hz:6.2f} Hz, "
            f"damping {crit.damping_ratio:+.4f}{ld}; {len(h.q)} steps, inner {smp.inner_mean:.1f} of "
            f"{s.max_inner} ({100 * smp.inner_at_max:.0f} % at max){cut}{un}, {smp.wall_time_s:.1f} s")
    return smp


def identify_response(problem: FlutterProblem, smp: DampingSample, q: np.ndarray, diverged: str | None = None
                      ) -> DampingSample:
    """Identify the record ``q`` (steps x modes) of the response ``smp`` with the problem's settings
    and set its modes, passed-over modes, critical damping and frequency, log-decrement check (or
    ``error``); ``diverged``: the flow solver's message when the response stopped early (only the
    linear growth is identified, see :func:`response_damping`). Used for new responses and for
    the saved ones of a resumed search (their identification then follows the current settings)."""
    s = problem.settings
    dt_s, n = smp.dt_s, smp.n_steps
    smp.error = smp.note = None
    smp.modes, smp.unloaded, smp.log_decrement_damping = (), (), None
    smp.damping_ratio = smp.frequency_hz = math.nan
    f = problem.model.frequencies_hz
    q = np.asarray(q, float)
    if diverged:
        # identify the linear growth only: up to 90 % of the steps, and before the largest
        # coordinate exceeds GROWTH_CUT times its first-period maximum (the blow-up is not modal)
        n_min = int(math.ceil(n / max(s.periods, 1.0)))      # one period of the lowest mode
        end = 0
        if len(q) >= n_min:
            a = np.max(np.abs(q), axis=1)
            over = np.flatnonzero(a > GROWTH_CUT * a[:n_min].max())
            end = min(int(0.9 * len(q)), int(over[0]) if over.size else len(q))
        if end < n_min:
            smp.error = diverged + (f" (after {len(q)} of {n} steps, {end} of them in the linear range: "
                                    f"too short to identify)")
            return smp
        n_all, q = len(q), q[:end]
    try:
        m_g = getattr(problem.model, "generalized_masses", None)
        weights = np.sqrt(np.ones_like(f) if m_g is None else np.asarray(m_g, float)) * 2.0 * math.pi * f
        kw = dict(order=2 * problem.model.n_modes + s.extra_order, min_amplitude=s.min_amplitude,
                  f_range=(0.2 * f.min(), 2.0 * f.max()), weights=weights, channel_floor=s.channel_floor)
        modes, amps = identify_coupled_modes(q, dt_s, skip_fraction=s.skip_fraction, **kw)
        if not modes:
            raise IdentificationError("no oscillatory mode above the amplitude threshold")
    except IdentificationError as exc:
        smp.error = (diverged + "; " if diverged else "") + f"identification failed: {exc}"
        return smp
    modes, smp.unloaded = _split(problem, modes)
    if s.confirm_window is not None and any(m.damping_ratio < 0.0 for m in modes):
        skip = s.skip_fraction + s.confirm_window * (1.0 - s.skip_fraction)
        try:
            late, _ = identify_coupled_modes(q, dt_s, skip_fraction=skip, **kw)
        except IdentificationError:
            late = ()                                      # nothing confirmed: every mode kept below
        confirmed, unresolved = split_unconfirmed(modes, late, s.confirm_damping_tol)
        if confirmed:
            modes = confirmed
            smp.unloaded = tuple(sorted(smp.unloaded + unresolved, key=lambda m: m.frequency_hz))
    k = int(np.argmin([m.damping_ratio for m in modes]))
    crit = modes[k]
    if diverged:
        if not crit.damping_ratio < 0.0:
            smp.error = diverged + f" (the {n_all} steps before show no growing mode)"
            return smp
        smp.note = diverged + f"; identified from the first {len(q)} of the {n_all} steps before"
    smp.modes, smp.damping_ratio, smp.frequency_hz = modes, crit.damping_ratio, crit.frequency_hz
    smp.log_decrement_damping = _log_decrement_check(q, dt_s, modes + smp.unloaded, k, s.skip_fraction)
    return smp


#: relative frequency within which a mode of the later window is the same mode (split_unconfirmed)
CONFIRM_FREQUENCY_TOL = 0.03


def split_unconfirmed(modes, late, damping_tol: float) -> tuple[tuple, tuple]:
    """(confirmed, unresolved) modes of a record: a growing mode (zeta < 0) is confirmed when the
    identification of the record's later part (``late``, :func:`identify_coupled_modes` with a
    larger skip) has a pole within :data:`CONFIRM_FREQUENCY_TOL` in relative frequency and
    ``damping_tol`` in damping ratio; a decaying one is kept as it is. A physical pole is the same
    in any window of its record; one the pencil adds to fit what no pole describes (the
    non-exponential decay of a stronger mode, the start-up transient) moves or vanishes when the
    window changes, and growing it would make the search cross zero where nothing grows. Decaying
    modes are not checked: a short record does not separate two coalescing modes (frequency
    resolution about 1/T) the same way in every window, and a decaying one cannot make a false
    crossing."""
    found = [m.damping_ratio >= 0.0 or any(abs(p.frequency_hz / m.frequency_hz - 1.0) <= CONFIRM_FREQUENCY_TOL
                                           and abs(p.damping_ratio - m.damping_ratio) <= damping_tol for p in late)
             for m in modes]
    return (tuple(m for m, ok in zip(modes, found) if ok), tuple(m for m, ok in zip(modes, found) if not ok))


def split_weak(modes, min_excitation: float) -> tuple[tuple, tuple]:
    """(excited, weak) identified modes: weak when the mode's ``excitation`` (its share of the
    record, :func:`identify_coupled_modes`) is below ``min_excitation``. The damping of a mode that
    small can be the identification's noise, not the flow's; as the least damped mode it would
    make the search cross zero on noise. A clean but weakly excited flutter mode is passed over
    too (the share alone does not tell the two apart). A mode without an excitation (NaN: an
    earlier file) is kept."""
    weak = tuple(m for m in modes if m.excitation < min_excitation)
    return tuple(m for m in modes if not m.excitation < min_excitation), weak


def _split(problem, modes) -> tuple[tuple, tuple]:
    """(modes, passed over) of a response: the unloaded (:func:`split_unloaded`) and weakly excited
    (:func:`split_weak`) modes are passed over, with the problem's settings; all modes kept when
    none is left (V -> 0)."""
    s, f = problem.settings, problem.model.frequencies_hz
    z_vac = getattr(problem.model, "damping_ratios", None)
    excited, weak = split_weak(modes, s.min_excitation)
    loaded, unloaded = split_unloaded(excited, f, np.zeros_like(f) if z_vac is None else z_vac,
                                      s.unloaded_damping_tol, s.unloaded_frequency_tol, s.unloaded_growth_tol)
    passed = tuple(sorted(unloaded + weak, key=lambda m: m.frequency_hz))
    return (loaded, passed) if loaded else (tuple(modes), ())


def reclassify(problem, smp: DampingSample) -> DampingSample:
    """A saved response's modes split again with the problem's current settings (a resumed search
    may run with other tolerances than the one that saved it), its critical mode taken anew."""
    if smp.error or not (smp.modes or smp.unloaded) or smp.note:
        return smp
    smp.modes, smp.unloaded = _split(problem, tuple(smp.modes) + tuple(smp.unloaded))
    crit = min(smp.modes, key=lambda m: m.damping_ratio)
    smp.damping_ratio, smp.frequency_hz = crit.damping_ratio, crit.frequency_hz
    return smp


def _diverged_message(smp: DampingSample) -> str | None:
    """The flow solver's message of a saved response that stopped early (its note or error), or None."""
    for txt in (smp.note, smp.error):
        if txt and txt.startswith("flow diverged"):
            return re.split(r" \(after | \(the |; identified from |; identification failed", txt)[0]
    return None


def reidentify(problem, smp: DampingSample) -> DampingSample:
    """A saved response identified again from its record with the problem's current settings
    (:func:`identify_response`); without a record its saved modes are split again
    (:func:`reclassify`)."""
    q = None if smp.history is None else np.asarray(smp.history.q, float)
    if q is None or q.ndim != 2 or q.shape[0] < 2:
        return reclassify(problem, smp)
    return identify_response(problem, smp, q, _diverged_message(smp))


def _pole_fit(q: np.ndarray, dt_s: float, modes, skip_fraction: float):
    """(record y, basis, coefficients) of the least-squares fit of a constant and the identified
    modes' known poles (columns 1 + 2k, 2 + 2k: Re and Im of exp(s_k t)) to every coordinate of
    the record after its first ``skip_fraction``."""
    y = q[int(skip_fraction * q.shape[0]):]
    t = np.arange(y.shape[0]) * dt_s
    s_all = [complex(m.decay_rate, 2 * math.pi * m.damped_frequency_hz) for m in modes]
    basis = np.column_stack([np.ones_like(t)] + [f(np.exp(sk * t)) for sk in s_all for f in (np.real, np.imag)])
    coef, *_ = np.linalg.lstsq(basis, y, rcond=None)
    return y, basis, coef


def _log_decrement_check(q: np.ndarray, dt_s: float, modes, k: int, skip_fraction: float) -> float | None:
    """Logarithmic decrement of the critical mode ``modes[k]``: on each coordinate, the other
    identified modes are fitted (with the critical one) by least squares on their known poles and
    subtracted; the coordinate where the critical mode's part is largest is kept. A clean one-mode
    signal then gives its damping independently of the pencil's estimate (None: too few peaks)."""
    y, basis, coef = _pole_fit(q, dt_s, modes, skip_fraction)
    ck = coef[1 + 2 * k:3 + 2 * k]                          # the critical mode's columns
    part = basis[:, 1 + 2 * k:3 + 2 * k] @ ck
    c = int(np.argmax(np.max(np.abs(part), axis=0)))
    others = y[:, c] - basis @ coef[:, c] + part[:, c]      # residual + the critical mode's part
    try:
        return float(logarithmic_decrement(others, dt_s, remove_mean=False).modes[0].damping_ratio)
    except IdentificationError:
        return None


# ---- bracketing and refinement ------------------------------------------------------------------

def find_zero_crossing(func, x_guess: float, *, growth: float = 1.1, max_bracket: int = 8, f_tol: float = 1e-3,
                       x_rtol: float = 5e-3, max_evals: int = 14, x_min: float = 0.0, revalue=None, sweep=()):
    """Zero of a function positive below and negative above its root (damping versus speed).

    ``func(x) -> float`` (NaN for a failed evaluation). Bracket: from ``x_guess`` step
    geometrically by ``growth`` upwards while func > 0 (downwards while func < 0), by up to
    growth^2 where the secant through the last two points puts the zero further
    (:func:`_bracket_step`), at most ``max_bracket`` steps. Refinement: regula falsi with the
    Illinois modification on the bracket until the new value has |func| < ``f_tol`` or the bracket is narrower than
    ``x_rtol`` (relative). The root returned is the linear interpolation between the two
    closest evaluations of opposite sign.

    ``revalue(x, x_other) -> float`` (optional): the value at an evaluated x to interpolate with
    when the other end of the bracket is x_other (the sign of func decides the bracket; the
    flutter search interpolates the damping of the mode going unstable, which on the stable side
    need not be the least damped one).
    ``sweep`` (ascending x): evaluated first, in order, until func <= 0; the first such x and
    the one before bracket the root (the lowest crossing the sweep resolves). When the first is
    already <= 0 the bracket steps down from it; when none is, the bracket starts at ``x_guess``
    as without a sweep. Returns (root, evaluations [(x, f)]); raises
    :class:`FlutterSearchError` (with the evaluations) if no sign change or a failed evaluation.
    """
    evals: list[tuple[float, float]] = []
    done: dict[float, float] = {}

    def ev(x):
        x = float(x)
        if x in done:                       # a sweep speed again: not recomputed
            return done[x]
        v = float(func(x))
        evals.append((x, v))
        done[x] = v
        if not math.isfinite(v):
            raise FlutterSearchError(f"evaluation at {x:.6g} failed", evals)
        return v

    lower = upper = None
    for x in sorted(float(v) for v in sweep):
        fx = ev(x)
        if fx <= 0.0:
            upper = (x, fx)
            break
        lower = (x, fx)
    if upper is not None and upper[1] == 0.0:
        return upper[0], evals
    if upper is not None and lower is not None:
        a, fa, b, fb = *lower, *upper
    else:
        x0 = upper[0] if upper is not None else float(x_guess)
        a, fa, b, fb = _expand_bracket(ev, x0, ev(x0), growth, max_bracket, x_min, evals)
        if fa == 0.0 or fb == 0.0:
            return (a if fa == 0.0 else b), evals
    return _refine(ev, a, fa, b, fb, evals, f_tol, x_rtol, max_evals, revalue)


def _expand_bracket(ev, a, fa, growth, max_bracket, x_min, evals):
    """Geometric bracket expansion from (a, fa) (:func:`find_zero_crossing`): (a, fa, b, fb) of
    opposite signs, or with fa or fb == 0."""
    x_guess = a
    if fa == 0.0:
        return a, fa, a, fa
    up = fa > 0.0
    prev = None
    for _ in range(max_bracket):
        b = _bracket_step(a, fa, prev, growth, up)
        if b <= x_min:
            raise FlutterSearchError(f"no zero crossing above {x_min:.6g}", evals)
        fb = ev(b)
        if (fb > 0.0) != (fa > 0.0) or fb == 0.0:
            break
        prev, (a, fa) = (a, fa), (b, fb)
    else:
        lo, hi = sorted((x_guess, a))
        raise FlutterSearchError(f"no zero crossing between {lo:.6g} and {hi:.6g} after {max_bracket} steps "
                                 f"(factor {growth})", evals)
    return a, fa, b, fb


def _refine(ev, a, fa, b, fb, evals, f_tol, x_rtol, max_evals, revalue):
    """Regula falsi (Illinois) on the bracket [a, b] (:func:`find_zero_crossing`)."""
    stored = dict(evals)

    def val(x, other):
        return stored[x] if revalue is None else float(revalue(x, other))

    # regula falsi (Illinois) on [a, b], fa, fb of opposite sign; wa, wb: Illinois weights
    wa = wb = 1.0
    side = 0
    while len(evals) < max_evals:
        if abs(b - a) <= x_rtol * min(abs(a), abs(b)):
            break
        ga, gb = wa * val(a, b), wb * val(b, a)
        c = (a * gb - b * ga) / (gb - ga)
        fc = ev(c)
        stored[c] = fc
        same_as_b = (fc > 0.0) == (fb > 0.0)
        if fc == 0.0 or abs(val(c, a if same_as_b else b)) < f_tol:
            break
        if same_as_b:
            b, fb, wb = c, fc, 1.0
            if side == -1:
                wa *= 0.5
            side = -1
        else:
            a, fa, wa = c, fc, 1.0
            if side == 1:
                wb *= 0.5
            side = 1
    return _interpolated_root(evals), evals


def _bracket_step(a: float, fa: float, prev, growth: float, up: bool, overshoot: float = 1.25) -> float:
    """Next point of the bracket expansion from ``a`` (up or down). A step of ``growth``; after two
    evaluations of one sign whose |f| falls (``prev`` = (x, f) before a), the step aims past the
    secant's zero (``overshoot`` times its distance, in log x), between growth and growth^2: a
    damping that falls slowly far from its root is bracketed in fewer responses (linear damping
    with its root at 0.385 of the start: 6 steps of at most 1.21 instead of 11 of 1.1)."""
    lg = math.log(growth)
    step = lg
    if prev is not None and abs(fa) < abs(prev[1]) and fa != prev[1]:
        xs = a - fa * (a - prev[0]) / (fa - prev[1])
        if xs > 0.0 and (xs > a) == up:
            step = min(max(overshoot * abs(math.log(xs / a)), lg), 2.0 * lg)
    return a * math.exp(step if up else -step)


def _interpolated_root(evals, values=None):
    """Zero of the linear interpolant between the closest pair of opposite-sign evaluations;
    ``values`` (same order) are interpolated at it too. Returns root or (root, value)."""
    xs = np.array([e[0] for e in evals])
    fs = np.array([e[1] for e in evals])
    ok = np.isfinite(fs)
    best, pair = math.inf, None
    for i in np.flatnonzero(ok & (fs > 0)):
        for j in np.flatnonzero(ok & (fs <= 0)):
            d = abs(xs[i] - xs[j])
            if d < best:
                best, pair = d, (i, j)
    if pair is None:
        raise FlutterSearchError("no pair of evaluations of opposite sign", evals)
    i, j = pair
    w = fs[i] / (fs[i] - fs[j])
    x = xs[i] + w * (xs[j] - xs[i])
    if values is None:
        return float(x)
    v = np.asarray(values, float)
    return float(x), float(v[i] + w * (v[j] - v[i]))


def _tracked_mode(stable: DampingSample, unstable: DampingSample, match: float = 0.25,
                  ambiguity: float = 0.08):
    """(damping, frequency) in ``stable`` of the mode nearest in frequency (within ``match``,
    relative) to the critical mode of ``unstable``: among its kept modes, or, if none is that near,
    among those passed over (the unstable mode may have been passed over when stable); its
    critical mode if none is that near. A passed-over mode never displaces a kept one: an unloaded
    mode sitting at its structural damping next to the flutter branch would otherwise stop the
    search at the stable sample.

    Modes within ``ambiguity`` (relative to the unstable frequency) of that nearest one, as two
    modes about to coalesce are, cannot be told apart by frequency: the least damped of them is
    taken (the one going unstable, or the conservative choice: the root comes out nearer the
    stable sample). The nearer in frequency can be the branch moving away, whose larger damping
    keeps the regula falsi on one side of the root (a heavily damped pole a little nearer than the
    mode going unstable holds the search to small steps from its unstable end)."""
    fu = unstable.frequency_hz

    def _near(modes):
        return [m for m in modes if m.damping_ratio > 0.0 and abs(m.frequency_hz - fu) <= match * fu]

    near = _near(stable.modes) or _near(stable.unloaded)
    if not near:
        return stable.damping_ratio, stable.frequency_hz
    d0 = min(abs(m.frequency_hz - fu) for m in near)
    m = min((m for m in near if abs(m.frequency_hz - fu) <= d0 + ambiguity * fu), key=lambda m: m.damping_ratio)
    return m.damping_ratio, m.frequency_hz


def _tracked_damping(stable: DampingSample, unstable: DampingSample) -> float:
    return _tracked_mode(stable, unstable)[0]


def _tracked_root(samples, match: float = 0.25, key=lambda s: s.velocity,
                  ambiguity: float = 0.08) -> tuple[float, float]:
    """Flutter speed (``key``: the search variable) and frequency between the closest stable /
    unstable pair of samples.

    The critical mode can differ between the two (another mode least damped below flutter): on
    the stable side the mode going unstable is found by :func:`_tracked_mode`, so that one mode's
    damping and frequency are interpolated.
    """
    ok = [s for s in samples if math.isfinite(s.damping_ratio)]
    pos = [s for s in ok if s.damping_ratio > 0.0]
    neg = [s for s in ok if s.damping_ratio <= 0.0]
    if not pos or not neg:
        raise FlutterSearchError("no pair of responses of opposite damping sign", samples)
    pairs = [(p, n) for p in pos for n in neg]
    pairs = [pn for pn in pairs if key(pn[0]) < key(pn[1])] or pairs     # stable below unstable first
    a, b = min(pairs, key=lambda pn: abs(key(pn[0]) - key(pn[1])))
    za, fa = _tracked_mode(a, b, match, ambiguity)
    w = za / (za - b.damping_ratio)
    return key(a) + w * (key(b) - key(a)), fa + w * (b.frequency_hz - fa)


def matched_state(mach: float, eas: float) -> tuple[float, float, float]:
    """(altitude m, true speed m/s, density kg/m^3) of the ISA point at Mach ``mach`` whose
    equivalent air speed is ``eas``: q = rho0 EAS^2 / 2 = gamma p M^2 / 2 gives the pressure,
    hence the altitude; V = M a(h)."""
    from ..atmosphere import GAMMA, RHO0, altitude_from_pressure, isa

    p = RHO0 * eas * eas / (GAMMA * mach * mach)
    h = altitude_from_pressure(p)
    at = isa(h)
    return h, mach * at.speed_of_sound_m_s, at.density_kg_m3


def _critical_mode(problem, samples) -> int:
    """1-based in-vacuo mode whose coordinate carries most of the flutter mode in the unstable
    sample nearest the flutter point: the identified modes' poles (loaded and unloaded) are fitted
    to every coordinate by least squares (as in :func:`_log_decrement_check`), and the critical
    mode's amplitude |c_r| sqrt(K_r) is compared over the coordinates. A projection on the
    flutter frequency alone leaks a large neighbour 2 Hz away into it over a short record."""
    bad = [s for s in samples if math.isfinite(s.damping_ratio) and s.damping_ratio <= 0 and s.history is not None]
    if not bad:
        return 0
    s = min(bad, key=lambda s: abs(s.damping_ratio))
    q = np.asarray(s.history.q, float)
    if q.ndim != 2 or q.shape[0] < 8 or not s.modes:
        return 0
    modes = tuple(s.modes) + tuple(s.unloaded)
    k = int(np.argmin([abs(m.frequency_hz - s.frequency_hz) for m in modes]))     # the sample's critical mode
    _, _, coef = _pole_fit(q, s.dt_s, modes, problem.settings.skip_fraction)
    amp = np.hypot(coef[1 + 2 * k], coef[2 + 2 * k]) * np.sqrt(problem.model.generalized_stiffnesses)
    return int(np.argmax(amp)) + 1


def find_flutter(problem: FlutterProblem, v_guess: float, *, growth: float = 1.1, max_bracket: int = 8,
                 damping_tol: float = 1e-3, speed_rtol: float = 5e-3, max_samples: int = 14,
                 b_s: float | None = None, omega_alpha: float | None = None, b_ref: float | None = None,
                 structural_g: float | None = None, search: str = "density", altitude_m: float | None = None,
                 log=None, replay=None, on_sample=None, progress=None, sweep=()) -> FlutterPoint:
    """Flutter point of ``problem`` by :func:`find_zero_crossing` on the critical damping.

    ``search = "density"``: speed varied at the problem's Mach number and density (``altitude_m``,
    if given, is that density's ISA altitude, for the outputs); ``"matched"``: the ISA altitude
    varied at the problem's Mach number, V = M a(h) and rho = rho(h) (:func:`matched_state`), the
    search variable being the equivalent air speed (so ``damping_tol``, ``speed_rtol`` and
    ``growth`` apply to it), started from ``altitude_m`` (``v_guess`` is not used).
    The reported point interpolates one mode between the closest stable and unstable responses
    (:func:`_tracked_root`) in the search variable.

    v_guess (m/s) starts the bracket (expanded by ``growth`` per step, ``max_bracket`` steps);
    refined to |damping| < ``damping_tol`` or a bracket narrower than ``speed_rtol``.
    b_s (m) and omega_alpha (rad/s) define fsi and freq_ratio (NaN where not given); b_ref (m,
    default half the root chord) the reduced frequency.
    Raises :class:`FlutterSearchError` (its ``samples`` hold the responses) when there is no point.
    ``sweep`` (m/s, search density): speeds sampled first, upwards, until one is unstable; it and
    the stable one below bracket the point, the lowest crossing the sweep resolves (a damping that
    changes sign several times, as in a transonic dip, is not bracketed from v_guess alone).
    ``replay(v) -> DampingSample | None``: a saved response at speed v, used instead of computing it
    (resuming from a checkpoint); ``on_sample(samples)`` is called after every response.
    ``progress`` (:class:`aerotsd.progress.Progress`) shows the steps of every computed response.
    """
    from ..atmosphere import equivalent_airspeed

    if search not in ("density", "matched"):
        raise ValueError(f"search: must be 'density' or 'matched', got {search!r}")
    if sweep and search != "density":
        raise ValueError("sweep: speeds of a search at constant density only")
    t0 = _time.perf_counter()
    samples: list[DampingSample] = []
    M = problem.mach

    def state(x):
        if search == "matched":
            return matched_state(M, x)
        return altitude_m, x, problem.density

    def damping(x):
        _, v, rho = state(x)
        smp = replay(v) if replay is not None else None
        if smp is not None:
            smp = reidentify(problem, smp)
        if smp is None:
            f_est = next((p.frequency_hz for p in reversed(samples) if math.isfinite(p.frequency_hz)), None)
            shown = {} if progress is None else dict(progress=progress)     # (stand-ins without it in tests)
            smp = response_damping(problem, v, log=log, density=rho, f_estimate=f_est, **shown)
        elif log:
            log(f"  M {M:.3f}  V {v:7.2f} m/s: damping {smp.damping_ratio:+.4f} (saved response)")
        smp.search_value, smp.density = float(x), float(rho)
        samples.append(smp)
        if on_sample is not None:
            on_sample(samples)
        by_x[float(x)] = smp
        if smp.error and log:
            log(f"  M {M:.3f}  V {v:7.2f} m/s: {smp.error}")
        return smp.damping_ratio

    def revalue(x, x_other):
        s, o = by_x[x], by_x[x_other]
        return _tracked_damping(s, o) if s.damping_ratio > 0.0 >= o.damping_ratio else s.damping_ratio

    by_x: dict[float, DampingSample] = {}
    if search == "matched":
        from ..atmosphere import isa

        if altitude_m is None:
            raise ValueError("altitude_m: a matched search starts from an altitude (m)")
        at = isa(altitude_m)
        x_guess = float(equivalent_airspeed(M * at.speed_of_sound_m_s, at.density_kg_m3))
    else:
        x_guess = float(v_guess)
    try:
        find_zero_crossing(damping, x_guess, growth=growth, max_bracket=max_bracket, f_tol=damping_tol,
                           x_rtol=speed_rtol, max_evals=max_samples, revalue=revalue, sweep=sweep)
    except FlutterSearchError as exc:
        bad = [s for s in samples if s.error]
        msg = str(exc).replace("evaluation at", "response at") + (f": {bad[-1].error}" if bad else "")
        raise FlutterSearchError(f"M = {M}: {msg}", samples) from None
    x, f = _tracked_root(samples, key=lambda s: s.search_value)
    h, V, rho = state(x)
    g = structural_g if structural_g is not None else float(2.0 * np.max(problem.model.damping_ratios))
    mu = problem.mass_ratio
    b = 0.5 * problem.c_ref if b_ref is None else float(b_ref)
    qty = point_quantities(V, rho, f, b, mach=M, mass_ratio=mu, b_s=b_s, omega_alpha=omega_alpha, altitude_m=h)
    return FlutterPoint(mach=M, density=rho, mass_ratio=mu, flutter_speed_m_s=V, flutter_frequency_hz=f,
                        samples=samples, structural_g=g, wall_time_s=_time.perf_counter() - t0,
                        steady_wall_time_s=problem.steady_wall_time_s, critical_mode=_critical_mode(problem, samples),
                        search=search, **qty)

