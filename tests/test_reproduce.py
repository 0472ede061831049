"""`uph reproduce` end to end: files, golden metrics, claims recomputed, determinism,
dt convergence, atomic output and bad --out."""

from __future__ import annotations

import json
import math
import os
import re
from pathlib import Path

import numpy as np
import pytest
import xarray as xr

import uph
from uph.analysis import evaluate_claims, metrics
from uph.cli import main
from uph.control import PAPER_CONTROLLERS
from uph.reproduce import reproduce
from uph.scenarios import PAPER_SCENARIOS
from uph.scenarios.registry import SEA_SCENARIOS

GOLDEN = Path(__file__).parent / "golden" / "metrics.json"
MODELS = ("paper", "physical")
FIGURES = ("fig05-rudder", "fig06-step-surge", "fig07-step-heading", "fig08-sine-surge",
           "fig09-sine-heading", "fig10-porpoising-surge", "fig11-porpoising-heading")


@pytest.fixture(scope="module")
def reproduced(tmp_path_factory):
    out = tmp_path_factory.mktemp("results")
    doc = reproduce(out, progress=False)
    return out, doc


def _leaves(d, prefix=""):
    if isinstance(d, dict):
        for k, v in d.items():
            yield from _leaves(v, f"{prefix}.{k}")
    elif isinstance(d, list):
        for i, v in enumerate(d):
            yield from _leaves(v, f"{prefix}[{i}]")
    else:
        yield prefix, d


def test_files_of_the_contract(reproduced):
    out, doc = reproduced
    assert (out / "report.html").is_file()
    assert (out / "metrics.json").is_file()
    for model in MODELS:
        for fig in FIGURES:
            png = out / "figures" / f"{fig}-{model}.png"
            assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n", png
    for model in MODELS:
        for sc in PAPER_SCENARIOS:
            for c in PAPER_CONTROLLERS:
                nc = out / "runs" / f"{sc}__{c}__{model}.nc"
                assert nc.is_file(), nc
    assert not list(out.rglob(".*.tmp")) and not list(out.rglob(".*.nc"))
    umask = os.umask(0)
    os.umask(umask)
    for f in (out / "metrics.json", out / "report.html", png, nc):
        assert f.stat().st_mode & 0o777 == 0o666 & ~umask, f  # not mkstemp's 0600


def test_metrics_json_shape(reproduced):
    out, doc = reproduced
    on_disk = json.loads((out / "metrics.json").read_text())
    assert on_disk == doc
    assert on_disk["uph_version"] == uph.__version__
    run = next(r for r in on_disk["runs"] if r["scenario"] == "paper-porpoising"
               and r["controller"] == "pptsmc-2nd" and r["model"] == "paper")
    assert set(run) >= {"scenario", "controller", "model", "dt_s", "duration_s", "heading",
                        "surge", "rudder", "thrust", "prescribed_bound"}
    assert set(run["heading"]) >= {"itae_deg_s", "iae_deg_s", "max_abs_error_deg",
                                   "settling_time_s", "overshoot_deg"}
    assert set(run["surge"]) >= {"itae_kn_s", "max_abs_error_kn", "settling_time_s"}
    assert run["dt_s"] == 0.001 and run["duration_s"] == 300.0
    for claim in on_disk["claims"]:
        assert set(claim) == {"id", "paper", "measured", "model", "status", "note",
                              "depends_on"}
        assert claim["depends_on"]
        assert claim["status"] in {"reproduced", "partial", "not-reproduced", "not-run"}
    ids = {c["id"] for c in on_disk["claims"]}
    assert {"table5-itae-ratio", "table5-max-error-ratio", "fig11d-within-5deg",
            "fig7-tsmc1st-oscillates", "fig6-surge-ptsmc-faster", "fig8-surge-ptsmc-faster",
            "fig9-heading-4x-faster", "fig5-rudder-4.5s", "fig11b-tsmc2nd-unstable",
            "predefined-time-heading", "predefined-time-surge"} <= ids


GOLDEN_EXTENSIONS = {".rudder.total_variation_deg", ".rudder.rms_rate_deg_s",
                     ".heading.final_abs_error_deg"}
"""Leaves added to a run after the golden file was made (rudder effort; a diverged run's
null final error); every leaf the golden file has is still compared."""


def test_golden_metrics(reproduced):
    _, doc = reproduced
    golden = json.loads(GOLDEN.read_text())
    paper_runs = [r for r in doc["runs"]  # the sea runs (issue 12) are not in the golden
                  if r["controller"] in (*PAPER_CONTROLLERS, "open-loop")
                  and r["scenario"] not in SEA_SCENARIOS]
    assert len(paper_runs) == len(golden["runs"])
    for got, want in zip(paper_runs, golden["runs"], strict=True):
        key = (want["scenario"], want["controller"], want["model"])
        assert (got["scenario"], got["controller"], got["model"]) == key
        got_leaves = dict(_leaves(got))
        want_leaves = dict(_leaves(want))
        extra = {p for p in set(got_leaves) - set(want_leaves) if not p.startswith(
            ".surge.settling_times_s[")}
        assert extra <= GOLDEN_EXTENSIONS, (key, extra)
        for path, b in want_leaves.items():
            a = got_leaves[path]
            if isinstance(b, float) and isinstance(a, float):
                assert a == pytest.approx(b, rel=1e-3, abs=1e-3), (key, path)
            else:
                assert a == b, (key, path)
    paper_claims = [c for c in doc["claims"] if not c["id"].startswith("abstract-")]
    assert [(c["id"], c["model"], c["status"]) for c in paper_claims] == [
        (c["id"], c["model"], c["status"]) for c in golden["claims"]]


def test_claims_recomputed_from_the_written_runs(reproduced):
    out, doc = reproduced
    runs = {}
    for nc in sorted((out / "runs").glob("*.nc")):
        sc, c, m = nc.stem.split("__")
        with xr.open_dataset(nc) as ds:
            runs[(sc, c, m)] = ds.load()
    per_run = {k: metrics(ds) for k, ds in runs.items()}
    claims = evaluate_claims(per_run, runs, MODELS)
    # the porpoising experiment's runs are metrics-only (its claims: the test below)
    paper_claims = [c for c in doc["claims"] if not c["id"].startswith(("abstract-",
                                                                        "porpoising-"))]
    # The files hold float32 (7 significant digits): statuses equal, numbers within 1e-5.
    assert [(c["id"], c["model"], c["status"]) for c in claims] == [
        (c["id"], c["model"], c["status"]) for c in paper_claims]
    for got, want in zip(claims, paper_claims, strict=True):
        if want["measured"] is None:
            assert got["measured"] is None
        else:
            assert got["measured"] == pytest.approx(want["measured"], rel=1e-5, abs=1e-9)


def test_run_files_are_compressed_within_40_mb(reproduced):
    pytest.importorskip("h5netcdf", reason="compression needs h5netcdf (a uph dependency)")
    out, doc = reproduced
    files = list((out / "runs").glob("*.nc"))
    total = sum(f.stat().st_size for f in files)
    # the paper's 26 runs; the baselines' and the physical experiments' are metrics-only
    assert len(files) == 26 and total <= 40e6, total / 1e6
    with xr.open_dataset(files[0]) as ds:
        assert ds.attrs["uph_version"] == uph.__version__ and ds["time"].dtype == np.float64


def test_table5_claim_is_the_ratio_of_the_runs(reproduced):
    _, doc = reproduced
    for model in MODELS:
        get = {(r["controller"]): r for r in doc["runs"]
               if r["scenario"] == "paper-porpoising" and r["model"] == model}
        ratio = get["pptsmc-2nd"]["heading"]["itae_deg_s"] / get["ptsmc-2nd"]["heading"][
            "itae_deg_s"]
        claim = next(c for c in doc["claims"]
                     if c["id"] == "table5-itae-ratio" and c["model"] == model)
        assert claim["measured"] == pytest.approx(ratio, rel=1e-5)
        expected = ("reproduced" if abs(ratio - 0.78) <= 0.1
                    else "partial" if ratio <= 0.95 else "not-reproduced")
        assert claim["status"] == expected


def test_report_is_self_contained(reproduced):
    out, _ = reproduced
    html = (out / "report.html").read_text()
    assert "http://" not in html and "https://" not in html
    assert "Table 5" in html
    assert len(re.findall(r'src="data:image/png;base64,', html)) >= 2 * len(FIGURES)
    for claim in ("table5-itae-ratio", "fig7-tsmc1st-oscillates"):
        assert claim in html


def test_fitted_gain_reproduces_its_one_number(reproduced):
    """The paper model's only fitted number: PTSMC_2nd max |e| = 7.02 deg (Table 5)."""
    _, doc = reproduced
    run = next(r for r in doc["runs"] if r["scenario"] == "paper-porpoising"
               and r["controller"] == "ptsmc-2nd" and r["model"] == "paper")
    assert run["heading"]["max_abs_error_deg"] == pytest.approx(7.02, abs=0.01)


def test_deterministic_metrics_json(tmp_path, capsys):
    a, b = tmp_path / "a", tmp_path / "b"
    for d in (a, b):
        assert main(["reproduce", "--out", str(d), "--model", "paper"]) == 0
        out, err = capsys.readouterr()
        # not a terminal: no progress, and exactly one summary line
        assert err == ""
        lines = out.strip().splitlines()
        assert len(lines) == 1 and str(d / "report.html") in lines[0]
        doc = json.loads((d / "metrics.json").read_text())
        statuses = [c["status"] for c in doc["claims"]]
        for status in set(statuses):
            assert f"{statuses.count(status)} {status}" in lines[0]
        assert lines[0].startswith(f"reproduce: {len(doc['runs'])} runs")
    assert (a / "metrics.json").read_bytes() == (b / "metrics.json").read_bytes()
    assert (a / "report.html").read_bytes() == (b / "report.html").read_bytes()


@pytest.mark.parametrize("model", MODELS)
def test_halving_dt_moves_table5_metrics_less_than_1_percent(model):
    for c in ("ptsmc-2nd", "pptsmc-2nd"):
        coarse = metrics(uph.simulate("paper-porpoising", controller=c, model=model, dt=1e-3))
        fine = metrics(uph.simulate("paper-porpoising", controller=c, model=model, dt=5e-4))
        for key in ("itae_deg_s", "max_abs_error_deg"):
            a, b = coarse["heading"][key], fine["heading"][key]
            assert abs(a - b) <= 0.01 * abs(b), (c, key, a, b)


def test_interrupted_reproduce_leaves_no_partial_file_and_reruns(tmp_path, monkeypatch):
    import uph.reproduce as rep

    out = tmp_path / "res"
    calls = {"n": 0}
    real = rep.write_netcdf

    def flaky(ds, target, **kw):
        calls["n"] += 1
        if calls["n"] == 3:
            raise KeyboardInterrupt
        return real(ds, target, **kw)

    monkeypatch.setattr(rep, "write_netcdf", flaky)
    with pytest.raises(KeyboardInterrupt):
        reproduce(out, models=("paper",), progress=False)
    leftovers = [p for p in out.rglob("*") if p.is_file()]
    assert len(leftovers) == 2  # the two runs written before the interruption
    for nc in leftovers:
        with xr.open_dataset(nc) as ds:
            assert ds.sizes["time"] > 0
    monkeypatch.setattr(rep, "write_netcdf", real)
    doc = reproduce(out, models=("paper",), progress=False)
    paper_runs = [r for r in doc["runs"] if r["controller"] in (*PAPER_CONTROLLERS, "open-loop")]
    assert len(list((out / "runs").glob("*.nc"))) == len(paper_runs)


def test_out_is_an_existing_file(tmp_path, capsys):
    f = tmp_path / "taken"
    f.write_text("x")
    assert main(["reproduce", "--out", str(f)]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "not a directory" in err[0]
    assert f.read_text() == "x"


def test_out_unwritable(capsys):
    assert main(["reproduce", "--out", "/proc/uph-results"]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "--out" in err[0]


def test_no_nan_in_metrics(reproduced):
    _, doc = reproduced
    for run in doc["runs"]:
        for path, v in _leaves(run):
            if isinstance(v, float):
                assert math.isfinite(v), path
    assert np.isfinite([c["measured"] for c in doc["claims"] if c["measured"] is not None]).all()


def test_a_diverged_run_is_reported_not_fatal(tmp_path, monkeypatch):
    import uph.reproduce as rep
    from uph.errors import SimulationDiverged

    real = rep.simulate

    def diverging(scenario, controller=None, **kw):
        if scenario == "paper-porpoising" and controller == "tsmc-2nd":
            raise SimulationDiverged("forced for the test", time=1.0)
        return real(scenario, controller=controller, **kw)

    monkeypatch.setattr(rep, "simulate", diverging)
    doc = reproduce(tmp_path / "res", models=("paper",), progress=False)
    bad = [r for r in doc["runs"] if r["status"] == "diverged"]
    assert len(bad) == 1 and bad[0]["controller"] == "tsmc-2nd"
    assert bad[0]["heading"]["max_abs_error_deg"] is None and "forced" in bad[0]["error"]
    claim = next(c for c in doc["claims"] if c["id"] == "fig11b-tsmc2nd-unstable")
    assert claim["status"] == "reproduced" and claim["measured"] is None
    assert not (tmp_path / "res" / "runs" / "paper-porpoising__tsmc-2nd__paper.nc").exists()
    assert "diverged" in (tmp_path / "res" / "report.html").read_text()


# ------------------------------------------------------------------- beyond the paper


def test_beyond_the_paper_waits_for_registered_baselines(reproduced):
    from uph.reproduce import BASELINES, available_baselines

    _, doc = reproduced
    assert set(BASELINES) == {"pid", "sta", "tsmc-2nd-dob", "adrc"}
    info = doc["beyond_the_paper"]
    assert info["baselines"] == list(available_baselines())
    assert info["comparators"] == ["pid", "tsmc-2nd-dob"] and info["hybrid"] == "pptsmc-2nd"
    abstract = [c for c in doc["claims"] if c["id"].startswith("abstract-superior-to-")]
    assert {(c["id"], c["model"]) for c in abstract} == {
        (f"abstract-superior-to-{x}", m) for x in ("pid", "tsmc-2nd-dob") for m in MODELS}
    for c in abstract:
        if c["id"].removeprefix("abstract-superior-to-") not in info["baselines"]:
            assert c["status"] == "not-run" and c["measured"] is None


def _abstract_status(runs, x, model):
    """The rule of the abstract's claim, re-derived from metrics.json's runs."""
    get = {(r["scenario"], r["controller"]): r for r in runs if r["model"] == model}
    h, b = get[("paper-porpoising", "pptsmc-2nd")], get[("paper-porpoising", x)]
    r_itae = h["heading"]["itae_deg_s"] / b["heading"]["itae_deg_s"]
    r_max = h["heading"]["max_abs_error_deg"] / b["heading"]["max_abs_error_deg"]
    calm = all(get[(sc, "pptsmc-2nd")]["heading"]["itae_deg_s"]
               <= 1.05 * get[(sc, x)]["heading"]["itae_deg_s"]
               for sc in ("paper-step", "paper-sine"))
    if r_itae <= 0.95 and r_max <= 0.95 and calm:
        return r_itae, "reproduced"
    return r_itae, "partial" if (r_itae <= 0.95 or r_max <= 0.95) else "not-reproduced"


def test_beyond_the_paper_with_stand_in_baselines(tmp_path, monkeypatch):
    """Built-in laws stand in for the baselines: pid = TSMC_2nd, tsmc-2nd-dob = PTSMC_2nd."""
    import uph.reproduce as rep

    stand_in = {"pid": "tsmc-2nd", "tsmc-2nd-dob": "ptsmc-2nd"}
    real = rep.simulate

    def simulate(scenario, controller=None, **kw):
        ds = real(scenario, controller=stand_in.get(controller, controller), **kw)
        if controller in stand_in:
            ds.attrs["controller"] = controller
        return ds

    monkeypatch.setattr(rep, "simulate", simulate)
    monkeypatch.setattr(rep, "SENSITIVITY", {})
    out = tmp_path / "res"
    doc = reproduce(out, models=("paper",), progress=False, baselines=tuple(stand_in))
    runs = doc["runs"]
    assert len(runs) == 13 + 6 and doc["beyond_the_paper"]["baselines"] == ["pid",
                                                                            "tsmc-2nd-dob"]
    by = {(r["scenario"], r["controller"]): r for r in runs}
    assert doc["beyond_the_paper"]["runs_written"] is False
    for sc in PAPER_SCENARIOS:
        assert not (out / "runs" / f"{sc}__pid__paper.nc").exists()  # metrics only
        assert by[(sc, "pid")]["heading"] == by[(sc, "tsmc-2nd")]["heading"]  # same law
        assert "total_variation_deg" in by[(sc, "pid")]["rudder"]
    for x in stand_in:
        claim = next(c for c in doc["claims"] if c["id"] == f"abstract-superior-to-{x}")
        ratio, status = _abstract_status(runs, x, "paper")
        assert claim["status"] == status and claim["measured"] == pytest.approx(ratio, rel=1e-5)
        assert claim["depends_on"] and "<=" in claim["note"]
    html = (out / "report.html").read_text()
    assert 'id="beyond"' in html and "abstract-superior-to-pid" in html
    section = html.split('id="beyond"')[1].split('id="runs"')[0]
    assert section.count("<code>paper-porpoising</code>") == 3  # hybrid, pid, dob rows


def test_abstract_claim_rule_edges():
    from uph.analysis.claims import abstract_claims

    def run(itae, emax, tv=1.0):
        return {"heading": {"itae_deg_s": itae, "max_abs_error_deg": emax},
                "rudder": {"total_variation_deg": tv}}

    def claim(hyb, base, calm=1.0, **over):
        m = {("paper-porpoising", "pptsmc-2nd", "paper"): hyb,
             ("paper-porpoising", "pid", "paper"): base}
        for sc in ("paper-step", "paper-sine"):
            m[(sc, "pptsmc-2nd", "paper")] = run(calm, 1.0)
            m[(sc, "pid", "paper")] = run(1.0, 1.0)
        m.update(over)
        return abstract_claims(m, ("paper",), ("pid",))[0]

    assert claim(run(0.9, 0.9), run(1.0, 1.0))["status"] == "reproduced"
    assert claim(run(0.9, 0.9), run(1.0, 1.0), calm=1.1)["status"] == "partial"
    assert claim(run(0.9, 1.0), run(1.0, 1.0))["status"] == "partial"
    assert claim(run(1.0, 1.0), run(1.0, 1.0))["status"] == "not-reproduced"
    assert claim(run(1.0, 1.0), None)["status"] == "reproduced"  # pid diverged
    assert claim(None, run(1.0, 1.0))["status"] == "not-reproduced"
    assert abstract_claims({}, ("paper",), ("pid",))[0]["status"] == "not-run"


def test_progress_only_on_a_terminal():
    import io

    from uph.progress import Progress

    class Tty(io.StringIO):
        def isatty(self) -> bool:
            return True

    tty = Tty()
    bar = Progress(3, enabled=None, stream=tty)
    bar.advance(label="paper-step/tsmc-2nd/paper")
    bar.advance(2, label="report")
    bar.close()
    text = tty.getvalue()
    assert "1/3 runs" in text and "paper-step/tsmc-2nd/paper" in text and "3/3 runs" in text
    assert text.endswith("\n") and text.count("\n") == 1
    never = Tty()
    Progress(3, enabled=False, stream=never).advance()
    pipe = io.StringIO()
    Progress(3, enabled=True, stream=pipe).advance()
    assert never.getvalue() == "" and pipe.getvalue() == ""


# ------------------------------------------------------- real porpoising (issue 10)


def test_physical_porpoising_experiment_is_in_the_output(reproduced):
    out, doc = reproduced
    for stem in ("fig12-porpoising-trim-heading", "fig13-speed-ramp"):
        png = out / "figures" / f"{stem}-physical.png"
        assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n", png
        assert not (out / "figures" / f"{stem}-paper.png").exists()
    # metrics only by default (the 40 MB budget), like the baselines
    assert doc["physical_porpoising"]["runs_written"] is False
    assert not list((out / "runs").glob("porpoising__*")) and not list(
        (out / "runs").glob("speed-ramp__*"))
    assert {(r["scenario"], r["controller"]) for r in doc["runs"] if r["model"] == "physical"
            } >= {("speed-ramp", "pptsmc-2nd"), *(("porpoising", c) for c in PAPER_CONTROLLERS)}
    html = (out / "report.html").read_text()
    assert 'id="porpoising"' in html and "Heading disturbance of porpoising" in html
    assert "porpoising-table5-itae-ratio" in html and "fig12-porpoising-trim-heading" in html


def test_porpoising_claims_are_the_ratios_of_the_runs(reproduced):
    _, doc = reproduced
    get = {r["controller"]: r for r in doc["runs"]
           if r["scenario"] == "porpoising" and r["model"] == "physical"}
    assert set(get) == set(PAPER_CONTROLLERS)
    for cid, key, paper in (("porpoising-table5-itae-ratio", "itae_deg_s", 0.78),
                            ("porpoising-table5-max-error-ratio", "max_abs_error_deg", 0.37)):
        ratio = get["pptsmc-2nd"]["heading"][key] / get["ptsmc-2nd"]["heading"][key]
        claim = next(c for c in doc["claims"] if c["id"] == cid)
        assert claim["model"] == "physical" and claim["paper"] == paper
        assert claim["measured"] == pytest.approx(ratio, rel=1e-5)
        expected = ("reproduced" if abs(ratio - paper) <= 0.2 * paper
                    else "partial" if ratio <= 0.95 else "not-reproduced")
        assert claim["status"] == expected
    assert not [c for c in doc["claims"]
                if c["id"].startswith("porpoising-") and c["model"] == "paper"]


def test_porpoising_moves_the_heading_and_the_stable_boat_does_not(reproduced):
    """Issue 10 item 6: the heading disturbance real porpoising produces, against the same
    boat at the physical set's own LCG (linearly stable at 10 kn)."""
    _, doc = reproduced
    info = doc["physical_porpoising"]
    assert info["margin_per_s"]["porpoising"] > 0.0 > info["margin_per_s"]["stable"]
    assert info["lcg_m"] == {"porpoising": 0.40, "stable": 0.448}
    rows = {r["controller"]: r for r in info["rows"]}
    assert set(rows) == set(PAPER_CONTROLLERS)
    for c in ("tsmc-2nd", "ptsmc-2nd", "pptsmc-2nd"):
        with_p, without = rows[c]["porpoising"], rows[c]["stable"]
        assert with_p["pitch_p2p_deg"] > 1.0 > 0.1 > without["pitch_p2p_deg"], c
        assert with_p["max_abs_error_deg"] > 10.0 * without["max_abs_error_deg"], c
        assert 0.0 < with_p["rms_error_deg"] <= with_p["max_abs_error_deg"], c


def _porpoising_metrics(itae_ratio, max_ratio):
    base = {"heading": {"itae_deg_s": 100.0, "max_abs_error_deg": 2.0}}
    prop = {"heading": {"itae_deg_s": 100.0 * itae_ratio, "max_abs_error_deg": 2.0 * max_ratio}}
    return {("porpoising", "ptsmc-2nd", "physical"): base,
            ("porpoising", "pptsmc-2nd", "physical"): prop}


@pytest.mark.parametrize(("ratios", "statuses"), [
    ((0.78, 0.37), ("reproduced", "reproduced")),
    ((0.6, 0.5), ("partial", "partial")),
    ((1.0, 0.30), ("not-reproduced", "reproduced")),
])
def test_porpoising_claim_rule(ratios, statuses):
    claims = [c for c in evaluate_claims(_porpoising_metrics(*ratios), {}, ("physical",))
              if c["id"].startswith("porpoising-")]
    assert [c["status"] for c in claims] == list(statuses)
    assert [c["measured"] for c in claims] == pytest.approx(list(ratios))


def test_porpoising_claims_absent_or_not_run():
    assert not [c for c in evaluate_claims({}, {}, ("physical",))
                if c["id"].startswith("porpoising-")]
    diverged = {("porpoising", "ptsmc-2nd", "physical"): None,
                ("porpoising", "pptsmc-2nd", "physical"): None}
    claims = [c for c in evaluate_claims(diverged, {}, ("physical",))
              if c["id"].startswith("porpoising-")]
    assert [c["status"] for c in claims] == ["not-run", "not-run"]


def test_paper_damping_comes_from_the_sway_yaw_model():
    """Issue 10 item 5: the paper set's D_22, D_66 are -Y_v, -N_r of the planing sway-yaw
    model at 15 kn for the paper's boat (scripts/paper_damping.py), in the brief's band, not
    the former 1 s time constants (docs/model.md sec. 10)."""
    import runpy

    script = Path(__file__).resolve().parents[1] / "scripts" / "paper_damping.py"
    d22, d66 = runpy.run_path(str(script))["paper_damping"]()
    p = uph.params.load("paper")
    assert p.damping.D_22 == pytest.approx(d22, rel=1e-3)
    assert p.damping.D_66 == pytest.approx(d66, rel=1e-3)
    assert 5.0 < d66 < 25.0  # the brief's -9 to -21 N m s band, widened
