"""Sway-yaw derivatives of the physical planing hull (uph.model.manoeuvring)."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

import uph
from uph.model import planing_hull as ph
from uph.model.manoeuvring import sway_yaw_derivatives, sway_yaw_force
from uph.units import DEG, KNOT

SPEEDS_KN = (10.0, 15.0, 20.0, 25.0)


@pytest.fixture(scope="module")
def physical() -> uph.params.Params:
    return uph.params.load("physical")


@pytest.mark.parametrize("kn", SPEEDS_KN)
def test_straight_line_stable(physical, kn: float) -> None:  # type: ignore[no-untyped-def]
    s = sway_yaw_derivatives(physical, kn * KNOT)
    assert s.Y_v < 0 and s.N_r < 0
    assert s.stability_index > 0
    assert np.all(np.linalg.eigvals(s.A).real < 0)


@pytest.mark.parametrize("kn", SPEEDS_KN)
def test_yaw_time_constant_and_turning_radius(physical, kn: float) -> None:  # type: ignore[no-untyped-def]
    s = sway_yaw_derivatives(physical, kn * KNOT)
    slow, fast = s.time_constants
    assert 0.05 <= fast <= slow <= 1.5
    radius = s.turning_radius(physical.rudder.delta_max)
    assert 2.0 <= radius <= 60.0


def test_derivatives_scale_with_speed(physical) -> None:  # type: ignore[no-untyped-def]
    """Fin terms grow like U; the yaw damping at 25 kn is 2-3x that at 10 kn (brief Sec. 3)."""
    lo, hi = (sway_yaw_derivatives(physical, kn * KNOT) for kn in (10.0, 25.0))
    assert 2.0 < hi.N_r / lo.N_r < 3.0
    assert 1.5 < hi.Y_v / lo.Y_v < 2.5
    assert hi.Y_delta < lo.Y_delta < 0 < lo.N_delta < hi.N_delta


@settings(max_examples=200, deadline=None)
@given(U=st.floats(0.0, 15.0), v=st.floats(-3, 3), r=st.floats(-3, 3),
       normal=st.floats(0.0, 400.0), tau=st.floats(0.002, 0.3), x_p=st.floats(-1.0, 0.2),
       x_f=st.floats(-1.0, 0.0))
def test_hull_and_fin_only_dissipate(U, v, r, normal, tau, x_p, x_f) -> None:  # type: ignore[no-untyped-def]
    """With the fin amidships the side force and yaw moment never feed power: v Y + r N <= 0."""
    Y, N = sway_yaw_force(U, v, r, 0.0, normal, tau, x_p, x_f, 10 * DEG, 1026.0, 0.006, 2.5,
                          1.0, 2.0)
    assert v * Y + r * N <= 1e-9 * (1.0 + abs(v * Y) + abs(r * N))


def test_open_loop_energy_never_rises(physical) -> None:  # type: ignore[no-untyped-def]
    """Surge-sway-yaw with the thrust off, started in a turn at 15 kn: the kinetic energy
    0.5 nu^T M nu falls monotonically (rigid-body Coriolis does no work, the hull's drag and
    the side forces dissipate)."""
    p = physical
    h = ph.hull_data_from(p)
    eq = uph.model.equilibrium(p, 15 * KNOT)
    m, m11 = p.hull.m, p.hull.m + p.added_mass.A_11
    m22, m66 = p.hull.m + p.added_mass.A_22, p.hull.I_z + p.added_mass.A_66
    x_f = p.thrust.l_T - h.lcg

    def f(nu: np.ndarray) -> np.ndarray:
        u, v, r = nu
        drag, _, _, normal, l_p = ph.hull_forces_full(eq.cg_height, eq.trim, u, h)
        Y, N = sway_yaw_force(u, v, r, 0.0, normal, eq.trim, l_p - h.lcg, x_f, h.beta, h.rho,
                              p.fin.A_f, p.fin.C_La, p.fin.steers, p.resistance.u_blend)
        return np.array([(m * v * r - math.copysign(drag, u)) / m11, (Y - m * u * r) / m22,
                         N / m66])

    nu = np.array([15 * KNOT, 0.5, 0.8])
    dt = 1e-3
    energy = []
    for _ in range(5000):
        energy.append(0.5 * (m11 * nu[0] ** 2 + m22 * nu[1] ** 2 + m66 * nu[2] ** 2))
        k1 = f(nu)
        k2 = f(nu + 0.5 * dt * k1)
        k3 = f(nu + 0.5 * dt * k2)
        k4 = f(nu + dt * k3)
        nu = nu + dt / 6 * (k1 + 2 * k2 + 2 * k3 + k4)
    e = np.array(energy)
    assert np.all(np.diff(e) <= 1e-9 * e[0])
    assert e[-1] < 0.5 * e[0]
