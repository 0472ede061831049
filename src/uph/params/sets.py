"""Frozen, validated parameter objects (SI units throughout)."""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass, field, fields

from uph.params.schema import CHOICES, SCHEMA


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
    """Table 4 gains and the completions the control laws need."""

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
    entries: dict[str, Entry] = field(default_factory=dict, compare=False, repr=False)

    def get(self, key: str) -> float | str:
        """Value of a dotted key such as ``"rudder.t_d"`` in SI units."""
        section, _, name = key.partition(".")
        return getattr(getattr(self, section), name)  # type: ignore[no-any-return]

    def replace(self, overrides: dict[str, float | str]) -> Params:
        """A new validated set with ``overrides`` (dotted keys, values in the files' units)."""
        from uph.params.loader import apply_overrides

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
