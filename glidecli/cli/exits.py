"""The command line's entry: click's own ``main`` (standalone mode off) with every outcome
mapped to an exit status and at most one line on stderr (:func:`main`)."""
from __future__ import annotations

import os
import re
import sys
from collections.abc import Sequence

import click

from ..interrupts import Stop, checkpoint, install
from ..options import debugging
from .console import ClosedPipe, StreamTrouble, drop, flush_stdout, one_line, say
from .group import cli
from .options import ENV_PREFIX

MAX_ERROR_LINE = 300      # characters of a line on stderr: its start and its end are kept
MAX_WORD = 120            # a path or value longer than this is cut in its middle first


def main(argv: Sequence[object] | None = None) -> None:
    """Run the command line (click's ``main``, standalone mode off) and map every outcome to
    an exit status and at most one line on stderr."""
    status = 0
    try:
        install()
        _quiet_warnings()
        args = sys.argv[1:] if argv is None else [str(a) for a in argv]
        try:
            result = cli.main(args=args, prog_name="glidecli", standalone_mode=False,
                              auto_envvar_prefix=ENV_PREFIX)
            checkpoint()                 # a signal whose exception Python had to swallow
            flush_stdout()
            status = result if isinstance(result, int) else 0
        except (ClosedPipe, BrokenPipeError):
            status = _pipe_closed()
        except StreamTrouble:
            status = 1
        except click.exceptions.UsageError as err:
            status = _usage_error(err)
        except click.ClickException as err:
            _report(f"glidecli: error: {one_line(err.format_message())}")
            status = err.exit_code
        except click.exceptions.Abort:      # end of input at a prompt (click's own)
            _report("glidecli: interrupted")
            status = 130
        except Stop as stop:
            _report(f"glidecli: {stop.message}")
            status = stop.status
        except Exception as err:  # a bug: one line and status 1, or the traceback when debugging
            if debugging():
                raise
            _report(f"glidecli: internal error: {type(err).__name__}: {one_line(err)} "
                    "(run with GLIDECLI_DEBUG=1 for the traceback)")
            status = 1
    except (ClosedPipe, BrokenPipeError):     # stderr itself is closed
        status = _pipe_closed()
    except Stop as stop:                      # a signal while a message was printed
        status = stop.status
    except StreamTrouble:
        status = 1
    sys.exit(status)


def _usage_error(err: click.exceptions.UsageError) -> int:
    """A usage error's one line (bare ``glidecli``: the help) and its status."""
    if isinstance(err, click.BadParameter):
        _name_the_source(err)
    if type(err).__name__ == "NoArgsIsHelpError":       # bare `glidecli`: the help
        err.show()
    else:
        path = err.ctx.command_path if err.ctx else "glidecli"
        _report(f"glidecli: error: {one_line(err.format_message())} (see '{path} --help')")
    return err.exit_code


def _name_the_source(err: click.BadParameter) -> None:
    """A bad value names where it came from: the option as typed, or the environment variable
    that gave it (click names an explicit variable even when the value was typed, and an
    automatic one, GLIDECLI_<COMMAND>_<OPTION>, never)."""
    param, ctx = err.param, err.ctx
    if param is None or ctx is None or err.param_hint is not None or not param.name:
        return
    names = " / ".join(f"'{opt}'" for opt in (param.opts or [param.human_readable_name]))
    if ctx.get_parameter_source(param.name) is not click.core.ParameterSource.ENVIRONMENT:
        err.param_hint = names
        return
    declared = [param.envvar] if isinstance(param.envvar, str) else list(param.envvar or ())
    candidates: list[str] = [v for v in declared if v]
    if ctx.auto_envvar_prefix and isinstance(param, click.Option) and param.allow_from_autoenv:
        candidates.append(f"{ctx.auto_envvar_prefix}_{param.name.upper()}")
    variable = next((v for v in candidates if os.environ.get(v)), None)
    if variable is not None:
        err.param_hint = f"{names} (from the environment variable {variable})"


def _quiet_warnings() -> None:
    if not debugging():
        import warnings

        # numpy's floating-point warnings and library deprecations are not the user's business:
        # a value that matters is checked and reported at its spec key instead
        warnings.simplefilter("ignore")


def _pipe_closed() -> int:
    """A reader went away while click itself was printing (help, completion): as
    :func:`~.console.say`, drop the rest; not an error."""
    drop(sys.stdout)
    drop(sys.stderr)
    return 0


def _report(text: str) -> None:
    say(capped(text), err=True)


def capped(line: str, limit: int = MAX_ERROR_LINE) -> str:
    """``line`` cut to ``limit`` characters (an argument or path of 130 KB echoed into a
    message): each overlong word (a path, a value) is cut in its middle first, so the words
    around it (what failed and why) stay; then, if still too long, the line's middle."""
    if len(line) <= limit:
        return line

    def cut(word: str, keep: int) -> str:
        head = (keep - 3) * 2 // 3
        return word[:head] + "..." + word[-(keep - 3 - head):]

    line = re.sub(r"\S{%d,}" % (MAX_WORD + 1), lambda m: cut(m.group(), MAX_WORD), line)
    if len(line) <= limit:
        return line
    return cut(line, limit)
