"""Study files: parse and validate a robustness study (TOML) and draw its samples.

A study crosses ``samples`` sampled boats with the optional full-factorial ``[grid]`` and the
listed controllers; every controller sees the same sampled boats. Runs are numbered
``run_index = (sample * n_grid + grid_point) * n_controllers + controller``, so the samples
are the slowest index, the grid points next and the controllers the fastest.

Sampling is reproducible and independent of how runs are split into tasks: sample ``i``
uses its own seed, derived from ``(seed, i)`` with :class:`numpy.random.SeedSequence`
(``spawn_key=(i,)``), and draws the ``[vary]`` keys in file order from
``numpy.random.Generator(PCG64(sample_seed))``. The per-sample seed is stored in every row,
so one sample can be redrawn without the others.

Values are in the units ``uph list`` shows (the same as ``uph run --set``).

>>> s = loads_study('''
... scenario = "paper-porpoising"
... controllers = ["ptsmc-2nd"]
... samples = 3
... [vary]
... "rudder.t_d" = { uniform = [0.5, 1.8] }
... ''')
>>> s.n_runs, 0.5 <= s.sample_values(0)["rudder.t_d"] < 1.8
(3, True)
"""

from __future__ import annotations

import hashlib
import json
import math
import tomllib
from dataclasses import dataclass
from functools import cached_property
from pathlib import Path
from typing import Any

import numpy as np

from uph.control.registry import BUILTIN_SPECS, build, get_entry
from uph.errors import ParameterError, did_you_mean
from uph.params import DESIGN_PREFIX, boat_and_design, load
from uph.params.loader import design_keys
from uph.params.schema import CHOICES, all_keys
from uph.scenarios.registry import get_scenario
from uph.sim.simulate import MODELS, step_counts

__all__ = ["DEFAULT_CHUNK_SIZE", "DISTRIBUTIONS", "Distribution", "RunSpec", "Study",
           "load_study", "loads_study", "parse_study"]

DISTRIBUTIONS = ("uniform", "normal", "loguniform")
"""Distribution kinds a ``[vary]`` entry may name."""

DEFAULT_CHUNK_SIZE = 25
"""Runs per Dask task (and per chunk file) unless the study file says ``chunk_size``."""

NORMAL_CHECK_SD = 4.0
"""An unclipped side of a ``normal`` is validated at mean -/+ this many standard deviations."""

MAX_RUNS = 10_000_000
"""Largest study accepted (runs)."""

MAX_CHUNK_SIZE = 10_000

_TOP_LEVEL = ("scenario", "model", "controllers", "samples", "seed", "duration", "dt",
              "chunk_size", "keep_trajectories", "vary", "grid")
_DIST_FIELDS = (*DISTRIBUTIONS, "min", "max")

GridValue = float | str


def _fmt(x: float) -> str:
    return f"{x:.6g}"


@dataclass(frozen=True)
class Distribution:
    """One ``[vary]`` entry.

    Parameters
    ----------
    kind : {"uniform", "normal", "loguniform"}
    a, b : float
        ``uniform``/``loguniform``: the bounds ``lo < hi`` (``0 < lo`` for loguniform);
        ``normal``: the mean and the standard deviation (``> 0``).
    min, max : float, optional
        ``normal`` only: draws are clipped to ``[min, max]``.
    """

    kind: str
    a: float
    b: float
    min: float | None = None
    max: float | None = None

    def draw(self, rng: np.random.Generator) -> float:
        """One value.

        Parameters
        ----------
        rng : numpy.random.Generator
            The sample's generator.
        """
        if self.kind == "uniform":
            return float(rng.uniform(self.a, self.b))
        if self.kind == "loguniform":
            return float(math.exp(rng.uniform(math.log(self.a), math.log(self.b))))
        x = float(rng.normal(self.a, self.b))
        lo = -math.inf if self.min is None else self.min
        hi = math.inf if self.max is None else self.max
        return min(max(x, lo), hi)

    def check_values(self) -> tuple[float, ...]:
        """The values validated against the parameter schema: centre and extremes."""
        if self.kind in ("uniform", "loguniform"):
            return (self.a, self.b)
        lo = self.a - NORMAL_CHECK_SD * self.b if self.min is None else self.min
        hi = self.a + NORMAL_CHECK_SD * self.b if self.max is None else self.max
        return (self.a, lo, hi)

    def describe(self) -> str:
        """As written in a study file, e.g. ``normal [20.8, 1], min = 15``."""
        text = f"{self.kind} [{_fmt(self.a)}, {_fmt(self.b)}]"
        if self.min is not None:
            text += f", min = {_fmt(self.min)}"
        if self.max is not None:
            text += f", max = {_fmt(self.max)}"
        return text

    def to_dict(self) -> dict[str, Any]:
        """The study-file form (``{kind: [a, b], "min": ..., "max": ...}``)."""
        d: dict[str, Any] = {self.kind: [self.a, self.b]}
        if self.min is not None:
            d["min"] = self.min
        if self.max is not None:
            d["max"] = self.max
        return d


@dataclass(frozen=True)
class RunSpec:
    """One run of a study: which boat, which controller."""

    index: int
    sample: int
    seed: int
    grid_point: int
    controller: str
    values: dict[str, GridValue]
    """Every varied and grid key (file order: ``[vary]`` then ``[grid]``) -> value."""


@dataclass(frozen=True)
class Study:
    """A validated robustness study. Build it with :func:`load_study` or :func:`parse_study`.

    Parameters
    ----------
    scenario, model : str
        Registered ids (``uph list``).
    controllers : tuple of str
        Controller ids; each runs on every sampled boat.
    samples : int
        Sampled boats (>= 1), the same for every controller and grid point.
    seed : int
        Study seed (>= 0).
    vary : tuple of (key, Distribution)
        Sampled parameters, in file order (the order of the draws).
    grid : tuple of (key, values)
        Full-factorial axes crossed with the samples; the first key varies slowest.
    duration : float, optional
        Simulated time per run [s]; the scenario's when None.
    dt : float
        RK4 step [s].
    chunk_size : int
        Runs per task and per chunk file.
    keep_trajectories : bool
        Also write every run's full Dataset to ``DIR/trajectories/run-NNNNNN.nc`` (the
        workers must see ``DIR``: a local cluster, or a shared file system).
    name : str
        A label (the study file's stem); not part of the study's identity.
    """

    scenario: str
    model: str
    controllers: tuple[str, ...]
    samples: int
    seed: int = 0
    vary: tuple[tuple[str, Distribution], ...] = ()
    grid: tuple[tuple[str, tuple[GridValue, ...]], ...] = ()
    duration: float | None = None
    dt: float = 1e-3
    chunk_size: int = DEFAULT_CHUNK_SIZE
    keep_trajectories: bool = False
    name: str = "study"

    # ------------------------------------------------------------------ shape

    @property
    def vary_keys(self) -> tuple[str, ...]:
        return tuple(k for k, _ in self.vary)

    @property
    def grid_keys(self) -> tuple[str, ...]:
        return tuple(k for k, _ in self.grid)

    @property
    def param_keys(self) -> tuple[str, ...]:
        """Every varied key, ``[vary]`` then ``[grid]`` (the table's parameter columns)."""
        return self.vary_keys + self.grid_keys

    @property
    def n_grid(self) -> int:
        return math.prod(len(v) for _, v in self.grid)

    @property
    def n_runs(self) -> int:
        return self.samples * self.n_grid * len(self.controllers)

    @property
    def n_chunks(self) -> int:
        return -(-self.n_runs // self.chunk_size)

    def chunk_range(self, chunk: int) -> range:
        """Run indices of chunk ``chunk``.

        Parameters
        ----------
        chunk : int
            Chunk number, 0 to ``n_chunks - 1``.
        """
        if not 0 <= chunk < self.n_chunks:
            raise IndexError(f"chunk {chunk} out of range [0, {self.n_chunks})")
        start = chunk * self.chunk_size
        return range(start, min(start + self.chunk_size, self.n_runs))

    # --------------------------------------------------------------- sampling

    def sample_seed(self, sample: int) -> int:
        """The seed of sample ``sample``, from ``SeedSequence(seed, spawn_key=(sample,))``.

        Parameters
        ----------
        sample : int
            Sample number.
        """
        ss = np.random.SeedSequence(self.seed, spawn_key=(sample,))
        return int(ss.generate_state(1, np.uint64)[0] >> np.uint64(1))  # fits int64

    def sample_values(self, sample: int) -> dict[str, float]:
        """The ``[vary]`` values of sample ``sample`` (file units).

        Parameters
        ----------
        sample : int
            Sample number.
        """
        rng = np.random.Generator(np.random.PCG64(self.sample_seed(sample)))
        return {key: dist.draw(rng) for key, dist in self.vary}

    def grid_values(self, point: int) -> dict[str, GridValue]:
        """The ``[grid]`` values of grid point ``point`` (first key slowest).

        Parameters
        ----------
        point : int
            Grid point number.
        """
        out: dict[str, GridValue] = {}
        rest = point
        for key, values in reversed(self.grid):
            rest, j = divmod(rest, len(values))
            out[key] = values[j]
        return {k: out[k] for k in self.grid_keys}

    def run(self, index: int) -> RunSpec:
        """What run ``index`` simulates.

        Parameters
        ----------
        index : int
            Run number, 0 to ``n_runs - 1``.
        """
        if not 0 <= index < self.n_runs:
            raise IndexError(f"run {index} out of range [0, {self.n_runs})")
        n_c = len(self.controllers)
        sample, rest = divmod(index, self.n_grid * n_c)
        point, c = divmod(rest, n_c)
        values: dict[str, GridValue] = dict(self.sample_values(sample))
        values.update(self.grid_values(point))
        return RunSpec(index, sample, self.sample_seed(sample), point, self.controllers[c],
                       values)

    # ------------------------------------------------ keys a controller ignores

    @cached_property
    def unread_keys(self) -> dict[str, tuple[str, ...]]:
        """Controller -> the varied keys it does not read (reported once at the start).

        Only keys that change the controller alone can be unread: ``controller.*`` and
        ``design.*`` keys (a boat key changes the simulated boat). A controller reads a key
        when building it from two parameter sets that differ in that key gives different
        constants; a plain Python object is assumed to read every key.
        """
        base = load(self.model)
        out: dict[str, tuple[str, ...]] = {}
        for c in self.controllers:
            unread = []
            for key in self.param_keys:
                if not (key.startswith("controller.") or key.startswith(DESIGN_PREFIX)):
                    continue
                values = self._two_values(key)
                if values is None:
                    continue
                prints = [_behaviour(c, boat_and_design(base, {key: v})[1])
                          for v in values]
                if prints[0] is not None and prints[0] == prints[1]:
                    unread.append(key)
            out[c] = tuple(unread)
        return out

    def _two_values(self, key: str) -> tuple[GridValue, GridValue] | None:
        vary, grid = dict(self.vary), dict(self.grid)
        values: tuple[GridValue, ...] = (tuple(dict.fromkeys(vary[key].check_values()))
                                         if key in vary else grid[key])
        return (values[0], values[1]) if len(values) >= 2 else None

    def canonical_run(self, index: int) -> int:
        """The run that simulates the same boat and controller as run ``index``.

        ``index`` itself, unless its controller does not read some varied keys: then the run
        with those ``[grid]`` keys at their first value (and sample 0 when it reads none of
        the ``[vary]`` keys and every sample is the same boat to it).

        Parameters
        ----------
        index : int
            Run number.
        """
        spec = self.run(index)
        unread = set(self.unread_keys.get(spec.controller, ()))
        if not unread:
            return index
        n_c = len(self.controllers)
        c = self.controllers.index(spec.controller)
        sample = spec.sample
        if self.vary and all(k in unread for k in self.vary_keys):
            sample = 0
        point, stride = 0, 1
        rest = spec.grid_point
        for key, values in reversed(self.grid):
            rest, j = divmod(rest, len(values))
            point += (0 if key in unread else j) * stride
            stride *= len(values)
        return (sample * self.n_grid + point) * n_c + c

    # --------------------------------------------------------------- identity

    def to_dict(self) -> dict[str, Any]:
        """The study as plain data (what ``study.json`` records)."""
        return {
            "name": self.name,
            "scenario": self.scenario,
            "model": self.model,
            "controllers": list(self.controllers),
            "samples": self.samples,
            "seed": self.seed,
            "duration": self.duration,
            "dt": self.dt,
            "chunk_size": self.chunk_size,
            "keep_trajectories": self.keep_trajectories,
            "vary": [[k, d.to_dict()] for k, d in self.vary],
            "grid": [[k, list(v)] for k, v in self.grid],
        }

    @cached_property
    def study_id(self) -> str:
        """12 hex digits naming what the study computes.

        A hash of the scenario (and its version), model (and its parameter values),
        controllers, samples, seed, vary, grid, duration, dt and the uph version; not of
        ``name`` or ``chunk_size``, which do not change the table.
        """
        from uph._version import __version__

        params = load(self.model).to_dict()
        doc = {k: v for k, v in self.to_dict().items() if k not in ("name", "chunk_size")}
        doc["scenario_version"] = get_scenario(self.scenario).version
        doc["params"] = params
        doc["uph_version"] = __version__
        return _digest(doc)[:12]

    @property
    def fingerprint(self) -> str:
        """The study id plus the chunking: chunk files are reusable only when it matches."""
        return f"{self.study_id}-c{self.chunk_size}"


PROBE_TICKS = 12
"""Ticks on which two builds of a controller are compared (:func:`_behaviour`)."""


def _behaviour(controller: str, p_design: Any) -> Any:
    """What a compiled controller built from ``p_design`` does on fixed probe ticks.

    Its rate and, tick after tick from its initial state, its commands, states and
    diagnostics on seeded, varied boat states and references (every term of a law acts
    on them). None for a plain Python object: it is assumed to read every key.
    """
    from uph.control.protocol import CompiledController, Measurement, Reference
    from uph.control.registry import Controller, make

    obj = make(controller, p_design) if controller in BUILTIN_SPECS else build(controller,
                                                                              p_design)
    if not isinstance(obj, (Controller, CompiledController)):
        return None
    rng = np.random.Generator(np.random.PCG64(12345))
    out: list[Any] = [obj.rate_hz or p_design.controller.rate_hz]
    state = obj.initial_state()
    t = 0.0
    for _ in range(PROBE_TICKS):
        t += float(rng.uniform(1e-3, 2.0))
        eta = [0.0, 0.0, 0.0, *rng.uniform(-0.3, 0.3, 2), rng.uniform(-1.0, 1.0)]
        nu = [rng.uniform(3.0, 12.0), *rng.uniform(-0.5, 0.5, 5)]
        m = Measurement(t=t, eta=np.array(eta), nu=np.array(nu),
                        delta=float(rng.uniform(-0.4, 0.4)))
        r = Reference(u_d=float(rng.uniform(5.0, 10.0)), psi_d=float(rng.uniform(-1.0, 1.0)),
                      u_d_dot=float(rng.normal()), psi_d_dot=float(rng.normal()),
                      psi_d_ddot=float(rng.normal()), psi_d_dddot=float(rng.normal()))
        cmd, state, diag = obj.step(state, m, r)
        out.append((cmd.thrust, cmd.rudder, np.asarray(state).tolist(), sorted(diag.items())))
    return out


def _digest(doc: Any) -> str:
    text = json.dumps(doc, sort_keys=True, separators=(",", ":"), allow_nan=False)
    return hashlib.sha256(text.encode("utf-8")).hexdigest()


# ----------------------------------------------------------------------------- parsing


def load_study(path: str | Path) -> Study:
    """Read, parse and validate a study file.

    Parameters
    ----------
    path : str or Path
        The study's TOML file.

    Raises
    ------
    ParameterError
        One line naming the file or field and what is allowed.
    """
    path = Path(path)
    try:
        text = path.read_text(encoding="utf-8")
    except OSError as exc:
        raise ParameterError(f"study file '{path}': cannot be read ({exc.strerror})") from None
    except UnicodeDecodeError:
        raise ParameterError(f"study file '{path}': not UTF-8 text") from None
    return loads_study(text, name=path.stem, where=str(path))


def loads_study(text: str, name: str = "study", where: str = "study") -> Study:
    """Parse and validate a study from TOML text.

    Parameters
    ----------
    text : str
        The TOML text.
    name : str
        The study's name (its id's prefix).
    where : str
        What to call the text in error messages.
    """
    try:
        doc = tomllib.loads(text)
    except tomllib.TOMLDecodeError as exc:
        msg = " ".join(str(exc).split())
        raise ParameterError(f"{where}: malformed TOML ({msg})") from None
    return parse_study(doc, name=name)


def parse_study(doc: dict[str, Any], name: str = "study") -> Study:
    """Validate a decoded study document into a :class:`Study`.

    Every varied key is checked against the parameter schema by building the model's
    parameters with that key at its centre and its extremes (``uniform``/``loguniform``:
    both bounds; ``normal``: the mean and ``min``/``max``, or mean -/+ 4 sd for a side
    without a clip); every grid value is checked the same way.

    Parameters
    ----------
    doc : dict
        The decoded TOML document.
    name : str
        The study's name.
    """
    unknown = [k for k in doc if k not in _TOP_LEVEL]
    if unknown:
        raise ParameterError(f"study: unknown field '{unknown[0]}' (allowed: "
                             f"{', '.join(_TOP_LEVEL)})")
    for field in ("scenario", "controllers", "samples"):
        if field not in doc:
            raise ParameterError(f"study: missing field '{field}'")

    scenario = _string(doc["scenario"], "scenario")
    sc = get_scenario(scenario)
    model = _string(doc.get("model", "paper"), "model")
    if model not in MODELS:
        raise ParameterError(f"model '{model}' unknown (allowed: {', '.join(MODELS)})")

    raw_ctrl = doc["controllers"]
    if not isinstance(raw_ctrl, list) or not raw_ctrl:
        raise ParameterError("controllers: expected a non-empty list of controller ids")
    controllers = tuple(_string(c, "controllers") for c in raw_ctrl)
    for c in controllers:
        _check_controller(c, model)
    if len(set(controllers)) != len(controllers):
        dup = next(c for c in controllers if controllers.count(c) > 1)
        raise ParameterError(f"controllers: '{dup}' listed twice")

    samples = _integer(doc["samples"], "samples", lo=1)
    seed = _integer(doc.get("seed", 0), "seed", lo=0)
    chunk_size = _integer(doc.get("chunk_size", DEFAULT_CHUNK_SIZE), "chunk_size", lo=1,
                          hi=MAX_CHUNK_SIZE)
    dt = _number(doc.get("dt", 1e-3), "dt")
    duration = None if "duration" not in doc else _number(doc["duration"], "duration")
    keep = doc.get("keep_trajectories", False)
    if not isinstance(keep, bool):
        raise ParameterError(f"keep_trajectories = {keep!r}: expected true or false")

    base = sc.params(load(model))  # the scenario's configuration, as the runs see it
    step_counts(sc.duration_s if duration is None else duration, dt, base.controller.rate_hz,
                1.0)  # names dt or duration when either is out of range

    vary = _parse_vary(doc.get("vary", {}))
    grid = _parse_grid(doc.get("grid", {}))
    both = set(dict(vary)) & set(dict(grid))
    if both:
        raise ParameterError(f"'{sorted(both)[0]}' is in both [vary] and [grid]; keep one")

    for key, dist in vary:
        for value in dist.check_values():
            try:
                boat_and_design(base, {key: value})
            except ParameterError as exc:
                hint = ""
                if dist.kind == "normal" and value not in (dist.a, dist.min, dist.max):
                    hint = (f" (at mean {'-' if value < dist.a else '+'} "
                            f"{NORMAL_CHECK_SD:g} sd; clip it with min/max)")
                raise ParameterError(f"vary '{key}' = {dist.describe()}: {exc}{hint}"
                                     ) from None
    for key, values in grid:
        for item in values:
            try:
                boat_and_design(base, {key: item})
            except ParameterError as exc:
                raise ParameterError(f"grid '{key}': {exc}") from None

    study = Study(scenario=scenario, model=model, controllers=controllers, samples=samples,
                  seed=seed, vary=vary, grid=grid, duration=duration, dt=dt,
                  chunk_size=chunk_size, keep_trajectories=keep, name=name)
    if study.n_runs > MAX_RUNS:
        raise ParameterError(f"study: {study.n_runs} runs (samples x grid points x "
                             f"controllers); at most {MAX_RUNS} allowed")
    return study


def _flatten(table: Any, section: str, is_leaf: Any, prefix: str = "") -> dict[str, Any]:
    """``{"rudder": {"t_d": leaf}}`` (unquoted dotted keys) -> ``{"rudder.t_d": leaf}``."""
    if not isinstance(table, dict):
        where = f"[{section}]" if not prefix else f"{section} '{prefix.rstrip('.')}'"
        raise ParameterError(f"{where}: expected a table of parameter keys")
    out: dict[str, Any] = {}
    for key, value in table.items():
        dotted = prefix + key
        if isinstance(value, dict) and not is_leaf(value) and dotted not in all_keys() \
                and dotted not in design_keys():
            out.update(_flatten(value, section, is_leaf, dotted + "."))
        else:
            out[dotted] = value
    return out


def _check_key(key: str, section: str) -> None:
    inner = key[len(DESIGN_PREFIX):] if key.startswith(DESIGN_PREFIX) else key
    if inner not in all_keys():
        hint = did_you_mean(key, [*all_keys(), *design_keys()])
        raise ParameterError(f"{section}: unknown parameter key '{key}'{hint} (see `uph list`)")


def _check_controller(controller: str, model: str) -> None:
    """A controller id or ``package.module:attr`` that builds from the nominal model."""
    if ":" in controller:
        build(controller, load(model))
    else:
        get_entry(controller)


def _is_choice(key: str) -> bool:
    key = key[len(DESIGN_PREFIX):] if key.startswith(DESIGN_PREFIX) else key
    section, _, name = key.partition(".")
    return name in CHOICES.get(section, {})


def _parse_vary(table: Any) -> tuple[tuple[str, Distribution], ...]:
    flat = _flatten(table, "vary", lambda d: any(k in d for k in _DIST_FIELDS))
    out = []
    for key, spec in flat.items():
        _check_key(key, "vary")
        if _is_choice(key):
            raise ParameterError(f"vary '{key}': a string-valued key cannot be sampled; "
                                 "list its values in [grid]")
        out.append((key, _parse_distribution(key, spec)))
    return tuple(out)


def _parse_distribution(key: str, spec: Any) -> Distribution:
    where = f"vary '{key}'"
    if not isinstance(spec, dict):
        raise ParameterError(f"{where}: expected {{ uniform = [lo, hi] }}, "
                             "{ normal = [mean, sd], min = ..., max = ... } or "
                             "{ loguniform = [lo, hi] }")
    unknown = [k for k in spec if k not in _DIST_FIELDS]
    if unknown:
        raise ParameterError(f"{where}: unknown field '{unknown[0]}' (allowed: "
                             f"{', '.join(_DIST_FIELDS)})")
    kinds = [k for k in DISTRIBUTIONS if k in spec]
    if len(kinds) != 1:
        raise ParameterError(f"{where}: name exactly one distribution "
                             f"({', '.join(DISTRIBUTIONS)})")
    kind = kinds[0]
    pair = spec[kind]
    if not (isinstance(pair, list) and len(pair) == 2):
        what = "[mean, sd]" if kind == "normal" else "[lo, hi]"
        raise ParameterError(f"{where}: {kind} expects two numbers {what}")
    a, b = (_number(x, f"{where} {kind}") for x in pair)
    lo = None if "min" not in spec else _number(spec["min"], f"{where} min")
    hi = None if "max" not in spec else _number(spec["max"], f"{where} max")
    if kind != "normal" and (lo is not None or hi is not None):
        raise ParameterError(f"{where}: min/max apply to normal only; {kind} [lo, hi] "
                             "already bounds the draws")
    if kind == "uniform" and not a < b:
        raise ParameterError(f"{where}: uniform [{_fmt(a)}, {_fmt(b)}] needs lo < hi")
    if kind == "loguniform" and not 0.0 < a < b:
        raise ParameterError(f"{where}: loguniform [{_fmt(a)}, {_fmt(b)}] needs 0 < lo < hi")
    if kind == "normal":
        if not b > 0.0:
            raise ParameterError(f"{where}: normal [{_fmt(a)}, {_fmt(b)}] needs sd > 0")
        if lo is not None and hi is not None and not lo < hi:
            raise ParameterError(f"{where}: min = {_fmt(lo)} must be below max = {_fmt(hi)}")
        if (lo is not None and a < lo) or (hi is not None and a > hi):
            raise ParameterError(f"{where}: the mean {_fmt(a)} lies outside [min, max]")
    return Distribution(kind, a, b, lo, hi)


def _parse_grid(table: Any) -> tuple[tuple[str, tuple[GridValue, ...]], ...]:
    flat = _flatten(table, "grid", lambda d: False)
    out = []
    for key, values in flat.items():
        _check_key(key, "grid")
        where = f"grid '{key}'"
        if not isinstance(values, list) or not values:
            raise ParameterError(f"{where}: expected a non-empty list of values")
        parsed: tuple[GridValue, ...]
        if _is_choice(key):
            parsed = tuple(_string(v, where) for v in values)
        else:
            parsed = tuple(_number(v, where) for v in values)
        if len(set(parsed)) != len(parsed):
            raise ParameterError(f"{where}: a value is listed twice")
        out.append((key, parsed))
    return tuple(out)


def _string(value: Any, where: str) -> str:
    if not isinstance(value, str):
        raise ParameterError(f"{where}: expected a string, got {value!r}")
    return value


def _number(value: Any, where: str) -> float:
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        raise ParameterError(f"{where}: expected a number, got {value!r}")
    x = float(value)
    if not math.isfinite(x):
        raise ParameterError(f"{where}: expected a finite number, got {value!r}")
    return x


def _integer(value: Any, where: str, lo: int, hi: int | None = None) -> int:
    if isinstance(value, bool) or not isinstance(value, int):
        raise ParameterError(f"{where}: expected a whole number, got {value!r}")
    if value < lo or (hi is not None and value > hi):
        allowed = f">= {lo}" if hi is None else f"in [{lo}, {hi}]"
        raise ParameterError(f"{where} = {value}: must be {allowed}")
    return value
