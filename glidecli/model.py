"""What a figure computes: a table (the CSV) and the curves to draw (the PNG).

Figure modules build these from the solver; the writers render them.  Nothing here does I/O.
"""
from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

SOLID, DOTTED, DASHDOT, DASHED = "solid", "dotted", "dashdot", "dashed"


@dataclass
class Curve:
    """One line on the plot.  ``group`` picks the colour (one per family value), ``axis`` 0 is
    the left y axis and 1 the right one (twin axis)."""
    x: np.ndarray
    y: np.ndarray
    label: str | None = None
    style: str = SOLID
    group: int = 0
    axis: int = 0
    width: float = 1.6
    guide: bool = False      # a reference line (grey), not a family member


@dataclass
class FigureResult:
    """A figure's data.  ``columns`` are the CSV header (contract columns first); ``data`` has
    one row per plotted point, NaN where a value does not exist (written as an empty field)."""
    number: int
    columns: tuple
    data: np.ndarray
    curves: list = field(default_factory=list)
    notes: list = field(default_factory=list)

    def column(self, name):
        return self.data[:, self.columns.index(name)]


def grid(spec, stop=None):
    """The points of a :class:`glidecli.spec.GridSpec` (``stop`` overrides an open end)."""
    start, end = spec.start, spec.stop if stop is None else stop
    if end is None:
        raise ValueError("grid has no stop")
    if spec.spacing == "log":
        sign = 1.0 if start > 0 else -1.0
        return sign * np.geomspace(abs(start), abs(end), spec.n)
    return np.linspace(start, end, spec.n)


def long_table(number, columns, blocks, curves=(), notes=()):
    """Stack per-family blocks (each a dict column -> array, scalars broadcast) into one table.

    Blocks are written in the order given; each must carry every column.  Infinite values are
    a bug in the caller and raise; NaN means "does not exist here".
    """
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
    deviations unless ``measure`` says otherwise; None where it does not apply."""
    figure: int
    curve: str
    quantity: str
    verification: float | None
    validation: float | None
    measure: str = "max rel. dev."
    note: str = ""


@dataclass(frozen=True)
class Column:
    """One CSV column of a figure, for the data dictionary: its unit ("1" when
    nondimensional) and what it is."""
    unit: str
    description: str


@dataclass(frozen=True)
class FigureDef:
    """A figure: its spec schema, its builder and the meaning of its CSV columns."""
    schema: object
    compute: object           # (FigureSpec, constants) -> FigureResult
    columns: dict = field(default_factory=dict)   # CSV column name -> Column


OVERLAY_LABEL = "full Eqs. (45)"


def overlay_curve(x, y, label=None, group=0):
    """A curve of the full equations of motion drawn over a closed form (``--overlay``): thin,
    dashed, in the colour of its family member."""
    return Curve(np.asarray(x), np.asarray(y), label, style=DASHED, group=group, width=0.8)


def family_label(fig, value):
    """The legend text of one family member: ``<legend_title or family name> = value``."""
    name = fig.plot.get("legend_title", fig.family_name)
    return f"{name} = {value:g}"


def overlay_table(number, fig, curves):
    """The ``--overlay`` curves as a long table (``figNN-overlay.csv``): the family value of
    each curve (empty for a figure without a family), the point's index along it, and its
    plotted coordinates x and y (the quantities of the figure's axes).  Rows in curve order."""
    name = fig.family_name or "curve"
    blocks = []
    for curve in curves:
        value = (fig.family[curve.group] if fig.family and curve.group < len(fig.family)
                 else np.nan)
        n = np.size(curve.x)
        blocks.append({name: value, "point": np.arange(n, dtype=float),
                       "x": np.asarray(curve.x, dtype=float),
                       "y": np.asarray(curve.y, dtype=float)})
    return long_table(number, (name, "point", "x", "y"), blocks)
