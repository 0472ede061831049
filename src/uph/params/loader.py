"""Load parameter sets from TOML, apply overrides, validate."""

from __future__ import annotations

import dataclasses
import tomllib
from importlib import resources
from pathlib import Path
from typing import Any

from uph.errors import ParameterError, did_you_mean
from uph.params.schema import SCHEMA, all_keys
from uph.params.sets import (
    DESIGN_PREFIX,
    SECTIONS,
    Entry,
    Environment,
    Params,
    Sensors,
    _alpha_1_follows,
    _coerce,
    apply_overrides,
    build_params,
    warn_implausible,
)

__all__ = ["DESIGN_PREFIX", "NAMED_SETS", "apply_overrides", "boat_and_design", "load",
           "split_overrides"]

NAMED_SETS = ("paper", "physical")
"""Parameter sets shipped with the package (``src/uph/params/data/NAME.toml``)."""


def load(name_or_path: str | Path, overrides: dict[str, Any] | None = None) -> Params:
    """Load a named parameter set or a TOML file, validated.

    Parameters
    ----------
    name_or_path : str or Path
        ``"paper"``, ``"physical"``, or the path of a TOML file. A file may name
        ``base = "paper"`` and give only the values it changes.
    overrides : dict, optional
        Dotted keys to values in the set's units, e.g. ``{"rudder.t_d": 0.5}``.

    Returns
    -------
    Params

    Raises
    ------
    ParameterError
        The file cannot be read or parsed, a key is unknown, or a value is out of range.
    """
    entries, name = _read_entries(name_or_path, depth=0)
    params = build_params(name, entries)
    if not (isinstance(name_or_path, str) and name_or_path in NAMED_SETS):
        warn_implausible(params, [k for k, e in entries.items() if e.source == "user file"])
    if overrides:
        params = apply_overrides(params, overrides)
    return params


def _read_entries(name_or_path: str | Path, depth: int) -> tuple[dict[str, Entry], str]:
    if depth > 4:
        raise ParameterError("base: parameter files nest more than 4 levels deep")
    text, name = _read_text(name_or_path)
    try:
        doc = tomllib.loads(text)
    except tomllib.TOMLDecodeError as exc:
        raise ParameterError(f"{name}: malformed TOML ({exc})") from None
    base_entries: dict[str, Entry] = {}
    base = doc.pop("base", None)
    meta = doc.pop("meta", {})
    if base is not None:
        if not isinstance(base, str):
            raise ParameterError(f"{name}: base must be a set name or a path")
        base_path = base
        if base not in NAMED_SETS and isinstance(name_or_path, (str, Path)):
            base_path = str(Path(name_or_path).parent / base)
        base_entries, _ = _read_entries(base_path, depth + 1)
    entries = dict(base_entries)
    changed: set[str] = set()
    for section, table in doc.items():
        if section not in SECTIONS or not isinstance(table, dict):
            raise ParameterError(
                f"{name}: unknown section [{section}] (allowed: {', '.join(SECTIONS)})"
            )
        for key, raw in table.items():
            dotted = f"{section}.{key}"
            if dotted not in all_keys():
                raise ParameterError(f"{name}: unknown parameter key '{dotted}'"
                                     f"{did_you_mean(dotted, all_keys())}")
            entries[dotted] = _entry(dotted, raw, entries.get(dotted), name)
            changed.add(dotted)
    if base_entries:
        _alpha_1_follows(entries, changed)
    _environment_defaults(entries)
    for section, specs in SCHEMA.items():  # keys a file may omit
        for key, spec in specs.items():
            dotted = f"{section}.{key}"
            if dotted not in entries and spec.default is not None and not base_entries:
                entries[dotted] = Entry(spec.default, spec.si, "default")
    missing = [k for k in all_keys() if k not in entries]
    if missing:
        raise ParameterError(f"{name}: missing parameter '{missing[0]}'")
    default_name = Path(name).stem if name.endswith(".toml") else name
    return entries, str(meta.get("name", default_name))


def _environment_defaults(entries: dict[str, Entry]) -> None:
    """Fill absent ``[environment]`` and ``[sensors]`` keys with their off defaults, so a
    complete parameter file written before issue 12 (no ``base``) still loads, calm."""
    for section, defaults in (("environment", Environment()), ("sensors", Sensors())):
        for name, value in dataclasses.asdict(defaults).items():
            key = f"{section}.{name}"
            if key not in entries:
                entries[key] = Entry(float(value), SCHEMA[section][name].si,
                                     "default: source off (issue 12)")


def _read_text(name_or_path: str | Path) -> tuple[str, str]:
    if isinstance(name_or_path, str) and name_or_path in NAMED_SETS:
        ref = resources.files("uph.params") / "data" / f"{name_or_path}.toml"
        return ref.read_text(encoding="utf-8"), name_or_path
    path = Path(name_or_path)
    if path.suffix != ".toml":
        raise ParameterError(
            f"parameter set '{name_or_path}': expected one of {', '.join(NAMED_SETS)} "
            "or a .toml file"
        )
    try:
        return path.read_text(encoding="utf-8"), str(path)
    except OSError as exc:
        raise ParameterError(f"parameter file '{path}': cannot be read ({exc.strerror})") from None


def _entry(key: str, raw: Any, previous: Entry | None, where: str) -> Entry:
    if isinstance(raw, dict):
        unknown = set(raw) - {"value", "unit", "source"}
        if unknown or "value" not in raw:
            raise ParameterError(
                f"{where}: {key} must be {{value = ..., unit = ..., source = ...}}"
            )
        unit = str(raw.get("unit", previous.unit if previous else ""))
        source = str(raw.get("source", "user file"))
        return Entry(_coerce(key, raw["value"]), unit, source)
    unit = previous.unit if previous else ""
    return Entry(_coerce(key, raw), unit, "user file")




def split_overrides(overrides: dict[str, Any] | None
                    ) -> tuple[dict[str, Any], dict[str, Any]]:
    """(boat, design) overrides of a run.

    The rule: a key under ``design.`` changes what the controller believes (the prefix is
    dropped); a boat key (every section but ``controller``) changes the simulated boat only;
    a ``controller.*`` key (gains, rate) is not a property of the boat and is read by the
    controller alone, so it changes the controller, with or without the prefix.

    Parameters
    ----------
    overrides : dict or None
        Dotted keys (optionally ``design.``-prefixed) to values in the set's units.

    Raises
    ------
    ParameterError
        An unknown key (with the closest known one).
    """
    boat: dict[str, Any] = {}
    design: dict[str, Any] = {}
    for key, value in (overrides or {}).items():
        if key.startswith(DESIGN_PREFIX):
            inner = key[len(DESIGN_PREFIX):]
            if inner not in all_keys():
                raise ParameterError(f"unknown parameter key '{key}'"
                                     f"{did_you_mean(key, design_keys())} "
                                     "(design.KEY takes any key of `uph list`)")
            design[inner] = value
        elif key.startswith("controller."):
            design[key] = value
        else:
            boat[key] = value
    return boat, design


def design_keys() -> list[str]:
    """Every key with the ``design.`` prefix."""
    return [DESIGN_PREFIX + k for k in all_keys()]


def boat_and_design(nominal: Params, overrides: dict[str, Any] | None
                    ) -> tuple[Params, Params]:
    """(simulated boat, controller's design set) from the nominal set and a run's overrides.

    The controller is built from the nominal parameters with the ``design.`` and
    ``controller.*`` overrides only; the simulated boat takes the boat-key overrides (its
    ``controller.*`` values are those of the design set, so results record one set of gains).

    Parameters
    ----------
    nominal : Params
        The named set or the ``--config`` file.
    overrides : dict or None
        See :func:`split_overrides`.

    Examples
    --------
    >>> import uph
    >>> boat, design = boat_and_design(uph.params.load("paper"), {"rudder.t_d": 1.8})
    >>> boat.rudder.t_d, design.rudder.t_d
    (1.8, 0.9)
    """
    boat, design = split_overrides(overrides)
    gains = {k: v for k, v in design.items() if k.startswith("controller.")}
    p_design = apply_overrides(nominal, design) if design else nominal
    p_boat = apply_overrides(nominal, {**boat, **gains}) if (boat or gains) else nominal
    return p_boat, p_design
