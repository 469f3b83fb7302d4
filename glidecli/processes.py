"""Work in forked worker processes: :func:`parallel_map`, the one pool of glidecli (figures,
checks, the report, the flat-Earth map).

Workers are forked, so they share the parent's imports (matplotlib is imported once, before the
fork), die with the parent (``PR_SET_PDEATHSIG`` on Linux) and leave Ctrl-C to it: the parent
kills them at once when it is interrupted or fails, and raises the first exception.  After each
item the parent passes a :func:`glidecli.interrupts.checkpoint`, so a signal whose exception
Python swallowed still ends the run there.
"""
from __future__ import annotations

import contextlib
import os
import signal
import threading
from collections.abc import Callable, Iterable, Iterator, Sequence
from typing import Any, TypeVar, cast

from .interrupts import checkpoint

T = TypeVar("T")
_FILTERS = threading.Lock()


@contextlib.contextmanager
def warnings_filtered(action: str, category: type[Warning] = Warning) -> Iterator[None]:
    """``warnings.simplefilter(action, category)`` for the block, safe when callers of the
    Python API run in threads: ``warnings.catch_warnings`` saves and restores the whole list,
    so two threads that overlap restore each other's copies and leave "ignore" behind.  Here
    each block inserts a filter of its own and removes exactly that one (by identity), so
    ``warnings.filters`` is as it was found once every block has ended, in any order."""
    import warnings

    item = (action, None, category, None, 0)       # a new tuple: removed by identity below
    filters = cast("list[Any]", warnings.filters)   # typeshed: a Sequence; it is the list
    with _FILTERS:
        filters.insert(0, item)
        _filters_mutated(warnings)
    try:
        yield
    finally:
        with _FILTERS:
            for i, entry in enumerate(filters):
                if entry is item:
                    del filters[i]
                    break
            _filters_mutated(warnings)


def _filters_mutated(warnings: Any) -> None:
    """Tell the warnings machinery that its filters changed (its caches keyed on them)."""
    mutated = getattr(warnings, "_filters_mutated", None)
    if mutated is not None:
        mutated()


def worker_init(parent_pid: int) -> None:
    """In a worker process: die with the parent, so a killed run leaves no workers behind, and
    leave Ctrl-C and SIGHUP to the parent (which stops the workers itself)."""
    import sys

    signal.signal(signal.SIGINT, signal.SIG_IGN)
    if hasattr(signal, "SIGHUP"):         # a closed terminal hangs up the whole group: the
        signal.signal(signal.SIGHUP, signal.SIG_IGN)       # parent stops the workers itself
    signal.signal(signal.SIGTERM, signal.SIG_DFL)
    if sys.platform.startswith("linux"):
        import ctypes

        try:
            ctypes.CDLL(None).prctl(1, signal.SIGKILL)   # 1 = PR_SET_PDEATHSIG
        except (OSError, AttributeError):
            pass
    if os.getppid() != parent_pid:   # the parent died before prctl took effect
        os._exit(1)


WAIT = 1.0      # seconds: how often a waiting parent calls on_wait


def parallel_map(function: Callable[..., T], items: Iterable[Sequence[Any]], jobs: int = 1,
                 on_done: Callable[[Any], object] | None = None,
                 on_wait: Callable[[], object] | None = None) -> list[T]:
    """``[function(*item) for item in items]``, in ``jobs`` forked worker processes when
    jobs > 1.  Results come back in the order of ``items``; ``on_done(item)`` is called as each
    one finishes (for progress reports), ``on_wait()`` every :data:`WAIT` seconds while the
    parent waits for its workers (a heartbeat: a log hears of an item that takes long).  The
    first exception is raised in the caller, and an interruption (Ctrl-C, SIGTERM) kills the
    workers at once."""
    work = list(items)
    # (every item handed out at once: the results are kept until all are done anyway)
    return list(parallel_imap(function, work, jobs, ahead=len(work), on_done=on_done,
                              on_wait=on_wait))


def parallel_imap(function: Callable[..., T], items: Sequence[Sequence[Any]], jobs: int = 1,
                  ahead: int | None = None, on_done: Callable[[Any], object] | None = None,
                  on_wait: Callable[[], object] | None = None) -> Iterator[T]:
    """``function(*item)`` of each item, in ``jobs`` forked worker processes when jobs > 1,
    yielded in the order of ``items`` as soon as it and those before it are done, with at
    most ``ahead`` items (default four per worker) handed to the workers beyond the next one
    to yield: the results that wait for an earlier one are never more than that, whatever
    the number of items (a caller that streams them holds a bounded number).  ``on_done``,
    ``on_wait``, errors and interruptions as :func:`parallel_map` describes them (its list
    is this generator's, every item handed out at once); closing the generator early kills
    the workers."""
    if jobs <= 1 or len(items) <= 1:
        for item in items:
            result = function(*item)
            checkpoint()
            if on_done:
                on_done(item)
            yield result
        return
    import multiprocessing
    from concurrent.futures import FIRST_COMPLETED, ProcessPoolExecutor, wait

    # The plotting stack is imported once here, before forking: the workers share it instead
    # of each importing matplotlib again (~0.3 s of CPU per worker).  So is scipy.special,
    # which the solver's special functions (E1, Ei) import on first use, so that a process
    # that runs no worker and draws no figure of Secs. 5.2-5.3 never imports it.
    import matplotlib.backends.backend_agg  # noqa: F401
    import matplotlib.figure  # noqa: F401
    import scipy.special  # noqa: F401

    window = max(1, ahead if ahead is not None else 4 * jobs)
    context = multiprocessing.get_context("fork")
    pool = ProcessPoolExecutor(max_workers=min(jobs, len(items)), mp_context=context,
                               initializer=worker_init, initargs=(os.getpid(),))
    try:
        futures: dict[Any, int] = {}
        ready: dict[int, T] = {}
        submitted = following = 0
        while following < len(items):
            while submitted < len(items) and submitted < following + window:
                futures[pool.submit(function, *items[submitted])] = submitted
                submitted += 1
            finished, _ = wait(set(futures), timeout=WAIT, return_when=FIRST_COMPLETED)
            checkpoint()
            if on_wait and not finished:
                on_wait()
            for future in sorted(finished, key=futures.__getitem__):
                k = futures.pop(future)
                ready[k] = future.result()
                checkpoint()
                if on_done:
                    on_done(items[k])
            while following in ready:
                yield ready.pop(following)
                following += 1
    except BaseException:
        _kill_workers(pool)
        raise
    pool.shutdown(wait=True)


def _kill_workers(pool: Any) -> None:
    processes = list(getattr(pool, "_processes", {}).values())
    for process in processes:
        try:
            process.kill()
        except (OSError, AttributeError):
            pass
    pool.shutdown(wait=False, cancel_futures=True)
    for process in processes:
        try:
            process.join(1.0)
        except (OSError, AttributeError, AssertionError):
            pass
