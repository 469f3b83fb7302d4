"""report.html: one self-contained HTML5 page.  It embeds its images and CSV files as ``data:``
URLs, has no script and names no external URL, so it reads offline in any browser; a contents
grid at the top, a link back to it after every figure and table, and a provenance footer.
"""
from __future__ import annotations

import base64
import html

from .. import __version__
from ..writers.notation import html as typeset
from ..writers.notation import plain
from .content import (
    AUTHOR,
    CLAIMS_HEAD,
    CODE_WORDS,
    DEVELOPER_NOTES,
    DEVELOPER_TITLE,
    MAP_CSV,
    PROOFS_INTRO,
    SECOND_ORDER_CSV,
    SECOND_ORDER_TITLE,
    SECOND_ORDER_WHAT,
    TITLE,
    VALIDITY_TITLE,
    VALIDITY_WHAT,
    VERIFY_HEAD,
    claims_intro,
    claims_rows,
    column_meanings,
    columns_intro,
    csv_shape,
    data_provenance,
    png_size,
    preview_intro,
    second_order_intro,
    shown_as_failure,
    summary_lines,
    unit_text,
    validity_intro,
    verify_intro,
    verify_rows,
)
from .markdown import markdown_html

# --------------------------------------------------------------------------- HTML
CSS = """
html{-webkit-text-size-adjust:100%;text-size-adjust:100%}
body{font-family:Georgia,"Times New Roman",serif;max-width:1120px;margin:0 auto;padding:1em 2em;
color:#1a1a1a;background:#fff;line-height:1.45;overflow-wrap:break-word}
@media (max-width:600px){body{padding:.6em .7em}h1{font-size:1.35em}
dl.meta{grid-template-columns:minmax(0,1fr)}dl.meta dd{margin-bottom:.4em}}
math{font-size:1.05em}
span.formula{display:inline-block;max-width:100%;overflow-x:auto;overflow-y:hidden;
vertical-align:bottom}
img,svg{max-width:100%;height:auto}
div.scroll{max-width:100%;overflow-x:auto;margin:.6em 0}div.scroll>table{margin:0}
pre{max-width:100%;overflow-x:auto}
section#errata ul{padding-left:1.4em}section#errata li{margin-bottom:.8em}
dl.errata{display:grid;grid-template-columns:max-content minmax(0,1fr);gap:.2em .9em;
margin:.3em 0 0}dl.errata dt{font-weight:bold;color:#444}dl.errata dd{margin:0;min-width:0}
@media (max-width:600px){section#errata ul{padding-left:1.1em}dl.errata{display:block}
dl.errata dt{margin-top:.4em}dl.errata dd{margin:.1em 0 0 .6em}}
h1{font-size:1.7em;margin-bottom:.2em}
h2{border-bottom:1px solid #ccc;padding-bottom:.2em;margin-top:2em}
.subtitle{color:#555;margin-top:0}
code,pre,.num{font-family:"DejaVu Sans Mono",Menlo,Consolas,monospace;font-size:.88em}
section.figure{margin-bottom:2.5em;page-break-inside:avoid}
figure{margin:0}figure img{max-width:100%;height:auto;border:1px solid #ddd}
figure:target{overflow-x:auto}figure:target img{max-width:none}a.zoom{cursor:zoom-in}
figcaption{font-style:italic;margin:.3em 0}
dl.meta{display:grid;grid-template-columns:max-content minmax(0,1fr);gap:.2em 1em;margin:.6em 0}
dl.meta dt{font-weight:bold}dl.meta dd{margin:0;overflow-wrap:anywhere}
table{border-collapse:collapse;margin:.6em 0;font-size:.9em}
th,td{border:1px solid #ccc;padding:.2em .5em;vertical-align:top;text-align:left}
thead th{background:#f0f0f0}
table.csv-preview td{font-family:"DejaVu Sans Mono",Menlo,Consolas,monospace;font-size:.8em}
table.columns{font-size:.82em}table.columns td:first-child{white-space:nowrap}
caption{text-align:left;font-weight:bold;padding:.2em 0}
table#proofs code{overflow-wrap:anywhere}
@media (max-width:600px){table.columns td:first-child{white-space:normal}
table.columns td:first-child code{overflow-wrap:anywhere}}
tr.fail td{background:#fde2e2}
td.num{text-align:right;white-space:nowrap}
nav#contents ol.toc{list-style:none;margin:.6em 0;padding:0;display:grid;
grid-template-columns:repeat(auto-fill,minmax(17em,1fr));gap:.35em 1.6em}
nav#contents li{min-width:0;margin:0;padding:0;overflow-wrap:anywhere}
nav#contents li a{display:block;text-decoration:none;color:#1a4f8b}
nav#contents li a:hover .toc-title{text-decoration:underline}
nav#contents .toc-num{display:block;font-weight:bold;color:#1a1a1a;font-size:.85em}
nav#contents ol.toc-parts{border-top:1px solid #ddd;padding-top:.5em}
p.intro{margin:.8em 0 .2em;font-size:.92em}
p.back{margin:.4em 0 0;font-size:.85em}p.back a{color:#1a4f8b}
footer{margin-top:3em;color:#555;font-size:.85em;border-top:1px solid #ccc;padding-top:.5em}
footer h2{font-size:1.1em;border:0;margin:.2em 0}
"""
BACK_LINK = '<p class="back"><a href="#contents">Back to contents</a></p>'
PREVIEW_ROWS = 5


def escaped(text):
    return html.escape(str(text), quote=True)


def _figure_html(entry):
    """A figure's section: its image (a link to itself: followed, the image is shown at its
    full size in a container that scrolls sideways, for a phone), caption, equations, notes,
    data and the meaning of its CSV's columns."""
    fig, stem = entry.spec, entry.stem
    width, height = png_size(entry.png)
    columns, nrows = csv_shape(entry.csv)
    png64 = base64.b64encode(entry.png).decode("ascii")
    csv64 = base64.b64encode(entry.csv).decode("ascii")
    title = f"Fig. {entry.number}. {fig.caption}"
    parts = [f'<section class="figure" id="{stem}">',
             f"<h2>Fig. {entry.number} <small>(Sec. {escaped(fig.section)})</small></h2>",
             f'<figure id="{stem}-image"><a href="#{stem}-image" class="zoom" '
             f'title="Fig. {entry.number} at full size (scroll sideways)">'
             f'<img src="data:image/png;base64,{png64}" alt="{escaped(plain(title))}" '
             f'width="{width}" height="{height}"></a>',
             f"<figcaption>{typeset(title)}</figcaption></figure>",
             '<dl class="meta">',
             f"<dt>Section</dt><dd>{escaped(fig.section)}</dd>",
             f"<dt>Equations</dt><dd>{typeset(fig.equations)}</dd>"]
    if fig.notes:
        parts.append(f"<dt>Notes</dt><dd>{typeset(fig.notes)}</dd>")
    for note in getattr(entry.result, "notes", None) or []:
        parts.append(f"<dt>Computed</dt><dd>{typeset(note)}</dd>")
    parts.append(f'<dt>Data</dt><dd><a download="{stem}.csv" '
                 f'href="data:text/csv;base64,{csv64}">{stem}.csv</a> '
                 f"({nrows} rows, {len(columns)} columns)</dd>")
    parts.append("</dl>")
    described = column_meanings(entry.number)
    if described:
        parts.append(f'<p class="intro">{escaped(columns_intro(stem))}</p>')
        parts.append(_scroll(
            f'<table class="columns" aria-label="the columns of {stem}.csv"><thead>'
            "<tr><th>column</th><th>unit</th><th>meaning</th></tr></thead><tbody>"
            + "".join(f"<tr><td><code>{escaped(name)}</code></td><td>{typeset(unit_text(col.unit))}"
                      f"</td><td>{typeset(col.description)}</td></tr>"
                      for name, col in described.items())
            + "</tbody></table>"))
    lines = entry.csv.decode("utf-8").splitlines()[1:PREVIEW_ROWS + 1]
    if lines:
        parts.append(f'<p class="intro">{escaped(preview_intro(stem, len(lines)))}</p>')
        parts.append(_scroll(
            f'<table class="csv-preview" aria-label="first rows of {stem}.csv"><thead><tr>'
            + "".join(f"<th><code>{escaped(c)}</code></th>" for c in columns)
            + "</tr></thead><tbody>"
            + "".join("<tr>" + "".join(f"<td>{escaped(v)}</td>" for v in line.split(","))
                      + "</tr>" for line in lines)
            + "</tbody></table>"))
    parts.append(BACK_LINK)
    parts.append("</section>")
    return "\n".join(parts)


def _scroll(table):
    """A wide table in its own container, which scrolls sideways: the page never does."""
    return f'<div class="scroll">{table}</div>'


def _table_html(table_id, caption, head, rows, classes=None, numeric=()):
    """A <table> in a scrolling container; ``rows`` hold HTML cells (the caller escapes
    them)."""
    out = [f'<table id="{table_id}"><caption>{escaped(caption)}</caption><thead><tr>'
           + "".join(f'<th scope="col">{escaped(h)}</th>' for h in head) + "</tr></thead><tbody>"]
    for k, row in enumerate(rows):
        cls = f' class="{classes[k]}"' if classes and classes[k] else ""
        out.append(f"<tr{cls}>" + "".join(
            ('<td class="num">' if j in numeric else "<td>") + f"{cell}</td>"
            for j, cell in enumerate(row)) + "</tr>")
    out.append("</tbody></table>")
    return _scroll("\n".join(out))


def _contents_html(data):
    items = [f'<li><a href="#{f.stem}"><span class="toc-num">Fig. {f.number}</span> '
             f'<span class="toc-title">{escaped(f.spec.caption)}</span></a></li>'
             for f in data.figures]
    parts: tuple[tuple[str, str, str], ...] = (
        ("errata", "Errata", "the printed equations glidecli corrects"),
        ("verify", "Verification", f"{len(data.checks)} numerical checks"),
        ("claims", "Claims", f"{len(data.claims)} statements of the report"))
    if data.validity is not None:
        parts += (("validity", "Flat Earth", VALIDITY_WHAT),)
    if data.second_order is not None:
        parts += (("second-order", "Second order", SECOND_ORDER_WHAT),)
    parts += (("developers", "Appendix", f"{DEVELOPER_TITLE}: commands and tests"),)
    tables = [f'<li><a href="#{anchor}"><span class="toc-num">{escaped(name)}</span> '
              f'<span class="toc-title">{escaped(what)}</span></a></li>'
              for anchor, name, what in parts]
    return ('<nav id="contents"><h2>Contents</h2><ol class="toc">' + "".join(items) + "</ol>"
            '<ol class="toc toc-parts">' + "".join(tables) + "</ol></nav>")


def _footer_html(data):
    rows = "".join(f"<dt>{escaped(k)}</dt><dd>{escaped(v)}</dd>" for k, v in data_provenance(data))
    return ('<footer id="provenance"><h2>Provenance</h2><dl class="meta">' + rows + "</dl>"
            f"<p>{len(data.figures)} figures · {len(data.checks)} checks · "
            f"{len(data.claims)} claims</p></footer>")



def _map_html(anchor, title, intro, alt, caption, picture, csv_name):
    """A validity map's section: its heading, what the map is (the paragraph before it), the
    map (PNG), its statements (computed from its table), its CSV embedded; ``picture`` has
    ``png``, ``csv`` and ``statements``."""
    width, height = png_size(picture.png)
    png64 = base64.b64encode(picture.png).decode("ascii")
    csv = picture.csv.encode("utf-8")
    csv64 = base64.b64encode(csv).decode("ascii")
    columns, nrows = csv_shape(csv)
    return "\n".join([
        f'<section id="{anchor}"><h2>{escaped(title)}</h2>',
        f"<p>{typeset(intro)}</p>",
        f'<figure><img src="data:image/png;base64,{png64}" alt="{escaped(title)}: {alt}" '
        f'width="{width}" height="{height}">',
        f"<figcaption>{caption}</figcaption></figure>",
        '<ul class="validity">' + "".join(f"<li>{typeset(t)}</li>" for t in picture.statements)
        + "</ul>",
        f'<p>Data: <a download="{csv_name}" href="data:text/csv;base64,{csv64}">{csv_name}</a> '
        f"({nrows} rows, {len(columns)} columns)</p>",
        BACK_LINK,
        "</section>"])


def _validity_html(validity):
    """The section "Where the flat Earth holds" (:func:`_map_html`)."""
    if validity is None:
        return ""
    caption = ("The relative error of the closed forms against the spherical Earth, "
               + typeset("log10 |closed/spherical - 1|") + ", over entry speed and angle.")
    return _map_html("validity", VALIDITY_TITLE, validity_intro(), "the flat-Earth validity map",
                     caption, validity, MAP_CSV)


def _second_order_html(second):
    """The section "Where the second-order theory holds" (:func:`_map_html`; the picture of
    ``simulate --map``)."""
    if second is None:
        return ""
    caption = typeset("The relative error of Chapman's second-order theory against the "
                      "spherical integration, in peak load and peak heat flux, over entry "
                      "speed and angle, for each lift-to-drag ratio.")
    return _map_html("second-order", SECOND_ORDER_TITLE, second_order_intro(second.cells),
                     "the second-order validity map", caption, second, SECOND_ORDER_CSV)


def html_text(data):
    """The report as one self-contained HTML5 page."""
    body = [
        _head_html(),
        "<body>",
        _header_html(),
        _summary_html(data),
        _contents_html(data),
        '<div id="figures">',
        *(_figure_html(f) for f in data.figures),
        "</div>",
        _errata_html(data.errata),
        _verify_html(data),
        _claims_html(data.claims),
        _validity_html(data.validity),
        _second_order_html(data.second_order),
        _developer_html(data),
        _footer_html(data),
        "</body>",
        "</html>",
        "",
    ]
    return "\n".join(body)


def _head_html():
    return "\n".join([
        "<!DOCTYPE html>",
        '<html lang="en">',
        "<head>",
        '<meta charset="utf-8">',
        '<meta name="viewport" content="width=device-width, initial-scale=1">',
        f"<title>glidecli report: {escaped(TITLE)}</title>",
        f"<style>{CSS}</style>",
        "</head>"])


def _header_html():
    return "\n".join([
        "<header>",
        f"<h1>{escaped(TITLE)}</h1>",
        f'<p class="subtitle">The figures of {escaped(AUTHOR)}, recomputed from the closed forms '
        f"by glidecli {escaped(__version__)}, with the errata of the printed equations and the "
        "numerical checks of every figure.</p>",
        "</header>"])


def _summary_html(data):
    return ('<section id="summary"><h2>Summary</h2><ul>'
            + "".join(f"<li>{typeset(line)}</li>" for line in summary_lines(data))
            + "</ul></section>")


def _errata_html(errata):
    """The errata as corrections to the report (their tests in the appendix), typeset."""
    from .markdown import report_errata

    return "\n".join(['<section id="errata"><h2>Errata</h2>',
                      markdown_html(errata, blocks=report_errata(errata), math=True), BACK_LINK,
                      "</section>"])


def _verify_html(data):
    """The section of the verify table: what its columns mean, then the table (a failed
    verification's row marked, each figure linked to its section)."""
    rows, classes = _verify_cells(data)
    return "\n".join([
        '<section id="verify"><h2>Verification</h2>',
        f"<p>{typeset(verify_intro())}</p>",
        _table_html("verify-table", f"{len(data.checks)} checks", VERIFY_HEAD, rows, classes,
                    numeric=(3, 4, 5)),
        BACK_LINK,
        "</section>"])


def _verify_cells(data):
    """The verify rows as escaped HTML cells, the figure a link when the report has it, and
    each row's class ("fail" or "")."""
    known = {f.number for f in data.figures}
    rows, classes = [], []
    for check, row in zip(data.checks, verify_rows(data.checks)):
        fig_cell = (f'<a href="#fig{check.figure:02d}">{escaped(row[0])}</a>'
                    if check.figure in known else escaped(row[0]))
        rows.append((fig_cell, *(typeset(v) for v in row[1:])))
        classes.append("fail" if shown_as_failure(check) else "")
    return rows, classes


def _claims_html(claims):
    return "\n".join([
        '<section id="claims"><h2>Claims</h2>',
        f"<p>{typeset(claims_intro())}</p>",
        _table_html("claims-table", f"{len(claims)} claims", CLAIMS_HEAD,
                    [[escaped(row[0]), *(typeset(v) for v in row[1:])]
                     for row in claims_rows(claims)]),
        BACK_LINK,
        "</section>"])


def _developer_html(data):
    """The appendix "For developers": the commands behind the report's parts and the tests
    that prove each erratum."""
    from .markdown import errata_proofs

    proofs = errata_proofs(data.errata)
    rows = "".join(f"<tr><td>{escaped(label)}</td><td>"
                   + "<br>".join(f"<code>{escaped(t)}</code>" for t in tests) + "</td></tr>"
                   for label, tests in proofs)
    return "\n".join([
        f'<section id="developers"><h2>{escaped(DEVELOPER_TITLE)}</h2>',
        "<ul>" + "".join(f"<li>{_code_words(t)}</li>" for t in DEVELOPER_NOTES) + "</ul>",
        f'<p class="intro">{escaped(PROOFS_INTRO)}</p>' if proofs else "",
        _scroll('<table id="proofs"><caption>The tests that prove the errata</caption><thead>'
                "<tr><th>erratum</th><th>tests</th></tr></thead><tbody>" + rows
                + "</tbody></table>") if proofs else "",
        BACK_LINK,
        "</section>"])


def _code_words(text):
    """Escaped text, command lines and file names as code."""
    import re

    return re.sub(CODE_WORDS, lambda m: f"<code>{m.group(1)}</code>", escaped(text))
