"""Versioned scenario registry: the paper's three runs and open-loop manoeuvres.

Commands are given here in the paper's units (kn, deg) and converted once, on construction.
"""

from __future__ import annotations

import json
from dataclasses import dataclass, field

import numpy as np

from uph.errors import ParameterError
from uph.scenarios.references import ReferenceConstants
from uph.units import DEG, KNOT


@dataclass(frozen=True)
class Scenario:
    """A reproducible run: references, disturbance switch, duration, initial state (SI).

    Parameters
    ----------
    id, version : str, int
        Registry key and its version (bumped whenever the run changes).
    duration_s : float
    surge_steps : tuple of (time [s], u_d [m/s])
    heading_steps : tuple of (time [s], psi_d [rad])
    heading_sine : (amplitude [rad], omega [rad/s])
    disturbance : bool
        Whether the pitching-moment disturbance of Sec. 4.3 acts.
    u0 : float
        Initial surge speed [m/s].
    schedule : tuple of (time [s], thrust [N], rudder [rad])
        Commands for the ``open-loop`` controller.
    default_controller : str
    overrides : tuple of (key, value)
        Parameter overrides (dotted keys, values in the set's units) that define the
        scenario's configuration, applied by :meth:`params`; e.g. ``porpoising`` moves the
        physical boat's CG aft.
    """

    id: str
    version: int
    description: str
    duration_s: float
    surge_steps: tuple[tuple[float, float], ...]
    heading_steps: tuple[tuple[float, float], ...] = ((0.0, 0.0),)
    heading_sine: tuple[float, float] = (0.0, 0.0)
    disturbance: bool = False
    u0: float = 0.0
    schedule: tuple[tuple[float, float, float], ...] = ((0.0, 0.0, 0.0),)
    default_controller: str = "pptsmc-2nd"
    paper_section: str = ""
    notes: tuple[str, ...] = field(default_factory=tuple)
    overrides: tuple[tuple[str, float], ...] = ()

    def params(self, p):  # type: ignore[no-untyped-def]
        """``p`` with the scenario's :attr:`overrides` applied (``p`` itself if none).

        Parameters
        ----------
        p
            The parameter set.
        """
        return p.replace(dict(self.overrides)) if self.overrides else p

    def reference_constants(self) -> ReferenceConstants:
        """The compiled form of the references."""
        ut, uv = np.array(self.surge_steps, dtype=float).T
        pt, pv = np.array(self.heading_steps, dtype=float).T
        return ReferenceConstants(np.ascontiguousarray(ut), np.ascontiguousarray(uv),
                                  np.ascontiguousarray(pt), np.ascontiguousarray(pv),
                                  float(self.heading_sine[0]), float(self.heading_sine[1]))

    def schedule_arrays(self) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """(times, thrust, rudder) of the open-loop schedule."""
        t, thrust, rudder = np.array(self.schedule, dtype=float).T
        return t, thrust, rudder

    def heading_reference(self) -> tuple[str, float]:
        """('step' | 'sine' | 'none', size [rad]) — what the settling metrics compare to."""
        if self.heading_sine[0] != 0.0:
            return "sine", abs(self.heading_sine[0])
        values = [v for _, v in self.heading_steps]
        size = max(abs(v - w) for v, w in zip(values, [0.0, *values[:-1]], strict=True))
        return ("step", size) if size > 0 else ("none", 0.0)

    def surge_step_info(self) -> tuple[list[float], list[float]]:
        """Times [s] and sizes [m/s] of the surge reference steps (from u0)."""
        times, sizes, prev = [], [], self.u0
        for t, v in self.surge_steps:
            if v != prev:
                times.append(float(t))
                sizes.append(float(v - prev))
            prev = v
        return times, sizes

    def attrs(self) -> dict[str, str | float | int]:
        """Attributes a result Dataset carries about its scenario."""
        kind, size = self.heading_reference()
        times, sizes = self.surge_step_info()
        return {
            "scenario": self.id,
            "scenario_version": self.version,
            "heading_reference_kind": kind,
            "heading_reference_size_rad": size,
            "surge_step_times_s": json.dumps(times),
            "surge_step_sizes_ms": json.dumps([round(s, 9) for s in sizes]),
            "disturbance": int(self.disturbance),
        }


_MULTI_STEP = tuple((t, kn * KNOT) for t, kn in ((0.0, 10.0), (20.0, 15.0), (40.0, 20.0),
                                                  (60.0, 25.0)))
_SINE = (30.0 * DEG, 0.157)
SEAWAY = (("environment.wave_Hs", 0.02), ("environment.wave_Tp", 2.0),
          ("environment.wave_gamma", 3.3), ("environment.wave_dir", 180.0),
          ("environment.wave_components", 32.0), ("environment.seed", 1.0))
"""The ``seaway`` scenario's sea state (model scale)."""
# 5 -> 25 kn over 120 s as 1-s steps of 1/6 kn (references are piecewise constant), then held
_RAMP = tuple((float(i), (5.0 + 20.0 * i / 120.0) * KNOT) for i in range(121))

SCENARIOS: dict[str, Scenario] = {
    s.id: s
    for s in (
        Scenario(
            "paper-step", 1,
            "From rest: surge 15 kn and heading 30 deg as steps (Sec. 4.1, Figs 6-7).",
            duration_s=60.0, surge_steps=((0.0, 15.0 * KNOT),),
            heading_steps=((0.0, 30.0 * DEG),), paper_section="4.1",
            notes=("duration not given by the paper; 60 s shows every transient",),
        ),
        Scenario(
            "paper-sine", 1,
            "Surge steps 10/15/20/25 kn at 0/20/40/60 s from rest, heading 30 deg sin(0.157 t), "
            "300 s (Sec. 4.2, Figs 8-9).",
            duration_s=300.0, surge_steps=_MULTI_STEP, heading_sine=_SINE, paper_section="4.2",
            notes=("step times assumed 0/20/40/60 s ('increased gradually until 60 s', E-G4)",),
        ),
        Scenario(
            "paper-porpoising", 1,
            "As paper-sine with the pitching-moment disturbance of eqs (13), (65), (66) "
            "(Sec. 4.3, Figs 10-11, Table 5).",
            duration_s=300.0, surge_steps=_MULTI_STEP, heading_sine=_SINE, disturbance=True,
            paper_section="4.3",
            notes=("step times assumed 0/20/40/60 s (E-G4)",),
        ),
        Scenario(
            "rudder-step", 1,
            "Actuator test: rudder commanded to 30 deg at t = 0, no thrust, 10 s (Fig. 5).",
            duration_s=10.0, surge_steps=((0.0, 0.0),),
            schedule=((0.0, 0.0, 30.0 * DEG),), default_controller="open-loop",
            paper_section="4",
        ),
        Scenario(
            "straight-run", 1,
            "Open loop: constant 200 N thrust, rudder amidships, 60 s.",
            duration_s=60.0, surge_steps=((0.0, 15.0 * KNOT),),
            schedule=((0.0, 200.0, 0.0),), default_controller="open-loop",
        ),
        Scenario(
            "turning-circle", 1,
            "Open loop: 200 N thrust, rudder 1 deg to starboard from 10 s, 60 s.",
            duration_s=60.0, surge_steps=((0.0, 15.0 * KNOT),),
            schedule=((0.0, 200.0, 0.0), (10.0, 200.0, 1.0 * DEG)),
            default_controller="open-loop",
        ),
        Scenario(
            "speed-ramp", 1,
            "Surge 5 -> 25 kn over 120 s (1-s steps of 1/6 kn), then held 30 s; heading held "
            "at 0: trim, sinkage, resistance and porpoising margin against speed (issue 10).",
            duration_s=150.0, surge_steps=_RAMP, u0=5.0 * KNOT,
            notes=("compare with uph.model.equilibrium(p, u) along the run",),
        ),
        Scenario(
            "porpoising", 1,
            "The physical boat with its CG 48 mm aft (planing.lcg 0.40 m, r_y 0.5 m) at 10 kn, "
            "where its heave-pitch linearisation is unstable (+0.48 /s, 2.3 Hz), with the "
            "paper's sine heading command 30 deg sin(0.157 t), 120 s (issue 10).",
            duration_s=120.0, surge_steps=((0.0, 10.0 * KNOT),), heading_sine=_SINE,
            u0=10.0 * KNOT, overrides=(("planing.lcg", 0.40),),
            notes=("porpoising emerges from the planing hydrodynamics of planing.hydrodynamics "
                   "= 'savitsky'; the paper model has no such mode",),
        ),
        Scenario(
            "seaway", 1,
            "The physical boat at 10 kn with the paper's sine heading 30 deg sin(0.157 t) in a "
            "head sea: JONSWAP Hs 0.02 m, Tp 2.0 s, gamma 3.3 (model scale; at a Froude scale "
            "of 1:4, an 8 m boat, Hs 0.08 m, Tp 4.0 s: sea state 1), 32 components, seed 1, "
            "120 s (issue 12; run it with --model physical).",
            duration_s=120.0, surge_steps=((0.0, 10.0 * KNOT),), heading_sine=_SINE,
            u0=10.0 * KNOT, overrides=SEAWAY,
            notes=("waves travel to 180 deg (from ahead at psi = 0)",
                   "the physical hull's heave-pitch is barely stable at 10 kn (margin -0.03 /s): "
                   "from Hs ~0.03 m at Tp 2 s the sea drives it to the tilt limit (docs/model.md "
                   "Sec. 6)"),
        ),
        Scenario(
            "cross-current", 1,
            "The physical boat at 10 kn, heading 0 then a 30 deg heading step at 20 s, "
            "in a uniform 0.5 m/s current setting east (on the beam), 80 s (issue 12): the "
            "water-relative motion is the calm run's, the track drifts 0.5 m/s east.",
            duration_s=80.0, surge_steps=((0.0, 10.0 * KNOT),),
            heading_steps=((0.0, 0.0), (20.0, 30.0 * DEG)), u0=10.0 * KNOT,
            overrides=(("environment.current_speed", 0.5), ("environment.current_dir", 90.0)),
            notes=("a heading autopilot does not see a uniform current (Galilean invariance); "
                   "only the ground track does",),
        ),
        Scenario(
            "gusty-crosswind", 1,
            "The physical boat at 10 kn holding the paper's sine heading in an 8 m/s wind from "
            "the east (wind_dir 270: on the starboard beam at psi = 0) with Harris gusts of "
            "15 % RMS, 120 s (issue 12).",
            duration_s=120.0, surge_steps=((0.0, 10.0 * KNOT),), heading_sine=_SINE,
            u0=10.0 * KNOT,
            overrides=(("environment.wind_speed", 8.0), ("environment.wind_dir", 270.0),
                       ("environment.gust", 0.15), ("environment.seed", 1.0)),
        ),
    )
}
"""Registered scenarios. The three paper ids are a public contract."""

SEA_SCENARIOS = ("seaway", "cross-current", "gusty-crosswind")
"""The environment scenarios of issue 12 (for the physical model)."""

PAPER_SCENARIOS = ("paper-step", "paper-sine", "paper-porpoising")


def get_scenario(scenario_id: str) -> Scenario:
    """The registered scenario, or a ParameterError listing the allowed ids.

    Parameters
    ----------
    scenario_id : str
        A registered scenario id.
    """
    try:
        return SCENARIOS[scenario_id]
    except KeyError:
        raise ParameterError(
            f"scenario '{scenario_id}' unknown (allowed: {', '.join(SCENARIOS)})"
        ) from None
