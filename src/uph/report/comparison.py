"""The self-contained ``compare.html`` of ``uph compare`` (the one HTML kit).

Sections: the setup (scenario, model, step, overrides); a metrics table with one row per
controller, its colour swatch matching ``compare.png``; the figure, embedded.
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

from uph.report.kit import (
    colours,
    esc,
    img_tag,
    num,
    page,
    paper_name,
    status_badge,
    table,
)

__all__ = ["COLUMNS", "render_compare"]

COLUMNS: tuple[tuple[str, str, str, int], ...] = (
    ("heading ITAE [s·deg]", "heading", "itae_deg_s", 5),
    ("heading max |e| [deg]", "heading", "max_abs_error_deg", 4),
    ("heading settling [s]", "heading", "settling_time_s", 3),
    ("overshoot [deg]", "heading", "overshoot_deg", 3),
    ("surge ITAE [s·kn]", "surge", "itae_kn_s", 4),
    ("rudder max [deg]", "rudder", "max_abs_deg", 3),
    ("rudder rate max [deg/s]", "rudder", "max_rate_deg_s", 3),
    ("rudder total variation [deg]", "rudder", "total_variation_deg", 4),
    ("RMS rudder rate [deg/s]", "rudder", "rms_rate_deg_s", 3),
    ("thrust max [N]", "thrust", "max_abs_n", 4),
)
"""The metrics table: header, group, key, significant digits."""


def _get(run: Mapping[str, Any], group: str, key: str) -> Any:
    g = run.get(group)
    return g.get(key) if isinstance(g, Mapping) else None


def render_compare(doc: Mapping[str, Any], png: bytes) -> str:
    """The comparison page as HTML.

    Parameters
    ----------
    doc : mapping
        The content of ``metrics.json`` written by ``uph compare``: ``uph_version``,
        ``scenario``, ``model``, ``dt_s``, ``overrides`` and ``runs`` (the reproduce
        ``runs[]`` schema, one per controller, in the order given).
    png : bytes
        ``compare.png``.

    Returns
    -------
    str
        A complete self-contained page.
    """
    runs = [r for r in doc.get("runs", []) if isinstance(r, Mapping)]
    ids = [str(r.get("controller", "")) for r in runs]
    palette = colours([paper_name(c) for c in ids])
    overrides = doc.get("overrides") or {}
    setup = [("scenario", f"<code>{esc(doc.get('scenario', ''))}</code>"),
             ("model", f"<code>{esc(doc.get('model', ''))}</code>"),
             ("RK4 step", f"{esc(num(doc.get('dt_s')))} s"),
             ("overrides (the simulated boat)",
              esc(", ".join(f"{k} = {v}" for k, v in overrides.items()) or "none")),
             ("controllers", esc(", ".join(ids))),
             ("uph", esc(doc.get("uph_version", "")))]
    setup_html = table(["setting", "value"], [[esc(k), v] for k, v in setup], [False, False])
    rows = []
    for r, cid in zip(runs, ids, strict=True):
        name = paper_name(cid)
        swatch = f'<span class="swatch" style="background:{palette[name]}"></span>'
        label = swatch + esc(name) + (f" (<code>{esc(cid)}</code>)" if name != cid else "")
        status = str(r.get("status", "ok"))
        rows.append([label, status_badge(status, r.get("error") if status != "ok" else None),
                     *(esc(num(_get(r, g, k), d)) for _, g, k, d in COLUMNS)])
    metrics_html = table(["controller", "status", *(esc(h) for h, *_ in COLUMNS)], rows,
                         [False, False, *([True] * len(COLUMNS))])
    note = ('<p class="note">All controllers ran on the same boat (the model and the '
            "overrides above) with the same reference. ITAE = ∫ t |e| dt; settling: the last "
            "time |e| leaves 2 % of the heading step (— where there is no step or it never "
            "settles); rudder effort: the total angle the rudder swept (total variation) and "
            "the RMS of its rate. The numbers are in <code>metrics.json</code>.</p>")
    title = f"uph compare: {doc.get('scenario', '')} ({doc.get('model', '')})"
    body = "\n".join([
        "<h2>Setup</h2>", setup_html,
        "<h2>Metrics</h2>", metrics_html, note,
        "<h2>Responses</h2>",
        (f"<figure>{img_tag(png, 'heading, heading error, rudder and surge of each controller')}"
         "<figcaption>Heading and its reference, heading error, rudder angle and surge speed; "
         "one colour per controller, as in the table.</figcaption></figure>") if png else
        '<p class="note">No run finished; there is nothing to plot.</p>',
    ])
    return page(title, esc(title), body)
