"""The first-order yaw model a heading controller is designed on (Nomoto reduction).

Conventional heading autopilots (and the baselines of :mod:`uph.control.baselines`) are tuned
on the first-order model (Nomoto 1957; Fossen 2021, Sec. 7.2)::

    I_z r' = -N r + x_delta P_u sin(delta)

For the paper's completions (``planing.hydrodynamics = "paper"``) its coefficients are the
plant's own: N = D_66 and the vectored-thrust arm x_delta (eq 39). For the planing hull
(``"savitsky"``) the sway-yaw pair of :func:`uph.model.manoeuvring.sway_yaw_derivatives` at a
design speed is reduced to a first-order model that keeps its steady gain K (r/delta at
s = 0) and its initial yaw acceleration per radian of steering, N_delta / I_z (s -> inf):
B = N_delta, N = B / K. Nomoto's usual reduction T = T_1 + T_2 - T_3 cannot be used: the
sway coupling puts the zero of r/delta (T_3 = 1.0 s at 15 kn) slower than the complex pole
pair (0.39 s), so it gives T < 0. The equivalent arm is x_delta = B / T_eq, with T_eq the
thrust of the straight run at that speed: most of the steering force comes from the lift of
the turning lower unit, so it scales with U^2 and not with thrust, and the thrust-scheduled
gain of the controllers holds at the design speed only (docs/model.md, "Design model of
the baselines").
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from uph.params.sets import Params
from uph.units import KNOT

DESIGN_SPEED = 15.0 * KNOT
"""Speed [m/s] of the design model: the paper's nominal 15 kn (Sec. 4.1)."""


@dataclass(frozen=True)
class YawDesignModel:
    """Coefficients of ``I_z r' = -N r + x_delta P_u sin(delta)``.

    Attributes
    ----------
    I_z : float
        Yaw inertia with added inertia [kg m^2].
    N : float
        Linear yaw damping [N m s] (positive: damping).
    x_delta : float
        Arm of the steering force per unit thrust [m].
    T : float
        Nomoto time constant I_z / N [s].
    speed : float
        Design speed [m/s] (nan for the paper's completions, which do not depend on it).
    """

    I_z: float
    N: float
    x_delta: float
    T: float
    speed: float



def yaw_design_model(p: Params, u: float = DESIGN_SPEED) -> YawDesignModel:
    """The first-order yaw model of the nominal boat ``p`` at speed ``u``.

    Parameters
    ----------
    p : Params
        Nominal parameter set (what the controller is designed from).
    u : float
        Design speed [m/s] (used by the planing hull only).

    Returns
    -------
    YawDesignModel
    """
    from uph.model.plant import total_mass_matrix

    I_z = 1.0 / float(np.linalg.inv(total_mass_matrix(p))[5, 5])
    if p.planing.hydrodynamics != "savitsky":
        N = p.damping.D_66
        return YawDesignModel(I_z, N, p.rudder.x_delta, I_z / N if N > 0 else np.inf,
                              float("nan"))
    from uph.model.manoeuvring import sway_yaw_derivatives

    sy = sway_yaw_derivatives(p, u)
    b = np.array([sy.Y_delta / sy.m_22, sy.N_delta / sy.m_66])
    K = steady_gain(sy.A, b)
    T = sy.time_constants[0]
    N = I_z / T
    return YawDesignModel(I_z, N, abs(K) * N / sy.thrust, T, float(u))


def steady_gain(A: np.ndarray, b: np.ndarray) -> float:
    """Steady yaw rate per radian of steering, r/delta at s = 0, of x' = A x + b delta.

    Parameters
    ----------
    A : ndarray, shape (2, 2)
        State matrix of (v, r) (stable).
    b : ndarray, shape (2,)
        Input vector per radian of steering angle.

    Examples
    --------
    >>> steady_gain(np.array([[-2.0, 0.0], [0.0, -0.5]]), np.array([0.0, 1.0]))
    2.0
    """
    return float(np.linalg.solve(np.asarray(A, float), -np.asarray(b, float))[1])
