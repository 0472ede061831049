"""Tests of uph.analysis.metrics against closed forms."""

from __future__ import annotations

import json
import math

import numpy as np
import pytest
import xarray as xr
from hypothesis import given, settings
from hypothesis import strategies as st
from hypothesis.extra.numpy import arrays

import uph.analysis as analysis
from uph.analysis import iae, itae, max_abs, metrics, overshoot, settling_time
from uph.units import DEG, KNOT

LN50 = math.log(50.0)

CONTRACT_KEYS = {
    "scenario", "controller", "model", "dt_s", "duration_s",
    "heading", "surge", "rudder", "thrust", "prescribed_bound",
}
HEADING_KEYS = {"itae_deg_s", "iae_deg_s", "max_abs_error_deg", "settling_time_s", "overshoot_deg"}
SURGE_KEYS = {"itae_kn_s", "max_abs_error_kn", "settling_time_s"}
RUDDER_KEYS = {"max_abs_deg", "max_rate_deg_s"}
THRUST_KEYS = {"max_abs_n"}
BOUND_KEYS = {"max_abs_error_over_rho"}
HEADING_EXTENSIONS = {"final_abs_error_deg"}
SURGE_EXTENSIONS = {"settling_times_s"}
RUDDER_EXTENSIONS = {"total_variation_deg", "rms_rate_deg_s"}


# ------------------------------------------------------------------ array functions


def test_exports():
    assert set(analysis.__all__) >= {"metrics", "itae", "iae", "settling_time", "overshoot",
                                     "max_abs"}


@pytest.mark.parametrize("T", [1.0, 5.0, 20.0])
def test_itae_iae_of_exponential(T):
    t = np.linspace(0.0, T, 200_001)
    e = np.exp(-t)
    assert itae(t, e) == pytest.approx(1.0 - (T + 1.0) * math.exp(-T), rel=1e-8)
    assert iae(t, e) == pytest.approx(1.0 - math.exp(-T), rel=1e-8)
    # |e| is used: the sign of the error does not matter
    assert itae(t, -e) == pytest.approx(itae(t, e))
    assert iae(t, -e) == pytest.approx(iae(t, e))


def test_integrals_return_plain_floats_and_single_sample_is_zero():
    assert type(itae([0.0, 1.0], [1.0, 1.0])) is float
    assert itae([0.0, 1.0], [1.0, 1.0]) == pytest.approx(0.5)
    assert iae([0.0, 2.0], [1.0, 1.0]) == pytest.approx(2.0)
    assert itae([0.0], [3.0]) == 0.0
    assert iae([0.0], [3.0]) == 0.0


def test_max_abs():
    assert max_abs([1.0, -3.0, 2.0]) == 3.0
    assert type(max_abs(np.array([1.0]))) is float
    with pytest.raises(ValueError):
        max_abs([])


@pytest.mark.parametrize(
    ("t", "e"),
    [
        ([0.0, 1.0, 2.0], [1.0, 2.0]),  # length mismatch
        ([0.0, 2.0, 1.0], [1.0, 2.0, 3.0]),  # not increasing
        ([[0.0, 1.0]], [[1.0, 2.0]]),  # not 1-D
        ([], []),  # empty
    ],
)
def test_bad_inputs_raise(t, e):
    with pytest.raises(ValueError):
        itae(t, e)
    with pytest.raises(ValueError):
        settling_time(t, e, 0.1)


def test_settling_of_exponential_is_ln50():
    t = np.linspace(0.0, 10.0, 10_001)
    assert settling_time(t, np.exp(-t), 0.02) == pytest.approx(LN50, abs=1e-3)
    # coarse sampling still accurate thanks to the interpolation
    tc = np.linspace(0.0, 10.0, 101)
    assert settling_time(tc, np.exp(-tc), 0.02) == pytest.approx(LN50, abs=1e-3)
    # negative errors settle the same way
    assert settling_time(t, -np.exp(-t), 0.02) == pytest.approx(LN50, abs=1e-3)


def test_settling_interpolates_linearly_between_samples():
    t = np.array([0.0, 0.3, 0.6, 0.9, 1.2])
    e = np.maximum(1.0 - t, 0.0)  # crosses 0.25 at t = 0.75, between samples
    assert settling_time(t, e, 0.25) == pytest.approx(0.75, abs=1e-12)
    # crossing through zero: interpolate the signed error to the edge it crosses
    st_ = settling_time([0.0, 1.0, 2.0], [1.0, -0.01, 0.0], 0.02)
    assert st_ == pytest.approx((1.0 - 0.02) / (1.0 + 0.01), abs=1e-12)


def test_settling_none_when_still_outside_at_the_end():
    t = np.linspace(0.0, 3.0, 3001)  # exp(-3) = 0.0498 > 0.02
    assert settling_time(t, np.exp(-t), 0.02) is None


def test_settling_zero_when_never_outside_and_nan_is_outside():
    t = np.linspace(0.0, 1.0, 11)
    assert settling_time(t, np.full_like(t, 0.01), 0.02) == 0.0
    e = np.zeros_like(t)
    e[-1] = np.nan
    assert settling_time(t, e, 0.02) is None


def test_settling_window_measured_from_t0():
    t = np.linspace(0.0, 10.0, 10_001)
    e = np.where(t < 5.0, np.exp(-2.0 * t), np.exp(-(t - 5.0)))
    # window [0, 5): exp(-2t) -> ln(50)/2; the step at 5 s is excluded
    assert settling_time(t, e, 0.02, t0=0.0, t1=5.0) == pytest.approx(LN50 / 2, abs=1e-3)
    # window [5, end): measured from 5 s
    assert settling_time(t, e, 0.02, t0=5.0) == pytest.approx(LN50, abs=1e-3)
    # a window that ends before the error settles is not settled
    assert settling_time(t, e, 0.02, t0=5.0, t1=8.0) is None


def test_settling_rejects_bad_band_and_empty_window():
    t = np.linspace(0.0, 1.0, 11)
    with pytest.raises(ValueError):
        settling_time(t, t, -0.1)
    with pytest.raises(ValueError):
        settling_time(t, t, float("nan"))
    with pytest.raises(ValueError):
        settling_time(t, t, 0.1, t0=2.0)


def second_order_step(t, zeta, wn):
    wd = wn * math.sqrt(1.0 - zeta**2)
    return 1.0 - np.exp(-zeta * wn * t) * (
        np.cos(wd * t) + zeta / math.sqrt(1.0 - zeta**2) * np.sin(wd * t)
    )


@pytest.mark.parametrize("zeta", [0.1, 0.3, 0.7])
def test_overshoot_of_second_order_step(zeta):
    t = np.linspace(0.0, 30.0, 300_001)
    y = second_order_step(t, zeta, 2.0)
    expected = math.exp(-math.pi * zeta / math.sqrt(1.0 - zeta**2))
    assert overshoot(t, y, 1.0, 0.0) == pytest.approx(expected, rel=1e-6)
    # a downward step of the mirrored response has the same overshoot
    assert overshoot(t, -y, -1.0, 0.0) == pytest.approx(expected, rel=1e-6)
    # in the units of y
    assert overshoot(t, 30.0 * y, 30.0, 0.0) == pytest.approx(30.0 * expected, rel=1e-6)


def test_overshoot_zero_for_monotone_and_none_without_step():
    t = np.linspace(0.0, 10.0, 101)
    assert overshoot(t, 1.0 - np.exp(-t), 1.0, 0.0) == 0.0
    assert overshoot(t, np.ones_like(t), 1.0, 1.0) is None


# ------------------------------------------------------------------------ hypothesis

errors_strategy = arrays(
    np.float64,
    st.integers(2, 60),
    elements=st.floats(-1e3, 1e3, allow_nan=False, allow_infinity=False),
)


@settings(max_examples=200, deadline=None)
@given(e=errors_strategy, T=st.floats(0.01, 1e3), k=st.floats(-100.0, 100.0))
def test_itae_properties(e, T, k):
    t = np.linspace(0.0, T, e.size)
    j = itae(t, e)
    assert j >= 0.0
    assert j <= T * iae(t, e) * (1.0 + 1e-12) + 1e-12
    assert itae(t, k * e) == pytest.approx(abs(k) * j, rel=1e-9, abs=1e-9)


# --------------------------------------------------------------------------- Dataset

T_END = 20.0
DT = 1e-3
E0_DEG = 30.0
RHO0, RHO_SS, A_R = 30.0 * DEG, 10.0 * DEG, 0.5
STEP_TIMES = [0.0, 5.0, 10.0, 15.0]
STEP_SIZES_KN = [10.0, 5.0, 5.0, 5.0]
STEP_RATES = [1.0, 2.0, 4.0, 1.5]  # surge error decay rate of each step [1/s]


def make_dataset(
    *,
    kind="step",
    size_rad=E0_DEG * DEG,
    psi_response=None,
    rates=STEP_RATES,
    with_rate=True,
):
    """A synthetic run with closed-form metrics.

    heading_error = 30 deg exp(-t); surge error of step i = size_i exp(-a_i (t - t_i)).
    """
    t = np.arange(int(round(T_END / DT)) + 1) * DT
    psi_ref = np.full_like(t, E0_DEG * DEG)
    if psi_response is None:
        e_psi = E0_DEG * DEG * np.exp(-t)
        psi = psi_ref - e_psi
    else:
        psi = psi_response(t)
        e_psi = psi_ref - psi
    rho = (RHO0 - RHO_SS) * np.exp(-A_R * t) + RHO_SS

    e_u = np.zeros_like(t)
    u_ref = np.zeros_like(t)
    level = 0.0
    for i, (t_i, size_kn, a) in enumerate(zip(STEP_TIMES, STEP_SIZES_KN, rates, strict=True)):
        t_next = STEP_TIMES[i + 1] if i + 1 < len(STEP_TIMES) else np.inf
        seg = (t >= t_i) & (t < t_next)
        level += size_kn * KNOT
        u_ref[seg] = level
        e_u[seg] = size_kn * KNOT * np.exp(-a * (t[seg] - t_i))
    u = u_ref - e_u

    delta = 10.0 * DEG * np.sin(t)
    data = {
        "u": u, "u_ref": u_ref, "surge_error": e_u,
        "psi": psi, "psi_ref": psi_ref, "heading_error": e_psi,
        "theta": np.zeros_like(t), "q": np.zeros_like(t), "r": np.zeros_like(t),
        "delta": delta, "delta_cmd": delta,
        "thrust": 200.0 - 700.0 * np.exp(-t),  # max |thrust| = 500 N at t = 0
        "sigma_u": np.zeros_like(t), "sigma_r": np.zeros_like(t), "rho": rho,
    }
    if with_rate:
        data["delta_rate"] = 10.0 * DEG * np.cos(t)
    ds = xr.Dataset({k: ("time", v) for k, v in data.items()}, coords={"time": t})
    ds.attrs.update(
        scenario="synthetic", controller="pptsmc-2nd", model="paper",
        dt_s=DT, duration_s=T_END,
        heading_reference_size_rad=size_rad, heading_reference_kind=kind,
        surge_step_times_s=json.dumps(STEP_TIMES),
        surge_step_sizes_ms=json.dumps([s * KNOT for s in STEP_SIZES_KN]),
    )
    return ds


def surge_itae_kn_s(rates):
    total = 0.0
    for i, (t_i, s, a) in enumerate(zip(STEP_TIMES, STEP_SIZES_KN, rates, strict=True)):
        L = (STEP_TIMES[i + 1] if i + 1 < len(STEP_TIMES) else T_END) - t_i
        decay = math.exp(-a * L)
        total += s * (t_i * (1 - decay) / a + (1 - (1 + a * L) * decay) / a**2)
    return total


def walk_floats(obj):
    if isinstance(obj, dict):
        for v in obj.values():
            yield from walk_floats(v)
    elif isinstance(obj, list):
        for v in obj:
            yield from walk_floats(v)
    elif isinstance(obj, float):
        yield obj


def test_metrics_keys_match_the_contract():
    m = metrics(make_dataset())
    assert set(m) == CONTRACT_KEYS
    assert set(m["heading"]) == HEADING_KEYS | HEADING_EXTENSIONS
    assert set(m["surge"]) == SURGE_KEYS | SURGE_EXTENSIONS
    assert set(m["rudder"]) == RUDDER_KEYS | RUDDER_EXTENSIONS
    assert set(m["thrust"]) == THRUST_KEYS
    assert set(m["prescribed_bound"]) == BOUND_KEYS
    assert (m["scenario"], m["controller"], m["model"]) == ("synthetic", "pptsmc-2nd", "paper")
    assert m["dt_s"] == DT and m["duration_s"] == T_END


def test_metrics_closed_form_values():
    m = metrics(make_dataset())
    h = m["heading"]
    assert h["itae_deg_s"] == pytest.approx(E0_DEG * (1 - (T_END + 1) * math.exp(-T_END)),
                                            rel=1e-5)
    assert h["iae_deg_s"] == pytest.approx(E0_DEG * (1 - math.exp(-T_END)), rel=1e-5)
    assert h["max_abs_error_deg"] == pytest.approx(E0_DEG, rel=1e-6)
    assert h["settling_time_s"] == pytest.approx(LN50, abs=1e-3)
    assert h["overshoot_deg"] == 0.0  # exponential approach from below
    assert h["final_abs_error_deg"] == pytest.approx(E0_DEG * math.exp(-T_END), rel=1e-5)

    s = m["surge"]
    assert s["itae_kn_s"] == pytest.approx(surge_itae_kn_s(STEP_RATES), rel=2e-3)
    assert s["max_abs_error_kn"] == pytest.approx(max(STEP_SIZES_KN), rel=1e-6)
    expected_steps = [LN50 / a for a in STEP_RATES]
    assert s["settling_times_s"] == pytest.approx(expected_steps, abs=1e-3)
    assert s["settling_time_s"] == pytest.approx(max(expected_steps), abs=1e-3)

    assert m["rudder"]["max_abs_deg"] == pytest.approx(10.0, rel=1e-5)
    assert m["rudder"]["max_rate_deg_s"] == pytest.approx(10.0, rel=1e-6)
    assert m["thrust"]["max_abs_n"] == pytest.approx(500.0, rel=1e-6)
    # |e|/rho = 30 e^-t / (20 e^-t/2 + 10) is largest (= 1) at t = 0
    assert m["prescribed_bound"]["max_abs_error_over_rho"] == pytest.approx(1.0, rel=1e-6)


def test_metrics_prescribed_bound_exceeded():
    # a constant 15 deg error against the funnel: 15/10 = 1.5 at the end
    ds = make_dataset()
    ds["heading_error"] = ("time", np.full(ds.sizes["time"], 15.0 * DEG))
    m = metrics(ds)
    expected = 15.0 / ((30.0 - 10.0) * math.exp(-A_R * T_END) + 10.0)
    assert m["prescribed_bound"]["max_abs_error_over_rho"] == pytest.approx(expected, rel=1e-5)


def test_metrics_floats_are_plain_rounded_and_json_round_trips():
    m = metrics(make_dataset())
    floats = list(walk_floats(m))
    assert floats
    for x in floats:
        assert type(x) is float
        assert x == float(f"{x:.6g}")
    assert json.loads(json.dumps(m, allow_nan=False)) == m


def test_metrics_heading_overshoot_in_degrees():
    zeta, wn = 0.3, 2.0
    ds = make_dataset(psi_response=lambda t: E0_DEG * DEG * second_order_step(t, zeta, wn))
    m = metrics(ds)
    expected = E0_DEG * math.exp(-math.pi * zeta / math.sqrt(1 - zeta**2))
    assert m["heading"]["overshoot_deg"] == pytest.approx(expected, rel=1e-5)
    assert m["heading"]["max_abs_error_deg"] == pytest.approx(E0_DEG, rel=1e-6)


def test_metrics_unsettled_surge_step_gives_none():
    rates = [1.0, 0.5, 4.0, 1.5]  # step 2: ln(50)/0.5 = 7.8 s > the 5 s it has
    m = metrics(make_dataset(rates=rates))
    steps = m["surge"]["settling_times_s"]
    assert steps[1] is None
    assert steps[0] == pytest.approx(LN50, abs=1e-3)
    assert steps[2] == pytest.approx(LN50 / 4, abs=1e-3)
    assert m["surge"]["settling_time_s"] is None
    json.dumps(m, allow_nan=False)


def test_metrics_no_surge_steps():
    ds = make_dataset()
    ds.attrs.update(surge_step_times_s="[]", surge_step_sizes_ms="[]")
    m = metrics(ds)
    assert m["surge"]["settling_time_s"] is None
    assert m["surge"]["settling_times_s"] == []


def test_metrics_mismatched_surge_steps_raise():
    ds = make_dataset()
    ds.attrs["surge_step_sizes_ms"] = "[1.0]"
    with pytest.raises(ValueError, match="surge_step"):
        metrics(ds)


@pytest.mark.parametrize(("kind", "size"), [("none", 0.0), ("step", 0.0), ("sine", 30 * DEG)])
def test_metrics_heading_without_step(kind, size):
    m = metrics(make_dataset(kind=kind, size_rad=size))
    assert m["heading"]["overshoot_deg"] is None
    assert m["heading"]["settling_time_s"] is None  # the contract: null where no step
    # the integrals do not depend on the reference kind
    assert m["heading"]["itae_deg_s"] == pytest.approx(E0_DEG, rel=1e-5)


def test_metrics_rudder_rate_from_position_when_rate_missing():
    m = metrics(make_dataset(with_rate=False))
    assert m["rudder"]["max_rate_deg_s"] == pytest.approx(10.0, rel=1e-3)


def test_metrics_survives_netcdf_round_trip(tmp_path):
    ds = make_dataset()
    path = tmp_path / "run.nc"
    try:
        ds.to_netcdf(path)
    except (ValueError, ImportError) as exc:  # no netCDF backend installed
        pytest.skip(f"no netCDF backend: {exc}")
    with xr.open_dataset(path) as loaded:
        assert metrics(loaded.load()) == metrics(ds)


@settings(max_examples=200, deadline=None)
@given(st.floats(-50.0, 50.0))
def test_metrics_and_controllers_wrap_angles_alike(a):
    from uph.analysis.metrics import _wrap
    from uph.control.autopilot import wrap_angle

    w = float(_wrap(np.array([a]))[0])
    assert -math.pi < w <= math.pi
    assert w == pytest.approx(wrap_angle(a), abs=1e-12)
    assert math.sin(w) == pytest.approx(math.sin(a), abs=1e-9)


# ------------------------------------------------------------- rudder effort, schema


def test_rudder_effort_closed_form():
    # delta = 10 deg sin t, rate = 10 deg cos t on [0, 20] s
    m = metrics(make_dataset())["rudder"]
    T = T_END  # TV = 10 deg * integral of |cos t|: 2 per half period, 6 of them, then sin
    assert 6.0 * math.pi < T < 6.5 * math.pi
    assert m["total_variation_deg"] == pytest.approx(10.0 * (12.0 + math.sin(T)), rel=1e-5)
    rms_exact = 10.0 * math.sqrt(0.5 + math.sin(2.0 * T) / (4.0 * T))
    assert m["rms_rate_deg_s"] == pytest.approx(rms_exact, rel=1e-5)


def test_rudder_rms_rate_from_position_when_rate_missing():
    with_rate = metrics(make_dataset())["rudder"]
    without = metrics(make_dataset(with_rate=False))["rudder"]
    assert without["rms_rate_deg_s"] == pytest.approx(with_rate["rms_rate_deg_s"], rel=1e-3)
    assert without["total_variation_deg"] == with_rate["total_variation_deg"]


@given(arrays(np.float64, st.integers(2, 50), elements=st.floats(-1.0, 1.0)))
def test_total_variation_properties(x):
    tv = analysis.total_variation(x)
    assert tv >= abs(x[-1] - x[0]) - 1e-12  # never less than the net change
    assert analysis.total_variation(x[::-1]) == pytest.approx(tv)
    assert analysis.total_variation(2.0 * x + 3.0) == pytest.approx(2.0 * tv)


def test_metrics_of_a_minimal_dataset_says_what_it_cannot():
    t = np.linspace(0.0, 10.0, 1001)
    ds = xr.Dataset({"psi": ("time", 0.5 * (1 - np.exp(-t))),
                     "psi_ref": ("time", np.full_like(t, 0.5))}, coords={"time": t})
    with pytest.warns(UserWarning) as record:
        m = metrics(ds)
    assert len(record) == 1
    text = str(record[0].message)
    assert "\n" not in text and "surge (u, u_ref)" in text and "rudder (delta)" in text
    assert m["heading"]["itae_deg_s"] == pytest.approx(
        0.5 / DEG * (1.0 - 11.0 * math.exp(-10.0)), rel=1e-4)
    assert m["surge"]["itae_kn_s"] is None and m["rudder"]["total_variation_deg"] is None
    assert m["thrust"]["max_abs_n"] is None
    assert m["prescribed_bound"]["max_abs_error_over_rho"] is None
    json.dumps(m)  # nulls, not NaN


def test_metrics_wraps_the_error_it_computes_itself():
    t = np.linspace(0.0, 1.0, 11)
    ds = xr.Dataset({"psi": ("time", np.full_like(t, math.pi - 0.01)),
                     "psi_ref": ("time", np.full_like(t, -math.pi + 0.01)),
                     "u": ("time", np.ones_like(t)), "u_ref": ("time", np.ones_like(t)),
                     "delta": ("time", np.zeros_like(t)), "thrust": ("time", np.zeros_like(t)),
                     "rho": ("time", np.ones_like(t))}, coords={"time": t})
    m = metrics(ds)
    assert m["heading"]["max_abs_error_deg"] == pytest.approx(0.02 / DEG, rel=1e-5)


def test_metrics_without_a_core_variable_is_one_line():
    from uph.errors import ParameterError

    ds = xr.Dataset({"psi": ("time", np.zeros(3))}, coords={"time": [0.0, 1.0, 2.0]})
    with pytest.raises(ParameterError, match="lacks psi_ref") as exc:
        metrics(ds)
    assert "\n" not in str(exc.value)


def test_one_schema_for_every_metrics_path():
    from uph.analysis import metrics_from_summary
    from uph.analysis.runmetrics import FIELDS, STUDY_COLUMNS, UNITS, RunMetrics
    from uph.sim import simulate_summary

    a = metrics(make_dataset())
    b = metrics_from_summary(simulate_summary("paper-step", controller="tsmc-2nd",
                                              duration=1.0))

    def shape(d):
        return {k: sorted(v) if isinstance(v, dict) else None for k, v in d.items()}

    assert shape(a) == shape(b)
    assert RunMetrics.from_dict(a).to_dict() == a
    assert {(f.group, f.key) for f in FIELDS} == {
        (g, k) for g, v in a.items() if isinstance(v, dict) for k in v} - {
        ("surge", "settling_times_s")}
    assert all(UNITS[f.name] for f in FIELDS)
    row = RunMetrics.from_dict(a).row()
    assert tuple(row) == STUDY_COLUMNS
    assert row["heading_itae_deg_s"] == a["heading"]["itae_deg_s"]
