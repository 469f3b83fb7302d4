"""``glidecli montecarlo``: a case under the dispersions of its ``dispersions:`` block
(:mod:`glidecli.simulation.dispersions`), on the process pool or a Dask cluster
(:mod:`glidecli.simulation.engines`), with the files of :mod:`glidecli.simulation.mc_files`."""
from __future__ import annotations

import os

import click

from .. import SIMULATE_DPI
from .common import guarded, jobs_or_cores, plural, working
from .console import Console, Failure, flush_stdout, pass_console, say
from .group import cli
from .options import image_options, jobs_option, out_option, verbosity_options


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
@image_options(default_dpi=SIMULATE_DPI)
@click.option("--summary", type=click.Choice(("text", "markdown", "csv", "json")), default="text",
              show_default=True, help="Format of the summary on standard output.")
@jobs_option
@verbosity_options()
@pass_console
@guarded
def montecarlo_cmd(console: Console, case_file: str, samples: int | None, seed: int | None,
                   batch: int | None, sweep: str | None, scheduler: str | None,
                   scheduler_file: str | None, out: str, format: tuple[str, ...], dpi: int,
                   summary: str, jobs: int | None) -> None:
    """Run CASE.yaml under the dispersions of its dispersions: block, each sample through the
    code of glidecli simulate (flat, spherical, closed form): DIR/CASE-mc.csv (one row per
    sample and model), DIR/CASE-mc-summary.csv (statistics), DIR/CASE-mc-probabilities.csv
    (captured, within the limits, with 95% Wilson intervals) and DIR/CASE-mc.png.  Every
    sample is drawn and checked before any run; nothing is written unless all succeed."""
    from ..pipeline import write_files
    from ..simulation.dispersions import load_plan, sweep_plan
    from ..simulation.engines import SchedulerError, check_scheduler, execute
    from ..simulation.mc_files import outputs, staged_table
    from ..simulation.montecarlo import failures, summary_text

    try:
        check_scheduler(scheduler)
    except ValueError as err:
        raise Failure(f"--scheduler: {err}", 2) from None
    if scheduler is not None and scheduler_file is not None:
        raise Failure("give --scheduler or --scheduler-file, not both", 2)
    stem = os.path.splitext(os.path.basename(os.fspath(case_file)))[0]
    # the per-sample table goes to its temporary in the folder as the batches come back
    # (begun when the runs start, after every draw was checked), renamed in with the other
    # files at the end or discarded (and a folder it made removed) on any failure
    with staged_table(out, stem) as table:
        with working(console, out) as progress:
            plan = load_plan(case_file)
            runs = samples
            if sweep is not None:
                try:
                    plan = sweep_plan(plan, sweep, samples or 1)
                except ValueError as err:
                    raise Failure(f"--sweep: {err}", 2) from None
                runs = None
            if not plan.dispersions and (plan.sweep is None or plan.per_point > 1):
                console.note(f"{case_file} has no dispersions: block: every sample is the nominal "
                             "case")
            try:
                outcome = execute(plan, runs, seed, batch, jobs_or_cores(jobs), scheduler,
                                  scheduler_file, progress, sink=table)
            except SchedulerError as err:
                raise Failure(str(err), 1) from None
        files = outputs(outcome, stem, format or ("png",), dpi)
        say(summary_text(outcome, summary), nl=False)    # printed (and flushed) first, as
        flush_stdout()                                   # simulate's: before any file changes
        written, unchanged = write_files(out, files, console.announcer(), staged=[table])
    console.summary(f"{plural(outcome.samples, 'sample')} ({outcome.engine}), "
                    f"{plural(failures(outcome), 'failed run')}: {len(written)} written, "
                    f"{len(unchanged)} unchanged -> {out}{os.sep} in {console.elapsed():.1f} s")
