"""What every command does around its work: load the spec, check the figure numbers, prove
the output folder usable before any work and show the work's progress (:func:`working`), and
turn every expected failure into a one-line message and an exit status (:func:`guarded`)."""
from __future__ import annotations

import functools
import os
import sys
from collections.abc import Callable, Iterable, Iterator, Sequence
from contextlib import contextmanager
from typing import TYPE_CHECKING, Any, TypeVar

import click

from .. import FIGURE_DPI
from ..inputs import InputError
from ..interrupts import Stop
from ..options import RunOptions
from ..progress import Progress
from ..spec import SpecError, load_spec
from .console import Console, Failure

if TYPE_CHECKING:
    from ..spec import Spec

F = TypeVar("F", bound=Callable[..., Any])


def guarded(command: F) -> F:
    """The command with every expected failure turned into a :class:`Failure` (a message and
    an exit status): bad input (the spec, a case file) 2; an output that cannot be written, an
    operating-system error, a failed integration or no memory 1.  Anything else is a bug, for
    the entry point's mapping."""
    @functools.wraps(command)
    def run(*args: Any, **kwargs: Any) -> Any:
        from ..pipeline import OutputError

        try:
            return command(*args, **kwargs)
        except (Failure, click.ClickException, Stop, BrokenPipeError):
            raise
        except InputError as err:            # the spec or a case file
            raise Failure(str(err), 2) from None
        except OutputError as err:
            raise Failure(str(err), 1) from None
        except MemoryError:
            raise Failure("out of memory: reduce the grid points or family sizes of the spec",
                          1) from None
        except OSError as err:
            where = f"{err.filename}: " if err.filename else ""
            raise Failure(f"{where}{err.strerror or err}", 1) from None
        except RuntimeError as err:
            # an integration can only have failed if the integrator was imported: importing
            # it here first would cost every command numpy (a run with nothing to do needs none)
            integrate = sys.modules.get("glidecli.motion.integrate")
            if integrate is not None and isinstance(err, integrate.IntegrationError):
                raise Failure(f"numerical integration failed: {err}", 1) from None
            raise
    return run  # type: ignore[return-value]


@contextmanager
def working(console: Console, out: str | None = None,
            shown: bool = True) -> Iterator[Progress]:
    """The work of a command: ``out`` (its output folder, if it writes one) checked first
    (``--out ''`` is a usage error, exit 2; a folder that cannot be used fails before any work),
    then the console's progress for the work (``shown`` False: none, for work of an instant),
    closed when the work ends or fails."""
    if out is not None:
        from ..pipeline import check_output_path

        if out == "":
            raise Failure("--out: empty path (name an output folder, e.g. --out out)", 2)
        check_output_path(out)
    progress = console.progress() if shown else Progress()
    try:
        yield progress
    finally:
        progress.close()


def load(spec_path: str | None) -> Spec:
    """The spec (default: the shipped one); an invalid one is a usage error (exit 2)."""
    try:
        return load_spec(spec_path)
    except SpecError as err:
        raise Failure(str(err), 2) from None


def figure_numbers(spec: Spec, numbers: Sequence[int]) -> list[int]:
    """Figure numbers from the command line, checked against the spec (default: all)."""
    if not numbers:
        return list(spec.figures)
    for n in numbers:
        if n not in spec.figures:
            known = ", ".join(str(k) for k in spec.figures)
            raise Failure(f"{spec.file}: figure {n} is not declared in the spec "
                          f"(declared: {known})", 2)
    return list(dict.fromkeys(numbers))


def plural(n: int, word: str) -> str:
    return f"{n} {word if n == 1 else word + 's'}"


def jobs_or_cores(jobs: int | None) -> int:
    """``--jobs``, or every core."""
    return jobs or os.cpu_count() or 1


def run_options(format: Iterable[str] = (), dpi: int = FIGURE_DPI, overlay: bool = False,
                jobs: int | None = None, force: bool = False) -> RunOptions:
    """The :class:`RunOptions` of a command's options (no --format: PNG; no --jobs: every
    core)."""
    return RunOptions(formats=tuple(format) or ("png",), dpi=dpi, overlay=overlay,
                      jobs=jobs_or_cores(jobs), force=force)
