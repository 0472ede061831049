"""The worker side of a sweep: one run, one chunk of runs as a DataFrame row each, and the
progress messages a worker publishes (:mod:`uph.studies.sweep` drives them on Dask)."""

from __future__ import annotations

import contextlib
import math
import resource
import sys
from pathlib import Path
from typing import Any

import pandas as pd

from uph.analysis.runmetrics import FIELDS, STUDY_COLUMNS
from uph.errors import SimulationDiverged
from uph.studies.study import Study

STATUSES = ("ok", "diverged", "error")

METRIC_COLUMNS: tuple[str, ...] = STUDY_COLUMNS
"""Metric columns of ``runs.parquet`` (NaN when the run is not ``ok``, or a settling time
that was not reached): the one metrics schema's (:mod:`uph.analysis.runmetrics`)."""

_METRIC_PATHS = {f.column: (f.group, f.key) for f in FIELDS if f.column is not None}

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
