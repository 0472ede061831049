"""Run a scenario with a controller on a model and return a labelled xarray.Dataset."""

from __future__ import annotations

import json
import math
from dataclasses import dataclass
from typing import Any

import numpy as np
import xarray as xr

from uph.control import autopilot
from uph.control.registry import controller_constants, get_spec
from uph.errors import ParameterError, SimulationDiverged
from uph.model.plant import DOF, ETA_NAMES, N_STATE, NU_NAMES, plant_constants
from uph.params import NAMED_SETS, Params, load
from uph.scenarios.registry import Scenario, get_scenario
from uph.sim.loop import STATUS_NONFINITE, STATUS_OK, LogBuffers, run_loop
from uph.sim.summary import ACC_NAMES, new_accumulators
from uph.units import DEG

MODELS = NAMED_SETS
"""Model ids: each names the parameter set that defines it."""

SETTLING_FRACTION = 0.02
"""Settling band: 2 % of the step (python-control's convention)."""

DT_MAX = 0.01
"""Largest accepted step [s]: above it RK4 misses the rudder lag and the 1 kHz controller."""


def resolve_params(model: str | Params, overrides: dict[str, float | str] | None = None
                   ) -> Params:
    """The parameter set of a model id (or a Params object as it is), with overrides."""
    if isinstance(model, Params):
        p = model
    elif model in MODELS:
        p = load(model)
    else:
        raise ParameterError(f"model '{model}' unknown (allowed: {', '.join(MODELS)})")
    return p.replace(overrides) if overrides else p


def step_counts(duration: float, dt: float, rate_hz: float, log_rate_hz: float
                ) -> tuple[int, int, int]:
    """(n_steps, ctrl_every, log_every) for a run, validated."""
    if not (math.isfinite(dt) and 0.0 < dt <= DT_MAX):
        raise ParameterError(f"dt = {dt:g} s: allowed range (0, {DT_MAX:g}] s")
    if not (math.isfinite(duration) and duration > 0.0):
        raise ParameterError(f"duration = {duration:g} s: must be positive")
    n_steps = int(round(duration / dt))
    if n_steps > 2_000_000_000 or n_steps < 1:
        raise ParameterError(f"duration/dt = {duration / dt:g} steps: allowed range [1, 2e9]")
    ctrl_every = max(1, int(round(1.0 / (rate_hz * dt))))
    log_every = max(1, int(round(1.0 / (log_rate_hz * dt))))
    return n_steps, ctrl_every, log_every


def simulate(scenario: str | Scenario, controller: str | None = None,
             model: str | Params = "paper", dt: float = 1e-3,
             overrides: dict[str, float | str] | None = None, duration: float | None = None,
             log_rate_hz: float = 100.0) -> xr.Dataset:
    """Simulate one run.

    Parameters
    ----------
    scenario : str or Scenario
        A registered id (``uph list``) or a Scenario.
    controller : str, optional
        Controller id; the scenario's default if omitted.
    model : str or Params
        ``"paper"``, ``"physical"``, or a parameter set.
    dt : float
        RK4 step [s].
    overrides : dict, optional
        Dotted parameter keys to values in the set's units.
    duration : float, optional
        Simulated time [s]; the scenario's if omitted.
    log_rate_hz : float
        Logging rate (decimation of the integration steps).

    Returns
    -------
    xarray.Dataset
        Variables named in the architecture note, SI units in ``attrs``.

    Raises
    ------
    ParameterError
        Bad ids or values.
    SimulationDiverged
        Non-finite state, or roll/pitch beyond ``limits.tilt_max``.
    """
    run = _run(scenario, controller, model, dt, overrides, duration, log_rate_hz)
    return to_dataset(run.logs, run.n_logged, run.attrs)


def simulate_summary(scenario: str | Scenario, controller: str | None = None,
                     model: str | Params = "paper", dt: float = 1e-3,
                     overrides: dict[str, float | str] | None = None,
                     duration: float | None = None) -> dict[str, Any]:
    """Simulate one run keeping only the in-loop metrics accumulators (no trajectory).

    Returns
    -------
    dict
        ``attrs`` (as a Dataset's), ``acc`` (name -> SI value, :mod:`uph.sim.summary`) and
        ``surge_steps`` (list of (last time out of band from the step or -1, ended out)).
        :func:`uph.analysis.metrics_from_summary` turns it into the metrics dict.
    """
    run = _run(scenario, controller, model, dt, overrides, duration, None)
    return {"attrs": run.attrs, "acc": dict(zip(ACC_NAMES, map(float, run.acc), strict=True)),
            "surge_steps": [(float(a), float(b)) for a, b in run.acc_steps]}


@dataclass
class _Run:
    logs: LogBuffers
    n_logged: int
    attrs: dict[str, Any]
    acc: np.ndarray
    acc_steps: np.ndarray


@dataclass
class _Setup:
    """A run ready for :func:`uph.sim.loop.run_loop`: ``run_loop(*setup.loop_args)``."""

    scenario: Scenario
    controller: str
    model: str
    params: Params
    dt: float
    n_steps: int
    ctrl_every: int
    log_every: int
    n_surge_steps: int
    x: np.ndarray
    logs: LogBuffers
    acc: np.ndarray
    acc_steps: np.ndarray
    loop_args: tuple[Any, ...]


def _setup(scenario: str | Scenario, controller: str | None, model: str | Params, dt: float,
           overrides: dict[str, float | str] | None, duration: float | None,
           log_rate_hz: float | None) -> _Setup:
    """Validate the inputs, flatten the constants and allocate every array the loop uses."""
    sc = get_scenario(scenario) if isinstance(scenario, str) else scenario
    ctrl_id = controller or sc.default_controller
    get_spec(ctrl_id)
    p = resolve_params(model, overrides)
    model_id = model if isinstance(model, str) else p.name
    T = sc.duration_s if duration is None else float(duration)
    n_steps, ctrl_every, log_every = step_counts(T, dt, p.controller.rate_hz,
                                                 log_rate_hz or 1.0 / T)
    if log_rate_hz is None:
        log_every = n_steps
    pc = plant_constants(p)
    cc = controller_constants(ctrl_id, p, sc.schedule_arrays())
    rc = sc.reference_constants()
    n_log = n_steps // log_every + 1 + (1 if n_steps % log_every else 0)
    logs = LogBuffers(n_log)
    step_times, step_sizes = sc.surge_step_info()
    acc, acc_steps = new_accumulators(len(step_times))
    step_t = np.array(step_times or [0.0])
    step_band = SETTLING_FRACTION * np.abs(np.array(step_sizes or [0.0]))
    _, heading_size = sc.heading_reference()
    band_h = SETTLING_FRACTION * heading_size if heading_size > 0 else math.inf
    x = np.zeros(N_STATE)
    x[6] = sc.u0
    loop_args = (x, pc, cc, rc, float(sc.disturbance), dt, n_steps, ctrl_every, log_every,
                 logs.x, logs.cmd, logs.ref, logs.diag, logs.aux, acc, acc_steps, step_t,
                 step_band, band_h)
    return _Setup(sc, ctrl_id, model_id, p, dt, n_steps, ctrl_every, log_every,
                  len(step_times), x, logs, acc, acc_steps, loop_args)


def _run(scenario: str | Scenario, controller: str | None, model: str | Params, dt: float,
         overrides: dict[str, float | str] | None, duration: float | None,
         log_rate_hz: float | None) -> _Run:
    s = _setup(scenario, controller, model, dt, overrides, duration, log_rate_hz)
    sc, p, n_steps = s.scenario, s.params, s.n_steps
    status, k, n = run_loop(*s.loop_args)
    if status != STATUS_OK:
        what = "non-finite state" if status == STATUS_NONFINITE else (
            f"roll or pitch beyond {p.limits.tilt_max / DEG:g} deg")
        state = dict(zip((*ETA_NAMES, *NU_NAMES, "delta"), map(float, s.x), strict=True))
        raise SimulationDiverged(
            f"{sc.id}/{s.controller}/{s.model}: {what} at t = {k * dt:.3f} s", time=k * dt,
            state=state)
    attrs = {
        **sc.attrs(),
        "controller": s.controller,
        "model": s.model,
        "dt_s": float(dt),
        "duration_s": float(n_steps * dt),
        "control_rate_hz": 1.0 / (s.ctrl_every * dt),
        "log_rate_hz": 1.0 / (s.log_every * dt),
        "params": json.dumps(p.to_dict(), sort_keys=True),
    }
    return _Run(s.logs, n, attrs, s.acc, s.acc_steps[: s.n_surge_steps])


_UNITS = {
    "u": "m/s", "u_ref": "m/s", "surge_error": "m/s", "psi": "rad", "psi_ref": "rad",
    "heading_error": "rad", "theta": "rad", "phi": "rad", "q": "rad/s", "r": "rad/s",
    "delta": "rad", "delta_cmd": "rad", "delta_rate": "rad/s", "thrust": "N", "thrust_cmd": "N",
    "sigma_u": "m/s", "sigma_r": "rad/s^2", "rho": "rad", "lambda_pr": "1",
    "pitching_moment": "N m", "P_u": "N",
}


def to_dataset(logs: LogBuffers, n: int, attrs: dict) -> xr.Dataset:
    """Assemble the labelled Dataset from the first ``n`` log rows."""
    from uph._version import __version__

    x, cmd, ref, diag, aux = (a[:n] for a in (logs.x, logs.cmd, logs.ref, logs.diag, logs.aux))
    d = {name: diag[:, i] for i, name in enumerate(autopilot.DIAG_NAMES)}
    time = aux[:, 3]
    data = {
        "u": x[:, 6], "u_ref": ref[:, 0], "surge_error": ref[:, 0] - x[:, 6],
        "psi": x[:, 5], "psi_ref": ref[:, 2], "heading_error": d["heading_error"],
        "theta": x[:, 4], "phi": x[:, 3], "q": x[:, 10], "r": x[:, 11],
        "delta": x[:, 12], "delta_cmd": cmd[:, 1], "delta_rate": aux[:, 0],
        "thrust": cmd[:, 0], "thrust_cmd": aux[:, 1], "pitching_moment": aux[:, 2],
        "sigma_u": d["sigma_u"], "sigma_r": d["sigma_r"], "rho": d["rho"],
        "lambda_pr": d["lambda_pr"], "P_u": d["P_u"],
    }
    data_vars: dict[str, Any] = {k: ("time", np.ascontiguousarray(v), {"units": _UNITS[k]})
                 for k, v in data.items()}
    for name in ("u_ueq", "u_urob", "u_upt", "u_req", "u_rrob", "u_rpt", "u_rpr"):
        data_vars[name] = ("time", np.ascontiguousarray(d[name]),
                           {"long_name": f"control term {name}"})
    data_vars["eta"] = (("time", "dof"), np.ascontiguousarray(x[:, 0:6]),
                        {"units": "m (surge, sway, heave), rad (roll, pitch, yaw)"})
    data_vars["nu"] = (("time", "dof"), np.ascontiguousarray(x[:, 6:12]),
                       {"units": "m/s (surge, sway, heave), rad/s (roll, pitch, yaw)"})
    ds = xr.Dataset(data_vars, coords={"time": ("time", time, {"units": "s"}),
                                       "dof": ("dof", list(DOF))})
    ds.attrs.update(attrs)
    ds.attrs["uph_version"] = __version__
    return ds
