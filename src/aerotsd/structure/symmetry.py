"""Symmetric / antisymmetric classification of modes by two mirror-image node sets.

For a mirror plane through ``point`` with unit normal n, the reflection of a position is
p' = p - 2 ((p - point) . n) n, of a displacement (a polar vector) R u with R = I - 2 n n^T, of a
rotation (an axial vector) -R w. A mode is symmetric when the right set moves as the mirror image
of the left, u_R(p') = R u_L(p), w_R(p') = -R w_L(p), and antisymmetric when u_R(p') = -R u_L(p),
w_R(p') = R w_L(p). With the residuals s = ||v_R - S v_L|| and a = ||v_R + S v_L|| (S the mirror
map of the chosen components), the index (a^2 - s^2) / (a^2 + s^2) is +1 for a symmetric mode,
-1 for an antisymmetric one; |index| < threshold is "mixed", and a mode in which neither set
moves (norm below ``still`` of the mode's largest translation) is "none".
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .errors import StructureError

__all__ = ["SymmetryResult", "mirror_pairs", "classify_symmetry"]


@dataclass(frozen=True)
class SymmetryResult:
    kind: str            # "symmetric", "antisymmetric", "mixed" or "none"
    index: float         # +1 symmetric ... -1 antisymmetric (0 for "none")
    amplitude: float     # RMS motion of the two sets relative to the mode's largest translation


def _reflection(normal) -> np.ndarray:
    n = np.asarray(normal, float)
    if n.shape != (3,) or not np.all(np.isfinite(n)) or np.linalg.norm(n) == 0:
        raise StructureError("plane_normal", f"must be a non-zero 3-vector; got {normal!r}")
    n = n / np.linalg.norm(n)
    return np.eye(3) - 2.0 * np.outer(n, n)


def mirror_pairs(node_ids, node_xyz, left_ids, right_ids, point=(0.0, 0.0, 0.0), normal=(0.0, 1.0, 0.0),
                 tol: float = 1e-6) -> tuple[np.ndarray, np.ndarray]:
    """Indices (into node_ids) of each left node and of its mirror image among the right nodes.

    ``tol`` is relative to the size of the model. Raises :class:`StructureError` naming a node that
    is not in the model or has no mirror image.
    """
    ids = np.asarray(node_ids)
    xyz = np.asarray(node_xyz, float)
    index = {int(n): k for k, n in enumerate(ids)}
    R = _reflection(normal)
    p0 = np.asarray(point, float)
    scale = max(float(np.ptp(xyz, axis=0).max()), 1e-300)
    for name, group in (("left_ids", left_ids), ("right_ids", right_ids)):
        missing = [int(n) for n in group if int(n) not in index]
        if missing:
            raise StructureError(name, f"node {missing[0]} is not a node of the modal model"
                                       + (f" (and {len(missing) - 1} more)" if len(missing) > 1 else ""))
        if len(group) == 0:
            raise StructureError(name, "is empty")
    ri = np.array([index[int(n)] for n in right_ids])
    rxyz = xyz[ri]
    li, pj = [], []
    for n in left_ids:
        k = index[int(n)]
        q = p0 + (xyz[k] - p0) @ R.T
        d = np.linalg.norm(rxyz - q, axis=1)
        j = int(np.argmin(d))
        if d[j] > tol * scale:
            raise StructureError("right_ids", f"left node {int(n)} at {np.round(xyz[k], 6).tolist()} has no mirror image "
                                              f"among the right nodes (nearest {d[j]:.3g} away)")
        li.append(k)
        pj.append(ri[j])
    return np.array(li), np.array(pj)


def classify_symmetry(model, left_ids, right_ids, point=(0.0, 0.0, 0.0), normal=(0.0, 1.0, 0.0), *,
                      components: str = "T", threshold: float = 0.9, still: float = 1e-6,
                      tol: float = 1e-6) -> list[SymmetryResult]:
    """Classify every mode of a :class:`~aerotsd.structure.ModalModel` (see the module docstring).

    components : "T" (translations, default: one unit), "R" (rotations) or "TR".
    """
    if components not in ("T", "R", "TR"):
        raise StructureError("components", f"must be 'T', 'R' or 'TR'; got {components!r}")
    li, ri = mirror_pairs(model.node_ids, model.node_xyz, left_ids, right_ids, point, normal, tol)
    R = _reflection(normal)
    out = []
    for phi in np.asarray(model.mode_shapes):
        ref = float(np.max(np.abs(phi[:, :3]))) or 1.0
        s2 = a2 = amp = 0.0
        if "T" in components:
            uL, uR = phi[li, :3], phi[ri, :3]
            m = uL @ R.T
            s2 += float(np.sum((uR - m) ** 2))
            a2 += float(np.sum((uR + m) ** 2))
            amp += float(np.sum(uL ** 2) + np.sum(uR ** 2))
        if "R" in components:
            wL, wR = phi[li, 3:], phi[ri, 3:]
            m = -(wL @ R.T)
            s2 += float(np.sum((wR - m) ** 2))
            a2 += float(np.sum((wR + m) ** 2))
            amp += float(np.sum(wL ** 2) + np.sum(wR ** 2))
        rms = float(np.sqrt(amp / (2 * len(li)))) / ref
        if rms < still:
            out.append(SymmetryResult("none", 0.0, rms))
            continue
        idx = (a2 - s2) / (a2 + s2)
        kind = "symmetric" if idx >= threshold else "antisymmetric" if idx <= -threshold else "mixed"
        out.append(SymmetryResult(kind, float(idx), rms))
    return out
