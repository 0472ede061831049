"""`uph compare`: several controllers on the same boat; html, png and metrics.json."""

from __future__ import annotations

import json
import re

import pytest

from uph.analysis import metrics
from uph.cli import main
from uph.compare import compare, parse_controllers
from uph.errors import ParameterError
from uph.report.kit import colours

IDS = ("tsmc-2nd", "ptsmc-2nd", "pptsmc-2nd")
DURATION = 6.0


@pytest.fixture(scope="module")
def compared(tmp_path_factory):
    out = tmp_path_factory.mktemp("cmp")
    doc = compare("paper-step", IDS, out, duration=DURATION)
    return out, doc


def test_three_files_and_the_runs_schema(compared):
    out, doc = compared
    assert sorted(p.name for p in out.iterdir()) == ["compare.html", "compare.png",
                                                      "metrics.json"]
    on_disk = json.loads((out / "metrics.json").read_text())
    assert on_disk == doc
    assert [r["controller"] for r in doc["runs"]] == list(IDS) == doc["controllers"]
    for r in doc["runs"]:
        assert r["status"] == "ok"
        assert set(r) >= {"scenario", "controller", "model", "dt_s", "duration_s", "heading",
                          "surge", "rudder", "thrust", "prescribed_bound"}
        assert set(r["rudder"]) >= {"max_abs_deg", "max_rate_deg_s", "total_variation_deg",
                                    "rms_rate_deg_s"}
        assert r["rudder"]["total_variation_deg"] >= r["rudder"]["max_abs_deg"] > 0.0
    assert (out / "compare.png").read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


def test_same_boat_same_numbers_as_simulate(compared):
    import uph

    _, doc = compared
    ds = uph.simulate("paper-step", controller="ptsmc-2nd", duration=DURATION)
    assert doc["runs"][1] == {**metrics(ds), "status": "ok"}


def test_html_is_self_contained_with_one_colour_per_controller(compared):
    out, _ = compared
    html = (out / "compare.html").read_text()
    assert "<script" not in html and not re.search(r"(src|href)=\"(?!data:|#)", html)
    assert html.count("data:image/png;base64,") == 1
    swatches = re.findall(r'class="swatch" style="background:(#[0-9a-f]{6})"', html)
    assert len(swatches) == len(IDS) == len(set(swatches))
    assert "P&amp;PTSMC_2nd" in html and "RMS rudder rate" in html


@pytest.mark.parametrize("n", [1, 3, 10, 11, 40])
def test_colours_are_derived_for_any_number(n):
    ids = [f"c{i}" for i in range(n)]
    palette = colours(ids)
    assert list(palette) == ids and len(set(palette.values())) == n


def test_overrides_change_the_boat_for_every_controller(tmp_path):
    doc = compare("paper-step", IDS[:2], tmp_path, duration=DURATION,
                  overrides={"hull.m": 30.0})
    assert doc["overrides"] == {"hull.m": 30.0}
    import uph

    ds = uph.simulate("paper-step", controller="tsmc-2nd", duration=DURATION,
                      overrides={"hull.m": 30.0})
    assert doc["runs"][0]["heading"] == metrics(ds)["heading"]


def test_cli_compare(tmp_path, capsys):
    out = tmp_path / "c"
    assert main(["compare", "paper-step", "--controllers", "tsmc-2nd,ptsmc-2nd", "--dt",
                 "0.002", "--out", str(out)]) == 0
    text = capsys.readouterr().out
    assert text.strip().splitlines()[-1].startswith("compare: 2 controllers (2 ok)")
    assert json.loads((out / "metrics.json").read_text())["dt_s"] == 0.002


@pytest.mark.parametrize("args, message", [
    (["--controllers", "tsmc-2nd,nope"], "nope"),
    (["--controllers", "tsmc-2nd,,ptsmc-2nd"], "--controllers"),
    (["--controllers", "tsmc-2nd,tsmc-2nd"], "twice"),
    (["--controllers", "tsmc-2nd", "--set", "hull.m=-1"], "hull.m"),
    (["--controllers", "tsmc-2nd", "--set", "nokey=1"], "nokey"),
    (["--controllers", "tsmc-2nd", "--model", "wet"], "--model"),
    (["--controllers", "tsmc-2nd", "--dt", "0.5"], "dt"),
])
def test_bad_input_is_one_line_and_writes_nothing(tmp_path, capsys, args, message):
    out = tmp_path / "never"
    assert main(["compare", "paper-step", *args, "--out", str(out)]) == 2
    err = capsys.readouterr().err.strip()
    assert len(err.splitlines()) == 1 and message in err and "Traceback" not in err
    assert not out.exists()


def test_bad_out_is_refused(tmp_path):
    blocker = tmp_path / "file"
    blocker.write_text("x")
    with pytest.raises(ParameterError, match="not a directory"):
        compare("paper-step", IDS[:1], blocker, duration=1.0)
    with pytest.raises(ParameterError, match="expected"):
        parse_controllers("")


def test_a_diverged_controller_is_a_row_not_a_crash(tmp_path, monkeypatch):
    import uph.compare as cmp
    from uph.errors import SimulationDiverged

    real = cmp.simulate

    def simulate(scenario, controller=None, **kw):
        if controller == "ptsmc-2nd" and kw.get("duration") != 0.01:
            raise SimulationDiverged("forced for the test at t = 1.000 s", time=1.0)
        return real(scenario, controller=controller, **kw)

    monkeypatch.setattr(cmp, "simulate", simulate)
    doc = compare("paper-step", IDS[:2], tmp_path, duration=2.0)
    assert [r["status"] for r in doc["runs"]] == ["ok", "diverged"]
    bad = doc["runs"][1]
    assert bad["heading"]["itae_deg_s"] is None and "forced" in bad["error"]
    assert set(bad["rudder"]) >= {"total_variation_deg", "rms_rate_deg_s"}
    html = (tmp_path / "compare.html").read_text()
    assert "diverged" in html and (tmp_path / "compare.png").is_file()
