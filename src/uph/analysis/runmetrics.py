"""The one metrics schema: every per-run metric with its group, key, unit and meaning.

:func:`uph.analysis.metrics` (from a logged Dataset), :func:`uph.analysis.metrics_from_summary`
(from the in-loop accumulators), ``uph reproduce``'s ``metrics.json``, ``uph compare`` and the
study table (``runs.parquet``) all read :data:`FIELDS`, so a metric is named in one place.

>>> m = RunMetrics(scenario="s", controller="c", model="paper", heading_itae_deg_s=1.5)
>>> m.to_dict()["heading"]["itae_deg_s"], m.to_dict()["rudder"]["max_abs_deg"]
(1.5, None)
>>> RunMetrics.from_dict(m.to_dict()) == m
True
>>> UNITS["heading_itae_deg_s"]
's·deg'
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field, fields, replace
from typing import Any

__all__ = ["FIELDS", "STUDY_COLUMNS", "UNITS", "MetricField", "RunMetrics"]


@dataclass(frozen=True)
class MetricField:
    """One metric of a run.

    Attributes
    ----------
    name : str
        Attribute of :class:`RunMetrics` (``heading_itae_deg_s``).
    group, key : str
        Where it sits in the ``metrics.json`` dictionary: ``d[group][key]``.
    unit : str
        Its unit (the paper's: deg, kn, s).
    doc : str
        One line: what it is.
    column : str or None
        Its column in the study table ``runs.parquet`` (None: not in the table, e.g. a
        metric the in-loop accumulators do not compute).
    """

    name: str
    group: str
    key: str
    unit: str
    doc: str
    column: str | None = None


def _f(group: str, key: str, unit: str, doc: str, column: str | None = None) -> MetricField:
    return MetricField(f"{group}_{key}" if group != "prescribed_bound" else key, group, key,
                       unit, doc, column)


FIELDS: tuple[MetricField, ...] = (
    _f("heading", "itae_deg_s", "s·deg", "integral of t |e_psi| dt",
       "heading_itae_deg_s"),
    _f("heading", "iae_deg_s", "s·deg", "integral of |e_psi| dt", "heading_iae_deg_s"),
    _f("heading", "max_abs_error_deg", "deg", "max |e_psi|", "heading_max_abs_error_deg"),
    _f("heading", "settling_time_s", "s",
       "last time |e_psi| leaves 2 % of the heading step (None: no step, or not settled)",
       "heading_settling_time_s"),
    _f("heading", "overshoot_deg", "deg", "psi past the final reference (None: no step)"),
    _f("heading", "final_abs_error_deg", "deg", "|e_psi| at the last sample"),
    _f("surge", "itae_kn_s", "s·kn", "integral of t |e_u| dt", "surge_itae_kn_s"),
    _f("surge", "max_abs_error_kn", "kn", "max |e_u|", "surge_max_abs_error_kn"),
    _f("surge", "settling_time_s", "s",
       "largest settling time of the surge steps into 2 % of each (None: one never settles)",
       "surge_settling_time_s"),
    _f("rudder", "max_abs_deg", "deg", "max |delta|", "rudder_max_abs_deg"),
    _f("rudder", "max_rate_deg_s", "deg/s", "max |d delta / dt|", "rudder_max_rate_deg_s"),
    _f("rudder", "total_variation_deg", "deg",
       "rudder effort: total variation, sum of |delta_k+1 - delta_k| over the integration "
       "steps"),
    _f("rudder", "rms_rate_deg_s", "deg/s",
       "rudder effort: RMS of d delta / dt over the run (at the integration step; trapezoid "
       "over the samples of a Dataset the simulator did not make)"),
    _f("thrust", "max_abs_n", "N", "max |thrust|", "thrust_max_abs_n"),
    _f("prescribed_bound", "max_abs_error_over_rho", "1",
       "max |e_psi| / rho of the prescribed funnel (eq 20)", "max_abs_error_over_rho"),
)
"""Every scalar metric, in the order of ``metrics.json``."""

UNITS: dict[str, str] = {f.name: f.unit for f in FIELDS}
"""Unit of each metric, by :class:`RunMetrics` attribute."""

STUDY_COLUMNS: tuple[str, ...] = tuple(f.column for f in FIELDS if f.column is not None)
"""The metric columns of the study table ``runs.parquet``, in order."""

_GROUPS: tuple[str, ...] = tuple(dict.fromkeys(f.group for f in FIELDS))


@dataclass(frozen=True)
class RunMetrics:
    """The metrics of one run (units in :data:`UNITS`; None where not computed).

    Build it with :func:`uph.analysis.metrics` or :func:`uph.analysis.metrics_from_summary`;
    :meth:`to_dict` gives the ``metrics.json`` shape, :meth:`row` the study table's row.
    """

    scenario: str = ""
    controller: str = ""
    model: str = ""
    dt_s: float | None = None
    duration_s: float | None = None
    heading_itae_deg_s: float | None = None
    heading_iae_deg_s: float | None = None
    heading_max_abs_error_deg: float | None = None
    heading_settling_time_s: float | None = None
    heading_overshoot_deg: float | None = None
    heading_final_abs_error_deg: float | None = None
    surge_itae_kn_s: float | None = None
    surge_max_abs_error_kn: float | None = None
    surge_settling_time_s: float | None = None
    surge_settling_times_s: tuple[float | None, ...] = field(default=())
    rudder_max_abs_deg: float | None = None
    rudder_max_rate_deg_s: float | None = None
    rudder_total_variation_deg: float | None = None
    rudder_rms_rate_deg_s: float | None = None
    thrust_max_abs_n: float | None = None
    max_abs_error_over_rho: float | None = None

    def to_dict(self) -> dict[str, Any]:
        """The nested ``metrics.json`` dictionary of the run.

        Returns
        -------
        dict
            ``{"scenario", "controller", "model", "dt_s", "duration_s", "heading", "surge",
            "rudder", "thrust", "prescribed_bound"}``; ``surge`` also holds
            ``settling_times_s`` (one per surge step).
        """
        out: dict[str, Any] = {"scenario": self.scenario, "controller": self.controller,
                               "model": self.model, "dt_s": self.dt_s,
                               "duration_s": self.duration_s}
        for g in _GROUPS:
            out[g] = {}
        for f in FIELDS:
            out[f.group][f.key] = getattr(self, f.name)
            if f.name == "surge_settling_time_s":
                out["surge"]["settling_times_s"] = list(self.surge_settling_times_s)
        return out

    @classmethod
    def from_dict(cls, d: dict[str, Any]) -> RunMetrics:
        """The inverse of :meth:`to_dict` (missing keys are None; extra keys ignored).

        Parameters
        ----------
        d : dict
            A run of ``metrics.json``.

        Returns
        -------
        RunMetrics
        """
        values: dict[str, Any] = {k: d.get(k) for k in ("dt_s", "duration_s")}
        values.update({k: str(d.get(k) or "") for k in ("scenario", "controller", "model")})
        for f in FIELDS:
            group = d.get(f.group)
            values[f.name] = group.get(f.key) if isinstance(group, dict) else None
        surge = d.get("surge")
        steps = surge.get("settling_times_s") if isinstance(surge, dict) else None
        values["surge_settling_times_s"] = tuple(steps or ())
        return cls(**values)

    def row(self) -> dict[str, float]:
        """The metric columns of the study table: :data:`STUDY_COLUMNS` -> float (NaN for None).

        Returns
        -------
        dict
        """
        return {f.column: math.nan if getattr(self, f.name) is None
                else float(getattr(self, f.name))
                for f in FIELDS if f.column is not None}

    def rounded(self, digits: int) -> RunMetrics:
        """The same metrics with every float rounded to ``digits`` significant digits.

        Parameters
        ----------
        digits : int
            Significant digits.

        Returns
        -------
        RunMetrics
        """
        def r(x: Any) -> Any:
            if x is None or isinstance(x, str):
                return x
            v = float(x)
            return v if not math.isfinite(v) else float(f"{v:.{digits}g}") + 0.0

        changes: dict[str, Any] = {f.name: r(getattr(self, f.name)) for f in fields(self)
                                   if f.name not in ("surge_settling_times_s",)}
        changes["surge_settling_times_s"] = tuple(r(x) for x in self.surge_settling_times_s)
        return replace(self, **changes)
