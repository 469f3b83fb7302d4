"""The data dictionary: every CSV column of every figure, its unit and its meaning.

The columns are declared once, beside each figure's builder (``@figure(N, columns=...)``);
``glidecli columns`` prints them and ``docs/CSV.md`` is generated from them
(``make docs``; a test fails when the file is out of date).
"""
from __future__ import annotations

CONTRACT = """\
## The CSV contract (all figures)

- One file per figure: `figNN.csv` beside `figNN.png` (two-digit NN), in the output folder.
- UTF-8, comma-separated, one header row, no comment lines, `.` as decimal point, LF line ends.
- One row per plotted point (long format). The required columns come first: the family
  parameter(s), then the variable along the curve, then the plotted value(s). More columns may
  follow them (dimensional values, exact forms, ...).
- Column names are ASCII, the report's symbols spelled out: `gamma_deg` is an inclination in
  degrees, `pi` is the report's variable pi (not 3.14159), `_over_u1sq` means divided by u1^2.
- Numbers are written with 12 significant digits (`%.12g`); a value that does not exist at a
  point is an empty field, never `nan` or `inf`; a value that is exactly zero in the
  mathematics is written `0`.
- At least 200 points per curve, spaced to suit the axis (log-spaced on a log axis); rows
  sorted by family value, then by the variable along the curve.
- Signed quantities keep the report's sign convention (gamma > 0 climbing, so entry angles are
  negative); a plot axis may show |gamma| where that reads better, the CSV keeps the sign.

## Overlay data (`glidecli fig N --overlay`)

`figNN-overlay.csv` holds the dashed curves of the full equations of motion that `--overlay`
draws over the closed forms, in the same conventions: one row per point, columns
`<family parameter>` (the family value of the curve; `curve` where the figure has no family),
`point` (the index along the curve, from 0), `x` and `y` (the point's coordinates on the
figure's axes: the same quantities, in the same units, as the figure's plotted columns).
Compare them with `figNN.csv` to see what each approximation of the report costs.
"""


class _FromRegistry:
    """A read-only table derived from the figure registry on first use (importing this module
    stays free of the figure modules)."""

    def __init__(self, derive):
        self._derive, self._table = derive, None

    def _get(self):
        if self._table is None:
            from .figures import registry

            self._table = self._derive(registry())
        return self._table

    def __getitem__(self, key):
        return self._get()[key]

    def __contains__(self, key):
        return key in self._get()

    def __iter__(self):
        return iter(self._get())

    def __len__(self):
        return len(self._get())

    def __repr__(self):
        return repr(self._get())


# The contract's required leading columns of each figure ("C gamma_deg u": the family parameter
# first where the figure has one, then the variable along the curve, then the plotted values),
# declared at the figure (``@figure(N, ..., required=k)``: the first k of its columns).
REQUIRED = _FromRegistry(lambda reg: {n: " ".join(d.required) for n, d in reg.items()})
# figures whose first required column is the variable along the curve (one curve, no family):
# those whose schema has no family
NO_FAMILY = _FromRegistry(lambda reg: {n for n, d in reg.items() if d.schema.family is None})
MIN_POINTS = 200


def contract_problems(number, text):
    """What breaks the CSV contract in the text of ``figNN.csv`` (an empty list if nothing)."""
    import csv
    import math

    if "\r" in text:
        return ["CR line ends (the contract wants LF)"]
    rows = list(csv.reader(text.splitlines()))
    if not rows:
        return ["empty file"]
    head, body = rows[0], rows[1:]
    want = REQUIRED[number].split()
    if head[:len(want)] != want:
        return [f"leading columns {head[:len(want)]}, the contract says {want}"]
    problems = []
    values = []
    for line, row in enumerate(body, start=2):
        if len(row) != len(head):
            return [f"line {line}: {len(row)} fields, the header has {len(head)}"]
        parsed: list[float | None] = []
        for cell in row:
            if cell == "":
                parsed.append(None)
                continue
            try:
                v = float(cell)
            except ValueError:
                return [f"line {line}: not a number: {cell!r}"]
            if not math.isfinite(v):
                return [f"line {line}: {cell!r} (an empty field is the contract's missing value)"]
            parsed.append(v)
        values.append(parsed)
    family = None if number in NO_FAMILY else 0
    along = 0 if family is None else 1
    curves: dict[float | None, list[float | None]] = {}
    order: list[float | None] = []
    for point in values:
        key = point[family] if family is not None else None
        if key not in curves:
            if order and key in order:
                problems.append(f"{want[0]} = {key}: rows not contiguous")
            order.append(key)
            curves[key] = []
        curves[key].append(point[along])
    keys = [k for k in order if k is not None]
    if keys != sorted(keys) and keys != sorted(keys, reverse=True):
        problems.append(f"family values not sorted: {keys}")
    for key, xs in curves.items():
        label = f"{want[0]} = {key:g}" if key is not None else "the curve"
        if len(xs) < MIN_POINTS:
            problems.append(f"{label}: {len(xs)} points (the contract wants {MIN_POINTS})")
        present = [x for x in xs if x is not None]
        steps = [b - a for a, b in zip(present, present[1:])]
        if not (all(d >= 0 for d in steps) or all(d <= 0 for d in steps)):
            problems.append(f"{label}: {want[along]} is not sorted along the curve")
    return problems


def check_folder(out: str, numbers: list[int]) -> dict[int, list[str]]:
    """{figure: problems} for the CSVs of ``numbers`` in folder ``out`` (missing files too):
    what CI (.ci/run) holds `make all-figures`' folder to."""
    import os

    found = {}
    for number in numbers:
        path = os.path.join(out, f"fig{number:02d}.csv")
        try:
            with open(path, encoding="utf-8", newline="") as handle:
                text = handle.read()
        except OSError as err:
            found[number] = [f"{path}: {err.strerror}"]
            continue
        problems = contract_problems(number, text)
        if problems:
            found[number] = problems
    return found


def columns_of(number):
    """{column name: Column} of figure ``number`` (from the registry)."""
    from .figures import figure_def

    return figure_def(number).columns


def render(numbers, fmt="text", width=None):
    """The dictionary of figures ``numbers`` as text (terminal) or markdown, one block per
    figure, its table by :mod:`glidecli.writers.tables`; the text on lines of at most
    ``width`` characters when given (a terminal's: wrapped at spaces, :func:`tables.wrap`)."""
    from .spec import load_spec
    from .writers import tables

    captions = {n: f.caption for n, f in load_spec().figures.items()}
    blocks = []
    for number in numbers:
        columns = columns_of(number)
        title = f"Fig. {number}. {captions.get(number, '')}".rstrip()
        if fmt == "markdown":
            required = REQUIRED[number].split()
            # a description's "|" (|sin gamma|) is written "/", as docs/CSV.md always had it
            rows = [(f"`{name}`{' (required)' if name in required else ''}", col.unit,
                     col.description.replace("|", "/")) for name, col in columns.items()]
            blocks.append(f"### {title}\n\n`fig{number:02d}.csv`\n\n"
                          + tables.markdown(("column", "unit", "meaning"), rows))
        else:
            rows = [(name, f"[{col.unit}]", col.description) for name, col in columns.items()]
            heading = f"fig{number:02d}.csv  ({title})"
            if width is not None:
                heading = "\n".join(tables.wrap(heading, width, " " * len("fig00.csv  (")))
            blocks.append(heading + "\n" + tables.text(None, rows, indent="  ", width=width))
    return "\n".join(blocks)


def csv_markdown():
    """The text of docs/CSV.md: the contract, the overlay files, then every figure's columns."""
    from . import REPORT_FIGURES

    head = ("# The CSV files: contract and data dictionary\n\n"
            "<!-- Generated by `make docs` (scripts/make_docs.py) from the column declarations "
            "beside each figure's builder; edit those, not this file. -->\n\n")
    units = ("Units: `1` is a nondimensional quantity (the report's variables: u = V / V_R, "
             "eta and xi = h and X over a reference length, pi, alpha, ...; see the "
             "nomenclature, `glidecli docs nomenclature`, for each section's definitions); "
             "`deg` degrees, `ft` feet, "
             "`ft/s` feet per second, `s` seconds, `mi` statute miles, `g` multiples of the "
             "acceleration of gravity.\n\n")
    return (head + CONTRACT + "\n## Columns of each figure\n\n" + units
            + render(list(REPORT_FIGURES), "markdown"))
