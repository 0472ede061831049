"""Gymnasium environments: the API contract, the plant they integrate, seeding, bad input."""

from __future__ import annotations

import math
import subprocess
import sys
import tomllib
import warnings
from pathlib import Path

import numpy as np
import pytest

gymnasium = pytest.importorskip("gymnasium")

import uph.envs  # noqa: E402
from uph.errors import ParameterError  # noqa: E402
from uph.model.plant import plant_constants  # noqa: E402
from uph.sim.integrators import integrate_plant  # noqa: E402
from uph.units import DEG, KNOT  # noqa: E402

IDS = ("uph/HeadingControl-v0", "uph/PlaningHull-v0")
ROOT = Path(__file__).resolve().parents[1]


@pytest.mark.parametrize("env_id", IDS)
def test_env_checker_passes(env_id):
    from gymnasium.utils.env_checker import check_env

    env = gymnasium.make(env_id, duration=2.0)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")  # unbounded observation entries are warned about
        check_env(env.unwrapped, skip_render_check=True)
    assert env.observation_space.shape == (len(uph.envs.OBSERVATION),)
    assert env.action_space.shape == ((1,) if "Heading" in env_id else (2,))


def _episode(env, seed, actions_seed=5):
    obs, info = env.reset(seed=seed)
    env.action_space.seed(actions_seed)
    rows, rewards, done = [obs], [], False
    while not done:
        obs, r, term, trunc, info = env.step(env.action_space.sample())
        rows.append(obs)
        rewards.append(r)
        done = term or trunc
    return np.array(rows), np.array(rewards)


def test_same_seed_same_episode_and_randomized_boats_differ():
    env = gymnasium.make("uph/HeadingControl-v0", randomize=True, duration=3.0)
    obs_a, rew_a = _episode(env, seed=11)
    params_a = env.unwrapped.params
    obs_b, rew_b = _episode(env, seed=11)
    assert np.array_equal(obs_a, obs_b) and np.array_equal(rew_a, rew_b)
    assert env.unwrapped.params == params_a
    _episode(env, seed=12)
    assert env.unwrapped.params.rudder.t_d != params_a.rudder.t_d
    assert 0.5 <= params_a.rudder.t_d <= 1.8
    assert 5.0 * DEG <= params_a.rudder.rate_max <= 20.0 * DEG
    assert len(obs_a) == 3.0 * 50 + 1  # reset + 150 steps at the default 50 Hz


def test_planing_hull_integrates_the_same_plant_as_uph():
    """Held actions: the state equals the open-loop RK4 integration of the plant, bit for bit."""
    env = gymnasium.make("uph/PlaningHull-v0", scenario="straight-run", duration=4.0)
    env.reset(seed=0)
    p = env.unwrapped.params
    action = np.array([-0.6, 0.02], dtype=np.float32)
    for _ in range(200):
        _, _, term, trunc, info = env.step(action)
    assert trunc and not term and info["time"] == pytest.approx(4.0)
    thrust = (1.0 + float(action[0])) / 2.0 * p.thrust.max
    assert info["thrust"] == pytest.approx(thrust, rel=1e-12)
    x0 = np.zeros(13)
    ref = integrate_plant(x0, plant_constants(p), 1e-3, 4000, thrust=info["thrust"],
                          rudder_cmd=info["rudder_cmd"])[-1]
    assert np.array_equal(env.unwrapped.state, ref)


def test_heading_env_surge_law_holds_the_reference_speed():
    env = gymnasium.make("uph/HeadingControl-v0", scenario="paper-step", duration=20.0)
    obs, _ = env.reset(seed=0)
    assert obs[0] == pytest.approx(30.0 * DEG) and obs[5] == pytest.approx(15.0 * KNOT)
    zero = np.zeros(1, dtype=np.float32)
    done = False
    while not done:
        obs, _, term, trunc, _ = env.step(zero)
        done = term or trunc
    assert abs(obs[3]) < 0.02 * 15.0 * KNOT  # surge error inside the 2 % band
    assert obs[7] == 0.0 and obs[0] == pytest.approx(30.0 * DEG, abs=1e-3)


def test_reward_is_minus_error_and_effort_times_step():
    env = gymnasium.make("uph/HeadingControl-v0", duration=1.0, effort_weight=0.5)
    env.reset(seed=0)
    h = 1.0 / 50.0
    for a in (0.0, 0.4, -1.0):
        obs, r, *_ = env.step(np.array([a], dtype=np.float32))
        assert r == pytest.approx(-(abs(float(obs[0])) + 0.5 * a * a) * h, rel=1e-6)


def test_divergence_terminates_with_the_worst_case_rest_of_episode():
    env = gymnasium.make("uph/PlaningHull-v0", duration=2.0)
    x0 = np.zeros(13)
    x0[4] = 1.2  # pitch beyond limits.tilt_max = 60 deg
    env.reset(seed=0, options={"state": x0})
    obs, r, term, trunc, info = env.step(np.zeros(2, dtype=np.float32))
    assert term and not trunc and "tilt" in info["diverged"]
    assert r == pytest.approx(-math.pi * (2.0 - 0.001))
    assert env.observation_space.contains(obs)
    with pytest.raises(RuntimeError, match="reset"):
        env.step(np.zeros(2, dtype=np.float32))


@pytest.mark.parametrize("action", [[1.5], [-1.01], [np.nan], [0.1, 0.2], "left", None])
def test_action_outside_the_space_is_refused_like_gymnasium(action):
    env = gymnasium.make("uph/HeadingControl-v0", duration=1.0)
    env.reset(seed=0)
    with pytest.raises(AssertionError, match="invalid"):
        env.step(action)


@pytest.mark.parametrize(("kwargs", "names"), [
    ({"contrl_rate_hz": 50}, "'contrl_rate_hz'.*did you mean 'control_rate_hz'"),
    ({"control_rate_hz": 30.0}, "control_rate_hz = 30 Hz"),
    ({"control_rate_hz": -1.0}, "control_rate_hz"),
    ({"dt": 0.5}, "dt = 0.5 s: allowed range"),
    ({"scenario": "paper-stpe"}, "scenario 'paper-stpe' unknown"),
    ({"model": "boat"}, "model 'boat' unknown"),
    ({"randomize": {"rudder.t_d": {"uniform": [2.0, 1.0]}}}, "randomize: vary 'rudder.t_d'"),
    ({"randomize": {"hull.mass": {"uniform": [1.0, 2.0]}}}, "unknown parameter key"),
    ({"randomize": "yes"}, "randomize = 'yes'"),
    ({"effort_weight": -1.0}, "effort_weight = -1"),
    ({"duration": 0.0}, "duration = 0 s"),
    ({"surge_controller": "pid"}, "surge_controller = 'pid'"),
    ({"overrides": {"rudder.t_d": -1.0}}, "rudder.t_d"),
])
def test_bad_make_kwarg_is_one_line_naming_it(kwargs, names):
    with pytest.raises(ParameterError, match=names) as err:
        gymnasium.make("uph/HeadingControl-v0", **kwargs)
    assert "\n" not in str(err.value)


def test_fresh_interpreter_makes_the_env_by_module_prefix():
    code = ("import gymnasium; env = gymnasium.make('uph.envs:uph/HeadingControl-v0'); "
            "print(env.reset(seed=0)[0].shape)")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                         check=True, cwd=ROOT)
    assert out.stdout.strip() == "(8,)"


def test_entry_point_names_register_envs():
    doc = tomllib.loads((ROOT / "pyproject.toml").read_text())
    target = doc["project"]["entry-points"]["gymnasium.envs"]["uph"]
    module, _, attr = target.partition(":")
    assert (module, attr) == ("uph.envs", "register_envs")
    assert getattr(uph.envs, attr) is uph.envs.register_envs
    uph.envs.register_envs()  # a second registration is a no-op
    assert set(IDS) <= set(gymnasium.registry)


def test_installed_metadata_declares_the_entry_point():
    from importlib.metadata import entry_points

    found = [e for e in entry_points(group="gymnasium.envs") if e.name == "uph"]
    if not found:
        pytest.skip("uph is installed without this tree's metadata (reinstall it)")
    assert found[0].load() is uph.envs.register_envs
