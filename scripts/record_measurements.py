"""Regenerate examples/data/measurements.csv: 10 s of paper-sine sensor data at 50 Hz."""

from pathlib import Path

import numpy as np

import uph

ds = uph.simulate("paper-sine", controller="pptsmc-2nd", model="paper", duration=10.0,
                  log_rate_hz=50.0)
cols = ["t", "x", "y", "z", "phi", "theta", "psi", "u", "v", "w", "p", "q", "r", "delta"]
data = np.column_stack([ds.time.values, ds.eta.values, ds.nu.values, ds.delta.values])
out = Path(__file__).resolve().parents[1] / "examples" / "data" / "measurements.csv"
np.savetxt(out, data, delimiter=",", header=",".join(cols), comments="", fmt="%.9g")
print(f"wrote {out} ({len(data)} rows)")
