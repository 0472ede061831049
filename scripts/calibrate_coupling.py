"""Fit disturbance.heading_coupling of the paper model.

Run deliberately, then copy the value into src/uph/params/data/paper.toml;
tests/test_reproduce.py::test_fitted_gain_reproduces_its_one_number checks it still holds.
"""

from uph.studies.calibrate import TARGET_MAX_ERROR_DEG, fit_heading_coupling

if __name__ == "__main__":
    kappa, err = fit_heading_coupling()
    print(f"heading_coupling = {kappa:.6g}  ->  PTSMC_2nd max |e| = {err:.4f} deg "
          f"(target {TARGET_MAX_ERROR_DEG} deg)")
