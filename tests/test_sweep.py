"""Robustness studies (uph sweep): study files, sampling, the Dask driver end to end on a
local cluster and on a real `dask scheduler` + `dask worker`, a lost worker, resume,
determinism, diverging runs and bad input."""

from __future__ import annotations

import io
import json
import logging
import math
import os
import signal
import subprocess
import sys
import threading
import time
from collections.abc import Iterator
from pathlib import Path
from typing import Any

import numpy as np
import pandas as pd
import pytest

pytest.importorskip("distributed")

from distributed import LocalCluster  # noqa: E402

from uph import cli  # noqa: E402
from uph.errors import ParameterError  # noqa: E402
from uph.studies.study import load_study, loads_study  # noqa: E402
from uph.studies.sweep import METRIC_COLUMNS, _Progress, run_study  # noqa: E402

pytestmark = pytest.mark.filterwarnings("ignore:Port .* is already in use:UserWarning")

STUDY = """\
scenario = "paper-porpoising"
model = "paper"
controllers = ["ptsmc-2nd", "pptsmc-2nd"]
samples = 6
seed = 7
duration = 5.0
chunk_size = 4

[vary]
"rudder.t_d" = { uniform = [0.5, 1.8] }
"hull.m" = { normal = [20.8, 1.0], min = 15.0 }

[grid]
"controller.c_r4" = [0, 10]
"""
N_RUNS = 6 * 2 * 2
N_CHUNKS = 6

COLUMNS = ["study_id", "run_index", "sample", "seed", "controller", "rudder.t_d", "hull.m",
           "controller.c_r4", "status", "message", *METRIC_COLUMNS]


def _write(path: Path, text: str) -> Path:
    path.write_text(text, encoding="utf-8")
    return path


def _read(out: Path) -> pd.DataFrame:
    return pd.read_parquet(out / "runs.parquet")


@pytest.fixture(scope="module")
def cluster_address() -> Iterator[str]:
    """A local cluster of two worker processes shared by the tests that need any cluster."""
    with LocalCluster(n_workers=2, threads_per_worker=1, processes=True,
                      dashboard_address=None, silence_logs=logging.ERROR) as cluster:
        yield cluster.scheduler_address


@pytest.fixture(scope="module")
def reference(tmp_path_factory: pytest.TempPathFactory) -> tuple[Path, pd.DataFrame, str]:
    """The small study run end to end through `uph sweep` on its own local cluster."""
    d = tmp_path_factory.mktemp("reference")
    study = _write(d / "small.toml", STUDY)
    out = d / "out"
    buf = io.StringIO()
    old, sys.stdout = sys.stdout, buf
    try:
        rc = cli.main(["sweep", str(study), "--out", str(out), "--workers", "2"])
    finally:
        sys.stdout = old
    assert rc == 0, buf.getvalue()
    return out, _read(out), buf.getvalue()


# ------------------------------------------------------------------------ study files


def test_sampling_is_per_sample_and_reproducible_from_the_seed_column() -> None:
    a = loads_study(STUDY)
    b = loads_study(STUDY.replace("chunk_size = 4", "chunk_size = 1"))
    assert a.study_id == b.study_id and a.fingerprint != b.fingerprint
    assert [a.run(i) for i in range(N_RUNS)] == [b.run(i) for i in range(N_RUNS)]
    # Sample i redrawn from its seed alone, in [vary] file order.
    spec = a.run(13)
    rng = np.random.Generator(np.random.PCG64(spec.seed))
    assert spec.values["rudder.t_d"] == rng.uniform(0.5, 1.8)
    assert spec.values["hull.m"] == max(rng.normal(20.8, 1.0), 15.0)
    # Samples are the slowest index, controllers the fastest; every controller and grid
    # point of a sample sees the same boat.
    specs = [a.run(i) for i in range(8)]
    assert [s.sample for s in specs] == [0] * 4 + [1] * 4
    assert [s.controller for s in specs[:2]] == ["ptsmc-2nd", "pptsmc-2nd"]
    assert [s.values["controller.c_r4"] for s in specs[:4]] == [0.0, 0.0, 10.0, 10.0]
    assert len({s.values["rudder.t_d"] for s in specs[:4]}) == 1
    other = loads_study(STUDY.replace("seed = 7", "seed = 8"))
    assert other.study_id != a.study_id
    assert other.sample_values(0) != a.sample_values(0)


def test_unquoted_dotted_keys_and_loguniform(tmp_path: Path) -> None:
    s = load_study(_write(tmp_path / "s.toml", """\
scenario = "paper-step"
controllers = ["tsmc-2nd"]
samples = 50
[vary]
rudder.t_d = { loguniform = [0.2, 2.0] }
[grid]
controller.gamma_rule = ["table", "theory"]
"""))
    assert s.param_keys == ("rudder.t_d", "controller.gamma_rule") and s.n_runs == 100
    draws = [s.sample_values(i)["rudder.t_d"] for i in range(s.samples)]
    assert 0.2 <= min(draws) and max(draws) < 2.0


def test_progress_bar_shows_rate_and_time_left() -> None:
    def last_line() -> str:
        return stream.getvalue().rsplit("\r", 1)[-1]

    class Tty(io.StringIO):
        def isatty(self) -> bool:
            return True

    stream = Tty()
    bar = _Progress(100, 20, enabled=True, stream=stream)
    time.sleep(0.01)
    bar.advance(30)
    text = stream.getvalue()
    assert "50/100 runs" in text and "runs/s" in text and "left" in text
    # Runs reported by a running chunk count until it finishes, never twice.
    bar.partial(7, 3)
    bar.partial(7, 2)  # a retry restarting the chunk
    assert "] 53/100 runs" in last_line()
    bar.finish(7, 5)
    bar.partial(7, 4)  # a late report of the finished chunk
    assert "] 55/100 runs" in last_line()
    bar.close()
    quiet = io.StringIO()  # not a terminal: silent
    _Progress(10, 0, enabled=True, stream=quiet).advance(5)
    assert quiet.getvalue() == ""


# ----------------------------------------------------------------------- end to end


def test_end_to_end_on_a_local_cluster(reference: tuple[Path, pd.DataFrame, str]) -> None:
    out, df, stdout = reference
    study = loads_study(STUDY)
    assert f"study {study.study_id}: {N_RUNS} runs ({N_RUNS} ok" in stdout
    assert list(df.columns) == COLUMNS
    assert len(df) == N_RUNS and list(df["run_index"]) == list(range(N_RUNS))
    assert set(df["status"]) == {"ok"}
    # ptsmc-2nd does not read controller.c_r4: its runs at c_r4 = 10 repeat those at 0
    repeats = df["message"] != ""
    assert (df.loc[repeats, "controller"] == "ptsmc-2nd").all() and repeats.sum() == 6
    assert (df.loc[repeats, "controller.c_r4"] == 10.0).all()
    assert df.loc[repeats, "message"].str.startswith("same as run").all()
    assert (df["study_id"] == study.study_id).all()
    assert df[list(METRIC_COLUMNS[:3])].notna().all().all()
    assert df["rudder.t_d"].between(0.5, 1.8).all() and (df["hull.m"] >= 15.0).all()
    # Same sampled boat for every controller and grid point of a sample.
    per_sample = df.groupby("sample")[["rudder.t_d", "hull.m", "seed"]].nunique()
    assert (per_sample == 1).all().all()
    assert list(df.groupby("sample")["seed"].first()) == [study.sample_seed(i)
                                                          for i in range(6)]
    assert sorted(p.name for p in (out / "chunks").iterdir()) == [
        f"chunk-{c:05d}.parquet" for c in range(N_CHUNKS)]
    meta = json.loads((out / "study.json").read_text())
    assert meta["study_id"] == study.study_id and meta["n_runs"] == N_RUNS
    html = (out / "summary.html").read_text()
    assert html.count("data:image/png;base64,") == 2
    for needle in ("Success rate", "Sensitivity", "Worst cases", "rudder.t_d", "hull.m",
                   "controller.c_r4", "ptsmc-2nd", "pptsmc-2nd"):
        assert needle in html
    assert "http://" not in html and "https://" not in html and "<script" not in html


def test_resume_recomputes_only_missing_chunks(cluster_address: str, tmp_path: Path) -> None:
    study = loads_study(STUDY)
    out = tmp_path / "out"
    first = run_study(study, out, scheduler=cluster_address, progress=False)
    assert first.computed_chunks == tuple(range(N_CHUNKS))
    table = _read(out)
    chunks = out / "chunks"
    # Simulated interruption: chunk 2 never written, chunk 4 garbage, a temporary file
    # left behind, no runs.parquet or summary.
    (chunks / "chunk-00002.parquet").unlink()
    (chunks / "chunk-00004.parquet").write_bytes(b"not parquet")
    (chunks / ".chunk-00005.parquet.abc.tmp").write_bytes(b"partial")
    (out / "runs.parquet").unlink()
    (out / "summary.html").unlink()
    mtimes = {p.name: p.stat().st_mtime_ns for p in chunks.glob("chunk-*.parquet")}
    second = run_study(study, out, scheduler=cluster_address, progress=False)
    assert second.computed_chunks == (2, 4) and second.computed_runs == 8
    for name, t in mtimes.items():
        if name not in ("chunk-00004.parquet",):
            assert (chunks / name).stat().st_mtime_ns == t, name
    assert not list(chunks.glob(".*.tmp"))
    pd.testing.assert_frame_equal(_read(out), table)
    assert (out / "summary.html").is_file()
    # Nothing left to do: every chunk is reused.
    third = run_study(study, out, scheduler=cluster_address, progress=False)
    assert third.computed_chunks == () and third.counts["ok"] == N_RUNS
    # A changed study refuses the directory instead of mixing tables.
    changed = loads_study(STUDY.replace("seed = 7", "seed = 9"))
    with pytest.raises(ParameterError, match="holds study"):
        run_study(changed, out, scheduler=cluster_address, progress=False)


def test_same_seed_same_table_any_cluster(reference: tuple[Path, pd.DataFrame, str],
                                          cluster_address: str, tmp_path: Path) -> None:
    _, ref, _ = reference
    run_study(loads_study(STUDY), tmp_path / "again", scheduler=cluster_address,
              progress=False)
    pd.testing.assert_frame_equal(_read(tmp_path / "again"), ref)
    run_study(loads_study(STUDY.replace("seed = 7", "seed = 8")), tmp_path / "seed8",
              scheduler=cluster_address, progress=False)
    other = _read(tmp_path / "seed8")
    assert not np.allclose(other["rudder.t_d"], ref["rudder.t_d"])
    assert not np.allclose(other["heading_itae_deg_s"], ref["heading_itae_deg_s"])


def test_diverging_runs_are_rows_not_a_crash(cluster_address: str, tmp_path: Path) -> None:
    # Physical model (planing hydrodynamics, issue 10): starting from rest the hull pitches
    # by about 3 deg within the first second; a tilt limit below that is a divergence.
    study = loads_study("""\
scenario = "paper-porpoising"
model = "physical"
controllers = ["ptsmc-2nd"]
samples = 12
seed = 3
duration = 3.0
chunk_size = 5
[vary]
"limits.tilt_max" = { uniform = [0.5, 10.0] }
""")
    res = run_study(study, tmp_path / "div", scheduler=cluster_address, progress=False)
    df = _read(tmp_path / "div")
    assert len(df) == 12 and res.counts["error"] == 0
    assert res.counts["diverged"] > 0 and res.counts["ok"] > 0
    bad = df[df["status"] == "diverged"]
    assert bad["message"].str.contains("beyond").all()
    assert bad[list(METRIC_COLUMNS)].isna().all().all()
    assert bad["limits.tilt_max"].max() < df.loc[df["status"] == "ok", "limits.tilt_max"].min()
    html = (tmp_path / "div" / "summary.html").read_text()
    assert "Failed runs" in html and "diverged" in html


def test_a_task_failing_after_retries_gives_error_rows_and_is_retried_on_resume(
        tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    import uph.studies.sweep as sweep

    original = sweep.run_chunk
    tries = tmp_path / "tries"  # a file: the task function reaches the worker as a copy

    def flaky(study: Any, chunk: int, out_dir: str | None = None) -> pd.DataFrame:
        if chunk == 1:
            with open(tries, "a") as fh:
                fh.write("x")
            raise MemoryError("simulated")
        return original(study, chunk, out_dir)

    study = loads_study(STUDY)
    out = tmp_path / "out"
    # In-process (thread) workers, so the patched task function is the one that runs.
    with LocalCluster(n_workers=1, threads_per_worker=1, processes=False,
                      dashboard_address=None, silence_logs=logging.ERROR) as cluster:
        monkeypatch.setattr(sweep, "run_chunk", flaky)
        res = run_study(study, out, scheduler=cluster.scheduler_address, progress=False)
        assert res.failed_chunks == (1,)
        assert tries.read_text() == "xxx"  # one try and two retries
        df = _read(out)
        assert len(df) == N_RUNS and res.counts["error"] == 4
        bad = df[df["status"] == "error"]
        assert list(bad["run_index"]) == [4, 5, 6, 7]
        assert bad["message"].str.startswith("task failed after 2 retries: MemoryError").all()
        assert not (out / "chunks" / "chunk-00001.parquet").exists()
        monkeypatch.setattr(sweep, "run_chunk", original)
        again = run_study(study, out, scheduler=cluster.scheduler_address, progress=False)
    assert again.computed_chunks == (1,) and again.counts["ok"] == N_RUNS


# ------------------------------------------------------------- real scheduler/worker


def _start(args: list[str], log: Path) -> subprocess.Popen[bytes]:
    fh = open(log, "wb")
    try:
        return subprocess.Popen([sys.executable, "-m", *args], stdout=fh,
                                stderr=subprocess.STDOUT, start_new_session=True)
    finally:
        fh.close()


def _stop(proc: subprocess.Popen[bytes]) -> None:
    if proc.poll() is None:
        proc.terminate()
        try:
            proc.wait(timeout=15)
        except subprocess.TimeoutExpired:
            proc.kill()
            proc.wait(timeout=15)


def _worker(scheduler_file: Path, log: Path) -> subprocess.Popen[bytes]:
    return _start(["distributed.cli.dask_worker", "--scheduler-file", str(scheduler_file),
                   "--nworkers", "1", "--nthreads", "1", "--no-nanny", "--no-dashboard"], log)


def test_real_scheduler_and_a_lost_worker(reference: tuple[Path, pd.DataFrame, str],
                                          cluster_address: str, tmp_path: Path) -> None:
    from distributed import Client

    sched_file = tmp_path / "scheduler.json"
    procs: list[subprocess.Popen[bytes]] = []
    try:
        procs.append(_start(["distributed.cli.dask_scheduler", "--host", "127.0.0.1",
                             "--port", "0", "--scheduler-file", str(sched_file),
                             "--no-dashboard"], tmp_path / "scheduler.log"))
        deadline = time.monotonic() + 60
        address = None
        while address is None:
            assert time.monotonic() < deadline, "scheduler did not start"
            assert procs[0].poll() is None, (tmp_path / "scheduler.log").read_text()
            try:
                address = json.loads(sched_file.read_text())["address"]
            except (OSError, ValueError, KeyError):
                time.sleep(0.1)
        worker_a = _worker(sched_file, tmp_path / "worker-a.log")
        procs.append(worker_a)
        with Client(address, timeout="10s") as c:
            c.wait_for_workers(1, timeout=60)

        # The small study through the real scheduler (one worker): the same table.
        res = run_study(loads_study(STUDY), tmp_path / "remote", scheduler=address,
                        progress=False)
        assert res.workers == 1
        pd.testing.assert_frame_equal(_read(tmp_path / "remote"), reference[1])

        # A worker killed mid-study: its tasks are rerun on the next worker to join.
        long = loads_study(STUDY.replace("duration = 5.0", "duration = 120.0")
                           .replace("samples = 6", "samples = 10")
                           .replace("chunk_size = 4", "chunk_size = 2"))
        out = tmp_path / "lost"
        result: dict[str, Any] = {}

        def go() -> None:
            try:
                result["res"] = run_study(long, out, scheduler=str(sched_file),
                                          progress=False)
            except BaseException as exc:  # noqa: BLE001 - reported below
                result["exc"] = exc

        t = threading.Thread(target=go)
        t.start()
        deadline = time.monotonic() + 60
        while not list((out / "chunks").glob("chunk-*.parquet")):
            assert time.monotonic() < deadline and t.is_alive(), result
            time.sleep(0.01)
        os.kill(worker_a.pid, signal.SIGKILL)
        worker_a.wait(timeout=15)
        assert len(list((out / "chunks").glob("chunk-*.parquet"))) < long.n_chunks
        procs.append(_worker(sched_file, tmp_path / "worker-b.log"))
        t.join(timeout=120)
        assert not t.is_alive() and "exc" not in result, result
        lost = result["res"]
        assert lost.counts == {"ok": long.n_runs, "diverged": 0, "error": 0}
        assert lost.failed_chunks == ()
        assert len(_read(out)) == long.n_runs == 40
    finally:
        for p in reversed(procs):
            _stop(p)


# ------------------------------------------------------------------------ bad input

_BASE = 'scenario = "paper-porpoising"\ncontrollers = ["ptsmc-2nd"]\nduration = 5.0\n'


@pytest.mark.parametrize(("body", "fragment"), [
    ('samples = 2\n[vary]\n"rudder.t_x" = { uniform = [0.5, 1.8] }\n',
     "unknown parameter key 'rudder.t_x'"),
    ('samples = 2\n[vary]\n"rudder.t_d" = { uniform = [1.8, 0.5] }\n', "needs lo < hi"),
    ('samples = 2\n[vary]\n"rudder.t_d" = { uniform = [1.0, 1.0] }\n', "needs lo < hi"),
    ('samples = 2\n[vary]\n"rudder.t_d" = { uniform = [-1.0, 1.0] }\n',
     "rudder.t_d = -1: allowed range"),
    ('samples = 2\n[vary]\n"hull.m" = { normal = [20.8, 0.0] }\n', "needs sd > 0"),
    ('samples = 2\n[vary]\n"hull.m" = { normal = [20.8, 1.0], min = 25.0, max = 15.0 }\n',
     "must be below max"),
    ('samples = 2\n[vary]\n"hull.m" = { loguniform = [0.0, 30.0] }\n', "needs 0 < lo < hi"),
    ("samples = 0\n", "samples = 0: must be >= 1"),
    ("samples = -3\n", "samples = -3: must be >= 1"),
    ('samples = 2\n[grid]\n"controller.rho_ss" = [5.0, 40.0]\n', "must be below"),
    ("samples = 2\nsample = 3\n", "unknown field 'sample'"),
])
def test_bad_study_exits_2_and_writes_nothing(body: str, fragment: str, tmp_path: Path,
                                              capsys: pytest.CaptureFixture[str]) -> None:
    study = _write(tmp_path / "bad.toml", _BASE + body)
    out = tmp_path / "out"
    assert cli.main(["sweep", str(study), "--out", str(out)]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and err.startswith("uph: error:") and fragment in err, err
    assert not out.exists()


def test_unknown_controller_exits_2(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    study = _write(tmp_path / "bad.toml",
                   'scenario = "paper-porpoising"\ncontrollers = ["ptsmc-9"]\nsamples = 2\n')
    assert cli.main(["sweep", str(study), "--out", str(tmp_path / "out")]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "controller 'ptsmc-9' unknown" in err
    assert not (tmp_path / "out").exists()


def test_unreachable_scheduler_exits_2_quickly(tmp_path: Path,
                                               capsys: pytest.CaptureFixture[str]) -> None:
    study = _write(tmp_path / "ok.toml", _BASE + "samples = 2\n")
    t0 = time.monotonic()
    rc = cli.main(["sweep", str(study), "--out", str(tmp_path / "out"),
                   "--scheduler", "tcp://127.0.0.1:9"])
    assert rc == 2 and time.monotonic() - t0 < 10.0
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "scheduler 'tcp://127.0.0.1:9' unreachable" in err
    assert not (tmp_path / "out").exists()


def test_keep_trajectories_writes_every_run(tmp_path: Path) -> None:
    import xarray as xr

    study = loads_study(STUDY.replace("samples = ", "keep_trajectories = true\nsamples = ", 1))
    out = tmp_path / "traj"
    res = run_study(study, out, workers=1, progress=False)
    files = sorted((out / "trajectories").glob("run-*.nc"))
    df = _read(out)
    # a run repeating an earlier one (ptsmc-2nd does not read controller.c_r4) has none
    repeats = int(df["message"].str.startswith("same as run").sum())
    assert repeats == 6 and len(files) == res.counts["ok"] - repeats > 0
    first = df[df["status"] == "ok"].iloc[0]
    with xr.open_dataset(out / "trajectories" / f"run-{int(first['run_index']):06d}.nc"
                         ) as ds:
        assert float(ds.time[-1]) == pytest.approx(study.duration)
        e_max = float(abs(ds.heading_error).max()) * 180.0 / 3.141592653589793
    assert first["heading_max_abs_error_deg"] == pytest.approx(e_max, rel=1e-4)


# ------------------------------------------------- user controllers, keys not read

USER_STUDY = """\
scenario = "paper-step"
controllers = ["ptsmc-2nd", "test_user_controller:pd"]
samples = 2
seed = 3
duration = 2.0
chunk_size = 3

[vary]
"rudder.t_d" = { uniform = [0.6, 1.2] }

[grid]
"controller.c_r4" = [0, 10]
"""


def test_keys_a_controller_does_not_read_are_found_and_not_rerun() -> None:
    s = loads_study(USER_STUDY)
    # ptsmc-2nd has no prescribed-performance term; a Python object is assumed to read all
    assert s.unread_keys == {"ptsmc-2nd": ("controller.c_r4",),
                             "test_user_controller:pd": ()}
    # run = (sample * 2 + grid point) * 2 + controller
    assert [s.canonical_run(i) for i in range(s.n_runs)] == [0, 1, 0, 3, 4, 5, 4, 7]


def test_a_user_controller_in_a_local_sweep(tmp_path: Path, monkeypatch: pytest.MonkeyPatch,
                                             capsys: pytest.CaptureFixture[str]) -> None:
    here = str(Path(__file__).parent)
    monkeypatch.setenv("PYTHONPATH", os.pathsep.join([here, *sys.path]))  # the workers'
    study = _write(tmp_path / "user.toml", USER_STUDY)
    out = tmp_path / "out"
    rc = cli.main(["sweep", str(study), "--out", str(out), "--workers", "1"])
    err = capsys.readouterr().err
    assert rc == 0, err
    assert err.count("ptsmc-2nd does not read controller.c_r4") == 1
    df = _read(out)
    assert (df["status"] == "ok").all(), df["message"].tolist()
    repeats = df["message"].str.startswith("same as run")
    assert df.loc[repeats, "run_index"].tolist() == [2, 6]
    for i, j in ((2, 0), (6, 4)):
        a, b = df.iloc[i], df.iloc[j]
        assert a["controller"] == b["controller"] == "ptsmc-2nd"
        assert a["heading_itae_deg_s"] == b["heading_itae_deg_s"] > 0
    user = df[df["controller"] == "test_user_controller:pd"]
    assert len(user) == 4 and user["heading_itae_deg_s"].gt(0).all()


def test_design_keys_in_a_study_change_what_the_controller_believes() -> None:
    s = loads_study('scenario = "paper-step"\ncontrollers = ["ptsmc-2nd"]\nsamples = 2\n'
                    'duration = 1.0\n[vary]\n"rudder.t_d" = { uniform = [0.6, 1.2] }\n'
                    '[grid]\n"design.rudder.t_d" = [0.9, 1.8]\n')
    assert s.param_keys == ("rudder.t_d", "design.rudder.t_d")
    assert s.unread_keys == {"ptsmc-2nd": ()}  # the lag is in its model inversion
    from uph.studies.sweep import run_one

    a, b = run_one(s, 0), run_one(s, 1)
    assert a["status"] == b["status"] == "ok" and a["rudder.t_d"] == b["rudder.t_d"]
    assert a["heading_itae_deg_s"] != b["heading_itae_deg_s"]
    with pytest.raises(ParameterError, match="did you mean 'design.rudder.t_d'"):
        loads_study('scenario = "paper-step"\ncontrollers = ["ptsmc-2nd"]\nsamples = 2\n'
                    '[grid]\n"design.rudder.td" = [0.9, 1.8]\n')
    with pytest.raises(ParameterError, match="cannot import 'no_such_mod'"):
        loads_study('scenario = "paper-step"\ncontrollers = ["no_such_mod:x"]\nsamples = 2\n')


def test_boats_repeated_for_every_controller_count_once_in_the_wins() -> None:
    from uph.studies.summary import _wins

    s = loads_study('scenario = "paper-step"\ncontrollers = ["ptsmc-2nd", "tsmc-2nd"]\n'
                    'samples = 1\n[grid]\n"controller.c_r4" = [0, 5, 10]\n')
    assert s.unread_keys == {"ptsmc-2nd": ("controller.c_r4",),
                             "tsmc-2nd": ("controller.c_r4",)}
    rows = []
    for i in range(s.n_runs):
        spec = s.run(i)
        same = s.canonical_run(i)
        rows.append({"sample": spec.sample, "controller": spec.controller, **spec.values,
                     "status": "ok", "message": "" if same == i else f"same as run {same} (x)",
                     "heading_itae_deg_s": 2.0})
    df = pd.DataFrame(rows)
    # the first boat counts; the two that repeat it for both controllers do not (their
    # metrics are set apart here only to show that they are left out)
    df.loc[(df["controller"] == "tsmc-2nd") & (df["message"] == ""), "heading_itae_deg_s"] = 1.0
    df.loc[(df["controller"] == "tsmc-2nd") & (df["message"] != ""), "heading_itae_deg_s"] = 3.0
    assert _wins(df, s) == {"tsmc-2nd": 1.0, "ptsmc-2nd": 0.0}


def test_a_controller_raising_mid_run_is_an_error_row() -> None:
    from uph.studies.sweep import run_one

    s = loads_study('scenario = "paper-step"\ncontrollers = ["test_user_controller:raises_late"]'
                    '\nsamples = 1\nduration = 1.0\n')
    row = run_one(s, 0)
    assert row["status"] == "error" and "t = 0.500 s" in row["message"]
    assert "RuntimeError: sensor timeout" in row["message"]
    assert all(math.isnan(row[c]) for c in METRIC_COLUMNS)
