"""Block interfaces: the ghost ("imaginary") plane of one block filled from a neighbour's nodes.

Seed section II.C: the receiver's ghost plane lies one spacing outside its interface face; its
points are generally not nodes of the donor, so the donor's nodes on the plane nearest to it are
interpolated there with Akima's methods: TOMS 760 where the donor plane is a rectangular grid in
the interface coordinates, TOMS 526 where it is irregular (a swept, sheared donor). Both source
geometries are fixed, so each transfer operator is set up once (526: one sparse matrix; 760: all
geometry precomputed) and applied per exchange.

Coordinates: each block sits in the global frame through its orientation and an origin offset;
an interface is described by the two in-plane global coordinates (u, v) of both point sets.

Status: the rectangular-grid (760) exchange is verified (a block split at a plane above a wing,
the halves on non-matching grids, reproduces the single-block lift to 0.02 %). The scattered
(526) exchange between two sheared planes diverges in the lagged iteration: near the hull of a
sheared plane some 526 weights sum to ~10 in magnitude (thin border triangles), an amplification
the lagged ghost-plane coupling does not survive. Open work.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..interp import Akima526Operator, Akima760Operator


def _is_tensor(u: np.ndarray, v: np.ndarray, rtol: float = 1e-12) -> bool:
    """True when u[i, j] depends on i only and v[i, j] on j only (a rectangular grid)."""
    su = np.ptp(u) or 1.0
    sv = np.ptp(v) or 1.0
    return bool(np.all(np.abs(u - u[:, :1]) <= rtol * su) and np.all(np.abs(v - v[:1, :]) <= rtol * sv))


@dataclass
class PlaneTransfer:
    """Interpolation from a donor node plane (u_d, v_d)[n1, n2] to receiver points (u_r, v_r)[m1, m2]."""

    method: str
    operator: object
    shape: tuple

    @classmethod
    def build(cls, ud, vd, ur, vr, method: str = "auto", ncp: int = 4) -> "PlaneTransfer":
        ud, vd, ur, vr = (np.asarray(a, float) for a in (ud, vd, ur, vr))
        if method == "auto":
            method = "akima760" if _is_tensor(ud, vd) else "akima526"
        if method == "akima760":
            if not _is_tensor(ud, vd):
                raise ValueError("interface.method: akima760 needs a rectangular donor plane; use akima526")
            op = Akima760Operator(ud[:, 0], vd[0, :], ur.ravel(), vr.ravel())
        elif method == "akima526":
            op = Akima526Operator(ud.ravel(), vd.ravel(), ur.ravel(), vr.ravel(), ncp=ncp)
        else:
            raise ValueError(f"interface.method: must be auto, akima760 or akima526, got '{method}'")
        return cls(method=method, operator=op, shape=ur.shape)

    def __call__(self, values: np.ndarray) -> np.ndarray:
        z = np.asarray(values, float)
        out = self.operator(z if self.method == "akima760" else z.ravel())
        return np.asarray(out).reshape(self.shape)


class Interface:
    """Fill ``receiver``'s ghost plane on ``face`` from ``donor``'s node plane ``plane``.

    ``receiver_points`` / ``donor_points``: (u, v) global in-plane coordinates of the receiver's
    ghost-plane points and of the donor plane's nodes, each [n1, n2] in the face's index order.
    ``donor_plane``: callable(donor solver) -> values [n1, n2] on that plane.
    """

    def __init__(self, receiver, face: str, receiver_points, donor, donor_plane, donor_points, method="auto"):
        self.receiver, self.face, self.donor, self.donor_plane = receiver, face, donor, donor_plane
        self.transfer = PlaneTransfer.build(*donor_points, *receiver_points, method=method)

    def exchange(self) -> None:
        self.receiver.set_ghost(self.face, self.transfer(self.donor_plane(self.donor)))
