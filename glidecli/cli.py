"""The command line: a thin layer over the spec, the pipeline, the report, simulate and the
writers.  It runs through click's own machinery (``cli.main``: help, ``--version``, usage
errors, shell completion, options from the environment) with glidecli's exit statuses and
one-line messages around it.

Exit status: 0 success, 2 usage error or invalid input, 1 any other failure, 130 on Ctrl-C,
143 on SIGTERM.  A reader of the output that goes away (``| head -1``) is not an error: the
rest is dropped silently and the command ends with its own status (:func:`say`).  Every
failure prints one line on stderr that says what and where, never a traceback
(``GLIDECLI_DEBUG=1`` or ``--debug`` re-raises an internal error with its full traceback).
Numerical and plotting modules are imported inside the commands, so ``glidecli --help`` stays
instant.

Every option can also come from the environment: ``GLIDECLI_<COMMAND>_<OPTION>`` (click's
``auto_envvar_prefix``, e.g. ``GLIDECLI_FIG_DPI=300``), and the options that every command
shares also as ``GLIDECLI_OUT``, ``GLIDECLI_SPEC`` and ``GLIDECLI_JOBS``.
"""
from __future__ import annotations

import os
import sys
import time
from dataclasses import dataclass, field
from typing import TYPE_CHECKING

import click

from . import LAST_FIGURE, REPORT_FIGURES, __version__
from .inputs import InputError, escape_control
from .interrupts import Stop, checkpoint, install
from .options import IMAGE_FORMATS, RunOptions
from .progress import LogProgress, Progress
from .spec import SpecError, load_spec

if TYPE_CHECKING:
    from .statements import Claim

TABLE_FORMATS = ("text", "markdown", "csv")
ENV_PREFIX = "GLIDECLI"


class Failure(click.ClickException):
    """A failure with an exit status and a one-line message."""

    def __init__(self, message, status=1):
        super().__init__(_one_line(message))
        # click types exit_code as a ClassVar, yet reads it from the instance (e.exit_code
        # in its main loop and ours): a per-instance status is what its runtime supports.
        self.exit_code = status  # type: ignore[misc]


class ClosedPipe(BaseException):
    """Standard output (or error) was closed by its reader while click printed (help); not an
    Exception, so that neither our error mapping nor click's own turns it into a message."""


def _one_line(err):
    """An error message on one line (YAML and matplotlib messages may span several), with
    control characters escaped so that no input text can drive the terminal."""
    return escape_control(" ".join(str(err).split()))


def say(text="", nl=True, err=False):
    """Print on standard output (or error).  A reader that went away (``| head -1``) is not an
    error: the rest of that stream's output is dropped and the command ends as it would have,
    with its own exit status."""
    stream = sys.stderr if err else sys.stdout
    try:
        click.echo(text, nl=nl, err=err)
    except BrokenPipeError:
        _drop(stream)
    except (OSError, UnicodeEncodeError) as trouble:     # a full disk, an encoding without "−"
        _drop(stream)
        if err:
            raise StreamTrouble() from None
        raise Failure(f"cannot write to standard output: {_reason(trouble)}", 1) from None


def _reason(trouble):
    if isinstance(trouble, UnicodeEncodeError):
        return (f"its encoding ({trouble.encoding}) cannot write {trouble.object[trouble.start]!r}"
                " (set PYTHONIOENCODING=utf-8)")
    return trouble.strerror or str(trouble)


class StreamTrouble(BaseException):
    """Standard error itself cannot be written: nothing can be said; exit 1."""


def _drop(stream):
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


# --------------------------------------------------------------------------- the console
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
        if not _isatty(sys.stderr):
            return LogProgress.ticking(lambda line: say(line, err=True))
        return TerminalProgress()

    def note(self, text):
        if not self.quiet:
            say(_fit(f"glidecli: note: {_one_line(text)}", _width(sys.stderr), "    "),
                err=True)

    def summary(self, text):
        if not self.quiet:
            say(_fit(text, _width(sys.stderr), "    "), err=True)

    def written(self, paths):
        if self.verbose and not self.quiet:
            for path in paths:
                say(path)

    def elapsed(self):
        return time.perf_counter() - self.start


def _isatty(stream):
    try:
        return stream.isatty()
    except (AttributeError, ValueError):
        return False


def _width(stream):
    """The width a line printed on ``stream`` may take: the terminal's columns less one (a
    terminal that wraps as soon as its last column is written would show a blank line):
    ``COLUMNS`` when set, else the size of ``stream``'s own terminal (stderr's when stdout is
    redirected), else shutil's terminal size; None when ``stream`` is not a terminal (a file
    or a pipe gets whole lines)."""
    import shutil

    if not _isatty(stream):
        return None
    columns = shutil.get_terminal_size((80, 24)).columns
    if not os.environ.get("COLUMNS"):
        try:
            columns = os.get_terminal_size(stream.fileno()).columns or columns
        except (AttributeError, OSError, ValueError):
            pass
    return max(20, columns - 1)


def _fit(text, width, indent=""):
    """``text`` on lines of at most ``width`` characters (None: as it is), wrapped at spaces
    (:func:`glidecli.writers.tables.wrap`, the verify table's), continuation lines after
    ``indent``."""
    if width is None:
        return text
    from .writers.tables import wrap

    return "\n".join(wrap(text, width, indent))


pass_console = click.make_pass_decorator(Console, ensure=True)


class TerminalProgress(Progress):
    """One click progress bar per phase, on stderr (phases of one step show none), as wide as
    the terminal leaves room for (:func:`_width`): a line wider than the terminal would wrap,
    and each redraw would leave a line behind."""

    BAR = 36            # click's own width, on a terminal wide enough
    CLUTTER = 20        # the bar's brackets and gaps, "100%" and the ETA "  00:00:00"
    ETA = 10

    def __init__(self):
        self.bar = None

    def phase(self, label, total):
        self.close()
        if total > 1:
            room = (_width(sys.stderr) or 80) - len(label) - self.CLUTTER
            show_eta = room >= 8
            room += 0 if show_eta else self.ETA
            self.bar = click.progressbar(length=total, label=label, file=sys.stderr,
                                         show_eta=show_eta, width=max(1, min(self.BAR, room)))
            self.bar.__enter__()

    def advance(self, steps=1):
        if self.bar is not None:
            self.bar.update(steps)

    def close(self):
        if self.bar is not None:
            bar, self.bar = self.bar, None
            bar.__exit__(None, None, None)


# --------------------------------------------------------------------------- parameter types
class FigureNumber(click.ParamType):
    """A figure number of the report (1-31); completes to the figure numbers."""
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

    def shell_complete(self, ctx, param, incomplete):
        from click.shell_completion import CompletionItem

        return [CompletionItem(str(n)) for n in REPORT_FIGURES if str(n).startswith(incomplete)]


# --------------------------------------------------------------------------- shared options
def spec_option(f):
    return click.option("--spec", type=click.Path(dir_okay=True), default=None,
                        envvar=f"{ENV_PREFIX}_SPEC", show_envvar=True, metavar="FILE",
                        help="Spec file ('-' reads standard input; default: the figures.yaml "
                             "shipped with glidecli).")(f)


def out_option(default="out", what="Output folder, created when files are written.",
               shared=True):
    """``--out DIR``; ``shared`` folders of results also come from ``GLIDECLI_OUT`` (a folder
    of another kind, the examples', only from its own ``GLIDECLI_<COMMAND>_OUT``)."""
    return click.option("--out", type=click.Path(), default=default, show_default=True,
                        envvar=f"{ENV_PREFIX}_OUT" if shared else None, show_envvar=shared,
                        metavar="DIR", help=what)


def jobs_option(f):
    return click.option("--jobs", type=click.IntRange(1, 64), default=None,
                        envvar=f"{ENV_PREFIX}_JOBS", show_envvar=True, metavar="N",
                        help="Worker processes (default: the number of cores).")(f)


def image_options(default_dpi=150):
    def decorate(f):
        f = click.option("--dpi", type=click.IntRange(20, 1200), default=default_dpi,
                         show_default=True, help="Resolution of PNG images.")(f)
        return click.option("--format", type=click.Choice(IMAGE_FORMATS), multiple=True,
                            help="Image format; repeat for several (--format png --format "
                                 "svg).  Default: png.  Only the formats named are written.")(f)
    return decorate


def table_format_option(formats, what="Format of the table on standard output."):
    def decorate(f):
        return click.option("--format", type=click.Choice(formats), default=formats[0],
                            show_default=True, help=what)(f)
    return decorate


def force_option(f):
    return click.option("--force", is_flag=True,
                        help="Rebuild everything, even what is up to date.")(f)


def _set_quiet(ctx, param, value):
    if value:
        ctx.ensure_object(Console).quiet = True


def _set_verbose(ctx, param, value):
    if value:
        ctx.ensure_object(Console).verbose = True


def verbosity_options(verbose=True):
    """``-q/--quiet`` (only errors on stderr) and, where files are written, ``-v/--verbose``
    (list each file written); they set the :class:`Console`."""
    def decorate(f):
        if verbose:
            f = click.option("-v", "--verbose", is_flag=True, expose_value=False,
                             callback=_set_verbose, help="List every file written.")(f)
        return click.option("-q", "--quiet", is_flag=True, expose_value=False,
                            callback=_set_quiet,
                            help="Print nothing on stderr but errors.")(f)
    return decorate


def _jobs(jobs):
    return jobs or os.cpu_count() or 1


def _check_out(out):
    """``--out ''`` is a usage error (exit 2), before any work."""
    if out == "":
        raise Failure("--out: empty path (name an output folder, e.g. --out out)", 2)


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


def _plural(n, word):
    return f"{n} {word if n == 1 else word + 's'}"


def _guarded(action):
    """Run ``action``; turn every expected failure into a message and an exit status."""
    from .pipeline import OutputError

    try:
        return action()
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
        # an integration can only have failed if the integrator was imported: importing it
        # here first would cost every command numpy (a run with nothing to do needs none)
        integrate = sys.modules.get("glidecli.motion.integrate")
        if integrate is not None and isinstance(err, integrate.IntegrationError):
            raise Failure(f"numerical integration failed: {err}", 1) from None
        raise


def _options(format=(), dpi=150, overlay=False, jobs=None, force=False):
    """The :class:`RunOptions` of a command's options (no --format: PNG; no --jobs: every
    core)."""
    return RunOptions(formats=tuple(format) or ("png",), dpi=dpi, overlay=overlay,
                      jobs=_jobs(jobs), force=force)


def _produce(console, spec, numbers, out, options):
    from .pipeline import check_output_path, produce

    _check_out(out)
    check_output_path(out)
    progress = console.progress()
    try:
        outcome = produce(spec, numbers, out, options, progress=progress)
    finally:
        progress.close()
    console.written(outcome.written)
    for note in outcome.notes:
        console.note(note)
    n = len(outcome.rebuilt) + len(outcome.up_to_date)
    console.summary(f"{_plural(n, 'figure')}: {len(outcome.rebuilt)} rebuilt, "
                    f"{len(outcome.up_to_date)} up to date -> {out}{os.sep} in "
                    f"{console.elapsed():.1f} s")
    return outcome


# --------------------------------------------------------------------------- the group
class Group(click.Group):
    """click's Group, with a closed standard output turned into :class:`ClosedPipe` (click's
    own main would print nothing but exit 1)."""

    def list_commands(self, ctx):
        return list(self.commands)        # in the order of the work, not alphabetical

    def make_context(self, *args, **kwargs):
        try:
            return super().make_context(*args, **kwargs)
        except BrokenPipeError:
            raise ClosedPipe() from None

    def invoke(self, ctx):
        try:
            return super().invoke(ctx)
        except BrokenPipeError:
            raise ClosedPipe() from None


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
def cli(ctx, debug):
    """Reproduce and check the figures of A. Miele (1960), Analytical Theory of the Flight
    Paths of a Glider over a Flat Earth."""
    ctx.ensure_object(Console)
    if debug:
        os.environ[f"{ENV_PREFIX}_DEBUG"] = "1"


# --------------------------------------------------------------------------- commands
@cli.command("list", short_help="The figures the spec declares.")
@spec_option
def list_cmd(spec):
    """List the figures the spec declares: number, section, equations and caption."""
    loaded = _load(spec)
    width = _width(sys.stdout)
    for n, fig in loaded.figures.items():
        say(_fit(_one_line(f"{n:2d}  Sec. {fig.section:<4}  {fig.caption}"), width, "  "))
        say(_fit("    " + _one_line(fig.equations), width, "      "))


@cli.command("columns", short_help="The data dictionary: each CSV column, unit, meaning.")
@click.argument("numbers", nargs=-1, type=FigureNumber())
@spec_option
@table_format_option(("text", "markdown"), "Format of the dictionary on standard output.")
def columns_cmd(numbers, spec, format):
    """The data dictionary: every CSV column of figures NUMBERS (all when none), its unit and
    meaning."""
    from .datadict import render

    loaded = _load(spec)
    numbers = _numbers(loaded, numbers)
    say(_guarded(lambda: render(numbers, format, width=_width(sys.stdout))), nl=False)


@cli.command("fig", short_help="Write figures N... (CSV and images).")
@click.argument("numbers", nargs=-1, required=True, type=FigureNumber())
@out_option()
@spec_option
@image_options()
@click.option("--overlay", is_flag=True,
              help="Draw the numerical solution of the full equations as thin dashed lines "
                   "and write it to DIR/figNN-overlay.csv.")
@force_option
@verbosity_options()
@pass_console
def fig_cmd(console, numbers, out, spec, format, dpi, overlay, force):
    """Write DIR/figNN.csv and DIR/figNN.png (or the --format images) for figures NUMBERS."""
    loaded = _load(spec)
    numbers = _numbers(loaded, numbers)
    _guarded(lambda: _produce(console, loaded, numbers, out,
                              _options(format, dpi, overlay, 1, force)))


@cli.command("all", short_help="Write every declared figure (only what changed).")
@out_option()
@spec_option
@jobs_option
@image_options()
@force_option
@verbosity_options()
@pass_console
def all_cmd(console, out, spec, jobs, format, dpi, force):
    """Write every figure that the spec declares (only what changed since the last run)."""
    loaded = _load(spec)
    _guarded(lambda: _produce(console, loaded, list(loaded.figures), out,
                              _options(format, dpi, False, jobs, force)))


@cli.command("verify", short_help="Check every closed form against numerical integrations.")
@click.argument("numbers", nargs=-1, type=FigureNumber())
@out_option()
@spec_option
@jobs_option
@table_format_option(TABLE_FORMATS, "Format of the table on standard output (text: fitted to "
                     "the terminal, one line per check when not on a terminal).")
@force_option
@verbosity_options()
@pass_console
def verify_cmd(console, numbers, out, spec, jobs, format, force):
    """Check each figure's closed forms against numerical integrations (all when no NUMBERS):
    verification against the same simplified model, validation against the full equations.
    Prints a table and writes DIR/verify.csv; exit 1 if any verification exceeds 1e-7 or an
    integration fails."""
    loaded = _load(spec)
    numbers = _numbers(loaded, numbers)

    def action():
        from .checks import VERIFICATION_LIMIT, failures
        from .pipeline import check_output_path, verify_cached
        from .writers import verify_table

        _check_out(out)
        check_output_path(out)
        progress = console.progress()
        try:
            checks, outcome = verify_cached(loaded, numbers, out,
                                            _options(jobs=jobs, force=force), progress=progress)
        finally:
            progress.close()
        say(verify_table.render(checks, format, width=_width(sys.stdout)), nl=False)
        console.written(outcome.written)
        console.summary(f"{_plural(len(checks), 'check')} of {_plural(len(numbers), 'figure')}: "
                        f"{len(outcome.rebuilt)} computed, {len(outcome.up_to_date)} up to date "
                        f"-> {os.path.join(out, 'verify.csv')} in {console.elapsed():.1f} s")
        bad = failures(checks)
        if bad:
            raise Failure(f"{len(bad)} verification(s) above {VERIFICATION_LIMIT:g} or failed: "
                          + ", ".join(f"fig {c.figure} {c.curve}" for c in bad[:5]), 1)

    _guarded(action)


@cli.command("claims", short_help="Test each quantitative claim of the report.")
@spec_option
@table_format_option(TABLE_FORMATS, "Format of the claims on standard output.")
@verbosity_options(verbose=False)
@pass_console
def claims_cmd(console, spec, format):
    """Every quantitative statement of the report, with the computed number and a verdict."""
    from .statements import all_claims, evaluate_all, render

    loaded = _load(spec)

    def action():
        progress = console.progress()
        progress.phase("claims", len(all_claims()))
        skipped: list[Claim] = []
        try:
            results = evaluate_all(loaded, on_done=progress.step, skipped=skipped)
        finally:
            progress.close()
        say(render(results, format, width=_width(sys.stdout)), nl=False)
        more = (f" ({len(skipped)} skipped: their figures are not in the spec: "
                + ", ".join(c.key for c in skipped) + ")") if skipped else ""
        console.summary(f"{_plural(len(results), 'claim')} evaluated in "
                        f"{console.elapsed():.1f} s{more}")

    _guarded(action)


@cli.command("report", short_help="Write report.html and report.pdf.")
@out_option()
@spec_option
@jobs_option
@force_option
@verbosity_options()
@pass_console
def report_cmd(console, out, spec, jobs, force):
    """Write DIR/report.html (one self-contained page: every figure with its caption,
    equations and CSV, the errata, the verify and claims tables, the flat-Earth validity map)
    and DIR/report.pdf.  Verification failures do not stop the report: it shows them."""
    loaded = _load(spec)

    def action():
        from .pipeline import check_output_path
        from .report import report_cached

        _check_out(out)
        check_output_path(out)
        progress = console.progress()
        try:
            written, rebuilt = report_cached(loaded, out, _options(jobs=jobs, force=force),
                                             progress=progress)
        finally:
            progress.close()
        console.written(written)
        state = "rebuilt" if rebuilt else "up to date"
        console.summary(f"report: {state} -> {os.path.join(out, 'report.html')} and report.pdf "
                        f"in {console.elapsed():.1f} s")

    _guarded(action)


@cli.command("simulate", short_help="Fly your own vehicle; or the flat-Earth validity map.")
@click.argument("case_files", nargs=-1, type=click.Path(dir_okay=True), metavar="[CASE.yaml]...")
@out_option()
@image_options(default_dpi=120)
@click.option("--summary", type=click.Choice(("text", "markdown", "csv", "json")), default="text",
              show_default=True, help="Format of the summary table on standard output.")
@click.option("--map", "validity", is_flag=True,
              help="Instead of case files: the flat-Earth validity map "
                   "(DIR/flat-earth-validity.csv and an image).")
@click.option("--corridor", is_flag=True,
              help="Also search each case's entry corridor (DIR/CASE-corridor.csv and an "
                   "image): the entry angles between skipping out and exceeding --max-load.")
@click.option("--max-load", type=click.FloatRange(0, 1000, min_open=True), default=None,
              metavar="N", help="The corridor's largest peak load factor, in g (implies "
                                "--corridor; a case file's corridor block may give it).")
@jobs_option
@verbosity_options()
@pass_console
def simulate_cmd(console, case_files, out, format, dpi, summary, validity, corridor, max_load,
                 jobs):
    """Simulate your own vehicle (each CASE.yaml; several at once: glidecli simulate
    examples/*.yaml) over a flat and a spherical Earth, beside the report's closed forms; or,
    with --map, the flat-Earth validity map.  Every case is checked and run before any file
    is written."""
    def action():
        from .pipeline import check_output_path, write_files
        from .simulation.batch import run_cases, run_map

        if validity and case_files:
            raise Failure("give either CASE.yaml files or --map, not both", 2)
        if not validity and not case_files:
            raise Failure("missing CASE.yaml (or --map for the flat-Earth validity map)", 2)
        if corridor and max_load is None:
            raise Failure("--corridor needs --max-load N (the largest peak load factor, in g)",
                          2)
        if validity and max_load is not None:
            raise Failure("--corridor and --max-load go with case files, not --map", 2)
        _check_out(out)
        check_output_path(out)
        formats = format or ("png",)
        progress = console.progress()
        try:
            if validity:
                files, text = run_map(formats, dpi, summary, _jobs(jobs), progress)
            else:
                files, text = run_cases(case_files, formats, dpi, summary, progress,
                                        max_load=max_load)
        finally:
            progress.close()
        written, unchanged = write_files(out, files)
        say(text, nl=False)
        console.written(written)
        what = "flat-Earth validity map" if validity else _plural(len(case_files), "case")
        console.summary(f"{what}: {len(written)} written, {len(unchanged)} unchanged -> "
                        f"{out}{os.sep} in {console.elapsed():.1f} s")

    _guarded(action)


@cli.command("montecarlo", short_help="Run a case under its dispersions: statistics, "
             "probabilities.")
@click.argument("case_file", type=click.Path(dir_okay=True), metavar="CASE.yaml")
@click.option("--samples", type=click.IntRange(1, 1_000_000), default=None, metavar="N",
              help="Samples 0 (the nominal case) to N-1 (default: the case's montecarlo block, "
                   "else 200); with --sweep, per grid point (default 1).")
@click.option("--seed", type=click.IntRange(0, 2 ** 63 - 1), default=None, metavar="S",
              help="The seed of the draws (default: the montecarlo block's, else 0).")
@click.option("--batch", type=click.IntRange(1, 100_000), default=None, metavar="N",
              help="Samples per task (default: about four tasks per worker, at most 100); "
                   "the results do not depend on it.")
@click.option("--sweep", default=None, metavar="KEY=START:STOP:STEP",
              help="A grid of one case-file key (e.g. entry.flight_path_angle_deg=-8:-5:0.05): "
                   "at each point --samples draws of the other keys (default 1: the nominal "
                   "case), and DIR/CASE-mc-sweep.csv: each point's probabilities.")
@click.option("--scheduler", default=None, metavar="dask-local|tcp://HOST:PORT",
              help="Run on Dask (pip install 'glidecli[dask]'): a LocalCluster of --jobs "
                   "workers, or a running scheduler.  Default: the local process pool.")
@click.option("--scheduler-file", type=click.Path(dir_okay=False), default=None, metavar="F",
              help="Run on the Dask scheduler that wrote F (dask scheduler --scheduler-file F).")
@out_option()
@image_options(default_dpi=120)
@click.option("--summary", type=click.Choice(("text", "markdown", "csv", "json")), default="text",
              show_default=True, help="Format of the summary on standard output.")
@jobs_option
@verbosity_options()
@pass_console
def montecarlo_cmd(console, case_file, samples, seed, batch, sweep, scheduler, scheduler_file,
                   out, format, dpi, summary, jobs):
    """Run CASE.yaml under the dispersions of its dispersions: block, each sample through the
    code of glidecli simulate (flat, spherical, closed form): DIR/CASE-mc.csv (one row per
    sample and model), DIR/CASE-mc-summary.csv (statistics), DIR/CASE-mc-probabilities.csv
    (captured, within the limits, with 95% Wilson intervals) and DIR/CASE-mc.png.  Every
    sample is drawn and checked before any run; nothing is written unless all succeed."""
    def action():
        from .pipeline import check_output_path, write_files
        from .simulation.dispersions import load_plan
        from .simulation.engines import SchedulerError, check_scheduler, execute
        from .simulation.mc_files import outputs
        from .simulation.montecarlo import summary_text

        try:
            check_scheduler(scheduler)
        except ValueError as err:
            raise Failure(f"--scheduler: {err}", 2) from None
        if scheduler is not None and scheduler_file is not None:
            raise Failure("give --scheduler or --scheduler-file, not both", 2)
        _check_out(out)
        check_output_path(out)
        plan = load_plan(case_file)
        runs = samples
        if sweep is not None:
            from .simulation.dispersions import sweep_plan

            try:
                plan = sweep_plan(plan, sweep, samples or 1)
            except ValueError as err:
                raise Failure(f"--sweep: {err}", 2) from None
            runs = None
        progress = console.progress()
        try:
            outcome = execute(plan, runs, seed, batch, _jobs(jobs), scheduler,
                              scheduler_file, progress)
        except SchedulerError as err:
            raise Failure(str(err), 1) from None
        finally:
            progress.close()
        stem = os.path.splitext(os.path.basename(os.fspath(case_file)))[0]
        files = outputs(outcome, stem, format or ("png",), dpi)
        written, unchanged = write_files(out, files)
        say(summary_text(outcome, summary), nl=False)
        console.written(written)
        from .simulation.montecarlo import failures

        console.summary(f"{_plural(outcome.samples, 'sample')} ({outcome.engine}), "
                        f"{_plural(failures(outcome), 'failed run')}: {len(written)} written, "
                        f"{len(unchanged)} unchanged -> {out}{os.sep} in "
                        f"{console.elapsed():.1f} s")

    _guarded(action)


@cli.command("examples", short_help="Write the example case files and scripts.")
@out_option(default="examples", what="Folder for the example case files and scripts.",
            shared=False)
@force_option
@verbosity_options()
@pass_console
def examples_cmd(console, out, force):
    """Write the examples shipped with the package into DIR: the case files of glidecli
    simulate (run them with: glidecli simulate DIR/*.yaml) and the scripts of the Python API
    (python DIR/replot_fig19.py).  A file of DIR that differs from its example is kept unless
    --force."""
    from .pipeline import check_output_path, write_files
    from .resources import example_files

    def action():
        _check_out(out)
        check_output_path(out)
        files = example_files()
        if not force:
            edited = [name for name, data in files.items()
                      if _differs(os.path.join(out, name), data)]
            if edited:
                raise Failure(f"{out}: {', '.join(edited)} would be overwritten (they differ "
                              "from the shipped examples); --force overwrites them", 1)
        written, unchanged = write_files(out, files)
        console.written(written)
        console.summary(f"{_plural(len(files), 'example')}: {len(written)} written, "
                        f"{len(unchanged)} unchanged -> {out}{os.sep}; run them with: "
                        f"glidecli simulate {os.path.join(out, '*.yaml')}")

    _guarded(action)


def _differs(path, data):
    from .buildcache import same_bytes

    return os.path.lexists(path) and not same_bytes(path, data)


@cli.command("docs", short_help="Print a shipped document (CSV contract, ...).")
@click.argument("topic", required=False, type=click.Choice(
    ("csv", "simulate", "nomenclature", "errata")))
def docs_cmd(topic):
    """Print one of glidecli's documents (Markdown) shipped with the package: csv (the CSV
    contract and every figure's columns), simulate (the case file and the models of glidecli
    simulate), nomenclature (the report's symbols), errata (the corrected equations).  Without
    TOPIC: the list, and where the HTML documentation site is."""
    from .resources import DOCUMENTS, document_text, html_documentation

    if topic is None:
        width = max(len(name) for name in DOCUMENTS)
        for name, (_, what) in DOCUMENTS.items():
            say(f"{name:<{width}}  {what}")
        say(f"\n{html_documentation()}")
        return
    say(document_text(topic), nl=False)


# --------------------------------------------------------------------------- entry point
def _quiet_warnings():
    if os.environ.get(f"{ENV_PREFIX}_DEBUG", "") in ("", "0"):
        import warnings

        # numpy's floating-point warnings and library deprecations are not the user's business:
        # a value that matters is checked and reported at its spec key instead
        warnings.simplefilter("ignore")


def _pipe_closed():
    """A reader went away while click itself was printing (help, completion): as :func:`say`,
    drop the rest; not an error."""
    _drop(sys.stdout)
    _drop(sys.stderr)
    return 0


def _report(text):
    say(text, err=True)


def main(argv=None):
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
            _flush_stdout()
            status = result if isinstance(result, int) else 0
        except (ClosedPipe, BrokenPipeError):
            status = _pipe_closed()
        except StreamTrouble:
            status = 1
        except click.exceptions.UsageError as err:
            if isinstance(err, click.BadParameter):
                _name_the_source(err)
            if type(err).__name__ == "NoArgsIsHelpError":       # bare `glidecli`: the help
                err.show()
            else:
                path = err.ctx.command_path if err.ctx else "glidecli"
                _report(f"glidecli: error: {_one_line(err.format_message())} "
                        f"(see '{path} --help')")
            status = err.exit_code
        except click.ClickException as err:
            _report(f"glidecli: error: {_one_line(err.format_message())}")
            status = err.exit_code
        except click.exceptions.Abort:      # end of input at a prompt (click's own)
            _report("glidecli: interrupted")
            status = 130
        except Stop as stop:
            _report(f"glidecli: {stop.message}")
            status = stop.status
        except Exception as err:  # a bug: one line and status 1, or the traceback when debugging
            if os.environ.get(f"{ENV_PREFIX}_DEBUG", "") not in ("", "0"):
                raise
            _report(f"glidecli: internal error: {type(err).__name__}: {_one_line(err)} "
                    "(run with GLIDECLI_DEBUG=1 for the traceback)")
            status = 1
    except (ClosedPipe, BrokenPipeError):     # stderr itself is closed
        status = _pipe_closed()
    except Stop as stop:                      # a signal while a message was printed
        status = stop.status
    except StreamTrouble:
        status = 1
    sys.exit(status)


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


def _flush_stdout():
    try:
        sys.stdout.flush()
    except BrokenPipeError:
        _drop(sys.stdout)
    except OSError as trouble:
        _drop(sys.stdout)
        raise Failure(f"cannot write to standard output: {_reason(trouble)}", 1) from None
