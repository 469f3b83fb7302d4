"""Progress of long work: the layers that do the work report it, the command line shows it.

A run passes a :class:`Progress` down; the work calls :meth:`Progress.phase` when it starts a
phase of ``total`` steps (figures, checks, claims, the flat-Earth map, PDF pages) and
:meth:`Progress.advance` after each step.  This base class shows nothing (a quiet run, the
tests, the Python API); :class:`glidecli.cli.TerminalProgress` draws a bar on a terminal and
:class:`LogProgress` writes a line now and then to a log (standard error that is not a
terminal: CI, ``2>log``).  Nothing here imports more than the standard library's ``time``, so
every layer may use it.

A step should take a few seconds at most: a log hears of the work only when a step ends, so
the work divides a long phase into steps short enough that :data:`LOG_INTERVAL` (plus one
step) bounds the silence of a log.
"""
from __future__ import annotations

import time
from collections.abc import Callable

LOG_INTERVAL = 5.0     # seconds: a log gets a progress line at most this often


class Progress:
    """Progress that is not shown (the null object)."""

    def phase(self, label: str, total: int) -> None:
        """A phase of ``total`` steps begins (it ends the previous one)."""

    def advance(self, steps: int = 1) -> None:
        """``steps`` more steps of the current phase are done."""

    def close(self) -> None:
        """The work is over (or failed): end the current phase."""

    def beat(self) -> None:
        """Still working on the current step (a heartbeat, e.g. while waiting for workers)."""

    def step(self, *_item: object) -> None:
        """:meth:`advance` by one, with any arguments ignored (an ``on_done`` callback)."""
        self.advance(1)


SILENT = Progress()


class LogProgress(Progress):
    """Progress for a log: a line ``"<label> <done>/<total> (<seconds> s)"`` (``figures 12/31
    (26 s)``, ``report: checks 3/31 (14 s)``: the steps done, the seconds since this object
    was made, the start of the command) when a phase starts, a step ends or a heartbeat
    (:meth:`beat`) comes at least ``interval`` seconds after the last line this object wrote
    (or after its creation): a run shorter than ``interval`` writes none, a long one a line
    every ``interval`` seconds or so, never one per step.  ``write`` prints a line; ``clock``
    gives seconds (injectable: a test drives a fake clock); ``interval`` defaults to
    :data:`LOG_INTERVAL`."""

    def __init__(self, write: Callable[[str], object], clock: Callable[[], float] = time.monotonic,
                 interval: float | None = None) -> None:
        self.write, self.clock = write, clock
        self.interval = LOG_INTERVAL if interval is None else interval
        self.start = self.last = clock()
        self.label, self.total, self.done = "", 0, 0

    def phase(self, label: str, total: int) -> None:
        self.label, self.total, self.done = label, total, 0
        self._maybe_write()

    def advance(self, steps: int = 1) -> None:
        self.done += steps
        self._maybe_write()

    def beat(self) -> None:
        self._maybe_write()

    def _maybe_write(self) -> None:
        now = self.clock()
        if self.label and now - self.last >= self.interval:
            self.last = now
            self.write(f"{self.label} {self.done}/{self.total} ({now - self.start:.0f} s)")

    def close(self) -> None:
        self.label = ""
