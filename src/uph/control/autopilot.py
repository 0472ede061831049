"""The autopilot: surge law + heading law as one pure, compiled step function.

``step(state, measurement, reference) -> (command, new_state, diagnostics)``: the same
function runs inside the simulator's compiled loop and, unchanged, on a boat (see
``examples/boat_loop.py``). It keeps no hidden state: everything it remembers (the surge
integral, the previous heading rate for the heading acceleration, the previous thrust) is in
the ``state`` array it is handed and returns.

Array layouts (float64):

- measurement (14,): t [s], eta (6) [m, rad], nu (6) [m/s, rad/s], delta [rad]
- reference (6,): u_d [m/s], u_d' [m/s^2], psi_d [rad], psi_d', psi_d'', psi_d'''
- command (2,): thrust [N], rudder angle command [rad]
- state (5,): surge integral, previous psi', thrust applied this tick, previous t, started flag
- diagnostics (N_DIAG,): see ``DIAG_NAMES``
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np

from uph.control.heading import (
    first_order_acceleration,
    first_order_surface,
    heading_predefined_term,
    lag_drift,
    prescribed_term,
    printed_prescribed_term,
    robust_term,
    second_order_equivalent,
    second_order_surface,
)
from uph.control.surge import surge_coupling, surge_integrand, surge_law
from uph.control.terms import funnel, wrap_angle
from uph.jit import kernel
from uph.model.kinematics import heading_rate

N_MEAS = 14
N_REF = 6
N_CMD = 2
N_STATE = 5
S_INTEGRAL, S_PSI_DOT, S_THRUST, S_TIME, S_STARTED = range(N_STATE)

DIAG_NAMES = (
    "sigma_u", "sigma_r", "rho", "lambda_pr", "surge_error", "heading_error",
    "heading_rate_error", "heading_accel_error", "u_ueq", "u_urob", "u_upt",
    "u_req", "u_rrob", "u_rpt", "u_rpr", "P_u",
)
"""Diagnostics, in order: surfaces, funnel, errors, and each term's contribution.

Surge terms are accelerations [m/s^2]; heading terms are in the units of (51)
([rad/s^3] for the second-order laws, [rad/s^2] for TSMC_1st); P_u [N]."""
N_DIAG = len(DIAG_NAMES)
(D_SIGMA_U, D_SIGMA_R, D_RHO, D_LAMBDA, D_EU, D_E, D_DE, D_DDE, D_UUEQ, D_UUROB, D_UUPT,
 D_UREQ, D_URROB, D_URPT, D_URPR, D_PU) = range(N_DIAG)


class ControllerConstants(NamedTuple):
    """Flattened controller data: structure flags, gains (SI), the controller's plant model."""

    open_loop: float
    surge_pt: float
    heading_order: float
    heading_pt: float
    heading_pr: float
    prescribed_printed: float
    c_u1: float
    c_u2: float
    c_u3: float
    k_u1: float
    k_u2: float
    eps_u: float
    T_cu: float
    p_u: float
    gamma_u: float
    c_r1: float
    c_r2: float
    c_r3: float
    c_r4: float
    kappa_r: float
    k_r1: float
    k_r2: float
    eps_r: float
    alpha_1: float
    alpha_2: float
    T_cr: float
    p_r: float
    gamma_r: float
    rho_0: float
    rho_ss: float
    a_r: float
    zeta_max: float
    P_min: float
    eps0: float
    mass: float
    I_x: float
    I_y: float
    I_z: float
    x_g: float
    y_g: float
    z_g: float
    x_delta: float
    t_d: float
    delta_max: float
    thrust_min: float
    thrust_max: float
    schedule_t: np.ndarray
    schedule_thrust: np.ndarray
    schedule_rudder: np.ndarray


@kernel
def _schedule_index(t: float, times: np.ndarray) -> int:
    """Index i of the piecewise-constant schedule entry in force: times[i] <= t < times[i+1]."""
    k = 0
    for i in range(times.shape[0]):
        if t >= times[i]:
            k = i
    return k


@kernel
def initial_state(out: np.ndarray) -> None:
    """Write the controller's starting state (integral zero, not started) into ``out``."""
    for i in range(N_STATE):
        out[i] = 0.0


@kernel
def step(cc: ControllerConstants, state: np.ndarray, meas: np.ndarray, ref: np.ndarray,
         cmd: np.ndarray, new_state: np.ndarray, diag: np.ndarray) -> None:
    """One controller tick: write the command, the next state and the diagnostics.

    Parameters
    ----------
    cc : ControllerConstants
    state : ndarray (N_STATE,)
        State returned by the previous tick (or :func:`initial_state`); not modified.
    meas : ndarray (N_MEAS,)
        t, eta, nu, delta as a boat's sensors report them.
    ref : ndarray (N_REF,)
        Reference and its derivatives at t.
    cmd, new_state, diag : ndarray
        Outputs (N_CMD,), (N_STATE,), (N_DIAG,).
    """
    # Inputs are read into locals first and outputs written together at the end: every
    # array is then touched outside the branches, which lets numba drop its reference
    # counting on them (a measurable part of a 1 us simulation step; see uph.jit).
    t = meas[0]
    phi, theta, psi = meas[4], meas[5], meas[6]
    u, v, w = meas[7], meas[8], meas[9]
    p, q, r = meas[10], meas[11], meas[12]
    delta = meas[13]
    u_d, u_d_dot = ref[0], ref[1]
    psi_d, psi_d_dot, psi_d_ddot, psi_d_dddot = ref[2], ref[3], ref[4], ref[5]
    integral, psi_dot_prev = state[S_INTEGRAL], state[S_PSI_DOT]
    t_prev, started = state[S_TIME], state[S_STARTED] > 0.5
    dt = t - t_prev if started else 0.0
    k = _schedule_index(t, cc.schedule_t)
    scheduled_thrust, scheduled_rudder = cc.schedule_thrust[k], cc.schedule_rudder[k]

    # Heading rate from the Euler kinematics (eq 1), not r (E-A7); its derivative by
    # backward difference, as an AHRS-fed autopilot would form it.
    psi_dot = heading_rate(phi, theta, q, r)
    psi_ddot = (psi_dot - psi_dot_prev) / dt if dt > 0.0 else 0.0

    e_u = u_d - u
    sigma_u = e_u + integral
    e = wrap_angle(psi_d - psi)
    de = psi_d_dot - psi_dot
    dde = psi_d_ddot - psi_ddot
    rho = funnel(t, cc.rho_0, cc.rho_ss, cc.a_r)
    lam = u_eq = u_rob = u_pt = u_req = u_rrob = u_rpt = u_rpr = 0.0
    if cc.open_loop > 0.5:
        thrust = scheduled_thrust
        rudder = scheduled_rudder
        sigma_r = 0.0
        P_u = thrust
    else:
        f_u = surge_coupling(v, w, p, q, r, cc.x_g, cc.y_g, cc.z_g)
        u_eq, u_rob, u_pt = surge_law(sigma_u, e_u, u_d_dot, f_u, cc.c_u1, cc.c_u2, cc.c_u3,
                                      cc.k_u1, cc.k_u2, cc.eps_u, cc.surge_pt, cc.p_u, cc.T_cu,
                                      cc.gamma_u)
        thrust = cc.mass * (u_eq + u_rob + u_pt)
        # P_u of (39)/(50): the thrust the propeller will give over this tick (this tick's
        # command within its limits), floored because the law divides by it (E-F7b).
        P_u = max(min(max(thrust, cc.thrust_min), cc.thrust_max), cc.P_min)
        b = cc.x_delta * P_u / cc.I_z
        if cc.heading_order < 1.5:
            f_r = (cc.I_x - cc.I_y) / cc.I_z * p * q
            sigma_r = first_order_surface(e, de, cc.k_r2, cc.alpha_2, cc.eps0)
            u_req = first_order_acceleration(sigma_r, e, de, psi_d_ddot, f_r, cc.c_r1, cc.c_r2,
                                             cc.c_r3, cc.k_r2, cc.alpha_2, cc.eps_r, cc.eps0)
            rudder = u_req / b
        else:
            sigma_r = second_order_surface(e, de, dde, cc.k_r1, cc.k_r2, cc.alpha_1, cc.alpha_2,
                                           cc.eps0)
            u_req = second_order_equivalent(sigma_r, e, de, dde, psi_d_dddot,
                                            lag_drift(delta, b, cc.t_d), cc.c_r1, cc.c_r2,
                                            cc.k_r1, cc.k_r2, cc.alpha_1, cc.alpha_2, cc.eps0)
            u_rrob = robust_term(sigma_r, cc.c_r3, cc.eps_r)
            u_rpt = cc.heading_pt * heading_predefined_term(sigma_r, cc.p_r, cc.T_cr, cc.gamma_r)
            if cc.heading_pr > 0.5:
                u_rpr, rho, lam = prescribed_term(sigma_r, e, t, cc.c_r4, cc.rho_0, cc.rho_ss,
                                                  cc.a_r, cc.kappa_r, cc.zeta_max)
                if cc.prescribed_printed > 0.5:
                    u_rpr = printed_prescribed_term(sigma_r, lam, cc.c_r4)
            rudder = cc.t_d / b * (u_req + u_rrob + u_rpt + u_rpr)
        rudder = min(max(rudder, -cc.delta_max), cc.delta_max)  # E-F7c

    cmd[0] = thrust
    cmd[1] = rudder
    new_state[S_INTEGRAL] = integral + dt * surge_integrand(e_u, cc.k_u1, cc.k_u2)
    new_state[S_PSI_DOT] = psi_dot
    new_state[S_THRUST] = min(max(thrust, cc.thrust_min), cc.thrust_max)
    new_state[S_TIME] = t
    new_state[S_STARTED] = 1.0

    diag[D_SIGMA_U], diag[D_SIGMA_R], diag[D_RHO], diag[D_LAMBDA] = sigma_u, sigma_r, rho, lam
    diag[D_EU], diag[D_E], diag[D_DE], diag[D_DDE] = e_u, e, de, dde
    diag[D_UUEQ], diag[D_UUROB], diag[D_UUPT] = u_eq, u_rob, u_pt
    diag[D_UREQ], diag[D_URROB], diag[D_URPT], diag[D_URPR] = u_req, u_rrob, u_rpt, u_rpr
    diag[D_PU] = P_u
