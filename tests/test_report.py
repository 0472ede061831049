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


# ------------------------------------------------- the physical experiments (issue 10)


@pytest.fixture(scope="module")
def physical_runs() -> tuple[dict, Any]:
    from uph.reproduce import physical_experiment

    runs = {("porpoising", c, "physical"): uph.simulate("porpoising", controller=c,
                                                         model="physical", duration=DURATION)
            for c in ("ptsmc-2nd", "pptsmc-2nd")}
    runs[("speed-ramp", "pptsmc-2nd", "physical")] = uph.simulate(
        "speed-ramp", controller="pptsmc-2nd", model="physical", duration=DURATION)
    stable = {"pptsmc-2nd": uph.simulate("porpoising", controller="pptsmc-2nd",
                                         model="physical", duration=DURATION,
                                         overrides={"planing.lcg": 0.448})}
    return runs, physical_experiment(stable, 0.448)


def test_physical_figures_written_deterministic_and_tolerant(physical_runs, tmp_path) -> None:
    from uph.report.figures import PHYSICAL_FIGURES, figure_spec, make_physical_figures

    runs, exp = physical_runs
    a = make_physical_figures(runs, tmp_path / "a", exp)
    b = make_physical_figures(runs, tmp_path / "b", exp)
    assert [p.name for p in a] == ["fig12-porpoising-trim-heading-physical.png",
                                   "fig13-speed-ramp-physical.png"]
    for pa, pb in zip(a, b, strict=True):
        assert _png_ok(pa) and pa.read_bytes() == pb.read_bytes(), pa.name
    assert [figure_spec(p) for p in a] == list(PHYSICAL_FIGURES)
    # no runs and no curve: still two (empty) figures, the report says they are not the paper's
    empty = make_physical_figures({}, tmp_path / "empty",
                                  type(exp)(attitude={}, stable={}, curve=None, lcg=(0.4, 0.448)))
    assert all(_png_ok(p) for p in empty)
    out = build_report(runs, {"runs": [], "claims": []}, a, [], [], tmp_path / "r.html")
    text = out.read_text(encoding="utf-8")
    assert "Figure 12" in text and "Not in the paper" in text
    assert "not run: the porpoising experiment needs" in text.lower()


def test_physical_experiment_reference_attitude_is_the_plants(physical_runs) -> None:
    """Trim = reference trim + theta: at t = 0 (theta = 0) the porpoising run starts at the
    10 kn equilibrium of its own boat (LCG 0.40 m), trimmed above the stable boat's."""
    _, exp = physical_runs
    p = uph.params.load("physical").replace({"planing.lcg": 0.40})
    eq = uph.model.equilibrium(p, 10.0 * uph.units.KNOT)
    assert exp.attitude["porpoising"][0] == pytest.approx(eq.trim, abs=1e-9)
    assert exp.attitude["porpoising"][1] == pytest.approx(eq.cg_height, abs=1e-9)
    assert exp.attitude["porpoising"][0] > exp.attitude["stable"][0]
    assert exp.attitude["stable"] == exp.attitude["speed-ramp"]
    m = np.asarray(exp.curve_porpoising["margin"])
    kn = np.asarray(exp.curve_porpoising["speed"]) / uph.units.KNOT
    assert m[np.argmin(abs(kn - 10.0))] > 0.0 > np.nanmax(np.asarray(exp.curve["margin"]))


def test_heading_disturbance_of_a_known_signal() -> None:
    """Oracle: a sine of amplitude A has max A, RMS A / sqrt(2), peak-to-peak 2 A."""
    import xarray as xr

    from uph.analysis.claims import heading_disturbance

    t = np.arange(0.0, 40.0, 0.001)
    a_e, a_th = 0.02, 0.04
    ds = xr.Dataset({"heading_error": ("time", np.where(t >= 10.0, a_e * np.sin(np.pi * t), 1.0)),
                     "theta": ("time", a_th * np.sin(10 * t))}, coords={"time": t})
    d = heading_disturbance(ds, 10.0)  # the 1 rad before t = 10 s is outside the window
    deg = uph.units.DEG
    assert d["max_abs_error_deg"] == pytest.approx(a_e / deg, rel=1e-5)
    assert d["rms_error_deg"] == pytest.approx(a_e / deg / np.sqrt(2.0), rel=1e-3)
    assert d["pitch_p2p_deg"] == pytest.approx(2 * a_th / deg, rel=1e-5)
