"""Sliding-mode autopilots of the paper (Sec. 3), pure and simulator-independent."""

from uph.control.registry import (
    CONTROLLERS,
    PAPER_CONTROLLERS,
    Command,
    Controller,
    ControllerSpec,
    Measurement,
    Reference,
    controller_constants,
    get_spec,
    make,
)

__all__ = [
    "CONTROLLERS",
    "PAPER_CONTROLLERS",
    "Command",
    "Controller",
    "ControllerSpec",
    "Measurement",
    "Reference",
    "controller_constants",
    "get_spec",
    "make",
]
