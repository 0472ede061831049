"""uph: simulation and sliding-mode control of unmanned planing hulls.

>>> import uph
>>> p = uph.params.load("paper")
>>> ds = uph.simulate("paper-step", controller="tsmc-2nd", model="paper", duration=1.0)
>>> float(ds.u[-1]) > 0
True

The layers above the simulator are imported on first use (module ``__getattr__``), so
``import uph`` stays fast and Dask stays optional:

>>> sorted(uph.__all__)[:4]
['__version__', 'analysis', 'compare', 'control']
>>> uph.analysis.metrics(ds)["controller"]
'tsmc-2nd'
"""

from __future__ import annotations

import importlib
from types import ModuleType

from uph import control, environment, errors, model, params, scenarios, sim, units
from uph._version import __version__
from uph.sim import simulate

_LAZY = ("analysis", "compare", "envs", "interop", "report", "studies")
"""Subpackages imported on first attribute access (``uph.analysis.metrics(ds)``)."""

__all__ = ["__version__", "analysis", "compare", "control", "environment", "envs", "errors",
           "interop", "model", "params", "report", "scenarios", "sim", "simulate", "studies",
           "units"]


def __getattr__(name: str) -> ModuleType:
    """Import a lazy subpackage (:data:`_LAZY`) on first access."""
    if name in _LAZY:
        module = importlib.import_module(f"uph.{name}")
        globals()[name] = module
        return module
    raise AttributeError(f"module 'uph' has no attribute '{name}'")


def __dir__() -> list[str]:
    return sorted(set(globals()) | set(_LAZY))
