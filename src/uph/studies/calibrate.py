"""Fit the paper model's single free coupling gain to the single published number it is
allowed to match: PTSMC_2nd's maximum heading error in paper-porpoising, 7.02 deg (Table 5).

Nothing else is fitted: every other number the report shows is a prediction.
"""

from __future__ import annotations

import math

import numpy as np

from uph.errors import SimulationDiverged
from uph.params import Params, load
from uph.sim.simulate import simulate
from uph.units import DEG

TARGET_MAX_ERROR_DEG = 7.02
"""Table 5, PTSMC_2nd maximum absolute heading error [deg]."""


def max_error_deg(kappa_c: float, p: Params, dt: float = 1e-3) -> float:
    """PTSMC_2nd's max |heading error| [deg] in paper-porpoising with coupling ``kappa_c``.

    Parameters
    ----------
    kappa_c : float
        ``disturbance.heading_coupling`` [1].
    p : Params
        The parameter set it replaces the coupling of.
    dt : float
        RK4 step [s].

    Returns
    -------
    float
        [deg]; inf if the run diverged.
    """
    q = p.replace({"disturbance.heading_coupling": kappa_c})
    try:
        ds = simulate("paper-porpoising", controller="ptsmc-2nd", model=q, dt=dt)
    except SimulationDiverged:
        return math.inf
    return float(np.abs(ds.heading_error.values).max() / DEG)


def fit_heading_coupling(target_deg: float = TARGET_MAX_ERROR_DEG, lo: float = 1e-4,
                         hi: float = 2e-2, tol: float = 1e-3, dt: float = 1e-3,
                         p: Params | None = None) -> tuple[float, float]:
    """Bisect kappa_c in [lo, hi] until the max error is within ``tol`` deg of the target.

    Parameters
    ----------
    target_deg : float
        PTSMC_2nd's max |e| to match [deg] (Table 5).
    lo, hi : float
        Bracket of kappa_c [1]; the target must lie between their errors.
    tol : float
        Tolerance on the max error [deg].
    dt : float
        RK4 step [s].
    p : Params, optional
        The parameter set (default: ``paper``).

    Returns
    -------
    (kappa_c, max_error_deg)
    """
    p = p or load("paper")
    e_lo, e_hi = max_error_deg(lo, p, dt), max_error_deg(hi, p, dt)
    if not e_lo < target_deg < e_hi:
        raise ValueError(f"target {target_deg} deg not bracketed: {e_lo:.3f} .. {e_hi:.3f} deg")
    mid, e_mid = lo, e_lo
    for _ in range(60):
        mid = 0.5 * (lo + hi)
        e_mid = max_error_deg(mid, p, dt)
        if abs(e_mid - target_deg) < tol:
            break
        if e_mid < target_deg:
            lo = mid
        else:
            hi = mid
    return mid, e_mid
