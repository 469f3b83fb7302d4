"""The commands beyond the report's figures: ``simulate`` (a user's own vehicle, its entry
corridor, or the flat-Earth validity map), ``examples`` (the shipped case files and scripts)
and ``docs`` (the shipped documents)."""
from __future__ import annotations

import os
import sys

import click

from .. import SIMULATE_DPI
from .common import guarded, jobs_or_cores, plural, working
from .console import Console, Failure, fit, flush_stdout, pass_console, say
from .console import terminal_width as width_of
from .group import cli
from .options import (
    FiniteFloatRange,
    force_option,
    image_options,
    jobs_option,
    out_option,
    verbosity_options,
)


@cli.command("simulate", short_help="Fly your own vehicle; or the flat-Earth validity map.")
@click.argument("case_files", nargs=-1, type=click.Path(dir_okay=True), metavar="[CASE.yaml]...")
@out_option()
@image_options(default_dpi=SIMULATE_DPI)
@click.option("--summary", type=click.Choice(("text", "markdown", "csv", "json")), default="text",
              show_default=True, help="Format of the summary table on standard output.")
@click.option("--map", "validity", is_flag=True,
              help="Instead of case files: the flat-Earth validity map "
                   "(DIR/flat-earth-validity.csv and an image) and the second-order "
                   "theory's (DIR/second-order-validity.csv and an image).")
@click.option("--corridor", is_flag=True,
              help="Also search each case's entry corridor (DIR/CASE-corridor.csv and an "
                   "image): the entry angles between skipping out and exceeding --max-load.")
@click.option("--max-load", type=FiniteFloatRange(0, 1000, min_open=True), default=None,
              metavar="N", help="The corridor's largest peak load factor, in g (implies "
                                "--corridor; a case file's corridor block may give it).")
@jobs_option
@verbosity_options()
@pass_console
@guarded
def simulate_cmd(console: Console, case_files: tuple[str, ...], out: str,
                 format: tuple[str, ...], dpi: int, summary: str, validity: bool,
                 corridor: bool, max_load: float | None, jobs: int | None) -> None:
    """Simulate your own vehicle (each CASE.yaml; several at once: glidecli simulate
    examples/*.yaml) over a flat and a spherical Earth, beside the report's closed forms; or,
    with --map, the flat-Earth validity map and the second-order theory's.  Every case is
    checked and run before any file is written."""
    from ..pipeline import write_files
    from ..simulation.batch import run_cases, run_map

    if validity and case_files:
        raise Failure("give either CASE.yaml files or --map, not both", 2)
    if not validity and not case_files:
        raise Failure("missing CASE.yaml (or --map for the flat-Earth validity map)", 2)
    if corridor and max_load is None:
        raise Failure("--corridor needs --max-load N (the largest peak load factor, in g)", 2)
    if validity and max_load is not None:
        raise Failure("--corridor and --max-load go with case files, not --map", 2)
    formats = format or ("png",)
    with working(console, out) as progress:
        if validity:
            files, text = run_map(formats, dpi, summary, jobs_or_cores(jobs), progress)
        else:
            files, text = run_cases(case_files, formats, dpi, summary, progress,
                                    max_load=max_load, width=width_of(sys.stdout))
    say(text, nl=False)       # printed (and flushed) first: a standard output that cannot
    flush_stdout()            # be written fails the run before any file changes
    written, unchanged = write_files(out, files, console.announcer())
    what = "flat-Earth validity map" if validity else plural(len(case_files), "case")
    console.summary(f"{what}: {len(written)} written, {len(unchanged)} unchanged -> "
                    f"{out}{os.sep} in {console.elapsed():.1f} s")


@cli.command("examples", short_help="Write the example case files and scripts.")
@out_option(default="examples", what="Folder for the example case files and scripts.",
            shared=False)
@force_option
@verbosity_options()
@pass_console
@guarded
def examples_cmd(console: Console, out: str, force: bool) -> None:
    """Write the examples shipped with the package into DIR: the case files of glidecli
    simulate (run them with: glidecli simulate DIR/*.yaml) and the scripts of the Python API
    (python DIR/replot_fig19.py).  A file of DIR that differs from its example is kept unless
    --force."""
    from ..pipeline import write_files
    from ..resources import example_files

    with working(console, out, shown=False):
        files = example_files()
        if not force:
            edited = [name for name, data in files.items()
                      if _differs(os.path.join(out, name), data)]
            if edited:
                raise Failure(f"{out}: {', '.join(edited)} would be overwritten (they differ "
                              "from the shipped examples); --force overwrites them", 1)
        written, unchanged = write_files(out, files, console.announcer())
    console.summary(f"{plural(len(files), 'example')}: {len(written)} written, "
                    f"{len(unchanged)} unchanged -> {out}{os.sep}; run them with: "
                    f"glidecli simulate {os.path.join(out, '*.yaml')}")


def _differs(path: str, data: bytes) -> bool:
    from ..buildcache import same_bytes

    return os.path.lexists(path) and not same_bytes(path, data)


@cli.command("docs", short_help="Print a shipped document (CSV contract, ...).")
@click.argument("topic", required=False, type=click.Choice(
    ("csv", "simulate", "nomenclature", "errata")))
@guarded
def docs_cmd(topic: str | None) -> None:
    """Print one of glidecli's documents (Markdown) shipped with the package: csv (the CSV
    contract and every figure's columns), simulate (the case file and the models of glidecli
    simulate), nomenclature (the report's symbols), errata (the corrected equations).  Without
    TOPIC: the list, and where the HTML documentation site is."""
    from ..resources import DOCUMENTS, document_text, html_documentation

    if topic is None:
        width = max(len(name) for name in DOCUMENTS)
        columns = width_of(sys.stdout)
        for name, (_, what) in DOCUMENTS.items():
            say(fit(f"{name:<{width}}  {what}", columns, " " * (width + 2)))
        say("\n" + fit(html_documentation(), columns))
        return
    say(document_text(topic), nl=False)
