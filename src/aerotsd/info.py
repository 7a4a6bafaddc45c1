"""`aerotsd info FILE`: what a results.h5, flutter.h5 or flutter checkpoint holds, in a few lines.

The case (name, Mach, grid), package version, status and error, convergence, and the headline
numbers: steady CL and CM and the first harmonics of a forced run; the flutter points (speed,
frequency, index, frequency ratio, responses) of a flutter file. Read-only; a file that is not
one of these gives a ValueError naming the file.
"""

from __future__ import annotations

import cmath
import json
import math
from pathlib import Path

import yaml

__all__ = ["describe", "file_kind"]


def _s(v) -> str:
    return v.decode() if isinstance(v, bytes) else str(v)


def _open(path: Path):
    import h5py

    if not path.is_file():
        raise FileNotFoundError(f"{path}: no such file")
    try:
        return h5py.File(path, "r")
    except OSError as exc:
        raise ValueError(f"{path}: not a readable HDF5 file ({exc})") from None


def file_kind(f) -> str:
    """"results", "flutter", "checkpoint" or "" of an open h5py file."""
    if ("solution" in f and "grid" in f) or "blocks" in f:
        return "results"
    if "fingerprint" in f.attrs:
        return "checkpoint"
    if any(k.startswith("M") for k in f) and "aerotsd_version" in f.attrs:
        return "flutter"
    return ""


def _case(f) -> dict:
    try:
        d = yaml.safe_load(_s(f.attrs.get("case_yaml", "")))
    except yaml.YAMLError:
        return {}
    return d if isinstance(d, dict) else {}


def _results(f, lines: list[str]) -> None:
    case = _case(f)
    stats = json.loads(_s(f.attrs.get("run_stats", "{}")) or "{}")
    run = case.get("run", {}) or {}
    lines.append(f"case      {case.get('name', '?')}: {run.get('kind', '?')} run, M = {case.get('flow', {}).get('mach', '?')}, "
                 f"alpha = {case.get('flow', {}).get('alpha_deg', '?')} deg")
    lines.append(f"version   aerotsd {_s(f.attrs.get('aerotsd_version', '?'))}")
    status = _s(f.attrs.get("status", "?"))
    lines.append(f"status    {status}" + (f": {_s(f.attrs['error'])}" if "error" in f.attrs else ""))
    if stats:
        blocks = stats.get("blocks") or {}
        if isinstance(blocks, dict) and len(blocks) > 1:      # several blocks: each one's grid
            shape = ", ".join(f"{b} {' x '.join(str(n) for n in v.get('grid_shape', []))}" for b, v in blocks.items())
        else:
            shape = " x ".join(str(n) for n in stats.get("grid_shape", []))
        lines.append(f"grid      {shape} nodes ({stats.get('nodes', '?')}), wall time "
                     f"{stats.get('wall_time_s', math.nan):.1f} s")
    st = f.get("steady")
    if st is not None:
        rms = st["rms"] if "rms" in st else None        # first and last only (a damaged file may claim any size)
        drop = f", rms {float(rms[0]):.3e} -> {float(rms[-1]):.3e}" if rms is not None and rms.size else ""
        lines.append(f"steady    {int(st.attrs.get('iterations', 0))} iterations, converged "
                     f"{bool(st.attrs.get('converged', False))}{drop}")
        if "blocks" in st.attrs and "residual_drop_per_block" in st.attrs:
            lines.append("          residual drop per block: " + ", ".join(
                f"{_s(b)} {float(d):.1e}" for b, d in zip(st.attrs["blocks"], st.attrs["residual_drop_per_block"])))
        if "CL" in st.attrs:
            lines.append(f"loads     CL {float(st.attrs['CL']):+.5f}, CM {float(st.attrs['CM']):+.5f} (steady)")
    sg = f.get("surfaces")
    if sg is not None:
        for name in sg:
            g = sg[name]
            force = g["force"][()] if "force" in g else [math.nan] * 3
            lines.append(f"surface   {name} (block {_s(g.attrs.get('block', '?'))}): CN {float(g.attrs.get('CN', math.nan)):+.5f}, "
                         f"force/(q c_r^2) ({force[0]:+.5f}, {force[1]:+.5f}, {force[2]:+.5f})")
    fo = f.get("forced")
    if fo is not None:
        n = fo["t"].shape[0] if "t" in fo else 0
        t_end = float(fo["t"][-1]) if n else math.nan
        lines.append(f"forced    {n} time steps to t = {t_end:.3f} c_r/U")
        hg = fo.get("harmonics")
        if hg is not None:
            for k in ("CL", "CM"):
                if f"{k}_re" in hg:
                    z = complex(float(hg[f"{k}_re"][()]), float(hg[f"{k}_im"][()]))
                    lines.append(f"harmonic  {k}: |{k}_1| = {abs(z):.5f} per unit motion, phase "
                                 f"{math.degrees(cmath.phase(z)):+.2f} deg")


def _point_line(g) -> str:
    a = g.attrs
    n = sum(1 for k in g if k.startswith("sample_"))
    head = f"M {float(a.get('mach', math.nan)):.3f}  {_s(a.get('status', '?')):6s}"
    if _s(a.get("status", "")) == "ok":
        out = head + f"  V_f {float(a['flutter_speed_m_s']):8.2f} m/s  f_f {float(a['flutter_frequency_hz']):6.2f} Hz"
        keas = float(a.get("keas", math.nan))
        if math.isfinite(keas):
            out += f"  {keas:.1f} KEAS"
        if math.isfinite(float(a.get("fsi", math.nan))):        # only where the case gives b_s and omega_alpha
            out += f"  FSI {float(a['fsi']):.4f}  freq. ratio {float(a['freq_ratio']):.4f}"
        return out + f"  ({n} responses)"
    return head + f"  ({n} responses) {_s(a.get('message', ''))}"


def _flutter(f, lines: list[str]) -> None:
    case = _case(f)
    s = case.get("structure", {}) or {}
    lines.append(f"case      {case.get('name', '?')}: flutter, structure {s.get('source', '?')}, "
                 f"g = {s.get('structural_g', '?')}")
    lines.append(f"version   aerotsd {_s(f.attrs.get('aerotsd_version', '?'))}")
    pts = sorted(k for k in f if k.startswith("M"))
    failed = [k for k in pts if _s(f[k].attrs.get("status", "")) != "ok"]
    lines.append(f"status    {len(pts)} point(s), {len(pts) - len(failed)} ok, {len(failed)} failed")
    for k in pts:
        lines.append("point     " + _point_line(f[k]))


def _checkpoint(f, lines: list[str]) -> None:
    done = bool(f.attrs.get("finished", False))
    n = sum(1 for k in f if k.startswith("sample_"))
    lines.append(f"checkpoint of one flutter point: {'finished' if done else 'unfinished'}, {n} response(s) saved")
    if done:
        lines.append("point     " + _point_line(f))


def describe(path) -> str:
    """A few lines on what ``path`` (results.h5, flutter.h5 or a checkpoint) holds."""
    path = Path(path)
    f = _open(path)
    try:
        with f:
            kind = file_kind(f)
            lines = [f"{path}: aerotsd {kind or '?'} file"]
            if kind == "results":
                _results(f, lines)
            elif kind == "flutter":
                _flutter(f, lines)
            elif kind == "checkpoint":
                _checkpoint(f, lines)
            else:
                raise ValueError(f"{path}: not an aerotsd results, flutter or checkpoint file "
                                 f"(top-level groups: {sorted(f)[:8]})")
    except (KeyError, OSError, RuntimeError, TypeError, json.JSONDecodeError) as exc:
        raise ValueError(f"{path}: damaged or incomplete file ({exc})") from None
    return "\n".join(lines)
