"""``uph bench``: how fast the compiled closed loop runs, and that it stays so (issue 5).

The benchmark run is ``paper-porpoising`` on model ``paper`` at dt = 1 ms, logged at 100 Hz.
Each measurement is the median of several repetitions after a warm-up:

- closed loop: RK4 steps per second of one 300 s run with ``pptsmc-2nd`` and with
  ``tsmc-2nd``, timing :func:`uph.sim.loop.run_loop` alone (controller, actuator, logging and
  metric accumulators included; setup excluded) and the whole :func:`uph.simulate` call;
- plain Python: the same loop under ``NUMBA_DISABLE_JIT=1`` (a subprocess, shorter horizon)
  and the speed-up of the compiled loop over it;
- first call: a fresh process's first ``uph.simulate`` with an empty numba cache (everything
  compiles) and with a warm one (everything loads), and the whole process's wall time;
- memory: peak resident memory of a process running one 300 s run, the bytes of its Dataset
  per simulated second, and the numba allocations per step (none);
- horizons: 30 s, 300 s and 3000 s, to show the cost per step does not grow with time;
- parallel: many runs on a thread pool (``run_loop`` releases the GIL) with 1 worker and with
  one per core, the aggregate steps per second and the scaling; and batches of growing size;
- gym: ``env.step`` calls per second of ``uph/HeadingControl-v0`` made by ``gymnasium.make``
  (wrappers included) at 50 Hz, each integrating 20 RK4 steps of the compiled plant, over one
  episode of the benchmark scenario (``null`` without Gymnasium installed).
- user controllers: the ticks per second of a no-op Python controller (a constant command)
  at 1 kHz, and the steps per second of the reference autopilot run as a
  :class:`uph.control.CompiledController` (the same law, through the compiled-controller
  path) over its steps per second as a built-in.

The targets are checked here and only here (never in the unit tests); ``cli_main`` returns 1
when one is missed in a full run. ``quick=True`` shortens every horizon for a smoke test and
never fails on a target. The JSON keys are documented in the README ("Benchmarks").
"""

from __future__ import annotations

import json
import math
import os
import platform
import statistics
import subprocess
import sys
import tempfile
import time
from collections.abc import Callable
from concurrent.futures import ThreadPoolExecutor
from dataclasses import dataclass
from functools import partial
from typing import Any

import numpy as np

from uph.control import autopilot
from uph.errors import UphError
from uph.jit import kernel

SCHEMA_VERSION = 1
"""Bumped when a JSON key changes meaning or disappears (new keys do not bump it)."""

SCENARIO = "paper-porpoising"
MODEL = "paper"
CONTROLLERS = ("pptsmc-2nd", "tsmc-2nd")
REFERENCE_CONTROLLER = "pptsmc-2nd"
"""The controller of the plain-Python, memory, horizon and parallel measurements."""
DT_S = 1e-3
LOG_RATE_HZ = 100.0
FIRST_CALL_DURATION_S = 1.0
MB = 1e6


@dataclass(frozen=True)
class Target:
    """A promise of issue 5, checked against one measured value."""

    id: str
    description: str
    unit: str
    relation: str  # ">=" or "<="
    limit: float


TARGETS = (
    Target("loop_steps_per_s", "closed-loop RK4 steps/s of one run (pptsmc-2nd)", "steps/s",
           ">=", 1_000_000.0),
    Target("speedup_vs_python", "compiled loop / plain-Python loop", "x", ">=", 100.0),
    Target("logged_mb_per_300s", "logged data of a 300 s run at 100 Hz", "MB", "<=", 30.0),
    Target("allocations_per_step", "numba allocations inside the step", "1/step", "<=", 0.0),
    Target("parallel_scaling", "aggregate steps/s on all cores / on one", "x", ">=", 1.7),
    Target("warm_start_s", "a second process: start, import, first run, exit", "s", "<=", 2.0),
    Target("horizon_cost_spread", "slowest / fastest cost per step over the horizons", "x",
           "<=", 1.3),
    Target("batch_cost_spread", "slowest / fastest wall time per run over the batches", "x",
           "<=", 1.3),
    Target("python_controller_ticks_per_s", "no-op Python controller, ticks/s at 1 kHz",
           "ticks/s", ">=", 100_000.0),
    Target("compiled_controller_ratio", "same law as a CompiledController / as a built-in",
           "x", ">=", 0.5),
    Target("reproduce_cold_s", "`uph reproduce` from an empty numba cache (issue 4)", "s",
           "<=", 120.0),
    Target("reproduce_warm_s", "`uph reproduce` with a warm numba cache (issue 4)", "s",
           "<=", 30.0),
    Target("gym_env_steps_per_s", "uph/HeadingControl-v0 env.step calls/s at 50 Hz (issue 11)",
           "steps/s", ">=", 20_000.0),
    Target("environment_steps_per_s", "closed-loop RK4 steps/s with waves (32 components), "
           "current, gusty wind and sensor noise (issue 12)", "steps/s", ">=", 500_000.0),
    Target("physical_loop_steps_per_s", "closed-loop RK4 steps/s on the planing hull "
           "(physical), the slowest paper law (issue 10)", "steps/s", ">=", 1_000_000.0),
    Target("equilibrium_linearisation_ms", "planing equilibrium + heave-pitch linearisation "
           "of one speed, slowest of 5-25 kn (issue 10)", "ms", "<=", 50.0),
)


@dataclass(frozen=True)
class Plan:
    """How long and how often each measurement runs."""

    duration_s: float
    horizons_s: tuple[float, ...]
    python_duration_s: float
    repetitions: int
    process_repetitions: int
    cold_repetitions: int
    batch_runs_per_worker: tuple[int, ...]


FULL = Plan(300.0, (30.0, 300.0, 3000.0), 2.0, 5, 3, 2, (1, 2, 4))
QUICK = Plan(20.0, (2.0, 20.0, 200.0), 0.3, 2, 1, 1, (1, 2))


# ------------------------------------------------------------------------------ one run


SEA_STATE: dict[str, float | str] = {
    "environment.wave_Hs": 0.02, "environment.wave_Tp": 2.0, "environment.wave_dir": 180.0,
    "environment.wave_components": 32, "environment.current_speed": 0.3,
    "environment.current_dir": 90.0, "environment.wind_speed": 6.0,
    "environment.wind_dir": 270.0, "environment.gust": 0.15, "sensors.heading_noise": 0.5,
    "sensors.yaw_rate_noise": 0.2, "sensors.speed_noise": 0.05, "sensors.heading_bias": 0.5}
"""Every source of issue 12 on, for :func:`environment` (waves with 32 components)."""


def environment(plan: Plan) -> dict[str, Any]:
    """Closed-loop steps/s (best of the plan's repetitions) in calm water and with every
    environment source on (:data:`SEA_STATE`), measured alternately in the same process
    (``pptsmc-2nd`` on :data:`SCENARIO`, :data:`MODEL`); ``cost_ratio`` = calm / sea speed.

    Parameters
    ----------
    plan : Plan
        Durations and repetitions.
    """
    from uph.sim.loop import run_loop
    from uph.sim.simulate import _setup

    best = {"calm": 0.0, "sea": 0.0}
    steps = 0
    for _ in range(plan.repetitions):
        for kind, ov in (("calm", None), ("sea", SEA_STATE)):
            s = _setup(SCENARIO, REFERENCE_CONTROLLER, MODEL, DT_S, ov, plan.duration_s,
                       LOG_RATE_HZ)
            t0 = time.perf_counter()
            run_loop(*s.loop_args)
            best[kind] = max(best[kind], s.n_steps / (time.perf_counter() - t0))
            steps = s.n_steps
    return {"scenario": SCENARIO, "model": MODEL, "controller": REFERENCE_CONTROLLER,
            "steps": steps, "wave_components": 32, "calm_steps_per_s": best["calm"],
            "sea_steps_per_s": best["sea"], "cost_ratio": best["calm"] / best["sea"]}


def time_loop(controller: str, duration: float, log_rate_hz: float = LOG_RATE_HZ,
              model: str = MODEL) -> tuple[int, float]:
    """(steps, seconds) of one :func:`uph.sim.loop.run_loop` call; the setup is not timed.

    Parameters
    ----------
    controller : str or object
        Controller id or object to run.
    duration : float
        Simulated time [s].
    log_rate_hz : float
        Logging rate [Hz].
    model : str
        Parameter set (:data:`MODEL` unless given).
    """
    from uph.sim.loop import STATUS_OK, run_loop
    from uph.sim.simulate import _setup

    s = _setup(SCENARIO, controller, model, DT_S, None, duration, log_rate_hz)
    t0 = time.perf_counter()
    status, _, _ = run_loop(*s.loop_args)
    seconds = time.perf_counter() - t0
    if status != STATUS_OK:
        raise UphError(f"benchmark run {SCENARIO}/{controller} diverged (status {status})")
    return s.n_steps, seconds


class NoopController:
    """A Python controller returning a constant command: the framework's own cost per tick."""

    def initial_state(self) -> None:
        return None

    def step(self, state: Any, measurement: Any, reference: Any) -> tuple[Any, Any, dict]:
        """A constant (thrust, rudder) command.

        Parameters
        ----------
        state : None
            Unused.
        measurement : Measurement
            Unused.
        reference : Reference
            Unused.
        """
        return (300.0, 0.0), state, {}


@kernel
def autopilot_kernel(c: np.ndarray, state: np.ndarray, meas: np.ndarray, ref: np.ndarray,
                     cmd: np.ndarray, new_state: np.ndarray, diag: np.ndarray) -> None:
    """The built-in autopilot as a kernel of :data:`uph.control.KERNEL_SIGNATURE`.

    Parameters
    ----------
    c : ndarray
        The built-in's constants flattened by :func:`uph.control.autopilot.to_array` (the
        layout is derived from the constants' types, so it cannot drift from them).
    state, meas, ref, cmd, new_state, diag : ndarray
        As in :func:`uph.control.autopilot.step`.
    """
    autopilot.step(autopilot.from_array(c), state, meas, ref, cmd, new_state, diag)


def compiled_autopilot(controller: str) -> Any:
    """A built-in autopilot as a :class:`uph.control.CompiledController` (same law).

    Parameters
    ----------
    controller : str
        A built-in id (:data:`uph.control.BUILTIN_SPECS`).
    """
    from uph.control import CompiledController
    from uph.control.registry import controller_constants
    from uph.params import load
    from uph.scenarios import get_scenario

    cc = controller_constants(controller, load(MODEL), get_scenario(SCENARIO).schedule_arrays())
    return CompiledController(f"{controller}-compiled", autopilot_kernel, autopilot.to_array(cc),
                              np.zeros(autopilot.N_STATE), autopilot.DIAG_NAMES)


def time_controller_loop(controller: Any, duration: float) -> tuple[int, float]:
    """(steps, seconds) of the loop of one run with a controller object (setup excluded).

    Parameters
    ----------
    controller : object
        Controller object (the protocol).
    duration : float
        Simulated time [s].
    """
    from uph.sim.simulate import _run_python, _setup

    s = _setup(SCENARIO, controller, MODEL, DT_S, None, duration, LOG_RATE_HZ)
    t0 = time.perf_counter()
    if s.ctrl.kind == "python":
        _run_python(s)
    else:
        from uph.sim.loop import run_loop

        run_loop(*s.loop_args)
    return s.n_steps, time.perf_counter() - t0


def user_controllers(plan: Plan, builtin_steps_per_s: float) -> dict[str, Any]:
    """Ticks/s of a no-op Python controller at 1 kHz; compiled/built-in steps/s ratio.

    Parameters
    ----------
    plan : Plan
        The benchmark plan (durations and repetitions; QUICK with --quick).
    builtin_steps_per_s : float
        Steps per second of the built-in reference run, measured in the same benchmark.
    """
    ticks, py_s = _median_after_warmup(partial(time_controller_loop, NoopController(),
                                               plan.horizons_s[0]), plan.repetitions)
    steps, c_s = _median_after_warmup(partial(time_controller_loop,
                                              compiled_autopilot(REFERENCE_CONTROLLER),
                                              plan.duration_s), plan.repetitions)
    return {"python_duration_s": plan.horizons_s[0], "python_ticks": ticks,
            "python_loop_s": py_s, "python_ticks_per_s": ticks / py_s,
            "compiled_controller": REFERENCE_CONTROLLER, "compiled_steps_per_s": steps / c_s,
            "builtin_steps_per_s": builtin_steps_per_s,
            "compiled_ratio": steps / c_s / builtin_steps_per_s}


def time_simulate(controller: str, duration: float) -> tuple[int, float]:
    """(steps, seconds) of one whole :func:`uph.simulate` call (setup and Dataset included).

    Parameters
    ----------
    controller : str
        Controller id.
    duration : float
        Simulated time [s].
    """
    import uph

    t0 = time.perf_counter()
    uph.simulate(SCENARIO, controller=controller, model=MODEL, dt=DT_S, duration=duration,
                 log_rate_hz=LOG_RATE_HZ)
    return int(round(duration / DT_S)), time.perf_counter() - t0


def _median_after_warmup(fn: Callable[[], tuple[int, float]], repetitions: int
                         ) -> tuple[int, float]:
    fn()
    runs = [fn() for _ in range(repetitions)]
    return runs[0][0], statistics.median(s for _, s in runs)


# ------------------------------------------------------------------------- subprocesses


def _child_env(**extra: str) -> dict[str, str]:
    env = {k: v for k, v in os.environ.items() if k != "NUMBA_DISABLE_JIT"}
    env.update(extra)
    return env


def _run_child(code: str, env: dict[str, str], *args: str) -> tuple[dict[str, Any], float]:
    """Run ``python -c code args``; (the JSON it prints last, the process's wall time)."""
    t0 = time.perf_counter()
    proc = subprocess.run([sys.executable, "-c", code, *args], env=env, capture_output=True,
                          text=True, timeout=1800)
    wall = time.perf_counter() - t0
    if proc.returncode != 0:
        lines = proc.stderr.strip().splitlines() or ["no output"]
        raise UphError(f"benchmark subprocess failed: {lines[-1]}")
    return json.loads(proc.stdout.strip().splitlines()[-1]), wall


_FIRST_CALL_CODE = f"""
import json, time
t0 = time.perf_counter()
import uph
t1 = time.perf_counter()
uph.simulate({SCENARIO!r}, controller={REFERENCE_CONTROLLER!r}, model={MODEL!r}, dt={DT_S!r},
             duration={FIRST_CALL_DURATION_S!r})
t2 = time.perf_counter()
print(json.dumps({{"import_s": t1 - t0, "first_call_s": t2 - t1}}))
"""

_PYTHON_CODE = """
import sys
from uph.bench import _python_child
_python_child(float(sys.argv[1]), int(sys.argv[2]))
"""

_MEMORY_CODE = """
import sys
from uph.bench import _memory_child
_memory_child(float(sys.argv[1]))
"""


def _python_child(duration: float, repetitions: int) -> None:
    """Under NUMBA_DISABLE_JIT=1: print the steps and loop times of the plain-Python loop."""
    from numba.core import config

    if not getattr(config, "DISABLE_JIT", False):
        raise UphError("the plain-Python benchmark needs NUMBA_DISABLE_JIT=1")
    time_loop(REFERENCE_CONTROLLER, 0.05)
    runs = [time_loop(REFERENCE_CONTROLLER, duration) for _ in range(repetitions)]
    print(json.dumps({"steps": runs[0][0], "loop_s": [s for _, s in runs]}))


def _peak_rss_bytes() -> int:
    """This process's peak resident set size so far [bytes]."""
    try:
        with open("/proc/self/status") as f:
            for line in f:
                if line.startswith("VmHWM:"):
                    return int(line.split()[1]) * 1024
    except OSError:
        pass
    import resource

    peak = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss
    return int(peak if sys.platform == "darwin" else peak * 1024)


def _memory_child(duration: float) -> None:
    """Print peak RSS around one run, its logged bytes, and numba allocations per step."""
    import uph
    from uph.sim.loop import run_loop
    from uph.sim.simulate import _setup

    uph.simulate(SCENARIO, controller=REFERENCE_CONTROLLER, model=MODEL, dt=DT_S,
                 duration=FIRST_CALL_DURATION_S)
    baseline = _peak_rss_bytes()
    ds = uph.simulate(SCENARIO, controller=REFERENCE_CONTROLLER, model=MODEL, dt=DT_S,
                      duration=duration, log_rate_hz=LOG_RATE_HZ)
    peak = _peak_rss_bytes()
    logged = int(ds.nbytes)
    del ds

    def allocations(d: float) -> tuple[int, int]:
        from numba.core.runtime import rtsys

        s = _setup(SCENARIO, REFERENCE_CONTROLLER, MODEL, DT_S, None, d, LOG_RATE_HZ)
        before = rtsys.get_allocation_stats().alloc
        run_loop(*s.loop_args)
        return s.n_steps, rtsys.get_allocation_stats().alloc - before

    try:
        (n1, a1), (n2, a2) = allocations(1.0), allocations(10.0)
        per_step: float | None = (a2 - a1) / (n2 - n1)
    except RuntimeError:  # numba built or run without NRT statistics
        per_step = None
    print(json.dumps({"baseline_rss_bytes": baseline, "peak_rss_bytes": peak,
                      "logged_bytes": logged, "allocations_per_step": per_step}))


# --------------------------------------------------------------------------- sections


def _progress(msg: str) -> None:
    if sys.stderr.isatty():
        print(f"uph bench: {msg}", file=sys.stderr, flush=True)


def closed_loop(plan: Plan) -> dict[str, dict[str, float]]:
    """Steps per second of one run per controller: the loop alone and ``uph.simulate``.

    Parameters
    ----------
    plan : Plan
        The benchmark plan (durations and repetitions; QUICK with --quick).
    """
    out = {}
    for c in CONTROLLERS:
        steps, loop_s = _median_after_warmup(partial(time_loop, c, plan.duration_s),
                                             plan.repetitions)
        _, sim_s = _median_after_warmup(partial(time_simulate, c, plan.duration_s),
                                        plan.repetitions)
        out[c] = {"steps": steps, "loop_s": loop_s, "steps_per_s": steps / loop_s,
                  "simulate_s": sim_s, "simulate_steps_per_s": steps / sim_s}
    return out


def plain_python(plan: Plan, jit_steps_per_s: float) -> dict[str, Any]:
    """The same loop interpreted (``NUMBA_DISABLE_JIT=1``, subprocess) and the speed-up.

    Parameters
    ----------
    plan : Plan
        The benchmark plan (durations and repetitions; QUICK with --quick).
    jit_steps_per_s : float
        Compiled steps per second, for the speed-up.
    """
    res, _ = _run_child(_PYTHON_CODE, _child_env(NUMBA_DISABLE_JIT="1"),
                        repr(plan.python_duration_s), str(plan.process_repetitions))
    loop_s = statistics.median(res["loop_s"])
    rate = res["steps"] / loop_s
    return {"controller": REFERENCE_CONTROLLER, "duration_s": plan.python_duration_s,
            "steps": res["steps"], "loop_s": loop_s, "steps_per_s": rate,
            "speedup": jit_steps_per_s / rate}


def first_call_and_memory(plan: Plan) -> tuple[dict[str, float], dict[str, Any]]:
    """First-call times with an empty and a warm numba cache; then the memory child.

    Parameters
    ----------
    plan : Plan
        The benchmark plan (durations and repetitions; QUICK with --quick).
    """
    cold, cold_wall, warm, warm_wall, imports = [], [], [], [], []
    with tempfile.TemporaryDirectory(prefix="uph-bench-cache-") as root:
        for i in range(plan.cold_repetitions):
            cache = os.path.join(root, f"cache{i}")
            res, wall = _run_child(_FIRST_CALL_CODE, _child_env(NUMBA_CACHE_DIR=cache))
            cold.append(res["first_call_s"])
            cold_wall.append(wall)
        env = _child_env(NUMBA_CACHE_DIR=os.path.join(root, "cache0"))
        for _ in range(plan.process_repetitions):
            res, wall = _run_child(_FIRST_CALL_CODE, env)
            warm.append(res["first_call_s"])
            warm_wall.append(wall)
            imports.append(res["import_s"])
        _progress("memory")
        mem, _ = _run_child(_MEMORY_CODE, {**env, "NUMBA_NRT_STATS": "1"},
                            repr(plan.duration_s))
    first = {"cold_s": statistics.median(cold), "cold_process_s": statistics.median(cold_wall),
             "warm_s": statistics.median(warm), "warm_process_s": statistics.median(warm_wall),
             "import_s": statistics.median(imports)}
    per_s = mem["logged_bytes"] / plan.duration_s
    memory = {
        "duration_s": plan.duration_s,
        "baseline_rss_mb": mem["baseline_rss_bytes"] / MB,
        "peak_rss_mb": mem["peak_rss_bytes"] / MB,
        "run_rss_mb": (mem["peak_rss_bytes"] - mem["baseline_rss_bytes"]) / MB,
        "logged_bytes": mem["logged_bytes"],
        "logged_bytes_per_sim_s": per_s,
        "logged_mb_per_300s": per_s * 300.0 / MB,
        "allocations_per_step": mem["allocations_per_step"],
    }
    return first, memory


def horizons(plan: Plan) -> list[dict[str, float]]:
    """Cost of one run at each horizon: it should grow linearly with simulated time.

    Parameters
    ----------
    plan : Plan
        The benchmark plan (durations and repetitions; QUICK with --quick).
    """
    out = []
    for T in plan.horizons_s:
        steps, loop_s = _median_after_warmup(partial(time_loop, REFERENCE_CONTROLLER, T),
                                             max(1, min(plan.repetitions, 3)))
        out.append({"duration_s": T, "steps": steps, "loop_s": loop_s,
                    "steps_per_s": steps / loop_s, "ns_per_step": 1e9 * loop_s / steps})
    return out


def _batch_wall(pool: ThreadPoolExecutor, runs: int, duration: float) -> float:
    t0 = time.perf_counter()
    list(pool.map(lambda _: time_simulate(REFERENCE_CONTROLLER, duration), range(runs)))
    return time.perf_counter() - t0


def parallel(plan: Plan) -> tuple[dict[str, Any], list[dict[str, float]]]:
    """Many whole ``uph.simulate`` runs on a thread pool: 1 worker vs one per core, batches.

    Every repetition measures each case once (1 worker, all workers, each batch size), so a
    passing slowdown of the machine falls on one sample of each case, not on all of one.

    Parameters
    ----------
    plan : Plan
        The benchmark plan (durations and repetitions; QUICK with --quick).
    """
    n = os.cpu_count() or 1
    runs = 4 * n
    steps = int(round(plan.duration_s / DT_S))
    cases = [(w, runs) for w in sorted({1, n})] + [(n, k * n)
                                                  for k in plan.batch_runs_per_worker]
    pools = {w: ThreadPoolExecutor(w) for w in sorted({1, n})}
    try:
        for w, pool in pools.items():
            _batch_wall(pool, w, plan.duration_s)
        walls: list[list[float]] = [[] for _ in cases]
        for _ in range(max(1, min(plan.repetitions, 3))):
            for i, (w, m) in enumerate(cases):
                walls[i].append(_batch_wall(pools[w], m, plan.duration_s))
    finally:
        for pool in pools.values():
            pool.shutdown()
    wall = [statistics.median(v) for v in walls]
    rate = {w: m * steps / t for (w, m), t in zip(cases[:len(pools)], wall, strict=False)}
    batch = [{"runs": m, "workers": w, "wall_s": t, "s_per_run": t / m,
              "steps_per_s": m * steps / t}
             for (w, m), t in zip(cases[len(pools):], wall[len(pools):], strict=True)]
    par = {"method": "threads", "workers": n, "runs": runs, "duration_s": plan.duration_s,
           "steps_per_s_1_worker": rate[1], "steps_per_s_all_workers": rate[n],
           "scaling": rate[n] / rate[1]}
    return par, batch


# ------------------------------------------------------------------------------ results


def reproduce_times(quick: bool) -> dict[str, float | None]:
    """Wall time of the main job, `uph reproduce`, in a fresh process: first with an empty
    numba cache, then with the cache that run filled (skipped with ``quick``).

    Parameters
    ----------
    quick : bool
        Skip (null results) with --quick.
    """
    if quick:
        return {"cold_s": None, "warm_s": None}
    out: dict[str, float | None] = {}
    with tempfile.TemporaryDirectory() as cache, tempfile.TemporaryDirectory() as res:
        env = _child_env(NUMBA_CACHE_DIR=cache)
        for label in ("cold_s", "warm_s"):
            t0 = time.perf_counter()
            proc = subprocess.run([sys.executable, "-m", "uph", "reproduce", "--out",
                                   os.path.join(res, label)], env=env, capture_output=True,
                                  text=True, timeout=1800)
            if proc.returncode != 0:
                lines = proc.stderr.strip().splitlines() or ["no output"]
                raise UphError(f"uph reproduce failed in the benchmark: {lines[-1]}")
            out[label] = time.perf_counter() - t0
    return out


GYM_ENV = "uph/HeadingControl-v0"
GYM_RATE_HZ = 50.0


def time_gym_episode(duration: float) -> tuple[int, float]:
    """(env steps, seconds) of one episode of ``duration`` s of :data:`GYM_ENV`, constant
    action.

    Parameters
    ----------
    duration : float
        Episode length [s].
    """
    import gymnasium
    import numpy as np

    import uph.envs  # noqa: F401  (registers the environments)

    env = gymnasium.make(GYM_ENV, scenario=SCENARIO, model=MODEL, dt=DT_S,
                         control_rate_hz=GYM_RATE_HZ, duration=duration)
    env.reset(seed=0)
    action = np.zeros(env.action_space.shape or (1,), dtype=np.float32)
    n, done = 0, False
    t0 = time.perf_counter()
    while not done:
        _, _, terminated, truncated, _ = env.step(action)
        n += 1
        done = terminated or truncated
    return n, time.perf_counter() - t0


def gym_env(plan: Plan) -> dict[str, Any] | None:
    """Environment steps per second over episodes of ``plan.duration_s`` (``None`` when
    Gymnasium is not installed).

    Parameters
    ----------
    plan : Plan
        The benchmark plan (durations and repetitions; QUICK with --quick).
    """
    try:
        import gymnasium  # noqa: F401
    except ImportError:
        return None
    steps, seconds = _median_after_warmup(partial(time_gym_episode, plan.duration_s),
                                          plan.repetitions)
    return {"env_id": GYM_ENV, "control_rate_hz": GYM_RATE_HZ,
            "rk4_steps_per_env_step": round(1.0 / (GYM_RATE_HZ * DT_S)),
            "episode_s": plan.duration_s, "env_steps": steps, "seconds": seconds,
            "env_steps_per_s": steps / seconds}


PHYSICAL_MODEL = "physical"
EQUILIBRIUM_SPEEDS_KN = (5.0, 10.0, 15.0, 20.0, 25.0)


def physical_hull(plan: Plan) -> dict[str, Any]:
    """Issue 10's two targets: the built-in paper laws on :data:`SCENARIO` with the planing
    hull (:data:`PHYSICAL_MODEL`; loop steps/s, medians after a warm-up, as
    :func:`closed_loop`), and the wall time of ``equilibrium`` plus
    ``heave_pitch_matrices`` at each of :data:`EQUILIBRIUM_SPEEDS_KN` (best of the plan's
    repetitions, after compilation).

    Parameters
    ----------
    plan : Plan
        Durations and repetitions.
    """
    from uph.control import PAPER_CONTROLLERS
    from uph.model import equilibrium, heave_pitch_matrices
    from uph.params import load
    from uph.units import KNOT

    loop = {}
    for c in PAPER_CONTROLLERS:
        steps, seconds = _median_after_warmup(
            partial(time_loop, c, plan.duration_s, LOG_RATE_HZ, PHYSICAL_MODEL),
            plan.repetitions)
        loop[c] = steps / seconds
    p = load(PHYSICAL_MODEL)
    heave_pitch_matrices(p, 10.0 * KNOT)  # compile
    eq_ms = {}
    for kn in EQUILIBRIUM_SPEEDS_KN:
        best = math.inf
        for _ in range(plan.repetitions):
            t0 = time.perf_counter()
            equilibrium(p, kn * KNOT)
            heave_pitch_matrices(p, kn * KNOT)
            best = min(best, time.perf_counter() - t0)
        eq_ms[f"{kn:g}"] = best * 1e3
    slowest = min(loop, key=lambda c: loop[c])
    return {"scenario": SCENARIO, "model": PHYSICAL_MODEL, "steps_per_s": loop,
            "slowest": slowest, "slowest_steps_per_s": loop[slowest],
            "equilibrium_ms": eq_ms, "equilibrium_ms_max": max(eq_ms.values())}


def _spread(values: list[float]) -> float:
    return max(values) / min(values)


def check_targets(r: dict[str, Any]) -> list[dict[str, Any]]:
    """Each target of :data:`TARGETS` with its measured value and whether it is met.

    Parameters
    ----------
    r : dict
        Benchmark results (the JSON document).
    """
    measured: dict[str, float | None] = {
        "loop_steps_per_s": r["closed_loop"][REFERENCE_CONTROLLER]["steps_per_s"],
        "speedup_vs_python": r["plain_python"]["speedup"],
        "logged_mb_per_300s": r["memory"]["logged_mb_per_300s"],
        "allocations_per_step": r["memory"]["allocations_per_step"],
        "parallel_scaling": r["parallel"]["scaling"] if r["parallel"]["workers"] > 1 else None,
        "warm_start_s": r["first_call"]["warm_process_s"],
        "horizon_cost_spread": _spread([h["ns_per_step"] for h in r["horizons"]]),
        "batch_cost_spread": _spread([b["s_per_run"] for b in r["batch"]]),
        "python_controller_ticks_per_s": r["user_controllers"]["python_ticks_per_s"],
        "compiled_controller_ratio": r["user_controllers"]["compiled_ratio"],
        "reproduce_cold_s": r["reproduce"]["cold_s"],
        "reproduce_warm_s": r["reproduce"]["warm_s"],
        "gym_env_steps_per_s": r["gym"]["env_steps_per_s"] if r.get("gym") else None,
        "environment_steps_per_s": r["environment"]["sea_steps_per_s"],
        "physical_loop_steps_per_s": r["physical"]["slowest_steps_per_s"],
        "equilibrium_linearisation_ms": r["physical"]["equilibrium_ms_max"],
    }
    out = []
    for t in TARGETS:
        value = measured[t.id]
        met = None if value is None else (value >= t.limit if t.relation == ">=" else
                                          value <= t.limit)
        out.append({"id": t.id, "description": t.description, "unit": t.unit,
                    "relation": t.relation, "limit": t.limit, "measured": value, "met": met})
    return out


def run(quick: bool = False) -> dict[str, Any]:
    """Run every measurement; the dictionary ``uph bench --json`` prints.

    Parameters
    ----------
    quick : bool
        Short horizons (smoke test).
    """
    import numba
    import numpy as np

    from uph._version import __version__

    plan = QUICK if quick else FULL
    r: dict[str, Any] = {
        "schema_version": SCHEMA_VERSION,
        "uph_version": __version__,
        "quick": quick,
        "machine": {
            "cpu_count": os.cpu_count() or 1,
            "load_average_1min": os.getloadavg()[0] if hasattr(os, "getloadavg") else None,
            "platform": platform.platform(),
            "python": platform.python_version(),
            "numba": numba.__version__,
            "numpy": np.__version__,
        },
        "setup": {"scenario": SCENARIO, "model": MODEL, "dt_s": DT_S,
                  "log_rate_hz": LOG_RATE_HZ, "duration_s": plan.duration_s,
                  "repetitions": plan.repetitions},
    }
    _progress("closed loop")
    r["closed_loop"] = closed_loop(plan)
    _progress("user controllers")
    r["user_controllers"] = user_controllers(
        plan, r["closed_loop"][REFERENCE_CONTROLLER]["steps_per_s"])
    _progress("plain Python")
    r["plain_python"] = plain_python(plan, r["closed_loop"][REFERENCE_CONTROLLER]["steps_per_s"])
    _progress("first call (empty numba cache, then warm)")
    r["first_call"], r["memory"] = first_call_and_memory(plan)
    _progress("horizons")
    r["horizons"] = horizons(plan)
    _progress("parallel")
    r["parallel"], r["batch"] = parallel(plan)
    if not quick:
        _progress("uph reproduce (empty numba cache, then warm)")
    r["reproduce"] = reproduce_times(quick)
    _progress("gym environment")
    r["gym"] = gym_env(plan)
    _progress("environment (issue 12)")
    r["environment"] = environment(plan)
    _progress("physical planing hull (issue 10)")
    r["physical"] = physical_hull(plan)
    r["targets"] = check_targets(r)
    r["all_targets_met"] = all(t["met"] is not False for t in r["targets"])
    return r


def _n(x: float) -> str:
    return f"{x:,.0f}"


def format_table(r: dict[str, Any]) -> str:
    """The human-readable report of :func:`run`'s results.

    Parameters
    ----------
    r : dict
        Benchmark results (the JSON document).
    """
    m, s = r["machine"], r["setup"]
    load = m["load_average_1min"]
    lines = [
        f"uph bench{' --quick' if r['quick'] else ''}: uph {r['uph_version']}, numba "
        f"{m['numba']}, Python {m['python']}, {m['cpu_count']} CPUs"
        + (f", load {load:.2f}" if load is not None else ""),
        f"{s['scenario']}, model {s['model']}, dt {s['dt_s'] * 1e3:g} ms, logging "
        f"{s['log_rate_hz']:g} Hz; medians of {s['repetitions']} after a warm-up",
        "",
        f"closed loop, {s['duration_s']:g} s        loop [s]     steps/s   simulate() [s]"
        "     steps/s",
    ]
    for c, v in r["closed_loop"].items():
        lines.append(f"  {c:<24}{v['loop_s']:9.3f}{_n(v['steps_per_s']):>12}"
                     f"{v['simulate_s']:17.3f}{_n(v['simulate_steps_per_s']):>12}")
    py = r["plain_python"]
    uc = r["user_controllers"]
    lines += [
        f"  {uc['compiled_controller'] + ' compiled':<24}{'':9}"
        f"{_n(uc['compiled_steps_per_s']):>12}   (CompiledController; "
        f"{uc['compiled_ratio']:.2f} of the built-in)",
        f"  no-op Python controller, {uc['python_duration_s']:g} s{'':<1}"
        f"{uc['python_loop_s']:6.3f}{_n(uc['python_ticks_per_s']):>12}   (ticks/s at 1 kHz)",
    ]
    lines += [
        f"  plain Python, {py['duration_s']:g} s{'':<8}{py['loop_s']:9.3f}"
        f"{_n(py['steps_per_s']):>12}   (NUMBA_DISABLE_JIT=1; speed-up {py['speedup']:,.0f}x)",
        "",
        "horizons (pptsmc-2nd)        loop [s]     steps/s     ns/step",
    ]
    for h in r["horizons"]:
        lines.append(f"  {h['duration_s']:>7g} s{'':<16}{h['loop_s']:9.3f}"
                     f"{_n(h['steps_per_s']):>12}{h['ns_per_step']:12.0f}")
    f, mem, par = r["first_call"], r["memory"], r["parallel"]
    alloc = mem["allocations_per_step"]
    lines += [
        "",
        f"first call     empty cache {f['cold_s']:.2f} s (process {f['cold_process_s']:.2f} s);"
        f" warm cache {f['warm_s']:.2f} s (process {f['warm_process_s']:.2f} s,"
        f" import {f['import_s']:.2f} s)",
        f"memory         peak RSS {mem['peak_rss_mb']:.0f} MB for a {mem['duration_s']:g} s run"
        f" (process after import {mem['baseline_rss_mb']:.0f} MB);"
        f" logged {mem['logged_bytes_per_sim_s'] / 1e3:.1f} kB per simulated s"
        f" = {mem['logged_mb_per_300s']:.1f} MB per 300 s;"
        f" allocations per step {'n/a' if alloc is None else f'{alloc:g}'}",
        f"parallel       {par['runs']} runs of {par['duration_s']:g} s on threads:"
        f" 1 worker {_n(par['steps_per_s_1_worker'])} steps/s, {par['workers']} workers"
        f" {_n(par['steps_per_s_all_workers'])} steps/s, scaling {par['scaling']:.2f}x",
        "batch          " + ", ".join(f"{b['runs']} runs {b['wall_s']:.2f} s"
                                      f" ({b['s_per_run']:.3f} s/run)" for b in r["batch"]),
        "uph reproduce  " + ("skipped with --quick" if r["reproduce"]["cold_s"] is None else
                             f"empty cache {r['reproduce']['cold_s']:.1f} s, warm cache "
                             f"{r['reproduce']['warm_s']:.1f} s (every scenario x controller x "
                             "model, figures, report)"),
        "gym            " + ("Gymnasium not installed" if not r.get("gym") else
                             f"{r['gym']['env_id']} at {r['gym']['control_rate_hz']:g} Hz: "
                             f"{_n(r['gym']['env_steps_per_s'])} env steps/s "
                             f"({r['gym']['rk4_steps_per_env_step']} RK4 steps each, "
                             f"{r['gym']['episode_s']:g} s episode)"),
        "environment    " + (f"every source on (32 wave components): "
                             f"{_n(r['environment']['sea_steps_per_s'])} steps/s, calm "
                             f"{_n(r['environment']['calm_steps_per_s'])} steps/s, cost "
                             f"{r['environment']['cost_ratio']:.2f}x"),
        "physical hull  " + ", ".join(f"{c} {_n(v)}" for c, v in
                                      r["physical"]["steps_per_s"].items())
        + f" steps/s; equilibrium + linearisation {r['physical']['equilibrium_ms_max']:.1f}"
        " ms per speed (slowest of " + "/".join(r["physical"]["equilibrium_ms"]) + " kn)",
        "",
        "targets" + (" (informative only with --quick)" if r["quick"] else ""),
    ]
    for t in r["targets"]:
        mark = {True: "ok  ", False: "MISS", None: "n/a "}[t["met"]]
        value = "-" if t["measured"] is None else f"{t['measured']:,.3g}"
        lines.append(f"  [{mark}] {t['id']:<29} {value:>10} {t['relation']} {t['limit']:,.3g}"
                     f" {t['unit']:<8} {t['description']}")
    return "\n".join(lines)


def cli_main(json_output: bool = False, quick: bool = False) -> int:
    """``uph bench [--json] [--quick]``: print the results; 1 if a full run misses a target.

    Parameters
    ----------
    json_output : bool
        Print the results as JSON.
    quick : bool
        Short horizons (smoke test); never fails on a target.
    """
    r = run(quick=quick)
    print(json.dumps(r, indent=2) if json_output else format_table(r))
    return 0 if quick or r["all_targets_met"] else 1


def main(argv: list[str] | None = None) -> int:
    """Entry point of ``benchmarks/run_benchmarks.py`` (the same as ``uph bench``).

    Parameters
    ----------
    argv : sequence of str, optional
        Command-line arguments (sys.argv if None).
    """
    import argparse

    parser = argparse.ArgumentParser(prog="run_benchmarks.py", description=__doc__.split("\n")[0])
    parser.add_argument("--json", action="store_true", help="print the results as JSON")
    parser.add_argument("--quick", action="store_true", help="short horizons (smoke test)")
    args = parser.parse_args(argv)
    return cli_main(json_output=args.json, quick=args.quick)
