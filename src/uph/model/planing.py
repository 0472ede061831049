"""Savitsky planing forces and the pitching moment, eqs (5)-(13), (64)-(66).

Angles are in radians at the interface; eq (66)'s empirical bracket is evaluated with
trim and deadrise in degrees, as Savitsky's fit requires (E-B4).
"""

from __future__ import annotations

import math

from uph.jit import kernel
from uph.params.sets import Hull, Planing
from uph.units import DEG


@kernel
def mean_velocity_ratio(lambda_w: float, tau: float, beta: float) -> float:
    """V_m / u of eq (66), Savitsky's mean bottom velocity ratio.

    Parameters
    ----------
    lambda_w : float
        Mean wetted length-beam ratio.
    tau, beta : float
        Trim and deadrise [rad]; converted to degrees inside the empirical bracket.

    Returns
    -------
    float
        0.97715 for the paper's hull (0.99964 if radians were fed by mistake).
    """
    tau_deg = tau / DEG
    beta_deg = beta / DEG
    cl0 = 0.012 * math.sqrt(lambda_w) * tau_deg**1.1
    cl_beta = cl0 - 0.0065 * beta_deg * cl0**0.6
    return math.sqrt(1.0 - cl_beta / (lambda_w * math.cos(tau)))


@kernel
def friction_drag(v_m: float, rho: float, A_w: float, C_f: float) -> float:
    """D_f = 1/2 rho V_m |V_m| A_w C_f [N], eq (65), signed so it opposes reversing.

    Parameters
    ----------
    v_m : float
        Mean bottom velocity [m/s].
    rho : float
        Water density [kg/m^3].
    A_w : float
        Wetted area [m^2].
    C_f : float
        Friction coefficient.
    """
    return 0.5 * rho * v_m * abs(v_m) * A_w * C_f


@kernel
def normal_force_simple(weight: float, tau: float) -> float:
    """N = Delta / cos(tau) [N], eq (5).

    Parameters
    ----------
    weight : float
        Weight [N].
    tau : float
        Trim [rad].
    """
    return weight / math.cos(tau)


@kernel
def normal_force(weight: float, tau: float, epsilon: float) -> float:
    """N = Delta [1 - sin(tau) sin(tau + eps)] / cos(tau) [N], eq (10).

    Parameters
    ----------
    weight : float
        Weight [N].
    tau : float
        Trim [rad].
    epsilon : float
        Thrust inclination to the keel [rad].
    """
    return weight * (1.0 - math.sin(tau) * math.sin(tau + epsilon)) / math.cos(tau)


@kernel
def thrust_required(weight: float, tau: float, d_f: float) -> float:
    """T = Delta sin(tau) + D_f [N], eq (11) with cos(eps) = 1.

    Parameters
    ----------
    weight : float
        Weight [N].
    tau : float
        Trim [rad].
    d_f : float
        Friction drag lever [m].
    """
    return weight * math.sin(tau) + d_f


@kernel
def trim_moment(weight: float, tau: float, epsilon: float, c: float, f: float) -> float:
    """Delta [c / cos(tau) (1 - sin(tau) sin(tau + eps)) - f sin(tau)] [N m]: the weight part
    of eq (12), constant for a fixed trim (20.03 N m for the paper's hull).

    Parameters
    ----------
    weight : float
        Weight [N].
    tau : float
        Trim [rad].
    epsilon : float
        Thrust inclination to the keel [rad].
    c : float
        Lever c of eq (12): the normal force's distance from the CG [m] (Table 3).
    f : float
        Lever f of eq (12): the thrust line's distance below the CG [m] (Table 3).
    """
    return weight * (c / math.cos(tau) * (1.0 - math.sin(tau) * math.sin(tau + epsilon))
                     - f * math.sin(tau))


@kernel
def total_moment(trim: float, a: float, f: float, d_f: float) -> float:
    """M_tot = trim moment + D_f (a - f), Savitsky's bow-down-positive moment [N m], eq (12).

    ``trim`` is :func:`trim_moment`; ``a - f`` multiplies D_f where eq (13) prints
    ``alpha - f`` by mistake (E-B5).

    Parameters
    ----------
    trim : float
        The weight part of eq (12) (:func:`trim_moment`) [N m].
    a : float
        Lever a of eq (12): the friction drag's distance below the CG [m] (Table 3).
    f : float
        Lever f of eq (12): the thrust line's distance below the CG [m] (Table 3).
    d_f : float
        Friction drag lever [m].
    """
    return trim + d_f * (a - f)


@kernel
def pitching_moment_at(u: float, trim: float, vm_ratio: float, rho: float, A_w: float,
                       C_f: float, a: float, f: float) -> float:
    """D_q = -M_tot [N m] at surge speed u, eqs (13), (65), (66); Fossen sign, bow up > 0.

    ``trim`` (:func:`trim_moment`) and ``vm_ratio`` (:func:`mean_velocity_ratio`) depend
    only on the fixed trim and geometry, so callers evaluate them once.

    Parameters
    ----------
    u : float
        Surge speed [m/s].
    trim : float
        The weight part of eq (12) (:func:`trim_moment`) [N m].
    vm_ratio : float
        Mean velocity ratio V_m/u.
    rho : float
        Water density [kg/m^3].
    A_w : float
        Wetted area [m^2].
    C_f : float
        Friction coefficient.
    a : float
        Lever a of eq (12): the friction drag's distance below the CG [m] (Table 3).
    f : float
        Lever f of eq (12): the thrust line's distance below the CG [m] (Table 3).
    """
    return -total_moment(trim, a, f, friction_drag(vm_ratio * u, rho, A_w, C_f))


@kernel
def surge_resistance(u: float, R_1: float, R_0: float, u_blend: float) -> float:
    """R(u) [N], eq (64) read as a resistance magnitude in m/s (E-B3).

    R = R_1 u - R_0 for u >= u_blend; below, the straight line through zero that meets it
    at u_blend, so the boat at rest feels no force and reversing is resisted.

    Parameters
    ----------
    u : float
        Surge speed [m/s].
    R_1 : float
        Eq (64) slope [N s/m].
    R_0 : float
        Eq (64) offset [N].
    u_blend : float
        Blend speed [m/s].
    """
    if u >= u_blend:
        return R_1 * u - R_0
    return (R_1 - R_0 / u_blend) * u


def _planing(hull: Hull) -> Planing:
    if hull.planing is None:
        raise ValueError("hull has no planing data; use uph.params.load(...).hull")
    return hull.planing


def pitching_moment(hull: Hull, u: float) -> float:
    """D_q [N m] at surge speed u [m/s], eq (13), for a hull from :func:`uph.params.load`.

    Parameters
    ----------
    hull : Hull
        The hull section of a parameter set.
    u : float
        Surge speed [m/s].

    Examples
    --------
    >>> import uph
    >>> round(uph.model.pitching_moment(uph.params.load("paper").hull, 7.717), 1)
    -235.6
    """
    pl = _planing(hull)
    return pitching_moment_at(  # type: ignore[no-any-return]
        float(u), trim_moment(hull.m * pl.g, pl.tau, pl.epsilon, pl.c, pl.f),
        mean_velocity_ratio(pl.lambda_w, pl.tau, pl.beta), pl.rho, pl.A_w, pl.C_f, pl.a, pl.f,
    )
