"""Restoring, linear damping and added mass: the completions the paper omits (E-B7).

Without them pitch integrates D_q twice and passes 90 deg within 0.3 s, and a turn never
stops. Values are in the parameter sets with their reasons (notes 2.K).
"""

from __future__ import annotations

import numpy as np

from uph.jit import kernel
from uph.params.sets import AddedMass, Damping, Restoring


def added_mass_matrix(am: AddedMass) -> np.ndarray:
    """M_A = diag(A_11, ..., A_66), the added mass (Fossen form; the paper has none).

    Parameters
    ----------
    am : AddedMass
        The added-mass section.
    """
    return np.diag([am.A_11, am.A_22, am.A_33, am.A_44, am.A_55, am.A_66])


def damping_vector(d: Damping) -> np.ndarray:
    """Diagonal of the linear damping matrix D [N s/m, N m s/rad].

    Parameters
    ----------
    d : Damping
        The damping section.
    """
    return np.array([d.D_11, d.D_22, d.D_33, d.D_44, d.D_55, d.D_66])


def restoring_vector(k: Restoring) -> np.ndarray:
    """Diagonal of the restoring matrix G = diag(0, 0, K_33, K_44, K_55, 0).

    Parameters
    ----------
    k : Restoring
        The restoring section of a parameter set.
    """
    return np.array([0.0, 0.0, k.K_33, k.K_44, k.K_55, 0.0])


@kernel
def restoring_force(eta: np.ndarray, G: np.ndarray, out: np.ndarray) -> None:
    """Write g(eta) = G eta (heave, roll, pitch about the running equilibrium) into out[:6].

    Linear about eta = 0, where weight and planing lift are taken to balance.

    Parameters
    ----------
    eta : ndarray
        Position and attitude (6,).
    G : ndarray
        Restoring coefficients (6,).
    out : ndarray
        Output array, written in place.
    """
    for i in range(6):
        out[i] = G[i] * eta[i]


@kernel
def damping_force(nu: np.ndarray, D: np.ndarray, out: np.ndarray) -> None:
    """Write D nu (linear, diagonal) into out[:6].

    Parameters
    ----------
    nu : ndarray
        Body velocities (6,).
    D : ndarray
        Damping coefficients (6,).
    out : ndarray
        Output array, written in place.
    """
    for i in range(6):
        out[i] = D[i] * nu[i]
