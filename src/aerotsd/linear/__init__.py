"""Linear frequency-domain aerodynamics (doublet lattice) and k-method flutter: the linear cross-check of the TSD solver."""

from .dlm import BoxLattice, KMethodResult, k_method, modal_boxes

__all__ = ["BoxLattice", "KMethodResult", "k_method", "modal_boxes"]
