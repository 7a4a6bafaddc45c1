"""aerotsd.interp: interpolation between non-matching grids and from structure to aerodynamics.

- :func:`akima526` / :class:`Akima526Operator`: Akima (1978, ACM TOMS 526) for scattered data;
  the operator is one sparse matrix for fixed source and target geometry.
- :func:`akima760` / :class:`Akima760Operator`: Akima (1996, ACM TOMS 760) for rectangular-grid
  data; all geometry is precomputed, the data-dependent weights are recomputed per call.
- :func:`infinite_plate_spline` / :class:`InfinitePlateSpline`: Harder and Desmarais (1972),
  returning w and dw/dx at the targets.

Bad input raises :class:`InterpolationInputError` (a ``ValueError``).  See ``README.md`` here for
the methods and the cocircular tie-break of the triangulation.
"""

from .akima526 import Akima526Operator, akima526
from .akima760 import Akima760Operator, akima760
from .plate_spline import InfinitePlateSpline, infinite_plate_spline
from .validation import InterpolationInputError

__all__ = [
    "akima526",
    "Akima526Operator",
    "akima760",
    "Akima760Operator",
    "infinite_plate_spline",
    "InfinitePlateSpline",
    "InterpolationInputError",
]
