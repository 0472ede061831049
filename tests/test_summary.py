"""In-loop metrics (no trajectory kept) agree with the metrics of the logged Dataset."""

from __future__ import annotations

import pytest

import uph
from uph.analysis import metrics, metrics_from_summary
from uph.sim import simulate_summary

CASES = [("paper-porpoising", "pptsmc-2nd", "paper"), ("paper-step", "tsmc-2nd", "physical"),
         ("paper-sine", "ptsmc-2nd", "paper")]


@pytest.mark.parametrize(("scenario", "controller", "model"), CASES)
def test_summary_metrics_match_dataset_metrics(scenario, controller, model):
    ds = uph.simulate(scenario, controller=controller, model=model, log_rate_hz=1000.0)
    a = metrics(ds)
    b = metrics_from_summary(simulate_summary(scenario, controller=controller, model=model))
    assert set(a) == set(b)
    for group in ("heading", "surge", "rudder", "thrust", "prescribed_bound"):
        assert set(a[group]) == set(b[group])
    close = dict(rel=5e-3, abs=1e-6)
    assert b["heading"]["itae_deg_s"] == pytest.approx(a["heading"]["itae_deg_s"], **close)
    assert b["heading"]["iae_deg_s"] == pytest.approx(a["heading"]["iae_deg_s"], **close)
    assert b["heading"]["max_abs_error_deg"] == pytest.approx(a["heading"]["max_abs_error_deg"],
                                                              **close)
    assert b["surge"]["itae_kn_s"] == pytest.approx(a["surge"]["itae_kn_s"], **close)
    assert b["surge"]["max_abs_error_kn"] == pytest.approx(a["surge"]["max_abs_error_kn"], **close)
    assert b["rudder"]["max_abs_deg"] == pytest.approx(a["rudder"]["max_abs_deg"], **close)
    assert b["rudder"]["max_rate_deg_s"] == pytest.approx(a["rudder"]["max_rate_deg_s"], **close)
    assert b["thrust"]["max_abs_n"] == pytest.approx(a["thrust"]["max_abs_n"], **close)
    assert b["prescribed_bound"]["max_abs_error_over_rho"] == pytest.approx(
        a["prescribed_bound"]["max_abs_error_over_rho"], **close)
    # settling: the sampled and the interpolated crossing differ by at most one log step
    for x, y in ((a["heading"]["settling_time_s"], b["heading"]["settling_time_s"]),
                 *zip(a["surge"]["settling_times_s"], b["surge"]["settling_times_s"],
                      strict=True)):
        assert (x is None) == (y is None)
        if x is not None:
            assert y == pytest.approx(x, abs=2e-3)


def test_summary_keeps_no_trajectory():
    s = simulate_summary("paper-porpoising", controller="pptsmc-2nd")
    assert set(s) == {"attrs", "acc", "surge_steps"}
    assert len(s["surge_steps"]) == 4


def test_rudder_effort_is_taken_at_every_integration_step():
    """The rudder's metrics come from the loop (every step), not from the logged samples:
    P&PTSMC_2nd's rudder chatters at the 1 kHz tick on `physical`, which 100 Hz samples
    alias (docs/model.md Sec. 8, "Rudder effort")."""
    from uph.analysis import total_variation
    from uph.units import DEG

    full = uph.simulate("paper-step", "pptsmc-2nd", model="physical", duration=20.0,
                        log_rate_hz=1000.0)
    logged = uph.simulate("paper-step", "pptsmc-2nd", model="physical", duration=20.0)
    tv_steps = total_variation(full["delta"].values.astype(float)) / DEG
    tv_samples = total_variation(logged["delta"].values.astype(float)) / DEG
    assert tv_samples < 0.5 * tv_steps  # what the 100 Hz samples miss
    for ds in (full, logged):
        r = metrics(ds)["rudder"]
        assert r["total_variation_deg"] == pytest.approx(tv_steps, rel=1e-5)
        assert r["max_abs_deg"] == pytest.approx(
            float(abs(full["delta"].values.astype(float)).max()) / DEG, rel=1e-5)
    s = metrics_from_summary(simulate_summary("paper-step", "pptsmc-2nd", model="physical",
                                              duration=20.0))["rudder"]
    assert s == metrics(logged)["rudder"]
    # a time slice no longer spans the loop's interval: its own samples are used
    part = logged.sel(time=slice(0.0, 10.0))
    assert metrics(part)["rudder"]["total_variation_deg"] == pytest.approx(
        total_variation(part["delta"].values.astype(float)) / DEG, rel=1e-5)
