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
from uph.model.plant import total_mass_matrix
from uph.params.sets import Params


@dataclass(frozen=True)
class ControllerSpec:
    """Which terms a controller id switches on."""

    id: str
    paper_name: str
    surge_pt: bool
    heading_order: int
    heading_pt: bool
    heading_pr: bool
    description: str


BUILTIN_SPECS: dict[str, ControllerSpec] = {
    s.id: s
    for s in (
        ControllerSpec("tsmc-1st", "TSMC_1st", False, 1, False, False,
                       "surge TSMC (38) + first-order terminal heading surface ignoring the "
                       "rudder lag (E-F10; the paper never prints it)"),
        ControllerSpec("tsmc-2nd", "TSMC_2nd", False, 2, False, False,
                       "surge TSMC (38) + second-order heading TSMC (60)"),
        ControllerSpec("ptsmc-2nd", "PTSMC_2nd", True, 2, True, False,
                       "surge PTSMC (29) + second-order heading with predefined-time term (50)"),
        ControllerSpec("pptsmc-2nd", "P&PTSMC_2nd", True, 2, True, True,
                       "surge PTSMC (29) + heading (50) with the prescribed-performance term "
                       "(61)-(62)"),
        ControllerSpec("open-loop", "open loop", False, 0, False, False,
                       "scripted thrust and rudder commands (straight runs, turning circles)"),
    )
}
"""The built-in autopilots of :mod:`uph.control.autopilot` (the compiled fast path)."""

PAPER_CONTROLLERS = ("tsmc-1st", "tsmc-2nd", "ptsmc-2nd", "pptsmc-2nd")


def controller_constants(controller_id: str, p: Params,
                         schedule: tuple[np.ndarray, np.ndarray, np.ndarray] | None = None
                         ) -> ControllerConstants:
    """Flatten gains and the controller's model of the boat into compiled constants.

    The controller's mass and yaw inertia are the plant's effective ones,
    1/[M^-1]_11 and 1/[M^-1]_66 with added mass (E-A3: they must match the plant).
    """
    spec = get_spec(controller_id)
    g = p.controller
    M_inv = np.linalg.inv(total_mass_matrix(p))
    if schedule is None:
        schedule = (np.zeros(1), np.zeros(1), np.zeros(1))
    times, thrust, rudder = (np.ascontiguousarray(a, dtype=float) for a in schedule)
    return ControllerConstants(
        open_loop=1.0 if spec.heading_order == 0 else 0.0,
        surge_pt=float(spec.surge_pt),
        heading_order=float(spec.heading_order),
        heading_pt=float(spec.heading_pt),
        heading_pr=float(spec.heading_pr),
        prescribed_printed=1.0 if g.prescribed_sign == "printed" else 0.0,
        c_u1=g.c_u1, c_u2=g.c_u2, c_u3=g.c_u3, k_u1=g.k_u1, k_u2=g.k_u2, eps_u=g.eps_u,
        T_cu=g.T_cu, p_u=g.p_u, gamma_u=g.gamma_u_eff,
        c_r1=g.c_r1, c_r2=g.c_r2, c_r3=g.c_r3, c_r4=g.c_r4, kappa_r=g.kappa_r,
        k_r1=g.k_r1, k_r2=g.k_r2, eps_r=g.eps_r, alpha_1=g.alpha_1, alpha_2=g.alpha_2,
        T_cr=g.T_cr, p_r=g.p_r, gamma_r=g.gamma_r_eff,
        rho_0=g.rho_0, rho_ss=g.rho_ss, a_r=g.a_r, zeta_max=g.zeta_max, P_min=g.P_min,
        eps0=g.eps0,
        mass=1.0 / M_inv[0, 0],
        I_x=p.hull.I_x, I_y=p.hull.I_y, I_z=1.0 / M_inv[5, 5],
        x_g=p.hull.x_g, y_g=p.hull.y_g, z_g=p.hull.z_g,
        x_delta=p.rudder.x_delta, t_d=p.rudder.t_d, delta_max=p.rudder.delta_max,
        thrust_min=p.thrust.min, thrust_max=p.thrust.max,
        schedule_t=times, schedule_thrust=thrust, schedule_rudder=rudder,
    )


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
        """One tick. Returns (command, new state, diagnostics by name); ``state`` is unchanged."""
        meas = measurement.to_array() if isinstance(measurement, Measurement) else measurement
        ref = reference.to_array() if isinstance(reference, Reference) else reference
        cmd = np.zeros(autopilot.N_CMD)
        new_state = np.zeros(autopilot.N_STATE)
        diag = np.zeros(autopilot.N_DIAG)
        autopilot.step(self.constants, np.asarray(state, float), np.asarray(meas, float),
                       np.asarray(ref, float), cmd, new_state, diag)
        return (limit_command(Command(float(cmd[0]), float(cmd[1])), self.limits), new_state,
                dict(zip(autopilot.DIAG_NAMES, map(float, diag), strict=True)))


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
    return Controller(controller_id, controller_constants(controller_id, p, schedule),
                      ActuatorLimits.of(p))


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
