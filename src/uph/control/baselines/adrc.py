"""``adrc``: linear active disturbance rejection control with a bandwidth-parameterised ESO
(Gao 2003; Han 2009; brief Sec. 4), in the model-aided form.

Channel psi''' = -a psi'' + b cos(delta) delta' + f, f the total disturbance. A 4-state ESO on
the measured heading (eps = wrap(psi - z_1)), forward Euler at the tick::

    z_1' = z_2 + l_1 eps,  z_2' = z_3 + l_2 eps,  z_3' = z_4 + phi + l_3 eps,  z_4' = l_4 eps
    phi = -a z_3 + d/dt [b sin(delta)]

where the input term b sin(delta) is the one actually applied, rebuilt from the measured
delta and the thrust of each tick: over a tick z_3 takes its exact increment
b_k sin(delta_k) - b_(k-1) sin(delta_(k-1)) (no observer windup at the rudder limits). The
brief's b cos(delta) delta'_applied is this increment without the thrust's change; with the
paper's surge steps (thrust 100 -> 1500 N within a tick while delta holds about 1 deg) the
missing b' sin(delta) term is a jerk impulse of tens of rad/s^2 that the ESO cannot follow.
The gains place the error poles at (s + w_o)^4 exactly with the -a z_3 term:
l_1 = 4 w_o - a, l_2 = 6 w_o^2 - a l_1, l_3 = 4 w_o^3 - a l_2, l_4 = w_o^4 (the brief's
4 w_o, 6 w_o^2, 4 w_o^3, w_o^4 are these at a = 0). Control::

    u_0 = w_c^3 wrap(psi_d - z_1) + 3 w_c^2 (psi_d' - z_2) + 3 w_c (psi_d'' - z_3) + psi_d'''
    u_r = U(u_0 - z_4)       (lag inversion with psi'' = z_3)

Closed-loop poles (exact model) at -w_c (x3) and -w_o (x4); w_c = kappa/t_d,
w_o = max(5 w_c, a): the observer is never slower than the boat's own yaw pole
1/T = a = N_r/I_z (:func:`uph.control.baselines.common.observer_floor`; Gao 2003: the ESO
bandwidth is set above the dynamics it has to track). Here it is a stability condition: with
w_o < a/2 the gains above change sign
(l_3 = (w_o^4 - (w_o - a)^4)/a < 0) and grow like a^3, and the repeated poles (s + w_o)^4
are then so ill-conditioned that the one-tick delay of the prediction-form ESO moves them
into the right half-plane: on the ``paper`` boat (a = 33.4 1/s, w_o = 2.78 rad/s) the
discrete loop has a pole pair at +0.026 1/s and the paper-step heading oscillates with
growing amplitude (docs/model.md, ``adrc``).
The textbook form (phi = b_0 u, lumping the lag into f) is not offered: the brief finds it
leaves a slow pole at 0.05-0.18 w_c.
"""

from __future__ import annotations

import math

import numpy as np

from uph.control.baselines.common import (
    C_DMAX,
    C_IZ,
    C_NR,
    C_TD,
    COMMON_DIAG,
    DEFAULT_KAPPA,
    DEFAULT_OBSERVER_RATIO,
    N_COMMON,
    N_DIAG_COMMON,
    N_STATE_COMMON,
    S_INTEGRAL,
    S_STARTED,
    bandwidth,
    common_constants,
    lag_inversion,
    observer_bandwidth,
    rudder_gain,
    store_common,
    tick_kernel,
    tick_start,
)
from uph.control.protocol import CompiledController
from uph.control.terms import wrap_angle
from uph.jit import kernel
from uph.model.nomoto import yaw_design_model
from uph.params.sets import Params

K_WC, K_L1, K_L2, K_L3, K_L4 = range(N_COMMON, N_COMMON + 5)
N_CONST = N_COMMON + 5
S_Z1, S_Z2, S_Z3, S_Z4, S_PSI, S_G = range(N_STATE_COMMON, N_STATE_COMMON + 6)
"""State: z_1..z_4, the heading and the input term b sin(delta) of the previous tick."""
N_STATE = N_STATE_COMMON + 6
DIAG_NAMES = (*COMMON_DIAG, "z_1", "z_4", "u_0")
"""Shared diagnostics, then the ESO's heading [rad] and total jerk disturbance [rad/s^3],
and the virtual jerk command [rad/s^3]."""
D_Z1, D_Z4, D_U0 = range(N_DIAG_COMMON, N_DIAG_COMMON + 3)


def adrc_eso_gains(omega_o: float, a: float) -> tuple[float, float, float, float]:
    """ESO gains (l_1..l_4) placing the error poles at (s + w_o)^4 with the -a z_3 model term.

    Parameters
    ----------
    omega_o : float
        Observer bandwidth [rad/s].
    a : float
        N_r / I_z [1/s].

    Examples
    --------
    >>> adrc_eso_gains(1.0, 0.0)
    (4.0, 6.0, 4.0, 1.0)
    """
    l1 = 4.0 * omega_o - a
    l2 = 6.0 * omega_o**2 - a * l1
    l3 = 4.0 * omega_o**3 - a * l2
    return l1, l2, l3, omega_o**4


def adrc_eso_error_matrix(a: float, l1: float, l2: float, l3: float, l4: float) -> np.ndarray:
    """Error dynamics matrix of the 4-state ESO for (psi - z_1, ..., f - z_4).

    Parameters
    ----------
    a : float
        Yaw damping rate a = N_r/I_z of the model [1/s].
    l1 : float
        Observer gain 1.
    l2 : float
        Observer gain 2.
    l3 : float
        Observer gain 3.
    l4 : float
        Observer gain 4.
    """
    return np.array([[-l1, 1.0, 0.0, 0.0], [-l2, 0.0, 1.0, 0.0], [-l3, 0.0, -a, 1.0],
                     [-l4, 0.0, 0.0, 0.0]])


@kernel
@tick_kernel("adrc")
def adrc_kernel(c: np.ndarray, state: np.ndarray, meas: np.ndarray, ref: np.ndarray,
                cmd: np.ndarray, new_state: np.ndarray, diag: np.ndarray) -> None:
    t, h, thrust, P_u, e_u, sigma_u, integrand = tick_start(c, state, meas, ref)
    psi = meas[6]
    delta = meas[13]
    a = c[C_NR] / c[C_IZ]
    b = rudder_gain(c, P_u)
    if state[S_STARTED] > 0.5:
        z1, z2, z3, z4 = state[S_Z1], state[S_Z2], state[S_Z3], state[S_Z4]
        eps = wrap_angle(state[S_PSI] - z1)
        n1 = wrap_angle(z1 + h * (z2 + c[K_L1] * eps))
        n2 = z2 + h * (z3 + c[K_L2] * eps)
        n3 = z3 + h * (z4 - a * z3 + c[K_L3] * eps) + (b * math.sin(delta) - state[S_G])
        n4 = z4 + h * c[K_L4] * eps
        z1, z2, z3, z4 = n1, n2, n3, n4
    else:
        z1, z2, z3, z4 = psi, 0.0, 0.0, 0.0
    wc = c[K_WC]
    u0 = (wc**3 * wrap_angle(ref[2] - z1) + 3.0 * wc**2 * (ref[3] - z2)
          + 3.0 * wc * (ref[4] - z3) + ref[5])
    u_r = lag_inversion(u0 - z4, delta, z3, a, b, c[C_TD])
    u_r = min(max(u_r, -c[C_DMAX]), c[C_DMAX])
    e = wrap_angle(ref[2] - psi)

    cmd[0] = thrust
    cmd[1] = u_r
    new_state[S_Z1], new_state[S_Z2], new_state[S_Z3], new_state[S_Z4] = z1, z2, z3, z4
    new_state[S_PSI] = psi
    new_state[S_G] = b * math.sin(delta)
    store_common(new_state, diag, state[S_INTEGRAL] + h * integrand, t, e_u, sigma_u, e,
                 ref[3] - z2, ref[4] - z3, P_u)
    diag[D_Z1] = z1
    diag[D_Z4] = z4
    diag[D_U0] = u0


def make_adrc(p: Params, *, kappa: float = DEFAULT_KAPPA,
              observer_ratio: float = DEFAULT_OBSERVER_RATIO, surge_pt: bool = False,
              rate_hz: float | None = None) -> CompiledController:
    """``adrc`` from the nominal parameters ``p`` (module docstring).

    Parameters
    ----------
    p : Params
        Nominal parameters.
    kappa : float
        Controller bandwidth w_c = kappa / t_d (default 0.5).
    observer_ratio : float
        ESO bandwidth w_o = max(observer_ratio w_c, N_r/I_z) (default ratio 5).
    surge_pt : bool
        Surge PTSMC (29) instead of the default TSMC (38).
    rate_hz : float, optional
        Tick rate; ``controller.rate_hz`` of ``p`` if None.
    """
    omega_c = bandwidth(p, kappa)
    omega_o = observer_bandwidth(p, kappa, observer_ratio, rate_hz)
    yaw = yaw_design_model(p)
    a = yaw.N / yaw.I_z
    constants = np.array([*common_constants(p, surge_pt), omega_c, *adrc_eso_gains(omega_o, a)])
    assert len(constants) == N_CONST
    return CompiledController("adrc", adrc_kernel, constants, np.zeros(N_STATE), DIAG_NAMES,
                              rate_hz)
