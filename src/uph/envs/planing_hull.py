"""Gymnasium environments of the planing hull: the compiled plant behind ``step``.

Two environments, registered by :func:`uph.envs.register_envs`:

``uph/HeadingControl-v0``
    The agent steers: action = rudder command a in [-1, 1] (times delta_max); the thrust
    comes from the built-in surge law (``surge_controller``, default ``ptsmc-2nd``: the
    surge PTSMC (29)) running at the controller's own rate (1 kHz).
``uph/PlaningHull-v0``
    The agent steers and drives: action = (thrust a_T, rudder a_r) in [-1, 1]^2; thrust =
    T_min + (a_T + 1)/2 (T_max - T_min).

Each ``step`` holds the action for 1/``control_rate_hz`` s and integrates the plant of
:mod:`uph.model.plant` by RK4 at ``dt`` in one compiled call (:func:`uph.sim.stepper.advance`).

Observation (float32, :data:`OBSERVATION`): heading error e = wrap(psi_d - psi) [rad], its
rate e' = psi_d' - psi' [rad/s], rudder angle delta [rad], surge error e_u = u_d - u [m/s],
u [m/s], u_d [m/s], psi_d [rad], time to go [s].

Reward of a step of length h = 1/control_rate_hz, with e and e_u at its end::

    r = -(|e| + surge_weight |e_u| + effort_weight a_r^2) h

so the return is minus the IAE of the heading [rad s] plus the weighted surge IAE and rudder
effort. ``surge_weight`` is 0 for HeadingControl and 0.1 rad s/m for PlaningHull by default.

Episodes are truncated at the scenario's duration (or ``duration``). A run that diverges
(non-finite state, or roll/pitch beyond ``limits.tilt_max``) is terminated, with the extra
reward -pi (time to go): the largest heading error for the rest of the episode, so ending an
episode early never pays.
"""

from __future__ import annotations

import difflib
import math
from typing import Any, ClassVar

import gymnasium
import numpy as np
from gymnasium import spaces

from uph.control import autopilot
from uph.control.registry import PAPER_CONTROLLERS, controller_constants
from uph.errors import ParameterError
from uph.model.plant import N_STATE, plant_constants
from uph.params import Params
from uph.scenarios.registry import SCENARIOS, Scenario, get_scenario
from uph.sim import DT_MAX, MODELS, resolve_params
from uph.sim.stepper import (
    N_OBS,
    OBS_NAMES,
    OUT_THRUST,
    STATUS_NONFINITE,
    STATUS_OK,
    Work,
    advance,
    bound_overload,
    observe,
)
from uph.studies.study import Distribution, parse_study

OBSERVATION = OBS_NAMES
"""Names of the observation vector's entries, in order."""

DEFAULT_RANDOMIZATION: dict[str, dict[str, Any]] = {
    "rudder.t_d": {"uniform": [0.5, 1.8]},
    "rudder.rate_max": {"loguniform": [5.0, 20.0]},
}
"""What ``randomize=True`` draws at every reset (study ``[vary]`` form, ``uph list`` units):
the rudder lag and slew rate of the README's example study."""

_COMMON: dict[str, Any] = {
    "scenario": "paper-step",
    "model": "paper",
    "control_rate_hz": 50.0,
    "randomize": None,
    "duration": None,
    "dt": 1e-3,
    "overrides": None,
    "effort_weight": 0.1,
}


class PlaningHullEnv(gymnasium.Env):  # type: ignore[type-arg]
    """``uph/PlaningHull-v0``: thrust and rudder from the agent (see the module docstring).

    Parameters
    ----------
    scenario : str or Scenario
        References, disturbance, duration and initial speed (``uph list``); default
        ``paper-step``.
    model : str or Params
        ``"paper"``, ``"physical"`` or a parameter set; default ``"paper"``.
    control_rate_hz : float
        Agent steps per simulated second; 1/(rate dt) must be a whole number of RK4 steps.
    randomize : None, bool or dict
        Boat parameters drawn at every reset, as a study's ``[vary]`` table
        (``{"rudder.t_d": {"uniform": [0.5, 1.8]}, ...}``, ``uph list`` units), from the
        environment's seeded generator in key order; ``True`` means
        :data:`DEFAULT_RANDOMIZATION`. Needs ``model`` to be a model id.
    duration : float, optional
        Episode length [s]; the scenario's by default.
    dt : float
        RK4 step [s], default 1 ms.
    overrides : dict, optional
        Fixed parameter changes (dotted keys, ``uph list`` units).
    effort_weight : float
        lambda of the reward [rad] (>= 0).
    surge_weight : float
        Weight of |e_u| in the reward [rad s/m] (>= 0).
    render_mode : None
        No rendering.

    Raises
    ------
    ParameterError
        One line naming a bad or unknown option.
    """

    metadata = {"render_modes": []}  # gymnasium's class attribute: no rendering
    env_id: ClassVar[str] = "uph/PlaningHull-v0"
    agent_thrust: ClassVar[bool] = True
    defaults: ClassVar[dict[str, Any]] = {**_COMMON, "surge_weight": 0.1}

    def __init__(self, render_mode: str | None = None, **options: Any) -> None:
        if render_mode is not None:
            raise ParameterError(f"{self.env_id}: render_mode = {render_mode!r}: no render "
                                 "modes (allowed: None)")
        cfg = self._options(options)
        self.options = cfg
        sc = get_scenario(cfg["scenario"]) if isinstance(cfg["scenario"], str) else \
            cfg["scenario"]
        if not isinstance(sc, Scenario):
            raise ParameterError(f"{self.env_id}: scenario = {sc!r}: expected a scenario id "
                                 f"({', '.join(SCENARIOS)}) or a Scenario")
        self.scenario = sc
        model = cfg["model"]
        if not isinstance(model, str | Params):
            raise ParameterError(f"{self.env_id}: model = {model!r}: expected a model id "
                                 f"({', '.join(MODELS)}) or a Params")
        self.base_params = resolve_params(model, cfg["overrides"])
        self.params = self.base_params
        self._vary = self._randomization(cfg["randomize"], model, sc)

        dt = _number(self.env_id, "dt", cfg["dt"])
        if not 0.0 < dt <= DT_MAX:
            raise ParameterError(f"{self.env_id}: dt = {dt:g} s: allowed range (0, "
                                 f"{DT_MAX:g}] s")
        rate = _number(self.env_id, "control_rate_hz", cfg["control_rate_hz"])
        n_sub = round(1.0 / (rate * dt)) if rate > 0.0 else 0
        if not (rate > 0.0 and n_sub >= 1 and abs(n_sub * rate * dt - 1.0) < 1e-9):
            raise ParameterError(
                f"{self.env_id}: control_rate_hz = {rate:g} Hz: must be 1/dt = {1 / dt:g} Hz "
                "divided by a whole number (e.g. 50, 100)")
        T = sc.duration_s if cfg["duration"] is None else _number(
            self.env_id, "duration", cfg["duration"])
        n_steps = round(T * rate)
        if not (T > 0.0 and 1 <= n_steps <= 100_000_000):
            raise ParameterError(f"{self.env_id}: duration = {T:g} s: must be positive and "
                                 "at least one agent step")
        for key in ("effort_weight", "surge_weight"):
            weight = _number(self.env_id, key, cfg[key])
            if not weight >= 0.0:
                raise ParameterError(f"{self.env_id}: {key} = {weight:g}: must be >= 0")
        self.effort_weight = float(cfg["effort_weight"])
        self.surge_weight = float(cfg["surge_weight"])
        self.dt = dt
        self.control_rate_hz = rate
        self.n_sub = n_sub
        self.max_steps = n_steps
        self.horizon = n_steps * n_sub * dt
        self._h = n_sub * dt
        self._dist = float(sc.disturbance)
        self._rc = sc.reference_constants()
        self._work = Work()
        self._x = np.zeros(N_STATE)
        self._cstate = np.zeros(autopilot.N_STATE)
        self._k = 0
        self._n = 0
        self._done = False
        self._constants(self.params)

        p = self.params
        n_act = 2 if self.agent_thrust else 1
        self.action_space = spaces.Box(-1.0, 1.0, shape=(n_act,), dtype=np.float32)
        low = np.full(N_OBS, -np.inf, dtype=np.float32)
        high = np.full(N_OBS, np.inf, dtype=np.float32)
        low[0], high[0] = -math.pi, math.pi
        low[N_OBS - 1], high[N_OBS - 1] = 0.0, self.horizon
        self.observation_space = spaces.Box(low, high, dtype=np.float32)
        self._act_shape = (n_act,)
        self._delta_max = p.rudder.delta_max
        w = self._work
        self._advance = bound_overload(
            advance, self._x, 0, 0, dt, 0.0, 0.0, not self.agent_thrust, self._ctrl_every,
            self._dist, self.horizon, self._pc, self._cc, self._rc, self._cstate, w.scratch,
            w.meas, w.ref, w.cmd, w.new_state, w.diag, w.out, w.env)

    # ------------------------------------------------------------------ options

    @classmethod
    def _options(cls, options: dict[str, Any]) -> dict[str, Any]:
        unknown = [k for k in options if k not in cls.defaults]
        if unknown:
            near = difflib.get_close_matches(unknown[0], cls.defaults, n=1)
            hint = f"; did you mean '{near[0]}'?" if near else ""
            raise ParameterError(f"{cls.env_id}: unknown option '{unknown[0]}' (allowed: "
                                 f"{', '.join(cls.defaults)}){hint}")
        return {**cls.defaults, **options}

    def _randomization(self, randomize: Any, model: Any, sc: Scenario
                       ) -> tuple[tuple[str, Distribution], ...]:
        if randomize is None or randomize is False:
            return ()
        table = DEFAULT_RANDOMIZATION if randomize is True else randomize
        if not isinstance(table, dict):
            raise ParameterError(f"{self.env_id}: randomize = {randomize!r}: expected True, "
                                 "None or a [vary] table {key: {uniform = [lo, hi]}, ...}")
        if not isinstance(model, str):
            raise ParameterError(f"{self.env_id}: randomize needs model to be a model id "
                                 f"({', '.join(MODELS)}); put a Params' changes in overrides")
        try:
            # a study validates the [vary] table: each key at its centre and extremes (the
            # scenario only matters for its duration check, so an unregistered one is fine)
            study = parse_study({"scenario": sc.id if sc.id in SCENARIOS else "paper-step",
                                 "model": model, "controllers": ["ptsmc-2nd"], "samples": 1,
                                 "vary": table})
        except ParameterError as exc:
            raise ParameterError(f"{self.env_id}: randomize: {exc}") from None
        return study.vary

    def _constants(self, p: Params) -> None:
        self.params = p
        self._pc = plant_constants(p)
        self._cc = self._controller_constants(p)
        self._ctrl_every = max(1, round(1.0 / (p.controller.rate_hz * self.dt)))

    def _controller_constants(self, p: Params) -> autopilot.ControllerConstants:
        return controller_constants("open-loop", p)

    # ------------------------------------------------------------------ the API

    @property
    def state(self) -> np.ndarray:
        """A copy of the plant state (13,): eta, nu, delta (SI), as in :mod:`uph.model.plant`."""
        return self._x.copy()

    @property
    def time(self) -> float:
        """Simulated time [s]."""
        return self._k * self.dt

    def reset(self, *, seed: int | None = None, options: dict[str, Any] | None = None
              ) -> tuple[np.ndarray, dict[str, Any]]:
        """Start an episode (the boat redrawn if randomized).

        Parameters
        ----------
        seed : int, optional
            Seeds the generator the randomized parameters are drawn from.
        options : dict, optional
            ``{"state": x0}``: start from plant state x0 (13,) instead of the scenario's
            (at rest but for u = the scenario's u0).
        """
        super().reset(seed=seed)
        x0 = None
        for key, value in (options or {}).items():
            if key != "state":
                raise ParameterError(f"{self.env_id}: reset option '{key}' unknown "
                                     "(allowed: state)")
            x0 = np.asarray(value, dtype=float)
            if x0.shape != (N_STATE,) or not np.all(np.isfinite(x0)):
                raise ParameterError(f"{self.env_id}: reset option state: expected "
                                     f"{N_STATE} finite numbers (eta, nu, delta)")
        if self._vary:
            values: dict[str, float | str] = {key: dist.draw(self.np_random)
                                              for key, dist in self._vary}
            self._constants(self.base_params.replace(values))
        self._x[:] = 0.0
        self._x[6] = self.scenario.u0
        if x0 is not None:
            self._x[:] = x0
        autopilot.initial_state(self._cstate)
        self._k = 0
        self._n = 0
        self._done = False
        w = self._work
        observe(self._x, 0.0, self.horizon, self._rc, w.ref, w.out)
        info: dict[str, Any] = {"time": 0.0}
        if self._vary:
            info["params"] = values
        return w.out[:N_OBS].astype(np.float32), info

    def _commands(self, a: list[float]) -> tuple[float, float]:
        """(thrust [N], rudder command [rad]) of a valid action ``a``."""
        pc = self._pc
        thrust = pc.thrust_min + 0.5 * (a[0] + 1.0) * (pc.thrust_max - pc.thrust_min)
        return thrust, a[1] * pc.delta_max

    def step(self, action: Any) -> tuple[np.ndarray, float, bool, bool, dict[str, Any]]:
        """Hold ``action`` for 1/control_rate_hz s; return (obs, reward, terminated,
        truncated, info).

        Parameters
        ----------
        action : array_like
            In the action space: (rudder,) or (thrust, rudder), each in [-1, 1].
        """
        try:
            a = np.asarray(action, dtype=np.float64).tolist()
            ok = np.shape(action) == self._act_shape and all(-1.0 <= v <= 1.0 for v in a)
        except (TypeError, ValueError):
            ok = False
        if not ok:  # what gymnasium's own environments raise for an action outside the space
            raise AssertionError(f"{action!r} ({type(action)}) invalid")
        if self._done:
            raise RuntimeError(f"{self.env_id}: step() after the episode ended; call reset()")
        thrust, rudder = self._commands(a)
        w = self._work
        status, done = self._advance(self._x, self._k, self.n_sub, self.dt, thrust, rudder,
                               not self.agent_thrust, self._ctrl_every, self._dist,
                               self.horizon, self._pc, self._cc, self._rc, self._cstate,
                               w.scratch, w.meas, w.ref, w.cmd, w.new_state, w.diag, w.out,
                               w.env)
        out = w.out
        self._k += done
        self._n += 1
        a_r = a[-1]
        terminated = status != STATUS_OK
        if terminated:
            reward = -math.pi * (self.horizon - self._k * self.dt)
            obs = np.nan_to_num(out[:N_OBS], nan=0.0, posinf=0.0, neginf=0.0)
            obs[0] = math.pi if status == STATUS_NONFINITE else obs[0]
            obs = obs.astype(np.float32)
        else:
            reward = -(abs(out[0]) + self.surge_weight * abs(out[3])
                       + self.effort_weight * a_r * a_r) * self._h
            obs = out[:N_OBS].astype(np.float32)
        truncated = not terminated and self._n >= self.max_steps
        self._done = terminated or truncated
        info: dict[str, Any] = {"time": self._k * self.dt,
                                "thrust": float(out[OUT_THRUST]), "rudder_cmd": rudder}
        if terminated:
            info["diverged"] = ("non-finite state" if status == STATUS_NONFINITE
                                else "roll or pitch beyond limits.tilt_max")
        return obs, float(reward), terminated, truncated, info


class HeadingControlEnv(PlaningHullEnv):
    """``uph/HeadingControl-v0``: rudder from the agent, thrust from the surge law.

    Takes the options of :class:`PlaningHullEnv` plus ``surge_controller`` (a paper
    controller id whose surge law gives the thrust; default ``ptsmc-2nd``); ``surge_weight``
    defaults to 0.
    """

    env_id: ClassVar[str] = "uph/HeadingControl-v0"
    agent_thrust: ClassVar[bool] = False
    defaults: ClassVar[dict[str, Any]] = {**_COMMON, "surge_weight": 0.0,
                                          "surge_controller": "ptsmc-2nd"}

    def __init__(self, render_mode: str | None = None, **options: Any) -> None:
        ctrl = options.get("surge_controller", self.defaults["surge_controller"])
        if ctrl not in PAPER_CONTROLLERS:
            raise ParameterError(f"{self.env_id}: surge_controller = {ctrl!r} unknown "
                                 f"(allowed: {', '.join(PAPER_CONTROLLERS)})")
        self._surge_id = ctrl
        super().__init__(render_mode, **options)

    def _controller_constants(self, p: Params) -> autopilot.ControllerConstants:
        return controller_constants(self._surge_id, p)

    def _commands(self, a: list[float]) -> tuple[float, float]:
        return 0.0, a[0] * self._pc.delta_max


def _number(env_id: str, key: str, value: Any) -> float:
    if isinstance(value, bool) or not isinstance(value, int | float) or not math.isfinite(
            value):
        raise ParameterError(f"{env_id}: {key} = {value!r}: expected a finite number")
    return float(value)
