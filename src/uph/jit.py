"""How uph compiles its kernels: one decorator, so every kernel gets the same numba options.

``@kernel`` is ``numba.njit`` with

- ``cache=True``: compiled code is stored next to the source (``__pycache__``, or
  ``NUMBA_CACHE_DIR``), so a second process loads it instead of compiling;
- ``error_model="numpy"``: a float division by zero gives inf or nan (IEEE) instead of
  raising ``ZeroDivisionError``. Results are bit-identical wherever the divisor is not zero.
  It matters for speed: a kernel that may raise makes its callers keep reference counts
  (atomic increments and decrements) on every array they hold, around every call. The loop
  turns a non-finite state into :class:`uph.errors.SimulationDiverged` anyway. (Under
  ``NUMBA_DISABLE_JIT=1`` the same source runs as Python and does raise.)

Extra options pass through: ``@kernel(nogil=True)``.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Any, TypeVar

from numba import njit

F = TypeVar("F", bound=Callable[..., Any])

OPTIONS: dict[str, Any] = {"cache": True, "error_model": "numpy"}
"""The numba options every kernel is compiled with."""


def kernel(func: F | None = None, **options: Any) -> Any:
    """Compile ``func`` with :data:`OPTIONS` (plus ``options``): ``@kernel`` or
    ``@kernel(nogil=True)``.

    Parameters
    ----------
    func : callable, optional
        The function to compile (omitted when used as ``@kernel(...)``).
    options : dict
        Further numba options (e.g. ``nogil=True``).
    """
    if func is None:
        return lambda f: njit(**OPTIONS, **options)(f)
    return njit(**OPTIONS, **options)(func)
