"""``glidecli report``: one self-contained HTML page and one PDF with every figure of the spec,
its caption, equations and data, the errata, the verify table, the claims table and, beyond the
report, "Where the flat Earth holds" (the flat-Earth validity map of ``glidecli simulate --map``
on its default grid, with its 1% / 10% statements computed from the map's table) and "Where
the second-order theory holds" (Chapman's theory against the spherical integration, the map
and statements of ``simulate --map`` computed from its 210 cells).

Everything is computed in memory first (figures in worker processes, the checks through
:func:`glidecli.pipeline.run_verify`, the claims through :func:`glidecli.statements.evaluate_all`);
:func:`write_report` then writes ``report.html`` and ``report.pdf``, each atomically.

The HTML embeds its images and CSV files as ``data:`` URLs, has no script and names no external
URL, so it reads offline in any browser; a contents grid at the top, a link back to it after
every figure and table, and a provenance footer (date, versions, git commit, spec).

The PDF (A4 landscape) has a cover with the summary and the provenance, a contents page with
page numbers (each entry a link), one page per figure (the plot as vector graphics, its caption
below, equations and notes beside), the errata, and the verify and claims tables as ruled tables
with wrapped cells, and the validity map's page; every page carries its number, and the
outline (bookmarks) has one entry per figure, per table and for the map.  Matplotlib draws the
pages (TrueType fonts, ``pdf.fonttype`` 42); pypdf adds the outline and the links.  Same
data, same bytes: no timestamps in the metadata, a file identifier derived from the content.

The modules, each importing only those listed before it:

- :mod:`.content`: the ReportData and :func:`build`, the provenance, the summary, the table rows;
- :mod:`.notation`: the plain-text notation typeset (mathtext for the PDF, MathML for the HTML);
- :mod:`.markdown`: the errata's Markdown subset, and the errata as the report shows them;
- :mod:`.html`: report.html;
- :mod:`.pdf`: report.pdf (:mod:`.pdf.layout`, :mod:`.pdf.plan`, :mod:`.pdf.pages`);
- :mod:`.cache`: both files written, and the report's incremental build.

This package knows nothing of click; :mod:`glidecli.cli` is the command.  The names below are
its interface (``from glidecli import report; report.build(...)``).
"""
from __future__ import annotations

from ..writers import notation
from .cache import report_cached, report_key, write_report
from .content import (
    AUTHOR,
    CLAIMS_HEAD,
    DEVELOPER_TITLE,
    MAP_CSV,
    OUTLINE_TABLES,
    SECOND_ORDER_CSV,
    SECOND_ORDER_TITLE,
    TITLE,
    VALIDITY_TITLE,
    VERIFY_HEAD,
    FigureEntry,
    ReportData,
    build,
    claims_rows,
    compute_figures,
    csv_shape,
    draw_untitled,
    errata_text,
    figure_entry,
    git_commit,
    outline_tables,
    png_size,
    provenance,
    second_order_intro,
    spec_label,
    summary_lines,
    validity_intro,
    verify_rows,
)
from .html import BACK_LINK, escaped, html_text
from .markdown import inline_markdown, markdown_blocks, markdown_html, plain_markdown
from .pdf.layout import FAIL_FILL, PAGE_SIZE, Item, Metrics, paginate, table_items, text_items
from .pdf.pages import PDF_METADATA, pdf_bytes
from .pdf.plan import (
    PdfPage,
    PdfPlan,
    cover_items,
    errata_items,
    pdf_page_count,
    pdf_plan,
    pdf_tables,
)

__all__ = [
    # content
    "TITLE", "AUTHOR", "VERIFY_HEAD", "CLAIMS_HEAD", "OUTLINE_TABLES", "VALIDITY_TITLE",
    "SECOND_ORDER_TITLE", "SECOND_ORDER_CSV", "MAP_CSV", "DEVELOPER_TITLE", "draw_untitled",
    "FigureEntry", "ReportData", "build", "compute_figures", "figure_entry",
    "errata_text", "outline_tables", "provenance", "git_commit", "spec_label", "summary_lines",
    "verify_rows", "claims_rows", "validity_intro", "second_order_intro", "png_size", "csv_shape",
    "notation",
    # markdown
    "markdown_blocks", "inline_markdown", "plain_markdown", "markdown_html",
    # html
    "BACK_LINK", "html_text",
    "escaped",          # the HTML escape, which the tests use to find escaped text in the page
    # pdf
    "PAGE_SIZE", "FAIL_FILL", "PDF_METADATA", "Metrics", "Item", "paginate", "text_items",
    "table_items", "errata_items", "cover_items", "pdf_tables", "PdfPage", "PdfPlan",
    "pdf_plan", "pdf_page_count", "pdf_bytes",
    # cache
    "write_report", "report_key", "report_cached",
]
