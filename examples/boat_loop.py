"""Run an autopilot the way it would run on a boat: no simulator, a fixed 50 Hz loop.

The loop reads one sensor sample per tick (here from a recorded file; on a boat from the
AHRS, GNSS and rudder encoder), asks the controller for a command, and would send it to the
propeller and the rudder servo. The controller is a pure value: its whole memory is the
``state`` array passed in and returned.

    python examples/boat_loop.py [examples/data/measurements.csv]
"""

from __future__ import annotations

import math
import sys
from pathlib import Path

import numpy as np

import uph
from uph.control import Measurement, Reference, make
from uph.units import DEG, KNOT

RATE_HZ = 50.0


def reference(t: float) -> Reference:
    """The paper-sine command: 10 kn, heading 30 deg sin(0.157 t), with its derivatives."""
    a, w = 30.0 * DEG, 0.157
    return Reference(u_d=10.0 * KNOT, psi_d=a * math.sin(w * t),
                     psi_d_dot=a * w * math.cos(w * t), psi_d_ddot=-a * w * w * math.sin(w * t),
                     psi_d_dddot=-a * w**3 * math.cos(w * t))


def main(path: Path) -> list[tuple[float, float, float]]:
    """Drive P&PTSMC_2nd from recorded measurements; return (t, thrust, rudder) per tick."""
    p = uph.params.load("paper").replace({"controller.rate_hz": RATE_HZ})
    ctrl = make("pptsmc-2nd", p)
    state = ctrl.initial_state()
    rows = np.loadtxt(path, delimiter=",", skiprows=1)
    log = []
    for row in rows:
        meas = Measurement(t=row[0], eta=row[1:7], nu=row[7:13], delta=row[13])
        cmd, state, diag = ctrl.step(state, meas, reference(meas.t))
        log.append((meas.t, cmd.thrust, cmd.rudder))
    for t, thrust, rudder in log[:: int(RATE_HZ)]:
        print(f"t = {t:5.2f} s   thrust = {thrust:8.2f} N   rudder = {rudder / DEG:+7.3f} deg")
    return log


if __name__ == "__main__":
    default = Path(__file__).with_name("data") / "measurements.csv"
    main(Path(sys.argv[1]) if len(sys.argv) > 1 else default)
