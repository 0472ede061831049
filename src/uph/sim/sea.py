"""The environment along the boat, per RK4 step: what the plant's ``env`` input holds.

:func:`sea_of` builds a :class:`Sea` once per run from ``p.environment``, ``p.sensors`` and
the plant (Python); :func:`sea_update` runs at the start of every step of the compiled loop
and writes the plant's environment vector (:data:`uph.model.plant.N_ENV`, ENV_* layout):

- waves: the phasors of the two keel points (:data:`PlantConstants.keel_points`, transom and
  fore) are rotated from the last step's water-relative positions to the new ones
  (:func:`uph.environment.phasor_step`), reset exactly every
  :data:`uph.environment.waves.RESYNC_STEPS`, and sampled with their rates
  (:func:`uph.environment.phasor_sample`);
- gusts: the same kernels on the gust table (one point, k = 0), updated every
  :data:`GUST_EVERY` steps (the spectrum ends at 1 Hz);
- wind: :func:`uph.environment.wind_load` at the step's start (ground velocity = the state's
  water-relative one plus the current), held over the step;
- current: (v_N, v_E), constant.

The sensors (:func:`uph.environment.measure`) act at the controller's ticks
(:func:`uph.sim.loop.measure`). With every source off ``Sea.on`` is 0, the vector stays zero
and the loop runs exactly the calm-water code.
"""

from __future__ import annotations

import math
from typing import NamedTuple

import numpy as np

from uph.environment.current import current_body, current_ned
from uph.environment.sensors import SensorConstants, sensor_constants
from uph.environment.waves import (
    RESYNC_STEPS,
    K,
    phasor_reset,
    phasor_sample,
    phasor_step,
    wave_components,
)
from uph.environment.wind import (
    WindConstants,
    WindGeometry,
    gust_components,
    wind_constants,
    wind_load,
)
from uph.jit import kernel
from uph.model.plant import (
    ENV_CURRENT,
    ENV_ON,
    ENV_POINT,
    ENV_T0,
    ENV_WAVES,
    ENV_WIND,
    N_ENV,
    N_KEEL_POINTS,
    N_POINT_SAMPLE,
    PlantConstants,
)
from uph.params.sets import Params

GUST_EVERY = 10
"""Steps between updates of the gust speed (held in between: at dt = 1 ms a 100 Hz
sample of a spectrum that ends at 1 Hz); divides :data:`RESYNC_STEPS`."""


class Sea(NamedTuple):
    """Everything the loop needs to sample the environment and the sensors (one run).

    Parameters
    ----------
    on, waves, gusts, wind, sensors : int
        1 where that part acts (``on``: any source), else 0.
    table, gust_table : ndarray, shape (N, 6), (M, 6)
        Component tables (empty when off).
    P, G : ndarray, shape (2, N, 2), (1, M, 2)
        Phasors of the keel points and of the gusts.
    pos : ndarray, shape (2, 2)
        Water-relative (north, east) positions of the keel points at the last sample [m].
    sample : ndarray, shape (3, 8)
        Scratch for :func:`uph.environment.phasor_sample` (row 2: gusts).
    env : ndarray, shape (N_ENV,)
        The plant's environment input, written by :func:`sea_update`.
    v_n, v_e : float
        Current, north and east [m/s].
    x_T, x_F : float
        Body x of the keel points [m].
    wc : WindConstants
        Wind constants.
    sc : SensorConstants
        Sensor noise constants.
    """

    on: int
    waves: int
    gusts: int
    wind: int
    sensors: int
    table: np.ndarray
    gust_table: np.ndarray
    P: np.ndarray
    G: np.ndarray
    pos: np.ndarray
    sample: np.ndarray
    env: np.ndarray
    v_n: float
    v_e: float
    x_T: float
    x_F: float
    wc: WindConstants
    sc: SensorConstants


def hull_filtered(table: np.ndarray, length: float) -> np.ndarray:
    """The wave components the plant keeps: those at least one hull ``length`` [m] long.

    Two keel points cannot resolve shorter waves (they alias into spurious slopes); a real
    hull averages them out. Dropping them lowers the sea's Hs at the boat: the run reports
    the kept Hs (``wave_Hs_kept_m``, :func:`uph.sim.simulate.environment_attrs`).

    Parameters
    ----------
    table : ndarray, shape (N, 6)
        Component table (:func:`uph.environment.wave_components`).
    length : float
        Hull length [m]: components with k > 2 pi / length are dropped.
    """
    return np.ascontiguousarray(table[table[:, K] <= 2.0 * math.pi / length])


def sea_of(p: Params, pc: PlantConstants) -> Sea:
    """The :class:`Sea` of a run on the boat ``p`` with plant constants ``pc``.

    Parameters
    ----------
    p : Params
        The simulated boat (its ``environment`` and ``sensors`` sections).
    pc : PlantConstants
        Its plant constants (the keel points).
    """
    table = hull_filtered(wave_components(p), p.hull.L)
    gust = gust_components(p)
    v_n, v_e = current_ned(p)
    wc = wind_constants(p, WindGeometry(L_oa=p.hull.L))
    sc = sensor_constants(p)
    waves = int(table.shape[0] > 0)
    gusts = int(gust.shape[0] > 0)
    wind = int(wc.V_w != 0.0)
    sensors = int(sc.heading_noise != 0.0 or sc.yaw_rate_noise != 0.0
                  or sc.speed_noise != 0.0 or sc.heading_bias != 0.0)
    on = int(waves or wind or v_n != 0.0 or v_e != 0.0)
    env = np.zeros(N_ENV)
    if on:
        env[ENV_ON] = 1.0
        env[ENV_WAVES] = float(waves)
        env[ENV_CURRENT] = v_n
        env[ENV_CURRENT + 1] = v_e
    return Sea(on, waves, gusts, wind, sensors, np.ascontiguousarray(table),
               np.ascontiguousarray(gust), np.zeros((N_KEEL_POINTS, table.shape[0], 2)),
               np.zeros((1, gust.shape[0], 2)), np.zeros((N_KEEL_POINTS, 2)),
               np.zeros((3, N_POINT_SAMPLE)), env, v_n, v_e, pc.keel_points[0],
               pc.keel_points[1], wc, sc)


@kernel
def sea_update(sea: Sea, k: int, t: float, dt: float, x: np.ndarray) -> None:
    """Write the plant's environment input for the step starting at step ``k`` (time t).

    Must be called at every step k = 0, 1, ... in order (the phasors rotate from the last
    call's positions; they are reset exactly at k = 0 and every RESYNC_STEPS).

    Parameters
    ----------
    sea : Sea
        The run's environment.
    k : int
        Step index.
    t : float
        Time k dt [s].
    dt : float
        Step [s].
    x : ndarray, shape (13,)
        Plant state at t (nu water-relative).
    """
    if sea.on == 0:
        return
    env = sea.env
    env[ENV_T0] = t
    psi = x[5]
    cpsi, spsi = math.cos(psi), math.sin(psi)
    u, v, r = x[6], x[7], x[11]
    reset = k % RESYNC_STEPS == 0
    if sea.waves != 0:
        table, P, pos, S = sea.table, sea.P, sea.pos, sea.sample
        for j in range(2):
            xb = sea.x_T if j == 0 else sea.x_F
            # water-relative earth position of the keel point (the waves drift with the current)
            px = x[0] + cpsi * xb - sea.v_n * t
            py = x[1] + spsi * xb - sea.v_e * t
            if reset:
                phasor_reset(table, P, j, t, px, py)
            else:
                phasor_step(table, P, j, dt, px - pos[j, 0], py - pos[j, 1])
            pos[j, 0] = px
            pos[j, 1] = py
            vs = v + r * xb  # its water-relative velocity, horizontal
            phasor_sample(table, P, j, cpsi * u - spsi * vs, spsi * u + cpsi * vs, S[j])
            base = ENV_POINT + j * N_POINT_SAMPLE
            for i in range(N_POINT_SAMPLE):
                env[base + i] = S[j, i]
    if sea.wind != 0:
        V = sea.wc.V_w
        if sea.gusts != 0:
            gt, G, S = sea.gust_table, sea.G, sea.sample
            if reset:
                phasor_reset(gt, G, 0, t, 0.0, 0.0)
                phasor_sample(gt, G, 0, 0.0, 0.0, S[2])
            elif k % GUST_EVERY == 0:  # the gusts reach 1 Hz: sampled at 1/(GUST_EVERY dt)
                phasor_step(gt, G, 0, GUST_EVERY * dt, 0.0, 0.0)
                phasor_sample(gt, G, 0, 0.0, 0.0, S[2])
            V = V + S[2, 0]
            if V < 0.0:
                V = 0.0
        uc, vc, _ = current_body(sea.v_n, sea.v_e, x[3], x[4], psi)
        X, Y, K, N = wind_load(sea.wc, u + uc, v + vc, psi, V)
        env[ENV_WIND] = X
        env[ENV_WIND + 1] = Y
        env[ENV_WIND + 2] = K
        env[ENV_WIND + 3] = N


@kernel
def surface_at_cg(env: np.ndarray, x_T: float, x_F: float) -> tuple[float, float]:
    """(zeta at the CG [m], surface slope along the hull [1]) from the step's samples in the
    plant's environment vector ``env`` (the plane through the keel points at body x_T, x_F,
    as :func:`uph.model.plant.wave_at_keel`).

    Parameters
    ----------
    env : ndarray
        The plant's environment vector.
    x_T : float
        Body x of the transom keel point [m].
    x_F : float
        Body x of the fore keel point [m].
    """
    zT = env[ENV_POINT]
    zF = env[ENV_POINT + N_POINT_SAMPLE]
    slope = (zF - zT) / (x_F - x_T)
    return zT - x_T * slope, slope
