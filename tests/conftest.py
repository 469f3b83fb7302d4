"""The suite's fixtures and hooks (helpers that the test modules share: tests/helpers.py)."""
import gc
import os
import resource
from typing import Any, NamedTuple

import pytest
from helpers import BUILD_DATE, evaluated_as, stand_in_checks

from glidecli import report
from glidecli.pipeline import compute
from glidecli.report import content as report_content
from glidecli.spec import load_spec

# The session keeps large heaps alive (every figure drawn and kept for inspection, two report
# builds, the claims): at Python's default thresholds (700, 10, 10) the cyclic collector walks
# them thousands of times, ~20 of the suite's CPU-seconds.  Young collections 14 times rarer
# halve that; no test depends on when the collector runs (glidecli's own objects are freed
# by reference counting, the weakref test included).
gc.set_threshold(10_000, 10, 10)


@pytest.fixture(scope="session")
def spec():
    return load_spec()


@pytest.fixture(scope="session")
def figure(spec):
    """figure(N) -> (FigureSpec, FigureResult) for the default spec, computed once."""
    cache = {}

    def get(n):
        if n not in cache:
            cache[n] = compute(spec, n)
        return cache[n]

    return get


class Drawing(NamedTuple):
    """One figure of the default spec as conftest ``rendered`` drew it."""
    spec: Any                   # FigureSpec, its schema applied
    result: Any                 # FigureResult
    figure: Any                 # the matplotlib Figure, kept as drawn
    svg: str                    # figNN.svg as `glidecli fig N --format svg --dpi 72` writes it


def _keep_drawing(renderer, dpi):
    """A fresh Figure for ``renderer`` at ``dpi`` whose clear() is disabled while it renders, so
    that what savefig drew stays for inspection (the renderer clears and reuses one Figure;
    the bytes are the same, as test_presentation checks)."""
    from glidecli.writers.plot import new_figure

    figure = new_figure(dpi)
    figure.clear = lambda *args, **kwargs: None
    renderer._figures[dpi] = figure
    return figure


@pytest.fixture(scope="session")
def rendered(spec, figure):
    """{N: Drawing} for every figure of the default spec, drawn once for the session (~9 CPU-s)
    by glidecli's Renderer as SVG at 72 dpi: what test_presentation and test_figure_text
    inspect (the Figure's artists do not depend on the format)."""
    from glidecli.writers.plot import Renderer

    out = {}
    for n in spec.figures:
        fig, result = figure(n)
        renderer = Renderer()
        kept = _keep_drawing(renderer, 72)
        try:
            svg = renderer.render(fig, result, "svg", 72).decode("utf-8")
        finally:
            del kept.clear
        out[n] = Drawing(fig, result, kept, svg)
    return out


@pytest.fixture(scope="session")
def entries(spec, figure, rendered):
    """{N: report.FigureEntry} of every figure: the full report's figures and the byte-identity
    references of tests/test_integrity.py.  For helpers.REFERENCED (the figures whose files
    tests compare with glidecli's own runs) the PNG (150 dpi, with its title) and CSV bytes
    that `glidecli fig N` writes, drawn after every figure of ``rendered`` (so a state that
    leaked from figure to figure would show); for the others a stand-in PNG of the same size,
    blank and tagged with the figure's number (the report embeds any PNG alike)."""
    from helpers import REFERENCED

    from glidecli.report.content import DPI
    from glidecli.writers.csvfile import csv_text
    from glidecli.writers.plot import Renderer, new_figure

    renderer, out = Renderer(), {}
    for n in spec.figures:
        fig, result = figure(n)
        if n in REFERENCED:
            png = renderer.render(fig, result, "png", DPI)
        else:
            import io

            buffer = io.BytesIO()
            new_figure(DPI).savefig(buffer, format="png", dpi=DPI,
                          metadata={"Title": f"stand-in for Fig. {n}"})
            png = buffer.getvalue()
        out[n] = report.FigureEntry(n, fig, result, png, csv_text(result).encode("utf-8"))
    return out


@pytest.fixture(scope="session")
def subset_spec_file(tmp_path_factory):
    """The default spec's text declaring only helpers.SUBSET's figures."""
    from helpers import SUBSET, subset_spec

    return subset_spec(tmp_path_factory.mktemp("subset_spec") / "subset.yaml", SUBSET)


@pytest.fixture(scope="session")
def subset_vectors(tmp_path_factory, subset_spec_file, rendered):
    """{file name: bytes} of helpers.SUBSET in the vector formats, made in this process after
    whatever it rendered before: figNN.csv and figNN.pdf as `glidecli fig SUBSET --format pdf`
    writes them, figNN.svg as the session drew it (conftest ``rendered``: the bytes of
    `glidecli fig N --format svg`, which do not depend on --dpi)."""
    from helpers import SUBSET, run_cli

    out = tmp_path_factory.mktemp("subset_vectors")
    status, _, err = run_cli("fig", *SUBSET, "--spec", subset_spec_file, "--out", out,
                             "--format", "pdf")
    assert status == 0, err
    files = {p.name: p.read_bytes() for p in out.iterdir() if not p.name.startswith(".")}
    files.update({f"fig{n:02d}.svg": rendered[n].svg.encode("utf-8") for n in SUBSET})
    return files


@pytest.fixture(scope="session")
def claim_results(spec):
    """[(Claim, Finding)] of the default spec: glidecli.statements.evaluate_all, evaluated once."""
    from glidecli.statements import evaluate_all

    return evaluate_all(spec)


@pytest.fixture(scope="session")
def small_spec_file(tmp_path_factory):
    """The default spec's text declaring only helpers.SMALL's figures (the small report)."""
    from helpers import SMALL, subset_spec

    return subset_spec(tmp_path_factory.mktemp("small_spec") / "small.yaml", SMALL)


@pytest.fixture(scope="session")
def small_claims(small_spec_file):
    """(results, skipped) of glidecli.statements.evaluate_all on the small spec (~2 CPU-s, the
    claims that need no figure among them): the small report's claims and those that
    `glidecli claims` shows and skips for that spec."""
    from glidecli.statements import evaluate_all

    skipped = []
    results = evaluate_all(load_spec(small_spec_file), skipped=skipped)
    return results, skipped


@pytest.fixture(scope="session")
def examples_at_once(tmp_path_factory):
    """`glidecli simulate examples/*.yaml` in one call, in this process (the text summary):
    (click result, folder).  Each shipped example is simulated once (~12 CPU-s, most of it
    entry_corridor's corridor search) for test_simulate's, test_api's, test_entry's and
    test_simulate_pictures' tests; ``.corridors``: {case name: (max_load, the CorridorResult)}
    of each corridor that run searched (glidecli.simulation.corridor.corridor's own result,
    recorded as it returns); ``.drawings``: {example path: (case, runs, prediction, Figure)}
    of each case's picture, the Figure that run saved as CASE.png (kept after its savefig:
    glidecli.simulation.output.simulation_figure's own result, recorded as it returns)."""
    from click.testing import CliRunner
    from helpers import EXAMPLES

    import glidecli.simulation.corridor
    import glidecli.simulation.output
    from glidecli.cli import cli

    corridors, drawings = {}, []
    search = glidecli.simulation.corridor.corridor
    draw = glidecli.simulation.output.simulation_figure

    def recorded(case, max_load, *args, **kwargs):
        corridors[case.name] = (max_load, search(case, max_load, *args, **kwargs))
        return corridors[case.name][1]

    def drawn(case, runs, pred, *args, **kwargs):
        drawings.append((case, runs, pred, draw(case, runs, pred, *args, **kwargs)))
        return drawings[-1][3]

    out = tmp_path_factory.mktemp("examples") / "out"
    with pytest.MonkeyPatch.context() as patch:
        patch.setattr(glidecli.simulation.corridor, "corridor", recorded)
        patch.setattr(glidecli.simulation.output, "simulation_figure", drawn)
        result = CliRunner().invoke(cli, ["simulate", *map(str, EXAMPLES), "--out", str(out)])
    run = Build((result, out))
    run.corridors = corridors
    # one picture a case, in the order of the files (the corridor's picture is drawn apart)
    assert len(drawings) == len(EXAMPLES) or result.exit_code != 0, len(drawings)
    run.drawings = dict(zip(EXAMPLES, drawings))
    return run


@pytest.fixture(scope="session")
def small_map():
    """The flat-Earth validity map of a 2 x 3 corner of its grid (the default grid costs ~15
    CPU-s; what the report does with a map does not depend on its size)."""
    from glidecli.simulation.validity import validity_report

    return validity_report(speed_ratios=(0.9, 1.0), angles_deg=(-12.0, -40.0, -60.0))


# A 2 x 2 x 2 corner of the second-order map (V1/V_circ, gamma1 [deg], L/D): zero lift all
# inside the verdict's domain, L/D = 1 inside at circular speed and -5 deg, outside elsewhere
SECOND_ORDER_CORNER = ((0.5, 1.0), (-5.0, -27.0), (0.0, 1.0))


@pytest.fixture(scope="session")
def small_second_order_map():
    """The second-order map (glidecli.simulation.second_order.second_order_map) of
    SECOND_ORDER_CORNER's 8 cells, computed once for the session (~1.5 CPU-s; the default
    210 cells cost ~11): what test_second_order reads of `simulate --map`'s files and what the
    full report shows (what either does with a map does not depend on its size)."""
    from glidecli.simulation.second_order import coarse_cells, second_order_map

    return second_order_map(coarse_cells(*SECOND_ORDER_CORNER), dpi=60)


@pytest.fixture(scope="session")
def full(tmp_path_factory, spec, entries, claim_results, small_map, small_second_order_map):
    """The whole report of the default spec: report.build (every declared figure) and
    report.write_report, as `glidecli report` runs them, with the costly parts taken from the
    session: the figures computed once (``entries``, in place of what compute_figures
    returns: the same results; the HTML's images are the PNGs of `fig N`, titled, or blank
    stand-ins; the PDF's figure pages draw helpers.REFERENCED's plots from their results and
    a stand-in plot for the others, their captions, equations and notes all the same: each
    figure's own drawing is inspected in test_figure_text), the claims evaluated once, a
    2 x 3 corner of the validity map (computed through build's own forked workers: it must
    equal the session's, computed without), stand-in checks, and the errata's first two
    sections (the small report typesets the whole document).  Returns (ReportData,
    folder with report.html and report.pdf), the progress of the writing as ``.recorder``."""
    import dataclasses

    from helpers import REFERENCED, Recorder

    import glidecli.pipeline
    import glidecli.simulation.second_order
    import glidecli.simulation.validity
    import glidecli.statements

    draw_untitled = report_content.draw_untitled
    calls = {}
    validity_report = glidecli.simulation.validity.validity_report

    def figures(spec_, numbers, jobs=1, dpi=report_content.DPI, on_done=None, on_wait=None):
        calls["figures"] = (list(numbers), dpi)
        return [entries[n] for n in numbers]

    def claims(spec_, on_done=None, skipped=None):
        calls["claims"] = spec_ is spec
        return list(claim_results)

    def plot(fig, result, dpi, figure):
        if result.number in REFERENCED:
            return draw_untitled(fig, result, dpi, figure)
        figure.text(0.5, 0.5, f"(stand-in for figure {result.number}'s plot)", ha="center")
        return figure

    def validity(jobs=1, dpi=120, mapper=None, **grid):
        calls["validity"] = (dpi, grid)
        return validity_report(jobs=jobs, dpi=dpi, mapper=mapper, speed_ratios=(0.9, 1.0),
                               angles_deg=(-12.0, -40.0, -60.0))

    def second_order(cells=None, dpi=120, mapper=None):
        # the build's workers, with a cheap picklable function for map_cell
        calls["second_order"] = (cells, dpi, mapper(divmod, [(7, 2), (9, 4)]))
        return small_second_order_map

    with pytest.MonkeyPatch.context() as patch:
        patch.setattr(report_content, "compute_figures", figures)
        patch.setattr(glidecli.pipeline, "run_verify", stand_in_checks)
        patch.setattr(glidecli.statements, "evaluate_all", claims)
        patch.setattr(glidecli.simulation.validity, "validity_report", validity)
        patch.setattr(glidecli.simulation.second_order, "second_order_map", second_order)
        build_progress = Recorder()
        data = report.build(spec, jobs=2, progress=build_progress)
    # The errata's first two sections and the table of their proofs: the whole document is
    # typeset in the small report (conftest small: test_report and test_report_typeset read
    # it there), and its ~6 pages of formulas were a fifth of this PDF's cost.
    errata = data.errata
    data = dataclasses.replace(data, errata=errata[:errata.index("\n## Section 4\n")]
                               + errata[errata.index("\n## Where each correction is proved"):])
    # (stand-in plots for the PDF pages of the figures whose files nothing compares)
    recorder = Recorder()
    with pytest.MonkeyPatch.context() as patch:
        patch.setattr(report_content, "draw_untitled", plot)
        out = tmp_path_factory.mktemp("report_full")
        report.write_report(out, data, recorder)
    # build asked for every declared figure, the claims of this spec and the default map
    # grids, the second-order cells mapped by its workers in order, as a phase of its own
    assert calls == {"figures": (list(spec.figures), report_content.DPI), "claims": True,
                     "validity": (report_content.VALIDITY_DPI, {}),
                     "second_order": (None, report_content.VALIDITY_DPI, [(3, 1), (2, 1)])}
    assert (data.validity.csv, data.validity.png) == (small_map.csv, small_map.png)
    assert data.second_order is small_second_order_map
    assert ["report: second-order map", 2, 2] in build_progress.phases
    build = Build((data, out))
    build.recorder = recorder
    return build


@pytest.fixture(scope="session")
def report_layout(full, tmp_path_factory):
    """The full report's HTML laid out by headless Chromium at every width the tests look at,
    in one run (helpers.report_layout)."""
    from helpers import report_layout

    shipped = (full[1] / "report.html").read_text(encoding="utf-8")
    return report_layout(shipped, tmp_path_factory.mktemp("layout"))


@pytest.fixture(scope="session")
def small_cli(tmp_path_factory, small_spec_file):
    """The small report (helpers.SMALL: two figures, no map) through the installed command
    line, in a process of its own (another hash seed, two worker processes), its stderr a
    pipe (a log) read line by line as it arrives: (the finished process, its --out folder);
    ``.stamps``: [(seconds since the start, stderr line)], ``.seconds``: until the exit."""
    from helpers import glidecli_argv, hash_seed_env, timestamped_run

    out = tmp_path_factory.mktemp("report_cli")
    proc, stamps, seconds = timestamped_run(
        glidecli_argv("report", "--spec", small_spec_file, "--out", out, "--jobs", 2),
        env={**hash_seed_env(4321), "SOURCE_DATE_EPOCH": BUILD_DATE})
    run = Build((proc, out))
    run.stamps, run.seconds = stamps, seconds
    return run


@pytest.fixture(scope="session")
def small(small_spec_file, small_claims, small_cli):
    """The small report: its data built in-process with the real checks and claims
    (report.build, no worker processes; the claims are evaluate_all's of this spec, once for
    the session: conftest ``small_claims``), the files that `glidecli report` wrote of the
    same spec in its own process (conftest ``small_cli``; test_report checks that they are
    this data's), those files' paths, and the progress the build reported (helpers.Recorder;
    the PDF's pages report theirs in conftest ``full``).  The PDF is not typeset again here,
    the costliest part of a report: it is a function of the data, and the figure PDFs' bytes
    are compared from process to process in test_integrity."""
    from helpers import Recorder

    import glidecli.statements

    recorder = Recorder()
    with pytest.MonkeyPatch.context() as patch:
        patch.setenv("SOURCE_DATE_EPOCH", BUILD_DATE)
        patch.setattr(glidecli.statements, "evaluate_all",
                      evaluated_as(small_spec_file, small_claims[0], small_claims[1]))
        data = report.build(load_spec(small_spec_file), jobs=1, progress=recorder)
    proc, out = small_cli
    assert proc.returncode == 0, proc.stderr
    return data, out, [out / "report.html", out / "report.pdf"], recorder


class Build(tuple):
    """(ReportData, folder) of a report build, with the progress it reported (``recorder``);
    or (process, folder) of `glidecli report`, with its timestamped stderr (``stamps``)."""
    recorder: Any
    stamps: Any
    seconds: float
    corridors: dict
    drawings: dict


# `make test-fast` runs `pytest -m "not slow"`: a test that costs seconds of CPU (a real
# process, the whole report, every figure rendered, long integrations), or reads a session
# fixture that does, is marked ``@pytest.mark.slow`` where it is defined (or by its module's
# ``pytestmark``); `make test` runs them all.


# --------------------------------------------------------------------------- CPU per test
# GLIDECLI_TEST_CPU=N pytest ...: print the N tests, and the N test files, that cost the most
# CPU seconds (user + sys, this process and the child processes it waited for), setup and
# teardown included: the
# budget of `make test` is CPU time, which a loaded machine does not inflate as it does wall
# time.  (A session fixture's cost lands on the first test that uses it.)
_CPU_REPORT = int(os.environ.get("GLIDECLI_TEST_CPU", "0") or 0)
_CPU_SPENT = {}


def _cpu_seconds():
    """(this process, the child processes it waited for): CPU seconds, user + sys."""
    own = resource.getrusage(resource.RUSAGE_SELF)
    kids = resource.getrusage(resource.RUSAGE_CHILDREN)
    return own.ru_utime + own.ru_stime, kids.ru_utime + kids.ru_stime


if _CPU_REPORT:
    @pytest.hookimpl(hookwrapper=True)
    def pytest_runtest_protocol(item, nextitem):
        start = _cpu_seconds()
        yield
        _CPU_SPENT[item.nodeid] = tuple(b - a for a, b in zip(start, _cpu_seconds()))

    def pytest_terminal_summary(terminalreporter):
        ranked = sorted(_CPU_SPENT.items(), key=lambda kv: -sum(kv[1]))
        terminalreporter.section(f"CPU seconds per test (the {_CPU_REPORT} costliest; "
                                 "in all, in child processes)")
        for nodeid, (own, kids) in ranked[:_CPU_REPORT]:
            terminalreporter.write_line(f"{own + kids:8.2f} {kids:8.2f}  {nodeid}")
        files = {}
        for nodeid, (own, kids) in _CPU_SPENT.items():
            name = nodeid.split("::")[0]
            files[name] = tuple(a + b for a, b in zip(files.get(name, (0.0, 0.0)),
                                                       (own, kids)))
        terminalreporter.section(f"CPU seconds per test file (the {_CPU_REPORT} costliest)")
        for name, (own, kids) in sorted(files.items(), key=lambda kv: -sum(kv[1]))[
                :_CPU_REPORT]:
            terminalreporter.write_line(f"{own + kids:8.2f} {kids:8.2f}  {name}")
        own, kids = (sum(v[k] for v in _CPU_SPENT.values()) for k in (0, 1))
        terminalreporter.write_line(f"{own + kids:8.2f} {kids:8.2f}  in {len(ranked)} tests; "
                                    f"{sum(_cpu_seconds()):.2f} in the whole run so far")


def pytest_report_header(config):
    """The SIMD kernels numpy runs here: results must hold on every CPU numpy supports, and
    ``make test-baseline-cpu`` runs the fast suite with numpy's dispatch limited to its
    baseline (NPY_DISABLE_CPU_FEATURES)."""
    import numpy as np

    try:
        from numpy._core import _multiarray_umath as umath
    except ImportError:                                      # numpy 1.x
        from numpy.core import _multiarray_umath as umath
    active = [n for n in umath.__cpu_dispatch__ if umath.__cpu_features__.get(n)]
    disabled = os.environ.get("NPY_DISABLE_CPU_FEATURES", "").split()
    return (f"numpy {np.__version__}: SIMD dispatch to {' '.join(active) or 'the baseline only'}"
            + (f" (disabled: {' '.join(disabled)})" if disabled else ""))


@pytest.fixture(autouse=True)
def _signal_handlers_restored():
    """Every test leaves the process's handlers of SIGINT, SIGTERM and SIGHUP as it found
    them: a test that runs glidecli's main() in-process (which installs its own, as the
    console script does) cannot leave them to the next test (which would find glidecli's
    handlers already there)."""
    from helpers import signals_restored

    with signals_restored():
        yield
