"""The click commands: ``simulate_command`` (``glidecli simulate FILE.yaml``) and its
``--map`` mode, the flat-Earth validity map (also as ``map_command``).

Exit status 2 for a bad case file or bad options (:class:`CaseFileError`), 1 for a run that
fails (:class:`SimulationFailure`), 0 otherwise.  Every output is computed before the first is
written, and each is written atomically: nothing is written on error.
"""
from __future__ import annotations

import os

import click

from ..spec import SpecError

FORMATS = ("png", "svg", "pdf")
SUMMARIES = ("text", "markdown", "csv", "json")


class CaseFileError(click.ClickException):
    """A bad case file or input: ``file:line: key.path: message``, exit status 2."""
    exit_code = 2

    def format_message(self):
        return self.message


class SimulationFailure(click.ClickException):
    """An integration that failed: exit status 1."""
    exit_code = 1


def _write_all(outputs):
    """Write {path: bytes|str} after everything was computed, in two phases (every temporary
    first, then all renames): a failure leaves every file as it was."""
    from ..writers.atomic import write_all

    write_all({path: data if isinstance(data, bytes) else data.encode("utf-8")
               for path, data in outputs.items()})


def run_case_file(path, out_dir, fmt="png", summary="text"):
    """Load, simulate and render a case; (outputs {path: data}, summary text).  Raises
    CaseFileError / SimulationFailure."""
    from ..motion.integrate import IntegrationError
    from .case import load_case
    from .closed_form import predict
    from .output import history_csv, render_image, summary_csv, summary_rows, summary_text
    from .run import simulate_case

    try:
        case = load_case(path)
    except SpecError as err:
        raise CaseFileError(str(err)) from None
    try:
        runs = simulate_case(case)
    except IntegrationError as err:
        raise SimulationFailure(str(err)) from None
    try:
        pred = predict(case)
    except (ValueError, ArithmeticError) as err:    # the closed form cannot take this case
        from .closed_form import Prediction

        pred = Prediction()
        pred.notes.append(f"no closed form: the report's formulas cannot take this case "
                          f"({' '.join(str(err).split())[:160]})")
    rows = summary_rows(case, runs, pred)
    base = os.path.join(out_dir, os.path.splitext(os.path.basename(path))[0])
    outputs = {f"{base}.csv": history_csv(case, runs),
               f"{base}-summary.csv": summary_csv(rows),
               f"{base}.{fmt}": render_image(case, runs, pred, fmt)}
    return outputs, summary_text(case, runs, pred, rows, summary)


def _map(out_dir, fmt, summary, jobs):
    from .validity import map_outputs

    outputs, text = map_outputs(out_dir, fmt=fmt, jobs=jobs, summary=summary)
    _write_all(outputs)
    click.echo(text, nl=False)


@click.command("simulate")
@click.argument("case_files", nargs=-1, type=click.Path(dir_okay=True))
@click.option("--out", "out_dir", default="out", show_default=True,
              type=click.Path(file_okay=False), help="Folder for the CSV and image files.")
@click.option("--format", "fmt", type=click.Choice(FORMATS), default="png", show_default=True)
@click.option("--summary", type=click.Choice(SUMMARIES), default="text", show_default=True,
              help="Format of the summary table on stdout.")
@click.option("--map", "validity", is_flag=True,
              help="Instead of a case: the flat-Earth validity map (flat-earth-validity.csv).")
@click.option("--jobs", type=click.IntRange(1, 64), default=1, show_default=True,
              help="Processes for --map.")
def simulate_command(case_files, out_dir, fmt, summary, validity, jobs):
    """Simulate your own vehicle entering over a flat and a spherical Earth (each
    CASE_FILE.yaml; several at once: glidecli simulate examples/*.yaml), against the report's
    closed forms; or, with --map, the flat-Earth validity map.  Every case is checked and run
    before any file is written."""
    if validity:
        if case_files:
            raise CaseFileError("give either CASE_FILE or --map, not both")
        _map(out_dir, fmt, summary, jobs)
        return
    if not case_files:
        raise CaseFileError("missing CASE_FILE (or --map)")
    stems = [os.path.splitext(os.path.basename(f))[0] for f in case_files]
    repeated = sorted({s for s in stems if stems.count(s) > 1})
    if repeated:
        raise CaseFileError(f"two case files would write the same outputs: {', '.join(repeated)}"
                            " (their names must differ)")
    outputs, texts = {}, []
    for case_file in case_files:
        written, text = run_case_file(case_file, out_dir, fmt, summary)
        outputs.update(written)
        texts.append(text)
    try:
        _write_all(outputs)
    except OSError as err:
        raise SimulationFailure(f"{out_dir}: cannot write: {err.strerror}") from None
    if summary == "json" and len(texts) > 1:
        import json

        click.echo(json.dumps([json.loads(t) for t in texts], indent=2))
    else:
        click.echo("\n".join(texts), nl=False)


@click.command("simulate-map")
@click.option("--out", "out_dir", default="out", show_default=True,
              type=click.Path(file_okay=False))
@click.option("--format", "fmt", type=click.Choice(FORMATS), default="png", show_default=True)
@click.option("--summary", type=click.Choice(SUMMARIES), default="text", show_default=True)
@click.option("--jobs", type=click.IntRange(1, 64), default=1, show_default=True)
def map_command(out_dir, fmt, summary, jobs):
    """The flat-Earth validity map (same as ``simulate --map``)."""
    _map(out_dir, fmt, summary, jobs)
