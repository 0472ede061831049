"""The simulator (uph.sim): RK4 accuracy and invariants on the plant, the actuator test,
open-loop equilibria, jitted vs interpreted loop, divergence, input validation and the
Dataset contract."""

from __future__ import annotations

import dataclasses
import json
import os
import subprocess
import sys
import textwrap

import numpy as np
import pytest
import xarray as xr
from hypothesis import given, settings
from hypothesis import strategies as st

import uph
from uph.errors import ParameterError, SimulationDiverged
from uph.model import mass_matrix, plant_constants, rudder_rate, total_mass_matrix
from uph.model.plant import DOF
from uph.sim import integrate_plant
from uph.units import DEG

PAPER = uph.params.load("paper")
PHYSICAL = uph.params.load("physical")
# The constant-completion plant with D_q on pitch, as `physical` was before issue 10 gave it
# planing hydrodynamics; the tests below that write out its springs and eq (64) use it.
CONSTANT = {"planing.hydrodynamics": "paper", "disturbance.pitch_coupling": 1.0}
PHYSICAL_CONSTANT = PHYSICAL.replace(CONSTANT)

FORCES_OFF = {
    **{f"damping.D_{i}{i}": 0.0 for i in range(1, 7)},
    **{f"restoring.K_{i}{i}": 0.0 for i in (3, 4, 5)},
    **{f"added_mass.A_{i}{i}": 0.0 for i in range(1, 7)},
    "resistance.R_1": 0.0,
    "resistance.R_0": 0.0,
}
RESTORING_OFF = {f"restoring.K_{i}{i}": 0.0 for i in (3, 4, 5)}
OFFSET_CG = {"hull.x_g": 0.1, "hull.z_g": 0.05}


def kinetic_energy(nu: np.ndarray, M: np.ndarray) -> np.ndarray:
    return 0.5 * np.einsum("ti,ij,tj->t", nu, M, nu)


# ------------------------------------------------------------------- plant invariants

NU0 = [np.array([2.0, 0.5, 0.1, 0.3, 0.2, 0.5]), np.array([0.0, 0.0, 0.0, 0.6, -0.4, 0.2])]


@pytest.mark.parametrize("variant", [{}, OFFSET_CG], ids=["cg-origin", "offset-cg"])
@pytest.mark.parametrize("nu0", NU0, ids=["translating", "spinning"])
def test_torque_free_motion_conserves_kinetic_energy(variant, nu0):
    p = PAPER.replace({**FORCES_OFF, **variant})
    M = mass_matrix(p.hull)
    np.testing.assert_allclose(M, total_mass_matrix(p), rtol=0, atol=0)  # no added mass
    assert np.linalg.eigvalsh(M).min() > 0.0  # the CG-inertia reading keeps M_RB definite
    x0 = np.zeros(13)
    x0[6:12] = nu0
    X = integrate_plant(x0, plant_constants(p), 1e-3, 100_000, every=100)
    assert np.all(np.isfinite(X))
    E = kinetic_energy(X[:, 6:12], M)
    assert np.abs(E / E[0] - 1.0).max() < 1e-6
    assert np.ptp(X[:, 6:12], axis=0).max() > 1e-3  # the velocities did change


def test_offset_cg_changes_linear_but_not_angular_velocity():
    """Euler's equations about the CG do not care where the body origin is (torque-free)."""
    x0 = np.zeros(13)
    x0[6:12] = NU0[0]
    runs = [integrate_plant(x0, plant_constants(PAPER.replace({**FORCES_OFF, **v})), 1e-3,
                            10_000, every=100) for v in ({}, OFFSET_CG)]
    np.testing.assert_allclose(runs[0][:, 9:12], runs[1][:, 9:12], rtol=0, atol=1e-9)
    assert np.abs(runs[0][:, 6:9] - runs[1][:, 6:9]).max() > 1e-2


nu_st = st.tuples(st.floats(0.0, 8.0), *[st.floats(-1.0, 1.0)] * 5)


@pytest.mark.parametrize("variant", [{}, OFFSET_CG], ids=["cg-origin", "offset-cg"])
@settings(max_examples=8, deadline=None)
@given(nu_st)
def test_damping_never_adds_energy(variant, nu0):
    p = PAPER.replace({**RESTORING_OFF, **variant})
    M = total_mass_matrix(p)
    x0 = np.zeros(13)
    x0[6:12] = nu0
    X = integrate_plant(x0, plant_constants(p), 1e-3, 20_000, every=1)
    E = kinetic_energy(X[:, 6:12], M)
    if E[0] == 0.0:
        assert np.all(E == 0.0)
        return
    assert np.diff(E).max() <= 1e-12 * E[0]
    assert E[-1] < E[0]


# ----------------------------------------------------------------- RK4 order of accuracy


@pytest.mark.parametrize(("p", "disturbance"), [(PAPER, False), (PHYSICAL_CONSTANT, True)],
                         ids=["paper", "physical+Dq"])
def test_rk4_converges_with_order_four(p, disturbance):
    pc = plant_constants(p)
    x0 = np.zeros(13)
    x0[2:6] = [0.01, 0.05, 0.02, 0.0]
    x0[6:12] = [5.0, 0.2, 0.1, 0.2, 0.1, 0.1]  # well above the resistance kink at 2 m/s
    x0[12] = 0.01  # rudder inside the linear region: rate 0.011 rad/s < slew 0.175 rad/s
    T = 5.0

    def run(dt):
        return integrate_plant(x0, pc, dt, int(round(T / dt)), thrust=200.0, rudder_cmd=0.0,
                               disturbance=disturbance)

    ref = run(0.000625)
    # the smooth-case premises: no slew limiting, no crossing of u_blend
    rates = np.array([rudder_rate(d, 0.0, pc.t_d, pc.rate_max, pc.delta_max)
                      for d in ref[:, 12]])
    assert np.abs(rates).max() < 0.5 * pc.rate_max
    assert ref[:, 6].min() > p.resistance.u_blend
    dts = np.array([0.02, 0.01, 0.005, 0.0025])
    errors = np.array([np.abs(run(dt)[-1] - ref[-1]).max() for dt in dts])
    slope = np.polyfit(np.log(dts), np.log(errors), 1)[0]
    assert 3.5 <= slope <= 4.5, (slope, errors)


# ------------------------------------------------------------------------ rudder test


def test_rudder_step_respects_slew_and_angle_limits():
    ds = uph.simulate("rudder-step", model="paper", log_rate_hz=1000.0)
    assert ds.attrs["controller"] == "open-loop"
    delta, rate, t = ds.delta.values, ds.delta_rate.values, ds.time.values
    assert np.all(np.abs(rate) <= 10 * DEG + 1e-9)
    assert rate.max() == pytest.approx(10 * DEG)  # the slew limit is active
    assert np.all(np.abs(delta) <= 30 * DEG)
    assert np.all(np.diff(delta) >= 0.0)
    t98 = t[np.argmax(delta >= 0.98 * 30 * DEG)]
    assert delta.max() >= 0.98 * 30 * DEG
    assert t98 == pytest.approx(4.5, abs=0.3)  # Fig. 5a, t_d = 0.9 s (E-C3)


def test_open_loop_rudder_command_beyond_the_limit_is_clipped():
    sc = dataclasses.replace(uph.scenarios.get_scenario("rudder-step"),
                             schedule=((0.0, 0.0, 45.0 * DEG),))
    ds = uph.simulate(sc, duration=6.0)
    np.testing.assert_allclose(ds.delta_cmd.values, 30 * DEG, rtol=1e-15)
    assert np.all(ds.delta.values <= 30 * DEG)
    assert ds.delta.values[-1] > 0.9 * 30 * DEG


# --------------------------------------------------------------------- open-loop runs

U_STEADY = (200.0 + 45.0) / 30.2  # T = R(u) for T = 200 N, eq (64) in m/s


@pytest.mark.parametrize("model", ["paper", "physical"])
def test_straight_run_settles(model):
    ds = uph.simulate("straight-run", model=PAPER if model == "paper" else PHYSICAL_CONSTANT,
                      duration=120.0)
    t, u, theta = ds.time.values, ds.u.values, ds.theta.values
    assert np.all(np.isfinite(ds.eta.values)) and np.all(np.isfinite(ds.nu.values))
    dudt = np.gradient(u, t)
    assert np.abs(dudt[t >= 110.0]).max() < 1e-3
    assert u[-1] == pytest.approx(U_STEADY, rel=1e-6)
    assert u.max() <= U_STEADY * (1 + 1e-9)  # first-order approach, no overshoot
    assert np.ptp(theta[t >= 110.0]) < 1e-9
    # straight: no heading, sway or roll motion without rudder
    assert np.abs(ds.psi.values).max() < 1e-12
    assert np.abs(ds.eta.sel(dof="roll").values).max() < 1e-12


def test_physical_trim_under_the_pitching_moment():
    sc = dataclasses.replace(uph.scenarios.get_scenario("straight-run"), disturbance=True)
    ds = uph.simulate(sc, model=PHYSICAL_CONSTANT, duration=120.0)
    t, theta, u = ds.time.values, ds.theta.values, ds.u.values
    assert u[-1] == pytest.approx(U_STEADY, rel=1e-6)
    assert np.ptp(theta[t >= 110.0]) < 1e-9
    d_q = uph.model.pitching_moment(PHYSICAL_CONSTANT.hull, float(u[-1]))
    assert theta[-1] == pytest.approx(d_q / PHYSICAL_CONSTANT.restoring.K_55, rel=1e-6)
    assert theta[-1] / DEG == pytest.approx(-2.4, abs=0.1)  # notes 2.K: about -2.4 deg
    # D_q acts on pitch only in the physical model: the heading stays put
    assert np.abs(ds.psi.values).max() < 1e-12


# ---------------------------------------------------------------- jit vs interpreted

_NOJIT_SCRIPT = textwrap.dedent("""
    import sys
    import numba
    import numpy as np
    import uph
    assert numba.config.DISABLE_JIT
    ds = uph.simulate("paper-step", controller="pptsmc-2nd", model="paper", duration=0.5,
                      log_rate_hz=1000.0)
    for name in ("eta", "nu", "delta", "thrust", "delta_cmd", "time"):
        np.save(f"{sys.argv[1]}/{name}.npy", ds[name].values)
""")

COMPARED = ("eta", "nu", "delta", "thrust", "delta_cmd", "time")


def test_jitted_loop_matches_interpreted_loop(tmp_path):
    env = {**os.environ, "NUMBA_DISABLE_JIT": "1"}
    subprocess.run([sys.executable, "-c", _NOJIT_SCRIPT, str(tmp_path)], env=env, check=True,
                   timeout=300)
    ds = uph.simulate("paper-step", controller="pptsmc-2nd", model="paper", duration=0.5,
                      log_rate_hz=1000.0)
    for name in COMPARED:
        interpreted = np.load(tmp_path / f"{name}.npy")
        jitted = ds[name].values
        assert interpreted.shape == jitted.shape
        scale = max(np.abs(jitted).max(), 1e-300)
        assert np.abs(interpreted - jitted).max() <= 1e-9 * scale, name


# ----------------------------------------------------------------- divergence, bad input


@pytest.mark.parametrize("overrides", [
    {"restoring.K_55": 0.0, "damping.D_55": 0.0},
    {"limits.tilt_max": 0.5},
], ids=["no-pitch-restoring", "tiny-tilt-limit"])
def test_divergence_raises_with_time_and_state(overrides):
    tilt = PHYSICAL.replace(overrides).limits.tilt_max
    with pytest.raises(SimulationDiverged) as info:
        uph.simulate("paper-porpoising", controller="pptsmc-2nd", model="physical",
                     overrides={**CONSTANT, **overrides}, duration=20.0)
    err = info.value
    assert 0.0 < err.time < 20.0
    assert set(err.state) == {"x", "y", "z", "phi", "theta", "psi", "u", "v", "w", "p", "q",
                              "r", "delta"}
    assert abs(err.state["theta"]) > tilt
    assert all(np.isfinite(v) for v in err.state.values())
    assert "\n" not in str(err) and "paper-porpoising" in str(err)


@pytest.mark.parametrize("dt", [0.0, -1e-3, 0.0100001, 0.02, float("nan")])
def test_bad_step_size(dt):
    with pytest.raises(ParameterError, match=r"dt") as info:
        uph.simulate("paper-step", controller="pptsmc-2nd", dt=dt, duration=1.0)
    assert "\n" not in str(info.value)


def test_largest_step_size_is_accepted():
    ds = uph.simulate("paper-step", controller="tsmc-2nd", dt=0.01, duration=1.0)
    assert ds.attrs["dt_s"] == 0.01
    assert float(ds.time[-1]) == pytest.approx(1.0)
    assert np.all(np.isfinite(ds.nu.values)) and float(ds.u[-1]) > 0.0


@pytest.mark.parametrize(("kwargs", "needle"), [
    ({"scenario": "paper-storm"}, "paper-storm"),
    ({"scenario": "paper-step", "controller": "lqr"}, "lqr"),
    ({"scenario": "paper-step", "model": "wavy"}, "wavy"),
])
def test_unknown_ids(kwargs, needle):
    with pytest.raises(ParameterError) as info:
        uph.simulate(**kwargs, duration=1.0)
    msg = str(info.value)
    assert needle in msg and "allowed" in msg and "\n" not in msg


# ------------------------------------------------------------------- Dataset contract

CONTRACT_VARS = ("u", "u_ref", "psi", "psi_ref", "heading_error", "theta", "q", "r", "delta",
                 "delta_cmd", "thrust", "sigma_u", "sigma_r", "rho", "eta", "nu")


@pytest.fixture(scope="module")
def short_run():
    return uph.simulate("paper-porpoising", controller="pptsmc-2nd", model="paper",
                        duration=5.0)


def test_dataset_contract(short_run):
    ds = short_run
    for name in CONTRACT_VARS:
        assert name in ds.data_vars, name
        assert ds[name].dims[0] == "time"
    assert ds.eta.dims == ("time", "dof") and ds.nu.dims == ("time", "dof")
    assert list(ds.dof.values) == list(DOF)
    t = ds.time.values
    assert t[0] == 0.0 and t[-1] == pytest.approx(5.0)
    np.testing.assert_allclose(np.diff(t), 0.01)
    # the scalar variables agree with the full state
    np.testing.assert_array_equal(ds.u.values, ds.nu.sel(dof="surge").values)
    np.testing.assert_array_equal(ds.psi.values, ds.eta.sel(dof="yaw").values)
    np.testing.assert_array_equal(ds.theta.values, ds.eta.sel(dof="pitch").values)
    np.testing.assert_array_equal(ds.q.values, ds.nu.sel(dof="pitch").values)
    np.testing.assert_array_equal(ds.r.values, ds.nu.sel(dof="yaw").values)
    attrs = ds.attrs
    assert attrs["scenario"] == "paper-porpoising"
    assert attrs["controller"] == "pptsmc-2nd"
    assert attrs["model"] == "paper"
    assert attrs["dt_s"] == 1e-3
    assert attrs["uph_version"] == uph.__version__
    params = json.loads(attrs["params"])
    assert params == json.loads(json.dumps(PAPER.to_dict()))
    assert params["rudder"]["t_d"] == 0.9


def test_dataset_netcdf_round_trip(short_run, tmp_path):
    path = tmp_path / "run.nc"
    short_run.to_netcdf(path, engine="scipy")
    with xr.open_dataset(path, engine="scipy") as back:
        back = back.load()
    xr.testing.assert_identical(back, short_run)
    assert json.loads(back.attrs["params"]) == json.loads(short_run.attrs["params"])


def test_runs_are_deterministic(short_run):
    again = uph.simulate("paper-porpoising", controller="pptsmc-2nd", model="paper",
                         duration=5.0)
    xr.testing.assert_identical(again, short_run)
    for name in again.data_vars:
        np.testing.assert_array_equal(again[name].values, short_run[name].values)


# ------------------------------------------------------------------ rudder dead time


@pytest.mark.parametrize("dead_time", [0.05, 0.3])
def test_rudder_dead_time_delays_a_rudder_step_exactly(dead_time):
    # the same open-loop run with and without the dead time: the rudder angle with it is
    # the one without it, shifted by exactly dead_time (a pure transport delay before the
    # lag and the slew limit), and zero before
    base = uph.simulate("rudder-step", duration=6.0, log_rate_hz=1000.0)
    late = uph.simulate("rudder-step", duration=6.0, log_rate_hz=1000.0,
                        overrides={"rudder.dead_time": dead_time})
    n = int(round(dead_time / 1e-3))
    assert np.all(late.delta.values[: n + 1] == 0.0)
    np.testing.assert_allclose(late.delta.values[n:], base.delta.values[: base.time.size - n],
                               rtol=0, atol=1e-12)
    # the command is logged when the controller gives it, not when the actuator sees it
    np.testing.assert_array_equal(late.delta_cmd.values, base.delta_cmd.values)


def test_dead_time_is_a_boat_key_with_a_default():
    assert uph.params.load("paper").rudder.dead_time == 0.0
    p = uph.params.load("paper", {"rudder.dead_time": 0.2})
    assert p.rudder.dead_time == pytest.approx(0.2)
    with pytest.raises(ParameterError, match=r"rudder.dead_time = -1: allowed range \[0, 10\]"):
        uph.params.load("paper", {"rudder.dead_time": -1})


# ------------------------------------------------------- errors computed by the loop


def test_loop_errors_match_the_builtin_controllers_own():
    # the loop computes wrap(psi_ref - psi) and u_ref - u for every controller; for a
    # built-in at its tick rate they equal the autopilot's own diagnostics
    from uph.sim.simulate import _run

    run = _run("paper-step", "ptsmc-2nd", "paper", 1e-3, None, 5.0, 100.0)
    ds = uph.simulate("paper-step", controller="ptsmc-2nd", duration=5.0)
    i = uph.control.autopilot.DIAG_NAMES.index("heading_error")
    np.testing.assert_allclose(ds.heading_error.values, run.logs.diag[: run.n_logged, i],
                               rtol=0, atol=1e-15)
    np.testing.assert_allclose(ds.surge_error.values, ds.u_ref.values - ds.u.values)
