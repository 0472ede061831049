"""The 6-DOF planing-hull plant: state layout and the state derivative.

State x (13,) = [eta (6): x, y, z, phi, theta, psi;  nu (6): u, v, w, p, q, r;  delta].

Equations of motion (Fossen form, eq (2) with the completions of E-B7)::

    (M_RB + M_A) nu_dot + C_RB(nu) nu + D nu + G eta = tau
    tau = [T - R(u), 0, 0, 0, k_p D_q(u), x_delta T sin(delta) + k_c (D_q(u) - D_q(0))]

k_p (``disturbance.pitch_coupling``) and k_c (``disturbance.heading_coupling``) say where the
pitching moment of eq (13) acts: on pitch (``physical``) or brought into the heading channel
(``paper``); both are multiplied by the scenario's disturbance switch.

With ``planing.hydrodynamics = "savitsky"`` (``PlantConstants.model == MODEL_SAVITSKY``, the
``physical`` set) heave, pitch, surge, sway and yaw come from planing hydrodynamics instead of
the constant completions (:func:`planing_force`): Savitsky lift, friction and moment at the
instantaneous draft and trim, Faltinsen's damping, gravity, the vectored thrust at its point
and the sway-yaw forces of :mod:`uph.model.manoeuvring`. The body origin is the CG; the
state's z and theta are measured from the reference running attitude (z_ref, tau_ref), the
equilibrium at :data:`uph.model.planing_hull.REF_SPEED`: trim = tau_ref + theta, CG height
above the calm water = z_ref - z.

The environment (issue 12) enters through the time t and the vector ``env`` (ENV_* layout,
written per step by :mod:`uph.sim.sea`): nu is the velocity relative to the water (the
kinematics add the current), the wind load is added to tau, and the waves act through the
hydrodynamics at the relative draft, trim and velocities (docs/model.md Sec. 6, "In the
plant"). ``env`` all zeros (:func:`calm_environment`) is calm water, bit for bit the model
without it.
"""

from __future__ import annotations

import math
from typing import NamedTuple

import numpy as np

from uph.errors import ParameterError
from uph.jit import kernel
from uph.model.hydrostatics import (
    added_mass_matrix,
    damping_force,
    damping_vector,
    restoring_force,
    restoring_vector,
)
from uph.model.kinematics import eta_dot, eta_dot_trig
from uph.model.manoeuvring import sway_yaw_force
from uph.model.planing import (
    mean_velocity_ratio,
    pitching_moment_at,
    surge_resistance,
    trim_moment,
)
from uph.model.planing_hull import (
    REF_SPEED,
    TAU_MIN,
    TAU_VALID,
    HullData,
    added_mass,
    equilibrium_of,
    hull_data_from,
    planing_hydro,
    planing_hydro_sc,
)
from uph.model.rigid_body import coriolis_force, inertia_about_origin, mass_matrix
from uph.model.rudder import rudder_rate, rudder_yaw_moment
from uph.params.sets import Params
from uph.units import DEG

N_STATE = 13
"""Length of the plant state vector."""
ETA = slice(0, 6)
NU = slice(6, 12)
DELTA = 12
DOF = ("surge", "sway", "heave", "roll", "pitch", "yaw")
ETA_NAMES = ("x", "y", "z", "phi", "theta", "psi")
NU_NAMES = ("u", "v", "w", "p", "q", "r")
MODEL_PAPER = 0
"""PlantConstants.model: the paper's constant completions (heave/pitch springs, eq (64))."""
MODEL_SAVITSKY = 1
"""PlantConstants.model: planing hydrodynamics (Savitsky 1964, Faltinsen 2005, issue 10)."""

# The plant's environment input ``env`` (issue 12): one float64 vector, written by the
# simulator at the start of every RK4 step (:mod:`uph.sim.sea`) and read by the derivative at
# the stage time t: values at ENV_T0 plus (t - ENV_T0) times their rates. All zeros is calm
# water (ENV_ON = 0: the derivative reads nothing else), what :func:`calm_environment` gives.
ENV_ON = 0
"""1.0 when any source acts (else the rest is not read)."""
ENV_T0 = 1
"""Time [s] the samples refer to (the step's start)."""
ENV_CURRENT = 2
"""(v_N, v_E) [m/s]: the current, north and east; the state's nu is water-relative."""
ENV_WIND = 4
"""(X, Y, K, N) [N, N, N m, N m]: the wind load in body axes, held over the step."""
ENV_WAVES = 8
"""1.0 when waves act."""
ENV_POINT = 9
"""Start of the wave samples at the two keel points (transom, fore), N_SAMPLE = 8 each:
(zeta, d zeta/dt along the point's path, u_N, u_E) and their rates
(:func:`uph.environment.phasor_sample`)."""
N_POINT_SAMPLE = 8
N_KEEL_POINTS = 2
N_ENV = ENV_POINT + N_KEEL_POINTS * N_POINT_SAMPLE
"""Length of the environment vector."""


def calm_environment() -> np.ndarray:
    """The plant's environment input for calm water with no current or wind (all zeros)."""
    return np.zeros(N_ENV)


class PlantConstants(NamedTuple):
    """Everything the compiled plant needs, flattened from :class:`uph.params.Params` (SI).

    Vectors and matrices are tuples of floats (``M_inv[i][j]``), not arrays: numba passes
    tuples by value, so the kernels reading them do no reference counting, which costs more
    than the arithmetic at a microsecond per step.
    """

    m: float
    r_g: tuple[float, ...]
    I_O: tuple[tuple[float, ...], ...]
    M_inv: tuple[tuple[float, ...], ...]
    D: tuple[float, ...]
    G: tuple[float, ...]
    trim: float
    vm_ratio: float
    rho: float
    A_w: float
    C_f: float
    a: float
    f: float
    R_1: float
    R_0: float
    u_blend: float
    t_d: float
    rate_max: float
    delta_max: float
    x_delta: float
    thrust_min: float
    thrust_max: float
    pitch_coupling: float
    heading_coupling: float
    D_q0: float
    tilt_max: float
    model: int
    hd: HullData
    tau_ref: float
    z_ref: float
    A33_ref: float
    A53_ref: float
    thrust_dir: tuple[float, float]
    thrust_arm: tuple[float, float]
    fin: tuple[float, float, float, float]
    u_floor: float
    trig_ref: tuple[float, float]
    keel_points: tuple[float, float]
    """Body x [m] of the two points where the waves are sampled (transom, fore)."""


def total_mass_matrix(p: Params) -> np.ndarray:
    """M = M_RB + M_A, the matrix the plant inverts (rigid body eq (3) plus added mass).

    Parameters
    ----------
    p : Params
        The parameter set.
    """
    return mass_matrix(p.hull) + added_mass_matrix(p.added_mass)


def _tuples(a: np.ndarray) -> tuple:
    """A vector as a tuple of floats, a matrix as a tuple of row tuples."""
    return tuple(_tuples(r) for r in a) if a.ndim > 1 else tuple(float(v) for v in a)


def _savitsky_constants(p: Params) -> dict:
    """The MODEL_SAVITSKY part of PlantConstants: reference attitude, added mass, geometry."""
    h = p.hull
    if (h.x_g, h.y_g, h.z_g) != (0.0, 0.0, 0.0):
        raise ParameterError("planing.hydrodynamics = 'savitsky' needs the body origin at the "
                             "CG: hull.x_g = hull.y_g = hull.z_g = 0")
    hd = hull_data_from(p)
    eq = equilibrium_of(hd, REF_SPEED, keys="planing.lcg/planing.vcg/hull.L (reference 10 kn)")
    tau_r, z_r = eq.trim, eq.cg_height
    a33, a35, a53, a55 = added_mass(z_r, tau_r, hd)
    M = mass_matrix(h)
    am = p.added_mass
    M[0, 0] += am.A_11
    M[1, 1] += am.A_22
    M[3, 3] += am.A_44
    M[5, 5] += am.A_66
    # the heave-pitch block (w, q) is solved at each call with the instantaneous added mass
    # (planing_force); it must not couple to the other DOFs through the rigid body
    if h.I_xy != 0.0 or h.I_yz != 0.0:
        raise ParameterError("planing.hydrodynamics = 'savitsky' needs hull.I_xy = hull.I_yz "
                             "= 0 (heave-pitch solved as its own block)")
    M[[2, 4], :] = 0.0
    M[:, [2, 4]] = 0.0
    M[2, 2] = M[4, 4] = 1.0  # placeholders: rows 2 and 4 of M^-1 are not used
    a0 = hd.epsilon + tau_r
    dl, dn = p.thrust.l_T - hd.lcg, p.thrust.v_T - hd.vcg
    # keel e_k = (cos tau_r, 0, -sin tau_r), its upward normal e_n = (-sin tau_r, 0, -cos tau_r)
    arm = (dl * math.cos(tau_r) - dn * math.sin(tau_r), -dl * math.sin(tau_r)
           - dn * math.cos(tau_r))
    D = damping_vector(p.damping)
    D[[0, 1, 2, 4, 5]] = 0.0  # replaced by the hydrodynamics; roll keeps its completion
    G = restoring_vector(p.restoring)
    G[[2, 4]] = 0.0
    return {
        "M_inv": _tuples(np.linalg.inv(M)), "D": _tuples(D), "G": _tuples(G),
        "model": MODEL_SAVITSKY, "hd": hd, "tau_ref": tau_r, "z_ref": z_r, "A33_ref": a33,
        "A53_ref": a53, "thrust_dir": (math.cos(a0), math.sin(a0)), "thrust_arm": arm,
        "fin": (dl, p.fin.A_f, p.fin.C_La, p.fin.steers), "u_floor": p.resistance.u_blend,
        "trig_ref": (math.sin(tau_r), math.cos(tau_r)),
        # waves are sampled at the transom and at the fore end of the reference wetted keel
        "keel_points": (-hd.lcg, min(hd.lcg + (hd.vcg * math.cos(tau_r) - z_r)
                                     / math.sin(tau_r), hd.L) - hd.lcg),
    }


def plant_constants(p: Params) -> PlantConstants:
    """Flatten a parameter set into the compiled plant's constants (M^-1 precomputed).

    Parameters
    ----------
    p : Params
        The parameter set.
    """
    h, pl = p.hull, p.planing
    trim = trim_moment(h.m * pl.g, pl.tau, pl.epsilon, pl.c, pl.f)
    vm = mean_velocity_ratio(pl.lambda_w, pl.tau, pl.beta)
    extra = _savitsky_constants(p) if pl.hydrodynamics == "savitsky" else {
        "M_inv": _tuples(np.linalg.inv(total_mass_matrix(p))),
        "D": _tuples(damping_vector(p.damping)), "G": _tuples(restoring_vector(p.restoring)),
        "model": MODEL_PAPER, "hd": hull_data_from(p), "tau_ref": 0.0, "z_ref": 0.0,
        "A33_ref": 0.0, "A53_ref": 0.0, "thrust_dir": (1.0, 0.0), "thrust_arm": (0.0, 0.0),
        "fin": (0.0, 0.0, 0.0, 0.0), "u_floor": p.resistance.u_blend, "trig_ref": (0.0, 1.0),
        "keel_points": (-0.5 * p.hull.L, 0.5 * p.hull.L)}
    return PlantConstants(
        m=h.m,
        r_g=(h.x_g, h.y_g, h.z_g),
        I_O=_tuples(inertia_about_origin(h)),
        trim=trim,
        vm_ratio=vm,
        rho=pl.rho,
        A_w=pl.A_w,
        C_f=pl.C_f,
        a=pl.a,
        f=pl.f,
        R_1=p.resistance.R_1,
        R_0=p.resistance.R_0,
        u_blend=p.resistance.u_blend,
        t_d=p.rudder.t_d,
        rate_max=p.rudder.rate_max,
        delta_max=p.rudder.delta_max,
        x_delta=p.rudder.x_delta,
        thrust_min=p.thrust.min,
        thrust_max=p.thrust.max,
        pitch_coupling=p.disturbance.pitch_coupling,
        heading_coupling=p.disturbance.heading_coupling,
        D_q0=pitching_moment_at(0.0, trim, vm, pl.rho, pl.A_w, pl.C_f, pl.a, pl.f),
        tilt_max=p.limits.tilt_max,
        **extra,
    )


def plant_hull(pc: PlantConstants) -> HullData | None:
    """The ``hull`` argument of :func:`derivative_into`: ``pc.hd`` for MODEL_SAVITSKY, else None.

    Parameters
    ----------
    pc : PlantConstants
        The plant's constants.
    """
    return pc.hd if pc.model == MODEL_SAVITSKY else None


@kernel
def pitching_moment_signal(u: float, pc: PlantConstants) -> float:
    """D_q(u) [N m], eq (13), with the set's C_f (the Fig. 11a signal).

    Parameters
    ----------
    u : float
        Surge speed [m/s].
    pc : PlantConstants
        The plant's constants.
    """
    return pitching_moment_at(u, pc.trim, pc.vm_ratio, pc.rho, pc.A_w, pc.C_f, pc.a, pc.f)


@kernel
def generalized_force(x: np.ndarray, thrust: float, disturbance: float, pc: PlantConstants,
                      out: np.ndarray) -> None:
    """Write tau, the control, resistance and pitching-moment forces, into out[:6].

    Parameters
    ----------
    x : ndarray, shape (13,)
        Plant state.
    thrust : float
        Applied propeller thrust P_u [N] (already limited).
    disturbance : float
        1.0 where the scenario switches the pitching-moment disturbance on, else 0.0.
    pc : PlantConstants
    out : ndarray, shape (>= 6,)
    """
    u = x[6]
    d_q = disturbance * pitching_moment_signal(u, pc)
    out[0] = thrust - surge_resistance(u, pc.R_1, pc.R_0, pc.u_blend)
    out[1] = 0.0
    out[2] = 0.0
    out[3] = 0.0
    out[4] = pc.pitch_coupling * d_q
    out[5] = rudder_yaw_moment(x[DELTA], thrust, pc.x_delta) + pc.heading_coupling * (
        d_q - disturbance * pc.D_q0
    )


@kernel(inline="always")
def wave_at_keel(t: float, env: np.ndarray, x_T: float, x_F: float, cpsi: float,
                 spsi: float) -> tuple[float, float, float, float, float, float, float]:
    """The water surface along the keel at stage time t, from the step's samples in ``env``.

    The surface between the transom and fore keel points (body x_T, x_F) is taken as a plane:
    zeta(x) = zeta_T + x_slope (x - x_T). Each sampled value is its step-start value plus
    (t - t0) times its rate along the point's path; d zeta/dt along the path is held over the
    step.

    Parameters
    ----------
    t : float
        Stage time [s].
    env : ndarray, shape (N_ENV,)
        The plant's environment input (ENV_* layout).
    x_T, x_F : float
        Body x of the two keel points [m] (``PlantConstants.keel_points``).
    cpsi, spsi : float
        cos and sin of the heading (to turn the orbital velocity into the heading frame).

    Returns
    -------
    (zeta_c, slope, zeta_c_dot, slope_dot, u_o, v_o, v_o_x)
        Elevation [m] at the CG (x = 0) and surface slope dzeta/dx [1] (rising forward
        positive); their rates along the boat's path (the surface's vertical velocity at the
        CG [m/s] and the slope's rate [1/s]); the horizontal orbital velocity at the CG in
        the heading frame (forward, starboard) [m/s] and the starboard one's gradient along
        the hull [1/s].
    """
    s = t - env[ENV_T0]
    iT = ENV_POINT
    iF = ENV_POINT + N_POINT_SAMPLE
    zT = env[iT] + s * env[iT + 4]
    zF = env[iF] + s * env[iF + 4]
    length = x_F - x_T
    slope = (zF - zT) / length
    zc = zT - x_T * slope
    dT = env[iT + 4]
    dF = env[iF + 4]
    slope_dot = (dF - dT) / length
    zc_dot = dT - x_T * slope_dot
    nT = env[iT + 2] + s * env[iT + 6]
    eT = env[iT + 3] + s * env[iT + 7]
    nF = env[iF + 2] + s * env[iF + 6]
    eF = env[iF + 3] + s * env[iF + 7]
    uT = cpsi * nT + spsi * eT
    uF = cpsi * nF + spsi * eF
    vT = -spsi * nT + cpsi * eT
    vF = -spsi * nF + cpsi * eF
    v_x = (vF - vT) / length
    u_x = (uF - uT) / length
    return zc, slope, zc_dot, slope_dot, uT - x_T * u_x, vT - x_T * v_x, v_x


@kernel
def _planing_force_waves(x: np.ndarray, t: float, thrust: float, disturbance: float,
                         env: np.ndarray, pc: PlantConstants, hd: HullData,
                         out: np.ndarray) -> None:
    """:func:`planing_force` in waves (see there); a separate kernel so the calm path stays
    as compact as before."""
    u, v, w, q, r = x[6], x[7], x[8], x[10], x[11]
    phi, theta = x[3], x[4]
    cf, sf = math.cos(phi), math.sin(phi)
    ct, st = math.cos(theta), math.sin(theta)
    cpsi, spsi = math.cos(x[5]), math.sin(x[5])
    zc, slope, zc_dot, slope_dot, u_o, v_o, v_ox = wave_at_keel(
        t, env, pc.keel_points[0], pc.keel_points[1], cpsi, spsi)
    ca = 1.0 / math.sqrt(1.0 + slope * slope)  # cos and sin of alpha = atan(slope)
    sa = slope * ca
    tau = pc.tau_ref + theta - math.atan(slope)
    z_wl = (pc.z_ref - x[2] - zc) * ca
    U = ct * u + st * w - u_o  # forward speed over the local water
    ue = U if U > pc.u_floor else pc.u_floor
    (drag, vert, mom, normal, l_p, b33, b53, a33, m33, m35,
     m55) = planing_hydro(z_wl, tau, U, ue, hd)
    # damping on the heave and pitch rates relative to the surface's
    up_rate = st * u - ct * sf * v - ct * cf * w - zc_dot
    pitch_rate = cf * q - sf * r - slope_dot * ca * ca
    f_n = vert - b33 * up_rate + ue * hd.lcg * a33 * pitch_rate
    mom += -b53 * up_rate - (ue * hd.lcg * hd.lcg * a33 + ue * m35) * pitch_rate
    # surface frame -> heading frame (rotated by alpha), gravity
    fx = -drag * ca - f_n * sa
    fz = drag * sa - f_n * ca + hd.weight
    bx = ct * fx - st * fz
    bz1 = st * fx + ct * fz
    delta = x[DELTA]
    cd, sd = math.cos(delta), math.sin(delta)
    tx = thrust * pc.thrust_dir[0] * cd
    ty = -thrust * pc.thrust_dir[0] * sd
    tz = -thrust * pc.thrust_dir[1]
    ax, az = pc.thrust_arm
    x_f, A_f, C_La, steers = pc.fin
    tau_s = tau if tau > TAU_MIN else TAU_MIN
    y_s, n_s = sway_yaw_force(U, v - v_o, r - v_ox, delta, normal, tau_s, l_p - hd.lcg, x_f,
                              hd.beta, hd.rho, A_f, C_La, steers, pc.u_floor, hd.sin_b)
    d_q = 0.0
    if disturbance != 0.0 and (pc.pitch_coupling != 0.0 or pc.heading_coupling != 0.0):
        d_q = disturbance * pitching_moment_signal(u, pc)
    out[0] = bx + tx
    out[1] = sf * bz1 + ty + y_s
    out[2] = cf * bz1 + tz
    out[3] = -az * ty
    out[4] = mom + az * tx - ax * tz + pc.pitch_coupling * d_q
    out[5] = ax * ty + n_s + pc.heading_coupling * (d_q - disturbance * pc.D_q0)
    out[6] = m33
    out[7] = -m35
    out[8] = m55
    out[9] = cf
    out[10] = sf
    out[11] = ct
    out[12] = st


@kernel(inline="always")
def planing_force(x: np.ndarray, t: float, thrust: float, disturbance: float,
                  env: np.ndarray, pc: PlantConstants, hd: HullData,
                  trig: tuple[float, ...] | None, out: np.ndarray) -> None:
    """Write tau of MODEL_SAVITSKY into out[:6]: planing hydrodynamics, gravity, thrust.

    - Savitsky lift, friction and moment (:func:`uph.model.planing_hull.hull_forces_full`) at
      the instantaneous CG height z_ref - z, trim tau_ref + theta and the forward speed over
      the water U = u cos(theta) + w sin(theta), with gravity,
      rotated from the heading frame into the body (pitch theta, roll phi);
    - Faltinsen's damping at the same state (speed floored at ``u_floor``) on the earth-frame
      heave rate -z_dot and the pitch rate; B_35 and B_55 less the -U A_33 and -U A_53 that
      the body-frame added mass already produces (B'_35 = -U lcg a_33,
      B'_55 = U lcg^2 a_33 + U A_53), so the linearisation is Faltinsen's;
    - the thrust along epsilon + tau_ref above the body x-axis, turned by delta in yaw, at the
      thrust point (its r x F gives pitch, yaw and roll moments: the trim-dependent thrust
      vector);
    - hull cross-flow and fin side forces of :func:`uph.model.manoeuvring.sway_yaw_force`;
    - k_p D_q and k_c (D_q - D_q(0)) if a set asks for the injected disturbance;
    - with waves (``env[ENV_WAVES]``; :func:`derivative_into` then calls
      ``_planing_force_waves``, :func:`wave_at_keel`): the Savitsky forces at the draft
      and trim relative to the local surface (CG height above it (z_wl - zeta_c) cos alpha,
      trim tau - alpha, alpha = atan(slope)), turned from the surface's frame into the
      heading frame by alpha; the damping on the heave and pitch rates relative to the
      surface's; the speed and the sway/yaw cross-flow relative to the orbital velocity
      (u - u_o, v - v_o, r - dv_o/dx: a local current).

    Parameters
    ----------
    x : ndarray, shape (13,)
        Plant state (nu water-relative).
    t : float
        Stage time [s] (read only with waves, by ``_planing_force_waves``).
    thrust : float
        Applied thrust [N].
    disturbance : float
        The scenario's pitching-moment switch (0.0 or 1.0).
    env : ndarray, shape (N_ENV,)
        The environment input (:func:`calm_environment` for calm water).
    pc : PlantConstants
    hd : HullData
        The planing hull (``pc.hd``).
    trig : tuple of 8 floats, or None
        cos, sin of roll, pitch, rudder angle and yaw at ``x`` (:func:`derivative_into`), or
        None to compute them here.
    out : ndarray, shape (>= 13,)
        tau (6), the heave-pitch added mass (3) and cos/sin of roll and pitch (4).
    """
    u, v, w, q, r = x[6], x[7], x[8], x[10], x[11]
    theta = x[4]
    delta = x[DELTA]
    if trig is None:
        cf, sf = math.cos(x[3]), math.sin(x[3])
        ct, st = math.cos(theta), math.sin(theta)
        cd, sd = math.cos(delta), math.sin(delta)
    else:
        cf, sf, ct, st, cd, sd = trig[0], trig[1], trig[2], trig[3], trig[4], trig[5]
    tau = pc.tau_ref + theta
    z_wl = pc.z_ref - x[2]
    U = ct * u + st * w  # forward speed over the calm water, in the heading plane
    ue = U if U > pc.u_floor else pc.u_floor
    if tau >= TAU_MIN:  # sin, cos of tau_ref + theta by the addition theorem
        s_t = pc.trig_ref[0] * ct + pc.trig_ref[1] * st
        c_t = pc.trig_ref[1] * ct - pc.trig_ref[0] * st
        (drag, vert, mom, normal, l_p, b33, b53, a33, m33, m35,
         m55) = planing_hydro_sc(z_wl, tau, s_t, c_t, U, ue, hd)
    else:
        (drag, vert, mom, normal, l_p, b33, b53, a33, m33, m35,
         m55) = planing_hydro(z_wl, tau, U, ue, hd)
    # damping on earth-frame heave (up) and pitch rates
    up_rate = st * u - ct * sf * v - ct * cf * w
    pitch_rate = cf * q - sf * r
    f_up = vert - hd.weight - b33 * up_rate + ue * hd.lcg * a33 * pitch_rate
    mom += -b53 * up_rate - (ue * hd.lcg * hd.lcg * a33 + ue * m35) * pitch_rate
    # heading frame (x forward horizontal, z down) -> body
    fx = -drag
    fz = -f_up
    bx = ct * fx - st * fz
    bz1 = st * fx + ct * fz
    # thrust in the body frame at its point
    tx = thrust * pc.thrust_dir[0] * cd
    ty = -thrust * pc.thrust_dir[0] * sd
    tz = -thrust * pc.thrust_dir[1]
    ax, az = pc.thrust_arm
    # side forces of hull and fin (the fin at the thrust point)
    x_f, A_f, C_La, steers = pc.fin
    y_s, n_s = sway_yaw_force(U, v, r, delta, normal, tau, l_p - hd.lcg, x_f, hd.beta,
                              hd.rho, A_f, C_La, steers, pc.u_floor, hd.sin_b)
    d_q = 0.0
    if disturbance != 0.0 and (pc.pitch_coupling != 0.0 or pc.heading_coupling != 0.0):
        d_q = disturbance * pitching_moment_signal(u, pc)
    out[0] = bx + tx
    out[1] = sf * bz1 + ty + y_s
    out[2] = cf * bz1 + tz
    out[3] = -az * ty  # r x F, x-component: r_y F_z - r_z F_y with r_y = 0
    out[4] = mom + az * tx - ax * tz + pc.pitch_coupling * d_q
    out[5] = ax * ty + n_s + pc.heading_coupling * (d_q - disturbance * pc.D_q0)
    # heave up -> w down: A_ww = A_33, A_wq = -A_35, A_qw = -A_53, A_qq = A_55 (Sec. 9.4.1)
    out[6] = m33
    out[7] = -m35
    out[8] = m55
    # the roll and pitch trigonometry, for the kinematics
    out[9] = cf
    out[10] = sf
    out[11] = ct
    out[12] = st


@kernel(inline="always")  # into rk4_step: its four stage views then need no reference counts
def derivative_into(x: np.ndarray, t: float, thrust: float, rudder_cmd: float,
                    disturbance: float, env: np.ndarray, pc: PlantConstants,
                    hull: HullData | None, trig: tuple[float, ...] | None, work: np.ndarray,
                    out: np.ndarray) -> None:
    """Write x_dot into ``out`` (13,), using ``work`` (>= 18,) as scratch; no allocation.

    (MODEL_SAVITSKY uses work[0:13]: tau, the heave-pitch added mass, roll/pitch trig.)

    The composition of eqs (1)-(4), (13), (39), (43), (64)-(66) and the completions. With an
    environment (``env[ENV_ON]``, issue 12; docs/model.md Sec. 6): nu is the velocity
    relative to the water, so the kinematics add the current, eta_dot = J(eta) nu +
    [v_N, v_E, 0, 0, 0, 0] (Fossen 2021 ch. 10.3: exact for an irrotational constant
    current); the wind load is added to tau; the waves act through the hydrodynamics
    (MODEL_SAVITSKY: :func:`planing_force`; MODEL_PAPER: :func:`paper_wave_force`).

    Parameters
    ----------
    x : ndarray, shape (13,)
        State [eta, nu, delta].
    t : float
        Time [s] (the environment's samples are extrapolated to it).
    thrust : float
        Applied thrust [N].
    rudder_cmd : float
        Rudder command [rad] (after the dead time).
    disturbance : float
        1.0 where the scenario switches the pitching-moment disturbance on, else 0.0.
    env : ndarray, shape (N_ENV,), or None
        Environment input (ENV_* layout; :func:`calm_environment` for calm water). None
        compiles the calm specialisation (the loop's calm runs): numba prunes every
        ``env is not None`` branch, so calm water costs nothing.
    pc : PlantConstants
    hull : HullData or None
        The planing hull for MODEL_SAVITSKY (``pc.hd``), None for the paper model's
        completions (:func:`plant_hull` says which). The model is chosen by this argument's
        type, so numba compiles each model without the other's code: a runtime branch on
        ``pc.model`` here made the paper model 45 % slower (docs/architecture.md).
    trig : tuple of 8 floats, or None
        (cos, sin) of roll, pitch, rudder angle and yaw at ``x``, as the RK4 stages have
        them (:func:`uph.model.kinematics.sincos_near`), for MODEL_SAVITSKY; None computes
        them (the paper model always does).
    work : ndarray, shape (>= 18,)
        Scratch.
    out : ndarray, shape (13,)
        x_dot.
    """
    eta = x[ETA]
    nu = x[NU]
    tau = work[0:6]
    force = work[6:12]
    m33 = m35 = m55 = 0.0
    cf = sf = st = 0.0
    ct = 1.0
    env_on = False
    waves = False
    if env is not None:  # None: the calm specialisation, compiled without any of this
        env_on = env[ENV_ON] != 0.0
        waves = env_on and env[ENV_WAVES] != 0.0
    if hull is not None:  # MODEL_SAVITSKY
        if waves:  # out of line: the calm path stays compact
            _planing_force_waves(x, t, thrust, disturbance, env, pc, hull, work)
        else:  # tau, added mass, trig
            planing_force(x, t, thrust, disturbance, env, pc, hull, trig, work)
        m33 = pc.m + work[6]
        m35 = work[7]
        m55 = pc.I_O[1][1] + work[8]
        cf, sf, ct, st = work[9], work[10], work[11], work[12]
    else:
        generalized_force(x, thrust, disturbance, pc, tau)
    coriolis_force(pc.m, pc.r_g, pc.I_O, nu, force)
    for i in range(6):
        tau[i] -= force[i]
    damping_force(nu, pc.D, force)
    for i in range(6):
        tau[i] -= force[i]
    restoring_force(eta, pc.G, force)
    for i in range(6):
        tau[i] -= force[i]
    if env is not None:
        if env_on:
            tau[0] += env[ENV_WIND]
            tau[1] += env[ENV_WIND + 1]
            tau[3] += env[ENV_WIND + 2]
            tau[5] += env[ENV_WIND + 3]
            if hull is None and waves:
                paper_wave_force(x, t, env, pc, tau)
    for i in range(6):
        acc = 0.0
        for j in range(6):
            acc += pc.M_inv[i][j] * tau[j]
        out[6 + i] = acc
    if hull is not None:  # heave-pitch: the 2x2 block at the instantaneous state
        det = m33 * m55 - m35 * m35
        out[8] = (m55 * tau[2] - m35 * tau[4]) / det
        out[10] = (m33 * tau[4] - m35 * tau[2]) / det
        if trig is None:
            cp, sp = math.cos(eta[5]), math.sin(eta[5])
        else:
            cp, sp = trig[6], trig[7]
        eta_dot_trig(cf, sf, ct, st, cp, sp, nu, out)
    else:
        eta_dot(eta, nu, out)
    if env is not None:
        if env_on:
            out[0] += env[ENV_CURRENT]
            out[1] += env[ENV_CURRENT + 1]
    out[DELTA] = rudder_rate(x[DELTA], rudder_cmd, pc.t_d, pc.rate_max, pc.delta_max)


@kernel
def paper_wave_force(x: np.ndarray, t: float, env: np.ndarray, pc: PlantConstants,
                     tau: np.ndarray) -> None:
    """Add to ``tau`` what the waves change in the paper model's completions (MODEL_PAPER).

    The constant springs and dampers act on the motion relative to the local surface
    (:func:`wave_at_keel`): heave on z + zeta_c and w + zeta_c_dot (z and w down, zeta up),
    pitch on theta - alpha and q - alpha_dot, sway on v - v_o, yaw on r - dv_o/dx, and the
    eq (64) resistance on u - u_o. Nothing else of the paper model sees the waves.

    Parameters
    ----------
    x : ndarray, shape (13,)
        State.
    t : float
        Stage time [s].
    env : ndarray, shape (N_ENV,)
        Environment input with waves.
    pc : PlantConstants
    tau : ndarray, shape (>= 6,)
        Generalized force, updated in place.
    """
    zc, slope, zc_dot, slope_dot, u_o, v_o, v_ox = wave_at_keel(
        t, env, pc.keel_points[0], pc.keel_points[1], math.cos(x[5]), math.sin(x[5]))
    alpha = math.atan(slope)
    u = x[6]
    tau[0] += (surge_resistance(u, pc.R_1, pc.R_0, pc.u_blend)
               - surge_resistance(u - u_o, pc.R_1, pc.R_0, pc.u_blend))
    tau[1] += pc.D[1] * v_o
    tau[2] -= pc.G[2] * zc + pc.D[2] * zc_dot
    tau[4] += pc.G[4] * alpha + pc.D[4] * slope_dot / (1.0 + slope * slope)
    tau[5] += pc.D[5] * v_ox


def derivative(t: float, x: np.ndarray, inputs: tuple[float, float], disturbance: bool,
               p: Params, env: np.ndarray | None = None) -> np.ndarray:
    """The plant's state derivative x_dot = f(t, x, inputs) (convenience, allocates).

    Parameters
    ----------
    t : float
        Time [s] (read only where ``env`` has waves).
    x : array_like, shape (13,)
        State [eta, nu, delta].
    inputs : (float, float)
        (thrust [N], rudder command [rad]); thrust is limited to the propeller's range.
    disturbance : bool
        Whether the pitching-moment disturbance of Sec. 4.3 acts.
    p : Params
        The parameter set.
    env : ndarray, shape (N_ENV,), optional
        Environment input (ENV_* layout); calm water if omitted.

    Returns
    -------
    ndarray, shape (13,)
    """
    pc = plant_constants(p)
    thrust = min(max(float(inputs[0]), pc.thrust_min), pc.thrust_max)
    out = np.zeros(N_STATE)
    e = calm_environment() if env is None else np.ascontiguousarray(env, dtype=float)
    derivative_into(np.asarray(x, dtype=float), float(t), thrust, float(inputs[1]),
                    float(disturbance), e, pc, plant_hull(pc), None, np.zeros(18), out)
    return out


def planing_regime(pc: PlantConstants, states: np.ndarray,
                   surface: tuple[np.ndarray, np.ndarray] | None = None
                   ) -> dict[str, float | str]:
    """Whether a MODEL_SAVITSKY run stayed in the planing model's domain (run attributes).

    Parameters
    ----------
    pc : PlantConstants
        The plant's constants.
    states : ndarray, shape (n, 13)
        Logged plant states.
    surface : (ndarray, ndarray), optional
        In waves: the logged elevation at the CG [m] and surface slope [1]; the draft and
        trim are then those relative to the local surface, as the forces see them.

    Returns
    -------
    dict
        ``planing_regime``: ``"ok"``, ``"left"`` (some sample had the hull out of the water
        or a trim outside 0.1-20 deg, where the force model is not evaluated as written) or
        ``"n/a"`` (the paper model); and the fractions of samples ``airborne``,
        ``keel_beyond_hull`` (bow immersed: the prismatic hull is extrapolated forward),
        ``trim_outside_domain`` and
        ``trim_outside_savitsky`` (outside Savitsky's 2-15 deg; informative, the light boat
        runs below 2 deg above about 12 kn).
    """
    if pc.model != MODEL_SAVITSKY:
        return {"planing_regime": "n/a"}
    hd = pc.hd
    x = np.asarray(states, dtype=float).reshape(-1, N_STATE)
    tau = pc.tau_ref + x[:, 4]
    z_wl = pc.z_ref - x[:, 2]
    if surface is not None:
        zeta, slope = (np.asarray(a, dtype=float).reshape(-1) for a in surface)
        tau = tau - np.arctan(slope)
        z_wl = (z_wl - zeta) / np.sqrt(1.0 + slope * slope)
    t = np.maximum(tau, TAU_MIN)
    L_K = hd.lcg + (hd.vcg * np.cos(t) - z_wl) / np.sin(t)
    airborne = L_K <= 0.0
    beyond = L_K > hd.L
    domain = (tau < TAU_MIN) | (tau > 20.0 * DEG)
    sav = (tau < TAU_VALID[0]) | (tau > TAU_VALID[1])
    left = bool(np.any(airborne | domain))
    return {
        "planing_regime": "left" if left else "ok",
        "airborne": float(np.mean(airborne)),
        "keel_beyond_hull": float(np.mean(beyond)),
        "trim_outside_domain": float(np.mean(domain)),
        "trim_outside_savitsky": float(np.mean(sav)),
    }
