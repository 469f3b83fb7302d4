"""Tables as Markdown, CSV and aligned text: one renderer, one escaping rule per format.

A table is a head (the column names), rows (sequences of cells; a cell is written with
``str``) and, for Markdown and text, the alignment of each column: a string with one letter
per column, ``"l"`` (left, the default) or ``"r"`` (right, for numbers).

- Markdown (:func:`markdown`): a pipe table; every cell, the head's too, goes through
  :func:`md_cell`, the one escaping rule.
- CSV (:func:`csv_text`): the ``csv`` module (a cell with a comma, a quote or a line break is
  quoted), LF line ends, one header row.
- Text (:func:`text`): columns padded to their widest cell and separated by ``gap``, trailing
  spaces stripped (unless ``strip=False``); given a terminal's ``width``, the last column
  wrapped at spaces (:func:`wrap`, the one rule for text on a terminal) to fit it.

Every function returns text whose lines each end with ``\\n``.
"""
from __future__ import annotations

import csv
import io
import textwrap

ALIGNMENTS = {"l": "---", "r": "---:"}


def md_cell(value):
    """The Markdown of one table cell: runs of white space (line breaks too) collapsed to one
    space, ends stripped, then a backslash doubled and a pipe escaped (``\\|``), so that no
    cell can end its row or split into two columns."""
    return " ".join(str(value).split()).replace("\\", "\\\\").replace("|", "\\|")


def _align(align, n):
    align = "l" * n if align is None else align
    if len(align) != n or set(align) - set(ALIGNMENTS):
        raise ValueError(f"alignment {align!r}: one of {sorted(ALIGNMENTS)} per column ({n})")
    return align


def markdown(head, rows, align=None):
    """A Markdown pipe table: the head, the alignment row (``---``; ``---:`` for a right
    aligned column), then one line per row."""
    align = _align(align, len(head))
    lines = ["| " + " | ".join(md_cell(h) for h in head) + " |",
             "|" + "|".join(ALIGNMENTS[a] for a in align) + "|"]
    lines += ["| " + " | ".join(md_cell(c) for c in row) + " |" for row in rows]
    return "".join(line + "\n" for line in lines)


def csv_text(head, rows):
    """CSV text: the head as the header row, then the rows (LF line ends)."""
    buffer = io.StringIO()
    writer = csv.writer(buffer, lineterminator="\n")
    writer.writerow(head)
    writer.writerows(rows)
    return buffer.getvalue()


def _widths(table, min_widths):
    """Each column's width: its widest cell, at least its ``min_widths`` entry (None: 0)."""
    widths = [max(len(row[k]) for row in table) for k in range(len(table[0]))]
    return widths if min_widths is None else [max(w, m) for w, m in zip(widths, min_widths)]


def _pad(cell, width, alignment):
    return cell.rjust(width) if alignment == "r" else cell.ljust(width)


def wrap(text, width, indent=""):
    """``text`` as lines of at most ``width`` characters, broken at spaces only (never inside
    a word, nor at a hyphen), the lines after the first starting with ``indent``: a word
    longer than a line overflows rather than being cut.  At least one line ("")."""
    return textwrap.wrap(text, width, subsequent_indent=indent, break_long_words=False,
                         break_on_hyphens=False) or [""]


def reflow(text, width):
    """``text`` with every line wider than ``width`` wrapped at spaces (:func:`wrap`), its
    continuation lines indented two columns past the line's own indent; None: as it is."""
    if width is None:
        return text
    out = []
    for line in text.split("\n"):
        if len(line) <= width:
            out.append(line)
            continue
        indent = " " * (len(line) - len(line.lstrip(" ")) + 2)
        out += wrap(line, width, indent)
    return "\n".join(out)


def packed(items, width, indent="  ", gap="   "):
    """``items`` (each kept whole, e.g. ``"flat 4.00421"``) on lines of at most ``width``
    characters after ``indent``, separated by ``gap``: an item wider than a line has one of
    its own."""
    lines, line = [], ""
    for item in items:
        trial = item if not line else line + gap + item
        if line and len(indent) + len(trial) > width:
            lines.append(indent + line)
            line = item
        else:
            line = trial
    if line:
        lines.append(indent + line)
    return lines


WRAP_MIN = 20     # text() never wraps its last column narrower than this


def _wrapped(line, start, room, width):
    """A line of :func:`text`, its last column (from ``start``) wrapped to ``room`` when the
    line is wider than ``width``."""
    if len(line.rstrip()) <= width:
        return [line]
    parts = wrap(line[start:], room)
    return [line[:start] + parts[0]] + [" " * start + part for part in parts[1:]]


def text(head, rows, align=None, *, gap="  ", indent="", min_widths=None, strip=True,
         width=None):
    """An aligned plain-text table: each column as wide as its widest cell (and at least its
    ``min_widths`` entry), cells padded on the right (``"l"``) or on the left (``"r"``),
    columns separated by ``gap``, every line after ``indent``.  ``head`` None: no heading
    line.  ``strip``: trailing spaces removed from each line (keep them where a blank cell at
    the end of a line must still hold its place).  ``width`` (a terminal's): a row wider than
    that has its last column wrapped at spaces (:func:`wrap`) onto lines of their own, under
    that column (at least :data:`WRAP_MIN` characters wide)."""
    table = [[str(c) for c in row] for row in ([] if head is None else [head]) + list(rows)]
    if not table:
        return ""
    align = _align(align, len(table[0]))
    widths = _widths(table, min_widths)
    lines = [indent + gap.join(map(_pad, row, widths, align)) for row in table]
    if width is not None:
        start = len(indent) + sum(widths[:-1]) + len(gap) * (len(widths) - 1)
        room = max(WRAP_MIN, width - start)
        lines = [part for line in lines for part in _wrapped(line, start, room, width)]
    return "".join((line.rstrip() if strip else line) + "\n" for line in lines)
