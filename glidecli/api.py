"""glidecli's Python API: the report's figures, checks and claims, and simulations of your own
vehicle, as data, for notebooks and scripts.

Three lines give any figure's data and plot, or a simulated entry::

    import glidecli
    fig19 = glidecli.figure(19)              # FigureData: arrays, units, marks
    fig19.to_pandas(); fig19.plot(ax)        # the CSV's long table; the figure on your Axes

    run = glidecli.simulate("examples/capsule.yaml")   # or a dict in the case-file schema
    run.summary.to_pandas(); run.history.to_pandas(); run.plot()

The report's closed forms are the functions of :mod:`glidecli.solver`'s section modules
(:mod:`~glidecli.solver.homogeneous`, :mod:`~glidecli.solver.shallow`,
:mod:`~glidecli.solver.sounding`, :mod:`~glidecli.solver.reentry`,
:mod:`~glidecli.solver.skip`, :mod:`~glidecli.solver.atmosphere`): each is vectorised numpy,
nondimensional as in the report, and names its equation and erratum.

Errors: a bad spec is a :class:`SpecError`, a bad case a :class:`CaseFileError` (both
:class:`InputError`, with ``file``, ``line`` and ``key``), an integration that did not reach
its end an :class:`IntegrationError`; an argument of the wrong type a TypeError naming it.  The
API validates exactly as the command line does (the same bounds and messages) and never
exits the interpreter; nothing is written unless asked (``to_csv``).

Version promise: the names in ``__all__`` and their documented parameters and attributes
follow the versioning rules of CHANGELOG.md.
"""
from __future__ import annotations

import math
import numbers
import os
from collections.abc import Iterable, Mapping, Sequence
from dataclasses import asdict, dataclass, field
from types import ModuleType
from typing import TYPE_CHECKING, Any, TypedDict

import numpy as np

from . import FIGURE_DPI, NOTEBOOK_DPI, REPORT_FIGURES
from .inputs import CaseFileError, InputError, SpecError
from .motion.integrate import IntegrationError

if TYPE_CHECKING:
    from typing import TypeAlias

    import pandas
    from matplotlib.axes import Axes
    from matplotlib.figure import Figure
    from numpy.typing import ArrayLike, NDArray

    from .pipeline import FigureResult
    from .simulation.case import Case
    from .simulation.closed_form import Prediction
    from .simulation.corridor import Corridor
    from .simulation.montecarlo import Outcome
    from .simulation.run import ModelRun
    from .spec import FigureSpec, Spec

    # The API's array types (stated here only).  A table's column: float64 for numbers, text
    # (numpy str_) for names, so its dtype is the column's, not the type's; a figure's column
    # is always float64 (NaN where a value does not exist).
    Column: TypeAlias = NDArray[Any]
    FloatColumn: TypeAlias = NDArray[np.float64]
    # What names a spec: None (the shipped one), a path to a spec file, or a loaded Spec
    SpecLike: TypeAlias = "str | os.PathLike[str] | Spec | None"
    # A case: a case file's path, or a mapping in the case-file schema
    CaseLike: TypeAlias = "str | os.PathLike[str] | Mapping[str, Any]"

__all__ = ["figure", "verify", "claims", "simulate", "montecarlo", "FigureData", "Simulation",
           "MonteCarlo", "Table",
           "InputError", "SpecError", "CaseFileError", "IntegrationError"]


class Mark(TypedDict):
    """A computed key point of a figure (``FigureData.marks``): where it is drawn, in the
    plotted columns' units, its text (None: a bare marker) and its y axis (0 the left, 1 the
    right)."""
    x: float
    y: float
    text: str | None
    axis: int


class Table:
    """Columns of equal length, by name: ``table["C"]`` is a numpy array, ``table.columns``
    the names in order, ``len(table)`` the rows; :meth:`to_pandas` gives a DataFrame.  A
    notebook shows it as an HTML table (its first and last rows, the units under the names).

    Notes
    -----
    Units: those of the data it holds, stated where it comes from (a figure's
    ``FigureData.units``, also ``table.units``; a simulation summary's ``unit`` column; a
    history's column names).
    """

    def __init__(self, columns: Iterable[str], data: Mapping[str, ArrayLike | Sequence[Any]],
                 units: Mapping[str, object] | None = None) -> None:
        self.columns: tuple[str, ...] = tuple(columns)
        self._data: dict[str, Column] = {name: np.asarray(data[name]) for name in self.columns}
        # {column: unit} where known (a figure's table), else empty
        self.units: dict[str, str] = {c: str(u) for c, u in (units or {}).items()
                                      if c in self._data}
        lengths = {len(v) for v in self._data.values()}
        if len(lengths) > 1:
            raise ValueError(f"columns of unequal length: {sorted(lengths)}")

    def __getitem__(self, name: str) -> Column:
        return self._data[name]

    def __len__(self) -> int:
        return len(next(iter(self._data.values()))) if self._data else 0

    def __repr__(self) -> str:
        from .writers.notebook import fit, listing

        size = f"<Table {len(self)} rows x {len(self.columns)} columns"
        return fit(f"{size}: {listing(self.columns, 290 - len(size))}>")

    def _repr_html_(self) -> str:
        from .writers.notebook import columns_table

        return columns_table(self.columns, self._data, self.units,
                             f"Table: {len(self)} rows × {len(self.columns)} columns")

    def to_numpy(self) -> Column:
        """The table as one 2-D array (columns in order; object dtype if any is text)."""
        return np.column_stack([self._data[c] for c in self.columns]) if self.columns else \
            np.empty((0, 0))

    def to_pandas(self) -> pandas.DataFrame:
        """A ``pandas.DataFrame`` with the same columns (pandas is an optional extra:
        ``pip install 'glidecli[pandas]'``)."""
        return _pandas().DataFrame({c: self._data[c] for c in self.columns})


def _pandas() -> ModuleType:
    try:
        import pandas
    except ImportError:
        raise ImportError("to_pandas() needs pandas, which glidecli does not install by "
                          "itself: pip install 'glidecli[pandas]' (or pip install pandas)"
                          ) from None
    return pandas


def _number(n: object) -> int:
    if isinstance(n, bool) or not isinstance(n, (int, np.integer)):
        raise TypeError(f"n: expected a figure number (an int {REPORT_FIGURES[0]}-"
                        f"{REPORT_FIGURES[-1]}), got {type(n).__name__} {n!r}"[:200])
    n = int(n)
    if n not in REPORT_FIGURES:
        raise ValueError(f"figure {n} does not exist (the report has Figs. "
                         f"{REPORT_FIGURES[0]}-{REPORT_FIGURES[-1]})")
    return n


def _spec(spec: SpecLike) -> Spec:
    """A loaded spec from None (the default), a path, or a loaded Spec."""
    from .spec import Spec, load_spec

    if spec is None:
        return load_spec()
    if isinstance(spec, Spec):
        return spec
    if isinstance(spec, (str, os.PathLike)):
        return load_spec(os.fspath(spec))
    raise TypeError(f"spec: expected None, a path or a Spec, got {type(spec).__name__}")


# --------------------------------------------------------------------------- figures
@dataclass(repr=False)
class FigureData:
    """One figure of the report, computed: its data in the CSV's long format (``table``:
    one row per plotted point, the columns of the data dictionary), each column's unit and
    meaning (``units``, ``meanings``; unit "1" is nondimensional), the computed key points
    (``marks``: knees, maxima, the grazing end, ...), and what it shows (``caption``,
    ``section``, ``equations``).  :meth:`plot` draws it on an Axes of yours.  A notebook
    shows it (the image ``glidecli fig N`` writes, the caption, the columns with their units,
    the marks); ``repr()`` is one line: the figure, its size, its curves, its first mark.

    Notes
    -----
    Units: ``units[column]`` for each column ("1" for the report's nondimensional variables,
    "deg", "ft", "ft/s", "s", "mi"); the marks are in the plotted columns' units.
    """
    number: int
    caption: str
    section: str
    equations: str
    table: Table
    units: dict[str, str]
    meanings: dict[str, str]
    marks: list[Mark] = field(default_factory=list)
    _spec: FigureSpec | None = field(default=None, repr=False)
    _result: FigureResult | None = field(default=None, repr=False)
    _png: bytes | None = field(default=None, init=False, repr=False, compare=False)

    @property
    def columns(self) -> tuple[str, ...]:
        return self.table.columns

    def _computed(self) -> tuple[FigureSpec, FigureResult]:
        """The figure's spec entry and result (what :func:`figure` computed)."""
        if self._spec is None or self._result is None:
            raise ValueError(f"Fig. {self.number}: no computed figure behind this FigureData "
                             "(make it with glidecli.figure(n))")
        return self._spec, self._result

    def __repr__(self) -> str:
        from .writers.notebook import fit, listing, number, plain, shorten

        caption = shorten(self.caption.rstrip("."), 80)
        text = f"<FigureData Fig. {self.number} (Sec. {self.section}) {caption!r}: " \
            f"{len(self.table)} rows x {len(self.columns)} columns"
        spec = self._spec
        if spec is not None and spec.family_name:
            values = [number(v) for v in spec.family]
            text += f"; {len(values)} curves, {spec.family_name} = {listing(values, 60)}"
        labelled = [m for m in self.marks if m["text"]] or self.marks
        if labelled:
            m = labelled[0]
            what = shorten(plain(m["text"]), 60) + " at " if m["text"] else "first mark at "
            text += f"; {what}({number(m['x'])}, {number(m['y'])})"
        return fit(text + ">")

    def _repr_png_(self) -> bytes:
        """The image as ``glidecli fig N`` writes it, at a notebook's resolution
        (:data:`~glidecli.NOTEBOOK_DPI`; made once)."""
        if self._png is None:
            from .writers.plot import Renderer

            self._png = Renderer().render(*self._computed(), "png", dpi=NOTEBOOK_DPI)
        return self._png

    def _repr_html_(self) -> str:
        from .writers.notebook import figure_html

        columns = [(c, self.units.get(c, ""), self.meanings.get(c, "")) for c in self.columns]
        return figure_html(f"Fig. {self.number}. {self.caption}",
                           f"Sec. {self.section}; {self.equations}", self._repr_png_(),
                           columns, self.marks,
                           f"{len(self.table)} rows × {len(self.columns)} columns")

    def __getitem__(self, name: str) -> FloatColumn:
        """A column as an array (NaN where the value does not exist at a point)."""
        return self.table[name]

    def to_pandas(self) -> pandas.DataFrame:
        """The long table as a ``pandas.DataFrame`` (as ``glidecli fig N`` writes the CSV)."""
        return self.table.to_pandas()

    def csv_text(self) -> str:
        """The CSV exactly as ``glidecli fig N`` writes it."""
        from .writers.csvfile import csv_text

        return csv_text(self._computed()[1])

    def to_csv(self, path: str | os.PathLike[str]) -> str:
        """Write :meth:`csv_text` to ``path`` (atomically); returns the path."""
        from .writers.atomic import atomic_write_text

        path = _target(path)
        atomic_write_text(path, self.csv_text())
        return path

    def plot(self, ax: Axes | None = None) -> Axes:
        """Draw the figure (its curves, marks, scales, secondary axes, insets and legend) on
        the matplotlib Axes ``ax`` (the caption as its title; your figure keeps its size and
        layout), or, when None, on a new Figure that is the one ``glidecli fig N`` writes:
        drawn by the same figure factory, its size, resolution (:data:`~glidecli.FIGURE_DPI`,
        what ``savefig`` uses), style, title, margins and legend.  No pyplot; the Axes
        returned then shows its figure at the end of a notebook cell (at
        :data:`~glidecli.NOTEBOOK_DPI`).  Returns the Axes drawn on (the main one)."""
        fig_spec, result = self._computed()
        if ax is None:
            from .writers.plot import draw, new_figure

            own = draw(fig_spec, result, FIGURE_DPI, new_figure(FIGURE_DPI, shown=True))
            main: Axes = own.axes[0]
            return main
        if not hasattr(ax, "plot") or not hasattr(ax, "figure"):
            raise TypeError(f"ax: expected a matplotlib Axes or None, got {type(ax).__name__}")
        from .writers.plot import draw_on_axes

        drawn: Axes = draw_on_axes(fig_spec, result, ax)
        return drawn


def _target(path: object) -> str:
    """The path of a file to write, checked: text or path-like, not a folder."""
    if not isinstance(path, (str, os.PathLike)):
        raise TypeError(f"path: expected a str or os.PathLike, got {type(path).__name__}")
    path = os.fspath(path)
    if not isinstance(path, str) or not path:
        raise ValueError(f"path: expected a file name, got {path!r}"[:200])
    if os.path.isdir(path):
        raise IsADirectoryError(21, "a folder: to_csv writes a file (give its name)", path)
    return path


def _with_overrides(spec: Spec, number: int, overrides: object) -> Spec:
    """``spec`` with figure ``number``'s entry changed by ``overrides`` (nested mappings
    merged into the entry, anything else replacing its value), checked as the spec is."""
    import copy

    from .spec import Spec, figure_spec

    if not isinstance(overrides, Mapping):
        raise TypeError(f"overrides: expected a mapping (e.g. {{'family': {{'C': [30, 100]}}}}),"
                        f" got {type(overrides).__name__}")
    changes = _plain(overrides, "overrides")      # cycles and bombs refused before any merge
    where, raw = spec.figure(number).located()
    entry = copy.deepcopy(raw)

    def merge(into: dict[str, Any], changes: Mapping[str, Any]) -> None:
        for key, value in changes.items():
            if isinstance(value, dict) and isinstance(into.get(key), dict):
                merge(into[key], value)
            else:
                into[key] = value

    merge(entry, changes)
    figures = dict(spec.figures)
    figures[number] = figure_spec(number, entry, where)
    return Spec(file=spec.file, constants=spec.constants, figures=figures)


def figure(n: int, spec: SpecLike = None, overrides: Mapping[str, Any] | None = None
           ) -> FigureData:
    """Figure ``n`` of the report (1-31), computed from the default spec or from ``spec`` (a
    path to a spec file, or a loaded spec), with ``overrides`` of its entry.

    Parameters
    ----------
    n : int
        The figure number.
    spec : None, str, os.PathLike or glidecli.spec.Spec
        The spec; None: the one shipped with glidecli.
    overrides : mapping, optional
        Changes to the figure's entry of the spec, merged into it and checked exactly as the
        spec is (the same bounds and messages), e.g. ``{"family": {"C": [30, 100, 3000]}}``
        for one more curve, or ``{"params": {"eta1": 8}}``.

    Returns
    -------
    FigureData
        Its long table (columns and units of the data dictionary), marks and texts.

    Raises
    ------
    TypeError, ValueError
        ``n`` not an int, or not a figure of the report.
    SpecError
        The spec (or an override) is invalid, or does not declare figure ``n``.

    Notes
    -----
    Units: each column's unit is ``FigureData.units[column]`` ("1": the report's
    nondimensional variables, "deg", "ft", "ft/s", "s", "mi"), as in the data dictionary.
    """
    from .datadict import columns_of
    from .pipeline import compute, validate_all

    number = _number(n)
    loaded = _spec(spec)
    if overrides is not None:
        loaded = _with_overrides(loaded, number, overrides)
    # the plot fields too, as `glidecli fig` checks them (a figure's check's inputs are its
    # check's to validate: verify)
    validate_all(loaded, [number], checks=False)
    fig, result = compute(loaded, number)
    described = columns_of(number)
    units = {c: described[c].unit for c in result.columns if c in described}
    table = Table(result.columns, {c: result.column(c) for c in result.columns}, units)
    marks = [Mark(x=m.x, y=m.y, text=m.text, axis=m.axis) for m in result.marks]
    return FigureData(number, fig.caption, fig.section, fig.equations, table, units,
                      {c: described[c].description for c in result.columns if c in described},
                      marks, fig, result)


# --------------------------------------------------------------------------- checks, claims
def verify(n: int | None = None, spec: SpecLike = None, jobs: int = 1) -> Table:
    """The numerical checks of figure ``n`` (every declared figure when None), as
    ``glidecli verify`` computes them, one row per check: ``figure``, ``curve`` (its label),
    ``family_value`` and ``key`` (the curve and the CSV column checked, as data),
    ``quantity``, ``verification`` (the closed form against its own model: ~1e-10),
    ``validation`` (against the full equations, flat Earth), ``spherical`` (the same over a
    spherical Earth, Figs. 12-31), ``measure``, ``note``; NaN where a number does not apply.
    ``jobs``: worker processes.

    Notes
    -----
    Units: the deviations are relative (dimensionless) unless ``measure`` says otherwise;
    ``family_value`` is in the unit of the figure's family column.
    """
    from .pipeline import run_verify

    jobs = _jobs(jobs)
    loaded = _spec(spec)
    numbers = list(loaded.figures) if n is None else [_number(n)]
    if n is not None:
        loaded.figure(numbers[0])
    checks = run_verify(loaded, numbers, jobs, guard=True)
    rows = [asdict(c) for c in checks]
    names = list(rows[0]) if rows else []
    return Table(names, {k: [_nan(r[k]) for r in rows] for k in names})


MAX_JOBS = 64           # as `glidecli --jobs`


def _jobs(jobs: object) -> int:
    """``jobs`` checked as ``--jobs`` is: an int from 1 to :data:`MAX_JOBS`."""
    if isinstance(jobs, bool) or not isinstance(jobs, (int, np.integer)):
        raise TypeError(f"jobs: expected an int (worker processes, 1-{MAX_JOBS}), got "
                        f"{type(jobs).__name__}")
    if not 1 <= jobs <= MAX_JOBS:
        raise ValueError(f"jobs: expected 1-{MAX_JOBS} worker processes, got {int(jobs)}")
    return int(jobs)


def _nan(value: object) -> object:
    return math.nan if value is None else value


def claims(spec: SpecLike = None) -> Table:
    """Every quantitative statement of the report (those whose figures the spec declares),
    with the number computed behind it: ``key``, ``section``, ``statement`` (the report's
    words), ``computed``, ``verdict`` (holds / holds with a condition / does not hold),
    ``condition``.

    Notes
    -----
    Units: the computed numbers are text, with their units in the text (mi, ft, %).
    """
    from .statements import evaluate_all

    results = evaluate_all(_spec(spec))
    return Table(("key", "section", "statement", "computed", "verdict", "condition"), {
        "key": [c.key for c, _ in results], "section": [c.section for c, _ in results],
        "statement": [c.statement for c, _ in results],
        "computed": [f.computed for _, f in results], "verdict": [f.verdict for _, f in results],
        "condition": [f.condition for _, f in results]})


# --------------------------------------------------------------------------- simulate
@dataclass(repr=False)
class Simulation:
    """A simulated entry: the validated ``case`` (SI inside), the ``runs`` by model ("flat",
    "spherical"), the closed form's ``prediction``, and as tables in the case file's units:
    ``summary`` (quantity, unit, closed_form, flat, spherical, second_order: the rows of
    ``glidecli simulate``'s summary CSV) and ``history`` (the time-history CSV's columns, long
    format by model: the runs' values unrounded, the CSV prints them to 12 digits).
    ``corridor``: the entry corridor when the case asks for one (its ``corridor`` block or
    ``max_load``): a ``glidecli.simulation.corridor.Corridor`` of the case's models, the closed
    form and the second-order theory (``second_order``, each of its edges with the theory's
    domain verdict ``inside``), its captured ``intervals`` (each with a ``width`` only between
    two boundaries found, NaN with ``at_least`` where an end is the search's limit), its
    ``boundaries`` and, per model without one, why there is no corridor (``empty``); ``notes``:
    how each run ended, which closed form, its domain.
    A notebook shows it (the image ``glidecli simulate`` writes, the summary table, the
    corridor, the notes); ``repr()`` is one line: the case, its runs, the peak load factor and
    the range by model.

    Notes
    -----
    Units: the case file's (SI: m, m/s, kg; english: ft, ft/s, slug), the summary's ``unit``
    column per row, the history's in its column names (``altitude_m``, ``q_Pa``,
    ``heat_flux_W_cm2``, ...); ``case`` and ``runs`` hold SI.
    """
    case: Case
    runs: dict[str, ModelRun]
    prediction: Prediction
    summary: Table
    history: Table
    notes: list[str]
    corridor: Corridor | None = None
    _png: bytes | None = field(default=None, init=False, repr=False, compare=False)

    def _row(self, quantity: str) -> dict[str, Any] | None:
        """The summary row whose quantity is ``quantity`` (or starts with it and "_"), or
        None."""
        names = [str(q) for q in self.summary["quantity"]]
        for k, name in enumerate(names):
            if name == quantity or name.startswith(quantity + "_"):
                return {c: self.summary[c][k] for c in self.summary.columns}
        return None

    def _headline(self, quantity: str, label: str) -> str:
        """``label 25.46 g flat, 9.96 g spherical, 5.39 g closed form``: a summary row."""
        from .writers.notebook import number

        row = self._row(quantity)
        if row is None:
            return ""
        unit = "" if row["unit"] == "1" else f" {row['unit']}"
        parts = [f"{number(row[m])}{unit} {m}" for m in ("flat", "spherical") if m in self.runs]
        if math.isfinite(float(row["closed_form"])):
            parts.append(f"{number(row['closed_form'])}{unit} closed form")
        return f"; {label} " + ", ".join(parts)

    def __repr__(self) -> str:
        from .writers.notebook import fit, shorten

        case = self.case
        section = f"Sec. {self.prediction.section}" if self.prediction.section else "none"
        runs = " and ".join(f"{m} ({len(r.t)} points)" for m, r in self.runs.items())
        text = (f"<Simulation {shorten(repr(str(case.name)), 40)} ({case.units.name} units, "
                f"closed form {section}): {runs}"
                + self._headline("peak_load_factor_g", "peak load factor")
                + self._headline("range", "range") + f"; {len(self.notes)} notes"
                + (f"; corridor for {self.corridor.max_load:g} g" if self.corridor else "")
                + ">")
        return fit(text)

    def _repr_png_(self) -> bytes:
        """The image as ``glidecli simulate`` writes it, at a notebook's resolution
        (:data:`~glidecli.NOTEBOOK_DPI`; made once)."""
        if self._png is None:
            from .simulation.output import render_image

            self._png = render_image(self.case, self.runs, self.prediction, "png",
                                     dpi=NOTEBOOK_DPI)
        return self._png

    def _repr_html_(self) -> str:
        from .simulation.corridor import corridor_text
        from .writers.notebook import columns_table, simulation_html

        section = f"Sec. {self.prediction.section}" if self.prediction.section else "none"
        heading = (f"{self.case.name} ({self.case.units.name} units): "
                   f"{' and '.join(self.runs)} Earth; closed form {section}")
        summary = columns_table(self.summary.columns, self.summary._data,   # every row
                                caption=f"summary: {len(self.summary)} quantities",
                                full=len(self.summary))
        corridor = None if self.corridor is None else corridor_text(self.corridor,
                                                                    self.case.units)
        return simulation_html(heading, self._repr_png_(), summary, self.notes, corridor)

    def plot(self, figure: Figure | None = None) -> Figure:
        """The simulate figure (altitude against downrange and speed, load factor against
        time, heat flux with a nose radius) drawn into ``figure`` (a matplotlib Figure; a new
        one, without pyplot, when None, that shows itself at the end of a notebook cell);
        returns the Figure."""
        from matplotlib.figure import Figure

        from .simulation.output import SIMULATE_RC, draw_simulation, new_simulation_figure
        from .writers.plot import rc_style

        if figure is not None and not isinstance(figure, Figure):
            raise TypeError(f"figure: expected a matplotlib Figure or None, got "
                            f"{type(figure).__name__}")

        with rc_style(SIMULATE_RC):       # one thread at a time: rcParams left as found
            drawn: Figure = new_simulation_figure(self.case) if figure is None else figure
            draw_simulation(drawn, self.case, self.runs, self.prediction)
        return drawn


def _case(case: object, name: str) -> Case:
    """A validated Case from a path or a mapping in the case-file schema."""
    from .simulation.case import case_from_tree, load_case

    if isinstance(case, (str, os.PathLike)):
        return load_case(os.fspath(case))
    if isinstance(case, Mapping):
        return case_from_tree(_plain(case, "case"), "<case>", name, line=None)
    raise TypeError(f"case: expected a path or a mapping in the case-file schema, got "
                    f"{type(case).__name__}")


MAX_NODES = 100_000     # values in an argument's tree: a spec entry or a case has hundreds
MAX_DEPTH = 64          # nesting: the schemas are at most four deep


def _plain(node: object, argument: str) -> Any:
    """Nested mappings and sequences (numpy arrays and scalars too) as the YAML loader's
    plain types (dicts, lists, numbers).  A tree that contains itself, nests deeper than
    :data:`MAX_DEPTH` or holds more than :data:`MAX_NODES` values (a shared-structure bomb:
    a few lists referring to each other expand to billions) is refused with a ValueError
    naming ``argument`` and where, after at most MAX_NODES steps; so is more text in all
    than a spec file may hold (:data:`~glidecli.spec.MAX_SPEC_BYTES` characters: a 10 MB
    note is no figure's)."""
    from .spec import MAX_SPEC_BYTES

    budget = [MAX_NODES]
    text = [MAX_SPEC_BYTES]
    active: set[int] = set()

    def walk(node: object, where: str) -> Any:
        budget[0] -= 1
        if budget[0] < 0:
            raise ValueError(f"{argument}: more than {MAX_NODES:,} values (lists or mappings "
                             "shared many times over?); refused")
        if isinstance(node, np.ndarray):
            node = node.tolist()
        elif isinstance(node, np.generic):
            return node.item()
        if isinstance(node, str):
            text[0] -= len(node)
            if text[0] < 0:
                raise ValueError(f"{argument}{where[:200]}: more than {MAX_SPEC_BYTES:,} "
                                 "characters of text in all (what a spec file may hold); "
                                 "refused")
        if not isinstance(node, (Mapping, list, tuple)):
            return node
        if id(node) in active:
            raise ValueError(f"{argument}{where} contains itself (a cycle); refused")
        if len(active) >= MAX_DEPTH:
            raise ValueError(f"{argument}{where[:200]}: nested deeper than {MAX_DEPTH} "
                             "levels; refused")
        active.add(id(node))
        try:
            if isinstance(node, Mapping):
                return {k: walk(v, f"{where}[{k!r}]"[:300]) for k, v in node.items()}
            return [walk(v, f"{where}[{i}]"[:300]) for i, v in enumerate(node)]
        finally:
            active.discard(id(node))

    return walk(node, "")


def _name(name: object) -> str:
    """``name`` checked as a case file's ``name`` key is: text, not blank, at most
    MAX_NAME_CHARS characters."""
    from .simulation.case import MAX_NAME_CHARS

    if not isinstance(name, str):
        raise TypeError(f"name: expected text, got {type(name).__name__}")
    if not name.strip():
        raise ValueError("name: expected a non-empty text")
    try:
        name.encode("utf-8")
    except UnicodeEncodeError as err:
        raise ValueError(f"name: not valid text (a lone surrogate at character {err.start})"
                         ) from None
    if len(name) > MAX_NAME_CHARS:
        raise ValueError(f"name: at most {MAX_NAME_CHARS} characters, got {len(name):,}")
    return name


def simulate(case: CaseLike, *, max_load: float | None = None, name: str = "case"
             ) -> Simulation:
    """Simulate a case over a flat and a spherical Earth beside the report's closed forms,
    as ``glidecli simulate`` does.

    Parameters
    ----------
    case : str, os.PathLike or mapping
        A case file, or a mapping in the case-file schema (validated exactly as a file:
        the same bounds and messages, the key named).
    max_load : float, optional
        [g] also search the entry corridor for this peak load factor (a case's own
        ``corridor`` block asks for it too).
    name : str
        The name of a case given as a mapping without a ``name`` key.

    Returns
    -------
    Simulation

    Raises
    ------
    CaseFileError
        The case is invalid (``file:line: key: message``; a mapping has no lines).
    IntegrationError
        A run did not reach its end.

    Notes
    -----
    Units: the summary and the history are in the case file's units (see
    :class:`Simulation`); ``max_load`` is in g (multiples of the planet's g0).
    """
    from .simulation.batch import prediction_of
    from .simulation.output import SUMMARY_HEADER, history_columns, notes_for, summary_rows
    from .simulation.run import simulate_case

    if isinstance(max_load, np.generic):
        max_load = max_load.item()
    if max_load is not None and (isinstance(max_load, bool) or not isinstance(
            max_load, (int, float))):
        raise TypeError(f"max_load: expected a number (a peak load factor in g) or None, got "
                        f"{type(max_load).__name__}")
    if max_load is not None and not 0 < max_load <= 1000:      # NaN fails this too
        raise ValueError(f"max_load: a peak load factor in (0, 1000] g, got {max_load!r}")
    _name(name)
    loaded = _case(case, name)
    runs = simulate_case(loaded)
    pred = prediction_of(loaded)
    rows = summary_rows(loaded, runs, pred)
    summary = Table(SUMMARY_HEADER, {k: [r[i] for r in rows]
                                     for i, k in enumerate(SUMMARY_HEADER)})
    columns = history_columns(loaded, runs)       # the time-history CSV's, unrounded
    history = Table(columns, columns)
    result = Simulation(loaded, runs, pred, summary, history, notes_for(loaded, runs, pred))
    limit = max_load if max_load is not None else loaded.corridor_max_load
    if limit is not None:
        from .simulation.corridor import corridor

        result.corridor = corridor(loaded, float(limit))
    return result


# --------------------------------------------------------------------------- montecarlo
class MonteCarlo:
    """A Monte Carlo run of a case under its dispersions, as ``glidecli montecarlo`` makes it:
    ``table`` (the per-sample table, ``CASE-mc.csv``'s columns: one row per sample and
    model), ``summary`` (``CASE-mc-summary.csv``: per quantity and model n, mean, std, min,
    the 0.135/2.275/50/97.725/99.865 percentiles, max), ``probabilities``
    (``CASE-mc-probabilities.csv``: captured, within the limits, all, with 95% Wilson
    intervals), ``digest`` (a SHA-256 of the per-sample CSV: equal digests, equal results)
    and :meth:`plot` (``CASE-mc.png``'s figure).

    Units: the case file's, as ``glidecli simulate`` writes them (each column's name carries
    its unit: ``range_km``, ``peak_heat_flux_W_cm2``; load factors in g); the dispersed
    inputs in the case file's units."""

    def __init__(self, outcome: Outcome) -> None:
        from .simulation import montecarlo as mc

        self.outcome = outcome
        self.case: Case = outcome.case
        self.samples: int = outcome.samples
        self.seed: int = outcome.seed
        self.table = Table(mc.per_sample_header(outcome), mc.table_columns(outcome))
        stats = mc.statistics(outcome)
        self.summary = Table(mc.STAT_HEADER, {k: [r[i] for r in stats]
                                              for i, k in enumerate(mc.STAT_HEADER)})
        probs = mc.probabilities(outcome)
        self.probabilities = Table(mc.PROB_HEADER, {k: [r[i] for r in probs]
                                                    for i, k in enumerate(mc.PROB_HEADER)})
        self.digest = mc.digest(outcome)

    def __repr__(self) -> str:
        return (f"<MonteCarlo {self.case.name}: {self.samples} samples, seed {self.seed}, "
                f"{len(self.outcome.plan.dispersions)} dispersed keys>")

    def summary_text(self, format: str = "text") -> str:
        """The summary as the command prints it (text, markdown, csv, json)."""
        from .simulation.montecarlo import summary_text

        return summary_text(self.outcome, format)

    def plot(self, dpi: int = NOTEBOOK_DPI) -> Figure:
        """The Monte Carlo figure (a matplotlib Figure on its own Agg canvas), at ``dpi``
        (default: a notebook's, :data:`~glidecli.NOTEBOOK_DPI`)."""
        from .simulation.mc_plot import figure

        return figure(self.outcome, dpi)


def montecarlo(case: CaseLike, *, samples: int | None = None, seed: int | None = None,
               scheduler: str | None = None, scheduler_file: str | None = None,
               jobs: int = 1, batch: int | None = None, name: str = "case") -> MonteCarlo:
    """Run a case under the dispersions of its ``dispersions:`` block, as ``glidecli
    montecarlo`` does.

    Parameters
    ----------
    case : str, os.PathLike or mapping
        A case file, or a mapping in the case-file schema (with ``dispersions`` and
        optionally ``montecarlo``).
    samples, seed : int, optional
        Samples 0 (the nominal case) to N-1, and the seed of the draws (defaults: the
        ``montecarlo`` block's, else 200 and 0).
    scheduler : str, optional
        None: this process (``jobs`` forked workers); ``"dask-local"``: a Dask LocalCluster
        of ``jobs`` workers; ``"tcp://HOST:PORT"``: a running Dask scheduler.
    scheduler_file : str, optional
        The scheduler file of a running Dask scheduler.
    jobs, batch : int
        Worker processes, and samples per task (the results depend on neither).

    Returns
    -------
    MonteCarlo

    Raises
    ------
    CaseFileError
        The case or its dispersions are invalid, or a draw makes an invalid case.

    Notes
    -----
    Units: the dispersions and the results in the case file's units (see
    :class:`MonteCarlo`).
    """
    from .simulation.dispersions import MAX_SAMPLES, MAX_SEED, load_plan, read_plan
    from .simulation.engines import execute

    checked: dict[str, int | None] = {}
    for what, value, top in (("samples", samples, MAX_SAMPLES), ("seed", seed, MAX_SEED),
                             ("jobs", jobs, 64), ("batch", batch, 100_000)):
        low = 0 if what == "seed" else 1
        # any integer (numpy's too), not a bool; jobs has no default to fall back on
        if value is None and what != "jobs":
            checked[what] = None
            continue
        if isinstance(value, (bool, np.bool_)) or not isinstance(value, numbers.Integral) \
                or not low <= int(value) <= top:
            raise ValueError(f"{what}: an integer from {low} to {top:,}, got {value!r}")
        checked[what] = int(value)
    samples, seed, batch = checked["samples"], checked["seed"], checked["batch"]
    jobs = checked["jobs"] or 1
    if isinstance(case, (str, os.PathLike)):
        plan = load_plan(os.fspath(case))
    else:
        nominal = _case(case, name)
        tree = _plain(case, "case")
        if "name" not in tree:
            tree["name"] = name
        plan = read_plan(tree, nominal, "<case>", line=None)
    return MonteCarlo(execute(plan, samples, seed, batch, jobs, scheduler, scheduler_file))
