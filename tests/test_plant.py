"""The plant derivative x_dot = f(t, x, (thrust, rudder_cmd), disturbance, p)."""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

import uph.params
from reference import newton_euler
from uph.model import (
    derivative,
    kinematics,
    pitching_moment,
    rudder_rate,
    surge_resistance,
    total_mass_matrix,
)

FAST = settings(max_examples=60, deadline=None)

KNOT = 1852.0 / 3600.0
PAPER = uph.params.load("paper")
PHYSICAL = uph.params.load("physical")
# The physical set's masses on the paper's constant completions (the structure these tests
# write out); the Savitsky model of `physical` itself is tested at the end of the file.
CONSTANT = PHYSICAL.replace({"planing.hydrodynamics": "paper", "disturbance.pitch_coupling": 1.0})


def offset_variant(p: uph.params.Params) -> uph.params.Params:
    """E-A3 (b): Table 3 inertias about the CG, CG at (0.694, 0, 0.23) m from the origin."""
    return dataclasses.replace(p, hull=dataclasses.replace(p.hull, x_g=0.694, z_g=0.23))


SETS = {"paper": PAPER, "physical-constant": CONSTANT, "offset": offset_variant(CONSTANT)}


def state(eta=(0.0,) * 6, nu=(0.0,) * 6, delta=0.0) -> np.ndarray:
    return np.array([*eta, *nu, delta], dtype=float)


def R(p, u: float) -> float:
    r = p.resistance
    return surge_resistance(u, r.R_1, r.R_0, r.u_blend)




def expected_tau(p, x: np.ndarray, thrust: float, disturbance: bool) -> np.ndarray:
    """tau of the plant docstring, written out from the parameters."""
    u, delta = x[6], x[12]
    d = 1.0 if disturbance else 0.0
    d_q = pitching_moment(p.hull, u)
    d_q0 = pitching_moment(p.hull, 0.0)
    k = p.disturbance
    return np.array([
        thrust - R(p, u),
        0.0,
        0.0,
        0.0,
        k.pitch_coupling * d * d_q,
        p.rudder.x_delta * thrust * math.sin(delta) + k.heading_coupling * d * (d_q - d_q0),
    ])


def damping(p) -> np.ndarray:
    d = p.damping
    return np.array([d.D_11, d.D_22, d.D_33, d.D_44, d.D_55, d.D_66])


def restoring(p, eta: np.ndarray) -> np.ndarray:
    k = p.restoring
    return np.array([0.0, 0.0, k.K_33 * eta[2], k.K_44 * eta[3], k.K_55 * eta[4], 0.0])


# ------------------------------------------------------------------------------ basics


@pytest.mark.parametrize("name", SETS)
def test_at_rest_without_input_is_equilibrium(name):
    xdot = derivative(0.0, state(), (0.0, 0.0), False, SETS[name])
    assert xdot.shape == (13,)
    np.testing.assert_array_equal(xdot, np.zeros(13))


def test_paper_disturbance_at_rest_is_equilibrium():
    """In the paper set only D_q(u) - D_q(0) reaches the heading, so rest stays rest."""
    np.testing.assert_array_equal(derivative(0.0, state(), (0.0, 0.0), True, PAPER), np.zeros(13))


def test_derivative_is_time_invariant_and_pure():
    x = state(eta=(1, 2, 0.01, 0.02, 0.03, 0.4), nu=(6, 0.1, 0.01, 0.02, 0.03, 0.1), delta=0.1)
    x0 = x.copy()
    a = derivative(0.0, x, (200.0, 0.2), True, PHYSICAL)
    b = derivative(123.0, x, (200.0, 0.2), True, PHYSICAL)
    np.testing.assert_array_equal(a, b)
    np.testing.assert_array_equal(x, x0)


@FAST
@given(st.floats(0.0, 1500.0), st.floats(0.0, 15.0))
def test_thrust_only_surge_acceleration(thrust, u):
    """Origin at the CG: M is diagonal, so u_dot = (T - R(u)) / (m + A_11), nothing else."""
    p = PAPER
    xdot = derivative(0.0, state(nu=(u, 0, 0, 0, 0, 0)), (thrust, 0.0), False, p)
    expected = np.zeros(13)
    expected[0] = u  # x_dot at psi = 0
    expected[6] = (thrust - R(p, u)) / (p.hull.m + p.added_mass.A_11)
    np.testing.assert_allclose(xdot, expected, rtol=1e-12, atol=1e-12)


def test_thrust_is_limited(paper_params):
    x = state(nu=(5.0, 0, 0, 0, 0, 0))
    top = derivative(0.0, x, (paper_params.thrust.max, 0.0), False, paper_params)
    np.testing.assert_array_equal(derivative(0.0, x, (1e5, 0.0), False, paper_params), top)
    bottom = derivative(0.0, x, (paper_params.thrust.min, 0.0), False, paper_params)
    np.testing.assert_array_equal(derivative(0.0, x, (-50.0, 0.0), False, paper_params), bottom)
    assert bottom[6] == pytest.approx(-R(paper_params, 5.0) / (20.8 + 1.04))


@FAST
@given(st.floats(-0.6, 0.6), st.floats(-1.5, 1.5), st.floats(0.0, 1500.0))
def test_rudder_state_follows_rudder_law(delta, cmd, thrust):
    p = PAPER
    r = p.rudder
    xdot = derivative(0.0, state(delta=delta), (thrust, cmd), False, p)
    assert xdot[12] == rudder_rate(delta, cmd, r.t_d, r.rate_max, r.delta_max)
    assert abs(xdot[12]) <= r.rate_max


@FAST
@given(st.floats(-0.5, 0.5), st.floats(0.0, 1500.0))
def test_rudder_yaw_moment_at_rest(delta, thrust):
    """Eq (39): N = x_delta P_u sin(delta) turns the hull, r_dot = N / (I_z + A_66)."""
    p = PAPER
    xdot = derivative(0.0, state(delta=delta), (thrust, delta), False, p)
    n = p.rudder.x_delta * thrust * math.sin(delta)
    assert xdot[11] == pytest.approx(n / (p.hull.I_z + p.added_mass.A_66), rel=1e-12, abs=1e-12)
    assert xdot[7] == pytest.approx(0.0, abs=1e-12)  # origin at CG: no sway from a yaw moment
    assert xdot[12] == 0.0  # command equals the rudder angle


def test_pitch_restoring_and_damping(paper_params):
    p = paper_params
    theta, q = 0.1, 0.2
    xdot = derivative(0.0, state(eta=(0, 0, 0, 0, theta, 0), nu=(0, 0, 0, 0, q, 0)),
                      (0.0, 0.0), False, p)
    i_y = p.hull.I_y + p.added_mass.A_55
    assert xdot[10] == pytest.approx((-p.restoring.K_55 * theta - p.damping.D_55 * q) / i_y)
    assert xdot[4] == pytest.approx(q * math.cos(0.0))
    assert xdot[11] == pytest.approx(0.0, abs=1e-12)


# ------------------------------------------------------------------------- disturbance


@pytest.mark.parametrize("kn", [0, 10, 15, 20, 25])
def test_physical_disturbance_acts_on_pitch(kn):
    p = CONSTANT
    u = kn * KNOT
    x = state(nu=(u, 0, 0, 0, 0, 0))
    xdot = derivative(0.0, x, (0.0, 0.0), True, p)
    d_q = pitching_moment(p.hull, u)
    assert p.disturbance.pitch_coupling == 1.0
    assert xdot[10] == pytest.approx(d_q / (p.hull.I_y + p.added_mass.A_55), rel=1e-12)
    assert xdot[10] < 0.0  # bow-down moment in Fossen's bow-up-positive sign
    assert xdot[11] == 0.0
    off = derivative(0.0, x, (0.0, 0.0), False, p)
    assert off[10] == 0.0
    np.testing.assert_array_equal(np.delete(xdot, 10), np.delete(off, 10))


@pytest.mark.parametrize("kn", [10, 15, 20, 25])
def test_paper_disturbance_is_injected_into_heading(kn):
    p = PAPER
    u = kn * KNOT
    x = state(nu=(u, 0, 0, 0, 0, 0))
    xdot = derivative(0.0, x, (0.0, 0.0), True, p)
    kappa_c = p.disturbance.heading_coupling
    assert kappa_c > 0.0
    d_q = pitching_moment(p.hull, u)
    d_q0 = pitching_moment(p.hull, 0.0)
    expected = kappa_c * (d_q - d_q0) / (p.hull.I_z + p.added_mass.A_66)
    assert xdot[11] == pytest.approx(expected, rel=1e-12)
    assert xdot[11] < 0.0
    assert xdot[10] == 0.0  # no pitch moment in the paper set
    off = derivative(0.0, x, (0.0, 0.0), False, p)
    assert off[11] == 0.0
    np.testing.assert_array_equal(np.delete(xdot, 11), np.delete(off, 11))


# ------------------------------------------------------- full equation and power balance

pose = st.tuples(
    st.floats(-100, 100), st.floats(-100, 100), st.floats(-0.2, 0.2),
    st.floats(-0.5, 0.5), st.floats(-1.0, 1.0), st.floats(-math.pi, math.pi),
)
velocity = st.tuples(
    st.floats(-2, 15), st.floats(-2, 2), st.floats(-1, 1),
    st.floats(-1, 1), st.floats(-1, 1), st.floats(-1, 1),
)


@FAST
@given(st.sampled_from(sorted(SETS)), pose, velocity, st.floats(-0.5, 0.5),
       st.floats(0.0, 1500.0), st.floats(-1.0, 1.0), st.booleans())
def test_derivative_solves_equations_of_motion(name, eta, nu, delta, thrust, cmd, dist):
    """M nu_dot + C(nu) nu + D nu + G eta = tau, eta_dot = J(eta) nu, for random states."""
    p = SETS[name]
    x = state(eta, nu, delta)
    xdot = derivative(0.0, x, (thrust, cmd), dist, p)
    e, n = x[:6], x[6:12]
    lhs = total_mass_matrix(p) @ xdot[6:12]
    rhs = (expected_tau(p, x, thrust, dist) - newton_euler(p.hull, n) - damping(p) * n
           - restoring(p, e))
    np.testing.assert_allclose(lhs, rhs, rtol=1e-9, atol=1e-9 * (1.0 + np.abs(rhs).max()))
    np.testing.assert_allclose(xdot[:6], kinematics(e) @ n, rtol=1e-12, atol=1e-12)
    r = p.rudder
    assert xdot[12] == rudder_rate(delta, cmd, r.t_d, r.rate_max, r.delta_max)


@FAST
@given(st.sampled_from(sorted(SETS)), pose, velocity, st.floats(-0.5, 0.5))
def test_rigid_body_terms_do_no_work(name, eta, nu, delta):
    """Power balance: d/dt (nu^T M nu / 2) = nu^T (tau - D nu - G eta); C_RB drops out."""
    p = SETS[name]
    x = state(eta, nu, delta)
    thrust = 300.0
    xdot = derivative(0.0, x, (thrust, delta), True, p)
    n = x[6:12]
    power_in = n @ (expected_tau(p, x, thrust, True) - damping(p) * n - restoring(p, x[:6]))
    kinetic_rate = n @ total_mass_matrix(p) @ xdot[6:12]
    assert kinetic_rate == pytest.approx(power_in, rel=1e-9, abs=1e-8)


# ------------------------------------------- physical: Savitsky-Faltinsen planing hull

from uph.model.planing_hull import heave_pitch_load, hull_data_from, wetted_lengths  # noqa: E402
from uph.model.plant import (  # noqa: E402
    MODEL_SAVITSKY,
    calm_environment,
    planing_regime,
    plant_constants,
)
from uph.sim.integrators import integrate_plant, rk4_step  # noqa: E402
from uph.units import DEG  # noqa: E402

AFT = PHYSICAL.replace({"planing.lcg": 0.40})  # the porpoising scenario's configuration


def _equilibrium_state(p, kn: float, pc=None):  # type: ignore[no-untyped-def]
    pc = pc or plant_constants(p)
    eq = uph.model.equilibrium(p, kn * KNOT)
    theta = eq.trim - pc.tau_ref
    U = kn * KNOT  # horizontal: body velocity (U cos theta, 0, U sin theta)
    x = state(eta=(0, 0, pc.z_ref - eq.cg_height, 0, theta, 0),
              nu=(U * math.cos(theta), 0, U * math.sin(theta), 0, 0, 0))
    return x, eq, pc


def _trim(pc, X: np.ndarray) -> np.ndarray:  # type: ignore[no-untyped-def]
    return (pc.tau_ref + X[:, 4]) / DEG


@pytest.mark.parametrize("kn", [8.0, 10.0, 15.0, 20.0])
def test_savitsky_plant_rests_at_the_equilibrium(kn):
    """At equilibrium(p, u) with its thrust, every acceleration of the 6-DOF plant vanishes:
    the frames, gravity, thrust direction and point agree with the 2-D steady state."""
    x, eq, pc = _equilibrium_state(PHYSICAL, kn)
    assert pc.model == MODEL_SAVITSKY
    xdot = derivative(0.0, x, (eq.thrust, 0.0), False, PHYSICAL)
    np.testing.assert_allclose(xdot[6:12], 0.0, atol=1e-6)
    assert xdot[2] == pytest.approx(0.0, abs=1e-12)  # no vertical velocity


def test_savitsky_plant_linearises_to_the_porpoising_mode():
    """The numerical Jacobian of the 6-DOF plant at equilibrium has the heave-pitch mode of
    porpoising_margin (same growth rate and frequency): the body-frame added mass, damping
    and Coriolis reproduce Faltinsen's earth-frame (M, B, C)."""
    p, kn = AFT, 10.0
    x0, eq, pc = _equilibrium_state(p, kn)
    growth, freq = uph.model.porpoising_margin(p, kn * KNOT)
    J = np.zeros((13, 13))
    for j in range(13):
        h = 1e-6 * max(1.0, abs(x0[j]))
        xp, xm = x0.copy(), x0.copy()
        xp[j] += h
        xm[j] -= h
        J[:, j] = (derivative(0.0, xp, (eq.thrust, 0.0), False, p)
                   - derivative(0.0, xm, (eq.thrust, 0.0), False, p)) / (2 * h)
    ev = np.linalg.eigvals(J)
    k = np.argmin(np.abs(ev.imag - 2 * math.pi * freq))
    assert ev[k].imag / (2 * math.pi) == pytest.approx(freq, rel=0.05)
    assert ev[k].real == pytest.approx(growth, abs=0.1)


def _run(p, kn: float, seconds: float, kick_deg: float = 0.3,  # type: ignore[no-untyped-def]
         hold_speed: bool = False):
    x0, eq, pc = _equilibrium_state(p, kn)
    x0[4] += kick_deg * DEG  # pitched, still moving horizontally
    x0[6], x0[8] = kn * KNOT * math.cos(x0[4]), kn * KNOT * math.sin(x0[4])
    dt, every = 1e-3, 5
    if not hold_speed:
        X = integrate_plant(x0, pc, dt, int(seconds / dt), thrust=eq.thrust, every=every)
        return np.arange(len(X)) * dt * every, X, eq, pc
    # a PI speed hold (200 N per m/s, 100 N per m), as the closed loop's surge law would do:
    # with the thrust fixed, porpoising's extra drag takes the boat off the plane; the
    # integral keeps the mean speed at kn (a P hold alone let it droop to 9.82 kn), so the
    # cycle is compared with the linear mode at the speed the mode belongs to
    n = int(seconds / dt)
    X = np.zeros((n // every + 1, 13))
    x, scratch, env = x0.copy(), np.zeros((6, 18)), calm_environment()
    integral = 0.0
    for k in range(n + 1):
        if k % every == 0:
            X[k // every] = x
        if k == n:
            break
        e = kn * KNOT - math.hypot(x[6], x[8])
        integral += e * dt
        thrust = eq.thrust + 200.0 * e + 100.0 * integral
        rk4_step(x, k * dt, dt, thrust, 0.0, 0.0, env, pc, scratch)
    return np.arange(len(X)) * dt * every, X, eq, pc


def _dominant_frequency(t: np.ndarray, y: np.ndarray) -> float:
    y = y - y.mean()
    up = np.where((y[:-1] < 0) & (y[1:] >= 0))[0]
    return (len(up) - 1) / (t[up[-1]] - t[up[0]])


def test_unstable_configuration_reaches_a_bounded_limit_cycle():
    """LCG 0.40 m at 10 kn (linear growth +0.48 /s): a 0.3 deg kick grows at the linear
    mode's frequency into a porpoising limit cycle bounded by the wetted-length
    nonlinearity, which runs about 20 % slower than the linear mode (docs/model.md Sec. 9)."""
    t, X, eq, pc = _run(AFT, 10.0, 40.0, hold_speed=True)
    growth, freq = uph.model.porpoising_margin(AFT, 10 * KNOT)
    assert growth > 0
    trim = _trim(pc, X)
    early = np.ptp(trim[t < 1.0])
    windows = [np.ptp(trim[(t >= a) & (t < a + 5)]) for a in (15, 20, 25, 30, 35)]
    assert min(windows) > 3 * early  # grew
    assert 1.0 < min(windows) <= max(windows) < 8.0  # bounded, in a band [deg]
    assert max(windows) < 1.2 * min(windows)  # stays bounded: a limit cycle
    growing = (t > 1.0) & (t < 4.0)
    assert _dominant_frequency(t[growing], trim[growing]) == pytest.approx(freq, rel=0.02)
    # the saturated cycle is slower: over part of each cycle the chines run dry, where the
    # heave stiffness is half the equilibrium's (below) - a softening nonlinearity, whose
    # oscillation slows as its amplitude grows. Measured 0.796 of the linear frequency here
    # (1.83 vs 2.30 Hz), 0.78-0.82 over LCG 0.40-0.43 m and speed holds: at the edge of the
    # issue's +-20 % band, not inside it. The halving is openplaning's lambda with L_C
    # clipped at 0, the oracle's form; a dry-chine lambda from the wetted area gives 1.02
    # but fails the oracle at 15 and 20 kn (docs/model.md Sec. 9)
    f = _dominant_frequency(t[t > 15], trim[t > 15])
    assert 0.75 * freq < f < 0.85 * freq
    h = hull_data_from(AFT)

    def c33(z: float) -> float:
        return -(heave_pitch_load(z + 1e-5, eq.trim, 10 * KNOT, eq.thrust, h)[1]
                 - heave_pitch_load(z - 1e-5, eq.trim, 10 * KNOT, eq.thrust, h)[1]) / 2e-5

    assert wetted_lengths(eq.cg_height + 0.015, eq.trim, h)[1] == 0.0  # chines dry
    assert c33(eq.cg_height + 0.015) < 0.6 * c33(eq.cg_height)
    assert np.hypot(X[t > 15, 6], X[t > 15, 8]).mean() == pytest.approx(10 * KNOT, rel=1e-3)
    assert planing_regime(pc, X)["planing_regime"] == "ok"


def test_stable_configuration_decays():
    """LCG 0.60 m at 10 kn is stable: the same kick dies out."""
    p = PHYSICAL.replace({"planing.lcg": 0.60})
    assert uph.model.porpoising_margin(p, 10 * KNOT)[0] < 0
    t, X, _, pc = _run(p, 10.0, 20.0, kick_deg=1.0)
    trim = _trim(pc, X)
    assert np.ptp(trim[t > 15]) < 0.1 * np.ptp(trim[t < 2])


@pytest.mark.parametrize("kn", [12.0, 20.0])
def test_time_domain_mean_trim_is_the_equilibrium(kn):
    """Released 0.3 deg off, at the equilibrium thrust, the boat settles at equilibrium(p, u).
    (A 1 deg kick at 20 kn, where the trim is 1 deg, throws the light hull out of the water.)"""
    t, X, eq, pc = _run(PHYSICAL, kn, 20.0, kick_deg=0.3)
    late = t > 10
    assert _trim(pc, X)[late].mean() == pytest.approx(eq.trim / DEG, abs=0.1)
    assert np.hypot(X[late, 6], X[late, 8]).mean() == pytest.approx(kn * KNOT, rel=0.01)
    assert (pc.z_ref - X[late, 2]).mean() == pytest.approx(eq.cg_height, abs=2e-3)


def test_leaving_the_planing_regime_is_flagged():
    """Thrown 0.3 m into the air the hull runs dry for a while: the run says so."""
    x0, eq, pc = _equilibrium_state(PHYSICAL, 10.0)
    x0[2] -= 0.3
    X = integrate_plant(x0, pc, 1e-3, 3000, thrust=eq.thrust, every=10)
    report = planing_regime(pc, X)
    assert report["planing_regime"] == "left"
    assert report["airborne"] > 0
    t, Xs, _, pcs = _run(PHYSICAL, 10.0, 5.0)
    assert planing_regime(pcs, Xs)["planing_regime"] == "ok"
    assert planing_regime(plant_constants(PAPER), Xs) == {"planing_regime": "n/a"}
