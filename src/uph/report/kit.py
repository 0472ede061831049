"""The one HTML kit of uph's self-contained pages (report, study summary, comparison).

Every page is one file: inline CSS, figures embedded as base64 ``data:`` URIs, no script and
no external resource, so it opens offline. All text from the inputs goes through
:func:`esc`; a number through :func:`num`, which writes a missing value as an em dash
everywhere.

>>> num(None), num(3.14159), num(123456.7), num(float("nan")), num(float("inf"))
('—', '3.142', '123457', '—', 'non-finite')
>>> paper_name("pptsmc-2nd"), paper_name("my.pkg:ctrl")
('P&PTSMC_2nd', 'my.pkg:ctrl')
"""

from __future__ import annotations

import base64
import html
import io
import math
from collections.abc import Iterable, Sequence
from typing import Any

__all__ = ["CSS", "MISSING", "colours", "esc", "figure_png", "img_tag", "num", "page",
           "paper_name", "pct", "status_badge", "table"]

MISSING = "—"
"""How every page writes a value that is missing (None, not computed, not settled)."""

CSS = """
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
.swatch { display: inline-block; width: 0.9em; height: 0.9em; margin-right: 0.4em;
          vertical-align: -0.1em; border: 1px solid #888; }
figure { margin: 1.5em 0; }
figure img, img { max-width: 100%; height: auto; }
figure img { border: 1px solid #ddd; }
figcaption { font-size: 0.9em; color: #333; max-width: 60em; }
.note { color: #555; font-size: 0.9em; }
code { font-size: 0.95em; background: #f4f4f4; padding: 0 0.2em; }
"""
"""The style sheet of every page."""

STATUS_CLASS = {"reproduced": "ok", "ok": "ok", "partial": "partial",
                "not-reproduced": "bad", "diverged": "bad", "error": "bad"}
"""Badge colour class of a claim or run status (anything else is grey)."""


def esc(text: Any) -> str:
    """HTML-escape any value's text; also break ``://`` so no address appears verbatim.

    Parameters
    ----------
    text : Any
        Value whose ``str`` is escaped.

    Returns
    -------
    str
        Text safe inside an element or a quoted attribute.
    """
    return html.escape(str(text), quote=True).replace("://", ":&#47;&#47;")


def num(x: Any, digits: int = 4) -> str:
    """A number as table text: None -> :data:`MISSING`; large values without decimals.

    Parameters
    ----------
    x : Any
        None, bool, int, float, a list of them, or anything else (shown as its text).
        NaN is missing too; an infinite value reads "non-finite".
    digits : int
        Significant digits of a float below ``10**digits``.

    Returns
    -------
    str
        Plain text (escape it with :func:`esc` before putting it in a page).
    """
    if x is None:
        return MISSING
    if isinstance(x, bool):
        return "yes" if x else "no"
    if isinstance(x, int):
        return str(x)
    if isinstance(x, float):
        if math.isnan(x):  # pandas' missing value
            return MISSING
        if not math.isfinite(x):
            return "non-finite"
        if abs(x) >= 10.0 ** digits:
            return f"{x:.0f}"
        return f"{x:.{digits}g}"
    if isinstance(x, (list, tuple)):
        return ", ".join(num(v, digits) for v in x)
    try:  # numpy scalars
        return num(float(x), digits)
    except (TypeError, ValueError):
        return str(x)


def pct(x: float | None) -> str:
    """A fraction as a percentage with one decimal (:data:`MISSING` if None or NaN).

    Parameters
    ----------
    x : float or None
        Fraction (1.0 is 100 %).

    Returns
    -------
    str
        ``"12.5 %"``.
    """
    if x is None or not math.isfinite(float(x)):
        return MISSING
    return f"{100.0 * float(x):.1f} %"


def paper_name(controller_id: Any) -> str:
    """The name a controller has in the paper (``P&PTSMC_2nd``), else its id as given.

    Parameters
    ----------
    controller_id : Any
        A registered id, or any other controller name (e.g. ``package.module:attr``).

    Returns
    -------
    str
        ``CONTROLLERS[id].paper_name`` when the id is registered and has one.
    """
    from uph.control import CONTROLLERS

    spec = CONTROLLERS.get(str(controller_id))
    name = getattr(spec, "paper_name", None) if spec is not None else None
    return str(name) if name else str(controller_id)


def colours(ids: Sequence[str]) -> dict[str, str]:
    """One distinct colour per id, derived from the order of ``ids`` (any number).

    Up to ten ids take matplotlib's ``tab10`` cycle; more are spread evenly over the
    ``turbo`` colour map. Nothing is kept per id, so a new controller needs no entry.

    Parameters
    ----------
    ids : sequence of str
        The curves' ids, in legend order (duplicates share a colour).

    Returns
    -------
    dict
        id -> ``#rrggbb``.

    >>> colours(["a", "b"])
    {'a': '#1f77b4', 'b': '#ff7f0e'}
    """
    import matplotlib as mpl
    from matplotlib.colors import to_hex

    distinct = list(dict.fromkeys(ids))
    n = len(distinct)
    if n <= 10:
        cmap = mpl.colormaps["tab10"]
        values = [cmap(i) for i in range(n)]
    else:
        cmap = mpl.colormaps["turbo"]
        values = [cmap(0.05 + 0.9 * i / (n - 1)) for i in range(n)]
    return {k: to_hex(v) for k, v in zip(distinct, values, strict=True)}


def status_badge(status: Any, detail: Any = None) -> str:
    """A coloured badge for a claim or run status, with optional escaped text after it.

    Parameters
    ----------
    status : Any
        ``reproduced``, ``partial``, ``not-reproduced``, ``ok``, ``diverged``, ...
    detail : Any
        Text shown after the badge (e.g. the error of a run), or None.

    Returns
    -------
    str
        HTML.
    """
    s = "unknown" if status is None else str(status)
    text = f'<span class="status {STATUS_CLASS.get(s, "other")}">{esc(s)}</span>'
    if detail:
        text += f" {esc(detail)}"
    return text


def table(header: Sequence[str], rows: Iterable[Sequence[str]], numeric: Sequence[bool],
          row_classes: Sequence[str] | None = None) -> str:
    """A table from already-escaped header and body cells.

    Parameters
    ----------
    header : sequence of str
        Header cells (HTML).
    rows : iterable of sequence of str
        Body cells (HTML), one sequence per row, as many as ``numeric``.
    numeric : sequence of bool
        Which columns are right-aligned numbers.
    row_classes : sequence of str, optional
        A CSS class per row ("" for none).

    Returns
    -------
    str
        HTML.
    """
    out = ["<table>", "<thead><tr>" + "".join(f"<th>{h}</th>" for h in header) + "</tr></thead>",
           "<tbody>"]
    for i, row in enumerate(rows):
        cls = f' class="{row_classes[i]}"' if row_classes and row_classes[i] else ""
        cells = "".join(f'<td class="num">{c}</td>' if numeric[j] else f"<td>{c}</td>"
                        for j, c in enumerate(row))
        out.append(f"<tr{cls}>{cells}</tr>")
    out += ["</tbody>", "</table>"]
    return "\n".join(out)


def img_tag(png: bytes, alt: str) -> str:
    """An ``<img>`` with the PNG embedded as a base64 ``data:`` URI.

    Parameters
    ----------
    png : bytes
        The PNG file's bytes.
    alt : str
        Alternative text (plain; escaped here).

    Returns
    -------
    str
        HTML.
    """
    data = base64.b64encode(png).decode("ascii")
    return f'<img alt="{esc(alt)}" src="data:image/png;base64,{data}">'


def figure_png(fig: Any, dpi: int = 100) -> bytes:
    """The PNG bytes of a matplotlib figure, without software metadata (deterministic).

    Parameters
    ----------
    fig : matplotlib.figure.Figure
        A figure with a canvas.
    dpi : int
        Resolution.

    Returns
    -------
    bytes
        The PNG file.
    """
    buf = io.BytesIO()
    fig.savefig(buf, format="png", dpi=dpi, metadata={"Software": None})
    return buf.getvalue()


def page(title: str, heading: str, body: str, subtitle: str = "") -> str:
    """A complete self-contained HTML page.

    Parameters
    ----------
    title : str
        The ``<title>`` (plain text; escaped here).
    heading : str
        The ``<h1>`` (HTML).
    body : str
        Everything after the heading (HTML).
    subtitle : str
        Small line under the heading (plain text; escaped here).

    Returns
    -------
    str
        The page, ending with a newline.
    """
    small = f"<small>{esc(subtitle)}</small>" if subtitle else ""
    return ("<!DOCTYPE html>\n"
            '<html lang="en">\n<head>\n<meta charset="utf-8">\n'
            '<meta name="viewport" content="width=device-width, initial-scale=1">\n'
            f"<title>{esc(title)}</title>\n"
            f"<style>{CSS}</style>\n</head>\n<body>\n"
            f"<h1>{heading}{small}</h1>\n{body}\n"
            "</body>\n</html>\n")
