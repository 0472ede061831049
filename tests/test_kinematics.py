"""Euler-angle kinematics, eq (1): J1 (rotation), J2 (Euler rates), J and eta_dot."""

from __future__ import annotations

import math

import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st

from uph.model import euler_rate_matrix, kinematics, rotation_matrix
from uph.model.kinematics import eta_dot, heading_rate

FAST = settings(max_examples=80, deadline=None)

angle = st.floats(-math.pi, math.pi, allow_nan=False)
# Pitch kept away from the J2 singularity at +-90 deg.
pitch = st.floats(-1.3, 1.3, allow_nan=False)
rate = st.floats(-2.0, 2.0, allow_nan=False)
speed = st.floats(-20.0, 20.0, allow_nan=False)
position = st.floats(-1e3, 1e3, allow_nan=False)


def skew(a: np.ndarray) -> np.ndarray:
    """S(a) with S(a) b = a x b, written independently of the package."""
    return np.array([[0.0, -a[2], a[1]], [a[2], 0.0, -a[0]], [-a[1], a[0], 0.0]])


@FAST
@given(angle, st.floats(-math.pi, math.pi, allow_nan=False), angle)
def test_rotation_matrix_is_proper_orthonormal(phi, theta, psi):
    R = rotation_matrix(phi, theta, psi)
    np.testing.assert_allclose(R @ R.T, np.eye(3), atol=1e-12)
    np.testing.assert_allclose(R.T @ R, np.eye(3), atol=1e-12)
    assert math.isclose(np.linalg.det(R), 1.0, abs_tol=1e-12)


@FAST
@given(angle, pitch, angle)
def test_rotation_matrix_is_zyx_product(phi, theta, psi):
    """J1 = Rz(psi) Ry(theta) Rx(phi) (Fossen's zyx convention)."""
    c, s = math.cos, math.sin
    Rx = np.array([[1, 0, 0], [0, c(phi), -s(phi)], [0, s(phi), c(phi)]])
    Ry = np.array([[c(theta), 0, s(theta)], [0, 1, 0], [-s(theta), 0, c(theta)]])
    Rz = np.array([[c(psi), -s(psi), 0], [s(psi), c(psi), 0], [0, 0, 1]])
    np.testing.assert_allclose(rotation_matrix(phi, theta, psi), Rz @ Ry @ Rx, atol=1e-12)


@FAST
@given(angle, pitch, angle, rate, rate, rate)
def test_euler_rate_matrix_matches_rotation_derivative(phi, theta, psi, p, q, r):
    """Along eta_2_dot = J2 w, the finite-difference dR/dt equals R S(w)."""
    w = np.array([p, q, r])
    eta2 = np.array([phi, theta, psi])
    eta2_dot = euler_rate_matrix(phi, theta) @ w
    h = 1e-6
    plus = eta2 + h * eta2_dot
    minus = eta2 - h * eta2_dot
    dR = (rotation_matrix(*plus) - rotation_matrix(*minus)) / (2 * h)
    expected = rotation_matrix(phi, theta, psi) @ skew(w)
    np.testing.assert_allclose(dR, expected, atol=1e-6)


def test_euler_rate_matrix_is_identity_at_level_attitude():
    np.testing.assert_allclose(euler_rate_matrix(0.0, 0.0), np.eye(3), atol=0.0)


@FAST
@given(angle, pitch, rate, rate)
def test_heading_rate_is_third_row_of_J2(phi, theta, q, r):
    expected = (euler_rate_matrix(phi, theta) @ np.array([0.0, q, r]))[2]
    assert math.isclose(heading_rate(phi, theta, q, r), expected, rel_tol=1e-12, abs_tol=1e-12)


@FAST
@given(position, position, position, angle, pitch, angle)
def test_kinematics_is_block_diagonal(x, y, z, phi, theta, psi):
    eta = np.array([x, y, z, phi, theta, psi])
    J = kinematics(eta)
    assert J.shape == (6, 6)
    np.testing.assert_array_equal(J[:3, 3:], np.zeros((3, 3)))
    np.testing.assert_array_equal(J[3:, :3], np.zeros((3, 3)))
    np.testing.assert_allclose(J[:3, :3], rotation_matrix(phi, theta, psi), atol=1e-15)
    np.testing.assert_allclose(J[3:, 3:], euler_rate_matrix(phi, theta), atol=1e-15)


@FAST
@given(position, position, position, angle, pitch, angle, speed, speed, speed, rate, rate, rate)
def test_compiled_eta_dot_equals_J_nu(x, y, z, phi, theta, psi, u, v, w, p, q, r):
    eta = np.array([x, y, z, phi, theta, psi])
    nu = np.array([u, v, w, p, q, r])
    out = np.full(6, np.nan)
    eta_dot(eta, nu, out)
    np.testing.assert_allclose(out, kinematics(eta) @ nu, rtol=1e-12, atol=1e-12)


def test_eta_dot_writes_only_first_six_entries():
    eta = np.array([1.0, 2.0, 3.0, 0.1, 0.2, 0.3])
    nu = np.array([1.0, 0.5, 0.2, 0.1, 0.05, 0.3])
    out = np.full(9, 7.0)
    eta_dot(eta, nu, out)
    np.testing.assert_array_equal(out[6:], 7.0)
    np.testing.assert_allclose(out[:6], kinematics(eta) @ nu, rtol=1e-12)


def test_forward_speed_at_heading_moves_north_east():
    """A body moving forward at psi = 90 deg (starboard turn convention) moves east (+y)."""
    eta = np.array([0.0, 0.0, 0.0, 0.0, 0.0, math.pi / 2])
    nu = np.array([3.0, 0.0, 0.0, 0.0, 0.0, 0.0])
    np.testing.assert_allclose((kinematics(eta) @ nu)[:3], [0.0, 3.0, 0.0], atol=1e-12)


@FAST
@given(st.floats(-7.0, 7.0), st.floats(-0.03, 0.03))
def test_sincos_near_is_libm_to_two_ulp(a0, e):
    """sin and cos of a0 + e from those of a0 (the RK4 stages' trigonometry): within 2 ulp
    of 1 of libm's, by the series up to SINCOS_NEAR and by libm beyond."""
    from uph.model.kinematics import SINCOS_NEAR, sincos_near

    a = a0 + e
    s, c = sincos_near(a, a0, math.sin(a0), math.cos(a0))
    assert abs(s - math.sin(a)) <= 4.5e-16
    assert abs(c - math.cos(a)) <= 4.5e-16
    assert sincos_near(a0, a0, math.sin(a0), math.cos(a0)) == (math.sin(a0), math.cos(a0))
    if abs(a - a0) > SINCOS_NEAR:
        assert (s, c) == (math.sin(a), math.cos(a))
