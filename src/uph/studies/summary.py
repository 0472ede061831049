"""The self-contained ``summary.html`` of a robustness study.

One HTML file: inline CSS, figures embedded as base64 PNG ``data:`` URIs, no script and no
external resource, so it opens offline. Sections: the study; success rate per controller
(and how often each controller is the best on the same boat); distributions of the heading
max error and ITAE (box plots and empirical CDFs); the grid points, when there is a grid;
the sensitivity ranking of the varied parameters; the worst cases and the failed runs with
their parameters. All text from the inputs is HTML-escaped; the file is written atomically.

The sensitivity of a parameter is the Spearman rank correlation of its values with the
heading ITAE over the ``ok`` runs of one controller; the ranking sorts by the largest
``|rho|`` over the controllers.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from pathlib import Path
from typing import Any

import matplotlib.style
import numpy as np
import pandas as pd
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.figure import Figure

from uph.io import write_text
from uph.report.kit import MISSING, esc, figure_png, img_tag, num, page, pct, table
from uph.studies.study import Study

__all__ = ["build_summary", "sensitivity", "write_summary"]

WORST_CASES = 10
"""Rows in the worst-case and failed-run tables."""

ITAE = "heading_itae_deg_s"
MAX_ERR = "heading_max_abs_error_deg"

def write_summary(runs: pd.DataFrame, study: Study, path: str | Path) -> Path:
    """Write ``summary.html`` for the table ``runs`` of ``study`` (atomically).

    Parameters
    ----------
    runs : pandas.DataFrame
        The study's table (``runs.parquet``).
    study : Study
        The study it belongs to.
    path : str or Path
        The HTML file to write.

    Returns
    -------
    Path
        ``path``.
    """
    return write_text(path, build_summary(runs, study))


def build_summary(runs: pd.DataFrame, study: Study) -> str:
    """The HTML text of the summary (a pure function of its inputs).

    Parameters
    ----------
    runs : pandas.DataFrame
        The study's table (``runs.parquet``).
    study : Study
        The study it belongs to.

    Returns
    -------
    str
        The page (:func:`uph.report.kit.page`).
    """
    with matplotlib.style.context("default"):
        return _build(runs, study)


def _build(runs: pd.DataFrame, study: Study) -> str:
    controllers = list(study.controllers)
    ok = runs[runs["status"] == "ok"]
    parts = [
        _study_section(runs, study),
        "<h2>Success rate</h2>\n",
        _success_table(runs, study),
        "<h2>Distributions</h2>\n",
    ]
    if ok.empty:
        parts.append("<p>No run finished; there is nothing to plot.</p>\n")
    else:
        parts.append(_stats_table(ok, controllers))
        parts.append(_img(_box_figure(ok, controllers),
                          "Box plots of the heading max error and ITAE per controller"))
        parts.append(_img(_cdf_figure(ok, controllers),
                          "Empirical CDFs of the heading max error and ITAE per controller"))
    if study.grid:
        parts += ["<h2>Grid points</h2>\n", _grid_table(runs, study)]
    parts += ["<h2>Sensitivity</h2>\n", _sensitivity_section(runs, study)]
    parts += ["<h2>Worst cases</h2>\n", _worst_table(ok, study)]
    failed = runs[runs["status"] != "ok"]
    if not failed.empty:
        parts += ["<h2>Failed runs</h2>\n", _failed_table(failed, study)]
    return page(f"uph sweep {study.name} ({study.study_id})",
                f"Robustness study <code>{esc(study.name)}</code>", "".join(parts))


# ---------------------------------------------------------------------------- sections


def _study_section(runs: pd.DataFrame, study: Study) -> str:
    rows = [
        ("study id", study.study_id),
        ("scenario / model", f"{study.scenario} / {study.model}"),
        ("controllers", ", ".join(study.controllers)),
        ("runs", f"{len(runs)} = {study.samples} samples x {study.n_grid} grid point(s) x "
                 f"{len(study.controllers)} controller(s)"),
        ("seed", str(study.seed)),
        ("duration / dt", f"{'scenario' if study.duration is None else f'{study.duration:g} s'}"
                          f" / {study.dt:g} s"),
    ]
    rows += [(f"vary {k}", d.describe()) for k, d in study.vary]
    rows += [(f"grid {k}", ", ".join(map(_fmt_value, v))) for k, v in study.grid]
    body = "".join(f"<tr><th>{_e(k)}</th><td>{_e(v)}</td></tr>\n" for k, v in rows)
    return f"<table>\n{body}</table>\n"


def _success_table(runs: pd.DataFrame, study: Study) -> str:
    wins = _wins(runs, study)
    rows = []
    for c in study.controllers:
        sub = runs[runs["controller"] == c]
        n = len(sub)
        counts = [int((sub["status"] == s).sum()) for s in ("ok", "diverged", "error")]
        rate = counts[0] / n if n else math.nan
        rows.append([c, str(n), *map(str, counts), _pct(rate), _pct(wins.get(c, math.nan))])
    head = ["controller", "runs", "ok", "diverged", "error", "success rate",
            "best ITAE on the same boat"]
    note = ""
    if len(study.controllers) > 1:
        note = ("<p class=\"note\">The last column is the share of boats (sample and grid "
                "point) on which the controller has the lowest heading ITAE, over the boats on "
                "which every controller finished; a tie shares the boat.</p>\n")
    return _table(head, rows, [False] + [True] * 6) + note


def _wins(runs: pd.DataFrame, study: Study) -> dict[str, float]:
    if len(study.controllers) < 2:
        return {}
    boat = ["sample", *study.grid_keys]
    ok = runs[runs["status"] == "ok"]
    # a boat on which every controller's row repeats an earlier run (keys none of them
    # reads) is a comparison already counted: leave it out
    repeat = ok["message"].str.startswith("same as run")
    ok = ok[~repeat.groupby([ok[k] for k in boat], sort=False).transform("all")]
    complete = ok.groupby(boat, sort=False)["controller"].transform("count") == len(
        study.controllers)
    ok = ok[complete & ok[ITAE].notna()]
    if ok.empty:
        return {}
    best = ok[ITAE] <= ok.groupby(boat, sort=False)[ITAE].transform("min") * (1 + 1e-9)
    share = best / best.groupby([ok[k] for k in boat], sort=False).transform("sum")
    n_boats = ok.groupby(boat, sort=False).ngroups
    return {c: float(share[ok["controller"] == c].sum()) / n_boats for c in study.controllers}


def _stats_table(ok: pd.DataFrame, controllers: Sequence[str]) -> str:
    rows = []
    for c in controllers:
        sub = ok[ok["controller"] == c]
        cells = [c, str(len(sub))]
        for col in (MAX_ERR, ITAE):
            v = sub[col].dropna().to_numpy()
            cells += ([_num(np.median(v)), _num(np.quantile(v, 0.9)), _num(v.max())] if v.size
                      else [MISSING] * 3)
        rows.append(cells)
    head = ["controller", "ok runs", "max |e| median [deg]", "p90", "max",
            "ITAE median [s deg]", "p90", "max"]
    return _table(head, rows, [False] + [True] * 7)


def _grid_table(runs: pd.DataFrame, study: Study) -> str:
    keys = list(study.grid_keys)
    rows = []
    for values, sub in runs.groupby(keys, sort=False):
        vals = values if isinstance(values, tuple) else (values,)
        for c in study.controllers:
            s = sub[sub["controller"] == c]
            okv = s.loc[s["status"] == "ok", ITAE].dropna()
            mx = s.loc[s["status"] == "ok", MAX_ERR].dropna()
            rows.append([*map(_fmt_value, vals), c,
                         _pct((s["status"] == "ok").mean() if len(s) else math.nan),
                         _num(okv.median()) if okv.size else MISSING,
                         _num(mx.median()) if mx.size else MISSING])
    head = [*keys, "controller", "success rate", "ITAE median [s deg]",
            "max |e| median [deg]"]
    return _table(head, rows, [True] * len(keys) + [False, True, True, True])


def sensitivity(runs: pd.DataFrame, study: Study, metric: str = ITAE) -> pd.DataFrame:
    """Spearman rank correlation of each numeric varied parameter with ``metric``.

    Parameters
    ----------
    runs : pandas.DataFrame
        The study's table.
    study : Study
        The study.
    metric : str
        Metric column (default: the heading ITAE).

    Returns
    -------
    pandas.DataFrame
        Index: parameter keys, sorted by the largest ``|rho|`` over the controllers;
        columns: the controllers. NaN where a parameter does not vary among the ``ok`` runs
        of a controller or fewer than three runs are ``ok``.
    """
    keys = [k for k in study.param_keys if pd.api.types.is_numeric_dtype(runs[k])]
    ok = runs[(runs["status"] == "ok") & runs[metric].notna()]
    table = pd.DataFrame(index=keys, columns=list(study.controllers), dtype=float)
    for c in study.controllers:
        sub = ok[ok["controller"] == c]
        for k in keys:
            table.loc[k, c] = _spearman(sub[k].to_numpy(float), sub[metric].to_numpy(float))
    if keys:
        order = table.abs().max(axis=1).fillna(-1.0).sort_values(ascending=False,
                                                                 kind="stable").index
        table = table.loc[order]
    return table


def _spearman(x: np.ndarray, y: np.ndarray) -> float:
    if x.size < 3:
        return math.nan
    rx = pd.Series(x).rank().to_numpy()
    ry = pd.Series(y).rank().to_numpy()
    sx, sy = rx.std(), ry.std()
    if sx == 0.0 or sy == 0.0:
        return math.nan
    return float(np.mean((rx - rx.mean()) * (ry - ry.mean())) / (sx * sy))


def _sensitivity_section(runs: pd.DataFrame, study: Study) -> str:
    table = sensitivity(runs, study)
    if table.empty:
        return "<p>No numeric parameter is varied.</p>\n"
    rows = []
    for rank, (key, row) in enumerate(table.iterrows(), start=1):
        rows.append([str(rank), str(key), *(_num(v, 3) for v in row.to_numpy())])
    head = ["rank", "parameter", *(f"rho ({c})" for c in table.columns)]
    note = ("<p class=\"note\">Spearman rank correlation of each parameter with the heading "
            "ITAE over the runs that finished, per controller; ranked by the largest |rho|. "
            "A positive rho means larger values give a larger (worse) ITAE.</p>\n")
    return note + _table(head, rows, [True, False] + [True] * len(table.columns))


def _worst_table(ok: pd.DataFrame, study: Study) -> str:
    if ok.empty:
        return "<p>No run finished.</p>\n"
    worst = ok.sort_values([MAX_ERR, "run_index"], ascending=[False, True],
                           kind="stable").head(WORST_CASES)
    keys = list(study.param_keys)
    rows = [[str(r["run_index"]), str(r["sample"]), str(r["controller"]),
             *(_fmt_value(r[k]) for k in keys), _num(r[MAX_ERR]), _num(r[ITAE])]
            for _, r in worst.iterrows()]
    head = ["run", "sample", "controller", *keys, "max |e| [deg]", "ITAE [s deg]"]
    note = (f"<p class=\"note\">The {WORST_CASES} finished runs with the largest heading "
            "error.</p>\n")
    return note + _table(head, rows, [True, True, False] + [True] * (len(keys) + 2))


def _failed_table(failed: pd.DataFrame, study: Study) -> str:
    keys = list(study.param_keys)
    shown = failed.head(WORST_CASES)
    rows = [[str(r["run_index"]), str(r["sample"]), str(r["controller"]),
             *(_fmt_value(r[k]) for k in keys), str(r["status"]), str(r["message"])]
            for _, r in shown.iterrows()]
    head = ["run", "sample", "controller", *keys, "status", "message"]
    note = (f"<p class=\"note\">{len(failed)} run(s) did not finish; the first "
            f"{len(shown)} are listed.</p>\n")
    return note + _table(head, rows, [True, True, False] + [True] * len(keys) + [False, False])


# ----------------------------------------------------------------------------- figures


def _metric_panels() -> tuple[Figure, list[tuple[Any, str, str]]]:
    """A two-panel figure and (axes, column, label) for heading max |e| and ITAE."""
    fig = Figure(figsize=(10, 4))
    FigureCanvasAgg(fig)
    axes = fig.subplots(1, 2)
    return fig, [(axes[0], MAX_ERR, "heading max |e| [deg]"),
                 (axes[1], ITAE, "heading ITAE [s deg]")]


def _box_figure(ok: pd.DataFrame, controllers: Sequence[str]) -> Figure:
    fig, panels = _metric_panels()
    for ax, col, label in panels:
        data = [ok.loc[ok["controller"] == c, col].dropna().to_numpy() for c in controllers]
        present = [(c, d) for c, d in zip(controllers, data, strict=True) if d.size]
        if present:
            ax.boxplot([d for _, d in present], tick_labels=[c for c, _ in present])
        ax.set_ylabel(label)
        ax.grid(True, alpha=0.3)
        _maybe_log(ax, np.concatenate([d for _, d in present]) if present else np.array([]),
                   "y")
    fig.tight_layout()
    return fig


def _cdf_figure(ok: pd.DataFrame, controllers: Sequence[str]) -> Figure:
    fig, panels = _metric_panels()
    for ax, col, label in panels:
        allv = []
        for c in controllers:
            v = np.sort(ok.loc[ok["controller"] == c, col].dropna().to_numpy())
            if v.size:
                ax.step(np.concatenate(([v[0]], v)), np.arange(v.size + 1) / v.size,
                        where="post", label=c)
                allv.append(v)
        ax.set_xlabel(label)
        ax.set_ylabel("fraction of runs")
        ax.set_ylim(0.0, 1.02)
        ax.grid(True, alpha=0.3)
        if allv:
            ax.legend(loc="lower right")
            _maybe_log(ax, np.concatenate(allv), "x")
    fig.tight_layout()
    return fig


def _maybe_log(ax: Any, values: np.ndarray, axis: str) -> None:
    v = values[np.isfinite(values) & (values > 0)]
    if v.size and v.size == values.size and v.max() / v.min() > 100.0:
        (ax.set_yscale if axis == "y" else ax.set_xscale)("log")


def _img(fig: Figure, alt: str) -> str:
    return (f"<figure>{img_tag(figure_png(fig), alt)}"
            f"<figcaption>{esc(alt)}</figcaption></figure>\n")


# ----------------------------------------------------------------------------- helpers


def _e(text: Any) -> str:
    return esc(text)


def _num(x: Any, digits: int = 4) -> str:
    try:
        v = float(x)
    except (TypeError, ValueError):
        return str(x)
    return num(v, digits)


def _pct(x: float) -> str:
    return pct(x)


def _fmt_value(x: Any) -> str:
    if isinstance(x, str):
        return x
    return _num(x, 6)


def _table(head: Sequence[str], rows: Sequence[Sequence[str]], numeric: Sequence[bool]) -> str:
    """A kit table from plain-text cells (escaped here)."""
    return table([esc(h) for h in head], [[esc(v) for v in r] for r in rows], numeric) + "\n"
