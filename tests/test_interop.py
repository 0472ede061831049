"""python-control interop: trim, Jacobians against python-control's, linear vs nonlinear.

Where the linear model holds: in these models the yaw channel (rudder -> delta -> r -> psi)
is linear in the rudder, so a 1 deg rudder step gives the same psi and r in the linear model
and in the simulator even though r grows to several rad/s; the surge speed responds only at
second order (centripetal v r), so the linear model says du = 0 and the test checks the
quadratic scaling instead.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

ct = pytest.importorskip("control")

import uph  # noqa: E402
from uph.errors import ParameterError  # noqa: E402
from uph.interop import (  # noqa: E402
    INPUT_NAMES,
    STATE_NAMES,
    jacobians,
    linearize,
    observable_part,
    plant_nlsys,
    trim,
)
from uph.model.plant import derivative, total_mass_matrix  # noqa: E402
from uph.scenarios.registry import Scenario  # noqa: E402
from uph.units import DEG, KNOT  # noqa: E402

U = 15.0 * KNOT
MODELS = ("paper", "physical")


def _rudder_step(p, amplitude, duration=2.0):
    """uph.simulate from the trim at U with the rudder commanded to ``amplitude`` at t = 0."""
    x0, u0 = trim(p, U)
    assert np.all(x0[[2, 4, 8]] == 0.0)  # the straight run of these models: heave/pitch 0
    sc = Scenario("trim-rudder-step", 1, "1 deg rudder step from the straight run",
                  duration_s=duration, surge_steps=((0.0, U),), u0=U,
                  schedule=((0.0, float(u0[0]), amplitude),), default_controller="open-loop")
    return uph.simulate(sc, model=p, dt=1e-3, log_rate_hz=100.0), x0, u0


@pytest.mark.parametrize("model", MODELS)
def test_trim_is_an_equilibrium_of_the_plant(model):
    p = uph.params.load(model)
    x0, u0 = trim(p, U)
    f = derivative(0.0, x0, (u0[0], u0[1]), False, p)
    # the boat runs north at U (the physical hull trimmed by theta: x' = u/cos theta) ...
    assert f[0] == pytest.approx(U / math.cos(x0[4]))
    assert np.allclose(f[1:], 0.0, atol=1e-9)  # ... and nothing else moves
    if model == "physical":  # the planing equilibrium of uph.model gives the same thrust
        assert u0[1] == 0.0
        assert u0[0] == pytest.approx(uph.model.equilibrium(p, U).thrust, rel=1e-3)
        return
    assert u0[1] == 0.0 and p.thrust.min < u0[0] < p.thrust.max
    assert u0[0] == pytest.approx(p.resistance.R_1 * U - p.resistance.R_0, rel=1e-9)  # eq (64)


@pytest.mark.parametrize("model", MODELS)
def test_trim_with_the_disturbance_is_a_straight_run(model):
    """The pitching moment trims the pitch (physical) or needs a rudder offset (paper)."""
    p = uph.params.load(model)
    x0, u0 = trim(p, U, disturbance=True)
    f = derivative(0.0, x0, (u0[0], u0[1]), True, p)
    assert np.allclose(f[1:], 0.0, atol=1e-9) and f[0] > 0.0
    assert x0[STATE_NAMES.index("delta")] == u0[1]
    if model == "paper":  # k_c (D_q(u) - D_q(0)) balanced by x_delta P_u sin(delta), eq (39)
        assert x0[4] == 0.0 and u0[1] != 0.0
    else:  # k_p D_q(u) balanced by the pitch stiffness: theta = k_p D_q / K_55
        assert u0[1] == 0.0 and x0[4] != 0.0


@pytest.mark.parametrize("model", MODELS)
def test_jacobian_matches_python_control_linearize(model):
    p = uph.params.load(model)
    x0, u0 = trim(p, U)
    A, B = jacobians(p, x0, u0)
    oracle = ct.linearize(plant_nlsys(p, outputs=STATE_NAMES), x0, u0)  # forward differences
    scale = np.max(np.abs(A))
    # python-control differences forward (step 1e-6): on the planing hull the Savitsky forces
    # curve sharply (d2u'/dtheta2 ~ 2.6e3 at 15 kn), so its u'-by-theta entry is 1.1 % off
    # (-0.12428; central differences converge to -0.122958 from h = 1e-5 down)
    rtol, tol = (1e-5, 1e-6) if model == "paper" else (2e-2, 1e-6)
    assert np.allclose(A, oracle.A, rtol=rtol, atol=tol * scale)
    assert np.allclose(B, oracle.B, rtol=rtol, atol=1e-9)


@pytest.mark.parametrize("model", ["paper"])  # constant added mass, thrust along x
def test_linear_model_has_the_known_entries(model):
    p = uph.params.load(model)
    sys = linearize(p, U)
    M_inv = np.linalg.inv(total_mass_matrix(p))
    t_d = p.rudder.t_d
    assert list(sys.input_labels) == list(INPUT_NAMES)
    assert list(sys.output_labels) == ["u", "psi", "r", "delta"]
    assert list(sys.state_labels) == list(STATE_NAMES)
    i_u, i_d = STATE_NAMES.index("u"), STATE_NAMES.index("delta")
    assert sys.B[i_u, 0] == pytest.approx(M_inv[0, 0], rel=1e-8)  # du'/dT, eq (2)
    assert sys.A[i_d, i_d] == pytest.approx(-1.0 / t_d, rel=1e-8)  # rudder lag, eq (43)
    assert sys.B[i_d, 1] == pytest.approx(1.0 / t_d, rel=1e-8)
    assert np.min(np.abs(np.linalg.eigvals(sys.A) + 1.0 / t_d)) < 1e-6
    assert np.all(np.linalg.eigvals(sys.A).real <= 1e-9)  # no unstable mode on a straight run


# paper only: uph.simulate starts the physical hull at its 10-kn attitude, not at the trim
# of U, so its first seconds are a heave-pitch transient the linear model does not start in
@pytest.mark.parametrize("model", ["paper"])
def test_one_degree_rudder_step_linear_vs_simulator(model):
    p = uph.params.load(model)
    ds, x0, u0 = _rudder_step(p, 1.0 * DEG)
    t = ds.time.values
    lin = linearize(p, U, outputs=("psi", "r", "u"))
    inputs = np.zeros((2, t.size))
    inputs[1] = 1.0 * DEG
    y = ct.forced_response(lin, t, inputs).outputs
    for i, name in enumerate(("psi", "r")):
        sim = ds[name].values
        assert np.max(np.abs(y[i] - sim)) <= 0.05 * np.max(np.abs(sim)), name
        assert sim[-1] > 0.0  # a positive rudder turns the boat to starboard
    assert np.allclose(y[2], 0.0)  # surge: no first-order response ...
    du = [np.max(np.abs(_rudder_step(p, a)[0].u.values - U)) for a in (0.1 * DEG, 0.01 * DEG)]
    assert du[0] / du[1] == pytest.approx(100.0, rel=0.1)  # ... only a quadratic one


def test_nonlinear_system_reproduces_the_simulator():
    p = uph.params.load("paper")
    ds, x0, u0 = _rudder_step(p, 1.0 * DEG)
    t = ds.time.values
    inputs = np.tile(u0[:, None], (1, t.size))
    inputs[1] = 1.0 * DEG
    res = ct.input_output_response(plant_nlsys(p, outputs=("u", "psi", "r")), t, inputs, x0,
                                   solve_ivp_kwargs={"rtol": 1e-9, "atol": 1e-9})
    for i, name in enumerate(("u", "psi", "r")):  # RK45 to 1e-9 vs RK4 at 1 ms
        assert np.allclose(res.outputs[i], ds[name].values, rtol=1e-6, atol=1e-6), name


def test_step_info_on_the_yaw_rate():
    p = uph.params.load("paper")
    x0, u0 = trim(p, U)
    yaw = observable_part(linearize(p, U), outputs=["r"], inputs=["rudder_cmd"])
    assert {"x", "y", "psi"}.isdisjoint(yaw.state_labels) and "r" in yaw.state_labels
    info = ct.step_info(yaw)
    # in the paper model yaw is decoupled from sway: r_ss / delta = x_delta P_u / D_66, eq (39)
    gain = p.rudder.x_delta * u0[0] / p.damping.D_66
    assert info["SteadyStateValue"] == pytest.approx(gain, rel=1e-6)
    assert 0.0 < info["RiseTime"] < info["SettlingTime"] < 20.0
    assert info["Overshoot"] == pytest.approx(0.0, abs=1e-6)  # two real lags: no overshoot


@pytest.mark.parametrize(("call", "names"), [
    (lambda p: linearize(p, -1.0), "u = -1.0 m/s"),
    (lambda p: linearize(p, 100.0), "outside thrust"),
    (lambda p: linearize(p, U, outputs=("speed",)), "output 'speed' unknown"),
    (lambda p: plant_nlsys(p, outputs=()), "outputs"),
    (lambda p: observable_part(linearize(p, U), inputs=["rudder"]), "input 'rudder' unknown"),
])
def test_bad_input_is_one_line_naming_it(call, names):
    with pytest.raises(ParameterError, match=names) as err:
        call(uph.params.load("paper"))
    assert "\n" not in str(err.value)
