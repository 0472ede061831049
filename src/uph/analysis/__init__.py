"""Analysis of simulated runs: performance metrics (and, later, paper-claim checks)."""

from uph.analysis.metrics import iae, itae, max_abs, metrics, overshoot, settling_time

__all__ = ["iae", "itae", "max_abs", "metrics", "overshoot", "settling_time"]
