"""Controllers: the paper's sliding-mode autopilots (Sec. 3), the controller protocol every
controller follows (built-in or a user's), and the registry of controller ids."""

from uph.control.check import check_controller
from uph.control.protocol import (
    KERNEL_SIGNATURE,
    ActuatorLimits,
    Command,
    CompiledController,
    ControllerProtocol,
    Measurement,
    Reference,
    limit_command,
)
from uph.control.registry import (
    BUILTIN_SPECS,
    CONTROLLERS,
    PAPER_CONTROLLERS,
    Controller,
    ControllerEntry,
    ControllerSpec,
    build,
    controller_constants,
    get_entry,
    get_spec,
    make,
    register,
)

__all__ = [
    "BUILTIN_SPECS",
    "CONTROLLERS",
    "KERNEL_SIGNATURE",
    "PAPER_CONTROLLERS",
    "ActuatorLimits",
    "Command",
    "CompiledController",
    "Controller",
    "ControllerEntry",
    "ControllerProtocol",
    "ControllerSpec",
    "Measurement",
    "Reference",
    "build",
    "check_controller",
    "controller_constants",
    "get_entry",
    "get_spec",
    "limit_command",
    "make",
    "register",
]

from uph.control import baselines  # noqa: E402,F401  (registers the baseline ids; imported last)
