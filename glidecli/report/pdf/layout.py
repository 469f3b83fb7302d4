"""The PDF's layout engine, knowing nothing of the report's content: the page geometry in points,
text widths and word wrapping in the PDF's fonts (:class:`Metrics`), the drawing primitives,
the unbreakable :class:`Item` of a flowing page, :func:`paginate`, and paragraphs and ruled
tables as Items.
"""
from __future__ import annotations

import functools
from collections.abc import Callable
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any, Union

if TYPE_CHECKING:
    from matplotlib.figure import Figure
    from matplotlib.typing import RcKeyType

# What an Item's draw returns: its links [(rect (x0, y0, x1, y1) in points, key)], or None
Links = Union[list[tuple[tuple[float, float, float, float], Any]], None]

PAGE_SIZE = (11.69, 8.27)             # A4 landscape, inches: every page of the PDF


# --------------------------------------------------------------------------- PDF: layout
# Every length below is in PDF points (1/72 in) from the page's lower left corner.
PAGE_W, PAGE_H = PAGE_SIZE[0] * 72, PAGE_SIZE[1] * 72
LEFT, RIGHT = 42.0, PAGE_W - 42.0
BODY_W = RIGHT - LEFT
HEADER_Y, HEADER_RULE = PAGE_H - 24.0, PAGE_H - 30.0
TITLE_Y, BODY_TOP, BODY_BOTTOM = PAGE_H - 56.0, PAGE_H - 72.0, 44.0
FOOTER_Y, FOOTER_RULE = 20.0, 32.0
FONT = "DejaVu Sans"                  # shipped with matplotlib: the same metrics everywhere
MONO = "DejaVu Sans Mono"
GREY, RULE, HEAD_FILL, FAIL_FILL = "0.4", "0.55", "0.9", "#fde2e2"
PDF_RC: dict[RcKeyType, Any] = {"pdf.fonttype": 42, "ps.fonttype": 42, "font.family": "sans-serif",
          "font.sans-serif": [FONT], "pdf.compression": 6}
VERIFY_FRACTIONS = (0.035, 0.09, 0.16, 0.07, 0.065, 0.065, 0.1, 0.415)
CLAIMS_FRACTIONS = (0.12, 0.045, 0.31, 0.22, 0.085, 0.22)
TABLE_SIZE = 7.0
TEXT_SIZE = 9.0
# DejaVu Sans's ascender (of "l", "(") and descender (of "g", "p") in ems, and the least white
# between the ink of two lines in points (TeX's \lineskip): a formula taller or deeper than the
# text gets the room it needs (:func:`line_room`)
TEXT_ASCENT, TEXT_DESCENT, INK_GAP = 0.76, 0.24, 1.0


class Metrics:
    """Text widths in points for the PDF's fonts (matplotlib's own font files and metrics), and
    greedy word wrapping to a width.

    A word's width is measured once per process: a plain run at 1 pt (:func:`_word_width`,
    scaled), a formula at the size it is drawn (:func:`_formula_extent`), for that parse is
    the one the page's renderer draws (:func:`draw_text` draws a line run by run).  A mathtext parse
    costs ~10 ms, and a report measures the same errata and notes for its page count and again
    for its pages (and a notebook or a test session builds several reports)."""

    def __init__(self):
        from ...writers.mathtext import math_setting

        # the mathtext fonts come from rcParams, as they are now: part of a formula's key
        self._math_setting = math_setting()

    def _unit(self, text, size, weight, family, style):
        return sum(_run_width(run, formula, size, weight, family, style, self._math_setting)
                   for formula, run in _runs(text))

    def width(self, text, size, weight="normal", family=FONT, style="normal"):
        words = _units(text)
        return (sum(self._unit(w, size, weight, family, style) for w in words if w)
                + (len(words) - 1) * self._unit(" ", size, weight, family, style)) * 1.01

    def wrap(self, text, width, size, weight="normal", family=FONT, style="normal"):
        """``text`` as lines no wider than ``width`` (words longer than a line are cut, but
        never a word that holds a formula ``$...$``: it gets a line of its own, however wide,
        for a formula cut in two is no formula)."""
        def fits(s):
            return self.width(s, size, weight, family, style) <= width

        lines, line = [], ""
        for word in _units(" ".join(str(text).split())):
            while not fits(word) and not _is_math(word):
                k = max(1, max((j for j in range(1, len(word) + 1) if fits(word[:j])),
                               default=1))
                if line:
                    lines.append(line)
                    line = ""
                lines.append(word[:k])
                word = word[k:]
            candidate = f"{line} {word}" if line else word
            if line and not fits(candidate):
                lines.append(line)
                line = word
            else:
                line = candidate
        if line or not lines:
            lines.append(line)
        return lines

    def fit(self, text, width, size, weight="normal"):
        """``text``, cut with an ellipsis to fit in ``width`` (never inside a formula
        ``$...$``: before it)."""
        if self.width(text, size, weight) <= width:
            return text
        cuts = _cuts_outside_math(text)
        low, high = 0, len(cuts) - 1
        while low < high:
            mid = (low + high + 1) // 2
            if self.width(text[:cuts[mid]].rstrip() + "…", size, weight) <= width:
                low = mid
            else:
                high = mid - 1
        return text[:cuts[low]].rstrip() + "…"


@functools.lru_cache(maxsize=1 << 16)        # ~10 MB at most; a report measures ~3,000 words
def _word_width(text, weight, family, style):
    """The width of plain ``text`` at a font size of 1 pt, in points."""
    from matplotlib.font_manager import FontProperties

    from ...writers.mathtext import text_to_path

    props = FontProperties(family=family, weight=weight, style=style, size=100)
    width, _, _ = text_to_path().get_text_width_height_descent(text, props, ismath=False)
    return width / 100


@functools.lru_cache(maxsize=1 << 14)
def _formula_extent(formula, size, weight, family, style, setting):
    """(width, height, depth) in points of ``formula`` (``$...$``) at ``size`` pt, as mathtext
    lays it out in a line: parsed by the process's parser
    (:func:`glidecli.writers.mathtext.text_to_path`) with the font properties that the page's
    Text gets, so that the renderer draws this very parse (``setting``: the mathtext rcParams
    it was parsed under, only a key here)."""
    from matplotlib.font_manager import FontProperties

    from ...writers.mathtext import text_to_path

    props = FontProperties(family=family, weight=weight, style=style, size=size)
    return text_to_path().mathtext_parser.extent(formula, 72, props)


def _run_width(run, formula, size, weight, family, style, setting):
    """The width in points of one run of :func:`_runs` at ``size`` pt."""
    if formula:
        return _formula_extent(run, size, weight, family, style, setting)[0]
    return size * _word_width(run, weight, family, style)


def line_room(line, size, pitch, weight="normal", family=FONT, style="normal"):
    """(above, below): the points that ``line``, drawn at ``size`` pt ``pitch`` points below
    the line before it and above the line after it, needs beyond its pitch so that the ink of
    its formulas stays :data:`INK_GAP` clear of the text of those lines (a square root's bar,
    a fraction's denominator); (0.0, 0.0) for a line of text."""
    from ...writers.mathtext import math_setting

    high = deep = 0.0
    for formula, run in _runs(line):
        if formula:
            _, height, depth = _formula_extent(run, size, weight, family, style, math_setting())
            high, deep = max(high, height), max(deep, depth)
    return (max(0.0, high - (pitch - TEXT_DESCENT * size - INK_GAP)),
            max(0.0, deep - (pitch - TEXT_ASCENT * size - INK_GAP)))


def _dollars(text):
    """The number of formula delimiters in ``text`` (``$``; an escaped ``\\$`` is a dollar
    sign)."""
    return text.count("$") - text.count(r"\$")


def _units(text):
    """The words of ``text`` split at single spaces, as :class:`Metrics` measures and wraps
    them, but a formula ``$...$`` with spaces in it is one word: its pieces are no formulas
    (measured as plain text, they are too wide; drawn on two lines, they show their dollar
    signs)."""
    units, pending = [], None
    for word in text.split(" "):
        pending = word if pending is None else f"{pending} {word}"
        if _dollars(pending) % 2 == 0:
            units.append(pending)
            pending = None
    if pending is not None:            # a lone dollar sign: plain words after all
        units.extend(pending.split(" "))
    return units


def _formula_spans(text):
    """[(start, end)] of the formulas ``$...$`` of ``text``, dollar signs included (an escaped
    ``\\$`` is a dollar sign); an unclosed one ends at None."""
    spans: list[tuple[int, int | None]] = []
    start = None
    for k, char in enumerate(text):
        if char == "$" and (k == 0 or text[k - 1] != "\\"):
            if start is None:
                start = k
            else:
                spans.append((start, k + 1))
                start = None
    if start is not None:
        spans.append((start, None))
    return spans


def _cuts_outside_math(text):
    """The positions 0..len(text) where ``text`` may be cut: not inside a formula ``$...$``
    (:func:`_formula_spans`)."""
    if not _is_math(text):
        return list(range(len(text) + 1))
    inside: set[int] = set()
    for start, end in _formula_spans(text):
        inside.update(range(start + 1, len(text) + 1 if end is None else end))
    return [k for k in range(len(text) + 1) if k not in inside]


def _runs(text):
    """``text`` as [(formula?, run)]: its formulas ``$...$`` (dollar signs kept) and the plain
    runs between them, an escaped ``\\$`` there a dollar sign, as mathtext draws them (a text
    without a formula, or with an odd number of dollar signs, is one plain run, as it is: so
    matplotlib draws it too)."""
    if not _is_math(text) or _dollars(text) % 2:
        return [(False, text)]
    runs, done = [], 0
    for start, end in _formula_spans(text):
        if start > done:
            runs.append((False, text[done:start].replace("\\$", "$")))
        runs.append((True, text[start:end]))
        done = end
    if done < len(text):
        runs.append((False, text[done:].replace("\\$", "$")))
    return runs


def _is_math(text):
    """Does ``text`` hold mathtext (a formula ``$...$`` of :func:`..notation.mathtext`)?"""
    return _dollars(text) >= 2


def draw_text(figure, x, y, s, size, weight="normal", color="black", ha="left", family=FONT,
          style="normal"):
    """Draw ``s`` with its baseline at ``y``.  A line holding formulas is drawn run by run
    (:func:`_runs`), each where the widths before it put it: its plain runs as text, each
    formula on its own, so that the renderer draws the parse that measured the formula.
    (matplotlib parses a line with a formula whole: every line would be a parse of its own,
    about a third of the PDF's typesetting time.)"""
    from ...writers.mathtext import math_setting

    runs = _runs(s)
    if len(runs) == 1 and not runs[0][0]:
        figure.text(x / PAGE_W, y / PAGE_H, s, fontsize=size, weight=weight, color=color,
                    ha=ha, va="baseline", family=family, style=style, parse_math=False)
        return
    setting = math_setting()
    widths = [_run_width(run, formula, size, weight, family, style, setting)
              for formula, run in runs]
    left = x - {"left": 0.0, "center": 0.5, "right": 1.0}[ha] * sum(widths)
    for (formula, run), width in zip(runs, widths):
        if run.strip():
            figure.text(left / PAGE_W, y / PAGE_H, run, fontsize=size, weight=weight,
                        color=color, ha="left", va="baseline", family=family, style=style,
                        parse_math=formula)
        left += width


def draw_line(figure, x0, y0, x1, y1, width=0.5, color=RULE, style="-"):
    from matplotlib.lines import Line2D

    figure.add_artist(Line2D([x0 / PAGE_W, x1 / PAGE_W], [y0 / PAGE_H, y1 / PAGE_H], lw=width,
                             color=color, ls=style, transform=figure.transFigure))


def _box(figure, x, y, w, h, color):
    from matplotlib.patches import Rectangle

    figure.add_artist(Rectangle((x / PAGE_W, y / PAGE_H), w / PAGE_W, h / PAGE_H, lw=0,
                                facecolor=color, edgecolor="none", zorder=0.5,
                                transform=figure.transFigure))


@dataclass
class Item:
    """One unbreakable piece of a flowing page: ``draw(figure, top)`` draws it with its top at
    ``top`` and returns its links [(rect, key)] (or None)."""
    height: float
    draw: Callable[[Figure, float], Links]
    before: float = 0.0      # space above it, dropped at the top of a page
    keep: bool = False       # keep on the page of the next item (a heading, a table's head)
    head: Item | None = None   # an Item to repeat above it when it starts a page (a table's head)
    # a link key, e.g. ("errata", title): the page this item lands on is recorded under it
    anchor: tuple[Any, ...] | None = None


def paginate(items: list[Item],
             room: float = BODY_TOP - BODY_BOTTOM) -> list[list[tuple[Item, float]]]:
    """Items packed into pages: [[(item, offset from the body's top)]].  A heading stays with
    what follows it; a table row never splits and a continued table repeats its head."""
    pages: list[list[tuple[Item, float]]] = []
    page: list[tuple[Item, float]] = []
    used = 0.0
    k = 0
    while k < len(items):
        item = items[k]
        gap = item.before if page else 0.0
        need = gap + item.height
        if item.keep and k + 1 < len(items):
            need += items[k + 1].before + items[k + 1].height
        if page and used + need > room:
            pages.append(page)
            page, used = [], 0.0
            continue
        if not page and item.head is not None:
            page.append((item.head, 0.0))
            used = item.head.height
        page.append((item, used + gap))
        used += gap + item.height
        k += 1
    if page or not pages:
        pages.append(page)
    return pages


def text_items(metrics, text, size=TEXT_SIZE, width=BODY_W, x=LEFT, weight="normal",
               before=0.0, keep=False, color="black", family=FONT, bullet=None, anchor=None,
               leading=1.32):
    """A paragraph as one Item per line (so it may continue on the next page); a line with a
    tall or deep formula is as much taller as :func:`line_room` says."""
    indent = 12.0 if bullet else 0.0
    lines = metrics.wrap(text, width - indent, size, weight, family)
    items = []
    for k, line in enumerate(lines):
        above, below = line_room(line, size, size * leading, weight, family)

        def draw(figure, top, line=line, first=(k == 0), above=above):
            base = top - size - above
            if first and bullet:
                draw_text(figure, x, base, bullet, size, weight, color, family=family)
            draw_text(figure, x + indent, base, line, size, weight, color, family=family)
        items.append(Item(size * leading + above + below, draw, before if k == 0 else 0.0,
                          keep=keep and k == len(lines) - 1,
                          anchor=anchor if k == 0 else None))
    return items


def table_items(metrics, head, rows, fractions, numeric=(), fills=None, size=TABLE_SIZE,
                width=BODY_W, max_height=BODY_TOP - BODY_BOTTOM - 40):
    """A ruled table as Items: its head (repeated on every page it continues on) and one Item
    per row, every cell wrapped to its column; the last row keeps the one before it company
    on its page."""
    total = sum(fractions)
    widths = [width * f / total for f in fractions]
    xs = [LEFT + sum(widths[:j]) for j in range(len(widths))]
    pad, leading = 2.6, size * 1.24

    def row_item(cells, weight="normal", fill=None):
        wrapped = [metrics.wrap(str(c), w - 2 * pad, size, weight) for c, w in zip(cells, widths)]
        most = max(1, int((max_height - 2 * pad) // leading))
        for j, lines in enumerate(wrapped):
            if len(lines) > most:
                wrapped[j] = lines[:most - 1] + [metrics.fit(" ".join(lines[most - 1:]),
                                                             widths[j] - 2 * pad, size, weight)]
        rooms = [[line_room(line, size, leading, weight) for line in lines] for lines in wrapped]
        height = (max(len(lines) * leading + sum(a + b for a, b in room)
                      for lines, room in zip(wrapped, rooms))
                  + 2 * pad - (leading - size) + 1.0)

        def draw(figure, top):
            bottom = top - height
            if fill:
                _box(figure, LEFT, bottom, width, height, fill)
            for j, (lines, room) in enumerate(zip(wrapped, rooms)):
                y = top - pad - size * 0.93
                for line, (above, below) in zip(lines, room):
                    y -= above
                    if j in numeric and weight == "normal":
                        draw_text(figure, xs[j] + widths[j] - pad, y, line, size, weight,
                                  ha="right")
                    else:
                        draw_text(figure, xs[j] + pad, y, line, size, weight)
                    y -= leading + below
            draw_line(figure, LEFT, bottom, LEFT + width, bottom, 0.4)
            for x in [*xs, LEFT + width]:
                draw_line(figure, x, top, x, bottom, 0.4)
        return Item(height, draw)

    header = row_item(head, "bold", HEAD_FILL)
    top_rule = header.draw

    def draw_head(figure, top):
        top_rule(figure, top)
        draw_line(figure, LEFT, top, LEFT + width, top, 0.8, "0.3")
    header.draw, header.keep = draw_head, True
    body = [row_item(r, fill=(fills[k] if fills else None)) for k, r in enumerate(rows)]
    for item in body:
        item.head = header
    if len(body) > 2:
        body[-2].keep = True      # the last row never alone on a page of its own
    return [header, *body]


