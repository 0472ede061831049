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

Constants (:class:`ControllerConstants`, from :func:`build_constants`): a
:class:`Structure` (integer law id ``LAW_*`` and 0/1 term flags), the :class:`Gains` of the
parameter schema, the controller's :class:`DesignModel` of the boat, and the open-loop
schedule. :func:`to_array` / :func:`from_array` flatten them for a ``CompiledController``.
"""

from __future__ import annotations

import dataclasses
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
from uph.control.terms import (
    funnel,
    predefined_time_scale,
    sig_reg_coefficients,
    wrap_angle,
)
from uph.jit import kernel
from uph.model.kinematics import heading_rate
from uph.model.plant import total_mass_matrix
from uph.params.sets import ControllerGains, Params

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


LAW_OPEN_LOOP = 0
"""Law id: the scripted thrust and rudder schedule (straight runs, turning circles)."""
LAW_TSMC_1ST = 1
"""Law id: surge law + first-order terminal heading surface (E-F10)."""
LAW_SECOND_ORDER = 2
"""Law id: surge law + the second-order heading law (50)/(60), terms switched by flags."""
LAWS = (LAW_OPEN_LOOP, LAW_TSMC_1ST, LAW_SECOND_ORDER)


class Structure(NamedTuple):
    """Which law and which of its terms a controller id runs (integers; flags are 0 or 1)."""

    law: int
    surge_pt: int
    heading_pt: int
    heading_pr: int
    prescribed_printed: int


class Gains(NamedTuple):
    """The numeric gains of :class:`uph.params.sets.ControllerGains` (SI), same names.

    Written out, so that mypy checks every ``gains.x`` the laws read; :func:`gain_names`
    derives the list from the parameter schema and the import-time check below (and
    tests/test_controllers.py) fails if the two ever differ. ``gamma_u`` and ``gamma_r`` hold
    the effective values of ``controller.gamma_rule``.
    """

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


class DesignModel(NamedTuple):
    """The controller's model of the boat (SI), from the nominal parameters it is built from."""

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


class Derived(NamedTuple):
    """Constants the laws compute from the gains, precomputed (:func:`derived_of`): the
    (l1, l2) of :func:`uph.control.terms.sig_reg_coefficients` for alpha_1 and alpha_2 and
    the (sqrt 2)^(gamma+1) of :func:`uph.control.terms.predefined_time_scale` for gamma_u
    and gamma_r. Each would otherwise be a ``pow`` per tick; the numbers are the same."""

    l1_1: float
    l2_1: float
    l1_2: float
    l2_2: float
    scale_u: float
    scale_r: float


def derived_of(g: Gains) -> Derived:
    """The :class:`Derived` constants of gains ``g`` (by the compiled functions the laws
    would call, so the numbers are bit for bit theirs).

    Parameters
    ----------
    g : Gains
        The law's gains.
    """
    l1_1, l2_1 = sig_reg_coefficients(g.alpha_1, g.eps0)
    l1_2, l2_2 = sig_reg_coefficients(g.alpha_2, g.eps0)
    return Derived(float(l1_1), float(l2_1), float(l1_2), float(l2_2),
                   float(predefined_time_scale(g.gamma_u)),
                   float(predefined_time_scale(g.gamma_r)))


class ControllerConstants(NamedTuple):
    """Compiled controller data: structure, gains, the controller's boat model, schedule."""

    structure: Structure
    gains: Gains
    model: DesignModel
    derived: Derived
    schedule_t: np.ndarray
    schedule_thrust: np.ndarray
    schedule_rudder: np.ndarray


NOT_GAINS = ("rate_hz",)
"""Numeric fields of ControllerGains that are not law gains (the loop's tick rate)."""
EFFECTIVE = {"gamma_u": "gamma_u_eff", "gamma_r": "gamma_r_eff"}
"""Gains whose compiled value is a ControllerGains property (the gamma rule applied)."""


def gain_names() -> tuple[str, ...]:
    """The numeric fields of :class:`ControllerGains` the laws read, in schema order."""
    return tuple(f.name for f in dataclasses.fields(ControllerGains)
                 if f.type in (float, "float") and f.name not in NOT_GAINS)


if Gains._fields != gain_names():  # pragma: no cover - a programming error
    raise AssertionError("autopilot.Gains and params.sets.ControllerGains disagree: "
                         f"{set(Gains._fields) ^ set(gain_names())}")


def build_constants(structure: Structure, p: Params,
                    schedule: tuple[np.ndarray, np.ndarray, np.ndarray] | None = None
                    ) -> ControllerConstants:
    """The compiled constants of a built-in law from the nominal parameter set ``p``.

    The controller's mass and yaw inertia are the plant's effective ones,
    1/[M^-1]_11 and 1/[M^-1]_66 with added mass (E-A3: they must match the plant).

    Parameters
    ----------
    structure : Structure
        Law id and term flags (``prescribed_printed`` is taken from
        ``controller.prescribed_sign`` of ``p``).
    p : Params
        The nominal parameters the controller is designed from.
    schedule : (times, thrust, rudder), optional
        Piecewise-constant commands for :data:`LAW_OPEN_LOOP` [s, N, rad].
    """
    g = p.controller
    gains = Gains(**{n: float(getattr(g, EFFECTIVE.get(n, n))) for n in Gains._fields})
    M_inv = np.linalg.inv(total_mass_matrix(p))
    model = DesignModel(
        mass=1.0 / M_inv[0, 0], I_x=p.hull.I_x, I_y=p.hull.I_y, I_z=1.0 / M_inv[5, 5],
        x_g=p.hull.x_g, y_g=p.hull.y_g, z_g=p.hull.z_g,
        x_delta=p.rudder.x_delta, t_d=p.rudder.t_d, delta_max=p.rudder.delta_max,
        thrust_min=p.thrust.min, thrust_max=p.thrust.max,
    )
    if schedule is None:
        schedule = (np.zeros(1), np.zeros(1), np.zeros(1))
    times, thrust, rudder = (np.ascontiguousarray(a, dtype=float) for a in schedule)
    structure = structure._replace(prescribed_printed=int(g.prescribed_sign == "printed"))
    return ControllerConstants(Structure(*map(int, structure)), gains, model,
                               derived_of(gains), times, thrust, rudder)


N_STRUCTURE = len(Structure._fields)
N_GAINS = len(Gains._fields)
N_MODEL = len(DesignModel._fields)
N_DERIVED = len(Derived._fields)
N_HEAD = N_STRUCTURE + N_GAINS + N_MODEL + N_DERIVED
_MODEL_AT = N_STRUCTURE + N_GAINS
_DERIVED_AT = _MODEL_AT + N_MODEL
"""Scalars at the head of :func:`to_array`'s layout (then the three schedule arrays)."""


def to_array(cc: ControllerConstants) -> np.ndarray:
    """``cc`` as one float64 array: structure, gains, model, derived, then the three schedules.

    Parameters
    ----------
    cc : ControllerConstants
        Constants whose three schedule arrays have equal length.
    """
    return np.concatenate([np.array(cc.structure, dtype=float), np.array(cc.gains, dtype=float),
                           np.array(cc.model, dtype=float), np.array(cc.derived, dtype=float),
                           cc.schedule_t, cc.schedule_thrust, cc.schedule_rudder])


@kernel
def from_array(c: np.ndarray) -> ControllerConstants:
    """The inverse of :func:`to_array` (compiled; the layout comes from the three types).

    Parameters
    ----------
    c : ndarray
        An array made by :func:`to_array`.
    """
    n = (c.shape[0] - N_HEAD) // 3
    a = N_HEAD
    # Element by element, positionally (element i of a block is field i, as to_array wrote
    # it): numba's to_fixed_tuple would check the length and raise, which keeps reference
    # counting alive and made this copy 50 % slower; an astype would allocate per call. A
    # field added to a type without an argument here fails when numba compiles this.
    o, m, d = N_STRUCTURE, _MODEL_AT, _DERIVED_AT
    return ControllerConstants(
        Structure(int(c[0]), int(c[1]), int(c[2]), int(c[3]), int(c[4])),
        Gains(c[o], c[o + 1], c[o + 2], c[o + 3], c[o + 4], c[o + 5], c[o + 6], c[o + 7],
              c[o + 8], c[o + 9], c[o + 10], c[o + 11], c[o + 12], c[o + 13], c[o + 14],
              c[o + 15], c[o + 16], c[o + 17], c[o + 18], c[o + 19], c[o + 20], c[o + 21],
              c[o + 22], c[o + 23], c[o + 24], c[o + 25], c[o + 26], c[o + 27]),
        DesignModel(c[m], c[m + 1], c[m + 2], c[m + 3], c[m + 4], c[m + 5], c[m + 6],
                    c[m + 7], c[m + 8], c[m + 9], c[m + 10], c[m + 11]),
        Derived(c[d], c[d + 1], c[d + 2], c[d + 3], c[d + 4], c[d + 5]),
        c[a:a + n], c[a + n:a + 2 * n], c[a + 2 * n:a + 3 * n])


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
    """Write the controller's starting state (integral zero, not started) into ``out``.

    Parameters
    ----------
    out : ndarray (N_STATE,)
        Written with the starting state.
    """
    for i in range(N_STATE):
        out[i] = 0.0


@kernel
def step(cc: ControllerConstants, state: np.ndarray, meas: np.ndarray, ref: np.ndarray,
         cmd: np.ndarray, new_state: np.ndarray, diag: np.ndarray) -> None:
    """One controller tick: write the command, the next state and the diagnostics.

    Parameters
    ----------
    cc : ControllerConstants
        Built by :func:`build_constants`; ``cc.structure.law`` picks the law.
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
    st, g, m, dv = cc.structure, cc.gains, cc.model, cc.derived
    reg_1, reg_2 = (dv.l1_1, dv.l2_1), (dv.l1_2, dv.l2_2)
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
    rho = funnel(t, g.rho_0, g.rho_ss, g.a_r)
    lam = u_eq = u_rob = u_pt = u_req = u_rrob = u_rpt = u_rpr = 0.0
    if st.law == LAW_OPEN_LOOP:
        thrust = scheduled_thrust
        rudder = scheduled_rudder
        sigma_r = 0.0
        P_u = thrust
    else:
        f_u = surge_coupling(v, w, p, q, r, m.x_g, m.y_g, m.z_g)
        u_eq, u_rob, u_pt = surge_law(sigma_u, e_u, u_d_dot, f_u, g.c_u1, g.c_u2, g.c_u3,
                                      g.k_u1, g.k_u2, g.eps_u, float(st.surge_pt), g.p_u, g.T_cu,
                                      g.gamma_u, dv.scale_u)
        thrust = m.mass * (u_eq + u_rob + u_pt)
        # P_u of (39)/(50): the thrust the propeller will give over this tick (this tick's
        # command within its limits), floored because the law divides by it (E-F7b).
        P_u = max(min(max(thrust, m.thrust_min), m.thrust_max), g.P_min)
        b = m.x_delta * P_u / m.I_z
        if st.law == LAW_TSMC_1ST:
            f_r = (m.I_x - m.I_y) / m.I_z * p * q
            sigma_r = first_order_surface(e, de, g.k_r2, g.alpha_2, g.eps0, reg_2)
            u_req = first_order_acceleration(sigma_r, e, de, psi_d_ddot, f_r, g.c_r1, g.c_r2,
                                             g.c_r3, g.k_r2, g.alpha_2, g.eps_r, g.eps0, reg_2)
            rudder = u_req / b
        else:
            sigma_r = second_order_surface(e, de, dde, g.k_r1, g.k_r2, g.alpha_1, g.alpha_2,
                                           g.eps0, reg_1, reg_2)
            u_req = second_order_equivalent(sigma_r, e, de, dde, psi_d_dddot,
                                            lag_drift(delta, b, m.t_d), g.c_r1, g.c_r2,
                                            g.k_r1, g.k_r2, g.alpha_1, g.alpha_2, g.eps0,
                                            reg_1, reg_2)
            u_rrob = robust_term(sigma_r, g.c_r3, g.eps_r)
            if st.heading_pt:  # (finite: 0 times it is exactly 0 for the laws without it)
                u_rpt = heading_predefined_term(sigma_r, g.p_r, g.T_cr, g.gamma_r, dv.scale_r)
            if st.heading_pr:
                u_rpr, rho, lam = prescribed_term(sigma_r, e, t, g.c_r4, g.rho_0, g.rho_ss,
                                                  g.a_r, g.kappa_r, g.zeta_max)
                if st.prescribed_printed:
                    u_rpr = printed_prescribed_term(sigma_r, lam, g.c_r4)
            rudder = m.t_d / b * (u_req + u_rrob + u_rpt + u_rpr)
        rudder = min(max(rudder, -m.delta_max), m.delta_max)  # E-F7c

    cmd[0] = thrust
    cmd[1] = rudder
    new_state[S_INTEGRAL] = integral + dt * surge_integrand(e_u, g.k_u1, g.k_u2)
    new_state[S_PSI_DOT] = psi_dot
    new_state[S_THRUST] = min(max(thrust, m.thrust_min), m.thrust_max)
    new_state[S_TIME] = t
    new_state[S_STARTED] = 1.0

    diag[D_SIGMA_U], diag[D_SIGMA_R], diag[D_RHO], diag[D_LAMBDA] = sigma_u, sigma_r, rho, lam
    diag[D_EU], diag[D_E], diag[D_DE], diag[D_DDE] = e_u, e, de, dde
    diag[D_UUEQ], diag[D_UUROB], diag[D_UUPT] = u_eq, u_rob, u_pt
    diag[D_UREQ], diag[D_URROB], diag[D_URPT], diag[D_URPR] = u_req, u_rrob, u_rpt, u_rpr
    diag[D_PU] = P_u
