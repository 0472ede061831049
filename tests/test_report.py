"""Report layer: figures (PNG files named per the contract) and the self-contained HTML."""

from __future__ import annotations

import re
from pathlib import Path
from typing import Any

import numpy as np
import pytest

import uph
from uph.analysis import metrics
from uph.report import FIGURES, PAPER_TABLE5, build_report, figure_filename, make_figures

PNG_SIGNATURE = b"\x89PNG\r\n\x1a\n"
DURATION = 8.0
"""Short runs keep the test fast; the figures only need the layout of the Datasets."""

PAIRS = [
    ("paper-step", "tsmc-1st"), ("paper-step", "tsmc-2nd"), ("paper-step", "ptsmc-2nd"),
    ("paper-sine", "tsmc-2nd"), ("paper-sine", "ptsmc-2nd"),
    ("paper-porpoising", "tsmc-2nd"), ("paper-porpoising", "ptsmc-2nd"),
    ("paper-porpoising", "pptsmc-2nd"),
]


@pytest.fixture(scope="module")
def runs() -> dict[tuple[str, str, str], Any]:
    out: dict[tuple[str, str, str], Any] = {
        ("rudder-step", "open-loop", "paper"): uph.simulate("rudder-step", controller="open-loop",
                                                            model="paper"),
    }
    for sc, c in PAIRS:
        out[(sc, c, "paper")] = uph.simulate(sc, controller=c, model="paper", duration=DURATION)
    return out


@pytest.fixture(scope="module")
def metrics_doc(runs: dict[tuple[str, str, str], Any]) -> dict[str, Any]:
    return {
        "uph_version": uph.__version__,
        "runs": [metrics(ds) for ds in runs.values()] + [
            {"scenario": "paper-step", "controller": "tsmc-1st", "model": "physical",
             "dt_s": 0.001, "status": "diverged", "error": "fake divergence"}],
        "claims": [
            {"id": "table5-itae-ratio", "paper": 0.78, "measured": 0.5, "model": "paper",
             "status": "reproduced", "note": "fake <b>note</b> & more"},
            {"id": "fig7-tsmc1st-oscillates", "paper": "severe oscillation", "measured": None,
             "model": "paper", "status": "not-reproduced", "note": "fake"},
            {"id": "fig11d-band", "paper": 5.0, "measured": 6.1, "model": "physical",
             "status": "partial", "note": "see https://example.org for nothing"},
        ],
    }


SENSITIVITY = [
    {"parameter": "rudder.t_d", "value": "0.5 s", "itae_ratio": 0.8, "max_error_ratio": None},
    {"model": "paper", "parameter": "rudder.rate_max", "value": "5 deg/s",
     "nominal": "10 deg/s", "itae_ratio": 1.1, "max_error_ratio": 0.9},
]
ASSUMPTIONS = [("Step times 0/20/40/60 s", "e-g4"), ("Rudder lag <t_d> = 0.9 s", "rudder-lag")]


def _png_ok(path: Path) -> bool:
    return path.is_file() and path.read_bytes()[:8] == PNG_SIGNATURE


def test_make_figures_writes_every_figure(runs: dict, tmp_path: Path) -> None:
    paths = make_figures(runs, tmp_path / "figures", "paper")
    names = [p.name for p in paths]
    assert names == [figure_filename(f.stem, "paper") for f in FIGURES]
    assert names[0] == "fig05-rudder-paper.png"
    assert names[-1] == "fig11-porpoising-heading-paper.png"
    for p in paths:
        assert _png_ok(p), p
    assert not [p for p in (tmp_path / "figures").iterdir() if p.suffix != ".png"]  # no temp


def test_figures_deterministic(runs: dict, tmp_path: Path) -> None:
    a = make_figures(runs, tmp_path / "a", "paper")
    b = make_figures(runs, tmp_path / "b", "paper")
    for pa, pb in zip(a, b, strict=True):
        assert pa.read_bytes() == pb.read_bytes(), pa.name


def test_missing_runs_are_skipped(runs: dict, tmp_path: Path) -> None:
    partial = {k: v for k, v in runs.items()
               if k[1] not in ("tsmc-1st", "pptsmc-2nd") and k[0] != "rudder-step"}
    paths = make_figures(partial, tmp_path / "partial", "paper")
    assert len(paths) == len(FIGURES) and all(_png_ok(p) for p in paths)
    # a model with no runs at all still gives every (empty) figure
    empty = make_figures({}, tmp_path / "empty", "physical")
    assert all(_png_ok(p) and p.name.endswith("-physical.png") for p in empty)
    out = build_report(partial, {"runs": [], "claims": []}, paths, [], [], tmp_path / "r.html")
    text = out.read_text(encoding="utf-8")
    assert "Missing runs" in text and "TSMC_1st" in text


def test_report_self_contained_and_deterministic(runs: dict, metrics_doc: dict,
                                                 tmp_path: Path) -> None:
    figs = make_figures(runs, tmp_path / "figures", "paper")
    out = build_report(runs, metrics_doc, figs, SENSITIVITY, ASSUMPTIONS,
                       tmp_path / "report.html")
    assert out == tmp_path / "report.html" and out.is_file()
    raw = out.read_bytes()
    text = raw.decode("utf-8")
    assert text.count("data:image/png;base64,") == len(figs)
    for p in figs:
        assert p.name in text
    assert "http://" not in text and "https://" not in text
    assert not re.search(r"<script", text, re.IGNORECASE)
    assert "Table 5" in text
    for claim in metrics_doc["claims"]:
        assert claim["id"] in text
    assert "fake &lt;b&gt;note&lt;/b&gt; &amp; more" in text  # escaped
    assert 'href="docs/model.md#e-g4"' in text and 'href="docs/model.md#rudder-lag"' in text
    assert "Rudder lag &lt;t_d&gt;" in text
    assert f"{PAPER_TABLE5['itae_base']:.0f}" in text and "0.78" in text and "0.37" in text
    assert "rudder.t_d" in text and "P&amp;PTSMC_2nd" in text and "10 deg/s" in text
    assert "diverged" in text
    assert 'class="status ok"' in text and 'class="status bad"' in text
    # building again (same inputs) is byte-identical, and leaves no temporary file
    again = build_report(runs, metrics_doc, figs, SENSITIVITY, ASSUMPTIONS,
                         tmp_path / "report2.html")
    assert again.read_bytes() == raw
    assert sorted(p.name for p in tmp_path.iterdir()) == ["figures", "report.html",
                                                          "report2.html"]


def test_table5_measured_ratio(runs: dict, metrics_doc: dict) -> None:
    from uph.report import render_report

    text = render_report(runs, metrics_doc, [], [], [])
    by = {(r["scenario"], r["controller"]): r for r in metrics_doc["runs"]}
    base = by[("paper-porpoising", "ptsmc-2nd")]["heading"]["itae_deg_s"]
    prop = by[("paper-porpoising", "pptsmc-2nd")]["heading"]["itae_deg_s"]
    if base:
        assert f"{prop / base:.2f}" in text
    assert "measured, model <code>paper</code>" in text


def test_diverging_heading_keeps_axes_readable(runs: dict, tmp_path: Path) -> None:
    """A heading that runs away (TSMC_2nd spinning) is clipped, and its error on symlog."""
    key = ("paper-porpoising", "tsmc-2nd", "paper")
    ds = runs[key].copy(deep=True)
    ds["psi"] = ds["psi"] + 2.0 * ds["time"]
    e = (ds["psi_ref"] - ds["psi"]).values
    ds["heading_error"] = ("time", (e + np.pi) % (2.0 * np.pi) - np.pi)
    spinning = {**runs, key: ds}
    paths = make_figures(spinning, tmp_path, "paper")
    assert all(_png_ok(p) for p in paths)
