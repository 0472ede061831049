"""Analysis of simulated runs: performance metrics (one schema, :mod:`uph.analysis.runmetrics`)
and the paper-claim checks."""

from uph.analysis.claims import evaluate_claims
from uph.analysis.metrics import (
    iae,
    itae,
    max_abs,
    metrics,
    metrics_from_summary,
    overshoot,
    rms,
    run_metrics,
    settling_time,
    total_variation,
)
from uph.analysis.runmetrics import FIELDS, STUDY_COLUMNS, UNITS, MetricField, RunMetrics

__all__ = ["FIELDS", "STUDY_COLUMNS", "UNITS", "MetricField", "RunMetrics", "evaluate_claims",
           "iae", "itae", "max_abs", "metrics", "metrics_from_summary", "overshoot", "rms",
           "run_metrics", "settling_time", "total_variation"]
