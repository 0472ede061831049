"""The autopilots (uph.control): purity, closed-loop behaviour on the plant, the stand-alone
interface against the simulator, the gamma switch and input validation."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

import uph
import uph.analysis
from uph.control import (
    PAPER_CONTROLLERS,
    Measurement,
    Reference,
    autopilot,
    controller_constants,
    make,
)
from uph.errors import ParameterError
from uph.scenarios import get_scenario, reference_at
from uph.units import DEG, KNOT

PROPS = settings(max_examples=25, deadline=None)

P = uph.params.load("paper")
CONTROLLERS = {cid: make(cid, P) for cid in (*PAPER_CONTROLLERS, "open-loop")}


# ------------------------------------------------------------------------- purity

finite = st.floats(-1.0, 1.0)


@st.composite
def tick_inputs(draw):
    t = draw(st.floats(0.001, 100.0))
    eta = [draw(finite) * 10.0, draw(finite) * 10.0, draw(finite) * 0.1,
           draw(finite) * 0.3, draw(finite) * 0.3, draw(finite) * math.pi]
    nu = [draw(st.floats(0.0, 15.0)), draw(finite), draw(finite) * 0.3,
          draw(finite) * 0.5, draw(finite) * 0.5, draw(finite) * 0.5]
    delta = draw(finite) * 0.5
    meas = np.array([t, *eta, *nu, delta])
    ref = np.array([draw(st.floats(0.0, 13.0)), draw(finite), draw(finite) * math.pi,
                    draw(finite) * 0.1, draw(finite) * 0.02, draw(finite) * 0.01])
    started = draw(st.booleans())
    state = np.array([draw(finite) * 5.0, draw(finite) * 0.2, draw(st.floats(0.0, 1500.0)),
                      t - 1e-3, 1.0 if started else 0.0])
    return state, meas, ref


@pytest.mark.parametrize("cid", [*PAPER_CONTROLLERS, "open-loop"])
@PROPS
@given(tick_inputs())
def test_step_is_pure(cid, inputs):
    state, meas, ref = inputs
    ctrl = CONTROLLERS[cid]
    copies = (state.copy(), meas.copy(), ref.copy())
    cmd1, new1, diag1 = ctrl.step(state, meas, ref)
    # the arguments are untouched and a fresh state comes back
    for before, after in zip(copies, (state, meas, ref), strict=True):
        np.testing.assert_array_equal(before, after)
    assert new1 is not state
    assert new1.shape == (autopilot.N_STATE,)
    assert new1[autopilot.S_TIME] == meas[0] and new1[autopilot.S_STARTED] == 1.0
    # same inputs, same outputs (no hidden state)
    cmd2, new2, diag2 = ctrl.step(state, meas, ref)
    assert cmd1 == cmd2
    np.testing.assert_array_equal(new1, new2)
    assert diag1 == diag2
    assert all(math.isfinite(v) for v in (cmd1.thrust, cmd1.rudder, *new1, *diag1.values()))
    # the dataclass interface is the same function
    m = Measurement(t=meas[0], eta=meas[1:7], nu=meas[7:13], delta=meas[13])
    r = Reference(u_d=ref[0], u_d_dot=ref[1], psi_d=ref[2], psi_d_dot=ref[3],
                  psi_d_ddot=ref[4], psi_d_dddot=ref[5])
    cmd3, new3, _ = ctrl.step(state, m, r)
    assert cmd3 == cmd1
    np.testing.assert_array_equal(new3, new1)
    if cid != "open-loop":
        assert abs(cmd1.rudder) <= P.rudder.delta_max


def test_state_evolves_between_ticks():
    """What a tick remembers is in the returned state: the integral and previous thrust."""
    ctrl = CONTROLLERS["pptsmc-2nd"]
    s0 = ctrl.initial_state()
    np.testing.assert_array_equal(s0, np.zeros(autopilot.N_STATE))
    m0 = Measurement(t=0.0, eta=[0.0] * 6, nu=[0.0] * 6, delta=0.0)
    ref = Reference(u_d=15 * KNOT, psi_d=30 * DEG)
    cmd0, s1, diag0 = ctrl.step(s0, m0, ref)
    assert cmd0.thrust > 0.0 and cmd0.rudder > 0.0
    # P_u is the thrust the propeller gives over this tick (this tick's command, limited)
    assert diag0["P_u"] == pytest.approx(min(max(cmd0.thrust, P.thrust.min), P.thrust.max))
    m1 = Measurement(t=1e-3, eta=[0.0] * 6, nu=[0.0] * 6, delta=0.0)
    cmd1, s2, diag1 = ctrl.step(s1, m1, ref)
    assert diag1["P_u"] == min(max(cmd1.thrust, P.thrust.min), P.thrust.max)
    assert s2[autopilot.S_INTEGRAL] > s1[autopilot.S_INTEGRAL] == 0.0


# ------------------------------------------------------------- closed loop, paper-step


@pytest.fixture(scope="module")
def step_runs():
    return {cid: uph.simulate("paper-step", controller=cid, model="paper", duration=60.0)
            for cid in PAPER_CONTROLLERS}


def _swings(e: np.ndarray, level: float) -> int:
    """Alternations of e between > +level and < -level."""
    side = np.where(e > level, 1, np.where(e < -level, -1, 0))
    side = side[side != 0]
    return int(np.count_nonzero(np.diff(side)))


@pytest.mark.parametrize("cid", ["tsmc-2nd", "ptsmc-2nd", "pptsmc-2nd"])
def test_second_order_heading_laws_settle(step_runs, cid):
    """A stable response (Fig. 7a): into the 2 % band, at most one swing past the target
    (TSMC_1st's sustained oscillation makes dozens) and never beyond the step itself."""
    ds = step_runs[cid]
    t, e = ds.time.values, ds.heading_error.values
    assert e[0] == pytest.approx(30 * DEG)
    band = 0.02 * 30 * DEG
    assert np.all(np.abs(e[t >= 15.0]) < band)
    settle = uph.analysis.settling_time(t, e, band)
    assert settle is not None and settle < 15.0
    assert _swings(e, band) <= 1
    assert np.abs(e).max() <= e[0]
    assert np.all(np.isfinite(ds.nu.values))


def test_predefined_time_law_is_faster_and_no_less_stable(step_runs):
    """Fig. 7b/c: PTSMC_2nd responds faster than TSMC_2nd (settling into the 2 % band) and
    overshoots no more (e = psi_d - psi goes negative past the target)."""
    band = 0.02 * 30 * DEG
    settle, overshoot = {}, {}
    for cid in ("tsmc-2nd", "ptsmc-2nd"):
        t, e = step_runs[cid].time.values, step_runs[cid].heading_error.values
        settle[cid] = uph.analysis.settling_time(t, e, band)
        overshoot[cid] = max(0.0, -float(e.min()))
    assert settle["ptsmc-2nd"] < settle["tsmc-2nd"]
    assert overshoot["ptsmc-2nd"] <= overshoot["tsmc-2nd"] * (1 + 1e-3)


def test_first_order_heading_law_oscillates_unless_the_hull_damps_it(step_runs):
    """TSMC_1st ignores the rudder lag (Fig. 7, E-F10). On a boat with as little yaw damping as
    the laws' model (D_66 = 0.358 N m s, the former 1 s completion) it keeps oscillating; the
    shipped hull's damping (11.93 N m s, the sway-yaw model) damps it out (docs/model.md
    sec. 10: Fig. 7's claim partial)."""
    light = uph.simulate("paper-step", controller="tsmc-1st", model="paper", duration=60.0,
                         overrides={"damping.D_66": 0.358})
    for ds, oscillates in ((light, True), (step_runs["tsmc-1st"], False)):
        t, e = ds.time.values, ds.heading_error.values
        tail = e[t >= 40.0]
        if oscillates:  # sustained swings: alternations between e > +1 deg and e < -1 deg
            assert np.abs(tail).max() > 2 * DEG
            assert _swings(tail, DEG) >= 6
        else:
            assert np.abs(tail).max() < 0.01 * DEG
        settles = uph.analysis.settling_time(t, e, 0.02 * 30 * DEG) is not None
        assert settles != oscillates


def test_ptsmc_surge_settles_faster_than_tsmc(step_runs):
    band = 0.02 * 15 * KNOT
    times = {}
    for cid in ("tsmc-2nd", "ptsmc-2nd"):
        ds = step_runs[cid]
        times[cid] = uph.analysis.settling_time(ds.time.values, ds.surge_error.values, band)
        assert times[cid] is not None
    assert times["ptsmc-2nd"] < times["tsmc-2nd"]
    assert times["tsmc-2nd"] < 5.0


@pytest.mark.parametrize("model", ["paper", "physical"])
def test_prescribed_funnel_holds(model):
    ds = uph.simulate("paper-porpoising", controller="pptsmc-2nd", model=model)
    e, rho = ds.heading_error.values, ds.rho.values
    assert e[0] == 0.0  # starts inside the funnel
    assert rho[0] == pytest.approx(P.controller.rho_0)
    assert np.all(np.abs(e) < rho)


# --------------------------------------------- simulator vs the stand-alone interface


def test_standalone_controller_reproduces_the_simulator_commands():
    ds = uph.simulate("paper-sine", controller="pptsmc-2nd", duration=2.0, log_rate_hz=1000.0)
    assert ds.attrs["control_rate_hz"] == pytest.approx(1000.0)
    t = ds.time.values
    assert t.size == 2001 and np.allclose(np.diff(t), 1e-3)
    ctrl = make("pptsmc-2nd", uph.params.load("paper"))
    rc = get_scenario("paper-sine").reference_constants()
    eta, nu, delta = ds.eta.values, ds.nu.values, ds.delta.values
    d_max = P.rudder.delta_max
    state = ctrl.initial_state()
    ref = np.zeros(autopilot.N_REF)
    thrust, rudder = np.empty(t.size), np.empty(t.size)
    for i in range(t.size):
        reference_at(float(t[i]), rc, ref)
        meas = np.concatenate(([t[i]], eta[i], nu[i], [delta[i]]))
        cmd, state, _ = ctrl.step(state, meas, ref.copy())
        thrust[i] = cmd.thrust
        rudder[i] = min(max(cmd.rudder, -d_max), d_max)
    # references: the sine's analytic value
    np.testing.assert_allclose(ds.psi_ref.values, 30 * DEG * np.sin(0.157 * t), rtol=0,
                               atol=1e-15)
    np.testing.assert_allclose(thrust, ds.thrust_cmd.values, rtol=1e-9, atol=1e-12)
    np.testing.assert_allclose(rudder, ds.delta_cmd.values, rtol=1e-9, atol=1e-15)
    assert np.ptp(rudder) > 0.0 and np.ptp(thrust) > 0.0  # not a trivial comparison


# ---------------------------------------------------------------------- gamma switch


def test_gamma_rule_theory_and_table():
    theory = controller_constants("pptsmc-2nd", P.replace({"controller.gamma_rule": "theory"}))
    assert theory.gains.gamma_u == pytest.approx(0.6)
    assert theory.gains.gamma_r == pytest.approx(0.9)
    table = controller_constants("pptsmc-2nd", P.replace({"controller.gamma_rule": "table"}))
    assert (table.gains.gamma_u, table.gains.gamma_r) == (0.5, 0.5)
    default = controller_constants("pptsmc-2nd", P)
    assert (default.gains.gamma_u, default.gains.gamma_r) == (0.5, 0.5)


def test_gamma_rule_invalid():
    with pytest.raises(ParameterError, match="gamma_rule"):
        P.replace({"controller.gamma_rule": "paper"})


# ----------------------------------------------------------------------- bad input


@pytest.mark.parametrize(("override", "pattern"), [
    ({"controller.kappa_r": 95.0}, r"controller\.kappa_r.*\(0, 90\) deg"),
    ({"controller.kappa_r": 90.0}, r"controller\.kappa_r.*\(0, 90\) deg"),
    ({"controller.kappa_r": 0.0}, r"controller\.kappa_r.*\(0, 90\) deg"),
    ({"controller.kappa_r": -10.0}, r"controller\.kappa_r.*\(0, 90\) deg"),
    ({"controller.p_r": 0.0}, r"controller\.p_r.*\(0, 1\]"),
    ({"controller.p_r": 1.5}, r"controller\.p_r.*\(0, 1\]"),
    ({"controller.gamma_r": 1.0}, r"controller\.gamma_r.*\(0, 1\)"),
    ({"controller.gamma_r": 0.0}, r"controller\.gamma_r.*\(0, 1\)"),
    ({"controller.rho_ss": 30.0}, r"controller\.rho_ss.*controller\.rho_0"),
    ({"controller.rho_ss": 45.0}, r"controller\.rho_ss.*controller\.rho_0"),
    ({"controller.c_r1": 0.0}, r"controller\.c_r1.*\(0, inf\)"),
    ({"controller.c_r1": -2.0}, r"controller\.c_r1.*\(0, inf\)"),
    ({"controller.T_cr": 0.0}, r"controller\.T_cr.*\(0, inf\)"),
    ({"controller.T_cr": -3.0}, r"controller\.T_cr.*\(0, inf\)"),
    ({"controller.alpha_1": 9 / 16}, r"controller\.alpha_1.*eq \(48\)"),
    ({"controller.alpha_2": 0.6, "controller.alpha_1": 0.6}, r"controller\.alpha_1.*eq \(48\)"),
])
def test_bad_controller_parameters(override, pattern):
    with pytest.raises(ParameterError, match=pattern) as info:
        P.replace(override)
    assert "\n" not in str(info.value)


def test_edge_values_are_accepted():
    assert P.replace({"controller.p_r": 1.0}).controller.p_r == 1.0
    assert P.replace({"controller.kappa_r": 89.0}).controller.kappa_r == pytest.approx(89 * DEG)
    # eq (48) satisfied by a consistent pair
    a2 = 0.75
    q = P.replace({"controller.alpha_2": a2, "controller.alpha_1": a2 / (2 - a2)})
    assert q.controller.alpha_1 == pytest.approx(0.6)


def test_unknown_controller_lists_the_allowed_ids():
    with pytest.raises(ParameterError) as info:
        make("smc-3rd", P)
    msg = str(info.value)
    assert "smc-3rd" in msg and "\n" not in msg
    for cid in PAPER_CONTROLLERS:
        assert cid in msg


def test_prescribed_sign_reading_switches_the_term():
    """controller.prescribed_sign = "printed" runs eq (62) as printed (E-F9), "proof" as (63)."""
    from uph.control.heading import prescribed_term, printed_prescribed_term

    p = uph.params.load("paper")
    assert controller_constants("pptsmc-2nd", p).structure.prescribed_printed == 0
    q = p.replace({"controller.prescribed_sign": "printed"})
    assert controller_constants("pptsmc-2nd", q).structure.prescribed_printed == 1
    g = p.controller
    for sigma, e in ((0.3, 0.1), (-0.3, 0.1), (0.3, -0.1), (-0.3, -0.1)):
        proof, _, lam = prescribed_term(sigma, e, 5.0, g.c_r4, g.rho_0, g.rho_ss, g.a_r,
                                        g.kappa_r, g.zeta_max)
        printed = printed_prescribed_term(sigma, lam, g.c_r4)
        assert abs(printed) == pytest.approx(abs(proof))
        assert (printed == pytest.approx(proof)) == (e < 0)  # they agree only when Lambda < 0
    with pytest.raises(ParameterError, match="prescribed_sign"):
        p.replace({"controller.prescribed_sign": "minus"})


@settings(max_examples=200, deadline=None)
@given(e=st.floats(-1.0, 1.0), de=st.floats(-0.5, 0.5), dde=st.floats(-0.5, 0.5),
       delta=st.floats(-0.5, 0.5), thrust=st.floats(20.0, 1500.0),
       jerk_d=st.floats(-0.1, 0.1))
def test_heading_law_51_makes_sigma_dot_the_reaching_law(e, de, dde, delta, thrust, jerk_d):
    """On the reduced plant psi''' = (b/t_d)(u_r - delta) of (44), the corrected (51) with
    u_r = t_d/b (u_req + u_rrob + u_rpt) gives sigma' = -(c1 s + c2 sig^1/2 s + u_rrob + u_rpt):
    every sign of (51) is pinned (the printed signs of E-F6 fail this)."""
    from uph.control import heading
    from uph.control.terms import sig, sig_reg_prime

    p = uph.params.load("paper")
    g, t_d = p.controller, p.rudder.t_d
    b = p.rudder.x_delta * thrust / (p.hull.I_z + p.added_mass.A_66)
    s = heading.second_order_surface(e, de, dde, g.k_r1, g.k_r2, g.alpha_1, g.alpha_2, g.eps0)
    u_req = heading.second_order_equivalent(s, e, de, dde, jerk_d, heading.lag_drift(delta, b, t_d),
                                            g.c_r1, g.c_r2, g.k_r1, g.k_r2, g.alpha_1, g.alpha_2,
                                            g.eps0)
    u_rrob = heading.robust_term(s, g.c_r3, g.eps_r)
    u_rpt = heading.heading_predefined_term(s, g.p_r, g.T_cr, g.gamma_r)
    u_r = t_d / b * (u_req + u_rrob + u_rpt)
    psi_jerk = b / t_d * (u_r - delta)
    sigma_dot = (jerk_d - psi_jerk + g.k_r2 * sig_reg_prime(de, g.alpha_2, g.eps0) * dde
                 + g.k_r1 * sig_reg_prime(e, g.alpha_1, g.eps0) * de)
    reaching = g.c_r1 * s + g.c_r2 * sig(s, 0.5) + u_rrob + u_rpt
    assert sigma_dot == pytest.approx(-reaching, rel=1e-9, abs=1e-9)
    assert s * sigma_dot <= 1e-12  # V' = sigma sigma' <= 0


def test_step_uses_the_printed_prescribed_term_when_asked():
    p = uph.params.load("paper")
    meas = Measurement(t=2.0, eta=[0, 0, 0, 0, 0, 0.05], nu=[7.0, 0, 0, 0, 0, 0.01], delta=0.0)
    ref = Reference(u_d=7.7, psi_d=0.2)
    out = {}
    for sign in ("proof", "printed"):
        ctrl = make("pptsmc-2nd", p.replace({"controller.prescribed_sign": sign}))
        state = ctrl.initial_state()
        _, state, _ = ctrl.step(state, meas, ref)
        later = Measurement(t=2.001, eta=meas.eta, nu=meas.nu, delta=0.0)
        _, _, out[sign] = ctrl.step(state, later, ref)
    lam, sigma = out["proof"]["lambda_pr"], out["proof"]["sigma_r"]
    assert lam > 0 and sigma != 0  # e > 0: the case where the two readings differ
    assert out["proof"]["u_rpr"] == pytest.approx(-out["printed"]["u_rpr"])
    assert np.sign(out["proof"]["u_rpr"]) == np.sign(sigma)


def test_alpha_1_follows_alpha_2_by_eq_48():
    q = P.replace({"controller.alpha_2": 0.6})
    assert q.controller.alpha_1 == pytest.approx(0.6 / 1.4)
    assert q.entries["controller.alpha_1"].source.startswith("eq (48)")


def test_compiled_gains_are_the_schema_gains():
    """autopilot.Gains is written out for mypy; it must list exactly the numeric gains of
    ControllerGains, in order, and every one must reach the compiled constants with its value
    (the effective gamma for gamma_u, gamma_r)."""
    import dataclasses

    from uph.params.sets import ControllerGains

    numeric = [f.name for f in dataclasses.fields(ControllerGains)
               if f.type in (float, "float") and f.name != "rate_hz"]
    assert autopilot.Gains._fields == tuple(numeric) == autopilot.gain_names()
    q = P.replace({"controller.gamma_rule": "theory"})
    g = q.controller
    cc = controller_constants("pptsmc-2nd", q)
    effective = {"gamma_u": g.gamma_u_eff, "gamma_r": g.gamma_r_eff}
    assert g.gamma_u_eff != g.gamma_u  # the theory rule really changes them
    for name in numeric:
        assert getattr(cc.gains, name) == effective.get(name, getattr(g, name)), name


def test_law_ids_and_flags_are_integers():
    """Integer law ids and 0/1 flags (no float flags compared with 0.5)."""
    laws = {cid: controller_constants(cid, P).structure for cid in CONTROLLERS}
    for s in laws.values():
        assert all(type(v) is int for v in s) and s.law in autopilot.LAWS
        assert {s.surge_pt, s.heading_pt, s.heading_pr, s.prescribed_printed} <= {0, 1}
    assert laws["open-loop"].law == autopilot.LAW_OPEN_LOOP
    assert laws["tsmc-1st"].law == autopilot.LAW_TSMC_1ST
    assert {laws[c].law for c in ("tsmc-2nd", "ptsmc-2nd", "pptsmc-2nd")} == {
        autopilot.LAW_SECOND_ORDER}
    assert (laws["pptsmc-2nd"].heading_pr, laws["ptsmc-2nd"].heading_pr) == (1, 0)


@pytest.mark.parametrize("cid", ["pptsmc-2nd", "open-loop"])
def test_flat_constants_round_trip(cid):
    """to_array/from_array (the bench's compiled copy of a built-in) lose nothing."""
    times, thrust, rudder = np.array([0.0, 5.0]), np.array([300.0, 400.0]), np.array([0.0, 0.1])
    cc = controller_constants(cid, P, (times, thrust, rudder))
    back = autopilot.from_array(autopilot.to_array(cc))
    assert back.structure == cc.structure and back.gains == cc.gains
    assert back.model == cc.model
    for a, b in zip(back[3:], cc[3:], strict=True):
        np.testing.assert_array_equal(a, b)


@pytest.mark.parametrize("cid", ["tsmc-1st", "pptsmc-2nd"])
def test_bench_compiled_copy_is_the_built_in_law(cid):
    """bench.autopilot_kernel (constants through to_array/from_array) runs the same law."""
    from uph.bench import compiled_autopilot

    ctrl, twin = make(cid, P), compiled_autopilot(cid)
    assert twin.diag_names == ctrl.diag_names
    s, z = ctrl.initial_state(), twin.initial_state()
    for k in range(3):
        m = Measurement(t=0.01 * k, eta=[0, 0, 0, 0.01, 0.02, 0.1 * k],
                        nu=[7.0, 0.1, 0, 0, 0, 0.05], delta=0.01)
        r = Reference(u_d=7.7, psi_d=0.5)
        (c1, s, d1), (c2, z, d2) = ctrl.step(s, m, r), twin.step(z, m, r)
        assert c1 == c2 and d1 == d2
        np.testing.assert_array_equal(s, z)
