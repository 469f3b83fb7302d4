"""The ``glidecli verify`` table: one row per Check, as text for the terminal, as a Markdown
pipe table, or as CSV (verify.csv).

:func:`render` is the one entry point (``fmt`` = "text", "markdown" or "csv"); the text table
fits a terminal ``width`` by wrapping its text columns, the note column last and never narrower
than :data:`NOTE_MIN` characters.  Markdown and CSV always carry the full text.

The numbers: ``verification`` (the closed form against its own simplified model),
``validation`` (against the full equations over the flat Earth) and ``spherical`` (against the
full equations over a spherical, non-rotating Earth, Figs. 12-31: see
:mod:`glidecli.checks.spherical`); empty where a row has no such number.
"""
from __future__ import annotations

import math
import textwrap

COLUMNS = ("figure", "curve", "quantity", "verification", "validation", "spherical", "measure",
           "note")
HEAD = ("fig", "curve", "quantity", "verification", "validation", "spherical", "measure", "note")
NUMERIC = ("verification", "validation", "spherical")
# the text table's headings when the full ones do not fit the terminal (80 columns)
SHORT_HEAD = ("fig", "curve", "quantity", "verif.", "valid.", "spher.", "measure", "note")
FORMATS = ("text", "markdown", "csv")
GAP = "  "
NOTE_MIN = 20          # the note column is never wrapped narrower than this
NOTE = len(HEAD) - 1   # the note column, last
WRAPPABLE = (1, 2, 6)  # curve, quantity, measure: wrapped (after the note) when space is short
WRAP_MIN = 6           # ... but never narrower than this


def _fmt(value):
    if value is None:
        return ""
    if isinstance(value, float) and math.isnan(value):
        return "nan"
    return f"{value:.3g}"


def rows(checks):
    """One tuple of display strings per check (numbers to 3 significant digits)."""
    return [(str(c.figure), c.curve, c.quantity, _fmt(c.verification), _fmt(c.validation),
             _fmt(c.spherical), c.measure, c.note) for c in checks]


def _fill(natural, budget, minimum):
    """Widths no larger than ``natural`` that sum to at most ``budget``: the widest columns are
    narrowed first (water filling), none below ``minimum`` (or its natural width)."""
    floors = [min(w, minimum) for w in natural]
    if sum(natural) <= budget:
        return list(natural)
    if sum(floors) >= budget:
        return floors
    low, high = 0, max(natural)
    while low < high:                      # the largest cap whose widths fit the budget
        cap = (low + high + 1) // 2
        if sum(max(f, min(w, cap)) for w, f in zip(natural, floors)) <= budget:
            low = cap
        else:
            high = cap - 1
    return [max(f, min(w, low)) for w, f in zip(natural, floors)]


def _typical(cells, head, natural):
    """A column's target width: long enough for nine cells in ten (and its heading)."""
    lengths = sorted(len(c) for c in cells) or [0]
    return min(natural, max(WRAP_MIN, len(head), lengths[(9 * (len(lengths) - 1)) // 10]))


def column_widths(body, width=None, head=HEAD):
    """Widths of the eight text columns for ``body`` (display rows) within ``width``
    characters (None: no limit, every column at its natural width).

    The numeric columns keep their natural widths.  When the row does not fit, curve, quantity
    and measure shrink to the width that holds nine cells in ten (narrower still, down to
    :data:`WRAP_MIN`, if the note would get fewer than :data:`NOTE_MIN` characters) and the
    note takes the rest; width the note does not need goes back to the other columns.
    ``head``: the headings (:data:`HEAD`, or :data:`SHORT_HEAD` for a narrow terminal)."""
    natural = [max(len(r[i]) for r in [head, *body]) for i in range(len(head))]
    if width is None:
        return natural
    fixed = sum(w for i, w in enumerate(natural[:NOTE]) if i not in WRAPPABLE)
    room = width - fixed - len(GAP) * (len(head) - 1)
    if sum(natural[i] for i in WRAPPABLE) + natural[NOTE] <= room:
        return natural
    others = [_typical([r[i] for r in body], head[i], natural[i]) for i in WRAPPABLE]
    if sum(others) + NOTE_MIN > room:
        others = _fill(others, room - NOTE_MIN, WRAP_MIN)
    note = max(NOTE_MIN, room - sum(others))
    while note > natural[NOTE]:               # the note is short: widen the others again
        short = [k for k, i in enumerate(WRAPPABLE) if others[k] < natural[i]]
        if not short:
            break
        k = max(short, key=lambda k: natural[WRAPPABLE[k]] - others[k])
        others[k] += 1
        note -= 1
    widths = list(natural)
    for i, w in zip(WRAPPABLE, others):
        widths[i] = w
    widths[NOTE] = min(note, natural[NOTE])
    return widths


def _wrap(text, width):
    return textwrap.wrap(text, width, break_on_hyphens=False) or [""]


def table_text(checks, width=None):
    """A plain-text table for the terminal, at most ``width`` characters wide when given
    (text columns wrapped onto continuation lines; wider only if even the narrowest columns
    cannot fit); the numeric columns get their short headings (:data:`SHORT_HEAD`) when the
    full ones do not fit."""
    body = rows(checks)
    head = HEAD
    widths = column_widths(body, width, head)
    if width is not None and sum(widths) + len(GAP) * (len(head) - 1) > width:
        head = SHORT_HEAD
        widths = column_widths(body, width, head)
    lines = []
    for row in [head, None, *body]:
        if row is None:
            lines.append(GAP.join("-" * w for w in widths))
            continue
        cells = [_wrap(v, w) if width is not None else [v] for v, w in zip(row, widths)]
        for k in range(max(len(c) for c in cells)):
            lines.append(GAP.join((c[k] if k < len(c) else "").ljust(w)
                                  for c, w in zip(cells, widths)).rstrip())
    return "\n".join(lines)


def _md_cell(text):
    return " ".join(str(text).split()).replace("\\", "\\\\").replace("|", "\\|")


def markdown_text(checks):
    """A Markdown pipe table, one row per check, with the full text of every cell."""
    lines = ["| " + " | ".join(HEAD) + " |",
             "|" + "|".join("---:" if h == "fig" or h in NUMERIC else "---"
                            for h in HEAD) + "|"]
    lines.extend("| " + " | ".join(_md_cell(v) for v in row) + " |" for row in rows(checks))
    return "\n".join(lines) + "\n"


def csv_text(checks):
    """verify.csv: one row per check; numbers %.12g, empty where not applicable."""
    import csv
    import io

    buffer = io.StringIO()
    writer = csv.writer(buffer, lineterminator="\n")
    writer.writerow(COLUMNS)
    for c in checks:
        writer.writerow([c.figure, c.curve, c.quantity,
                         "" if c.verification is None else "%.12g" % c.verification,
                         "" if c.validation is None else "%.12g" % c.validation,
                         "" if c.spherical is None else "%.12g" % c.spherical,
                         c.measure, c.note])
    return buffer.getvalue()


def render(checks, fmt="text", width=None):
    """The verify table in ``fmt``: "text" (fits ``width`` characters when given, e.g.
    ``shutil.get_terminal_size().columns``), "markdown" or "csv" (full text, ``width``
    ignored)."""
    if fmt == "text":
        return table_text(checks, width) + "\n"
    if fmt == "markdown":
        return markdown_text(checks)
    if fmt == "csv":
        return csv_text(checks)
    raise ValueError(f"unknown verify table format {fmt!r} (one of: {', '.join(FORMATS)})")
