"""The self-contained HTML report of a reproduction.

:func:`build_report` writes one HTML file: inline CSS, figures embedded as base64
``data:`` URIs, no script, no external resource or address of any kind, so it opens offline.
The output is a pure function of the inputs (no timestamps, stable ordering and number
formatting): the same inputs give byte-identical files. All text from the inputs is
HTML-escaped. The file is written atomically (temporary file in the same directory, then
:func:`os.replace`).

Sections, in order: title and summary; Table 5 (paper vs measured, per model); the paper
claims; real porpoising in the ``physical`` model (Table 5 on the ``porpoising`` scenario and
the heading disturbance porpoising causes; issue 10); the figures with captions; the
modelling assumptions (links into ``docs/model.md``); the sensitivity study; the
conventional controllers; the per-run metrics.
"""

from __future__ import annotations

import base64
import math
from collections.abc import Iterable, Mapping, Sequence
from pathlib import Path
from typing import Any
from urllib.parse import quote

from uph.analysis.claims import ABSTRACT_PREFIX
from uph.control import PAPER_CONTROLLERS
from uph.io import write_text
from uph.report.figures import OPEN_LOOP, RUDDER_SCENARIO, Runs, figure_spec
from uph.report.kit import MISSING, esc, num, page, paper_name, status_badge, table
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
    claims = [c for c in metrics_doc.get("claims") or []
              if isinstance(c, Mapping) and not _is_abstract(c)]
    counts: dict[str, int] = {}
    for c in claims:
        s = str(c.get("status", "unknown"))
        counts[s] = counts.get(s, 0) + 1
    status_text = ", ".join(f"{n} {s}" for s, n in sorted(counts.items())) or "none checked"
    expected = [k for m in models for k in ((RUDDER_SCENARIO, OPEN_LOOP, m),
                                             *((s, c, m) for s in PAPER_SCENARIOS
                                               for c in PAPER_CONTROLLERS))]
    missing = [k for k in expected if k not in runs]
    porp = (" and Figures 12-13 draw real porpoising and the speed ramp in the physical model"
            if "physical_porpoising" in metrics_doc else "")
    text = (
        f"This report reproduces Section 4 of the paper with uph {esc(version)}: the step "
        f"(Sec. 4.1), sine (Sec. 4.2) and pitching-moment disturbance (Sec. 4.3) runs of the "
        f"controllers TSMC_1st, TSMC_2nd, PTSMC_2nd and P&amp;PTSMC_2nd, for the model(s) "
        f"{esc(', '.join(models) or 'none')}. {len(runs)} run(s) were simulated. Table 5 "
        f"compares the paper's ITAE and maximum heading error under the disturbance with the "
        f"measured ones; the claims table checks the paper's statements one by one "
        f"({esc(status_text)}); the figures redraw Figures 5-11 from the runs"
        f"{porp}. "
        f"The model assumptions the paper leaves open are listed with links to their "
        f"documentation."
    )
    if missing:
        text += (" Missing runs (diverged or not simulated; left out of the figures): "
                 + esc("; ".join("/".join(k) for k in missing)) + ".")
    return f"<p>{text}</p>"


def _table5(metrics_doc: Mapping[str, Any], models: Sequence[str],
            scenario: str = TABLE5_SCENARIO) -> str:
    by_key = {(str(r.get("scenario")), str(r.get("controller")), str(r.get("model"))): r
              for r in _runs_list(metrics_doc)}
    p = PAPER_TABLE5
    header = ["source", "ITAE PTSMC_2nd [s·deg]", "ITAE P&amp;PTSMC_2nd [s·deg]", "ITAE ratio",
              "max |e| PTSMC_2nd [deg]", "max |e| P&amp;PTSMC_2nd [deg]", "max |e| ratio"]
    rows = [["paper (Table 5)", num(p["itae_base"]), num(p["itae_proposed"]),
             f"{p['itae_ratio']:.2f}", num(p["max_base"], 3), num(p["max_proposed"], 3),
             f"{p['max_ratio']:.2f}"]]
    classes = ["paper"]
    for m in models:
        base = by_key.get((scenario, TABLE5_BASE, m))
        prop = by_key.get((scenario, TABLE5_PROPOSED, m))
        if scenario != TABLE5_SCENARIO and base is None and prop is None:
            continue
        ib, ip = _get(base, "heading", "itae_deg_s"), _get(prop, "heading", "itae_deg_s")
        mb, mp = (_get(base, "heading", "max_abs_error_deg"),
                  _get(prop, "heading", "max_abs_error_deg"))
        ri, rm = _ratio(ip, ib), _ratio(mp, mb)
        rows.append([f"measured, model <code>{esc(m)}</code>", num(ib), num(ip),
                     MISSING if ri is None else f"{ri:.2f}", num(mb, 3), num(mp, 3),
                     MISSING if rm is None else f"{rm:.2f}"])
        classes.append("")
    if scenario != TABLE5_SCENARIO:
        return table(header, rows, [False, True, True, True, True, True, True], classes)
    note = ("<p class=\"note\">Heading error of the <code>paper-porpoising</code> runs "
            "(Sec. 4.3). Ratio = P&amp;PTSMC_2nd / PTSMC_2nd; the paper prints them as "
            "78 % and 37 % (its text says the values &quot;decreased by 78% and 37%&quot;, "
            "but 3574/4557 = 0.78 and 2.58/7.02 = 0.37 are the remaining fractions). The "
            "paper's column header reads &quot;PSMC_2nd&quot;, a typo for PTSMC_2nd. "
            "ITAE = ∫ t |e(t)| dt over the whole run, in s·deg.</p>")
    return table(header, rows, [False, True, True, True, True, True, True], classes) + "\n" + note


PORPOISING_SCENARIO = "porpoising"
PORPOISING_CLAIM_PREFIX = "porpoising-"


def _disturbance_cell(d: Any, key: str, digits: int = 3) -> str:
    return esc(num(_get(d, key), digits))


def _porpoising(metrics_doc: Mapping[str, Any], runs: Runs) -> str:
    """Section "Real porpoising": Table 5 on the porpoising scenario, its claims and the
    heading disturbance with and without porpoising (``metrics_doc["physical_porpoising"]``)."""
    info = metrics_doc.get("physical_porpoising")
    if not isinstance(info, Mapping):
        return ('<p class="note">Not run: the porpoising experiment needs the '
                "<code>physical</code> model.</p>")
    model = str(info.get("model", "physical"))
    lcg, margin, freq = (info.get(k) or {} for k in ("lcg_m", "margin_per_s", "frequency_hz"))
    window = (info.get("window_s") or [None])[0]
    intro = (
        "<p>The paper's Sec. 4.3 injects a pitching moment into the heading. In the "
        f"<code>{esc(model)}</code> model porpoising is not injected: it emerges from the "
        "planing hydrodynamics. Scenario <code>porpoising</code> puts the CG of the physical "
        f"boat at {esc(num(_get(lcg, 'porpoising')))} m from the transom, where its linear "
        f"heave-pitch margin at 10 kn is {esc(num(_get(margin, 'porpoising'), 3))} /s "
        f"({esc(num(_get(freq, 'porpoising'), 3))} Hz; &gt; 0: porpoising), and runs the "
        "paper's sine heading command. Below, Table 5 measured on this real porpoising, the "
        "claims it gives, and how large a heading disturbance porpoising produces: the same "
        f"runs on the same boat with the physical set's own LCG {esc(num(_get(lcg, 'stable')))}"
        f" m (margin {esc(num(_get(margin, 'stable'), 3))} /s, no porpoising). Figures 12 and "
        "13 draw it.</p>")
    t5 = _table5(metrics_doc, [model], scenario=PORPOISING_SCENARIO)
    claims = [c for c in metrics_doc.get("claims") or []
              if isinstance(c, Mapping) and str(c.get("id", "")).startswith(
                  PORPOISING_CLAIM_PREFIX)]
    claim_rows = [[f"<code>{esc(c.get('id', ''))}</code>", esc(num(c.get("model"))),
                   esc(num(c.get("paper"))), esc(num(c.get("measured"))),
                   status_badge(c.get("status")), esc(c.get("note") or ""),
                   "" if c.get("status") == "reproduced" else esc(c.get("depends_on") or "")]
                  for c in claims]
    claims_html = table(["id", "model", "paper", "measured", "status", "rule",
                         "not reproduced? it depends on"], claim_rows,
                        [False, False, True, True, False, False, False])
    rows = []
    for r in info.get("rows") or []:
        c = str(r.get("controller", ""))
        p, st = r.get("porpoising"), r.get("stable")
        ds = runs.get((PORPOISING_SCENARIO, c, model))
        regime = MISSING if ds is None else esc(str(ds.attrs.get("planing_regime", MISSING)))
        rows.append([esc(paper_name(c)),
                     _disturbance_cell(p, "pitch_p2p_deg"), _disturbance_cell(st, "pitch_p2p_deg"),
                     _disturbance_cell(p, "max_abs_error_deg"),
                     _disturbance_cell(st, "max_abs_error_deg"),
                     _disturbance_cell(p, "rms_error_deg"), _disturbance_cell(st, "rms_error_deg"),
                     regime])
    lp, ls = esc(num(_get(lcg, "porpoising"))), esc(num(_get(lcg, "stable")))
    header = ["controller", f"pitch p-p [deg], LCG {lp} m", f"pitch p-p [deg], LCG {ls} m",
              f"max |e| [deg], LCG {lp} m", f"max |e| [deg], LCG {ls} m",
              f"RMS e [deg], LCG {lp} m", f"RMS e [deg], LCG {ls} m", "planing regime"]
    dist = table(header, rows, [False] + [True] * 6 + [False])
    note = (f"<p class=\"note\">Measured for t &ge; {esc(num(window))} s (after the start-up "
            "transient of the sine command and the growth of the limit cycle); e is the "
            "heading error. Porpoising reaches the heading only through the mechanisms the "
            "model contains (docs/model.md, &quot;How porpoising reaches the heading&quot;): "
            "the trim-following thrust vector and the surge law's oscillating thrust modulate "
            "the steering moment, and the wetted lengths modulate the hull's side force and "
            "yaw damping. Planing regime: &quot;ok&quot; if the run stayed where the planing "
            "formulas are evaluated as written (the run's attributes give the fractions "
            "outside Savitsky's ranges).</p>")
    return "\n".join([intro, t5, claims_html, "<h3>Heading disturbance of porpoising</h3>",
                       dist, note])


def _is_abstract(claim: Mapping[str, Any]) -> bool:
    return str(claim.get("id", "")).startswith(ABSTRACT_PREFIX)


def _claims(metrics_doc: Mapping[str, Any], abstract: bool = False) -> str:
    claims = [c for c in metrics_doc.get("claims") or []
              if isinstance(c, Mapping) and _is_abstract(c) == abstract
              and not str(c.get("id", "")).startswith(PORPOISING_CLAIM_PREFIX)]
    if not claims:
        return '<p class="note">No claims were checked.</p>'
    rows = [[f"<code>{esc(c.get('id', ''))}</code>", esc(num(c.get("model"))),
             esc(num(c.get("paper"))), esc(num(c.get("measured"))),
             status_badge(c.get("status")), esc(c.get("note") or ""),
             "" if c.get("status") == "reproduced" else esc(c.get("depends_on") or "")]
            for c in claims]
    return table(["id", "model", "paper", "measured", "status", "rule",
                  "not reproduced? it depends on"], rows,
                 [False, False, True, True, False, False, False])


BEYOND_COLUMNS: tuple[tuple[str, str, str, int], ...] = (
    ("heading ITAE [s·deg]", "heading", "itae_deg_s", 5),
    ("max |e| [deg]", "heading", "max_abs_error_deg", 3),
    ("heading settling [s]", "heading", "settling_time_s", 3),
    ("rudder total variation [deg]", "rudder", "total_variation_deg", 4),
    ("RMS rudder rate [deg/s]", "rudder", "rms_rate_deg_s", 3),
)


def _nav_label(title: str) -> str:
    """A section's short name in the navigation bar (the two "Beyond the paper" sections by
    what they hold)."""
    head, _, tail = title.partition(": ")
    return tail[:1].upper() + tail[1:] if head == "Beyond the paper" and tail else head


def _beyond(metrics_doc: Mapping[str, Any]) -> str:
    """Section "Beyond the paper": the baselines on the paper scenarios, the abstract's claim."""
    info = metrics_doc.get("beyond_the_paper") or {}
    hybrid = str(info.get("hybrid", "pptsmc-2nd"))
    baselines = [str(b) for b in info.get("baselines") or []]
    intro = ("<p>The abstract claims that the hybrid rejector P&amp;PTSMC_2nd, without a "
             "disturbance observer, is superior to conventional controllers. Here the "
             "conventional controllers uph ships (each tuned by a stated rule from the nominal "
             "model, never to win or lose) run the three paper scenarios, and the claim is "
             "checked against a PID autopilot and TSMC_2nd with a disturbance observer by the "
             "rule in each row.</p>")
    parts = [intro, _claims(metrics_doc, abstract=True)]
    if not baselines:
        parts.append('<p class="note">No baseline controller is registered in this version '
                     "of uph, so none ran; the claims above are not-run.</p>")
        return "\n".join(parts)
    wanted = [hybrid, *baselines]
    runs = [r for r in _runs_list(metrics_doc) if str(r.get("controller")) in wanted
            and str(r.get("scenario")) in PAPER_SCENARIOS]
    runs.sort(key=lambda r: (MODEL_ORDER.index(str(r.get("model")))
                             if r.get("model") in MODEL_ORDER else 99,
                             PAPER_SCENARIOS.index(str(r.get("scenario"))),
                             wanted.index(str(r.get("controller")))))
    rows = []
    for r in runs:
        status = str(r.get("status", "ok"))
        rows.append([f"<code>{esc(r.get('model', ''))}</code>",
                     f"<code>{esc(r.get('scenario', ''))}</code>",
                     esc(paper_name(r.get("controller", ""))),
                     esc(status) if status == "ok" else status_badge(status, r.get("error")),
                     *(esc(num(_get(r, g, k), d)) for _, g, k, d in BEYOND_COLUMNS)])
    parts.append(table(["model", "scenario", "controller", "status",
                        *(esc(h) for h, *_ in BEYOND_COLUMNS)], rows,
                       [False] * 4 + [True] * len(BEYOND_COLUMNS)))
    parts.append('<p class="note">Rudder effort: the total angle the rudder swept (total '
                 "variation) and the RMS of its rate; a controller that wins on error by "
                 "spending more rudder is not better on the boat. <code>uph compare</code> "
                 "draws any of these side by side.</p>")
    return "\n".join(parts)


SEA_COLUMNS: tuple[tuple[str, str, int], ...] = (
    ("heading RMS error [deg]", "heading_rms_deg", 3),
    ("max |e| [deg]", "max_abs_error_deg", 3),
    ("rudder total variation [deg]", "total_variation_deg", 4),
    ("RMS rudder rate [deg/s]", "rms_rate_deg_s", 3),
)


def _sea(metrics_doc: Mapping[str, Any]) -> str:
    """Section "Beyond the paper: the sea": every controller in the sea scenarios (issue 12)."""
    info = (metrics_doc.get("beyond_the_paper") or {}).get("sea") or {}
    rows_in = list(info.get("runs") or [])
    if not rows_in:
        return ('<p class="note">The sea scenarios run on the <code>physical</code> model '
                "only; it was not part of this reproduction.</p>")
    model = str(info.get("model", "physical"))
    by = {(str(r.get("scenario")), str(r.get("controller"))): r for r in _runs_list(metrics_doc)
          if str(r.get("model")) == model}
    intro = ("<p>The paper's runs are in calm water with perfect sensors. Here every "
             "controller steers the <code>physical</code> boat (Savitsky planing forces at the "
             "instantaneous state) in <code>seaway</code> (JONSWAP head sea, Hs 0.02 m, Tp 2 s "
             "at model scale), <code>cross-current</code> (0.5 m/s on the beam) and "
             "<code>gusty-crosswind</code> (8 m/s with Harris gusts); the waves act through "
             "the relative draft and trim, the damping and the orbital velocity, not as an "
             "injected moment (docs/model.md Sec. 6). A uniform current does not change the "
             "water-relative motion, so its rows equal the calm run's (only the track "
             "drifts). <em>planing regime</em>: whether the hull stayed where the force model "
             "holds.</p>")
    rows = []
    for r in rows_in:
        key = (str(r.get("scenario")), str(r.get("controller")))
        m = by.get(key, {})
        status = str(r.get("status", "ok"))
        rms = r.get("heading_rms_deg")
        rows.append([f"<code>{esc(key[0])}</code>", esc(paper_name(key[1])),
                     esc(status) if status == "ok" else status_badge(status, r.get("error")),
                     esc(str(r.get("planing_regime", ""))),
                     esc(num(rms, 3)),
                     *(esc(num(_get(m, g, k), d)) for g, k, d in (
                         ("heading", "max_abs_error_deg", 3),
                         ("rudder", "total_variation_deg", 4),
                         ("rudder", "rms_rate_deg_s", 3)))])
    return "\n".join([intro, table(["scenario", "controller", "status", "planing regime",
                                    *(esc(h) for h, *_ in SEA_COLUMNS)], rows,
                                   [False] * 4 + [True] * len(SEA_COLUMNS))])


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
            caption = esc(path.name)
            alt = caption
        else:
            model = _figure_model(path, spec.stem)
            missing = [f"{paper_name(c)} ({s})" for s, c in spec.runs
                       if (s, c, model) not in runs]
            paper = (f"Paper: {esc(spec.paper_caption)}" if spec.paper_caption
                     else "Not in the paper (issue 10).")
            caption = (f"<strong>Figure {spec.number}</strong> (model <code>{esc(model)}"
                       f"</code>). {paper}")
            if spec.note:
                caption += f" <em>Here:</em> {esc(spec.note)}"
            if missing:
                caption += " <em>Missing runs, not drawn:</em> " + esc(", ".join(missing)) + "."
            alt = esc(f"Figure {spec.number}, model {model}: {spec.title}")
        out.append(f'<figure id="{esc(path.stem)}">\n<img alt="{alt}" '
                   f'src="data:image/png;base64,{data}">\n'
                   f"<figcaption>{caption} <span class=\"note\">[{esc(path.name)}]</span>"
                   "</figcaption>\n</figure>")
    return "\n".join(out)


def _assumptions(assumptions: Sequence[tuple[str, str]], docs_href: str) -> str:
    if not assumptions:
        return '<p class="note">No assumptions listed.</p>'
    items = []
    for text, anchor in assumptions:
        href = f"{docs_href}#{quote(str(anchor), safe='-_.~')}"
        items.append(f'<li>{esc(text)} (<a href="{esc(href)}">{esc(href)}</a>)</li>')
    return "<ul>\n" + "\n".join(items) + "\n</ul>"


def _sensitivity(sensitivity: Sequence[Mapping[str, Any]]) -> str:
    if not sensitivity:
        return '<p class="note">No sensitivity study was run.</p>'
    # optional columns, shown when any row has them
    has_model = any("model" in s for s in sensitivity)
    has_scenario = any("scenario" in s for s in sensitivity)
    has_nominal = any("nominal" in s for s in sensitivity)
    header = (["model"] if has_model else []) + (["scenario"] if has_scenario else []) + [
        "parameter", "value"] + (
        ["nominal"] if has_nominal else []) + ["ITAE ratio", "max |e| ratio"]
    rows = []
    for s in sensitivity:
        row = [esc(num(s.get("model")))] if has_model else []
        row += [f"<code>{esc(num(s.get('scenario')))}</code>"] if has_scenario else []
        row += [esc(s.get("parameter", "")), esc(s.get("value", ""))]
        if has_nominal:
            row.append(esc(num(s.get("nominal"))))
        row += [esc(num(s.get("itae_ratio"), 3)), esc(num(s.get("max_error_ratio"), 3))]
        rows.append(row)
    note = ("<p class=\"note\">Ratios P&amp;PTSMC_2nd / PTSMC_2nd of the Table 5 quantities "
            f"when one parameter is changed (paper: {PAPER_TABLE5['itae_ratio']:.2f} and "
            f"{PAPER_TABLE5['max_ratio']:.2f}; — where a run diverged). A parameter the "
            "controllers know exactly (t_d, x_delta) cancels in the model inversion while the "
            "rudder is far from its limits and the plant has little the laws do not model; "
            "with the yaw damping of the sway-yaw model the <code>paper</code> boat needs "
            "about 1 deg of rudder and the unmodelled damping moment, so t_d moves its ratios "
            "there. The plant-only ones show what the ratios hang on: in <code>paper</code> "
            "kappa_c and D_66 (the sway-yaw model's values at 10 and 25 kn, and the former "
            "0.358 N m s completion), in <code>physical</code>, on real porpoising, the fin "
            "area and the CG position (which sets how strongly the boat porpoises).</p>")
    numeric = [False] * (len(header) - 2) + [True, True]
    return note + "\n" + table(header, rows, numeric)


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
        cell = esc(status) if status == "ok" else status_badge(status, r.get("error"))
        rows.append([f"<code>{esc(r.get('scenario', ''))}</code>",
                     esc(paper_name(r.get("controller", ""))),
                     f"<code>{esc(r.get('model', ''))}</code>", cell,
                     esc(num(_get(r, "heading", "itae_deg_s"))),
                     esc(num(_get(r, "heading", "max_abs_error_deg"), 3)),
                     esc(num(_get(r, "heading", "settling_time_s"), 3)),
                     esc(num(_get(r, "surge", "settling_time_s"), 3)),
                     esc(num(_get(r, "rudder", "max_abs_deg"), 3)),
                     esc(num(_get(r, "thrust", "max_abs_n"), 4))])
    note = ("<p class=\"note\">Settling: the last time |e| leaves a 2 % band of the step size "
            "(— where there is no step, the run has not settled, or it diverged).</p>")
    return table(header, rows, [False] * 4 + [True] * 6) + "\n" + note


# -------------------------------------------------------------------------------- build


def render_report(runs: Runs, metrics_doc: Mapping[str, Any], figures: Sequence[Path],
                  sensitivity: Sequence[Mapping[str, Any]],
                  assumptions: Sequence[tuple[str, str]],
                  docs_href: str = "docs/model.md") -> str:
    """The report as an HTML string.

    Parameters
    ----------
    runs, metrics_doc, figures, sensitivity, assumptions, docs_href
        As for :func:`build_report`.

    Returns
    -------
    str
        The page.
    """
    models = _models(runs, metrics_doc)
    sections = [
        ("table5", "Table 5: ITAE and maximum heading error under the disturbance",
         _table5(metrics_doc, models)),
        ("claims", "Paper claims", _claims(metrics_doc)),
        ("porpoising", "Real porpoising: Table 5 in the physical model",
         _porpoising(metrics_doc, runs)),
        ("figures", "Figures", _figures(figures, runs)),
        ("assumptions", "Assumptions", _assumptions(assumptions, docs_href)),
        ("sensitivity", "Sensitivity of Table 5", _sensitivity(sensitivity)),
        ("beyond", "Beyond the paper: conventional controllers", _beyond(metrics_doc)),
        ("sea", "Beyond the paper: the sea", _sea(metrics_doc)),
        ("runs", "Per-run metrics", _run_metrics(metrics_doc)),
    ]
    nav = "<nav>" + "".join(f'<a href="#{sid}">{esc(_nav_label(title))}</a>'
                            for sid, title, _ in sections) + "</nav>"
    body = "\n".join(f'<h2 id="{sid}">{esc(title)}</h2>\n{content}'
                     for sid, title, content in sections)
    return page("uph reproduction report", "uph reproduction report",
                f"{_summary(runs, metrics_doc, models)}\n{nav}\n{body}", subtitle=PAPER_TITLE)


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

