"""``uph compare``: several controllers on the same boat and the same reference.

Writes, into ``DIR``::

    DIR/compare.html   self-contained page (the one HTML kit): setup, metrics, figure
    DIR/compare.png    heading, heading error, rudder, surge; one colour per controller
    DIR/metrics.json   {"uph_version", "scenario", "model", "dt_s", "duration_s",
                        "overrides", "controllers", "runs": [the reproduce runs[] schema,
                        with the rudder effort keys, "status" and "error" per run]}

Every controller goes through the same ``uph.simulate(scenario, controller=..., ...)`` call,
so a registered id, a baseline or a user's ``package.module:attr`` are compared alike.
Every run is simulated before anything is written, and each file is written atomically: a
bad id or value leaves ``DIR`` untouched.
"""

from __future__ import annotations

import json
import os
from collections.abc import Sequence
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path
from typing import Any

from uph._version import __version__
from uph.analysis.metrics import metrics as run_metrics
from uph.analysis.runmetrics import RunMetrics
from uph.errors import ParameterError, SimulationDiverged
from uph.io import write_bytes, write_text
from uph.params import Params
from uph.report.comparison import render_compare
from uph.report.kit import figure_png, paper_name
from uph.report.runplots import DPI, compare_figure
from uph.sim.simulate import simulate

__all__ = ["compare", "parse_controllers"]


def parse_controllers(text: str | Sequence[str]) -> tuple[str, ...]:
    """Controller ids from ``A,B,C`` (or several such strings), in order, without repeats.

    Parameters
    ----------
    text : str or sequence of str
        Comma-separated ids (``uph compare --controllers``).

    Returns
    -------
    tuple of str

    Raises
    ------
    uph.errors.ParameterError
        No id, an empty item, or an id given twice.

    >>> parse_controllers("tsmc-2nd, ptsmc-2nd")
    ('tsmc-2nd', 'ptsmc-2nd')
    """
    parts = [text] if isinstance(text, str) else list(text)
    ids = [p.strip() for chunk in parts for p in chunk.split(",")]
    if not ids or any(not i for i in ids):
        raise ParameterError(f"--controllers '{','.join(parts)}': expected ID[,ID...] "
                             "(see `uph list`)")
    dup = sorted({i for i in ids if ids.count(i) > 1})
    if dup:
        raise ParameterError(f"--controllers: {', '.join(dup)} given twice")
    return tuple(ids)


def _check_out(out: Path) -> None:
    if out.exists() and not out.is_dir():
        raise ParameterError(f"--out '{out}': exists and is not a directory")
    probe = out if out.exists() else next((p for p in out.absolute().parents if p.exists()),
                                          None)
    if probe is None or not os.access(probe, os.W_OK):
        raise ParameterError(f"--out '{out}': directory is not writable")


def compare(scenario: str, controllers: Sequence[str], out: str | Path,
            model: str | Params = "paper", dt: float = 1e-3,
            overrides: dict[str, float | str] | None = None,
            duration: float | None = None, workers: int | None = None) -> dict[str, Any]:
    """Run several controllers on the same boat and write the comparison.

    Parameters
    ----------
    scenario : str
        Scenario id (``uph list``).
    controllers : sequence of str
        Controller ids (or anything ``uph.simulate(controller=...)`` takes), in legend order.
    out : str or Path
        Output directory (created if needed).
    model : str or Params
        ``"paper"``, ``"physical"`` or a parameter set.
    dt : float
        RK4 step [s].
    overrides : dict, optional
        Parameter overrides of the simulated boat (``--set``), the same for every run.
    duration : float, optional
        Simulated time [s]; the scenario's if omitted.
    workers : int, optional
        Threads for the runs (default: every core; the compiled loop releases the GIL).

    Returns
    -------
    dict
        The ``metrics.json`` document.

    Raises
    ------
    uph.errors.ParameterError
        A bad id, key, value or ``out``; nothing is written then.
    """
    ids = parse_controllers(list(controllers))
    out = Path(out)
    _check_out(out)

    def one(cid: str) -> tuple[str, Any, str]:
        try:
            return cid, simulate(scenario, controller=cid, model=model, dt=dt,
                                 overrides=overrides, duration=duration), ""
        except SimulationDiverged as exc:
            return cid, None, str(exc)

    for cid in ids:  # bad input is refused here, before any file and any long run
        try:
            simulate(scenario, controller=cid, model=model, dt=dt, overrides=overrides,
                     duration=0.01)
        except SimulationDiverged:
            pass
    with ThreadPoolExecutor(max_workers=workers or os.cpu_count() or 1) as pool:
        results = list(pool.map(one, ids))

    runs: dict[str, Any] = {}
    doc_runs: list[dict[str, Any]] = []
    empty = {k: v for k, v in RunMetrics().to_dict().items() if isinstance(v, dict)}
    for cid, ds, err in results:
        if ds is None:
            doc_runs.append({"scenario": scenario, "controller": cid,
                             "model": model if isinstance(model, str) else model.name,
                             "dt_s": dt, "duration_s": None, **empty, "status": "diverged",
                             "error": err})
            continue
        runs[paper_name(cid)] = ds
        doc_runs.append({**run_metrics(ds), "status": "ok"})
    first = next(iter(runs.values()), None)
    doc: dict[str, Any] = {
        "uph_version": __version__, "scenario": scenario,
        "model": model if isinstance(model, str) else model.name, "dt_s": dt,
        "duration_s": None if first is None else float(first.attrs.get("duration_s", 0.0)),
        "overrides": {k: v for k, v in (overrides or {}).items()},
        "controllers": list(ids), "runs": doc_runs,
    }
    title = (f"uph compare — {scenario} (model: {doc['model']}, dt = {dt:g} s)"
             + (f", {len(ids) - len(runs)} diverged" if len(runs) < len(ids) else ""))
    png = b""
    if runs:
        fig = compare_figure(runs, title)
        try:
            png = figure_png(fig, dpi=DPI)
        finally:
            fig.clear()
    out.mkdir(parents=True, exist_ok=True)
    write_text(out / "metrics.json", json.dumps(doc, indent=2) + "\n")
    if png:
        write_bytes(out / "compare.png", png)
    write_text(out / "compare.html", render_compare(doc, png))
    return doc
