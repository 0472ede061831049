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

import base64
import html
import io
import math
import os
from collections.abc import Sequence
from pathlib import Path
from typing import Any

import matplotlib.style
import numpy as np
import pandas as pd
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.figure import Figure

from uph.io import atomic_path
from uph.studies.study import Study
from uph.studies.sweep import FILE_MODE

__all__ = ["build_summary", "sensitivity", "write_summary"]

WORST_CASES = 10
"""Rows in the worst-case and failed-run tables."""

ITAE = "heading_itae_deg_s"
MAX_ERR = "heading_max_abs_error_deg"

_CSS = """
body { font-family: -apple-system, "Segoe UI", Helvetica, Arial, sans-serif; margin: 2em auto;
       max-width: 72em; padding: 0 1em; color: #222; line-height: 1.45; }
h1 { font-size: 1.5em; margin-bottom: 0.2em; }
h2 { font-size: 1.2em; margin-top: 2em; border-bottom: 1px solid #ccc; padding-bottom: 0.2em; }
table { border-collapse: collapse; margin: 0.8em 0; font-size: 0.9em; }
th, td { border: 1px solid #ccc; padding: 0.25em 0.6em; vertical-align: top; }
th { background: #f0f0f0; text-align: left; }
td.num { text-align: right; font-variant-numeric: tabular-nums; white-space: nowrap; }
img { max-width: 100%; }
p.note { color: #555; font-size: 0.9em; }
code { background: #f4f4f4; padding: 0 0.2em; }
"""


def write_summary(runs: pd.DataFrame, study: Study, path: str | Path) -> Path:
    """Write ``summary.html`` for the table ``runs`` of ``study`` (atomically, mode 0644)."""
    path = Path(path)
    with atomic_path(path, suffix=".tmp") as tmp:
        tmp.write_text(build_summary(runs, study), encoding="utf-8")
        os.chmod(tmp, FILE_MODE)
    return path


def build_summary(runs: pd.DataFrame, study: Study) -> str:
    """The HTML text of the summary (a pure function of its inputs)."""
    with matplotlib.style.context("default"):
        return _build(runs, study)


def _build(runs: pd.DataFrame, study: Study) -> str:
    controllers = list(study.controllers)
    ok = runs[runs["status"] == "ok"]
    parts = [
        "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n",
        f"<title>uph sweep {_e(study.name)} ({_e(study.study_id)})</title>\n",
        f"<style>{_CSS}</style>\n</head>\n<body>\n",
        f"<h1>Robustness study <code>{_e(study.name)}</code></h1>\n",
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
    parts.append("</body>\n</html>\n")
    return "".join(parts)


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
                      else ["-"] * 3)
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
                         _num(okv.median()) if okv.size else "-",
                         _num(mx.median()) if mx.size else "-"])
    head = [*keys, "controller", "success rate", "ITAE median [s deg]",
            "max |e| median [deg]"]
    return _table(head, rows, [True] * len(keys) + [False, True, True, True])


def sensitivity(runs: pd.DataFrame, study: Study, metric: str = ITAE) -> pd.DataFrame:
    """Spearman rank correlation of each numeric varied parameter with ``metric``.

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
    buf = io.BytesIO()
    fig.savefig(buf, format="png", dpi=100, metadata={"Software": None})
    data = base64.b64encode(buf.getvalue()).decode("ascii")
    return (f"<figure><img alt=\"{_e(alt)}\" src=\"data:image/png;base64,{data}\">"
            f"<figcaption>{_e(alt)}</figcaption></figure>\n")


# ----------------------------------------------------------------------------- helpers


def _e(text: Any) -> str:
    return html.escape(str(text), quote=True)


def _num(x: Any, digits: int = 4) -> str:
    try:
        v = float(x)
    except (TypeError, ValueError):
        return _e(x)
    return "-" if not math.isfinite(v) else f"{v:.{digits}g}"


def _pct(x: float) -> str:
    return "-" if not math.isfinite(x) else f"{100.0 * x:.1f} %"


def _fmt_value(x: Any) -> str:
    if isinstance(x, str):
        return x
    return _num(x, 6)


def _table(head: Sequence[str], rows: Sequence[Sequence[str]], numeric: Sequence[bool]) -> str:
    th = "".join(f"<th>{_e(h)}</th>" for h in head)
    body = []
    for r in rows:
        cells = "".join(f"<td class=\"num\">{_e(v)}</td>" if n else f"<td>{_e(v)}</td>"
                        for v, n in zip(r, numeric, strict=True))
        body.append(f"<tr>{cells}</tr>\n")
    return f"<table>\n<tr>{th}</tr>\n{''.join(body)}</table>\n"
