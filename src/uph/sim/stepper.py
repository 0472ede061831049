"""One agent step of the compiled plant: the kernel behind the Gymnasium environments.

An agent (a reinforcement-learning policy, a PID written in Python) acts at its own rate,
say 50 Hz, while the plant is integrated by RK4 at ``dt`` (1 ms): :func:`advance` holds the
agent's commands over ``n_sub`` RK4 steps, runs the built-in surge law at the controller's
own rate when asked to, and writes the observation at the end. It is one compiled call per
agent step, so the Python side pays the call overhead once, not ``n_sub`` times.

The kernel reuses :func:`uph.sim.integrators.rk4_step` (the plant), :func:`uph.control.
autopilot.step` (the surge law) and :func:`uph.scenarios.references.reference_at` (the
references), so an environment integrates exactly the plant ``uph.simulate`` does.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from typing import Any

import numpy as np

from uph.control import autopilot
from uph.control.autopilot import ControllerConstants, wrap_angle
from uph.jit import kernel
from uph.model.kinematics import heading_rate
from uph.model.plant import DELTA, PlantConstants, calm_environment
from uph.scenarios.references import ReferenceConstants, reference_at
from uph.sim.integrators import rk4_step

STATUS_OK = 0
STATUS_NONFINITE = 1
STATUS_TILT = 2

OBS_NAMES = ("heading_error", "heading_error_rate", "rudder_angle", "surge_error", "u",
             "u_ref", "psi_ref", "time_to_go")
"""What :func:`advance` writes into ``out[:N_OBS]``, in order (SI: rad, rad/s, rad, m/s,
m/s, m/s, rad, s). heading_error = wrap(psi_d - psi) into (-pi, pi]; its rate is
psi_d' - psi' with psi' from the Euler kinematics (eq 1), as the autopilot forms it."""
N_OBS = len(OBS_NAMES)
OUT_THRUST = N_OBS
"""``out[OUT_THRUST]``: the thrust applied over the last RK4 step [N]."""
N_OUT = N_OBS + 1


class Work:
    """The arrays :func:`advance` works in, allocated once per environment."""

    def __init__(self) -> None:
        self.scratch = np.zeros((6, 18))
        self.env = calm_environment()
        self.meas = np.zeros(autopilot.N_MEAS)
        self.ref = np.zeros(autopilot.N_REF)
        self.cmd = np.zeros(autopilot.N_CMD)
        self.new_state = np.zeros(autopilot.N_STATE)
        self.diag = np.zeros(autopilot.N_DIAG)
        self.out = np.zeros(N_OUT)


@kernel
def observe(x: np.ndarray, t: float, horizon: float, rc: ReferenceConstants, ref: np.ndarray,
            out: np.ndarray) -> None:
    """Write the observation of state ``x`` at time ``t`` into ``out[:N_OBS]``.

    Parameters
    ----------
    x : ndarray (13,)
        Plant state.
    t, horizon : float
        Time and episode length [s] (time to go = horizon - t).
    rc : ReferenceConstants
    ref : ndarray (6,)
        Work space: the references at ``t`` are left in it.
    out : ndarray (>= N_OBS,)
    """
    reference_at(t, rc, ref)
    out[0] = wrap_angle(ref[2] - x[5])
    out[1] = ref[3] - heading_rate(x[3], x[4], x[10], x[11])
    out[2] = x[DELTA]
    out[3] = ref[0] - x[6]
    out[4] = x[6]
    out[5] = ref[0]
    out[6] = ref[2]
    out[7] = horizon - t


@kernel(nogil=True)
def advance(x: np.ndarray, k0: int, n_sub: int, dt: float, thrust_cmd: float,
            rudder_cmd: float, surge_law: bool, ctrl_every: int, disturbance: float,
            horizon: float, pc: PlantConstants, cc: ControllerConstants,
            rc: ReferenceConstants, ctrl_state: np.ndarray, scratch: np.ndarray,
            meas: np.ndarray, ref: np.ndarray, cmd: np.ndarray, new_state: np.ndarray,
            diag: np.ndarray, out: np.ndarray, env: np.ndarray) -> tuple[int, int]:
    """Integrate ``n_sub`` RK4 steps of ``dt`` from global step ``k0``, commands held.

    The rudder command (and, unless ``surge_law``, the thrust) is the agent's, held over
    the whole call (zero-order hold). With ``surge_law`` the thrust comes from the
    autopilot ``cc`` (only its thrust is used), ticking every ``ctrl_every`` global steps as in
    :func:`uph.sim.loop.run_loop`; its state ``ctrl_state`` is updated in place and its
    thrust is held between ticks (``ctrl_state[S_THRUST]``). Thrust is limited to the
    propeller's range, the rudder command by the actuator (eq (43) with its limits).

    Parameters
    ----------
    x : ndarray (13,)
        Plant state, advanced in place.
    k0, n_sub : int
        Global index of the first step (t = k0 dt) and the number of RK4 steps.
    dt : float
        RK4 step [s].
    thrust_cmd, rudder_cmd : float
        The agent's thrust [N] (ignored with ``surge_law``) and rudder command [rad].
    surge_law : bool
        Thrust from the autopilot's surge law instead of ``thrust_cmd``.
    ctrl_every : int
        Autopilot tick every ``ctrl_every`` steps.
    disturbance : float
        1.0 where the pitching-moment disturbance acts.
    horizon : float
        Episode length [s], for the time to go.
    pc, cc, rc : PlantConstants, ControllerConstants, ReferenceConstants
    ctrl_state : ndarray (autopilot.N_STATE,)
    scratch, meas, ref, cmd, new_state, diag : ndarray
        Work arrays (:class:`Work`).
    out : ndarray (N_OUT,)
        Observation at the end (:data:`OBS_NAMES`) and the last thrust.
    env : ndarray (N_ENV,)
        The plant's environment input (:func:`uph.model.plant.calm_environment`: the
        Gymnasium environments run in calm water).

    Returns
    -------
    (status, steps)
        STATUS_OK, STATUS_NONFINITE or STATUS_TILT, and the RK4 steps done.
    """
    thrust = ctrl_state[autopilot.S_THRUST] if surge_law else thrust_cmd
    thrust = min(max(thrust, pc.thrust_min), pc.thrust_max)
    status = STATUS_OK
    done = n_sub
    for i in range(n_sub):
        k = k0 + i
        if surge_law and k % ctrl_every == 0:
            t = k * dt
            meas[0] = t
            for j in range(13):
                meas[1 + j] = x[j]
            reference_at(t, rc, ref)
            autopilot.step(cc, ctrl_state, meas, ref, cmd, new_state, diag)
            for j in range(autopilot.N_STATE):
                ctrl_state[j] = new_state[j]
            thrust = min(max(cmd[0], pc.thrust_min), pc.thrust_max)
        rk4_step(x, k * dt, dt, thrust, rudder_cmd, disturbance, env, pc, scratch)
        finite = True
        for j in range(x.shape[0]):
            if not math.isfinite(x[j]):
                finite = False
        if not finite:
            status, done = STATUS_NONFINITE, i + 1
            break
        if abs(x[3]) > pc.tilt_max or abs(x[4]) > pc.tilt_max:
            status, done = STATUS_TILT, i + 1
            break
    observe(x, (k0 + done) * dt, horizon, rc, ref, out)
    out[OUT_THRUST] = thrust
    return status, done


def bound_overload(dispatcher: Any, *args: Any) -> Callable[..., Any]:
    """The compiled overload of ``dispatcher`` for the types of ``args``, called once.

    Calling it skips numba's type dispatch, which for the constants' NamedTuples (about 150
    floats and arrays, typed one by one on every call) costs several microseconds: more than
    the 20 RK4 steps of an agent step. Every later call must pass arguments of the same
    types. Without a compiled overload (``NUMBA_DISABLE_JIT=1``) it is ``dispatcher``.

    Parameters
    ----------
    dispatcher : numba Dispatcher
        A kernel, e.g. :func:`advance`.
    *args
        Arguments of the types every later call will pass (the call is made once).
    """
    dispatcher(*args)  # compiles, or loads from the cache
    try:
        sig = tuple(dispatcher.typeof_pyval(a) for a in args)
        return dispatcher.overloads[sig].entry_point  # type: ignore[no-any-return]
    except (AttributeError, KeyError):
        return dispatcher  # type: ignore[no-any-return]
