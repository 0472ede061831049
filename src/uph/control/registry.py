"""Controller ids -> the surge and heading laws the paper pairs (notes E-G4), and the pure
:class:`Controller` value that runs them."""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from uph.control import autopilot
from uph.control.autopilot import ControllerConstants
from uph.errors import ParameterError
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


CONTROLLERS: dict[str, ControllerSpec] = {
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
"""Registered controllers. The four paper ids are a public contract."""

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
    """The spec of a registered id, or a ParameterError listing the allowed ids."""
    try:
        return CONTROLLERS[controller_id]
    except KeyError:
        raise ParameterError(
            f"controller '{controller_id}' unknown (allowed: {', '.join(CONTROLLERS)})"
        ) from None


@dataclass(frozen=True)
class Measurement:
    """What the boat's sensors report at time t (SI)."""

    t: float
    eta: np.ndarray
    nu: np.ndarray
    delta: float

    def to_array(self) -> np.ndarray:
        """The (14,) array the compiled step reads."""
        return np.concatenate(([self.t], np.asarray(self.eta, float), np.asarray(self.nu, float),
                               [self.delta]))


@dataclass(frozen=True)
class Reference:
    """Commanded surge speed and heading, with the derivatives the laws use (SI)."""

    u_d: float
    psi_d: float
    u_d_dot: float = 0.0
    psi_d_dot: float = 0.0
    psi_d_ddot: float = 0.0
    psi_d_dddot: float = 0.0

    def to_array(self) -> np.ndarray:
        """The (6,) array the compiled step reads."""
        return np.array([self.u_d, self.u_d_dot, self.psi_d, self.psi_d_dot, self.psi_d_ddot,
                         self.psi_d_dddot])


@dataclass(frozen=True)
class Command:
    """Thrust [N] and rudder-angle command [rad]."""

    thrust: float
    rudder: float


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
        return (Command(float(cmd[0]), float(cmd[1])), new_state,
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
    return Controller(controller_id, controller_constants(controller_id, p, schedule))
