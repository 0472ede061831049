"""Analysis of simulated runs: performance metrics and the paper-claim checks."""

from uph.analysis.claims import evaluate_claims
from uph.analysis.metrics import (
    iae,
    itae,
    max_abs,
    metrics,
    metrics_from_summary,
    overshoot,
    settling_time,
)

__all__ = ["evaluate_claims", "iae", "itae", "max_abs", "metrics", "metrics_from_summary",
           "overshoot", "settling_time"]
