"""``glidecli report``: one self-contained HTML page and one PDF with every figure of the spec,
its caption, equations and data, the errata, the verify table and the claims table.

Everything is computed in memory first (figures in worker processes, the checks through
:func:`glidecli.pipeline.run_verify`, the claims through :func:`glidecli.claims.evaluate_all`);
:func:`write_report` then writes ``report.html`` and ``report.pdf``, each atomically.  The HTML
embeds its images and CSV files as ``data:`` URLs, has no script and names no external URL, so it
reads offline in any browser.  Both outputs are deterministic: no timestamps, fixed PDF metadata.

This module knows nothing of click; :mod:`glidecli.cli` is the command.
"""
from __future__ import annotations

import base64
import html
import io
import math
import re
import struct
import textwrap
from dataclasses import dataclass, field
from importlib import resources

from . import __version__

TITLE = "Analytical Theory of the Flight Paths of a Glider over a Flat Earth"
AUTHOR = "A. Miele (1960)"
REPORT_FIGURES = 31
ERRATA_RESOURCE = ("data", "ERRATA.md")
PREVIEW_ROWS = 5
DPI = 150
PDF_METADATA = {"Title": f"glidecli report: {TITLE}", "Author": None, "Subject": None,
                "Keywords": None, "Creator": None, "Producer": None,
                "CreationDate": None, "ModDate": None}
TABLE_PAGE_SIZE = (11.69, 8.27)       # A4 landscape, inches
TABLE_LINES_PER_PAGE = 52
VERIFY_HEAD = ("fig", "curve", "quantity", "verification", "validation", "measure", "note")
CLAIMS_HEAD = ("claim", "Sec.", "the report says", "computed", "verdict", "condition")


# --------------------------------------------------------------------------- the data
@dataclass
class FigureEntry:
    """One figure of the report: its validated spec, its data, and the PNG and CSV bytes."""
    number: int
    spec: object            # FigureSpec with its schema applied
    result: object          # FigureResult
    png: bytes
    csv: bytes

    @property
    def stem(self):
        return f"fig{self.number:02d}"


@dataclass
class ReportData:
    spec_file: str
    figures: list                           # FigureEntry, in figure order
    checks: list                            # glidecli.model.Check
    claims: list                            # [(Claim, Finding)]
    errata: str                             # Markdown text
    notes: list = field(default_factory=list)


def errata_text():
    """The project's errata document, shipped in the package (glidecli/data/ERRATA.md)."""
    return resources.files("glidecli").joinpath(*ERRATA_RESOURCE).read_text(encoding="utf-8")


def figure_entry(spec, number, dpi=DPI):
    """Compute figure ``number`` once and render its PNG and CSV (what
    :func:`glidecli.pipeline.render_figure` writes), keeping the FigureResult for the PDF."""
    from .pipeline import compute
    from .writers.csvfile import csv_text
    from .writers.plot import render

    fig, result = compute(spec, number)
    return FigureEntry(number, fig, result, render(fig, result, "png", dpi),
                       csv_text(result).encode("utf-8"))


def compute_figures(spec, numbers, jobs=1, dpi=DPI):
    """FigureEntry items for ``numbers`` in figure order (worker processes when jobs > 1)."""
    from .pipeline import parallel_map, validate_all

    validate_all(spec, numbers)
    return parallel_map(figure_entry, [(spec, n, dpi) for n in numbers], jobs)


def build(spec, numbers=None, jobs=1, log=None):
    """Everything the report shows, computed in memory: figures, checks, claims, errata."""
    import time

    from .claims import evaluate_all
    from .pipeline import run_verify

    start = time.perf_counter()
    say = log or (lambda message: None)
    numbers = list(spec.figures) if numbers is None else list(numbers)
    errata = errata_text()
    figures = compute_figures(spec, numbers, jobs)
    say(f"report: {len(figures)} figure(s) computed ({time.perf_counter() - start:.1f} s)")
    checks = run_verify(spec, numbers, jobs, guard=True)
    errors = [c for c in checks if c.measure == "error"]
    say(f"report: {len(checks)} check(s) run ({time.perf_counter() - start:.1f} s)"
        + "".join(f"; fig {c.figure}: {c.note}" for c in errors))
    claims = evaluate_all(spec)
    say(f"report: {len(claims)} claim(s) evaluated ({time.perf_counter() - start:.1f} s)")
    return ReportData(spec_file=str(spec.file), figures=figures, checks=checks, claims=claims,
                      errata=errata)


# --------------------------------------------------------------------------- shared helpers
def png_size(data):
    """(width, height) from a PNG's IHDR chunk; ValueError if ``data`` is not a PNG."""
    if data[:8] != b"\x89PNG\r\n\x1a\n" or data[12:16] != b"IHDR":
        raise ValueError("not a PNG")
    return struct.unpack(">II", data[16:24])


def csv_shape(data):
    """(columns, number of data rows) of CSV bytes."""
    lines = data.decode("utf-8").splitlines()
    return (lines[0].split(",") if lines else []), max(len(lines) - 1, 0)


def _is_failure(check):
    from .checks import is_failure

    return is_failure(check)


def _verdict_counts(claims):
    counts = {}
    for _, finding in claims:
        counts[finding.verdict] = counts.get(finding.verdict, 0) + 1
    return counts


def summary_lines(data):
    """The summary, as plain sentences (the HTML and the PDF cover both show them)."""
    from .checks import VERIFICATION_LIMIT

    numbers = [f.number for f in data.figures]
    missing = [n for n in range(1, REPORT_FIGURES + 1) if n not in numbers]
    lines = [f"{len(numbers)} of the report's {REPORT_FIGURES} figures, computed from the spec "
             f"{data.spec_file}."]
    if missing:
        lines.append("Not in this report: " + _ranges(missing) + ".")
    ver = [c.verification for c in data.checks if c.verification is not None]
    val = [c for c in data.checks if c.validation is not None]
    bad = [c for c in data.checks if _is_failure(c)]
    text = f"{len(data.checks)} numerical checks (glidecli verify): {len(ver)} verifications"
    finite = [v for v in ver if math.isfinite(v)]
    if finite:
        text += f" (largest deviation {max(finite):.3g})"
    text += f", {len(val)} validations against the unsimplified equations of motion"
    lines.append(text + ".")
    if bad:
        lines.append(f"{len(bad)} verification(s) above {VERIFICATION_LIMIT:g} "
                     "(a closed form disagrees with its own model): "
                     + ", ".join(f"Fig. {c.figure} {c.curve}" for c in bad) + ".")
    else:
        lines.append(f"Every verification is within {VERIFICATION_LIMIT:g}.")
    counts = _verdict_counts(data.claims)
    lines.append(f"{len(data.claims)} claims of the report checked: "
                 + (", ".join(f"{k} {v}" for k, v in counts.items()) or "none") + ".")
    return lines


def _ranges(numbers):
    """[1, 2, 3, 7] -> 'Figs. 1-3, 7'."""
    parts, start = [], None
    for i, n in enumerate(numbers):
        if start is None:
            start = n
        if i + 1 == len(numbers) or numbers[i + 1] != n + 1:
            parts.append(f"{start}" if start == n else f"{start}-{n}")
            start = None
    return ("Fig. " if len(numbers) == 1 else "Figs. ") + ", ".join(parts)


def verify_rows(checks):
    from .writers.verify_table import rows

    return rows(checks)


def claims_rows(claims):
    return [(c.key, c.section, f"“{c.statement}”", f.computed, f.verdict, f.condition)
            for c, f in claims]


# --------------------------------------------------------------------------- Markdown
_HEADING = re.compile(r"^(#{1,6})\s+(.*?)\s*#*\s*$")
_ITEM = re.compile(r"^(\s*)([-*+]|\d+[.)])\s+(.*)$")
_FENCE = re.compile(r"^\s*```")
_INLINE = re.compile(r"`([^`]+)`|\*\*(.+?)\*\*|\[([^\]]+)\]\(([^)\s]*)\)")


def inline_markdown(text):
    """Escape ``text`` and render `code`, **bold** and [links](x) (as their text only, so the
    page names no URL)."""
    out, pos = [], 0
    for m in _INLINE.finditer(text):
        out.append(html.escape(text[pos:m.start()]))
        if m.group(1) is not None:
            out.append(f"<code>{html.escape(m.group(1))}</code>")
        elif m.group(2) is not None:
            out.append(f"<strong>{inline_markdown(m.group(2))}</strong>")
        else:
            out.append(inline_markdown(m.group(3)))
        pos = m.end()
    out.append(html.escape(text[pos:]))
    return "".join(out)


def markdown_html(text, shift=2):
    """A small Markdown subset as HTML: ATX headings (shifted down ``shift`` levels), bullet and
    numbered lists with indented continuation lines, paragraphs, fenced code, `code`, **bold**,
    pipe tables.  Everything is escaped; raw HTML in the source shows as text."""
    out = []
    lines = text.replace("\r\n", "\n").split("\n")
    i, n = 0, len(lines)
    while i < n:
        line = lines[i]
        if not line.strip():
            i += 1
            continue
        if _FENCE.match(line):
            body = []
            i += 1
            while i < n and not _FENCE.match(lines[i]):
                body.append(lines[i])
                i += 1
            i += 1
            out.append("<pre><code>" + html.escape("\n".join(body)) + "</code></pre>")
            continue
        m = _HEADING.match(line)
        if m:
            level = min(len(m.group(1)) + shift, 6)
            out.append(f"<h{level}>{inline_markdown(m.group(2))}</h{level}>")
            i += 1
            continue
        if line.lstrip().startswith("|"):
            rows = []
            while i < n and lines[i].lstrip().startswith("|"):
                cells = [c.strip() for c in lines[i].strip().strip("|").split("|")]
                if not all(re.fullmatch(r":?-{2,}:?", c) for c in cells if c):
                    rows.append(cells)
                i += 1
            head, body = rows[0], rows[1:]
            out.append("<table class=\"md\"><thead><tr>"
                       + "".join(f"<th>{inline_markdown(c)}</th>" for c in head)
                       + "</tr></thead><tbody>"
                       + "".join("<tr>" + "".join(f"<td>{inline_markdown(c)}</td>" for c in r)
                                 + "</tr>" for r in body)
                       + "</tbody></table>")
            continue
        if _ITEM.match(line):
            ordered = _ITEM.match(line).group(2)[0].isdigit()
            items = []
            while i < n and lines[i].strip():
                m = _ITEM.match(lines[i])
                if m:
                    items.append(m.group(3).strip())
                elif items and (lines[i].startswith((" ", "\t"))):
                    items[-1] += " " + lines[i].strip()
                else:
                    break
                i += 1
            tag = "ol" if ordered else "ul"
            out.append(f"<{tag}>" + "".join(f"<li>{inline_markdown(t)}</li>" for t in items)
                       + f"</{tag}>")
            continue
        para = []
        while i < n and lines[i].strip() and not (_HEADING.match(lines[i]) or _ITEM.match(lines[i])
                                                  or _FENCE.match(lines[i])
                                                  or lines[i].lstrip().startswith("|")):
            para.append(lines[i].strip())
            i += 1
        out.append(f"<p>{inline_markdown(' '.join(para))}</p>")
    return "\n".join(out)


# --------------------------------------------------------------------------- HTML
CSS = """
body{font-family:Georgia,"Times New Roman",serif;max-width:1120px;margin:0 auto;padding:1em 2em;
color:#1a1a1a;background:#fff;line-height:1.45}
h1{font-size:1.7em;margin-bottom:.2em}h2{border-bottom:1px solid #ccc;padding-bottom:.2em;margin-top:2em}
.subtitle{color:#555;margin-top:0}
code,pre,.num{font-family:"DejaVu Sans Mono",Menlo,Consolas,monospace;font-size:.88em}
section.figure{margin-bottom:2.5em;page-break-inside:avoid}
figure{margin:0}figure img{max-width:100%;height:auto;border:1px solid #ddd}
figcaption{font-style:italic;margin:.3em 0}
dl.meta{display:grid;grid-template-columns:max-content auto;gap:.2em 1em;margin:.6em 0}
dl.meta dt{font-weight:bold}dl.meta dd{margin:0}
table{border-collapse:collapse;margin:.6em 0;font-size:.9em}
th,td{border:1px solid #ccc;padding:.2em .5em;vertical-align:top;text-align:left}
thead th{background:#f0f0f0}
table.csv-preview td{font-family:"DejaVu Sans Mono",Menlo,Consolas,monospace;font-size:.8em}
tr.fail td{background:#fde2e2}
td.num{text-align:right;white-space:nowrap}
nav ol{columns:3}
footer{margin-top:3em;color:#666;font-size:.85em;border-top:1px solid #ccc;padding-top:.5em}
"""


def _e(text):
    return html.escape(str(text), quote=True)


def _figure_html(entry):
    fig, stem = entry.spec, entry.stem
    width, height = png_size(entry.png)
    columns, nrows = csv_shape(entry.csv)
    png64 = base64.b64encode(entry.png).decode("ascii")
    csv64 = base64.b64encode(entry.csv).decode("ascii")
    title = f"Fig. {entry.number}. {fig.caption}"
    parts = [f'<section class="figure" id="{stem}">',
             f"<h2>Fig. {entry.number} <small>(Sec. {_e(fig.section)})</small></h2>",
             f'<figure><img src="data:image/png;base64,{png64}" alt="{_e(title)}" '
             f'width="{width}" height="{height}">',
             f"<figcaption>{_e(title)}</figcaption></figure>",
             '<dl class="meta">',
             f"<dt>Section</dt><dd>{_e(fig.section)}</dd>",
             f"<dt>Equations</dt><dd>{_e(fig.equations)}</dd>"]
    if fig.notes:
        parts.append(f"<dt>Notes</dt><dd>{_e(fig.notes)}</dd>")
    for note in getattr(entry.result, "notes", None) or []:
        parts.append(f"<dt>Computed</dt><dd>{_e(note)}</dd>")
    parts.append(f'<dt>Data</dt><dd><a download="{stem}.csv" '
                 f'href="data:text/csv;base64,{csv64}">{stem}.csv</a> '
                 f"({nrows} rows, {len(columns)} columns: {_e(', '.join(columns))})</dd>")
    parts.append("</dl>")
    lines = entry.csv.decode("utf-8").splitlines()[1:PREVIEW_ROWS + 1]
    if lines:
        parts.append(f'<table class="csv-preview" aria-label="first rows of {stem}.csv"><thead><tr>'
                     + "".join(f"<th>{_e(c)}</th>" for c in columns) + "</tr></thead><tbody>"
                     + "".join("<tr>" + "".join(f"<td>{_e(v)}</td>" for v in line.split(","))
                               + "</tr>" for line in lines)
                     + "</tbody></table>")
    parts.append("</section>")
    return "\n".join(parts)


def _table_html(table_id, caption, head, rows, classes=None, numeric=()):
    """A <table>; ``rows`` hold HTML cells (the caller escapes them)."""
    out = [f'<table id="{table_id}"><caption>{_e(caption)}</caption><thead><tr>'
           + "".join(f'<th scope="col">{_e(h)}</th>' for h in head) + "</tr></thead><tbody>"]
    for k, row in enumerate(rows):
        cls = f' class="{classes[k]}"' if classes and classes[k] else ""
        out.append(f"<tr{cls}>" + "".join(
            ('<td class="num">' if j in numeric else "<td>") + f"{cell}</td>"
            for j, cell in enumerate(row)) + "</tr>")
    out.append("</tbody></table>")
    return "\n".join(out)


def html_text(data):
    """The report as one self-contained HTML5 page."""
    from .checks import VERIFICATION_LIMIT

    numbers = [f.number for f in data.figures]
    known = set(numbers)
    nav = "".join(f'<li><a href="#{f.stem}">Fig. {f.number}. {_e(f.spec.caption)}</a></li>'
                  for f in data.figures)
    vrows, classes = [], []
    for check, row in zip(data.checks, verify_rows(data.checks)):
        fig_cell = (f'<a href="#fig{check.figure:02d}">{_e(row[0])}</a>' if check.figure in known
                    else _e(row[0]))
        vrows.append((fig_cell, *(_e(v) for v in row[1:])))
        classes.append("fail" if _is_failure(check) else "")
    body = [
        "<!DOCTYPE html>",
        '<html lang="en">',
        "<head>",
        '<meta charset="utf-8">',
        '<meta name="viewport" content="width=device-width, initial-scale=1">',
        f"<title>glidecli report: {_e(TITLE)}</title>",
        f"<style>{CSS}</style>",
        "</head>",
        "<body>",
        "<header>",
        f"<h1>{_e(TITLE)}</h1>",
        f'<p class="subtitle">The figures of {_e(AUTHOR)}, recomputed from the closed forms '
        f"by glidecli {_e(__version__)}, with the errata of the printed equations and the "
        "numerical checks of every figure.</p>",
        "</header>",
        '<section id="summary"><h2>Summary</h2><ul>'
        + "".join(f"<li>{_e(line)}</li>" for line in summary_lines(data)) + "</ul></section>",
        '<nav id="contents"><h2>Contents</h2><ol>' + nav
        + '</ol><p><a href="#errata">Errata</a> · <a href="#verify">Verification</a> · '
        '<a href="#claims">Claims</a></p></nav>',
        '<div id="figures">',
        *(_figure_html(f) for f in data.figures),
        "</div>",
        '<section id="errata"><h2>Errata</h2>',
        markdown_html(data.errata),
        "</section>",
        '<section id="verify"><h2>Verification</h2>',
        f"<p>For every curve: <em>verification</em> is the closed form against a numerical "
        f"integration of the same simplified model (above {VERIFICATION_LIMIT:g} is a bug and the "
        "row is marked); <em>validation</em> is the closed form against the unsimplified "
        "equations of motion (what the report's approximation costs).</p>",
        _table_html("verify-table", f"{len(data.checks)} checks", VERIFY_HEAD, vrows, classes,
                    numeric=(3, 4)),
        "</section>",
        '<section id="claims"><h2>Claims</h2>',
        "<p>Every quantitative statement of the report, with the number computed behind it and "
        "a verdict.</p>",
        _table_html("claims-table", f"{len(data.claims)} claims", CLAIMS_HEAD,
                    [[_e(v) for v in row] for row in claims_rows(data.claims)]),
        "</section>",
        f"<footer>glidecli {_e(__version__)} · spec {_e(data.spec_file)} · "
        f"{len(numbers)} figures · {len(data.checks)} checks · {len(data.claims)} claims</footer>",
        "</body>",
        "</html>",
        "",
    ]
    return "\n".join(body)


# --------------------------------------------------------------------------- PDF
VERIFY_WIDTHS = (4, 16, 22, 13, 11, 16, 70)
CLAIMS_WIDTHS = (14, 5, 48, 30, 14, 46)


def _wrap_row(row, widths):
    cells = [textwrap.wrap(str(v), w) or [""] for v, w in zip(row, widths)]
    height = max(len(c) for c in cells)
    return ["  ".join((c[k] if k < len(c) else "").ljust(w) for c, w in zip(cells, widths)).rstrip()
            for k in range(height)]


def table_pages(head, rows, widths, lines_per_page=TABLE_LINES_PER_PAGE):
    """A table as pages of monospace lines; a row is never split across pages and every page
    repeats the header."""
    header = _wrap_row(head, widths)
    rule = "  ".join("-" * w for w in widths)
    pages, page = [], []
    room = lines_per_page - len(header) - 1
    for row in rows:
        lines = _wrap_row(row, widths)
        if page and len(page) + len(lines) > room:
            pages.append(header + [rule] + page)
            page = []
        page.extend(lines)
    pages.append(header + [rule] + page)
    return pages


def _marked_rows(checks):
    """The verify rows, a failed verification marked FAIL (the PDF has no colours)."""
    return [(*r[:3], r[3] + " FAIL" if _is_failure(c) else r[3], *r[4:])
            for c, r in zip(checks, verify_rows(checks))]


def pdf_tables(data):
    """[(title, pages)] of the PDF's table section."""
    return [("Verification (glidecli verify)",
             table_pages(VERIFY_HEAD, _marked_rows(data.checks), VERIFY_WIDTHS)),
            ("Claims of the report (glidecli claims)",
             table_pages(CLAIMS_HEAD, claims_rows(data.claims), CLAIMS_WIDTHS))]


def pdf_page_count(data):
    """Pages of report.pdf: a cover page, one page per figure, then the table pages."""
    return 1 + len(data.figures) + sum(len(pages) for _, pages in pdf_tables(data))


def text_figure(title, lines, mono=True, size=7.2):
    """A page of text (a table page or the cover) as a matplotlib Figure."""
    import matplotlib.pyplot as plt

    figure = plt.figure(figsize=TABLE_PAGE_SIZE)
    figure.text(0.04, 0.955, title, fontsize=12, weight="bold", va="top")
    figure.text(0.04, 0.915, "\n".join(lines), fontsize=size, va="top", linespacing=1.25,
                family="DejaVu Sans Mono" if mono else "DejaVu Sans")
    return figure


def _save_page(pdf, figure):
    import matplotlib.pyplot as plt

    try:
        pdf.savefig(figure)
    finally:
        plt.close(figure)


def pdf_bytes(data):
    """The report as a PDF: a cover page with the summary, one page per figure (drawn again as
    vector graphics), then the verify and claims tables."""
    from matplotlib.backends.backend_pdf import PdfPages

    from .writers.plot import draw

    buffer = io.BytesIO()
    with PdfPages(buffer, metadata=PDF_METADATA) as pdf:
        cover = [f"The figures of {AUTHOR}, recomputed by glidecli {__version__}.", ""]
        for line in summary_lines(data):
            cover.extend(textwrap.wrap(line, 110) + [""])
        cover.append("Contents")
        cover.extend(textwrap.shorten(f"  Fig. {f.number:2d}  Sec. {f.spec.section:<6} "
                                      f"{f.spec.caption}", 120) for f in data.figures)
        cover.append("  Then the verification and claims tables; the errata are in report.html.")
        _save_page(pdf, text_figure(TITLE, cover, mono=False, size=9))
        for entry in data.figures:
            _save_page(pdf, draw(entry.spec, entry.result))
        for title, pages in pdf_tables(data):
            for k, lines in enumerate(pages):
                suffix = f" ({k + 1}/{len(pages)})" if len(pages) > 1 else ""
                _save_page(pdf, text_figure(title + suffix, lines))
    return buffer.getvalue()


# --------------------------------------------------------------------------- output
def write_report(out, data):
    """Render both files in memory, then write DIR/report.html and DIR/report.pdf atomically.
    Returns the two paths."""
    from .pipeline import write_files

    files = {"report.html": html_text(data).encode("utf-8"), "report.pdf": pdf_bytes(data)}
    return write_files(out, files)
