"""Sway and yaw of a small planing hull: hydrodynamic derivatives that scale with speed.

Body axes at the CG (Fossen): x forward, y starboard, yaw positive bow to starboard. Three
contributions, each a point force (derivations in docs/model.md, "Physical planing hull"):

1. **Hull cross-flow on the deadrise bottom.** A drift v changes the normal inflow of the two
   bottom panels by +-v sin(beta) against the trim's U tau; their normal forces (each N/2)
   change in proportion and have a lateral component sin(beta), so
   Y_hull = -N sin^2(beta) / (U tau) * (v + x_p r), acting at the centre of pressure x_p
   (l_p - lcg, aft of the CG). N is the instantaneous Savitsky normal force, so the side force
   and its yaw damping follow the wetted length (the path from porpoising to heading).
   A derivation here (an estimate, research brief Sec. 3), not a published coefficient.
2. **Skeg / lower unit** at the thrust point x_f = l_T - lcg: a low-aspect-ratio foil of area
   A_f and lift slope C_La, Y_fin = -1/2 rho U^2 A_f C_La (v + x_f r)/U (Fossen 2021,
   Sec. 6.7, fin lift), plus the steering angle when the lower unit turns with the thrust.
3. **Thrust-vector steering**: thrust T turned by delta gives Y = -T sin(delta) at x_f
   (N = x_f Y > 0 for delta > 0, the paper's eq (39) moment x_delta T sin(delta)).

In the plant, the thrust's side force enters through the vectored thrust itself; here it is
linearised for :func:`sway_yaw_derivatives`.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from uph.jit import kernel
from uph.model.planing_hull import equilibrium_of, hull_data_from, hull_forces_full
from uph.params.sets import Params


@kernel(inline="always")
def sway_yaw_force(U: float, v: float, r: float, delta: float, normal: float, tau: float,
                   x_p: float, x_f: float, beta: float, rho: float, A_f: float, C_La: float,
                   steers: float, u_floor: float, sin_beta: float | None = None
                   ) -> tuple[float, float]:
    """Hull and fin side force Y [N] and yaw moment N [N m] about the CG (thrust excluded).

    Parameters
    ----------
    U : float
        Forward speed [m/s]; the hull term uses max(U, u_floor) (its 1/U has no meaning at
        rest, where Savitsky's lift is buoyancy).
    v, r : float
        Sway velocity [m/s] and yaw rate [rad/s].
    delta : float
        Steering angle [rad] (turns the fin only if ``steers`` = 1).
    normal, tau, x_p : float
        Savitsky normal force [N], trim [rad] and centre of pressure relative to the CG
        [m, forward positive] at the current state.
    x_f, beta, rho, A_f, C_La, steers, u_floor : float
        Fin position [m], deadrise [rad], water density, fin area [m^2] and lift slope
        [1/rad], whether the fin steers, speed floor [m/s].
    sin_beta : float, optional
        sin(beta) precomputed (``HullData.sin_b``: the hot loop's; computed if omitted).
    """
    ue = U if U > u_floor else u_floor
    if sin_beta is None:
        sb = math.sin(beta)
    else:
        sb = sin_beta
    k_h = normal * sb * sb / (ue * tau) if tau > 0.0 else 0.0
    y_h = -k_h * (v + x_p * r)
    u_pos = U if U > 0.0 else 0.0
    q = 0.5 * rho * A_f * C_La
    y_f = -q * u_pos * (v + x_f * r) - q * u_pos * u_pos * steers * delta
    return y_h + y_f, x_p * y_h + x_f * y_f


@dataclass(frozen=True)
class SwayYaw:
    """Linear sway-yaw model at one speed: M nu_dot = A nu + b delta, nu = (v, r).

    Attributes
    ----------
    speed, thrust : float
        U [m/s] and the equilibrium thrust [N].
    Y_v, Y_r, N_v, N_r : float
        Hydrodynamic derivatives [N s/m, N s, N s, N m s].
    Y_delta, N_delta : float
        Steering derivatives [N/rad, N m/rad].
    m_22, m_66, mass : float
        Sway mass with added mass [kg], yaw inertia with added inertia [kg m^2], rigid mass.
    """

    speed: float
    thrust: float
    Y_v: float
    Y_r: float
    N_v: float
    N_r: float
    Y_delta: float
    N_delta: float
    m_22: float
    m_66: float
    mass: float

    @property
    def A(self) -> np.ndarray:
        """State matrix M^-1 [[Y_v, Y_r - m U], [N_v, N_r]] (rigid-body Coriolis m U r)."""
        D = np.array([[self.Y_v, self.Y_r - self.mass * self.speed], [self.N_v, self.N_r]])
        return np.diag([1.0 / self.m_22, 1.0 / self.m_66]) @ D

    @property
    def stability_index(self) -> float:
        """C = Y_v N_r - N_v (Y_r - m U): straight-line (dynamic) stability if > 0
        (Fossen 2021, Sec. 7.1, with the CG at the origin)."""
        return self.Y_v * self.N_r - self.N_v * (self.Y_r - self.mass * self.speed)

    @property
    def time_constants(self) -> tuple[float, float]:
        """(slow, fast) time constants [s], -1/Re of the eigenvalues of A."""
        ev = np.linalg.eigvals(self.A)
        t = sorted(-1.0 / ev.real)
        return float(t[1]), float(t[0])

    def steady_yaw_rate(self, delta: float) -> float:
        """Steady yaw rate [rad/s] at steering angle ``delta`` [rad] (linear).

        Parameters
        ----------
        delta : float
            Rudder (steering) angle [rad].
        """
        b = np.array([self.Y_delta / self.m_22, self.N_delta / self.m_66]) * delta
        return float(np.linalg.solve(self.A, -b)[1])

    def turning_radius(self, delta: float) -> float:
        """Steady turning radius U / |r| [m] at steering angle ``delta`` [rad] (linear).

        Parameters
        ----------
        delta : float
            Rudder (steering) angle [rad].
        """
        return abs(self.speed / self.steady_yaw_rate(delta))


def sway_yaw_derivatives(p: Params, u: float) -> SwayYaw:
    """The linear sway-yaw model of :func:`sway_yaw_force` plus thrust vectoring at the
    planing equilibrium of speed ``u`` [m/s] (trim, normal force, centre of pressure and
    thrust from :func:`uph.model.equilibrium`).

    Parameters
    ----------
    p : Params
        The parameter set.
    u : float
        Surge speed [m/s].
    """
    h = hull_data_from(p)
    eq = equilibrium_of(h, u)
    _, _, _, normal, l_p = hull_forces_full(eq.cg_height, eq.trim, u, h)
    x_p = l_p - h.lcg
    x_f = p.thrust.l_T - h.lcg
    fin = p.fin
    args = (h.beta, h.rho, fin.A_f, fin.C_La, fin.steers, p.resistance.u_blend)
    eps = 1e-4
    y0, n0 = sway_yaw_force(u, 0.0, 0.0, 0.0, normal, eq.trim, x_p, x_f, *args)
    yv, nv = sway_yaw_force(u, eps, 0.0, 0.0, normal, eq.trim, x_p, x_f, *args)
    yr, nr = sway_yaw_force(u, 0.0, eps, 0.0, normal, eq.trim, x_p, x_f, *args)
    yd, nd = sway_yaw_force(u, 0.0, 0.0, eps, normal, eq.trim, x_p, x_f, *args)
    t_side = -eq.thrust  # d(-T sin(delta))/d(delta) at delta = 0
    return SwayYaw(
        speed=float(u), thrust=eq.thrust,
        Y_v=(yv - y0) / eps, Y_r=(yr - y0) / eps, N_v=(nv - n0) / eps, N_r=(nr - n0) / eps,
        Y_delta=(yd - y0) / eps + t_side, N_delta=(nd - n0) / eps + x_f * t_side,
        m_22=p.hull.m + p.added_mass.A_22, m_66=p.hull.I_z + p.added_mass.A_66,
        mass=p.hull.m,
    )
