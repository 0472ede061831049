"""One progress bar for the long commands (``uph reproduce``, ``uph sweep``).

The bar is one line on a terminal, redrawn in place with a carriage return:
``[#####.........] 50/100 runs  12.3 runs/s  left 00:04  label``. When the stream is not a
terminal (a pipe, a file, CI) it writes nothing at all, so logs stay clean and the
commands' own summary lines are the only output.

>>> import io
>>> bar = Progress(3, stream=io.StringIO())   # not a terminal: silent
>>> bar.advance(label="one"); bar.done
1
>>> bar.enabled
False
"""

from __future__ import annotations

import math
import sys
import threading
import time
from typing import TextIO

__all__ = ["Progress", "clock"]

WIDTH = 30
"""Characters of the bar itself."""


def clock(seconds: float) -> str:
    """``mm:ss`` (or ``h:mm:ss``) of a duration, for the time left.

    Parameters
    ----------
    seconds : float
        Duration [s], >= 0.

    Returns
    -------
    str
        The duration rounded to whole seconds.

    >>> clock(75.4), clock(3725)
    ('01:15', '1:02:05')
    """
    s = int(round(seconds))
    h, rest = divmod(s, 3600)
    m, s = divmod(rest, 60)
    return f"{h}:{m:02d}:{s:02d}" if h else f"{m:02d}:{s:02d}"


class Progress:
    """``done/total unit, rate, time left`` on one terminal line; silent otherwise.

    Items finish with :meth:`advance` (counted exactly) or :meth:`finish` (a group of items,
    e.g. a sweep's chunk, identified by a key); :meth:`partial` reports how many items of a
    running group are done, counted until that group finishes, so the bar moves item by
    item. A group's reports never count twice (a retried group restarts its count; a late
    report of a finished group is ignored). Thread-safe.

    Parameters
    ----------
    total : int
        Items in all.
    done : int
        Items already done when the bar starts (e.g. reused chunks); not counted in the rate.
    enabled : bool or None
        False: never draw. True or None: draw when ``stream`` is a terminal.
    stream : file, optional
        Where to draw (default: ``sys.stderr``).
    unit : str
        What an item is called on the bar (``"runs"``).
    """

    def __init__(self, total: int, done: int = 0, enabled: bool | None = None,
                 stream: TextIO | None = None, unit: str = "runs") -> None:
        self.total, self.done, self.start_done = int(total), int(done), int(done)
        self.stream = stream or sys.stderr
        self.unit = unit
        tty = bool(getattr(self.stream, "isatty", lambda: False)())
        self.enabled = tty and enabled is not False
        self.t0 = time.perf_counter()
        self._running: dict[object, int] = {}
        self._finished: set[object] = set()
        self._label = ""
        self._lock = threading.Lock()
        self._draw()

    def advance(self, n: int = 1, label: str = "") -> None:
        """Count ``n`` more finished items.

        Parameters
        ----------
        n : int
            Items finished.
        label : str
            What finished last (shown after the bar).
        """
        with self._lock:
            self.done += int(n)
            self._label = label
            self._draw()

    def partial(self, key: object, n: int) -> None:
        """Group ``key`` (still running) has finished ``n`` of its items.

        Parameters
        ----------
        key : hashable
            The group (a sweep's chunk number).
        n : int
            Items of it finished so far.
        """
        with self._lock:
            if key not in self._finished:
                self._running[key] = max(self._running.get(key, 0), int(n))
                self._draw()

    def finish(self, key: object, n: int) -> None:
        """Group ``key`` is done: all ``n`` of its items.

        Parameters
        ----------
        key : hashable
            The group.
        n : int
            Its items, all finished.
        """
        with self._lock:
            self._running.pop(key, None)
            self._finished.add(key)
            self.done += int(n)
            self._draw()

    def close(self) -> None:
        """End the line (on a terminal)."""
        if self.enabled:
            self.stream.write("\n")
            self.stream.flush()

    def _draw(self) -> None:
        if not self.enabled:
            return
        done = min(self.done + sum(self._running.values()), self.total)
        elapsed = time.perf_counter() - self.t0
        new = done - self.start_done
        rate = new / elapsed if elapsed > 0 and new else 0.0
        left = (self.total - done) / rate if rate > 0 else math.nan
        eta = "--:--" if not math.isfinite(left) else clock(left)
        k = WIDTH * done // max(self.total, 1)
        label = f"  {self._label[:40]:<40}" if self._label else "  "
        self.stream.write(f"\r[{'#' * k}{'.' * (WIDTH - k)}] {done}/{self.total} {self.unit}  "
                          f"{rate:6.1f} {self.unit}/s  left {eta}{label}")
        self.stream.flush()
