"""Derive the paper set's sway and yaw damping (D_22, D_66) from the planing hull's sway-yaw
model (`uph.model.sway_yaw_derivatives`, docs/model.md, "Physical planing hull").

The paper gives neither. Its boat data (Table 3: m, b, beta, VCG; the thrust at the transom)
with Table 3's LCG read as 1.47 ft = 0.448 m (1.47 m has no planing equilibrium) are evaluated
at the reference speed REFERENCE_SPEED_KN = 15 kn (the paper-step speed, the middle of the
paper's 10-25 kn). The paper model's damping is diagonal, so D_22 = -Y_v and D_66 = -N_r; the
cross terms N_v = Y_r are not carried into it. Run deliberately, then copy the two values
into src/uph/params/data/paper.toml; tests/test_reproduce.py checks they still agree.
"""

from __future__ import annotations

from uph.model import sway_yaw_derivatives
from uph.params import Params, load
from uph.units import KNOT

REFERENCE_SPEED_KN = 15.0
"""Speed [kn] at which the paper set's constant sway and yaw damping are evaluated."""

LCG_READING_M = 0.448
"""Table 3's LCG 1.47 read as feet [m] (the physical set's reading)."""


def paper_damping(p: Params | None = None, speed_kn: float = REFERENCE_SPEED_KN
                  ) -> tuple[float, float]:
    """(D_22 [N s/m], D_66 [N m s]) of the sway-yaw model for the paper's boat.

    Parameters
    ----------
    p : Params, optional
        The parameter set (default: ``paper`` with ``planing.lcg`` = :data:`LCG_READING_M`).
    speed_kn : float
        Reference speed [kn].

    Returns
    -------
    tuple of float
        -Y_v and -N_r at that speed.
    """
    p = p or load("paper").replace({"planing.lcg": LCG_READING_M})
    s = sway_yaw_derivatives(p, speed_kn * KNOT)
    return -s.Y_v, -s.N_r


if __name__ == "__main__":
    d22, d66 = paper_damping()
    print(f"at {REFERENCE_SPEED_KN:g} kn, LCG {LCG_READING_M} m: D_22 = {d22:.4g} N s/m, "
          f"D_66 = {d66:.4g} N m s")
