"""Performance metrics of a simulated run (ITAE, IAE, max |e|, settling, overshoot).

The array functions take SI (or any consistent) units and return plain Python floats in
the units of their inputs. :func:`metrics` turns one simulation ``xarray.Dataset`` into the
per-run dictionary that ``metrics.json`` holds (see ``docs/architecture.md``): heading in
degrees, surge in knots, every float rounded to six significant digits.

Conventions
-----------
ITAE
    :math:`\\int t\\,|e(t)|\\,dt` with the absolute simulation time ``t`` (the run starts at
    ``t = 0``), trapezoidal rule on the samples.
Settling time
    python-control's ``step_info`` convention: the last time |e| is outside the band
    ``|e| > band``, measured from the start of the window, with the crossing interpolated
    linearly between samples. ``0.0`` if |e| never leaves the band, ``None`` if it is still
    outside the band at the last sample of the window (not settled).
"""

from __future__ import annotations

import json
import math
from collections.abc import Sequence
from typing import Any

import numpy as np
import numpy.typing as npt

from uph.analysis.runmetrics import RunMetrics
from uph.sim.simulate import (  # one definition: the in-loop one
    RUDDER_EFFORT_ATTRS,
    SETTLING_FRACTION,
)
from uph.units import DEG, KNOT

__all__ = ["iae", "itae", "max_abs", "metrics", "metrics_from_summary", "overshoot", "rms",
           "run_metrics", "settling_time", "total_variation"]

ArrayLike = npt.ArrayLike
FloatArray = npt.NDArray[np.float64]

SIGNIFICANT_DIGITS = 6
"""Significant digits every float of :func:`metrics` is rounded to."""


_TIME_TOL = 1e-9
"""Relative tolerance on window bounds, so a sample at 19.999999999997 s counts as 20 s."""


# ----------------------------------------------------------------------------- helpers


def _as_1d(name: str, x: ArrayLike) -> FloatArray:
    a = np.asarray(x, dtype=np.float64)
    if a.ndim != 1:
        raise ValueError(f"{name} must be one-dimensional, got shape {a.shape}")
    return a


def _time_and_signal(
    t: ArrayLike, e: ArrayLike, e_name: str = "e"
) -> tuple[FloatArray, FloatArray]:
    ta = _as_1d("t", t)
    ea = _as_1d(e_name, e)
    if ta.shape != ea.shape:
        raise ValueError(f"t and {e_name} must have the same length, got {ta.size} and {ea.size}")
    if ta.size == 0:
        raise ValueError("t must hold at least one sample")
    if ta.size > 1 and not np.all(np.diff(ta) > 0.0):
        raise ValueError("t must be strictly increasing")
    return ta, ea


def _trapezoid(t: FloatArray, f: FloatArray) -> float:
    if t.size < 2:
        return 0.0
    return float(np.sum(0.5 * (f[1:] + f[:-1]) * np.diff(t)))


def _round_sig(x: float | None, digits: int = SIGNIFICANT_DIGITS) -> float | None:
    """Round to ``digits`` significant digits as a plain float; None stays None.

    Non-finite values are returned unchanged (as plain floats); ``-0.0`` becomes ``0.0``.
    """
    if x is None:
        return None
    v = float(x)
    if not math.isfinite(v):
        return v
    return float(f"{v:.{digits}g}") + 0.0


def _wrap(angle_rad: FloatArray) -> FloatArray:
    """Wrap angles to (-pi, pi], the convention of the controllers' ``wrap_angle``."""
    w = np.asarray((angle_rad + math.pi) % (2.0 * math.pi) - math.pi, dtype=np.float64)
    return np.where(w == -math.pi, math.pi, w)


# ----------------------------------------------------------------------- array metrics


def itae(t: ArrayLike, e: ArrayLike) -> float:
    """Integral of time-weighted absolute error, :math:`\\int t |e(t)| dt`.

    Parameters
    ----------
    t : array_like, shape (n,)
        Sample times [s], strictly increasing (the absolute run time, normally from 0).
    e : array_like, shape (n,)
        Error samples, in any unit ``U``.

    Returns
    -------
    float
        Trapezoidal integral over the samples [U s]. 0.0 for a single sample.
    """
    ta, ea = _time_and_signal(t, e)
    return _trapezoid(ta, ta * np.abs(ea))


def iae(t: ArrayLike, e: ArrayLike) -> float:
    """Integral of absolute error, :math:`\\int |e(t)| dt`.

    Parameters
    ----------
    t : array_like, shape (n,)
        Sample times [s], strictly increasing.
    e : array_like, shape (n,)
        Error samples, in any unit ``U``.

    Returns
    -------
    float
        Trapezoidal integral over the samples [U s]. 0.0 for a single sample.
    """
    ta, ea = _time_and_signal(t, e)
    return _trapezoid(ta, np.abs(ea))


def max_abs(e: ArrayLike) -> float:
    """Largest absolute value of a signal.

    Parameters
    ----------
    e : array_like, shape (n,)
        Samples, in any unit ``U``; at least one.

    Returns
    -------
    float
        :math:`\\max_k |e_k|` [U]; NaN if any sample is NaN.
    """
    ea = _as_1d("e", e)
    if ea.size == 0:
        raise ValueError("e must hold at least one sample")
    return float(np.max(np.abs(ea)))


def settling_time(
    t: ArrayLike,
    e: ArrayLike,
    band: float,
    t0: float = 0.0,
    t1: float | None = None,
) -> float | None:
    """Settling time of an error signal into a band (python-control ``step_info`` style).

    The window is the samples with ``t0 <= t < t1`` (all samples from ``t0`` on if ``t1`` is
    None). The result is the last time in the window at which ``|e| > band``, measured from
    ``t0``. The crossing back into the band is interpolated linearly between the last
    outside sample and the next (inside) sample, so it is accurate for smooth signals.

    Parameters
    ----------
    t : array_like, shape (n,)
        Sample times [s], strictly increasing.
    e : array_like, shape (n,)
        Error samples, in any unit ``U``. NaN counts as outside the band.
    band : float
        Half-width of the band [U], >= 0.
    t0 : float, optional
        Start of the window [s] (e.g. the time of a reference step). Default 0.
    t1 : float or None, optional
        End of the window [s], exclusive (e.g. the time of the next step). Default: the end.

    Returns
    -------
    float or None
        Settling time [s] from ``t0``: 0.0 if |e| never leaves the band in the window,
        None if |e| is still outside the band at the last sample of the window.

    Raises
    ------
    ValueError
        If the band is negative or not finite, or the window holds no sample.
    """
    ta, ea = _time_and_signal(t, e)
    band_f = float(band)
    if not (math.isfinite(band_f) and band_f >= 0.0):
        raise ValueError(f"band must be finite and >= 0, got {band!r}")
    t0_f = float(t0)
    in_window = ta >= t0_f - _TIME_TOL * max(1.0, abs(t0_f))
    if t1 is not None:
        t1_f = float(t1)
        in_window &= ta < t1_f - _TIME_TOL * max(1.0, abs(t1_f))
    idx = np.flatnonzero(in_window)
    if idx.size == 0:
        raise ValueError(f"no sample in the window [{t0_f}, {t1}) s")
    tw = ta[idx]
    ew = ea[idx]
    outside = ~(np.abs(ew) <= band_f)  # NaN is outside
    if not outside.any():
        return 0.0
    k = int(np.flatnonzero(outside)[-1])
    if k == ew.size - 1:
        return None
    # Linear interpolation of the signed error towards the band edge it crosses.
    e_k, e_next = ew[k], ew[k + 1]
    edge = math.copysign(band_f, e_k)
    frac = 0.0 if not math.isfinite(e_k) else float((e_k - edge) / (e_k - e_next))
    frac = min(max(frac, 0.0), 1.0)
    t_cross = tw[k] + frac * (tw[k + 1] - tw[k])
    return max(float(t_cross - t0_f), 0.0)


def overshoot(t: ArrayLike, y: ArrayLike, y_final: float, y_initial: float) -> float | None:
    """Overshoot of a step response past its final value.

    Parameters
    ----------
    t : array_like, shape (n,)
        Sample times [s] (used only to check the shape of ``y``).
    y : array_like, shape (n,)
        Response samples, in any unit ``U``.
    y_final : float
        Final (target) value of the step [U].
    y_initial : float
        Initial value of the step [U].

    Returns
    -------
    float or None
        :math:`\\max(0, \\max_k (y_k - y_f)\\,\\mathrm{sign}(y_f - y_0))` [U], i.e. how far
        ``y`` goes past ``y_final`` in the direction of the step; None if
        ``y_final == y_initial`` (no step).
    """
    _, ya = _time_and_signal(t, y, "y")
    direction = float(np.sign(float(y_final) - float(y_initial)))
    if direction == 0.0:
        return None
    return max(0.0, float(np.max((ya - float(y_final)) * direction)))


# ---------------------------------------------------------------------- Dataset metrics


def _step_list(value: Any, name: str) -> list[float]:
    """Parse a JSON list attribute (or an already-decoded sequence) into floats."""
    if value is None:
        return []
    if isinstance(value, bytes):
        value = value.decode()
    if isinstance(value, str):
        value = json.loads(value) if value.strip() else []
    arr = np.atleast_1d(np.asarray(value, dtype=np.float64))
    if arr.ndim != 1:
        raise ValueError(f"attribute {name} must be a list of numbers, got {value!r}")
    return [float(v) for v in arr]


def _surge_settling(
    t: FloatArray, e_ms: FloatArray, times_s: Sequence[float], sizes_ms: Sequence[float]
) -> list[float | None]:
    out: list[float | None] = []
    for i, (t_i, size) in enumerate(zip(times_s, sizes_ms, strict=True)):
        t_next = times_s[i + 1] if i + 1 < len(times_s) else None
        if size == 0.0 or t_i >= t[-1]:
            out.append(None)
            continue
        try:
            out.append(settling_time(t, e_ms, SETTLING_FRACTION * abs(size), t0=t_i, t1=t_next))
        except ValueError:  # window holds no sample
            out.append(None)
    return out


def _rudder_rate(ds: Any, t: FloatArray, delta: FloatArray) -> FloatArray:
    """The rudder rate [rad/s]: the logged one, or backward differences of the position."""
    if "delta_rate" in ds:
        return np.asarray(ds["delta_rate"].values, dtype=np.float64)
    if delta.size < 2:
        return np.zeros(delta.size)
    return np.concatenate(([0.0], np.diff(delta) / np.diff(t)))


def _rudder_from_loop(attrs: dict, t: FloatArray) -> dict[str, float] | None:
    """The rudder metrics [deg, deg/s] from the loop's attributes, if the Dataset has them
    and still spans the interval they cover (a time slice of a run falls back to its
    samples)."""
    if not all(k in attrs for k in RUDDER_EFFORT_ATTRS) or "rudder_effort_interval_s" not in attrs:
        return None
    span = json.loads(str(attrs["rudder_effort_interval_s"]))
    if t.size == 0 or abs(float(t[0]) - span[0]) > 1e-9 or abs(float(t[-1]) - span[1]) > 1e-9:
        return None
    return _rudder_of_attrs(attrs)


def _rudder_of_attrs(attrs: dict) -> dict[str, float]:
    """The RunMetrics rudder fields [deg, deg/s] of the loop's run attributes."""
    a, r, tv, q = (float(attrs[k]) for k in RUDDER_EFFORT_ATTRS)
    return {"rudder_max_abs_deg": a / DEG, "rudder_max_rate_deg_s": r / DEG,
            "rudder_total_variation_deg": tv / DEG, "rudder_rms_rate_deg_s": q / DEG}


def total_variation(x: ArrayLike) -> float:
    """Total variation of a sampled signal, :math:`\\sum_k |x_{k+1} - x_k|`.

    Parameters
    ----------
    x : array_like, shape (n,)
        Samples, in any unit ``U``; at least one.

    Returns
    -------
    float
        The total variation [U] (0.0 for one sample). For a rudder angle it is the rudder
        effort: the total angle the actuator swept.

    >>> total_variation([0.0, 2.0, 1.0, 3.0])
    5.0
    """
    xa = _as_1d("x", x)
    if xa.size == 0:
        raise ValueError("x must hold at least one sample")
    return float(np.sum(np.abs(np.diff(xa))))


def rms(t: ArrayLike, x: ArrayLike) -> float:
    """Root mean square over time, :math:`\\sqrt{\\int x^2 dt / (t_{n-1} - t_0)}`.

    Parameters
    ----------
    t : array_like, shape (n,)
        Sample times [s], strictly increasing.
    x : array_like, shape (n,)
        Samples, in any unit ``U``.

    Returns
    -------
    float
        The RMS [U] (trapezoid); ``|x_0|`` for a single sample.

    >>> round(rms([0.0, 1.0, 2.0], [1.0, 1.0, 1.0]), 12)
    1.0
    """
    ta, xa = _time_and_signal(t, x, "x")
    if ta.size < 2:
        return abs(float(xa[0]))
    return math.sqrt(_trapezoid(ta, xa * xa) / float(ta[-1] - ta[0]))


CORE_VARIABLES = ("time", "psi", "psi_ref")
"""What :func:`metrics` needs at least; everything else is optional."""

_OPTIONAL: tuple[tuple[str, tuple[str, ...]], ...] = (
    ("surge", ("u", "u_ref")),
    ("rudder", ("delta",)),
    ("thrust", ("thrust",)),
)
"""Optional groups whose absence :func:`metrics` reports in one warning line. The funnel
``rho`` is not among them: only the prescribed-performance law has one, so its bound is
simply null for every other controller."""


def metrics(ds: Any) -> dict[str, Any]:
    """Per-run metrics of a simulation, as stored in ``metrics.json``.

    Parameters
    ----------
    ds : xarray.Dataset
        A run: any Dataset with the core variables ``time`` [s] (coordinate or variable),
        ``psi`` and ``psi_ref`` [rad]. Used when present: ``heading_error`` [rad] (else
        ``psi_ref - psi``, wrapped), ``surge_error`` [m/s] or ``u`` and ``u_ref`` [m/s],
        ``delta`` [rad], ``delta_rate`` [rad/s] (else differences of ``delta``), ``thrust``
        [N], ``rho`` [rad]; attributes ``scenario``, ``controller``, ``model``, ``dt_s``,
        ``duration_s``, ``heading_reference_kind``, ``heading_reference_size_rad``,
        ``surge_step_times_s`` and ``surge_step_sizes_ms`` (JSON lists).

    Returns
    -------
    dict
        ``{"scenario", "controller", "model", "dt_s", "duration_s", "heading", "surge",
        "rudder", "thrust", "prescribed_bound"}`` as in the architecture contract
        (:meth:`RunMetrics.to_dict`), plus the extension keys
        ``heading["final_abs_error_deg"]``, ``surge["settling_times_s"]`` (settling time of
        each surge step within its own interval) and the rudder effort
        ``rudder["total_variation_deg"]`` and ``rudder["rms_rate_deg_s"]``. Floats are plain
        Python floats rounded to six significant digits; what the Dataset does not allow
        is None, and one ``UserWarning`` line says what could not be computed and why.

    Raises
    ------
    uph.errors.ParameterError
        If a core variable is missing (one line naming it).

    Notes
    -----
    - Heading ITAE/IAE/max/final error in deg (ITAE in s·deg); settling into 2 % of
      ``heading_reference_size_rad`` from t = 0, only for kind "step" (None otherwise, as
      the contract says: a sine has no step);
      overshoot only for kind "step" with a non-zero size: of ``psi`` past the final
      ``psi_ref``, in deg, with the step taken from ``psi[0]`` (angles wrapped relative to
      the final reference).
    - Surge ITAE and max error in kn; settling of step i within ``[t_i, t_{i+1})`` into 2 % of
      ``|size_i|``; ``settling_time_s`` is the largest, None if any step is unsettled or
      there is no step.
    - Rudder: max |delta|, max rate, total variation and RMS rate. A Dataset of
      :func:`uph.simulate` carries them, taken by the loop at every integration step, in
      its attributes (:data:`uph.sim.simulate.RUDDER_EFFORT_ATTRS`), read from there
      while the Dataset spans the run: a sliding-mode law's rudder chatters at the tick rate, which
      the logged samples alias (docs/model.md Sec. 8). Otherwise (any other Dataset, or a
      time slice of a run) from the samples: the total variation of ``delta`` [deg] and the
      RMS of the rate over the run [deg/s].
    - ``max_abs_error_over_rho`` = max |heading_error| / rho (eq 20).
    """
    return _metrics(ds).to_dict()


def run_metrics(ds: Any) -> RunMetrics:
    """:func:`metrics` as a :class:`~uph.analysis.runmetrics.RunMetrics` value.

    Parameters
    ----------
    ds : xarray.Dataset
        As for :func:`metrics`.

    Returns
    -------
    RunMetrics
    """
    return _metrics(ds)


def _metrics(ds: Any) -> RunMetrics:
    from uph.errors import ParameterError

    names = set(getattr(ds, "variables", ())) | set(getattr(ds, "coords", ()))
    missing_core = [v for v in CORE_VARIABLES if v not in names]
    if missing_core:
        raise ParameterError(f"metrics: the Dataset lacks {', '.join(missing_core)} (needs "
                             f"{', '.join(CORE_VARIABLES)}; see uph.analysis.metrics)")
    lacking = [f"{what} ({', '.join(v for v in need if v not in names)})"
               for what, need in _OPTIONAL
               if not all(v in names for v in need)
               and not (what == "surge" and "surge_error" in names)]
    if lacking:
        import warnings

        warnings.warn("metrics: not computed, the Dataset lacks: " + "; ".join(lacking),
                      UserWarning, stacklevel=3)
    attrs = getattr(ds, "attrs", {}) or {}
    t = np.asarray(ds["time"].values, dtype=np.float64)
    psi = np.asarray(ds["psi"].values, dtype=np.float64)
    psi_ref = np.asarray(ds["psi_ref"].values, dtype=np.float64)
    if "heading_error" in names:
        e_psi_rad = np.asarray(ds["heading_error"].values, dtype=np.float64)
    else:
        e_psi_rad = _wrap(psi_ref - psi)

    # Heading
    e_psi_deg = e_psi_rad / DEG
    kind = str(attrs.get("heading_reference_kind", "none"))
    size_rad = float(attrs.get("heading_reference_size_rad", 0.0))
    heading_settling: float | None = None
    heading_overshoot: float | None = None
    if kind == "step" and size_rad != 0.0:  # the contract: null where there is no step
        heading_settling = settling_time(t, e_psi_rad, SETTLING_FRACTION * abs(size_rad), t0=0.0)
        rel = _wrap(psi - float(psi_ref[-1]))  # psi relative to the final reference
        os_rad = overshoot(t, rel, 0.0, float(rel[0]))
        heading_overshoot = None if os_rad is None else os_rad / DEG

    # Surge
    e_u_ms: FloatArray | None = None
    if "surge_error" in names:
        e_u_ms = np.asarray(ds["surge_error"].values, dtype=np.float64)
    elif "u" in names and "u_ref" in names:
        e_u_ms = np.asarray(ds["u_ref"].values - ds["u"].values, dtype=np.float64)
    surge: dict[str, Any] = {}
    if e_u_ms is not None:
        times_s = _step_list(attrs.get("surge_step_times_s"), "surge_step_times_s")
        sizes_ms = _step_list(attrs.get("surge_step_sizes_ms"), "surge_step_sizes_ms")
        if len(times_s) != len(sizes_ms):
            raise ValueError(
                f"surge_step_times_s has {len(times_s)} entries but surge_step_sizes_ms "
                f"has {len(sizes_ms)}"
            )
        per_step = _surge_settling(t, e_u_ms, times_s, sizes_ms)
        surge_settling: float | None = None
        if per_step and all(s is not None for s in per_step):
            surge_settling = max(s for s in per_step if s is not None)
        surge = {"surge_itae_kn_s": itae(t, e_u_ms / KNOT),
                 "surge_max_abs_error_kn": max_abs(e_u_ms / KNOT),
                 "surge_settling_time_s": surge_settling,
                 "surge_settling_times_s": tuple(per_step)}

    rudder: dict[str, Any] = {}
    if "delta" in names:
        looped = _rudder_from_loop(attrs, t)
        if looped is not None:
            rudder = looped
        else:
            delta = np.asarray(ds["delta"].values, dtype=np.float64)
            rate = _rudder_rate(ds, t, delta)
            rudder = {"rudder_max_abs_deg": max_abs(delta) / DEG,
                      "rudder_max_rate_deg_s": max_abs(rate) / DEG,
                      "rudder_total_variation_deg": total_variation(delta) / DEG,
                      "rudder_rms_rate_deg_s": rms(t, rate) / DEG}
    other: dict[str, Any] = {}
    if "thrust" in names:
        other["thrust_max_abs_n"] = max_abs(np.asarray(ds["thrust"].values, dtype=np.float64))
    if "rho" in names:
        rho = np.asarray(ds["rho"].values, dtype=np.float64)
        other["max_abs_error_over_rho"] = max_abs(e_psi_rad / rho)

    dt = float(attrs["dt_s"]) if "dt_s" in attrs else (
        float(np.median(np.diff(t))) if t.size > 1 else None)
    return RunMetrics(
        scenario=str(attrs.get("scenario", "")), controller=str(attrs.get("controller", "")),
        model=str(attrs.get("model", "")), dt_s=dt,
        duration_s=float(attrs["duration_s"]) if "duration_s" in attrs else float(t[-1]),
        heading_itae_deg_s=itae(t, e_psi_deg), heading_iae_deg_s=iae(t, e_psi_deg),
        heading_max_abs_error_deg=max_abs(e_psi_deg), heading_settling_time_s=heading_settling,
        heading_overshoot_deg=heading_overshoot,
        heading_final_abs_error_deg=abs(float(e_psi_deg[-1])),
        **surge, **rudder, **other,
    ).rounded(SIGNIFICANT_DIGITS)


def metrics_from_summary(summary: dict[str, Any]) -> dict[str, Any]:
    """The :func:`metrics` dictionary from in-loop accumulators (no trajectory kept).

    Parameters
    ----------
    summary : dict
        As returned by :func:`uph.sim.simulate_summary`.

    Returns
    -------
    dict
        The same keys as :func:`metrics`. The integrals use the rectangle rule at the
        integration step instead of the trapezoid at the log rate, so values agree to
        about 0.1 %; the heading overshoot is not accumulated (None). The rudder's
        metrics are the loop's, as :func:`metrics` reads them from a simulated Dataset.
    """
    attrs, acc = summary["attrs"], summary["acc"]
    heading_settling: float | None = None
    if str(attrs.get("heading_reference_kind", "none")) == "step":
        heading_settling = None if acc["heading_ended_out"] else max(acc["heading_last_out"], 0.0)
    per_step: list[float | None] = [
        None if ended else max(last, 0.0) for last, ended in summary["surge_steps"]
    ]
    surge_settling = (max(s for s in per_step if s is not None)
                      if per_step and all(s is not None for s in per_step) else None)
    return RunMetrics(
        scenario=str(attrs.get("scenario", "")), controller=str(attrs.get("controller", "")),
        model=str(attrs.get("model", "")), dt_s=float(attrs["dt_s"]),
        duration_s=float(attrs["duration_s"]),
        heading_itae_deg_s=acc["itae_heading"] / DEG, heading_iae_deg_s=acc["iae_heading"] / DEG,
        heading_max_abs_error_deg=acc["max_abs_heading"] / DEG,
        heading_settling_time_s=heading_settling,
        heading_final_abs_error_deg=acc["final_abs_heading"] / DEG,
        surge_itae_kn_s=acc["itae_surge"] / KNOT,
        surge_max_abs_error_kn=acc["max_abs_surge"] / KNOT,
        surge_settling_time_s=surge_settling, surge_settling_times_s=tuple(per_step),
        **_rudder_of_attrs(attrs),
        thrust_max_abs_n=acc["max_abs_thrust"], max_abs_error_over_rho=acc["max_abs_over_rho"],
    ).rounded(SIGNIFICANT_DIGITS).to_dict()
