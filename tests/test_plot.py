"""`uph plot RUN.nc`: a figure of any run file uph writes; exit 2 on any other file."""

from __future__ import annotations

import numpy as np
import pytest
import xarray as xr

import uph
from uph.cli import main
from uph.io import write_netcdf

PNG = b"\x89PNG\r\n\x1a\n"


@pytest.fixture(scope="module")
def run_file(tmp_path_factory):
    path = tmp_path_factory.mktemp("plot") / "run.nc"
    write_netcdf(uph.simulate("paper-sine", controller="pptsmc-2nd", duration=5.0), path)
    return path


def test_plot_writes_a_png_beside_the_run(run_file, capsys):
    assert main(["plot", str(run_file)]) == 0
    png = run_file.with_suffix(".png")
    assert png.read_bytes()[:8] == PNG
    assert str(png) in capsys.readouterr().out


def test_plot_of_reproduce_style_and_sweep_style_files(tmp_path):
    ds = uph.simulate("paper-step", controller="tsmc-2nd", duration=2.0)
    for single in (False, True):  # uph run --out, and reproduce's float32 runs
        nc = tmp_path / f"r{int(single)}.nc"
        write_netcdf(ds, nc, single_precision=single)
        out = tmp_path / f"r{int(single)}-fig.png"
        assert main(["plot", str(nc), "--out", str(out)]) == 0
        assert out.read_bytes()[:8] == PNG


def test_plot_figure_has_the_five_panels(run_file):
    from uph.report.runplots import check_run_file, plot_run

    fig = plot_run(check_run_file(run_file))
    titles = [ax.get_title(loc="left") for ax in fig.axes]
    assert len(fig.axes) == 5
    assert titles[0].startswith("heading") and titles[2] == "rudder angle"
    assert titles[-1].startswith("path of the boat")
    line = fig.axes[-1].lines[0]
    ds = xr.open_dataset(run_file)
    assert np.allclose(line.get_xdata(), ds.eta.values[:, 1])  # east on x
    ds.close()


def test_plot_refuses_files_uph_did_not_write(tmp_path, capsys):
    foreign = tmp_path / "foreign.nc"
    xr.Dataset({"a": ("t", np.zeros(3))}).to_netcdf(foreign)
    junk = tmp_path / "junk.nc"
    junk.write_text("not netcdf")
    no_psi = tmp_path / "nopsi.nc"
    xr.Dataset({"a": ("t", np.zeros(3))}, attrs={"uph_version": "0.1.0"}).to_netcdf(no_psi)
    for path, why in ((foreign, "uph_version"), (junk, "NetCDF"), (no_psi, "psi"),
                      (tmp_path / "missing.nc", "no such file")):
        assert main(["plot", str(path)]) == 2
        err = capsys.readouterr().err.strip()
        assert len(err.splitlines()) == 1 and why in err, err
        assert not path.with_suffix(".png").exists()


def test_plot_bad_out(run_file, tmp_path, capsys):
    assert main(["plot", str(run_file), "--out", str(tmp_path / "x.jpg")]) == 2
    assert ".png" in capsys.readouterr().err
