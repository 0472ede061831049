"""Run a scenario with a controller on a model and return a labelled xarray.Dataset.

The controller is built from the **nominal** parameters (the model's set or a Params
object) with the ``design.`` and ``controller.*`` overrides; the simulated boat takes the
boat-key overrides (:func:`uph.params.boat_and_design`). Three paths, by controller:

- a built-in autopilot id or object (:func:`uph.control.make`): the cached compiled loop
  :func:`uph.sim.loop.run_loop`;
- a :class:`uph.control.CompiledController`: :func:`uph.sim.loop.run_loop_kernel`, the
  compiled loop calling its kernel;
- any other object with the protocol: its ``step`` is called from Python at its
  ``rate_hz`` and the compiled :func:`uph.sim.loop.advance` integrates in between.

Every command is limited to the actuator range of the simulated boat.
"""

from __future__ import annotations

import itertools
import json
import math
from dataclasses import dataclass
from typing import Any

import numpy as np
import xarray as xr

from uph.control import autopilot
from uph.control.protocol import Command, CompiledController, Measurement, Reference, compile_kernel
from uph.control.registry import BUILTIN_SPECS, Controller, build, controller_constants
from uph.errors import ControllerError, ParameterError, SimulationDiverged
from uph.model.plant import (
    DOF,
    ETA_NAMES,
    N_STATE,
    NU_NAMES,
    PlantConstants,
    planing_regime,
    plant_constants,
)
from uph.params import NAMED_SETS, Params, boat_and_design, load
from uph.scenarios.references import ReferenceConstants
from uph.scenarios.registry import Scenario, get_scenario
from uph.sim.loop import (
    PYTHON_TICKS,
    STATUS_BAD_COMMAND,
    STATUS_NONFINITE,
    STATUS_OK,
    TICK_BUILTIN,
    TICK_KERNEL,
    TICK_PYTHON,
    Accumulators,
    Logs,
    LoopController,
    RunSetup,
    Work,
    measure,
    new_logs,
    new_work,
    no_kernel,
    run_loop,
)
from uph.sim.sea import Sea, sea_of
from uph.sim.summary import ACC_NAMES, new_accumulators
from uph.units import DEG

MODELS = NAMED_SETS
"""Model ids: each names the parameter set that defines it."""

SETTLING_FRACTION = 0.02
"""Settling band: 2 % of the step (python-control's convention)."""

DT_MAX = 0.01
"""Largest accepted step [s]: above it RK4 misses the rudder lag and the 1 kHz controller."""

KIND_BUILTIN, KIND_COMPILED, KIND_PYTHON = "builtin", "compiled", "python"
"""How a controller runs: built-in autopilot, compiled kernel, Python ``step``."""


def nominal_params(model: str | Params) -> Params:
    """The nominal parameter set of a model id (or a Params object as it is).

    Parameters
    ----------
    model : str | Params
        Model id or parameter set.
    """
    if isinstance(model, Params):
        return model
    if model in MODELS:
        return load(model)
    raise ParameterError(f"model '{model}' unknown (allowed: {', '.join(MODELS)})")


def resolve_params(model: str | Params, overrides: dict[str, float | str] | None = None
                   ) -> Params:
    """The simulated boat: the model's parameter set with the run's boat overrides.

    Parameters
    ----------
    model : str | Params
        Model id or parameter set.
    overrides : dict[str, float | str] | None
        Dotted parameter keys to values (the set's units).
    """
    return boat_and_design(nominal_params(model), overrides)[0]


def step_counts(duration: float, dt: float, rate_hz: float, log_rate_hz: float
                ) -> tuple[int, int, int]:
    """(n_steps, ctrl_every, log_every) for a run, validated.

    Parameters
    ----------
    duration : float
        Simulated time [s] (the scenario's if None).
    dt : float
        RK4 step [s].
    rate_hz : float
        Controller rate [Hz].
    log_rate_hz : float
        Logging rate [Hz].
    """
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


def simulate(scenario: str | Scenario, controller: Any = None,
             model: str | Params = "paper", dt: float = 1e-3,
             overrides: dict[str, float | str] | None = None, duration: float | None = None,
             log_rate_hz: float = 100.0) -> xr.Dataset:
    """Simulate one run.

    Parameters
    ----------
    scenario : str or Scenario
        A registered id (``uph list``) or a Scenario.
    controller : str or object, optional
        A controller id, ``"package.module:attr"``, a factory ``f(params)``, or an object
        with the protocol of :mod:`uph.control.protocol` (a built-in from
        :func:`uph.control.make` too); the scenario's default if omitted. Ids, paths and
        factories are built from the nominal parameters (see the module docstring).
    model : str or Params
        ``"paper"``, ``"physical"``, or a parameter set: the nominal boat.
    dt : float
        RK4 step [s].
    overrides : dict, optional
        Dotted parameter keys to values in the set's units. Boat keys change the simulated
        boat only; ``design.KEY`` changes what the controller is built from;
        ``controller.*`` keys (gains, rate) change the controller.
    duration : float, optional
        Simulated time [s]; the scenario's if omitted.
    log_rate_hz : float
        Logging rate (decimation of the integration steps).

    Returns
    -------
    xarray.Dataset
        Variables named in the architecture note, SI units in ``attrs``; the diagnostics of
        a non-built-in controller under their own names, or ``diag_<name>`` where a name
        would clash with a variable of the Dataset.

    Raises
    ------
    ParameterError
        Bad ids or values; a controller that fails on its first tick.
    ControllerError
        A controller that raises or returns an unusable command later in the run (the
        message names the time).
    SimulationDiverged
        Non-finite state, or roll/pitch beyond ``limits.tilt_max``.
    """
    run = _run(scenario, controller, model, dt, overrides, duration, log_rate_hz)
    return to_dataset(run.logs, run.n_logged, run.attrs, run.diag_names, run.builtin)


def simulate_summary(scenario: str | Scenario, controller: Any = None,
                     model: str | Params = "paper", dt: float = 1e-3,
                     overrides: dict[str, float | str] | None = None,
                     duration: float | None = None) -> dict[str, Any]:
    """Simulate one run keeping only the in-loop metrics accumulators (no trajectory).

    Parameters
    ----------
    scenario : str | Scenario
        Scenario id or Scenario.
    controller : Any
        Controller id, path, factory or object.
    model : str | Params
        Model id or parameter set.
    dt : float
        RK4 step [s].
    overrides : dict[str, float | str] | None
        Dotted parameter keys to values (the set's units).
    duration : float | None
        Simulated time [s] (the scenario's if None).

    Returns
    -------
    dict
        ``attrs`` (as a Dataset's), ``acc`` (name -> SI value, :mod:`uph.sim.summary`) and
        ``surge_steps`` (list of (last time out of band from the step or -1, ended out)).
        :func:`uph.analysis.metrics_from_summary` turns it into the metrics dict.
    """
    run = _run(scenario, controller, model, dt, overrides, duration, None)
    return {"attrs": run.attrs, "acc": dict(zip(ACC_NAMES, map(float, run.accs.acc),
                                                strict=True)),
            "surge_steps": [(float(a), float(b)) for a, b in run.accs.steps]}


@dataclass
class _Run:
    logs: Logs
    n_logged: int
    attrs: dict[str, Any]
    accs: Accumulators
    diag_names: tuple[str, ...]
    builtin: bool


RUDDER_EFFORT_ATTRS = ("rudder_max_abs_rad", "rudder_max_rate_rad_s",
                       "rudder_total_variation_rad", "rudder_rms_rate_rad_s")
"""Run attributes of the rudder taken by the loop at every integration step (with
``rudder_effort_interval_s``, the [start, end] time they cover, a JSON list)."""


def rudder_effort_attrs(acc: np.ndarray, duration: float) -> dict[str, Any]:
    """The rudder's max angle, max rate, total variation and RMS rate from the loop's
    accumulators, as run attributes (SI).

    They are taken at the integration step, not from the logged samples: a sliding-mode
    law's rudder chatters at the tick rate, and samples at the log rate alias that chatter
    (docs/model.md Sec. 8, "Rudder effort").

    Parameters
    ----------
    acc : ndarray
        The loop's accumulators (:data:`uph.sim.summary.ACC_NAMES`).
    duration : float
        Simulated time [s].
    """
    a = dict(zip(ACC_NAMES, map(float, acc), strict=True))
    rms = math.sqrt(a["sq_delta_rate"] / duration) if duration > 0.0 else 0.0
    return dict(zip(RUDDER_EFFORT_ATTRS, (a["max_abs_delta"], a["max_abs_delta_rate"],
                                          a["tv_delta"], rms), strict=True),
                rudder_effort_interval_s=json.dumps([0.0, float(duration)]))


def environment_attrs(sea: Sea) -> dict[str, Any]:
    """Run attributes of the environment (empty in calm water).

    ``environment``: the sources that act, '+'-joined from waves, current, wind, gusts,
    sensors; with waves ``wave_components_kept`` and ``wave_Hs_kept_m`` (what the plant keeps
    of the sea, :func:`uph.sim.sea.hull_filtered`). :func:`to_dataset` adds the measured
    signals and the wave elevation when they are present.

    Parameters
    ----------
    sea : Sea
        The run's environment.
    """
    parts = [name for name, on in (("waves", sea.waves), ("current", sea.v_n != 0.0
             or sea.v_e != 0.0), ("wind", sea.wind), ("gusts", sea.gusts),
             ("sensors", sea.sensors)) if on]
    if not parts:  # calm runs keep the attributes they always had
        return {}
    out: dict[str, Any] = {"environment": "+".join(parts)}
    if sea.waves:
        out["wave_components_kept"] = int(sea.table.shape[0])
        out["wave_Hs_kept_m"] = 4.0 * math.sqrt(0.5 * float(np.sum(sea.table[:, 0] ** 2)))
    return out


@dataclass
class ResolvedController:
    """A controller ready to run: how (``kind``), the object, its label and rate."""

    kind: str
    obj: Any
    label: str
    rate_hz: float
    diag_names: tuple[str, ...]
    constants: Any = None
    """Built-in: the ControllerConstants; compiled: the constants array."""


def resolve_controller(controller: Any, sc: Scenario, p_design: Params) -> ResolvedController:
    """Build ``controller`` (id, path, factory or object) from the design parameters.

    Parameters
    ----------
    controller : str, callable or object, or None (the scenario's default)
    sc : Scenario
    p_design : Params
        What the controller believes: the nominal set with the design overrides.

    Raises
    ------
    ParameterError
        Unknown id, import failure, no protocol, or an invalid ``rate_hz``.
    """
    controller = sc.default_controller if controller is None else controller
    if isinstance(controller, str) and controller in BUILTIN_SPECS:
        cc = controller_constants(controller, p_design, sc.schedule_arrays())
        return ResolvedController(KIND_BUILTIN, None, controller,
                                  p_design.controller.rate_hz, autopilot.DIAG_NAMES, cc)
    obj = build(controller, p_design)
    label = controller if isinstance(controller, str) else str(
        getattr(obj, "id", None) or type(obj).__name__)
    rate = getattr(obj, "rate_hz", None)
    if rate is None:
        rate = p_design.controller.rate_hz
    try:
        rate = float(rate)
    except (TypeError, ValueError):
        rate = math.nan
    if not (math.isfinite(rate) and rate > 0.0):
        raise ParameterError(f"controller '{label}': rate_hz = {getattr(obj, 'rate_hz', None)!r}"
                             ": expected a positive number of Hz")
    if isinstance(obj, Controller):
        return ResolvedController(KIND_BUILTIN, obj, label, rate, autopilot.DIAG_NAMES,
                                  obj.constants)
    if isinstance(obj, CompiledController):
        return ResolvedController(KIND_COMPILED, obj, label, rate, obj.diag_names,
                                  np.array(obj.constants, dtype=float))
    return ResolvedController(KIND_PYTHON, obj, label, rate, ())


@dataclass
class _Setup:
    """A run ready for the loop. Built-ins: ``run_loop(*setup.loop_args)``."""

    scenario: Scenario
    ctrl: ResolvedController
    model: str
    params: Params
    design: Params
    dt: float
    n_steps: int
    ctrl_every: int
    log_every: int
    n_log: int
    n_surge_steps: int
    x: np.ndarray
    pc: PlantConstants
    rc: ReferenceConstants
    rs: RunSetup
    work: Work
    logs: Logs
    accs: Accumulators
    sea: Sea

    @property
    def controller(self) -> str:
        return self.ctrl.label

    loop_ctrl: LoopController

    @property
    def loop_args(self) -> tuple[Any, ...]:
        """Arguments of :func:`uph.sim.loop.run_loop`."""
        return (self.x, self.pc, self.loop_ctrl, self.rc, self.rs, self.work, self.logs,
                self.accs, self.sea)


def _setup(scenario: str | Scenario, controller: Any, model: str | Params, dt: float,
           overrides: dict[str, float | str] | None, duration: float | None,
           log_rate_hz: float | None) -> _Setup:
    """Validate the inputs, flatten the constants and allocate every array the loop uses."""
    sc = get_scenario(scenario) if isinstance(scenario, str) else scenario
    nominal = sc.params(nominal_params(model))  # the scenario's configuration of the boat
    p, p_design = boat_and_design(nominal, overrides)
    ctrl = resolve_controller(controller, sc, p_design)
    model_id = model if isinstance(model, str) else p.name
    T = sc.duration_s if duration is None else float(duration)
    n_steps, ctrl_every, log_every = step_counts(T, dt, ctrl.rate_hz, log_rate_hz or 1.0 / T)
    if log_rate_hz is None:
        log_every = n_steps
    dead_time = p.rudder.dead_time
    dead_steps = int(round(dead_time / dt))
    rho_index = (ctrl.diag_names.index("rho") if "rho" in ctrl.diag_names else -1)
    rs = RunSetup(float(dt), n_steps, ctrl_every, log_every, float(sc.disturbance),
                  dead_steps, rho_index)
    n_log = n_steps // log_every + 1 + (1 if n_steps % log_every else 0)
    step_times, step_sizes = sc.surge_step_info()
    acc, acc_steps = new_accumulators(len(step_times))
    _, heading_size = sc.heading_reference()
    accs = Accumulators(acc, acc_steps, np.array(step_times or [0.0]),
                        SETTLING_FRACTION * np.abs(np.array(step_sizes or [0.0])),
                        SETTLING_FRACTION * heading_size if heading_size > 0 else math.inf)
    n_diag = len(ctrl.diag_names)
    x = np.zeros(N_STATE)
    x[6] = sc.u0
    pc = plant_constants(p)
    return _Setup(sc, ctrl, model_id, p, p_design, dt, n_steps, ctrl_every, log_every, n_log,
                  len(step_times), x, pc, sc.reference_constants(), rs,
                  new_work(n_diag, dead_steps), new_logs(n_log, n_diag), accs, sea_of(p, pc),
                  _loop_controller(ctrl, sc, p_design))


def _loop_controller(ctrl: ResolvedController, sc: Scenario, p_design: Params
                     ) -> LoopController:
    """The :class:`uph.sim.loop.LoopController` of a resolved controller."""
    if ctrl.kind == KIND_BUILTIN:
        empty = np.zeros(0)
        return LoopController(TICK_BUILTIN, ctrl.constants, compile_kernel(no_kernel), empty,
                              np.zeros(autopilot.N_STATE), np.zeros(autopilot.N_STATE), 0)
    # an unused but well-typed ControllerConstants (the loop is typed once for all kinds)
    cc = controller_constants("open-loop", p_design, sc.schedule_arrays())
    if ctrl.kind == KIND_COMPILED:
        obj = ctrl.obj
        state = np.array(obj.initial_state(), dtype=float).reshape(-1)
        if state.shape != (obj.state_size,):
            raise ParameterError(f"controller '{ctrl.label}': initial_state() has "
                                 f"{state.size} values, expected {obj.state_size}")
        return LoopController(TICK_KERNEL, cc, obj.compiled_kernel(), ctrl.constants, state,
                              np.zeros_like(state), 0)
    return LoopController(TICK_PYTHON, cc, compile_kernel(no_kernel), np.zeros(0), np.zeros(0),
                          np.zeros(0), 0)


def _run(scenario: str | Scenario, controller: Any, model: str | Params, dt: float,
         overrides: dict[str, float | str] | None, duration: float | None,
         log_rate_hz: float | None) -> _Run:
    s = _setup(scenario, controller, model, dt, overrides, duration, log_rate_hz)
    sc, p, n_steps = s.scenario, s.params, s.n_steps
    kind = s.ctrl.kind
    if kind == KIND_PYTHON:
        status, k, n = _run_python(s)
    else:
        status, k, n = run_loop(*s.loop_args)
        if status == STATUS_BAD_COMMAND:
            _controller_failed(s, k, "returned a non-finite command "
                               f"({s.work.cmd[0]!r}, {s.work.cmd[1]!r})")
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
        "controller_kind": kind,
        "model": s.model,
        "dt_s": float(dt),
        "duration_s": float(n_steps * dt),
        "control_rate_hz": 1.0 / (s.ctrl_every * dt),
        "log_rate_hz": 1.0 / (s.log_every * dt),
        "params": json.dumps(p.to_dict(), sort_keys=True),
        "design_params": json.dumps(s.design.to_dict(), sort_keys=True),
        **environment_attrs(s.sea),
    }
    # Whether the run stayed where the planing force model holds (logged samples; issue 10).
    regime = planing_regime(s.pc, s.logs.x[:n], (s.logs.aux[:n, 8], s.logs.aux[:n, 9])
                            if s.sea.waves else None)
    attrs.update({k if k == "planing_regime" else f"planing_fraction_{k}": v
                  for k, v in regime.items()})
    accs = s.accs._replace(steps=s.accs.steps[: s.n_surge_steps])
    attrs.update(rudder_effort_attrs(accs.acc, n_steps * dt))
    return _Run(s.logs, n, attrs, accs, s.ctrl.diag_names, kind == KIND_BUILTIN)


def _controller_failed(s: _Setup, k: int, what: str) -> None:
    t = k * s.dt
    msg = " ".join(f"controller '{s.controller}' at t = {t:.3f} s: {what}".split())
    if k == 0:
        raise ParameterError(msg)
    raise ControllerError(msg, time=t)


def _fast_measurement(meas: np.ndarray) -> Measurement:
    """A Measurement of the loop's array, skipping the re-validation of what it built.

    ``eta`` and ``nu`` are read-only views of one fresh copy (a controller may keep them).
    """
    m = object.__new__(Measurement)
    a = meas[1:13].copy()
    a.flags.writeable = False
    m.__dict__.update(t=float(meas[0]), eta=a[:6], nu=a[6:], delta=float(meas[13]))
    return m


def _fast_reference(ref: np.ndarray) -> Reference:
    """A Reference of the loop's array (its values are finite by construction)."""
    r = object.__new__(Reference)
    u_d, u_d_dot, psi_d, psi_d_dot, psi_d_ddot, psi_d_dddot = ref.tolist()
    r.__dict__.update(u_d=u_d, psi_d=psi_d, u_d_dot=u_d_dot, psi_d_dot=psi_d_dot,
                      psi_d_ddot=psi_d_ddot, psi_d_dddot=psi_d_dddot)
    return r


class _PythonTicks:
    """The per-tick callback of a Python controller: read the loop's measurement and
    reference arrays, call ``step``, write the limited command and the diagnostics.

    A failure is kept (``error``) and reported as 1, so the compiled loop stops at once and
    :func:`_run_python` raises it with the time.
    """

    def __init__(self, s: _Setup):
        self.s = s
        self.step = s.ctrl.obj.step
        w, pc = s.work, s.pc
        self.meas, self.ref, self.cmd, self.applied = w.meas, w.ref, w.cmd, w.applied
        self.limits = (pc.thrust_min, pc.thrust_max, pc.delta_max)
        self.names: tuple[str, ...] | None = None
        self.diag = w.diag
        self.state: Any = None
        self.error: Exception | None = None

    def __call__(self, k: int) -> int:
        try:
            self.tick(k)
        except (ParameterError, ControllerError) as exc:
            self.error = exc
            return 1
        return 0

    def tick(self, k: int) -> None:
        s = self.s
        try:
            out = self.step(self.state, _fast_measurement(self.meas), _fast_reference(self.ref))
        except Exception as exc:  # noqa: BLE001 - user code: one line with the time
            _controller_failed(s, k, f"raised {type(exc).__name__}: {exc}")
        try:
            command, state, d = out
            if type(command) is Command:
                thrust, rudder = float(command.thrust), float(command.rudder)
            else:
                c0, c1 = command
                thrust, rudder = float(c0), float(c1)
        except (TypeError, ValueError):
            _controller_failed(s, k, f"step returned {_short(out)}: expected (command, "
                               "new_state, diagnostics) with command a uph.control.Command "
                               "or a (thrust, rudder) pair")
        if not (math.isfinite(thrust) and math.isfinite(rudder)):
            _controller_failed(s, k, f"returned a non-finite command ({thrust!r}, {rudder!r})")
        t_min, t_max, d_max = self.limits
        cmd, applied = self.cmd, self.applied
        cmd[0] = thrust
        cmd[1] = rudder
        applied[0] = min(max(thrust, t_min), t_max)
        applied[1] = min(max(rudder, -d_max), d_max)
        self.state = state
        names = self.names
        if names is None:
            self.names = names = _diagnostic_names(s, d)
            if len(names) > self.diag.shape[0]:
                self.diag = np.zeros(len(names))
        elif type(d) is not dict or (tuple(d) != names if d else bool(names)):
            _controller_failed(s, k, f"returned diagnostics {_short(d)}: expected a dict "
                               f"with the keys of its first tick {list(names)}")
        if names:
            try:
                self.diag[: len(names)] = tuple(d.values())
            except (TypeError, ValueError):
                _controller_failed(s, k, f"returned diagnostics {_short(d)}: expected a dict "
                                   "of floats")


def _diagnostic_names(s: _Setup, d: Any) -> tuple[str, ...]:
    if not isinstance(d, dict) or not all(isinstance(k, str) for k in d):
        _controller_failed(s, 0, f"returned diagnostics {_short(d)}: expected a dict of "
                           "floats by name (may be empty)")
    return tuple(d)


_HANDLES = itertools.count(1)


def _run_python(s: _Setup) -> tuple[int, int, int]:
    """Tick a Python controller from the compiled :func:`uph.sim.loop.run_loop_python`."""
    ticks = _PythonTicks(s)
    try:
        ticks.state = s.ctrl.obj.initial_state()
    except Exception as exc:  # noqa: BLE001 - user code
        _controller_failed(s, 0, f"initial_state() raised {type(exc).__name__}: {exc}")
    measure(0, s.x, s.rs, s.rc, s.sea, s.work.meas, s.work.ref)
    ticks.tick(0)  # the first tick names the diagnostics: size the logs from it
    names = ticks.names or ()
    s.ctrl.diag_names = names
    s.rs = s.rs._replace(rho_index=names.index("rho") if "rho" in names else -1)
    s.logs = new_logs(s.n_log, len(names))
    s.work = s.work._replace(diag=ticks.diag)
    handle = next(_HANDLES)
    s.loop_ctrl = s.loop_ctrl._replace(handle=handle)
    PYTHON_TICKS[handle] = ticks
    try:
        status, k, n = run_loop(*s.loop_args)
    finally:
        del PYTHON_TICKS[handle]
    if status == STATUS_BAD_COMMAND and ticks.error is not None:
        raise ticks.error
    return status, k, n


def _short(value: Any) -> str:
    text = repr(value)
    return text if len(text) <= 60 else text[:57] + "..."


_UNITS = {
    "u": "m/s", "u_ref": "m/s", "surge_error": "m/s", "psi": "rad", "psi_ref": "rad",
    "heading_error": "rad", "theta": "rad", "phi": "rad", "q": "rad/s", "r": "rad/s",
    "delta": "rad", "delta_cmd": "rad", "delta_rate": "rad/s", "thrust": "N", "thrust_cmd": "N",
    "sigma_u": "m/s", "sigma_r": "rad/s^2", "rho": "rad", "lambda_pr": "1",
    "pitching_moment": "N m", "P_u": "N",
}

_BUILTIN_DIAG_VARS = ("sigma_u", "sigma_r", "rho", "lambda_pr", "P_u")
_TERMS = ("u_ueq", "u_urob", "u_upt", "u_req", "u_rrob", "u_rpt", "u_rpr")


def diagnostic_variable(name: str, taken: set[str]) -> str:
    """The Dataset name of a non-built-in controller's diagnostic ``name``.

    Its own name where that is an identifier not taken by a core variable of the Dataset
    (``time``, ``u``, ``psi``, ``eta``, ...), else ``diag_<name>``.

    Parameters
    ----------
    name : str
    taken : set of str
        Variable names already in the Dataset.
    """
    return name if name.isidentifier() and name not in taken else f"diag_{name}"


def to_dataset(logs: Logs, n: int, attrs: dict, diag_names: tuple[str, ...] = autopilot.DIAG_NAMES,
               builtin: bool = True) -> xr.Dataset:
    """Assemble the labelled Dataset from the first ``n`` log rows.

    Parameters
    ----------
    logs : Logs
        Log buffers.
    n : int
        Count.
    attrs : dict
        Run attributes.
    diag_names : tuple[str, ...]
        Diagnostic names.
    builtin : bool
        Whether the controller is a built-in.
    """
    from uph._version import __version__

    x, cmd, ref, diag, aux = (a[:n] for a in (logs.x, logs.cmd, logs.ref, logs.diag, logs.aux))
    time = aux[:, 3]
    data = {
        "u": x[:, 6], "u_ref": ref[:, 0], "surge_error": ref[:, 0] - x[:, 6],
        "psi": x[:, 5], "psi_ref": ref[:, 2], "heading_error": aux[:, 4],
        "theta": x[:, 4], "phi": x[:, 3], "q": x[:, 10], "r": x[:, 11],
        "delta": x[:, 12], "delta_cmd": cmd[:, 1], "delta_rate": aux[:, 0],
        "thrust": cmd[:, 0], "thrust_cmd": aux[:, 1], "pitching_moment": aux[:, 2],
    }
    d = {name: diag[:, i] for i, name in enumerate(diag_names)}
    if builtin:
        data.update({k: d[k] for k in _BUILTIN_DIAG_VARS})
    data_vars: dict[str, Any] = {k: ("time", np.ascontiguousarray(v), {"units": _UNITS[k]})
                                 for k, v in data.items()}
    if builtin:
        for name in _TERMS:
            data_vars[name] = ("time", np.ascontiguousarray(d[name]),
                               {"long_name": f"control term {name}"})
    env = str(attrs.get("environment", "calm"))
    if "sensors" in env.split("+"):
        for i, (name, unit) in enumerate((("psi_measured", "rad"), ("r_measured", "rad/s"),
                                          ("u_measured", "m/s"))):
            data_vars[name] = ("time", np.ascontiguousarray(aux[:, 5 + i]), {
                "units": unit, "long_name": f"{name.split('_')[0]} as the controller measured "
                "it at its last tick"})
    if "waves" in env.split("+"):
        data_vars["wave_elevation"] = ("time", np.ascontiguousarray(aux[:, 8]), {
            "units": "m", "long_name": "wave elevation at the CG (positive up)"})
    data_vars["eta"] = (("time", "dof"), np.ascontiguousarray(x[:, 0:6]),
                        {"units": "m (surge, sway, heave), rad (roll, pitch, yaw)"})
    data_vars["nu"] = (("time", "dof"), np.ascontiguousarray(x[:, 6:12]),
                       {"units": "m/s (surge, sway, heave), rad/s (roll, pitch, yaw)"})
    if not builtin:
        taken = {*data_vars, "time", "dof"}
        for name, values in d.items():
            var = diagnostic_variable(name, taken)
            taken.add(var)
            data_vars[var] = ("time", np.ascontiguousarray(values),
                              {"long_name": f"controller diagnostic {name}"})
    ds = xr.Dataset(data_vars, coords={"time": ("time", time, {"units": "s"}),
                                       "dof": ("dof", list(DOF))})
    ds.attrs.update(attrs)
    ds.attrs["uph_version"] = __version__
    return ds
