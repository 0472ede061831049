"""Reference signals: piecewise-constant steps plus a sine, with exact derivatives."""

from __future__ import annotations

import math
from typing import NamedTuple

import numpy as np

from uph.jit import kernel


class ReferenceConstants(NamedTuple):
    """Compiled description of u_d(t) and psi_d(t) (SI).

    u_d(t) = u_values[i] for u_times[i] <= t < u_times[i+1];
    psi_d(t) = psi_values[j] (same rule) + psi_amp sin(psi_omega t).
    """

    u_times: np.ndarray
    u_values: np.ndarray
    psi_times: np.ndarray
    psi_values: np.ndarray
    psi_amp: float
    psi_omega: float


@kernel
def _step_value(t: float, times: np.ndarray, values: np.ndarray) -> float:
    v = 0.0
    for i in range(times.shape[0]):
        if t >= times[i]:
            v = values[i]
    return v


@kernel
def reference_at(t: float, rc: ReferenceConstants, out: np.ndarray) -> None:
    """Write [u_d, u_d', psi_d, psi_d', psi_d'', psi_d'''] at time t into ``out`` (6,).

    Steps contribute no derivatives (the paper's commands are raw steps).

    Parameters
    ----------
    t : float
        Time [s].
    rc : ReferenceConstants
        The reference constants.
    out : ndarray
        Output array, written in place.
    """
    a, w = rc.psi_amp, rc.psi_omega
    s, c = math.sin(w * t), math.cos(w * t)
    out[0] = _step_value(t, rc.u_times, rc.u_values)
    out[1] = 0.0
    out[2] = _step_value(t, rc.psi_times, rc.psi_values) + a * s
    out[3] = a * w * c
    out[4] = -a * w * w * s
    out[5] = -a * w * w * w * c
