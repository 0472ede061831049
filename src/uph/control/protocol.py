"""The controller protocol: what any controller, built-in or a user's, looks like to uph.

A controller is any object with

- ``initial_state()`` -> its starting state (any value; arrays are copied, never shared),
- ``step(state, measurement, reference) -> (command, new_state, diagnostics)`` where
  ``measurement`` is a :class:`Measurement`, ``reference`` a :class:`Reference`, ``command``
  a :class:`Command` or a ``(thrust, rudder)`` pair [N, rad], ``diagnostics`` a dict of floats
  (may be empty); ``state`` must not be modified in place,
- optionally ``rate_hz`` (its tick rate; default ``controller.rate_hz`` of the parameter set).

The simulator runs such an object from Python between compiled stretches of plant
integration. A controller whose step is a numba-compiled function over arrays runs inside the
compiled loop instead: build it as a :class:`CompiledController` (the baselines in
:mod:`uph.control.baselines` are built exactly this way, through this public class). Its
kernel has the signature :data:`KERNEL_SIGNATURE`::

    kernel(constants, state, meas, ref, cmd, new_state, diag) -> None

with float64 1-D contiguous arrays: ``constants`` (any length, the controller's gains and
model), ``state`` (read only) and ``new_state`` (written), ``meas`` (:data:`N_MEAS`: t, eta[6],
nu[6], delta), ``ref`` (:data:`N_REF`: u_d, u_d', psi_d, psi_d', psi_d'', psi_d'''), ``cmd``
(:data:`N_CMD`: thrust [N], rudder command [rad]) and ``diag`` (one slot per diagnostic name).

Every command a controller returns is limited to the actuator's range before it reaches the
boat (:func:`limit_command`).
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass, field
from typing import Any, Protocol, runtime_checkable

import numpy as np

from uph.errors import ParameterError

N_MEAS = 14
"""Measurement array: t [s], eta (6) [m, rad], nu (6) [m/s, rad/s], delta [rad]."""
N_REF = 6
"""Reference array: u_d [m/s], u_d' [m/s^2], psi_d [rad], psi_d' [rad/s], psi_d'', psi_d'''."""
N_CMD = 2
"""Command array: thrust [N], rudder-angle command [rad]."""


def _finite(name: str, value: Any) -> float:
    try:
        x = float(value)
    except (TypeError, ValueError):
        raise ParameterError(f"{name} = {value!r}: expected a finite number") from None
    if not math.isfinite(x):
        raise ParameterError(f"{name} = {x!r}: expected a finite number")
    return x


def _vector(name: str, value: Any, n: int) -> np.ndarray:
    try:
        a = np.array(value, dtype=float).reshape(-1)
    except (TypeError, ValueError):
        raise ParameterError(f"{name}: expected {n} finite numbers, got {value!r}") from None
    if a.shape != (n,):
        raise ParameterError(f"{name}: expected {n} values, got {a.size}")
    if not np.all(np.isfinite(a)):
        raise ParameterError(f"{name}: expected {n} finite numbers, got {a.tolist()}")
    a.setflags(write=False)
    return a


@dataclass(frozen=True)
class Measurement:
    """What the boat's sensors report at time t (SI).

    Parameters
    ----------
    t : float
        Time [s].
    eta : array_like, shape (6,)
        Position and Euler angles x, y, z [m], phi, theta, psi [rad].
    nu : array_like, shape (6,)
        Body velocities u, v, w [m/s], p, q, r [rad/s].
    delta : float
        Rudder angle [rad].

    Examples
    --------
    >>> Measurement(t=0.0, eta=[0] * 6, nu=[7.7, 0, 0, 0, 0, 0], delta=0.0).to_array().shape
    (14,)
    """

    t: float
    eta: np.ndarray
    nu: np.ndarray
    delta: float

    def __post_init__(self) -> None:
        object.__setattr__(self, "t", _finite("Measurement.t", self.t))
        object.__setattr__(self, "eta", _vector("Measurement.eta", self.eta, 6))
        object.__setattr__(self, "nu", _vector("Measurement.nu", self.nu, 6))
        object.__setattr__(self, "delta", _finite("Measurement.delta", self.delta))

    def to_array(self) -> np.ndarray:
        """The (N_MEAS,) array a compiled kernel reads."""
        return np.concatenate(([self.t], self.eta, self.nu, [self.delta]))

    @classmethod
    def from_array(cls, a: np.ndarray) -> Measurement:
        """Inverse of :meth:`to_array`.

        Parameters
        ----------
        a : array_like, shape (N_MEAS,)
        """
        a = np.asarray(a, dtype=float)
        return cls(t=float(a[0]), eta=a[1:7].copy(), nu=a[7:13].copy(), delta=float(a[13]))


@dataclass(frozen=True)
class Reference:
    """Commanded surge speed and heading, with the derivatives the laws use (SI).

    Parameters
    ----------
    u_d : float
        Surge speed [m/s].
    psi_d : float
        Heading [rad].
    u_d_dot : float
        Its derivative [m/s^2].
    psi_d_dot, psi_d_ddot, psi_d_dddot : float
        Heading derivatives [rad/s, rad/s^2, rad/s^3].
    """

    u_d: float
    psi_d: float
    u_d_dot: float = 0.0
    psi_d_dot: float = 0.0
    psi_d_ddot: float = 0.0
    psi_d_dddot: float = 0.0

    def __post_init__(self) -> None:
        for name in ("u_d", "psi_d", "u_d_dot", "psi_d_dot", "psi_d_ddot", "psi_d_dddot"):
            object.__setattr__(self, name, _finite(f"Reference.{name}", getattr(self, name)))

    def to_array(self) -> np.ndarray:
        """The (N_REF,) array a compiled kernel reads."""
        return np.array([self.u_d, self.u_d_dot, self.psi_d, self.psi_d_dot, self.psi_d_ddot,
                         self.psi_d_dddot])

    @classmethod
    def from_array(cls, a: np.ndarray) -> Reference:
        """Inverse of :meth:`to_array`.

        Parameters
        ----------
        a : array_like, shape (N_REF,)
        """
        a = np.asarray(a, dtype=float)
        return cls(u_d=float(a[0]), u_d_dot=float(a[1]), psi_d=float(a[2]),
                   psi_d_dot=float(a[3]), psi_d_ddot=float(a[4]), psi_d_dddot=float(a[5]))


@dataclass(frozen=True)
class Command:
    """Thrust [N] and rudder-angle command [rad]."""

    thrust: float
    rudder: float


@dataclass(frozen=True)
class ActuatorLimits:
    """The actuator range every command is limited to (SI).

    Parameters
    ----------
    thrust_min, thrust_max : float
        Propeller thrust range [N].
    delta_max : float
        Rudder-angle limit [rad] (the command is limited to +-delta_max).
    """

    thrust_min: float
    thrust_max: float
    delta_max: float

    @classmethod
    def of(cls, p: Any) -> ActuatorLimits:
        """The limits of a parameter set.

        Parameters
        ----------
        p : uph.params.Params
        """
        return cls(p.thrust.min, p.thrust.max, p.rudder.delta_max)


def limit_command(command: Command, limits: ActuatorLimits) -> Command:
    """``command`` with thrust and rudder limited to the actuator's range.

    Parameters
    ----------
    command : Command
    limits : ActuatorLimits

    Examples
    --------
    >>> limit_command(Command(2330.0, 1.0), ActuatorLimits(0.0, 1500.0, 0.5236))
    Command(thrust=1500.0, rudder=0.5236)
    """
    return Command(min(max(command.thrust, limits.thrust_min), limits.thrust_max),
                   min(max(command.rudder, -limits.delta_max), limits.delta_max))


def as_command(value: Any) -> Command:
    """A :class:`Command` from what a controller returned (a Command or a (thrust, rudder) pair).

    Parameters
    ----------
    value : Command or sequence of two numbers

    Raises
    ------
    ParameterError
        Anything else, or non-finite values.
    """
    if isinstance(value, Command):
        thrust, rudder = value.thrust, value.rudder
    else:
        try:
            thrust, rudder = value
        except (TypeError, ValueError):
            raise ParameterError(f"command {value!r}: expected uph.control.Command(thrust, "
                                 "rudder) or a (thrust, rudder) pair") from None
    return Command(_finite("command.thrust", thrust), _finite("command.rudder", rudder))


@runtime_checkable
class ControllerProtocol(Protocol):
    """The shape of every controller (see the module docstring)."""

    def initial_state(self) -> Any:
        """The controller's starting state."""

    def step(self, state: Any, measurement: Measurement, reference: Reference
             ) -> tuple[Any, Any, dict[str, float]]:
        """One tick: (command, new state, diagnostics).

        Parameters
        ----------
        state : any
            The state returned by ``initial_state()`` or the previous tick (not modified).
        measurement : Measurement
            What the sensors report at t.
        reference : Reference
            The reference and its derivatives at t.
        """


def _kernel_signature() -> Any:
    from numba import types

    arr = types.float64[::1]
    return types.void(arr, arr, arr, arr, arr, arr, arr)


KERNEL_SIGNATURE = _kernel_signature()
"""numba signature of a compiled controller's kernel:
``void(constants, state, meas, ref, cmd, new_state, diag)``, all ``float64[::1]``."""


@dataclass(frozen=True, eq=False)
class CompiledController:
    """A controller whose step is a numba-compiled kernel over arrays.

    The simulator runs the kernel inside its compiled loop (no Python per tick); :meth:`step`
    runs the same kernel from Python (on a boat, in :func:`check_controller`, in tests).

    Parameters
    ----------
    id : str
        Name used in results.
    kernel : numba dispatcher (``@numba.njit`` or ``@uph.jit.kernel``)
        ``kernel(constants, state, meas, ref, cmd, new_state, diag)``, see the module
        docstring; defined at module level so numba can cache it.
    constants : array_like
        1-D float array handed to every call (gains, the nominal model).
    initial : array_like
        1-D float array, the starting state (its length is the state size).
    diag_names : tuple of str
        Names of the diagnostic slots the kernel writes.
    rate_hz : float, optional
        Tick rate [Hz]; the parameter set's ``controller.rate_hz`` if None.

    Examples
    --------
    >>> import numba
    >>> from uph.control.protocol import CompiledController, Measurement, Reference
    >>> @numba.njit
    ... def hold(c, s, m, r, cmd, ns, d):
    ...     cmd[0] = c[0]
    ...     cmd[1] = 0.0
    >>> ctrl = CompiledController("hold", hold, [200.0], [], ())
    >>> cmd, _, _ = ctrl.step(ctrl.initial_state(), Measurement(0.0, [0] * 6, [0] * 6, 0.0),
    ...                       Reference(u_d=7.7, psi_d=0.0))
    >>> cmd.thrust
    200.0
    """

    id: str
    kernel: Any
    constants: np.ndarray = field(repr=False)
    initial: np.ndarray = field(repr=False)
    diag_names: tuple[str, ...] = ()
    rate_hz: float | None = None

    def __post_init__(self) -> None:
        for name in ("constants", "initial"):
            a = np.ascontiguousarray(getattr(self, name), dtype=float).reshape(-1)
            a.setflags(write=False)
            object.__setattr__(self, name, a)
        object.__setattr__(self, "diag_names", tuple(str(n) for n in self.diag_names))
        if not callable(self.kernel):
            raise ParameterError(f"CompiledController '{self.id}': kernel is not callable")

    @property
    def state_size(self) -> int:
        """Length of the state array."""
        return int(self.initial.shape[0])

    def initial_state(self) -> np.ndarray:
        """A fresh copy of the starting state."""
        return self.initial.copy()

    def step(self, state: np.ndarray, measurement: Measurement | np.ndarray,
             reference: Reference | np.ndarray
             ) -> tuple[Command, np.ndarray, dict[str, float]]:
        """One tick from Python: (command, new state, diagnostics by name); ``state`` unchanged.

        Parameters
        ----------
        state : ndarray
        measurement : Measurement or ndarray (N_MEAS,)
        reference : Reference or ndarray (N_REF,)
        """
        meas = measurement.to_array() if isinstance(measurement, Measurement) else measurement
        ref = reference.to_array() if isinstance(reference, Reference) else reference
        cmd = np.zeros(N_CMD)
        new_state = np.zeros(self.state_size)
        diag = np.zeros(len(self.diag_names))
        self.kernel(self.constants, np.array(state, dtype=float), np.asarray(meas, float),
                    np.asarray(ref, float), cmd, new_state, diag)
        return (Command(float(cmd[0]), float(cmd[1])), new_state,
                dict(zip(self.diag_names, map(float, diag), strict=True)))

    def compiled_kernel(self) -> Any:
        """The kernel as a first-class numba function of :data:`KERNEL_SIGNATURE`.

        A ``numba.cfunc`` built once per process (cached on disk like every kernel), so the
        simulator's compiled loop, typed on the signature and not on the function, is
        compiled once for every controller. Under ``NUMBA_DISABLE_JIT=1`` the Python function.
        """
        cached = self.__dict__.get("_cfunc")
        if cached is None:
            cached = compile_kernel(self.kernel)
            object.__setattr__(self, "_cfunc", cached)
        return cached


_CFUNCS: dict[Any, Any] = {}


def compile_kernel(kernel: Any) -> Any:
    """A ``numba.cfunc`` of :data:`KERNEL_SIGNATURE` for ``kernel`` (one per function).

    Parameters
    ----------
    kernel : callable
        A numba dispatcher or a plain Python function of the kernel signature.
    """
    from numba import cfunc
    from numba.core import config

    py_func = getattr(kernel, "py_func", kernel)
    if config.DISABLE_JIT:  # type: ignore[attr-defined]
        return py_func
    if py_func not in _CFUNCS:
        try:
            _CFUNCS[py_func] = cfunc(KERNEL_SIGNATURE, cache=True,
                                     error_model="numpy")(py_func)
        except Exception as exc:  # numba's typing errors are many lines
            first = str(exc).strip().splitlines()[0] if str(exc).strip() else type(exc).__name__
            raise ParameterError(f"controller kernel {getattr(py_func, '__qualname__', py_func)}"
                                 f": does not compile with the kernel signature ({first})"
                                 ) from None
    return _CFUNCS[py_func]


def is_controller(obj: Any) -> bool:
    """Whether ``obj`` has the protocol's methods (``initial_state`` and ``step``).

    Parameters
    ----------
    obj : object
    """
    return callable(getattr(obj, "initial_state", None)) and callable(getattr(obj, "step", None))


def diag_names_of(obj: Any) -> Sequence[str]:
    """The diagnostic names a controller declares (``diag_names``), or ().

    Parameters
    ----------
    obj : object
    """
    return tuple(getattr(obj, "diag_names", ()) or ())
