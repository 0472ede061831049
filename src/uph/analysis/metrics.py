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

from uph.units import DEG, KNOT

__all__ = ["iae", "itae", "max_abs", "metrics", "metrics_from_summary", "overshoot",
           "settling_time"]

ArrayLike = npt.ArrayLike
FloatArray = npt.NDArray[np.float64]

SIGNIFICANT_DIGITS = 6
"""Significant digits every float of :func:`metrics` is rounded to."""

SETTLING_FRACTION = 0.02
"""Half-width of the settling band as a fraction of the step size (2 %)."""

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


def _rudder_rate_max(ds: Any, t: FloatArray, delta: FloatArray) -> float:
    if "delta_rate" in ds:
        return max_abs(np.asarray(ds["delta_rate"].values, dtype=np.float64))
    # Datasets written without the actual rate: backward differences of the position.
    if delta.size < 2:
        return 0.0
    return max_abs(np.diff(delta) / np.diff(t))


def metrics(ds: Any) -> dict[str, Any]:
    """Per-run metrics of a simulation, as stored in ``metrics.json``.

    Parameters
    ----------
    ds : xarray.Dataset
        A run from the simulator: coordinate ``time`` [s]; variables ``heading_error``,
        ``psi``, ``psi_ref`` [rad], ``surge_error`` [m/s] (or ``u`` and ``u_ref``),
        ``delta`` [rad], ``delta_rate`` [rad/s] (optional), ``thrust`` [N], ``rho`` [rad];
        attributes ``scenario``, ``controller``, ``model``, ``dt_s``, ``duration_s``,
        ``heading_reference_kind``, ``heading_reference_size_rad``,
        ``surge_step_times_s`` and ``surge_step_sizes_ms`` (JSON lists).

    Returns
    -------
    dict
        ``{"scenario", "controller", "model", "dt_s", "duration_s", "heading", "surge",
        "rudder", "thrust", "prescribed_bound"}`` as in the architecture contract, plus the
        extension keys ``heading["final_abs_error_deg"]`` and ``surge["settling_times_s"]``
        (settling time of each surge step within its own interval). Floats are plain Python
        floats rounded to six significant digits; missing quantities are None.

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
    - ``max_abs_error_over_rho`` = max |heading_error| / rho (eq 20).
    """
    attrs = ds.attrs
    t = np.asarray(ds["time"].values, dtype=np.float64)
    e_psi_rad = np.asarray(ds["heading_error"].values, dtype=np.float64)
    if "surge_error" in ds:
        e_u_ms = np.asarray(ds["surge_error"].values, dtype=np.float64)
    else:
        e_u_ms = np.asarray(ds["u_ref"].values - ds["u"].values, dtype=np.float64)
    delta = np.asarray(ds["delta"].values, dtype=np.float64)
    rho = (np.asarray(ds["rho"].values, dtype=np.float64) if "rho" in ds
           else np.full_like(t, np.inf))  # no funnel: 0, as the in-loop accumulator

    # Heading
    e_psi_deg = e_psi_rad / DEG
    kind = str(attrs.get("heading_reference_kind", "none"))
    size_rad = float(attrs.get("heading_reference_size_rad", 0.0))
    heading_settling: float | None = None
    if kind == "step" and size_rad != 0.0:  # the contract: null where there is no step
        heading_settling = settling_time(t, e_psi_rad, SETTLING_FRACTION * abs(size_rad), t0=0.0)
    heading_overshoot: float | None = None
    if kind == "step" and size_rad != 0.0:
        psi = np.asarray(ds["psi"].values, dtype=np.float64)
        psi_final = float(ds["psi_ref"].values[-1])
        rel = _wrap(psi - psi_final)  # psi relative to the final reference
        os_rad = overshoot(t, rel, 0.0, float(rel[0]))
        heading_overshoot = None if os_rad is None else os_rad / DEG

    # Surge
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

    r = _round_sig
    return {
        "scenario": str(attrs.get("scenario", "")),
        "controller": str(attrs.get("controller", "")),
        "model": str(attrs.get("model", "")),
        "dt_s": r(float(attrs["dt_s"])) if "dt_s" in attrs else r(float(np.median(np.diff(t)))),
        "duration_s": r(float(attrs["duration_s"])) if "duration_s" in attrs else r(float(t[-1])),
        "heading": {
            "itae_deg_s": r(itae(t, e_psi_deg)),
            "iae_deg_s": r(iae(t, e_psi_deg)),
            "max_abs_error_deg": r(max_abs(e_psi_deg)),
            "settling_time_s": r(heading_settling),
            "overshoot_deg": r(heading_overshoot),
            "final_abs_error_deg": r(abs(float(e_psi_deg[-1]))),
        },
        "surge": {
            "itae_kn_s": r(itae(t, e_u_ms / KNOT)),
            "max_abs_error_kn": r(max_abs(e_u_ms / KNOT)),
            "settling_time_s": r(surge_settling),
            "settling_times_s": [r(s) for s in per_step],
        },
        "rudder": {
            "max_abs_deg": r(max_abs(delta) / DEG),
            "max_rate_deg_s": r(_rudder_rate_max(ds, t, delta) / DEG),
        },
        "thrust": {"max_abs_n": r(max_abs(np.asarray(ds["thrust"].values, dtype=np.float64)))},
        "prescribed_bound": {"max_abs_error_over_rho": r(max_abs(e_psi_rad / rho))},
    }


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
        about 0.1 %; the heading overshoot is not accumulated (None).
    """
    attrs, acc = summary["attrs"], summary["acc"]
    r = _round_sig
    heading_settling: float | None = None
    if str(attrs.get("heading_reference_kind", "none")) == "step":
        heading_settling = None if acc["heading_ended_out"] else max(acc["heading_last_out"], 0.0)
    per_step: list[float | None] = [
        None if ended else max(last, 0.0) for last, ended in summary["surge_steps"]
    ]
    surge_settling = (max(s for s in per_step if s is not None)
                      if per_step and all(s is not None for s in per_step) else None)
    return {
        "scenario": str(attrs.get("scenario", "")),
        "controller": str(attrs.get("controller", "")),
        "model": str(attrs.get("model", "")),
        "dt_s": r(float(attrs["dt_s"])),
        "duration_s": r(float(attrs["duration_s"])),
        "heading": {
            "itae_deg_s": r(acc["itae_heading"] / DEG),
            "iae_deg_s": r(acc["iae_heading"] / DEG),
            "max_abs_error_deg": r(acc["max_abs_heading"] / DEG),
            "settling_time_s": r(heading_settling),
            "overshoot_deg": None,
            "final_abs_error_deg": r(acc["final_abs_heading"] / DEG),
        },
        "surge": {
            "itae_kn_s": r(acc["itae_surge"] / KNOT),
            "max_abs_error_kn": r(acc["max_abs_surge"] / KNOT),
            "settling_time_s": r(surge_settling),
            "settling_times_s": [r(s) for s in per_step],
        },
        "rudder": {
            "max_abs_deg": r(acc["max_abs_delta"] / DEG),
            "max_rate_deg_s": r(acc["max_abs_delta_rate"] / DEG),
        },
        "thrust": {"max_abs_n": r(acc["max_abs_thrust"])},
        "prescribed_bound": {"max_abs_error_over_rho": r(acc["max_abs_over_rho"])},
    }
