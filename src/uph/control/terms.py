"""Building blocks of the sliding-mode laws: sig^a, boundary layer, predefined-time term,
performance funnel (eqs (18)-(23), (31)-(32), (52)-(53))."""

from __future__ import annotations

import math

from uph.jit import kernel

LN_2 = math.log(2.0)


@kernel
def sig(x: float, a: float) -> float:
    """sig^a(x) = |x|^a sign(x) (defined in the notes, E-E5; the paper never defines it).

    Parameters
    ----------
    x : float
        Argument.
    a : float
        Exponent (>= 0).
    """
    if x > 0.0:
        return x**a
    if x < 0.0:
        return -((-x) ** a)
    return 0.0


@kernel
def sig_reg_coefficients(a: float, eps0: float) -> tuple[float, float]:
    """(l1, l2) of :func:`sig_reg`: l1 = (2 - a) eps0^(a-1), l2 = (a - 1) eps0^(a-2) (E-F7a).

    Constants of a controller: the laws take them precomputed (two ``pow`` calls fewer per
    use, a measurable part of a tick), the same numbers as computed here.

    Parameters
    ----------
    a : float
        Exponent, 0 < a < 1.
    eps0 : float
        Half-width of the C1-regularised region of sig^a (E-F7a).
    """
    return (2.0 - a) * eps0 ** (a - 1.0), (a - 1.0) * eps0 ** (a - 2.0)


@kernel
def sig_reg(x: float, a: float, eps0: float, coeffs: tuple[float, float] | None = None
            ) -> float:
    """C1-regularised sig^a (E-F7a).

    sig^a(x) for |x| >= eps0, and l1 x + l2 sig^2(x) inside, with
    l1 = (2 - a) eps0^(a-1) and l2 = (a - 1) eps0^(a-2), which match value and slope at
    |x| = eps0, so the slope stays finite at 0 (it is l1) instead of blowing up.

    Parameters
    ----------
    x : float
        Argument.
    a : float
        Exponent, 0 < a < 1.
    eps0 : float
        Half-width of the C1-regularised region of sig^a (E-F7a).
    coeffs : (float, float), optional
        (l1, l2) precomputed by :func:`sig_reg_coefficients` (computed here if omitted).
    """
    ax = abs(x)
    if ax >= eps0:
        return sig(x, a)
    if coeffs is None:
        l1, l2 = sig_reg_coefficients(a, eps0)
    else:
        l1, l2 = coeffs
    return l1 * x + l2 * x * ax


@kernel
def sig_reg_prime(x: float, a: float, eps0: float,
                  coeffs: tuple[float, float] | None = None) -> float:
    """Exact derivative of :func:`sig_reg`: a |x|^(a-1) outside, l1 + 2 l2 |x| inside.

    Replaces the singular factor a |e|^(a-1) of eqs (49) and (51) (where the paper also
    prints the exponent as 1 - a, E-F5).

    Parameters
    ----------
    x : float
        Argument.
    a : float
        Exponent, 0 < a < 1.
    eps0 : float
        Half-width of the C1-regularised region of sig^a (E-F7a).
    coeffs : (float, float), optional
        (l1, l2) precomputed by :func:`sig_reg_coefficients` (computed here if omitted).
    """
    ax = abs(x)
    if ax >= eps0:
        return a * ax ** (a - 1.0)
    if coeffs is None:
        l1, l2 = sig_reg_coefficients(a, eps0)
    else:
        l1, l2 = coeffs
    return l1 + 2.0 * l2 * ax


@kernel
def boundary_layer(s: float, eps: float) -> float:
    """s / (|s| + eps), the smoothed switch of eqs (31), (52).

    Parameters
    ----------
    s : float
        Sliding variable.
    eps : float
        Boundary-layer width (> 0).
    """
    return s / (abs(s) + eps)


@kernel
def predefined_time_function(x: float, p: float, T_c: float) -> float:
    """phi_p(x; T_c) = exp(|x|^p) |x|^(1-p) sign(x) / (p T_c), eq (18) corrected (E-D2).

    The printed form lacks sign(x) and |x| (x^p is complex for x < 0). Then x' = -phi_p
    reaches 0 at T(x0) = T_c (1 - exp(-|x0|^p)) < T_c from any x0.

    Parameters
    ----------
    x : float
        Argument.
    p : float
        Predefined-time exponent, 0 < p < 1.
    T_c : float
        Predefined settling-time bound [s].
    """
    ax = abs(x)
    if ax == 0.0:
        return 0.0
    return math.exp(min(ax**p, 700.0)) * sig(x, 1.0 - p) / (p * T_c)


@kernel
def predefined_time_scale(gamma: float) -> float:
    """(sqrt 2)^(gamma+1), the constant of :func:`predefined_time_term`'s denominator.

    Parameters
    ----------
    gamma : float
        Exponent of sig^gamma(s).
    """
    return math.sqrt(2.0) ** (gamma + 1.0)


@kernel
def predefined_time_term(s: float, p: float, T_c: float, gamma: float,
                         scale: float | None = None) -> float:
    """exp(V^p) sig^gamma(s) / ((sqrt 2)^(gamma+1) p T_c), V = s^2/2, eqs (32) and (53).

    Alone it gives V' <= -exp(V^p) V^((gamma+1)/2) / (p T_c) (the (sqrt 2) cancels exactly,
    E-D6), so s settles within T_c Gamma((1 - beta)/p), beta = (gamma+1)/2 (E-D5).

    Parameters
    ----------
    s : float
        Sliding variable.
    p : float
        Predefined-time exponent, 0 < p < 1.
    T_c : float
        Predefined settling-time bound [s].
    gamma : float
        Exponent of sig^gamma(s).
    scale : float, optional
        :func:`predefined_time_scale` of ``gamma`` precomputed (computed here if omitted).
    """
    if s == 0.0:
        return 0.0
    if scale is None:
        k = predefined_time_scale(gamma)
    else:
        k = scale
    # One logarithm serves both powers: ln V = 2 ln|s| - ln 2, and exp(V^p) |s|^gamma is
    # exp(V^p + gamma ln|s|), the clip of V^p at 700 (against overflow) as before: three
    # transcendental calls where two pow and an exp took five (the two terms of a P&PTSMC_2nd
    # tick had cost about 7 % of a step on the planing hull).
    ln_s = math.log(abs(s))
    v_p = math.exp(p * (2.0 * ln_s - LN_2))
    return math.copysign(math.exp(min(v_p, 700.0) + gamma * ln_s), s) / (k * p * T_c)


@kernel
def funnel(t: float, rho_0: float, rho_ss: float, a_r: float) -> float:
    """rho(t) = (rho_0 - rho_ss) exp(-a_r t) + rho_ss, the performance funnel, eq (20).

    Parameters
    ----------
    t : float
        Time [s].
    rho_0 : float
        Initial funnel width [rad].
    rho_ss : float
        Steady-state funnel width [rad].
    a_r : float
        Funnel decay rate [1/s].
    """
    return (rho_0 - rho_ss) * math.exp(-a_r * t) + rho_ss


@kernel
def normalised_error(e: float, rho: float, zeta_max: float) -> float:
    """zeta = e / rho, eq (22), clipped to +-zeta_max so it stays strictly inside (E-D3).

    Parameters
    ----------
    e : float
        Heading error psi_d - psi, eq (46) [rad].
    rho : float
        Funnel width rho(t) [rad].
    zeta_max : float
        Clip of |zeta| (< 1, E-D3).
    """
    z = e / rho
    return min(max(z, -zeta_max), zeta_max)


@kernel
def funnel_transform(zeta: float, kappa: float) -> float:
    """Lambda = tan(kappa zeta), eq (23), 0 < kappa < pi/2 (kappa = 50 deg, E-D4). Signed.

    Parameters
    ----------
    zeta : float
        Normalised error e / rho.
    kappa : float
        Funnel-transform scale, 0 < kappa < pi/2 [rad].
    """
    return math.tan(kappa * zeta)


@kernel
def wrap_angle(a: float) -> float:
    """Wrap an angle into (-pi, pi] (E-F3).

    Parameters
    ----------
    a : float
        Angle [rad].
    """
    two_pi = 2.0 * math.pi
    w = a - two_pi * math.floor((a + math.pi) / two_pi)
    return math.pi if w == -math.pi else w
