"""Parameter sets: frozen, validated objects loaded from TOML.

>>> import uph
>>> p = uph.params.load("paper")
>>> p.rudder.t_d
0.9
"""

from uph.params.loader import (
    DESIGN_PREFIX,
    NAMED_SETS,
    apply_overrides,
    boat_and_design,
    load,
    split_overrides,
)
from uph.params.schema import SCHEMA, Spec, all_keys
from uph.params.sets import (
    AddedMass,
    ControllerGains,
    Damping,
    Disturbance,
    Entry,
    Hull,
    Limits,
    Params,
    Planing,
    Resistance,
    Restoring,
    Rudder,
    Thrust,
)

__all__ = [
    "DESIGN_PREFIX",
    "NAMED_SETS",
    "SCHEMA",
    "AddedMass",
    "ControllerGains",
    "Damping",
    "Disturbance",
    "Entry",
    "Hull",
    "Limits",
    "Params",
    "Planing",
    "Resistance",
    "Restoring",
    "Rudder",
    "Spec",
    "Thrust",
    "all_keys",
    "apply_overrides",
    "boat_and_design",
    "load",
    "split_overrides",
]
