"""The self-contained HTML report of a reproduction.

:func:`build_report` writes one HTML file: inline CSS, figures embedded as base64
``data:`` URIs, no script, no external resource or address of any kind, so it opens offline.
The output is a pure function of the inputs (no timestamps, stable ordering and number
formatting): the same inputs give byte-identical files. All text from the inputs is
HTML-escaped. The file is written atomically (temporary file in the same directory, then
:func:`os.replace`).

Sections, in order: title and summary; Table 5 (paper vs measured, per model); the paper
claims; the figures with captions; the modelling assumptions (links into ``docs/model.md``);
the sensitivity study; the per-run metrics.
"""

from __future__ import annotations

import base64
import html
import math
from collections.abc import Iterable, Mapping, Sequence
from pathlib import Path
from typing import Any
from urllib.parse import quote

from uph.control import CONTROLLERS, PAPER_CONTROLLERS
from uph.io import write_text
from uph.report.figures import OPEN_LOOP, RUDDER_SCENARIO, Runs, figure_spec
from uph.scenarios.registry import PAPER_SCENARIOS

__all__ = ["PAPER_TABLE5", "build_report"]

PAPER_TITLE = ("Predefined-Time and Prescribed-Performance Control Methods Combined with "
               "Second-Order Terminal Sliding Mode Control for an Unmanned Planing Hull System "
               "with Input Delay and Unknown Disturbance")

TABLE5_SCENARIO = "paper-porpoising"
TABLE5_BASE = "ptsmc-2nd"
TABLE5_PROPOSED = "pptsmc-2nd"

PAPER_TABLE5: dict[str, float] = {
    "itae_base": 4557.0,
    "itae_proposed": 3574.0,
    "itae_ratio": 0.78,
    "max_base": 7.02,
    "max_proposed": 2.58,
    "max_ratio": 0.37,
}
"""Table 5 of the paper: ITAE [s·deg] and max |e| [deg] of PTSMC_2nd and P&PTSMC_2nd, and the
ratios P&PTSMC_2nd / PTSMC_2nd the table prints as percentages."""

MODEL_ORDER = ("paper", "physical")

_STATUS_CLASS = {
    "reproduced": "ok",
    "partial": "partial",
    "not-reproduced": "bad",
}

_CSS = """
body { font-family: -apple-system, "Segoe UI", Helvetica, Arial, sans-serif; margin: 2em auto;
       max-width: 72em; padding: 0 1em; color: #222; line-height: 1.45; }
h1 { font-size: 1.5em; margin-bottom: 0.2em; }
h1 small { display: block; font-size: 0.6em; font-weight: normal; color: #555; }
h2 { font-size: 1.2em; margin-top: 2em; border-bottom: 1px solid #ccc; padding-bottom: 0.2em; }
h3 { font-size: 1.05em; }
nav { font-size: 0.9em; }
nav a { margin-right: 1em; }
table { border-collapse: collapse; margin: 0.8em 0; font-size: 0.9em; }
th, td { border: 1px solid #ccc; padding: 0.25em 0.6em; vertical-align: top; }
th { background: #f0f0f0; text-align: left; }
td.num { text-align: right; font-variant-numeric: tabular-nums; white-space: nowrap; }
tr.paper td { background: #fafaf0; }
.status { font-weight: bold; padding: 0.1em 0.5em; border-radius: 0.3em; white-space: nowrap; }
.status.ok { background: #d8f0d8; color: #1a5e1a; }
.status.partial { background: #fbeccb; color: #7a5200; }
.status.bad { background: #f6d5d5; color: #8a1c1c; }
.status.other { background: #e6e6e6; color: #444; }
figure { margin: 1.5em 0; }
figure img { max-width: 100%; height: auto; border: 1px solid #ddd; }
figcaption { font-size: 0.9em; color: #333; max-width: 60em; }
.note { color: #555; font-size: 0.9em; }
code { font-size: 0.95em; }
"""


# ----------------------------------------------------------------------------- helpers


def _esc(text: Any) -> str:
    """HTML-escape any value's text; also break ``://`` so no address appears verbatim."""
    return html.escape(str(text), quote=True).replace("://", ":&#47;&#47;")


def _num(x: Any, digits: int = 4) -> str:
    """A number as table text: None -> em dash; large values without decimals."""
    if x is None:
        return "—"
    if isinstance(x, bool):
        return "yes" if x else "no"
    if isinstance(x, int):
        return str(x)
    if isinstance(x, float):
        if not math.isfinite(x):
            return "non-finite"
        if abs(x) >= 10.0 ** digits:
            return f"{x:.0f}"
        return f"{x:.{digits}g}"
    if isinstance(x, (list, tuple)):
        return ", ".join(_num(v, digits) for v in x)
    return str(x)


def _ratio(num: Any, den: Any) -> float | None:
    try:
        n, d = float(num), float(den)
    except (TypeError, ValueError):
        return None
    if not (math.isfinite(n) and math.isfinite(d)) or d == 0.0:
        return None
    return n / d


def _get(d: Any, *keys: str) -> Any:
    """``d[k1][k2]...``, None where any level is missing."""
    for k in keys:
        if not isinstance(d, Mapping) or k not in d:
            return None
        d = d[k]
    return d


def _paper_name(controller_id: Any) -> str:
    spec = CONTROLLERS.get(str(controller_id))
    return spec.paper_name if spec is not None else str(controller_id)


def _order(values: Iterable[str], preferred: Sequence[str]) -> list[str]:
    """Distinct values: those in ``preferred`` first, in its order, then the rest sorted."""
    seen = set(values)
    return [v for v in preferred if v in seen] + sorted(seen - set(preferred))


def _row_key(run: Mapping[str, Any]) -> tuple[int, str, int, str, int, str]:
    sc, ctrl, model = (str(run.get(k, "")) for k in ("scenario", "controller", "model"))
    scen_order = (*PAPER_SCENARIOS, "rudder-step")
    return (scen_order.index(sc) if sc in scen_order else len(scen_order), sc,
            PAPER_CONTROLLERS.index(ctrl) if ctrl in PAPER_CONTROLLERS else 99, ctrl,
            MODEL_ORDER.index(model) if model in MODEL_ORDER else 99, model)


def _table(header: Sequence[str], rows: Iterable[Sequence[str]], numeric: Sequence[bool],
           row_classes: Sequence[str] | None = None) -> str:
    """A table from already-escaped cells."""
    out = ["<table>", "<thead><tr>" + "".join(f"<th>{h}</th>" for h in header) + "</tr></thead>",
           "<tbody>"]
    for i, row in enumerate(rows):
        cls = f' class="{row_classes[i]}"' if row_classes and row_classes[i] else ""
        cells = "".join(f'<td class="num">{c}</td>' if numeric[j] else f"<td>{c}</td>"
                        for j, c in enumerate(row))
        out.append(f"<tr{cls}>{cells}</tr>")
    out += ["</tbody>", "</table>"]
    return "\n".join(out)


def _runs_list(metrics_doc: Mapping[str, Any]) -> list[Mapping[str, Any]]:
    runs = metrics_doc.get("runs") or []
    return [r for r in runs if isinstance(r, Mapping)]


def _models(runs: Runs, metrics_doc: Mapping[str, Any]) -> list[str]:
    found = {k[2] for k in runs} | {str(r.get("model")) for r in _runs_list(metrics_doc)
                                    if r.get("model") is not None}
    return _order(found, MODEL_ORDER)


# ---------------------------------------------------------------------------- sections


def _summary(runs: Runs, metrics_doc: Mapping[str, Any], models: Sequence[str]) -> str:
    version = metrics_doc.get("uph_version", "unknown")
    claims = [c for c in metrics_doc.get("claims") or [] if isinstance(c, Mapping)]
    counts: dict[str, int] = {}
    for c in claims:
        s = str(c.get("status", "unknown"))
        counts[s] = counts.get(s, 0) + 1
    status_text = ", ".join(f"{n} {s}" for s, n in sorted(counts.items())) or "none checked"
    expected = [k for m in models for k in ((RUDDER_SCENARIO, OPEN_LOOP, m),
                                             *((s, c, m) for s in PAPER_SCENARIOS
                                               for c in PAPER_CONTROLLERS))]
    missing = [k for k in expected if k not in runs]
    text = (
        f"This report reproduces Section 4 of the paper with uph {_esc(version)}: the step "
        f"(Sec. 4.1), sine (Sec. 4.2) and pitching-moment disturbance (Sec. 4.3) runs of the "
        f"controllers TSMC_1st, TSMC_2nd, PTSMC_2nd and P&amp;PTSMC_2nd, for the model(s) "
        f"{_esc(', '.join(models) or 'none')}. {len(runs)} run(s) were simulated. Table 5 "
        f"compares the paper's ITAE and maximum heading error under the disturbance with the "
        f"measured ones; the claims table checks the paper's statements one by one "
        f"({_esc(status_text)}); the figures redraw Figures 5-11 from the runs. "
        f"The model assumptions the paper leaves open are listed with links to their "
        f"documentation."
    )
    if missing:
        text += (" Missing runs (diverged or not simulated; left out of the figures): "
                 + _esc("; ".join("/".join(k) for k in missing)) + ".")
    return f"<p>{text}</p>"


def _table5(metrics_doc: Mapping[str, Any], models: Sequence[str]) -> str:
    by_key = {(str(r.get("scenario")), str(r.get("controller")), str(r.get("model"))): r
              for r in _runs_list(metrics_doc)}
    p = PAPER_TABLE5
    header = ["source", "ITAE PTSMC_2nd [s·deg]", "ITAE P&amp;PTSMC_2nd [s·deg]", "ITAE ratio",
              "max |e| PTSMC_2nd [deg]", "max |e| P&amp;PTSMC_2nd [deg]", "max |e| ratio"]
    rows = [["paper (Table 5)", _num(p["itae_base"]), _num(p["itae_proposed"]),
             f"{p['itae_ratio']:.2f}", _num(p["max_base"], 3), _num(p["max_proposed"], 3),
             f"{p['max_ratio']:.2f}"]]
    classes = ["paper"]
    for m in models:
        base = by_key.get((TABLE5_SCENARIO, TABLE5_BASE, m))
        prop = by_key.get((TABLE5_SCENARIO, TABLE5_PROPOSED, m))
        ib, ip = _get(base, "heading", "itae_deg_s"), _get(prop, "heading", "itae_deg_s")
        mb, mp = (_get(base, "heading", "max_abs_error_deg"),
                  _get(prop, "heading", "max_abs_error_deg"))
        ri, rm = _ratio(ip, ib), _ratio(mp, mb)
        rows.append([f"measured, model <code>{_esc(m)}</code>", _num(ib), _num(ip),
                     "—" if ri is None else f"{ri:.2f}", _num(mb, 3), _num(mp, 3),
                     "—" if rm is None else f"{rm:.2f}"])
        classes.append("")
    note = ("<p class=\"note\">Heading error of the <code>paper-porpoising</code> runs "
            "(Sec. 4.3). Ratio = P&amp;PTSMC_2nd / PTSMC_2nd; the paper prints them as "
            "78 % and 37 % (its text says the values &quot;decreased by 78% and 37%&quot;, "
            "but 3574/4557 = 0.78 and 2.58/7.02 = 0.37 are the remaining fractions). The "
            "paper's column header reads &quot;PSMC_2nd&quot;, a typo for PTSMC_2nd. "
            "ITAE = ∫ t |e(t)| dt over the whole run, in s·deg.</p>")
    return _table(header, rows, [False, True, True, True, True, True, True], classes) + "\n" + note


def _status_badge(status: Any) -> str:
    s = "unknown" if status is None else str(status)
    cls = _STATUS_CLASS.get(s, "other")
    return f'<span class="status {cls}">{_esc(s)}</span>'


def _claims(metrics_doc: Mapping[str, Any]) -> str:
    claims = [c for c in metrics_doc.get("claims") or [] if isinstance(c, Mapping)]
    if not claims:
        return '<p class="note">No claims were checked.</p>'
    rows = [[f"<code>{_esc(c.get('id', ''))}</code>", _esc(_num(c.get("model"))),
             _esc(_num(c.get("paper"))), _esc(_num(c.get("measured"))),
             _status_badge(c.get("status")), _esc(c.get("note") or ""),
             "" if c.get("status") == "reproduced" else _esc(c.get("depends_on") or "")]
            for c in claims]
    return _table(["id", "model", "paper", "measured", "status", "rule",
                   "not reproduced? it depends on"], rows,
                  [False, False, True, True, False, False, False])


def _figure_model(path: Path, stem: str) -> str:
    name = path.name
    return name[len(stem) + 1:-len(".png")] if name.startswith(stem + "-") else ""


def _figures(figures: Sequence[Path], runs: Runs) -> str:
    if not figures:
        return '<p class="note">No figures were made.</p>'
    out = []
    for path in figures:
        path = Path(path)
        data = base64.b64encode(path.read_bytes()).decode("ascii")
        spec = figure_spec(path)
        if spec is None:
            caption = _esc(path.name)
            alt = caption
        else:
            model = _figure_model(path, spec.stem)
            missing = [f"{_paper_name(c)} ({s})" for s, c in spec.runs
                       if (s, c, model) not in runs]
            caption = (f"<strong>Figure {spec.number}</strong> (model <code>{_esc(model)}"
                       f"</code>). Paper: {_esc(spec.paper_caption)}")
            if spec.note:
                caption += f" <em>Here:</em> {_esc(spec.note)}"
            if missing:
                caption += " <em>Missing runs, not drawn:</em> " + _esc(", ".join(missing)) + "."
            alt = _esc(f"Figure {spec.number}, model {model}: {spec.title}")
        out.append(f'<figure id="{_esc(path.stem)}">\n<img alt="{alt}" '
                   f'src="data:image/png;base64,{data}">\n'
                   f"<figcaption>{caption} <span class=\"note\">[{_esc(path.name)}]</span>"
                   "</figcaption>\n</figure>")
    return "\n".join(out)


def _assumptions(assumptions: Sequence[tuple[str, str]], docs_href: str) -> str:
    if not assumptions:
        return '<p class="note">No assumptions listed.</p>'
    items = []
    for text, anchor in assumptions:
        href = f"{docs_href}#{quote(str(anchor), safe='-_.~')}"
        items.append(f'<li>{_esc(text)} (<a href="{_esc(href)}">{_esc(href)}</a>)</li>')
    return "<ul>\n" + "\n".join(items) + "\n</ul>"


def _sensitivity(sensitivity: Sequence[Mapping[str, Any]]) -> str:
    if not sensitivity:
        return '<p class="note">No sensitivity study was run.</p>'
    # optional columns, shown when any row has them
    has_model = any("model" in s for s in sensitivity)
    has_nominal = any("nominal" in s for s in sensitivity)
    header = (["model"] if has_model else []) + ["parameter", "value"] + (
        ["nominal"] if has_nominal else []) + ["ITAE ratio", "max |e| ratio"]
    rows = []
    for s in sensitivity:
        row = [_esc(_num(s.get("model")))] if has_model else []
        row += [_esc(s.get("parameter", "")), _esc(s.get("value", ""))]
        if has_nominal:
            row.append(_esc(_num(s.get("nominal"))))
        row += [_esc(_num(s.get("itae_ratio"), 3)), _esc(_num(s.get("max_error_ratio"), 3))]
        rows.append(row)
    note = ("<p class=\"note\">Ratios P&amp;PTSMC_2nd / PTSMC_2nd of the Table 5 quantities "
            f"when one parameter is changed (paper: {PAPER_TABLE5['itae_ratio']:.2f} and "
            f"{PAPER_TABLE5['max_ratio']:.2f}; — where a run diverged). A parameter the "
            "controllers know exactly (t_d, x_delta) cancels in the model inversion and moves "
            "nothing; the plant-only ones (kappa_c, D_66, K_55) show what the ratios hang on."
            "</p>")
    numeric = [False] * (len(header) - 2) + [True, True]
    return note + "\n" + _table(header, rows, numeric)


def _run_metrics(metrics_doc: Mapping[str, Any]) -> str:
    runs = sorted(_runs_list(metrics_doc), key=_row_key)
    if not runs:
        return '<p class="note">No run metrics.</p>'
    header = ["scenario", "controller", "model", "status", "heading ITAE [s·deg]",
              "max |e| [deg]", "heading settling [s]", "surge settling [s]",
              "rudder max [deg]", "thrust max [N]"]
    rows = []
    for r in runs:
        status = str(r.get("status", "ok"))
        cell = _esc(status) if status == "ok" else _status_badge_text(status, r.get("error"))
        rows.append([f"<code>{_esc(r.get('scenario', ''))}</code>",
                     _esc(_paper_name(r.get("controller", ""))),
                     f"<code>{_esc(r.get('model', ''))}</code>", cell,
                     _esc(_num(_get(r, "heading", "itae_deg_s"))),
                     _esc(_num(_get(r, "heading", "max_abs_error_deg"), 3)),
                     _esc(_num(_get(r, "heading", "settling_time_s"), 3)),
                     _esc(_num(_get(r, "surge", "settling_time_s"), 3)),
                     _esc(_num(_get(r, "rudder", "max_abs_deg"), 3)),
                     _esc(_num(_get(r, "thrust", "max_abs_n"), 4))])
    note = ("<p class=\"note\">Settling: the last time |e| leaves a 2 % band of the step size "
            "(— where there is no step, the run has not settled, or it diverged).</p>")
    return _table(header, rows, [False] * 4 + [True] * 6) + "\n" + note


def _status_badge_text(status: str, error: Any) -> str:
    """A red badge for a run that did not finish, with its error as the text after it."""
    text = f'<span class="status bad">{_esc(status)}</span>'
    if error:
        text += f" {_esc(error)}"
    return text


# -------------------------------------------------------------------------------- build


def render_report(runs: Runs, metrics_doc: Mapping[str, Any], figures: Sequence[Path],
                  sensitivity: Sequence[Mapping[str, Any]],
                  assumptions: Sequence[tuple[str, str]],
                  docs_href: str = "docs/model.md") -> str:
    """The report as an HTML string (see :func:`build_report`)."""
    models = _models(runs, metrics_doc)
    sections = [
        ("table5", "Table 5: ITAE and maximum heading error under the disturbance",
         _table5(metrics_doc, models)),
        ("claims", "Paper claims", _claims(metrics_doc)),
        ("figures", "Figures", _figures(figures, runs)),
        ("assumptions", "Assumptions", _assumptions(assumptions, docs_href)),
        ("sensitivity", "Sensitivity of Table 5", _sensitivity(sensitivity)),
        ("runs", "Per-run metrics", _run_metrics(metrics_doc)),
    ]
    nav = "<nav>" + "".join(f'<a href="#{sid}">{_esc(title.split(":")[0])}</a>'
                            for sid, title, _ in sections) + "</nav>"
    body = "\n".join(f'<h2 id="{sid}">{_esc(title)}</h2>\n{content}'
                     for sid, title, content in sections)
    return (
        "<!DOCTYPE html>\n"
        '<html lang="en">\n<head>\n<meta charset="utf-8">\n'
        '<meta name="viewport" content="width=device-width, initial-scale=1">\n'
        "<title>uph reproduction report</title>\n"
        f"<style>{_CSS}</style>\n</head>\n<body>\n"
        f"<h1>uph reproduction report<small>{_esc(PAPER_TITLE)}</small></h1>\n"
        f"{_summary(runs, metrics_doc, models)}\n{nav}\n{body}\n"
        "</body>\n</html>\n"
    )


def build_report(runs: Runs, metrics_doc: Mapping[str, Any], figures: Sequence[Path],
                 sensitivity: Sequence[Mapping[str, Any]],
                 assumptions: Sequence[tuple[str, str]], out_path: Path,
                 docs_href: str = "docs/model.md") -> Path:
    """Write the self-contained HTML report.

    Parameters
    ----------
    runs : mapping
        ``(scenario_id, controller_id, model_id) -> xarray.Dataset``; used for the list of
        models and of missing runs (the numbers come from ``metrics_doc``).
    metrics_doc : mapping
        The content of ``metrics.json``: ``uph_version``, ``runs`` (per-run metrics) and
        ``claims``.
    figures : sequence of Path
        PNG files to embed, in order (normally from :func:`~uph.report.make_figures`).
    sensitivity : sequence of mapping
        Rows ``{"parameter", "value", "itae_ratio", "max_error_ratio"}`` (may be empty).
    assumptions : sequence of (text, anchor)
        One-line assumptions, each linked to ``{docs_href}#{anchor}``.
    out_path : Path
        The HTML file to write (its directory is created if needed).
    docs_href : str
        Relative address of the model documentation the assumptions link to.

    Returns
    -------
    Path
        ``out_path``.
    """
    out_path = Path(out_path)
    text = render_report(runs, metrics_doc, figures, sensitivity, assumptions, docs_href)
    out_path.parent.mkdir(parents=True, exist_ok=True)
    return write_text(out_path, text)

