"""The parameter schema: every key, its SI unit, its allowed range and its meaning.

One table serves validation, ``uph list`` and the override machinery, so a key's
range is written once.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

_ALTERNATIVE_UNITS = {"rad": ("deg",), "rad/s": ("deg/s",), "m/s": ("kn",), "1": ("", "-")}


@dataclass(frozen=True)
class Spec:
    """Schema entry of one numeric parameter.

    Parameters
    ----------
    si : str
        SI unit of the stored value.
    lo, hi : float
        Allowed range in SI units.
    lo_open, hi_open : bool
        Whether the bound itself is excluded.
    doc : str
        One-line meaning.
    plausible : (float, float), optional
        Plausible range in SI units, inside the allowed one: a value outside it is accepted
        with a warning (a likely unit slip, e.g. ``rudder.delta_max = 0.52`` in degrees).
    default : float, optional
        Value a parameter file may omit (source ``"default"``); None: the file must give it.
    """

    si: str
    lo: float = -math.inf
    hi: float = math.inf
    lo_open: bool = False
    hi_open: bool = False
    doc: str = ""
    plausible: tuple[float, float] | None = None
    default: float | None = None

    def is_plausible(self, x: float) -> bool:
        """Whether the SI value ``x`` lies in the plausible range (True where none is set).

        Parameters
        ----------
        x : float
            SI value.
        """
        return self.plausible is None or self.plausible[0] <= x <= self.plausible[1]

    def plausible_text(self, unit: str, factor: float) -> str:
        """The plausible range written in the file's unit (empty where none is set).

        Parameters
        ----------
        unit : str
            The unit to write the range in.
        factor : float
            SI value of one ``unit``.
        """
        if self.plausible is None:
            return ""
        u = f" {unit}" if unit not in ("", "1", "-") else ""
        lo, hi = (v / factor for v in self.plausible)
        return f"[{lo:.6g}, {hi:.6g}]{u}"

    def accepts_unit(self, unit: str) -> bool:
        """Whether a file may give this value in ``unit``.

        Parameters
        ----------
        unit : str
            Unit named in a file.
        """
        return unit == self.si or unit in _ALTERNATIVE_UNITS.get(self.si, ())

    def contains(self, x: float) -> bool:
        """Whether the SI value ``x`` lies in the allowed range.

        Parameters
        ----------
        x : float
            SI value.
        """
        if not math.isfinite(x):
            return False
        lo_ok = x > self.lo if self.lo_open else x >= self.lo
        hi_ok = x < self.hi if self.hi_open else x <= self.hi
        return lo_ok and hi_ok

    def range_text(self, unit: str, factor: float) -> str:
        """The allowed range, written in the file's unit.

        Parameters
        ----------
        unit : str
            The unit to write the range in.
        factor : float
            SI value of one ``unit``.
        """
        lo = "-inf" if self.lo == -math.inf else f"{self.lo / factor:.6g}"
        hi = "inf" if self.hi == math.inf else f"{self.hi / factor:.6g}"
        left = "(" if self.lo_open or self.lo == -math.inf else "["
        right = ")" if self.hi_open or self.hi == math.inf else "]"
        u = f" {unit}" if unit not in ("", "1", "-") else ""
        return f"{left}{lo}, {hi}{right}{u}"


# Unit "SI": an SI gain whose dimension the law's fractional powers fix (k sig^a(x) must have
# the units of the term it adds to), e.g. k_r1 in rad^(1 - alpha_1)/s^2.
POS: dict[str, Any] = {"lo": 0.0, "lo_open": True}
NONNEG: dict[str, Any] = {"lo": 0.0}
HALF_PI = math.pi / 2
_DEG = math.pi / 180.0  # plausible ranges below are written in degrees

SCHEMA: dict[str, dict[str, Spec]] = {
    "hull": {
        "m": Spec("kg", **POS, doc="rigid-body mass", plausible=(1.0, 1e5)),
        "I_x": Spec("kg m^2", **POS, doc="roll inertia about the CG"),
        "I_y": Spec("kg m^2", **POS, doc="pitch inertia about the CG"),
        "I_z": Spec("kg m^2", **POS, doc="yaw inertia about the CG"),
        "I_xy": Spec("kg m^2", doc="product of inertia about the CG"),
        "I_xz": Spec("kg m^2", doc="product of inertia about the CG"),
        "I_yz": Spec("kg m^2", doc="product of inertia about the CG"),
        "x_g": Spec("m", lo=-10, hi=10, doc="CG position from the body origin, forward"),
        "y_g": Spec("m", lo=-10, hi=10, doc="CG position from the body origin, starboard"),
        "z_g": Spec("m", lo=-10, hi=10, doc="CG position from the body origin, down"),
        "L": Spec("m", **POS, doc="hull length (transom to bow), bounds the wetted keel"),
    },
    "planing": {
        "rho": Spec("kg/m^3", **POS, doc="water density", plausible=(990.0, 1035.0)),
        "g": Spec("m/s^2", **POS, doc="gravitational acceleration", plausible=(9.7, 9.9)),
        "C_f": Spec("1", **POS, hi=2.0, doc="friction drag coefficient, eq (65)"),
        "A_w": Spec("m^2", **POS, doc="wetted surface, eq (65)"),
        "b": Spec("m", **POS, doc="chine width"),
        "lambda_w": Spec("1", **POS, doc="mean wetted length-beam ratio, eq (66)"),
        "tau": Spec("rad", lo=0.0, hi=HALF_PI, lo_open=True, hi_open=True, doc="trim angle",
                    plausible=(0.5 * _DEG, 15.0 * _DEG)),
        "epsilon": Spec("rad", lo=-HALF_PI, hi=HALF_PI, lo_open=True, hi_open=True,
                        doc="thrust line angle to the keel"),
        "beta": Spec("rad", lo=0.0, hi=HALF_PI, hi_open=True, doc="deadrise angle",
                     plausible=(0.0, 35.0 * _DEG)),
        "a": Spec("m", doc="lever arm of D_f about the CG, eq (12)"),
        "c": Spec("m", doc="lever arm of N about the CG, eq (12)"),
        "f": Spec("m", doc="lever arm of T about the CG, eq (12)"),
        "lcg": Spec("m", **POS, doc="longitudinal CG, forward of the transom (Savitsky)"),
        "vcg": Spec("m", **NONNEG, doc="vertical CG, above the keel (Savitsky)"),
    },
    "resistance": {
        "R_1": Spec("N s/m", **NONNEG, doc="slope of the surge resistance, eq (64)"),
        "R_0": Spec("N", doc="offset of the surge resistance, eq (64): R = R_1 u - R_0"),
        "u_blend": Spec("m/s", **POS, doc="below this speed R is linear through zero"),
    },
    "added_mass": {
        f"A_{i}{i}": Spec("kg" if i <= 3 else "kg m^2", **NONNEG,
                          doc=f"added mass/inertia, DOF {i}") for i in range(1, 7)
    },
    "damping": {
        f"D_{i}{i}": Spec("N s/m" if i <= 3 else "N m s/rad", **NONNEG,
                          doc=f"linear damping, DOF {i}") for i in range(1, 7)
    },
    "restoring": {
        "K_33": Spec("N/m", **NONNEG, doc="heave restoring stiffness"),
        "K_44": Spec("N m/rad", **NONNEG, doc="roll restoring stiffness"),
        "K_55": Spec("N m/rad", **NONNEG, doc="pitch restoring stiffness"),
    },
    "rudder": {
        "t_d": Spec("s", **POS, hi=60.0, doc="first-order lag time constant, eq (41)-(43)",
                    plausible=(0.01, 5.0)),
        "rate_max": Spec("rad/s", **POS, doc="slew-rate limit",
                         plausible=(1.0 * _DEG, 100.0 * _DEG)),
        "delta_max": Spec("rad", lo=0.0, hi=HALF_PI, lo_open=True, hi_open=True,
                          doc="rudder angle limit", plausible=(5.0 * _DEG, 45.0 * _DEG)),
        "x_delta": Spec("m", **POS, doc="moment arm of the vectored thrust, eq (39)"),
        "dead_time": Spec("s", lo=0.0, hi=10.0, default=0.0, plausible=(0.0, 0.5),
                          doc="pure transport delay of the rudder command before the lag"),
    },
    "thrust": {
        "min": Spec("N", doc="lowest thrust the propeller gives"),
        "max": Spec("N", **POS, doc="highest thrust the propeller gives"),
        "l_T": Spec("m", **NONNEG, doc="thrust point, forward of the transom"),
        "v_T": Spec("m", doc="thrust point, above the keel"),
    },
    "disturbance": {
        "pitch_coupling": Spec("1", lo=0.0, hi=1.0,
                               doc="fraction of D_q applied to the pitch DOF"),
        "heading_coupling": Spec("1", **NONNEG,
                                 doc="kappa_c: yaw moment injected per N m of D_q change"),
    },
    "controller": {
        "c_u1": Spec("1/s", **POS, doc="surge reaching gain, eq (30)"),
        "c_u2": Spec("SI", **POS, doc="surge reaching gain on sig^1/2, eq (30)"),
        "c_u3": Spec("m/s^2", **POS, doc="surge robust gain, eq (31)"),
        "k_u1": Spec("1/s", **POS, doc="surge surface gain, eq (27)"),
        "k_u2": Spec("SI", **POS, doc="surge surface gain on sig^1/2, eq (27)"),
        "eps_u": Spec("m/s", lo=0.0, hi=1.0, lo_open=True, doc="surge boundary layer, eq (31)"),
        "T_cu": Spec("s", **POS, doc="surge predefined time, eq (32)"),
        "p_u": Spec("1", lo=0.0, hi=1.0, lo_open=True, doc="surge predefined-time exponent"),
        "gamma_u": Spec("1", lo=0.0, hi=1.0, lo_open=True, hi_open=True,
                        doc="surge predefined-time power (Table 4)"),
        "c_r1": Spec("1/s", **POS, doc="heading reaching gain, eq (51)"),
        "c_r2": Spec("SI", **POS, doc="heading reaching gain on sig^1/2, eq (51)"),
        "c_r3": Spec("rad/s^3", **POS, doc="heading robust gain, eq (52)"),
        "c_r4": Spec("SI", **NONNEG, doc="prescribed-performance gain, eq (62); 0 switches it off"),
        "kappa_r": Spec("rad", lo=0.0, hi=HALF_PI, lo_open=True, hi_open=True,
                        doc="funnel transformation scale, eq (23)"),
        "k_r1": Spec("SI", **POS, doc="heading surface gain on sig^alpha_1(e), eq (47)"),
        "k_r2": Spec("SI", **POS, doc="heading surface gain on sig^alpha_2(de), eq (47)"),
        "eps_r": Spec("rad/s^2", lo=0.0, hi=1.0, lo_open=True,
                      doc="heading boundary layer, eq (52)"),
        "alpha_1": Spec("1", lo=0.0, hi=1.0, lo_open=True, hi_open=True,
                        doc="exponent on e, eq (47); must equal alpha_2/(2-alpha_2), eq (48)"),
        "alpha_2": Spec("1", lo=0.0, hi=1.0, lo_open=True, hi_open=True,
                        doc="exponent on de/dt, eq (47)"),
        "T_cr": Spec("s", **POS, doc="heading predefined time, eq (53)"),
        "p_r": Spec("1", lo=0.0, hi=1.0, lo_open=True, doc="heading predefined-time exponent"),
        "gamma_r": Spec("1", lo=0.0, hi=1.0, lo_open=True, hi_open=True,
                        doc="heading predefined-time power (Table 4)"),
        "rho_0": Spec("rad", **POS, hi=math.pi, doc="initial funnel half-width, eq (20)"),
        "rho_ss": Spec("rad", **POS, hi=math.pi, doc="final funnel half-width, eq (20)"),
        "a_r": Spec("1/s", **POS, doc="funnel decay rate, eq (20)"),
        "zeta_max": Spec("1", lo=0.0, hi=1.0, lo_open=True, hi_open=True,
                         doc="clip of e/rho before tan, keeps zeta inside the funnel"),
        "P_min": Spec("N", **POS, doc="floor of P_u in the heading gain"),
        "eps0": Spec("1", **POS, hi=0.1, doc="C1 regularisation width of sig^alpha"),
        "rate_hz": Spec("Hz", **POS, hi=1e5, doc="controller sample rate (zero-order hold)",
                        plausible=(5.0, 1e4)),
    },
    "fin": {
        "A_f": Spec("m^2", **NONNEG, doc="lateral area of the skeg / lower unit (thrust point)"),
        "C_La": Spec("1", **NONNEG, doc="lift slope of that fin [1/rad]"),
        "steers": Spec("1", lo=0.0, hi=1.0,
                       doc="1: the lower unit turns with the thrust (outboard), 0: a fixed skeg"),
    },
    "limits": {
        "tilt_max": Spec("rad", lo=0.0, hi=HALF_PI, lo_open=True, hi_open=True,
                         doc="|roll| or |pitch| beyond this is divergence",
                         plausible=(10.0 * _DEG, 85.0 * _DEG)),
    },
    # The sea and the sensors (issue 12). Directions: the way the wave, current or wind GOES TO,
    # compass angle clockwise from north (NED x); 0 = towards north, 90 deg = towards east.
    # Integer-valued keys (wave_components, seed): uph.params.sets._environment_checks.
    "environment": {
        "wave_Hs": Spec("m", **NONNEG, hi=20.0,
                        doc="significant wave height Hs = 4 sqrt(m0); 0 = no waves"),
        "wave_Tp": Spec("s", **NONNEG, hi=30.0,
                        doc="peak period 2 pi / omega_0; > 0 when wave_Hs > 0"),
        "wave_gamma": Spec("1", lo=1.0, hi=7.0,
                           doc="JONSWAP peak enhancement; 1 = Pierson-Moskowitz"),
        "wave_dir": Spec("rad", lo=-2 * math.pi, hi=2 * math.pi,
                         doc="direction the waves travel to, clockwise from north"),
        "wave_components": Spec("1", lo=0.0, hi=1024.0,
                                doc="number of frequency components (integer, >= 24 with waves)"),
        "current_speed": Spec("m/s", **NONNEG, hi=20.0, doc="uniform current speed; 0 = none"),
        "current_dir": Spec("rad", lo=-2 * math.pi, hi=2 * math.pi,
                            doc="direction the current sets to, clockwise from north"),
        "wind_speed": Spec("m/s", **NONNEG, hi=60.0, doc="mean wind speed at the boat; 0 = none"),
        "wind_dir": Spec("rad", lo=-2 * math.pi, hi=2 * math.pi,
                         doc="direction the wind blows to, clockwise from north"),
        "gust": Spec("1", lo=0.0, hi=0.5,
                     doc="gust intensity: RMS gust / wind_speed (Harris shape); 0 = steady"),
        "seed": Spec("1", lo=0.0, hi=1e9, doc="seed of the wave phases and gusts (integer)"),
    },
    "sensors": {
        "heading_noise": Spec("rad", **NONNEG, hi=math.pi,
                              doc="RMS white noise on measured heading"),
        "yaw_rate_noise": Spec("rad/s", **NONNEG, hi=10.0,
                               doc="RMS white noise on measured yaw rate"),
        "speed_noise": Spec("m/s", **NONNEG, hi=10.0, doc="RMS white noise on measured speed"),
        "heading_bias": Spec("rad", lo=-math.pi, hi=math.pi,
                             doc="constant bias of measured heading"),
        "seed": Spec("1", lo=0.0, hi=1e9, doc="seed of the sensor noise (integer)"),
    },
}

CHOICES: dict[str, dict[str, tuple[str, ...]]] = {
    "planing": {"hydrodynamics": ("paper", "savitsky")},
    "controller": {"gamma_rule": ("table", "theory"), "prescribed_sign": ("proof", "printed")},
}
"""String-valued keys and their allowed values."""

CHOICE_DOCS = {
    "planing.hydrodynamics": "heave/pitch/surge/sway/yaw of the plant: the paper's constant "
    "completions ('paper') or Savitsky-Faltinsen planing hydrodynamics ('savitsky', issue 10)",
    "controller.prescribed_sign": "sign of u_rpr, eq (62): +c_r4|Lambda| as its proof needs "
    "('proof') or -c_r4 Lambda as printed ('printed', E-F9)",
    "controller.gamma_rule": "gamma from Table 4 ('table') or gamma = 1 - 2p as the proof needs "
    "('theory')",
}


def all_keys() -> list[str]:
    """Every dotted key, numeric and string, in schema order."""
    keys = [f"{s}.{k}" for s, d in SCHEMA.items() for k in d]
    keys += [f"{s}.{k}" for s, d in CHOICES.items() for k in d]
    return keys
