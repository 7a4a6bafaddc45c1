"""Flutter of several models of one structure compared (seed Fig. 18): the combined tail against
the horizontal tail alone.

Reads each model's ``flutter.h5`` (TSD) or ``flutter_boundary.csv`` (either method) in
``OUTDIR/<model>/`` and writes into OUTDIR:

* ``comparison.csv``: per Mach number and model the flutter KEAS, speed, dynamic pressure,
  frequency and critical mode, and per Mach the difference of each model's KEAS from the first
  model's (percent);
* ``comparison.png``: flutter KEAS and frequency against Mach number, one line per model;
* ``comparison_configurations.csv`` (models given a configuration, e.g. the symmetric and the
  antisymmetric family of one tail): per Mach number and configuration the first flutter over its
  models (which one, KEAS, frequency, critical mode), and its KEAS against the first
  configuration's (percent);
* ``responses_M0.900.png`` (TSD results): the first generalised coordinates of every model at one
  common speed, overlaid as the seed's Fig. 18. The common speed is one every model's search
  sampled (the searches start from the same guess and step by the same factor, so their bracket
  speeds coincide), the one nearest the first model's flutter speed; the title gives it in KEAS
  and each model's damping there. Models of different modes (families) are overlaid by family:
  ``responses_M0.900_<first model of the family>.png``.
"""

from __future__ import annotations

import csv
import math
from pathlib import Path

import numpy as np

__all__ = ["compare_models", "common_speed"]

#: two sampled speeds are "the same" to this relative tolerance
SPEED_MATCH = 1e-6


def _points(folder: Path):
    """(points by Mach, with responses) of a model folder: flutter.h5 if present, else the CSV."""
    from .boundary import read_boundary_csv
    from .store import read_flutter_h5

    if (folder / "flutter.h5").exists():
        return {round(p.mach, 6): p for p in read_flutter_h5(folder / "flutter.h5")}, True
    rows = read_boundary_csv(folder / "flutter_boundary.csv")
    return {round(float(r["mach"]), 6): r for r in rows}, False


def _get(p, key):
    v = getattr(p, key, None) if not isinstance(p, dict) else p.get(key)
    try:
        return float(v)
    except (TypeError, ValueError):
        return math.nan


def common_speed(points) -> float | None:
    """The speed (m/s) sampled by every point's search nearest the first point's flutter speed
    (None when the searches share no speed)."""
    sets = [[s.velocity for s in p.samples if not s.error] for p in points]
    if not sets or not all(sets):
        return None
    shared = [v for v in sets[0] if all(any(abs(v - w) <= SPEED_MATCH * v for w in o) for o in sets[1:])]
    if not shared:
        return None
    vf = points[0].flutter_speed_m_s
    ref = vf if math.isfinite(vf) else float(np.median(shared))
    return min(shared, key=lambda v: abs(v - ref))


def compare_models(outdir, series, *, title: str | None = None, n_coordinates: int = 3, configurations=None,
                   families=None) -> list[Path]:
    """Comparison outputs of the module doc in ``outdir``. ``series``: model names (folders
    ``outdir/<name>``), or a mapping label -> list of result folders whose points are merged
    (a later folder's point replaces an earlier one at the same Mach number; e.g. the transonic and
    the subsonic runs of one model). The first series is the reference. ``configurations``
    (label -> configuration name) adds the per-configuration table; ``families`` (label -> the
    modes kept, or None) overlays the responses by family. Returns the files written."""
    outdir = Path(outdir)
    outdir.mkdir(parents=True, exist_ok=True)
    if not isinstance(series, dict):
        series = {m: [outdir / m] for m in series}
    data = {}
    for label, folders in series.items():
        pts, tsd = {}, True
        for f in folders:
            p, t = _points(Path(f))
            pts.update(p)
            tsd &= t
        data[label] = (pts, tsd)
    models = list(data)
    machs = sorted(set().union(*(set(d) for d, _ in data.values())))
    keys = ("keas", "flutter_speed_m_s", "dynamic_pressure_pa", "flutter_frequency_hz", "critical_mode")
    rows = []
    for M in machs:
        ref = _get(data[models[0]][0].get(M), "keas")
        for m in models:
            p = data[m][0].get(M)
            row = dict(mach=M, model=m, status=(p.status if p is not None and not isinstance(p, dict)
                                                 else (p or {}).get("status", "missing")))
            for k in keys:
                row[k] = _get(p, k) if p is not None else math.nan
            row["keas_vs_first_pct"] = 100.0 * (row["keas"] / ref - 1.0) if math.isfinite(ref) else math.nan
            rows.append(row)
    written = []
    written.append(_write_rows(outdir / "comparison.csv", rows, ["mach", "model"]))
    if configurations and len(set(configurations.values())) < len(models):
        written.append(_configuration_table(outdir / "comparison_configurations.csv", rows, configurations))

    from ..plotting.flutter import finish_mach_plot, plt    # (the Agg backend)

    fig, (a1, a2) = plt.subplots(2, 1, figsize=(6, 7), sharex=True)
    for k, m in enumerate(models):
        rs = [r for r in rows if r["model"] == m and math.isfinite(r["keas"])]
        a1.plot([r["mach"] for r in rs], [r["keas"] for r in rs], "o-", color=f"C{k}", label=m)
        a2.plot([r["mach"] for r in rs], [r["flutter_frequency_hz"] for r in rs], "o-", color=f"C{k}", label=m)
    a1.set_ylabel("flutter speed (KEAS)")
    a2.set_ylabel("flutter frequency (Hz)")
    written.append(finish_mach_plot(fig, (a1, a2), outdir / "comparison.png", title))

    if not all(tsd for _, tsd in data.values()):
        return written
    groups: dict = {}
    for m in models:
        groups.setdefault((families or {}).get(m), []).append(m)
    for M in machs:
        for fam, members in groups.items():
            written += _overlay(outdir, data, members, M, n_coordinates,
                                "" if len(groups) == 1 else f"_{members[0]}")
    return written


def _configuration_table(path: Path, rows, configurations) -> Path:
    """Per Mach number and configuration, the first flutter over the configuration's models."""
    out = []
    for M in sorted({r["mach"] for r in rows}):
        firsts = []
        for conf in dict.fromkeys(configurations.values()):
            rs = [r for r in rows if r["mach"] == M and configurations.get(r["model"]) == conf]
            ok = [r for r in rs if math.isfinite(r["keas"])]
            first = min(ok, key=lambda r: r["keas"]) if ok else None
            missing = [r["model"] for r in rs if not math.isfinite(r["keas"])]
            firsts.append(dict(mach=M, configuration=conf, first_model=first["model"] if first else "",
                               keas=first["keas"] if first else math.nan,
                               flutter_speed_m_s=first["flutter_speed_m_s"] if first else math.nan,
                               flutter_frequency_hz=first["flutter_frequency_hz"] if first else math.nan,
                               critical_mode=first["critical_mode"] if first else math.nan,
                               models_without_point=" ".join(missing)))
        ref = firsts[0]["keas"]
        for f in firsts:
            f["keas_vs_first_pct"] = 100.0 * (f["keas"] / ref - 1.0) if math.isfinite(ref) else math.nan
        out += firsts
    return _write_rows(path, out, ["mach", "configuration"])


def _write_rows(path: Path, rows, empty_header) -> Path:
    """CSV of dict rows, floats to 6 significant digits (``empty_header`` when there are none)."""
    with path.open("w", newline="") as fh:
        w = csv.DictWriter(fh, fieldnames=list(rows[0]) if rows else empty_header)
        w.writeheader()
        for r in rows:
            w.writerow({k: (f"{v:.6g}" if isinstance(v, float) else v) for k, v in r.items()})
    return path


def _overlay(outdir: Path, data, models, M, n_coordinates: int, suffix: str) -> list[Path]:
    """responses_M<M><suffix>.png of ``models`` at their common speed (none if they share none)."""
    from ..atmosphere import KNOT, equivalent_airspeed
    from ..plotting.flutter import plt

    pts = [data[m][0].get(M) for m in models]
    if len(models) < 2 or any(p is None for p in pts):
        return []
    v = common_speed(pts)
    if v is None:
        return []
    smp = [min((s for s in p.samples if not s.error), key=lambda s: abs(s.velocity - v)) for p in pts]
    nq = min(n_coordinates, smp[0].history.arrays()["q"].shape[1])
    fig, axes = plt.subplots(nq, 1, figsize=(7, 1.9 * nq + 1), sharex=True, squeeze=False)
    for k, (m, s) in enumerate(zip(models, smp)):
        a = s.history.arrays()
        for r in range(nq):
            axes[r, 0].plot(a["t"], a["q"][:, r], color=f"C{k}", lw=1.2 if k == 0 else 1.0,
                            ls="-" if k == 0 else "-.", label=f"{m} (damping {s.damping_ratio:+.4f})")
            axes[r, 0].set_ylabel(f"q{r + 1}")
    axes[-1, 0].set_xlabel("time (s)")
    for ax in axes[:, 0]:
        ax.grid(alpha=0.3)
    axes[0, 0].legend(fontsize=8)
    keas = float(equivalent_airspeed(v, smp[0].density)) / KNOT
    axes[0, 0].set_title(f"M = {M:.2f}, V = {v:.1f} m/s ({keas:.1f} KEAS): generalised coordinates",
                         fontsize=10)
    fig.tight_layout()
    p = outdir / f"responses_M{M:.3f}{suffix}.png"
    fig.savefig(p, dpi=120)
    plt.close(fig)
    return [p]
