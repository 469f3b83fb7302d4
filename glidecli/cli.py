"""The command line: a thin layer over the spec, the pipeline and the writers.

Exit status: 0 success, 2 usage error or invalid spec, 1 any other failure; every failure
prints one line on stderr that says what and where, never a traceback.  Numerical and plotting
modules are imported inside the commands, so ``glidecli --help`` stays instant.
"""
from __future__ import annotations

import os
import sys

import click

from . import __version__
from .spec import SpecError, load_spec

FORMATS = ("png", "svg", "pdf")


class Failure(Exception):
    """A failure with an exit status and a one-line message."""

    def __init__(self, message, status=1):
        super().__init__(message)
        self.status = status


def _one_line(err):
    """An error message on one line (YAML and matplotlib messages may span several)."""
    return " ".join(str(err).split())


def _load(spec_path):
    try:
        return load_spec(spec_path)
    except SpecError as err:
        raise Failure(str(err), 2) from None


def _numbers(spec, numbers):
    """Figure numbers from the command line, checked against the report and the spec."""
    for n in numbers:
        if not 1 <= n <= 31:
            raise Failure(f"figure {n} does not exist (the report has Figs. 1-31)", 2)
    for n in numbers:
        if n not in spec.figures:
            known = ", ".join(str(k) for k in spec.figures)
            raise Failure(f"{spec.file}: figure {n} is not declared in the spec (declared: {known})", 2)
    return list(dict.fromkeys(numbers))


def _run_guarded(action):
    """Run ``action``; turn every expected failure into a message and an exit status."""
    from .pipeline import OutputError

    try:
        return action()
    except Failure:
        raise
    except SpecError as err:
        raise Failure(str(err), 2) from None
    except OutputError as err:
        raise Failure(str(err), 1) from None
    except OSError as err:
        where = f"{err.filename}: " if err.filename else ""
        raise Failure(f"{where}{err.strerror or err}", 1) from None


spec_option = click.option("--spec", "spec_path", type=click.Path(dir_okay=True), default=None,
                           help="Spec file (default: the figures.yaml shipped with glidecli).")
out_option = click.option("--out", "out", type=click.Path(), default="out", show_default=True,
                          help="Output folder, created if missing.")


@click.group(context_settings={"help_option_names": ["-h", "--help"]})
@click.version_option(__version__, prog_name="glidecli")
def cli():
    """Reproduce and check the figures of A. Miele (1960), Analytical Theory of the Flight
    Paths of a Glider over a Flat Earth."""


@cli.command("list")
@spec_option
def list_cmd(spec_path):
    """List the figures the spec declares: number, section, equations and caption."""
    spec = _load(spec_path)
    for n, fig in spec.figures.items():
        click.echo(f"{n:2d}  Sec. {fig.section:<4}  {fig.caption}")
        click.echo(f"    {fig.equations}")


def _render_all(spec, numbers, formats, dpi, jobs, overlay=False, progress=True):
    """Render figures (in worker processes when jobs > 1), in memory; returns Rendered items."""
    from .pipeline import parallel_map, render_figure, validate_all

    validate_all(spec, numbers)
    items = [(spec, n, formats, dpi, overlay) for n in numbers]
    if not progress:
        return parallel_map(render_figure, items, jobs)
    if sys.stderr.isatty():
        with click.progressbar(length=len(items), label="figures", file=sys.stderr) as bar:
            return parallel_map(render_figure, items, jobs, on_done=lambda item: bar.update(1))
    return parallel_map(render_figure, items, jobs,
                        on_done=lambda item: click.echo(f"fig{item[1]:02d}: computed", err=True))


def _write(out, rendered):
    from .pipeline import write_rendered

    for path in write_rendered(out, rendered):
        click.echo(path)
    for item in rendered:
        for note in item.notes:
            click.echo(f"glidecli: note: {note}", err=True)


@cli.command("fig")
@click.argument("numbers", nargs=-1, required=True, type=int)
@out_option
@spec_option
@click.option("--format", "formats", type=click.Choice(FORMATS), multiple=True,
              help="Image format(s); repeat for several.  Default: png.")
@click.option("--dpi", type=click.IntRange(20, 1200), default=150, show_default=True)
@click.option("--overlay", is_flag=True,
              help="Draw the numerical solution of the full equations as thin dashed lines.")
def fig_cmd(numbers, out, spec_path, formats, dpi, overlay):
    """Write DIR/figNN.csv and DIR/figNN.png (and other formats) for figures NUMBERS."""
    from .pipeline import check_output_dir, validate_all

    spec = _load(spec_path)
    numbers = _numbers(spec, numbers)

    def action():
        validate_all(spec, numbers)   # an invalid spec must not even create the output folder
        check_output_dir(out)
        rendered = _render_all(spec, numbers, formats or ("png",), dpi, jobs=1, overlay=overlay,
                               progress=False)
        _write(out, rendered)

    _run_guarded(action)


@cli.command("all")
@out_option
@spec_option
@click.option("--jobs", type=click.IntRange(1, 64), default=None,
              help="Worker processes (default: the number of cores).")
@click.option("--format", "formats", type=click.Choice(FORMATS), multiple=True,
              help="Image format(s); repeat for several.  Default: png.")
@click.option("--dpi", type=click.IntRange(20, 1200), default=150, show_default=True)
def all_cmd(out, spec_path, jobs, formats, dpi):
    """Write every figure that the spec declares."""
    from .pipeline import check_output_dir, validate_all

    spec = _load(spec_path)
    numbers = list(spec.figures)
    jobs = jobs or os.cpu_count() or 1

    def action():
        validate_all(spec, numbers)   # an invalid spec must not even create the output folder
        check_output_dir(out)
        rendered = _render_all(spec, numbers, formats or ("png",), dpi, jobs)
        _write(out, rendered)

    _run_guarded(action)


@cli.command("verify")
@click.argument("numbers", nargs=-1, type=int)
@out_option
@spec_option
@click.option("--jobs", type=click.IntRange(1, 64), default=None,
              help="Worker processes (default: the number of cores).")
def verify_cmd(numbers, out, spec_path, jobs):
    """Check each figure's closed forms against numerical integrations (all when no NUMBERS):
    verification against the same simplified model, validation against the full equations.
    Prints a table and writes DIR/verify.csv; exit 1 if any verification exceeds 1e-7."""
    from .pipeline import check_output_dir
    from .checks import VERIFICATION_LIMIT, failures
    from .pipeline import run_verify
    from .writers.verify_table import csv_text, table_text

    spec = _load(spec_path)
    numbers = _numbers(spec, numbers) if numbers else list(spec.figures)

    def action():
        from .writers.atomic import atomic_write_text

        check_output_dir(out)
        checks = run_verify(spec, numbers, jobs or os.cpu_count() or 1)
        click.echo(table_text(checks))
        path = os.path.join(out, "verify.csv")
        atomic_write_text(path, csv_text(checks))
        click.echo(f"\n{path}: {len(checks)} checks")
        bad = failures(checks)
        if bad:
            raise Failure(f"{len(bad)} verification(s) above {VERIFICATION_LIMIT:g}: "
                          + ", ".join(f"fig {c.figure} {c.curve}" for c in bad[:5]), 1)

    _run_guarded(action)


@cli.command("claims")
@spec_option
@click.option("--format", "fmt", type=click.Choice(("text", "markdown", "csv")), default="text",
              show_default=True)
def claims_cmd(spec_path, fmt):
    """Every quantitative statement of the report, with the computed number and a verdict."""
    from .claims import evaluate_all, render

    spec = _load(spec_path)
    _run_guarded(lambda: click.echo(render(evaluate_all(spec), fmt), nl=False))


@cli.command("report")
@out_option
@spec_option
@click.option("--jobs", type=click.IntRange(1, 64), default=None,
              help="Worker processes (default: the number of cores).")
def report_cmd(out, spec_path, jobs):
    """Write DIR/report.html (one self-contained page: every figure with its caption,
    equations and CSV, the errata, the verify and claims tables) and DIR/report.pdf.
    Verification failures do not stop the report: it shows them."""
    from .pipeline import check_output_dir, validate_all

    spec = _load(spec_path)

    def action():
        from .report import build, write_report

        validate_all(spec, list(spec.figures))   # an invalid spec must not create the folder
        check_output_dir(out)
        data = build(spec, list(spec.figures), jobs or os.cpu_count() or 1,
                     log=lambda message: click.echo(message, err=True))
        for path in write_report(out, data):
            click.echo(path)

    _run_guarded(action)


def main(argv=None):
    """Entry point: run the CLI and map failures to exit statuses without a traceback."""
    try:
        cli.main(args=argv, prog_name="glidecli", standalone_mode=False)
    except Failure as err:
        click.echo(f"glidecli: error: {_one_line(err)}", err=True)
        sys.exit(err.status)
    except click.exceptions.Abort:
        click.echo("glidecli: aborted", err=True)
        sys.exit(1)
    except click.UsageError as err:
        path = err.ctx.command_path if err.ctx else "glidecli"
        click.echo(f"glidecli: error: {err.format_message()} (see '{path} --help')", err=True)
        sys.exit(2)
    except click.ClickException as err:
        click.echo(f"glidecli: error: {err.format_message()}", err=True)
        sys.exit(err.exit_code)
    except KeyboardInterrupt:
        click.echo("glidecli: interrupted", err=True)
        sys.exit(130)
    except Exception as err:  # a bug: still one line, and a non-zero status
        click.echo(f"glidecli: internal error: {type(err).__name__}: {_one_line(err)}", err=True)
        sys.exit(1)
    sys.exit(0)
