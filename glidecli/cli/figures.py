"""The commands of the report's figures: ``list``, ``columns``, ``fig``, ``all``, ``verify``,
``claims`` and ``report``.  Each is :func:`.common.guarded`; the numerical modules are
imported inside them, so ``glidecli --help`` stays instant."""
from __future__ import annotations

import os
import sys
from typing import TYPE_CHECKING

import click

from ..options import RunOptions
from .common import figure_numbers, guarded, load, plural, run_options, working
from .console import Console, Failure, fit, flush_stdout, one_line, pass_console, say
from .console import terminal_width as width_of
from .group import cli
from .options import (
    TABLE_FORMATS,
    FigureNumber,
    force_option,
    image_options,
    jobs_option,
    out_option,
    spec_option,
    table_format_option,
    verbosity_options,
)

if TYPE_CHECKING:
    from ..pipeline import Outcome
    from ..results import Check
    from ..spec import Spec
    from ..statements import Claim


@cli.command("list", short_help="The figures the spec declares.")
@spec_option
@guarded
def list_cmd(spec: str | None) -> None:
    """List the figures the spec declares: number, section, equations and caption."""
    loaded = load(spec)
    width = width_of(sys.stdout)
    for n, fig in loaded.figures.items():
        say(fit(one_line(f"{n:2d}  Sec. {fig.section:<4}  {fig.caption}"), width, "  "))
        say(fit("    " + one_line(fig.equations), width, "      "))


@cli.command("columns", short_help="The data dictionary: each CSV column, unit, meaning.")
@click.argument("numbers", nargs=-1, type=FigureNumber())
@spec_option
@table_format_option(("text", "markdown"), "Format of the dictionary on standard output.")
@guarded
def columns_cmd(numbers: tuple[int, ...], spec: str | None, format: str) -> None:
    """The data dictionary: every CSV column of figures NUMBERS (all when none), its unit and
    meaning."""
    from ..datadict import render

    loaded = load(spec)
    say(render(figure_numbers(loaded, numbers), format, width=width_of(sys.stdout)), nl=False)


def produce_figures(console: Console, spec: Spec, numbers: list[int], out: str,
                    options: RunOptions) -> Outcome:
    """Write the figures ``numbers`` of ``spec`` into ``out`` (only what changed) and say so."""
    from ..pipeline import produce

    with working(console, out) as progress:
        outcome = produce(spec, numbers, out, options, progress=progress,
                          announce=console.announcer(progress))
    for note in outcome.notes:
        console.note(note)
    n = len(outcome.rebuilt) + len(outcome.up_to_date)
    console.summary(f"{plural(n, 'figure')}: {len(outcome.rebuilt)} rebuilt, "
                    f"{len(outcome.up_to_date)} up to date -> {out}{os.sep} in "
                    f"{console.elapsed():.1f} s")
    return outcome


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
@guarded
def fig_cmd(console: Console, numbers: tuple[int, ...], out: str, spec: str | None,
            format: tuple[str, ...], dpi: int, overlay: bool, force: bool) -> None:
    """Write DIR/figNN.csv and DIR/figNN.png (or the --format images) for figures NUMBERS."""
    loaded = load(spec)
    produce_figures(console, loaded, figure_numbers(loaded, numbers), out,
                    run_options(format, dpi, overlay, 1, force))


@cli.command("all", short_help="Write every declared figure (only what changed).")
@out_option()
@spec_option
@jobs_option
@image_options()
@force_option
@verbosity_options()
@pass_console
@guarded
def all_cmd(console: Console, out: str, spec: str | None, jobs: int | None,
            format: tuple[str, ...], dpi: int, force: bool) -> None:
    """Write every figure that the spec declares (only what changed since the last run)."""
    loaded = load(spec)
    produce_figures(console, loaded, list(loaded.figures), out,
                    run_options(format, dpi, False, jobs, force))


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
@guarded
def verify_cmd(console: Console, numbers: tuple[int, ...], out: str, spec: str | None,
               jobs: int | None, format: str, force: bool) -> None:
    """Check each figure's closed forms against numerical integrations (all when no NUMBERS):
    verification against the same simplified model, validation against the full equations.
    Prints a table and writes DIR/verify.csv; exit 1 if any verification exceeds 1e-7 or an
    integration fails."""
    loaded = load(spec)
    chosen = figure_numbers(loaded, numbers)
    from ..checks import VERIFICATION_LIMIT, failures
    from ..pipeline import verify_cached
    from ..writers import verify_table

    with working(console, out) as progress:
        def show(checks: list[Check]) -> None:   # before verify.csv is written: a standard
            progress.close()                     # output that cannot take the table fails
            say(verify_table.render(checks, format, width=width_of(sys.stdout)), nl=False)
            flush_stdout()                       # the run first

        checks, outcome = verify_cached(loaded, chosen, out, run_options(jobs=jobs, force=force),
                                        progress=progress, before_write=show,
                                        announce=console.announcer(progress))
    console.summary(f"{plural(len(checks), 'check')} of {plural(len(chosen), 'figure')}: "
                    f"{len(outcome.rebuilt)} computed, {len(outcome.up_to_date)} up to date "
                    f"-> {os.path.join(out, 'verify.csv')} in {console.elapsed():.1f} s")
    bad = failures(checks)
    if bad:
        raise Failure(f"{len(bad)} verification(s) above {VERIFICATION_LIMIT:g} or failed: "
                      + ", ".join(f"fig {c.figure} {c.curve}" for c in bad[:5]), 1)


@cli.command("claims", short_help="Test each quantitative claim of the report.")
@spec_option
@table_format_option(TABLE_FORMATS, "Format of the claims on standard output.")
@verbosity_options(verbose=False)
@pass_console
@guarded
def claims_cmd(console: Console, spec: str | None, format: str) -> None:
    """Every quantitative statement of the report, with the computed number and a verdict."""
    from ..statements import all_claims, evaluate_all, render

    loaded = load(spec)
    skipped: list[Claim] = []
    with working(console) as progress:
        progress.phase("claims", len(all_claims()))
        results = evaluate_all(loaded, on_done=progress.step, skipped=skipped)
    say(render(results, format, width=width_of(sys.stdout)), nl=False)
    more = (f" ({len(skipped)} skipped: their figures are not in the spec: "
            + ", ".join(c.key for c in skipped) + ")") if skipped else ""
    console.summary(f"{plural(len(results), 'claim')} evaluated in "
                    f"{console.elapsed():.1f} s{more}")


@cli.command("report", short_help="Write report.html and report.pdf.")
@out_option()
@spec_option
@jobs_option
@force_option
@verbosity_options()
@pass_console
@guarded
def report_cmd(console: Console, out: str, spec: str | None, jobs: int | None,
               force: bool) -> None:
    """Write DIR/report.html (one self-contained page: every figure with its caption,
    equations and CSV, the errata, the verify and claims tables, the flat-Earth and
    second-order validity maps) and DIR/report.pdf.  Verification failures do not stop the
    report: it shows them."""
    loaded = load(spec)
    from ..report import report_cached

    with working(console, out) as progress:
        _, rebuilt = report_cached(loaded, out, run_options(jobs=jobs, force=force),
                                   progress=progress, announce=console.announcer(progress))
    state = "rebuilt" if rebuilt else "up to date"
    console.summary(f"report: {state} -> {os.path.join(out, 'report.html')} and report.pdf "
                    f"in {console.elapsed():.1f} s")
