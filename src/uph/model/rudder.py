"""The hydraulic rudder actuator, eqs (16), (41)-(43), and its yaw moment, eq (39)."""

from __future__ import annotations

import math

from uph.jit import kernel


@kernel
def rudder_rate(delta: float, command: float, t_d: float, rate_max: float,
                delta_max: float) -> float:
    """delta_dot = clip((clip(u_r, +-delta_max) - delta) / t_d, +-rate_max) [rad/s].

    Eq (43) plus the command limit and the slew limit of Sec. 4 (structure A of E-C3).
    Eq (16) is inverted in the paper: the slew time of 30 deg is 30/10 = 3 s, not 1/3 s.

    Parameters
    ----------
    delta : float
        Rudder (steering) angle [rad].
    command : float
        Rudder command [rad].
    t_d : float
        Rudder time constant [s].
    rate_max : float
        Rudder rate limit [rad/s].
    delta_max : float
        Rudder limit [rad].
    """
    target = min(max(command, -delta_max), delta_max)
    rate = (target - delta) / t_d
    return min(max(rate, -rate_max), rate_max)


@kernel
def rudder_yaw_moment(delta: float, thrust: float, x_delta: float) -> float:
    """N = x_delta P_u sin(delta) [N m]: thrust vectored at the transom, eq (39), E-F1.

    Parameters
    ----------
    delta : float
        Rudder (steering) angle [rad].
    thrust : float
        Thrust [N].
    x_delta : float
        Steering lever [m].
    """
    return x_delta * thrust * math.sin(delta)
