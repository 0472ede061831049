"""The 6-DOF planing-hull plant: state layout and the state derivative.

State x (13,) = [eta (6): x, y, z, phi, theta, psi;  nu (6): u, v, w, p, q, r;  delta].

Equations of motion (Fossen form, eq (2) with the completions of E-B7)::

    (M_RB + M_A) nu_dot + C_RB(nu) nu + D nu + G eta = tau
    tau = [T - R(u), 0, 0, 0, k_p D_q(u), x_delta T sin(delta) + k_c (D_q(u) - D_q(0))]

k_p (``disturbance.pitch_coupling``) and k_c (``disturbance.heading_coupling``) say where the
pitching moment of eq (13) acts: on pitch (``physical``) or brought into the heading channel
(``paper``); both are multiplied by the scenario's disturbance switch.
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np

from uph.jit import kernel
from uph.model.hydrostatics import (
    added_mass_matrix,
    damping_force,
    damping_vector,
    restoring_force,
    restoring_vector,
)
from uph.model.kinematics import eta_dot
from uph.model.planing import (
    mean_velocity_ratio,
    pitching_moment_at,
    surge_resistance,
    trim_moment,
)
from uph.model.rigid_body import coriolis_force, inertia_about_origin, mass_matrix
from uph.model.rudder import rudder_rate, rudder_yaw_moment
from uph.params.sets import Params

N_STATE = 13
"""Length of the plant state vector."""
ETA = slice(0, 6)
NU = slice(6, 12)
DELTA = 12
DOF = ("surge", "sway", "heave", "roll", "pitch", "yaw")
ETA_NAMES = ("x", "y", "z", "phi", "theta", "psi")
NU_NAMES = ("u", "v", "w", "p", "q", "r")


class PlantConstants(NamedTuple):
    """Everything the compiled plant needs, flattened from :class:`uph.params.Params` (SI).

    Vectors and matrices are tuples of floats (``M_inv[i][j]``), not arrays: numba passes
    tuples by value, so the kernels reading them do no reference counting, which costs more
    than the arithmetic at a microsecond per step.
    """

    m: float
    r_g: tuple[float, ...]
    I_O: tuple[tuple[float, ...], ...]
    M_inv: tuple[tuple[float, ...], ...]
    D: tuple[float, ...]
    G: tuple[float, ...]
    trim: float
    vm_ratio: float
    rho: float
    A_w: float
    C_f: float
    a: float
    f: float
    R_1: float
    R_0: float
    u_blend: float
    t_d: float
    rate_max: float
    delta_max: float
    x_delta: float
    thrust_min: float
    thrust_max: float
    pitch_coupling: float
    heading_coupling: float
    D_q0: float
    tilt_max: float


def total_mass_matrix(p: Params) -> np.ndarray:
    """M = M_RB + M_A, the matrix the plant inverts (rigid body eq (3) plus added mass)."""
    return mass_matrix(p.hull) + added_mass_matrix(p.added_mass)


def _tuples(a: np.ndarray) -> tuple:
    """A vector as a tuple of floats, a matrix as a tuple of row tuples."""
    return tuple(_tuples(r) for r in a) if a.ndim > 1 else tuple(float(v) for v in a)


def plant_constants(p: Params) -> PlantConstants:
    """Flatten a parameter set into the compiled plant's constants (M^-1 precomputed)."""
    h, pl = p.hull, p.planing
    trim = trim_moment(h.m * pl.g, pl.tau, pl.epsilon, pl.c, pl.f)
    vm = mean_velocity_ratio(pl.lambda_w, pl.tau, pl.beta)
    return PlantConstants(
        m=h.m,
        r_g=(h.x_g, h.y_g, h.z_g),
        I_O=_tuples(inertia_about_origin(h)),
        M_inv=_tuples(np.linalg.inv(total_mass_matrix(p))),
        D=_tuples(damping_vector(p.damping)),
        G=_tuples(restoring_vector(p.restoring)),
        trim=trim,
        vm_ratio=vm,
        rho=pl.rho,
        A_w=pl.A_w,
        C_f=pl.C_f,
        a=pl.a,
        f=pl.f,
        R_1=p.resistance.R_1,
        R_0=p.resistance.R_0,
        u_blend=p.resistance.u_blend,
        t_d=p.rudder.t_d,
        rate_max=p.rudder.rate_max,
        delta_max=p.rudder.delta_max,
        x_delta=p.rudder.x_delta,
        thrust_min=p.thrust.min,
        thrust_max=p.thrust.max,
        pitch_coupling=p.disturbance.pitch_coupling,
        heading_coupling=p.disturbance.heading_coupling,
        D_q0=pitching_moment_at(0.0, trim, vm, pl.rho, pl.A_w, pl.C_f, pl.a, pl.f),
        tilt_max=p.limits.tilt_max,
    )


@kernel
def pitching_moment_signal(u: float, pc: PlantConstants) -> float:
    """D_q(u) [N m], eq (13), with the set's C_f (the Fig. 11a signal)."""
    return pitching_moment_at(u, pc.trim, pc.vm_ratio, pc.rho, pc.A_w, pc.C_f, pc.a, pc.f)


@kernel
def generalized_force(x: np.ndarray, thrust: float, disturbance: float, pc: PlantConstants,
                      out: np.ndarray) -> None:
    """Write tau, the control, resistance and pitching-moment forces, into out[:6].

    Parameters
    ----------
    x : ndarray, shape (13,)
        Plant state.
    thrust : float
        Applied propeller thrust P_u [N] (already limited).
    disturbance : float
        1.0 where the scenario switches the pitching-moment disturbance on, else 0.0.
    pc : PlantConstants
    out : ndarray, shape (>= 6,)
    """
    u = x[6]
    d_q = disturbance * pitching_moment_signal(u, pc)
    out[0] = thrust - surge_resistance(u, pc.R_1, pc.R_0, pc.u_blend)
    out[1] = 0.0
    out[2] = 0.0
    out[3] = 0.0
    out[4] = pc.pitch_coupling * d_q
    out[5] = rudder_yaw_moment(x[DELTA], thrust, pc.x_delta) + pc.heading_coupling * (
        d_q - disturbance * pc.D_q0
    )


@kernel(inline="always")  # into rk4_step: its four stage views then need no reference counts
def derivative_into(x: np.ndarray, thrust: float, rudder_cmd: float, disturbance: float,
                    pc: PlantConstants, work: np.ndarray, out: np.ndarray) -> None:
    """Write x_dot into ``out`` (13,), using ``work`` (>= 18,) as scratch; no allocation.

    The composition of eqs (1)-(4), (13), (39), (43), (64)-(66) and the completions.
    """
    eta = x[ETA]
    nu = x[NU]
    tau = work[0:6]
    force = work[6:12]
    generalized_force(x, thrust, disturbance, pc, tau)
    coriolis_force(pc.m, pc.r_g, pc.I_O, nu, force)
    for i in range(6):
        tau[i] -= force[i]
    damping_force(nu, pc.D, force)
    for i in range(6):
        tau[i] -= force[i]
    restoring_force(eta, pc.G, force)
    for i in range(6):
        tau[i] -= force[i]
    for i in range(6):
        acc = 0.0
        for j in range(6):
            acc += pc.M_inv[i][j] * tau[j]
        out[6 + i] = acc
    eta_dot(eta, nu, out)
    out[DELTA] = rudder_rate(x[DELTA], rudder_cmd, pc.t_d, pc.rate_max, pc.delta_max)


def derivative(t: float, x: np.ndarray, inputs: tuple[float, float], disturbance: bool,
               p: Params) -> np.ndarray:
    """The plant's state derivative x_dot = f(t, x, inputs) (convenience, allocates).

    Parameters
    ----------
    t : float
        Time [s] (the plant is time-invariant; kept for the solver's signature).
    x : array_like, shape (13,)
        State [eta, nu, delta].
    inputs : (float, float)
        (thrust [N], rudder command [rad]); thrust is limited to the propeller's range.
    disturbance : bool
        Whether the pitching-moment disturbance of Sec. 4.3 acts.
    p : Params

    Returns
    -------
    ndarray, shape (13,)
    """
    pc = plant_constants(p)
    thrust = min(max(float(inputs[0]), pc.thrust_min), pc.thrust_max)
    out = np.zeros(N_STATE)
    derivative_into(np.asarray(x, dtype=float), thrust, float(inputs[1]), float(disturbance), pc,
                    np.zeros(18), out)
    return out
