"""Exceptions raised by uph."""

from __future__ import annotations


class UphError(Exception):
    """Base class of every error uph raises on purpose."""


class ParameterError(UphError, ValueError):
    """A parameter, option or input file is invalid.

    The message is one line naming the field, the value and what is allowed.
    """


class SimulationDiverged(UphError, RuntimeError):
    """The integrated state became non-finite or left its physical envelope.

    Attributes
    ----------
    time : float
        Simulated time [s] at which divergence was detected.
    state : dict
        The offending state, by name, in SI units.
    """

    def __init__(self, message: str, time: float = float("nan"), state: dict | None = None):
        super().__init__(message)
        self.time = time
        self.state = dict(state or {})
