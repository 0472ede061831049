"""Figures of any runs uph writes: ``uph plot RUN.nc`` and ``uph compare``'s ``compare.png``.

Both draw the same stacked panels against time — heading and its reference, heading error,
rudder angle, surge speed and its reference — from any number of runs, one colour per run
(:func:`uph.report.kit.colours`, derived from the order of the runs, so any controller, a
user's included, gets one). ``uph plot`` adds the x–y path of the boat. Axes are in the
paper's units (deg, kn, m), converted with :mod:`uph.units`; files are written atomically
and deterministically (no software metadata).
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Any

import numpy as np
from matplotlib.axes import Axes
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.figure import Figure

from uph.io import atomic_path
from uph.report.kit import colours, paper_name
from uph.units import DEG, KNOT

__all__ = ["PANELS", "check_run_file", "compare_figure", "plot_run", "write_figure"]

PANELS: tuple[tuple[str, str], ...] = (
    ("heading", "ψ [deg]"),
    ("error", "ψ_d − ψ [deg]"),
    ("rudder", "δ [deg]"),
    ("surge", "u [kn]"),
)
"""The time panels (name, y label), top to bottom."""

_REF_STYLE: dict[str, Any] = {"color": "black", "linestyle": "--", "linewidth": 1.0}
_RC: Any = {"font.size": 9.0, "axes.titlesize": 9.0, "axes.labelsize": 9.0,
            "legend.fontsize": 8.0, "axes.grid": True, "grid.alpha": 0.3,
            "lines.linewidth": 1.2, "path.simplify": True}
LINESTYLES: tuple[Any, ...] = ("-", (0, (5.0, 2.0)), "-.", (0, (1.0, 1.5)))
"""Line styles cycled with the colours, so curves that coincide stay visible."""
DPI = 110
"""Resolution of the PNGs."""


def _values(ds: Any, name: str) -> np.ndarray | None:
    return np.asarray(ds[name].values, dtype=np.float64) if name in ds.variables else None


def _wrap_deg(x: np.ndarray) -> np.ndarray:
    return (x + 180.0) % 360.0 - 180.0


def _core(ds: Any, name: str) -> np.ndarray:
    """A variable every run has (:data:`REQUIRED`)."""
    return np.asarray(ds[name].values, dtype=np.float64)


def _heading_error(ds: Any) -> np.ndarray:
    e = _values(ds, "heading_error")
    if e is None:
        e = np.deg2rad(_wrap_deg(np.rad2deg(_core(ds, "psi_ref") - _core(ds, "psi"))))
    return e


def _draw(axes: Sequence[Axes], runs: Mapping[str, Any], palette: Mapping[str, str]) -> None:
    """Draw the time panels for every run; the first run's references in black."""
    ax_h, ax_e, ax_d, ax_u = axes
    first = next(iter(runs.values()))
    t0 = np.asarray(first["time"].values, dtype=np.float64)
    ax_h.plot(t0, _core(first, "psi_ref") / DEG, label="reference", zorder=3, **_REF_STYLE)
    u_ref = _values(first, "u_ref")
    if u_ref is not None:
        ax_u.plot(t0, u_ref / KNOT, label="reference", zorder=3, **_REF_STYLE)
    for i, (label, ds) in enumerate(runs.items()):
        t = np.asarray(ds["time"].values, dtype=np.float64)
        style = {"color": palette[label], "label": label,
                 "linestyle": LINESTYLES[i % len(LINESTYLES)]}
        ax_h.plot(t, _core(ds, "psi") / DEG, **style)
        psi_m = _values(ds, "psi_measured")  # sensor noise and bias (issue 12)
        if psi_m is not None:
            ax_h.plot(t, psi_m / DEG, color=palette[label], linewidth=0.6, alpha=0.6,
                      label=f"{label}: measured")
        ax_e.plot(t, _heading_error(ds) / DEG, **style)
        delta = _values(ds, "delta")
        if delta is not None:
            ax_d.plot(t, delta / DEG, **style)
        u = _values(ds, "u")
        if u is not None:
            ax_u.plot(t, u / KNOT, **style)
    titles = ("heading angle and reference", "heading error (wrapped to ±180 deg)",
              "rudder angle", "surge speed and reference")
    for ax, (_, ylabel), title in zip(axes, PANELS, titles, strict=True):
        ax.set_ylabel(ylabel)
        ax.set_title(title, loc="left")
        if ax.get_legend_handles_labels()[0]:
            ax.legend(loc="best", framealpha=0.8)
    axes[-1].set_xlabel("time [s]")


def _figure(n_rows: int, height: float) -> Figure:
    fig = Figure(figsize=(8.0, height), layout="constrained")
    FigureCanvasAgg(fig)
    return fig


def compare_figure(runs: Mapping[str, Any], title: str) -> Figure:
    """Heading, error, rudder and surge of several runs, one colour per run.

    Parameters
    ----------
    runs : mapping
        Legend label -> Dataset (as :func:`uph.simulate` returns), in legend order.
    title : str
        The figure's title.

    Returns
    -------
    matplotlib.figure.Figure
    """
    import matplotlib

    with matplotlib.style.context("default"), matplotlib.rc_context(_RC):
        fig = _figure(4, 10.0)
        axes = fig.subplots(4, 1, sharex=True, squeeze=False)[:, 0]
        _draw(list(axes), runs, colours(list(runs)))
        fig.suptitle(title, fontsize=10)
    return fig


def plot_run(ds: Any, title: str | None = None) -> Figure:
    """One run: heading and reference, error, rudder, surge, and the x–y path of the boat.

    With sensor noise the measured heading is drawn beside the true one; with waves a panel
    shows the wave elevation at the boat.

    Parameters
    ----------
    ds : xarray.Dataset
        A run uph wrote (:func:`check_run_file` says whether a file is one).
    title : str, optional
        Default: ``scenario / controller / model`` from the attributes.

    Returns
    -------
    matplotlib.figure.Figure
    """
    import matplotlib

    attrs = ds.attrs
    label = paper_name(attrs.get("controller", "run"))
    title = title or " / ".join(str(attrs.get(k, "?")) for k in ("scenario", "controller",
                                                                 "model"))
    zeta = _values(ds, "wave_elevation")  # waves (issue 12): the sea at the boat
    with matplotlib.style.context("default"), matplotlib.rc_context(_RC):
        if zeta is None:
            fig = _figure(5, 13.0)
            grid = fig.add_gridspec(6, 1, height_ratios=[1, 1, 1, 1, 0.15, 2.2])
        else:
            fig = _figure(6, 15.0)
            grid = fig.add_gridspec(7, 1, height_ratios=[1, 1, 1, 1, 1, 0.15, 2.2])
        axes = [fig.add_subplot(grid[0, 0])]
        axes += [fig.add_subplot(grid[i, 0], sharex=axes[0]) for i in (1, 2, 3)]
        _draw(axes, {label: ds}, colours([label]))
        if zeta is not None:
            ax_w = fig.add_subplot(grid[4, 0], sharex=axes[0])
            ax_w.plot(np.asarray(ds["time"].values, dtype=np.float64), zeta * 100.0,
                      color="tab:blue", linewidth=0.8)
            ax_w.set_ylabel("ζ [cm]")
            ax_w.set_title("wave elevation at the boat (CG, positive up)", loc="left")
            axes[-1].set_xlabel("")
            ax_w.set_xlabel("time [s]")
        ax_xy = fig.add_subplot(grid[-1, 0])
        eta = _values(ds, "eta")
        if eta is not None and eta.ndim == 2 and eta.shape[1] >= 2:
            x, y = eta[:, 0], eta[:, 1]
            ax_xy.plot(y, x, color=colours([label])[label], label=label)
            ax_xy.plot([y[0]], [x[0]], marker="o", color="black", linestyle="none",
                       label="start")
            ax_xy.plot([y[-1]], [x[-1]], marker="s", color="black", linestyle="none",
                       label="end")
            ax_xy.set_aspect("equal", adjustable="datalim")
            ax_xy.legend(loc="best", framealpha=0.8)
        else:
            ax_xy.text(0.5, 0.5, "no position (eta) in this file", ha="center", va="center",
                       transform=ax_xy.transAxes, color="0.4")
        ax_xy.set_xlabel("east y [m]")
        ax_xy.set_ylabel("north x [m]")
        ax_xy.set_title("path of the boat (north-east, from above)", loc="left")
        fig.suptitle(title, fontsize=10)
    return fig


def write_figure(fig: Figure, path: str | Path) -> Path:
    """Save a figure as PNG atomically (no software metadata: byte-deterministic).

    Parameters
    ----------
    fig : matplotlib.figure.Figure
        The figure.
    path : str or Path
        The PNG file.

    Returns
    -------
    Path
        ``path``.
    """
    path = Path(path)
    try:
        with atomic_path(path) as tmp:
            fig.savefig(tmp, format="png", dpi=DPI, metadata={"Software": None})
    finally:
        fig.clear()
    return path


REQUIRED = ("time", "psi", "psi_ref")
"""Variables every run file uph writes has (besides the attribute ``uph_version``)."""


def check_run_file(path: str | Path) -> Any:
    """Open a run file uph wrote, or raise ParameterError saying in one line why not.

    Parameters
    ----------
    path : str or Path
        A NetCDF file from ``uph run --out``, ``uph reproduce`` (``runs/*.nc``) or a sweep's
        ``trajectories/``.

    Returns
    -------
    xarray.Dataset
        The run, loaded into memory (the file is closed).

    Raises
    ------
    uph.errors.ParameterError
        Missing or unreadable file, or one uph did not write (no ``uph_version`` attribute,
        or no ``time``/``psi``/``psi_ref``).
    """
    import xarray as xr

    from uph.errors import ParameterError

    path = Path(path)
    if not path.is_file():
        raise ParameterError(f"'{path}': no such file")
    try:
        with xr.open_dataset(path) as ds:
            ds = ds.load()
    except Exception:  # noqa: BLE001 - any reader error is one line
        raise ParameterError(f"'{path}': not a run file uph wrote (not a NetCDF file any "
                             "installed reader opens)") from None
    missing = [v for v in REQUIRED if v not in ds.variables]
    if "uph_version" not in ds.attrs or missing:
        why = "no uph_version attribute" if "uph_version" not in ds.attrs else (
            "no " + ", ".join(missing))
        raise ParameterError(f"'{path}': not a run file uph wrote ({why})")
    return ds
