"""Scenarios: references, disturbance switch and the paper's three runs."""

from uph.scenarios.references import ReferenceConstants, reference_at
from uph.scenarios.registry import PAPER_SCENARIOS, SCENARIOS, Scenario, get_scenario

__all__ = [
    "PAPER_SCENARIOS",
    "SCENARIOS",
    "ReferenceConstants",
    "Scenario",
    "get_scenario",
    "reference_at",
]
