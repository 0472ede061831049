"""Savitsky planing terms, eqs (5), (10)-(13), (64)-(66), against hand calculations."""

from __future__ import annotations

import math

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from uph.model import (
    friction_drag,
    mean_velocity_ratio,
    normal_force,
    normal_force_simple,
    pitching_moment,
    surge_resistance,
    thrust_required,
    total_moment,
    trim_moment,
)

FAST = settings(max_examples=80, deadline=None)

KNOT = 1852.0 / 3600.0
SPEEDS_KN = (10, 15, 20, 25)

# Table 3, written out here so the test does not read the values it checks.
M = 20.8
G = 9.81
RHO = 1026.0
A_W = 0.21
LAMBDA = 0.41
TAU_DEG, EPS_DEG, BETA_DEG = 3.0, 4.0, 10.0
A, C, F = 0.07, 0.1, 0.026
TAU, EPS = math.radians(TAU_DEG), math.radians(EPS_DEG)
DELTA = M * G


def hand_vm_ratio() -> float:
    """Eq (66) with tau and beta in degrees inside the bracket, cos(tau) in radians."""
    cl0 = 0.012 * LAMBDA**0.5 * TAU_DEG**1.1
    return math.sqrt(1.0 - (cl0 - 0.0065 * BETA_DEG * cl0**0.6) / (LAMBDA * math.cos(TAU)))


def hand_static_term() -> float:
    """Delta [c/cos(tau) (1 - sin tau sin(tau + eps)) - f sin tau], eq (12)."""
    return DELTA * (
        C / math.cos(TAU) * (1 - math.sin(TAU) * math.sin(TAU + EPS)) - F * math.sin(TAU)
    )


def hand_friction(u: float, C_f: float) -> float:
    """Eq (65)."""
    return 0.5 * RHO * (hand_vm_ratio() * u) ** 2 * A_W * C_f


def hand_pitching_moment(u: float, C_f: float) -> float:
    """D_q = -M_tot, eq (13) with a - f (not alpha - f, E-B5)."""
    return -hand_static_term() - hand_friction(u, C_f) * (A - F)


def test_mean_velocity_ratio_hand_value(paper_params):
    pl = paper_params.planing
    ratio = mean_velocity_ratio(pl.lambda_w, pl.tau, pl.beta)
    assert ratio == pytest.approx(hand_vm_ratio(), rel=1e-12)
    assert round(ratio, 5) == 0.97715
    # radians fed into the bracket by mistake would give 0.99964 (E-B4)
    assert abs(ratio - 0.99964) > 0.02


def test_hand_calculation_reproduces_notes():
    """The test's own formulas agree with the notes' table (guards the hand code)."""
    assert hand_static_term() == pytest.approx(20.03, abs=0.01)
    assert hand_friction(10 * KNOT, 0.8) == pytest.approx(2177.8, abs=0.1)


@pytest.mark.parametrize(
    ("kn", "d_f", "d_q"),
    [(10, 2177.8, -115.8), (15, 4900.1, -235.6), (20, 8711.3, -403.3), (25, 13611.5, -618.9)],
)
def test_paper_friction_and_pitching_moment(paper_params, kn, d_f, d_q):
    pl = paper_params.planing
    u = kn * KNOT
    ratio = mean_velocity_ratio(pl.lambda_w, pl.tau, pl.beta)
    got_df = friction_drag(ratio * u, pl.rho, pl.A_w, pl.C_f)
    assert got_df == pytest.approx(hand_friction(u, 0.8), rel=1e-12)
    assert got_df == pytest.approx(d_f, abs=0.1)
    got_dq = pitching_moment(paper_params.hull, u)
    assert got_dq == pytest.approx(hand_pitching_moment(u, 0.8), rel=1e-12)
    assert got_dq == pytest.approx(d_q, abs=0.1)


def test_static_weight_term(paper_params):
    pl = paper_params.planing
    weight = paper_params.hull.m * pl.g
    static = trim_moment(weight, pl.tau, pl.epsilon, pl.c, pl.f)
    assert total_moment(static, pl.a, pl.f, 0.0) == static
    assert static == pytest.approx(hand_static_term(), rel=1e-12)
    assert static == pytest.approx(20.03, abs=0.01)
    # at rest D_f = 0, so D_q(0) is minus the weight term, independent of C_f
    assert pitching_moment(paper_params.hull, 0.0) == pytest.approx(-static, rel=1e-12)


@pytest.mark.parametrize("kn", SPEEDS_KN)
def test_physical_pitching_moment_is_small_bias(physical_params, kn):
    u = kn * KNOT
    d_q = pitching_moment(physical_params.hull, u)
    assert d_q == pytest.approx(hand_pitching_moment(u, 0.004), rel=1e-12)
    assert -23.2 < d_q < -20.4


def test_pitching_moment_decreases_with_speed(paper_params, physical_params):
    for p in (paper_params, physical_params):
        values = [pitching_moment(p.hull, kn * KNOT) for kn in (0, *SPEEDS_KN)]
        assert all(b < a for a, b in zip(values, values[1:], strict=False))


def test_pitching_moment_needs_planing_data(paper_params):
    import dataclasses

    bare = dataclasses.replace(paper_params.hull, planing=None)
    with pytest.raises(ValueError, match="planing"):
        pitching_moment(bare, 5.0)


@FAST
@given(st.floats(-30.0, 30.0))
def test_friction_drag_is_odd_in_speed(v_m):
    d = friction_drag(v_m, RHO, A_W, 0.8)
    assert friction_drag(-v_m, RHO, A_W, 0.8) == -d
    assert d * v_m >= 0.0
    assert abs(d) == pytest.approx(0.5 * RHO * v_m**2 * A_W * 0.8, rel=1e-12)


def test_normal_force_eq10_is_below_eq5():
    n5 = normal_force_simple(DELTA, TAU)
    n10 = normal_force(DELTA, TAU, EPS)
    assert n5 == pytest.approx(204.33, abs=0.01)
    assert n10 == pytest.approx(203.03, abs=0.01)
    assert (n5 - n10) / n5 == pytest.approx(0.0064, abs=0.0005)


def test_thrust_required_eq11():
    d_f = hand_friction(10 * KNOT, 0.004)
    assert thrust_required(DELTA, TAU, d_f) == pytest.approx(DELTA * math.sin(TAU) + d_f)


# ----------------------------------------------------------------- surge resistance (64)


def R(u, p):
    r = p.resistance
    return surge_resistance(u, r.R_1, r.R_0, r.u_blend)


@FAST
@given(st.floats(2.0, 30.0))
def test_surge_resistance_is_eq64_above_blend(paper_params, u):
    assert R(u, paper_params) == pytest.approx(30.2 * u - 45.0, rel=1e-12, abs=1e-12)


def test_surge_resistance_continuous_and_zero_at_rest(paper_params):
    assert R(0.0, paper_params) == 0.0
    assert R(2.0, paper_params) == pytest.approx(30.2 * 2.0 - 45.0)
    assert R(2.0 - 1e-9, paper_params) == pytest.approx(R(2.0, paper_params), abs=1e-6)
    assert R(1.0, paper_params) == pytest.approx(7.7)  # the blend line (R_1 - R_0/u_blend) u


@FAST
@given(st.floats(-30.0, 30.0))
def test_surge_resistance_opposes_motion(paper_params, u):
    value = R(u, paper_params)
    if u == 0.0:
        assert value == 0.0
    else:
        assert math.copysign(1.0, value) == math.copysign(1.0, u)
        assert value != 0.0


@FAST
@given(st.floats(-30.0, 30.0), st.floats(0.0, 5.0))
def test_surge_resistance_monotone(paper_params, u, du):
    assert R(u + du, paper_params) >= R(u, paper_params)


# ------------------------------------------------ issue 10: the physical boat's scenarios


def test_equilibrium_curve_matches_equilibrium():
    import numpy as np

    import uph
    from uph.units import KNOT

    p = uph.params.load("physical")
    kn = np.array([0.0, 10.0, 20.0])
    c = uph.model.equilibrium_curve(p, kn * KNOT)
    assert np.isnan(c["trim"][0])  # no equilibrium at rest: nan, not an error
    eq = uph.model.equilibrium(p, 20 * KNOT)
    assert c["trim"][2] == eq.trim and c["thrust"][2] == eq.thrust
    assert c["margin"][1] == uph.model.porpoising_margin(p, 10 * KNOT)[0]


def test_porpoising_scenario_porpoises_and_tracks():
    """The `porpoising` scenario's configuration porpoises in closed loop (PPTSMC_2nd), the
    heading still tracks the sine within a few degrees; the same scenario on the physical
    boat's own LCG does not porpoise."""
    import numpy as np

    import uph
    from uph.model.plant import plant_constants
    from uph.scenarios import get_scenario
    from uph.units import DEG

    sc = get_scenario("porpoising")
    base = uph.params.load("physical")
    own_lcg = {"planing.lcg": base.planing.lcg}  # a user override comes after the scenario's
    for p, over, porpoises in ((sc.params(base), None, True), (base, own_lcg, False)):
        ds = uph.simulate("porpoising", "pptsmc-2nd", model="physical", duration=40.0,
                          overrides=over)
        late = ds.time.values > 20
        pitch_p2p = np.ptp(ds.eta.values[late, 4]) / DEG
        err = np.abs(ds.heading_error.values[late]).max() / DEG
        assert (pitch_p2p > 2.0) == porpoises
        assert err < 3.0
        states = np.column_stack([ds.eta.values, ds.nu.values, ds.delta.values])
        assert uph.model.planing_regime(plant_constants(p), states)["planing_regime"] == "ok"


def test_speed_ramp_follows_the_equilibrium():
    """speed-ramp on `physical`: at the held 25 kn the mean trim is the equilibrium's."""

    import uph
    from uph.model.plant import plant_constants
    from uph.units import DEG, KNOT

    p = uph.params.load("physical")
    ds = uph.simulate("speed-ramp", "pptsmc-2nd", model=p)
    pc = plant_constants(p)
    late = ds.time.values > 140
    trim = (pc.tau_ref + ds.eta.values[late, 4]).mean()
    assert ds.u.values[late].mean() == pytest.approx(25 * KNOT, rel=0.01)
    assert trim / DEG == pytest.approx(uph.model.equilibrium(p, 25 * KNOT).trim / DEG, abs=0.1)
