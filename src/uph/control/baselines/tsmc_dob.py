"""``tsmc-2nd-dob``: the paper's TSMC_2nd (60) plus a disturbance observer (brief Sec. 3).

A clean ablation of ``tsmc-2nd``: the same surface (47), exponents, reaching law and gains
(``controller.*`` of the parameter set, through the functions of :mod:`uph.control.heading`),
with one change: the jerk drift F_r of (45) gets the observer's terms,
F_r = -(b/t_d) delta - a psi'' + x3^ with x3^ -> d'/I_z from the shared yaw ESO
(:mod:`uph.control.baselines.common`), so the disturbance the paper leaves to the switching
term is compensated::

    u_r = t_d / b (u_req(F_r) + u_rrob),     sigma' = -c_r1 s - c_r2 sig^1/2(s) - u_rrob
                                                     + (d' - d'^)/I_z.

psi'' (for e'' and F_r) is the built-in's backward difference of psi' by default; the
brief's choice, psi^'' = -a psi' + b sin(delta) + x2^ from the observer, is
``acceleration="observer"``. The default differs from the brief so that the ablation changes
one thing: with noise-free 1 kHz measurements the difference is exact to O(h), while the
observer's psi^'' lags d by about 1/w_o, which alone made the errors in ``paper-porpoising``
larger than the built-in's.

Observer bandwidth w_o = observer_ratio x kappa / t_d (5 x 0.5/t_d by default: >= 5 w_c and
>= 3x the paper-sine's 0.157 rad/s), never below the boat's own yaw pole N_r/I_z
(:func:`uph.control.baselines.common.observer_floor`: 33.4 rad/s on the ``paper`` boat, where
at 2.78 rad/s x3^ lagged the disturbance the boat answers within T = 0.03 s and the heading
was lost in ``paper-porpoising``). The reaching gains are the paper's, not resized for the
observer error (the ablation keeps everything but the observer).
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
    ESO_B,
    ESO_DELTA,
    ESO_RATE,
    N_COMMON,
    N_DIAG_COMMON,
    N_ESO,
    N_STATE_COMMON,
    S_INTEGRAL,
    S_STARTED,
    common_constants,
    measured_heading_rate,
    ndo_advance,
    observer_bandwidth,
    rudder_gain,
    store_common,
    tick_kernel,
    tick_start,
    yaw_eso_estimate,
    yaw_eso_gains,
    yaw_eso_store,
)
from uph.control.heading import (
    lag_drift,
    robust_term,
    second_order_equivalent,
    second_order_surface,
)
from uph.control.protocol import CompiledController
from uph.control.terms import wrap_angle
from uph.errors import ParameterError
from uph.jit import kernel
from uph.params.sets import Params

(K_CR1, K_CR2, K_CR3, K_KR1, K_KR2, K_EPSR, K_A1, K_A2, K_EPS0, K_L1, K_L2,
 K_L3, K_NDO, K_DIFF) = range(N_COMMON, N_COMMON + 14)
"""Constants: the shared prefix, the paper's heading gains, the ESO gains, the NDO's l_0
(0: the ESO is used), 1 if psi'' is the backward difference of psi' (0: the observer's)."""
N_CONST = N_COMMON + 14
S_ESO = N_STATE_COMMON
S_NDO = S_ESO + N_ESO
"""State: the shared prefix, the yaw ESO block (its held rate, delta and b serve the NDO
too), the NDO's z [rad/s^2]."""
N_STATE = S_NDO + 1
DIAG_NAMES = (*COMMON_DIAG, "sigma_r", "u_req", "u_rrob", "d_hat", "d_dot_hat")
"""Shared diagnostics, then sigma_r [rad/s^2], the law's terms [rad/s^3], and the ESO's
d^/I_z [rad/s^2] and d'^/I_z [rad/s^3]."""
D_SIGMA, D_UREQ, D_URROB, D_DHAT, D_DDHAT = range(N_DIAG_COMMON, N_DIAG_COMMON + 5)


@kernel
@tick_kernel("tsmc-2nd-dob")
def tsmc_dob_kernel(c: np.ndarray, state: np.ndarray, meas: np.ndarray, ref: np.ndarray,
                    cmd: np.ndarray, new_state: np.ndarray, diag: np.ndarray) -> None:
    t, h, thrust, P_u, e_u, sigma_u, integrand = tick_start(c, state, meas, ref)
    rate = measured_heading_rate(meas)
    delta = meas[13]
    a = c[C_NR] / c[C_IZ]
    b = rudder_gain(c, P_u)
    z = 0.0
    l0 = c[K_NDO]
    if l0 > 0.0:  # Chen's NDO
        if state[S_STARTED] > 0.5:
            z = ndo_advance(state[S_NDO], state[S_ESO + ESO_RATE], state[S_ESO + ESO_DELTA],
                            a, state[S_ESO + ESO_B], l0, h)
        else:
            z = -l0 * rate  # d^ = 0 at the start
        r_hat, x2, x3 = rate, z + l0 * rate, 0.0
    else:
        r_hat, x2, x3 = yaw_eso_estimate(state, S_ESO, rate, a, c[K_L1], c[K_L2], c[K_L3], h)
    if c[K_DIFF] > 0.5:  # as the built-in: backward difference of psi'
        psi_ddot = (rate - state[S_ESO + ESO_RATE]) / h if h > 0.0 else 0.0
    else:
        psi_ddot = -a * rate + b * math.sin(delta) + x2
    e = wrap_angle(ref[2] - meas[6])
    de = ref[3] - rate
    dde = ref[4] - psi_ddot
    sigma = second_order_surface(e, de, dde, c[K_KR1], c[K_KR2], c[K_A1], c[K_A2], c[K_EPS0])
    F_r = lag_drift(delta, b, c[C_TD]) - a * psi_ddot + x3
    u_req = second_order_equivalent(sigma, e, de, dde, ref[5], F_r, c[K_CR1], c[K_CR2],
                                    c[K_KR1], c[K_KR2], c[K_A1], c[K_A2], c[K_EPS0])
    u_rrob = robust_term(sigma, c[K_CR3], c[K_EPSR])
    rudder = c[C_TD] / b * (u_req + u_rrob)

    cmd[0] = thrust
    cmd[1] = min(max(rudder, -c[C_DMAX]), c[C_DMAX])
    yaw_eso_store(new_state, S_ESO, r_hat, x2, x3, rate, delta, b)
    new_state[S_NDO] = z
    store_common(new_state, diag, state[S_INTEGRAL] + h * integrand, t, e_u, sigma_u, e, de,
                 dde, P_u)
    diag[D_SIGMA] = sigma
    diag[D_UREQ] = u_req
    diag[D_URROB] = u_rrob
    diag[D_DHAT] = x2
    diag[D_DDHAT] = x3


def make_tsmc_dob(p: Params, *, kappa: float = DEFAULT_KAPPA,
                  observer_ratio: float = DEFAULT_OBSERVER_RATIO, observer: str = "eso",
                  acceleration: str = "difference", rate_hz: float | None = None
                  ) -> CompiledController:
    """``tsmc-2nd-dob`` from the nominal parameters ``p`` (module docstring).

    Parameters
    ----------
    p : Params
        Nominal parameters; the law's gains are ``p.controller`` (as ``tsmc-2nd``'s).
    kappa : float
        Sets the observer's reference bandwidth w_c = kappa / t_d (default 0.5).
    observer_ratio : float
        w_o = max(observer_ratio w_c, N_r/I_z) (default ratio 5).
    observer : {"eso", "ndo"}
        The shared 3-state yaw ESO (default) or Chen's NDO with l_0 = w_o.
    acceleration : {"difference", "observer"}
        psi'' for e'' and F_r: the built-in's backward difference of psi' (default), or the
        observer's -a psi' + b sin(delta) + x2^ (the brief's choice; required by the NDO,
        which estimates d only).
    rate_hz : float, optional
        Tick rate; ``controller.rate_hz`` of ``p`` if None.
    """
    omega_o = observer_bandwidth(p, kappa, observer_ratio, rate_hz)
    if observer not in ("eso", "ndo"):
        raise ParameterError(f"observer = {observer!r}: allowed 'eso', 'ndo'")
    if acceleration not in ("difference", "observer"):
        raise ParameterError(f"acceleration = {acceleration!r}: allowed 'difference', "
                             "'observer'")
    if observer == "ndo" and acceleration != "observer":
        raise ParameterError("observer = 'ndo' needs acceleration = 'observer' (the NDO "
                             "estimates d only; with the difference it compensates nothing)")
    g = p.controller
    constants = np.array([*common_constants(p, False), g.c_r1, g.c_r2, g.c_r3, g.k_r1, g.k_r2,
                          g.eps_r, g.alpha_1, g.alpha_2, g.eps0, *yaw_eso_gains(omega_o),
                          omega_o if observer == "ndo" else 0.0,
                          float(acceleration == "difference")])
    assert len(constants) == N_CONST
    return CompiledController("tsmc-2nd-dob", tsmc_dob_kernel, constants, np.zeros(N_STATE),
                              DIAG_NAMES, rate_hz)
