"""Building blocks of the sliding-mode laws (uph.control.terms) and the sign of the reaching
laws (notes E-D2, E-D5, E-D6, E-F7a, E-F9, §3.5)."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import assume, given, settings
from hypothesis import strategies as st
from scipy.integrate import solve_ivp
from scipy.special import gamma as gamma_fn
from scipy.special import gammainc

import uph
from uph.control.heading import (
    heading_predefined_term,
    prescribed_term,
    robust_term,
    second_order_equivalent,
)
from uph.control.surge import surge_law
from uph.control.terms import (
    boundary_layer,
    funnel,
    funnel_transform,
    normalised_error,
    predefined_time_function,
    predefined_time_term,
    sig,
    sig_reg,
    sig_reg_prime,
)

PROPS = settings(max_examples=60, deadline=None)

DEG = math.pi / 180.0
T_C = 3.0
P = uph.params.load("paper")
G = P.controller


# --------------------------------------------------------------------------- helpers


def _time_to_reach(f, x0: float, x_end: float, args: tuple) -> float:
    """Time for x' = -f(x, *args) to go from x0 to |x| = x_end (0 < x_end < |x0|).

    Integrated in L = ln|x| (dL/dt = -f(x)/x), which stays well conditioned all the way
    down to tiny |x| where the ODE in x is not Lipschitz; f is evaluated at the signed x.
    """
    sgn = math.copysign(1.0, x0)

    def rhs(_t, y):
        x = sgn * math.exp(y[0])
        return [-f(x, *args) / x]

    def reached(_t, y):
        return y[0] - math.log(x_end)

    reached.terminal = True
    reached.direction = -1
    sol = solve_ivp(rhs, (0.0, 200.0), [math.log(abs(x0))], method="RK45", rtol=1e-10,
                    atol=1e-10, events=reached)
    assert sol.status == 1, "the state never reached the end threshold"
    return float(sol.t_events[0][0])


def analytic_eq18_time(x0: float, p: float, t_c: float) -> float:
    """T(x0) = T_c (1 - exp(-|x0|^p)), Lemma 1 after the correction E-D2."""
    return t_c * (1.0 - math.exp(-(abs(x0) ** p)))


# ------------------------------------------------------------------ corrected eq (18)

EQ18_CASES = [1e-3, 0.1, 1.0, 10.0, 100.0, 1e4, 1e6]


@pytest.mark.parametrize("p", [0.2, 0.05])
@pytest.mark.parametrize("x0", EQ18_CASES + [-x for x in EQ18_CASES])
def test_eq18_settles_at_the_analytic_time_before_tc(p, x0):
    # Down to |x|^p = 1e-10 the remaining time is T_c * 1e-10: the settling time to zero.
    x_end = 1e-10 ** (1.0 / p)
    t_num = _time_to_reach(predefined_time_function, x0, x_end, (p, T_C))
    assert t_num < T_C
    assert t_num == pytest.approx(analytic_eq18_time(x0, p, T_C), abs=1e-6)


@pytest.mark.parametrize(("p", "x0", "expected"), [
    (0.2, 1e-3, 0.666), (0.2, 0.1, 1.404), (0.2, 1.0, 1.896), (0.2, 10.0, 2.385),
    (0.2, 100.0, 2.757), (0.2, 1e4, 2.995), (0.2, 1e6, 3.000),
    (0.05, 1e-3, 1.522), (0.05, 0.1, 1.770), (0.05, 1.0, 1.896), (0.05, 10.0, 2.023),
    (0.05, 100.0, 2.148), (0.05, 1e4, 2.385), (0.05, 1e6, 2.592),
])
def test_eq18_matches_the_notes_table(p, x0, expected):
    # notes §3.5; the numerical settling time to 1e-2 s (here 1e-3: the table's rounding)
    x_end = 1e-10 ** (1.0 / p)
    assert _time_to_reach(predefined_time_function, x0, x_end, (p, T_C)) == pytest.approx(
        expected, abs=1e-3)


@pytest.mark.parametrize("p", [0.2, 0.05])
@pytest.mark.parametrize("x0", [1e-3, 1.0, 1e6, -1e-3, -1.0, -1e6])
def test_eq18_direct_integration_to_1e9(p, x0):
    """x' = -phi(x) integrated in x itself, stopped at |x| <= 1e-9 or a sign change."""
    sgn = math.copysign(1.0, x0)

    def reached(_t, y):
        return sgn * y[0] - 1e-9  # also fires if x overshoots through zero

    reached.terminal = True
    reached.direction = -1
    sol = solve_ivp(lambda _t, y: [-predefined_time_function(y[0], p, T_C)], (0.0, 10.0),
                    [x0], rtol=1e-10, atol=1e-16, events=reached)
    assert sol.status == 1
    t_hit = float(sol.t_events[0][0])
    # x never changed sign before the event and never grew
    assert np.all(sgn * sol.y[0] >= 1e-9 * (1 - 1e-6))
    assert np.all(np.diff(np.abs(sol.y[0])) <= 0.0)
    # T(x0) - T(1e-9): E-D8, with p = 0.05 a large part of the budget lies below 1e-9
    expected = analytic_eq18_time(x0, p, T_C) - analytic_eq18_time(1e-9, p, T_C)
    assert t_hit == pytest.approx(expected, abs=1e-6)
    assert t_hit < T_C


@PROPS
@given(st.floats(1e-6, 1e6), st.floats(0.01, 1.0), st.floats(0.1, 10.0))
def test_eq18_is_odd_and_has_the_sign_of_x(x, p, t_c):
    # the printed (18) lacks sign(x): phi(-x) would equal phi(x) (E-D2)
    assert predefined_time_function(-x, p, t_c) == -predefined_time_function(x, p, t_c)
    assert predefined_time_function(x, p, t_c) > 0.0
    assert predefined_time_function(0.0, p, t_c) == 0.0


# ----------------------------------------------------- predefined-time term (32)/(53)

PT_CASES = [(0.2, 0.5, 2.719), (0.05, 0.9, 3.0)]


@pytest.mark.parametrize(("p", "gam", "bound"), PT_CASES)
@pytest.mark.parametrize("sigma0", [1.0, 10.0, 1e3, 1e6, -1.0, -1e6])
def test_predefined_time_term_settles_within_the_gamma_bound(p, gam, bound, sigma0):
    beta = (gam + 1.0) / 2.0
    s = (1.0 - beta) / p
    t_max = T_C * gamma_fn(s)
    assert t_max == pytest.approx(bound, abs=1e-3)
    # stop where the remaining time T_c Gamma(s) P(s, V^p) is ~1e-10 s
    v_end = 1e-10 ** (1.0 / (1.0 - beta))
    t_num = _time_to_reach(predefined_time_term, sigma0, math.sqrt(2.0 * v_end), (p, T_C, gam))
    assert t_num <= t_max * (1.0 + 1e-6)
    # closed form (E-D5): T(V0) = T_c Gamma(s) P(s, V0^p), V0 = sigma0^2 / 2
    v0 = 0.5 * sigma0**2
    closed = T_C * gamma_fn(s) * gammainc(s, v0**p)
    assert t_num == pytest.approx(closed, rel=1e-4)


@pytest.mark.parametrize(("sigma0", "expected", "digits"),
                         [(1.0, 0.228, 3), (1e3, 3.34, 2), (1e6, 24.6, 1)])
def test_table4_gamma_r_breaks_the_3s_guarantee(sigma0, expected, digits):
    """Documentation of E-D5: with gamma_r = 0.5, p_r = 0.05 the bound is 3 Gamma(5) = 72 s."""
    p, gam = 0.05, 0.5
    assert T_C * gamma_fn((1.0 - (gam + 1.0) / 2.0) / p) == pytest.approx(72.0)
    v_end = 1e-10 ** (1.0 / 0.25)
    t_num = _time_to_reach(predefined_time_term, sigma0, math.sqrt(2.0 * v_end), (p, T_C, gam))
    assert round(t_num, digits) == expected  # notes E-D5 table
    if sigma0 >= 1e3:
        assert t_num > T_C


@PROPS
@given(st.floats(1e-6, 1e4), st.floats(0.01, 0.5), st.floats(0.05, 0.95))
def test_predefined_time_term_lyapunov_identity(sigma, p, gam):
    """V' = sigma s' = -exp(V^p) V^((gamma+1)/2) / (p T_c) exactly: the sqrt 2 cancels (E-D6)."""
    v = 0.5 * sigma * sigma
    assume(v**p < 700.0)  # beyond, exp(V^p) is clipped against overflow
    v_dot = -sigma * predefined_time_term(sigma, p, T_C, gam)
    expected = -math.exp(v**p) * v ** ((gam + 1.0) / 2.0) / (p * T_C)
    assert v_dot == pytest.approx(expected, rel=1e-12)
    assert predefined_time_term(-sigma, p, T_C, gam) == -predefined_time_term(sigma, p, T_C, gam)


# ------------------------------------------------------------------------- sig_reg

alpha_st = st.floats(0.05, 0.99)
eps0_st = st.floats(1e-4, 0.1)


@PROPS
@given(alpha_st, eps0_st)
def test_sig_reg_is_c1_at_eps0(a, eps0):
    for edge in (eps0, -eps0):
        inside = edge * (1.0 - 1e-12)
        assert abs(inside) < eps0
        assert sig_reg(inside, a, eps0) == pytest.approx(sig_reg(edge, a, eps0), rel=1e-6)
        assert sig_reg_prime(inside, a, eps0) == pytest.approx(sig_reg_prime(edge, a, eps0),
                                                               rel=1e-6)
        # and both sides agree with the unregularised sig^a at the seam
        assert sig_reg(edge, a, eps0) == pytest.approx(sig(edge, a), rel=1e-12)
        assert sig_reg_prime(edge, a, eps0) == pytest.approx(a * eps0 ** (a - 1.0), rel=1e-12)


@PROPS
@given(st.floats(-10.0, 10.0), alpha_st, eps0_st)
def test_sig_reg_prime_matches_finite_differences(x, a, eps0):
    h = 1e-6 * max(abs(x), eps0)
    fd = (sig_reg(x + h, a, eps0) - sig_reg(x - h, a, eps0)) / (2.0 * h)
    assert sig_reg_prime(x, a, eps0) == pytest.approx(fd, rel=1e-4, abs=1e-8)


@PROPS
@given(st.floats(-1e3, 1e3), alpha_st, eps0_st)
def test_sig_reg_equals_sig_outside_and_is_odd(x, a, eps0):
    if abs(x) >= eps0:
        assert sig_reg(x, a, eps0) == sig(x, a)
        assert sig_reg_prime(x, a, eps0) == a * abs(x) ** (a - 1.0)
    assert sig_reg(-x, a, eps0) == -sig_reg(x, a, eps0)
    assert sig_reg_prime(-x, a, eps0) == sig_reg_prime(x, a, eps0)
    # finite slope everywhere, at most its value at 0 (l1), for alpha < 1
    l1 = (2.0 - a) * eps0 ** (a - 1.0)
    assert 0.0 < sig_reg_prime(x, a, eps0) <= l1 * (1.0 + 1e-12)


def test_sig_reg_max_slopes_quoted_in_the_notes():
    # E-F7a: with eps0 = 1e-3 the largest slopes are 29.5 (alpha = 9/16) and 108 (9/23)
    assert sig_reg_prime(0.0, 9 / 16, 1e-3) == pytest.approx(29.5, abs=0.05)
    assert sig_reg_prime(0.0, 9 / 23, 1e-3) == pytest.approx(108.0, abs=0.5)
    assert sig_reg(0.0, 9 / 16, 1e-3) == 0.0


# ---------------------------------------------------- boundary layer and the funnel


@PROPS
@given(st.floats(-1e9, 1e9), st.floats(1e-6, 1.0))
def test_boundary_layer_is_bounded_and_sign_preserving(s, eps):
    b = boundary_layer(s, eps)
    assert -1.0 < b < 1.0
    assert np.sign(b) == np.sign(s)
    assert boundary_layer(-s, eps) == -b


def test_funnel_shape():
    rho_0, rho_ss, a_r = G.rho_0, G.rho_ss, G.a_r
    assert funnel(0.0, rho_0, rho_ss, a_r) == pytest.approx(rho_0, rel=1e-15)
    t = np.linspace(0.0, 60.0, 6001)
    rho = np.array([funnel(ti, rho_0, rho_ss, a_r) for ti in t])
    assert np.all(np.diff(rho) < 0.0)
    assert np.all((rho > rho_ss) & (rho <= rho_0))
    assert rho[-1] == pytest.approx(rho_ss, rel=1e-12)
    # notes E-G2 / R17: 17.36 deg at 2 s, 11.64 deg at 5 s, within 1 % of 10 deg after 10.6 s
    assert funnel(2.0, rho_0, rho_ss, a_r) / DEG == pytest.approx(17.36, abs=0.01)
    assert funnel(5.0, rho_0, rho_ss, a_r) / DEG == pytest.approx(11.64, abs=0.01)
    assert funnel(10.6, rho_0, rho_ss, a_r) < 1.01 * rho_ss < funnel(10.5, rho_0, rho_ss, a_r)


@PROPS
@given(st.floats(-10.0, 10.0), st.floats(0.01, 1.0), st.floats(0.5, 0.9999))
def test_normalised_error_is_clipped(e, rho, zeta_max):
    z = normalised_error(e, rho, zeta_max)
    assert abs(z) <= zeta_max
    if abs(e / rho) <= zeta_max:
        assert z == e / rho
    else:
        assert z == math.copysign(zeta_max, e)


@PROPS
@given(st.floats(-10.0, 10.0, allow_subnormal=False),  # e/rho of a subnormal e underflows to 0
       st.floats(0.01, 1.0), st.floats(0.5, 0.9999), st.floats(0.01, math.pi / 2 - 0.01))
def test_funnel_transform_bounded_and_odd(e, rho, zeta_max, kappa):
    zeta = normalised_error(e, rho, zeta_max)
    lam = funnel_transform(zeta, kappa)
    assert abs(lam) <= math.tan(kappa * zeta_max) * (1.0 + 1e-12)
    assert funnel_transform(-zeta, kappa) == -lam
    assert np.sign(lam) == np.sign(e)  # Lambda is signed (E-D3)


def test_funnel_transform_table4_value():
    # kappa_r = 50 deg (E-D4): tan(kappa) = 1.1918; as 50 rad it would have poles inside
    assert G.kappa_r == pytest.approx(50.0 * DEG)
    assert funnel_transform(1.0, G.kappa_r) == pytest.approx(1.1918, abs=1e-4)
    assert abs(funnel_transform(G.zeta_max, G.kappa_r)) < 1.2


# ------------------------------------------------------------- signs of the reaching laws

sigma_st = st.floats(-1e3, 1e3).filter(lambda s: abs(s) > 1e-9)
error_st = st.floats(-1.0, 1.0)
time_st = st.floats(0.0, 100.0)


def heading_reaching_part(sigma: float, e: float, t: float) -> float:
    """c1 s + c2 sig^1/2 s + c3 s/(|s|+eps) + u_rpt + u_rpr with the paper's heading gains."""
    return (G.c_r1 * sigma + G.c_r2 * sig(sigma, 0.5) + robust_term(sigma, G.c_r3, G.eps_r)
            + heading_predefined_term(sigma, G.p_r, G.T_cr, G.gamma_r)
            + prescribed_term(sigma, e, t, G.c_r4, G.rho_0, G.rho_ss, G.a_r, G.kappa_r,
                              G.zeta_max)[0])


@PROPS
@given(sigma_st, error_st, time_st)
def test_heading_reaching_part_has_the_sign_of_sigma(sigma, e, t):
    r = heading_reaching_part(sigma, e, t)
    # sigma' = -(reaching part) - d', so sigma sigma' <= 0 without disturbance
    assert sigma * r > 0.0
    # the same part from the controller's own u_req with every feed-forward term zeroed
    u_req = second_order_equivalent(sigma, 0.0, 0.0, 0.0, 0.0, 0.0, G.c_r1, G.c_r2, G.k_r1,
                                    G.k_r2, G.alpha_1, G.alpha_2, G.eps0)
    assert u_req == pytest.approx(G.c_r1 * sigma + G.c_r2 * sig(sigma, 0.5), rel=1e-15)
    assert sigma * u_req > 0.0


@PROPS
@given(sigma_st)
def test_surge_reaching_part_has_the_sign_of_sigma(sigma):
    # e_u = 0, u_d' = 0, f_u = 0: only the reaching terms of (30)-(32) remain
    g = G
    parts = surge_law(sigma, 0.0, 0.0, 0.0, g.c_u1, g.c_u2, g.c_u3, g.k_u1, g.k_u2, g.eps_u,
                      1.0, g.p_u, g.T_cu, g.gamma_u)
    assert all(sigma * part > 0.0 for part in parts)
    assert parts[2] == predefined_time_term(sigma, g.p_u, g.T_cu, g.gamma_u)


@PROPS
@given(sigma_st, st.floats(-2.0, 2.0), time_st, st.floats(0.0, 100.0))
def test_prescribed_term_sign_uses_abs_lambda(sigma, e, t, c4):
    """E-F9: u_rpr = +c_r4 |Lambda| (s + sig^1/2 s) has the sign of sigma for any e."""
    u_rpr, rho, lam = prescribed_term(sigma, e, t, c4, G.rho_0, G.rho_ss, G.a_r, G.kappa_r,
                                      G.zeta_max)
    assert rho == funnel(t, G.rho_0, G.rho_ss, G.a_r)
    assert lam == funnel_transform(normalised_error(e, rho, G.zeta_max), G.kappa_r)
    assert sigma * u_rpr >= 0.0
    assert u_rpr == pytest.approx(c4 * abs(lam) * (sigma + sig(sigma, 0.5)), rel=1e-15)


@PROPS
@given(sigma_st, st.floats(1e-4, 2.0), st.booleans(), time_st)
def test_printed_eq62_sign_is_destabilising(sigma, e_abs, e_positive, t):
    """Documentation of E-F9: the printed u_rpr = -c_r4 Lambda (s + sig^1/2 s).

    u_rpr enters sigma' with a minus sign, so the printed term adds
    +c_r4 Lambda (sigma^2 + |sigma|^1.5) to V2': it breaks sigma * (reaching part) >= 0
    whenever Lambda > 0, i.e. whenever e > 0, whatever the sign of sigma (in particular for
    e sigma > 0 with sigma > 0). The implemented +c_r4 |Lambda| (...) never does.
    """
    e = e_abs if e_positive else -e_abs
    implemented, _, lam = prescribed_term(sigma, e, t, G.c_r4, G.rho_0, G.rho_ss, G.a_r,
                                          G.kappa_r, G.zeta_max)
    assume(lam != 0.0)
    printed = -G.c_r4 * lam * (sigma + sig(sigma, 0.5))
    v_dot_gain = sigma * printed  # the printed term's contribution to -V2'
    if e > 0.0:
        assert v_dot_gain < 0.0  # V2' gains +c_r4 Lambda (s^2 + |s|^1.5) > 0: destabilising
        assert implemented == pytest.approx(-printed, rel=1e-15)
    else:
        assert v_dot_gain > 0.0
        assert implemented == pytest.approx(printed, rel=1e-15)
    assert sigma * implemented > 0.0
    # the full heading reaching part with the printed sign loses sigma * R > 0 for e > 0
    # once the error is large enough for the prescribed term to dominate
    printed_total = heading_reaching_part(sigma, e, t) - implemented + printed
    if e > 0.0 and G.c_r4 * abs(lam) > 2.0 * (G.c_r1 + G.c_r2 + G.c_r3) and abs(sigma) >= 1.0:
        assert sigma * printed_total < 0.0


def test_printed_eq62_flips_the_reaching_law_near_the_funnel_edge():
    # e = 0.5 rad against rho ~ 10 deg at t = 20 s: zeta clipped to 0.999, |Lambda| ~ 1.19
    for sigma in (1.0, 5.0, 50.0):
        implemented, _, lam = prescribed_term(sigma, 0.5, 20.0, G.c_r4, G.rho_0, G.rho_ss,
                                              G.a_r, G.kappa_r, G.zeta_max)
        assert lam == pytest.approx(math.tan(G.kappa_r * G.zeta_max))
        printed = -G.c_r4 * lam * (sigma + sig(sigma, 0.5))
        total_implemented = heading_reaching_part(sigma, 0.5, 20.0)
        total_printed = total_implemented - implemented + printed
        assert total_implemented > 0.0 > total_printed
