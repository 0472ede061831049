"""Waves: a seeded sum of JONSWAP components whose phase is tied to earth-fixed position and time.

The field (long-crested, deep water; brief ``shared/design/environment.md`` Sec. 1)::

    zeta(x, y, t) = sum_i a_i cos(theta_i),
    theta_i = omega_i t - k_i (x cos mu_i + y sin mu_i) + phi_i,   k_i = omega_i^2 / g

x north, y east [m] (NED); zeta is positive UP [m]; mu_i is the direction the component travels
to, clockwise from north. A point moving with ground velocity (v_N, v_E) sees the encounter
frequency d theta_i / dt = omega_i - k_i (v_N cos mu_i + v_E sin mu_i): it follows the boat's
speed and heading, also while it turns.

Components live in one flat float64 array ``table`` of shape (N, 6) with the columns
:data:`A`, :data:`OMEGA`, :data:`K`, :data:`COS_MU`, :data:`SIN_MU`, :data:`PHASE`; the gusts of
:mod:`uph.environment.wind` use the same layout with k = 0. An empty table (N = 0) is calm.

Two ways to evaluate it, tested against each other:

- :func:`wave_sum` / :func:`wave_series`: the direct sum (one cos and sin per component);
- the phasor recurrence for the hot loop (brief Sec. 1, "Cost"): per sample point keep
  P_i = a_i exp(i theta_i) in an array ``P`` of shape (n_points, N, 2) (real, imaginary part),
  set it exactly with :func:`phasor_reset` and rotate it each step by
  d theta_i = omega_i h - k_i (dx cos mu_i + dy sin mu_i) with :func:`phasor_step` (a series for
  the small angle, exact to ~1e-13 per step; math.cos/sin beyond |d theta| = 0.25). Because
  theta is a function of (t, x, y) only, the rotation lands exactly on theta(t + h, p + dp)
  whatever path the boat took: there is no drift but round-off (test: < 1e-6 m).
"""

from __future__ import annotations

import math

import numpy as np

from uph.environment.current import current_ned
from uph.jit import kernel
from uph.params.sets import Params

A, OMEGA, K, COS_MU, SIN_MU, PHASE = 0, 1, 2, 3, 4, 5
"""Columns of a component table."""
N_COLUMNS = 6

BAND = (0.5, 3.0)
"""Frequency band of the components, in units of the peak frequency omega_0 (99 % of m0)."""

WAVE_STREAM = 0
"""``spawn_key`` of the wave draws in ``SeedSequence(environment.seed)`` (gusts use 1)."""

N_SAMPLE = 8
"""Length of the sample vector :func:`phasor_sample` writes (see there)."""
ZETA, ZETA_T, U_NORTH, U_EAST = 0, 1, 2, 3
"""Indices of the values in a sample vector; index + 4 is the rate of that value along the
point's path (d/dt at the point's ground velocity)."""

SERIES_LIMIT = 0.25
"""Largest |d theta| [rad] rotated by the series; beyond it math.cos/sin are used."""

RESYNC_STEPS = 10_000
"""Suggested number of steps between exact resets (:func:`phasor_reset`); the recurrence's
round-off after 10^4 steps is ~1e-12 of the amplitude."""


def jonswap(omega: np.ndarray | float, Hs: float, Tp: float, gamma: float) -> np.ndarray:
    """JONSWAP wave spectrum S(omega) [m^2 s/rad] with the DNV normalisation.

    S(omega) = (1 - 0.287 ln gamma) (5/16) Hs^2 omega_0^4 omega^-5 exp(-1.25 (omega_0/omega)^4)
    gamma^exp(-(omega - omega_0)^2 / (2 sigma^2 omega_0^2)), sigma = 0.07 for omega <= omega_0,
    0.09 above, omega_0 = 2 pi / Tp (Fossen 2021, ch. 10; MSS ``waveSpectrum.m``, case 7).
    gamma = 1 is Pierson-Moskowitz (then m0 = Hs^2/16 exactly); for gamma > 1 the factor
    1 - 0.287 ln gamma keeps m0 within 2 % of Hs^2/16 (0.2 % at 3.3).

    Parameters
    ----------
    omega : array_like
        Wave frequency [rad/s], > 0.
    Hs : float
        Significant wave height [m].
    Tp : float
        Peak period [s], > 0.
    gamma : float
        Peak enhancement factor [1], 1 <= gamma <= 7.
    """
    w = np.asarray(omega, dtype=float)
    w0 = 2.0 * math.pi / Tp
    sigma = np.where(w <= w0, 0.07, 0.09)
    pm = (5.0 / 16.0) * Hs**2 * w0**4 * w**-5.0 * np.exp(-1.25 * (w0 / w) ** 4)
    peak = gamma ** np.exp(-((w - w0) ** 2) / (2.0 * sigma**2 * w0**2))
    return np.asarray((1.0 - 0.287 * math.log(gamma)) * pm * peak)


def bin_edges(Tp: float, n: int) -> np.ndarray:
    """The n + 1 edges [rad/s] of n equal frequency bins over :data:`BAND` times omega_0.

    Parameters
    ----------
    Tp : float
        Peak period [s].
    n : int
        Count.
    """
    w0 = 2.0 * math.pi / Tp
    return np.linspace(BAND[0] * w0, BAND[1] * w0, n + 1)


def bin_integrals(spectrum, edges: np.ndarray, nodes: int = 48) -> np.ndarray:  # type: ignore[no-untyped-def]
    """Integral of ``spectrum`` over each bin [edges[i], edges[i+1]] (Gauss-Legendre).

    With 48 nodes per bin the quadrature error on a JONSWAP bin is below 1e-12 relative.

    Parameters
    ----------
    spectrum
        Callable S(omega).
    edges : ndarray
        Bin edges [rad/s].
    nodes : int
        Gauss-Legendre nodes per bin.
    """
    x, wts = np.polynomial.legendre.leggauss(nodes)
    lo, hi = edges[:-1, None], edges[1:, None]
    mid, half = 0.5 * (lo + hi), 0.5 * (hi - lo)
    return np.asarray((spectrum(mid + half * x[None, :]) * wts[None, :]).sum(axis=1) * half[:, 0])


def make_table(amplitude, omega, direction, phase, g: float) -> np.ndarray:  # type: ignore[no-untyped-def]
    """A component table (N, 6) from amplitudes [m], frequencies [rad/s], directions
    (travelling to, clockwise from north) [rad] and phases [rad]; k = omega^2 / g (deep
    water). ``g = inf`` gives k = 0 (a time-only signal, as the gusts).

    Parameters
    ----------
    amplitude
        Amplitudes [m].
    omega
        Frequencies [rad/s].
    direction
        Directions [rad] (going to).
    phase
        Phases [rad].
    g : float
        Gravity [m/s^2].
    """
    omega = np.atleast_1d(np.asarray(omega, dtype=float))
    n = omega.size
    table = np.empty((n, N_COLUMNS))
    table[:, A] = np.broadcast_to(np.asarray(amplitude, dtype=float), (n,))
    table[:, OMEGA] = omega
    table[:, K] = omega**2 / g
    mu = np.broadcast_to(np.asarray(direction, dtype=float), (n,))
    table[:, COS_MU] = np.cos(mu)
    table[:, SIN_MU] = np.sin(mu)
    table[:, PHASE] = np.broadcast_to(np.asarray(phase, dtype=float), (n,))
    return table


def wave_components(p: Params) -> np.ndarray:
    """The seeded component table (N, 6) of the sea state in ``p.environment``.

    N = ``wave_components`` bins of equal width over [0.5, 3] omega_0; in bin i the frequency
    omega_i is a uniform random point and the amplitude comes from the bin's integral,
    a_i = sqrt(2 int_bin S d omega), so sum a_i^2 / 2 is exactly the spectrum's integral over
    the band. Frequencies and phases are drawn from ``SeedSequence(seed, spawn_key=(0,))``
    when the table is built, never at run time; they depend on the seed and N only (not on
    Hs, Tp or gamma), so changing Hs scales the same sea. Long-crested: every component
    travels to ``wave_dir``. Calm (``wave_Hs = 0``) gives an empty (0, 6) table.

    Parameters
    ----------
    p : Params
        The parameter set.
    """
    env = p.environment
    if env.wave_Hs == 0.0:
        return np.empty((0, N_COLUMNS))
    n = int(env.wave_components)
    rng = np.random.default_rng(np.random.SeedSequence(int(env.seed), spawn_key=(WAVE_STREAM,)))
    position = rng.random(n)
    phase = rng.uniform(0.0, 2.0 * math.pi, n)
    edges = bin_edges(env.wave_Tp, n)
    omega = edges[:-1] + position * np.diff(edges)
    energy = bin_integrals(lambda w: jonswap(w, env.wave_Hs, env.wave_Tp, env.wave_gamma),
                           edges)
    return make_table(np.sqrt(2.0 * energy), omega, env.wave_dir, phase, p.planing.g)


@kernel
def wave_sum(table: np.ndarray, t: float, x: float, y: float,
             depth: float = 0.0) -> tuple[float, float, float, float]:
    """Direct sum of the wave field at one point: (zeta, zeta_t, u_N, u_E).

    zeta [m] the elevation (up), zeta_t = d zeta/dt at the fixed point [m/s] (vertical particle
    velocity at the surface, up), u_N, u_E [m/s] the horizontal orbital velocity (north, east)
    at ``depth`` [m] below the still-water level, linear deep-water theory::

        zeta = sum a cos theta,  zeta_t = -sum a omega sin theta,
        (u_N, u_E) = sum a omega exp(-k depth) cos theta (cos mu, sin mu)

    Parameters
    ----------
    table : ndarray
        Component table (columns A, OMEGA, K, COS_MU, SIN_MU, PHASE).
    t : float
        Time [s].
    x : float
        Position north [m].
    y : float
        Position east [m].
    depth : float
        Depth below the surface [m].
    """
    zeta = 0.0
    zeta_t = 0.0
    un = 0.0
    ue = 0.0
    for i in range(table.shape[0]):
        a = table[i, A]
        w = table[i, OMEGA]
        k = table[i, K]
        th = w * t - k * (x * table[i, COS_MU] + y * table[i, SIN_MU]) + table[i, PHASE]
        c = math.cos(th)
        zeta += a * c
        zeta_t -= a * w * math.sin(th)
        h = a * w * math.exp(-k * depth) * c
        un += h * table[i, COS_MU]
        ue += h * table[i, SIN_MU]
    return zeta, zeta_t, un, ue


@kernel
def wave_series(table: np.ndarray, t: np.ndarray, x: np.ndarray, y: np.ndarray,
                out: np.ndarray) -> None:
    """Direct sum along a path: ``out[j] = (zeta, zeta_t, u_N, u_E)`` at (t[j], x[j], y[j]).

    ``out`` has shape (len(t), 4).

    Parameters
    ----------
    table : ndarray
        Component table (columns A, OMEGA, K, COS_MU, SIN_MU, PHASE).
    t : ndarray
        Times [s].
    x : ndarray
        Positions north [m], one per time.
    y : ndarray
        Positions east [m], one per time.
    out : ndarray
        Output array, written in place.
    """
    for j in range(t.shape[0]):
        z, zt, un, ue = wave_sum(table, t[j], x[j], y[j], 0.0)
        out[j, 0] = z
        out[j, 1] = zt
        out[j, 2] = un
        out[j, 3] = ue


@kernel
def phasor_reset(table: np.ndarray, P: np.ndarray, j: int, t: float, x: float,
                 y: float) -> None:
    """Set the phasors of sample point ``j`` exactly: P[j, i] = a_i (cos theta_i, sin theta_i)
    at time t and earth-fixed position (x, y).

    Parameters
    ----------
    table : ndarray
        Component table (columns A, OMEGA, K, COS_MU, SIN_MU, PHASE).
    P : ndarray
        Phasors, shape (n_points, N, 2).
    j : int
        Index of the sample point.
    t : float
        Time [s].
    x : float
        Position north [m].
    y : float
        Position east [m].
    """
    for i in range(table.shape[0]):
        a = table[i, A]
        th = (table[i, OMEGA] * t - table[i, K] * (x * table[i, COS_MU] + y * table[i, SIN_MU])
              + table[i, PHASE])
        P[j, i, 0] = a * math.cos(th)
        P[j, i, 1] = a * math.sin(th)


_C2, _C4, _C6, _C8 = 1.0 / 2.0, 1.0 / 12.0, 1.0 / 30.0, 1.0 / 56.0
_S3, _S5, _S7, _S9 = 1.0 / 6.0, 1.0 / 20.0, 1.0 / 42.0, 1.0 / 72.0


@kernel
def _cos_sin(d: float) -> tuple[float, float]:
    """cos d and sin d: Taylor series through d^8 and d^9 (nested, multiplications only) for
    |d| <= SERIES_LIMIT (error < 3e-13), math.cos/sin beyond."""
    if abs(d) <= SERIES_LIMIT:
        d2 = d * d
        c = 1.0 - d2 * _C2 * (1.0 - d2 * _C4 * (1.0 - d2 * _C6 * (1.0 - d2 * _C8)))
        s = d * (1.0 - d2 * _S3 * (1.0 - d2 * _S5 * (1.0 - d2 * _S7 * (1.0 - d2 * _S9))))
        return c, s
    return math.cos(d), math.sin(d)


@kernel
def phasor_step(table: np.ndarray, P: np.ndarray, j: int, h: float, dx: float,
                dy: float) -> None:
    """Rotate the phasors of point ``j`` from (t, x, y) to (t + h, x + dx, y + dy).

    d theta_i = omega_i h - k_i (dx cos mu_i + dy sin mu_i); cos and sin of it by their Taylor
    series through the 8th/9th power (error < 3e-13 for |d theta| <= 0.25), by math.cos/sin
    beyond. Exact in theta: the result depends only on the end point, not on the path.

    Parameters
    ----------
    table : ndarray
        Component table (columns A, OMEGA, K, COS_MU, SIN_MU, PHASE).
    P : ndarray
        Phasors, shape (n_points, N, 2).
    j : int
        Index of the sample point.
    h : float
        Time step [s].
    dx : float
        Displacement north [m].
    dy : float
        Displacement east [m].
    """
    for i in range(table.shape[0]):
        d = table[i, OMEGA] * h - table[i, K] * (dx * table[i, COS_MU] + dy * table[i, SIN_MU])
        c, s = _cos_sin(d)
        re = P[j, i, 0]
        im = P[j, i, 1]
        P[j, i, 0] = re * c - im * s
        P[j, i, 1] = re * s + im * c


@kernel
def phasor_sample(table: np.ndarray, P: np.ndarray, j: int, vx: float, vy: float,
                  out: np.ndarray) -> None:
    """The field at point ``j`` from its phasors, and its rates along the point's motion.

    Writes ``out[0:4]`` = (zeta, zeta_t, u_N, u_E) as :func:`wave_sum` (surface), and
    ``out[4:8]`` their time derivatives seen from a point with ground velocity (vx, vy) [m/s]
    (north, east), via the encounter frequency Omega_i = omega_i - k_i (vx cos mu_i +
    vy sin mu_i). ``out[4]`` = d zeta/dt along the path is the surface's vertical velocity the
    hull sees (what relative-draft rates need). Inside an RK4 step of length h the plant may
    use value + tau * rate (tau in [0, h]); its error is about sum a_i (Omega_i tau)^2 / 2.

    Parameters
    ----------
    table : ndarray
        Component table (columns A, OMEGA, K, COS_MU, SIN_MU, PHASE).
    P : ndarray
        Phasors, shape (n_points, N, 2).
    j : int
        Index of the sample point.
    vx : float
        Velocity north [m/s].
    vy : float
        Velocity east [m/s].
    out : ndarray
        Output array, written in place.
    """
    zeta = 0.0
    zeta_t = 0.0
    un = 0.0
    ue = 0.0
    dzeta = 0.0
    dzeta_t = 0.0
    dun = 0.0
    due = 0.0
    for i in range(table.shape[0]):
        re = P[j, i, 0]
        im = P[j, i, 1]
        w = table[i, OMEGA]
        cm = table[i, COS_MU]
        sm = table[i, SIN_MU]
        om = w - table[i, K] * (vx * cm + vy * sm)
        zeta += re
        zeta_t -= w * im
        dzeta -= om * im
        dzeta_t -= w * om * re
        wre = w * re
        wim = w * om * im
        un += wre * cm
        ue += wre * sm
        dun -= wim * cm
        due -= wim * sm
    out[0] = zeta
    out[1] = zeta_t
    out[2] = un
    out[3] = ue
    out[4] = dzeta
    out[5] = dzeta_t
    out[6] = dun
    out[7] = due


def wave_elevation(p: Params, t, x: float = 0.0, y: float = 0.0) -> np.ndarray:  # type: ignore[no-untyped-def]
    """Wave elevation zeta [m] (positive up) at the fixed earth point (x north, y east) [m]
    for an array of times t [s], from the sea state of ``p.environment`` (zeros when calm;
    with a current the waves drift with it, see :func:`wave_kinematics`).

    >>> import uph
    >>> p = uph.params.load("paper", {"environment.wave_Hs": 0.1, "environment.wave_Tp": 2.0})
    >>> uph.environment.wave_elevation(p, [0.0, 0.5]).shape
    (2,)

    Parameters
    ----------
    p : Params
        The parameter set.
    t : array_like
        Times [s].
    x : float
        Position north [m].
    y : float
        Position east [m].
    """
    return wave_kinematics(p, t, x, y)[..., ZETA]


def wave_kinematics(p: Params, t, x=0.0, y=0.0) -> np.ndarray:  # type: ignore[no-untyped-def]
    """(zeta, zeta_t, u_N, u_E) at times t along earth-fixed positions (x, y) (broadcast to
    t's shape): an array of shape t.shape + (4,), by the direct sum (:func:`wave_sum`).

    The waves drift with the current (they are defined in the water): the sum is taken at
    the water-relative position (x - v_N t, y - v_E t), so a current changes nothing but a
    Galilean shift (brief Sec. 2). u_N, u_E are the orbital velocities, relative to the
    current; zeta_t is d zeta/dt at a point moving with the current.

    Parameters
    ----------
    p : Params
        The parameter set.
    t : array_like
        Times [s].
    x, y : float or array_like
        Earth-fixed position north, east [m] (broadcast to t's shape).
    """
    tt = np.asarray(t, dtype=float)
    flat = np.ascontiguousarray(tt.reshape(-1))
    vn, ve = current_ned(p)
    xs = np.broadcast_to(np.asarray(x, dtype=float), tt.shape).reshape(-1)
    ys = np.broadcast_to(np.asarray(y, dtype=float), tt.shape).reshape(-1)
    if vn != 0.0 or ve != 0.0:
        xs, ys = xs - vn * flat, ys - ve * flat
    xs, ys = np.ascontiguousarray(xs), np.ascontiguousarray(ys)
    out = np.empty((flat.size, 4))
    wave_series(wave_components(p), flat, xs, ys, out)
    return out.reshape(tt.shape + (4,))
