"""The ``glidecli`` group: click's Group with a closed standard output and a guarded shell
completion, ``--version``, ``--debug`` and the epilog; the commands join it from
:mod:`.figures` and :mod:`.simulate`."""
from __future__ import annotations

import os
import sys
from typing import Any

import click

from .. import __version__
from .console import ClosedPipe, Console, Failure
from .options import ENV_PREFIX, shown


class Group(click.Group):
    """click's Group, with a closed standard output turned into :class:`ClosedPipe` (click's
    own main would print nothing but exit 1)."""

    def list_commands(self, ctx: click.Context) -> list[str]:
        return list(self.commands)        # in the order of the work, not alphabetical

    def make_context(self, *args: Any, **kwargs: Any) -> click.Context:
        try:
            return super().make_context(*args, **kwargs)
        except BrokenPipeError:
            raise ClosedPipe() from None

    def invoke(self, ctx: click.Context) -> Any:
        try:
            return super().invoke(ctx)
        except BrokenPipeError:
            raise ClosedPipe() from None

    def _main_shell_completion(self, ctx_args: Any, prog_name: str,
                               complete_var: str | None = None) -> None:
        """click's shell completion, guarded: an instruction that names no shell click knows
        (``_GLIDECLI_COMPLETE=tcsh_source``) is one line and status 1; COMP_WORDS or
        COMP_CWORD missing or not a number (not the shell's script talking) ends in status 1
        silently, as a completion that finds nothing must not print into the command line."""
        from click.shell_completion import get_completion_class

        variable = complete_var or f"_{prog_name.replace('-', '_').replace('.', '_')}_COMPLETE"
        variable = variable.upper()
        instruction = os.environ.get(variable)
        if not instruction:
            return
        shell, _, action = instruction.partition("_")
        if get_completion_class(shell) is None or action not in ("source", "complete"):
            raise Failure(f"{variable}={shown(instruction)}: not a completion instruction "
                          "(bash_source, zsh_source or fish_source; see 'glidecli --help')")
        try:
            super()._main_shell_completion(ctx_args, prog_name, variable)
        except (KeyError, ValueError, IndexError):
            sys.exit(1)


EPILOG = ("Every option can also be set in the environment: GLIDECLI_<COMMAND>_<OPTION> (e.g. "
          "GLIDECLI_FIG_DPI=300), and --out, --spec, --jobs as GLIDECLI_OUT, GLIDECLI_SPEC, "
          "GLIDECLI_JOBS.  Shell completion: eval \"$(_GLIDECLI_COMPLETE=bash_source glidecli)\" "
          "(zsh_source, fish_source for zsh and fish).")


@click.group(cls=Group, context_settings={"help_option_names": ["-h", "--help"]},
             epilog=EPILOG)
@click.version_option(__version__, "-V", "--version", prog_name="glidecli",
                      message="%(prog)s %(version)s")
@click.option("--debug", is_flag=True, envvar=f"{ENV_PREFIX}_DEBUG", show_envvar=True,
              help="Show the full traceback of an internal error.")
@click.pass_context
def cli(ctx: click.Context, debug: bool) -> None:
    """Reproduce and check the figures of A. Miele (1960), Analytical Theory of the Flight
    Paths of a Glider over a Flat Earth."""
    ctx.ensure_object(Console)
    if debug:
        os.environ[f"{ENV_PREFIX}_DEBUG"] = "1"
