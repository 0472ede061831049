"""uph: simulation and sliding-mode control of unmanned planing hulls."""

from uph import errors, params, units

__version__ = "0.1.0"

__all__ = ["__version__", "errors", "params", "units"]
