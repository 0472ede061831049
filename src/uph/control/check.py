"""Check a controller object against the protocol before a long run (like Gymnasium's
``check_env``): a few ticks on a plausible boat state, one clear message per problem."""

from __future__ import annotations

import copy
import math
from typing import Any

import numpy as np

from uph.control.protocol import (
    Command,
    CompiledController,
    Measurement,
    Reference,
    compile_kernel,
)
from uph.control.registry import build
from uph.errors import ParameterError
from uph.params.sets import Params

CHECK_TICKS = 5
"""Ticks :func:`check_controller` runs."""


def _same(a: Any, b: Any) -> bool:
    """Whether two controller values (states, commands, diagnostics) are equal."""
    if isinstance(a, np.ndarray) or isinstance(b, np.ndarray):
        try:
            x, y = np.asarray(a), np.asarray(b)
            return x.shape == y.shape and bool(np.array_equal(x, y, equal_nan=x.dtype.kind == "f"
                                                              and y.dtype.kind == "f"))
        except (TypeError, ValueError):
            return False
    if isinstance(a, dict) and isinstance(b, dict):
        return a.keys() == b.keys() and all(_same(a[k], b[k]) for k in a)
    if isinstance(a, (list, tuple)) and isinstance(b, (list, tuple)):
        return len(a) == len(b) and all(_same(x, y) for x, y in zip(a, b, strict=True))
    if isinstance(a, float) and isinstance(b, float) and math.isnan(a) and math.isnan(b):
        return True
    try:
        return bool(a == b)
    except Exception:  # noqa: BLE001 - an object without a usable ==
        return a is b


def _short(value: Any) -> str:
    text = repr(value)
    return text if len(text) <= 60 else text[:57] + "..."


def _command(value: Any) -> tuple[float, float] | str:
    """(thrust, rudder) of a returned command, or the problem with it."""
    if isinstance(value, Command):
        pair: Any = (value.thrust, value.rudder)
    else:
        pair = value
    try:
        thrust, rudder = pair
        thrust, rudder = float(thrust), float(rudder)
    except (TypeError, ValueError):
        return (f"command {_short(value)} is not a uph.control.Command(thrust, rudder) or a "
                "(thrust, rudder) pair of numbers")
    if not (math.isfinite(thrust) and math.isfinite(rudder)):
        return f"command ({thrust!r}, {rudder!r}) is not finite"
    return thrust, rudder


def _diagnostics(value: Any) -> str | None:
    if not isinstance(value, dict):
        return f"diagnostics {_short(value)} are not a dict of floats (may be empty)"
    for k, v in value.items():
        if not isinstance(k, str):
            return f"diagnostics key {k!r} is not a string"
        try:
            float(v)
        except (TypeError, ValueError):
            return f"diagnostics['{k}'] = {_short(v)} is not a float"
    return None


def _ticks(p: Params, rate_hz: float) -> list[tuple[Measurement, Reference]]:
    """A heading step of 0.5 rad at cruise speed, as the first ticks of a run see it."""
    u = 7.7
    out = []
    for i in range(CHECK_TICKS):
        t = i / rate_hz
        eta = [u * t, 0.0, 0.0, 0.0, 0.0, 0.01 * i]
        nu = [u, 0.0, 0.0, 0.0, 0.0, 0.01]
        out.append((Measurement(t=t, eta=np.array(eta), nu=np.array(nu), delta=0.0),
                    Reference(u_d=u, psi_d=0.5)))
    return out


def check_controller(obj: Any, p: Params, *, raise_error: bool = True) -> list[str]:
    """Run a controller for a few ticks and report what is wrong with it.

    Checks: ``initial_state`` and ``step`` exist and run; ``rate_hz`` (if given) is a
    positive number; ``step`` returns ``(command, new_state, diagnostics)``; the command is
    a :class:`uph.control.Command` or a ``(thrust, rudder)`` pair of finite numbers; the
    diagnostics are a dict of floats with the same keys every tick; ``step`` does not
    modify the state it is given; the same state, measurement and reference give the same
    result; a :class:`uph.control.CompiledController`'s kernel compiles.

    Parameters
    ----------
    obj : object, str or callable
        A controller object, or anything :func:`uph.control.build` accepts (an id,
        ``"package.module:attr"``, a factory).
    p : Params
        The nominal parameter set (a factory is built from it; ``rate_hz`` defaults to
        ``p.controller.rate_hz``).
    raise_error : bool
        Raise a ParameterError naming every problem (default); else return them.

    Returns
    -------
    list of str
        One message per problem (empty: the controller follows the protocol).

    Raises
    ------
    ParameterError
        With ``raise_error``, when there is a problem: one line, the problems separated by
        ``"; "``. Also when ``obj`` cannot be built at all.

    Examples
    --------
    >>> import uph
    >>> from uph.control import check_controller, make
    >>> p = uph.params.load("paper")
    >>> check_controller(make("ptsmc-2nd", p), p)
    []
    """
    label = obj if isinstance(obj, str) else getattr(obj, "id", None) or type(obj).__name__
    ctrl = build(obj, p)
    problems: list[str] = []
    rate = getattr(ctrl, "rate_hz", None)
    if rate is not None:
        try:
            ok = math.isfinite(float(rate)) and float(rate) > 0.0
        except (TypeError, ValueError):
            ok = False
        if not ok:
            problems.append(f"rate_hz = {_short(rate)} is not a positive number of Hz")
            rate = None
    rate_hz = float(rate) if rate is not None else p.controller.rate_hz
    if isinstance(ctrl, CompiledController):
        try:
            compile_kernel(ctrl.kernel)
        except ParameterError as exc:
            problems.append(str(exc))
    try:
        state = ctrl.initial_state()
    except Exception as exc:  # noqa: BLE001 - user code
        problems.append(f"initial_state() raised {type(exc).__name__}: {exc}")
        return _report(label, problems, raise_error)
    keys: tuple[str, ...] | None = None
    for i, (m, r) in enumerate(_ticks(p, rate_hz)):
        before = copy.deepcopy(state)
        try:
            out = ctrl.step(state, m, r)
        except Exception as exc:  # noqa: BLE001 - user code
            problems.append(f"step raised {type(exc).__name__}: {exc} (tick {i}, "
                            f"t = {m.t:g} s)")
            break
        if not isinstance(out, (tuple, list)) or len(out) != 3:
            problems.append(f"step returned {_short(out)}: expected (command, new_state, "
                            "diagnostics)")
            break
        command, new_state, diag = out
        cmd = _command(command)
        if isinstance(cmd, str):
            problems.append(cmd)
        d_problem = _diagnostics(diag)
        if d_problem is not None:
            problems.append(d_problem)
        elif keys is None:
            keys = tuple(diag)
        elif tuple(diag) != keys:
            problems.append(f"diagnostics keys changed from {list(keys)} to {list(diag)}")
        if not _same(state, before):
            problems.append("step modified the state it was given in place; return a new "
                            "state instead")
        try:
            again = ctrl.step(copy.deepcopy(before), m, r)
        except Exception as exc:  # noqa: BLE001 - user code
            problems.append(f"step raised {type(exc).__name__} when repeated: {exc}")
            break
        if not (isinstance(again, (tuple, list)) and len(again) == 3
                and _same(_command(again[0]), cmd) and _same(again[1], new_state)
                and _same(again[2], diag)):
            problems.append("step is not deterministic: the same state, measurement and "
                            "reference gave a different result")
        if problems:
            break
        state = new_state
    return _report(label, problems, raise_error)


def _report(label: Any, problems: list[str], raise_error: bool) -> list[str]:
    unique = list(dict.fromkeys(" ".join(p.split()) for p in problems))
    if unique and raise_error:
        raise ParameterError(f"controller '{label}': " + "; ".join(unique))
    return unique
