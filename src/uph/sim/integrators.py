"""Fixed-step classical Runge-Kutta (RK4) over the plant, allocation-free."""

from __future__ import annotations

import math

import numpy as np

from uph.jit import kernel
from uph.model.kinematics import sincos_near
from uph.model.planing_hull import HullData
from uph.model.plant import (
    DELTA,
    MODEL_SAVITSKY,
    PlantConstants,
    calm_environment,
    derivative_into,
)

NO_TRIG = (0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0)
"""The trig argument of the paper model's stages (unread: it takes its own)."""


@kernel
def rk4_step(x: np.ndarray, t: float, dt: float, thrust: float, rudder_cmd: float,
             disturbance: float, env: np.ndarray, pc: PlantConstants,
             scratch: np.ndarray) -> None:
    """Advance the plant state ``x`` (13,) by one RK4 step of ``dt`` in place.

    The inputs are held constant over the step (zero-order hold); the stages see the times
    t, t + dt/2 and t + dt (the environment's samples in ``env`` refer to the step's start).

    Parameters
    ----------
    x : ndarray, shape (13,)
        Plant state, advanced in place.
    t : float
        Time at the step's start [s].
    dt : float
        Step [s].
    thrust, rudder_cmd : float
        Held thrust [N] and rudder command [rad].
    disturbance : float
        The scenario's pitching-moment switch (0.0 or 1.0).
    env : ndarray, shape (N_ENV,), or None
        The plant's environment input (:func:`uph.model.plant.calm_environment` when calm;
        None compiles the calm specialisation, as :func:`uph.sim.loop.run_loop` does).
    pc : PlantConstants
        The plant's constants.
    scratch : ndarray, shape (6, 18)
        Rows 0-3 take k1..k4, row 4 the stage state, row 5 the force work space.
    """
    # one branch per step, each side a specialisation compiled without the other model
    if pc.model == MODEL_SAVITSKY:
        _rk4(x, t, dt, thrust, rudder_cmd, disturbance, env, pc, pc.hd, scratch)
    else:
        _rk4(x, t, dt, thrust, rudder_cmd, disturbance, env, pc, None, scratch)


@kernel
def _rk4(x: np.ndarray, t: float, dt: float, thrust: float, rudder_cmd: float,
         disturbance: float, env: np.ndarray, pc: PlantConstants, hull: HullData | None,
         scratch: np.ndarray) -> None:
    """:func:`rk4_step` of one model (``hull``: :func:`uph.model.plant.derivative_into`)."""
    n = x.shape[0]
    xs, work = scratch[4], scratch[5]
    # The four stages through one call site: derivative_into is inlined once, not four
    # times (a quarter of the code: the planing hull's _rk4 compiled in 25 s that way), at
    # the same speed; the stage states and k's are the same numbers as written out.
    for i in range(n):
        xs[i] = x[i]
    th = t + 0.5 * dt
    if hull is not None:  # sin, cos of roll, pitch, rudder angle, yaw at the step's start:
        # the stages take theirs from these (sincos_near), 4 libm calls a step instead of 16
        s_f, c_f = math.sin(x[3]), math.cos(x[3])
        s_t, c_t = math.sin(x[4]), math.cos(x[4])
        s_d, c_d = math.sin(x[DELTA]), math.cos(x[DELTA])
        s_p, c_p = math.sin(x[5]), math.cos(x[5])
    for s in range(4):
        ts = t if s == 0 else (th if s < 3 else t + dt)
        k = scratch[s]
        trig = NO_TRIG  # the paper model computes its own
        if hull is not None:
            sf, cf = sincos_near(xs[3], x[3], s_f, c_f)
            st, ct = sincos_near(xs[4], x[4], s_t, c_t)
            sd, cd = sincos_near(xs[DELTA], x[DELTA], s_d, c_d)
            sp, cp = sincos_near(xs[5], x[5], s_p, c_p)
            trig = (cf, sf, ct, st, cd, sd, cp, sp)
        derivative_into(xs[:n], ts, thrust, rudder_cmd, disturbance, env, pc, hull, trig,
                        work, k)
        if s < 3:
            c = dt if s == 2 else 0.5 * dt
            for i in range(n):
                xs[i] = x[i] + c * k[i]
    k1, k2, k3, k4 = scratch[0], scratch[1], scratch[2], scratch[3]
    for i in range(n):
        x[i] += dt / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i])

@kernel
def _integrate(x: np.ndarray, dt: float, n_steps: int, thrust: float, rudder_cmd: float,
               disturbance: float, env: np.ndarray, pc: PlantConstants, out: np.ndarray,
               every: int) -> None:
    scratch = np.zeros((6, 18))
    j = 0
    for k in range(n_steps + 1):
        if k % every == 0:
            out[j, :] = x
            j += 1
        if k == n_steps:
            break
        rk4_step(x, k * dt, dt, thrust, rudder_cmd, disturbance, env, pc, scratch)


def integrate_plant(x0: np.ndarray, pc: PlantConstants, dt: float, n_steps: int,
                    thrust: float = 0.0, rudder_cmd: float = 0.0, disturbance: bool = False,
                    every: int = 1, env: np.ndarray | None = None) -> np.ndarray:
    """Integrate the open-loop plant from ``x0`` with constant inputs (RK4, step ``dt``).

    Parameters
    ----------
    x0 : array_like, shape (13,)
        Initial state.
    pc : PlantConstants
        From :func:`uph.model.plant_constants`.
    dt : float
        Step [s].
    n_steps : int
        Steps to integrate.
    thrust, rudder_cmd : float
        Held inputs [N], [rad] (thrust is applied as given, unlimited).
    disturbance : bool
        Whether the pitching-moment disturbance acts.
    every : int
        Keep every ``every``-th state.
    env : ndarray, shape (N_ENV,), optional
        A constant environment input (current and wind load; waves need the simulator's
        per-step samples, :func:`uph.simulate`); calm if omitted.

    Returns
    -------
    ndarray, shape (n_steps // every + 1, 13)
        States at t = 0, every*dt, ...
    """
    x = np.array(x0, dtype=float)
    out = np.zeros((n_steps // every + 1, x.shape[0]))
    e = calm_environment() if env is None else np.ascontiguousarray(env, dtype=float)
    _integrate(x, dt, n_steps, thrust, rudder_cmd, float(disturbance), e, pc, out, every)
    return out
