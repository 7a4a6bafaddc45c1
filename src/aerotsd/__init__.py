"""aerotsd: transonic small-disturbance unsteady aerodynamics and modal aeroelastic analysis."""

from importlib.metadata import PackageNotFoundError, version as _version

try:
    __version__ = _version("aerotsd")
except PackageNotFoundError:  # running from a source tree without installation
    __version__ = "0.1.0"
