"""Load parameter sets from TOML, apply overrides, validate."""

from __future__ import annotations

import dataclasses
import math
import tomllib
from importlib import resources
from pathlib import Path
from typing import Any

import numpy as np

from uph.errors import ParameterError
from uph.params.schema import CHOICES, SCHEMA, all_keys
from uph.params.sets import SECTIONS, Entry, Environment, Params, Sensors
from uph.units import DEG, TO_SI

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
    params = _build(name, entries)
    if overrides:
        params = apply_overrides(params, overrides)
    return params


def apply_overrides(params: Params, overrides: dict[str, Any]) -> Params:
    """Return ``params`` with dotted-key overrides (values in the set's units), validated."""
    entries = dict(params.entries)
    for key, value in overrides.items():
        if key not in entries:
            raise ParameterError(f"unknown parameter key '{key}' (see `uph list` for the keys)")
        old = entries[key]
        entries[key] = Entry(_coerce(key, value), old.unit, "override")
    _alpha_1_follows(entries, set(overrides))
    return _build(params.name, entries)


def _alpha_1_follows(entries: dict[str, Entry], changed: set[str]) -> None:
    """Where alpha_2 was changed and alpha_1 was not, set alpha_1 by eq (48).

    alpha_1 = alpha_2 / (2 - alpha_2) is not a free choice; an explicit alpha_1 that breaks it
    is still refused by the cross-checks.
    """
    a2, a1 = "controller.alpha_2", "controller.alpha_1"
    if a2 in changed and a1 not in changed:
        value = entries[a2].value
        if isinstance(value, float) and value != 2.0:
            entries[a1] = Entry(value / (2.0 - value), entries[a1].unit,
                                "eq (48): alpha_2 / (2 - alpha_2)")


def _coerce(key: str, value: Any) -> float | str:
    section, _, name = key.partition(".")
    if name in CHOICES.get(section, {}):
        return str(value)
    if isinstance(value, bool):
        raise ParameterError(f"{key} = {value!r}: expected a number")
    if isinstance(value, str):
        try:
            return float(value)
        except ValueError:
            raise ParameterError(f"{key} = {value!r}: expected a number") from None
    if isinstance(value, (int, float)):
        return float(value)
    raise ParameterError(f"{key} = {value!r}: expected a number")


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
                raise ParameterError(f"{name}: unknown parameter key '{dotted}'")
            entries[dotted] = _entry(dotted, raw, entries.get(dotted), name)
            changed.add(dotted)
    if base_entries:
        _alpha_1_follows(entries, changed)
    _environment_defaults(entries)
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


def _build(name: str, entries: dict[str, Entry]) -> Params:
    sections: dict[str, Any] = {}
    for section, cls in SECTIONS.items():
        kwargs: dict[str, Any] = {}
        for key, spec in SCHEMA.get(section, {}).items():
            dotted = f"{section}.{key}"
            e = entries[dotted]
            if not spec.accepts_unit(e.unit):
                raise ParameterError(f"{dotted}: unit '{e.unit}' not allowed (use '{spec.si}')")
            value = e.value
            if not isinstance(value, float):
                raise ParameterError(f"{dotted} = {value!r}: expected a number")
            factor = TO_SI[e.unit]
            si = value * factor
            if not spec.contains(si):
                raise ParameterError(
                    f"{dotted} = {value:g}: allowed range {spec.range_text(e.unit, factor)}"
                )
            kwargs[key] = si
        for key, allowed in CHOICES.get(section, {}).items():
            dotted = f"{section}.{key}"
            value = entries[dotted].value
            if value not in allowed:
                raise ParameterError(
                    f"{dotted} = {value!r}: allowed values {', '.join(map(repr, allowed))}"
                )
            kwargs[key] = value
        sections[section] = cls(**kwargs)
    sections["hull"] = dataclasses.replace(sections["hull"], planing=sections["planing"])
    params = Params(name=name, entries=dict(entries), **sections)
    _cross_checks(params)
    return params


def _cross_checks(p: Params) -> None:
    """Relations between keys that single ranges cannot express."""
    h = p.hull
    inertia = np.array(
        [[h.I_x, -h.I_xy, -h.I_xz], [-h.I_xy, h.I_y, -h.I_yz], [-h.I_xz, -h.I_yz, h.I_z]]
    )
    principal = np.linalg.eigvalsh(inertia)
    if principal.min() <= 0.0:
        raise ParameterError(
            "hull.I_*: the inertia tensor about the CG must be positive definite "
            f"(smallest principal inertia {principal.min():.4g} kg m^2)"
        )
    a, b, c = principal
    if a + b < c * (1 - 1e-9):
        raise ParameterError(
            "hull.I_*: principal inertias violate the triangle inequality "
            f"({a:.4g} + {b:.4g} < {c:.4g} kg m^2): no rigid body has them"
        )
    g = p.controller
    alpha_1 = g.alpha_2 / (2.0 - g.alpha_2)
    if not math.isclose(g.alpha_1, alpha_1, rel_tol=1e-6, abs_tol=1e-9):
        raise ParameterError(
            f"controller.alpha_1 = {g.alpha_1:.6g}: eq (48) requires alpha_2/(2 - alpha_2) "
            f"= {alpha_1:.6g}"
        )
    if not g.rho_ss < g.rho_0:
        raise ParameterError(
            f"controller.rho_ss = {g.rho_ss / DEG:g} deg: must be below "
            f"controller.rho_0 = {g.rho_0 / DEG:g} deg"
        )
    for key, gamma in (("gamma_u", g.gamma_u_eff), ("gamma_r", g.gamma_r_eff)):
        if not 0.0 < gamma < 1.0:
            raise ParameterError(
                f"controller.{key} = {gamma:g} from gamma_rule = 'theory' (1 - 2p): "
                "allowed range (0, 1); choose p below 0.5"
            )
    if not p.thrust.min < p.thrust.max:
        raise ParameterError(f"thrust.min = {p.thrust.min:g} N: must be below thrust.max")
    _environment_checks(p)


MIN_WAVE_COMPONENTS = 24
"""Fewest wave components allowed once ``environment.wave_Hs > 0`` (research brief
environment.md Sec. 1: below about 24 the realised Hs scatters by several per cent)."""


def _environment_checks(p: Params) -> None:
    """Cross-checks of ``[environment]`` and ``[sensors]`` (issue 12).

    Integer-valued keys (``wave_components``, both ``seed``) must hold whole numbers; with waves
    on (``wave_Hs > 0``) the peak period must be positive and there must be at least
    :data:`MIN_WAVE_COMPONENTS` components. Ranges are in :data:`uph.params.schema.SCHEMA`.
    """
    env = p.environment
    integer_keys = (("environment.wave_components", env.wave_components),
                    ("environment.seed", env.seed), ("sensors.seed", p.sensors.seed))
    for key, value in integer_keys:
        if not float(value).is_integer():
            section, _, name = key.partition(".")
            spec = SCHEMA[section][name]
            raise ParameterError(
                f"{key} = {value:g}: expected an integer in {spec.range_text('1', 1.0)}"
            )
    if env.wave_Hs > 0.0:
        if not env.wave_Tp > 0.0:
            raise ParameterError(
                f"environment.wave_Tp = {env.wave_Tp:g}: allowed range (0, 30] s "
                "when environment.wave_Hs > 0"
            )
        if env.wave_components < MIN_WAVE_COMPONENTS:
            raise ParameterError(
                f"environment.wave_components = {env.wave_components:g}: allowed range "
                f"[{MIN_WAVE_COMPONENTS}, 1024] when environment.wave_Hs > 0"
            )
