"""python-control interop (``pip install "uph[control]"``): the plant as a control system.

- :func:`trim` finds the straight run at surge speed u: the thrust that balances the
  resistance, with heave, pitch and their rates at rest (no force left on them).
- :func:`linearize` returns a ``control.StateSpace`` of the plant about that trim, from
  central differences of the compiled state derivative
  (:func:`uph.model.plant.derivative_into`, the function the simulator integrates), with
  named states (:data:`STATE_NAMES`), inputs (:data:`INPUT_NAMES`) and outputs.
- :func:`plant_nlsys` returns a ``control.NonlinearIOSystem`` of the same plant, so
  ``control.input_output_response`` can simulate it and ``control.linearize`` can
  linearize it.

States, inputs and outputs are SI (m, rad, m/s, rad/s, N). The linear model holds where the
plant is nearly linear: small rudder and heading-rate deviations. In the yaw channel that
means r small enough that the sway it drives (m u r against the sway damping) stays small;
see ``docs/model.md`` ("python-control") and ``tests/test_interop.py`` for where it is
checked.

>>> import uph
>>> from uph.interop import linearize
>>> sys = linearize(uph.params.load("paper"), 7.7)
>>> sys.input_labels, sys.output_labels
(['thrust', 'rudder_cmd'], ['u', 'psi', 'r', 'delta'])
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from typing import Any

import numpy as np

from uph.errors import ParameterError
from uph.model.planing import surge_resistance
from uph.model.plant import (
    ETA_NAMES,
    N_STATE,
    NU_NAMES,
    PlantConstants,
    calm_environment,
    derivative_into,
    plant_constants,
    plant_hull,
)
from uph.params.sets import Params

STATE_NAMES = (*ETA_NAMES, *NU_NAMES, "delta")
"""The 13 plant states, in :mod:`uph.model.plant` order."""
INPUT_NAMES = ("thrust", "rudder_cmd")
"""Inputs: propeller thrust P_u [N] and rudder-angle command [rad]."""
DEFAULT_OUTPUTS = ("u", "psi", "r", "delta")
"""Outputs of :func:`linearize` and :func:`plant_nlsys` unless ``outputs`` says otherwise."""

_U, _W, _Q, _R, _Z, _THETA, _DELTA = 6, 8, 10, 11, 2, 4, 12


def _control() -> Any:
    try:
        import control
    except ImportError:  # pragma: no cover - the extra is in [test]
        raise ParameterError("uph.interop needs python-control: pip install "
                             "\"uph[control]\"") from None
    return control


def _output_indices(outputs: Sequence[str]) -> list[int]:
    out = []
    for name in outputs:
        if name not in STATE_NAMES:
            raise ParameterError(f"output '{name}' unknown (allowed: "
                                 f"{', '.join(STATE_NAMES)})")
        out.append(STATE_NAMES.index(name))
    if not out:
        raise ParameterError("outputs: name at least one state")
    return out


class _Plant:
    """The compiled derivative with its constants and work arrays bound."""

    def __init__(self, p: Params, disturbance: bool):
        self.pc: PlantConstants = plant_constants(p)
        self.hull = plant_hull(self.pc)
        self.disturbance = float(disturbance)
        self.work = np.zeros(18)
        self.env = calm_environment()

    def f(self, x: np.ndarray, thrust: float, rudder_cmd: float, limit: bool = True
          ) -> np.ndarray:
        """x_dot (13,); thrust limited to the propeller's range (as the simulator does) if
        ``limit``."""
        pc = self.pc
        out = np.zeros(N_STATE)
        if limit:
            thrust = min(max(float(thrust), pc.thrust_min), pc.thrust_max)
        derivative_into(np.ascontiguousarray(x, dtype=float), 0.0, thrust, float(rudder_cmd),
                        self.disturbance, self.env, pc, self.hull, None, self.work, out)
        return out


def trim(p: Params, u: float, disturbance: bool = False) -> tuple[np.ndarray, np.ndarray]:
    """The straight run at surge speed ``u``: state x0 (13,) and inputs (thrust, rudder).

    Solves u' = w' = q' = z' = r' = 0 for the thrust, heave z, pitch theta, heave velocity w
    and the rudder angle (held: delta = rudder command), with no roll, sway or yaw rate,
    starting from thrust = R(u) of eq (64), the hull level and the rudder amidships. The
    rudder is zero unless a constant yaw moment acts (the paper model's heading coupling
    with the disturbance on).

    Parameters
    ----------
    p : Params
    u : float
        Surge speed [m/s], > 0.
    disturbance : bool
        Whether the pitching moment of eq (13) acts (it moves the pitch or heading trim).

    Returns
    -------
    (x0, u0) : ndarray (13,), ndarray (2,)
        The trim state and (thrust [N], rudder command [rad]).

    Raises
    ------
    ParameterError
        ``u`` not positive, a trim outside the thrust or rudder range, or no straight run
        (a state other than the position still moving at the solution).
    """
    from scipy.optimize import root

    if isinstance(u, bool) or not (isinstance(u, int | float) and math.isfinite(u)
                                   and u > 0.0):
        raise ParameterError(f"u = {u!r} m/s: must be a positive speed")
    plant = _Plant(p, disturbance)
    pc = plant.pc

    def state(z: np.ndarray) -> np.ndarray:
        x = np.zeros(N_STATE)
        x[_U] = u
        x[_Z], x[_THETA], x[_W], x[_DELTA] = z[1], z[2], z[3], z[4]
        return x

    def residual(z: np.ndarray) -> np.ndarray:
        d = plant.f(state(z), z[0], z[4], limit=False)
        return np.array([d[_U], d[_W], d[_Q], d[_Z], d[_R]])

    guess = np.array([surge_resistance(u, pc.R_1, pc.R_0, pc.u_blend), 0.0, 0.0, 0.0, 0.0])
    sol = root(residual, guess, tol=1e-12)
    thrust, rudder = float(sol.x[0]), float(sol.x[4])
    if not (pc.thrust_min <= thrust <= pc.thrust_max):
        raise ParameterError(f"u = {u:g} m/s: the straight run needs thrust {thrust:.4g} N, "
                             f"outside thrust [{pc.thrust_min:g}, {pc.thrust_max:g}] N")
    if not abs(rudder) < pc.delta_max:
        raise ParameterError(f"u = {u:g} m/s: the straight run needs rudder "
                             f"{math.degrees(rudder):.3g} deg, beyond rudder.delta_max")
    x0 = state(sol.x)
    moving = np.abs(plant.f(x0, thrust, rudder, limit=False)[2:])
    if not np.max(moving) <= 1e-8 * max(1.0, u):
        name = STATE_NAMES[2 + int(np.argmax(moving))]
        raise ParameterError(f"u = {u:g} m/s: no straight-run trim ({name}' = "
                             f"{np.max(moving):.3g} at the best solution)")
    return x0, np.array([thrust, rudder])


def jacobians(p: Params, x0: np.ndarray, u0: np.ndarray, disturbance: bool = False
              ) -> tuple[np.ndarray, np.ndarray]:
    """A = df/dx (13, 13) and B = df/d(thrust, rudder_cmd) (13, 2) at (x0, u0).

    Central differences, step h_j = eps^(1/3) max(1, |z_j|) (eps the float64 epsilon),
    of the compiled derivative; the error is O(h^2), about 1e-10 relative.

    Parameters
    ----------
    p : Params
    x0 : array_like (13,)
        State to linearize about.
    u0 : array_like (2,)
        Inputs (thrust [N], rudder command [rad]) there; thrust is not limited here.
    disturbance : bool
        Whether the pitching-moment disturbance acts.
    """
    plant = _Plant(p, disturbance)
    x0 = np.asarray(x0, dtype=float)
    z0 = np.concatenate((x0, np.asarray(u0, dtype=float)))
    n = N_STATE
    J = np.zeros((n, n + 2))
    for j in range(n + 2):
        h = np.finfo(float).eps ** (1 / 3) * max(1.0, abs(z0[j]))
        zp, zm = z0.copy(), z0.copy()
        zp[j] += h
        zm[j] -= h
        J[:, j] = (plant.f(zp[:n], zp[n], zp[n + 1], limit=False)
                   - plant.f(zm[:n], zm[n], zm[n + 1], limit=False)) / (2.0 * h)
    return J[:, :n], J[:, n:]


def linearize(p: Params, u: float, outputs: Sequence[str] = DEFAULT_OUTPUTS,
              disturbance: bool = False, name: str | None = None) -> Any:
    """The plant linearized about the straight run at surge speed ``u``.

    Parameters
    ----------
    p : Params
    u : float
        Surge speed of the trim [m/s].
    outputs : sequence of str
        States to output (names of :data:`STATE_NAMES`); default ``u, psi, r, delta``.
    disturbance : bool
        Linearize with the pitching-moment disturbance acting.
    name : str, optional
        The system's name (default ``uph-<set>``).

    Returns
    -------
    control.StateSpace
        x' = A dx + B du, y = C dx about the trim: states, inputs (``thrust``,
        ``rudder_cmd``) and outputs named; deviations from the trim :func:`trim` returns, SI.
    """
    ct = _control()
    idx = _output_indices(outputs)
    x0, u0 = trim(p, u, disturbance)
    A, B = jacobians(p, x0, u0, disturbance)
    C = np.zeros((len(idx), N_STATE))
    for i, j in enumerate(idx):
        C[i, j] = 1.0
    D = np.zeros((len(idx), 2))
    return ct.ss(A, B, C, D, inputs=list(INPUT_NAMES), outputs=list(outputs),
                 states=list(STATE_NAMES), name=name or f"uph-{p.name}")


def observable_part(sys: Any, outputs: Sequence[str] | None = None,
                    inputs: Sequence[str] | None = None) -> Any:
    """``sys`` (or its ``outputs`` x ``inputs`` block) without the states that neither an
    output nor another kept state depends on.

    Such states (the north and east positions always, the heading when it is not an output)
    are unobservable, so removing them leaves the input-output map unchanged; what is left
    has no pure integrator that the outputs cannot see, so ``control.dcgain`` and
    ``control.step_info`` give finite values for, e.g., the ``r`` / ``rudder_cmd`` block.
    (An exact, structural reduction: no tolerance, no slycot.)

    Parameters
    ----------
    sys : control.StateSpace
        With named states (as :func:`linearize` returns).
    outputs, inputs : sequence of str, optional
        Keep only these outputs and inputs (by name); all by default. (Selecting here keeps
        the state names, which ``sys[outputs, inputs]`` does not.)

    Returns
    -------
    control.StateSpace
        The kept states keep their names.
    """
    ct = _control()
    out_names = list(sys.output_labels) if outputs is None else list(outputs)
    in_names = list(sys.input_labels) if inputs is None else list(inputs)
    for names, pool, what in ((out_names, sys.output_labels, "output"),
                              (in_names, sys.input_labels, "input")):
        for n in names:
            if n not in pool:
                raise ParameterError(f"{what} '{n}' unknown (allowed: {', '.join(pool)})")
    oi = [list(sys.output_labels).index(n) for n in out_names]
    ii = [list(sys.input_labels).index(n) for n in in_names]
    A = np.asarray(sys.A)
    B, C, D = (np.asarray(sys.B)[:, ii], np.asarray(sys.C)[oi, :],
               np.asarray(sys.D)[np.ix_(oi, ii)])
    keep = list(range(A.shape[0]))
    changed = True
    while changed:
        changed = False
        for j in list(keep):
            others = [i for i in keep if i != j]
            if not np.any(C[:, j]) and not np.any(A[others, j]):
                keep.remove(j)
                changed = True
    k = np.array(keep, dtype=int)
    return ct.ss(A[np.ix_(k, k)], B[k, :], C[:, k], D, inputs=in_names,
                 outputs=out_names, states=[sys.state_labels[i] for i in keep],
                 name=f"{sys.name}_observed")


def plant_nlsys(p: Params, outputs: Sequence[str] = DEFAULT_OUTPUTS,
                disturbance: bool = False, name: str | None = None) -> Any:
    """The nonlinear plant as a ``control.NonlinearIOSystem``.

    Parameters
    ----------
    p : Params
    outputs : sequence of str
        States to output (names of :data:`STATE_NAMES`).
    disturbance : bool
        Whether the pitching-moment disturbance acts.
    name : str, optional
        The system's name (default ``uph-<set>``).

    Returns
    -------
    control.NonlinearIOSystem
        States :data:`STATE_NAMES`, inputs ``thrust`` [N] (limited to the propeller's range,
        as in the simulator) and ``rudder_cmd`` [rad], the named outputs; the update
        function is the compiled derivative the simulator integrates.
    """
    ct = _control()
    idx = _output_indices(outputs)
    plant = _Plant(p, disturbance)

    def update(t: float, x: np.ndarray, u: np.ndarray, params: dict) -> np.ndarray:
        return plant.f(x, u[0], u[1])

    def output(t: float, x: np.ndarray, u: np.ndarray, params: dict) -> np.ndarray:
        return np.asarray(x)[idx]

    return ct.nlsys(update, output, inputs=list(INPUT_NAMES), outputs=list(outputs),
                    states=list(STATE_NAMES), name=name or f"uph-{p.name}")


__all__ = ["DEFAULT_OUTPUTS", "INPUT_NAMES", "STATE_NAMES", "jacobians", "linearize",
           "observable_part", "plant_nlsys", "trim"]
