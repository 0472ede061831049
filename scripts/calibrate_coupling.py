"""Fit disturbance.heading_coupling of the paper model.

Run deliberately, then copy the value into src/uph/params/data/paper.toml;
tests/test_reproduce.py::test_fitted_gain_reproduces_its_one_number checks it still holds.
The bracket [LO, HI] must contain the fit (with D_66 = 11.93 N m s from the sway-yaw model the
gain is about twice the old 0.0091).
"""

from uph.studies.calibrate import TARGET_MAX_ERROR_DEG, fit_heading_coupling

LO, HI = 1e-3, 5e-2
"""Bisection bracket for kappa_c [1]."""

if __name__ == "__main__":
    kappa, err = fit_heading_coupling(lo=LO, hi=HI)
    print(f"heading_coupling = {kappa:.6g}  ->  PTSMC_2nd max |e| = {err:.4f} deg "
          f"(target {TARGET_MAX_ERROR_DEG} deg)")
