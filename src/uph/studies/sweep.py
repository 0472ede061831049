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
import sys
import time
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import pandas as pd

from uph.errors import ParameterError
from uph.progress import Progress
from uph.studies.cluster import CONNECT_TIMEOUT_S, TASK_RETRIES, _client, _worker_peaks
from uph.studies.store import (
    _CHUNKS,
    _assemble,
    _check_out,
    _chunk_ok,
    _remove_stale_temporaries,
    _write_chunk,
    _write_study_json,
)
from uph.studies.study import Study, load_study
from uph.studies.worker import (
    METRIC_COLUMNS,
    STATUSES,
    _failed_chunk,
    _one_line,
    columns,
    progress_topic,
    run_chunk,
    run_one,
)

__all__ = ["CONNECT_TIMEOUT_S", "METRIC_COLUMNS", "STATUSES", "SweepResult", "cli_main",
           "columns", "progress_topic", "run_chunk", "run_one", "run_study"]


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
