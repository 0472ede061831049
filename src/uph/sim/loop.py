"""The compiled closed loop: RK4 plant, zero-order-hold controller ticks, dead time, logs.

One source, compiled by numba (and run as plain Python under ``NUMBA_DISABLE_JIT=1``). All
arrays are allocated by the caller (:func:`uph.sim.simulate`); the kernels allocate nothing.

One loop, :func:`run_loop`, for every kind of controller (:class:`LoopController`):

- the built-in autopilots (:mod:`uph.control.autopilot`), compiled in;
- a :class:`uph.control.CompiledController`: its kernel is a first-class function of
  :data:`uph.control.KERNEL_SIGNATURE` handed to the loop, so the loop is compiled once for
  every such controller (and cached on disk);
- any other controller: the loop calls back into Python at each tick (a numba ``objmode``
  block, under a microsecond) to run the controller's ``step``; the callback is found by a
  handle in :data:`PYTHON_TICKS`, registered only while the run lasts.

The arguments come in named groups: :class:`RunSetup` (scalars of the run),
:class:`LoopController`, :class:`Work` (per-tick arrays), :class:`Logs` and
:class:`Accumulators`.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from typing import Any, NamedTuple

import numba
import numpy as np

from uph.control import autopilot
from uph.control.autopilot import ControllerConstants, wrap_angle
from uph.environment.sensors import measure as sensor_measure
from uph.jit import kernel
from uph.model.plant import DELTA, N_STATE, PlantConstants, pitching_moment_signal
from uph.model.rudder import rudder_rate
from uph.scenarios.references import ReferenceConstants, reference_at
from uph.sim.integrators import rk4_step
from uph.sim.sea import Sea, sea_update, surface_at_cg
from uph.sim.summary import accumulate

STATUS_OK = 0
STATUS_NONFINITE = 1
STATUS_TILT = 2
STATUS_BAD_COMMAND = 3
"""A compiled controller returned a non-finite command (the step reached is its tick)."""

N_MEAS = autopilot.N_MEAS
N_REF = autopilot.N_REF
N_CMD = autopilot.N_CMD
N_AUX = 10
AUX_NAMES = ("delta_rate", "thrust_cmd", "pitching_moment", "time", "heading_error",
             "psi_measured", "r_measured", "u_measured", "wave_elevation", "wave_slope")
"""Auxiliary log columns; the last five: what the controller measured at its last tick and
the water surface at the boat (elevation at the CG, slope along the hull)."""


class RunSetup(NamedTuple):
    """The scalars of one run.

    Parameters
    ----------
    dt : float
        RK4 step [s].
    n_steps : int
        Steps to integrate.
    ctrl_every : int
        Steps between controller ticks (the command is held in between).
    log_every : int
        Steps between log rows (a row is also written after the last step).
    disturbance : float
        1.0 when the pitching-moment disturbance acts, else 0.0.
    dead_steps : int
        Rudder dead time in steps: the plant sees the rudder command of ``dead_steps`` steps
        earlier (0 before the first command).
    rho_index : int
        Diagnostic slot of the prescribed funnel half-width rho [rad], or -1.
    """

    dt: float
    n_steps: int
    ctrl_every: int
    log_every: int
    disturbance: float
    dead_steps: int
    rho_index: int


class Work(NamedTuple):
    """Per-tick arrays: what the controller reads and writes, and the loop's scratch.

    ``cmd`` is the command as the controller wrote it, ``applied`` the command limited to the
    actuator range (thrust [N], rudder [rad]) that drives the boat; ``rudder_delay`` the ring
    buffer of the dead time (``dead_steps + 1`` slots).
    """

    meas: np.ndarray
    ref: np.ndarray
    cmd: np.ndarray
    applied: np.ndarray
    diag: np.ndarray
    scratch: np.ndarray
    rudder_delay: np.ndarray


class Logs(NamedTuple):
    """Preallocated log rows: state, applied command, reference, diagnostics, auxiliaries."""

    x: np.ndarray
    cmd: np.ndarray
    ref: np.ndarray
    diag: np.ndarray
    aux: np.ndarray


class Accumulators(NamedTuple):
    """The in-loop metric accumulators (:mod:`uph.sim.summary`) and what they compare to."""

    acc: np.ndarray
    steps: np.ndarray
    step_t: np.ndarray
    step_band: np.ndarray
    band_h: float


def new_work(n_diag: int, dead_steps: int) -> Work:
    """The arrays of :class:`Work` for ``n_diag`` diagnostics and a dead time of steps.

    Parameters
    ----------
    n_diag : int
        Number of diagnostics.
    dead_steps : int
        Rudder dead time in steps.
    """
    return Work(np.zeros(N_MEAS), np.zeros(N_REF), np.zeros(N_CMD), np.zeros(N_CMD),
                np.zeros(max(n_diag, 1)), np.zeros((6, 18)), np.zeros(dead_steps + 1))


def new_logs(n: int, n_diag: int) -> Logs:
    """Log buffers for ``n`` rows and ``n_diag`` diagnostics.

    Parameters
    ----------
    n : int
        Count.
    n_diag : int
        Number of diagnostics.
    """
    return Logs(np.zeros((n, N_STATE)), np.zeros((n, N_CMD)), np.zeros((n, N_REF)),
                np.zeros((n, max(n_diag, 1))), np.zeros((n, N_AUX)))


@kernel
def measure(k: int, x: np.ndarray, rs: RunSetup, rc: ReferenceConstants, sea: Sea,
            meas: np.ndarray, ref: np.ndarray) -> None:
    """Write the measurement (t, eta, nu, delta) and the reference at step ``k``.

    With sensor noise (``sea.sensors``) heading, surge speed and yaw rate are the measured
    ones of :func:`uph.environment.measure`, counter = the step index ``k`` of the tick.

    Parameters
    ----------
    k : int
        Step index of the tick.
    x : ndarray, shape (13,)
        True plant state.
    rs : RunSetup
        The run's scalars.
    rc : ReferenceConstants
        The references.
    sea : Sea
        The run's environment (its sensor constants).
    meas, ref : ndarray
        Written: measurement (N_MEAS,) and reference (N_REF,).
    """
    t = k * rs.dt
    meas[0] = t
    for j in range(13):
        meas[1 + j] = x[j]
    if sea.sensors != 0:
        psi_m, r_m, u_m = sensor_measure(sea.sc, k, x[5], x[11], x[6])
        meas[6] = psi_m
        meas[7] = u_m
        meas[12] = r_m
    reference_at(t, rc, ref)


@kernel
def apply_command(cmd: np.ndarray, applied: np.ndarray, pc: PlantConstants) -> bool:
    """Limit the controller's command to the actuator range into ``applied``.

    Returns False (and leaves ``applied``) when the command is not finite.

    Parameters
    ----------
    cmd : ndarray
        Controller command (thrust [N], rudder [rad]).
    applied : ndarray
        Command limited to the actuator range.
    pc : PlantConstants
        The plant's constants.
    """
    thrust, rudder = cmd[0], cmd[1]
    if not (math.isfinite(thrust) and math.isfinite(rudder)):
        return False
    applied[0] = min(max(thrust, pc.thrust_min), pc.thrust_max)
    applied[1] = min(max(rudder, -pc.delta_max), pc.delta_max)
    return True


@kernel
def _log(i: int, t: float, x: np.ndarray, rudder_in: float, cmd: np.ndarray,
         applied: np.ndarray, ref: np.ndarray, diag: np.ndarray, disturbance: float,
         pc: PlantConstants, meas: np.ndarray, zeta: float, slope: float,
         log_x: np.ndarray, log_cmd: np.ndarray, log_ref: np.ndarray, log_diag: np.ndarray,
         log_aux: np.ndarray) -> None:
    for j in range(x.shape[0]):
        log_x[i, j] = x[j]
    log_cmd[i, 0] = applied[0]
    log_cmd[i, 1] = applied[1]
    for j in range(ref.shape[0]):
        log_ref[i, j] = ref[j]
    for j in range(diag.shape[0]):
        log_diag[i, j] = diag[j]
    log_aux[i, 0] = rudder_rate(x[DELTA], rudder_in, pc.t_d, pc.rate_max, pc.delta_max)
    log_aux[i, 1] = cmd[0]
    log_aux[i, 2] = disturbance * pitching_moment_signal(x[6], pc)
    log_aux[i, 3] = t
    log_aux[i, 4] = wrap_angle(ref[2] - x[5])
    log_aux[i, 5] = meas[6]
    log_aux[i, 6] = meas[12]
    log_aux[i, 7] = meas[7]
    log_aux[i, 8] = zeta
    log_aux[i, 9] = slope


TICK_BUILTIN, TICK_KERNEL, TICK_PYTHON = 0, 1, 2
"""How :func:`run_loop` ticks the controller: built-in autopilot, compiled kernel, Python."""


@kernel
def no_kernel(constants: np.ndarray, state: np.ndarray, meas: np.ndarray, ref: np.ndarray,
              cmd: np.ndarray, new_state: np.ndarray, diag: np.ndarray) -> None:
    """The kernel slot of :func:`run_loop` when the controller is not a compiled kernel.

    Parameters
    ----------
    constants : ndarray
        The controller's constants.
    state : ndarray
        Controller state.
    meas : ndarray
        Measurement array.
    ref : ndarray
        Reference array.
    cmd : ndarray
        Controller command (thrust [N], rudder [rad]).
    new_state : ndarray
        Next controller state.
    diag : ndarray
        Diagnostics array.
    """


class LoopController(NamedTuple):
    """How :func:`run_loop` runs the controller.

    Parameters
    ----------
    tick : int
        TICK_BUILTIN (``cc``), TICK_KERNEL (``kernel``, ``constants``) or TICK_PYTHON
        (``python_tick(handle, k)``, whose first tick the caller has made).
    cc : ControllerConstants
        A built-in autopilot's constants (any valid ones otherwise: unused).
    kernel : first-class function of :data:`uph.control.KERNEL_SIGNATURE`
        :func:`no_kernel` unless ``tick`` is TICK_KERNEL.
    constants, state, new_state : ndarray
        The compiled controller's constants and state (its starting state on entry).
    handle : int
        Key of the Python tick in :data:`PYTHON_TICKS`.
    """

    tick: int
    cc: ControllerConstants
    kernel: Any
    constants: np.ndarray
    state: np.ndarray
    new_state: np.ndarray
    handle: int


PYTHON_TICKS: dict[int, Callable[[int], int]] = {}
"""Handle -> tick callback of each running Python controller (only while it runs)."""


def python_tick(handle: int, k: int) -> int:
    """Run the Python tick of ``handle`` at step ``k``: 0 when it succeeded, else 1.

    Parameters
    ----------
    handle : int
        Key of the Python tick.
    k : int
        Step index.
    """
    return PYTHON_TICKS[handle](k)


@kernel
def _tick_python(handle: int, k: int) -> int:
    """Call back into Python for the tick at step ``k`` (holding the GIL for it only)."""
    with numba.objmode(failed="int64"):
        failed = python_tick(handle, k)
    return failed


@kernel(nogil=True)
def run_loop(x: np.ndarray, pc: PlantConstants, ctrl: LoopController, rc: ReferenceConstants,
             rs: RunSetup, w: Work, logs: Logs, accs: Accumulators,
             sea: Sea) -> tuple[int, int, int]:
    """Integrate ``rs.n_steps`` steps of ``rs.dt`` from state ``x`` (modified in place).

    At each step k (time k dt): every ``ctrl_every`` steps and at the last, a controller
    tick (measurement, reference, command limited to the actuator range, held until the
    next tick); a log row every ``log_every`` steps and at the last; the accumulators take
    the sample (the loop's heading error wrap(psi_d - psi) and surge error u_d - u against
    the reference in force; rho from the controller's diagnostics where it has one); the
    rudder command enters the dead-time buffer and the one of ``dead_steps`` earlier drives
    the plant; one RK4 step (none after the last). The environment (``sea``,
    :func:`uph.sim.sea.sea_update`) is sampled at the start of every step; the controller
    reads the sensors' measurement (:func:`measure`).

    Parameters
    ----------
    x : ndarray, shape (13,)
        Initial state, advanced in place.
    pc : PlantConstants
        The plant.
    ctrl : LoopController
        How the controller runs.
    rc : ReferenceConstants
        The references.
    rs : RunSetup
        The run's scalars.
    w : Work
        Per-tick arrays.
    logs : Logs
        Log buffers.
    accs : Accumulators
        In-loop metric accumulators.
    sea : Sea
        The environment and sensors (:func:`uph.sim.sea.sea_of`).

    Returns
    -------
    (status, step, n_logged)
        STATUS_OK, STATUS_NONFINITE, STATUS_TILT, or STATUS_BAD_COMMAND (a non-finite
        compiled command, or a failed Python tick); the step reached; rows logged.
    """
    # Arrays are taken out of the groups once, and read outside branches where the loop
    # runs (the dead-time buffer is zero before its first command; rho's slot is read even
    # when unused): that keeps numba's reference-count pruning effective (see uph.jit).
    buf, scratch, cmd, applied, diag = w.rudder_delay, w.scratch, w.cmd, w.applied, w.diag
    meas, ref = w.meas, w.ref
    log_x, log_cmd, log_ref, log_diag, log_aux = logs.x, logs.cmd, logs.ref, logs.diag, logs.aux
    acc, steps, step_t, step_band, band_h = (accs.acc, accs.steps, accs.step_t, accs.step_band,
                                             accs.band_h)
    state, new_state, constants, cc, step = ctrl.state, ctrl.new_state, ctrl.constants, \
        ctrl.cc, ctrl.kernel
    tick, handle = ctrl.tick, ctrl.handle
    dt, n_steps, log_every, ctrl_every = rs.dt, rs.n_steps, rs.log_every, rs.ctrl_every
    disturbance, rho_index = rs.disturbance, rs.rho_index
    env = sea.env
    sea_on, sensors_on, waves_on, sc = sea.on, sea.sensors, sea.waves, sea.sc
    x_T, x_F = sea.x_T, sea.x_F
    nb = buf.shape[0]
    rho_slot = max(rho_index, 0)
    n_state = state.shape[0]
    if tick == TICK_BUILTIN:
        autopilot.initial_state(state)
    thrust, rudder = applied[0], applied[1]
    n_logged = 0
    for k in range(n_steps + 1):
        t = k * dt
        if sea_on != 0:
            sea_update(sea, k, t, dt, x)
        if (k % ctrl_every == 0 or k == n_steps) and not (tick == TICK_PYTHON and k == 0):
            meas[0] = t
            for j in range(13):
                meas[1 + j] = x[j]
            if sensors_on != 0:
                psi_m, r_m, u_m = sensor_measure(sc, k, x[5], x[11], x[6])
                meas[6] = psi_m
                meas[7] = u_m
                meas[12] = r_m
            reference_at(t, rc, ref)
            if tick == TICK_BUILTIN:
                autopilot.step(cc, state, meas, ref, cmd, new_state, diag)
            elif tick == TICK_KERNEL:
                step(constants, state, meas, ref, cmd, new_state, diag)
            else:
                if _tick_python(handle, k) != 0:
                    return STATUS_BAD_COMMAND, k, n_logged
            for j in range(n_state):  # a copy, not a swap of the two arrays:
                state[j] = new_state[j]  # reassigning array variables costs reference counts
            if not apply_command(cmd, applied, pc):
                return STATUS_BAD_COMMAND, k, n_logged
            thrust, rudder = applied[0], applied[1]
        buf[k % nb] = rudder
        rudder_in = buf[(k + 1) % nb]  # the command of step k - dead_steps (0 before)
        if k % log_every == 0 or k == n_steps:
            zeta = slope = 0.0
            if waves_on != 0:
                zeta, slope = surface_at_cg(env, x_T, x_F)
            _log(n_logged, t, x, rudder_in, cmd, applied, ref, diag, disturbance, pc, meas,
                 zeta, slope, log_x, log_cmd, log_ref, log_diag, log_aux)
            n_logged += 1
        e = wrap_angle(ref[2] - x[5])
        e_u = ref[0] - x[6]
        rho = diag[rho_slot]
        if rho_index < 0:
            rho = 0.0
        accumulate(acc, steps, step_t, step_band, band_h, t, dt if k < n_steps else 0.0, x, e,
                   e_u, rho, rudder_in, thrust, pc)
        if k == n_steps:
            break
        if sea_on != 0:
            rk4_step(x, t, dt, thrust, rudder_in, disturbance, env, pc, scratch)
        else:  # the calm specialisation (env None: no environment code compiled in)
            rk4_step(x, t, dt, thrust, rudder_in, disturbance, None, pc, scratch)
        for j in range(x.shape[0]):
            if not math.isfinite(x[j]):
                return STATUS_NONFINITE, k + 1, n_logged
        if abs(x[3]) > pc.tilt_max or abs(x[4]) > pc.tilt_max:
            return STATUS_TILT, k + 1, n_logged
    return STATUS_OK, n_steps, n_logged
