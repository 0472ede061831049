"""Controller ids -> the surge and heading laws the paper pairs (notes E-G4), and the pure
:class:`Controller` value that runs them."""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from uph.control import autopilot
from uph.control.autopilot import ControllerConstants
from uph.control.protocol import (
    ActuatorLimits,
    Command,
    Measurement,
    Reference,
    limit_command,
)
from uph.errors import ParameterError, did_you_mean
from uph.params.sets import Params


@dataclass(frozen=True)
class ControllerSpec:
    """A built-in autopilot id: its law and terms, and what the compiled loop needs of it.

    Parameters
    ----------
    id : str
    paper_name : str
    structure : autopilot.Structure
        Law id (``autopilot.LAW_*``) and term flags.
    description : str
        One line for ``uph list``.
    """

    id: str
    paper_name: str
    structure: autopilot.Structure
    description: str
    step: Callable[..., None] = field(default=autopilot.step, repr=False)
    """The compiled step the loop calls with :meth:`constants`."""
    diag_names: tuple[str, ...] = autopilot.DIAG_NAMES

    def constants(self, p: Params,
                  schedule: tuple[np.ndarray, np.ndarray, np.ndarray] | None = None
                  ) -> ControllerConstants:
        """The compiled constants of this id from the nominal parameters ``p``.

        Parameters
        ----------
        p : Params
        schedule : (times, thrust, rudder), optional
            Piecewise-constant commands for ``open-loop`` [s, N, rad].
        """
        return autopilot.build_constants(self.structure, p, schedule)


def _spec(controller_id: str, paper_name: str, law: int, surge_pt: int, heading_pt: int,
          heading_pr: int, description: str) -> ControllerSpec:
    return ControllerSpec(controller_id, paper_name,
                          autopilot.Structure(law, surge_pt, heading_pt, heading_pr, 0),
                          description)


_OPEN, _FIRST, _SECOND = autopilot.LAW_OPEN_LOOP, autopilot.LAW_TSMC_1ST, autopilot.LAW_SECOND_ORDER

BUILTIN_SPECS: dict[str, ControllerSpec] = {
    s.id: s
    for s in (
        _spec("tsmc-1st", "TSMC_1st", _FIRST, 0, 0, 0,
              "surge TSMC (38) + first-order terminal heading surface ignoring the "
              "rudder lag (E-F10; the paper never prints it)"),
        _spec("tsmc-2nd", "TSMC_2nd", _SECOND, 0, 0, 0,
              "surge TSMC (38) + second-order heading TSMC (60)"),
        _spec("ptsmc-2nd", "PTSMC_2nd", _SECOND, 1, 1, 0,
              "surge PTSMC (29) + second-order heading with predefined-time term (50)"),
        _spec("pptsmc-2nd", "P&PTSMC_2nd", _SECOND, 1, 1, 1,
              "surge PTSMC (29) + heading (50) with the prescribed-performance term "
              "(61)-(62)"),
        _spec("open-loop", "open loop", _OPEN, 0, 0, 0,
              "scripted thrust and rudder commands (straight runs, turning circles)"),
    )
}
"""The built-in autopilots of :mod:`uph.control.autopilot` (the compiled fast path)."""

PAPER_CONTROLLERS = ("tsmc-1st", "tsmc-2nd", "ptsmc-2nd", "pptsmc-2nd")


def controller_constants(controller_id: str, p: Params,
                         schedule: tuple[np.ndarray, np.ndarray, np.ndarray] | None = None
                         ) -> ControllerConstants:
    """The compiled constants of built-in ``controller_id`` (:func:`autopilot.build_constants`).

    Parameters
    ----------
    controller_id : str
        A key of :data:`BUILTIN_SPECS`.
    p : Params
        The nominal parameters the controller is designed from.
    schedule : (times, thrust, rudder), optional
        Piecewise-constant commands for ``open-loop`` [s, N, rad].
    """
    return get_spec(controller_id).constants(p, schedule)


def get_spec(controller_id: str) -> ControllerSpec:
    """The spec of a built-in autopilot id, or a ParameterError listing the allowed ids.

    Parameters
    ----------
    controller_id : str
    """
    try:
        return BUILTIN_SPECS[controller_id]
    except KeyError:
        if controller_id in CONTROLLERS:
            raise ParameterError(f"controller '{controller_id}' is not a built-in autopilot "
                                 "(build it with uph.control.build)") from None
        raise ParameterError(
            f"controller '{controller_id}' unknown{did_you_mean(controller_id, CONTROLLERS)}"
            f" (allowed: {', '.join(CONTROLLERS)})"
        ) from None


@dataclass(frozen=True)
class Controller:
    """A pure autopilot: build with :func:`make`, drive with :meth:`step`.

    Examples
    --------
    >>> import uph
    >>> from uph.control import make, Measurement, Reference
    >>> ctrl = make("pptsmc-2nd", uph.params.load("paper"))
    >>> s = ctrl.initial_state()
    >>> m = Measurement(t=0.0, eta=[0] * 6, nu=[0] * 6, delta=0.0)
    >>> cmd, s, diag = ctrl.step(s, m, Reference(u_d=7.7, psi_d=0.5))
    >>> cmd.thrust > 0 and cmd.rudder > 0
    True
    """

    id: str
    constants: ControllerConstants = field(repr=False)
    limits: ActuatorLimits = field(repr=False, default=ActuatorLimits(0.0, math.inf, math.pi))
    rate_hz: float | None = None
    diag_names: tuple[str, ...] = autopilot.DIAG_NAMES

    def initial_state(self) -> np.ndarray:
        """A fresh controller state (N_STATE,)."""
        s = np.zeros(autopilot.N_STATE)
        autopilot.initial_state(s)
        return s

    def step(self, state: np.ndarray, measurement: Measurement | np.ndarray,
             reference: Reference | np.ndarray) -> tuple[Command, np.ndarray, dict[str, float]]:
        """One tick. Returns (command, new state, diagnostics by name); ``state`` is unchanged.

        Parameters
        ----------
        state : ndarray (N_STATE,)
            From :meth:`initial_state` or the previous tick.
        measurement : Measurement or ndarray (N_MEAS,)
            What the sensors report at t.
        reference : Reference or ndarray (N_REF,)
            The reference and its derivatives at t.
        """
        meas = measurement.to_array() if isinstance(measurement, Measurement) else measurement
        ref = reference.to_array() if isinstance(reference, Reference) else reference
        cmd = np.zeros(autopilot.N_CMD)
        new_state = np.zeros(autopilot.N_STATE)
        diag = np.zeros(autopilot.N_DIAG)
        autopilot.step(self.constants, np.asarray(state, float), np.asarray(meas, float),
                       np.asarray(ref, float), cmd, new_state, diag)
        return (limit_command(Command(float(cmd[0]), float(cmd[1])), self.limits), new_state,
                dict(zip(self.diag_names, map(float, diag), strict=True)))


def make(controller_id: str, p: Params,
         schedule: tuple[np.ndarray, np.ndarray, np.ndarray] | None = None) -> Controller:
    """Build the controller ``controller_id`` from parameter set ``p``.

    Parameters
    ----------
    controller_id : str
        One of :data:`CONTROLLERS`.
    p : Params
    schedule : (times, thrust, rudder), optional
        Piecewise-constant commands for ``open-loop`` [s, N, rad].
    """
    spec = get_spec(controller_id)
    return Controller(controller_id, spec.constants(p, schedule), ActuatorLimits.of(p),
                      diag_names=spec.diag_names)


@dataclass(frozen=True)
class ControllerEntry:
    """A registered controller id: how to build it from the nominal parameters.

    Parameters
    ----------
    id : str
    factory : callable
        ``factory(p)`` -> a controller object (the protocol of :mod:`uph.control.protocol`)
        built from the nominal parameter set ``p`` the controller is designed for.
    paper_name : str
        Name in the paper or the literature (for tables and legends).
    description : str
        One line for ``uph list``.
    builtin : bool
        Whether it is one of the compiled autopilots of :mod:`uph.control.autopilot`.
    """

    id: str
    factory: Callable[[Params], Any] = field(repr=False)
    paper_name: str = ""
    description: str = ""
    builtin: bool = False


def _builtin_factory(controller_id: str) -> Callable[[Params], Any]:
    def factory(p: Params) -> Controller:
        return make(controller_id, p)

    return factory


CONTROLLERS: dict[str, ControllerEntry] = {
    s.id: ControllerEntry(s.id, _builtin_factory(s.id), s.paper_name, s.description, True)
    for s in BUILTIN_SPECS.values()
}
"""Registered controller ids. The four paper ids are a public contract; baselines and user
controllers join through :func:`register`."""


def register(controller_id: str, factory: Callable[[Params], Any], *, paper_name: str = "",
             description: str = "") -> None:
    """Register a controller id, so it runs wherever a built-in id runs.

    Parameters
    ----------
    controller_id : str
        New id (lower case, no colon: a colon names ``package.module:attr``).
    factory : callable
        ``factory(p)`` -> controller, from the nominal parameter set ``p``.
    paper_name : str
        Name for tables and legends (the id if empty).
    description : str
        One line for ``uph list``.

    Raises
    ------
    ParameterError
        The id is taken or malformed.
    """
    if not controller_id or ":" in controller_id or controller_id != controller_id.strip():
        raise ParameterError(f"controller id '{controller_id}': expected a name without ':'")
    if controller_id in CONTROLLERS:
        raise ParameterError(f"controller id '{controller_id}' is already registered")
    if not callable(factory):
        raise ParameterError(f"controller '{controller_id}': factory is not callable")
    CONTROLLERS[controller_id] = ControllerEntry(controller_id, factory,
                                                 paper_name or controller_id, description)


def get_entry(controller_id: str) -> ControllerEntry:
    """The registered entry of an id, or a ParameterError naming the allowed ids.

    Parameters
    ----------
    controller_id : str
    """
    try:
        return CONTROLLERS[controller_id]
    except KeyError:
        raise ParameterError(
            f"controller '{controller_id}' unknown{did_you_mean(controller_id, CONTROLLERS)}"
            f" (allowed: {', '.join(CONTROLLERS)}, or package.module:attr)"
        ) from None


def load_attr(path: str) -> Any:
    """The object named by ``package.module:attr`` (attr may be dotted).

    Parameters
    ----------
    path : str

    Raises
    ------
    ParameterError
        One line naming the path and what went wrong.
    """
    import importlib

    module_name, sep, attr = path.partition(":")
    if not sep or not module_name or not attr:
        raise ParameterError(f"controller '{path}': expected package.module:attr")
    try:
        obj: Any = importlib.import_module(module_name)
    except Exception as exc:  # any import failure of user code is bad input
        raise ParameterError(f"controller '{path}': cannot import '{module_name}' "
                             f"({type(exc).__name__}: {exc})") from None
    for part in attr.split("."):
        try:
            obj = getattr(obj, part)
        except AttributeError:
            raise ParameterError(f"controller '{path}': module '{module_name}' has no "
                                 f"attribute '{attr}'") from None
    return obj


def build(controller: Any, p: Params) -> Any:
    """The controller object that ``controller`` names, built from nominal parameters ``p``.

    Parameters
    ----------
    controller : str or object
        A registered id, ``"package.module:attr"`` (an object with the protocol, or a callable
        taking ``Params`` and returning one), or a controller object (returned as it is).
    p : Params
        The nominal parameter set the controller is designed from (not the simulated boat).

    Raises
    ------
    ParameterError
        Unknown id, import failure, missing attribute, or an object without the protocol.
    """
    from uph.control.protocol import is_controller

    label = controller if isinstance(controller, str) else type(controller).__name__
    if isinstance(controller, str):
        if ":" in controller:
            obj = load_attr(controller)
        else:
            return get_entry(controller).factory(p)
    else:
        obj = controller
    if not is_controller(obj) and callable(obj):
        try:
            obj = obj(p)
        except ParameterError:
            raise
        except Exception as exc:
            raise ParameterError(f"controller '{label}': building it from the nominal "
                                 f"parameters raised {type(exc).__name__}: {exc}") from None
    if not is_controller(obj):
        raise ParameterError(f"controller '{label}': {type(obj).__name__} has no "
                             "initial_state() and step(state, measurement, reference)")
    return obj
