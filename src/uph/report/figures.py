"""The paper's Figures 5-11 drawn from simulated runs (matplotlib, Agg, PNG).

:func:`make_figures` takes the runs of a reproduction, keyed by
``(scenario_id, controller_id, model_id)``, and writes one PNG per paper figure into a
directory, named ``figNN-<what>-<model>.png`` (see :data:`FIGURES`). Axes are in the
paper's units (deg, kn, s, N, N m), converted with :mod:`uph.units`; legends use the
paper's controller names. A run that is missing (not simulated, or diverged) is skipped:
its curves are left out and the panel says so. Every file is written atomically (temporary
file in the same directory, then :func:`os.replace`) and byte-deterministically (no
software/version metadata, fixed style).

Figures are built on :class:`matplotlib.figure.Figure` with the Agg canvas directly, not
through :mod:`matplotlib.pyplot`, so nothing is kept in pyplot's global figure registry.
"""

from __future__ import annotations

import contextlib
import json
import math
import os
from collections.abc import Callable, Iterator, Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import matplotlib
import matplotlib.style
import numpy as np
import numpy.typing as npt
from matplotlib.axes import Axes
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.figure import Figure

from uph.io import atomic_path
from uph.report.kit import paper_name
from uph.units import DEG, KNOT

__all__ = ["FIGURES", "PHYSICAL_FIGURES", "FigureSpec", "PhysicalExperiment", "RunKey", "Runs",
           "figure_filename", "figure_spec", "make_figures", "make_physical_figures"]

RunKey = tuple[str, str, str]
"""(scenario_id, controller_id, model_id)."""

Runs = Mapping[RunKey, Any]
"""Runs of a reproduction: key -> ``xarray.Dataset`` from :func:`uph.simulate`."""

FloatArray = npt.NDArray[np.float64]

DPI = 110
"""Resolution of the PNGs."""


RUDDER_SCENARIO = "rudder-step"
OPEN_LOOP = "open-loop"

PAPER_RUDDER_TIME_S = 4.5
"""Sec. 4: 'A total time of 4.5 s was required to rotate the rudder ... by 30 deg' (Fig. 5a)."""

PAPER_ERROR_BAND_DEG = 5.0
"""Sec. 4.3: the P&PTSMC_2nd heading error 'was bounded in the range of +/-5 deg' (Fig. 11d)."""

DEFAULT_RATE_LIMIT = 10.0 * DEG
"""Rudder slew limit [rad/s] of Sec. 4, used when a run does not carry its parameters."""

_COLOURS = {
    "tsmc-1st": "tab:green",
    "tsmc-2nd": "tab:blue",
    "ptsmc-2nd": "tab:red",
    "pptsmc-2nd": "tab:purple",
    OPEN_LOOP: "tab:blue",
}
_LINESTYLES: dict[str, Any] = {
    "ptsmc-2nd": (0, (5.0, 2.0)),
    "pptsmc-2nd": "-.",
}
"""Dashed styles for the later controllers, so curves that coincide stay visible."""
_REF_STYLE: dict[str, Any] = {"color": "black", "linestyle": "--", "linewidth": 1.0}

_RC: Any = {  # Any: matplotlib types rc keys as a Literal of every known key
    "font.size": 9.0,
    "axes.titlesize": 9.0,
    "axes.labelsize": 9.0,
    "legend.fontsize": 8.0,
    "xtick.labelsize": 8.0,
    "ytick.labelsize": 8.0,
    "axes.grid": True,
    "grid.alpha": 0.3,
    "lines.linewidth": 1.2,
    "path.simplify": True,
}

_SCALE_RATIO = 10.0
"""A panel whose curves differ in magnitude by more than this gets a symlog y-axis."""


@dataclass(frozen=True)
class FigureSpec:
    """One of the paper's figures.

    Attributes
    ----------
    stem : str
        File name without the model suffix (``fig07-step-heading``).
    number : int
        The paper's figure number.
    title : str
        Short title (figure heading).
    paper_caption : str
        The paper's caption, verbatim.
    note : str
        What this reproduction plots, where it differs from the caption.
    runs : tuple of (scenario_id, controller_id)
        The runs the figure draws on.
    """

    stem: str
    number: int
    title: str
    paper_caption: str
    note: str
    runs: tuple[tuple[str, str], ...]


FIGURES: tuple[FigureSpec, ...] = (
    FigureSpec(
        "fig05-rudder", 5, "Hydraulic rudder response to a 30 deg command",
        "Time-delayed output angle and rudder slew rate for rudder input. (a) rudder angle; "
        "(b) angle rate.",
        "Open-loop run: rudder commanded to 30 deg at t = 0, no thrust, 10 s. The marker is the "
        "paper's statement that 30 deg is reached after 4.5 s; the dashed lines in (b) are the "
        "slew-rate limit of the run's parameter set.",
        ((RUDDER_SCENARIO, OPEN_LOOP),),
    ),
    FigureSpec(
        "fig06-step-surge", 6, "Surge response to a 15 kn step (Sec. 4.1)",
        "Time response for step surge velocity command: (a) surge velocity output; (b) surge "
        "velocity error.",
        "TSMC is the surge law of the tsmc-2nd run (eq 38), PTSMC1 that of the ptsmc-2nd run "
        "(eq 29, Table 4 gains). The paper's second, faster PTSMC2 case (gains not given) is "
        "not drawn.",
        (("paper-step", "tsmc-2nd"), ("paper-step", "ptsmc-2nd")),
    ),
    FigureSpec(
        "fig07-step-heading", 7, "Heading response to a 30 deg step with rudder lag (Sec. 4.1)",
        "Time response for step heading-angle command under input delay: (a) heading-angle "
        "output of TSMC_1st and TSMC_2nd systems; (b) heading-angle output of TSMC_2nd and "
        "PTSMC_2nd systems; (c) heading-angle error of TSMC_1st, TSMC_2nd, and PTSMC_2nd "
        "systems.",
        "Heading errors are wrapped to [-180, 180) deg. Where the curves differ in size by more "
        "than a factor of ten the error axis is symmetric-logarithmic, and where a heading "
        "leaves the plotted range the axis is clipped; the panel titles say so.",
        (("paper-step", "tsmc-1st"), ("paper-step", "tsmc-2nd"), ("paper-step", "ptsmc-2nd")),
    ),
    FigureSpec(
        "fig08-sine-surge", 8, "Surge response to the 10/15/20/25 kn steps (Sec. 4.2)",
        "Time response and control input for multi-step surge velocity command of PTSMC_2nd "
        "and P&PTSMC_2nd systems: (a) surge velocity output; (b) surge velocity error; (c) "
        "propulsion force control input.",
        "The caption names PTSMC_2nd and P&PTSMC_2nd, but the text of Sec. 4.2 compares the "
        "TSMC and PTSMC surge laws; as the text, the TSMC_2nd and PTSMC_2nd runs are drawn.",
        (("paper-sine", "tsmc-2nd"), ("paper-sine", "ptsmc-2nd")),
    ),
    FigureSpec(
        "fig09-sine-heading", 9, "Heading response to 30 deg sin(0.157 t) (Sec. 4.2)",
        "Time response and control input for sine heading-angle command of TSMC_2nd and "
        "PTSMC_2nd systems: (a) sine angle output; (b) sine angle error; (c) rudder angle "
        "control input.",
        "Heading errors are wrapped to [-180, 180) deg.",
        (("paper-sine", "tsmc-2nd"), ("paper-sine", "ptsmc-2nd")),
    ),
    FigureSpec(
        "fig10-porpoising-surge", 10,
        "Surge response under the pitching-moment disturbance (Sec. 4.3)",
        "Disturbance response for multi-step surge velocity command of PTSMC_2nd and "
        "P&PTSMC_2nd systems: (a) multi-step velocity output; (b) multi-step velocity error.",
        "",
        (("paper-porpoising", "ptsmc-2nd"), ("paper-porpoising", "pptsmc-2nd")),
    ),
    FigureSpec(
        "fig11-porpoising-heading", 11,
        "Heading response under the pitching-moment disturbance (Sec. 4.3)",
        "Disturbance response for sine heading-angle command: (a) generated pitching moment; "
        "(b) sine heading-angle output; (c) sine heading-angle error of TSMC_2nd, PTSMC_2nd, "
        "and P&PTSMC_2nd systems; (d) sine heading-angle error of PTSMC_2nd and P&PTSMC_2nd "
        "systems for the prescribed error bound.",
        "(a) is the pitching moment D_q of eq (13) logged in the P&PTSMC_2nd run (or the first "
        "available of the others). In (d) the dashed lines are the paper's +/-5 deg band and "
        "the dotted lines the prescribed funnel +/-rho(t) (eq 20) of P&PTSMC_2nd. Heading "
        "errors are wrapped to [-180, 180) deg.",
        (("paper-porpoising", "tsmc-2nd"), ("paper-porpoising", "ptsmc-2nd"),
         ("paper-porpoising", "pptsmc-2nd")),
    ),
)
"""The figures :func:`make_figures` writes, in order."""

PORPOISING_SCENARIO = "porpoising"
SPEED_RAMP_SCENARIO = "speed-ramp"
SPEED_RAMP_CONTROLLER = "pptsmc-2nd"

PHYSICAL_FIGURES: tuple[FigureSpec, ...] = (
    FigureSpec(
        "fig12-porpoising-trim-heading", 12,
        "Trim and heading during real porpoising (issue 10)", "",
        "The physical boat with its CG at 0.40 m (scenario porpoising: its heave-pitch "
        "linearisation at 10 kn is unstable) under the paper's sine heading command 30 deg "
        "sin(0.157 t), with PTSMC_2nd and P&PTSMC_2nd; grey: the same run of the same boat "
        "with the physical set's own LCG (no porpoising). Trim = reference trim + pitch. (d) "
        "zooms into four seconds: the pitch limit cycle and the heading error it causes.",
        ((PORPOISING_SCENARIO, "ptsmc-2nd"), (PORPOISING_SCENARIO, "pptsmc-2nd")),
    ),
    FigureSpec(
        "fig13-speed-ramp", 13,
        "Trim, sinkage, resistance, porpoising margin vs speed (issue 10)", "",
        "Scenario speed-ramp (5 to 25 kn over 120 s, heading held, P&PTSMC_2nd) on the "
        "physical boat, against the run's surge speed; dashed: the steady state "
        "uph.model.equilibrium_curve at each speed. (c) draws the run's thrust (light: as "
        "logged, with the surge law's kick at every 1/6 kn step of the reference; solid: its "
        "mean over each 1 s step), which equals the resistance plus m du/dt (about 2 N on "
        "this ramp). (d) is the largest real part of the linear heave-pitch eigenvalues (> 0: "
        "porpoising), not measured from the run, for this boat and (dotted) the porpoising "
        "scenario's boat with its CG at 0.40 m; the run's pitch rate q on the right axis "
        "shows where the run oscillated.",
        ((SPEED_RAMP_SCENARIO, SPEED_RAMP_CONTROLLER),),
    ),
)
"""The figures of the physical porpoising and speed-ramp experiments
(:func:`make_physical_figures`)."""

_BY_STEM = {f.stem: f for f in (*FIGURES, *PHYSICAL_FIGURES)}


def figure_filename(stem: str, model: str) -> str:
    """``<stem>-<model>.png``, the file name of figure ``stem`` for ``model``.

    Parameters
    ----------
    stem : str
        The figure's stem (``fig07-step-heading``).
    model : str
        Model id.

    Returns
    -------
    str
    """
    return f"{stem}-{model}.png"


def figure_spec(path: str | os.PathLike[str]) -> FigureSpec | None:
    """The spec of a figure file written by :func:`make_figures` (None if not one).

    Parameters
    ----------
    path : str or path-like
        A file name or path.

    Returns
    -------
    FigureSpec or None
    """
    name = Path(path).name
    if not name.endswith(".png"):
        return None
    for spec in (*FIGURES, *PHYSICAL_FIGURES):
        if name.startswith(spec.stem + "-"):
            return spec
    return None


# ----------------------------------------------------------------------------- helpers


def _values(ds: Any, name: str) -> FloatArray | None:
    """A variable of a run as a float array, or None if the run lacks it."""
    try:
        if name not in ds:
            return None
        return np.asarray(ds[name].values, dtype=np.float64)
    except (KeyError, TypeError, ValueError):
        return None


def _time(ds: Any) -> FloatArray:
    return np.asarray(ds["time"].values, dtype=np.float64)


def _finite_absmax(a: FloatArray) -> float:
    f = np.abs(a[np.isfinite(a)])
    return float(f.max()) if f.size else 0.0


def _nice_ceil(x: float) -> float:
    """The smallest of 1, 2, 2.5, 5 x 10^k that is >= x (x > 0)."""
    k = math.floor(math.log10(x))
    for m in (1.0, 2.0, 2.5, 5.0, 10.0):
        v = m * 10.0**k
        if v >= x * (1.0 - 1e-12):
            return v
    return 10.0 ** (k + 1)


@dataclass
class _Panel:
    """Curves drawn in one panel, to decide the y-scale afterwards."""

    ax: Axes
    title: str
    curves: list[FloatArray]
    missing: list[str]


def _finish(panel: _Panel, suffix: str = "") -> None:
    """Title (with the scale note and any missing run), and the legend.

    A missing run is named in the title; a panel with nothing drawn says so in its middle.
    """
    title = panel.title + suffix
    if panel.missing:
        note = "no run: " + ", ".join(panel.missing)
        if panel.curves:
            title += f" [{note}]"
        else:
            panel.ax.text(0.5, 0.5, note, transform=panel.ax.transAxes, ha="center",
                          va="center", fontsize=8, color="0.4",
                          bbox={"facecolor": "white", "edgecolor": "0.7", "alpha": 0.8})
    panel.ax.set_title(title, loc="left")
    handles, _ = panel.ax.get_legend_handles_labels()
    if handles:
        panel.ax.legend(loc="best", framealpha=0.8)


def _error_scale(panel: _Panel) -> str:
    """Symlog y when the curves differ in size by more than :data:`_SCALE_RATIO`.

    Returns the title suffix saying so ("" if linear).
    """
    mags = sorted(m for m in (_finite_absmax(c) for c in panel.curves) if m > 0.0)
    if len(mags) < 2 or mags[-1] <= _SCALE_RATIO * mags[0]:
        return ""
    linthresh = _nice_ceil(mags[0])
    panel.ax.set_yscale("symlog", linthresh=linthresh, linscale=1.0)
    return f" (symlog y: linear within ±{linthresh:g})"


def _clip_to(panel: _Panel, lo: float, hi: float, unit: str) -> str:
    """Clip the y-axis to [lo, hi] if a curve leaves it; the title suffix saying so."""
    data_lo = min((float(np.nanmin(c)) for c in panel.curves if np.isfinite(c).any()),
                  default=lo)
    data_hi = max((float(np.nanmax(c)) for c in panel.curves if np.isfinite(c).any()),
                  default=hi)
    if data_lo >= lo and data_hi <= hi:
        return ""
    y0, y1 = max(lo, data_lo), min(hi, data_hi)
    pad = 0.03 * (y1 - y0)
    panel.ax.set_ylim(y0 - pad, y1 + pad)
    return f" (y clipped to [{y0:.0f}, {y1:.0f}] {unit})"


def _heading_range(ref_deg: Sequence[FloatArray], initial_deg: Sequence[float]
                   ) -> tuple[float, float]:
    """The y-range a heading panel may span: the range of the reference and of the initial
    headings, widened by twice its span (at least 10 deg)."""
    values = [float(v) for r in ref_deg for v in (np.nanmin(r), np.nanmax(r))
              if np.isfinite(r).any()]
    values += [float(v) for v in initial_deg if math.isfinite(v)]
    if not values:
        return -180.0, 180.0
    lo, hi = min(values), max(values)
    span = max(hi - lo, 10.0)
    return lo - 2.0 * span, hi + 2.0 * span


class _Drawer:
    """Draw one model's figures from the runs."""

    def __init__(self, runs: Runs, model: str) -> None:
        self.runs = runs
        self.model = model

    def run(self, scenario: str, controller: str) -> Any | None:
        return self.runs.get((scenario, controller, self.model))

    def curves(self, panel: _Panel, scenario: str, controllers: Sequence[str], var: str,
               scale: float, labels: Mapping[str, str] | None = None) -> None:
        """Plot ``var / scale`` of each controller's run; note the missing ones."""
        for c in controllers:
            label = (labels or {}).get(c, paper_name(c))
            ds = self.run(scenario, c)
            y = None if ds is None else _values(ds, var)
            if ds is None or y is None:
                panel.missing.append(label)
                continue
            y = y / scale
            panel.ax.plot(_time(ds), y, color=_COLOURS.get(c), label=label,
                          linestyle=_LINESTYLES.get(c, "-"))
            panel.curves.append(y)

    def reference(self, panel: _Panel, scenario: str, controllers: Sequence[str], var: str,
                  scale: float) -> FloatArray | None:
        """Plot the reference ``var`` of the first available run; return it (scaled)."""
        for c in controllers:
            ds = self.run(scenario, c)
            y = None if ds is None else _values(ds, var)
            if ds is not None and y is not None:
                y = y / scale
                panel.ax.plot(_time(ds), y, label="reference", zorder=3, **_REF_STYLE)
                return y
        return None

    # ------------------------------------------------------------------------ figures

    def fig05(self, axes: Sequence[Axes]) -> None:
        ds = self.run(RUDDER_SCENARIO, OPEN_LOOP)
        a = _Panel(axes[0], "(a) rudder angle", [], [])
        b = _Panel(axes[1], "(b) rudder angle rate", [], [])
        if ds is None:
            a.missing.append("open-loop rudder step")
            b.missing.append("open-loop rudder step")
        else:
            t = _time(ds)
            delta = _values(ds, "delta")
            cmd = _values(ds, "delta_cmd")
            rate = _values(ds, "delta_rate")
            if cmd is not None:
                a.ax.plot(t, cmd / DEG, label="command", **_REF_STYLE)
            if delta is not None:
                a.ax.plot(t, delta / DEG, color=_COLOURS[OPEN_LOOP], label="rudder angle")
                a.curves.append(delta / DEG)
                if rate is None and delta.size > 1:
                    rate = np.gradient(delta, t)
            else:
                a.missing.append("rudder angle")
            a.ax.plot([PAPER_RUDDER_TIME_S], [30.0], marker="o", linestyle="none",
                      color="tab:red", label=f"paper: 30 deg at {PAPER_RUDDER_TIME_S:g} s")
            a.ax.axvline(PAPER_RUDDER_TIME_S, color="tab:red", linewidth=0.8, linestyle=":")
            limit = _rate_limit(ds) / DEG
            if rate is not None:
                b.ax.plot(t, rate / DEG, color=_COLOURS[OPEN_LOOP], label="rudder rate")
                b.curves.append(rate / DEG)
            else:
                b.missing.append("rudder rate")
            for sign in (1.0, -1.0):
                b.ax.axhline(sign * limit, color="black", linestyle="--", linewidth=1.0,
                             label=f"±{limit:g} deg/s limit" if sign > 0 else None)
        a.ax.set_ylabel("δ [deg]")
        b.ax.set_ylabel("dδ/dt [deg/s]")
        _finish(a)
        _finish(b)

    def fig06(self, axes: Sequence[Axes]) -> None:
        sc, ctrls = "paper-step", ("tsmc-2nd", "ptsmc-2nd")
        self.surge_panels(axes, sc, ctrls, {"tsmc-2nd": "TSMC", "ptsmc-2nd": "PTSMC1"})
        for ax in axes[:2]:
            ax.set_xlim(0.0, 5.0)  # the surge transient is over in about a second
            ax.set_title(ax.get_title(loc="left") + " (first 5 s)", loc="left")

    def heading_panel(self, ax: Axes, title: str, sc: str, ctrls: Sequence[str]) -> None:
        p = _Panel(ax, title, [], [])
        ref = self.reference(p, sc, ctrls, "psi_ref", DEG)
        self.curves(p, sc, ctrls, "psi", DEG)
        lo, hi = _heading_range([] if ref is None else [ref],
                                [float(c[0]) for c in p.curves if c.size])
        ax.set_ylabel("ψ [deg]")
        _finish(p, _clip_to(p, lo, hi, "deg"))

    def error_panel(self, ax: Axes, title: str, sc: str, ctrls: Sequence[str]) -> _Panel:
        p = _Panel(ax, title, [], [])
        self.curves(p, sc, ctrls, "heading_error", DEG)
        ax.set_ylabel("ψ_d − ψ [deg]")
        return p

    def fig07(self, axes: Sequence[Axes]) -> None:
        sc = "paper-step"
        self.heading_panel(axes[0], "(a) heading angle, TSMC_1st and TSMC_2nd", sc,
                           ("tsmc-1st", "tsmc-2nd"))
        self.heading_panel(axes[1], "(b) heading angle, TSMC_2nd and PTSMC_2nd", sc,
                           ("tsmc-2nd", "ptsmc-2nd"))
        c = self.error_panel(axes[2], "(c) heading-angle error", sc,
                             ("tsmc-1st", "tsmc-2nd", "ptsmc-2nd"))
        _finish(c, _error_scale(c))

    def surge_panels(self, axes: Sequence[Axes], sc: str, ctrls: tuple[str, ...],
                     labels: dict[str, str] | None = None) -> None:
        """(a) surge speed with its reference and (b) its error, in knots."""
        a = _Panel(axes[0], "(a) surge velocity", [], [])
        self.reference(a, sc, ctrls, "u_ref", KNOT)
        self.curves(a, sc, ctrls, "u", KNOT, labels)
        a.ax.set_ylabel("u [kn]")
        _finish(a)
        b = _Panel(axes[1], "(b) surge velocity error", [], [])
        self.curves(b, sc, ctrls, "surge_error", KNOT, labels)
        b.ax.set_ylabel("u_d − u [kn]")
        _finish(b)

    def fig08(self, axes: Sequence[Axes]) -> None:
        sc, ctrls = "paper-sine", ("tsmc-2nd", "ptsmc-2nd")
        self.surge_panels(axes, sc, ctrls)
        c = _Panel(axes[2], "(c) propulsion force", [], [])
        self.curves(c, sc, ctrls, "thrust", 1.0)
        c.ax.set_ylabel("thrust [N]")
        _finish(c)

    def fig09(self, axes: Sequence[Axes]) -> None:
        sc, ctrls = "paper-sine", ("tsmc-2nd", "ptsmc-2nd")
        self.heading_panel(axes[0], "(a) heading angle", sc, ctrls)
        b = self.error_panel(axes[1], "(b) heading-angle error", sc, ctrls)
        _finish(b, _error_scale(b))
        c = _Panel(axes[2], "(c) rudder angle", [], [])
        self.curves(c, sc, ctrls, "delta", DEG)
        c.ax.set_ylabel("δ [deg]")
        _finish(c)

    def fig10(self, axes: Sequence[Axes]) -> None:
        self.surge_panels(axes, "paper-porpoising", ("ptsmc-2nd", "pptsmc-2nd"))

    def fig11(self, axes: Sequence[Axes]) -> None:
        sc = "paper-porpoising"
        three = ("tsmc-2nd", "ptsmc-2nd", "pptsmc-2nd")
        two = ("ptsmc-2nd", "pptsmc-2nd")
        a = _Panel(axes[0], "(a) pitching moment D_q", [], [])
        for c in ("pptsmc-2nd", "ptsmc-2nd", "tsmc-2nd"):
            ds = self.run(sc, c)
            dq = None if ds is None else _values(ds, "pitching_moment")
            if ds is not None and dq is not None:
                a.ax.plot(_time(ds), dq, color="tab:brown", label=f"D_q ({paper_name(c)} run)")
                a.curves.append(dq)
                break
        else:
            a.missing.append("pitching moment")
        a.ax.set_ylabel("D_q [N m]")
        _finish(a)
        self.heading_panel(axes[1], "(b) heading angle", sc, three)
        c3 = self.error_panel(axes[2], "(c) heading-angle error", sc, three)
        _finish(c3, _error_scale(c3))
        d = self.error_panel(axes[3], "(d) heading-angle error and prescribed bound", sc, two)
        for sign in (1.0, -1.0):
            d.ax.axhline(sign * PAPER_ERROR_BAND_DEG, color="black", linestyle="--",
                         linewidth=1.0,
                         label=f"±{PAPER_ERROR_BAND_DEG:g} deg (paper)" if sign > 0 else None)
        ds = self.run(sc, "pptsmc-2nd")
        rho = None if ds is None else _values(ds, "rho")
        if ds is not None and rho is not None:
            t = _time(ds)
            for sign in (1.0, -1.0):
                d.ax.plot(t, sign * rho / DEG, color="black", linestyle=":", linewidth=1.0,
                          label="±ρ(t), P&PTSMC_2nd" if sign > 0 else None)
            # keep the funnel's 30 deg start from flattening the errors: show up to the
            # larger of the errors and the steady funnel
            rho_ss = _finite_absmax(rho[len(rho) // 2:]) / DEG if rho.size else 0.0
            top = max([PAPER_ERROR_BAND_DEG, rho_ss] + [_finite_absmax(y) for y in d.curves])
            d.ax.set_ylim(-1.15 * top, 1.15 * top)
        _finish(d)


def _rate_limit(ds: Any) -> float:
    """The rudder slew limit [rad/s] from a run's parameters (Sec. 4's 10 deg/s otherwise)."""
    try:
        p = json.loads(ds.attrs["params"])
        return float(p["rudder"]["rate_max"])
    except (KeyError, TypeError, ValueError, AttributeError):
        return DEFAULT_RATE_LIMIT


_DRAW: dict[str, tuple[int, Callable[[_Drawer, Sequence[Axes]], None]]] = {
    "fig05-rudder": (2, _Drawer.fig05),
    "fig06-step-surge": (2, _Drawer.fig06),
    "fig07-step-heading": (3, _Drawer.fig07),
    "fig08-sine-surge": (3, _Drawer.fig08),
    "fig09-sine-heading": (3, _Drawer.fig09),
    "fig10-porpoising-surge": (2, _Drawer.fig10),
    "fig11-porpoising-heading": (4, _Drawer.fig11),
}


@contextlib.contextmanager
def _style() -> Iterator[None]:
    """Matplotlib's default style plus ours, whatever the user's matplotlibrc says."""
    with matplotlib.style.context("default"), matplotlib.rc_context(_RC):
        yield


def _save_atomic(fig: Figure, path: Path) -> None:
    with atomic_path(path) as tmp:
        fig.savefig(tmp, format="png", dpi=DPI, metadata={"Software": None})


def make_figures(runs: Runs, out_dir: Path, model: str) -> list[Path]:
    """Write the paper's Figures 5-11 for one model as PNGs.

    Parameters
    ----------
    runs : mapping
        ``(scenario_id, controller_id, model_id) -> xarray.Dataset`` (from
        :func:`uph.simulate`). Figure 5 uses ``("rudder-step", "open-loop", model)``; the
        others the paper scenarios. Missing runs are skipped (the panel notes them).
    out_dir : Path
        Directory to write into (created if needed).
    model : str
        Model id whose runs are drawn; it ends every file name.

    Returns
    -------
    list of Path
        The files written, in the order of :data:`FIGURES` (always all seven).
    """
    out_dir = Path(out_dir)
    out_dir.mkdir(parents=True, exist_ok=True)
    drawer = _Drawer(runs, model)
    written: list[Path] = []
    with _style():
        for spec in FIGURES:
            n_panels, draw = _DRAW[spec.stem]
            fig = Figure(figsize=(7.0, 1.2 + 2.1 * n_panels), layout="constrained")
            FigureCanvasAgg(fig)
            axes = fig.subplots(n_panels, 1, sharex=True, squeeze=False)[:, 0]
            draw(drawer, list(axes))
            axes[-1].set_xlabel("time [s]")
            fig.suptitle(f"Fig. {spec.number} — {spec.title} (model: {model})", fontsize=10)
            path = out_dir / figure_filename(spec.stem, model)
            try:
                _save_atomic(fig, path)
            finally:
                fig.clear()
            written.append(path)
    return written


# ------------------------------------------------------- the physical experiments (issue 10)


@dataclass(frozen=True)
class PhysicalExperiment:
    """What Figures 12 and 13 draw besides the runs.

    Attributes
    ----------
    attitude : mapping
        ``"porpoising"``, ``"stable"``, ``"speed-ramp"`` -> (reference trim [rad], reference
        CG height [m]) of the boat of that run: the plant measures pitch and heave from it
        (trim = reference trim + theta, CG height = reference height - z).
    stable : mapping
        Controller id -> run of the porpoising scenario on the boat that does not porpoise.
    curve : mapping or None
        :func:`uph.model.equilibrium_curve` of the speed-ramp boat (``speed`` [m/s], ``trim``
        [rad], ``cg_height`` [m], ``resistance`` [N], ``margin`` [1/s]).
    curve_porpoising : mapping or None
        The same for the porpoising scenario's boat (only its ``margin`` is drawn).
    lcg : tuple of float
        (porpoising, stable) LCG [m] forward of the transom, for the legends.
    """

    attitude: Mapping[str, tuple[float, float]]
    stable: Mapping[str, Any]
    curve: Mapping[str, Any] | None
    lcg: tuple[float, float]
    curve_porpoising: Mapping[str, Any] | None = None


_STABLE_STYLE: dict[str, Any] = {"color": "0.55", "linewidth": 1.0}
_ZOOM_S = (60.0, 64.0)
"""Window of Fig. 12 (d) [s]."""


def _trim_deg(ds: Any, tau_ref: float) -> FloatArray | None:
    theta = _values(ds, "theta")
    return None if theta is None else (tau_ref + theta) / DEG


def _fig12(axes: Sequence[Axes], runs: Runs, model: str, exp: PhysicalExperiment) -> None:
    sc, two = PORPOISING_SCENARIO, ("ptsmc-2nd", "pptsmc-2nd")
    tau_p = exp.attitude.get("porpoising", (0.0, 0.0))[0]
    tau_s = exp.attitude.get("stable", (0.0, 0.0))[0]
    lcg_p, lcg_s = exp.lcg
    a = _Panel(axes[0], f"(a) trim (LCG {lcg_p:g} m porpoises; grey: LCG {lcg_s:g} m)", [], [])
    b = _Panel(axes[1], "(b) heading angle", [], [])
    c = _Panel(axes[2], "(c) heading-angle error", [], [])
    for ctrl in two:
        ds = runs.get((sc, ctrl, model))
        if ds is None:
            for p in (a, b, c):
                p.missing.append(paper_name(ctrl))
            continue
        t = _time(ds)
        style = {"color": _COLOURS.get(ctrl), "linestyle": _LINESTYLES.get(ctrl, "-"),
                 "label": paper_name(ctrl), "linewidth": 0.8}
        for p, y in ((a, _trim_deg(ds, tau_p)), (b, _values(ds, "psi")),
                     (c, _values(ds, "heading_error"))):
            if y is None:
                continue
            y = y if p is a else y / DEG
            p.ax.plot(t, y, **style)
            p.curves.append(y)
    ref = next((runs[(sc, k, model)] for k in two if (sc, k, model) in runs), None)
    psi_ref = None if ref is None else _values(ref, "psi_ref")
    if psi_ref is not None:
        b.ax.plot(_time(ref), psi_ref / DEG, label="reference", zorder=3, **_REF_STYLE)
    ds_s = exp.stable.get("pptsmc-2nd")
    if ds_s is not None:
        t = _time(ds_s)
        trim = _trim_deg(ds_s, tau_s)
        if trim is not None:
            a.ax.plot(t, trim, label=f"P&PTSMC_2nd, LCG {lcg_s:g} m", **_STABLE_STYLE)
        c.ax.plot(t, ds_s.heading_error.values / DEG, label=f"P&PTSMC_2nd, LCG {lcg_s:g} m",
                  **_STABLE_STYLE)
    a.ax.set_ylabel("trim [deg]")
    b.ax.set_ylabel("ψ [deg]")
    c.ax.set_ylabel("ψ_d − ψ [deg]")
    for p in (a, b, c):
        _finish(p)
    # (d): a few seconds of the limit cycle, trim (left) and heading error (right)
    d = _Panel(axes[3], f"(d) P&PTSMC_2nd, {_ZOOM_S[0]:g}-{_ZOOM_S[1]:g} s: trim (solid) "
               "and heading error (dotted, right axis)", [], [])
    right = d.ax.twinx()
    for ds, tau, colour, lab in ((runs.get((sc, "pptsmc-2nd", model)), tau_p, "tab:purple",
                                  f"LCG {lcg_p:g} m"),
                                 (ds_s, tau_s, "0.55", f"LCG {lcg_s:g} m")):
        if ds is None:
            d.missing.append(lab)
            continue
        t = _time(ds)
        w = (t >= _ZOOM_S[0]) & (t <= _ZOOM_S[1])
        trim = _trim_deg(ds, tau)
        if trim is not None:
            d.ax.plot(t[w], trim[w], color=colour, label=f"trim, {lab}")
            d.curves.append(trim[w])
        right.plot(t[w], ds.heading_error.values[w] / DEG, color=colour, linestyle=":",
                   label=f"heading error, {lab}")
    d.ax.set_ylabel("trim [deg]")
    right.set_ylabel("ψ_d − ψ [deg]")
    right.grid(False)
    _finish(d)
    axes[3].set_xlabel("time [s]")
    axes[2].set_xlabel("time [s]")


def _fig13(axes: Sequence[Axes], runs: Runs, model: str, exp: PhysicalExperiment) -> None:
    ds = runs.get((SPEED_RAMP_SCENARIO, SPEED_RAMP_CONTROLLER, model))
    tau_r, z_r = exp.attitude.get("speed-ramp", (0.0, 0.0))
    titles = ("(a) trim", "(b) CG height above the calm waterline (sinkage)",
              "(c) resistance", "(d) heave-pitch porpoising margin")
    panels = [_Panel(ax, t, [], []) for ax, t in zip(axes, titles, strict=True)]
    curve = exp.curve
    if curve is not None:
        kn = np.asarray(curve["speed"], dtype=float) / KNOT
        for p, y in zip(panels, (np.asarray(curve["trim"]) / DEG,
                                 np.asarray(curve["cg_height"]) * 1e3,
                                 np.asarray(curve["resistance"]),
                                 np.asarray(curve["margin"])), strict=True):
            p.ax.plot(kn, y, label="equilibrium (uph.model.equilibrium_curve)", **_REF_STYLE)
        m = np.asarray(curve["margin"], dtype=float)
        unstable = np.where(np.isfinite(m), m > 0.0, False)
        if unstable.any():
            panels[3].ax.fill_between(kn, 0.0, 1.0, where=unstable, color="tab:red",
                                      alpha=0.12, transform=panels[3].ax.get_xaxis_transform(),
                                      label="porpoises (margin > 0)")
        panels[3].ax.axhline(0.0, color="black", linewidth=0.8)
        cp = exp.curve_porpoising
        if cp is not None:
            panels[3].ax.plot(np.asarray(cp["speed"], dtype=float) / KNOT,
                              np.asarray(cp["margin"], dtype=float), color="tab:red",
                              linestyle=":", label=f"equilibrium, LCG {exp.lcg[0]:g} m")
    else:
        for p in panels:
            p.missing.append("equilibrium curve")
    if ds is None:
        for p in panels[:3]:
            p.missing.append("speed-ramp run")
    else:
        u = _values(ds, "u")
        kn_run = u / KNOT if u is not None else _time(ds)
        eta = ds["eta"].values
        series = ((tau_r + eta[:, 4]) / DEG, (z_r - eta[:, 2]) * 1e3, _values(ds, "thrust"))
        for p, y, lab in zip(panels[:3], series, ("run", "run", "run: thrust"), strict=True):
            if y is None:
                p.missing.append(lab)
                continue
            light = p is panels[2]
            p.ax.plot(kn_run, y, color="tab:purple", linewidth=0.6 if light else 0.9,
                      alpha=0.35 if light else 1.0, label=lab)
            p.curves.append(y)
        thrust = series[2]
        if thrust is not None and u is not None:
            t = _time(ds)
            edges = np.arange(0.0, math.floor(t[-1]) + 1.0)
            idx = np.searchsorted(t, edges)
            means = [(float(u[i:j].mean()), float(thrust[i:j].mean()))
                     for i, j in zip(idx[:-1], idx[1:], strict=True) if j > i]
            if means:
                mu, mt = np.array(means).T
                panels[2].ax.plot(mu / KNOT, mt, color="tab:purple", linewidth=1.2,
                                  label="run: thrust, mean over each 1 s step")
        q = _values(ds, "q")
        if q is not None:
            inset = panels[3].ax.twinx()
            inset.plot(kn_run, q / DEG, color="tab:purple", linewidth=0.6, alpha=0.6)
            inset.set_ylabel("run: pitch rate q [deg/s]", color="tab:purple")
            inset.grid(False)
    units = ("trim [deg]", "CG height [mm]", "R [N]", "max Re λ [1/s]")
    for p, unit in zip(panels, units, strict=True):
        p.ax.set_ylabel(unit)
        _finish(p)
    axes[-1].set_xlabel("surge speed [kn]")
    axes[-1].set_xlim(5.0, 25.0)


def make_physical_figures(runs: Runs, out_dir: Path, exp: PhysicalExperiment,
                          model: str = "physical") -> list[Path]:
    """Write Figures 12 (trim and heading during porpoising) and 13 (the speed ramp).

    Parameters
    ----------
    runs : mapping
        ``(scenario_id, controller_id, model_id) -> xarray.Dataset``; Figure 12 draws
        ``("porpoising", c, model)`` for PTSMC_2nd and P&PTSMC_2nd, Figure 13
        ``("speed-ramp", "pptsmc-2nd", model)``. Missing runs are noted in the panels.
    out_dir : Path
        Directory to write into (created if needed).
    exp : PhysicalExperiment
        Reference attitudes, the non-porpoising runs and the equilibrium curve.
    model : str
        Model id whose runs are drawn; it ends every file name.

    Returns
    -------
    list of Path
        The two files written, in the order of :data:`PHYSICAL_FIGURES`.
    """
    out_dir = Path(out_dir)
    out_dir.mkdir(parents=True, exist_ok=True)
    written: list[Path] = []
    with _style():
        for spec, draw in zip(PHYSICAL_FIGURES, (_fig12, _fig13), strict=True):
            fig = Figure(figsize=(7.0, 1.2 + 2.1 * 4), layout="constrained")
            FigureCanvasAgg(fig)
            if draw is _fig12:
                gs = fig.add_gridspec(4, 1)
                top = fig.add_subplot(gs[0])
                axes = [top, fig.add_subplot(gs[1], sharex=top),
                        fig.add_subplot(gs[2], sharex=top), fig.add_subplot(gs[3])]
            else:
                axes = list(fig.subplots(4, 1, sharex=True, squeeze=False)[:, 0])
            draw(axes, runs, model, exp)
            fig.suptitle(f"Fig. {spec.number} — {spec.title} (model: {model})", fontsize=10)
            path = out_dir / figure_filename(spec.stem, model)
            try:
                _save_atomic(fig, path)
            finally:
                fig.clear()
            written.append(path)
    return written
