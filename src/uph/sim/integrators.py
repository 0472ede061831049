"""Fixed-step classical Runge-Kutta (RK4) over the plant, allocation-free."""

from __future__ import annotations

import numpy as np
from numba import njit

from uph.model.plant import PlantConstants, derivative_into


@njit(cache=True)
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


def new_scratch() -> np.ndarray:
    """Scratch space for :func:`rk4_step`."""
    return np.zeros((6, 18))
