"""Exceptions raised by uph."""

from __future__ import annotations

from collections.abc import Iterable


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


class ControllerError(UphError, RuntimeError):
    """A controller raised, or returned something unusable, during a run.

    Attributes
    ----------
    time : float
        Simulated time [s] of the tick at which it happened.
    """

    def __init__(self, message: str, time: float = float("nan")):
        super().__init__(message)
        self.time = time


def did_you_mean(name: str, choices: Iterable[object]) -> str:
    """`` (did you mean 'x'?)`` for the closest of ``choices`` to ``name``, or ``""``.

    Parameters
    ----------
    name : str
        What was given.
    choices : iterable of str
        What is allowed.

    Examples
    --------
    >>> did_you_mean("ptsmc-2n", ["tsmc-2nd", "ptsmc-2nd"])
    " (did you mean 'ptsmc-2nd'?)"
    """
    import difflib

    close = difflib.get_close_matches(str(name), [str(c) for c in choices], n=1, cutoff=0.6)
    return f" (did you mean '{close[0]}'?)" if close else ""
