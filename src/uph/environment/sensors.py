"""Sensor noise: counter-based, seeded white noise and a constant heading bias (issue 12).

What the controller measures at control tick k (t_k = k / rate_hz)::

    psi_m = psi + b_psi + sigma_psi n(seed, 1, k)
    r_m   = r   + sigma_r n(seed, 2, k)
    u_m   = u   + sigma_u n(seed, 3, k)

n(seed, source, k) is a standard normal number computed from its three integer arguments
alone (a counter-based generator, in the spirit of Philox and splitmix: no state, no stream):
a 32-bit integer hash (C. Wellons' "lowbias32" finaliser, bijective on 32 bits) chained over
the seed, the source id and the two 32-bit halves of the counter 2k (and 2k + 1) gives two
uniforms, Box-Muller turns them into a normal number. So a source's realisation does not
depend on whether another source (or the waves, the wind) is switched on, on the run's length
or on the order of evaluation; a source with zero sigma draws nothing and returns the true
value unchanged.

sigma is the RMS per sample; a datasheet noise density d [unit/sqrt(Hz)] at sample rate f_s
gives sigma = d sqrt(f_s) (brief Sec. 4). The speed is the one the controller reads (surge u).
"""

from __future__ import annotations

import math
from typing import NamedTuple

import numpy as np

from uph.jit import kernel
from uph.params.sets import Params

SOURCE_HEADING = 1
SOURCE_YAW_RATE = 2
SOURCE_SPEED = 3
"""Source ids of the three measured signals (new sources take new ids)."""

_M32 = np.uint64(0xFFFFFFFF)
_C1 = np.uint64(0x7FEB352D)
_C2 = np.uint64(0x846CA68B)
_S16 = np.uint64(16)
_S15 = np.uint64(15)
_S32 = np.uint64(32)
_KEY = np.uint64(0x9E3779B9)
_ONE = np.uint64(1)
_TWO = np.uint64(2)
_INV32 = 1.0 / 4294967296.0


@kernel
def hash32(x: np.uint64) -> np.uint64:
    """Wellons' lowbias32 integer hash of the low 32 bits of x (bijective on 32 bits).

    Products stay below 2^64, so the arithmetic is exact in uint64 both compiled and in Python.

    Parameters
    ----------
    x : np.uint64
        The integer to hash (its low 32 bits are used).
    """
    x = x & _M32
    x = x ^ (x >> _S16)
    x = (x * _C1) & _M32
    x = x ^ (x >> _S15)
    x = (x * _C2) & _M32
    x = x ^ (x >> _S16)
    return x


@kernel
def counter_bits(seed: int, source: int, counter: int) -> np.uint64:
    """32 random bits from (seed, source, counter), each a non-negative integer < 2^63.

    Parameters
    ----------
    seed : int
        Integer seed.
    source : int
        Source id.
    counter : int
        Counter.
    """
    s = np.uint64(seed)
    c = np.uint64(counter)
    h = hash32(s ^ _KEY)
    h = hash32(h ^ (s >> _S32))
    h = hash32(h ^ np.uint64(source))
    h = hash32(h ^ (c & _M32))
    return hash32(h ^ (c >> _S32))


@kernel
def standard_normal(seed: int, source: int, tick: int) -> float:
    """A standard normal number from (seed, source, tick): Box-Muller on the uniforms of the
    counters 2 tick and 2 tick + 1 (u1 in (0, 1], so the logarithm is finite).

    Parameters
    ----------
    seed : int
        Integer seed.
    source : int
        Source id.
    tick : int
        Control tick (counter).
    """
    c = np.uint64(tick) * _TWO
    u1 = (float(counter_bits(seed, source, c)) + 1.0) * _INV32
    u2 = float(counter_bits(seed, source, c + _ONE)) * _INV32
    return math.sqrt(-2.0 * math.log(u1)) * math.cos(2.0 * math.pi * u2)


class SensorConstants(NamedTuple):
    """Flat constants of :func:`measure` (SI)."""

    seed: int
    heading_noise: float
    yaw_rate_noise: float
    speed_noise: float
    heading_bias: float


def sensor_constants(p: Params) -> SensorConstants:
    """The sensor kernel's constants from ``p.sensors``.

    Parameters
    ----------
    p : Params
        The parameter set.
    """
    s = p.sensors
    return SensorConstants(int(s.seed), s.heading_noise, s.yaw_rate_noise, s.speed_noise,
                           s.heading_bias)


@kernel
def measure(c: SensorConstants, tick: int, psi: float, r: float,
            u: float) -> tuple[float, float, float]:
    """(psi_m, r_m, u_m): heading [rad], yaw rate [rad/s] and speed [m/s] as measured at
    control tick ``tick`` (see the module text). With every sigma and the bias zero it returns
    (psi, r, u) exactly.

    Parameters
    ----------
    c : SensorConstants
        The kernel's constants.
    tick : int
        Control tick (counter).
    psi : float
        Heading [rad].
    r : float
        Yaw rate [rad/s].
    u : float
        Surge speed [m/s].
    """
    psi_m = psi
    if c.heading_bias != 0.0:
        psi_m = psi_m + c.heading_bias
    if c.heading_noise != 0.0:
        psi_m = psi_m + c.heading_noise * standard_normal(c.seed, SOURCE_HEADING, tick)
    r_m = r
    if c.yaw_rate_noise != 0.0:
        r_m = r_m + c.yaw_rate_noise * standard_normal(c.seed, SOURCE_YAW_RATE, tick)
    u_m = u
    if c.speed_noise != 0.0:
        u_m = u_m + c.speed_noise * standard_normal(c.seed, SOURCE_SPEED, tick)
    return psi_m, r_m, u_m


@kernel
def normal_series(seed: int, source: int, first: int, out: np.ndarray) -> None:
    """out[j] = n(seed, source, first + j): a source's noise over consecutive ticks.

    Parameters
    ----------
    seed : int
        Integer seed.
    source : int
        Source id.
    first : int
        First tick.
    out : ndarray
        Output array, written in place.
    """
    for j in range(out.shape[0]):
        out[j] = standard_normal(seed, source, first + j)


def noise(p: Params, source: int, ticks: int, first: int = 0) -> np.ndarray:
    """The standard normal sequence of ``source`` for ticks first ... first + ticks - 1 under
    ``sensors.seed`` (multiply by the sigma to get the noise).

    Parameters
    ----------
    p : Params
        The parameter set.
    source : int
        Source id.
    ticks : int
        Number of ticks.
    first : int
        First tick.
    """
    out = np.empty(ticks)
    normal_series(int(p.sensors.seed), source, first, out)
    return out
