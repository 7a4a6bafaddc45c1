"""AGARD 445.6 weakened model 3 as a NASTRAN SOL 103 plate deck, and the public CUPyDO modes.

The plate (:func:`write_agard445_deck`): CQUAD4 elements on the planform of
``data/agard445/planform.toml`` (root at y = 0, wing in the plane z = 0), a structured mesh whose
chordwise lines are streamwise (constant y) at equal fractions of the local chord. Material: the
equivalent orthotropic plate of Kolonay (1996) quoted in ``data/agard445/structure.md``
(MAT8: E1 = 3.1511 GPa along the mid-chord line, E2 = 0.4162 GPa, G12 = 0.4392 GPa, nu12 = 0.31,
rho = 381.98 kg/m^3). The fibre direction is set per element by the CQUAD4 THETA field, the angle
from the element edge G1->G2 (streamwise, +x) to the mid-chord line, 90 - 43.15 = 46.85 deg;
or, with ``material_axis="mcid"``, by a CORD2R whose x axis is the mid-chord line.

Thickness: the local NACA 65A004 thickness 2 h(x/c) c(y) (``data/agard445/naca65a004.csv``,
PCHIP through the ordinates). Each element gets its own PSHELL with T = the area mean of the
thickness over the element (right mass and membrane stiffness) and 12I/T^3 = mean(t^3)/mean(t)^3
(right bending stiffness D ~ t^3 of the element mean); ``thickness="center"`` uses the centre value
with 12I/T^3 = 1 instead. Transverse shear is not modelled (thin plate, MID3 blank). The root chord
(y = 0) is clamped: SPC1 123456.

Mass: the quoted density times the NACA 65A004 volume gives 1.7265 kg, 7.3 % below the measured
panel mass of 1.8628 kg, the mass behind the experiment's flutter mass ratios. By default
(``mass="measured"``) the density is scaled so that the deck weighs 1.8628 kg (412.14 kg/m^3 on
the default mesh); ``mass="nominal"`` keeps 381.98 kg/m^3. The stiffness is never scaled.
"""

from __future__ import annotations

import csv
import math
import tomllib
from dataclasses import dataclass
from importlib import resources
from pathlib import Path

import numpy as np
from scipy.interpolate import PchipInterpolator

from .errors import StructureError
from .modal import ModalModel

__all__ = [
    "AgardPlanform", "ORTHOTROPIC", "ISOTROPIC_YATES", "MEASURED_PANEL_MASS_KG", "YATES_FE_FREQUENCIES_HZ", "GVT_FREQUENCIES_HZ",
    "CUPYDO_GENERALIZED_MASSES", "CUPYDO_GENERALIZED_STIFFNESSES",
    "load_planform", "half_thickness_ratio", "write_agard445_deck", "cupydo_modes",
]

#: Yates (1987) finite-element frequencies of modes 1-4, Hz (structure.md; used by the seed)
YATES_FE_FREQUENCIES_HZ = (9.5992, 38.1650, 48.3482, 91.5448)
#: ground vibration test, Hz (structure.md)
GVT_FREQUENCIES_HZ = (9.60, 38.10, 50.70, 98.50)
#: Kolonay (1996) equivalent orthotropic plate (structure.md), SI
ORTHOTROPIC = dict(E1=3.1511e9, E2=0.4162e9, G12=0.4392e9, NU12=0.31, RHO=381.98)
#: measured mass of the wing panel, kg (Yates 1987, quoted in structure.md)
MEASURED_PANEL_MASS_KG = 1.8628
#: Yates' equivalent "isotropic" plate (structure.md), SI; G is independent of E, nu as quoted
ISOTROPIC_YATES = dict(E=3.2455e9, G=0.4119e9, NU=0.31, RHO=381.98)
#: modal matrices published with cupydo_agard_modes.csv (structure.md)
CUPYDO_GENERALIZED_MASSES = (2.9107e-04, 8.3181e-05, 1.7447e-04, 3.4281e-05)
CUPYDO_GENERALIZED_STIFFNESSES = (1.0468, 5.3468, 17.3717, 12.9114)

_DATA = "aerotsd.data.agard445"


def _data_file(name: str):
    return resources.files("aerotsd").joinpath("data", "agard445", name)


@dataclass(frozen=True)
class AgardPlanform:
    """Trapezoidal planform, metres: root leading edge at (0, 0), tip at y = semispan."""

    root_chord: float
    tip_chord: float
    semispan: float
    tip_le_x: float

    def leading_edge_x(self, y):
        return self.tip_le_x * np.asarray(y) / self.semispan

    def chord(self, y):
        eta = np.asarray(y) / self.semispan
        return self.root_chord + (self.tip_chord - self.root_chord) * eta

    def xy(self, xi, eta):
        """Planform point at chord fraction ``xi`` and span fraction ``eta`` (broadcast arrays)."""
        y = np.asarray(eta) * self.semispan
        return self.leading_edge_x(y) + np.asarray(xi) * self.chord(y), y

    def to_parametric(self, x, y):
        """Inverse of :meth:`xy`: (xi, eta) of planform points."""
        eta = np.asarray(y) / self.semispan
        return (np.asarray(x) - self.leading_edge_x(y)) / self.chord(y), eta

    @property
    def midchord_angle_from_x_deg(self) -> float:
        """Angle of the mid-chord line from the +x axis (= 90 deg - half-chord sweep)."""
        dx = self.tip_le_x + 0.5 * self.tip_chord - 0.5 * self.root_chord
        return math.degrees(math.atan2(self.semispan, dx))


def load_planform() -> AgardPlanform:
    """The planform of ``data/agard445/planform.toml``."""
    with _data_file("planform.toml").open("rb") as fh:
        d = tomllib.load(fh)
    return AgardPlanform(root_chord=d["root_chord"], tip_chord=d["tip_chord"], semispan=d["semispan"],
                         tip_le_x=d["tip_le_x"])


def half_thickness_ratio():
    """PCHIP interpolant h/c(x/c) through the NACA 65A004 ordinates of ``naca65a004.csv``."""
    rows = []
    with _data_file("naca65a004.csv").open() as fh:
        for r in csv.reader(fh):
            if not r or r[0].startswith("#") or r[0].startswith("x_over_c"):
                continue
            rows.append((float(r[0]), float(r[1])))
    a = np.array(rows)
    return PchipInterpolator(a[:, 0], a[:, 1])


def _element_thickness(planform: AgardPlanform, xi_edges, eta_edges, mode: str, n_gauss: int = 8):
    """(n_span, n_chord) T and 12I/T^3 of each element; area means via Gauss quadrature in (xi, eta).

    The map (xi, eta) -> (x, y) has Jacobian c(eta) * semispan, so area means weight by the chord.
    """
    h = half_thickness_ratio()
    g, w = np.polynomial.legendre.leggauss(n_gauss)
    nc, ns = len(xi_edges) - 1, len(eta_edges) - 1
    T = np.empty((ns, nc))
    R = np.empty((ns, nc))
    for j in range(ns):
        e0, e1 = eta_edges[j], eta_edges[j + 1]
        eta = 0.5 * (e0 + e1) + 0.5 * (e1 - e0) * g
        c = planform.chord(eta * planform.semispan)
        for i in range(nc):
            x0, x1 = xi_edges[i], xi_edges[i + 1]
            if mode == "center":
                xc, ec = 0.5 * (x0 + x1), 0.5 * (e0 + e1)
                T[j, i] = 2.0 * h(xc) * planform.chord(ec * planform.semispan)
                R[j, i] = 1.0
                continue
            xi = 0.5 * (x0 + x1) + 0.5 * (x1 - x0) * g
            t = 2.0 * h(xi)[None, :] * c[:, None]          # (eta, xi)
            wt = (w[:, None] * c[:, None]) * w[None, :]     # weights * Jacobian (constant factors cancel)
            mt = np.sum(wt * t) / np.sum(wt)
            mt3 = np.sum(wt * t**3) / np.sum(wt)
            T[j, i] = mt
            R[j, i] = mt3 / mt**3
    return T, R


def _element_areas(planform: AgardPlanform, xi_edges, eta_edges):
    """(n_span, n_chord) areas of the straight-edged elements: the map (xi, eta) -> (x, y) is
    bilinear with Jacobian c(eta) * semispan, so the integral is exact."""
    c0, c1, s = planform.root_chord, planform.tip_chord, planform.semispan
    ea, eb = np.asarray(eta_edges[:-1]), np.asarray(eta_edges[1:])
    span_part = s * (c0 * (eb - ea) + (c1 - c0) * (eb**2 - ea**2) / 2)
    return span_part[:, None] * np.diff(np.asarray(xi_edges))[None, :]


def _f16(v) -> str:
    if isinstance(v, (int, np.integer)):
        return f"{int(v):<16d}"
    return f"{float(v):<16.9E}"


def _large_card(name: str, fields: list) -> list[str]:
    """Large-field card: 4 fields of 16 columns per line, continuation lines start with '*'."""
    fields = [("" if f is None else _f16(f) if not isinstance(f, str) else f"{f:<16s}") for f in fields]
    lines = []
    for k in range(0, max(len(fields), 1), 4):
        head = f"{name + '*':<8s}" if k == 0 else f"{'*':<8s}"
        lines.append(head + "".join(f"{s:<16s}" for s in fields[k:k + 4]))
    return lines


def write_agard445_deck(path, n_chord: int = 30, n_span: int = 42, *, n_modes: int = 6,
                        material: str = "orthotropic", material_axis: str = "theta",
                        thickness: str = "mean", chord_spacing: str = "uniform",
                        transverse_shear_modulus: float | None = None, mass: str = "measured") -> Path:
    """Write the AGARD 445.6 plate deck (MYSTRAN / NASTRAN SOL 103) to ``path``.

    Parameters
    ----------
    n_chord, n_span : elements along the chord and the span (structured mesh).
    n_modes : ND of the EIGRL card (modes computed).
    material : "orthotropic" (MAT8, Kolonay) or "isotropic" (MAT1 with Yates' E, G, nu).
    material_axis : "theta" (CQUAD4 THETA = angle from edge G1->G2 to the mid-chord line) or
        "mcid" (a CORD2R with x along the mid-chord line, CQUAD4 MCID).
    thickness : "mean" (area means of t and t^3 per element) or "center".
    chord_spacing : "uniform" in x/c or "cosine" (clustered at leading and trailing edges).
    transverse_shear_modulus : None (default: thin plate, no transverse shear) or G13 = G23 in Pa
        (MAT8 G1Z, G2Z; PSHELL MID3 = 1, TS/T = 5/6). The data give no transverse moduli: this is a
        sensitivity option only.
    mass : "measured" (default: the density scaled so that the plate weighs the measured
        1.8628 kg, the panel mass behind the flutter mass ratios) or "nominal" (rho = 381.98 kg/m^3
        as quoted, 1.7265 kg: 7.3 % light).

    Grid ids are 1000 * (j + 1) + i + 1 (j spanwise station from the root, i chordwise from the
    leading edge); element ids likewise from the element's first corner. Returns ``path``.
    """
    if n_chord < 2 or n_span < 2 or n_chord > 998:
        raise StructureError("n_chord/n_span", f"need 2 <= n_chord <= 998 and n_span >= 2; got {n_chord}, {n_span}")
    for name, val, allowed in (("material", material, ("orthotropic", "isotropic")),
                               ("material_axis", material_axis, ("theta", "mcid")),
                               ("thickness", thickness, ("mean", "center")),
                               ("chord_spacing", chord_spacing, ("uniform", "cosine")),
                               ("mass", mass, ("measured", "nominal"))):
        if val not in allowed:
            raise StructureError(name, f"must be one of {allowed}; got {val!r}")
    pf = load_planform()
    if chord_spacing == "uniform":
        xi = np.linspace(0.0, 1.0, n_chord + 1)
    else:
        xi = 0.5 * (1.0 - np.cos(np.linspace(0.0, math.pi, n_chord + 1)))
    eta = np.linspace(0.0, 1.0, n_span + 1)
    T, R = _element_thickness(pf, xi, eta, thickness)
    theta = pf.midchord_angle_from_x_deg
    rho_nominal = (ORTHOTROPIC if material == "orthotropic" else ISOTROPIC_YATES)["RHO"]
    rho = rho_nominal if mass == "nominal" else MEASURED_PANEL_MASS_KG / float(np.sum(T * _element_areas(pf, xi, eta)))

    def gid(i, j):
        return 1000 * (j + 1) + i + 1

    out = [
        "$ AGARD 445.6 weakened model 3, equivalent plate, normal modes (written by aerotsd.structure.agard445)",
        f"$ mesh {n_chord} x {n_span} CQUAD4 (chord x span), material {material}, axis {material_axis}, "
        f"thickness {thickness}, chord spacing {chord_spacing}, mass {mass} (rho {rho:.3f} kg/m^3)",
        "$ SI units: m, kg, s, N. Root chord clamped. Sources: structure.md, planform.toml, naca65a004.csv",
        "SOL 103",
        "CEND",
        "TITLE = AGARD 445.6 WEAKENED MODEL 3 PLATE",
        "ECHO = NONE",
        "METHOD = 1",
        "SPC = 1",
        "DISP = ALL",
        "BEGIN BULK",
        f"EIGRL   1                       {n_modes:<8d}",
    ]
    if material == "orthotropic":
        m = ORTHOTROPIC
        gz = None if transverse_shear_modulus is None else float(transverse_shear_modulus)
        out += _large_card("MAT8", [1, m["E1"], m["E2"], m["NU12"], m["G12"], gz, gz, rho])
    else:
        m = ISOTROPIC_YATES
        out += _large_card("MAT1", [1, m["E"], m["G"], m["NU"], rho])
    if material_axis == "mcid":
        a = math.radians(theta)
        # CORD2R 1: origin A = 0, B = (0, 0, 1) on the z axis, C in the x-z plane along the mid-chord line
        out += _large_card("CORD2R", [1, 0, 0.0, 0.0, 0.0, 0.0, 0.0, 1.0, math.cos(a), math.sin(a), 0.0])
    for j in range(n_span + 1):
        for i in range(n_chord + 1):
            x, y = pf.xy(xi[i], eta[j])
            out += _large_card("GRID", [gid(i, j), 0, float(x), float(y), 0.0, 0])
    for j in range(n_span):
        for i in range(n_chord):
            eid = gid(i, j)
            mid3, ts = (None, None) if transverse_shear_modulus is None else (1, 5.0 / 6.0)
            out += _large_card("PSHELL", [eid, 1, float(T[j, i]), 1, float(R[j, i]), mid3, ts, None])
            orient = f"{theta:<8.4f}" if material_axis == "theta" else f"{1:<8d}"
            out.append(f"CQUAD4  {eid:<8d}{eid:<8d}{gid(i, j):<8d}{gid(i + 1, j):<8d}"
                       f"{gid(i + 1, j + 1):<8d}{gid(i, j + 1):<8d}{orient}")
    out.append(f"SPC1    1       123456  {gid(0, 0):<8d}THRU    {gid(n_chord, 0):<8d}")
    out.append("ENDDATA")
    path = Path(path)
    path.write_text("\n".join(out) + "\n")
    return path


def cupydo_modes(damping_ratios=None) -> ModalModel:
    """The public four-mode set of ``data/agard445/cupydo_agard_modes.csv`` (CUPyDO, Apache-2.0).

    Surface nodes of a 3-D solid model (upper and lower skins), translations only, with the
    published M_q and K_q (structure.md): 9.54, 40.35, 50.22, 97.67 Hz.
    """
    from .csv_io import read_modes_csv

    with resources.as_file(_data_file("cupydo_agard_modes.csv")) as p:
        return read_modes_csv(p, generalized_masses=CUPYDO_GENERALIZED_MASSES,
                              generalized_stiffnesses=CUPYDO_GENERALIZED_STIFFNESSES, damping_ratios=damping_ratios,
                              source="CUPyDO agard_modes.csv (University of Liege, Apache-2.0; see data/agard445/NOTICE)")
