"""Rigid-body inertia and Coriolis-centripetal terms, eqs (2)-(4).

The body origin O need not be the CG: the hull's inertias are about the CG and the
parallel-axis theorem gives those about O (E-A3 of the paper notes).
"""

from __future__ import annotations

import numpy as np

from uph.jit import kernel
from uph.params.sets import Hull


@kernel
def skew(a: np.ndarray) -> np.ndarray:
    """S(a), the cross-product matrix: S(a) b = a x b.

    Parameters
    ----------
    a : ndarray
        Vector (3,).
    """
    return np.array([[0.0, -a[2], a[1]], [a[2], 0.0, -a[0]], [-a[1], a[0], 0.0]])


def inertia_about_origin(hull: Hull) -> np.ndarray:
    """I_O = I_CG - m S(r_g)^2, the inertia tensor about the body origin [kg m^2].

    Parameters
    ----------
    hull : Hull
        The hull section of a parameter set.
    """
    I_cg = np.array(
        [
            [hull.I_x, -hull.I_xy, -hull.I_xz],
            [-hull.I_xy, hull.I_y, -hull.I_yz],
            [-hull.I_xz, -hull.I_yz, hull.I_z],
        ]
    )
    S = skew(np.array([hull.x_g, hull.y_g, hull.z_g]))
    return I_cg - hull.m * S @ S  # type: ignore[no-any-return]


@kernel
def rigid_body_mass(m: float, r_g: np.ndarray, I_O: np.ndarray) -> np.ndarray:
    """M_RB = [[m I, -m S(r_g)], [m S(r_g), I_O]], eq (3).

    Parameters
    ----------
    m : float
        Mass [kg].
    r_g : ndarray, shape (3,)
        CG from the body origin [m].
    I_O : ndarray, shape (3, 3)
        Inertia tensor about the origin [kg m^2].
    """
    M = np.zeros((6, 6))
    S = skew(r_g)
    for i in range(3):
        M[i, i] = m
        for j in range(3):
            M[i, 3 + j] = -m * S[i, j]
            M[3 + i, j] = m * S[i, j]
            M[3 + i, 3 + j] = I_O[i, j]
    return M


@kernel
def _momenta(m: float, r_g: np.ndarray, I_O: np.ndarray, nu: np.ndarray) -> tuple:
    """a = M11 nu1 + M12 nu2 (linear momentum), b = M21 nu1 + M22 nu2 (angular momentum).

    ``r_g`` (3,) and ``I_O`` (3, 3) may be arrays or tuples (``I_O[i][j]`` reads both).
    """
    u, v, w, p, q, r = nu[0], nu[1], nu[2], nu[3], nu[4], nu[5]
    xg, yg, zg = r_g[0], r_g[1], r_g[2]
    # a = m (nu1 + nu2 x r_g)
    a0 = m * (u + q * zg - r * yg)
    a1 = m * (v + r * xg - p * zg)
    a2 = m * (w + p * yg - q * xg)
    # b = m r_g x nu1 + I_O nu2
    b0 = m * (yg * w - zg * v) + I_O[0][0] * p + I_O[0][1] * q + I_O[0][2] * r
    b1 = m * (zg * u - xg * w) + I_O[1][0] * p + I_O[1][1] * q + I_O[1][2] * r
    b2 = m * (xg * v - yg * u) + I_O[2][0] * p + I_O[2][1] * q + I_O[2][2] * r
    return a0, a1, a2, b0, b1, b2


@kernel
def rigid_body_coriolis(m: float, r_g: np.ndarray, I_O: np.ndarray, nu: np.ndarray) -> np.ndarray:
    """C_RB(nu) in the skew-symmetric form, eq (4) corrected (E-A2).

    C = [[0, -S(a)], [-S(a), -S(b)]] with a, b the linear and angular momenta. The
    printed eq (4) has three wrong entries ((1,6), (5,6), (6,5)) and is not skew-symmetric.

    Parameters
    ----------
    m : float
        Mass [kg].
    r_g : ndarray
        CG position in body axes [m].
    I_O : ndarray
        Inertia about the origin [kg m^2].
    nu : ndarray
        Body velocities (6,).
    """
    a0, a1, a2, b0, b1, b2 = _momenta(m, r_g, I_O, nu)
    Sa = skew(np.array([a0, a1, a2]))
    Sb = skew(np.array([b0, b1, b2]))
    C = np.zeros((6, 6))
    for i in range(3):
        for j in range(3):
            C[i, 3 + j] = -Sa[i, j]
            C[3 + i, j] = -Sa[i, j]
            C[3 + i, 3 + j] = -Sb[i, j]
    return C


@kernel
def coriolis_force(m: float, r_g: np.ndarray, I_O: np.ndarray, nu: np.ndarray, out: np.ndarray
                   ) -> None:
    """Write C_RB(nu) nu = [nu2 x a, nu1 x a + nu2 x b] into ``out[:6]`` (no allocation).

    Parameters
    ----------
    m : float
        Mass [kg].
    r_g : ndarray
        CG position in body axes [m].
    I_O : ndarray
        Inertia about the origin [kg m^2].
    nu : ndarray
        Body velocities (6,).
    out : ndarray
        Output array, written in place.
    """
    a0, a1, a2, b0, b1, b2 = _momenta(m, r_g, I_O, nu)
    u, v, w, p, q, r = nu[0], nu[1], nu[2], nu[3], nu[4], nu[5]
    out[0] = q * a2 - r * a1
    out[1] = r * a0 - p * a2
    out[2] = p * a1 - q * a0
    out[3] = v * a2 - w * a1 + q * b2 - r * b1
    out[4] = w * a0 - u * a2 + r * b0 - p * b2
    out[5] = u * a1 - v * a0 + p * b1 - q * b0


def _hull_arrays(hull: Hull) -> tuple[float, np.ndarray, np.ndarray]:
    return hull.m, np.array([hull.x_g, hull.y_g, hull.z_g]), inertia_about_origin(hull)


def mass_matrix(hull: Hull) -> np.ndarray:
    """M_RB, the 6x6 rigid-body inertia matrix about the body origin, eq (3).

    Parameters
    ----------
    hull : uph.params.Hull

    Returns
    -------
    ndarray, shape (6, 6)
        Symmetric positive definite for any valid hull.
    """
    return rigid_body_mass(*_hull_arrays(hull))  # type: ignore[no-any-return]


def coriolis_matrix(hull: Hull, nu: np.ndarray) -> np.ndarray:
    """C_RB(nu), the 6x6 rigid-body Coriolis-centripetal matrix, eq (4) corrected.

    Parameters
    ----------
    hull : uph.params.Hull
    nu : array_like, shape (6,)
        [u, v, w, p, q, r] in m/s and rad/s.

    Returns
    -------
    ndarray, shape (6, 6)
        Skew-symmetric: C + C^T = 0, so nu^T C nu = 0 (it does no work).
    """
    m, r_g, I_O = _hull_arrays(hull)
    return rigid_body_coriolis(m, r_g, I_O, np.asarray(nu, dtype=float))  # type: ignore[no-any-return]
