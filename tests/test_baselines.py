"""The baseline heading controllers (uph.control.baselines): tuning rules from the nominal
parameters, observer poles, lag inversion, anti-windup, determinism, and the closed loop on
the paper-step scenario in both models."""

from __future__ import annotations

import math

import control
import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

import uph
from uph.control import CONTROLLERS, CompiledController, build, make
from uph.control.baselines import (
    BASELINES,
    adrc,
    common,
    make_adrc,
    make_pid,
    make_sta,
    make_tsmc_dob,
    pid,
    sta,
    tsmc_dob,
)
from uph.control.protocol import ActuatorLimits, limit_command
from uph.errors import ParameterError
from uph.model.nomoto import yaw_design_model
from uph.model.plant import plant_constants
from uph.scenarios import get_scenario
from uph.scenarios.references import reference_at
from uph.sim.integrators import integrate_plant
from uph.units import DEG

PROPS = settings(max_examples=50, deadline=None)
P = uph.params.load("paper")
I_Z = common.effective_yaw_inertia(P)
W_C = 0.5 / P.rudder.t_d


# ------------------------------------------------------------------ closed-loop harness
# Until uph.simulate accepts controller objects (issue 9, Sec. 1), a small loop: the
# controller ticks from Python at its rate, the compiled plant is integrated (RK4, dt) in
# between with the command held. REPLACE with uph.simulate(scenario, controller=ctrl,
# model=model) when it lands.


def closed_loop(ctrl: CompiledController, scenario: str = "paper-step", model: str = "paper",
                dt: float = 1e-3, duration: float | None = None, rate_hz: float = 1000.0
                ) -> dict[str, np.ndarray]:
    """Run ``ctrl`` on the scenario's boat; return time, psi, psi_d, delta, rudder command."""
    sc = get_scenario(scenario)
    p = uph.params.load(model)
    pc = plant_constants(p)
    rc = sc.reference_constants()
    limits = ActuatorLimits.of(p)
    every = max(1, int(round(1.0 / (rate_hz * dt))))
    n_ticks = int(round((sc.duration_s if duration is None else duration) / (every * dt)))
    x = np.zeros(13)
    x[6] = sc.u0
    state = ctrl.initial_state()
    ref = np.zeros(6)
    out = np.zeros((n_ticks + 1, 5))
    for k in range(n_ticks + 1):
        t = k * every * dt
        reference_at(t, rc, ref)
        cmd, state, _ = ctrl.step(state, np.concatenate(([t], x)), ref)
        cmd = limit_command(cmd, limits)
        out[k] = (t, x[5], ref[2], x[12], cmd.rudder)
        if k < n_ticks:
            x = integrate_plant(x, pc, dt, every, cmd.thrust, cmd.rudder, sc.disturbance)[-1]
    return dict(zip(("t", "psi", "psi_d", "delta", "delta_cmd"), out.T, strict=True))


FACTORIES = {"pid": make_pid, "sta": make_sta, "tsmc-2nd-dob": make_tsmc_dob,
             "adrc": make_adrc}


@pytest.fixture(scope="module", params=[(c, m) for c in BASELINES
                                        for m in ("paper", "physical")],
                ids=lambda cm: f"{cm[0]}-{cm[1]}")
def step_run(request: pytest.FixtureRequest) -> tuple[str, str, dict[str, np.ndarray]]:
    cid, model = request.param
    ctrl = build(cid, uph.params.load(model))
    return cid, model, closed_loop(ctrl, model=model)


def test_each_baseline_settles_the_paper_step(step_run) -> None:
    cid, model, run = step_run
    e = np.array([math.remainder(a, 2 * math.pi) for a in run["psi_d"] - run["psi"]])
    last = run["t"] >= run["t"][-1] - 10.0
    assert np.max(np.abs(e[last])) < 0.5 * DEG, (cid, model)
    assert abs(e[0]) == pytest.approx(30 * DEG)  # it did have a step to settle


def test_each_baseline_respects_the_rudder_limits(step_run) -> None:
    _, model, run = step_run
    p = uph.params.load(model)
    assert np.max(np.abs(run["delta"])) <= p.rudder.delta_max + 1e-12
    assert np.max(np.abs(run["delta_cmd"])) <= p.rudder.delta_max
    rate = np.diff(run["delta"]) / np.diff(run["t"])
    assert np.max(np.abs(rate)) <= p.rudder.rate_max * (1 + 1e-9)


# ------------------------------------------------------------------ registry and factories


def test_baselines_are_registered_ids_built_from_the_nominal_parameters() -> None:
    for cid in BASELINES:
        entry = CONTROLLERS[cid]
        assert not entry.builtin and entry.description.startswith("baseline")
        ctrl = build(cid, P)
        assert isinstance(ctrl, CompiledController) and ctrl.id == cid
        assert ctrl.diag_names[:len(common.COMMON_DIAG)] == common.COMMON_DIAG
    # the factory reads the parameters it is given. On a boat damped less than the target
    # (the former completion D_66 = 0.358 N m s: 2 zeta w_n I_z = 0.40 > N_r at t_d 0.9 and
    # 0.8 s) w_n = kappa/t_d, so K_p = I_z w_n^2 scales as 1/t_d^2
    light = P.replace({"damping.D_66": 0.358})
    assert make_pid(light.replace({"rudder.t_d": 0.8})).constants[pid.K_KP] == pytest.approx(
        make_pid(light).constants[pid.K_KP] * (0.9 / 0.8) ** 2)
    # damped more than the target (a much slower rudder, or the shipped D_66 = 11.93): K_d = 0
    # and K_p = I_z w_n (a - w_n) keeps the dominant pole at the budget -w_n = -kappa/t_d
    for q in (light.replace({"rudder.t_d": 1.8}), P, P.replace({"rudder.t_d": 0.8})):
        yaw = yaw_design_model(q)
        w_n, a = 0.5 / q.rudder.t_d, yaw.N / yaw.I_z
        assert a > 2.0 * w_n  # this regime
        c = make_pid(q).constants
        assert c[pid.K_KD] == 0.0
        assert c[pid.K_KP] == pytest.approx(yaw.I_z * w_n * (a - w_n))


def test_bad_knobs_are_one_line_parameter_errors() -> None:
    with pytest.raises(ParameterError, match="kappa"):
        make_pid(P, kappa=-1.0)
    with pytest.raises(ParameterError, match="ki_rule"):
        make_pid(P, ki_rule="ziegler")
    with pytest.raises(ParameterError, match="observer_ratio"):
        make_adrc(P, observer_ratio=0.0)
    with pytest.raises(ParameterError, match="k2_rule"):
        make_sta(P, k2_rule="x")
    physical = uph.params.load("physical")  # a = 2.55 1/s: the budget sets w_o
    with pytest.raises(ParameterError, match="observer_ratio.*w_o h <= 0.1 at 50 Hz"):
        make_sta(physical, kappa=2.0, rate_hz=50.0)  # w_o = 11 rad/s, w_o h = 0.22
    assert make_sta(physical, rate_hz=50.0).rate_hz == 50.0  # the default budget runs at 50 Hz
    with pytest.raises(ParameterError, match="N_r/I_z.*w_o h <= 0.1 at 50 Hz"):
        make_sta(P, rate_hz=50.0)  # the paper boat's yaw pole, 33.4 rad/s, needs > 334 Hz


def pid_closed_loop_poles(I_z: float, N_r: float, g: pid.PIDGains,
                          integral: bool = True) -> np.ndarray:
    """Poles of the design model I_z psi'' = -N_r psi' + tau under the PID (python-control),
    slowest first."""
    plant = control.tf([1.0], [I_z, N_r, 0.0])
    law = (control.tf([g.K_d, g.K_p, g.K_i], [1.0, 0.0]) if integral
           else control.tf([g.K_d, g.K_p], [1.0]))
    poles = control.feedback(law * plant, 1).poles()
    return poles[np.argsort(-poles.real)]


@pytest.mark.parametrize("d66", [0.358, P.damping.D_66])  # damped less / more than the target
def test_pid_gains_follow_the_rule(d66: float) -> None:
    q = P.replace({"damping.D_66": d66})
    c = make_pid(q).constants
    g = pid.PIDGains(c[pid.K_KP], c[pid.K_KD], c[pid.K_KI], W_C)
    assert pid.pid_gains(I_Z, d66, W_C) == g  # w_n is the budget kappa/t_d in both regimes
    assert c[pid.K_KD] >= 0.0 and c[pid.K_ALPHA] == 0.2
    assert c[pid.K_KI] == pytest.approx(c[pid.K_KP] * W_C / 10)
    pd = pid_closed_loop_poles(I_Z, d66, g, integral=False)
    assert np.all(pd.real < 0.0)
    if d66 < 2 * W_C * I_Z:  # zeta = 1 with the boat's damping: I_z (s + w_n)^2
        np.testing.assert_allclose(pd, -W_C, rtol=1e-6)
    else:  # K_d = 0: I_z (s + w_n)(s + a - w_n), the dominant pole at the budget
        assert c[pid.K_KD] == 0.0
        np.testing.assert_allclose(pd, [-W_C, W_C - d66 / I_Z], rtol=1e-9)
    # the integral adds a pole no slower than ~w_n/10, as in Fossen's rule
    full = pid_closed_loop_poles(I_Z, d66, g)
    assert np.all(full.real < 0.0) and -full[0].real > 0.1 * W_C

    t = pid.pid_gains(I_Z, d66, W_C, ki_rule="triple")
    cubic = np.array([I_Z, d66 + t.K_d, t.K_p, t.K_i])
    w3 = np.poly1d([1.0, W_C])
    if d66 < 3 * W_C * I_Z:  # I_z (s + w_n)^3
        np.testing.assert_allclose(cubic, I_Z * (w3**3).coeffs, rtol=1e-12)
    else:  # K_d = 0: a double root at -w_n, the third at -(a - 2 w_n)
        assert t.K_d == 0.0
        np.testing.assert_allclose(cubic, I_Z * (w3**2 * np.poly1d([1.0, d66 / I_Z - 2 * W_C])
                                                 ).coeffs, rtol=1e-12)
    poles = pid_closed_loop_poles(I_Z, d66, t)
    assert np.all(poles.real < 0.0)
    # a multiple root: np.roots gives it to ~eps^(1/m); the coefficients above are exact
    np.testing.assert_allclose(poles[0], -W_C, rtol=1e-4)


@PROPS
@given(ratio=st.floats(0.05, 200.0), zeta=st.sampled_from([0.6, 1.0, 1.5]),
       rule=st.sampled_from(["fossen", "triple"]))
def test_pid_never_slower_than_the_budget(ratio: float, zeta: float, rule: str) -> None:
    """On any boat a = ratio w_n the loop's dominant pole is no slower than the target's
    (-w_n at zeta = 1; PD loop for ``fossen``, PID for ``triple``), the gains are continuous
    in the damping and K_d, K_p, K_i >= 0."""
    w, I_z = 0.7, 3.0
    g = pid.pid_gains(I_z, ratio * w * I_z, w, zeta, rule)
    assert min(g.K_p, g.K_d, g.K_i) >= 0.0 and g.omega_n == w
    poles = pid_closed_loop_poles(I_z, ratio * w * I_z, g, integral=rule == "triple")
    assert np.all(poles.real < 0.0)
    slowest = (w if rule == "triple" or zeta == 1.0 else zeta * w if zeta < 1.0
               else w * (zeta - math.sqrt(zeta**2 - 1.0)))  # the target's slowest pole
    assert -poles[0].real >= slowest * (1 - (1e-4 if rule == "triple" else 1e-9))  # roots
    if rule == "fossen":
        assert -pid_closed_loop_poles(I_z, ratio * w * I_z, g)[0].real > 0.1 * w
    nearby = pid.pid_gains(I_z, ratio * w * I_z * (1 + 1e-9), w, zeta, rule)
    assert nearby.K_p == pytest.approx(g.K_p, rel=1e-6, abs=1e-12)
    assert nearby.K_i == pytest.approx(g.K_i, rel=1e-6, abs=1e-12)


def test_sta_gains_meet_the_moreno_osorio_condition() -> None:
    c = make_sta(P).constants
    L = W_C**4
    assert (c[sta.K_K1], c[sta.K_K2]) == pytest.approx((1.5 * math.sqrt(L), 4 * L))
    assert sta.moreno_osorio_condition(c[sta.K_K1], c[sta.K_K2], L)
    for L in (1e-3, 1.0, 50.0):
        assert sta.moreno_osorio_condition(*sta.sta_gains(L), L)
        assert not sta.moreno_osorio_condition(*sta.sta_gains(L, "levant"), L)
    assert (c[sta.K_C1], c[sta.K_C0]) == pytest.approx((2 * W_C, W_C**2))


def test_tsmc_dob_keeps_the_paper_gains() -> None:
    c = make_tsmc_dob(P).constants
    g = P.controller
    assert [c[i] for i in range(tsmc_dob.K_CR1, tsmc_dob.K_EPS0 + 1)] == [
        g.c_r1, g.c_r2, g.c_r3, g.k_r1, g.k_r2, g.eps_r, g.alpha_1, g.alpha_2, g.eps0]


# ------------------------------------------------------------------ observers


def _poly(a: np.ndarray) -> np.ndarray:
    return np.poly(a)


@pytest.mark.parametrize("omega_o", [0.5, 2.78, 20.0])
def test_yaw_eso_error_poles_are_at_minus_omega_o(omega_o: float) -> None:
    A = common.yaw_eso_error_matrix(1.0, *common.yaw_eso_gains(omega_o))
    np.testing.assert_allclose(_poly(A), np.poly([-omega_o] * 3), rtol=1e-12)


@pytest.mark.parametrize("a", [0.0, 1.0, 5.0])
def test_adrc_eso_error_poles_are_at_minus_omega_o_with_the_damping_term(a: float) -> None:
    omega_o = 2.78
    A = adrc.adrc_eso_error_matrix(a, *adrc.adrc_eso_gains(omega_o, a))
    np.testing.assert_allclose(_poly(A), np.poly([-omega_o] * 4), rtol=1e-12)
    if a > 0:  # the brief's gains (a = 0) would misplace them
        B = adrc.adrc_eso_error_matrix(a, *adrc.adrc_eso_gains(omega_o, 0.0))
        assert not np.allclose(_poly(B), np.poly([-omega_o] * 4), rtol=1e-3)


def test_observers_are_never_slower_than_the_boats_yaw_pole() -> None:
    """w_o = max(5 w_c, a), a = N_r/I_z, for every baseline's observer: the floor acts on the
    shipped paper boat (a = 33.4 1/s), not on physical (a = 2.55) or the former completion
    (a = 1.0; w_o = 2.78 rad/s); with it adrc's ESO gains are all positive and its error
    poles stay at (s + w_o)^4."""
    for q, floor_acts in ((P, True), (uph.params.load("physical"), False),
                          (P.replace({"damping.D_66": 0.358}), False)):
        yaw = yaw_design_model(q)
        a = yaw.N / yaw.I_z
        assert common.observer_floor(q) == pytest.approx(a)
        omega_o = max(5 * 0.5 / q.rudder.t_d, a)
        assert (omega_o == a) == floor_acts
        gains = make_adrc(q).constants[adrc.K_L1:adrc.K_L4 + 1]
        assert gains[3] ** 0.25 == pytest.approx(omega_o)
        assert min(gains) > 0
        np.testing.assert_allclose(_poly(adrc.adrc_eso_error_matrix(a, *gains[:3], gains[3])),
                                   np.poly([-omega_o] * 4), rtol=1e-9)
        for ctrl, first in ((make_sta(q), sta.K_L1), (make_tsmc_dob(q), tsmc_dob.K_L1)):
            assert tuple(ctrl.constants[first:first + 3]) == pytest.approx(
                common.yaw_eso_gains(omega_o))
    # below a/2 the gains change sign: l_3 = (w_o^4 - (w_o - a)^4)/a < 0
    assert adrc.adrc_eso_gains(5 * W_C, 33.4)[2] < 0 < adrc.adrc_eso_gains(16.8, 33.4)[2]
    with pytest.raises(ParameterError, match="N_r/I_z.*w_o h <= 0.1 at 50 Hz"):
        make_adrc(P, rate_hz=50.0)  # w_o = 33.4 rad/s needs more than 334 Hz


def test_adrc_without_the_floor_loses_the_paper_step() -> None:
    """The reason for the floor: the same law with w_o = 5 w_c = 2.78 rad/s on the shipped
    paper boat (a = 33.4 1/s) oscillates with growing amplitude (docs/model.md, adrc)."""
    yaw = yaw_design_model(P)
    c = make_adrc(P).constants.copy()
    c[adrc.K_L1:adrc.K_L4 + 1] = adrc.adrc_eso_gains(5 * W_C, yaw.N / yaw.I_z)
    slow = CompiledController("adrc", adrc.adrc_kernel, c, np.zeros(adrc.N_STATE),
                              adrc.DIAG_NAMES, None)
    run = closed_loop(slow)
    e = np.array([math.remainder(x, 2 * math.pi) for x in run["psi_d"] - run["psi"]])
    last = run["t"] >= run["t"][-1] - 10.0
    assert np.max(np.abs(e[last])) > 5.0 * DEG


def test_yaw_eso_estimates_a_constant_disturbance() -> None:
    """On the exact design model r' = -a r + b sin(delta) + d, x2 -> d (and x3 -> 0) at the
    rate of (s + w_o)^3, from a wrong start."""
    a, b, d, delta, h, omega_o = 1.0, 400.0, -2.3, 0.004, 1e-3, 2.78
    l1, l2, l3 = common.yaw_eso_gains(omega_o)
    r, est = 0.0, (0.5, 0.0, 0.0)
    for _ in range(int(10.0 / h)):
        est = common.yaw_eso_advance(*est, r, delta, a, b, l1, l2, l3, h)
        r += h * (-a * r + b * math.sin(delta) + d)
    assert est[1] == pytest.approx(d, abs=1e-4)
    assert est[2] == pytest.approx(0.0, abs=1e-3)


# ------------------------------------------------------------------ lag inversion


@PROPS
@given(v=st.floats(-10, 10), delta=st.floats(-30 * DEG, 30 * DEG), psi_ddot=st.floats(-5, 5),
       a=st.floats(0.0, 5.0), b=st.floats(1.0, 3000.0), t_d=st.floats(0.05, 3.0))
def test_lag_inversion_gives_the_commanded_jerk(v, delta, psi_ddot, a, b, t_d) -> None:
    """Unsaturated, psi''' = -a psi'' + b cos(delta) (u_r - delta)/t_d equals v."""
    u_r = common.lag_inversion(v, delta, psi_ddot, a, b, t_d)
    jerk = -a * psi_ddot + b * math.cos(delta) * (u_r - delta) / t_d
    assert jerk == pytest.approx(v, rel=1e-9, abs=1e-9)


# ------------------------------------------------------------------ anti-windup


def _meas(t: float, psi: float, delta: float, u: float = 5.0) -> np.ndarray:
    m = np.zeros(14)
    m[0], m[6], m[7], m[13] = t, psi, u, delta
    return m


def _started(ctrl: CompiledController, t: float, integral: float = 0.0) -> np.ndarray:
    s = ctrl.initial_state()
    s[common.S_TIME], s[common.S_STARTED] = t, 1.0
    s[pid.S_EINT] = integral
    return s


def test_pid_anti_windup_freezes_the_integral_at_a_limit() -> None:
    ctrl = make_pid(P)
    ref = np.array([7.7, 0.0, 0.0, 0.0, 0.0, 0.0])
    t, h = 1.0, 1e-3
    # rudder far to port: any command inside the limits slews at +rate_max (limit +1)
    for e, frozen in ((0.1, True), (-0.1, False)):
        _, ns, d = ctrl.step(_started(ctrl, t - h, 0.2), _meas(t, -e, -0.5), ref)
        assert d["limit"] == 1.0
        assert ns[pid.S_EINT] == pytest.approx(0.2 if frozen else 0.2 + h * e, abs=1e-15)
    # no limit active (a demand far inside the authority, K_p e << x_delta P_u): it integrates
    e = 1e-3
    _, ns, d = ctrl.step(_started(ctrl, t - h, 0.0), _meas(t, -e, 0.0), ref)
    assert d["limit"] == 0.0 and 0.0 < d["delta_c"] < 0.01 * P.rudder.delta_max
    assert ns[pid.S_EINT] == pytest.approx(h * e, abs=1e-15)


def test_sta_integral_is_frozen_at_a_limit() -> None:
    ctrl = make_sta(P)
    ref = np.array([7.7, 0.0, 0.0, 0.0, 0.0, 0.0])
    s = ctrl.initial_state()
    s[common.S_TIME], s[common.S_STARTED] = 0.999, 1.0
    # the rudder at a stop and a zero acceleration estimate (x2 = -b sin delta): the command
    # u_r - delta = t_d k_1 |sigma|^(1/2) sgn(sigma) / (b cos delta) points the way sigma asks
    _, _, d = ctrl.step(s, _meas(1.0, 0.0, 0.0), ref)
    b = ctrl.constants[common.C_XD] * d["P_u"] / ctrl.constants[common.C_IZ]
    for stop in (-1.0, 1.0):
        delta = stop * P.rudder.delta_max
        s[sta.S_ESO + common.ESO_X2] = -b * math.sin(delta)
        _, ns, d = ctrl.step(s, _meas(1.0, -0.01 * stop, delta), ref)  # sigma pushes on: frozen
        assert d["limit"] == stop and d["limit"] * d["sigma_r"] > 0
        assert ns[sta.S_W] == 0.0
        _, ns, d = ctrl.step(s, _meas(1.0, 0.01 * stop, delta), ref)  # sigma pulls off
        assert d["limit"] == 0.0 and d["sigma_r"] * stop < 0
        assert ns[sta.S_W] == pytest.approx(-stop * 1e-3 * ctrl.constants[sta.K_K2])
    s[sta.S_ESO + common.ESO_X2] = 0.0
    _, ns, d = ctrl.step(s, _meas(1.0, -0.01, 0.0), ref)
    assert d["limit"] == 0.0 and d["sigma_r"] > 0
    assert ns[sta.S_W] == pytest.approx(1e-3 * ctrl.constants[sta.K_K2])


# ------------------------------------------------------------------ purity, determinism


@pytest.mark.parametrize("cid", BASELINES)
def test_step_is_pure_and_deterministic(cid: str) -> None:
    ctrl = build(cid, P)
    ref = np.array([7.7, 0.0, 0.5, 0.01, 0.0, 0.0])
    state = ctrl.initial_state()
    for k in range(3):  # a few ticks to fill the observers
        _, state, _ = ctrl.step(state, _meas(k * 1e-3, 0.1, 0.01), ref)
    before = state.copy()
    a = ctrl.step(state, _meas(0.003, 0.1, 0.01), ref)
    b = ctrl.step(state, _meas(0.003, 0.1, 0.01), ref)
    np.testing.assert_array_equal(state, before)
    assert a[0] == b[0] and a[2] == b[2]
    np.testing.assert_array_equal(a[1], b[1])
    assert all(math.isfinite(v) for v in a[2].values())


def test_closed_loop_is_reproducible() -> None:
    r1 = closed_loop(make_adrc(P), duration=2.0)
    r2 = closed_loop(make_adrc(P), duration=2.0)
    np.testing.assert_array_equal(r1["psi"], r2["psi"])


def test_tsmc_dob_first_tick_is_tsmc_2nd() -> None:
    """With the observer at rest (no rate, rudder amidships) the ablation gives exactly the
    built-in TSMC_2nd's command: the law is shared, only the observer is added."""
    ref = np.array([7.7, 0.0, 0.5, 0.0, 0.0, 0.0])
    m = _meas(0.0, 0.1, 0.0, u=3.0)
    dob, _, _ = make_tsmc_dob(P).step(make_tsmc_dob(P).initial_state(), m, ref)
    base = make("tsmc-2nd", P)
    ref_cmd, _, _ = base.step(base.initial_state(), m, ref)
    assert dob.thrust == pytest.approx(ref_cmd.thrust, rel=1e-12)
    assert dob.rudder == pytest.approx(ref_cmd.rudder, rel=1e-12)


def test_iso_bandwidth_kappa_matches_the_triple_pole_settling_time() -> None:
    import control

    kappa = common.iso_bandwidth_kappa(P, 3.3)
    w = kappa / P.rudder.t_d
    t = np.linspace(0, 10, 100001)
    _, y = control.step_response(control.tf([w**3], [1, 3 * w, 3 * w**2, w**3]), t)
    outside = np.nonzero(np.abs(y - 1) > 0.02)[0]
    assert t[outside[-1]] == pytest.approx(3.3, abs=1e-3)


@pytest.mark.parametrize("cid", BASELINES)
def test_kernels_compile_with_the_protocol_signature(cid: str) -> None:
    """What the simulator's compiled loop will call: a cfunc of KERNEL_SIGNATURE."""
    kernel = build(cid, P).compiled_kernel()
    assert kernel is not None and hasattr(kernel, "address")


def test_ndo_estimate_is_first_order_without_overshoot() -> None:
    """Chen's NDO on the exact model: d^ = d (1 - exp(-l0 t)) for a disturbance step."""
    a, b, d, delta, h, l0 = 1.0, 400.0, -2.3, 0.004, 1e-3, 2.78
    r = 0.0
    z = -l0 * r
    est = []
    for _ in range(int(3.0 / h)):
        z = common.ndo_advance(z, r, delta, a, b, l0, h)
        r += h * (-a * r + b * math.sin(delta) + d)  # Euler plant: exact ZOH up to O(h)
        est.append(z + l0 * r)
    t = h * np.arange(1, len(est) + 1)
    np.testing.assert_allclose(est, d * (1 - np.exp(-l0 * t)), atol=5e-3 * abs(d))
    assert np.all(np.array(est) >= d - 1e-12)  # never beyond d: no overshoot


def test_tsmc_dob_with_ndo_settles_the_paper_step() -> None:
    run = closed_loop(make_tsmc_dob(P, observer="ndo", acceleration="observer"))
    e = run["psi_d"] - run["psi"]
    assert np.max(np.abs(e[run["t"] >= 50.0])) < 0.5 * DEG
    with pytest.raises(ParameterError, match="observer"):
        make_tsmc_dob(P, observer="kalman")
    with pytest.raises(ParameterError, match="needs acceleration"):
        make_tsmc_dob(P, observer="ndo")


def test_harness_reproduces_the_compiled_loop_on_a_builtin() -> None:
    """The Python harness above against uph.simulate, on the same built-in controller."""
    ds = uph.simulate("paper-step", controller="tsmc-2nd", model="paper", duration=3.0)
    run = closed_loop(make("tsmc-2nd", P), duration=3.0)
    assert run["psi"][-1] == pytest.approx(float(ds.psi[-1]), rel=1e-9, abs=1e-12)
    assert run["delta"][-1] == pytest.approx(float(ds.delta[-1]), rel=1e-9, abs=1e-12)


def test_uph_list_shows_the_baselines(capsys: pytest.CaptureFixture[str]) -> None:
    from uph.cli import main

    assert main(["list"]) == 0
    out = capsys.readouterr().out
    for cid in BASELINES:
        assert f"  {cid} " in out
