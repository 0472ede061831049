"""Rudder actuator, eqs (16), (41)-(43) with slew and command limits (E-C3), and eq (39)."""

from __future__ import annotations

import math

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from uph.model import rudder_rate, rudder_yaw_moment

FAST = settings(max_examples=100, deadline=None)

RATE_MAX = math.radians(10.0)
DELTA_MAX = math.radians(30.0)

rudder_angle = st.floats(-1.2, 1.2)
command = st.floats(-3.0, 3.0)
lag = st.floats(0.01, 5.0)
rate_limit = st.floats(0.01, 2.0)
angle_limit = st.floats(0.05, 1.5)


def clip(x: float, lo: float, hi: float) -> float:
    return min(max(x, lo), hi)


@FAST
@given(rudder_angle, command, lag, rate_limit, angle_limit)
def test_rate_never_exceeds_limit(delta, cmd, t_d, rate_max, delta_max):
    assert abs(rudder_rate(delta, cmd, t_d, rate_max, delta_max)) <= rate_max


@FAST
@given(rudder_angle, command, lag, rate_limit, angle_limit)
def test_command_is_clipped_to_delta_max(delta, cmd, t_d, rate_max, delta_max):
    clipped = clip(cmd, -delta_max, delta_max)
    assert rudder_rate(delta, cmd, t_d, rate_max, delta_max) == rudder_rate(
        delta, clipped, t_d, rate_max, delta_max
    )


@FAST
@given(command, lag, rate_limit, angle_limit)
def test_zero_rate_at_target(cmd, t_d, rate_max, delta_max):
    target = clip(cmd, -delta_max, delta_max)
    assert rudder_rate(target, cmd, t_d, rate_max, delta_max) == 0.0


@FAST
@given(rudder_angle, command, lag, rate_limit, angle_limit)
def test_rate_points_toward_target(delta, cmd, t_d, rate_max, delta_max):
    target = clip(cmd, -delta_max, delta_max)
    rate = rudder_rate(delta, cmd, t_d, rate_max, delta_max)
    if target > delta:
        assert rate > 0.0
    elif target < delta:
        assert rate < 0.0
    else:
        assert rate == 0.0


@FAST
@given(rudder_angle, command, lag, rate_limit, angle_limit)
def test_rate_is_first_order_lag_when_unsaturated(delta, cmd, t_d, rate_max, delta_max):
    """Eq (43): t_d delta_dot + delta = u_r, wherever the slew limit is inactive."""
    target = clip(cmd, -delta_max, delta_max)
    linear = (target - delta) / t_d
    rate = rudder_rate(delta, cmd, t_d, rate_max, delta_max)
    if abs(linear) <= rate_max:
        assert rate == pytest.approx(linear, rel=1e-12, abs=1e-15)
    else:
        assert rate == math.copysign(rate_max, linear)


def step_response_times(t_d: float, fractions: tuple[float, ...], dt: float = 1e-3) -> list:
    """Times at which a 0 -> 30 deg step first reaches each fraction (explicit Euler)."""
    delta, t = 0.0, 0.0
    times = []
    pending = list(fractions)
    while pending and t < 20.0:
        delta += dt * rudder_rate(delta, DELTA_MAX, t_d, RATE_MAX, DELTA_MAX)
        t += dt
        while pending and delta >= pending[0] * DELTA_MAX:
            times.append(t)
            pending.pop(0)
    return times


def test_step_response_matches_e_c3(paper_params):
    """t_d = 0.9 s: slew until 9 deg remain (2.1 s), then exponential; 98 % at ~4.5 s."""
    r = paper_params.rudder
    assert r.t_d == 0.9
    t95, t98 = step_response_times(r.t_d, (0.95, 0.98))
    slew_end = (DELTA_MAX - RATE_MAX * r.t_d) / RATE_MAX
    assert slew_end == pytest.approx(2.1)
    assert t95 == pytest.approx(slew_end + r.t_d * math.log(6.0), abs=0.01)  # 3.71 s
    assert t98 == pytest.approx(slew_end + r.t_d * math.log(15.0), abs=0.01)  # 4.54 s
    assert t98 == pytest.approx(4.5, abs=0.05)


def test_pure_slew_time_is_three_seconds():
    """Eq (16) corrected (E-C1): 30 deg at 10 deg/s takes 3 s; a tiny lag approaches it."""
    (t99,) = step_response_times(1e-3, (0.999,))
    assert t99 == pytest.approx(3.0, abs=0.01)


@FAST
@given(st.floats(-DELTA_MAX, DELTA_MAX), st.floats(0.0, 1500.0), st.floats(0.1, 2.0))
def test_yaw_moment_eq39(delta, thrust, x_delta):
    n = rudder_yaw_moment(delta, thrust, x_delta)
    assert n == pytest.approx(x_delta * thrust * math.sin(delta), rel=1e-12, abs=1e-12)
    assert n * delta >= 0.0  # positive rudder with forward thrust turns to starboard
