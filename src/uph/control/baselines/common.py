"""Pieces every baseline heading controller shares (brief ``shared/design/baselines.md`` Sec. 0).

The nominal design model of the heading channel, in the heading-error convention of the
paper's laws (46), e = psi_d - psi (a positive rudder angle reduces a positive error)::

    I_z psi'' = -N_r psi' + x_delta P_u sin(delta) + d(t),   t_d delta' + delta = u_r

with I_z the effective yaw inertia 1/[M^-1]_66 (added mass included, as
:func:`uph.control.controller_constants`), N_r and x_delta of the nominal boat's first-order
yaw model (:func:`uph.model.nomoto.yaw_design_model`: D_66 and x_delta for the paper's
completions, a reduction of the planing hull's sway-yaw model at 15 kn for the physical boat),
and the rudder's slew and angle limits.
Here a = N_r/I_z [1/s] and b = x_delta P_u/I_z [1/s^2]; psi' is the heading rate of the Euler
kinematics (eq 1, as the built-in laws use, E-A7), equal to r at level attitude; the
difference goes into the lumped disturbance.

Shared by all four baselines:

- the constants prefix (:func:`common_constants`, indices ``C_*``) and the state prefix
  (``S_*``), the diagnostics prefix (:data:`COMMON_DIAG`);
- the built-in surge law (TSMC (38) or PTSMC (29), from :mod:`uph.control.surge`, reused);
- :func:`lag_inversion` U(v), the rudder command giving the heading jerk v;
- :func:`yaw_eso_advance`, the 3-state yaw extended state observer (error poles (s + w_o)^3);
- :func:`limit_direction`, which actuator limit a command pushes against (anti-windup).

Constants, state and diagnostics are float64 arrays (:class:`uph.control.CompiledController`);
each controller module appends its own entries after ``N_COMMON`` / ``N_STATE_COMMON``.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from typing import Any, TypeVar

import numpy as np

from uph.control.surge import surge_coupling, surge_integrand, surge_law
from uph.errors import ParameterError
from uph.jit import kernel
from uph.model.kinematics import heading_rate
from uph.model.nomoto import yaw_design_model
from uph.model.plant import total_mass_matrix
from uph.model.rudder import rudder_rate
from uph.params.sets import Params

F = TypeVar("F", bound=Callable[..., Any])

# ---------------------------------------------------------------- constants prefix
(C_MASS, C_IZ, C_NR, C_XD, C_TD, C_DMAX, C_RATE, C_TMIN, C_TMAX, C_PMIN, C_XG, C_YG, C_ZG,
 C_CU1, C_CU2, C_CU3, C_KU1, C_KU2, C_EPSU, C_SURGE_PT, C_PU, C_TCU, C_GAMMAU) = range(23)
N_COMMON = 23
"""Length of the shared constants prefix."""

# ---------------------------------------------------------------- state prefix
S_INTEGRAL, S_TIME, S_STARTED = range(3)
"""Surge integral of (27), time of the previous tick [s], started flag (1 after a tick)."""
N_STATE_COMMON = 3

COMMON_DIAG = ("surge_error", "sigma_u", "heading_error", "heading_rate_error",
               "heading_accel_error", "P_u")
"""Diagnostics every baseline writes first (same names and units as the built-ins')."""
D_EU, D_SIGMA_U, D_E, D_DE, D_DDE, D_PU = range(6)
N_DIAG_COMMON = len(COMMON_DIAG)

DEFAULT_KAPPA = 0.5
"""Bandwidth budget w_c = kappa / t_d (brief Sec. 0 rule)."""
DEFAULT_OBSERVER_RATIO = 5.0
"""Observer bandwidth w_o = ratio * w_c (brief Sec. 0 rule, 3-10), never below the boat's own
yaw pole N_r/I_z (:func:`observer_floor`)."""


def positive(name: str, value: float, low: float = 0.0, high: float = math.inf) -> float:
    """``value`` as a float in (low, high), or a one-line ParameterError naming ``name``.

    Parameters
    ----------
    name : str
        Knob name for the error message.
    value : float
        Value to check.
    low : float
        Exclusive lower bound.
    high : float
        Exclusive upper bound.
    """
    x = float(value)
    if not (math.isfinite(x) or high == math.inf and x == math.inf) or not low < x < high:
        raise ParameterError(f"{name} = {value!r}: allowed range ({low:g}, {high:g})")
    return x


def effective_yaw_inertia(p: Params) -> float:
    """I_z with added mass, 1/[M^-1]_66 [kg m^2] (as :func:`uph.control.controller_constants`).

    Parameters
    ----------
    p : Params
    """
    return float(1.0 / np.linalg.inv(total_mass_matrix(p))[5, 5])


def bandwidth(p: Params, kappa: float = DEFAULT_KAPPA) -> float:
    """Design bandwidth w_c = kappa / t_d [rad/s] (brief Sec. 0 *rule*).

    Parameters
    ----------
    p : Params
    kappa : float
        Multiple of the rudder-lag corner frequency 1/t_d, in (0, 10).
    """
    return positive("kappa", kappa, 0.0, 10.0) / p.rudder.t_d


def observer_floor(p: Params) -> float:
    """The lowest observer bandwidth a baseline is given: the boat's own yaw pole
    1/T = N_r/I_z of the design model [rad/s] (docs/model.md, "Heavily damped boats").

    An observer slower than the plant it observes lags the very dynamics it is meant to
    estimate (Gao 2003: the ESO bandwidth is set above the dynamics to be estimated); for
    ``adrc`` it is a stability condition (:mod:`uph.control.baselines.adrc`).

    Parameters
    ----------
    p : Params
        Nominal parameters (:func:`uph.model.nomoto.yaw_design_model`).

    Examples
    --------
    >>> import uph
    >>> round(observer_floor(uph.params.load("paper")), 1)  # D_66 11.93 / I_z 0.3575
    33.4
    >>> round(observer_floor(uph.params.load("physical")), 2)  # below 5 w_c = 2.78: no effect
    2.55
    """
    yaw = yaw_design_model(p)
    return yaw.N / yaw.I_z


def observer_bandwidth(p: Params, kappa: float, ratio: float, rate_hz: float | None) -> float:
    """w_o = max(ratio x kappa / t_d, N_r/I_z) [rad/s] (:func:`observer_floor`), checked
    against the forward-Euler bound w_o h <= 0.1.

    Parameters
    ----------
    p : Params
    kappa, ratio : float
        Bandwidth budget and observer-to-controller ratio.
    rate_hz : float or None
        Tick rate (``controller.rate_hz`` of ``p`` if None), h = 1/rate_hz.
    """
    budget = positive("observer_ratio", ratio) * bandwidth(p, kappa)
    floor = observer_floor(p)
    omega_o = max(budget, floor)
    rate = p.controller.rate_hz if rate_hz is None else positive("rate_hz", rate_hz)
    if omega_o / rate > 0.1:
        what = ("observer_ratio * kappa / t_d" if budget >= floor
                else "the observer floor N_r/I_z (the boat's yaw pole)")
        raise ParameterError(f"{what} = {omega_o:g} rad/s: allowed "
                             f"w_o h <= 0.1 at {rate:g} Hz (w_o <= {0.1 * rate:g} rad/s)")
    return omega_o


def common_constants(p: Params, surge_pt: bool = False) -> list[float]:
    """The shared constants prefix (indices ``C_*``) from the nominal parameters ``p``.

    Parameters
    ----------
    p : Params
        The nominal parameter set the controller is designed from.
    surge_pt : bool
        Surge PTSMC (29) instead of TSMC (38) (the built-in ``tsmc-2nd`` uses TSMC).
    """
    M_inv = np.linalg.inv(total_mass_matrix(p))
    g = p.controller
    yaw = yaw_design_model(p)
    return [1.0 / M_inv[0, 0], yaw.I_z, yaw.N, yaw.x_delta,
            p.rudder.t_d, p.rudder.delta_max, p.rudder.rate_max, p.thrust.min, p.thrust.max,
            g.P_min, p.hull.x_g, p.hull.y_g, p.hull.z_g, g.c_u1, g.c_u2, g.c_u3, g.k_u1, g.k_u2,
            g.eps_u, float(surge_pt), g.p_u, g.T_cu, g.gamma_u_eff]


TICK_PARAMETERS = """Parameters
----------
c : ndarray
    The controller's constants (layout of its module).
state : ndarray
    Controller state of the previous tick (read only).
meas : ndarray (N_MEAS,)
    t, eta[6], nu[6], delta.
ref : ndarray (N_REF,)
    u_d, u_d', psi_d, psi_d', psi_d'', psi_d'''.
cmd : ndarray (N_CMD,)
    Output: thrust [N], rudder command [rad].
new_state : ndarray
    Output: the controller state for the next tick.
diag : ndarray
    Output: one slot per diagnostic name.
"""
"""The Parameters section every baseline's tick kernel shares (the signature of
:data:`uph.control.KERNEL_SIGNATURE`)."""


def tick_kernel(controller_id: str) -> Callable[[F], F]:
    """Give a baseline's tick kernel its docstring: one tick of ``controller_id`` and the
    shared :data:`TICK_PARAMETERS` (apply below ``@kernel``).

    Parameters
    ----------
    controller_id : str
        The registered id the kernel runs.
    """
    def document(f: F) -> F:
        f.__doc__ = (f"One tick of ``{controller_id}`` (kernel signature of "
                     f":class:`uph.control.CompiledController`).\n\n{TICK_PARAMETERS}")
        return f
    return document


@kernel
def tick_start(c: np.ndarray, state: np.ndarray, meas: np.ndarray, ref: np.ndarray
               ) -> tuple[float, float, float, float, float, float, float]:
    """What every baseline tick begins with: the time, the interval since the last tick
    and the built-in surge law (:func:`surge_command`).

    Parameters
    ----------
    c : ndarray
        The controller's constants (the shared ``C_*`` prefix).
    state : ndarray
        Controller state of the previous tick.
    meas : ndarray (N_MEAS,)
        t, eta[6], nu[6], delta.
    ref : ndarray (N_REF,)
        u_d, u_d', psi_d, psi_d', psi_d'', psi_d'''.

    Returns
    -------
    (t, h, thrust, P_u, e_u, sigma_u, integrand)
        Time [s], the interval [s], and the five values of :func:`surge_command`.
    """
    t = meas[0]
    h = tick_interval(c, state, t)
    thrust, P_u, e_u, sigma_u, integrand = surge_command(c, state[S_INTEGRAL], meas, ref[0],
                                                         ref[1])
    return t, h, thrust, P_u, e_u, sigma_u, integrand


@kernel
def tick_interval(c: np.ndarray, state: np.ndarray, t: float) -> float:
    """Time since the previous tick [s] (0 on the first tick).

    Parameters
    ----------
    c : ndarray
        The controller's constants (layout of its module).
    state : ndarray
        Controller state of the previous tick.
    t : float
        Time [s].
    """
    return t - state[S_TIME] if state[S_STARTED] > 0.5 else 0.0


@kernel
def surge_command(c: np.ndarray, integral: float, meas: np.ndarray, u_d: float,
                  u_d_dot: float) -> tuple[float, float, float, float, float]:
    """The built-in surge law (29)/(38) on the shared constants, and the rudder gain.

    Parameters
    ----------
    c : ndarray
        The controller's constants (layout of its module).
    integral : float
        Surge integral of the surface (27) [m].
    meas : ndarray (N_MEAS,)
        t, eta[6], nu[6], delta.
    u_d : float
        Surge reference [m/s].
    u_d_dot : float
        Its derivative [m/s^2].

    Returns
    -------
    (thrust, P_u, e_u, sigma_u, integrand)
        Commanded thrust [N]; P_u the thrust the propeller gives this tick, limited and
        floored at P_min (E-F7b) [N]; surge error and surface [m/s]; the integrand of (27).
    """
    u, v, w = meas[7], meas[8], meas[9]
    p, q, r = meas[10], meas[11], meas[12]
    e_u = u_d - u
    sigma_u = e_u + integral
    f_u = surge_coupling(v, w, p, q, r, c[C_XG], c[C_YG], c[C_ZG])
    u_eq, u_rob, u_pt = surge_law(sigma_u, e_u, u_d_dot, f_u, c[C_CU1], c[C_CU2], c[C_CU3],
                                  c[C_KU1], c[C_KU2], c[C_EPSU], c[C_SURGE_PT], c[C_PU],
                                  c[C_TCU], c[C_GAMMAU])
    thrust = c[C_MASS] * (u_eq + u_rob + u_pt)
    P_u = max(min(max(thrust, c[C_TMIN]), c[C_TMAX]), c[C_PMIN])
    return thrust, P_u, e_u, sigma_u, surge_integrand(e_u, c[C_KU1], c[C_KU2])


@kernel
def measured_heading_rate(meas: np.ndarray) -> float:
    """psi' from the Euler kinematics (eq 1): the heading rate the laws use (E-A7).

    Parameters
    ----------
    meas : ndarray (N_MEAS,)
        t, eta[6], nu[6], delta.
    """
    return heading_rate(meas[4], meas[5], meas[11], meas[12])


@kernel
def rudder_gain(c: np.ndarray, P_u: float) -> float:
    """b = x_delta P_u / I_z [1/s^2], the rudder's yaw-acceleration gain (eq 39).

    Parameters
    ----------
    c : ndarray
        The controller's constants (layout of its module).
    P_u : float
        Thrust the law assumes over this tick [N].
    """
    return c[C_XD] * P_u / c[C_IZ]


@kernel
def lag_inversion(v: float, delta: float, psi_ddot: float, a: float, b: float,
                  t_d: float) -> float:
    """U(v) = delta + t_d (v + a psi'') / (b cos delta): the rudder command for heading jerk v.

    From psi''' = -a psi'' + b cos(delta) delta' + d'/I_z and delta' = (u_r - delta)/t_d
    (brief Sec. 0); unsaturated it gives psi''' = v + d'/I_z. cos(delta) >= 0.87 within
    +-30 deg, so there is no singularity.

    Parameters
    ----------
    v : float
        Commanded heading jerk [rad/s^3].
    delta : float
        Measured rudder angle [rad].
    psi_ddot : float
        Heading acceleration (an estimate) [rad/s^2].
    a, b : float
        N_r/I_z [1/s] and x_delta P_u/I_z [1/s^2].
    t_d : float
        Rudder time constant [s].
    """
    return delta + t_d * (v + a * psi_ddot) / (b * math.cos(delta))


@kernel
def limit_direction(c: np.ndarray, u_r: float, delta: float) -> float:
    """+1 / -1 if the rudder command ``u_r`` runs into the angle or the slew limit upwards /
    downwards, else 0 (conditional-integration anti-windup, MSS ``headingAutopilot.m``).

    Parameters
    ----------
    c : ndarray
        The controller's constants (layout of its module).
    u_r : float
        Rudder command [rad].
    delta : float
        Rudder angle [rad].
    """
    d_max, t_d, rate_max = c[C_DMAX], c[C_TD], c[C_RATE]
    if u_r >= d_max or (u_r - delta) / t_d >= rate_max:
        return 1.0
    if u_r <= -d_max or (u_r - delta) / t_d <= -rate_max:
        return -1.0
    return 0.0


@kernel
def applied_rudder_rate(c: np.ndarray, u_r: float, delta: float) -> float:
    """delta' the actuator gives for command u_r (the plant's own model, eq (43) + limits).

    Parameters
    ----------
    c : ndarray
        The controller's constants (layout of its module).
    u_r : float
        Rudder command [rad].
    delta : float
        Rudder angle [rad].
    """
    return rudder_rate(delta, u_r, c[C_TD], c[C_RATE], c[C_DMAX])


def yaw_eso_gains(omega_o: float) -> tuple[float, float, float]:
    """Gains (3 w_o, 3 w_o^2, w_o^3) of :func:`yaw_eso_advance`: error poles (s + w_o)^3.

    Parameters
    ----------
    omega_o : float
        Observer bandwidth [rad/s].
    """
    return 3.0 * omega_o, 3.0 * omega_o**2, omega_o**3


def yaw_eso_error_matrix(a: float, l1: float, l2: float, l3: float) -> np.ndarray:
    """Error dynamics matrix of the yaw ESO, for (r - r^, d/I_z - x2^, d'/I_z - x3^).

    The measured rate enters the model term -a r, so a drops out: the matrix is the chain
    [[-l1, 1, 0], [-l2, 0, 1], [-l3, 0, 0]] for every a (kept as an argument to say so).

    Parameters
    ----------
    a : float
        Yaw damping rate a = N_r/I_z of the model [1/s] (drops out).
    l1 : float
        Observer gain 1.
    l2 : float
        Observer gain 2.
    l3 : float
        Observer gain 3.
    """
    del a
    return np.array([[-l1, 1.0, 0.0], [-l2, 0.0, 1.0], [-l3, 0.0, 0.0]])


@kernel
def yaw_eso_advance(r_hat: float, x2: float, x3: float, rate: float, delta: float, a: float,
                    b: float, l1: float, l2: float, l3: float, h: float
                    ) -> tuple[float, float, float]:
    """One forward-Euler step of h of the yaw ESO (brief Sec. 0), eps = r - r^::

        r^' = -a r + b sin(delta) + x2^ + l1 eps,  x2^' = x3^ + l2 eps,  x3^' = l3 eps

    with x2^ -> d/I_z and x3^ -> d'/I_z. ``rate``, ``delta`` and ``b`` are the values held
    over the step (those of the previous tick). Forward Euler is adequate for w_o h <= 0.1.

    Parameters
    ----------
    r_hat : float
        Estimated yaw rate [rad/s].
    x2 : float
        Estimated disturbance d/I_z [rad/s^2].
    x3 : float
        Estimated disturbance rate d'/I_z [rad/s^3].
    rate : float
        Measured heading rate [rad/s].
    delta : float
        Rudder angle [rad].
    a : float
        Yaw damping rate a = N_r/I_z of the model [1/s].
    b : float
        Rudder yaw-acceleration gain x_delta P_u / I_z [1/s^2].
    l1 : float
        Observer gain 1.
    l2 : float
        Observer gain 2.
    l3 : float
        Observer gain 3.
    h : float
        Step of the observer [s] (time since the previous tick).
    """
    eps = rate - r_hat
    return (r_hat + h * (-a * rate + b * math.sin(delta) + x2 + l1 * eps),
            x2 + h * (x3 + l2 * eps), x3 + h * l3 * eps)


ESO_R, ESO_X2, ESO_X3, ESO_RATE, ESO_DELTA, ESO_B = range(6)
"""Offsets of the yaw ESO's block in a controller's state: r^, x2^, x3^ and the rate,
rudder angle and rudder gain held over the coming step."""
N_ESO = 6


@kernel
def yaw_eso_estimate(state: np.ndarray, base: int, rate: float, a: float, l1: float,
                     l2: float, l3: float, h: float) -> tuple[float, float, float]:
    """The yaw ESO at this tick: its block at ``state[base:]`` advanced by h (the time since
    the previous tick); on the first tick r^ = the measured rate, x2^ = x3^ = 0.

    Parameters
    ----------
    state : ndarray
        Controller state of the previous tick.
    base : int
        Index of the observer's block in the state array.
    rate : float
        Measured heading rate [rad/s].
    a : float
        Yaw damping rate a = N_r/I_z of the model [1/s].
    l1 : float
        Observer gain 1.
    l2 : float
        Observer gain 2.
    l3 : float
        Observer gain 3.
    h : float
        Step of the observer [s] (time since the previous tick).
    """
    if state[S_STARTED] < 0.5:
        return rate, 0.0, 0.0
    return yaw_eso_advance(state[base + ESO_R], state[base + ESO_X2], state[base + ESO_X3],
                           state[base + ESO_RATE], state[base + ESO_DELTA], a,
                           state[base + ESO_B], l1, l2, l3, h)


@kernel
def yaw_eso_store(new_state: np.ndarray, base: int, r_hat: float, x2: float, x3: float,
                  rate: float, delta: float, b: float) -> None:
    """Write the yaw ESO's block for the next tick.

    Parameters
    ----------
    new_state : ndarray
        Output: the controller state for the next tick.
    base : int
        Index of the observer's block in the state array.
    r_hat : float
        Estimated yaw rate [rad/s].
    x2 : float
        Estimated disturbance d/I_z [rad/s^2].
    x3 : float
        Estimated disturbance rate d'/I_z [rad/s^3].
    rate : float
        Measured heading rate [rad/s].
    delta : float
        Rudder angle [rad].
    b : float
        Rudder yaw-acceleration gain x_delta P_u / I_z [1/s^2].
    """
    new_state[base + ESO_R] = r_hat
    new_state[base + ESO_X2] = x2
    new_state[base + ESO_X3] = x3
    new_state[base + ESO_RATE] = rate
    new_state[base + ESO_DELTA] = delta
    new_state[base + ESO_B] = b


@kernel
def store_common(new_state: np.ndarray, diag: np.ndarray, integral: float, t: float,
                 e_u: float, sigma_u: float, e: float, de: float, dde: float,
                 P_u: float) -> None:
    """Write the shared state prefix and the shared diagnostics.

    Parameters
    ----------
    new_state : ndarray
        Output: the controller state for the next tick.
    diag : ndarray
        Output: one slot per diagnostic name.
    integral : float
        Surge integral for the next tick [m].
    t : float
        Time of this tick [s].
    e_u : float
        Surge error u_d - u [m/s].
    sigma_u : float
        Surge sliding variable, eq (27) [m/s].
    e : float
        Heading error psi_d - psi, eq (46) [rad].
    de : float
        Heading-rate error psi_d' - psi' [rad/s].
    dde : float
        Heading-acceleration error psi_d'' - psi'' [rad/s^2].
    P_u : float
        Thrust the law assumes over this tick [N].
    """
    new_state[S_INTEGRAL] = integral
    new_state[S_TIME] = t
    new_state[S_STARTED] = 1.0
    diag[D_EU] = e_u
    diag[D_SIGMA_U] = sigma_u
    diag[D_E] = e
    diag[D_DE] = de
    diag[D_DDE] = dde
    diag[D_PU] = P_u


TRIPLE_POLE_SETTLING = 7.5166
"""w T_s of (s + w)^3 for a 2 % band: the root of exp(-x) (1 + x + x^2/2) = 0.02."""


def iso_bandwidth_kappa(p: Params, settling_time: float) -> float:
    """kappa whose w_c = kappa/t_d gives a triple-pole step response the 2 % settling time
    ``settling_time`` [s] (the brief's Sec. 5 iso-bandwidth budget: match a law's nominal
    settling time, e.g. TSMC_2nd's on ``paper-step``).

    Parameters
    ----------
    p : Params
    settling_time : float

    Examples
    --------
    >>> import uph
    >>> round(iso_bandwidth_kappa(uph.params.load("paper"), 3.30), 2)
    2.05
    """
    return TRIPLE_POLE_SETTLING / positive("settling_time", settling_time) * p.rudder.t_d


@kernel
def ndo_advance(z: float, rate: float, delta: float, a: float, b: float, l0: float,
                h: float) -> float:
    """One exact zero-order-hold step of Chen's nonlinear disturbance observer, per unit I_z.

    Chen, Ballance, Gawthrop & O'Reilly (2000), IEEE TIE 47(4); brief Sec. 3. With
    d^/I_z = z + l0 r and z' = -l0 z - l0 (l0 r - a r + b sin(delta)), the estimate obeys
    (d^/I_z)' = l0 (d/I_z - d^/I_z): first order, no overshoot, d^ only (no d'^).
    ``rate``, ``delta`` and ``b`` are the values held over the step.

    Parameters
    ----------
    z : float
        Observer's internal state.
    rate : float
        Measured heading rate [rad/s].
    delta : float
        Rudder angle [rad].
    a : float
        Yaw damping rate a = N_r/I_z of the model [1/s].
    b : float
        Rudder yaw-acceleration gain x_delta P_u / I_z [1/s^2].
    l0 : float
        Observer gain (its bandwidth) [1/s].
    h : float
        Step of the observer [s] (time since the previous tick).
    """
    beta = math.exp(-l0 * h)
    return beta * z - (1.0 - beta) * (l0 * rate - a * rate + b * math.sin(delta))
