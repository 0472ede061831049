"""Rigid-body inertia M_RB (eq 3) and Coriolis-centripetal matrix C_RB (eq 4, corrected E-A2)."""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from scipy.spatial.transform import Rotation

import uph.params
from reference import newton_euler
from uph.model import coriolis_matrix, inertia_about_origin, mass_matrix
from uph.model.rigid_body import coriolis_force, rigid_body_mass

FAST = settings(max_examples=80, deadline=None)

BASE_HULL = uph.params.load("paper").hull


def skew(a: np.ndarray) -> np.ndarray:
    """S(a) with S(a) b = a x b, written independently of the package."""
    return np.array([[0.0, -a[2], a[1]], [a[2], 0.0, -a[0]], [-a[1], a[0], 0.0]])


def cg_inertia(h) -> np.ndarray:
    return np.array(
        [[h.I_x, -h.I_xy, -h.I_xz], [-h.I_xy, h.I_y, -h.I_yz], [-h.I_xz, -h.I_yz, h.I_z]]
    )


@st.composite
def hulls(draw):
    """Random valid hulls: offset CG and products of inertia, CG tensor PD + triangle."""
    m = draw(st.floats(1.0, 100.0))
    a = draw(st.floats(0.05, 5.0))
    b = draw(st.floats(0.05, 5.0))
    frac = draw(st.floats(0.05, 0.95))
    c = abs(a - b) + frac * (a + b - abs(a - b))  # strictly inside the triangle inequality
    angles = [draw(st.floats(-math.pi, math.pi)) for _ in range(3)]
    rot = Rotation.from_euler("xyz", angles).as_matrix()
    inertia = rot @ np.diag([a, b, c]) @ rot.T
    r_g = [draw(st.floats(-1.0, 1.0)) for _ in range(3)]
    return dataclasses.replace(
        BASE_HULL,
        m=m,
        I_x=float(inertia[0, 0]),
        I_y=float(inertia[1, 1]),
        I_z=float(inertia[2, 2]),
        I_xy=float(-inertia[0, 1]),
        I_xz=float(-inertia[0, 2]),
        I_yz=float(-inertia[1, 2]),
        x_g=r_g[0],
        y_g=r_g[1],
        z_g=r_g[2],
    )


velocity = st.lists(st.floats(-15.0, 15.0), min_size=3, max_size=3)
body_rate = st.lists(st.floats(-3.0, 3.0), min_size=3, max_size=3)




# --------------------------------------------------------------------------- M_RB


@pytest.mark.parametrize("name", uph.params.NAMED_SETS)
def test_shipped_mass_matrix_is_spd(name):
    M = mass_matrix(uph.params.load(name).hull)
    np.testing.assert_array_equal(M, M.T)
    assert np.linalg.eigvalsh(M).min() > 0.0
    np.linalg.cholesky(M)


def test_paper_mass_matrix_is_diagonal_with_origin_at_cg(paper_params):
    h = paper_params.hull
    np.testing.assert_allclose(
        mass_matrix(h), np.diag([h.m, h.m, h.m, h.I_x, h.I_y, h.I_z]), atol=0.0
    )
    assert math.isclose(np.linalg.eigvalsh(mass_matrix(h)).min(), 0.2)


@FAST
@given(hulls())
def test_random_hull_mass_matrix_is_spd(h):
    M = mass_matrix(h)
    np.testing.assert_allclose(M, M.T, atol=1e-12)
    assert np.linalg.eigvalsh(M).min() > 0.0
    np.linalg.cholesky(M)


@FAST
@given(hulls())
def test_mass_matrix_structure_and_schur_complement(h):
    """M11 = m I, M12 = -m S(r_g), M22 = I_O, and the Schur complement is the CG tensor."""
    M = mass_matrix(h)
    r_g = np.array([h.x_g, h.y_g, h.z_g])
    np.testing.assert_allclose(M[:3, :3], h.m * np.eye(3), atol=1e-12)
    np.testing.assert_allclose(M[:3, 3:], -h.m * skew(r_g), atol=1e-12)
    np.testing.assert_allclose(M[3:, :3], h.m * skew(r_g), atol=1e-12)
    np.testing.assert_allclose(M[3:, 3:], inertia_about_origin(h), atol=1e-12)
    schur = M[3:, 3:] - M[3:, :3] @ np.linalg.inv(M[:3, :3]) @ M[:3, 3:]
    np.testing.assert_allclose(schur, cg_inertia(h), atol=1e-9)


@FAST
@given(hulls())
def test_inertia_about_origin_is_parallel_axis_theorem(h):
    r_g = np.array([h.x_g, h.y_g, h.z_g])
    expected = cg_inertia(h) + h.m * (r_g @ r_g * np.eye(3) - np.outer(r_g, r_g))
    np.testing.assert_allclose(inertia_about_origin(h), expected, atol=1e-10)


@settings(max_examples=15, deadline=None)
@given(hulls())
def test_random_hulls_are_accepted_by_the_loader(h):
    """The generated hulls are valid by the package's own rules (so the properties apply)."""
    keys = ("m", "I_x", "I_y", "I_z", "I_xy", "I_xz", "I_yz", "x_g", "y_g", "z_g")
    p = uph.params.load("paper").replace({f"hull.{k}": getattr(h, k) for k in keys})
    assert p.hull == h


def test_offset_variant_matches_notes():
    """E-A3 (b): Table 3 inertias about the CG with r_g = (0.694, 0, 0.23) m."""
    h = dataclasses.replace(BASE_HULL, x_g=0.694, z_g=0.23)
    I_O = inertia_about_origin(h)
    assert I_O[0, 0] == pytest.approx(1.300, abs=5e-4)
    assert I_O[1, 1] == pytest.approx(11.570, abs=5e-4)
    assert I_O[2, 2] == pytest.approx(10.293, abs=5e-4)
    assert -I_O[0, 2] == pytest.approx(3.320, abs=5e-4)  # I_xz,O = m x_g z_g
    assert np.linalg.eigvalsh(mass_matrix(h)).min() == pytest.approx(0.166, abs=5e-4)


def test_literal_table3_reading_is_indefinite():
    """E-A3: Table 3 inertias taken about O with the offset CG give an indefinite M_RB."""
    M = rigid_body_mass(20.8, np.array([0.694, 0.0, 0.23]), np.diag([0.2, 0.452, 0.275]))
    eig = np.sort(np.linalg.eigvalsh(M))
    np.testing.assert_allclose(eig, [-7.815, -7.671, 0.208, 20.8, 28.882, 28.923], atol=2e-3)


# --------------------------------------------------------------------------- C_RB


@FAST
@given(hulls(), velocity, body_rate)
def test_coriolis_is_skew_symmetric(h, v, w):
    nu = np.array(v + w)
    C = coriolis_matrix(h, nu)
    scale = 1.0 + np.abs(C).max()
    np.testing.assert_allclose(C + C.T, np.zeros((6, 6)), atol=1e-12 * scale)
    assert abs(nu @ C @ nu) <= 1e-10 * scale * (1.0 + nu @ nu)


@FAST
@given(hulls(), velocity, body_rate)
def test_coriolis_times_nu_is_newton_euler(h, v, w):
    nu = np.array(v + w)
    expected = newton_euler(h, nu)
    got = coriolis_matrix(h, nu) @ nu
    np.testing.assert_allclose(got, expected, atol=1e-9 * (1.0 + np.abs(expected).max()))


@FAST
@given(hulls(), velocity, body_rate)
def test_compiled_coriolis_force_equals_matrix_product(h, v, w):
    nu = np.array(v + w)
    out = np.full(8, np.nan)
    r_g = np.array([h.x_g, h.y_g, h.z_g])
    coriolis_force(h.m, r_g, np.ascontiguousarray(inertia_about_origin(h)), nu, out)
    expected = coriolis_matrix(h, nu) @ nu
    np.testing.assert_allclose(out[:6], expected, atol=1e-9 * (1.0 + np.abs(expected).max()))
    assert np.isnan(out[6:]).all()


@FAST
@given(hulls(), body_rate)
def test_coriolis_vanishes_without_rotation(h, v):
    """Pure translation: no Coriolis-centripetal force or moment."""
    nu = np.array(v + [0.0, 0.0, 0.0])
    np.testing.assert_allclose(coriolis_matrix(h, nu) @ nu, np.zeros(6), atol=1e-12)


# ------------------------------------------------------- the printed eq (4) (erratum E-A2)


def fossen_1994_coriolis(h, nu: np.ndarray, c16_sign: float = -1.0) -> np.ndarray:
    """Eq (4) as printed but with the three E-A2 corrections; ``c16_sign=+1`` is the print.

    Inertias are about the body origin (Fossen 1994, eq 2.102).
    """
    m = h.m
    xg, yg, zg = h.x_g, h.y_g, h.z_g
    u, v, w, p, q, r = nu
    I_O = inertia_about_origin(h)
    Ix, Iy, Iz = I_O[0, 0], I_O[1, 1], I_O[2, 2]
    Ixy, Ixz, Iyz = -I_O[0, 1], -I_O[0, 2], -I_O[1, 2]
    C = np.zeros((6, 6))
    C[3, :3] = [-m * (yg * q + zg * r), m * (yg * p + w), m * (zg * p - v)]
    C[4, :3] = [m * (xg * q - w), -m * (zg * r + xg * p), m * (zg * q + u)]
    C[5, :3] = [m * (xg * r + v), m * (yg * r - u), -m * (xg * p + yg * q)]
    C[0, 3:] = [m * (yg * q + zg * r), -m * (xg * q - w), c16_sign * m * (xg * r + v)]
    C[1, 3:] = [-m * (yg * p + w), m * (zg * r + xg * p), -m * (yg * r - u)]
    C[2, 3:] = [-m * (zg * p - v), -m * (zg * q + u), m * (xg * p + yg * q)]
    C[3, 3:] = [0.0, -Iyz * q - Ixz * p + Iz * r, Iyz * r + Ixy * p - Iy * q]
    C[4, 3:] = [Iyz * q + Ixz * p - Iz * r, 0.0, -Ixz * r - Ixy * q + Ix * p]
    C[5, 3:] = [-Iyz * r - Ixy * p + Iy * q, Ixz * r + Ixy * q - Ix * p, 0.0]
    return C


@FAST
@given(hulls(), velocity, body_rate)
def test_corrected_fossen_form_agrees_in_product_not_entries(h, v, w):
    """C(nu) is not unique: the corrected eq (4) gives the same C nu as the package's form."""
    nu = np.array(v + w)
    C = fossen_1994_coriolis(h, nu)
    np.testing.assert_allclose(C + C.T, np.zeros((6, 6)), atol=1e-10)
    expected = newton_euler(h, nu)
    np.testing.assert_allclose(C @ nu, expected, atol=1e-9 * (1.0 + np.abs(expected).max()))


@FAST
@given(st.floats(0.1, 1.0), velocity, body_rate)
def test_printed_eq4_c16_breaks_skew_symmetry(x_g, v, w):
    """E-A2: the printed (1,6) entry +m(x_g r + v) equals C61 instead of -C61."""
    h = dataclasses.replace(BASE_HULL, x_g=x_g, y_g=0.0, z_g=0.0)
    nu = np.array(v + w)
    u, vv, r = nu[0], nu[1], nu[5]
    C = fossen_1994_coriolis(h, nu, c16_sign=+1.0)
    defect = 2.0 * h.m * (x_g * r + vv)
    assert C[0, 5] + C[5, 0] == pytest.approx(defect, abs=1e-9)
    # the spurious power and the residual against Newton-Euler (notes 3.1)
    assert nu @ C @ nu == pytest.approx(u * r * defect, abs=1e-8)
    residual = C @ nu - newton_euler(h, nu)
    np.testing.assert_allclose(residual, [r * defect, 0, 0, 0, 0, 0], atol=1e-8)


def test_printed_eq4_c16_nonzero_example():
    h = dataclasses.replace(BASE_HULL, x_g=0.694)
    nu = np.array([5.0, 0.3, 0.0, 0.0, 0.0, 0.2])
    C = fossen_1994_coriolis(h, nu, c16_sign=+1.0)
    assert C[0, 5] != pytest.approx(-C[5, 0])
    assert abs(nu @ C @ nu) > 1.0  # watts of spurious power
    assert abs(nu @ coriolis_matrix(h, nu) @ nu) < 1e-12
