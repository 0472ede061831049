"""`uph bench --json --quick`: every documented key is there and every measurement is positive.

No speed targets here: they live in the benchmark (``uph bench`` checks them and says which
are met), never in the unit tests.
"""

from __future__ import annotations

import contextlib
import io
import json
import math

import pytest

import uph.control
from uph import bench

CLOSED_LOOP_KEYS = {"steps", "loop_s", "steps_per_s", "simulate_s", "simulate_steps_per_s"}
SECTION_KEYS = {
    "machine": {"cpu_count", "load_average_1min", "platform", "python", "numba", "numpy"},
    "setup": {"scenario", "model", "dt_s", "log_rate_hz", "duration_s", "repetitions"},
    "plain_python": {"controller", "duration_s", "steps", "loop_s", "steps_per_s", "speedup"},
    "first_call": {"cold_s", "cold_process_s", "warm_s", "warm_process_s", "import_s"},
    "memory": {"duration_s", "baseline_rss_mb", "peak_rss_mb", "run_rss_mb", "logged_bytes",
               "logged_bytes_per_sim_s", "logged_mb_per_300s", "allocations_per_step"},
    "parallel": {"method", "workers", "runs", "duration_s", "steps_per_s_1_worker",
                 "steps_per_s_all_workers", "scaling"},
    "environment": {"scenario", "model", "controller", "steps", "wave_components",
                    "calm_steps_per_s", "sea_steps_per_s", "cost_ratio"},
    "physical": {"scenario", "model", "steps_per_s", "slowest", "slowest_steps_per_s",
                 "equilibrium_ms", "equilibrium_ms_max"},
}
HORIZON_KEYS = {"duration_s", "steps", "loop_s", "steps_per_s", "ns_per_step"}
BATCH_KEYS = {"runs", "workers", "wall_s", "s_per_run", "steps_per_s"}
TARGET_KEYS = {"id", "description", "unit", "relation", "limit", "measured", "met"}
TOP_KEYS = {"schema_version", "uph_version", "quick", *SECTION_KEYS, "closed_loop", "horizons",
            "batch", "reproduce", "targets", "all_targets_met", "gym",
            "user_controllers"}
GYM_KEYS = {"env_id", "control_rate_hz", "rk4_steps_per_env_step", "episode_s", "env_steps",
            "seconds", "env_steps_per_s"}


@pytest.fixture(scope="module")
def printed() -> tuple[int, str]:
    out = io.StringIO()
    with contextlib.redirect_stdout(out):
        code = bench.cli_main(json_output=True, quick=True)
    return code, out.getvalue()


@pytest.fixture(scope="module")
def results(printed) -> dict:
    return json.loads(printed[1])


def _positive(x) -> bool:
    return isinstance(x, int | float) and not isinstance(x, bool) and math.isfinite(x) and x > 0


def test_quick_run_exits_zero_and_prints_one_json_document(printed):
    code, text = printed
    assert code == 0
    assert isinstance(json.loads(text), dict)


def test_top_level_keys(results):
    assert set(results) == TOP_KEYS
    assert results["schema_version"] == bench.SCHEMA_VERSION
    assert results["quick"] is True


def test_physical_hull_section(results):
    """Every paper law timed on the planing hull, and the equilibrium at every speed."""
    ph = results["physical"]
    assert ph["model"] == "physical"
    assert set(ph["steps_per_s"]) == set(uph.control.PAPER_CONTROLLERS)
    assert ph["slowest_steps_per_s"] == min(ph["steps_per_s"].values())
    assert all(_positive(v) for v in ph["steps_per_s"].values())
    assert list(ph["equilibrium_ms"]) == [f"{kn:g}" for kn in bench.EQUILIBRIUM_SPEEDS_KN]
    assert ph["equilibrium_ms_max"] == max(ph["equilibrium_ms"].values())


def test_reproduce_timing_is_skipped_when_quick(results):
    assert results["reproduce"] == {"cold_s": None, "warm_s": None}
    met = {t["id"]: t["met"] for t in results["targets"]}
    assert met["reproduce_cold_s"] is None and met["reproduce_warm_s"] is None


def test_section_keys(results):
    for section, keys in SECTION_KEYS.items():
        assert set(results[section]) == keys, section
    assert set(results["closed_loop"]) == set(bench.CONTROLLERS)
    for c in bench.CONTROLLERS:
        assert set(results["closed_loop"][c]) == CLOSED_LOOP_KEYS
    assert [h["duration_s"] for h in results["horizons"]] == list(bench.QUICK.horizons_s)
    assert all(set(h) == HORIZON_KEYS for h in results["horizons"])
    assert len(results["batch"]) == len(bench.QUICK.batch_runs_per_worker)
    assert all(set(b) == BATCH_KEYS for b in results["batch"])


def test_measurements_are_positive(results):
    for c in bench.CONTROLLERS:
        assert all(_positive(v) for v in results["closed_loop"][c].values()), c
    for section in ("plain_python", "first_call", "parallel"):
        for k, v in results[section].items():
            if k not in ("controller", "method"):
                assert _positive(v), (section, k, v)
    for rows in (results["horizons"], results["batch"]):
        assert all(_positive(v) for row in rows for v in row.values())
    mem = results["memory"]
    for k in ("duration_s", "baseline_rss_mb", "peak_rss_mb", "logged_bytes",
              "logged_bytes_per_sim_s", "logged_mb_per_300s"):
        assert _positive(mem[k]), k
    assert mem["run_rss_mb"] >= 0.0
    assert mem["allocations_per_step"] is None or mem["allocations_per_step"] >= 0.0


def test_counts_are_consistent(results):
    setup = results["setup"]
    steps = round(setup["duration_s"] / setup["dt_s"])
    assert all(v["steps"] == steps for v in results["closed_loop"].values())
    for h in results["horizons"]:
        assert h["steps"] == round(h["duration_s"] / setup["dt_s"])
    py = results["plain_python"]
    assert py["steps"] == round(py["duration_s"] / setup["dt_s"])
    assert results["parallel"]["workers"] == results["machine"]["cpu_count"]


def test_every_target_is_reported(results):
    assert [t["id"] for t in results["targets"]] == [t.id for t in bench.TARGETS]
    for t in results["targets"]:
        assert set(t) == TARGET_KEYS
        assert t["met"] in (True, False, None)


def test_table_names_every_section_and_target(results):
    table = bench.format_table(results)
    for word in ("closed loop", "plain Python", "horizons", "first call", "memory",
                 "parallel", "batch", *bench.CONTROLLERS, *(t.id for t in bench.TARGETS)):
        assert word in table


def test_gym_section(results):
    pytest.importorskip("gymnasium")
    gym = results["gym"]
    assert set(gym) == GYM_KEYS and gym["rk4_steps_per_env_step"] == 20
    assert gym["env_steps"] == round(bench.QUICK.duration_s * gym["control_rate_hz"])
    assert _positive(gym["env_steps_per_s"])


def test_user_controller_figures(results):
    uc = results["user_controllers"]
    assert uc["python_ticks"] == round(uc["python_duration_s"] * 1000)  # ticks at 1 kHz
    for key in ("python_ticks_per_s", "compiled_steps_per_s", "builtin_steps_per_s",
                "compiled_ratio"):
        assert _positive(uc[key]), key
    assert uc["compiled_ratio"] == pytest.approx(uc["compiled_steps_per_s"]
                                                 / uc["builtin_steps_per_s"])

