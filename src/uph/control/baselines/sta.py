"""``sta``: super-twisting sliding-mode heading control (Levant 1993; gains after Moreno &
Osorio 2012; brief Sec. 2).

Surface of relative degree 1 in the jerk command v (e = psi_d - psi, e' and e'' likewise;
e'' = psi_d'' - psi^'' with psi^'' from the shared yaw ESO)::

    sigma = e'' + c_1 e' + c_0 e,            c_1 = 2 w_c, c_0 = w_c^2
    v = psi_d''' + c_1 e'' + c_0 e' + k_1 |sigma|^(1/2) sgn(sigma) + w,   w' = k_2 sgn(sigma)
    u_r = U(v)                               (lag inversion, common.lag_inversion)

so that sigma' = -k_1 |sigma|^(1/2) sgn(sigma) - w + rho, rho the lumped jerk perturbation.
Gains: k_1 = 1.5 sqrt(L), k_2 = 4 L, which meet Moreno & Osorio's condition
k_2 > 3 L + 2 L^2 / k_1^2 for |rho'| <= L. The integral w is clamped to the rudder's jerk
authority b delta'_max and frozen while the command pushes against a limit in the direction
sigma asks for.

L: the brief's rule L = 2 sup|d''|/I_z needs a bound on the heading disturbance's second
derivative, which the nominal parameters do not give (in uph d_r follows the surge
trajectory, and it is zero in the ``physical`` model, which would make k_1 = k_2 = 0). The
default is therefore the bandwidth-scaled L = w_c^4 x (1 rad): the perturbation a one-radian
error excites at the design bandwidth. Pass ``L`` to use a known bound instead.
"""

from __future__ import annotations

import math

import numpy as np

from uph.control.baselines.common import (
    C_DMAX,
    C_IZ,
    C_NR,
    C_PMIN,
    C_RATE,
    C_TD,
    COMMON_DIAG,
    DEFAULT_KAPPA,
    DEFAULT_OBSERVER_RATIO,
    N_COMMON,
    N_DIAG_COMMON,
    N_ESO,
    N_STATE_COMMON,
    S_INTEGRAL,
    bandwidth,
    common_constants,
    lag_inversion,
    limit_direction,
    measured_heading_rate,
    observer_bandwidth,
    positive,
    rudder_gain,
    store_common,
    tick_kernel,
    tick_start,
    yaw_eso_estimate,
    yaw_eso_gains,
    yaw_eso_store,
)
from uph.control.protocol import CompiledController
from uph.control.terms import sig, wrap_angle
from uph.errors import ParameterError
from uph.jit import kernel
from uph.params.sets import Params

K_C1, K_C0, K_K1, K_K2, K_L1, K_L2, K_L3 = range(N_COMMON, N_COMMON + 7)
N_CONST = N_COMMON + 7
S_ESO = N_STATE_COMMON
S_W = S_ESO + N_ESO
"""State: the shared prefix, the yaw ESO block, the super-twisting integral w [rad/s^3]."""
N_STATE = S_W + 1
DIAG_NAMES = (*COMMON_DIAG, "sigma_r", "sta_w", "d_hat", "limit")
"""Shared diagnostics, then sigma [rad/s^2], w [rad/s^3], the ESO's d^/I_z [rad/s^2] and
the active limit."""
D_SIGMA, D_W, D_DHAT, D_LIMIT = range(N_DIAG_COMMON, N_DIAG_COMMON + 4)


def sta_gains(L: float, k2_rule: str = "moreno-osorio") -> tuple[float, float]:
    """(k_1, k_2) for a perturbation with |rho'| <= L [rad/s^4].

    Parameters
    ----------
    L : float
    k2_rule : {"moreno-osorio", "levant"}
        k_2 = 4 L (meets k_2 > 3L + 2L^2/k_1^2), or Levant's differentiator value 1.1 L
        (does not meet it; offered only for comparison).

    Examples
    --------
    >>> sta_gains(4.0)
    (3.0, 16.0)
    """
    k1 = 1.5 * math.sqrt(L)
    if k2_rule == "moreno-osorio":
        return k1, 4.0 * L
    if k2_rule == "levant":
        return k1, 1.1 * L
    raise ParameterError(f"k2_rule = {k2_rule!r}: allowed 'moreno-osorio', 'levant'")


def moreno_osorio_condition(k1: float, k2: float, L: float) -> bool:
    """Whether k_2 > 3 L + 2 L^2 / k_1^2 (Moreno & Osorio 2012, as restated in the brief).

    Parameters
    ----------
    k1 : float
        Super-twisting gain on sig^1/2(s).
    k2 : float
        Super-twisting gain on the integral of sign(s).
    L : float
        Lipschitz bound of the disturbance derivative.
    """
    return k2 > 3.0 * L + 2.0 * L * L / (k1 * k1)


@kernel
@tick_kernel("sta")
def sta_kernel(c: np.ndarray, state: np.ndarray, meas: np.ndarray, ref: np.ndarray,
               cmd: np.ndarray, new_state: np.ndarray, diag: np.ndarray) -> None:
    t, h, thrust, P_u, e_u, sigma_u, integrand = tick_start(c, state, meas, ref)
    rate = measured_heading_rate(meas)
    delta = meas[13]
    a = c[C_NR] / c[C_IZ]
    b = rudder_gain(c, P_u)
    r_hat, x2, x3 = yaw_eso_estimate(state, S_ESO, rate, a, c[K_L1], c[K_L2], c[K_L3], h)
    psi_ddot = -a * rate + b * math.sin(delta) + x2
    e = wrap_angle(ref[2] - meas[6])
    de = ref[3] - rate
    dde = ref[4] - psi_ddot
    sigma = dde + c[K_C1] * de + c[K_C0] * e
    w = state[S_W]
    v = ref[5] + c[K_C1] * dde + c[K_C0] * de + c[K_K1] * sig(sigma, 0.5) + w
    u_r = lag_inversion(v, delta, psi_ddot, a, b, c[C_TD])
    u_r = min(max(u_r, -c[C_DMAX]), c[C_DMAX])
    limit = limit_direction(c, u_r, delta)
    s = 1.0 if sigma > 0.0 else (-1.0 if sigma < 0.0 else 0.0)
    w_max = b * c[C_RATE]
    if not (limit * sigma > 0.0 or P_u <= c[C_PMIN]):
        w = min(max(w + h * c[K_K2] * s, -w_max), w_max)

    cmd[0] = thrust
    cmd[1] = u_r
    new_state[S_W] = w
    yaw_eso_store(new_state, S_ESO, r_hat, x2, x3, rate, delta, b)
    store_common(new_state, diag, state[S_INTEGRAL] + h * integrand, t, e_u, sigma_u, e, de,
                 dde, P_u)
    diag[D_SIGMA] = sigma
    diag[D_W] = state[S_W]
    diag[D_DHAT] = x2
    diag[D_LIMIT] = limit


def make_sta(p: Params, *, kappa: float = DEFAULT_KAPPA,
             observer_ratio: float = DEFAULT_OBSERVER_RATIO, L: float | None = None,
             k2_rule: str = "moreno-osorio", surge_pt: bool = False,
             rate_hz: float | None = None) -> CompiledController:
    """``sta`` designed from the nominal parameters ``p`` (module docstring).

    Parameters
    ----------
    p : Params
        Nominal parameters.
    kappa : float
        w_c = kappa / t_d (default 0.5).
    observer_ratio : float
        Yaw-ESO bandwidth w_o = max(observer_ratio w_c, N_r/I_z) (default ratio 5).
    L : float, optional
        Bound on the perturbation's derivative [rad/s^4]; default w_c^4 x 1 rad.
    k2_rule : {"moreno-osorio", "levant"}
        Default k_2 = 4 L.
    surge_pt : bool
        Surge PTSMC (29) instead of the default TSMC (38).
    rate_hz : float, optional
        Tick rate; ``controller.rate_hz`` of ``p`` if None.
    """
    omega_c = bandwidth(p, kappa)
    omega_o = observer_bandwidth(p, kappa, observer_ratio, rate_hz)
    L_ = omega_c**4 if L is None else positive("L", L)
    k1, k2 = sta_gains(L_, k2_rule)
    constants = np.array([*common_constants(p, surge_pt), 2.0 * omega_c, omega_c**2, k1, k2,
                          *yaw_eso_gains(omega_o)])
    assert len(constants) == N_CONST
    return CompiledController("sta", sta_kernel, constants, np.zeros(N_STATE), DIAG_NAMES,
                              rate_hz)
