"""Euler-angle kinematics, eq (1).

Fossen's zyx convention: x forward, y starboard, z down; eta = [x, y, z, phi, theta, psi].
"""

from __future__ import annotations

import math

import numpy as np

from uph.jit import kernel


@kernel
def rotation_matrix(phi: float, theta: float, psi: float) -> np.ndarray:
    """J1(eta_2): body-to-NED rotation matrix, eq (1).

    Parameters
    ----------
    phi, theta, psi : float
        Roll, pitch and yaw [rad].

    Returns
    -------
    ndarray, shape (3, 3)
    """
    cf, sf = math.cos(phi), math.sin(phi)
    ct, st = math.cos(theta), math.sin(theta)
    cp, sp = math.cos(psi), math.sin(psi)
    return np.array(
        [
            [cp * ct, -sp * cf + cp * st * sf, sp * sf + cp * cf * st],
            [sp * ct, cp * cf + sf * st * sp, -cp * sf + st * sp * cf],
            [-st, ct * sf, ct * cf],
        ]
    )


@kernel
def euler_rate_matrix(phi: float, theta: float) -> np.ndarray:
    """J2(eta_2): body rates to Euler-angle rates, eq (1). Singular at theta = +-90 deg.

    Parameters
    ----------
    phi, theta : float
        Roll and pitch [rad].

    Returns
    -------
    ndarray, shape (3, 3)
    """
    cf, sf = math.cos(phi), math.sin(phi)
    ct, tt = math.cos(theta), math.tan(theta)
    return np.array([[1.0, sf * tt, cf * tt], [0.0, cf, -sf], [0.0, sf / ct, cf / ct]])


def kinematics(eta: np.ndarray) -> np.ndarray:
    """J(eta): the 6x6 block-diagonal kinematic transformation of eq (1).

    Parameters
    ----------
    eta : array_like, shape (6,)
        [x, y, z, phi, theta, psi] in m and rad.

    Returns
    -------
    ndarray, shape (6, 6)
        eta_dot = J(eta) nu.
    """
    eta = np.asarray(eta, dtype=float)
    J = np.zeros((6, 6))
    J[:3, :3] = rotation_matrix(eta[3], eta[4], eta[5])
    J[3:, 3:] = euler_rate_matrix(eta[3], eta[4])
    return J


@kernel
def eta_dot(eta: np.ndarray, nu: np.ndarray, out: np.ndarray) -> None:
    """Write eta_dot = J(eta) nu, eq (1), into ``out[:6]`` without allocating.

    Parameters
    ----------
    eta, nu : ndarray, shape (6,)
        Pose [m, rad] and body velocities [m/s, rad/s].
    out : ndarray, shape (>= 6,)
        Receives the pose derivative.
    """
    eta_dot_trig(math.cos(eta[3]), math.sin(eta[3]), math.cos(eta[4]), math.sin(eta[4]),
                 math.cos(eta[5]), math.sin(eta[5]), nu, out)


@kernel(inline="always")
def eta_dot_trig(cf: float, sf: float, ct: float, st: float, cp: float, sp: float,
                 nu: np.ndarray, out: np.ndarray) -> None:
    """:func:`eta_dot` with cos/sin of roll, pitch and yaw given (a caller that has them).

    Parameters
    ----------
    cf : float
        cos(phi).
    sf : float
        sin(phi).
    ct : float
        cos(theta).
    st : float
        sin(theta).
    cp : float
        cos(psi).
    sp : float
        sin(psi).
    nu : ndarray
        Body velocities (6,).
    out : ndarray
        Output array, written in place.
    """
    u, v, w, p, q, r = nu[0], nu[1], nu[2], nu[3], nu[4], nu[5]
    out[0] = cp * ct * u + (-sp * cf + cp * st * sf) * v + (sp * sf + cp * cf * st) * w
    out[1] = sp * ct * u + (cp * cf + sf * st * sp) * v + (-cp * sf + st * sp * cf) * w
    out[2] = -st * u + ct * sf * v + ct * cf * w
    out[3] = p + (sf * q + cf * r) * st / ct
    out[4] = cf * q - sf * r
    out[5] = (sf * q + cf * r) / ct


SINCOS_NEAR = 0.02
"""Largest angle step [rad] :func:`sincos_near` takes by its series (libm beyond)."""
_S3, _S5, _S7 = -1.0 / 6.0, 1.0 / 120.0, -1.0 / 5040.0
_C2, _C4, _C6, _C8 = -0.5, 1.0 / 24.0, -1.0 / 720.0, 1.0 / 40320.0


@kernel(inline="always")
def sincos_near(a: float, a0: float, s0: float, c0: float) -> tuple[float, float]:
    """(sin a, cos a) from s0 = sin a0 and c0 = cos a0 of a nearby angle (an RK4 stage from
    its step's start): sin(a0 + e) = s0 cos e + c0 sin e, cos(a0 + e) = c0 cos e - s0 sin e
    with the Taylor series of sin e through e^7 and of cos e through e^8, whose truncation is
    below 1e-20 for |e| <= :data:`SINCOS_NEAR`, so the result is as accurate as libm's
    (1-2 ulp); a larger step calls libm. A few multiply-adds instead of a sincos call: the
    planing hull's step takes 4 sincos instead of 16.

    Parameters
    ----------
    a : float
        Angle [rad].
    a0 : float
        Nearby angle [rad].
    s0, c0 : float
        sin(a0), cos(a0).
    """
    e = a - a0
    if abs(e) > SINCOS_NEAR:
        return math.sin(a), math.cos(a)
    e2 = e * e
    se = e * (1.0 + e2 * (_S3 + e2 * (_S5 + e2 * _S7)))
    ce = 1.0 + e2 * (_C2 + e2 * (_C4 + e2 * (_C6 + e2 * _C8)))
    return s0 * ce + c0 * se, c0 * ce - s0 * se


@kernel
def heading_rate(phi: float, theta: float, q: float, r: float) -> float:
    """psi_dot = (q sin phi + r cos phi) / cos theta, the third row of J2 (eq 1, E-A7).

    Parameters
    ----------
    phi : float
        Roll angle [rad].
    theta : float
        Pitch angle [rad].
    q : float
        Pitch rate [rad/s].
    r : float
        Yaw rate [rad/s].
    """
    return (q * math.sin(phi) + r * math.cos(phi)) / math.cos(theta)
