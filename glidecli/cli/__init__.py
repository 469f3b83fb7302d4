"""The command line: a thin layer over the spec, the pipeline, the report, simulate and the
writers.  It runs through click's own machinery (``cli.main``: help, ``--version``, usage
errors, shell completion, options from the environment) with glidecli's exit statuses and
one-line messages around it.

Exit status: 0 success, 2 usage error or invalid input, 1 any other failure, 130 on Ctrl-C,
143 on SIGTERM, 129 on SIGHUP.  A reader of the output that goes away (``| head -1``) is not
an error: the rest is dropped silently and the command ends with its own status
(:func:`.console.say`).  Every failure prints one line on stderr (at most
:data:`.exits.MAX_ERROR_LINE` characters) that says what and where, never a traceback
(``GLIDECLI_DEBUG=1`` or ``--debug`` re-raises an internal error with its full traceback).
Numerical and plotting modules are imported inside the commands, so ``glidecli --help`` stays
instant.

The package, as pip-tools' scripts are laid out: :mod:`.console` (what a command prints and
how), :mod:`.options` (every shared option, a decorator defined once, and the parameter
types), :mod:`.common` (what every command does around its work: :func:`.common.guarded`,
:func:`.common.working`), :mod:`.group` (the ``glidecli`` group), the commands in
:mod:`.figures`, :mod:`.simulate` and :mod:`.montecarlo`, and :mod:`.exits` (the entry and
its exit statuses).

Every option can also come from the environment: ``GLIDECLI_<COMMAND>_<OPTION>`` (click's
``auto_envvar_prefix``, e.g. ``GLIDECLI_FIG_DPI=300``), and the options that every command
shares also as ``GLIDECLI_OUT``, ``GLIDECLI_SPEC`` and ``GLIDECLI_JOBS``.
"""
from . import figures, montecarlo, simulate  # noqa: F401  (the commands join the group)
from .exits import main
from .group import cli

__all__ = ["cli", "main"]
