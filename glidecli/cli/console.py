"""What a command prints besides its results, and how: :func:`say` (a reader that went away
is not an error), the one-line :class:`Failure`, the :class:`Console` (progress, notes, the
summary line, ``-v``'s list of files) and the terminal's width, to which every line is fitted
(wrapped at spaces; a file or a pipe gets whole lines)."""
from __future__ import annotations

import os
import sys
import time
from collections.abc import Callable, Iterable
from dataclasses import dataclass, field
from typing import Any, TextIO

import click

from ..inputs import escape_control
from ..progress import LogProgress, Progress


class Failure(click.ClickException):
    """A failure with an exit status and a one-line message."""

    def __init__(self, message: object, status: int = 1) -> None:
        super().__init__(one_line(message))
        # click types exit_code as a ClassVar, yet reads it from the instance (e.exit_code
        # in its main loop and ours): a per-instance status is what its runtime supports.
        self.exit_code = status  # type: ignore[misc]


class ClosedPipe(BaseException):
    """Standard output (or error) was closed by its reader while click printed (help); not an
    Exception, so that neither our error mapping nor click's own turns it into a message."""


class StreamTrouble(BaseException):
    """Standard error itself cannot be written: nothing can be said; exit 1."""


def one_line(err: object) -> str:
    """An error message on one line (YAML and matplotlib messages may span several), with
    control characters escaped so that no input text can drive the terminal."""
    return escape_control(" ".join(str(err).split()))


def say(text: str = "", nl: bool = True, err: bool = False) -> None:
    """Print on standard output (or error).  A reader that went away (``| head -1``) is not an
    error: the rest of that stream's output is dropped and the command ends as it would have,
    with its own exit status."""
    stream = sys.stderr if err else sys.stdout
    try:
        click.echo(text, nl=nl, err=err)
    except BrokenPipeError:
        drop(stream)
    except (OSError, UnicodeEncodeError) as trouble:     # a full disk, an encoding without "−"
        drop(stream)
        if err:
            raise StreamTrouble() from None
        raise Failure(f"cannot write to standard output: {reason(trouble)}", 1) from None


def flush_stdout() -> None:
    """Flush standard output: a reader that went away is not an error, a full disk is."""
    try:
        sys.stdout.flush()
    except BrokenPipeError:
        drop(sys.stdout)
    except OSError as trouble:
        drop(sys.stdout)
        raise Failure(f"cannot write to standard output: {reason(trouble)}", 1) from None


def reason(trouble: OSError | UnicodeEncodeError) -> str:
    """Why a stream could not be written, in words."""
    if isinstance(trouble, UnicodeEncodeError):
        return (f"its encoding ({trouble.encoding}) cannot write {trouble.object[trouble.start]!r}"
                " (set PYTHONIOENCODING=utf-8)")
    return trouble.strerror or str(trouble)


def drop(stream: TextIO) -> None:
    """Point ``stream``'s descriptor at /dev/null (later writes and Python's flush at exit then
    succeed silently)."""
    try:
        devnull = os.open(os.devnull, os.O_WRONLY)
        try:
            os.dup2(devnull, stream.fileno())
        finally:
            os.close(devnull)
    except (AttributeError, OSError, ValueError):
        pass


def isatty(stream: Any) -> bool:
    """Whether ``stream`` is a terminal (a closed or a fake stream is not)."""
    try:
        return bool(stream.isatty())
    except (AttributeError, ValueError):
        return False


def terminal_width(stream: Any) -> int | None:
    """The width a line printed on ``stream`` may take: the terminal's columns less one (a
    terminal that wraps as soon as its last column is written would show a blank line):
    ``COLUMNS`` when set, else the size of ``stream``'s own terminal (stderr's when stdout is
    redirected), else shutil's terminal size; None when ``stream`` is not a terminal (a file
    or a pipe gets whole lines)."""
    import shutil

    if not isatty(stream):
        return None
    columns = shutil.get_terminal_size((80, 24)).columns
    if not os.environ.get("COLUMNS"):
        try:
            columns = os.get_terminal_size(stream.fileno()).columns or columns
        except (AttributeError, OSError, ValueError):
            pass
    return max(20, columns - 1)


def fit(text: str, width: int | None, indent: str = "") -> str:
    """``text`` on lines of at most ``width`` characters (None: as it is), wrapped at spaces
    (:func:`glidecli.writers.tables.wrap`, the verify table's), continuation lines after
    ``indent``."""
    if width is None:
        return text
    from ..writers.tables import wrap

    return "\n".join(wrap(text, width, indent))


@dataclass
class Console:
    """What a command prints besides its results (the click context object): progress on a
    terminal, notes, the summary line and, with ``-v``, the files written.  ``-q`` leaves only
    errors on stderr; results on stdout (tables) are printed either way."""
    quiet: bool = False
    verbose: bool = False
    start: float = field(default_factory=time.perf_counter)

    def progress(self) -> Progress:
        """A bar per phase on stderr when it is a terminal; else (a log) a line now and then,
        at most every :data:`~glidecli.progress.LOG_INTERVAL` seconds; nothing when quiet."""
        if self.quiet:
            return Progress()
        if not isatty(sys.stderr):
            return LogProgress.ticking(lambda line: say(line, err=True))
        return TerminalProgress()

    def note(self, text: str) -> None:
        if not self.quiet:
            say(fit(f"glidecli: note: {one_line(text)}", terminal_width(sys.stderr), "    "),
                err=True)

    def summary(self, text: str) -> None:
        if not self.quiet:
            say(fit(text, terminal_width(sys.stderr), "    "), err=True)

    def written(self, paths: Iterable[str], progress: Progress | None = None) -> None:
        """With ``-v``, the files a write will change, one a line on standard output, flushed:
        the writers' ``announce`` hook (:func:`glidecli.pipeline.write_files`), called before
        the first file changes, so that a standard output that cannot take the list (a full
        disk) fails the run with the folder as it was.  ``progress`` (a bar on stderr) is
        closed first."""
        paths = list(paths)
        if self.verbose and not self.quiet and paths:
            if progress is not None:
                progress.close()
            for path in paths:
                say(path)
            flush_stdout()

    def announcer(self, progress: Progress | None = None) -> Callable[[list[str]], None]:
        """:meth:`written` as a writer's ``announce`` hook."""
        return lambda paths: self.written(paths, progress)

    def elapsed(self) -> float:
        return time.perf_counter() - self.start


pass_console = click.make_pass_decorator(Console, ensure=True)


class TerminalProgress(Progress):
    """One click progress bar per phase, on stderr (phases of one step show none), as wide as
    the terminal leaves room for (:func:`terminal_width`): a line wider than the terminal would
    wrap, and each redraw would leave a line behind."""

    BAR = 36            # click's own width, on a terminal wide enough
    CLUTTER = 20        # the bar's brackets and gaps, "100%" and the ETA "  00:00:00"
    ETA = 10

    def __init__(self) -> None:
        self.bar: Any = None

    def phase(self, label: str, total: int) -> None:
        self.close()
        if total > 1:
            room = (terminal_width(sys.stderr) or 80) - len(label) - self.CLUTTER
            show_eta = room >= 8
            room += 0 if show_eta else self.ETA
            self.bar = click.progressbar(length=total, label=label, file=sys.stderr,
                                         show_eta=show_eta, width=max(1, min(self.BAR, room)))
            self.bar.__enter__()

    def advance(self, steps: int = 1) -> None:
        if self.bar is not None:
            self.bar.update(steps)

    def close(self) -> None:
        if self.bar is not None:
            bar, self.bar = self.bar, None
            bar.__exit__(None, None, None)
