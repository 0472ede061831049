"""``pid``: PID heading autopilot with feed-forward, lead-filter lag compensation, thrust
scheduling and conditional-integration anti-windup (Fossen 2021, Sec. 15.3; brief Sec. 1).

Moment demand (Fossen's PID with reference feed-forward, e = psi_d - psi, e' = psi_d' - psi')::

    tau = I_z psi_d'' + N_r psi_d' + K_p e + K_d e' + K_i int(e)
    delta_c = arcsin(sat(tau / (x_delta P_u), sin(delta_max)))        thrust-scheduled gain
    u_r = (t_d s + 1) / (alpha t_d s + 1) delta_c                     lead filter on the lag

Tuning rule (Nomoto T = I_z/N_r, K = x_delta P_u/N_r, a = N_r/I_z): K_p = I_z w_n^2,
K_d = max(2 zeta w_n I_z - N_r, 0), K_i = K_p w_n / 10 (T_i = 10/w_n, MSS ``SIMmariner.m``),
w_n = kappa / t_d, zeta = 1, alpha = 0.2; option ``ki_rule="triple"``: poles (s + w_n)^3
(K_p = 3 I_z w_n^2, K_d = 3 I_z w_n - N_r, K_i = I_z w_n^3). Where the boat is damped more
than the target (K_d would be < 0) K_d = 0 and K_p (and K_i) place the closed loop's dominant
pole(s) at -w_n, the one bandwidth budget (docs/model.md sec. 5, "Heavily damped boats"):
I_z s^2 + N_r s + K_p = I_z (s + w_n)(s + a - w_n), K_p = I_z w_n (a - w_n) (``triple``:
I_z (s + w_n)^2 (s + a - 2 w_n)).

Anti-windup: int(e) is frozen while the command pushes against the angle, slew or authority
limit in the direction e asks for, and while the thrust is at its floor P_min.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from uph.control.baselines.common import (
    C_DMAX,
    C_IZ,
    C_NR,
    C_PMIN,
    C_TD,
    C_XD,
    COMMON_DIAG,
    DEFAULT_KAPPA,
    N_COMMON,
    N_DIAG_COMMON,
    N_STATE_COMMON,
    S_INTEGRAL,
    bandwidth,
    common_constants,
    limit_direction,
    measured_heading_rate,
    positive,
    store_common,
    tick_kernel,
    tick_start,
)
from uph.control.protocol import CompiledController
from uph.control.terms import wrap_angle
from uph.errors import ParameterError
from uph.jit import kernel
from uph.model.nomoto import yaw_design_model
from uph.params.sets import Params

K_KP, K_KD, K_KI, K_ALPHA = range(N_COMMON, N_COMMON + 4)
N_CONST = N_COMMON + 4
S_EINT, S_FILTER = range(N_STATE_COMMON, N_STATE_COMMON + 2)
"""State: the heading-error integral [rad s] and the lead filter's low-pass state [rad]."""
N_STATE = N_STATE_COMMON + 2
DIAG_NAMES = (*COMMON_DIAG, "tau_r", "delta_c", "heading_integral", "limit")
"""Shared diagnostics, then the moment demand [N m], the scheduled rudder angle [rad], the
heading-error integral [rad s] and the active limit (+1, -1 or 0)."""
D_TAU, D_DELTA_C, D_INT, D_LIMIT = range(N_DIAG_COMMON, N_DIAG_COMMON + 4)


@dataclass(frozen=True)
class PIDGains:
    """PID gains of the tuning rule [N m/rad, N m s/rad, N m/(rad s)]."""

    K_p: float
    K_d: float
    K_i: float
    omega_n: float


def pid_gains(I_z: float, N_r: float, omega_n: float, zeta: float = 1.0,
              ki_rule: str = "fossen") -> PIDGains:
    """Gains of the brief's Sec. 1 rule (Fossen 2021, Sec. 15.3), with the pole placement
    that keeps the bandwidth budget on a boat damped more than the target.

    Parameters
    ----------
    I_z : float
        Effective yaw inertia [kg m^2].
    N_r : float
        Linear yaw damping [N m s/rad].
    omega_n : float
        Closed-loop bandwidth [rad/s]: the target's natural frequency, and the dominant pole
        -w_n of the loop where the boat's own damping a = N_r/I_z exceeds the target's.
    zeta : float
        Damping ratio.
    ki_rule : {"fossen", "triple"}
        K_i = K_p w_n/10 (Fossen, T_i = 10/w_n), or all three poles at -w_n.

    Notes
    -----
    ``fossen``: with K_d = 0 (a > 2 zeta w_n) the loop I_z s^2 + N_r s + K_p has the poles
    -w_n and -(a - w_n) for K_p = I_z w_n (a - w_n); this is Fossen's I_z w_n^2 at
    a = 2 w_n (zeta = 1). Where a < 2 w_n (only for zeta < 1) K_p = I_z w_n^2 gives a pair of
    natural frequency w_n and a damping ratio a/(2 w_n) > zeta. For zeta > 1 the target's
    slower pole p = w_n (zeta - sqrt(zeta^2 - 1)) stays dominant: K_p = I_z p (a - p)
    (continuous at the clamp). K_i = K_p w_n/10 then adds a slow pole in
    [0.113, 0.133] w_n, as Fossen's rule does (0.133 w_n at a <= 2 w_n).
    ``triple``: with K_d = 0 (a > 3 w_n) the cubic I_z s^3 + N_r s^2 + K_p s + K_i can hold
    at most a double root at -w_n (its s^2 coefficient is fixed): I_z (s + w_n)^2
    (s + a - 2 w_n), K_p = I_z w_n (2 a - 3 w_n), K_i = I_z w_n^2 (a - 2 w_n), continuous
    with (s + w_n)^3 at a = 3 w_n.

    Examples
    --------
    >>> g = pid_gains(1.0, 0.5, 2.0)
    >>> (g.K_p, g.K_d, g.K_i)
    (4.0, 3.5, 0.8)
    >>> g = pid_gains(1.0, 8.0, 2.0)  # damped more than the target: poles -2 and -6
    >>> (g.K_p, g.K_d, g.omega_n)
    (12.0, 0.0, 2.0)
    """
    a = N_r / I_z
    if ki_rule == "fossen":
        K_d = 2.0 * zeta * omega_n * I_z - N_r
        if K_d >= 0.0:
            K_p = I_z * omega_n**2
        else:
            # K_d < 0 would be needed to keep zeta; Fossen's clamp K_d = 0 with I_z w_n^2
            # leaves a slow pole near K_p/N_r. Keep the target's slowest pole instead.
            p = omega_n * (zeta - math.sqrt(zeta**2 - 1.0)) if zeta > 1.0 else omega_n
            K_p, K_d = I_z * max(omega_n**2, p * (a - p)), 0.0
        return PIDGains(K_p, K_d, K_p * omega_n / 10.0, omega_n)
    if ki_rule == "triple":
        if a <= 3.0 * omega_n:
            return PIDGains(3.0 * I_z * omega_n**2, 3.0 * I_z * omega_n - N_r,
                            I_z * omega_n**3, omega_n)
        return PIDGains(I_z * omega_n * (2.0 * a - 3.0 * omega_n), 0.0,
                        I_z * omega_n**2 * (a - 2.0 * omega_n), omega_n)
    raise ParameterError(f"ki_rule = {ki_rule!r}: allowed 'fossen', 'triple'")


@kernel
@tick_kernel("pid")
def pid_kernel(c: np.ndarray, state: np.ndarray, meas: np.ndarray, ref: np.ndarray,
               cmd: np.ndarray, new_state: np.ndarray, diag: np.ndarray) -> None:
    t, h, thrust, P_u, e_u, sigma_u, integrand = tick_start(c, state, meas, ref)
    rate = measured_heading_rate(meas)
    delta = meas[13]
    e = wrap_angle(ref[2] - meas[6])
    de = ref[3] - rate
    e_int, x_f = state[S_EINT], state[S_FILTER]
    tau = (c[C_IZ] * ref[4] + c[C_NR] * ref[3] + c[K_KP] * e + c[K_KD] * de
           + c[K_KI] * e_int)
    s_max = math.sin(c[C_DMAX])
    ratio = tau / (c[C_XD] * P_u)
    authority = 1.0 if ratio > s_max else (-1.0 if ratio < -s_max else 0.0)
    delta_c = math.asin(min(max(ratio, -s_max), s_max))
    alpha = c[K_ALPHA]
    u_r = delta_c / alpha + (1.0 - 1.0 / alpha) * x_f
    u_r = min(max(u_r, -c[C_DMAX]), c[C_DMAX])
    limit = limit_direction(c, u_r, delta)
    if limit == 0.0:
        limit = authority
    frozen = limit * e > 0.0 or P_u <= c[C_PMIN]
    lp = 1.0 - math.exp(-h / (alpha * c[C_TD]))

    cmd[0] = thrust
    cmd[1] = u_r
    new_state[S_EINT] = e_int if frozen else e_int + h * e
    new_state[S_FILTER] = x_f + lp * (delta_c - x_f)
    store_common(new_state, diag, state[S_INTEGRAL] + h * integrand, t, e_u, sigma_u, e, de,
                 0.0, P_u)
    diag[D_TAU] = tau
    diag[D_DELTA_C] = delta_c
    diag[D_INT] = e_int
    diag[D_LIMIT] = limit


def make_pid(p: Params, *, kappa: float = DEFAULT_KAPPA, zeta: float = 1.0,
             alpha: float = 0.2, ki_rule: str = "fossen", surge_pt: bool = False,
             rate_hz: float | None = None) -> CompiledController:
    """``pid`` designed from the nominal parameters ``p`` by the rule of the module docstring.

    Parameters
    ----------
    p : Params
        Nominal parameters (the first-order yaw model of
        :func:`uph.model.nomoto.yaw_design_model`, t_d, limits).
    kappa : float
        w_n = kappa / t_d (default 0.5, the brief's value with the lead filter).
    zeta : float
        Damping ratio (default 1).
    alpha : float
        Lead-filter ratio in (0, 1] (default 0.2; 1 switches the lead off).
    ki_rule : {"fossen", "triple"}
        Integral rule (default Fossen's T_i = 10/w_n).
    surge_pt : bool
        Surge PTSMC (29) instead of the default TSMC (38).
    rate_hz : float, optional
        Tick rate; ``controller.rate_hz`` of ``p`` if None.
    """
    omega_n = bandwidth(p, kappa)
    positive("zeta", zeta)
    positive("alpha", alpha, 0.0, 1.0 + 1e-12)
    yaw = yaw_design_model(p)
    g = pid_gains(yaw.I_z, yaw.N, omega_n, zeta, ki_rule)
    constants = np.array([*common_constants(p, surge_pt), g.K_p, g.K_d, g.K_i, alpha])
    assert len(constants) == N_CONST
    return CompiledController("pid", pid_kernel, constants, np.zeros(N_STATE), DIAG_NAMES,
                              rate_hz)
