"""uph: simulation and sliding-mode control of unmanned planing hulls.

>>> import uph
>>> p = uph.params.load("paper")
>>> ds = uph.simulate("paper-step", controller="tsmc-2nd", model="paper", duration=1.0)
>>> float(ds.u[-1]) > 0
True
"""

__version__ = "0.1.0"

from uph import control, environment, errors, model, params, scenarios, sim, units  # noqa: E402
from uph.sim import simulate  # noqa: E402

__all__ = ["__version__", "control", "errors", "model", "params", "scenarios", "sim",
           "environment", "simulate", "units"]
