"""Block orientation: each block is an ordinary TSD block in (x, y_b, z_b), mapped to the global frame.

horizontal: y_b = y,  z_b = z      vertical: y_b = z,  z_b = -y      (architecture note)
"""

from __future__ import annotations

import numpy as np

ORIENTATIONS = {
    # rows: global (x, y, z) components of the block unit vectors e_x, e_yb, e_zb
    "horizontal": np.array([[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]]),
    "vertical": np.array([[1.0, 0.0, 0.0], [0.0, 0.0, 1.0], [0.0, -1.0, 0.0]]),
}


def rotation(orientation: str) -> np.ndarray:
    """Matrix Q with v_global = Q.T @ v_block (rows are the block axes in the global frame)."""
    try:
        return ORIENTATIONS[orientation]
    except KeyError:
        raise ValueError(f"block.orientation: must be one of {list(ORIENTATIONS)}, got '{orientation}'") from None


def to_global(orientation: str, v_block) -> np.ndarray:
    """Vectors [..., 3] from block to global components."""
    return np.asarray(v_block, float) @ rotation(orientation)


def to_block(orientation: str, v_global) -> np.ndarray:
    """Vectors [..., 3] from global to block components."""
    return np.asarray(v_global, float) @ rotation(orientation).T


def local_incidence(orientation: str, flow_direction) -> float:
    """Small-disturbance incidence of the block's lifting surface: w_b / u of the free stream (radians)."""
    v = to_block(orientation, flow_direction)
    return float(np.arctan2(v[2], v[0]))
