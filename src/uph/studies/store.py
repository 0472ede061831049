"""Where a sweep keeps its results: ``study.json``, one Parquet file per chunk (written
atomically, with the study's fingerprint), and ``runs.parquet`` assembled in run order."""

from __future__ import annotations

import contextlib
import json
import os
from pathlib import Path
from typing import Any

import numpy as np
import pandas as pd
import pyarrow as pa
import pyarrow.parquet as pq

from uph.errors import ParameterError
from uph.io import atomic_path
from uph.studies.study import Study
from uph.studies.worker import _fill_repeats, _frame, columns

FILE_MODE = 0o644
"""Permissions of the files written (temporary files are created 0600)."""

_META_KEY = b"uph.fingerprint"
_CHUNKS = "chunks"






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
