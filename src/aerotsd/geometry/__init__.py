"""aerotsd.geometry: lifting-surface geometry consumed by the TSD solver.

Sections (thickness and camber over chord), piecewise-linear planforms, and lifting surfaces that
combine them with twist, incidence and control surfaces. Conventions are in README.md here.
"""

from .errors import GeometryError
from .planform import Planform, agard445_planform, f5_wing_planform
from .sections import (
    SECTIONS,
    SPEC_FORMS,
    BiconvexSection,
    FlatPlateSection,
    NACA4Section,
    Section,
    SpecForm,
    TableSection,
    biconvex,
    flat_plate,
    load_table_section,
    naca4,
    naca65a,
    section_from_spec,
    table_section,
)
from .surface import ControlSurface, LiftingSurface

__all__ = [
    "GeometryError",
    "Section",
    "NACA4Section",
    "TableSection",
    "BiconvexSection",
    "FlatPlateSection",
    "naca4",
    "naca65a",
    "biconvex",
    "flat_plate",
    "table_section",
    "load_table_section",
    "section_from_spec",
    "SECTIONS",
    "SPEC_FORMS",
    "SpecForm",
    "Planform",
    "agard445_planform",
    "f5_wing_planform",
    "ControlSurface",
    "LiftingSurface",
]
