"""Surge-speed laws: TSMC (38) and PTSMC (29)-(32) on the integral surface (27)."""

from __future__ import annotations

from uph.control.terms import boundary_layer, predefined_time_term, sig
from uph.jit import kernel


@kernel
def surge_integrand(e_u: float, k_u1: float, k_u2: float) -> float:
    """k_u1 e_u + k_u2 sig^1/2(e_u), the integrand of the surface (27).

    Parameters
    ----------
    e_u : float
        Surge error u_d - u [m/s].
    k_u1 : float
        Linear integrand gain of the surface (27).
    k_u2 : float
        sig^1/2 integrand gain of the surface (27).
    """
    return k_u1 * e_u + k_u2 * sig(e_u, 0.5)


@kernel
def surge_coupling(v: float, w: float, p: float, q: float, r: float, x_g: float, y_g: float,
                   z_g: float) -> float:
    """f_u of eq (26) without the r_dot and q_dot terms (left to d_u, E-E2) [m/s^2].

    f_u = -[-v r + w q - x_g (q^2 + r^2) + y_g p q + z_g p r]; v r - w q at the CG.

    Parameters
    ----------
    v : float
        Sway velocity [m/s].
    w : float
        Heave velocity [m/s].
    p : float
        Roll rate [rad/s].
    q : float
        Pitch rate [rad/s].
    r : float
        Yaw rate [rad/s].
    x_g : float
        CG position in body axes, x [m].
    y_g : float
        CG position in body axes, y [m].
    z_g : float
        CG position in body axes, z [m].
    """
    return -(-v * r + w * q - x_g * (q * q + r * r) + y_g * p * q + z_g * p * r)


@kernel
def surge_law(sigma_u: float, e_u: float, ud_dot: float, f_u: float, c_u1: float, c_u2: float,
              c_u3: float, k_u1: float, k_u2: float, eps_u: float, use_pt: float, p_u: float,
              T_cu: float, gamma_u: float, scale: float | None = None
              ) -> tuple[float, float, float]:
    """The three acceleration terms of the surge law, eqs (30)-(32) [m/s^2].

    Parameters
    ----------
    sigma_u : float
        Surge sliding variable, eq (27) [m/s].
    e_u : float
        Surge error u_d - u [m/s].
    ud_dot : float
        Derivative of the surge reference [m/s^2].
    f_u : float
        Known surge coupling, :func:`surge_coupling` [m/s^2].
    c_u1 : float
        Linear reaching gain, Table 4.
    c_u2 : float
        sig^1/2 reaching gain, Table 4.
    c_u3 : float
        Robust (boundary-layer) gain, Table 4.
    k_u1 : float
        Linear integrand gain of the surface (27).
    k_u2 : float
        sig^1/2 integrand gain of the surface (27).
    eps_u : float
        Boundary-layer width of the surge robust term [m/s].
    use_pt : float
        1 for PTSMC (29), 0 for TSMC (38).
    p_u : float
        Surge predefined-time exponent, Table 4.
    T_cu : float
        Surge predefined settling-time bound [s].
    gamma_u : float
        Surge predefined-time exponent gamma_u (effective, eq (36)).
    scale : float, optional
        :func:`uph.control.terms.predefined_time_scale` of ``gamma_u`` (computed if omitted).

    Returns
    -------
    (u_ueq, u_urob, u_upt)
        The thrust is m (u_ueq + u_urob + u_upt), eq (29); TSMC (38) has ``use_pt = 0``.
    """
    u_eq = (c_u1 * sigma_u + c_u2 * sig(sigma_u, 0.5) + ud_dot - f_u
            + surge_integrand(e_u, k_u1, k_u2))
    u_rob = c_u3 * boundary_layer(sigma_u, eps_u)
    u_pt = 0.0  # (the term is finite: use_pt * it is exactly 0 when use_pt = 0)
    if use_pt != 0.0:
        u_pt = use_pt * predefined_time_term(sigma_u, p_u, T_cu, gamma_u, scale)
    return u_eq, u_rob, u_pt
