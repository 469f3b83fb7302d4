"""report.pdf drawn: matplotlib draws each page of the plan (the running header and footer, a
figure's page, the validity maps' pages, the flowing pages), pypdf adds the outline and the
links; :func:`pdf_bytes` is the whole PDF.
"""
from __future__ import annotations

import io

from ... import __version__
from ...progress import SILENT
from ...writers.mathtext import share_mathtext
from ...writers.notation import mathtext
from ..content import (
    AUTHOR,
    MAP_CSV,
    SECOND_ORDER_CSV,
    TITLE,
    csv_shape,
    second_order_intro,
    validity_intro,
)
from .layout import (
    BODY_BOTTOM,
    BODY_TOP,
    BODY_W,
    FOOTER_RULE,
    FOOTER_Y,
    GREY,
    HEADER_RULE,
    HEADER_Y,
    LEFT,
    PAGE_H,
    PAGE_SIZE,
    PAGE_W,
    PDF_RC,
    RIGHT,
    TITLE_Y,
    Metrics,
    draw_line,
    draw_text,
    line_room,
)
from .plan import pdf_plan

PDF_METADATA = {"Title": f"glidecli report: {TITLE}", "Author": None, "Subject": None,
                "Keywords": None, "Creator": None, "Producer": None,
                "CreationDate": None, "ModDate": None}


# --------------------------------------------------------------------------- PDF: drawing
FIGURE_PLOT = (0.95, 0.5, 9.8, 5.3)     # inches: the plot's left, top, width and height
FIGURE_COLUMNS = 3                      # the notes under the caption: at most in 3 columns
NOTE_SIZES = (8.5, 7.8, 7.2, 6.6, 6.2)   # their sizes, the largest that fits
NOTE_GAP = 14.0                          # points between two columns


def _figure_page(figure, entry, metrics):
    """The plot (vector graphics, at the page's width, without its title), the caption once
    below it, then the section, equations, notes and data under the caption: in columns that
    break only between entries, or in one block across the page (:func:`notes_layout`)."""
    _plot(figure, entry)
    y = _caption(figure, entry, metrics) - 6
    size, width, columns = notes_layout(metrics, _side_blocks(entry), notes_room(entry, metrics))
    for k, lines in enumerate(columns):
        x = LEFT + k * (width + NOTE_GAP)
        top = y
        for kind, line in lines:
            above, below = line_room(line, size, size * 1.3)
            top -= size * 1.3 + above
            draw_text(figure, x, top, line, size, "bold" if kind == "label" else "normal")
            top -= below


def _plot(figure, entry):
    from ..content import draw_untitled

    width, height = PAGE_SIZE
    px, py, pw, ph = FIGURE_PLOT
    grid = figure.add_gridspec(3, 3, width_ratios=[px, pw, width - px - pw],
                               height_ratios=[py, ph, height - py - ph])
    draw_untitled(entry.spec, entry.result, 72, figure.add_subfigure(grid[1, 1]))


def _caption_lines(entry, metrics):
    """[(baseline, line)] of the caption under the plot, typeset, centred on the page."""
    px, py, pw, ph = FIGURE_PLOT
    y = (PAGE_SIZE[1] - py - ph) * 72 - 14
    return [(y - 14 * k, line) for k, line in enumerate(
        metrics.wrap(mathtext(f"Fig. {entry.number}. {entry.spec.caption}"), BODY_W, 10.5,
                     style="italic"))]


def _caption(figure, entry, metrics):
    """The caption under the plot; returns the baseline of its last line."""
    lines = _caption_lines(entry, metrics)
    for y, line in lines:
        draw_text(figure, PAGE_W / 2, y, line, 10.5, style="italic", ha="center")
    return lines[-1][0]


def notes_room(entry, metrics):
    """The height in points under a figure page's caption for its notes."""
    return _caption_lines(entry, metrics)[-1][0] - 6 - BODY_BOTTOM


def _side_blocks(entry):
    """[(label, text)] under the caption: section, equations, notes, computed notes, data;
    their formulas as mathtext."""
    fig = entry.spec
    columns, nrows = csv_shape(entry.csv)
    blocks = [("Section", str(fig.section)), ("Equations", mathtext(str(fig.equations)))]
    if fig.notes:
        blocks.append(("Notes", mathtext(" ".join(str(fig.notes).split()))))
    for note in getattr(entry.result, "notes", None) or []:
        blocks.append(("Computed", mathtext(str(note))))
    blocks.append(("Data", f"{entry.stem}.csv: {nrows} rows, {len(columns)} columns "
                   "(embedded in report.html, with the meaning and unit of each column)"))
    return blocks


def _entries(metrics, blocks, width, size):
    """Each block as one entry, [(kind, line)]: its label, then its text wrapped to ``width``;
    and the height of each entry in points."""
    entries = []
    for label, text in blocks:
        entries.append([("label", label)]
                       + [("text", line) for line in metrics.wrap(text, width, size)])
    heights = [sum(size * 1.3 + sum(line_room(line, size, size * 1.3)) for _, line in lines)
               for lines in entries]
    return entries, heights


def _packed(heights, count, room):
    """The entries (their ``heights``) in order into at most ``count`` columns of ``room``
    points, each column whole entries, the tallest column as short as it can be (ties: fewer
    columns): [[entry index]], or None if they do not fit."""
    from itertools import combinations

    n, best = len(heights), None
    for cuts in range(min(count, n)):
        for where in combinations(range(1, n), cuts):
            bounds = (0, *where, n)
            tallest = max(sum(heights[a:b]) for a, b in zip(bounds, bounds[1:]))
            if tallest <= room and (best is None or tallest < best[0] - 1e-9):
                best = (tallest, [list(range(a, b)) for a, b in zip(bounds, bounds[1:])])
    return None if best is None else best[1]


def notes_layout(metrics, blocks, room):
    """(size, column width, [[(kind, line)] per column]) of the ``blocks`` [(label, text)]
    under a figure's caption, in ``room`` points of height: at the largest of
    :data:`NOTE_SIZES` where they fit, in 3 columns, else 2, else one block across the page,
    a column breaking only between two entries (never inside a sentence).  What fits nowhere
    is one block at the smallest size, cut, its last line ending in an ellipsis."""
    for size in NOTE_SIZES:
        for count in range(FIGURE_COLUMNS, 0, -1):
            width = (BODY_W - NOTE_GAP * (count - 1)) / count
            entries, heights = _entries(metrics, blocks, width, size)
            packed = _packed(heights, count, room)
            if packed is not None:
                return size, width, [[line for k in column for line in entries[k]]
                                     for column in packed]
    size = NOTE_SIZES[-1]
    entries, _ = _entries(metrics, blocks, BODY_W, size)
    lines, kept, used = [line for entry in entries for line in entry], [], 0.0
    for kind, line in lines:
        height = size * 1.3 + sum(line_room(line, size, size * 1.3))
        if used + height > room:
            break
        kept.append((kind, line))
        used += height
    if kept and len(kept) < len(lines):
        kind, last = kept[-1]
        kept[-1] = (kind, metrics.fit(last + " …", BODY_W, size))
    return size, BODY_W, [kept]


def _validity_page(figure, validity, metrics):
    """The flat-Earth validity map's page: what it is, the map (vector graphics, across the
    page), its statements (computed from its table)."""
    from ...simulation.validity import draw_map

    _map_page(figure, metrics, lambda sub: draw_map(sub, validity.table), VALIDITY_MAP_H,
              validity_intro(), validity.statements, MAP_CSV)


def _second_order_page(figure, second, metrics):
    """The second-order theory's validity map's page: what it is, the map (the drawing of
    ``simulate --map``, as vector graphics across the page), its statements (computed from
    its cells)."""
    from ...simulation.second_order import draw_map

    _map_page(figure, metrics, lambda sub: draw_map(sub, second.cells), SECOND_ORDER_MAP_H,
              second_order_intro(second.cells), second.statements, SECOND_ORDER_CSV)


VALIDITY_MAP_H = 3.9           # inches: the flat-Earth map's row of panels
SECOND_ORDER_MAP_H = 4.5       # inches: the second-order map's two rows
MAP_TEXT_SIZES = (8.5, 8.0, 7.4, 6.8)


def map_page_layout(metrics, intro, statements, csv_name, map_h):
    """(size, the intro's lines, [the lines of each statement, then of the data line]) of a
    map's page: the largest of :data:`MAP_TEXT_SIZES` at which the paragraph ``intro`` above
    the map and the rest below it fit the page with the map ``map_h`` inches high."""
    def height(blocks, size):
        return sum(size * 1.3 + sum(line_room(line, size, size * 1.3)) for lines in blocks
                   for line in lines) + 4 * len(blocks)

    room = TITLE_Y - 10 - BODY_BOTTOM - map_h * 72 - 8
    for size in MAP_TEXT_SIZES:
        above = metrics.wrap(mathtext(intro), BODY_W, size)
        below = [metrics.wrap(mathtext(t), BODY_W - 12, size) for t in statements]
        below.append([f"Data: {csv_name} (embedded in report.html)."])
        if height([above], size) + height(below, size) <= room:
            break
    return size, above, below


def _text_block(figure, y, lines, size, bullet=False):
    """``lines`` drawn from ``y`` down (a bullet before the first when ``bullet``); returns
    the baseline of the last, less its room below."""
    for n, line in enumerate(lines):
        above, below = line_room(line, size, size * 1.3)
        y -= size * 1.3 + above
        if bullet and n == 0:
            draw_text(figure, LEFT, y, "•", size)
        draw_text(figure, LEFT + (12 if bullet else 0), y, line, size)
        y -= below
    return y - 4


def _map_page(figure, metrics, draw, map_h, intro, statements, csv_name):
    """A validity map's page under its title: the paragraph ``intro`` (what the map's cells
    and colours are), then ``draw(subfigure)`` across the page, ``map_h`` inches high, then
    the ``statements`` as bullets and the name of its CSV, at the largest size that fits."""
    from ...writers.plot import rc_style

    width, height = PAGE_SIZE
    size, above, below = map_page_layout(metrics, intro, statements, csv_name, map_h)
    y = _text_block(figure, TITLE_Y - 10, above, size)
    top = (PAGE_H - y + 2) / 72
    grid = figure.add_gridspec(3, 3, width_ratios=[LEFT / 72, BODY_W / 72, width - RIGHT / 72],
                               height_ratios=[top, map_h, height - top - map_h])
    with rc_style({"font.size": 7.5}):
        draw(figure.add_subfigure(grid[1, 1]))
    y = (height - top - map_h) * 72 - 8
    for k, lines in enumerate(below):
        y = _text_block(figure, y, lines, size, bullet=k < len(below) - 1)


def _page_frame(figure, page, number, total, metrics):
    """Running header and footer: the page number on every page, a link to the contents."""
    draw_text(figure, LEFT, HEADER_Y, f"glidecli report · {AUTHOR}, {TITLE}", 7.5, color=GREY)
    if page.header:
        draw_text(figure, RIGHT, HEADER_Y, page.header, 7.5, "bold", GREY, ha="right")
    draw_line(figure, LEFT, HEADER_RULE, RIGHT, HEADER_RULE, 0.5, "0.7")
    draw_line(figure, LEFT, FOOTER_RULE, RIGHT, FOOTER_RULE, 0.5, "0.7")
    draw_text(figure, RIGHT, FOOTER_Y, f"Page {number} of {total}", 8, ha="right")
    links = []
    if page.header != "Contents":
        draw_text(figure, LEFT, FOOTER_Y, "Contents", 8, color="#1a4f8b")
        links.append(((LEFT - 2, FOOTER_Y - 3, LEFT + metrics.width("Contents", 8) + 2,
                       FOOTER_Y + 9), "contents"))
    return links


def _draw_page(plan, index, metrics):
    """Page ``index`` of the plan as a matplotlib Figure, and its links [(rect, page index)]."""
    from matplotlib.figure import Figure

    page = plan.pages[index]
    figure = Figure(figsize=PAGE_SIZE, dpi=72)
    share_mathtext(figure)
    links = _page_frame(figure, page, index + 1, len(plan.pages), metrics)
    if page.kind == "figure":
        _figure_page(figure, page.entry, metrics)
    elif page.kind == "validity":
        draw_text(figure, LEFT, TITLE_Y, page.title, 14, "bold")
        _validity_page(figure, page.entry, metrics)
    elif page.kind == "second_order":
        draw_text(figure, LEFT, TITLE_Y, page.title, 14, "bold")
        _second_order_page(figure, page.entry, metrics)
    else:
        top = PAGE_H - 90 if not page.header else BODY_TOP
        if page.title:
            draw_text(figure, LEFT, TITLE_Y, page.title, 14, "bold")
        for item, offset in page.body:
            links += item.draw(figure, top - offset) or []
    targets = {"contents": plan.contents, **plan.targets}
    return figure, [(rect, targets[key]) for rect, key in links]


def _with_outline(raw, plan, links):
    """The matplotlib PDF with pypdf's outline (one entry per figure and table, errata sections
    nested), link annotations, the outline shown on opening, fixed metadata and a file
    identifier made from the content."""
    import hashlib

    from pypdf import PdfReader, PdfWriter
    from pypdf.annotations import Link
    from pypdf.generic import ArrayObject, ByteStringObject

    writer = PdfWriter(clone_from=PdfReader(io.BytesIO(raw)))
    for title, page, children in plan.outline:
        parent = writer.add_outline_item(title=title, page_number=page, is_open=False)
        for child, child_page in children:
            writer.add_outline_item(title=child, page_number=child_page, parent=parent)
    for index, rect, target in links:
        writer.add_annotation(page_number=index, annotation=Link(
            rect=tuple(round(v, 2) for v in rect), target_page_index=target, border=[0, 0, 0]))
    writer.page_mode = "/UseOutlines"
    writer.metadata = {"/Title": PDF_METADATA["Title"], "/Creator": f"glidecli {__version__}",
                       "/Producer": "glidecli (matplotlib, pypdf)"}
    if hasattr(writer, "_file_identifiers"):     # pypdf has no public setter; else no /ID
        digest = ByteStringObject(hashlib.md5(raw).digest())
        writer._file_identifiers = ArrayObject([digest, digest])
    out = io.BytesIO()
    writer.write(out)
    return out.getvalue()


def pdf_bytes(data, progress=SILENT):
    """The report as a PDF (see the module's docstring): matplotlib draws the pages with
    TrueType fonts, pypdf adds the outline and the links.  ``progress`` hears of each page."""
    from matplotlib.backends.backend_pdf import PdfPages

    from ...writers.plot import rc_style

    metrics = Metrics()
    plan = pdf_plan(data, metrics, progress)
    links = []
    buffer = io.BytesIO()
    progress.phase("report: PDF pages", len(plan.pages))
    with rc_style(PDF_RC):      # the fonts are embedded when PdfPages closes
        with PdfPages(buffer, metadata=PDF_METADATA) as pdf:
            for index in range(len(plan.pages)):
                figure, page_links = _draw_page(plan, index, metrics)
                pdf.savefig(figure)
                links += [(index, rect, target) for rect, target in page_links]
                progress.advance()
    progress.beat()                          # (the fonts are embedded: seconds)
    return _with_outline(buffer.getvalue(), plan, links)

