"""The compiled closed loop: RK4 plant, zero-order-hold controller ticks, decimated logs.

One function, compiled by numba from this source (and run as plain Python under
``NUMBA_DISABLE_JIT=1``). All arrays are allocated by the caller; the loop allocates nothing.
"""

from __future__ import annotations

import math

import numpy as np

from uph.control import autopilot
from uph.control.autopilot import ControllerConstants
from uph.jit import kernel
from uph.model.plant import DELTA, N_STATE, PlantConstants, pitching_moment_signal
from uph.model.rudder import rudder_rate
from uph.scenarios.references import ReferenceConstants, reference_at
from uph.sim.integrators import rk4_step
from uph.sim.summary import accumulate

STATUS_OK = 0
STATUS_NONFINITE = 1
STATUS_TILT = 2

N_AUX = 4
AUX_NAMES = ("delta_rate", "thrust_cmd", "pitching_moment", "time")


class LogBuffers:
    """Preallocated logs for ``n`` samples (plain holder; the kernel sees the arrays)."""

    def __init__(self, n: int):
        self.x = np.zeros((n, N_STATE))
        self.cmd = np.zeros((n, autopilot.N_CMD))
        self.ref = np.zeros((n, autopilot.N_REF))
        self.diag = np.zeros((n, autopilot.N_DIAG))
        self.aux = np.zeros((n, N_AUX))


@kernel
def _log(i: int, t: float, x: np.ndarray, thrust: float, cmd: np.ndarray, ref: np.ndarray,
         diag: np.ndarray, disturbance: float, pc: PlantConstants, log_x: np.ndarray,
         log_cmd: np.ndarray, log_ref: np.ndarray, log_diag: np.ndarray,
         log_aux: np.ndarray) -> None:
    for j in range(x.shape[0]):
        log_x[i, j] = x[j]
    log_cmd[i, 0] = thrust
    log_cmd[i, 1] = min(max(cmd[1], -pc.delta_max), pc.delta_max)
    for j in range(ref.shape[0]):
        log_ref[i, j] = ref[j]
    for j in range(diag.shape[0]):
        log_diag[i, j] = diag[j]
    log_aux[i, 0] = rudder_rate(x[DELTA], cmd[1], pc.t_d, pc.rate_max, pc.delta_max)
    log_aux[i, 1] = cmd[0]
    log_aux[i, 2] = disturbance * pitching_moment_signal(x[6], pc)
    log_aux[i, 3] = t


@kernel(nogil=True)
def run_loop(x: np.ndarray, pc: PlantConstants, cc: ControllerConstants,
             rc: ReferenceConstants, disturbance: float, dt: float, n_steps: int,
             ctrl_every: int, log_every: int, log_x: np.ndarray, log_cmd: np.ndarray,
             log_ref: np.ndarray, log_diag: np.ndarray, log_aux: np.ndarray,
             acc: np.ndarray, acc_steps: np.ndarray, step_t: np.ndarray,
             step_band: np.ndarray, band_h: float) -> tuple[int, int, int]:
    """Integrate ``n_steps`` of ``dt`` from state ``x`` (modified in place).

    The controller ticks every ``ctrl_every`` steps and its command is held in between;
    a log row is written every ``log_every`` steps and after the last step; the metrics
    accumulators (:mod:`uph.sim.summary`) take every step.

    Returns
    -------
    (status, step, n_logged)
        status is STATUS_OK, STATUS_NONFINITE or STATUS_TILT; ``step`` the step reached.
    """
    scratch = np.zeros((6, 18))
    meas = np.zeros(autopilot.N_MEAS)
    ref = np.zeros(autopilot.N_REF)
    cmd = np.zeros(autopilot.N_CMD)
    diag = np.zeros(autopilot.N_DIAG)
    state = np.zeros(autopilot.N_STATE)
    new_state = np.zeros(autopilot.N_STATE)
    autopilot.initial_state(state)
    thrust = 0.0
    n_logged = 0
    for k in range(n_steps + 1):
        t = k * dt
        if k % ctrl_every == 0 or k == n_steps:
            meas[0] = t
            for j in range(13):
                meas[1 + j] = x[j]
            reference_at(t, rc, ref)
            autopilot.step(cc, state, meas, ref, cmd, new_state, diag)
            for j in range(autopilot.N_STATE):  # a copy, not a swap of the two arrays:
                state[j] = new_state[j]  # reassigning array variables costs reference counts
            thrust = min(max(cmd[0], pc.thrust_min), pc.thrust_max)
        if k % log_every == 0 or k == n_steps:
            _log(n_logged, t, x, thrust, cmd, ref, diag, disturbance, pc, log_x, log_cmd,
                 log_ref, log_diag, log_aux)
            n_logged += 1
        accumulate(acc, acc_steps, step_t, step_band, band_h, t, dt if k < n_steps else 0.0,
                   x, diag, cmd, thrust, pc)
        if k == n_steps:
            break
        rk4_step(x, dt, thrust, cmd[1], disturbance, pc, scratch)
        for j in range(x.shape[0]):
            if not math.isfinite(x[j]):
                return STATUS_NONFINITE, k + 1, n_logged
        if abs(x[3]) > pc.tilt_max or abs(x[4]) > pc.tilt_max:
            return STATUS_TILT, k + 1, n_logged
    return STATUS_OK, n_steps, n_logged
