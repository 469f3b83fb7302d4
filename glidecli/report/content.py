"""What the report shows, computed in memory and independent of its two formats: the
:class:`ReportData` (figures, checks, claims, errata, the flat-Earth validity map) and
:func:`build`, which computes it; the provenance (date, versions, git commit, spec); the summary
sentences; the rows of the verify and claims tables; the validity map's introduction; the
titles and headings both the HTML and the PDF use.
"""
from __future__ import annotations

import math
import re
import struct
from collections.abc import Callable, Iterable, Sequence
from dataclasses import dataclass, field
from importlib import resources
from typing import TYPE_CHECKING, Any

from .. import FIGURE_DPI, REPORT_FIGURES, SIMULATE_DPI, __version__
from ..progress import SILENT, Progress
from ..units import EARTH_RADIUS_FT

if TYPE_CHECKING:
    from ..pipeline import Check, FigureResult, FigureSpec, Spec
    from ..simulation.second_order import SecondOrderMap
    from ..simulation.validity import ValidityMap
    from ..statements import Claim, Finding

TITLE = "Analytical Theory of the Flight Paths of a Glider over a Flat Earth"
AUTHOR = "A. Miele (1960)"
ERRATA_RESOURCE = ("data", "ERRATA.md")
DPI = FIGURE_DPI      # the report's figures: glidecli fig's default resolution
DEFAULT_SPEC_PREFIX = "<default>/"
VERIFY_HEAD = ("fig", "curve", "quantity", "verification", "validation", "spherical", "measure",
               "note")
CLAIMS_HEAD = ("claim", "Sec.", "the report says", "computed", "verdict", "condition")
OUTLINE_TABLES = ("Errata", "Verification", "Claims")
VALIDITY_TITLE = "Where the flat Earth holds"     # the last outline entry, when computed
VALIDITY_FIGURES = range(12, 32)     # a report with one of these gets the validity map
VALIDITY_DPI = SIMULATE_DPI
MAP_CSV = "flat-earth-validity.csv"
SECOND_ORDER_TITLE = "Where the second-order theory holds"    # after the flat-Earth map
SECOND_ORDER_CSV = "second-order-validity.csv"


# --------------------------------------------------------------------------- the data
@dataclass
class FigureEntry:
    """One figure of the report: its validated spec, its data, and the PNG and CSV bytes."""
    number: int
    spec: FigureSpec            # with its schema applied
    result: FigureResult
    png: bytes
    csv: bytes

    @property
    def stem(self) -> str:
        return f"fig{self.number:02d}"


@dataclass
class ReportData:
    spec_file: str
    figures: list[FigureEntry]              # in figure order
    checks: list[Check]
    claims: list[tuple[Claim, Finding]]
    errata: str                             # Markdown text
    notes: list[str] = field(default_factory=list)
    # [(label, value)]; empty: made when shown
    provenance: list[tuple[str, str]] = field(default_factory=list)
    validity: ValidityMap | None = None     # the flat-Earth validity map; None: not shown
    # Chapman's second-order theory's validity map (computed with the flat-Earth one)
    second_order: SecondOrderMap | None = None


def outline_tables(data: ReportData) -> list[str]:
    """The titles of the report's parts after the figures: the tables, then the validity maps
    that were computed (the flat Earth's, the second-order theory's)."""
    return (list(OUTLINE_TABLES) + ([VALIDITY_TITLE] if data.validity is not None else [])
            + ([SECOND_ORDER_TITLE] if data.second_order is not None else []))


def errata_text() -> str:
    """The project's errata document, shipped in the package (glidecli/data/ERRATA.md)."""
    target = resources.files("glidecli")
    for part in ERRATA_RESOURCE:      # one part a call: Traversable.joinpath takes one before 3.11
        target = target.joinpath(part)
    return target.read_text(encoding="utf-8")


def figure_entry(spec: Spec, number: int, dpi: int = DPI) -> FigureEntry:
    """Compute figure ``number`` once and render its PNG (without the title: the report
    prints the caption under it) and CSV, keeping the FigureResult for the PDF."""
    from ..pipeline import compute
    from ..writers.csvfile import csv_text

    fig, result = compute(spec, number)
    return FigureEntry(number, fig, result, untitled_png(fig, result, dpi),
                       csv_text(result).encode("utf-8"))


def draw_untitled(fig_spec: FigureSpec, result: FigureResult, dpi: int, figure: Any) -> Any:
    """The figure drawn by :func:`glidecli.writers.plot.draw` into ``figure`` without its
    title "Fig. N. caption": the report's page prints the caption once, typeset, below."""
    from ..writers.plot import draw

    return draw(fig_spec, result, dpi, figure=figure, title=False)


def untitled_png(fig_spec: FigureSpec, result: FigureResult, dpi: int = DPI) -> bytes:
    """The PNG of :func:`draw_untitled` (deterministic bytes)."""
    from ..writers.plot import image_bytes, new_figure, style

    with style():
        return image_bytes(draw_untitled(fig_spec, result, dpi, new_figure(dpi)), "png", dpi)


def compute_figures(spec: Spec, numbers: Sequence[int], jobs: int = 1, dpi: int = DPI,
                    on_done: Callable[[Any], object] | None = None,
                    on_wait: Callable[[], object] | None = None) -> list[FigureEntry]:
    """FigureEntry items for ``numbers`` in figure order (worker processes when jobs > 1;
    ``on_done``, ``on_wait``: progress, as :func:`glidecli.processes.parallel_map`'s)."""
    from ..pipeline import parallel_map, validate_all

    validate_all(spec, numbers)
    return parallel_map(figure_entry, [(spec, n, dpi) for n in numbers], jobs, on_done=on_done,
                        on_wait=on_wait)


def build(spec: Spec, numbers: Iterable[int] | None = None, jobs: int = 1,
          validity: bool | None = None, progress: Progress = SILENT) -> ReportData:
    """Everything the report shows, computed in memory: figures, checks, claims, errata, the
    flat-Earth validity map (its default, coarse grid), the second-order theory's (the 210
    cells of ``simulate --map``) and the provenance.  ``validity``: None computes the maps when
    the report has a figure of Secs. 5.3-5.4 (Figs. 12-31, whose closed forms the first
    judges), True always, False never.  ``progress`` hears of each phase."""
    from ..pipeline import run_verify
    from ..statements import all_claims, evaluate_all

    numbers = list(spec.figures) if numbers is None else list(numbers)
    errata = errata_text()
    progress.phase("report: figures", len(numbers))
    figures = compute_figures(spec, numbers, jobs, on_done=progress.step, on_wait=progress.beat)
    progress.phase("report: checks", len(numbers))
    checks = run_verify(spec, numbers, jobs, guard=True, on_done=progress.step,
                        on_wait=progress.beat)
    progress.phase("report: claims", len(all_claims()))
    claims = evaluate_all(spec, on_done=progress.step)
    where = second = None
    if validity or (validity is None and any(n in VALIDITY_FIGURES for n in numbers)):
        from ..pipeline import parallel_map
        from ..simulation.validity import validity_report

        def mapper(function, cells):        # the report's forked workers, not a spawned pool
            cells = list(cells)
            progress.phase("report: flat-Earth map", len(cells))
            return parallel_map(function, [(c,) for c in cells], jobs, on_done=progress.step,
                                on_wait=progress.beat)

        where = validity_report(jobs=jobs, dpi=VALIDITY_DPI, mapper=mapper)
        from ..simulation.second_order import second_order_map

        def cell_mapper(function, cells):      # each cell: the arguments of map_cell
            cells = list(cells)
            progress.phase("report: second-order map", len(cells))
            return parallel_map(function, cells, jobs, on_done=progress.step,
                                on_wait=progress.beat)

        second = second_order_map(dpi=VALIDITY_DPI, mapper=cell_mapper)
    return ReportData(spec_file=str(spec.file), figures=figures, checks=checks, claims=claims,
                      errata=errata, provenance=provenance(str(spec.file)), validity=where,
                      second_order=second)


# --------------------------------------------------------------------------- provenance
def spec_label(spec_file: object) -> str:
    """How the report names its spec: "default spec" for the one shipped in the package; a
    path that is not UTF-8 (held as lone surrogates) with its bytes as ``\xff`` escapes, so
    the HTML and the PDF can hold it."""
    spec_file = str(spec_file)
    if spec_file.startswith(DEFAULT_SPEC_PREFIX):
        return "default spec"
    return spec_file.encode("utf-8", "surrogateescape").decode("utf-8", "backslashreplace")


def git_commit() -> str:
    """The commit of the git checkout this package runs from, "" when unknown (not a checkout,
    no git, or the package is not tracked there); " (with local changes)" appended when tracked
    files differ from it.  Read-only: no index refresh, no lock taken."""
    import os
    import subprocess

    here = os.path.abspath(__file__)
    folder = os.path.dirname(os.path.dirname(here))      # the glidecli package
    env = {**os.environ, "GIT_OPTIONAL_LOCKS": "0", "LC_ALL": "C"}

    def git(*args):
        return subprocess.run(["git", "-C", folder, *args], capture_output=True, text=True,
                              timeout=10, env=env, stdin=subprocess.DEVNULL)

    try:
        head = git("rev-parse", "--verify", "-q", "HEAD")
        if head.returncode or git("ls-files", "--error-unmatch",
                                     os.path.relpath(here, folder)).returncode:
            return ""
        commit = head.stdout.strip()
        if not re.fullmatch(r"[0-9a-f]{40,64}", commit):
            return ""
        status = git("status", "--porcelain", "--untracked-files=no", "--", ".")
    except (OSError, subprocess.SubprocessError, ValueError):
        return ""
    return commit + (" (with local changes)" if status.returncode == 0 and status.stdout.strip()
                     else "")


def _build_date() -> str:
    """Today (UTC), or the date of ``SOURCE_DATE_EPOCH`` when set (reproducible builds)."""
    import datetime
    import os

    epoch = os.environ.get("SOURCE_DATE_EPOCH", "")
    if epoch.isdigit():
        moment = datetime.datetime.fromtimestamp(int(epoch), datetime.timezone.utc)
    else:
        moment = datetime.datetime.now(datetime.timezone.utc)
    return moment.date().isoformat()


def provenance(spec_file: str) -> list[tuple[str, str]]:
    """[(label, value)]: what made this report (date, versions, git commit, spec)."""
    import platform

    import matplotlib
    import numpy
    import scipy

    return [("date", _build_date()), ("glidecli", __version__),
            ("git commit", git_commit() or "unknown"),
            ("Python", platform.python_version()), ("numpy", numpy.__version__),
            ("scipy", scipy.__version__), ("matplotlib", matplotlib.__version__),
            ("spec", spec_label(spec_file))]


def data_provenance(data: ReportData) -> list[tuple[str, str]]:
    return data.provenance or provenance(data.spec_file)


# --------------------------------------------------------------------------- shared helpers
def png_size(data: bytes) -> tuple[int, int]:
    """(width, height) from a PNG's IHDR chunk; ValueError if ``data`` is not a PNG."""
    if data[:8] != b"\x89PNG\r\n\x1a\n" or data[12:16] != b"IHDR":
        raise ValueError("not a PNG")
    return struct.unpack(">II", data[16:24])


def csv_shape(data: bytes) -> tuple[list[str], int]:
    """(columns, number of data rows) of CSV bytes."""
    lines = data.decode("utf-8").splitlines()
    return (lines[0].split(",") if lines else []), max(len(lines) - 1, 0)


def shown_as_failure(check: Check) -> bool:
    from ..checks import is_failure

    return is_failure(check)


def _verdict_counts(claims: Iterable[tuple[Claim, Finding]]) -> dict[str, int]:
    counts: dict[str, int] = {}
    for _, finding in claims:
        counts[finding.verdict] = counts.get(finding.verdict, 0) + 1
    return counts


def summary_lines(data: ReportData) -> list[str]:
    """The summary, as plain sentences (the HTML and the PDF cover both show them)."""
    return [*_figures_sentences(data), _checks_sentence(data.checks),
            _verification_sentence(data.checks), deviations_sentence(),
            _claims_sentence(data.claims)]


def _figures_sentences(data: ReportData) -> list[str]:
    """How many of the report's figures, computed from which spec; which ones are missing."""
    numbers = [f.number for f in data.figures]
    missing = [n for n in REPORT_FIGURES if n not in numbers]
    label = spec_label(data.spec_file)
    source = "the default spec" if label == "default spec" else f"the spec {label}"
    lines = [f"{len(numbers)} of the report's {len(REPORT_FIGURES)} figures, computed from "
             f"{source}."]
    if missing:
        lines.append("Not in this report: " + _ranges(missing) + ".")
    return lines


def _checks_sentence(checks: Sequence[Check]) -> str:
    """The checks counted: verifications (and the largest finite deviation), validations, and
    validations over a spherical Earth."""
    ver = [c.verification for c in checks if c.verification is not None]
    val = [c for c in checks if c.validation is not None]
    text = f"{len(checks)} numerical checks: {len(ver)} verifications"
    finite = [v for v in ver if math.isfinite(v)]
    if finite:
        text += f" (largest deviation {max(finite):.3g})"
    text += f", {len(val)} validations against the unsimplified equations of motion"
    sph = [c for c in checks if c.spherical is not None]
    if sph:
        text += f" and {len(sph)} against them over a spherical Earth"
    return text + "."


def _verification_sentence(checks: Sequence[Check]) -> str:
    """The verifications above the limit (a bug), by figure and curve, or that there is none."""
    from ..checks import VERIFICATION_LIMIT

    bad = [c for c in checks if shown_as_failure(c)]
    if bad:
        return (f"{len(bad)} verification(s) above {VERIFICATION_LIMIT:g} "
                "(a closed form disagrees with its own model): "
                + ", ".join(f"Fig. {c.figure} {c.curve}" for c in bad) + ".")
    return f"Every verification is within {VERIFICATION_LIMIT:g}."


def _claims_sentence(claims: Sequence[tuple[Claim, Finding]]) -> str:
    counts = _verdict_counts(claims)
    return (f"{len(claims)} claims of the report checked: "
            + (", ".join(f"{k} {v}" for k, v in counts.items()) or "none") + ".")


def _ranges(numbers: Sequence[int]) -> str:
    """[1, 2, 3, 7] -> 'Figs. 1-3, 7'."""
    parts, start = [], None
    for i, n in enumerate(numbers):
        if start is None:
            start = n
        if i + 1 == len(numbers) or numbers[i + 1] != n + 1:
            parts.append(f"{start}" if start == n else f"{start}-{n}")
            start = None
    return ("Fig. " if len(numbers) == 1 else "Figs. ") + ", ".join(parts)


# --------------------------------------------------------------------------- the tables' columns
# Each table of the report stands after the paragraph that says what its columns are: these,
# the one text of both formats (typeset by .notation in each).
def deviations_sentence() -> str:
    """What the two kinds of deviation are (the cover's summary and the verification
    section): a verification deviation is an error, a validation deviation is not."""
    from ..checks import VERIFICATION_LIMIT

    return (f"A verification above {VERIFICATION_LIMIT:g} would be an error of glidecli (a "
            "closed form against its own simplified model); a validation is how far the "
            "report's simplified model is from the unsimplified equations of motion: a "
            "difference between two models, not an error.")


def verify_intro() -> str:
    """What the verification table's columns are (the paragraph before it, HTML and PDF)."""
    from ..checks import VERIFICATION_LIMIT

    return ("One row per checked quantity of a curve (fig, curve, quantity). Verification: the "
            "closed form against a numerical integration of the same simplified model (above "
            f"{VERIFICATION_LIMIT:g} is a bug, and the row is marked). Validation: the closed "
            "form against the unsimplified equations of motion over the flat Earth, what the "
            "report's approximation costs (a difference between models, not an error). "
            f"Spherical (Figs. 12-31): the same against the unsimplified equations over {SPHERE}, "
            "from the same entry state. Measure: how the three numbers are measured; note: "
            "where and how they were computed. An empty cell: the row has no such number.")


def claims_intro() -> str:
    """What the claims table's columns are (the paragraph before it, HTML and PDF)."""
    from ..statements import CONDITIONAL, FAILS, HOLDS

    return ("Every quantitative statement of the report, with the number computed behind it "
            "and a verdict. Claim: its name (glidecli claims); Sec.: the section of the report "
            "that makes it; the report says: its words; computed: the numbers behind it; "
            f"verdict: {HOLDS}, {CONDITIONAL} or {FAILS}; condition: the condition under "
            "which it holds, where there is one.")


def columns_intro(stem: str) -> str:
    """What the HTML's table of a figure's CSV columns holds."""
    return (f"The columns of {stem}.csv: each column as the file names it, its unit and its "
            "meaning.")


def preview_intro(stem: str, count: int) -> str:
    """What the HTML's preview of a figure's CSV holds."""
    return (f"The first {count} rows of {stem}.csv as written, one number a column (named "
            "above).")


PROOFS_INTRO = ("Each erratum (its number in the errata) and the tests, and claims, that prove "
                "its correction.")


def verify_rows(checks: Iterable[Check]) -> list[tuple[str, ...]]:
    from ..writers.verify_table import rows

    return rows(checks)


def claims_rows(claims: Iterable[tuple[Claim, Finding]]) -> list[tuple[str, ...]]:
    return [(c.key, c.section, f"“{c.statement}”", f.computed, f.verdict, f.condition)
            for c, f in claims]



def column_meanings(number: int) -> dict[str, Any]:
    """The data dictionary of figure ``number`` ({column: Column}), or {} if it has none."""
    from ..datadict import columns_of

    try:
        return columns_of(number)
    except KeyError:
        return {}



SPHERE = ("a spherical, non-rotating Earth (inverse-square gravity, centrifugal term, "
          f"R = {EARTH_RADIUS_FT:,.0f} ft)")
VALIDITY_WHAT = "the closed forms of Secs. 5.3-5.4 against a spherical Earth"


def validity_intro() -> str:
    """What the validity map is, in one paragraph (HTML and PDF)."""
    from ..simulation.validity import ANGLES_DEG, ENTRY_ALTITUDE_M, SPEED_RATIOS

    return ("Beyond the report: how far its flat-Earth closed forms are from the unsimplified "
            "equations of motion over a spherical, non-rotating Earth (R = 6371 km, "
            "g0 = 9.80665 m/s^2, exponential atmosphere rho0 = 1.225 kg/m^3, H = 7200 m), "
            f"entering at {ENTRY_ALTITUDE_M / 1000:g} km with {len(SPEED_RATIOS)} speeds "
            f"({SPEED_RATIOS[0]:g} to {SPEED_RATIOS[-1]:g} of the circular speed) and "
            f"{len(ANGLES_DEG)} angles ({ANGLES_DEG[0]:g} to {ANGLES_DEG[-1]:g} deg).  Re-entry: "
            "zero lift, m/(C_D S) = 1000 kg/m^2, the Sec. 5.3 peak deceleration, Eq. (74).  "
            "Skip: L/D = 1.5, m/(C_D S) = 400 kg/m^2, the Sec. 5.4 skip range, Eq. (93), against "
            "the spherical vehicle flown until it climbs back through the entry altitude.")


SECOND_ORDER_WHAT = "Chapman's second-order entry theory against a spherical Earth"


def _listed(values: Sequence[float]) -> str:
    """0, 0.3 and 1."""
    words = [f"{v:g}" for v in values]
    return words[0] if len(words) == 1 else ", ".join(words[:-1]) + " and " + words[-1]


def second_order_intro(cells: Sequence[dict[str, Any]]) -> str:
    """What the second-order validity map is, in one paragraph (HTML and PDF): its grid and
    vehicle as its cells and :func:`~glidecli.simulation.second_order.map_case` have them, what
    a cell's colour is, the contours, the dots."""
    from ..simulation import second_order as so

    ratios = sorted({c["speed_ratio"] for c in cells})
    angles = sorted({c["gamma1_deg"] for c in cells}, reverse=True)
    lifts = sorted({c["E"] for c in cells})
    betas = sorted({c["beta"] for c in cells})
    case = so.map_case(ratios[0], angles[0], lifts[0], betas[0])
    atm = case.atmosphere
    one, seven = so.contour_labels()
    rows = " and ".join(f"{what} ({'top' if k == 0 else 'bottom'} row)"
                        for k, (_, what) in enumerate(so.MAP_QUANTITIES))
    return ("Beyond the report: how far D. R. Chapman's second-order entry theory (the "
            "second_order column of glidecli simulate) is from the unsimplified equations of "
            "motion integrated over a spherical, non-rotating Earth "
            f"(R = {case.radius / 1000:g} km, g0 = {case.g0:g} m/s^2, exponential atmosphere "
            f"rho0 = {atm.rho0:g} kg/m^3, H = {atm.H:g} m), entering at {case.h1 / 1000:g} km "
            f"with {len(ratios)} speeds ({ratios[0]:g} to {ratios[-1]:g} of the circular speed) "
            f"and {len(angles)} angles ({angles[0]:g} to {angles[-1]:g} deg), "
            f"m/(C_D S) = {_listed(betas)} kg/m^2 and a {case.nose_radius:g} m nose radius, "
            f"at L/D = {_listed(lifts)} (a column of panels each).  A cell's colour is the "
            "log10 of |second order / spherical \u2212 1|, the relative error of the theory's "
            + rows
            + f" against the integration's; the contours mark {one} (black) and {seven} (red, "
            "dashed); a dot marks a cell that the verdict second_order_in_domain puts outside "
            "the theory's domain; a blank cell has no value.")


def unit_text(unit: str) -> str:
    """A CSV column's unit as the report prints it: "dimensionless" for "1", else the unit."""
    return "dimensionless" if str(unit).strip() in ("1", "[1]", "") else str(unit)


# The commands and file names of the developer notes, set in monospace by both formats
CODE_WORDS = (r"(glidecli (?:verify|claims|simulate --map|columns N|docs errata)"
              r"|[\w./-]+\.(?:csv|md|html))")


def code_mathtext(text: str) -> str:
    """``text`` with each of its :data:`CODE_WORDS` as a monospace mathtext word (the PDF):
    spaces kept, hyphens as U+2010 (mathtext draws "-" as a minus), underscores escaped."""
    def tt(match: re.Match[str]) -> str:
        word = match.group(1).replace("_", r"\_").replace("-", "\u2010").replace(" ", r"\ ")
        return r"$\mathtt{" + word + "}$"

    return re.sub(CODE_WORDS, tt, text.replace("$", r"\$"))


# What a developer needs and a reader does not: the appendix "For developers" of both formats
DEVELOPER_TITLE = "For developers"
DEVELOPER_NOTES = (
    "The verification table is glidecli verify; the claims table is glidecli claims; the "
    "flat-Earth and second-order validity maps are glidecli simulate --map (their CSVs: "
    "flat-earth-validity.csv and second-order-validity.csv).",
    "Each figure's CSV is figNN.csv (embedded in report.html); glidecli columns N and "
    "docs/CSV.md give the meaning and unit of every column.",
    "The errata's source is glidecli/data/ERRATA.md (glidecli docs errata prints it); the tests "
    "that prove each correction are listed below.",
)

