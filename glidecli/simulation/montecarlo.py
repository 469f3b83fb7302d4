"""``glidecli montecarlo``: a case run under dispersions (:mod:`.dispersions`), sample by
sample, through the code of ``glidecli simulate`` (:func:`.run.run_model` for each model,
:func:`.batch.prediction_of` for the closed form, :func:`.output.summary_rows` for the
numbers), in batches on the project's process pool (:func:`glidecli.processes.parallel_map`)
or on a Dask cluster (:mod:`.engines`).

Every sample's case is drawn and validated in the parent before any run (a draw that makes
an invalid case is an input error, nothing run), and drawn again where it runs: a batch is a
range of samples (:class:`Batch`), not their cases, so that the memory of a run does not grow
with the cases of its samples (a validated case is ~1 KB: a million were 1 GB before the first
run).  The rows come back sorted by sample and model whatever the engine, the workers or the
batches, and are not kept either: each batch's rows go, in sample order, to the per-sample
table's file as they come back (:class:`PerSampleTable`: the command line's staged output,
renamed in at the end), and the run keeps only the columns its summary and figure use, as
float arrays (:class:`Collected`: ~180 bytes a sample, where the rows were ~3.5 KB); the
engines hand out a bounded number of batches beyond the next one due, so only those that
finish out of order wait.  A run that fails (an integration that
does not reach its end) is a row with its ``error``, never a dropped sample.

Statistics (:func:`statistics`): per quantity and model, over the samples where the value
exists, n, the mean, the standard deviation (ddof = 1), the minimum, the 0.135, 2.275, 50,
97.725 and 99.865 percentiles (numpy's linear interpolation between order statistics: the
+-3 sigma and +-2 sigma points of a normal) and the maximum.  Probabilities
(:func:`probabilities`), per integrated model over all N samples (a failed run counts as a
failure): captured (the run did not skip out), within the load limit (peak load factor <=
max_load), within the heat limit (peak heat flux <= max_heat_flux) and all of them, each with
its 95% Wilson score interval.
"""
from __future__ import annotations

import io
import json
import math
from array import array
from collections.abc import Callable, Iterable, Iterator, Sequence
from dataclasses import dataclass, field
from typing import Any

from ..progress import SILENT, Progress
from .dispersions import MAX_SAMPLES, Plan, Settings

PERCENTILES = (0.135, 2.275, 50.0, 97.725, 99.865)
PERCENTILE_NAMES = ("p0_135", "p2_275", "p50", "p97_725", "p99_865")
STAT_HEADER = ("quantity", "unit", "model", "n", "mean", "std", "min", *PERCENTILE_NAMES, "max")
PROB_HEADER = ("model", "event", "limit", "k", "n", "probability", "wilson_low", "wilson_high")
Z_95 = 1.959963984540054      # the 97.5% point of the standard normal
TARGET_TASKS_PER_WORKER = 4
MAX_DEFAULT_BATCH = 100


# --------------------------------------------------------------------------- one sample
def quantities(case) -> list[tuple[str, str, str, str]]:
    """[(column, unit, summary row name, statistic name)] of the per-sample table."""
    from .output import heat_units

    u = case.units
    flux_tag, flux_unit, _, load_unit = heat_units(u)
    load_tag = load_unit.replace("/", "_").replace("^", "")
    return [("peak_load_factor_g", "g", "peak_load_factor_g", "peak_load_factor"),
            (f"altitude_at_peak_load_factor_{u.length_tag}", u.length_unit,
             "altitude_at_peak_load_factor", "altitude_at_peak_load_factor"),
            (f"peak_heat_flux_{flux_tag}", flux_unit, "peak_heat_flux", "peak_heat_flux"),
            (f"heat_load_{load_tag}", load_unit, "heat_load", "heat_load"),
            (u.range_name, u.range_unit, u.range_name, "range"),
            ("flight_time_s", "s", "flight_time_s", "flight_time")]


def _one_line(err: BaseException) -> str:
    return " ".join(str(err).split())[:300]


def run_sample(sample: int, case, drawn: dict[str, Any]) -> list[dict[str, Any]]:
    """The rows of one sample (one per model of the case, then the closed form's), computed
    by the code of ``glidecli simulate``; a failed run is a row with its ``error``."""
    from ..motion.integrate import IntegrationError
    from .batch import prediction_of
    from .output import summary_rows
    from .run import run_model

    runs, errors = {}, {}
    for model in case.models:
        try:
            # the time history's grid (samples) does not enter the peaks and ends, which are
            # the integrator's own states; 2 points spare the dense output's evaluation
            runs[model] = run_model(case, model, samples=2)
        except (IntegrationError, ArithmeticError, ValueError) as err:
            errors[model] = _one_line(err)
    pred = prediction_of(case)
    by_name = {r[0]: r for r in summary_rows(case, runs, pred)}
    columns = quantities(case)
    out = []
    for k, model in enumerate((*case.models, "closed_form")):
        col = 2 if model == "closed_form" else 3 + ("flat", "spherical").index(model)
        values = {c: float(by_name[row][col]) if row in by_name else math.nan
                  for c, _, row, _ in columns}
        run = runs.get(model)
        if model == "closed_form":
            error = "" if pred.section else next(
                (n for n in pred.notes if n.startswith("no closed form")), "no closed form")
            ended, skipped = "", math.nan
        elif run is None:
            error, ended, skipped = errors[model], "", math.nan
        else:
            error = ""
            ended = run.terminated_by or "time"
            skipped = float(run.terminated_by == "ceiling")
        out.append({"sample": sample, "model": model, "order": k, "drawn": drawn,
                    "values": values, "skipped_out": skipped, "terminated_by": ended,
                    "error": error})
    return out


@dataclass(frozen=True)
class Batch:
    """Samples ``start`` to ``stop`` - 1 of ``plan`` under ``seed``: the unit of work of every
    engine (a draw is a function of (seed, sample, key) alone, so a worker draws the same
    case as the parent checked)."""
    plan: Plan
    seed: int
    start: int
    stop: int

    def __len__(self) -> int:
        return self.stop - self.start


def run_batch(batch: Batch) -> list[dict[str, Any]]:
    """The rows of the samples of ``batch``."""
    rows: list[dict[str, Any]] = []
    for sample in range(batch.start, batch.stop):
        case, drawn = batch.plan.sample_case(batch.seed, sample)
        rows.extend(run_sample(sample, case, drawn))
    return rows


# --------------------------------------------------------------------------- the run
ANGLE = "entry.flight_path_angle_deg"      # the figure's scatter: its drawn value per sample


class Collected:
    """What the statistics, the probabilities and the figure take from the rows, and no more:
    per model, each quantity of :func:`quantities` (NaN where the value does not exist), the
    ``skipped_out`` flag and whether the run failed, and per sample the drawn entry angle
    (when it varies), as arrays of 8-byte floats (1 byte a failure flag) in sample order."""

    def __init__(self, models: Sequence[str], columns: Sequence[str], angle: bool) -> None:
        self.values = {m: {c: array("d") for c in columns} for m in models}
        self.skipped = {m: array("d") for m in models}
        self.failed = {m: bytearray() for m in models}
        self.angle: array[float] | None = array("d") if angle else None

    def add(self, row: dict[str, Any]) -> None:
        model = row["model"]
        for column, values in self.values[model].items():
            values.append(row["values"][column])
        self.skipped[model].append(row["skipped_out"])
        self.failed[model].append(1 if row["error"] else 0)
        if self.angle is not None and row["order"] == 0:
            self.angle.append(float(row["drawn"][ANGLE]))

    def column(self, model: str, column: str) -> Any:
        """The values of ``column`` of ``model``'s rows, a float array (a view, no copy)."""
        import numpy as np

        return np.frombuffer(self.values[model][column], dtype=float)

    def skipped_out(self, model: str) -> Any:
        """The ``skipped_out`` flag of ``model``'s rows (1, 0, NaN: no run), a float array."""
        import numpy as np

        return np.frombuffer(self.skipped[model], dtype=float)

    def ok(self, model: str) -> Any:
        """Whether each of ``model``'s runs succeeded, a bool array."""
        import numpy as np

        return np.frombuffer(self.failed[model], dtype=np.uint8) == 0


class PerSampleTable:
    """The per-sample table (``CASE-mc.csv``) written row by row as the batches come back, in
    sample order, to ``sink`` (a binary file: the command line's staged output file, by
    default an anonymous temporary file), hashed as it is written: the run never holds more
    of it than one batch's rows."""

    def __init__(self, sink: Any, header: Sequence[str], keys: Sequence[str],
                 columns: Sequence[str], tail: Sequence[str]) -> None:
        import hashlib

        self.sink, self.keys, self.columns, self.tail = sink, list(keys), list(columns), tail
        self.sha256 = hashlib.sha256()
        self._write(_csv_lines([header]))

    def _write(self, text: str) -> None:
        data = text.encode("utf-8")
        self.sha256.update(data)
        self.sink.write(data)

    def add(self, rows: Sequence[dict[str, Any]]) -> None:
        keys, columns, tail = self.keys, self.columns, self.tail
        self._write(_csv_lines([str(r["sample"]), r["model"],
                                *(_cell(r["drawn"][k]) for k in keys),
                                *(_cell(r["values"][c]) for c in columns),
                                _cell(r["skipped_out"]), r["terminated_by"], r["error"], *tail]
                               for r in rows))

    @property
    def digest(self) -> str:
        return self.sha256.hexdigest()

    def lines(self) -> Iterator[str]:
        """The table's lines (with their line ends), read back from its sink one by one."""
        sink = self.sink
        sink.flush()
        sink.seek(0)
        try:
            for line in iter(sink.readline, b""):
                yield line.decode("utf-8")
        finally:
            sink.seek(0, 2)

    def read(self) -> bytes:
        """The table's bytes, read back from its sink (a readable one: the default temporary
        file; a run's outcome in a test or the API: the size of the table, what the command
        line, whose sink is its staged output file, never does)."""
        sink = self.sink
        sink.flush()
        sink.seek(0)
        data = sink.read()
        sink.seek(0, 2)
        return bytes(data)


def _csv_lines(rows: Any) -> str:
    """CSV text of ``rows`` as :func:`glidecli.writers.tables.csv_text` writes them (LF line
    ends): a table written in pieces is the bytes of one written at once."""
    import csv

    buffer = io.StringIO()
    csv.writer(buffer, lineterminator="\n").writerows(rows)
    return buffer.getvalue()


@dataclass
class Outcome:
    """A Monte Carlo run: its plan, the options it ran with, what its summary needs of the
    rows (:class:`Collected`), its per-sample table (:class:`PerSampleTable`, written as it
    ran), and the engine it ran on."""
    plan: Plan
    samples: int
    seed: int
    max_load: float | None
    max_heat_flux: float | None
    collected: Collected
    table: PerSampleTable
    engine: str = "local"
    versions: dict[str, str] = field(default_factory=dict)

    @property
    def case(self):
        return self.plan.case

    @property
    def models(self) -> tuple[str, ...]:
        return (*self.case.models, "closed_form")

    @property
    def rows(self) -> list[dict[str, Any]]:
        """The rows sorted by sample and model, read back from the per-sample table (its
        drawn values and texts as written, its quantities unrounded): the size of the table
        in memory, for looking at a small run."""
        import csv

        reader = csv.reader(io.StringIO(self.table.read().decode("utf-8")))
        head = next(reader)
        drawn_at = {k: head.index(k) for k in self.plan.keys}
        at = {h: head.index(h) for h in ("sample", "model", "terminated_by", "error")}
        text = _text_keys(self)
        order = {m: k for k, m in enumerate(self.models)}
        c = self.collected
        out = []
        for cells in reader:
            sample, model = int(cells[at["sample"]]), cells[at["model"]]
            out.append({"sample": sample, "model": model, "order": order[model],
                        "drawn": {k: cells[j] if k in text else float(cells[j])
                                  for k, j in drawn_at.items()},
                        "values": {k: v[sample] for k, v in c.values[model].items()},
                        "skipped_out": c.skipped[model][sample],
                        "terminated_by": cells[at["terminated_by"]],
                        "error": cells[at["error"]]})
        return out


def versions() -> dict[str, str]:
    import numpy
    import scipy

    from .. import __version__

    return {"glidecli": __version__, "numpy": numpy.__version__, "scipy": scipy.__version__}


def default_batch(samples: int, workers: int) -> int:
    return max(1, min(MAX_DEFAULT_BATCH,
                      math.ceil(samples / (TARGET_TASKS_PER_WORKER * max(1, workers)))))


SHOWN_DRAWS = 10_000     # samples from which the checking of the draws is a phase shown


def check_all(plan: Plan, samples: int, seed: int, progress: Progress = SILENT) -> None:
    """Draw and validate every sample's case before any run (an invalid one is a
    CaseFileError naming it); nothing is kept.  From :data:`SHOWN_DRAWS` samples on (a
    third of a millisecond each: a million take minutes) a phase of ``progress``."""
    if not 1 <= samples <= MAX_SAMPLES:
        plan.where.fail(f"samples: 1 to {MAX_SAMPLES:,}, got {samples:,}")
    shown = samples >= SHOWN_DRAWS
    if shown:
        progress.phase("montecarlo draws", samples)
    for i in range(samples):
        plan.sample_case(seed, i)
        if shown and i % 1000 == 999:
            progress.advance(1000)


AHEAD_SAMPLES = TARGET_TASKS_PER_WORKER * MAX_DEFAULT_BATCH   # per worker, waiting at most


def look_ahead(workers: int, size: int) -> int:
    """The batches an engine hands out beyond the next one due: four per worker with the
    default batches (at most 100 samples), fewer for larger ones, never fewer than one per
    worker and one more (every worker busy): the rows that wait for an earlier batch are
    at most 400 samples' a worker, or a batch a worker when ``--batch`` is larger."""
    workers = max(1, workers)
    return max(workers + 1, min(TARGET_TASKS_PER_WORKER * workers,
                                math.ceil(AHEAD_SAMPLES * workers / max(1, size))))


def batches_of(plan: Plan, samples: int, seed: int, size: int) -> list[Batch]:
    """Samples 0 to ``samples`` - 1 in batches of ``size``."""
    return [Batch(plan, seed, k, min(k + size, samples)) for k in range(0, samples, size)]


# An engine's map of run_batch over the batches: their results in the order of the batches,
# each as soon as it and those before it are done (a list will do; a generator that holds
# only the batches that finished out of order keeps a run's memory bounded)
Mapper = Callable[[Callable[..., Any], list[Batch]], Iterable[Any]]


def run_plan(plan: Plan, samples: int | None = None, seed: int | None = None,
             batch: int | None = None, jobs: int = 1, progress: Progress = SILENT,
             mapper: Mapper | None = None, engine: str = "local",
             max_load: float | None = None, max_heat_flux: float | None = None,
             sink: Any = None) -> Outcome:
    """Run ``plan``: every sample drawn and checked, then the batches mapped (``mapper``:
    an engine's map of :func:`run_batch` over the batches; default the process pool with
    ``jobs`` workers, :func:`glidecli.processes.parallel_imap`), each batch's rows, sorted
    by (sample, model), written to the per-sample table in ``sink`` (a binary file; default
    an anonymous temporary file) and reduced to what the summary needs (:class:`Collected`)
    as it comes back, in sample order: the memory of a run is its :class:`Collected`
    arrays and the batches that finished before an earlier one, whatever the samples."""
    import contextlib
    import tempfile

    s: Settings = plan.settings
    samples = s.samples if samples is None else samples
    seed = s.seed if seed is None else seed
    check_all(plan, samples, seed, progress)
    size = batch or s.batch or default_batch(samples, jobs)
    batches = batches_of(plan, samples, seed, size)
    found = versions()
    models = (*plan.case.models, "closed_form")
    columns = [c for c, _, _, _ in quantities(plan.case)]
    collected = Collected(models, columns, ANGLE in plan.keys)
    table = PerSampleTable(tempfile.TemporaryFile() if sink is None else sink,
                           per_sample_header_of(plan), plan.keys, columns,
                           [str(seed), str(samples), found["glidecli"], found["numpy"],
                            found["scipy"]])
    progress.phase("montecarlo", samples)
    if mapper is None:
        from ..processes import parallel_imap

        results: Iterable[Any] = parallel_imap(
            run_batch, [(b,) for b in batches], jobs, ahead=look_ahead(jobs, size),
            on_done=lambda item: progress.advance(len(item[0])), on_wait=progress.beat)
    else:
        results = mapper(run_batch, batches)
    per_sample = len(models)
    done = 0
    with contextlib.ExitStack() as stack:
        close = getattr(results, "close", None)
        if close is not None:                   # a generator: its workers end with the run
            stack.callback(close)
        for b, rows in zip(batches, results):
            rows = sorted(rows, key=lambda r: (r["sample"], r["order"]))
            if len(rows) != len(b) * per_sample or any(
                    r["sample"] != b.start + i // per_sample for i, r in enumerate(rows)):
                raise RuntimeError(f"montecarlo: {len(rows)} rows came back for samples "
                                   f"{b.start} to {b.stop - 1} ({len(b) * per_sample} "
                                   "expected)")
            table.add(rows)
            for r in rows:
                collected.add(r)
            done += 1
    if done != len(batches):
        raise RuntimeError(f"montecarlo: {done} batches came back for {len(batches)}")
    return Outcome(plan, samples, seed, s.max_load if max_load is None else max_load,
                   s.max_heat_flux if max_heat_flux is None else max_heat_flux, collected,
                   table, engine, found)


# --------------------------------------------------------------------------- statistics
def percentiles(values: Any) -> list[float]:
    import numpy as np

    return [float(v) for v in np.percentile(np.asarray(values, dtype=float), PERCENTILES)]


def wilson(k: int, n: int, z: float = Z_95) -> tuple[float, float]:
    """The Wilson score interval of k successes in n trials (n > 0)."""
    p = k / n
    denominator = 1.0 + z * z / n
    centre = (p + z * z / (2 * n)) / denominator
    half = z / denominator * math.sqrt(p * (1 - p) / n + z * z / (4 * n * n))
    return max(0.0, centre - half), min(1.0, centre + half)


def statistics(outcome: Outcome) -> list[tuple[Any, ...]]:
    """[(quantity, unit, model, n, mean, std, min, p..., max)], NaN where a value does not
    exist (no sample has it; std of one value)."""
    import numpy as np

    out = []
    for column, unit, _, _ in quantities(outcome.case):
        for model in outcome.models:
            every = outcome.collected.column(model, column)
            values = every[every == every]          # a new array of them, in sample order
            n = len(values)
            if n == 0:
                out.append((column, unit, model, 0, *[math.nan] * 9))
                continue
            std = float(np.std(values, ddof=1)) if n > 1 else math.nan
            out.append((column, unit, model, n, float(np.mean(values)), std,
                        float(values.min()), *percentiles(values), float(values.max())))
    return out


def _events(outcome: Outcome, model: str,
            part: slice = slice(None)) -> list[tuple[str, Any, Any]]:
    """[(event, limit, bool array: hit by each of ``model``'s runs in ``part``)]: captured,
    within each limit given, all of them; a failed run hits none."""
    c = outcome.collected
    flux_column = quantities(outcome.case)[2][0]
    ok = c.ok(model)[part]
    events: list[tuple[str, Any, Any]] = [
        ("captured", "", ok & (c.skipped_out(model)[part] == 0.0))]
    if outcome.max_load is not None:
        events.append(("within_load_limit", outcome.max_load,
                       ok & (c.column(model, "peak_load_factor_g")[part] <= outcome.max_load)))
    if outcome.max_heat_flux is not None:
        events.append(("within_heat_limit", outcome.max_heat_flux,
                       ok & (c.column(model, flux_column)[part] <= outcome.max_heat_flux)))
    if len(events) > 1:
        every = events[0][2].copy()
        for _, _, hits in events[1:]:
            every &= hits
        events.append(("all", "", every))
    return events


def probabilities(outcome: Outcome) -> list[tuple[Any, ...]]:
    """[(model, event, limit, k, n, p, wilson_low, wilson_high)] per integrated model."""
    out = []
    for model in outcome.case.models:
        for name, limit, hits in _events(outcome, model):
            k, n = int(hits.sum()), len(hits)
            low, high = wilson(k, n)
            out.append((model, name, limit, k, n, k / n, low, high))
    return out


SWEEP_HEADER = ("point", "model", "event", "limit", "k", "n", "probability", "wilson_low",
                "wilson_high")


def sweep_rows(outcome: Outcome) -> list[tuple[Any, ...]]:
    """With a sweep: [(grid value, model, event, limit, k, n, p, low, high)] per grid point
    and integrated model, over the point's samples (the corridor under dispersions: "all" is
    the probability that the point is captured within the limits); else []."""
    plan = outcome.plan
    if plan.sweep is None:
        return []
    out = []
    each = plan.per_point              # point g: samples g * per_point to the next point's
    for g, value in enumerate(plan.sweep.values):
        for model in outcome.case.models:
            for name, limit, hits in _events(outcome, model, slice(g * each, (g + 1) * each)):
                k, n = int(hits.sum()), len(hits)
                low, high = wilson(k, n)
                out.append((value, model, name, limit, k, n, k / n, low, high))
    return out


def sweep_csv(outcome: Outcome) -> str:
    from ..writers import tables

    head = (outcome.plan.sweep.key if outcome.plan.sweep else "point", *SWEEP_HEADER[1:])
    return tables.csv_text(head, [[_cell(v) for v in row] for row in sweep_rows(outcome)])


def failures(outcome: Outcome) -> int:
    """The integrated runs that failed (a closed form's absence is no failure)."""
    c = outcome.collected
    return sum(len(c.failed[m]) - int(c.ok(m).sum()) for m in outcome.case.models)


# --------------------------------------------------------------------------- the outputs
def per_sample_header_of(plan: Plan) -> list[str]:
    return (["sample", "model", *plan.keys, *(c for c, _, _, _ in quantities(plan.case)),
             "skipped_out", "terminated_by", "error", "seed", "samples", "glidecli_version",
             "numpy_version", "scipy_version"])


def per_sample_header(outcome: Outcome) -> list[str]:
    return per_sample_header_of(outcome.plan)


def _cell(value: Any) -> str:
    from ..writers.csvfile import format_number

    if isinstance(value, bool):
        return "1" if value else "0"
    if isinstance(value, (int, float)):
        return format_number(float(value)) if isinstance(value, float) else str(value)
    return "" if value is None else str(value)


def per_sample_csv(outcome: Outcome) -> str:
    """``CASE-mc.csv``: one row per sample and model (sorted by sample, then model), as the
    run wrote it (:class:`PerSampleTable`), read back."""
    return outcome.table.read().decode("utf-8")


def statistics_csv(outcome: Outcome) -> str:
    from ..writers import tables

    return tables.csv_text(STAT_HEADER, [[_cell(v) for v in row] for row in statistics(outcome)])


def probabilities_csv(outcome: Outcome) -> str:
    from ..writers import tables

    return tables.csv_text(PROB_HEADER, [[_cell(v) for v in row]
                                         for row in probabilities(outcome)])


def _fmt(v: Any) -> str:
    if isinstance(v, float):
        return "" if v != v else f"{v:.6g}"
    return str(v)


def summary_text(outcome: Outcome, fmt: str = "text") -> str:
    """The stdout summary: text, markdown, csv (statistics and probabilities in one table) or
    json."""
    from ..inputs import escape_control
    from ..writers import tables

    stats, probs = statistics(outcome), probabilities(outcome)
    failed = failures(outcome)
    if fmt == "json":
        data = {"case": outcome.case.name, "samples": outcome.samples, "seed": outcome.seed,
                "engine": outcome.engine, "versions": outcome.versions, "failed_runs": failed,
                "dispersions": [d.key for d in outcome.plan.dispersions],
                "sweep": sweep_rows(outcome),
                "statistics": [{k: (None if isinstance(v, float) and v != v else v)
                                for k, v in zip(STAT_HEADER, row)} for row in stats],
                "probabilities": [dict(zip(PROB_HEADER, row)) for row in probs]}
        return json.dumps(data, indent=2) + "\n"
    if fmt == "csv":
        head = (*STAT_HEADER, "event", "limit", "k", "probability", "wilson_low", "wilson_high")
        rows = [[_cell(v) for v in row] + [""] * 6 for row in stats]
        rows += [["", "", p[0], str(p[4])] + [""] * 9 + [p[1], _cell(p[2]), str(p[3]),
                                                         *(_cell(v) for v in p[5:])]
                 for p in probs]
        return tables.csv_text(head, rows)
    shown = ("quantity", "model", "n", "mean", "std", "p0_135", "p50", "p99_865", "max")
    index = [STAT_HEADER.index(h) for h in shown]
    cells = [[_fmt(row[i]) for i in index] for row in stats]
    pcells = [[p[0], p[1], _fmt(p[2]), f"{p[3]}/{p[4]}", f"{p[5]:.4f}",
               f"[{p[6]:.4f}, {p[7]:.4f}]"] for p in probs]
    phead = ("model", "event", "limit", "k/n", "probability", "95% Wilson")
    name = escape_control(outcome.case.name)
    plan = outcome.plan
    what = (f"{outcome.samples} samples (sample 0 nominal), seed {outcome.seed}, "
            f"{len(plan.dispersions)} dispersed keys")
    if plan.sweep is not None:
        what = (f"a sweep of {plan.sweep.key} over {len(plan.sweep.values)} points"
                + (f", {plan.per_point} samples each ({len(plan.dispersions)} dispersed keys, "
                   f"seed {outcome.seed})" if plan.per_point > 1 else ""))
    title = f"{name}: {what}, engine {outcome.engine}; {failed} failed runs"
    sweep = sweep_rows(outcome)
    scells = [[_fmt(r[0]), r[1], r[2], f"{r[4]}/{r[5]}", f"{r[6]:.4f}",
               f"[{r[7]:.4f}, {r[8]:.4f}]"] for r in sweep if r[2] == "all"]
    shead = (plan.sweep.key if plan.sweep else "", "model", "event", "k/n", "probability",
             "95% Wilson")
    if fmt == "markdown":
        return (f"### {title}\n\n" + tables.markdown(shown, cells, "ll" + "r" * 7) + "\n"
                + tables.markdown(phead, pcells, "lllrrr")
                + ("\n" + tables.markdown(shead, scells, "rllrrr") if scells else ""))
    return (title + "\n" + tables.text(shown, cells, "ll" + "r" * 7) + "\n"
            + tables.text(phead, pcells, "lllrrr")
            + ("\n" + tables.text(shead, scells, "rllrrr") if scells else ""))


def output_names(stem: str, formats: Sequence[str]) -> list[str]:
    return ([f"{stem}-mc.csv", f"{stem}-mc-summary.csv", f"{stem}-mc-probabilities.csv"]
            + [f"{stem}-mc.{fmt}" for fmt in formats])


def digest(outcome: Outcome) -> str:
    """A SHA-256 of the per-sample table (the same results give the same digest, whatever
    the engine, workers or batches), computed as the table was written."""
    return outcome.table.digest


def _text_keys(outcome: Outcome) -> set[str]:
    """The drawn keys whose values are texts (a choice, but of the swept key)."""
    choice = {d.key for d in outcome.plan.dispersions if d.dist == "choice"}
    return choice - ({outcome.plan.sweep.key} if outcome.plan.sweep else set())


def table_columns(outcome: Outcome) -> dict[str, Any]:
    """The per-sample table as columns (numbers as float arrays, NaN where empty; texts as
    lists), read back from its file line by line (never the whole text at once)."""
    import csv

    text = {"model", "terminated_by", "error", "glidecli_version", "numpy_version",
            "scipy_version"} | _text_keys(outcome)
    reader = csv.reader(outcome.table.lines())
    head = next(reader)
    columns: list[Any] = [[] if h in text else array("d") for h in head]
    numeric = [(j, columns[j]) for j, h in enumerate(head) if h not in text]
    texts = [(j, columns[j]) for j, h in enumerate(head) if h in text]
    shared: dict[str, str] = {}                 # one object per distinct text
    nan = math.nan
    for row in reader:
        for j, values in numeric:
            values.append(float(row[j]) if row[j] else nan)
        for j, values in texts:
            values.append(shared.setdefault(row[j], row[j]))
    return dict(zip(head, columns))
