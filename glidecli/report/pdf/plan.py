"""The plan of report.pdf: every page's content laid out before anything is drawn (so the
contents can give page numbers): the cover, the contents, a page per figure, the errata, the
verify and claims tables, the validity map's page; and the outline.
"""
from __future__ import annotations

from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Any

from ... import __version__
from ...progress import SILENT
from ...writers.notation import mathtext, prose
from ..content import (
    AUTHOR,
    CLAIMS_HEAD,
    DEVELOPER_NOTES,
    DEVELOPER_TITLE,
    OUTLINE_TABLES,
    PROOFS_INTRO,
    SECOND_ORDER_TITLE,
    SECOND_ORDER_WHAT,
    TITLE,
    VALIDITY_TITLE,
    VALIDITY_WHAT,
    VERIFY_HEAD,
    claims_intro,
    claims_rows,
    code_mathtext,
    data_provenance,
    outline_tables,
    shown_as_failure,
    summary_lines,
    verify_intro,
    verify_rows,
)
from ..markdown import errata_proofs, mathtext_markdown, plain_markdown, report_errata

if TYPE_CHECKING:
    from ..content import FigureEntry
from .layout import (
    BODY_BOTTOM,
    BODY_TOP,
    CLAIMS_FRACTIONS,
    FAIL_FILL,
    GREY,
    LEFT,
    MONO,
    PAGE_H,
    RIGHT,
    VERIFY_FRACTIONS,
    Item,
    Metrics,
    draw_line,
    draw_text,
    paginate,
    table_items,
    text_items,
)


def _table_fractions(head, rows, cap=70):
    """Column widths for a table of unknown content: in proportion to its longest cells."""
    return [max(6, min(cap, max(len(str(r[j])) for r in [head, *rows])))
            for j in range(len(head))]


def errata_items(metrics, text, on_block=None):
    """The errata (Markdown) as flowing Items; each second-level heading is an anchor
    ("errata", title) for the outline.  ``on_block(block)`` after each block is laid out
    (progress: the errata's formulas are the costliest text of the PDF)."""
    items = []
    for block in report_errata(text):
        items += _ERRATA_ITEMS.get(block[0], _errata_table)(metrics, block)
        if on_block:
            on_block(block)
    return items


_ERRATA_HEADING_SIZES = {1: 12.5, 2: 11.0, 3: 9.8}      # and 9.5 below


def _errata_heading(metrics, block):
    title = prose(plain_markdown(block[2]))
    return text_items(metrics, title, _ERRATA_HEADING_SIZES.get(block[1], 9.5), weight="bold",
                      before=12.0, keep=True,
                      anchor=("errata", title) if block[1] == 2 else None)


def _errata_paragraph(metrics, block):
    return text_items(metrics, mathtext_markdown(block[1]), before=5.0)


def _errata_list(metrics, block):
    """A list; an erratum "... Printed: ... Corrected: ... Proof: ..." as its lead, then the
    three parts, each labelled on a line of its own, indented."""
    import re

    items = []
    for n, entry in enumerate(block[2]):
        parts = re.split(r"\s(Printed|Corrected|Proof):\s", " " + entry)
        items += text_items(metrics, mathtext_markdown(parts[0].strip()), before=3.5,
                            bullet=f"{n + 1}." if block[1] else "•")
        for k in range(1, len(parts) - 1, 2):
            items += text_items(metrics, f"{parts[k]}: " + mathtext_markdown(parts[k + 1].strip()),
                                before=1.0, x=LEFT + 24, width=RIGHT - LEFT - 24)
    return items


def _errata_code(metrics, block):
    items = []
    for n, line in enumerate(block[1].split("\n")):
        items += text_items(metrics, line or " ", 8.0, family=MONO,
                            before=5.0 if n == 0 else 0.0, x=LEFT + 12)
    return items


def _errata_table(metrics, block):
    head = [mathtext_markdown(c) for c in block[1]]
    rows = [[mathtext_markdown(c) for c in r] for r in block[2]]
    table = table_items(metrics, head, rows, _table_fractions(head, rows), size=7.5)
    table[0].before = 8.0
    return table


_ERRATA_ITEMS = {"heading": _errata_heading, "para": _errata_paragraph, "list": _errata_list,
                 "code": _errata_code}      # and tables


def _marked_rows(checks):
    """The verify rows, a failed verification marked FAIL (also shaded in the PDF)."""
    return [(*r[:3], r[3] + " FAIL" if shown_as_failure(c) else r[3], *r[4:])
            for c, r in zip(checks, verify_rows(checks))]


def pdf_tables(data):
    """[(outline title, head, rows, column fractions, numeric columns, row fills)] of the
    PDF's two result tables."""
    fills = [FAIL_FILL if shown_as_failure(c) else None for c in data.checks]
    return [(OUTLINE_TABLES[1], VERIFY_HEAD, _typeset_rows(_marked_rows(data.checks), skip=1),
             VERIFY_FRACTIONS, (3, 4, 5), fills),
            (OUTLINE_TABLES[2], CLAIMS_HEAD, _typeset_rows(claims_rows(data.claims), skip=1),
             CLAIMS_FRACTIONS, (), None)]


def _typeset_rows(rows, skip=3):
    """Table rows with the formulas of their cells (from column ``skip`` on) as mathtext."""
    return [(*r[:skip], *(mathtext(str(c)) for c in r[skip:])) for r in rows]


def developer_items(metrics, data):
    """The appendix "For developers": the commands behind the report's parts, the tests that
    prove each erratum (monospace)."""
    items = []
    for note in DEVELOPER_NOTES:
        items += text_items(metrics, code_mathtext(note), before=4, bullet="•")
    proofs = errata_proofs(data.errata)
    if proofs:
        items += text_items(metrics, "The tests that prove the errata", 11.0, weight="bold",
                            before=12.0, keep=True)
        items += text_items(metrics, PROOFS_INTRO, before=2.0, keep=True)
        for label, tests in proofs:
            for k, test in enumerate(tests):
                items.append(_proof_line(mathtext_markdown(label) if k == 0 else "", test,
                                         before=3.0 if k == 0 else 0.0))
    return items


PROOF_INDENT = 34.0      # the tests of an erratum beside its number, not under it


def _proof_line(label, test, before, size=7.5):
    """One line of the appendix's list of proofs: the erratum's number (bold, only on its
    first line), then one test in monospace."""
    def draw(figure, top):
        base = top - size
        if label:
            draw_text(figure, LEFT, base, label, 8.5, "bold")
        draw_text(figure, LEFT + PROOF_INDENT, base, test, size, family=MONO)
    return Item(size * 1.45, draw, before)


def cover_items(metrics, data):
    items = text_items(metrics, TITLE, 20, weight="bold")
    items += text_items(metrics, f"The figures of {AUTHOR}, recomputed from the closed forms by "
                        f"glidecli {__version__}, with the errata of the printed equations and "
                        "the numerical checks of every figure.", 11, color=GREY, before=6)
    items += text_items(metrics, "Summary", 12.5, weight="bold", before=18, keep=True)
    for line in summary_lines(data):
        items += text_items(metrics, mathtext(line), 10, before=4, bullet="•")
    items += text_items(metrics, "Provenance", 12.5, weight="bold", before=18, keep=True)
    for key, value in data_provenance(data):
        items += text_items(metrics, f"{key}: {value}", 9.5, before=2)
    return items


# --------------------------------------------------------------------------- PDF: the plan
@dataclass
class PdfPage:
    """One page of report.pdf: its running header and what it holds."""
    kind: str                # "flow", "figure", "validity" (the flat-Earth map) or
    #                          "second_order" (the second-order theory's map)
    header: str
    title: str = ""          # printed above the body of a flowing page
    body: list[tuple[Item, float]] = field(default_factory=list)   # flow: [(Item, offset)]
    entry: FigureEntry | None = None     # figure: the FigureEntry


@dataclass
class PdfPlan:
    pages: list[PdfPage]
    outline: list[tuple[str, int, list[tuple[str, int]]]]   # [(title, page, [(child, page)])]
    contents: int            # index of the first contents page
    targets: dict[tuple[Any, ...], int]            # link key -> page index


def _contents_items(metrics, entries, numbers=None):
    """One Item per contents entry (label, title, key): the title, dot leaders and its page
    number; the whole line is a link to that page.  The lines close up (down to 12 points) so
    that the 31 figures and the report's parts fit one page."""
    size = 9.0
    height = max(12.0, min(13.5, (BODY_TOP - BODY_BOTTOM - 9.0) / max(len(entries), 1)))
    items = []
    for label, title, key in entries:
        page = "" if numbers is None else str(numbers[key] + 1)

        def draw(figure, top, label=label, title=title, page=page, key=key):
            base = top - size - 2
            draw_text(figure, LEFT, base, label, size, "bold")
            room = RIGHT - 40 - (LEFT + 84)
            shown = metrics.fit(title, room, size)
            draw_text(figure, LEFT + 84, base, shown, size)
            end = LEFT + 84 + metrics.width(shown, size) + 6
            if end < RIGHT - 30:
                draw_line(figure, end, base + 1, RIGHT - 28, base + 1, 0.7, "0.6", ":")
            draw_text(figure, RIGHT, base, page, size, ha="right")
            return [((LEFT - 2, top - height + 2, RIGHT + 2, top + 1), key)]
        items.append(Item(height, draw, before=8.0 if label == OUTLINE_TABLES[0] else 0.0))
    return items


def pdf_plan(data, metrics=None, progress=SILENT):
    """The pages of report.pdf, in order: cover, contents, one page per figure, the errata,
    the verify table, the claims table.  Every page's content is laid out here (so the
    contents can give page numbers before anything is drawn); ``progress`` hears of each
    block of the errata and each table laid out."""
    metrics = metrics or Metrics()
    entries = _contents_entries(data)
    contents_pages = len(paginate(_contents_items(metrics, entries), BODY_TOP - BODY_BOTTOM))
    pages = [PdfPage("flow", "", body=body) for body in
             paginate(cover_items(metrics, data), PAGE_H - 90 - BODY_BOTTOM)]
    first_contents = len(pages)
    pages += [PdfPage("flow", "Contents", "Contents") for _ in range(contents_pages)]
    where = {}
    for f in data.figures:
        where[("fig", f.number)] = len(pages)
        pages.append(PdfPage("figure", f"Fig. {f.number} (Sec. {f.spec.section})", entry=f))
    children = _add_flow_pages(pages, where, _flows(metrics, data, progress))
    if data.validity is not None:
        where[("table", VALIDITY_TITLE)] = len(pages)
        pages.append(PdfPage("validity", "Flat Earth", VALIDITY_TITLE, entry=data.validity))
    if data.second_order is not None:
        where[("table", SECOND_ORDER_TITLE)] = len(pages)
        pages.append(PdfPage("second_order", "Second order", SECOND_ORDER_TITLE,
                             entry=data.second_order))
    children.update(_add_flow_pages(pages, where, [(DEVELOPER_TITLE, "Appendix",
                                                    developer_items(metrics, data))]))
    _fill_contents(pages, first_contents, contents_pages,
                   _contents_items(metrics, entries, where))
    return PdfPlan(pages, _outline(data, where, children), first_contents, where)


def _contents_entries(data):
    """(label, title, link key) of each contents entry: the figures, then the report's parts."""
    entries = [(f"Fig. {f.number}", f.spec.caption, ("fig", f.number)) for f in data.figures]
    entries += [({VALIDITY_TITLE: "Flat Earth", SECOND_ORDER_TITLE: "Second order"}.get(
                     t, t.split(" (")[0]),
                 {"Errata": "the printed equations glidecli corrects",
                  "Verification": f"{len(data.checks)} numerical checks",
                  "Claims": f"{len(data.claims)} statements of the report",
                  VALIDITY_TITLE: f"{VALIDITY_TITLE}: {VALIDITY_WHAT}",
                  SECOND_ORDER_TITLE: f"{SECOND_ORDER_TITLE}: {SECOND_ORDER_WHAT}"
                  }[t.split(" (")[0]],
                 ("table", t)) for t in outline_tables(data)]
    entries.append(("Appendix", f"{DEVELOPER_TITLE}: commands and tests",
                    ("table", DEVELOPER_TITLE)))
    return entries


def _flows(metrics, data, progress=SILENT):
    """[(outline title, running header, Items)] of the flowing parts: the errata, the tables,
    each table after the paragraph that says what its columns are (a phase of ``progress``:
    one step per block of the errata and per table)."""
    tables = pdf_tables(data)
    progress.phase("report: PDF layout", len(report_errata(data.errata)) + len(tables))
    flows = [(OUTLINE_TABLES[0], "Errata", errata_items(metrics, data.errata, progress.step))]
    intros = {OUTLINE_TABLES[1]: verify_intro(), OUTLINE_TABLES[2]: claims_intro()}
    for title, head, rows, fractions, numeric, fills in tables:
        intro = text_items(metrics, mathtext(intros[title]), 9.0, keep=True)
        table = table_items(metrics, head, rows, fractions, numeric, fills)
        table[0].before = 8.0
        flows.append((title, title.split(" (")[0], intro + table))
        progress.advance()
    return flows


def _add_flow_pages(pages, where, flows):
    """Append the pages of each flowing part to ``pages`` (its first page recorded in
    ``where``); returns {outline title: [(child title, page index)]} of the anchored Items
    (the errata's sections)."""
    children: dict[str, list[tuple[str, int]]] = {}
    for title, header, items in flows:
        where[("table", title)] = len(pages)
        body_pages = paginate(items)
        for k, body in enumerate(body_pages):
            for item, _ in body:
                if item.anchor is not None:
                    children.setdefault(title, []).append((item.anchor[1], len(pages)))
            pages.append(PdfPage("flow", header, title + (" (continued)" if k else ""), body))
    return children


def _fill_contents(pages, first, count, items):
    """The contents Items (page numbers known now) into the ``count`` pages reserved for them
    from page ``first``."""
    contents = paginate(items, BODY_TOP - BODY_BOTTOM)
    assert len(contents) == count
    for k, body in enumerate(contents):
        pages[first + k].body = body
        pages[first + k].title = "Contents" + (" (continued)" if k else "")


def _outline(data, where, children):
    """[(title, page index, [(child title, page index)])]: the figures, then the parts."""
    outline: list[tuple[str, int, list[tuple[str, int]]]] = [
        (f"Fig. {f.number}. {f.spec.caption}", where[("fig", f.number)], [])
        for f in data.figures]
    outline += [(t, where[("table", t)], children.get(t, [])) for t in outline_tables(data)]
    outline.append((DEVELOPER_TITLE, where[("table", DEVELOPER_TITLE)], []))
    return outline


def pdf_page_count(data):
    """Pages of report.pdf."""
    return len(pdf_plan(data).pages)

