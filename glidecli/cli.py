"""The command line: a thin layer over the spec, the pipeline and the writers.

Exit status: 0 success, 2 usage error or invalid spec, 1 any other failure, 130 on Ctrl-C, 143
on SIGTERM; every failure prints one line on stderr that says what and where, never a
traceback (``GLIDECLI_DEBUG=1`` or ``--debug`` re-raises an internal error with its full
traceback).  Numerical and plotting modules are imported inside the commands, so
``glidecli --help`` stays instant.
"""
from __future__ import annotations

import os
import signal
import sys
import time

import click

from . import LAST_FIGURE, REPORT_FIGURES, __version__
from .spec import SpecError, load_spec

FORMATS = ("png", "svg", "pdf")


class Failure(click.ClickException):
    """A failure with an exit status and a one-line message."""

    def __init__(self, message, status=1):
        super().__init__(_one_line(message))
        self.exit_code = status


class Terminated(BaseException):
    """SIGTERM, raised in the main thread so that temporary files are cleaned up."""


def _one_line(err):
    """An error message on one line (YAML and matplotlib messages may span several), with
    control characters escaped so that no spec text can drive the terminal."""
    text = " ".join(str(err).split())
    return "".join(c if c.isprintable() else f"\\x{ord(c):02x}" for c in text)


class FigureNumber(click.ParamType):
    """A figure number of the report (1-31)."""
    name = "N"

    def convert(self, value, param, ctx):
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


def _load(spec_path):
    try:
        return load_spec(spec_path)
    except SpecError as err:
        raise Failure(str(err), 2) from None


def _numbers(spec, numbers):
    """Figure numbers from the command line, checked against the spec (default: all)."""
    if not numbers:
        return list(spec.figures)
    for n in numbers:
        if n not in spec.figures:
            known = ", ".join(str(k) for k in spec.figures)
            raise Failure(f"{spec.file}: figure {n} is not declared in the spec "
                          f"(declared: {known})", 2)
    return list(dict.fromkeys(numbers))


def _guarded(action):
    """Run ``action``; turn every expected failure into a message and an exit status."""
    from .motion import IntegrationError
    from .pipeline import OutputError

    try:
        return action()
    except (Failure, click.ClickException, KeyboardInterrupt, Terminated):
        raise
    except SpecError as err:
        raise Failure(str(err), 2) from None
    except OutputError as err:
        raise Failure(str(err), 1) from None
    except IntegrationError as err:
        raise Failure(f"numerical integration failed: {err}", 1) from None
    except MemoryError:
        raise Failure("out of memory: reduce the grid points or family sizes of the spec",
                      1) from None
    except OSError as err:
        where = f"{err.filename}: " if err.filename else ""
        raise Failure(f"{where}{err.strerror or err}", 1) from None


# --------------------------------------------------------------------------- shared options
def spec_option(f):
    return click.option("--spec", "spec_path", type=click.Path(dir_okay=True), default=None,
                        help="Spec file (default: the figures.yaml shipped with glidecli).")(f)


def out_option(f):
    return click.option("--out", "out", type=click.Path(), default="out", show_default=True,
                        help="Output folder, created when files are written.")(f)


def jobs_option(f):
    return click.option("--jobs", type=click.IntRange(1, 64), default=None,
                        help="Worker processes (default: the number of cores).")(f)


def image_options(f):
    f = click.option("--dpi", type=click.IntRange(20, 1200), default=150, show_default=True,
                     help="Resolution of PNG images.")(f)
    return click.option("--format", "formats", type=click.Choice(FORMATS), multiple=True,
                        help="Image format; repeat for several (e.g. --format png --format "
                             "svg).  Default: png.  Only the formats named are written.")(f)


def build_options(f):
    f = click.option("--force", is_flag=True,
                     help="Rebuild everything, even what is up to date.")(f)
    return f


def verbosity_options(f):
    f = click.option("-v", "--verbose", is_flag=True, help="List every file written.")(f)
    return click.option("-q", "--quiet", is_flag=True, help="Print only errors.")(f)


def _jobs(jobs):
    return jobs or os.cpu_count() or 1


class Progress:
    """Progress of a long command on stderr: a bar on a terminal, plain lines otherwise,
    nothing with --quiet."""

    def __init__(self, label, quiet=False):
        self.label, self.quiet, self.bar, self.start = label, quiet, None, time.perf_counter()

    def begin(self, total, skipped=0):
        if total <= 1:          # one item: the summary line says it all
            self.quiet = True
        if self.quiet:
            return
        if sys.stderr.isatty():
            self.bar = click.progressbar(length=total, label=self.label, file=sys.stderr)
            self.bar.__enter__()

    def done(self, item):
        if self.quiet:
            return
        if self.bar is not None:
            self.bar.update(1)
        else:
            number = item[1] if isinstance(item, tuple) and len(item) > 1 else item
            name = f"fig{number:02d}" if isinstance(number, int) else str(number)
            click.echo(f"{self.label}: {name} done", err=True)

    def end(self):
        if self.bar is not None:
            self.bar.__exit__(None, None, None)
            self.bar = None

    def elapsed(self):
        return time.perf_counter() - self.start


def _summary(what, outcome, out, progress, quiet):
    if quiet:
        return
    n = len(outcome.rebuilt) + len(outcome.up_to_date)
    what = what if n != 1 else what.removesuffix("s")           # "1 figure", "31 figures"
    click.echo(f"{n} {what}: {len(outcome.rebuilt)} rebuilt, {len(outcome.up_to_date)} up to "
               f"date -> {out}{os.sep} in {progress.elapsed():.1f} s", err=True)


def _check_out(out):
    """``--out ''`` is a usage error (exit 2), before any work."""
    if out == "":
        raise Failure("--out: empty path (name an output folder, e.g. --out out)", 2)


def _produce(spec, numbers, out, formats, dpi, overlay, jobs, force, quiet, verbose):
    from .pipeline import check_output_path, produce

    _check_out(out)
    check_output_path(out)
    progress = Progress("figures", quiet)
    try:
        outcome = produce(spec, numbers, out, formats or ("png",), dpi, overlay, jobs, force,
                          on_done=progress.done, on_start=progress.begin)
    finally:
        progress.end()
    if verbose and not quiet:
        for path in outcome.written:
            click.echo(path)
    for note in [] if quiet else outcome.notes:       # -q: errors only
        click.echo(f"glidecli: note: {_one_line(note)}", err=True)
    _summary("figures", outcome, out, progress, quiet)
    return outcome


# --------------------------------------------------------------------------- commands
@click.group(context_settings={"help_option_names": ["-h", "--help"]})
@click.version_option(__version__, prog_name="glidecli")
@click.option("--debug", is_flag=True, envvar="GLIDECLI_DEBUG",
              help="Show the full traceback of an internal error (also GLIDECLI_DEBUG=1).")
def cli(debug):
    """Reproduce and check the figures of A. Miele (1960), Analytical Theory of the Flight
    Paths of a Glider over a Flat Earth."""
    if debug:
        os.environ["GLIDECLI_DEBUG"] = "1"


@cli.command("list")
@spec_option
def list_cmd(spec_path):
    """List the figures the spec declares: number, section, equations and caption."""
    spec = _load(spec_path)
    for n, fig in spec.figures.items():
        click.echo(_one_line(f"{n:2d}  Sec. {fig.section:<4}  {fig.caption}"))
        click.echo("    " + _one_line(fig.equations))


@cli.command("columns")
@click.argument("numbers", nargs=-1, type=FigureNumber())
@spec_option
@click.option("--format", "fmt", type=click.Choice(("text", "markdown")), default="text",
              show_default=True)
def columns_cmd(numbers, spec_path, fmt):
    """The data dictionary: every CSV column of figures NUMBERS (all when none), its unit and
    meaning."""
    from .datadict import render

    spec = _load(spec_path)
    numbers = _numbers(spec, numbers)
    click.echo(_guarded(lambda: render(numbers, fmt)), nl=False)


@cli.command("fig")
@click.argument("numbers", nargs=-1, required=True, type=FigureNumber())
@out_option
@spec_option
@image_options
@click.option("--overlay", is_flag=True,
              help="Draw the numerical solution of the full equations as thin dashed lines "
                   "and write it to DIR/figNN-overlay.csv.")
@build_options
@verbosity_options
def fig_cmd(numbers, out, spec_path, formats, dpi, overlay, force, quiet, verbose):
    """Write DIR/figNN.csv and DIR/figNN.png (or the --format images) for figures NUMBERS."""
    spec = _load(spec_path)
    numbers = _numbers(spec, numbers)
    _guarded(lambda: _produce(spec, numbers, out, formats, dpi, overlay, 1, force, quiet,
                              verbose))


@cli.command("all")
@out_option
@spec_option
@jobs_option
@image_options
@build_options
@verbosity_options
def all_cmd(out, spec_path, jobs, formats, dpi, force, quiet, verbose):
    """Write every figure that the spec declares (only what changed since the last run)."""
    spec = _load(spec_path)
    _guarded(lambda: _produce(spec, list(spec.figures), out, formats, dpi, False, _jobs(jobs),
                              force, quiet, verbose))


@cli.command("verify")
@click.argument("numbers", nargs=-1, type=FigureNumber())
@out_option
@spec_option
@jobs_option
@click.option("--format", "fmt", type=click.Choice(("text", "markdown", "csv")),
              default="text", show_default=True, help="Format of the table on stdout.")
@build_options
@verbosity_options
def verify_cmd(numbers, out, spec_path, jobs, fmt, force, quiet, verbose):
    """Check each figure's closed forms against numerical integrations (all when no NUMBERS):
    verification against the same simplified model, validation against the full equations.
    Prints a table and writes DIR/verify.csv; exit 1 if any verification exceeds 1e-7 or an
    integration fails."""
    spec = _load(spec_path)
    numbers = _numbers(spec, numbers)

    def action():
        import shutil

        from .checks import VERIFICATION_LIMIT, failures
        from .pipeline import check_output_path, verify_cached
        from .writers import verify_table

        _check_out(out)
        check_output_path(out)
        progress = Progress("verify", quiet)
        try:
            checks, outcome = verify_cached(spec, numbers, out, _jobs(jobs), force,
                                            on_done=progress.done, on_start=progress.begin)
        finally:
            progress.end()
        width = shutil.get_terminal_size((120, 24)).columns
        if hasattr(verify_table, "render"):
            click.echo(verify_table.render(checks, fmt, width=width), nl=False)
        else:
            click.echo(verify_table.table_text(checks))
        if verbose and not quiet:
            for path in outcome.written:
                click.echo(path)
        if not quiet:
            click.echo(f"{len(checks)} checks of {len(numbers)} figures: {len(outcome.rebuilt)} "
                       f"computed, {len(outcome.up_to_date)} up to date -> "
                       f"{os.path.join(out, 'verify.csv')} in {progress.elapsed():.1f} s",
                       err=True)
        bad = failures(checks)
        if bad:
            raise Failure(f"{len(bad)} verification(s) above {VERIFICATION_LIMIT:g} or failed: "
                          + ", ".join(f"fig {c.figure} {c.curve}" for c in bad[:5]), 1)

    _guarded(action)


@cli.command("claims")
@spec_option
@click.option("--format", "fmt", type=click.Choice(("text", "markdown", "csv")), default="text",
              show_default=True)
@verbosity_options
def claims_cmd(spec_path, fmt, quiet, verbose):
    """Every quantitative statement of the report, with the computed number and a verdict."""
    from .claims import all_claims, evaluate_all, render

    spec = _load(spec_path)

    def action():
        progress = Progress("claims", quiet)
        progress.begin(len(all_claims()))
        skipped = []
        try:
            results = evaluate_all(spec, on_done=lambda claim: progress.done(claim.key),
                                   skipped=skipped)
        finally:
            progress.end()
        click.echo(render(results, fmt), nl=False)
        if not quiet:
            more = (f" ({len(skipped)} skipped: their figures are not in the spec: "
                    + ", ".join(c.key for c in skipped) + ")") if skipped else ""
            click.echo(f"{len(results)} claims evaluated in {progress.elapsed():.1f} s{more}",
                       err=True)

    _guarded(action)


@cli.command("report")
@out_option
@spec_option
@jobs_option
@build_options
@verbosity_options
def report_cmd(out, spec_path, jobs, force, quiet, verbose):
    """Write DIR/report.html (one self-contained page: every figure with its caption,
    equations and CSV, the errata, the verify and claims tables) and DIR/report.pdf.
    Verification failures do not stop the report: it shows them."""
    spec = _load(spec_path)

    def action():
        from .pipeline import check_output_path, report_cached

        _check_out(out)
        check_output_path(out)
        progress = Progress("report", quiet)
        # on a terminal the bar shows the progress; in a log, one line per stage
        log = (lambda message: None) if quiet or sys.stderr.isatty() else (
            lambda message: click.echo(_one_line(message), err=True))
        try:
            written, rebuilt = report_cached(spec, out, _jobs(jobs), force, log=log,
                                             on_start=progress.begin,
                                             on_done=progress.done if sys.stderr.isatty()
                                             else None)
        finally:
            progress.end()
        if verbose and not quiet:
            for path in written:
                click.echo(path)
        if not quiet:
            state = "rebuilt" if rebuilt else "up to date"
            click.echo(f"report: {state} -> {os.path.join(out, 'report.html')} and "
                       f"report.pdf in {progress.elapsed():.1f} s", err=True)

    _guarded(action)


def _add_optional_commands():
    try:
        from .simulate.command import simulate_command
    except ImportError:
        return
    cli.add_command(simulate_command, "simulate")


_add_optional_commands()


# --------------------------------------------------------------------------- entry point
def _on_sigterm(signum, frame):
    raise Terminated()


def main(argv=None):
    """Run the CLI and map failures to exit statuses without a traceback."""
    signal.signal(signal.SIGINT, signal.default_int_handler)
    signal.signal(signal.SIGTERM, _on_sigterm)
    if os.environ.get("GLIDECLI_DEBUG", "") in ("", "0"):
        import warnings

        # numpy's floating-point warnings and library deprecations are not the user's business:
        # a value that matters is checked and reported at its spec key instead
        warnings.simplefilter("ignore")
    if argv is None:
        argv = sys.argv[1:]
    try:
        # make_context + invoke instead of cli.main: click's main turns Ctrl-C into Abort and
        # prints a blank line first; here Ctrl-C stays a KeyboardInterrupt (one line, 130)
        with cli.make_context("glidecli", list(argv)) as ctx:
            cli.invoke(ctx)
    except click.exceptions.Exit as done:
        sys.exit(done.exit_code)
    except click.exceptions.Abort:
        click.echo("glidecli: interrupted", err=True)
        sys.exit(130)
    except click.UsageError as err:
        path = err.ctx.command_path if err.ctx else "glidecli"
        click.echo(f"glidecli: error: {_one_line(err.format_message())} (see '{path} --help')",
                   err=True)
        sys.exit(2)
    except click.ClickException as err:
        click.echo(f"glidecli: error: {_one_line(err.format_message())}", err=True)
        sys.exit(err.exit_code)
    except KeyboardInterrupt:
        click.echo("glidecli: interrupted", err=True)
        sys.exit(130)
    except Terminated:
        click.echo("glidecli: terminated", err=True)
        sys.exit(143)
    except Exception as err:  # a bug: one line and status 1, or the traceback when debugging
        if os.environ.get("GLIDECLI_DEBUG", "") not in ("", "0"):
            raise
        click.echo(f"glidecli: internal error: {type(err).__name__}: {_one_line(err)} "
                   "(run with GLIDECLI_DEBUG=1 for the traceback)", err=True)
        sys.exit(1)
    sys.exit(0)
