"""Fixed-step classical Runge-Kutta (RK4) over the plant, allocation-free."""

from __future__ import annotations

import numpy as np

from uph.jit import kernel
from uph.model.plant import PlantConstants, derivative_into


@kernel
def rk4_step(x: np.ndarray, dt: float, thrust: float, rudder_cmd: float, disturbance: float,
             pc: PlantConstants, scratch: np.ndarray) -> None:
    """Advance the plant state ``x`` (13,) by one RK4 step of ``dt`` in place.

    The inputs are held constant over the step (zero-order hold). ``scratch`` has shape
    (6, 18): rows 0-3 take k1..k4, row 4 the stage state, row 5 the force work space.
    """
    n = x.shape[0]
    k1, k2, k3, k4 = scratch[0], scratch[1], scratch[2], scratch[3]
    xs, work = scratch[4], scratch[5]
    derivative_into(x, thrust, rudder_cmd, disturbance, pc, work, k1)
    for i in range(n):
        xs[i] = x[i] + 0.5 * dt * k1[i]
    derivative_into(xs[:n], thrust, rudder_cmd, disturbance, pc, work, k2)
    for i in range(n):
        xs[i] = x[i] + 0.5 * dt * k2[i]
    derivative_into(xs[:n], thrust, rudder_cmd, disturbance, pc, work, k3)
    for i in range(n):
        xs[i] = x[i] + dt * k3[i]
    derivative_into(xs[:n], thrust, rudder_cmd, disturbance, pc, work, k4)
    for i in range(n):
        x[i] += dt / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i])


@kernel
def _integrate(x: np.ndarray, dt: float, n_steps: int, thrust: float, rudder_cmd: float,
               disturbance: float, pc: PlantConstants, out: np.ndarray, every: int) -> None:
    scratch = np.zeros((6, 18))
    j = 0
    for k in range(n_steps + 1):
        if k % every == 0:
            out[j, :] = x
            j += 1
        if k == n_steps:
            break
        rk4_step(x, dt, thrust, rudder_cmd, disturbance, pc, scratch)


def integrate_plant(x0: np.ndarray, pc: PlantConstants, dt: float, n_steps: int,
                    thrust: float = 0.0, rudder_cmd: float = 0.0, disturbance: bool = False,
                    every: int = 1) -> np.ndarray:
    """Integrate the open-loop plant from ``x0`` with constant inputs (RK4, step ``dt``).

    Parameters
    ----------
    x0 : array_like, shape (13,)
    pc : PlantConstants
        From :func:`uph.model.plant_constants`.
    dt : float
    n_steps : int
    thrust, rudder_cmd : float
        Held inputs [N], [rad] (thrust is applied as given, unlimited).
    disturbance : bool
    every : int
        Keep every ``every``-th state.

    Returns
    -------
    ndarray, shape (n_steps // every + 1, 13)
        States at t = 0, every*dt, ...
    """
    x = np.array(x0, dtype=float)
    out = np.zeros((n_steps // every + 1, x.shape[0]))
    _integrate(x, dt, n_steps, thrust, rudder_cmd, float(disturbance), pc, out, every)
    return out
