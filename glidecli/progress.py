"""Progress of long work: the layers that do the work report it, the command line shows it.

A run passes a :class:`Progress` down; the work calls :meth:`Progress.phase` when it starts a
phase of ``total`` steps (figures, checks, claims, the flat-Earth map, PDF pages) and
:meth:`Progress.advance` after each step.  This base class shows nothing (a quiet run, the
tests, the Python API); :class:`glidecli.cli.console.TerminalProgress` draws a bar on a terminal and
:class:`LogProgress` writes a line now and then to a log (standard error that is not a
terminal: CI, ``2>log``).

A log hears of the work when a phase starts, a step ends or workers send a heartbeat, and,
from the command line, from a ticker thread once a second: a step of the main process that
runs long (a PDF page on a busy machine) cannot leave a log silent.  The ticker is paused
while the process forks (no thread may hold a lock across a fork), and stopped by
:meth:`Progress.close`.  Nothing here imports more than the standard library's ``os``,
``threading`` and ``time``, so every layer may use it.
"""
from __future__ import annotations

import os
import threading
import time
import weakref
from collections.abc import Callable

LOG_INTERVAL = 5.0     # seconds: a log gets a progress line at most this often
LOG_TICK = 1.0         # seconds: the command line's ticker beats this often (0: no ticker)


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
                 interval: float | None = None, tick: float | None = None) -> None:
        """``tick``: also :meth:`beat` every ``tick`` seconds from a thread of its own, until
        :meth:`close` (the command line's; None, the default: only the work's calls)."""
        self.write, self.clock = write, clock
        self.interval = LOG_INTERVAL if interval is None else interval
        self.start = self.last = clock()
        self.label, self.total, self.done = "", 0, 0
        self._lock = threading.Lock()
        self._ticker = _Ticker(self.beat, tick) if tick else None

    @classmethod
    def ticking(cls, write: Callable[[str], object]) -> LogProgress:
        """The command line's: the real clock, beaten every :data:`LOG_TICK` seconds."""
        return cls(write, tick=LOG_TICK or None)

    def phase(self, label: str, total: int) -> None:
        with self._lock:
            self.label, self.total, self.done = label, total, 0
        self._maybe_write()

    def advance(self, steps: int = 1) -> None:
        with self._lock:
            self.done += steps
        self._maybe_write()

    def beat(self) -> None:
        self._maybe_write()

    def _maybe_write(self) -> None:
        with self._lock:          # the work's thread and the ticker's
            now = self.clock()
            if self.label and now - self.last >= self.interval:
                self.last = now
                self.write(f"{self.label} {self.done}/{self.total} ({now - self.start:.0f} s)")

    def close(self) -> None:
        with self._lock:
            self.label = ""
        if self._ticker is not None:
            self._ticker.stop()


class _Ticker:
    """Calls ``callback`` every ``period`` seconds from a daemon thread until :meth:`stop`;
    the thread is stopped before this process forks and started again in the parent after
    (:func:`os.register_at_fork`), so that a forked worker inherits no thread and no held
    lock.  A callback that raises (standard error closed) ends the ticking, silently: the
    work's own calls still report it."""

    def __init__(self, callback: Callable[[], object], period: float) -> None:
        self.callback, self.period = callback, period
        self._stopped = threading.Event()
        self._thread: threading.Thread | None = None
        self._resume = False
        _TICKERS.add(self)
        self._start()

    def _start(self) -> None:
        self._stopped.clear()
        self._thread = threading.Thread(target=self._run, name="glidecli-log-ticker",
                                        daemon=True)
        self._thread.start()

    def _run(self) -> None:
        while not self._stopped.wait(self.period):
            try:
                self.callback()
            except BaseException:     # noqa: BLE001 - a log that cannot be written is no error
                return

    def _halt(self) -> bool:
        """Stop the thread and wait for it; whether it was running."""
        thread, self._thread = self._thread, None
        if thread is None:
            return False
        self._stopped.set()
        if thread is not threading.current_thread():
            thread.join()
        return True

    def stop(self) -> None:
        self._halt()
        self._resume = False
        _TICKERS.discard(self)

    def before_fork(self) -> None:
        self._resume = self._halt()

    def after_fork_in_parent(self) -> None:
        if self._resume:
            self._resume = False
            self._start()


_TICKERS: weakref.WeakSet[_Ticker] = weakref.WeakSet()


def _before_fork() -> None:
    for ticker in list(_TICKERS):
        ticker.before_fork()


def _after_fork_in_parent() -> None:
    for ticker in list(_TICKERS):
        ticker.after_fork_in_parent()


def _after_fork_in_child() -> None:
    _TICKERS.clear()      # the child inherited no thread (they were stopped): nothing to tick


if hasattr(os, "register_at_fork"):
    os.register_at_fork(before=_before_fork, after_in_parent=_after_fork_in_parent,
                        after_in_child=_after_fork_in_child)
