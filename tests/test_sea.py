"""The sea acting through the plant (issue 12): waves, current, wind and sensors in runs."""

from __future__ import annotations

import numpy as np
import pytest

import uph
from uph.cli import main
from uph.scenarios.registry import Scenario
from uph.units import DEG, KNOT

STRAIGHT = Scenario("straight-10kn", 1, "10 kn, heading 0 held, 20 s", duration_s=20.0,
                    surge_steps=((0.0, 10.0 * KNOT),), u0=10.0 * KNOT)
SINE = Scenario("sine-10kn", 1, "10 kn, sine heading, 30 s", duration_s=30.0,
                surge_steps=((0.0, 10.0 * KNOT),), heading_sine=(30.0 * DEG, 0.157),
                u0=10.0 * KNOT)
ZERO = {"environment.wave_Hs": 0.0, "environment.wave_Tp": 0.0, "environment.wave_dir": 0.0,
        "environment.current_speed": 0.0, "environment.current_dir": 0.0,
        "environment.wind_speed": 0.0, "environment.wind_dir": 0.0, "environment.gust": 0.0,
        "environment.seed": 0, "sensors.heading_noise": 0.0, "sensors.yaw_rate_noise": 0.0,
        "sensors.speed_noise": 0.0, "sensors.heading_bias": 0.0, "sensors.seed": 0}
SEA = {"environment.wave_Hs": 0.02, "environment.wave_Tp": 2.0, "environment.wave_dir": 180.0}
ALL = {**SEA, "environment.current_speed": 0.3, "environment.current_dir": 90.0,
       "environment.wind_speed": 6.0, "environment.wind_dir": 270.0, "environment.gust": 0.15,
       "sensors.heading_noise": 0.5, "sensors.yaw_rate_noise": 0.2, "sensors.speed_noise": 0.05}


def _run(overrides: dict, model: str = "physical", sc: Scenario = SINE, **kw):  # type: ignore[no-untyped-def]
    return uph.simulate(sc, "pptsmc-2nd", model=model, overrides=overrides, **kw)


@pytest.mark.parametrize("model", ["paper", "physical"])
def test_all_sources_explicitly_off_is_the_calm_run(model: str) -> None:
    a, b = _run({}, model), _run(ZERO, model)
    for name in ("eta", "nu", "delta", "thrust"):
        assert np.array_equal(a[name].values, b[name].values), name
    assert "environment" not in b.attrs and "wave_elevation" not in b


@pytest.mark.parametrize("model", ["paper", "physical"])
def test_a_uniform_current_shifts_the_track_by_vc_t_and_nothing_else(model: str) -> None:
    vc = 0.5
    calm = _run({}, model, STRAIGHT)
    cur = _run({"environment.current_speed": vc, "environment.current_dir": 90.0}, model,
               STRAIGHT)
    # the water-relative motion (and so the controller's view) is the calm run's
    for name in ("nu", "delta", "thrust", "psi"):
        assert np.array_equal(calm[name].values, cur[name].values), name
    t = cur.time.values
    dy = cur.eta.values[:, 1] - calm.eta.values[:, 1]
    np.testing.assert_allclose(dy[1:], vc * t[1:], rtol=1e-6)
    np.testing.assert_allclose(cur.eta.values[:, 0], calm.eta.values[:, 0], rtol=0, atol=1e-9)
    assert cur.attrs["environment"] == "current"


def test_same_seed_same_sea_other_seed_other_sea() -> None:
    a = _run({**SEA, "environment.seed": 3}, duration=10.0)
    b = _run({**SEA, "environment.seed": 3}, duration=10.0)
    c = _run({**SEA, "environment.seed": 4}, duration=10.0)
    assert np.array_equal(a.eta.values, b.eta.values)
    assert np.array_equal(a.wave_elevation.values, b.wave_elevation.values)
    assert not np.allclose(a.eta.values[:, 4], c.eta.values[:, 4])


def test_waves_move_the_boat_and_the_elevation_at_the_boat_is_logged() -> None:
    calm = _run({}, duration=20.0)
    sea = _run(SEA, duration=20.0)
    assert sea.attrs["environment"] == "waves"
    assert 0.0 < sea.attrs["wave_Hs_kept_m"] <= 0.02
    z = sea.wave_elevation.values[200:]
    assert 0.5 * sea.attrs["wave_Hs_kept_m"] < 4.0 * z.std() < 1.5 * sea.attrs["wave_Hs_kept_m"]
    # heave and pitch respond (calm: steady); the heading error grows but stays bounded
    assert sea.theta.values[200:].std() > 20 * calm.theta.values[200:].std()
    assert np.abs(sea.heading_error.values).max() < 5.0 * DEG


def test_paper_model_feels_waves_through_its_springs_and_dampers() -> None:
    calm = _run({}, "paper", duration=10.0)
    sea = _run(SEA, "paper", duration=10.0)
    assert sea.theta.values.std() > 0.001 * DEG
    assert calm.theta.values.std() == 0.0


def test_heading_noise_and_bias_in_a_long_run() -> None:
    sigma, bias = 0.8, 1.5
    ds = _run({"sensors.heading_noise": sigma, "sensors.heading_bias": bias}, "paper",
              STRAIGHT, duration=200.0)
    err = (ds.psi_measured.values - ds.psi.values) / DEG
    assert abs(err.mean() - bias) < 0.05 * bias
    assert abs(err.std() - sigma) < 0.05 * sigma
    assert {"psi_measured", "r_measured", "u_measured"} <= set(ds.data_vars)
    # the true state is kept: the controller acted on the measured heading
    assert abs(np.mean(ds.psi.values[5000:]) / DEG + bias) < 0.2 * bias


def test_switching_the_wind_on_leaves_the_noise_realisation_unchanged() -> None:
    noise = {"sensors.heading_noise": 0.5, "sensors.yaw_rate_noise": 0.3}
    a = _run(noise, "paper", duration=10.0)
    b = _run({**noise, "environment.wind_speed": 8.0, "environment.wind_dir": 270.0,
              "environment.gust": 0.15}, "paper", duration=10.0)
    assert not np.allclose(a.psi.values, b.psi.values)  # the wind moves the boat
    for m, true in (("psi_measured", "psi"), ("r_measured", "r")):
        np.testing.assert_allclose(a[m].values - a[true].values, b[m].values - b[true].values,
                                   rtol=0, atol=1e-12)


def test_crosswind_pushes_the_boat_downwind() -> None:
    calm = _run({}, "physical", STRAIGHT)
    wind = _run({"environment.wind_speed": 8.0, "environment.wind_dir": 270.0},
                "physical", STRAIGHT)
    assert wind.eta.values[-1, 1] < calm.eta.values[-1, 1] - 0.05  # drifts west (leeward)


def test_everything_on_runs_and_records_every_source() -> None:
    ds = _run(ALL, duration=10.0)
    assert ds.attrs["environment"] == "waves+current+wind+gusts+sensors"
    assert {"wave_elevation", "psi_measured", "r_measured", "u_measured"} <= set(ds.data_vars)
    assert ds.attrs["planing_regime"] in ("ok", "left")


def test_a_sea_the_planing_model_cannot_represent_is_reported() -> None:
    calm = _run({}, duration=20.0)
    sea = _run(SEA, duration=20.0)
    assert calm.attrs["planing_fraction_keel_beyond_hull"] == 0.0
    # the waves wet the keel beyond the bow at times: reported, not silently extrapolated
    assert sea.attrs["planing_fraction_keel_beyond_hull"] > 0.0
    assert sea.attrs["planing_fraction_trim_outside_savitsky"] > 0.0


@pytest.mark.parametrize("key, value", [
    ("environment.wave_Hs", "-0.1"), ("environment.wave_Tp", "0"),
    ("environment.wave_gamma", "0.5"), ("environment.wave_components", "8"),
    ("environment.seed", "1.5"), ("environment.current_speed", "-1"),
    ("environment.wind_speed", "-2"),
])
def test_bad_sea_input_exits_2_at_the_cli(key: str, value: str, tmp_path, capsys) -> None:  # type: ignore[no-untyped-def]
    out = tmp_path / "run.nc"
    sets = ["--set", f"{key}={value}"]
    if key != "environment.wave_Hs" and key.startswith("environment.wave"):
        sets += ["--set", "environment.wave_Hs=0.1"]
        if key != "environment.wave_Tp":
            sets += ["--set", "environment.wave_Tp=2"]
    assert main(["run", "paper-step", "--out", str(out), *sets]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and key.split(".")[1] in err[0]
    assert not out.exists()


def test_plot_shows_the_wave_elevation_and_the_measured_heading() -> None:
    from uph.report.runplots import plot_run

    ds = _run({**SEA, "sensors.heading_noise": 0.5}, duration=2.0)
    fig = plot_run(ds)
    titles = [ax.get_title(loc="left") for ax in fig.axes]
    assert "wave elevation at the boat (CG, positive up)" in titles
    labels = fig.axes[0].get_legend_handles_labels()[1]
    assert any(label.endswith("measured") for label in labels)
    calm = plot_run(_run({}, duration=2.0))
    assert len(calm.axes) == len(fig.axes) - 1
