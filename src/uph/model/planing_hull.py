"""Heave and pitch of a prismatic planing hull from Savitsky (1964) and Faltinsen (2005).

Two degrees of freedom about the CG at forward speed U, in openplaning's convention:
heave eta_3 positive up [m], pitch eta_5 positive bow up [rad], forces positive up,
moments positive bow up, the running attitude given by the CG height above the calm
waterline ``z_wl`` [m] and the trim ``tau`` [rad] (keel to the calm water)::

    M(eta) eta_ddot + B(eta, U) eta_dot = F_hull(z_wl, tau, U) + F_thrust(T, tau) + F_gravity

- F_hull: Savitsky (1964) dynamic lift, eqs (15)-(16), its centre of pressure, eq (17), and
  ITTC-57 friction on the wetted bottom at Savitsky's mean bottom velocity, evaluated at the
  *instantaneous* wetted keel and chine lengths (Faltinsen 2005, eqs (9.50), (9.51), (9.10));
- M and B: Faltinsen (2005) Sec. 9.4.1 (added mass from the wedge constant K, eq (9.63), over
  the dry-chine and wet-chine lengths; damping from dC_L/dtau and the transom's 2-D added mass);
- the thrust magnitude T is an input (a simulator must not re-balance it at every call).

All functions here are written from those sources; openplaning 0.4.9 (elcf/python-openplaning,
``PlaningBoat.get_forces``, ``get_eom_matrices``, ``check_porpoising``) implements the same
equations and serves as the tests' oracle. SI inside; Savitsky's empirical fits take trim and
deadrise in degrees, converted via :data:`uph.units.DEG` right at the fit.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import NamedTuple

import numpy as np

from uph.errors import ParameterError
from uph.jit import kernel
from uph.params.sets import Params
from uph.units import DEG, KNOT, PER_RAD_DEG

NU_WATER = 1.19e-6
"""Kinematic viscosity of sea water at about 15 deg C [m^2/s] (ITTC 2011 fresh/sea-water
tables give 1.1883e-6; openplaning's default 1.19e-6)."""

# Faltinsen (2005) Table 8.3: z_max / (V t) of a wedge entering water, against deadrise [deg]
# (the pile-up of the water: the wetted half-beam is (1 + z_max) times the calm-water one).
_ZMAX_BETA_DEG = (4.0, 7.5, 10.0, 15.0, 20.0, 25.0, 30.0, 40.0)
_ZMAX = (0.5695, 0.5623, 0.5556, 0.5361, 0.5087, 0.4709, 0.4243, 0.2866)

TAU_MIN = 0.1 * DEG
"""Smallest trim the force model evaluates [rad]; below it the hull is out of the formulas'
domain (the run is flagged, the force is taken at TAU_MIN)."""

TAU_VALID = (2.0 * DEG, 15.0 * DEG)
"""Savitsky's (1964) stated range of the lift equation in trim [rad]."""

INV_LN10 = 1.0 / math.log(10.0)
"""1 / ln 10: log10(x) as ln(x) / ln 10 (glibc's log is about twice as fast as its log10)."""

REF_SPEED = 10.0 * KNOT
"""Speed of the plant's reference attitude [m/s]: the paper's lowest commanded speed."""

LAMBDA_VALID = 4.0
"""Savitsky's (1964) upper limit of the mean wetted length-beam ratio."""


class HullData(NamedTuple):
    """The numbers the planing-hull kernels need (SI, radians), flattened from a parameter set.

    Lengths ``lcg`` and ``l_T`` are forward of the transom, ``vcg`` and ``v_T`` above the keel.
    """

    m: float
    weight: float
    I_y: float
    b: float
    beta: float
    lcg: float
    vcg: float
    epsilon: float
    l_T: float
    v_T: float
    L: float
    rho: float
    nu: float
    g: float
    z_max: float
    K: float
    tan_b: float = 0.0
    cos_b: float = 1.0
    beta_deg: float = 0.0
    xs_tau: float = 0.0
    buoy: float = 0.0
    a33_wet: float = 0.0
    sin_b: float = 0.0
    inv_2b: float = 0.0
    """Derived (filled by :func:`hull_data`): tan(beta), cos(beta), beta [deg],
    x_s tau = b tan(beta) / (2 (1 + z_max)), 0.0055 rho g b^3 / 2, rho K (b tan(beta)/2)^2,
    sin(beta) and 1 / (2 b)."""


def zmax_ratio(beta: float) -> float:
    """z_max/(V t) for deadrise ``beta`` [rad]: Faltinsen (2005) Table 8.3, linear interpolation.

    Outside the table's 4-40 deg the end values are used.

    Parameters
    ----------
    beta : float
        Deadrise [rad].
    """
    return float(np.interp(beta / DEG, _ZMAX_BETA_DEG, _ZMAX))


def wedge_constant(beta: float) -> float:
    """K of the 2-D heave added mass a_33 = rho K d^2 of a wedge, Faltinsen (2005) eq (9.63).

    K = (pi / sin(beta) * Gamma(1.5 - beta/pi) / (Gamma(1 - beta/pi)^2 Gamma(0.5 + beta/pi))
    - 1) / tan(beta), deadrise ``beta`` [rad] in (0, pi/2).

    Parameters
    ----------
    beta : float
        Deadrise [rad].
    """
    r = beta / math.pi
    ratio = math.gamma(1.5 - r) / (math.gamma(1.0 - r) ** 2 * math.gamma(0.5 + r))
    return (math.pi / math.sin(beta) * ratio - 1.0) / math.tan(beta)


def hull_data(weight: float, b: float, beta: float, lcg: float, vcg: float, *, m: float,
              I_y: float, epsilon: float = 0.0, l_T: float = 0.0, v_T: float | None = None,
              L: float = math.inf, rho: float = 1026.0, g: float = 9.81,
              nu: float = NU_WATER) -> HullData:
    """Build :class:`HullData` from plain numbers (a boat that is not a uph parameter set).

    ``v_T`` defaults to ``vcg`` (thrust through the CG height).

    Parameters
    ----------
    weight : float
        Weight [N].
    b : float
        Beam [m].
    beta : float
        Deadrise [rad].
    lcg : float
        LCG forward of the transom [m].
    vcg : float
        VCG above the keel [m].
    m : float
        Mass [kg].
    I_y : float
        Pitch inertia [kg m^2].
    epsilon : float
        Thrust inclination to the keel [rad].
    l_T : float
        Thrust point forward of the transom [m].
    v_T : float | None
        Thrust point above the keel [m].
    L : float
        Hull length [m].
    rho : float
        Water density [kg/m^3].
    g : float
        Gravity [m/s^2].
    nu : float
        Body velocities (6,).
    """
    z_max, K, tan_b = zmax_ratio(beta), wedge_constant(beta), math.tan(beta)
    return HullData(m=m, weight=weight, I_y=I_y, b=b, beta=beta, lcg=lcg, vcg=vcg,
                    epsilon=epsilon, l_T=l_T, v_T=vcg if v_T is None else v_T, L=L, rho=rho,
                    nu=nu, g=g, z_max=z_max, K=K, tan_b=tan_b, cos_b=math.cos(beta),
                    beta_deg=beta / DEG, xs_tau=0.5 * b * tan_b / (1.0 + z_max),
                    buoy=0.0055 * 0.5 * rho * g * b**3, a33_wet=rho * K * (0.5 * b * tan_b) ** 2,
                    sin_b=math.sin(beta), inv_2b=0.5 / b)


def hull_data_from(p: Params) -> HullData:
    """:class:`HullData` of a parameter set (``hull.*``, ``planing.*``, ``thrust.l_T/v_T``).

    Parameters
    ----------
    p : Params
        The parameter set.
    """
    h, pl = p.hull, p.planing
    return hull_data(h.m * pl.g, pl.b, pl.beta, pl.lcg, pl.vcg, m=h.m, I_y=h.I_y,
                     epsilon=pl.epsilon, l_T=p.thrust.l_T, v_T=p.thrust.v_T, L=h.L, rho=pl.rho,
                     g=pl.g)


@kernel
def wetted_lengths(z_wl: float, tau: float, h: HullData) -> tuple[float, float, float, float]:
    """Wetted keel and chine lengths from the CG height and the trim.

    L_K = lcg + vcg / tan(tau) - z_wl / sin(tau)      Faltinsen (2005) eq (9.50)
    x_s = b tan(beta) / (2 (1 + z_max) tau)            eq (9.10), spray-root pile-up
    L_C = L_K - x_s                                    eq (9.51)
    lambda = (L_K + L_C) / (2 b)                       mean wetted length-beam ratio

    Parameters
    ----------
    z_wl : float
        CG height above the calm waterline [m].
    tau : float
        Trim [rad], > 0.
    h : HullData

    Returns
    -------
    (L_K, L_C, x_s, lambda) : floats
        L_K and L_C clipped at 0 (chines dry: L_C = 0); x_s is not clipped.
    """
    sin_t = math.sin(tau)
    L_K = h.lcg + (h.vcg * math.cos(tau) - z_wl) / sin_t
    if L_K < 0.0:
        L_K = 0.0
    x_s = h.xs_tau / tau
    L_C = L_K - x_s
    if L_C < 0.0:
        L_C = 0.0
    return L_K, L_C, x_s, (L_K + L_C) / (2.0 * h.b)


@kernel(inline="always")
def planing_hydro(z_wl: float, tau: float, U: float, U_d: float,
                  h: HullData) -> tuple[float, float, float, float, float, float, float, float,
                                        float, float, float]:
    """The one implementation of the hull's hydrodynamics at one state (hot loop).

    Returns (drag, vertical, moment) of :func:`hull_forces` at speed U, the lift's normal
    force [N], its centre of pressure l_p [m forward of the transom], (B_33, B_53, a_33)
    of :func:`damping_parts` at speed ``U_d`` and (A_33, A_35, A_55) of :func:`added_mass`.
    Transcendental functions are shared: tau^1.1 serves lift, mean bottom velocity and
    lift slope (tau^0.1 = tau^1.1 / tau), and C_L0(inf)^-0.4 serves the slope and, times
    C_L0(inf), the lift's C_L0(inf)^0.6.
    A wetted keel longer than the hull (bow immersed) is evaluated on the prismatic hull
    extended forward (its growing lift stands in for the forebody's buoyancy; holding L_K
    at the hull length removes the restoring force and the hull sinks); runs that get
    there are reported by
    :func:`uph.model.plant.planing_regime`.

    Parameters
    ----------
    z_wl : float
        CG height above the water [m].
    tau : float
        Trim [rad].
    U : float
        Forward speed [m/s].
    U_d : float
        Speed of the damping terms [m/s].
    h : HullData
        Hull data (:func:`hull_data_from`).
    """
    if tau < TAU_MIN:
        tau = TAU_MIN
    return planing_hydro_sc(z_wl, tau, math.sin(tau), math.cos(tau), U, U_d, h)


@kernel(inline="always")
def planing_hydro_sc(z_wl: float, tau: float, sin_t: float, cos_t: float, U: float,
                     U_d: float, h: HullData) -> tuple[float, float, float, float, float, float,
                                                       float, float, float, float, float]:
    """:func:`planing_hydro` with sin(tau), cos(tau) given (the plant has them from the
    pitch angle); ``tau`` >= TAU_MIN.

    Parameters
    ----------
    z_wl : float
        CG height above the water [m].
    tau : float
        Trim [rad].
    sin_t : float
        sin(tau).
    cos_t : float
        cos(tau).
    U : float
        Forward speed [m/s].
    U_d : float
        Speed of the damping terms [m/s].
    h : HullData
        Hull data (:func:`hull_data_from`).
    """
    # Reciprocals of what is known early (trim, speed) are taken off the dependent chain of
    # the lift's powers, which sets the time of a step (docs/model.md Sec. 9, "Speed").
    inv_tau = 1.0 / tau
    inv_c = 1.0 / cos_t
    L_K = h.lcg + (h.vcg * cos_t - z_wl) / sin_t
    if L_K <= 0.0:
        return 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0
    x_s = h.xs_tau * inv_tau
    L_C = L_K - x_s
    if L_C < 0.0:
        L_C = 0.0
    lam = (L_K + L_C) * h.inv_2b
    if U < 0.0:
        U = 0.0
    b2 = h.b * h.b
    tau_deg = tau * PER_RAD_DEG
    t11 = math.exp(1.1 * math.log(tau_deg))
    sq = math.sqrt(lam)
    c0 = 0.012 * sq * t11  # C_L0 at infinite Froude number
    c0_m04 = math.exp(-0.4 * math.log(c0))  # C_L0(inf)^-0.4; its ^0.6 is c0 times it
    c0_06 = c0 * c0_m04
    # C_L0 q b^2 with the 1/C_v^2 term written as buoyancy (finite at rest)
    q = 0.5 * h.rho * U * U
    if q > 0.0:
        qb2 = q * b2
        cl0 = c0 + t11 * lam * lam * sq * (h.buoy / qb2)
        lift = (cl0 - 0.0065 * h.beta_deg * math.exp(0.6 * math.log(cl0))) * qb2
    else:  # at rest C_L0 -> inf and the deadrise term vanishes relative to it
        lift = t11 * lam * lam * sq * h.buoy
    if lift < 0.0:
        lift = 0.0
    cv2 = U * U / (h.g * h.b)
    lam2 = lam * lam
    l_p = lam * h.b * (0.75 - lam2 / (5.21 * cv2 + 2.39 * lam2))
    normal = lift * inv_c
    drag = normal * sin_t
    vert = lift
    moment = -normal * (h.lcg - l_p)
    if U > 0.0:  # friction on the wetted bottom
        x_dry = x_s if x_s < L_K else L_K
        s1 = x_dry * x_dry * h.b / (2.0 * x_s * h.cos_b)
        s2 = h.b * L_C / h.cos_b
        # Savitsky's mean bottom velocity: uph.model.planing.mean_velocity_ratio written out
        # to reuse tau^1.1 (a test checks the two agree)
        # (the root's argument turns negative only far outside the formulas' range, at large
        # trims on a short wetted length, e.g. a boat thrown up by a wave: 0 there)
        vm2 = 1.0 - (c0 - 0.0065 * h.beta_deg * c0_06) * (inv_c / lam)
        v_m = U * math.sqrt(max(vm2, 0.0))
        rn = v_m * lam * h.b / h.nu
        if rn < 1.0e4:
            rn = 1.0e4
        c_f = 0.075 / (math.log(rn) * INV_LN10 - 2.0) ** 2
        r_f = 0.5 * h.rho * c_f * (s1 + s2) * v_m * v_m
        l_f = (h.b / 4.0 * h.tan_b * s2 + h.b / 6.0 * h.tan_b * s1) / (s1 + s2)
        drag += r_f * cos_t
        vert -= r_f * sin_t
        moment += r_f * (l_f - h.vcg)
    # damping parts (Faltinsen 2005 Sec. 9.4.1), see damping()
    if L_C > 0.0:
        a33 = h.a33_wet
    else:
        d = (1.0 + h.z_max) * tau * L_K
        a33 = h.rho * d * d * h.K
    dcl0 = 1.1 * c0 * inv_tau
    b33 = 0.5 * h.rho * U_d * b2 * dcl0 * (1.0 - 0.0039 * h.beta_deg * c0_m04)
    m33, m35, m55 = added_mass_of_lengths(L_K, L_C, x_s, tau, h)
    return (drag, vert, moment, normal, l_p, b33, b33 * (0.75 * lam * h.b - h.lcg), a33,
            m33, m35, m55)


@kernel
def hull_forces_full(z_wl: float, tau: float, U: float,
                     h: HullData) -> tuple[float, float, float, float, float]:
    """:func:`hull_forces` plus the lift's normal force [N] and its centre of pressure l_p
    [m forward of the transom].

    Parameters
    ----------
    z_wl : float
        CG height above the water [m].
    tau : float
        Trim [rad].
    U : float
        Forward speed [m/s].
    h : HullData
        Hull data (:func:`hull_data_from`).
    """
    r = planing_hydro(z_wl, tau, U, U, h)
    return r[0], r[1], r[2], r[3], r[4]


@kernel
def hull_forces(z_wl: float, tau: float, U: float, h: HullData) -> tuple[float, float, float]:
    """Savitsky lift and friction on the bottom: (drag [N, aft], vertical [N, up], moment about
    the CG [N m, bow up]), earth-fixed horizontal/vertical axes.

    Lift (Savitsky 1964, eqs (15), (16)), trim and deadrise in degrees::

        C_L0 = tau^1.1 (0.012 lambda^0.5 + 0.0055 lambda^2.5 / C_v^2),  C_v = U / sqrt(g b)
        C_Lb = C_L0 - 0.0065 beta C_L0^0.6,      lift = C_Lb rho/2 U^2 b^2

    acting normal to the keel (N = lift / cos(tau)) at the centre of pressure
    l_p = lambda b (0.75 - 1 / (5.21 C_v^2 / lambda^2 + 2.39)) forward of the transom
    (Savitsky 1964, eq (17)). Friction D_f = C_f rho/2 V_m^2 S along the keel (Savitsky 1964
    with the ITTC-57 line C_f = 0.075 / (log10 Rn - 2)^2, Rn = V_m lambda b / nu, V_m of
    :func:`uph.model.planing.mean_velocity_ratio`), S the wetted bottom (dry-chine triangle plus
    wet-chine rectangle, over cos(beta)), acting at the height l_f above the keel of the
    bottom's centroid. The 1/C_v^2 (buoyancy) term is written as 0.0055 lambda^2.5 rho g b^3/2
    so the force stays finite at rest; a hull out of the water (L_K = 0) gets none.

    Parameters
    ----------
    z_wl : float
        CG height above the water [m].
    tau : float
        Trim [rad].
    U : float
        Forward speed [m/s].
    h : HullData
        Hull data (:func:`hull_data_from`).
    """
    drag, vert, moment, _, _ = hull_forces_full(z_wl, tau, U, h)
    return drag, vert, moment


@kernel
def thrust_forces(thrust: float, tau: float, h: HullData) -> tuple[float, float, float]:
    """Thrust T along epsilon + tau from the horizontal, at (l_T, v_T): (forward [N], up [N],
    moment about the CG [N m, bow up]).

    M_T = T cos(eps) (vcg - v_T) - T sin(eps) (lcg - l_T), Savitsky (1964) eq (19)'s thrust
    term with the lever arms written from the thrust point.

    Parameters
    ----------
    thrust : float
        Thrust [N].
    tau : float
        Trim [rad].
    h : HullData
        Hull data (:func:`hull_data_from`).
    """
    a = h.epsilon + tau
    moment = thrust * (math.cos(h.epsilon) * (h.vcg - h.v_T)
                       - math.sin(h.epsilon) * (h.lcg - h.l_T))
    return thrust * math.cos(a), thrust * math.sin(a), moment


@kernel
def heave_pitch_load(z_wl: float, tau: float, U: float, thrust: float,
                     h: HullData) -> tuple[float, float, float]:
    """Net (forward force [N], up force [N], bow-up moment [N m]) of hull, thrust and gravity.

    Parameters
    ----------
    z_wl : float
        CG height above the water [m].
    tau : float
        Trim [rad].
    U : float
        Forward speed [m/s].
    thrust : float
        Thrust [N].
    h : HullData
        Hull data (:func:`hull_data_from`).
    """
    drag, vert, mom = hull_forces(z_wl, tau, U, h)
    tx, tz, tm = thrust_forces(thrust, tau, h)
    return tx - drag, vert + tz - h.weight, mom + tm


@kernel
def added_mass(z_wl: float, tau: float, h: HullData) -> tuple[float, float, float, float]:
    """Hydrodynamic added mass (A_33 [kg], A_35 [kg m], A_53 [kg m], A_55 [kg m^2]) about the CG.

    Faltinsen (2005) Sec. 9.4.1, strip sum of the 2-D wedge added mass rho K d(x)^2 with K of
    eq (9.63): over the dry-chine length x_s the wetted depth grows as d = (1 + z_max) tau xi
    from the keel-waterline intersection; over the wet-chine length L_C it is
    d = (b / 2) tan(beta). x_G = L_K - lcg is the CG's distance aft of the intersection;
    the lever of a strip is x_G - xi (positive forward of the CG), so A_35 = sum a x,
    A_55 = sum a x^2.

    Parameters
    ----------
    z_wl : float
        CG height above the water [m].
    tau : float
        Trim [rad].
    h : HullData
        Hull data (:func:`hull_data_from`).
    """
    if tau < TAU_MIN:
        tau = TAU_MIN
    L_K, L_C, x_s, _ = wetted_lengths(z_wl, tau, h)
    a33, a35, a55 = added_mass_of_lengths(L_K, L_C, x_s, tau, h)
    return a33, a35, a35, a55


@kernel(inline="always")
def added_mass_of_lengths(L_K: float, L_C: float, x_s: float, tau: float,
                          h: HullData) -> tuple[float, float, float]:
    """(A_33, A_35 = A_53, A_55) of :func:`added_mass` from the wetted lengths.

    The strip sum stops at the bow: a keel longer than ``h.L`` (bow immersed) has its
    forward excess dropped, so the added inertia stays that of the hull.

    Parameters
    ----------
    L_K : float
        Wetted keel length [m].
    L_C : float
        Wetted chine length [m].
    x_s : float
        Length of the dry-chine region [m].
    tau : float
        Trim [rad].
    h : HullData
        Hull data (:func:`hull_data_from`).
    """
    if L_K <= 0.0:
        return 0.0, 0.0, 0.0
    if L_K > h.L:
        L_C = max(L_C - (L_K - h.L), 0.0)
        L_K = h.L
    x_g = L_K - h.lcg
    x_dry = x_s if x_s < L_K else L_K
    kappa = (1.0 + h.z_max) * tau
    a1 = h.rho * kappa * kappa * h.K * x_dry**3 / 3.0
    a1_35 = a1 * (x_g - 0.75 * x_dry)
    a1_55 = a1 * (x_g * x_g - 1.5 * x_g * x_dry + 0.6 * x_dry * x_dry)
    a2_33 = 0.0
    a2_35 = 0.0
    a2_55 = 0.0
    if L_C > 0.0:
        a = h.a33_wet
        d2 = L_K * L_K - x_s * x_s
        d3 = L_K**3 - x_s**3
        a2_33 = a * L_C
        a2_35 = a * (x_g * L_C - 0.5 * d2)
        a2_55 = a * (d3 / 3.0 - x_g * d2 + x_g * x_g * L_C)
    return a1 + a2_33, a1_35 + a2_35, a1_55 + a2_55


@kernel
def damping(z_wl: float, tau: float, U: float, h: HullData) -> tuple[float, float, float, float]:
    """Heave-pitch damping (B_33 [kg/s], B_35 [kg m/s], B_53 [kg m/s], B_55 [kg m^2/s]).

    Faltinsen (2005) Sec. 9.4.1, as the research brief writes them::

        B_33 = rho/2 U b^2 dC_Lb/dtau         (Savitsky's infinite-Froude lift slope)
        B_35 = -U (A_33 + lcg a_33)           (infinite frequency; a_33 at the transom)
        B_53 = B_33 (0.75 lambda b - lcg)
        B_55 = U lcg^2 a_33

    with C_L0 = 0.012 lambda^0.5 tau^1.1 (tau in degrees; its derivative per radian),
    dC_Lb/dtau = dC_L0/dtau (1 - 0.0039 beta C_L0^-0.4) and the transom's 2-D added mass
    a_33 = rho K d^2, d = (b/2) tan(beta) with wet chines, else (1 + z_max) tau L_K.

    Parameters
    ----------
    z_wl : float
        CG height above the water [m].
    tau : float
        Trim [rad].
    U : float
        Forward speed [m/s].
    h : HullData
        Hull data (:func:`hull_data_from`).
    """
    b33, b53, a33 = damping_parts(z_wl, tau, U, h)
    a33_total = added_mass(z_wl, tau, h)[0]
    return b33, -U * (a33_total + h.lcg * a33), b53, U * h.lcg * h.lcg * a33


@kernel
def damping_parts(z_wl: float, tau: float, U: float, h: HullData) -> tuple[float, float, float]:
    """(B_33, B_53, a_33 of the transom strip) of :func:`damping`, without the added mass.

    Parameters
    ----------
    z_wl : float
        CG height above the water [m].
    tau : float
        Trim [rad].
    U : float
        Forward speed [m/s].
    h : HullData
        Hull data (:func:`hull_data_from`).
    """
    r = planing_hydro(z_wl, tau, U, U, h)
    return r[5], r[6], r[7]


# --- steady state -------------------------------------------------------------------------


@kernel
def _balanced(L_K: float, tau: float, U: float, h: HullData) -> tuple[float, float, float, float]:
    """At keel length L_K and trim tau with thrust balancing the drag: (z_wl, T, up, moment)."""
    z_wl = (h.lcg - L_K) * math.sin(tau) + h.vcg * math.cos(tau)
    drag, vert, mom = hull_forces(z_wl, tau, U, h)
    thrust = drag / math.cos(h.epsilon + tau)
    tx, tz, tm = thrust_forces(thrust, tau, h)
    return z_wl, thrust, vert + tz - h.weight, mom + tm


@kernel
def _heave_balance(tau: float, U: float, h: HullData, L_max: float) -> tuple[float, float, float]:
    """Bisect the keel length that carries the weight at trim tau: (z_wl, T, moment).

    Returns a nan moment where no wetted length up to ``L_max`` carries the weight.
    """
    lo = 0.0
    hi = L_max
    if _balanced(hi, tau, U, h)[2] < 0.0:
        return math.nan, math.nan, math.nan
    for _ in range(80):
        mid = 0.5 * (lo + hi)
        if _balanced(mid, tau, U, h)[2] < 0.0:
            lo = mid
        else:
            hi = mid
    z_wl, thrust, _, mom = _balanced(0.5 * (lo + hi), tau, U, h)
    return z_wl, thrust, mom


@kernel
def solve_equilibrium(U: float, h: HullData, L_max: float) -> tuple[float, float, float]:
    """Steady (tau [rad], z_wl [m], T [N]) at speed U with thrust balancing the drag.

    The heave balance is solved for the keel length at each trim; the trim is the first
    bow-up to bow-down change of sign of the pitch moment from 0.1 deg up to 30 deg (the
    statically stable root), refined by bisection. nan where there is none.

    Parameters
    ----------
    U : float
        Forward speed [m/s].
    h : HullData
        Hull data (:func:`hull_data_from`).
    L_max : float
        Longest wetted keel allowed [m].
    """
    step = 0.05 * DEG
    t_prev = TAU_MIN
    m_prev = _heave_balance(t_prev, U, h, L_max)[2]
    n = int((30.0 * DEG - TAU_MIN) / step)
    for i in range(1, n + 1):
        t = TAU_MIN + i * step
        m = _heave_balance(t, U, h, L_max)[2]
        if m_prev > 0.0 and m <= 0.0:
            lo = t_prev
            hi = t
            for _ in range(60):
                mid = 0.5 * (lo + hi)
                if _heave_balance(mid, U, h, L_max)[2] > 0.0:
                    lo = mid
                else:
                    hi = mid
            tau = 0.5 * (lo + hi)
            z_wl, thrust, _ = _heave_balance(tau, U, h, L_max)
            return tau, z_wl, thrust
        t_prev = t
        m_prev = m
    return math.nan, math.nan, math.nan


@dataclass(frozen=True)
class Equilibrium:
    """Steady running state of the planing hull at one speed (SI, radians).

    Attributes
    ----------
    speed : float
        Forward speed U [m/s].
    trim : float
        Trim tau [rad].
    cg_height : float
        CG height above the calm waterline [m] (openplaning's ``z_wl``).
    wetted_keel, wetted_chine : float
        L_K, L_C [m].
    lam : float
        Mean wetted length-beam ratio.
    resistance : float
        Horizontal drag of the hull (lift and friction) [N].
    thrust : float
        Thrust magnitude that balances it [N].
    in_range : bool
        Whether trim, lambda and C_v lie inside Savitsky's stated ranges.
    """

    speed: float
    trim: float
    cg_height: float
    wetted_keel: float
    wetted_chine: float
    lam: float
    resistance: float
    thrust: float
    in_range: bool


def equilibrium_of(h: HullData, u: float, *, keys: str = "the hull") -> Equilibrium:
    """:func:`equilibrium` for plain :class:`HullData`; ``keys`` names them in errors.

    Parameters
    ----------
    h : HullData
        Hull data (:func:`hull_data_from`).
    u : float
        Surge speed [m/s].
    keys : str
        Keys named in an error.
    """
    u = float(u)
    kn = u / KNOT
    if not (0.0 < h.lcg < h.L):
        raise ParameterError(f"{keys}: LCG {h.lcg:g} m is outside the hull (0, {h.L:g}) m")
    if not u > 0.0:
        raise ParameterError(f"{keys}: speed must be > 0 m/s, got {u:g}")
    L_max = 50.0 * h.b if math.isinf(h.L) else 3.0 * h.L
    # solved on the unbounded prismatic hull, then checked against hull.L
    tau, z_wl, thrust = solve_equilibrium(u, h._replace(L=math.inf), L_max)
    if not math.isfinite(tau):
        raise ParameterError(f"{keys}: no planing equilibrium at {u:.4g} m/s ({kn:.3g} kn) "
                             "for trims 0.1-30 deg")
    L_K, L_C, _, lam = wetted_lengths(z_wl, tau, h)
    if L_K > h.L:
        raise ParameterError(f"{keys}: wetted keel {L_K:.3g} m at {u:.4g} m/s ({kn:.3g} kn) is "
                             f"longer than hull.L = {h.L:g} m")
    drag = hull_forces(z_wl, tau, u, h)[0]  # L_K <= hull.L here: no clipping
    cv = u / math.sqrt(h.g * h.b)
    ok = TAU_VALID[0] <= tau <= TAU_VALID[1] and lam <= LAMBDA_VALID and 0.6 <= cv <= 13.0
    return Equilibrium(speed=u, trim=float(tau), cg_height=float(z_wl), wetted_keel=float(L_K),
                       wetted_chine=float(L_C), lam=float(lam), resistance=float(drag),
                       thrust=float(thrust), in_range=bool(ok))


_KEYS = "planing.lcg/planing.vcg/hull.L/planing.b/planing.beta/hull.m"


def equilibrium(p: Params, u: float) -> Equilibrium:
    """Steady state of the parameter set's planing hull at speed ``u`` [m/s].

    Thrust (at ``thrust.l_T``, ``thrust.v_T``, angle ``planing.epsilon``) balances the
    resistance; heave force and pitch moment about the CG vanish (Savitsky 1964).

    Parameters
    ----------
    p : Params
        The parameter set.
    u : float
        Surge speed [m/s].

    Raises
    ------
    ParameterError
        LCG outside the hull, no equilibrium, or a wetted keel longer than ``hull.L``.

    Examples
    --------
    >>> import uph
    >>> eq = uph.model.equilibrium(uph.params.load("physical"), 10 * uph.units.KNOT)
    >>> round(eq.trim / uph.units.DEG, 1)
    2.8
    """
    return equilibrium_of(hull_data_from(p), u, keys=_KEYS)


def _load(z: float, tau: float, U: float, T: float, h: HullData,
          balanced: bool) -> tuple[float, float, float]:
    if balanced:  # openplaning's definition: the thrust re-balances the drag at each attitude
        T = hull_forces(z, tau, U, h)[0] / math.cos(h.epsilon + tau)
    return heave_pitch_load(z, tau, U, T, h)  # type: ignore[no-any-return]


def matrices_of(h: HullData, eq: Equilibrium,
                thrust: str = "fixed") -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(M, B, C) at an equilibrium of :class:`HullData` (see :func:`heave_pitch_matrices`).

    Parameters
    ----------
    h : HullData
        Hull data (:func:`hull_data_from`).
    eq : Equilibrium
        An equilibrium.
    thrust : str
        Thrust [N].
    """
    if thrust not in ("fixed", "balanced"):
        raise ParameterError(f"thrust must be 'fixed' or 'balanced', got {thrust!r}")
    balanced = thrust == "balanced"
    z, tau, U, T = eq.cg_height, eq.trim, eq.speed, eq.thrust
    a33, a35, a53, a55 = added_mass(z, tau, h)
    M = np.array([[h.m + a33, a35], [a53, h.I_y + a55]])
    B = np.array(damping(z, tau, U, h)).reshape(2, 2)
    dz, dt = 1e-5, 1e-6
    C = np.empty((2, 2))
    for j, (ez, et) in enumerate(((dz, 0.0), (0.0, dt))):
        plus = _load(z + ez, tau + et, U, T, h, balanced)
        minus = _load(z - ez, tau - et, U, T, h, balanced)
        step = 2.0 * (ez + et)
        C[0, j] = -(plus[1] - minus[1]) / step
        C[1, j] = -(plus[2] - minus[2]) / step
    return M, B, C


def heave_pitch_matrices(p: Params, u: float,
                         thrust: str = "fixed") -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Linearised heave-pitch (M, B, C), 2x2 each, at the equilibrium of speed ``u`` [m/s].

    M eta_ddot + B eta_dot + C eta = 0 with eta = (heave [m] up, pitch [rad] bow up), as
    openplaning's ``get_eom_matrices``: M = rigid body + added mass (Faltinsen 2005
    Sec. 9.4.1), B the damping of :func:`damping`, C = -d(up force, bow-up moment)/d(eta)
    by central differences of the Savitsky load at the equilibrium's thrust, held fixed
    (``thrust="fixed"``, the simulator's physics) or re-balanced to the drag at each attitude
    (``thrust="balanced"``, openplaning's ``get_restoring_matrix``; with a thrust angle
    epsilon != 0 the two C differ by a few per cent).

    Parameters
    ----------
    p : Params
        The parameter set.
    u : float
        Surge speed [m/s].
    thrust : str
        Thrust [N].
    """
    h = hull_data_from(p)
    return matrices_of(h, equilibrium_of(h, u, keys=_KEYS), thrust)


def eigen_margin(M: np.ndarray, B: np.ndarray, C: np.ndarray) -> tuple[float, float]:
    """(largest real part [1/s], its frequency [Hz]) of M x'' + B x' + C x = 0.

    Parameters
    ----------
    M : ndarray
        Mass matrix.
    B : ndarray
        Damping matrix.
    C : ndarray
        Stiffness matrix.
    """
    n = len(M)
    A = np.block([[np.zeros((n, n)), np.eye(n)],
                  [-np.linalg.solve(M, C), -np.linalg.solve(M, B)]])
    ev = np.linalg.eigvals(A)
    k = int(np.argmax(ev.real))
    return float(ev[k].real), float(abs(ev[k].imag) / (2.0 * math.pi))


def porpoising_margin(p: Params, u: float) -> tuple[float, float]:
    """Largest real part [1/s] of the linear heave-pitch eigenvalues at speed ``u`` [m/s]
    (> 0: the boat porpoises) and that mode's frequency [Hz] (0 for a real eigenvalue).

    The eigenvalue test of openplaning's ``check_porpoising``, but on the least stable
    eigenvalue (openplaning's settling time reads ``eigVals[0]``).

    Parameters
    ----------
    p : Params
        The parameter set.
    u : float
        Surge speed [m/s].
    """
    return eigen_margin(*heave_pitch_matrices(p, u))


def equilibrium_curve(p: Params, speeds: np.ndarray) -> dict[str, np.ndarray]:
    """The steady state and porpoising margin against speed (the speed-ramp overlay).

    Parameters
    ----------
    p : Params
    speeds : array_like
        Forward speeds [m/s].

    Returns
    -------
    dict of ndarray
        ``speed`` [m/s], ``trim`` [rad], ``cg_height`` [m], ``wetted_keel``,
        ``wetted_chine`` [m], ``resistance``, ``thrust`` [N], ``margin`` [1/s],
        ``frequency`` [Hz]; nan where a speed has no valid equilibrium.
    """
    h = hull_data_from(p)
    names = ("trim", "cg_height", "wetted_keel", "wetted_chine", "resistance", "thrust",
             "margin", "frequency")
    u = np.asarray(speeds, dtype=float).ravel()
    out = {k: np.full(u.shape, np.nan) for k in names}
    for i, ui in enumerate(u):
        try:
            eq = equilibrium_of(h, float(ui), keys=_KEYS)
        except ParameterError:
            continue
        growth, freq = eigen_margin(*matrices_of(h, eq))
        for k, v in zip(names, (eq.trim, eq.cg_height, eq.wetted_keel, eq.wetted_chine,
                                eq.resistance, eq.thrust, growth, freq), strict=True):
            out[k][i] = v
    return {"speed": u, **out}
