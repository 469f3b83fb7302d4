"""What a figure computes: a table (the CSV) and the curves to draw (the PNG).

Figure modules build these from the solver; the writers render them.  Nothing here does I/O.
"""
from __future__ import annotations

from collections.abc import Callable, Iterable, Mapping, Sequence
from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Any, Generic, Protocol, TypeVar

if TYPE_CHECKING:
    import numpy as np

# numpy is imported inside the functions that compute: what only names results (a verify or
# claims run with nothing to compute, the command line's help) then starts without it.

SOLID, DOTTED, DASHDOT, DASHED = "solid", "dotted", "dashdot", "dashed"


class GridPoints(Protocol):
    """What :func:`grid` reads of a grid: a :class:`glidecli.inputs.validators.GridSpec`
    (named by its shape: this module imports no other layer)."""

    @property
    def start(self) -> float: ...
    @property
    def stop(self) -> float | None: ...
    @property
    def n(self) -> int: ...
    @property
    def spacing(self) -> str: ...


class FamilyEntry(Protocol):
    """What the labels and the overlay table read of a figure's validated spec entry (a
    :class:`glidecli.spec.FigureSpec`): its family and its plot settings."""

    @property
    def family_name(self) -> str | None: ...
    @property
    def family(self) -> tuple[float, ...]: ...
    @property
    def plot(self) -> Mapping[str, Any]: ...


@dataclass
class Curve:
    """One line on the plot.  ``group`` picks the colour (one per family value; None: black),
    ``axis`` 0 is the left y axis and 1 the right one (twin axis)."""
    x: np.ndarray
    y: np.ndarray
    label: str | None = None
    style: str = SOLID
    group: int | None = 0
    axis: int = 0
    width: float = 1.6
    guide: bool = False      # a reference line (grey), not a family member


@dataclass
class Mark:
    """A point worth seeing (computed by the solver, never typed into the spec): a marker at
    (x, y) with an optional text; ``group`` colours it as a family member (None: black)."""
    x: float
    y: float
    text: str | None = None
    group: int | None = None
    marker: str = "o"
    axis: int = 0
    offset: tuple[float, float] = (4.0, 4.0)     # of the text from the marker, in points
    align: str = "left"


@dataclass
class Span:
    """A shaded band of x values (``axis`` "x") or y values ("y"), with an optional text."""
    lo: float
    hi: float
    axis: str = "x"
    text: str | None = None


@dataclass
class Annotation:
    """A text at (x, y) in axes coordinates (0-1), e.g. the name of a region."""
    x: float
    y: float
    text: str
    align: str = "center"


@dataclass
class SecondaryAxis:
    """A second, physical scale on an axis: physical = factor * value ** power (power 1: a
    plain factor; 0.5: e.g. an entry speed from an energy).  ``side`` "x" puts it on top, "y"
    on the right."""
    side: str
    factor: float
    label: str
    power: float = 1.0

    def forward(self, value: Any) -> np.ndarray:
        """The physical value of a primary-axis value."""
        import numpy as np

        value = np.asarray(value, dtype=float)
        if self.power == 1.0:
            return value * self.factor
        with np.errstate(invalid="ignore"):
            return self.factor * np.sign(value) * np.abs(value) ** self.power

    def inverse(self, physical: Any) -> np.ndarray:
        """The primary-axis value of a physical value."""
        import numpy as np

        physical = np.asarray(physical, dtype=float)
        if self.power == 1.0:
            return physical / self.factor
        ratio = physical / self.factor
        return np.sign(ratio) * np.abs(ratio) ** (1.0 / self.power)


@dataclass
class Inset:
    """A small second plot inside the axes, at ``bounds`` (x0, y0, width, height in axes
    coordinates, placed where it covers no data)."""
    bounds: tuple[float, float, float, float]
    curves: list[Curve]
    xlabel: str = ""
    ylabel: str = ""
    marks: list[Mark] = field(default_factory=list)
    xscale: str = "linear"
    yscale: str = "linear"
    xlim: tuple[float, float] | None = None
    ylim: tuple[float, float] | None = None


@dataclass
class FigureResult:
    """A figure's data.  ``columns`` are the CSV header (contract columns first); ``data`` has
    one row per plotted point, NaN where a value does not exist (written as an empty field).
    The rest is presentation: marks, shaded spans, annotations, physical secondary scales,
    insets, a note under the axes (normalisation, reference speed; wrapped to the figure's
    width) and the aspect: "equal", or the drawn length of a y unit over that of an x unit (a
    number: the vertical exaggeration); the figure is then sized to its axes."""
    number: int
    columns: tuple[str, ...]
    data: np.ndarray
    curves: list[Curve] = field(default_factory=list)
    notes: list[str] = field(default_factory=list)
    marks: list[Mark] = field(default_factory=list)
    spans: list[Span] = field(default_factory=list)
    annotations: list[Annotation] = field(default_factory=list)
    secondary: list[SecondaryAxis] = field(default_factory=list)
    insets: list[Inset] = field(default_factory=list)
    note: str = ""
    aspect: str | float | None = None

    def column(self, name: str) -> np.ndarray:
        return self.data[:, self.columns.index(name)]


def grid(spec: GridPoints, stop: float | None = None) -> np.ndarray:
    """The points of a :class:`glidecli.spec.GridSpec` (``stop`` overrides an open end)."""
    import numpy as np

    start, end = spec.start, spec.stop if stop is None else stop
    if end is None:
        raise ValueError("grid has no stop")
    if spec.spacing == "log":
        sign = 1.0 if start > 0 else -1.0
        return sign * np.geomspace(abs(start), abs(end), spec.n)
    return np.linspace(start, end, spec.n)


def long_table(number: int, columns: Sequence[str], blocks: Iterable[Mapping[str, Any]],
               curves: Iterable[Curve] = (), notes: Iterable[str] = ()) -> FigureResult:
    """Stack per-family blocks (each a dict column -> array, scalars broadcast) into one table.

    Blocks are written in the order given; each must carry every column.  Infinite values are
    a bug in the caller and raise; NaN means "does not exist here".
    """
    import numpy as np

    parts = []
    for block in blocks:
        n = max(np.size(v) for v in block.values())
        cols = [np.broadcast_to(np.asarray(block[c], dtype=float), (n,)) for c in columns]
        parts.append(np.column_stack(cols))
    data = np.vstack(parts) if parts else np.empty((0, len(columns)))
    if np.isinf(data).any():
        bad = [columns[j] for j in range(len(columns)) if np.isinf(data[:, j]).any()]
        raise ValueError(f"figure {number}: infinite values in column(s) {', '.join(bad)}")
    return FigureResult(number, tuple(columns), data, list(curves), list(notes))


@dataclass
class Check:
    """One line of ``glidecli verify``: for a figure's curve (family value), the closed form
    against a numerical integration of the same simplified model (``verification``) and against
    the unsimplified equations of motion (``validation``).  Both are maximum relative
    deviations unless ``measure`` says otherwise; None where it does not apply.

    ``curve`` and ``quantity`` are display text; ``family_value`` (the family or validation
    value the row is measured at, None for a row of the whole figure) and ``key`` (the quantity,
    stable: the CSV column it checks where there is one, e.g. "alpha_max", "xi_total") identify
    the row for the code (the spherical column is looked up by them)."""
    figure: int
    curve: str
    quantity: str
    verification: float | None
    validation: float | None
    spherical: float | None = None
    measure: str = "max rel. dev."
    note: str = ""
    family_value: float | None = None
    key: str = ""

    @classmethod
    def from_dict(cls, row: object) -> Check | None:
        """The Check that ``row`` holds (a JSON object as ``dataclasses.asdict`` wrote it:
        ``glidecli verify``'s cache), or None where it is not one: not a mapping, a key
        missing or extra, a value not of its field's type (an int for a float is one)."""
        if not isinstance(row, dict) or set(row) != CHECK_FIELDS:
            return None
        try:
            return cls(figure=_json_int(row["figure"]), curve=_json_str(row["curve"]),
                       quantity=_json_str(row["quantity"]),
                       verification=_json_float(row["verification"]),
                       validation=_json_float(row["validation"]),
                       spherical=_json_float(row["spherical"]),
                       measure=_json_str(row["measure"]), note=_json_str(row["note"]),
                       family_value=_json_float(row["family_value"]),
                       key=_json_str(row["key"]))
        except TypeError:
            return None


# The fields of a Check, as Check.from_dict reads them
CHECK_FIELDS = frozenset({"figure", "curve", "quantity", "verification", "validation",
                          "spherical", "measure", "note", "family_value", "key"})


def _json_int(value: object) -> int:
    if isinstance(value, bool) or not isinstance(value, int):
        raise TypeError(f"not an integer: {value!r}")
    return value


def _json_str(value: object) -> str:
    if not isinstance(value, str):
        raise TypeError(f"not a string: {value!r}")
    return value


def _json_float(value: object) -> float | None:
    """A number (an int is one) or None (JSON null)."""
    if value is None:
        return None
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        raise TypeError(f"not a number or null: {value!r}")
    return float(value)


@dataclass(frozen=True)
class Column:
    """One CSV column of a figure, for the data dictionary: its unit ("1" when
    nondimensional) and what it is."""
    unit: str
    description: str


SchemaT = TypeVar("SchemaT")
SpecT = TypeVar("SpecT")
ConstT = TypeVar("ConstT")


@dataclass(frozen=True)
class FigureDef(Generic[SchemaT, SpecT, ConstT]):
    """A figure: its spec schema, its builder, the meaning of its CSV columns and which of
    them lead every row by the CSV contract.  Generic in the schema, the validated spec
    entry and the constants (:class:`glidecli.spec.Schema`, :class:`glidecli.spec.FigureSpec`,
    :class:`glidecli.spec.Constants`: this module imports no other layer;
    :mod:`glidecli.figures` fixes them)."""
    schema: SchemaT
    compute: Callable[[SpecT, ConstT], FigureResult]   # (entry, constants)
    columns: dict[str, Column] = field(default_factory=dict)   # CSV column name -> Column
    required: tuple[str, ...] = ()      # the contract's leading column names, in order


OVERLAY_LABEL = "full Eqs. (45)"


def overlay_curve(x: Any, y: Any, label: str | None = None, group: int = 0) -> Curve:
    """A curve of the full equations of motion drawn over a closed form (``--overlay``): thin,
    dashed, in the colour of its family member."""
    import numpy as np

    return Curve(np.asarray(x), np.asarray(y), label, style=DASHED, group=group, width=0.8)


# The family parameters as typeset symbols (matplotlib mathtext) and their units.
SYMBOLS = {"C": ("$C$", ""), "K_L": ("$K_L$", ""), "K_D": ("$K_D$", ""), "K_B": ("$K_B$", ""),
           "E": ("$E$", ""), "u1": ("$u_1$", ""), "eta1": (r"$\eta_1$", ""),
           "gamma1_deg": (r"$\gamma_1$", "\u00b0")}
MINUS = "\u2212"


def unsigned_zero(value: float) -> float:
    """``value``, a signed zero (-0.0, which ``%g`` prints "-0") as 0.0: the one rule of every
    number glidecli prints (figures, notes, tables, prose)."""
    return 0.0 if value == 0 else value


def display_number(value: float, digits: int = 6) -> str:
    """``value`` as ``%g`` text with a true minus sign (U+2212), as the tick labels have, and
    its thousands grouped by commas (23,200; 0.5; 1e+20 stays as %g writes it), a signed zero
    as 0: one number format for every drawn text, the notes' ``{:,.0f}`` numbers included."""
    text = f"{unsigned_zero(value):,.{digits}g}"      # (Python groups the integer part)
    return text.replace("-", MINUS)


def family_label(fig: FamilyEntry, value: float) -> str:
    """The legend text of one family member, one convention for every figure:
    ``<symbol> = <value><unit>`` (e.g. "$\\gamma_1$ = \u22125\u00b0"); the symbol is the spec's
    ``legend_title`` when it gives one."""
    name = str(fig.family_name)          # a figure with a family (labelled) has its name
    symbol, unit = SYMBOLS.get(name, (name, ""))
    symbol = fig.plot.get("legend_title", symbol)
    return f"{symbol} = {display_number(value)}{unit}"


# The family parameters in the project's plain notation (the checks' rows, error messages),
# which the report typesets (glidecli.report.notation): the name, or a symbol and its unit.
PLAIN_SYMBOLS = {"gamma1_deg": ("gamma1", " deg")}


def family_text(fig: FamilyEntry, value: float) -> str:
    """One family member in the plain notation of the computed texts (a check's curve, an
    error message): ``<name> = <value><unit>`` (e.g. "gamma1 = -5 deg", "K_L = 0.1"), the
    form every check row uses; :func:`family_label` is the drawn legend's (mathtext)."""
    name = str(fig.family_name)
    symbol, unit = PLAIN_SYMBOLS.get(name, (name, ""))
    return f"{symbol} = {unsigned_zero(value):g}{unit}"


def number_list(values: Iterable[float]) -> str:
    """Numbers as the computed texts list them: ``-40, -30, -5`` (``%g``, comma and space),
    never a Python list (``[-40.0, -30.0]``)."""
    return ", ".join(f"{unsigned_zero(float(v)):g}" for v in values)


def overlay_table(number: int, fig: FamilyEntry, curves: Sequence[Curve]) -> FigureResult:
    """The ``--overlay`` curves as a long table (``figNN-overlay.csv``): the family value of
    each curve (empty for a figure without a family), the point's index along it, and its
    plotted coordinates x and y (the quantities of the figure's axes).  Rows in curve order."""
    import numpy as np

    name = fig.family_name or "curve"
    blocks = []
    for curve in curves:
        group = curve.group
        value = (fig.family[group] if fig.family and group is not None and group < len(fig.family)
                 else np.nan)
        n = np.size(curve.x)
        blocks.append({name: value, "point": np.arange(n, dtype=float),
                       "x": np.asarray(curve.x, dtype=float),
                       "y": np.asarray(curve.y, dtype=float)})
    return long_table(number, (name, "point", "x", "y"), blocks)
