"""Frozen, validated parameter objects (SI units throughout)."""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass, field, fields
from typing import Any

import numpy as np

from uph.errors import ParameterError, did_you_mean
from uph.params.schema import CHOICES, SCHEMA, all_keys
from uph.units import DEG, TO_SI


@dataclass(frozen=True)
class Planing:
    """Savitsky planing data (Table 3) used by eqs (5)-(13), (65), (66)."""

    rho: float
    g: float
    C_f: float
    A_w: float
    b: float
    lambda_w: float
    tau: float
    epsilon: float
    beta: float
    a: float
    c: float
    f: float
    lcg: float
    vcg: float
    hydrodynamics: str = "paper"


@dataclass(frozen=True)
class Hull:
    """Rigid-body data (Table 3), inertias about the CG, CG relative to the body origin."""

    m: float
    I_x: float
    I_y: float
    I_z: float
    I_xy: float
    I_xz: float
    I_yz: float
    x_g: float
    y_g: float
    z_g: float
    L: float
    planing: Planing | None = field(default=None, compare=False, repr=False)
    """The hull's Savitsky data (the same object as ``Params.planing``)."""


@dataclass(frozen=True)
class Resistance:
    """Surge resistance R(u) = R_1 u - R_0, eq (64), blended to zero near rest."""

    R_1: float
    R_0: float
    u_blend: float


@dataclass(frozen=True)
class AddedMass:
    """Diagonal added mass (completion: the paper has none)."""

    A_11: float
    A_22: float
    A_33: float
    A_44: float
    A_55: float
    A_66: float


@dataclass(frozen=True)
class Damping:
    """Diagonal linear damping (completion: the paper has none)."""

    D_11: float
    D_22: float
    D_33: float
    D_44: float
    D_55: float
    D_66: float


@dataclass(frozen=True)
class Restoring:
    """Linear restoring about the running equilibrium (completion: the paper has none)."""

    K_33: float
    K_44: float
    K_55: float


@dataclass(frozen=True)
class Rudder:
    """Hydraulic rudder: command limit, lag t_d and slew limit, eqs (16), (41)-(43)."""

    t_d: float
    rate_max: float
    delta_max: float
    x_delta: float
    dead_time: float = 0.0
    """Pure transport delay of the rudder command before the lag and slew limit [s]."""


@dataclass(frozen=True)
class Thrust:
    """Propeller thrust limits."""

    min: float
    max: float
    l_T: float
    v_T: float


@dataclass(frozen=True)
class Disturbance:
    """Where the pitching moment D_q acts (the difference between the two models)."""

    pitch_coupling: float
    heading_coupling: float


@dataclass(frozen=True)
class ControllerGains:
    """Table 4 gains and the completions the control laws need.

    Every float field but ``rate_hz`` is a law gain: the built-in autopilots receive them, by
    name and in this order, as ``uph.control.autopilot.Gains`` (checked when that module is
    imported, so a gain added here and not there is an import error).
    """

    c_u1: float
    c_u2: float
    c_u3: float
    k_u1: float
    k_u2: float
    eps_u: float
    T_cu: float
    p_u: float
    gamma_u: float
    c_r1: float
    c_r2: float
    c_r3: float
    c_r4: float
    kappa_r: float
    k_r1: float
    k_r2: float
    eps_r: float
    alpha_1: float
    alpha_2: float
    T_cr: float
    p_r: float
    gamma_r: float
    rho_0: float
    rho_ss: float
    a_r: float
    zeta_max: float
    P_min: float
    eps0: float
    rate_hz: float
    gamma_rule: str = "table"
    prescribed_sign: str = "proof"

    @property
    def gamma_u_eff(self) -> float:
        """The gamma_u the surge law uses: Table 4's, or 1 - 2 p_u (eq 36)."""
        return self.gamma_u if self.gamma_rule == "table" else 1.0 - 2.0 * self.p_u

    @property
    def gamma_r_eff(self) -> float:
        """The gamma_r the heading law uses: Table 4's, or 1 - 2 p_r (eq 58)."""
        return self.gamma_r if self.gamma_rule == "table" else 1.0 - 2.0 * self.p_r


@dataclass(frozen=True)
class Fin:
    """Skeg or outboard lower unit at the thrust point: its side force in sway and yaw."""

    A_f: float
    C_La: float
    steers: float


@dataclass(frozen=True)
class Limits:
    """Envelope beyond which a simulation counts as diverged."""

    tilt_max: float


@dataclass(frozen=True)
class Environment:
    """The sea and the air (issue 12): waves, current, wind, gusts; all off by default.

    Directions are the way the wave, current or wind goes to, compass angle clockwise from
    north (NED x). ``wave_components`` and ``seed`` hold integers (stored as floats, checked
    by the loader). ``wave_gamma`` 3.3 and ``wave_components`` 32 are inert while
    ``wave_Hs`` is 0.
    """

    wave_Hs: float = 0.0
    wave_Tp: float = 0.0
    wave_gamma: float = 3.3
    wave_dir: float = 0.0
    wave_components: float = 32.0
    current_speed: float = 0.0
    current_dir: float = 0.0
    wind_speed: float = 0.0
    wind_dir: float = 0.0
    gust: float = 0.0
    seed: float = 0.0


@dataclass(frozen=True)
class Sensors:
    """What the controller's sensors add to the true state (issue 12); all zero by default."""

    heading_noise: float = 0.0
    yaw_rate_noise: float = 0.0
    speed_noise: float = 0.0
    heading_bias: float = 0.0
    seed: float = 0.0


SECTIONS: dict[str, type] = {
    "hull": Hull,
    "planing": Planing,
    "resistance": Resistance,
    "added_mass": AddedMass,
    "damping": Damping,
    "restoring": Restoring,
    "rudder": Rudder,
    "thrust": Thrust,
    "disturbance": Disturbance,
    "controller": ControllerGains,
    "limits": Limits,
    "environment": Environment,
    "sensors": Sensors,
    "fin": Fin,
}


@dataclass(frozen=True)
class Entry:
    """How one value was given: in the file's unit, with its source."""

    value: float | str
    unit: str
    source: str


@dataclass(frozen=True)
class Params:
    """A complete, validated parameter set.

    Build it with :func:`uph.params.load`; derive variants with :meth:`replace`.
    """

    name: str
    hull: Hull
    planing: Planing
    resistance: Resistance
    added_mass: AddedMass
    damping: Damping
    restoring: Restoring
    rudder: Rudder
    thrust: Thrust
    disturbance: Disturbance
    controller: ControllerGains
    limits: Limits
    fin: Fin
    environment: Environment = field(default_factory=Environment)
    sensors: Sensors = field(default_factory=Sensors)
    entries: dict[str, Entry] = field(default_factory=dict, compare=False, repr=False)

    def get(self, key: str) -> float | str:
        """Value of a dotted key such as ``"rudder.t_d"`` in SI units.

        Parameters
        ----------
        key : str
            Dotted key, e.g. ``"rudder.t_d"``.
        """
        section, _, name = key.partition(".")
        return getattr(getattr(self, section), name)  # type: ignore[no-any-return]

    def replace(self, overrides: dict[str, float | str]) -> Params:
        """A new validated set with ``overrides`` (dotted keys, values in the files' units).

        Parameters
        ----------
        overrides : dict
            Dotted keys to values in the files' units (``design.`` keys are not boat
            keys: see :func:`uph.params.boat_and_design`).
        """
        return apply_overrides(self, overrides)

    def to_dict(self) -> dict[str, dict[str, float | str]]:
        """Nested plain dict of SI values (what results store as JSON)."""
        out = {s: dataclasses.asdict(getattr(self, s)) for s in SECTIONS}
        out["hull"].pop("planing", None)  # a copy of [planing], not a hull value
        return out


def _check_schema_matches() -> None:
    for name, cls in SECTIONS.items():
        names = {f.name for f in fields(cls)} - {"planing" if cls is Hull else ""}
        expected = set(SCHEMA.get(name, {})) | set(CHOICES.get(name, {}))
        if names != expected:  # pragma: no cover - a programming error
            raise AssertionError(f"schema and dataclass disagree for [{name}]: {names ^ expected}")


_check_schema_matches()


# ------------------------------------------------------------------ validation
# Building and overriding live here, beside the classes they build, so that the loader
# imports this module and nothing here imports the loader.

def apply_overrides(params: Params, overrides: dict[str, Any]) -> Params:
    """Return ``params`` with dotted-key overrides (values in the set's units), validated.

    A value inside the allowed range but outside the key's plausible one is accepted with
    one warning line on stderr (:func:`warn_implausible`). Keys under ``design.`` are not
    keys of one parameter set: :func:`uph.params.boat_and_design` splits them off.

    Parameters
    ----------
    params : Params
        The set to start from.
    overrides : dict
        Dotted keys to values in the files' units.
    """
    entries = dict(params.entries)
    for key, value in overrides.items():
        check_key(key)
        old = entries[key]
        entries[key] = Entry(_coerce(key, value), old.unit, "override")
    _alpha_1_follows(entries, set(overrides))
    built = build_params(params.name, entries)
    warn_implausible(built, overrides)
    return built


DESIGN_PREFIX = "design."
"""Prefix of an override that changes what the controller believes, not the boat."""


def check_key(key: str) -> None:
    """Raise a ParameterError for an unknown dotted key, with the closest known one.

    Parameters
    ----------
    key : str
    """
    keys = all_keys()
    if key in keys:
        return
    if key.startswith(DESIGN_PREFIX):
        raise ParameterError(f"'{key}': a design key sets what the controller believes; pass "
                             "it with the run's overrides (uph.simulate, --set, a study), not "
                             "to one parameter set")
    raise ParameterError(f"unknown parameter key '{key}'{did_you_mean(key, keys)} "
                         "(see `uph list` for the keys)")


_WARNED: set[tuple[str, float]] = set()


def warn_implausible(params: Params, keys: Any) -> None:
    """One line on stderr for each of ``keys`` whose value lies outside its plausible range.

    Once per key and value in a process (a study would repeat it for every run).

    Parameters
    ----------
    params : Params
    keys : iterable of str
    """
    import sys

    for key in keys:
        section, _, name = key.partition(".")
        spec = SCHEMA.get(section, {}).get(name)
        if spec is None:
            continue
        si = float(params.get(key))
        if spec.is_plausible(si) or (key, si) in _WARNED:
            continue
        _WARNED.add((key, si))
        e = params.entries[key]
        factor = TO_SI[e.unit]
        unit = f" {e.unit}" if e.unit not in ("", "1", "-") else ""
        print(f"uph: warning: {key} = {si / factor:g}{unit} is outside the plausible range "
              f"{spec.plausible_text(e.unit, factor)} (allowed, but check the unit)",
              file=sys.stderr)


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


def build_params(name: str, entries: dict[str, Entry]) -> Params:
    """A validated :class:`Params` from every key's :class:`Entry` (values in their units).

    Parameters
    ----------
    name : str
        Name of the set.
    entries : dict
        Dotted key to :class:`Entry` (value in its unit, with its source), every key present.
    """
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
