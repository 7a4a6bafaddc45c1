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


def fingerprint(case_yaml: str, point) -> str:
    """sha256 of the resolved case (without :data:`NOT_IN_FINGERPRINT`), the point (Mach, density,
    mass ratio, first speed) and the version."""
    import yaml

    from .. import __version__

    d = yaml.safe_load(case_yaml)
    for path in NOT_IN_FINGERPRINT:
        node = d
        for k in path[:-1]:
            node = node.get(k, {}) if isinstance(node, dict) else {}
        if isinstance(node, dict):
            node.pop(path[-1], None)
    case_yaml = yaml.safe_dump(d, sort_keys=True)
    key = json.dumps([__version__, case_yaml, float(point.mach), None if point.density is None else float(point.density),
                      None if point.mass_ratio is None else float(point.mass_ratio), float(point.velocity_guess)]
                     + ([point.search, point.altitude_m] if getattr(point, "search", "density") != "density"
                        or getattr(point, "altitude_m", None) is not None else []))
    return hashlib.sha256(key.encode()).hexdigest()


def save_checkpoint(path, stamp: str, samples, point: FlutterPoint | None = None) -> Path:
    """Write the responses so far (and the point when found) to ``path``, atomically (a crash
    while writing leaves the previous checkpoint)."""
    import h5py

    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    tmp = path.with_name(path.name + ".part")
    with h5py.File(tmp, "w") as f:
        f.attrs["fingerprint"] = stamp
        f.attrs["finished"] = point is not None
        if point is not None:
            write_point_group(f, point)
        else:
            _write_samples(f, samples)
    os.replace(tmp, path)
    return path


def load_checkpoint(path, stamp: str) -> tuple[list[DampingSample], FlutterPoint | None, str]:
    """(saved responses, the finished point or None, why nothing was used or "") of ``path``."""
    import h5py

    path = Path(path)
    if not path.exists():
        return [], None, "no checkpoint"
    try:
        with h5py.File(path, "r") as f:
            if str(f.attrs.get("fingerprint", "")) != stamp:
                return [], None, f"{path.name} is of another case or point (fingerprint differs): not used"
            if bool(f.attrs.get("finished", False)):
                p = read_point_group(f)
                return p.samples, p, ""
            return _read_samples(f), None, ""
    except (OSError, KeyError, ValueError, RuntimeError, TypeError) as exc:    # h5py on a damaged file
        return [], None, f"{path.name} could not be read ({exc}): not used"


def cached_sample(samples, velocity: float, rtol: float = 1e-12) -> DampingSample | None:
    """The saved response at ``velocity`` (the same speed to ``rtol``), if any. Failed responses
    are replayed too: with the same fingerprint they would fail the same way."""
    for s in samples:
        if abs(s.velocity - velocity) <= rtol * abs(velocity):
            return s
    return None

