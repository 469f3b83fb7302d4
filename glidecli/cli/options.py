"""The options that commands share, each a decorator defined once (as pip-tools' scripts/
options.py), and the command line's parameter types.  Every option can also come from the
environment: ``GLIDECLI_<COMMAND>_<OPTION>`` (click's ``auto_envvar_prefix``), and the shared
ones also as ``GLIDECLI_OUT``, ``GLIDECLI_SPEC`` and ``GLIDECLI_JOBS``."""
from __future__ import annotations

import math
from collections.abc import Callable, Sequence
from typing import Any, TypeVar

import click

from .. import FIGURE_DPI, LAST_FIGURE, REPORT_FIGURES
from ..options import IMAGE_FORMATS
from .console import Console, Failure

F = TypeVar("F", bound=Callable[..., Any])
TABLE_FORMATS = ("text", "markdown", "csv")
ENV_PREFIX = "GLIDECLI"


class FigureNumber(click.ParamType):
    """A figure number of the report (1-31); completes to the figure numbers."""
    name = "N"

    def convert(self, value: Any, param: click.Parameter | None,
                ctx: click.Context | None) -> int:
        if isinstance(value, int) and not isinstance(value, bool):
            number = value
        else:
            try:
                number = int(str(value).strip())
            except ValueError:
                self.fail(f"{value!r} is not a figure number (an integer "
                          f"{REPORT_FIGURES[0]}-{LAST_FIGURE})", param, ctx)
        if number not in REPORT_FIGURES:
            raise Failure(f"figure {number} does not exist (the report has Figs. "
                          f"{REPORT_FIGURES[0]}-{LAST_FIGURE})", 2)
        return number

    def shell_complete(self, ctx: click.Context, param: click.Parameter,
                       incomplete: str) -> list[Any]:
        from click.shell_completion import CompletionItem

        return [CompletionItem(str(n)) for n in REPORT_FIGURES if str(n).startswith(incomplete)]


class FiniteFloatRange(click.FloatRange):
    """A float option's type: a finite number (NaN and infinities refused at the option, from
    the command line or a GLIDECLI_* variable: NaN would pass every range check), then
    click's range."""
    name = "finite float range"

    def convert(self, value: Any, param: click.Parameter | None,
                ctx: click.Context | None) -> Any:
        number = click.FLOAT.convert(value, param, ctx)
        if not math.isfinite(number):
            self.fail(f"{shown(value)} is not a finite number", param, ctx)
        return super().convert(number, param, ctx)


def shown(value: object) -> str:
    """A value as an error message quotes it: at most 40 characters."""
    text = repr(value) if isinstance(value, str) else str(value)
    return text if len(text) <= 40 else text[:37] + "..."


def spec_option(f: F) -> F:
    return click.option("--spec", type=click.Path(dir_okay=True), default=None,
                        envvar=f"{ENV_PREFIX}_SPEC", show_envvar=True, metavar="FILE",
                        help="Spec file ('-' reads standard input; default: the figures.yaml "
                             "shipped with glidecli).")(f)


def out_option(default: str = "out", what: str = "Output folder, created when files are "
               "written.", shared: bool = True) -> Callable[[F], F]:
    """``--out DIR``; ``shared`` folders of results also come from ``GLIDECLI_OUT`` (a folder
    of another kind, the examples', only from its own ``GLIDECLI_<COMMAND>_OUT``)."""
    return click.option("--out", type=click.Path(), default=default, show_default=True,
                        envvar=f"{ENV_PREFIX}_OUT" if shared else None, show_envvar=shared,
                        metavar="DIR", help=what)


def jobs_option(f: F) -> F:
    return click.option("--jobs", type=click.IntRange(1, 64), default=None,
                        envvar=f"{ENV_PREFIX}_JOBS", show_envvar=True, metavar="N",
                        help="Worker processes (default: the number of cores).")(f)


def image_options(default_dpi: int = FIGURE_DPI) -> Callable[[F], F]:
    def decorate(f: F) -> F:
        f = click.option("--dpi", type=click.IntRange(20, 1200), default=default_dpi,
                         show_default=True, help="Resolution of PNG images.")(f)
        return click.option("--format", type=click.Choice(IMAGE_FORMATS), multiple=True,
                            help="Image format; repeat for several (--format png --format "
                                 "svg).  Default: png.  Only the formats named are written.")(f)
    return decorate


def table_format_option(formats: Sequence[str], what: str = "Format of the table on standard "
                        "output.") -> Callable[[F], F]:
    def decorate(f: F) -> F:
        return click.option("--format", type=click.Choice(formats), default=formats[0],
                            show_default=True, help=what)(f)
    return decorate


def force_option(f: F) -> F:
    return click.option("--force", is_flag=True,
                        help="Rebuild everything, even what is up to date.")(f)


def _set_quiet(ctx: click.Context, param: click.Parameter, value: bool) -> None:
    if value:
        ctx.ensure_object(Console).quiet = True


def _set_verbose(ctx: click.Context, param: click.Parameter, value: bool) -> None:
    if value:
        ctx.ensure_object(Console).verbose = True


def verbosity_options(verbose: bool = True) -> Callable[[F], F]:
    """``-q/--quiet`` (only errors on stderr) and, where files are written, ``-v/--verbose``
    (list each file written); they set the :class:`Console`."""
    def decorate(f: F) -> F:
        if verbose:
            f = click.option("-v", "--verbose", is_flag=True, expose_value=False,
                             callback=_set_verbose,
                             help="List every file the run writes (before writing it).")(f)
        return click.option("-q", "--quiet", is_flag=True, expose_value=False,
                            callback=_set_quiet,
                            help="Print nothing on stderr but errors.")(f)
    return decorate
