"""The `uph` command: exit codes, one-line errors, nothing half-written."""

from __future__ import annotations

import subprocess
import sys

import pytest
import xarray as xr

from uph.cli import main


def _run(*args: str) -> subprocess.CompletedProcess[str]:
    return subprocess.run([sys.executable, "-m", "uph", *args], capture_output=True, text=True,
                          timeout=300)


def test_run_writes_a_netcdf(tmp_path, capsys):
    out = tmp_path / "run.nc"
    assert main(["run", "paper-step", "--controller", "tsmc-2nd", "--out", str(out)]) == 0
    text = capsys.readouterr().out
    assert "ITAE" in text and "paper-step / tsmc-2nd / paper" in text
    with xr.open_dataset(out) as ds:  # NetCDF-4 (h5netcdf) or NetCDF-3: xarray picks
        assert ds.attrs["controller"] == "tsmc-2nd"
        assert float(ds.time[-1]) == pytest.approx(60.0)
    assert [p.name for p in tmp_path.iterdir()] == ["run.nc"]


def test_every_controller_runs(capsys):
    for c in ("tsmc-1st", "tsmc-2nd", "ptsmc-2nd", "pptsmc-2nd"):
        assert main(["run", "paper-sine", "--controller", c, "--set", "controller.c_r4=5"]) == 0
    assert capsys.readouterr().out.count("heading: ITAE") == 4


BAD = [
    (["run", "no-such-scenario", "--controller", "tsmc-2nd"], "scenario 'no-such-scenario'"),
    (["run", "paper-step", "--controller", "lqr"], "controller 'lqr'"),
    (["run", "paper-step", "--model", "fancy"], "model 'fancy'"),
    (["run", "paper-step", "--dt", "0"], "--dt"),
    (["run", "paper-step", "--dt", "-1"], "--dt"),
    (["run", "paper-step", "--dt", "5"], "dt = 5"),
    (["run", "paper-step", "--dt", "abc"], "--dt"),
    (["run", "paper-step", "--set", "hull.mass=3"], "unknown parameter key 'hull.mass'"),
    (["run", "paper-step", "--set", "hull.m"], "KEY=VALUE"),
    (["run", "paper-step", "--set", "hull.m=-1"], "hull.m = -1"),
    (["run", "paper-step", "--set", "controller.kappa_r=100"], "controller.kappa_r"),
    (["run", "paper-step", "--set", "controller.p_r=1.5"], "controller.p_r"),
    (["run", "paper-step", "--set", "controller.gamma_r=1"], "controller.gamma_r"),
    (["run", "paper-step", "--set", "controller.rho_ss=40"], "controller.rho_ss"),
    (["run", "paper-step", "--set", "controller.alpha_1=0.5"], "eq (48)"),
    (["run", "paper-step", "--set", "controller.T_cr=0"], "controller.T_cr"),
    (["run", "paper-step", "--set", "rudder.t_d=0"], "rudder.t_d"),
    (["run", "paper-step", "--set", "controller.gamma_rule=maybe"], "gamma_rule"),
    (["frobnicate"], "invalid choice"),
]


@pytest.mark.parametrize(("argv", "needle"), BAD)
def test_bad_input_exits_2_with_one_line(argv, needle, tmp_path, capsys):
    out = tmp_path / "x.nc"
    code = main([*argv, "--out", str(out)] if argv[0] == "run" else argv)
    err = capsys.readouterr().err.strip().splitlines()
    assert code == 2
    assert len(err) == 1, err
    assert needle in err[0]
    assert not out.exists() and not list(tmp_path.iterdir())


def test_bad_config_files(tmp_path, capsys):
    bad = tmp_path / "bad.toml"
    bad.write_text("x = [\n")
    neg = tmp_path / "neg.toml"
    neg.write_text('base = "paper"\n[hull]\nm = -2\n')
    for f, needle in ((bad, "malformed TOML"), (neg, "hull.m = -2"),
                      (tmp_path / "missing.toml", "cannot be read")):
        assert main(["run", "paper-step", "--config", str(f)]) == 2
        err = capsys.readouterr().err.strip().splitlines()
        assert len(err) == 1 and needle in err[0]


def test_out_must_be_a_writable_nc_path(tmp_path, capsys):
    for out, needle in ((tmp_path / "x.csv", ".nc"), (tmp_path / "no" / "x.nc", "does not exist"),
                        (tmp_path, "is a directory")):
        assert main(["run", "paper-step", "--out", str(out)]) == 2
        err = capsys.readouterr().err.strip().splitlines()
        assert len(err) == 1 and needle in err[0]


def test_no_traceback_in_a_real_process(tmp_path):
    res = _run("run", "paper-step", "--set", "hull.m=-1", "--out", str(tmp_path / "a.nc"))
    assert res.returncode == 2
    assert "Traceback" not in res.stderr
    assert res.stderr.count("\n") == 1
    assert not (tmp_path / "a.nc").exists()


def test_list_shows_ids_and_units(capsys):
    assert main(["list"]) == 0
    out = capsys.readouterr().out
    for needle in ("paper-step", "paper-sine", "paper-porpoising", "tsmc-1st", "pptsmc-2nd",
                   "physical", "rudder.t_d", "controller.kappa_r", "deg", "gamma_rule"):
        assert needle in out


def test_diverged_run_exits_1(capsys):
    code = main(["run", "paper-porpoising", "--controller", "ptsmc-2nd", "--model", "physical",
                 "--set", "planing.hydrodynamics=paper",  # the constant springs (issue 10)
                 "--set", "disturbance.pitch_coupling=1",
                 "--set", "restoring.K_55=0", "--set", "damping.D_55=0"])
    assert code == 1
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "diverged" in err[0]


def test_list_shows_plausible_ranges_and_the_design_rule(capsys):
    assert main(["list"]) == 0
    out = capsys.readouterr().out
    line = next(x for x in out.splitlines() if x.strip().startswith("rudder.delta_max"))
    assert "allowed (0, 90) deg" in line and "plausible [5, 45] deg" in line
    assert "design.KEY" in out and "rudder.dead_time" in out


def test_implausible_set_warns_and_runs(capsys):
    assert main(["run", "paper-step", "--controller", "ptsmc-2nd",
                 "--set", "rudder.delta_max=0.52"]) == 0
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) <= 1  # once per process: an earlier test may have warned already
    assert all("rudder.delta_max = 0.52 deg" in e and "plausible" in e for e in err)


def test_unknown_set_key_suggests_the_closest(capsys):
    assert main(["run", "paper-step", "--set", "rudder.td=1.0"]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "did you mean 'rudder.t_d'" in err


def test_design_set_runs_and_bad_design_key_exits_2(tmp_path, capsys):
    out = tmp_path / "a.nc"
    assert main(["run", "paper-step", "--controller", "ptsmc-2nd", "--set", "rudder.t_d=1.8",
                 "--set", "design.rudder.t_d=1.8", "--out", str(out)]) == 0
    assert out.is_file()
    capsys.readouterr()
    assert main(["run", "paper-step", "--set", "design.rudder.t_dd=1.8"]) == 2
    assert "did you mean 'design.rudder.t_d'" in capsys.readouterr().err
