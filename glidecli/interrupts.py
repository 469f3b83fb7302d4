"""Ctrl-C, SIGTERM and SIGHUP (a closed terminal): turned into exceptions that unwind the run
(temporary files removed, worker processes killed), and remembered, so that a signal whose
exception Python swallowed still ends the run.

A signal handler raises in whatever Python code runs at that moment.  When that is a weakref
callback or a ``__del__`` (matplotlib runs such callbacks all the time while it draws), Python
cannot propagate the exception: it prints "Exception ignored in ..." and carries on, and the run
would finish and exit 0.  So the handler also records the signal, :func:`checkpoint` raises it
again at fixed points (after each figure, before the first rename of a write, before the
command exits), and the unraisable-exception hook stays silent about our own exceptions.

The exit statuses are the shell's: 130 for SIGINT (128 + 2), 143 for SIGTERM (128 + 15), 129
for SIGHUP (128 + 1).
"""
from __future__ import annotations

import signal
import sys
from typing import Optional


class Stop(BaseException):
    """A signal that ends the run: not an ``Exception``, so no ``except Exception`` eats it."""
    status = 1
    message = "stopped"


class Interrupted(Stop):
    """Ctrl-C (SIGINT)."""
    status = 130
    message = "interrupted"


class Terminated(Stop):
    """SIGTERM."""
    status = 143
    message = "terminated"


class HungUp(Stop):
    """SIGHUP: the terminal went away; handled as SIGTERM is (temporaries removed)."""
    status = 129
    message = "hung up"


# the signals that end a run, and the exception each becomes
SIGNALS = {signal.SIGINT: Interrupted, signal.SIGTERM: Terminated}
if hasattr(signal, "SIGHUP"):
    SIGNALS[signal.SIGHUP] = HungUp


_pending: Optional[type] = None
_default_unraisablehook = sys.unraisablehook


def _handler(signum, frame):
    global _pending
    _pending = SIGNALS.get(signum, Terminated)
    raise _pending()


def _unraisable(unraisable):
    """Keep quiet about an Interrupted/Terminated that Python had to ignore (it is pending and
    :func:`checkpoint` raises it); anything else is reported as Python would."""
    if isinstance(unraisable.exc_value, Stop):
        return
    _default_unraisablehook(unraisable)


def install():
    """Install the handlers of :data:`SIGNALS` and the quiet unraisable hook; forget any
    earlier pending signal.  Returns the previous handlers and hook."""
    global _pending
    _pending = None
    previous = ({signum: signal.getsignal(signum) for signum in SIGNALS}, sys.unraisablehook)
    for signum in SIGNALS:
        signal.signal(signum, _handler)
    sys.unraisablehook = _unraisable
    return previous


def pending() -> Optional[type]:
    """The Stop class of a signal received and not yet raised to the top, or None."""
    return _pending


def checkpoint():
    """Raise the pending signal's exception, if a signal arrived (its first exception may have
    been swallowed by Python); otherwise do nothing."""
    if _pending is not None:
        raise _pending()
