"""The examples run (as python-control runs its examples in CI)."""

from __future__ import annotations

import runpy
import sys
from pathlib import Path

import numpy as np
import pytest

import uph
from uph.units import DEG

EXAMPLES = Path(__file__).resolve().parents[1] / "examples"


def test_boat_loop_drives_the_controller_without_a_simulator(capsys):
    mod = runpy.run_path(str(EXAMPLES / "boat_loop.py"))
    log = mod["main"](EXAMPLES / "data" / "measurements.csv")
    t, thrust, rudder = np.array(log).T
    assert len(log) == 501 and np.allclose(np.diff(t), 0.02)
    assert np.all(np.abs(rudder) <= 30.0 * DEG + 1e-12)
    assert np.all(np.isfinite(thrust))
    # after the start-up transient the boat tracks 10 kn: thrust near R(10 kn) = 110 N
    assert 80.0 < np.median(thrust[t > 5.0]) < 140.0
    assert "thrust" in capsys.readouterr().out


def test_recorded_measurements_match_the_simulator():
    rows = np.loadtxt(EXAMPLES / "data" / "measurements.csv", delimiter=",", skiprows=1)
    ds = uph.simulate("paper-sine", controller="pptsmc-2nd", duration=10.0, log_rate_hz=50.0)
    assert np.allclose(rows[:, 6], ds.psi.values, atol=1e-8)


def test_own_boat_file_loads_and_runs(capsys):
    from uph.cli import main

    p = uph.params.load(EXAMPLES / "myboat.toml")
    assert p.name == "myboat" and p.hull.m == 24.0 and p.rudder.t_d == 0.6
    assert p.rudder.rate_max == 20.0 * DEG and p.controller.c_r4 == 5.0
    assert p.planing.C_f == uph.params.load("physical").planing.C_f  # inherited from the base
    assert p.entries["hull.I_z"].source == "bifilar pendulum test"
    assert main(["run", "paper-step", "--controller", "pptsmc-2nd", "--config",
                 str(EXAMPLES / "myboat.toml")]) == 0
    assert "paper-step / pptsmc-2nd / myboat" in capsys.readouterr().out


def test_study_example_is_valid():
    from uph.studies.study import load_study

    study = load_study(EXAMPLES / "study.toml")
    assert study.n_runs == 20 * 4 * 2


def test_gym_pid_example_steers_onto_the_heading(capsys):
    pytest.importorskip("gymnasium")
    mod = runpy.run_path(str(EXAMPLES / "gym_pid.py"))
    result = mod["main"](duration=20.0)
    assert result["diverged"] == 0.0
    # from a 30 deg step: the ITAE of an error that settles within seconds, far below the
    # 30 deg x 20^2 / 2 s^2 = 6000 deg s of no steering at all
    assert 0.0 < result["itae_deg_s"] < 200.0
    assert result["return"] < 0.0
    assert "ITAE" in capsys.readouterr().out


def _example_scripts() -> list[Path]:
    return sorted(EXAMPLES.glob("*.py"))


def test_there_are_examples():
    assert _example_scripts()


@pytest.mark.parametrize("script", _example_scripts(), ids=lambda p: p.name)
def test_every_example_runs_as_a_script(script, tmp_path, monkeypatch, capsys):
    """Each ``examples/*.py`` as ``python examples/X.py`` runs it: no arguments, any directory."""
    monkeypatch.chdir(tmp_path)
    monkeypatch.setattr(sys, "argv", [str(script)])
    try:
        runpy.run_path(str(script), run_name="__main__")
    except ModuleNotFoundError as exc:  # an optional extra the example is about
        if exc.name and not exc.name.startswith("uph"):
            pytest.skip(f"{script.name} needs {exc.name}")
        raise
    except SystemExit as exc:
        assert exc.code in (0, None), f"{script.name} exited with {exc.code}"
    assert capsys.readouterr().out.strip(), f"{script.name} printed nothing"


def test_my_controller_example_runs_both_variants(capsys, monkeypatch):
    # examples/my_controller.py: the Python and the compiled PD give the same run, settle
    # the paper-step heading step and respect the rudder limit; the CLI runs it by path
    import importlib

    monkeypatch.syspath_prepend(str(EXAMPLES))  # imported as a module (numba caches its kernel)
    out = importlib.import_module("my_controller").main(duration=60.0)
    py, comp = out["python"]["ds"], out["compiled"]["ds"]
    assert comp.attrs["controller_kind"] == "compiled" and py.attrs["controller_kind"] == "python"
    np.testing.assert_allclose(py.psi.values, comp.psi.values, rtol=0, atol=1e-12)
    last = py.time.values > 50.0
    assert np.abs(py.heading_error.values[last]).max() < 0.5 * DEG
    assert np.all(np.abs(py.delta.values) <= 30.0 * DEG)
    assert "compiled: max |e|" in capsys.readouterr().out
    from uph.cli import main

    assert main(["run", "paper-step", "--controller", "my_controller:make_pd_compiled",
                 "--set", "rudder.t_d=1.8"]) == 0
    assert "paper-step / my_controller:make_pd_compiled / paper" in capsys.readouterr().out


def test_seaway_study_example_is_valid():
    from uph.studies.study import load_study

    study = load_study(EXAMPLES / "seaway_study.toml")
    assert study.n_runs == 1 * 3 * 4 * 3 * 2 and study.scenario == "seaway"
