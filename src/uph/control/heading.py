"""Heading laws: TSMC_1st (E-F10), TSMC_2nd (60), PTSMC_2nd (50) and P&PTSMC_2nd (61)-(62).

Error convention (46): e = psi_d - psi, so a positive rudder angle (yaw moment to starboard)
reduces a positive error. Every sign below follows from sigma' = -(reaching terms) with that
convention; the printed (51) has three sign errors (E-F6) and (62) the wrong sign (E-F9).
"""

from __future__ import annotations

from uph.control.terms import (
    boundary_layer,
    funnel,
    funnel_transform,
    normalised_error,
    predefined_time_term,
    sig,
    sig_reg,
    sig_reg_prime,
)
from uph.jit import kernel


@kernel
def second_order_surface(e: float, de: float, dde: float, k_r1: float, k_r2: float,
                         alpha_1: float, alpha_2: float, eps0: float,
                         reg_1: tuple[float, float] | None = None,
                         reg_2: tuple[float, float] | None = None) -> float:
    """sigma_r = e'' + k_r2 sig^alpha_2(e') + k_r1 sig^alpha_1(e), eq (47), C1-regularised.

    Parameters
    ----------
    e : float
        Heading error psi_d - psi, eq (46) [rad].
    de : float
        Heading-rate error psi_d' - psi' [rad/s].
    dde : float
        Heading-acceleration error psi_d'' - psi'' [rad/s^2].
    k_r1 : float
        Surface gain on sig^alpha_1(e), Table 4.
    k_r2 : float
        Surface gain on sig^alpha_2(e'), Table 4.
    alpha_1 : float
        Surface exponent on e, eq (48).
    alpha_2 : float
        Surface exponent on e', Table 4.
    eps0 : float
        Half-width of the C1-regularised region of sig^a (E-F7a).
    reg_1, reg_2 : (float, float), optional
        :func:`uph.control.terms.sig_reg_coefficients` of alpha_1 and alpha_2 (computed
        per call if omitted).
    """
    return (dde + k_r2 * sig_reg(de, alpha_2, eps0, reg_2)
            + k_r1 * sig_reg(e, alpha_1, eps0, reg_1))


@kernel
def second_order_equivalent(sigma: float, e: float, de: float, dde: float,
                            psi_d_dddot: float, F_r: float, c_r1: float, c_r2: float,
                            k_r1: float, k_r2: float, alpha_1: float, alpha_2: float,
                            eps0: float, reg_1: tuple[float, float] | None = None,
                            reg_2: tuple[float, float] | None = None) -> float:
    """u_req of eq (51), corrected (E-F5, E-F6) [rad/s^3].

    u_req = c_r1 s + c_r2 sig^1/2(s) + psi_d''' + k_r2 s'_a2(e') e'' + k_r1 s'_a1(e) e' - F_r,
    so that with u_r = t_d I_z/(x_delta P_u) u_req, sigma' = -c_r1 s - c_r2 sig^1/2(s) - d_r'.

    Parameters
    ----------
    sigma : float
        Heading sliding variable sigma_r.
    e : float
        Heading error psi_d - psi, eq (46) [rad].
    de : float
        Heading-rate error psi_d' - psi' [rad/s].
    dde : float
        Heading-acceleration error psi_d'' - psi'' [rad/s^2].
    psi_d_dddot : float
        Third derivative of the heading reference [rad/s^3].
    F_r : float
        Known drift of the yaw jerk, :func:`lag_drift` [rad/s^3].
    c_r1 : float
        Linear reaching gain, Table 4.
    c_r2 : float
        sig^1/2 reaching gain, Table 4.
    k_r1 : float
        Surface gain on sig^alpha_1(e), Table 4.
    k_r2 : float
        Surface gain on sig^alpha_2(e'), Table 4.
    alpha_1 : float
        Surface exponent on e, eq (48).
    alpha_2 : float
        Surface exponent on e', Table 4.
    eps0 : float
        Half-width of the C1-regularised region of sig^a (E-F7a).
    reg_1, reg_2 : (float, float), optional
        :func:`uph.control.terms.sig_reg_coefficients` of alpha_1 and alpha_2 (computed
        per call if omitted).
    """
    return (c_r1 * sigma + c_r2 * sig(sigma, 0.5) + psi_d_dddot
            + k_r2 * sig_reg_prime(de, alpha_2, eps0, reg_2) * dde
            + k_r1 * sig_reg_prime(e, alpha_1, eps0, reg_1) * de - F_r)


@kernel
def lag_drift(delta: float, b: float, t_d: float) -> float:
    """F_r of eq (45) at the CG origin with the q and jerk terms dropped: -(b / t_d) delta.

    ``b = x_delta P_u / I_z`` [1/s^2] is the rudder's yaw-acceleration gain.

    Parameters
    ----------
    delta : float
        Rudder angle [rad].
    b : float
        Rudder yaw-acceleration gain x_delta P_u / I_z [1/s^2].
    t_d : float
        Rudder time constant [s].
    """
    return -(b / t_d) * delta


@kernel
def prescribed_term(sigma: float, e: float, t: float, c_r4: float, rho_0: float,
                    rho_ss: float, a_r: float, kappa_r: float, zeta_max: float
                    ) -> tuple[float, float, float]:
    """u_rpr = +c_r4 |Lambda| (sigma + sig^1/2(sigma)), eq (62) with the sign of its proof.

    The printed -c_r4 Lambda (...) adds +c_r4 Lambda (sigma^2 + |sigma|^(3/2)) to V', which is
    destabilising whenever Lambda > 0, i.e. e > 0 (E-F9).

    Parameters
    ----------
    sigma : float
        Heading sliding variable sigma_r.
    e : float
        Heading error psi_d - psi, eq (46) [rad].
    t : float
        Time [s].
    c_r4 : float
        Prescribed-performance gain, Table 4.
    rho_0 : float
        Initial funnel width [rad].
    rho_ss : float
        Steady-state funnel width [rad].
    a_r : float
        Funnel decay rate [1/s].
    kappa_r : float
        Funnel-transform scale kappa, eq (23) [rad].
    zeta_max : float
        Clip of |zeta| (< 1, E-D3).

    Returns
    -------
    (u_rpr, rho, Lambda)
    """
    rho = funnel(t, rho_0, rho_ss, a_r)
    lam = funnel_transform(normalised_error(e, rho, zeta_max), kappa_r)
    return c_r4 * abs(lam) * (sigma + sig(sigma, 0.5)), rho, lam


@kernel
def printed_prescribed_term(sigma: float, lam: float, c_r4: float) -> float:
    """u_rpr = -c_r4 Lambda (sigma + sig^1/2(sigma)), eq (62) exactly as printed.

    Kept only so the printed reading can be run and compared (``controller.prescribed_sign =
    "printed"``): it adds +c_r4 Lambda (sigma^2 + |sigma|^(3/2)) to V', destabilising
    whenever Lambda > 0 (E-F9).

    Parameters
    ----------
    sigma : float
        Heading sliding variable sigma_r.
    lam : float
        Funnel transform Lambda of eq (23).
    c_r4 : float
        Prescribed-performance gain, Table 4.
    """
    return -c_r4 * lam * (sigma + sig(sigma, 0.5))


@kernel
def robust_term(sigma: float, c_r3: float, eps_r: float) -> float:
    """u_rrob = c_r3 sigma / (|sigma| + eps_r), eq (52).

    Parameters
    ----------
    sigma : float
        Heading sliding variable sigma_r.
    c_r3 : float
        Robust (boundary-layer) gain, Table 4.
    eps_r : float
        Boundary-layer width of the heading robust term.
    """
    return c_r3 * boundary_layer(sigma, eps_r)


@kernel
def heading_predefined_term(sigma: float, p_r: float, T_cr: float, gamma_r: float,
                            scale: float | None = None) -> float:
    """u_rpt of eq (53).

    Parameters
    ----------
    sigma : float
        Heading sliding variable sigma_r.
    p_r : float
        Heading predefined-time exponent, Table 4.
    T_cr : float
        Heading predefined settling-time bound [s].
    gamma_r : float
        Heading predefined-time exponent gamma_r (effective, eq (58)).
    scale : float, optional
        :func:`uph.control.terms.predefined_time_scale` of ``gamma_r`` (computed if omitted).
    """
    return predefined_time_term(sigma, p_r, T_cr, gamma_r, scale)


@kernel
def first_order_surface(e: float, de: float, k_r2: float, alpha_2: float, eps0: float,
                        reg_2: tuple[float, float] | None = None) -> float:
    """sigma_1 = e' + k_r2 sig^alpha_2(e): the TSMC_1st surface (E-F10, not in the paper).

    Parameters
    ----------
    e : float
        Heading error psi_d - psi, eq (46) [rad].
    de : float
        Heading-rate error psi_d' - psi' [rad/s].
    k_r2 : float
        Surface gain on sig^alpha_2(e'), Table 4.
    alpha_2 : float
        Surface exponent on e', Table 4.
    eps0 : float
        Half-width of the C1-regularised region of sig^a (E-F7a).
    reg_2 : (float, float), optional
        :func:`uph.control.terms.sig_reg_coefficients` of alpha_2 (computed per call if
        omitted).
    """
    return de + k_r2 * sig_reg(e, alpha_2, eps0, reg_2)


@kernel
def first_order_acceleration(sigma1: float, e: float, de: float, psi_d_ddot: float, f_r: float,
                             c_r1: float, c_r2: float, c_r3: float, k_r2: float,
                             alpha_2: float, eps_r: float, eps0: float,
                             reg_2: tuple[float, float] | None = None) -> float:
    """Yaw acceleration TSMC_1st asks of the rudder, designed on (39) ignoring the lag.

    c_r1 s + c_r2 sig^1/2(s) + psi_d'' - f_r + k_r2 s'_a2(e) e' + c_r3 s/(|s| + eps_r);
    the rudder command is this divided by b = x_delta P_u / I_z.

    Parameters
    ----------
    sigma1 : float
        First-order heading surface sigma_1.
    e : float
        Heading error psi_d - psi, eq (46) [rad].
    de : float
        Heading-rate error psi_d' - psi' [rad/s].
    psi_d_ddot : float
        Second derivative of the heading reference [rad/s^2].
    f_r : float
        Known yaw-acceleration coupling (I_x - I_y)/I_z p q [rad/s^2].
    c_r1 : float
        Linear reaching gain, Table 4.
    c_r2 : float
        sig^1/2 reaching gain, Table 4.
    c_r3 : float
        Robust (boundary-layer) gain, Table 4.
    k_r2 : float
        Surface gain on sig^alpha_2(e'), Table 4.
    alpha_2 : float
        Surface exponent on e', Table 4.
    eps_r : float
        Boundary-layer width of the heading robust term.
    eps0 : float
        Half-width of the C1-regularised region of sig^a (E-F7a).
    reg_2 : (float, float), optional
        :func:`uph.control.terms.sig_reg_coefficients` of alpha_2 (computed per call if
        omitted).
    """
    return (c_r1 * sigma1 + c_r2 * sig(sigma1, 0.5) + psi_d_ddot - f_r
            + k_r2 * sig_reg_prime(e, alpha_2, eps0, reg_2) * de
            + c_r3 * boundary_layer(sigma1, eps_r))
