"""From a spec to files: validate a figure's entry, compute it, render it, write it.

Everything a run will write is computed in memory first and written only when every figure has
succeeded, each file atomically; so a failing run leaves the output folder as it was.
"""
from __future__ import annotations

import os
from dataclasses import dataclass

from .spec import SpecError, apply_schema


class OutputError(Exception):
    """The output folder cannot be used (exit status 1)."""


@dataclass
class Rendered:
    number: int
    files: dict        # file name -> bytes
    notes: tuple = ()  # remarks for the user (e.g. an overlay that does not apply)


def prepared(spec, number):
    """The validated FigureSpec and the FigureDef of figure ``number``."""
    from .figures import figure_def

    fig = spec.figure(number)        # the loader admits only Figs. 1-31, all implemented
    definition = figure_def(number)
    return apply_schema(fig, definition.schema), definition


def validate_all(spec, numbers):
    """Apply every requested figure's schema before any work starts (fail fast)."""
    for number in numbers:
        prepared(spec, number)


def compute(spec, number):
    fig, definition = prepared(spec, number)
    return fig, definition.compute(fig, spec.constants)


def render_figure(spec, number, formats=("png",), dpi=150, overlay=False):
    """Compute figure ``number`` and render its CSV and images into memory."""
    from .writers.csvfile import csv_text
    from .writers.plot import render

    from .checks import overlay_function

    fig, definition = prepared(spec, number)
    result = definition.compute(fig, spec.constants)
    notes = []
    draw_full = overlay_function(number) if overlay else None
    if overlay and draw_full is None:
        notes.append(f"fig{number:02d}: no overlay: its closed form has no trajectory of the "
                     "full equations to draw (see `glidecli verify` for its checks)")
    elif overlay:
        result.curves.extend(draw_full(fig, spec.constants))
    stem = f"fig{number:02d}"
    files = {f"{stem}.csv": csv_text(result).encode("utf-8")}
    for fmt in formats:
        files[f"{stem}.{fmt}"] = render(fig, result, fmt, dpi)
    return Rendered(number, files, tuple(notes))


def worker_init(parent_pid):
    """In a worker process: die with the parent, so a killed run leaves no workers behind."""
    import sys

    if sys.platform.startswith("linux"):
        import ctypes
        import signal

        try:
            ctypes.CDLL(None).prctl(1, signal.SIGKILL)   # 1 = PR_SET_PDEATHSIG
        except (OSError, AttributeError):
            pass
    if os.getppid() != parent_pid:   # the parent died before prctl took effect
        os._exit(1)


def parallel_map(function, items, jobs=1, on_done=None):
    """``[function(*item) for item in items]``, in ``jobs`` forked worker processes when
    jobs > 1.  Results come back in the order of ``items``; ``on_done(item)`` is called as each
    one finishes (for progress reports).  The first exception is raised in the caller."""
    items = list(items)
    if jobs <= 1 or len(items) <= 1:
        results = []
        for item in items:
            results.append(function(*item))
            if on_done:
                on_done(item)
        return results
    import multiprocessing
    from concurrent.futures import ProcessPoolExecutor, as_completed

    # The plotting stack is imported once here, before forking: the workers share it instead
    # of each importing matplotlib again (~0.3 s of CPU per worker).
    from .writers import plot  # noqa: F401

    context = multiprocessing.get_context("fork")
    with ProcessPoolExecutor(max_workers=min(jobs, len(items)), mp_context=context,
                             initializer=worker_init, initargs=(os.getpid(),)) as pool:
        futures = {pool.submit(function, *item): k for k, item in enumerate(items)}
        results = [None] * len(items)
        for future in as_completed(futures):
            k = futures[future]
            results[k] = future.result()
            if on_done:
                on_done(items[k])
    return results


def run_verify(spec, numbers, jobs=1, guard=False):
    """Checks for ``numbers``, in figure order (worker processes when jobs > 1).  With
    ``guard``, a figure whose verification raises becomes a failed row instead of an error."""
    from .checks import guarded_verify, verify_figure

    validate_all(spec, numbers)
    parts = parallel_map(guarded_verify if guard else verify_figure,
                         [(spec, n) for n in numbers], jobs)
    return [c for part in parts for c in part]


def check_output_dir(out):
    """Create ``out`` if needed and make sure files can be written there (OutputError if not)."""
    out = os.fspath(out)
    if os.path.exists(out) and not os.path.isdir(out):
        raise OutputError(f"{out}: the output path exists and is not a folder")
    try:
        os.makedirs(out, exist_ok=True)
    except OSError as err:
        raise OutputError(f"{out}: cannot create the output folder: {err.strerror}") from None
    import tempfile
    try:
        with tempfile.TemporaryFile(prefix=".glidecli-check.", suffix=".tmp", dir=out):
            pass
    except OSError as err:
        raise OutputError(f"{out}: cannot write in the output folder: {err.strerror}") from None


def write_files(out, files):
    """Write each ``{name: bytes}`` atomically into folder ``out``; returns the paths."""
    from .writers.atomic import atomic_write_bytes

    written = []
    for name, data in files.items():
        path = os.path.join(os.fspath(out), name)
        try:
            atomic_write_bytes(path, data)
        except OSError as err:
            raise OutputError(f"{path}: cannot write: {err.strerror}") from None
        written.append(path)
    return written


def write_rendered(out, rendered):
    """Write every file of every Rendered atomically into ``out``."""
    return [path for item in rendered for path in write_files(out, item.files)]
