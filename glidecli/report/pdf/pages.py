"""report.pdf drawn: matplotlib draws each page of the plan (the running header and footer, a
figure's page, the validity map's page, the flowing pages), pypdf adds the outline and the
links; :func:`pdf_bytes` is the whole PDF.
"""
from __future__ import annotations

import io

from ... import __version__
from ...progress import SILENT
from ...writers.mathtext import share_mathtext
from ...writers.notation import mathtext
from ..content import AUTHOR, MAP_CSV, TITLE, csv_shape, validity_intro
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
    _line,
    _text,
    line_room,
)
from .plan import pdf_plan

PDF_METADATA = {"Title": f"glidecli report: {TITLE}", "Author": None, "Subject": None,
                "Keywords": None, "Creator": None, "Producer": None,
                "CreationDate": None, "ModDate": None}


# --------------------------------------------------------------------------- PDF: drawing
FIGURE_PLOT = (0.95, 0.5, 9.8, 5.3)     # inches: the plot's left, top, width and height
FIGURE_COLUMNS = 3                      # the notes under the caption, in columns


def _figure_page(figure, entry, metrics):
    """The plot (vector graphics, at the page's width, without its title), the caption once
    below it, then the section, equations, notes and data in columns under the caption."""
    _plot(figure, entry)
    y = _caption(figure, entry, metrics) - 6
    gap = 14.0
    width = (BODY_W - gap * (FIGURE_COLUMNS - 1)) / FIGURE_COLUMNS
    size, columns = _fitted_columns(metrics, _side_blocks(entry), width, y - BODY_BOTTOM)
    for k, lines in enumerate(columns):
        x = LEFT + k * (width + gap)
        top = y
        for kind, line in lines:
            above, below = line_room(line, size, size * 1.3)
            top -= size * 1.3 + above
            _text(figure, x, top, line, size, "bold" if kind == "label" else "normal")
            top -= below


def _plot(figure, entry):
    from ..content import draw_untitled

    width, height = PAGE_SIZE
    px, py, pw, ph = FIGURE_PLOT
    grid = figure.add_gridspec(3, 3, width_ratios=[px, pw, width - px - pw],
                               height_ratios=[py, ph, height - py - ph])
    draw_untitled(entry.spec, entry.result, 72, figure.add_subfigure(grid[1, 1]))


def _caption(figure, entry, metrics):
    """The caption under the plot, centred on the page, typeset; returns the baseline of its
    last line."""
    px, py, pw, ph = FIGURE_PLOT
    y = (PAGE_SIZE[1] - py - ph) * 72 - 14
    for line in metrics.wrap(mathtext(f"Fig. {entry.number}. {entry.spec.caption}"), BODY_W,
                             10.5, style="italic"):
        _text(figure, PAGE_W / 2, y, line, 10.5, style="italic", ha="center")
        y -= 14
    return y + 14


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


def _fitted_columns(metrics, blocks, width, room):
    """(size, [[(kind, line)] per column]): the blocks wrapped at the largest size whose lines
    fill no more than the columns' ``room`` points; what does not fit at the smallest size is
    cut, its last line shown ending in an ellipsis."""
    for size in (8.5, 7.8, 7.2, 6.6, 6.2):
        lines = []
        for label, text in blocks:
            lines.append(("label", label))
            lines += [("text", line) for line in metrics.wrap(text, width, size)]
        heights = [size * 1.3 + sum(line_room(line, size, size * 1.3)) for _, line in lines]
        columns = _columns(lines, heights, room)
        if sum(len(column) for column in columns) == len(lines):
            break
    if sum(len(column) for column in columns) < len(lines) and columns and columns[-1]:
        kind, last = columns[-1][-1]
        columns[-1][-1] = (kind, metrics.fit(last + " …", width, size))
    return size, columns


def _columns(lines, heights, room):
    """``lines`` (with their ``heights``) filled into at most FIGURE_COLUMNS columns of
    ``room`` points, in order (a label never ends a column; every column takes a line)."""
    columns: list[list[tuple[str, str]]] = []
    k = 0
    while k < len(lines) and len(columns) < FIGURE_COLUMNS:
        end, used = k, 0.0
        while end < len(lines) and (end == k or used + heights[end] <= room):
            used += heights[end]
            end += 1
        if end - k > 1 and lines[end - 1][0] == "label":
            end -= 1          # a label never ends a column
        columns.append(lines[k:end])
        k = end
    return columns


def _validity_page(figure, validity, metrics):
    """The validity map (vector graphics, across the page under the title), then what it is
    and its statements (computed from its table)."""
    import matplotlib

    from ...simulation.validity import draw_map

    width, height = PAGE_SIZE
    top, map_h = (PAGE_H - TITLE_Y + 10) / 72, 4.0
    grid = figure.add_gridspec(3, 3, width_ratios=[LEFT / 72, BODY_W / 72, width - RIGHT / 72],
                               height_ratios=[top, map_h, height - top - map_h])
    with matplotlib.rc_context({"font.size": 7.5}):
        draw_map(figure.add_subfigure(grid[1, 1]), validity.table)
    y = (height - top - map_h) * 72 - 8
    for size in (8.5, 8.0, 7.4, 6.8):
        laid = [metrics.wrap(mathtext(validity_intro()), BODY_W, size)]
        laid += [metrics.wrap(mathtext(t), BODY_W - 12, size) for t in validity.statements]
        laid += [[f"Data: {MAP_CSV} (embedded in report.html)."]]
        if sum(size * 1.3 + sum(line_room(line, size, size * 1.3)) for lines in laid
               for line in lines) + 4 * len(laid) <= y - BODY_BOTTOM:
            break
    for k, lines in enumerate(laid):
        bullet = 0 < k < len(laid) - 1
        for n, line in enumerate(lines):
            above, below = line_room(line, size, size * 1.3)
            y -= size * 1.3 + above
            if bullet and n == 0:
                _text(figure, LEFT, y, "•", size)
            _text(figure, LEFT + (12 if bullet else 0), y, line, size)
            y -= below
        y -= 4


def _page_frame(figure, page, number, total, metrics):
    """Running header and footer: the page number on every page, a link to the contents."""
    _text(figure, LEFT, HEADER_Y, f"glidecli report · {AUTHOR}, {TITLE}", 7.5, color=GREY)
    if page.header:
        _text(figure, RIGHT, HEADER_Y, page.header, 7.5, "bold", GREY, ha="right")
    _line(figure, LEFT, HEADER_RULE, RIGHT, HEADER_RULE, 0.5, "0.7")
    _line(figure, LEFT, FOOTER_RULE, RIGHT, FOOTER_RULE, 0.5, "0.7")
    _text(figure, RIGHT, FOOTER_Y, f"Page {number} of {total}", 8, ha="right")
    links = []
    if page.header != "Contents":
        _text(figure, LEFT, FOOTER_Y, "Contents", 8, color="#1a4f8b")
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
        _text(figure, LEFT, TITLE_Y, page.title, 14, "bold")
        _validity_page(figure, page.entry, metrics)
    else:
        top = PAGE_H - 90 if not page.header else BODY_TOP
        if page.title:
            _text(figure, LEFT, TITLE_Y, page.title, 14, "bold")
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
    import matplotlib
    from matplotlib.backends.backend_pdf import PdfPages

    metrics = Metrics()
    plan = pdf_plan(data, metrics, progress)
    links = []
    buffer = io.BytesIO()
    progress.phase("report: PDF pages", len(plan.pages))
    with matplotlib.rc_context(PDF_RC):      # the fonts are embedded when PdfPages closes
        with PdfPages(buffer, metadata=PDF_METADATA) as pdf:
            for index in range(len(plan.pages)):
                figure, page_links = _draw_page(plan, index, metrics)
                pdf.savefig(figure)
                links += [(index, rect, target) for rect, target in page_links]
                progress.advance()
    progress.beat()                          # (the fonts are embedded: seconds)
    return _with_outline(buffer.getvalue(), plan, links)

