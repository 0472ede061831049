"""Current: uniform, irrotational, constant in the earth frame (Fossen 2021, ch. 10.3).

v_c^n = V_c [cos beta_c, sin beta_c, 0] (north, east, down) with beta_c the direction the
current sets to, clockwise from north. In body axes nu_c = [R(Theta)^T v_c^n; 0]; every
hydrodynamic force acts on the water-relative velocity nu_r = nu - nu_c, and for a constant
irrotational current the equations of motion can integrate nu_r as the state::

    M nu_r_dot + C(nu_r) nu_r + D(nu_r) nu_r + g(eta) = tau
    eta_dot = J(eta) nu_r + [v_c^n; 0]

so the ground track carries the current and the water-relative motion is that of the calm
run (the exact check of issue 12: displacement V_c t, water-relative motion unchanged).
"""

from __future__ import annotations

import math

from uph.jit import kernel
from uph.params.sets import Params


def current_ned(p: Params) -> tuple[float, float]:
    """Current velocity (north, east) [m/s] of ``p.environment``: V_c (cos beta_c, sin beta_c).

    Parameters
    ----------
    p : Params
        The parameter set.
    """
    env = p.environment
    if env.current_speed == 0.0:
        return 0.0, 0.0
    return (env.current_speed * math.cos(env.current_dir),
            env.current_speed * math.sin(env.current_dir))


@kernel
def current_body(vn: float, ve: float, phi: float, theta: float,
                 psi: float) -> tuple[float, float, float]:
    """Current in body axes, (u_c, v_c, w_c) = R(Theta)^T [vn, ve, 0] [m/s].

    R(Theta) = R_z(psi) R_y(theta) R_x(phi), the zyx convention of Fossen 2021 eq (2.18)
    (the same matrix as :func:`uph.model.rotation_matrix`, written out here so the
    environment does not import the model layer).

    Parameters
    ----------
    vn : float
        Current north [m/s].
    ve : float
        Current east [m/s].
    phi : float
        Roll angle [rad].
    theta : float
        Pitch angle [rad].
    psi : float
        Heading [rad].
    """
    cphi, sphi = math.cos(phi), math.sin(phi)
    cth, sth = math.cos(theta), math.sin(theta)
    cpsi, spsi = math.cos(psi), math.sin(psi)
    # rows of R^T are the columns of R; the third NED component is zero
    u = cpsi * cth * vn + spsi * cth * ve
    v = (cpsi * sth * sphi - spsi * cphi) * vn + (spsi * sth * sphi + cpsi * cphi) * ve
    w = (cpsi * sth * cphi + spsi * sphi) * vn + (spsi * sth * cphi - cpsi * sphi) * ve
    return u, v, w


@kernel
def water_relative(u: float, v: float, w: float, uc: float, vc: float,
                   wc: float) -> tuple[float, float, float]:
    """Water-relative linear velocity nu_r = nu - nu_c [m/s] (Fossen 2021, ch. 10.3;
    angular rates are unchanged by an irrotational current).

    Parameters
    ----------
    u : float
        Surge speed [m/s].
    v : float
        Sway velocity [m/s].
    w : float
        Heave velocity [m/s].
    uc : float
        Current surge [m/s].
    vc : float
        Current sway [m/s].
    wc : float
        Current heave [m/s].
    """
    return u - uc, v - vc, w - wc


@kernel
def ground_velocity(vn_r: float, ve_r: float, vn: float, ve: float) -> tuple[float, float]:
    """Ground velocity (north, east) [m/s]: the water-relative one rotated to NED, (vn_r, ve_r),
    plus the current (vn, ve): eta_dot = J(eta) nu_r + [v_c^n; 0].

    Parameters
    ----------
    vn_r : float
        Water-relative velocity north [m/s].
    ve_r : float
        Water-relative velocity east [m/s].
    vn : float
        Current north [m/s].
    ve : float
        Current east [m/s].
    """
    return vn_r + vn, ve_r + ve
