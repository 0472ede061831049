"""Unit conversions used at the edges (CLI, config, plots).

The only place conversion constants live. Everything inside :mod:`uph` is SI
(m, s, rad, N, kg).
"""

from __future__ import annotations

import math

KNOT = 1852.0 / 3600.0
"""One knot in m/s (exact: 1852 m per hour)."""

DEG = math.pi / 180.0
"""One degree in radians."""

PER_RAD_DEG = 1.0 / DEG
"""Degrees in one radian (for formulas written in degrees, e.g. Savitsky's tau^1.1: a
multiplication where x / DEG is a division)."""

G = 9.81
"""Gravitational acceleration [m/s^2], as used by the paper's notes (Delta = m g)."""


def kn_to_ms(x):  # type: ignore[no-untyped-def]
    """Convert knots to m/s (scalars or arrays).

    Parameters
    ----------
    x : float or ndarray
        Value(s) to convert.
    """
    return x * KNOT


def ms_to_kn(x):  # type: ignore[no-untyped-def]
    """Convert m/s to knots (scalars or arrays).

    Parameters
    ----------
    x : float or ndarray
        Value(s) to convert.
    """
    return x / KNOT


def deg_to_rad(x):  # type: ignore[no-untyped-def]
    """Convert degrees to radians (scalars or arrays).

    Parameters
    ----------
    x : float or ndarray
        Value(s) to convert.
    """
    return x * DEG


def rad_to_deg(x):  # type: ignore[no-untyped-def]
    """Convert radians to degrees (scalars or arrays).

    Parameters
    ----------
    x : float or ndarray
        Value(s) to convert.
    """
    return x / DEG


# Units a parameter file may use, with the factor that takes them to SI.
TO_SI: dict[str, float] = {
    "": 1.0,
    "1": 1.0,
    "-": 1.0,
    "kg": 1.0,
    "kg m^2": 1.0,
    "m": 1.0,
    "m^2": 1.0,
    "kg/m^3": 1.0,
    "m^2/s": 1.0,
    "s": 1.0,
    "1/s": 1.0,
    "N": 1.0,
    "N m": 1.0,
    "N/m": 1.0,
    "N m/rad": 1.0,
    "N s/m": 1.0,
    "N m s/rad": 1.0,
    "N s": 1.0,
    "Hz": 1.0,
    "rad": 1.0,
    "rad/s": 1.0,
    "rad/s^2": 1.0,
    "rad/s^3": 1.0,
    "SI": 1.0,
    "m/s": 1.0,
    "m/s^2": 1.0,
    "deg": DEG,
    "deg/s": DEG,
    "kn": KNOT,
}
"""Factor from each accepted unit to SI. A unit not listed here is rejected."""
