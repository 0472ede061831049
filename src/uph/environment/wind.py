"""Wind: relative-wind loads on a small open boat (Blendermann 1994) and Harris-shaped gusts.

Relative wind (Fossen 2021, ch. 10.1; beta_w the direction the wind blows TO, clockwise from
north, so the wind velocity is V_w (cos beta_w, sin beta_w) in NED)::

    u_rw = u - V_w cos(beta_w - psi),   v_rw = v - V_w sin(beta_w - psi)
    V_rw = sqrt(u_rw^2 + v_rw^2),       gamma_rw = -atan2(v_rw, u_rw)

gamma_rw = 0 is wind from dead ahead, gamma_rw = -90 deg wind from starboard. Loads (body axes,
about the waterline below the CG)::

    X = q C_X A_F,  Y = q C_Y A_L,  K = q C_K A_L H_M,  N = q C_N A_L L_oa,  q = rho_a V_rw^2 / 2

with Blendermann's (1994) coefficients as MSS ``blendermann94.m`` writes them::

    C_X = -CD_lAF cos(gamma) / den,  C_Y = CD_t sin(gamma) / den,
    den = 1 - delta/2 (1 - CD_l / CD_t) sin^2(2 gamma),  CD_l = CD_lAF A_F / A_L,
    C_K = kappa (s_H / H_M) C_Y,  C_N = (s_L / L_oa - 0.18 (|gamma| - pi/2)) C_Y,  H_M = A_L/L_oa

CD_lAF is the bow value for |gamma| <= 90 deg, the stern value beyond. The table row is the
"speed boat" (No. 14: CD_t 0.90, CD_lAF 0.55 / 0.60, delta 0.60, kappa 1.1). Two readings:
MSS's docstring swaps s_H and s_L; here s_H is the height of the lateral area's centroid
above the waterline (it multiplies the roll moment) and s_L its distance forward of
midships (yaw). And MSS applies C_N's bracket to negative gamma as written, which breaks the
port-starboard mirror symmetry N(-gamma) = -N(gamma); uph uses |gamma| in the bracket.
Blendermann's data are for ships; for a 2 m open planing boat they are an extrapolation.

Still-air drag is always OFF: eq (64)'s resistance (the calm model) already is the boat's
total resistance, so :func:`wind_load` returns the load of the relative wind MINUS the load
of still air at the same boat velocity. With V_w = 0 it is exactly zero, whatever the boat
does, and every calm run stays as it was.

Gusts: the wind speed along beta_w is V_w (1 + g(t)/V_w), g(t) a sum of 50 components with
log-spaced bins over 1/600 ... 1 Hz (a random frequency in each bin, amplitude from the bin's
integral, phases from ``SeedSequence(environment.seed, spawn_key=(1,))``) with the shape of
the Harris (1971) spectrum, S(f) ~ (2 + x^2)^(-5/6), x = L f / V_w, L = 1800 m (Fossen 2021,
ch. 10.1), scaled so that the RMS of g is ``gust`` x V_w over the band. It is a component
table with k = 0 and runs through the phasor kernels of :mod:`uph.environment.waves`.
"""

from __future__ import annotations

import math
from typing import NamedTuple

import numpy as np

from uph.environment.waves import bin_integrals, make_table, wave_series
from uph.jit import kernel
from uph.params.sets import Params

RHO_AIR = 1.224
"""Air density [kg/m^3] (MSS ``blendermann94.m``, 20 degC)."""

SPEED_BOAT = (0.90, 0.55, 0.60, 0.60, 1.1)
"""Blendermann (1994) row 14, "speed boat": CD_t, CD_lAF bow, CD_lAF stern, delta, kappa
(MSS ``blendermann94.m``, BDATA row 14)."""


class WindGeometry(NamedTuple):
    """Above-water geometry of the boat the wind acts on [m, m^2].

    Defaults: the 2 m open planing boat of the research brief (A_F 0.12 m^2, A_L 0.45 m^2),
    lateral-area centroid at midships (s_L = 0) and at half the mean height H_M = A_L/L_oa
    above the waterline (s_H = 0.1125 m). Estimates, not measurements.
    """

    A_F: float = 0.12
    A_L: float = 0.45
    L_oa: float = 2.0
    s_L: float = 0.0
    s_H: float = 0.1125


SMALL_OPEN_BOAT = WindGeometry()

GUST_STREAM = 1
"""``spawn_key`` of the gust draws in ``SeedSequence(environment.seed)``."""
GUST_COMPONENTS = 50
GUST_BAND_HZ = (1.0 / 600.0, 1.0)
HARRIS_L = 1800.0
"""Length scale [m] of the Harris spectrum."""


class WindConstants(NamedTuple):
    """Flat constants of the wind load kernel (SI): what :func:`wind_load` takes."""

    V_w: float
    beta_w: float
    rho_a: float
    A_F: float
    A_L: float
    L_oa: float
    s_L: float
    s_H: float
    CD_t: float
    CD_lAF_bow: float
    CD_lAF_stern: float
    delta: float
    kappa: float


def wind_constants(p: Params, geometry: WindGeometry = SMALL_OPEN_BOAT) -> WindConstants:
    """The wind kernel's constants from ``p.environment`` and the boat's ``geometry``.

    Parameters
    ----------
    p : Params
        The parameter set.
    geometry : WindGeometry
        The boat's above-water geometry.
    """
    env = p.environment
    return WindConstants(env.wind_speed, env.wind_dir, RHO_AIR, *geometry, *SPEED_BOAT)


@kernel
def blendermann(gamma: float, A_F: float, A_L: float, L_oa: float, s_L: float, s_H: float,
                CD_t: float, CD_lAF_bow: float, CD_lAF_stern: float, delta: float,
                kappa: float) -> tuple[float, float, float, float]:
    """Blendermann (1994) wind coefficients (C_X, C_Y, C_K, C_N) at the relative-wind angle
    gamma [rad] in (-pi, pi] (0 = from ahead, -pi/2 = from starboard); see the module text.

    Parameters
    ----------
    gamma : float
        Relative-wind angle [rad].
    A_F : float
        Frontal area [m^2].
    A_L : float
        Lateral area [m^2].
    L_oa : float
        Length overall [m].
    s_L : float
        Lateral centroid forward of midships [m].
    s_H : float
        Lateral centroid above the waterline [m].
    CD_t : float
        Blendermann's transverse drag coefficient.
    CD_lAF_bow : float
        Longitudinal drag coefficient, wind from ahead.
    CD_lAF_stern : float
        Longitudinal drag coefficient, wind from astern.
    delta : float
        Rudder (steering) angle [rad].
    kappa : float
        Blendermann's roll factor.
    """
    g = abs(gamma)
    cdl_af = CD_lAF_bow if g <= 0.5 * math.pi else CD_lAF_stern
    cdl = cdl_af * A_F / A_L
    s2 = math.sin(2.0 * gamma)
    den = 1.0 - 0.5 * delta * (1.0 - cdl / CD_t) * s2 * s2
    cx = -cdl_af * math.cos(gamma) / den
    cy = CD_t * math.sin(gamma) / den
    h_m = A_L / L_oa
    ck = kappa * (s_H / h_m) * cy
    cn = (s_L / L_oa - 0.18 * (g - 0.5 * math.pi)) * cy
    return cx, cy, ck, cn


@kernel
def relative_wind(u: float, v: float, psi: float, V_w: float,
                  beta_w: float) -> tuple[float, float, float, float]:
    """(u_rw, v_rw, V_rw, gamma_rw): the boat's velocity relative to the air in body axes
    [m/s], its speed and the relative-wind angle [rad] (Fossen 2021, ch. 10.1).

    Parameters
    ----------
    u : float
        Surge speed [m/s].
    v : float
        Sway velocity [m/s].
    psi : float
        Heading [rad].
    V_w : float
        Wind speed [m/s].
    beta_w : float
        Wind direction (going to) [rad].
    """
    u_rw = u - V_w * math.cos(beta_w - psi)
    v_rw = v - V_w * math.sin(beta_w - psi)
    return u_rw, v_rw, math.hypot(u_rw, v_rw), -math.atan2(v_rw, u_rw)


@kernel
def air_load(c: WindConstants, u_rw: float, v_rw: float) -> tuple[float, float, float, float]:
    """(X, Y, K, N) [N, N, N m, N m] of air moving past at the relative velocity (u_rw, v_rw).

    Parameters
    ----------
    c : WindConstants
        The kernel's constants.
    u_rw : float
        Relative wind, surge [m/s].
    v_rw : float
        Relative wind, sway [m/s].
    """
    V2 = u_rw * u_rw + v_rw * v_rw
    if V2 == 0.0:
        return 0.0, 0.0, 0.0, 0.0
    gamma = -math.atan2(v_rw, u_rw)
    cx, cy, ck, cn = blendermann(gamma, c.A_F, c.A_L, c.L_oa, c.s_L, c.s_H, c.CD_t,
                                 c.CD_lAF_bow, c.CD_lAF_stern, c.delta, c.kappa)
    q = 0.5 * c.rho_a * V2
    return (q * cx * c.A_F, q * cy * c.A_L, q * ck * c.A_L * (c.A_L / c.L_oa),
            q * cn * c.A_L * c.L_oa)


@kernel
def wind_load(c: WindConstants, u: float, v: float, psi: float,
              V: float) -> tuple[float, float, float, float]:
    """Wind load (X, Y, K, N) on the boat [N, N, N m, N m], body axes, still-air drag OFF.

    Parameters
    ----------
    c : WindConstants
    u, v : float
        Surge and sway velocity over ground [m/s] (the air is still relative to the earth).
    psi : float
        Heading [rad].
    V : float
        Wind speed now [m/s]: ``c.V_w`` for steady wind, ``c.V_w + g(t)`` with gusts.

    Returns the load of the relative wind minus that of still air at the same (u, v): zero
    when V = 0.
    """
    if V == 0.0:
        return 0.0, 0.0, 0.0, 0.0
    u_rw, v_rw, _, _ = relative_wind(u, v, psi, V, c.beta_w)
    x1, y1, k1, n1 = air_load(c, u_rw, v_rw)
    x0, y0, k0, n0 = air_load(c, u, v)
    return x1 - x0, y1 - y0, k1 - k0, n1 - n0


def harris_shape(f: np.ndarray | float, V: float) -> np.ndarray:
    """Shape of the Harris (1971) gust spectrum, (L/V) (2 + (L f / V)^2)^(-5/6), L = 1800 m
    [s] (its level 4 kappa V^2 is set by ``environment.gust`` instead).

    Parameters
    ----------
    f : ndarray | float
        Frequency [Hz].
    V : float
        Wind speed [m/s].
    """
    x = HARRIS_L * np.asarray(f, dtype=float) / V
    return np.asarray((HARRIS_L / V) * (2.0 + x * x) ** (-5.0 / 6.0))


def gust_spectrum(f: np.ndarray | float, V: float, intensity: float) -> np.ndarray:
    """Target one-sided gust spectrum S(f) [m^2/s^2/Hz] over :data:`GUST_BAND_HZ`: the Harris
    shape scaled so that its integral over the band is (intensity V)^2 (zero outside).

    Parameters
    ----------
    f : ndarray | float
        Frequency [Hz].
    V : float
        Wind speed [m/s].
    intensity : float
        Gust RMS over the mean wind speed [1].
    """
    f = np.asarray(f, dtype=float)
    lo, hi = GUST_BAND_HZ
    total = bin_integrals(lambda x: harris_shape(x, V), np.geomspace(lo, hi, 65)).sum()
    inside = (f >= lo) & (f <= hi)
    return np.asarray(np.where(inside, (intensity * V) ** 2 * harris_shape(f, V) / total, 0.0))


def gust_edges() -> np.ndarray:
    """The :data:`GUST_COMPONENTS` + 1 log-spaced bin edges [Hz] of the gusts."""
    return np.geomspace(GUST_BAND_HZ[0], GUST_BAND_HZ[1], GUST_COMPONENTS + 1)


def gust_components(p: Params) -> np.ndarray:
    """The seeded gust table (N, 6) of ``p.environment`` (k = 0, frequencies in rad/s); an
    empty (0, 6) table for steady wind (``gust = 0``) or no wind. The draws depend on the seed
    only, not on the wind speed or the gust level.

    Parameters
    ----------
    p : Params
        The parameter set.
    """
    env = p.environment
    if env.gust == 0.0 or env.wind_speed == 0.0:
        return np.empty((0, 6))
    n = GUST_COMPONENTS
    rng = np.random.default_rng(np.random.SeedSequence(int(env.seed), spawn_key=(GUST_STREAM,)))
    position = rng.random(n)
    phase = rng.uniform(0.0, 2.0 * math.pi, n)
    edges = gust_edges()
    f = edges[:-1] + position * np.diff(edges)
    energy = bin_integrals(lambda x: gust_spectrum(x, env.wind_speed, env.gust), edges)
    return make_table(np.sqrt(2.0 * energy), 2.0 * math.pi * f, 0.0, phase, math.inf)


def gust_series(p: Params, t) -> np.ndarray:  # type: ignore[no-untyped-def]
    """Gust speed g(t) [m/s] (the wind speed is wind_speed + g) at times t [s].

    Parameters
    ----------
    p : Params
        The parameter set.
    t : array_like
        Times [s].
    """
    tt = np.ascontiguousarray(np.asarray(t, dtype=float).reshape(-1))
    out = np.empty((tt.size, 4))
    zeros = np.zeros_like(tt)
    wave_series(gust_components(p), tt, zeros, zeros, out)
    return out[:, 0].reshape(np.shape(t))
