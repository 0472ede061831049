"""Baseline heading controllers, built through the public controller protocol only.

Four conventional laws beside the paper's, each with the built-in surge law and each tuned
by a stated rule from the nominal parameters it is given (``shared/design/baselines.md``;
docs/model.md "Baselines"):

- ``pid`` (:mod:`.pid`): Fossen (2021) Sec. 15.3 PID with feed-forward, lead filter, thrust
  scheduling and conditional-integration anti-windup;
- ``sta`` (:mod:`.sta`): super-twisting SMC (Levant 1993; Moreno & Osorio 2012 gains);
- ``tsmc-2nd-dob`` (:mod:`.tsmc_dob`): the paper's TSMC_2nd plus a yaw ESO;
- ``adrc`` (:mod:`.adrc`): linear ADRC, bandwidth-parameterised ESO (Gao 2003), model-aided.

Each module holds one compiled kernel and its factory ``make_xxx(p, **knobs)`` ->
:class:`uph.control.CompiledController`; this file only registers them with
:func:`uph.control.register`, the call a user makes for their own controller. Adding a
controller is one module plus one ``register`` line here.
"""

from uph.control.baselines.adrc import make_adrc
from uph.control.baselines.pid import make_pid
from uph.control.baselines.sta import make_sta
from uph.control.baselines.tsmc_dob import make_tsmc_dob
from uph.control.registry import CONTROLLERS, register

BASELINES = ("pid", "sta", "tsmc-2nd-dob", "adrc")
"""The baseline ids, in the order of the comparison tables."""

_ENTRIES = (
    ("pid", make_pid, "PID",
     "baseline: PID heading autopilot, psi_d'' feed-forward, lead filter, thrust-scheduled "
     "gain, anti-windup (Fossen 2021 Sec. 15.3) + surge TSMC (38)"),
    ("sta", make_sta, "STA",
     "baseline: super-twisting SMC on a linear jerk surface, yaw ESO (Levant 1993; Moreno & "
     "Osorio 2012) + surge TSMC (38)"),
    ("tsmc-2nd-dob", make_tsmc_dob, "TSMC_2nd+DOB",
     "baseline: the paper's TSMC_2nd (60) plus a yaw ESO compensating d_r' + surge TSMC (38)"),
    ("adrc", make_adrc, "ADRC",
     "baseline: linear ADRC, model-aided bandwidth-parameterised ESO (Gao 2003) + surge "
     "TSMC (38)"),
)

for _id, _factory, _name, _description in _ENTRIES:
    if _id not in CONTROLLERS:  # importlib.reload must not fail on "already registered"
        register(_id, _factory, paper_name=_name, description=_description)

__all__ = ["BASELINES", "make_adrc", "make_pid", "make_sta", "make_tsmc_dob"]
