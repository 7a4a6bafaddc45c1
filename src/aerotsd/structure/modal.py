"""The modal model: natural modes of a linear structure, the input of seed eq. (3)-(4).

``u(t) = psi q(t)`` (seed eq. 3): the structural displacement is a sum of mode shapes ``psi`` times
generalized coordinates ``q``; in generalized coordinates the structure obeys seed eq. (4),
``M_g q'' + C_g q' + K_g q = Q_g``, with diagonal ``M_g``, ``C_g``, ``K_g`` for normal modes.

Units (see ``README.md`` in this folder): ``q`` is dimensionless; a mode shape gives the
displacement (length unit) and rotation (rad) per unit ``q``; the generalized mass then has units
mass * length^2, the generalized stiffness force * length, generalized forces work (N m in SI).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field, replace

import numpy as np

from .errors import ModalDataError

__all__ = ["ModalModel", "COMPONENTS", "LENGTH_UNITS", "MASS_UNITS"]

#: the six components of a mode shape at a node, in this order (NASTRAN convention)
COMPONENTS = ("T1", "T2", "T3", "R1", "R2", "R3")

#: length units understood by :meth:`ModalModel.to_si` (metres per unit)
LENGTH_UNITS = {"m": 1.0, "mm": 1.0e-3, "cm": 1.0e-2, "in": 0.0254, "ft": 0.3048}
#: mass units understood by :meth:`ModalModel.to_si` (kilograms per unit);
#: "lbf-s2/in" is the consistent mass unit of an inch-pound-second NASTRAN deck.
MASS_UNITS = {"kg": 1.0, "t": 1.0e3, "g": 1.0e-3, "lb": 0.45359237, "slug": 14.593902937,
              "lbf-s2/in": 175.12683524647636}


def _as_float_array(name: str, value, shape_desc: str) -> np.ndarray:
    try:
        arr = np.array(value, dtype=np.float64)
    except (TypeError, ValueError) as exc:
        raise ModalDataError(name, f"must be an array of numbers {shape_desc}; {exc}") from None
    return arr


@dataclass(frozen=True, eq=False)
class ModalModel:
    """Normal modes of a structure at its structural nodes.

    Parameters
    ----------
    frequencies_hz : (n_modes,) natural frequencies in Hz, > 0.
    generalized_masses : (n_modes,) diagonal of M_g, > 0 (mass * length^2 per unit q^2).
    mode_shapes : (n_modes, n_nodes, 6) displacement per unit q at each node, components
        T1 T2 T3 (length unit) and R1 R2 R3 (rad, right-handed about x, y, z), in the basic frame.
    node_ids : (n_nodes,) distinct integer ids of the structural nodes.
    node_xyz : (n_nodes, 3) node coordinates in the basic frame (length unit).
    damping_ratios : (n_modes,) modal viscous damping ratio zeta_i >= 0; default 0.
        For structural damping g use :meth:`with_damping` (``structural_g=``), i.e. ``zeta = g / 2``
        (equivalent viscous damping at resonance).
    length_unit, mass_unit : units of the numbers above (keys of LENGTH_UNITS / MASS_UNITS).
    source : free text saying where the modes came from.
    labels : optional names of the modes (e.g. "1st bending").

    Invalid input (NaN/inf anywhere, frequency or mass <= 0, wrong shapes, repeated node ids)
    raises :class:`~aerotsd.structure.errors.ModalDataError` naming the field, mode and node.
    """

    frequencies_hz: np.ndarray
    generalized_masses: np.ndarray
    mode_shapes: np.ndarray
    node_ids: np.ndarray
    node_xyz: np.ndarray
    damping_ratios: np.ndarray | None = None
    length_unit: str = "m"
    mass_unit: str = "kg"
    source: str = ""
    labels: tuple[str, ...] = field(default_factory=tuple)

    def __post_init__(self):
        f = _as_float_array("frequencies_hz", self.frequencies_hz, "(n_modes,)")
        if f.ndim != 1 or f.size == 0:
            raise ModalDataError("frequencies_hz", f"must be a non-empty 1-D array (n_modes,); got shape {f.shape}")
        n_modes = f.size
        m = _as_float_array("generalized_masses", self.generalized_masses, "(n_modes,)")
        if m.shape != (n_modes,):
            raise ModalDataError("generalized_masses", f"must have shape ({n_modes},) like frequencies_hz; got {m.shape}")
        z = (np.zeros(n_modes) if self.damping_ratios is None
             else _as_float_array("damping_ratios", self.damping_ratios, "(n_modes,)"))
        if z.ndim == 0:
            z = np.full(n_modes, float(z))
        if z.shape != (n_modes,):
            raise ModalDataError("damping_ratios", f"must have shape ({n_modes},); got {z.shape}")
        phi = _as_float_array("mode_shapes", self.mode_shapes, "(n_modes, n_nodes, 6)")
        if phi.ndim != 3 or phi.shape[0] != n_modes or phi.shape[2] != 6:
            raise ModalDataError("mode_shapes", f"must have shape ({n_modes}, n_nodes, 6); got {phi.shape}")
        n_nodes = phi.shape[1]
        try:
            ids = np.array(self.node_ids)
            if ids.dtype.kind == "f":
                if not np.all(np.isfinite(ids)) or np.any(ids != np.round(ids)):
                    raise ValueError("non-integer values")
            ids = ids.astype(np.int64)
        except (TypeError, ValueError) as exc:
            raise ModalDataError("node_ids", f"must be integers; {exc}") from None
        if ids.shape != (n_nodes,):
            raise ModalDataError("node_ids", f"must have shape ({n_nodes},) (one per node of mode_shapes); got {ids.shape}")
        uniq, counts = np.unique(ids, return_counts=True)
        if np.any(counts > 1):
            raise ModalDataError("node_ids", f"must be distinct; repeated: {uniq[counts > 1][:5].tolist()}")
        xyz = _as_float_array("node_xyz", self.node_xyz, "(n_nodes, 3)")
        if xyz.shape != (n_nodes, 3):
            raise ModalDataError("node_xyz", f"must have shape ({n_nodes}, 3); got {xyz.shape}")

        for name, arr in (("frequencies_hz", f), ("generalized_masses", m), ("damping_ratios", z)):
            bad = np.flatnonzero(~np.isfinite(arr))
            if bad.size:
                raise ModalDataError(name, f"is {arr[bad[0]]} (not finite) for mode {bad[0] + 1}")
        for name, arr in (("frequencies_hz", f), ("generalized_masses", m)):
            bad = np.flatnonzero(arr <= 0.0)
            if bad.size:
                raise ModalDataError(name, f"must be > 0; got {arr[bad[0]]:g} for mode {bad[0] + 1}"
                                     + (f" (and {bad.size - 1} more)" if bad.size > 1 else ""))
        bad = np.flatnonzero(z < 0.0)
        if bad.size:
            raise ModalDataError("damping_ratios", f"must be >= 0; got {z[bad[0]]:g} for mode {bad[0] + 1}")
        bad = np.argwhere(~np.isfinite(phi))
        if bad.size:
            k, j, c = bad[0]
            raise ModalDataError("mode_shapes", f"is {phi[k, j, c]} (not finite) for mode {k + 1}, node id {ids[j]}, "
                                 f"component {COMPONENTS[c]} ({len(bad)} bad value(s) in all)")
        bad = np.argwhere(~np.isfinite(xyz))
        if bad.size:
            raise ModalDataError("node_xyz", f"is not finite at node id {ids[bad[0][0]]}")
        if self.length_unit not in LENGTH_UNITS:
            raise ModalDataError("length_unit", f"must be one of {sorted(LENGTH_UNITS)}; got {self.length_unit!r}")
        if self.mass_unit not in MASS_UNITS:
            raise ModalDataError("mass_unit", f"must be one of {sorted(MASS_UNITS)}; got {self.mass_unit!r}")
        labels = tuple(str(s) for s in self.labels)
        if labels and len(labels) != n_modes:
            raise ModalDataError("labels", f"must have {n_modes} entries or none; got {len(labels)}")

        for name, arr in (("frequencies_hz", f), ("generalized_masses", m), ("damping_ratios", z),
                          ("mode_shapes", phi), ("node_ids", ids), ("node_xyz", xyz)):
            arr.setflags(write=False)
            object.__setattr__(self, name, arr)
        object.__setattr__(self, "labels", labels)

    # ---- sizes and derived quantities ------------------------------------------------------
    @property
    def n_modes(self) -> int:
        return int(self.frequencies_hz.size)

    @property
    def n_nodes(self) -> int:
        return int(self.node_ids.size)

    @property
    def omegas(self) -> np.ndarray:
        """(n_modes,) natural circular frequencies in rad/s."""
        return 2.0 * math.pi * self.frequencies_hz

    @property
    def generalized_stiffnesses(self) -> np.ndarray:
        """(n_modes,) K_g diagonal = omega^2 M_g."""
        return self.omegas**2 * self.generalized_masses

    @property
    def generalized_dampings(self) -> np.ndarray:
        """(n_modes,) C_g diagonal = 2 zeta omega M_g."""
        return 2.0 * self.damping_ratios * self.omegas * self.generalized_masses

    def matrices(self) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Diagonal (M_g, C_g, K_g) of seed eq. (4), each (n_modes, n_modes)."""
        return (np.diag(self.generalized_masses), np.diag(self.generalized_dampings),
                np.diag(self.generalized_stiffnesses))

    def component(self, name: str) -> np.ndarray:
        """(n_modes, n_nodes) one component ("T3" = normal deflection for a wing in z = 0)."""
        try:
            c = COMPONENTS.index(name)
        except ValueError:
            raise ModalDataError("component", f"must be one of {COMPONENTS}; got {name!r}") from None
        return self.mode_shapes[:, :, c]

    # ---- constructors and transforms -------------------------------------------------------
    @classmethod
    def from_stiffness(cls, generalized_masses, generalized_stiffnesses, **kw) -> "ModalModel":
        """Build from diagonal M_g and K_g (frequency = sqrt(K/M)/2 pi)."""
        m = _as_float_array("generalized_masses", generalized_masses, "(n_modes,)")
        k = _as_float_array("generalized_stiffnesses", generalized_stiffnesses, "(n_modes,)")
        if m.shape != k.shape:
            raise ModalDataError("generalized_stiffnesses", f"must have shape {m.shape} like generalized_masses; got {k.shape}")
        for name, arr in (("generalized_masses", m), ("generalized_stiffnesses", k)):
            bad = np.flatnonzero(~(arr > 0.0))
            if bad.size:
                raise ModalDataError(name, f"must be > 0; got {arr[bad[0]]:g} for mode {bad[0] + 1}")
        with np.errstate(invalid="ignore", divide="ignore"):
            f = np.sqrt(k / m) / (2.0 * math.pi)
        return cls(frequencies_hz=f, generalized_masses=m, **kw)

    def with_damping(self, damping_ratios=None, *, structural_g=None) -> "ModalModel":
        """Copy with new damping (ratio zeta, scalar or per mode, or structural g = 2 zeta)."""
        if (damping_ratios is None) == (structural_g is None):
            raise ModalDataError("damping", "give exactly one of damping_ratios or structural_g")
        z = np.asarray(damping_ratios if structural_g is None else 0.5 * np.asarray(structural_g, float), float)
        return replace(self, damping_ratios=np.broadcast_to(z, (self.n_modes,)).copy())

    def select(self, modes) -> "ModalModel":
        """Copy with a subset of modes; ``modes`` are 0-based indices (e.g. range(4))."""
        idx = np.asarray(list(modes) if not isinstance(modes, slice) else np.arange(self.n_modes)[modes], dtype=int)
        if idx.size == 0 or idx.min() < 0 or idx.max() >= self.n_modes:
            raise ModalDataError("modes", f"must be indices in 0..{self.n_modes - 1}; got {idx.tolist()}")
        return replace(self, frequencies_hz=self.frequencies_hz[idx], generalized_masses=self.generalized_masses[idx],
                       damping_ratios=self.damping_ratios[idx], mode_shapes=self.mode_shapes[idx],
                       labels=tuple(self.labels[i] for i in idx) if self.labels else ())

    def mass_normalized(self) -> "ModalModel":
        """Copy scaled so that every generalized mass is 1 (phi -> phi / sqrt(M_g))."""
        s = 1.0 / np.sqrt(self.generalized_masses)
        return replace(self, mode_shapes=self.mode_shapes * s[:, None, None],
                       generalized_masses=np.ones(self.n_modes))

    def to_si(self) -> "ModalModel":
        """Copy in metres and kilograms (rotations stay rad, frequencies Hz)."""
        lf = LENGTH_UNITS[self.length_unit]
        mf = MASS_UNITS[self.mass_unit]
        phi = self.mode_shapes.copy()
        phi[:, :, :3] *= lf
        return replace(self, mode_shapes=phi, node_xyz=self.node_xyz * lf,
                       generalized_masses=self.generalized_masses * mf * lf**2,
                       length_unit="m", mass_unit="kg")

    def __repr__(self) -> str:
        f = ", ".join(f"{v:.4g}" for v in self.frequencies_hz[:6])
        more = ", ..." if self.n_modes > 6 else ""
        return (f"ModalModel(n_modes={self.n_modes}, n_nodes={self.n_nodes}, frequencies_hz=[{f}{more}], "
                f"units={self.length_unit}/{self.mass_unit}, source={self.source!r})")
