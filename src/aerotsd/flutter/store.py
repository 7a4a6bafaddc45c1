"""Flutter results in HDF5: the points and their responses, written and read back; checkpoints.

Layout of a point group (``/M0.960`` in ``flutter.h5``, the root of a checkpoint file): attributes of
the :class:`FlutterPoint`, one subgroup ``sample_NN`` per response with its attributes (velocity m/s,
damping, frequency Hz, time step, identified modes as JSON) and datasets t (s), q, qdot (1/s),
Q (N m), CL, inner.

Checkpoints (``OUTDIR/checkpoints/M0.960.h5``): a point's responses saved as each one finishes, and
the point itself once found, stamped with a fingerprint of the resolved case and the point. A run
with ``resume`` takes a finished point from it as it is and replays the saved responses of an
unfinished one (the search is deterministic: the same case asks for the same speeds), so an
interrupted run loses at most the response it was computing. A checkpoint of another case or point
(fingerprint differs) is not used.
"""

from __future__ import annotations

import hashlib
import json
import math
import os
from pathlib import Path

from ..aeroelastic.coupling import AeroelasticHistory
from .identify import IdentifiedMode
from .search import DampingSample, FlutterPoint

__all__ = ["write_point_group", "read_point_group", "read_flutter_h5", "checkpoint_path", "fingerprint",
           "legacy_fingerprint", "analysis_stamp", "unused_samples",
           "save_checkpoint", "load_checkpoint", "cached_sample"]

_POINT_FLOATS = ("mach", "density", "flutter_speed_m_s", "flutter_frequency_hz", "fsi", "freq_ratio",
                 "structural_g", "wall_time_s", "steady_wall_time_s")
#: written since the general outputs (issue 11); NaN when reading an earlier file
_POINT_FLOATS_NEW = ("eas_m_s", "keas", "dynamic_pressure_pa", "reduced_frequency", "altitude_m",
                     "speed_of_sound_m_s", "mach_of_speed")
_SAMPLE_FLOATS = ("velocity", "damping_ratio", "frequency_hz", "dt", "dt_s", "wall_time_s")
_SAMPLE_FLOATS_NEW = ("density", "search_value", "inner_mean", "inner_at_max")
_MODE_FIELDS = ("frequency_hz", "omega_rad_s", "damped_frequency_hz", "damping_ratio", "decay_rate", "amplitude",
                "phase_rad")
_MODE_FIELDS_NEW = ("excitation",)      # written since the excitation test; NaN when reading an earlier file
_HISTORY = ("t", "q", "qdot", "Q", "CL", "inner")


def write_sample(g, s: DampingSample) -> None:
    for k in _SAMPLE_FLOATS + _SAMPLE_FLOATS_NEW:
        g.attrs[k] = float(getattr(s, k))
    g.attrs["n_steps"] = int(s.n_steps)
    g.attrs["log_decrement_damping"] = math.nan if s.log_decrement_damping is None else s.log_decrement_damping
    g.attrs["error"] = s.error or ""
    g.attrs["note"] = s.note or ""
    g.attrs["modes"] = json.dumps([{k: float(getattr(m, k)) for k in _MODE_FIELDS + _MODE_FIELDS_NEW} for m in s.modes])
    g.attrs["unloaded_modes"] = json.dumps([{k: float(getattr(m, k)) for k in _MODE_FIELDS + _MODE_FIELDS_NEW} for m in s.unloaded])
    if s.history is not None:
        for k, v in s.history.arrays().items():
            g.create_dataset(k, data=v)
        g.attrs["response_wall_time_s"] = float(s.history.wall_time)


def _mode(d: dict) -> IdentifiedMode:
    if all(k in d for k in _MODE_FIELDS):
        return IdentifiedMode(**{k: float(d[k]) for k in _MODE_FIELDS},
                              **{k: float(d.get(k, math.nan)) for k in _MODE_FIELDS_NEW})
    # files that kept frequency, damping and amplitude only: the rest follows from them (phase unknown)
    f, z = float(d["frequency_hz"]), float(d["damping_ratio"])
    w = 2.0 * math.pi * f
    return IdentifiedMode(frequency_hz=f, omega_rad_s=w, damped_frequency_hz=f * math.sqrt(max(1.0 - z * z, 0.0)),
                          damping_ratio=z, decay_rate=-z * w, amplitude=float(d.get("amplitude", math.nan)),
                          phase_rad=math.nan)


def read_sample(g) -> DampingSample:
    a = g.attrs
    ld = float(a.get("log_decrement_damping", math.nan))
    s = DampingSample(**{k: float(a[k]) for k in _SAMPLE_FLOATS}, n_steps=int(a["n_steps"]),
                      **{k: float(a.get(k, math.nan)) for k in _SAMPLE_FLOATS_NEW},
                      modes=tuple(_mode(d) for d in json.loads(a.get("modes", "[]"))),
                      unloaded=tuple(_mode(d) for d in json.loads(a.get("unloaded_modes", "[]"))),
                      log_decrement_damping=None if math.isnan(ld) else ld,
                      error=str(a.get("error", "")) or None, note=str(a.get("note", "")) or None)
    if all(k in g for k in _HISTORY):
        arr = {k: g[k][()] for k in _HISTORY}
        s.history = AeroelasticHistory(t=list(arr["t"]), q=list(arr["q"]), qdot=list(arr["qdot"]), Q=list(arr["Q"]),
                                       CL=list(arr["CL"]), inner=list(arr["inner"]),
                                       wall_time=float(a.get("response_wall_time_s", 0.0)))
    return s


def _write_samples(g, samples) -> None:
    for i, s in enumerate(samples):
        write_sample(g.create_group(f"sample_{i:02d}"), s)


def _read_samples(g) -> list[DampingSample]:
    names = sorted((k for k in g if k.startswith("sample_")), key=lambda k: int(k.split("_")[1]))
    return [read_sample(g[k]) for k in names]


def write_point_group(g, p: FlutterPoint) -> None:
    for k in _POINT_FLOATS + _POINT_FLOATS_NEW:
        g.attrs[k] = float(getattr(p, k))
    g.attrs["critical_mode"], g.attrs["search"] = int(p.critical_mode), p.search
    g.attrs["mass_ratio"] = math.nan if p.mass_ratio is None else float(p.mass_ratio)
    g.attrs["status"], g.attrs["message"] = p.status, p.message
    _write_samples(g, p.samples)


def read_point_group(g) -> FlutterPoint:
    a = g.attrs
    mu = float(a["mass_ratio"])
    return FlutterPoint(**{k: float(a[k]) for k in _POINT_FLOATS}, mass_ratio=None if math.isnan(mu) else mu,
                        **{k: float(a.get(k, math.nan)) for k in _POINT_FLOATS_NEW},
                        critical_mode=int(a.get("critical_mode", 0)), search=str(a.get("search", "density")),
                        samples=_read_samples(g), status=str(a["status"]), message=str(a["message"]))


def read_flutter_h5(path) -> list[FlutterPoint]:
    """The points of a ``flutter.h5`` (with every response), in Mach order."""
    import h5py

    with h5py.File(path, "r") as f:
        return [read_point_group(f[k]) for k in sorted(f) if k.startswith("M")]


# ---- checkpoints -------------------------------------------------------------------------------

def checkpoint_path(outdir, mach: float) -> Path:
    return Path(outdir) / "checkpoints" / f"M{mach:.3f}.h5"


#: parts of a resolved flutter case that cannot change a point's responses: the other points, the
#: doublet-lattice settings, the experiment table and the outputs (adding a Mach point to a case
#: keeps the checkpoints of the others), and the steady restarts (they change how the steady solve
#: reaches its state, not the state beyond steady.tol, and act only where it would have diverged)
NOT_IN_FINGERPRINT = (("flutter", "points"), ("flutter", "mach"), ("flutter", "dlm"), ("flutter", "experiment"),
                      ("flutter", "experiment_label"), ("output",), ("steady", "restarts"))


#: settings of the identification and of the search: they decide how a response is read and which
#: speeds are sampled, not the response. A checkpoint saved with other values is resumed with its
#: responses identified again (:data:`ANALYSIS_SETTINGS` give its analysis stamp).
ANALYSIS_SETTINGS = tuple(("flutter", k) for k in (
    "skip_fraction", "extra_order", "min_excitation", "channel_floor", "unloaded_damping_tol",
    "unloaded_frequency_tol", "unloaded_growth_tol", "confirm_window", "confirm_damping_tol", "growth", "max_bracket", "damping_tol", "speed_rtol", "max_samples"))

#: settings added since checkpoints were first written, left out of the stamp of those earlier files
#: (:func:`legacy_fingerprint`)
ADDED_SINCE_V1 = (("flutter", "extra_order"), ("flutter", "unloaded_growth_tol"), ("flutter", "confirm_window"),
                  ("flutter", "confirm_damping_tol"))


def _pop(d: dict, paths) -> dict:
    for path in paths:
        node = d
        for k in path[:-1]:
            node = node.get(k, {}) if isinstance(node, dict) else {}
        if isinstance(node, dict):
            node.pop(path[-1], None)
    return d


def fingerprint(case_yaml: str, point, *, _leave_out=NOT_IN_FINGERPRINT + ANALYSIS_SETTINGS) -> str:
    """sha256 of the resolved case (without :data:`NOT_IN_FINGERPRINT` and
    :data:`ANALYSIS_SETTINGS`: what makes the responses), the point (Mach, density, mass ratio,
    first speed) and the version."""
    import yaml

    from .. import __version__

    case_yaml = yaml.safe_dump(_pop(yaml.safe_load(case_yaml), _leave_out), sort_keys=True)
    key = json.dumps([__version__, case_yaml, float(point.mach), None if point.density is None else float(point.density),
                      None if point.mass_ratio is None else float(point.mass_ratio), float(point.velocity_guess)]
                     + ([point.search, point.altitude_m] if getattr(point, "search", "density") != "density"
                        or getattr(point, "altitude_m", None) is not None else []))
    return hashlib.sha256(key.encode()).hexdigest()


def legacy_fingerprint(case_yaml: str, point) -> str:
    """The stamp of a checkpoint written before :data:`ANALYSIS_SETTINGS` were left out (the
    analysis settings in, the later settings :data:`ADDED_SINCE_V1` out): its responses are
    those of the case when the rest agrees."""
    return fingerprint(case_yaml, point, _leave_out=NOT_IN_FINGERPRINT + ADDED_SINCE_V1)


#: raised when the identification rules change in code, so that a resumed search identifies its
#: saved records again (part of the analysis stamp; 1: the stamps written before it)
IDENTIFICATION_REVISION = 2


def analysis_stamp(case_yaml: str, point=None) -> str:
    """sha256 of the case's :data:`ANALYSIS_SETTINGS`, the point's speed sweep and
    :data:`IDENTIFICATION_REVISION`."""
    import yaml

    d = yaml.safe_load(case_yaml)
    vals = []
    for path in ANALYSIS_SETTINGS:
        node = d
        for k in path:
            node = node.get(k) if isinstance(node, dict) else None
        vals.append(node)
    sweep = getattr(point, "sweep", None)
    if sweep:
        vals.append([float(v) for v in sweep])
    if IDENTIFICATION_REVISION > 1:
        vals.append({"identification": IDENTIFICATION_REVISION})
    return hashlib.sha256(json.dumps(vals).encode()).hexdigest()


def save_checkpoint(path, stamp: str, samples, point: FlutterPoint | None = None, analysis: str = "",
                    spare=()) -> Path:
    """Write the responses so far (and the point when found) to ``path``, atomically (a crash
    while writing leaves the previous checkpoint). ``spare``: saved responses the search has not
    asked for (a resumed search with other settings may take another path): kept in the file's
    ``spare`` group for a later resume, not part of the point."""
    import h5py

    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    tmp = path.with_name(path.name + ".part")
    with h5py.File(tmp, "w") as f:
        f.attrs["fingerprint"] = stamp
        f.attrs["analysis"] = analysis
        f.attrs["finished"] = point is not None
        if point is not None:
            write_point_group(f, point)
        else:
            _write_samples(f, samples)
        if len(spare):
            _write_samples(f.create_group("spare"), spare)
    os.replace(tmp, path)
    return path


def load_checkpoint(path, stamp: str, analysis: str | None = None, legacy: str | None = None
                    ) -> tuple[list[DampingSample], FlutterPoint | None, str]:
    """(saved responses, the finished point or None, why nothing was used or a note) of ``path``.
    ``stamp``: the responses' :func:`fingerprint` (``legacy``: also accepted, an earlier file's,
    :func:`legacy_fingerprint`); ``analysis``: the :func:`analysis_stamp` of the settings now. A
    finished point saved with other analysis settings (or an earlier file's) is returned
    unfinished: its responses are identified again and its search goes on from them."""
    import h5py

    path = Path(path)
    if not path.exists():
        return [], None, "no checkpoint"
    try:
        with h5py.File(path, "r") as f:
            saved = str(f.attrs.get("fingerprint", ""))
            if saved != stamp and (legacy is None or saved != legacy):
                return [], None, f"{path.name} is of another case or point (fingerprint differs): not used"
            same = analysis is None or str(f.attrs.get("analysis", "")) == analysis
            spare = _read_samples(f["spare"]) if "spare" in f else []
            if bool(f.attrs.get("finished", False)):
                p = read_point_group(f)
                if same:
                    return p.samples, p, ""
                return p.samples + spare, None, (f"{path.name}: saved with other identification or search "
                                                 "settings: its responses are identified again")
            return _read_samples(f) + spare, None, ""
    except (OSError, KeyError, ValueError, RuntimeError, TypeError) as exc:    # h5py on a damaged file
        return [], None, f"{path.name} could not be read ({exc}): not used"


def unused_samples(saved, samples, rtol: float = 1e-12) -> list[DampingSample]:
    """The saved responses at speeds none of ``samples`` has (a checkpoint's ``spare``)."""
    return [s for s in saved if cached_sample(samples, s.velocity, rtol) is None]


def cached_sample(samples, velocity: float, rtol: float = 1e-12) -> DampingSample | None:
    """The saved response at ``velocity`` (the same speed to ``rtol``), if any. Failed responses
    are replayed too: with the same fingerprint they would fail the same way."""
    for s in samples:
        if abs(s.velocity - velocity) <= rtol * abs(velocity):
            return s
    return None

