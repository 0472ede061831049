"""The sea, the air and the sensors (issue 12): uph.environment on its own."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from scipy import integrate, signal

import uph
from uph import environment as env
from uph.environment import sensors, waves, wind
from uph.errors import ParameterError
from uph.units import DEG

SEA = {"environment.wave_Hs": 0.1, "environment.wave_Tp": 2.0, "environment.wave_gamma": 3.3}


def sea(**extra: float) -> uph.params.Params:
    overrides = dict(SEA)
    overrides.update({f"environment.{k}": v for k, v in extra.items()})
    return uph.params.load("physical", overrides)


# ---------------------------------------------------------------- waves: the spectrum's energy


@pytest.mark.parametrize("gamma", [1.0, 3.3, 7.0])
@pytest.mark.parametrize("n", [24, 32, 100])
def test_component_energy_equals_the_spectrum_integral_over_the_bins(gamma: float, n: int) -> None:
    p = sea(wave_gamma=gamma, wave_components=n)
    table = env.wave_components(p)
    assert table.shape == (n, waves.N_COLUMNS)
    w0 = 2 * math.pi / 2.0
    S = lambda w: float(env.jonswap(w, 0.1, 2.0, gamma))  # noqa: E731
    edges = waves.bin_edges(2.0, n)
    per_bin = np.array([integrate.quad(S, a, b, epsabs=0, epsrel=1e-12)[0]
                        for a, b in zip(edges[:-1], edges[1:], strict=True)])
    np.testing.assert_allclose(table[:, waves.A] ** 2 / 2, per_bin, rtol=1e-6)
    total = integrate.quad(S, 0.5 * w0, 3 * w0, epsabs=0, epsrel=1e-12, limit=200)[0]
    assert abs((table[:, waves.A] ** 2 / 2).sum() / total - 1) < 1e-6
    # every frequency inside its own bin, deep-water dispersion
    assert np.all((table[:, waves.OMEGA] > edges[:-1]) & (table[:, waves.OMEGA] < edges[1:]))
    np.testing.assert_allclose(table[:, waves.K], table[:, waves.OMEGA] ** 2 / 9.81, rtol=1e-15)


def test_pierson_moskowitz_band_energy_is_analytic() -> None:
    # gamma = 1: the cumulative of S is Hs^2/16 exp(-1.25 (w0/w)^4), so the band [0.5, 3] w0
    # holds (exp(-1.25/81) - exp(-20)) of m0 = Hs^2/16
    table = env.wave_components(sea(wave_gamma=1.0))
    m0 = (table[:, waves.A] ** 2 / 2).sum()
    assert m0 == pytest.approx(0.1**2 / 16 * (math.exp(-1.25 / 81) - math.exp(-20)), rel=1e-9)


@pytest.mark.parametrize("seed", [0, 1, 2])
@pytest.mark.parametrize("gamma", [1.0, 3.3])
def test_four_std_of_the_elevation_over_1200_s_is_hs(seed: int, gamma: float) -> None:
    p = sea(wave_gamma=gamma, seed=seed)
    t = np.arange(0.0, 1200.0, 0.05)
    zeta = env.wave_elevation(p, t, x=3.0, y=-2.0)
    assert zeta.shape == t.shape
    assert abs(4 * zeta.std() / 0.1 - 1) < 0.03


def test_calm_water_has_no_components_and_no_elevation() -> None:
    p = uph.params.load("physical")
    assert env.wave_components(p).shape == (0, waves.N_COLUMNS)
    assert np.array_equal(env.wave_elevation(p, np.linspace(0, 10, 11)), np.zeros(11))


def test_seed_fixes_the_sea_and_hs_only_scales_it() -> None:
    t = np.linspace(0, 60, 601)
    a = env.wave_elevation(sea(seed=7), t)
    assert np.array_equal(a, env.wave_elevation(sea(seed=7), t))
    assert not np.allclose(a, env.wave_elevation(sea(seed=8), t))
    t1, t2 = env.wave_components(sea(seed=7)), env.wave_components(sea(seed=7, wave_Hs=0.2))
    np.testing.assert_allclose(t2[:, waves.A], 2 * t1[:, waves.A], rtol=1e-12)
    assert np.array_equal(t1[:, waves.PHASE], t2[:, waves.PHASE])
    assert np.array_equal(t1[:, waves.OMEGA], t2[:, waves.OMEGA])


def test_direction_convention_waves_travel_to_wave_dir() -> None:
    # a crest travelling east (wave_dir 90 deg) reaches x = 0, y = 1 m later than y = 0
    omega = 2 * math.pi / 2.0
    table = env.make_table(0.05, omega, 90 * DEG, 0.0, 9.81)
    k = omega**2 / 9.81
    z0, *_ = env.wave_sum(table, 0.0, 0.0, 0.0)
    z1, *_ = env.wave_sum(table, 1.0 * k / omega, 0.0, 1.0)  # t = dy / c, c = omega/k
    assert z0 == pytest.approx(0.05) and z1 == pytest.approx(0.05)


# ------------------------------------------------ waves: what a moving point sees (encounter)


def up_crossing_rate(t: np.ndarray, z: np.ndarray) -> float:
    """Angular frequency [rad/s] from the up-crossings of z (first to last crossing)."""
    i = np.flatnonzero((z[:-1] < 0) & (z[1:] >= 0))
    return 2 * math.pi * (len(i) - 1) / (t[i[-1]] - t[i[0]])


@pytest.mark.parametrize("U", [0.0, 3.0, 10.0])
def test_head_seas_encounter_frequency_is_omega_plus_kU(U: float) -> None:
    # boat running north at U through one component travelling south (head seas)
    omega, T, h = 2 * math.pi / 1.5, 300.0, 2e-3
    k = omega**2 / 9.81
    table = env.make_table(0.05, omega, 180 * DEG, 0.3, 9.81)
    t = np.arange(0.0, T, h)
    P = np.zeros((1, 1, 2))
    env.phasor_reset(table, P, 0, 0.0, 0.0, 0.0)
    z = np.empty(t.size)
    out = np.empty(waves.N_SAMPLE)
    for j in range(t.size):  # the phasor recurrence, as the loop will run it
        env.phasor_sample(table, P, 0, U, 0.0, out)
        z[j] = out[waves.ZETA]
        env.phasor_step(table, P, 0, h, U * h, 0.0)
    assert abs(up_crossing_rate(t, z) - (omega + k * U)) < 2 * math.pi / T
    env.phasor_sample(table, P, 0, U, 0.0, out)
    assert out[4] == pytest.approx(-(omega + k * U) * P[0, 0, 1], rel=1e-12)


@settings(max_examples=15, deadline=None)
@given(U=st.floats(0.0, 8.0), chi=st.floats(-math.pi, math.pi), omega=st.floats(2.0, 6.0))
def test_encounter_frequency_on_any_course(U: float, chi: float, omega: float) -> None:
    T = 120.0
    table = env.make_table(0.05, omega, 0.4, 0.0, 9.81)
    k = omega**2 / 9.81
    Omega = abs(omega - k * U * math.cos(0.4 - chi))
    if Omega < 0.5:  # fewer than ten encounters: nothing to count
        return
    t = np.arange(0.0, T, min(0.01, 0.2 / Omega))
    out = np.empty((t.size, 4))
    env.wave_series(table, t, U * math.cos(chi) * t, U * math.sin(chi) * t, out)
    assert abs(up_crossing_rate(t, out[:, 0]) - Omega) < 2 * math.pi / T


# ---------------------------------------------- waves: phasor recurrence against the direct sum


def turning_path(n: int, h: float) -> tuple[np.ndarray, ...]:
    """A boat at 6 m/s that turns at 0.3 rad/s, then runs straight, then turns back."""
    t = np.arange(n + 1) * h
    r = np.where(t < 20, 0.3, np.where(t < 35, 0.0, -0.2))
    psi = np.concatenate([[0.0], np.cumsum(r[:-1] * h)])
    vx, vy = 6 * np.cos(psi), 6 * np.sin(psi)
    x = np.concatenate([[0.0], np.cumsum(vx[:-1] * h)])
    y = np.concatenate([[0.0], np.cumsum(vy[:-1] * h)])
    return t, x, y, vx, vy


def test_phasor_recurrence_matches_the_direct_sum() -> None:
    table = env.wave_components(sea(wave_dir=30 * DEG, seed=3))
    h, n = 1e-3, 50_000
    t, x, y, vx, vy = turning_path(n, h)
    offsets = ((0.0, 0.0), (0.8, 0.0), (-0.2, 0.3))  # three keel points, earth-fixed offsets
    P = np.zeros((len(offsets), table.shape[0], 2))
    for j, (ox, oy) in enumerate(offsets):
        env.phasor_reset(table, P, j, 0.0, x[0] + ox, y[0] + oy)
    out = np.empty(waves.N_SAMPLE)
    worst = 0.0
    for s in range(n + 1):
        if s % 500 == 0:
            for j, (ox, oy) in enumerate(offsets):
                env.phasor_sample(table, P, j, vx[s], vy[s], out)
                direct = env.wave_sum(table, t[s], x[s] + ox, y[s] + oy)
                worst = max(worst, float(np.max(np.abs(out[:4] - np.array(direct)))))
        if s < n:
            for j in range(len(offsets)):
                env.phasor_step(table, P, j, h, x[s + 1] - x[s], y[s + 1] - y[s])
    assert worst < 1e-6


def test_phasor_rates_are_the_derivatives_along_the_path() -> None:
    table = env.wave_components(sea(wave_dir=-60 * DEG, seed=4))
    t0, x0, y0, vx, vy = 12.3, 4.0, -7.0, 5.0, 2.0
    P = np.zeros((1, table.shape[0], 2))
    env.phasor_reset(table, P, 0, t0, x0, y0)
    out = np.empty(waves.N_SAMPLE)
    env.phasor_sample(table, P, 0, vx, vy, out)
    eps = 1e-5
    ahead = np.array(env.wave_sum(table, t0 + eps, x0 + vx * eps, y0 + vy * eps))
    behind = np.array(env.wave_sum(table, t0 - eps, x0 - vx * eps, y0 - vy * eps))
    np.testing.assert_allclose(out[4:], (ahead - behind) / (2 * eps), rtol=1e-5, atol=1e-8)
    # value + tau * rate inside a 1 ms step: second-order error, tiny at model scale
    tau = 0.5e-3
    mid = np.array(env.wave_sum(table, t0 + tau, x0 + vx * tau, y0 + vy * tau))
    Om = table[:, waves.OMEGA] - table[:, waves.K] * (
        vx * table[:, waves.COS_MU] + vy * table[:, waves.SIN_MU])
    bound = (table[:, waves.A] * (Om * tau) ** 2 / 2).sum()
    assert abs(out[0] + tau * out[4] - mid[0]) <= bound * (1 + 1e-9)


@settings(max_examples=25, deadline=None)
@given(steps=st.lists(st.tuples(st.floats(0.0, 0.02), st.floats(-0.2, 0.2),
                                st.floats(-0.2, 0.2)), min_size=1, max_size=40))
def test_phasor_steps_land_on_the_exact_phase_whatever_the_path(
        steps: list[tuple[float, float, float]]) -> None:
    table = env.wave_components(sea(wave_dir=70 * DEG, seed=9))
    P = np.zeros((1, table.shape[0], 2))
    env.phasor_reset(table, P, 0, 1.0, 2.0, 3.0)
    t, x, y = 1.0, 2.0, 3.0
    for h, dx, dy in steps:
        env.phasor_step(table, P, 0, h, dx, dy)
        t, x, y = t + h, x + dx, y + dy
    Q = np.zeros_like(P)
    env.phasor_reset(table, Q, 0, t, x, y)
    np.testing.assert_allclose(P, Q, rtol=0, atol=1e-12)


def test_phasor_step_beyond_the_series_limit_is_exact() -> None:
    table = env.wave_components(sea())
    P = np.zeros((1, table.shape[0], 2))
    env.phasor_reset(table, P, 0, 0.0, 0.0, 0.0)
    env.phasor_step(table, P, 0, 0.7, -3.0, 1.0)  # large angles: math.cos/sin path
    out = np.empty(waves.N_SAMPLE)
    env.phasor_sample(table, P, 0, 0.0, 0.0, out)
    np.testing.assert_allclose(out[:4], env.wave_sum(table, 0.7, -3.0, 1.0), atol=1e-12)


# ------------------------------------------------------------------------------------ current


@settings(max_examples=30, deadline=None)
@given(phi=st.floats(-1.0, 1.0), theta=st.floats(-1.0, 1.0), psi=st.floats(-4.0, 4.0),
       vn=st.floats(-3.0, 3.0), ve=st.floats(-3.0, 3.0))
def test_current_in_body_axes_is_the_transposed_rotation(phi: float, theta: float, psi: float,
                                                         vn: float, ve: float) -> None:
    R = uph.model.rotation_matrix(phi, theta, psi)
    expected = R.T @ np.array([vn, ve, 0.0])
    np.testing.assert_allclose(env.current_body(vn, ve, phi, theta, psi), expected,
                               atol=1e-12)


def test_current_sets_to_its_direction() -> None:
    p = uph.params.load("physical", {"environment.current_speed": 0.5,
                                     "environment.current_dir": 90.0})
    vn, ve = env.current_ned(p)
    assert vn == pytest.approx(0.0, abs=1e-15) and ve == pytest.approx(0.5)
    assert env.current_ned(uph.params.load("physical")) == (0.0, 0.0)
    # the water-relative velocity of a boat drifting with the current is zero
    uc, vc, wc = env.current_body(vn, ve, 0.0, 0.0, 0.3)
    assert env.water_relative(uc, vc, wc, uc, vc, wc) == (0.0, 0.0, 0.0)
    assert env.ground_velocity(1.0, 2.0, vn, ve) == (1.0, 2.5)


def test_waves_drift_with_the_current() -> None:
    # Galilean invariance: seen from a point drifting with the current, the sea is the calm one
    t = np.linspace(0.0, 40.0, 401)
    flowing = sea(seed=6, current_speed=0.7, current_dir=-120.0)
    vn, ve = env.current_ned(flowing)
    drifting = env.wave_kinematics(flowing, t, 2.0 + vn * t, -1.0 + ve * t)
    np.testing.assert_allclose(drifting, env.wave_kinematics(sea(seed=6), t, 2.0, -1.0),
                               rtol=0, atol=1e-12)
    assert not np.allclose(env.wave_elevation(flowing, t), env.wave_elevation(sea(seed=6), t))


# --------------------------------------------------------------------------------------- wind

BOAT = wind.SMALL_OPEN_BOAT


def table_moments(gamma: float, V: float) -> tuple[float, float]:
    """(K, N) [N m] straight from the 'speed boat' row of Blendermann (1994) as MSS lists it
    (C_K = kappa s_H / H_M C_Y about the waterline, H_M = A_L / L_oa)."""
    CDt, bow, stern, delta, kappa = 0.90, 0.55, 0.60, 0.60, 1.1
    cdl_af = bow if abs(gamma) <= math.pi / 2 else stern
    den = 1 - 0.5 * delta * (1 - cdl_af * BOAT.A_F / BOAT.A_L / CDt) * math.sin(2 * gamma) ** 2
    CY = CDt * math.sin(gamma) / den
    CN = (BOAT.s_L / BOAT.L_oa - 0.18 * (abs(gamma) - math.pi / 2)) * CY
    q = 0.5 * 1.224 * V**2
    return q * kappa * BOAT.s_H * CY * BOAT.A_L, q * CN * BOAT.A_L * BOAT.L_oa


def table_yaw_moment(gamma: float, V: float) -> float:
    return table_moments(gamma, V)[1]


@pytest.mark.parametrize("gamma_deg", [30.0, 45.0, 90.0, 135.0, 170.0, -30.0, -45.0, -135.0])
def test_wind_yaw_moment_against_the_coefficient_table(gamma_deg: float) -> None:
    gamma = gamma_deg * DEG
    # boat at rest heading north; the wind comes from gamma (relative to the bow, Fossen's
    # sign: gamma < 0 from starboard), i.e. it blows to the compass direction pi - gamma
    beta = math.pi - gamma
    p = uph.params.load("physical", {"environment.wind_speed": 10.0,
                                     "environment.wind_dir": beta / DEG})
    c = env.wind_constants(p)
    _, _, V, g = env.relative_wind(0.0, 0.0, 0.0, 10.0, beta)
    assert V == pytest.approx(10.0) and g == pytest.approx(gamma, abs=1e-12)
    X, Y, K, N = env.wind_load(c, 0.0, 0.0, 0.0, 10.0)
    K_table, N_table = table_moments(gamma, 10.0)
    assert N == pytest.approx(N_table, rel=1e-9, abs=1e-12)
    assert K == pytest.approx(K_table, rel=1e-9, abs=1e-12)
    # physics: the side force pushes to leeward and the heel follows it
    assert np.sign(Y) == -np.sign(math.sin(-gamma)) or abs(math.sin(gamma)) < 1e-12
    assert np.sign(K) == np.sign(Y)
    if abs(gamma_deg) < 90:  # wind on the bow: the bow falls off to leeward
        assert np.sign(N) == np.sign(Y)


def test_wind_yaw_moment_size_at_45_deg_matches_the_brief() -> None:
    # brief Sec. 3: A_F 0.12 m^2, A_L 0.45 m^2, gamma 45 deg gives N ~ 0.066 V_rw^2 N m
    assert table_yaw_moment(45 * DEG, 10.0) == pytest.approx(6.6, rel=0.03)
    c = env.wind_constants(uph.params.load("physical"))
    _, _, _, N = env.wind_load(c, 0.0, 0.0, 0.0, 10.0)  # V given explicitly
    assert abs(N) > 0.0


@settings(max_examples=40, deadline=None)
@given(gamma=st.floats(-math.pi + 1e-6, math.pi - 1e-6))
def test_wind_coefficients_mirror_port_and_starboard(gamma: float) -> None:
    c = env.wind_constants(uph.params.load("physical"))
    args = (c.A_F, c.A_L, c.L_oa, c.s_L, c.s_H, c.CD_t, c.CD_lAF_bow, c.CD_lAF_stern,
            c.delta, c.kappa)
    cx, cy, ck, cn = env.blendermann(gamma, *args)
    mx, my, mk, mn = env.blendermann(-gamma, *args)
    assert mx == pytest.approx(cx, abs=1e-12)
    assert (my, mk, mn) == pytest.approx((-cy, -ck, -cn), abs=1e-12)


def test_still_air_drag_is_off() -> None:
    c = env.wind_constants(uph.params.load("physical", {"environment.wind_speed": 8.0}))
    assert env.wind_load(c, 7.0, -0.5, 0.4, 0.0) == (0.0, 0.0, 0.0, 0.0)
    # at rest the load is the relative wind's; moving, the still-air part is taken out
    X, Y, K, N = env.wind_load(c, 0.0, 0.0, 0.4, 8.0)
    u_rw, v_rw, _, _ = env.relative_wind(0.0, 0.0, 0.4, 8.0, c.beta_w)
    assert (X, Y, K, N) == wind.air_load(c, u_rw, v_rw)
    moving = np.array(env.wind_load(c, 6.0, 0.0, 0.4, 8.0))
    u_rw, v_rw, _, _ = env.relative_wind(6.0, 0.0, 0.4, 8.0, c.beta_w)
    expected = np.array(wind.air_load(c, u_rw, v_rw)) - np.array(wind.air_load(c, 6.0, 0.0))
    np.testing.assert_allclose(moving, expected, rtol=1e-12)


# -------------------------------------------------------------------------------------- gusts


def gusty(**extra: float) -> uph.params.Params:
    over = {"environment.wind_speed": 6.0, "environment.gust": 0.15}
    over.update({f"environment.{k}": v for k, v in extra.items()})
    return uph.params.load("physical", over)


def test_gust_components_carry_the_target_variance() -> None:
    table = env.gust_components(gusty())
    assert table.shape == (wind.GUST_COMPONENTS, 6)
    assert np.all(table[:, waves.K] == 0.0)
    assert (table[:, waves.A] ** 2 / 2).sum() == pytest.approx((0.15 * 6.0) ** 2, rel=1e-9)
    assert env.gust_components(gusty(gust=0.0)).shape == (0, 6)
    assert env.gust_components(gusty(wind_speed=0.0)).shape == (0, 6)


def test_gust_spectrum_of_a_long_realisation_matches_its_target() -> None:
    fs, hours = 4.0, 8.0
    t = np.arange(0.0, hours * 3600, 1 / fs)
    g = env.gust_series(gusty(seed=5), t)
    assert abs(g.std() / (0.15 * 6.0) - 1) < 0.05
    f, S = signal.welch(g, fs=fs, nperseg=int(2400 * fs))
    edges = wind.gust_edges()
    target = lambda x: env.gust_spectrum(x, 6.0, 0.15)  # noqa: E731
    for lo, hi in ((edges[10], edges[25]), (edges[25], edges[40]), (edges[40], edges[50])):
        band = (f >= lo) & (f < hi)
        measured = S[band].sum() * (f[1] - f[0])
        expected = integrate.quad(target, lo, hi, limit=200)[0]
        assert measured == pytest.approx(expected, rel=0.2)


def test_gusts_do_not_change_the_waves() -> None:
    t = np.linspace(0, 30, 301)
    calm_air = env.wave_elevation(sea(seed=2), t)
    windy = env.wave_elevation(sea(seed=2, wind_speed=9.0, gust=0.2), t)
    assert np.array_equal(calm_air, windy)


# ------------------------------------------------------------------------------------ sensors


def noisy(**extra: float) -> uph.params.Params:
    return uph.params.load("physical", {f"sensors.{k}": v for k, v in extra.items()})


def measured(p: uph.params.Params, n: int) -> np.ndarray:
    c = env.sensor_constants(p)
    out = np.empty((n, 3))
    for k in range(n):
        out[k] = env.measure(c, k, 0.3, -0.1, 5.0)
    return out


def test_heading_noise_and_bias_have_their_size() -> None:
    m = measured(noisy(heading_noise=1.5, heading_bias=2.0, yaw_rate_noise=0.5,
                       speed_noise=0.05, seed=11), 100_000)
    err = m - np.array([0.3, -0.1, 5.0])
    assert abs(err[:, 0].mean() / (2.0 * DEG) - 1) < 0.05
    assert abs(err[:, 0].std() / (1.5 * DEG) - 1) < 0.05
    assert abs(err[:, 1].std() / (0.5 * DEG) - 1) < 0.05
    assert abs(err[:, 2].std() / 0.05 - 1) < 0.05
    assert abs(err[:, 1].mean()) < 0.05 * 0.5 * DEG and abs(err[:, 2].mean()) < 0.05 * 0.05


def test_noise_is_white_normal_and_independent_between_sources() -> None:
    p = noisy(seed=3)
    a, b = env.noise(p, sensors.SOURCE_HEADING, 200_000), env.noise(p, sensors.SOURCE_SPEED,
                                                                    200_000)
    assert abs(np.corrcoef(a, b)[0, 1]) < 0.01
    assert abs(np.corrcoef(a[:-1], a[1:])[0, 1]) < 0.01
    assert abs(np.mean(a**4) - 3) < 0.1  # normal kurtosis
    assert np.array_equal(a[1000:1100], env.noise(p, sensors.SOURCE_HEADING, 100, first=1000))


def test_switching_other_sources_leaves_a_noise_realisation_unchanged() -> None:
    only_heading = measured(noisy(heading_noise=1.0, seed=4), 2000)[:, 0]
    everything = uph.params.load("physical", {
        "sensors.heading_noise": 1.0, "sensors.seed": 4, "sensors.yaw_rate_noise": 0.3,
        "sensors.speed_noise": 0.1, "environment.wind_speed": 7.0, "environment.gust": 0.2,
        **SEA})
    assert np.array_equal(only_heading, measured(everything, 2000)[:, 0])
    assert not np.array_equal(only_heading, measured(noisy(heading_noise=1.0, seed=5), 2000)[:, 0])


def test_perfect_sensors_return_the_true_state_exactly() -> None:
    m = measured(uph.params.load("physical"), 50)
    assert np.array_equal(m, np.tile([0.3, -0.1, 5.0], (50, 1)))


def test_counter_hash_is_the_same_compiled_and_in_python() -> None:
    normal = getattr(sensors.standard_normal, "py_func", sensors.standard_normal)
    bits = getattr(sensors.counter_bits, "py_func", sensors.counter_bits)
    for tick in (0, 1, 12345, 2**33 + 7):
        assert normal(9, 2, tick) == sensors.standard_normal(9, 2, tick)
        assert bits(9, 2, 2 * tick) == sensors.counter_bits(9, 2, 2 * tick)


# ------------------------------------------------------------------------- parameter checks


@pytest.mark.parametrize(("overrides", "key"), [
    ({"environment.wave_Hs": -0.1}, "environment.wave_Hs"),
    ({"environment.wave_Hs": 0.1}, "environment.wave_Tp"),
    ({"environment.wave_Hs": 0.1, "environment.wave_Tp": 0.0}, "environment.wave_Tp"),
    ({"environment.wave_gamma": 0.9}, "environment.wave_gamma"),
    ({**SEA, "environment.wave_components": 12}, "environment.wave_components"),
    ({"environment.wave_components": 32.5}, "environment.wave_components"),
    ({"environment.current_speed": -1.0}, "environment.current_speed"),
    ({"environment.wind_speed": -1.0}, "environment.wind_speed"),
    ({"environment.gust": -0.1}, "environment.gust"),
    ({"environment.seed": 1.5}, "environment.seed"),
    ({"environment.seed": -1}, "environment.seed"),
    ({"sensors.seed": 0.25}, "sensors.seed"),
    ({"sensors.heading_noise": -1.0}, "sensors.heading_noise"),
    ({"sensors.speed_noise": -0.1}, "sensors.speed_noise"),
])
def test_bad_environment_parameters_are_one_line_errors(overrides: dict, key: str) -> None:
    with pytest.raises(ParameterError) as info:
        uph.params.load("physical", overrides)
    message = str(info.value)
    assert key in message and ("allowed range" in message or "integer in" in message)
    assert "\n" not in message


def test_environment_defaults_are_all_off() -> None:
    for name in ("paper", "physical"):
        p = uph.params.load(name)
        e, s = p.environment, p.sensors
        assert (e.wave_Hs, e.current_speed, e.wind_speed, e.gust) == (0.0, 0.0, 0.0, 0.0)
        assert (s.heading_noise, s.yaw_rate_noise, s.speed_noise, s.heading_bias) == (0,) * 4
        assert p.get("environment.wave_components") == 32.0
    p = uph.params.load("physical", {"environment.wave_dir": 180.0, "sensors.heading_bias": 1.0})
    assert p.environment.wave_dir == pytest.approx(math.pi)
    assert p.sensors.heading_bias == pytest.approx(DEG)


def test_a_complete_file_from_before_the_environment_loads_calm(tmp_path) -> None:  # type: ignore[no-untyped-def]
    # a standalone parameter file without [environment] / [sensors] (no base) still loads
    import tomllib
    from importlib import resources

    text = (resources.files("uph.params") / "data" / "paper.toml").read_text(encoding="utf-8")
    old = text.split("\n[environment]")[0]
    assert "[environment]" not in old and "[sensors]" not in old
    assert "environment" in tomllib.loads(text) and "environment" not in tomllib.loads(old)
    path = tmp_path / "old.toml"
    path.write_text(old, encoding="utf-8")
    p = uph.params.load(path)
    assert p.environment == uph.params.load("paper").environment
    assert p.sensors == uph.params.load("paper").sensors
