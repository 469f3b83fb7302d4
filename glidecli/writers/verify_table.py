"""The ``glidecli verify`` table: one row per Check, as text for the terminal, as a Markdown
pipe table, or as CSV (verify.csv).

:func:`render` is the one entry point (``fmt`` = "text", "markdown" or "csv"); the text table
fits a terminal ``width`` by wrapping its text columns at spaces (never inside a word), the
note column last and never narrower than :data:`NOTE_MIN` characters; without a width (output
that is not a terminal) it is one line per check.  Markdown and CSV always carry the full
text, written by the shared :mod:`.tables` (its one Markdown escaping, its CSV dialect).

The numbers: ``verification`` (the closed form against its own simplified model),
``validation`` (against the full equations over the flat Earth) and ``spherical`` (against the
full equations over a spherical, non-rotating Earth, Figs. 12-31: see
:mod:`glidecli.checks.spherical`); empty where a row has no such number.
"""
from __future__ import annotations

import math

from ..results import unsigned_zero
from . import tables

COLUMNS = ("figure", "curve", "quantity", "verification", "validation", "spherical", "measure",
           "note")
HEAD = ("fig", "curve", "quantity", "verification", "validation", "spherical", "measure", "note")
NUMERIC = ("verification", "validation", "spherical")
# the text table's headings when the full ones do not fit the terminal (80 columns)
SHORT_HEAD = ("fig", "curve", "quantity", "verif.", "valid.", "spher.", "measure", "note")
FORMATS = ("text", "markdown", "csv")
GAP = "  "
NOTE_MIN = 32          # the note column is never wrapped narrower than this (else: below the row)
NOTE = len(HEAD) - 1   # the note column, last
WRAPPABLE = (1, 2, 6)  # curve, quantity, measure: wrapped (after the note) when space is short
WRAP_MIN = 6           # ... but never narrower than this


def _fmt(value):
    if value is None:
        return ""
    if isinstance(value, float) and math.isnan(value):
        return "nan"
    return f"{unsigned_zero(value):.3g}"


def rows(checks):
    """One tuple of display strings per check (numbers to 3 significant digits)."""
    return [(str(c.figure), c.curve, c.quantity, _fmt(c.verification), _fmt(c.validation),
             _fmt(c.spherical), c.measure, c.note) for c in checks]


def _fill(natural, budget, minimums):
    """Widths no larger than ``natural`` that sum to at most ``budget``: the widest columns are
    narrowed first (water filling), none below its ``minimums`` entry (or its natural
    width)."""
    floors = [min(w, m) for w, m in zip(natural, minimums)]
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


def _longest_word(cells):
    return max((len(word) for cell in cells for word in cell.split()), default=0)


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
    words = [_longest_word([r[i] for r in [head, *body]]) for i in range(len(head))]
    fixed = sum(w for i, w in enumerate(natural[:NOTE]) if i not in WRAPPABLE)
    room = width - fixed - len(GAP) * (len(head) - 1)
    if sum(natural[i] for i in WRAPPABLE) + natural[NOTE] <= room:
        return natural
    note_min = max(NOTE_MIN, words[NOTE])     # the note's wish; never below its longest word
    others = [max(words[i], _typical([r[i] for r in body], head[i], natural[i]))
              for i in WRAPPABLE]
    if sum(others) + note_min > room:
        others = _fill(others, room - note_min, [max(WRAP_MIN, words[i]) for i in WRAPPABLE])
    note = max(note_min, room - sum(others))     # too wide: table_text puts notes below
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
    """Lines of at most ``width`` characters, broken at spaces only (:func:`.tables.wrap`): a
    word longer than the column (the widths make room for the longest) overflows rather than
    being cut."""
    return tables.wrap(text, width)


def _width(widths):
    return sum(widths) + len(GAP) * (len(widths) - 1)


def table_text(checks, width=None):
    """A plain-text table for the terminal, at most ``width`` characters wide when given: text
    columns wrapped at spaces onto continuation lines, the numeric columns under their short
    headings (:data:`SHORT_HEAD`) when the full ones do not fit, and, when even that is too
    wide for whole words (an 80-column terminal), each note on lines of its own under its row
    (:data:`NOTE_INDENT`); narrower still (60 columns), each check as a block of lines of
    its own (:func:`_stacked`).  Without ``width``: one line per check."""
    body = rows(checks)
    head = HEAD
    widths = column_widths(body, width, head)
    if width is not None and _width(widths) > width:
        head = SHORT_HEAD
        widths = column_widths(body, width, head)
    if width is not None and _width(widths) > width:
        for head in (HEAD, SHORT_HEAD):
            text = _notes_below(body, width, head)
            if max(len(line) for line in text.splitlines()) <= width:
                return text
        return _stacked(body, width)
    lines = []
    for row in [head, None, *body]:
        if row is None:
            lines.append(GAP.join("-" * w for w in widths))
            continue
        lines += _row_lines(row, widths, wrap=width is not None)
    return "\n".join(lines)


NOTE_INDENT = "     "    # a note under its row starts below the curve column


def _row_lines(row, widths, wrap=True):
    cells = [_wrap(v, w) if wrap else [v] for v, w in zip(row, widths)]
    return [GAP.join((c[k] if k < len(c) else "").ljust(w) for c, w in zip(cells, widths)).rstrip()
            for k in range(max(len(c) for c in cells))]


def _notes_below(body, width, head):
    """The narrow layout: the seven columns before the note fitted to ``width`` (wrapped at
    spaces), each note wrapped under its row, indented by :data:`NOTE_INDENT`."""
    head = head[:NOTE]
    cells = [r[:NOTE] for r in body]
    natural = [max(len(r[i]) for r in [head, *cells]) for i in range(NOTE)]
    words = [_longest_word([r[i] for r in [head, *cells]]) for i in range(NOTE)]
    room = width - sum(w for i, w in enumerate(natural) if i not in WRAPPABLE) - len(GAP) * (
        NOTE - 1)
    fitted = _fill([natural[i] for i in WRAPPABLE], room,
                   [max(WRAP_MIN, words[i]) for i in WRAPPABLE])
    widths = list(natural)
    for i, w in zip(WRAPPABLE, fitted):
        widths[i] = w
    note_width = max(NOTE_MIN, width - len(NOTE_INDENT))
    lines = _row_lines(head, widths) + [GAP.join("-" * w for w in widths)]
    for row in body:
        lines += _row_lines(row[:NOTE], widths)
        if row[NOTE]:
            lines += [NOTE_INDENT + line for line in _wrap(row[NOTE], note_width)]
    return "\n".join(lines)


def _stacked(body, width):
    """The narrowest layout, no columns: each check a block, its figure, curve and quantity on
    a line, then its numbers, each after its heading ("verification 4.29e-12  validation
    0.228") and the measure, then the note, all wrapped at spaces after
    :data:`NOTE_INDENT`."""
    lines = []
    for row in body:
        lines += tables.wrap(f"{row[0]:<3}  {row[1]}  {row[2]}", width, NOTE_INDENT)
        pieces = [f"{head} {value}" for head, value in zip(NUMERIC, row[3:6]) if value]
        lines += _packed(pieces + ([row[6]] if row[6] else []), width)
        if row[NOTE]:
            lines += tables.wrap(NOTE_INDENT + row[NOTE], width, NOTE_INDENT)
    return "\n".join(lines)


def _packed(pieces, width):
    """``pieces`` on lines after :data:`NOTE_INDENT`, separated by :data:`GAP`, as many on a
    line as fit in ``width``; a piece never split unless it alone is too wide."""
    lines, line = [], ""
    for piece in pieces:
        if line and len(NOTE_INDENT + line + GAP + piece) > width:
            lines.append(NOTE_INDENT + line)
            line = ""
        line = piece if not line else line + GAP + piece
        if len(NOTE_INDENT + line) > width:
            *full, line = tables.wrap(line, width - len(NOTE_INDENT))
            lines += [NOTE_INDENT + part for part in full]
    return lines + ([NOTE_INDENT + line] if line else [])


def markdown_text(checks):
    """A Markdown pipe table, one row per check, with the full text of every cell (escaped by
    :func:`.tables.md_cell`); the figure and the numbers right-aligned."""
    align = "".join("r" if h == "fig" or h in NUMERIC else "l" for h in HEAD)
    return tables.markdown(HEAD, rows(checks), align)


def _number(value):
    return "" if value is None else "%.12g" % value


def csv_text(checks):
    """verify.csv: one row per check; numbers %.12g, empty where not applicable."""
    return tables.csv_text(COLUMNS, [(c.figure, c.curve, c.quantity, _number(c.verification),
                                      _number(c.validation), _number(c.spherical), c.measure,
                                      c.note) for c in checks])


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
