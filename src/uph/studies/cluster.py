"""The Dask cluster of a sweep: a local cluster or a running scheduler, and what its
workers report."""

from __future__ import annotations

import contextlib
import logging
import os
import warnings
from collections.abc import Iterator
from pathlib import Path
from typing import Any

from uph.errors import ParameterError
from uph.studies.worker import _one_line, _peak_rss_mb

CONNECT_TIMEOUT_S = 5.0
"""How long to try to reach a scheduler named with ``--scheduler``."""

TASK_RETRIES = 2
"""Retries of a task that raised (a lost worker's tasks are rerun by the scheduler)."""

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
