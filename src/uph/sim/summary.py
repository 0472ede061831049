"""Metrics accumulated inside the compiled loop, so a run needs no stored trajectory.

Raw SI accumulators; :func:`uph.analysis.metrics_from_summary` turns them into the same
dictionary :func:`uph.analysis.metrics` computes from a logged Dataset. Integrals use the
rectangle rule at the integration step (the Dataset path uses the trapezoid at the log rate).
"""

from __future__ import annotations

import numpy as np

from uph.jit import kernel
from uph.model.plant import DELTA, PlantConstants
from uph.model.rudder import rudder_rate

ACC_NAMES = (
    "itae_heading", "iae_heading", "max_abs_heading", "heading_last_out", "heading_ended_out",
    "max_abs_over_rho", "itae_surge", "iae_surge", "max_abs_surge", "max_abs_delta",
    "max_abs_delta_rate", "max_abs_thrust", "final_abs_heading", "tv_delta",
    "sq_delta_rate", "last_delta",
)
"""Accumulator slots (SI: rad, m/s, s, N). ``tv_delta`` is the rudder's total variation
sum |delta_k+1 - delta_k| over the integration steps [rad], ``sq_delta_rate`` the integral
of its rate squared [rad^2/s], ``last_delta`` the last sample taken (NaN before the first)."""
N_ACC = len(ACC_NAMES)
(A_ITAE_H, A_IAE_H, A_MAX_H, A_LAST_OUT_H, A_ENDED_OUT_H, A_MAX_RHO, A_ITAE_U, A_IAE_U,
 A_MAX_U, A_MAX_DELTA, A_MAX_RATE, A_MAX_THRUST, A_FINAL_H, A_TV_DELTA, A_SQ_RATE,
 A_LAST_DELTA) = range(N_ACC)


def new_accumulators(n_surge_steps: int) -> tuple[np.ndarray, np.ndarray]:
    """(acc (N_ACC,), per-surge-step (n, 2): last time out of band from the step, ended out).

    Parameters
    ----------
    n_surge_steps : int
        Number of surge reference steps.
    """
    acc = np.zeros(N_ACC)
    acc[A_LAST_OUT_H] = -1.0
    acc[A_LAST_DELTA] = np.nan
    steps = np.zeros((max(n_surge_steps, 1), 2))
    steps[:, 0] = -1.0
    return acc, steps


@kernel
def accumulate(acc: np.ndarray, steps: np.ndarray, step_t: np.ndarray, step_band: np.ndarray,
               band_h: float, t: float, dt: float, x: np.ndarray, heading_error: float,
               surge_error: float, rho: float, rudder_cmd: float, thrust: float,
               pc: PlantConstants) -> None:
    """Add the sample at time t (held over dt) to the accumulators.

    ``heading_error`` wrap(psi_d - psi) [rad] and ``surge_error`` u_d - u [m/s] are the
    loop's (not a controller's); ``rho`` the prescribed funnel [rad] where the controller
    has one (else <= 0: not accumulated); ``rudder_cmd`` the command the actuator sees [rad].

    Parameters
    ----------
    acc : ndarray
        Accumulators.
    steps : ndarray
        Per-step accumulators of the surge steps.
    step_t : ndarray
        Surge step times [s].
    step_band : ndarray
        Settling bands [m/s].
    band_h : float
        Heading settling band [rad].
    t : float
        Time [s].
    dt : float
        RK4 step [s].
    x : ndarray
        Plant state (13,).
    heading_error : float
        Heading error [rad].
    surge_error : float
        Surge error [m/s].
    rho : float
        Water density [kg/m^3].
    rudder_cmd : float
        Rudder command [rad].
    thrust : float
        Thrust [N].
    pc : PlantConstants
        The plant's constants.
    """
    e = abs(heading_error)
    e_u = abs(surge_error)
    acc[A_ITAE_H] += t * e * dt
    acc[A_IAE_H] += e * dt
    acc[A_MAX_H] = max(acc[A_MAX_H], e)
    out_h = e > band_h
    if out_h:
        acc[A_LAST_OUT_H] = t
    acc[A_ENDED_OUT_H] = 1.0 if out_h else 0.0
    if rho > 0.0:
        acc[A_MAX_RHO] = max(acc[A_MAX_RHO], e / rho)
    acc[A_ITAE_U] += t * e_u * dt
    acc[A_IAE_U] += e_u * dt
    acc[A_MAX_U] = max(acc[A_MAX_U], e_u)
    delta = x[DELTA]
    acc[A_MAX_DELTA] = max(acc[A_MAX_DELTA], abs(delta))
    # the rudder effort at the integration step: a sliding-mode law's rudder chatters at
    # the tick rate, which samples at the log rate alias (docs/model.md Sec. 8)
    last = acc[A_LAST_DELTA]
    if last == last:  # not NaN: a sample before this one
        acc[A_TV_DELTA] += abs(delta - last)
    acc[A_LAST_DELTA] = delta
    rate = rudder_rate(delta, rudder_cmd, pc.t_d, pc.rate_max, pc.delta_max)
    acc[A_MAX_RATE] = max(acc[A_MAX_RATE], abs(rate))
    acc[A_SQ_RATE] += rate * rate * dt
    acc[A_MAX_THRUST] = max(acc[A_MAX_THRUST], abs(thrust))
    acc[A_FINAL_H] = e
    # The surge step in force at t: the last one at or before it (j = -1 before the first).
    # Its time and band are read inside the loop, so no array is read in a branch below
    # (that keeps numba's reference-count pruning effective; see uph.jit).
    j = -1
    t_step = band = 0.0
    for i in range(step_t.shape[0]):
        if t >= step_t[i] - 1e-9:
            j, t_step, band = i, step_t[i], step_band[i]
    if j >= 0:
        out_u = e_u > band
        if out_u:
            steps[j, 0] = t - t_step
        steps[j, 1] = 1.0 if out_u else 0.0
