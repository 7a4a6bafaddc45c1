"""Mode-shape correlation: the modal assurance criterion and planform interpolation.

MAC (Allemang & Brown 1982): ``MAC_ij = |a_i . b_j|^2 / ((a_i . a_i)(b_j . b_j))``, 1 for
proportional shapes, 0 for orthogonal ones; independent of the sign and scale of each mode.
To compare modes given on different node sets, one set is interpolated onto the other's (x, y)
with scipy's piecewise-linear Delaunay interpolation (``griddata``), nearest-node outside the
convex hull. (The project's infinite plate spline lives in :mod:`aerotsd.interp`; this module
stays independent of it.)
"""

from __future__ import annotations

import numpy as np
from scipy.interpolate import griddata

from .errors import StructureError

__all__ = ["mac_matrix", "interpolate_on_planform", "match_modes"]


def mac_matrix(a, b) -> np.ndarray:
    """(n_a, n_b) MAC between the rows of ``a`` (n_a, n_points) and ``b`` (n_b, n_points)."""
    a = np.atleast_2d(np.asarray(a, dtype=np.float64))
    b = np.atleast_2d(np.asarray(b, dtype=np.float64))
    if a.shape[1] != b.shape[1]:
        raise StructureError("mac_matrix", f"mode vectors have {a.shape[1]} and {b.shape[1]} points")
    num = (a @ b.T) ** 2
    den = np.outer(np.sum(a * a, axis=1), np.sum(b * b, axis=1))
    if np.any(den == 0.0):
        raise StructureError("mac_matrix", "a mode vector is identically zero")
    return num / den


def interpolate_on_planform(xy_src, values, xy_dst, method: str = "linear") -> np.ndarray:
    """Interpolate mode values from scattered planform points onto others.

    xy_src : (n_src, 2) source (x, y); values : (n_modes, n_src); xy_dst : (n_dst, 2).
    Returns (n_modes, n_dst); points outside the source's convex hull take the nearest value.
    """
    xy_src = np.asarray(xy_src, dtype=np.float64)
    xy_dst = np.asarray(xy_dst, dtype=np.float64)
    v = np.atleast_2d(np.asarray(values, dtype=np.float64))
    out = griddata(xy_src, v.T, xy_dst, method=method)
    if out.ndim == 1:
        out = out[:, None]
    bad = ~np.isfinite(out[:, 0])
    if np.any(bad):
        out[bad] = griddata(xy_src, v.T, xy_dst[bad], method="nearest").reshape(int(bad.sum()), -1)
    return out.T


def match_modes(mac: np.ndarray) -> np.ndarray:
    """For each row mode the column mode of largest MAC: (n_a,) column indices."""
    return np.argmax(np.asarray(mac), axis=1)
