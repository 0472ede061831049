"""The first-order yaw design model of the baselines (uph.model.nomoto)."""

from __future__ import annotations

import numpy as np
import pytest

import uph
from uph.model.manoeuvring import sway_yaw_derivatives
from uph.model.nomoto import DESIGN_SPEED, steady_gain, yaw_design_model


def test_paper_completions_are_the_plant_itself():
    p = uph.params.load("paper")
    m = yaw_design_model(p)
    assert m.N == p.damping.D_66 and m.x_delta == p.rudder.x_delta
    assert m.T == pytest.approx(m.I_z / m.N)


def test_physical_design_model_keeps_the_steady_gain_and_pole_time_constant():
    p = uph.params.load("physical")
    m = yaw_design_model(p)
    sy = sway_yaw_derivatives(p, DESIGN_SPEED)
    b = np.array([sy.Y_delta / sy.m_22, sy.N_delta / sy.m_66])
    # steady yaw rate per radian of the first-order model equals the sway-yaw pair's
    assert m.x_delta * sy.thrust / m.N == pytest.approx(abs(steady_gain(sy.A, b)), rel=1e-12)
    assert m.T == pytest.approx(sy.time_constants[0], rel=1e-12)
    # and the plant's own yaw is far more damped than the former 1 s completion
    # D_66 = 0.358 N m s (the paper set now takes -N_r of the same sway-yaw model, 11.93)
    assert m.N > 10 * 0.358


def test_steady_gain_matches_a_simulated_linear_response():
    A = np.array([[-2.8, -4.3], [4.9, -2.3]])
    b = np.array([-16.0, 43.0])
    x = np.zeros(2)
    h = 1e-3
    for _ in range(20_000):  # explicit Euler to steady state (poles at -2.55 +- 4.6i)
        x = x + h * (A @ x + b * 0.01)
    assert x[1] / 0.01 == pytest.approx(steady_gain(A, b), rel=1e-6)
