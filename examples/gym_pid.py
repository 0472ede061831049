"""Drive ``uph/HeadingControl-v0`` with a PID heading policy and print the episode's ITAE.

    pip install "uph[gym]"
    python examples/gym_pid.py

The policy sees only the observation vector (heading error e and its rate e', both SI) and
commands the rudder; the environment's surge law holds 15 kn. The gains come from the boat's
first-order yaw model (``uph.model.nomoto.yaw_design_model``): the ``paper`` boat's yaw time
constant T = I_z/N = 0.03 s is far below the rudder lag t_d = 0.9 s, so its heading answers
the rudder as K/(s (t_d s + 1)), K = x_delta T_15/N the turn rate per radian of rudder
(T_15 = R(15 kn) of eq (64), the straight-run thrust). KD = KP t_d puts the PD zero on the
lag, KP = w_c/K closes the loop at w_c = 0.5/t_d (the baselines' budget) and KI = KP w_c/10
(Fossen's T_i = 10/w_n).
"""

from __future__ import annotations

import gymnasium
import numpy as np

import uph.envs  # noqa: F401  (registers the uph environments)
from uph.model.nomoto import yaw_design_model
from uph.params import Params
from uph.units import DEG, KNOT

SPEED = 15.0 * KNOT
"""The speed the environment's surge law holds [m/s]."""
I_BAND = 2.0 * DEG
"""Anti-windup: the integral runs only while |e| is below this [rad]."""


def pid_gains(p: Params, kappa: float = 0.5) -> tuple[float, float, float]:
    """(KP, KI, KD): rudder [rad] per rad of error, per rad s of its integral, per rad/s of
    its rate, by the rule of the module docstring."""
    yaw = yaw_design_model(p)
    K = yaw.x_delta * (p.resistance.R_1 * SPEED - p.resistance.R_0) / yaw.N
    w_c = kappa / p.rudder.t_d
    KP = w_c / K
    return KP, KP * w_c / 10.0, KP * p.rudder.t_d


def main(duration: float = 30.0, seed: int = 0) -> dict[str, float]:
    """Run one episode of ``paper-step`` lasting ``duration`` s, reset with ``seed``.

    Returns its ITAE [deg s], return, max |e| [deg] and whether it diverged (1.0).
    """
    env = gymnasium.make("uph/HeadingControl-v0", scenario="paper-step", model="paper",
                         duration=duration)
    obs, _ = env.reset(seed=seed)
    h = 1.0 / env.unwrapped.control_rate_hz
    delta_max = env.unwrapped.params.rudder.delta_max
    KP, KI, KD = pid_gains(env.unwrapped.params)
    integral = itae = ret = max_e = t = 0.0
    done = False
    while not done:
        e, de = float(obs[0]), float(obs[1])
        if abs(e) < I_BAND:
            integral += e * h
        rudder = KP * e + KI * integral + KD * de
        action = np.array([np.clip(rudder / delta_max, -1.0, 1.0)], dtype=np.float32)
        obs, reward, terminated, truncated, _ = env.step(action)
        done = terminated or truncated
        t += h
        itae += t * abs(float(obs[0])) * h  # rectangle rule at the agent's rate
        max_e = max(max_e, abs(float(obs[0])))
        ret += reward
    env.close()
    result = {"itae_deg_s": itae / DEG, "return": ret, "max_abs_error_deg": max_e / DEG,
              "diverged": float(terminated)}
    print(f"PID on uph/HeadingControl-v0 (paper-step, {duration:g} s): "
          f"ITAE = {result['itae_deg_s']:.2f} deg s, return = {ret:.3f}")
    return result


if __name__ == "__main__":
    main()
