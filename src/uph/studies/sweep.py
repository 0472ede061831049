"""Run a robustness study on Dask and write its table of per-run metrics (``uph sweep``).

Layout of the output directory::

    DIR/study.json                 the study, its id and chunking (written first)
    DIR/chunks/chunk-NNNNN.parquet one file per finished task, written atomically
    DIR/runs.parquet               every chunk in run order (written at the end)
    DIR/summary.html               distributions, success rates, worst cases, sensitivity

Runs are grouped into chunks of ``study.chunk_size`` runs; one chunk is one Dask task, which
returns a pandas DataFrame with one row per run. Each run keeps only the in-loop metric
accumulators (:func:`uph.sim.simulate_summary`), so a worker's memory does not grow with the
number of runs it does. A run that diverges is a row with status ``diverged``; any other
exception in a run is a row with status ``error`` and the message. Tasks are retried
(``retries=2``) and the scheduler reruns the tasks of a lost worker. Started again with
the same ``--out``, a study skips every chunk whose file exists and carries the study's
fingerprint; the table depends on the study only, never on the number of workers.
"""

from __future__ import annotations

import contextlib
import json
import logging
import math
import os
import resource
import sys
import time
import warnings
from collections.abc import Iterator
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np
import pandas as pd
import pyarrow as pa
import pyarrow.parquet as pq

from uph.analysis.runmetrics import FIELDS, STUDY_COLUMNS
from uph.errors import ParameterError, SimulationDiverged
from uph.io import atomic_path
from uph.progress import Progress
from uph.studies.study import Study, load_study

__all__ = ["CONNECT_TIMEOUT_S", "METRIC_COLUMNS", "STATUSES", "SweepResult", "cli_main",
           "columns", "progress_topic", "run_chunk", "run_study"]

STATUSES = ("ok", "diverged", "error")

METRIC_COLUMNS: tuple[str, ...] = STUDY_COLUMNS
"""Metric columns of ``runs.parquet`` (NaN when the run is not ``ok``, or a settling time
that was not reached): the one metrics schema's (:mod:`uph.analysis.runmetrics`)."""

_METRIC_PATHS = {f.column: (f.group, f.key) for f in FIELDS if f.column is not None}

CONNECT_TIMEOUT_S = 5.0
"""How long to try to reach a scheduler named with ``--scheduler``."""

TASK_RETRIES = 2
"""Retries of a task that raised (a lost worker's tasks are rerun by the scheduler)."""

FILE_MODE = 0o644
"""Permissions of the files written (temporary files are created 0600)."""

_META_KEY = b"uph.fingerprint"
_CHUNKS = "chunks"


# ------------------------------------------------------------------------------ worker


def columns(study: Study) -> dict[str, str]:
    """Column name -> dtype of ``runs.parquet``, in order.

    Parameters
    ----------
    study : Study
        The study.
    """
    cols = {"study_id": "str", "run_index": "int64", "sample": "int64", "seed": "int64",
            "controller": "str"}
    for key, values in study.grid:
        cols[key] = "str" if values and isinstance(values[0], str) else "float64"
    for key in study.vary_keys:
        cols[key] = "float64"
    ordered = {k: cols[k] for k in ("study_id", "run_index", "sample", "seed", "controller")}
    ordered.update({k: cols[k] for k in study.param_keys})
    ordered["status"] = "str"
    ordered["message"] = "str"
    ordered.update(dict.fromkeys(METRIC_COLUMNS, "float64"))
    return ordered


def run_one(study: Study, index: int, out: str | None = None) -> dict[str, Any]:
    """Simulate run ``index`` of ``study`` and return its row.

    With ``study.keep_trajectories`` the run is logged in full and written to
    ``out/trajectories/run-NNNNNN.nc``; otherwise only the in-loop metrics are kept.

    Parameters
    ----------
    study : Study
        The study.
    index : int
        Run number.
    out : str, optional
        Output directory (for the trajectories).
    """
    from uph.analysis import metrics as dataset_metrics
    from uph.analysis import metrics_from_summary
    from uph.io import write_netcdf
    from uph.sim import simulate, simulate_summary

    spec = study.run(index)
    row: dict[str, Any] = {"study_id": study.study_id, "run_index": spec.index,
                           "sample": spec.sample, "seed": spec.seed,
                           "controller": spec.controller, **spec.values,
                           "status": "ok", "message": ""}
    metrics: dict[str, Any] = {}
    same = study.canonical_run(index)
    if same != index:  # the same boat and controller as an earlier run: not run again
        keys = ", ".join(study.unread_keys[spec.controller])
        row["message"] = f"{SAME_AS} {same} ({spec.controller} does not read {keys})"
        return {**row, **dict.fromkeys(METRIC_COLUMNS, math.nan)}
    try:
        args = dict(controller=spec.controller, model=study.model, dt=study.dt,
                    overrides=dict(spec.values), duration=study.duration)
        if study.keep_trajectories and out is not None:
            ds = simulate(study.scenario, **args)  # type: ignore[arg-type]
            metrics = dataset_metrics(ds)
            folder = Path(out) / "trajectories"
            folder.mkdir(exist_ok=True)
            write_netcdf(ds, folder / f"run-{spec.index:06d}.nc")
        else:
            metrics = metrics_from_summary(
                simulate_summary(study.scenario, **args))  # type: ignore[arg-type]
    except SimulationDiverged as exc:
        row.update(status="diverged", message=_one_line(str(exc)))
    except Exception as exc:  # noqa: BLE001 - a failing run is a row, never a crashed study
        row.update(status="error", message=_one_line(f"{type(exc).__name__}: {exc}"))
    for name, (group, key) in _METRIC_PATHS.items():
        value = metrics.get(group, {}).get(key) if metrics else None
        row[name] = math.nan if value is None else float(value)
    return row


SAME_AS = "same as run"
"""Message prefix of a row whose run was not simulated: it repeats the run it names (its
controller does not read the keys in which the two differ); the table copies that run's
status and metrics into it (:func:`_fill_repeats`)."""


def _fill_repeats(df: pd.DataFrame) -> pd.DataFrame:
    """Copy the status and metrics of each named run into the rows that repeat it."""
    repeat = df["message"].str.startswith(SAME_AS)
    if not repeat.any():
        return df
    source = df.loc[repeat, "message"].str.split().str[3].astype("int64").to_numpy()
    cols = ["status", *METRIC_COLUMNS]
    df.loc[repeat, cols] = df.loc[source, cols].to_numpy()
    return df


def run_chunk(study: Study, chunk: int, out: str | None = None) -> pd.DataFrame:
    """The rows of chunk ``chunk`` (the Dask task).

    On a Dask worker, each finished run is reported as an event ``(chunk, runs done)`` on
    the topic :func:`progress_topic`, which drives the driver's progress bar.

    Parameters
    ----------
    study : Study
        The study.
    chunk : int
        Chunk number.
    out : str, optional
        Output directory (for the trajectories).
    """
    report = _reporter(study)
    rows = []
    for k, i in enumerate(study.chunk_range(chunk), start=1):
        rows.append(run_one(study, i, out))
        if report is not None:
            report((chunk, k))
    return _frame(study, rows)


def progress_topic(study: Study) -> str:
    """The Dask event topic a study's runs report their progress on.

    Parameters
    ----------
    study : Study
        The study (its fingerprint names the topic).
    """
    return f"uph-sweep-progress-{study.fingerprint}"


def _reporter(study: Study) -> Any:
    try:
        from distributed import get_worker

        worker = get_worker()
    except (ImportError, ValueError):  # not on a Dask worker
        return None
    topic = progress_topic(study)

    def report(msg: tuple[int, int]) -> None:
        with contextlib.suppress(Exception):  # progress is a nicety, never a failure
            worker.log_event(topic, msg)

    return report


def _frame(study: Study, rows: list[dict[str, Any]]) -> pd.DataFrame:
    cols = columns(study)
    df = pd.DataFrame(rows, columns=list(cols))
    return df.astype(cols)


def _failed_chunk(study: Study, chunk: int, message: str) -> pd.DataFrame:
    rows = []
    for i in study.chunk_range(chunk):
        spec = study.run(i)
        rows.append({"study_id": study.study_id, "run_index": i, "sample": spec.sample,
                     "seed": spec.seed, "controller": spec.controller, **spec.values,
                     "status": "error", "message": message,
                     **dict.fromkeys(METRIC_COLUMNS, math.nan)})
    return _frame(study, rows)


def _one_line(text: str) -> str:
    return " ".join(text.split())


def _peak_rss_mb() -> float:
    """Peak resident memory of this process [MB] (Linux reports ru_maxrss in KiB)."""
    kib = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss
    return float(kib) / (1024.0 * 1024.0) if sys.platform == "darwin" else float(kib) / 1024.0


# ------------------------------------------------------------------------------ driver


@dataclass(frozen=True)
class SweepResult:
    """What :func:`run_study` did."""

    out: Path
    study_id: str
    n_runs: int
    n_chunks: int
    computed_chunks: tuple[int, ...]
    """Chunks simulated by this call (the others were reused from an earlier one)."""
    failed_chunks: tuple[int, ...]
    """Chunks whose task failed even after retries (their rows say ``error``; not saved)."""
    counts: dict[str, int]
    """Rows by status."""
    elapsed_s: float
    """Wall time of the whole call."""
    compute_s: float
    """Wall time from the first task submitted to the last result written."""
    workers: int
    """Workers the cluster had when the study started."""
    computed_runs: int = 0
    """Runs simulated by this call."""
    worker_peak_rss_mb: dict[str, float] = field(default_factory=dict)
    """Peak resident memory of each worker process [MB], when the workers report it."""

    @property
    def runs_per_s(self) -> float:
        """Runs simulated by this call per second of compute wall time."""
        return self.computed_runs / self.compute_s if self.compute_s > 0 else 0.0


def run_study(study: Study, out: str | Path, scheduler: str | None = None,
              workers: int | None = None, progress: bool = True) -> SweepResult:
    """Run ``study`` on Dask and write ``out/runs.parquet`` and ``out/summary.html``.

    Parameters
    ----------
    study : Study
    out : path
        Output directory; created if needed. If it already holds this study (the same
        fingerprint in ``study.json``), finished chunks are reused.
    scheduler : str, optional
        Address of a running ``dask scheduler`` (``tcp://host:port``), or the path of its
        ``--scheduler-file``. Without it a local cluster of ``workers`` processes runs.
    workers : int, optional
        Local worker processes (default: every core the process may use).
    progress : bool
        Show a progress bar on stderr when stderr is a terminal.

    Raises
    ------
    ParameterError
        ``out`` unusable or holding another study, ``workers`` with ``scheduler``, or the
        scheduler unreachable. Nothing is written in these cases.
    """
    t_start = time.perf_counter()
    out = Path(out)
    _check_out(out, study)
    if scheduler is not None and workers is not None:
        raise ParameterError("--workers: applies to the local cluster only; with --scheduler "
                             "the cluster's own workers run the study")
    with _client(scheduler, workers) as client:
        (out / _CHUNKS).mkdir(parents=True, exist_ok=True)
        _write_study_json(out, study)
        _remove_stale_temporaries(out)
        done = {c for c in range(study.n_chunks) if _chunk_ok(out, study, c)}
        todo = [c for c in range(study.n_chunks) if c not in done]
        n_workers = len(client.nthreads())
        if not n_workers and todo and progress:
            print(f"uph: the scheduler has no workers yet; the study waits for them "
                  f"({study.n_runs} runs)", file=sys.stderr)
        bar = Progress(study.n_runs, sum(len(study.chunk_range(c)) for c in done),
                        enabled=progress)
        failed: dict[int, pd.DataFrame] = {}
        t0 = time.perf_counter()
        try:
            if todo:
                failed = _compute(client, study, out, todo, bar)
        finally:
            bar.close()
        compute_s = time.perf_counter() - t0
        peaks = _worker_peaks(client)
    df = _assemble(out, study, failed)
    from uph.studies.summary import write_summary  # matplotlib: the driver only

    write_summary(df, study, out / "summary.html")
    counts = {s: int((df["status"] == s).sum()) for s in STATUSES}
    computed = tuple(c for c in todo if c not in failed)
    return SweepResult(
        out=out, study_id=study.study_id, n_runs=study.n_runs, n_chunks=study.n_chunks,
        computed_chunks=computed, failed_chunks=tuple(sorted(failed)), counts=counts,
        elapsed_s=time.perf_counter() - t_start, compute_s=compute_s, workers=n_workers,
        worker_peak_rss_mb=peaks,
        computed_runs=sum(len(study.chunk_range(c)) for c in computed),
    )


def _compute(client: Any, study: Study, out: Path, todo: list[int], bar: Progress
             ) -> dict[int, pd.DataFrame]:
    from distributed import as_completed

    futures = {}
    for c in todo:
        fut = client.submit(run_chunk, study, c, str(out),
                            key=f"uph-sweep-{study.fingerprint}-{c:05d}",
                            retries=TASK_RETRIES, pure=False)
        futures[fut.key] = (c, fut)
    topic = progress_topic(study)
    if bar.enabled:
        client.subscribe_topic(topic, lambda event: bar.partial(*event[1]))
    failed: dict[int, pd.DataFrame] = {}
    try:
        for fut in as_completed([f for _, f in futures.values()]):
            c, _ = futures.pop(fut.key)
            try:
                df = fut.result()
            except Exception as exc:  # noqa: BLE001 - the other chunks still finish
                msg = _one_line(f"task failed after {TASK_RETRIES} retries: "
                                f"{type(exc).__name__}: {exc}")
                failed[c] = _failed_chunk(study, c, msg)
                bar.finish(c, len(study.chunk_range(c)))
                continue
            finally:
                fut.release()
            _write_chunk(out, study, c, df)
            bar.finish(c, len(df))
    finally:
        if bar.enabled:
            with contextlib.suppress(Exception):
                client.unsubscribe_topic(topic)
    return failed


@contextlib.contextmanager
def _client(scheduler: str | None, workers: int | None) -> Iterator[Any]:
    from distributed import Client, LocalCluster

    if scheduler is not None:
        kwargs: dict[str, Any] = {"timeout": f"{CONNECT_TIMEOUT_S:g}s"}
        if scheduler.endswith(".json") and Path(scheduler).is_file():
            kwargs["scheduler_file"] = scheduler
        else:
            kwargs["address"] = scheduler
        try:
            client = Client(**kwargs)
        except (OSError, TimeoutError, ValueError) as exc:
            raise ParameterError(f"scheduler '{scheduler}' unreachable: "
                                 f"{_one_line(str(exc))}") from None
        with client:
            yield client
        return
    n = workers or _cores()
    with warnings.catch_warnings():
        # Without a dashboard the scheduler still serves /health on 127.0.0.1:8787, or on
        # another port (with a warning) when a dashboard already holds that one.
        warnings.filterwarnings("ignore", message="Port .* is already in use")
        cluster = LocalCluster(n_workers=n, threads_per_worker=1, processes=True,
                               dashboard_address=None, silence_logs=logging.ERROR)
    with cluster, Client(cluster) as client:
        yield client


def _cores() -> int:
    try:
        return max(1, len(os.sched_getaffinity(0)))
    except AttributeError:  # pragma: no cover - not Linux
        return max(1, os.cpu_count() or 1)


def _worker_peaks(client: Any) -> dict[str, float]:
    try:
        return {str(k): float(v) for k, v in client.run(_peak_rss_mb).items()}
    except Exception:  # noqa: BLE001 - a diagnostic only
        return {}


# ------------------------------------------------------------------------------- files


def _study_doc(study: Study) -> dict[str, Any]:
    from uph._version import __version__

    return {"study_id": study.study_id, "fingerprint": study.fingerprint,
            "n_runs": study.n_runs, "n_chunks": study.n_chunks, "uph_version": __version__,
            "study": study.to_dict()}


def _check_out(out: Path, study: Study) -> None:
    """Refuse an output directory this study cannot use, writing nothing."""
    if out.exists() and not out.is_dir():
        raise ParameterError(f"--out '{out}': exists and is not a directory")
    if not out.exists():
        parent = next((p for p in out.absolute().parents if p.exists()), None)
        if parent is None or not os.access(parent, os.W_OK):
            raise ParameterError(f"--out '{out}': cannot be created (no writable parent)")
        return
    if not os.access(out, os.W_OK):
        raise ParameterError(f"--out '{out}': directory is not writable")
    meta = out / "study.json"
    if not meta.exists():
        if any(out.iterdir()):
            raise ParameterError(f"--out '{out}': not empty and holds no study.json; choose "
                                 "a new or empty directory")
        return
    try:
        old = json.loads(meta.read_text(encoding="utf-8"))
        old_fp = str(old["fingerprint"])
    except (OSError, ValueError, KeyError, TypeError):
        raise ParameterError(f"--out '{out}': study.json is unreadable; choose another "
                             "directory or remove it") from None
    if old_fp != study.fingerprint:
        raise ParameterError(f"--out '{out}': holds study {old_fp}, not {study.fingerprint}; "
                             "choose another directory to run a changed study")


def _write_study_json(out: Path, study: Study) -> None:
    text = json.dumps(_study_doc(study), indent=2, sort_keys=True) + "\n"
    path = out / "study.json"
    if not path.exists() or path.read_text(encoding="utf-8") != text:
        with atomic_path(path, suffix=".tmp") as tmp:
            tmp.write_text(text, encoding="utf-8")
            os.chmod(tmp, FILE_MODE)


def _chunk_path(out: Path, chunk: int) -> Path:
    return out / _CHUNKS / f"chunk-{chunk:05d}.parquet"


def _chunk_ok(out: Path, study: Study, chunk: int) -> bool:
    """Whether the chunk file exists, is readable and holds this study's chunk."""
    path = _chunk_path(out, chunk)
    if not path.is_file():
        return False
    try:
        meta = pq.read_metadata(path)
    except (OSError, pa.ArrowException):
        return False
    fp = (meta.metadata or {}).get(_META_KEY, b"").decode()
    return fp == study.fingerprint and meta.num_rows == len(study.chunk_range(chunk))


def _write_chunk(out: Path, study: Study, chunk: int, df: pd.DataFrame) -> None:
    _write_parquet(df, _chunk_path(out, chunk), study)


def _write_parquet(df: pd.DataFrame, path: Path, study: Study) -> None:
    table = pa.Table.from_pandas(df, preserve_index=False)
    meta = dict(table.schema.metadata or {})
    meta[_META_KEY] = study.fingerprint.encode()
    table = table.replace_schema_metadata(meta)
    with atomic_path(path, suffix=".tmp") as tmp:
        pq.write_table(table, tmp)
        os.chmod(tmp, FILE_MODE)


def _remove_stale_temporaries(out: Path) -> None:
    """Temporary files an interrupted study left (never a finished chunk)."""
    for d in (out, out / _CHUNKS):
        for p in d.glob(".*.tmp"):
            with contextlib.suppress(OSError):
                p.unlink()


def _assemble(out: Path, study: Study, failed: dict[int, pd.DataFrame]) -> pd.DataFrame:
    parts = []
    for c in range(study.n_chunks):
        parts.append(failed[c] if c in failed else pd.read_parquet(_chunk_path(out, c)))
    df = pd.concat(parts, ignore_index=True) if parts else _frame(study, [])
    df = df.astype(columns(study))
    if not np.array_equal(df["run_index"].to_numpy(), np.arange(study.n_runs)):
        raise RuntimeError("chunk files do not cover the study's runs in order")
    df = _fill_repeats(df).astype(columns(study))
    _write_parquet(df, out / "runs.parquet", study)
    return df


# ---------------------------------------------------------------------------- progress


_Progress = Progress
"""The one progress bar of uph (:class:`uph.progress.Progress`), under its old name."""


# --------------------------------------------------------------------------------- CLI


def cli_main(study: Path, out: Path | None = None, scheduler: str | None = None,
             workers: int | None = None) -> int:
    """``uph sweep STUDY.toml [--out DIR] [--scheduler ADDRESS] [--workers N]``.

    Parameters
    ----------
    study : Path
        The study file.
    out : Path, optional
        Output directory (default ``sweeps/<study name>``).
    scheduler : str, optional
        Address of a Dask scheduler (default: a local cluster).
    workers : int, optional
        Local workers.

    Returns
    -------
    int
        The exit code.
    """
    s = load_study(study)
    out = out if out is not None else Path("sweeps") / Path(study).stem
    for controller, keys in s.unread_keys.items():
        if keys:
            print(f"uph: {controller} does not read {', '.join(keys)}: its runs that differ "
                  "only there are run once (rows say 'same as run N')", file=sys.stderr)
    res = run_study(s, out, scheduler=scheduler, workers=workers, progress=True)
    c = res.counts
    reused = res.n_chunks - len(res.computed_chunks) - len(res.failed_chunks)
    print(f"study {res.study_id}: {res.n_runs} runs ({c['ok']} ok, {c['diverged']} diverged, "
          f"{c['error']} error) on {res.workers} worker(s) in {res.elapsed_s:.1f} s")
    if res.computed_runs:
        print(f"  simulated {res.computed_runs} runs at {res.runs_per_s:.2f} runs/s"
              + (f"; reused {reused} finished chunk(s)" if reused else ""))
    elif reused:
        print(f"  every chunk was already finished; reused {reused} chunk(s)")
    if res.worker_peak_rss_mb:
        print(f"  peak worker memory {max(res.worker_peak_rss_mb.values()):.0f} MB")
    if res.failed_chunks:
        print(f"  {len(res.failed_chunks)} task(s) failed after retries (rows say 'error'); "
              "run the same command again to retry them", file=sys.stderr)
    print(f"  wrote {out / 'runs.parquet'} and {out / 'summary.html'}")
    return 0
