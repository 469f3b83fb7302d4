"""``glidecli report``: the HTML page parsed (structure, figures, images, tables, no URL, back
links, provenance), the page opened in a real headless Chromium (images loaded, no errors, a
contents list whose entries never overlap from 390 to 1600 px), the PDF read back with pypdf
(outline, page numbers, captions, TrueType fonts, links, deterministic bytes), and the verify
table's three formats.

Three builds.  The full report of the default spec (every declared figure), in-process through
report.build and report.write_report, from the session's shared pieces: each figure computed
once (conftest ``entries``: the PNG of `fig N` where other tests compare its bytes, a blank
stand-in elsewhere; the PDF plots those same figures, a stand-in plot for the others), the
claims evaluated once, a small validity map, and stand-in checks instead of the ~40 CPU-s of
integrations of a whole `glidecli verify` (what verify computes is tested per figure beside
each section's checks).  A small report (two cheap figures) written by the installed command
line in a process of its own, whose files must be the report of the same spec built here
(in-process, with the real checks and claims), and whose tables are compared row by row with
the Check and Finding objects."""
import base64
import csv
import html
import io
import pathlib
import re
import struct
import zlib
from html.parser import HTMLParser

import pytest
from helpers import (
    CONTENTS_WIDTHS,
    pdf_plan_of,
    pdf_texts,
    run_cli,
)

import glidecli
from glidecli import report
from glidecli.checks import VERIFICATION_LIMIT
from glidecli.results import Check
from glidecli.spec import load_spec
from glidecli.writers import verify_table
from glidecli.writers.verify_table import rows

ROOT = pathlib.Path(__file__).resolve().parent.parent
PNG_SIGNATURE = b"\x89PNG\r\n\x1a\n"
VOID = {"area", "base", "br", "col", "embed", "hr", "img", "input", "link", "meta", "source",
        "track", "wbr"}
PAGE = (841.68, 595.44)                             # A4 landscape, every page


# --------------------------------------------------------------------------- parsing helpers
class Page(HTMLParser):
    """The parts of the report a reader relies on, and every structural error of the markup."""

    def __init__(self):
        super().__init__(convert_charrefs=True)
        self.stack, self.errors = [], []
        self.ids, self.sections, self.images, self.urls = [], [], [], []
        self.tables = {}            # id -> {"head": [...], "rows": [[cell text]], "classes": [...]}
        self.doctype = None
        self._table = self._row = self._cell = None

    def handle_decl(self, decl):
        self.doctype = decl

    def handle_starttag(self, tag, attrs):
        a = dict(attrs)
        if tag not in VOID:
            self.stack.append(tag)
        if "id" in a:
            self.ids.append(a["id"])
        if tag == "section" and "id" in a:
            self.sections.append(a["id"])
        for key in ("src", "href", "action", "poster", "srcset"):
            if key in a:
                self.urls.append((tag, key, a[key]))
        if tag == "img":
            self.images.append(a)
        if tag == "table" and a.get("id"):
            self._table = self.tables.setdefault(a["id"], {"head": [], "rows": [], "classes": []})
        elif self._table is not None and tag == "tr":
            self._row = []
            self._row_class = a.get("class") or ""
        elif self._table is not None and tag in ("td", "th"):
            self._cell = []

    def handle_endtag(self, tag):
        if tag in VOID:
            return
        if not self.stack or self.stack[-1] != tag:
            self.errors.append(f"</{tag}> closes <{self.stack[-1] if self.stack else None}> "
                               f"at {self.getpos()}")
        else:
            self.stack.pop()
        if self._table is not None:
            if tag in ("td", "th") and self._cell is not None:
                self._row.append((tag, "".join(self._cell).strip()))
                self._cell = None
            elif tag == "tr" and self._row is not None:
                if all(kind == "th" for kind, _ in self._row):
                    self._table["head"] = [text for _, text in self._row]
                else:
                    self._table["rows"].append([text for _, text in self._row])
                    self._table["classes"].append(self._row_class)
                self._row = None
            elif tag == "table":
                self._table = None

    def handle_data(self, data):
        if self._cell is not None:
            self._cell.append(data)


def parse(text):
    page = Page()
    page.feed(text)
    page.close()
    return page


def png_info(data):
    """(width, height) of a PNG, after checking its signature, the IHDR chunk's CRC and that
    the image data inflates to the size the header promises."""
    assert data[:8] == PNG_SIGNATURE, "not a PNG signature"
    pos, idat, ihdr = 8, b"", None
    while pos < len(data):
        length, kind = struct.unpack(">I4s", data[pos:pos + 8])
        body = data[pos + 8:pos + 8 + length]
        crc, = struct.unpack(">I", data[pos + 8 + length:pos + 12 + length])
        assert zlib.crc32(kind + body) == crc, f"bad CRC in chunk {kind!r}"
        if kind == b"IHDR":
            ihdr = struct.unpack(">IIBBBBB", body)
        elif kind == b"IDAT":
            idat += body
        elif kind == b"IEND":
            break
        pos += 12 + length
    assert ihdr is not None and kind == b"IEND"
    width, height, depth, colour = ihdr[:4]
    channels = {0: 1, 2: 3, 3: 1, 4: 2, 6: 4}[colour]
    raw = zlib.decompress(idat)
    assert len(raw) == height * (1 + width * channels * depth // 8)
    return width, height


def data_url(url, mime):
    prefix = f"data:{mime};base64,"
    assert url.startswith(prefix), url[:60]
    return base64.b64decode(url[len(prefix):], validate=True)


def pdf_pages(pdf):
    """Number of page objects (``/Type /Page`` not followed by ``s``) and the page tree's count."""
    pages = len(re.findall(rb"/Type\s*/Page(?![a-zA-Z])", pdf))
    counts = [int(c) for c in re.findall(rb"/Type\s*/Pages\b[^>]*?/Count\s+(\d+)", pdf, re.S)]
    counts += [int(c) for c in re.findall(rb"/Count\s+(\d+)[^>]*?/Type\s*/Pages\b", pdf, re.S)]
    return pages, counts


def pdf_reader(raw):
    from pypdf import PdfReader

    return PdfReader(io.BytesIO(raw))


def top_outline(reader):
    """[(title, page index)] of the outline's top level."""
    return [(o.title, reader.get_destination_page_number(o)) for o in reader.outline
            if not isinstance(o, list)]


def assert_truetype_only(reader):
    """Every font is TrueType (or Type 0 over a CIDFontType2): no Type 3 bitmaps."""
    seen = 0
    for page in reader.pages:
        fonts = page.get("/Resources", {}).get_object().get("/Font", {})
        for font in fonts.get_object().values() if fonts else []:
            font = font.get_object()
            seen += 1
            if font["/Subtype"] == "/Type0":
                descendants = [d.get_object()["/Subtype"] for d in font["/DescendantFonts"]]
                assert descendants == ["/CIDFontType2"], descendants
            else:
                assert font["/Subtype"] == "/TrueType", font["/Subtype"]
    assert seen


def contents_page(texts):
    """The index of the contents page (``texts``: each page's extracted text, helpers.pdf_texts)."""
    found = [k for k, text in enumerate(texts) if text.count("Contents") >= 2]
    assert found
    return found[0]


def link_targets(reader, index):
    """The page indices that the link annotations of page ``index`` point at, in order."""
    page = reader.pages[index]
    targets = []
    for annot in page.get("/Annots", []) or []:
        annot = annot.get_object()
        if annot.get("/Subtype") != "/Link":
            continue
        dest = annot["/Dest"] if "/Dest" in annot else annot["/A"]["/D"]
        targets.append(reader.get_page_number(dest[0].get_object()))
    return targets


# --------------------------------------------------------------------------- the builds
@pytest.fixture(scope="session")
def full_page(full):
    """(report.html text, its parse) of the full build."""
    text = (full[1] / "report.html").read_text(encoding="utf-8")
    return text, parse(text)


# --------------------------------------------------------------------------- the full report
@pytest.mark.slow
def test_cli_report_writes_both_files(small_cli, small):
    """`glidecli report` exits 0 and writes both files, the report of the data built here (a
    report is deterministic from process to process): the HTML's bytes (the figures' PNGs
    and CSVs, the verify rows, the claims, the errata), and a PDF of the pages planned here."""
    proc, out = small_cli
    assert proc.returncode == 0, proc.stderr
    assert "Traceback" not in proc.stderr
    # (what the command prints, and any build cache beside the files, belong to the CLI)
    assert {"report.html", "report.pdf"} <= {p.name for p in out.iterdir()}
    data = small[0]
    assert (out / "report.html").read_bytes() == report.html_text(data).encode("utf-8")
    pages = pdf_texts(out / "report.pdf")
    plan = pdf_plan_of(data)
    assert len(pages) == len(plan.pages)
    for k, page in enumerate(plan.pages):
        assert f"Page {k + 1} of {len(pages)}" in pages[k], k
        if page.kind == "figure":
            assert f"Fig. {page.entry.number}." in pages[k], k


@pytest.mark.slow
def test_full_html_has_every_declared_figure_once(full_page, spec):
    text, page = full_page
    assert page.doctype and page.doctype.lower() == "doctype html"
    assert not page.errors and not page.stack, (page.errors[:5], page.stack)
    assert len(page.ids) == len(set(page.ids)), "duplicate ids"
    expected = [f"fig{n:02d}" for n in spec.figures]
    assert [s for s in page.sections if re.fullmatch(r"fig\d\d", s)] == expected
    for n, fig in spec.figures.items():
        assert html.escape(fig.caption, quote=False) in text, f"caption of Fig. {n}"
        assert report.notation.html(fig.equations) in text, f"equations of Fig. {n}"
    for name in ("summary", "errata", "verify", "claims", "validity", "second-order"):
        assert name in page.sections
    # the default spec is named so, in the summary and the provenance footer
    assert "computed from the default spec" in text
    footer = text[text.index('<footer id="provenance">'):]
    assert "<dt>spec</dt><dd>default spec</dd>" in footer
    assert "&lt;default&gt;" not in text and "<default>" not in text


@pytest.mark.slow
def test_full_html_images_decode_and_csvs_are_embedded(full, full_page, spec):
    data, _ = full
    _, page = full_page
    assert len(page.images) == len(spec.figures) + 2        # and the two validity maps
    for img in page.images:
        width, height = png_info(data_url(img["src"], "image/png"))
        assert width > 300 and height > 200, (img["alt"], width, height)
        assert (int(img["width"]), int(img["height"])) == (width, height)
        assert img.get("alt")
    csvs = {u[2] for u in page.urls if u[2].startswith("data:text/csv")}
    assert len(csvs) == len(spec.figures) + 2       # and flat-earth-, second-order-validity.csv
    for url in csvs:
        lines = data_url(url, "text/csv").decode("utf-8").split("\n")
        assert lines[-1] == "" and "," in lines[0]
        assert len(lines) > 200 or lines[0].startswith(("quantity,speed_ratio",
                                                        "speed_ratio,gamma1_deg"))
    # each figure's picture and data are its entry's bytes, in order (conftest ``entries``:
    # the PNG of `glidecli fig N`, or a stand-in tagged with the figure's number)
    shown = [data_url(img["src"], "image/png") for img in page.images]
    assert shown[:len(data.figures)] == [entry.png for entry in data.figures]
    assert shown[-2:] == [data.validity.png, data.second_order.png]


@pytest.mark.slow
def test_full_html_names_no_external_url(full_page):
    text, page = full_page
    for tag, key, value in page.urls:
        assert value.startswith(("data:", "#")), (tag, key, value[:80])
    assert not re.search(r"(?:src|href)\s*=\s*[\"']?\s*(?:https?:|//)", text, re.I)
    styles = "".join(re.findall(r"<style>(.*?)</style>", text, re.S))
    assert styles and "@import" not in styles and "url(" not in styles
    assert "<script" not in text.lower() and "<link" not in text.lower()


@pytest.mark.slow
def test_full_tables_cover_every_figure_and_claim(full, full_page, spec, claim_results):
    data, _ = full
    _, page = full_page
    verify = page.tables["verify-table"]
    assert verify["head"] == list(report.VERIFY_HEAD)
    assert all(len(r) == len(report.VERIFY_HEAD) for r in verify["rows"])
    # every check that verify gave, in order (test_small_tables_...: with the real checks)
    assert _cells(verify["rows"]) == _cells([[report.notation.plain(str(c)) for c in r]
                                             for r in rows(data.checks)])
    assert {int(r[0]) for r in verify["rows"]} == set(spec.figures)
    claims = page.tables["claims-table"]
    assert claims["head"] == list(report.CLAIMS_HEAD)
    assert [r[0] for r in claims["rows"]] == [c.key for c, _ in claim_results]


def _second_order_facts(cells):
    """What the second-order map's page must say, recomputed here from the cells that
    glidecli.simulation.second_order.map_cell computed (not from the report's sentences): the
    grid, and per L/D the cells within 1% and 7% of the spherical integration's peak load and
    peak heat flux; how many the verdict puts inside, and the largest errors inside (in all
    and per L/D) and outside, to one decimal of a percent."""
    def pct(found, key):
        return f"{100 * max(abs(c[key]) for c in found):.1f}%"

    ratios = sorted({c["speed_ratio"] for c in cells})
    angles = sorted({c["gamma1_deg"] for c in cells}, reverse=True)
    facts = [f"entering at 120 km with {len(ratios)} speeds ({ratios[0]:g} to {ratios[-1]:g} "
             f"of the circular speed) and {len(angles)} angles"]
    for E in sorted({c["E"] for c in cells}):
        mine = [c for c in cells if c["E"] == E]
        for key, what in (("rel_load", "peak load"), ("rel_heat", "peak heat flux")):
            one = sum(abs(c[key]) <= 0.01 for c in mine)
            seven = sum(abs(c[key]) <= 0.07 for c in mine)
            facts.append(f"the {what} within 1% in {one} and within 7% in {seven} of its "
                         f"{len(mine)} cells")
    inside = [c for c in cells if c["inside"] is True]
    outside = [c for c in cells if c["inside"] is False]
    facts.append(f"puts {len(inside)} of {len(cells)} cells inside the theory")
    facts.append(f"the peak load is within {pct(inside, 'rel_load')} and the peak heat flux "
                 f"within {pct(inside, 'rel_heat')} of the spherical integration")
    for E in sorted({c["E"] for c in inside}):
        mine = [c for c in inside if c["E"] == E]
        facts.append(f"{pct(mine, 'rel_load')} and {pct(mine, 'rel_heat')} in {len(mine)} cells")
    facts.append(f"Outside it (the {len(outside)} cells with a dot) the errors reach "
                 f"{pct(outside, 'rel_load')} in the peak load and {pct(outside, 'rel_heat')} "
                 "in the peak heat flux")
    return facts


@pytest.mark.slow
def test_full_report_shows_the_second_order_map(full, full_page, small_second_order_map):
    """Issue 35: "Where the second-order theory holds" in both formats: in the contents, the
    outline and a section (HTML) or page (PDF) of its own after the flat-Earth map; the
    paragraph that says what the cells, colours, contours and dots are before the map; its
    numbers the cells' (conftest ``small_second_order_map``: map_cell's), the verdict's
    thresholds the code's; the PNG and CSV of ``simulate --map`` embedded in the HTML, the
    same drawing as vector graphics on the PDF page."""
    from glidecli.simulation.second_order import (
        GRAZING_ANGLE_DEG,
        LIFT_TANGENT_MAX,
        map_csv,
    )

    data, out = full
    text, page = full_page
    cells = small_second_order_map.cells
    assert data.second_order.cells == cells
    assert {c["inside"] for c in cells} == {True, False}      # both sides shown
    facts = _second_order_facts(cells)
    # HTML: a section of its own, listed in the contents, after the flat-Earth map's
    assert page.sections.index("second-order") == page.sections.index("validity") + 1
    assert '<a href="#second-order">' in text[:text.index('<div id="figures">')]
    section = text[text.index('<section id="second-order">'):]
    section = section[:section.index("</section>")]
    assert f"<h2>{report.SECOND_ORDER_TITLE}</h2>" in section
    intro = report.notation.html(report.second_order_intro(cells))
    assert section.index(f"<p>{intro}</p>") < section.index("<figure>")     # introduced
    words = " ".join(html.unescape(re.sub(r"<[^>]+>", " ", section)).split())
    for fact in facts:
        assert fact in words, fact
    assert f"≤ {LIFT_TANGENT_MAX:g}" in words and f"≥ {GRAZING_ANGLE_DEG:g} deg" in words
    png = data_url(re.search(r'<img src="([^"]+)"', section).group(1), "image/png")
    assert png == small_second_order_map.png
    embedded = data_url(re.search(r'href="(data:text/csv[^"]+)"', section).group(1), "text/csv")
    assert embedded.decode("utf-8") == map_csv(cells)
    # PDF: a page of its own right after the flat-Earth map's (the outline and the contents
    # point at it: test_full_pdf_outline_page_numbers_captions_fonts)
    texts = pdf_texts(out / "report.pdf")
    contents = contents_page(texts)
    index, = [k for k, t in enumerate(texts) if report.SECOND_ORDER_TITLE in t and k != contents]
    flat, = [k for k, t in enumerate(texts) if report.VALIDITY_TITLE in t and k != contents]
    assert index == flat + 1
    shown = " ".join(texts[index].split())
    assert shown.startswith(report.SECOND_ORDER_TITLE) or report.SECOND_ORDER_TITLE in shown
    for fact in facts:
        assert fact in shown, (fact, shown)
    assert "Beyond the report: how far D. R. Chapman’s second-order entry theory" in shown
    for E in (0, 1):        # the panels, drawn on the page (the paragraph's place: typeset)
        assert f"peak load, L/D = {E}" in shown and f"peak heat flux, L/D = {E}" in shown
    assert "second-order-validity.csv" in shown


@pytest.mark.slow
def test_full_pdf_outline_page_numbers_captions_fonts(full, spec):
    _, out = full
    raw = (out / "report.pdf").read_bytes()
    assert raw.startswith(b"%PDF-") and raw.rstrip().endswith(b"%%EOF")
    assert b"/CreationDate" not in raw and b"/ModDate" not in raw
    reader = pdf_reader(raw)
    total = len(reader.pages)
    pages, counts = pdf_pages(raw)
    assert counts[-1:] == [total]
    for page in reader.pages:
        assert [round(float(v), 2) for v in page.mediabox[2:]] == list(PAGE)
    outline = top_outline(reader)
    figures = [f"Fig. {n}. {fig.caption}" for n, fig in spec.figures.items()]
    assert [title for title, _ in outline] == (figures + list(report.OUTLINE_TABLES)
                                               + [report.VALIDITY_TITLE,
                                                  report.SECOND_ORDER_TITLE,
                                                  report.DEVELOPER_TITLE])
    texts = pdf_texts(out / "report.pdf")
    for k, text in enumerate(texts):
        assert f"Page {k + 1} of {total}" in text, k
    for (_, index), (n, fig) in zip(outline, spec.figures.items()):
        flat = " ".join(texts[index].split())
        assert f"Fig. {n}. {' '.join(fig.caption.split())}" in flat, n
        assert _as_read(fig.equations) in _read(flat), n
    starts = [index for _, index in outline]
    assert starts == sorted(starts) and len(set(starts)) == len(starts)
    assert_truetype_only(reader)
    # the contents page lists every outline entry with its page number, as a link to it
    contents = contents_page(texts)
    listing = [k for k in range(contents, starts[0]) if "Contents" in texts[k]]
    numbers = [m for k in listing for line in texts[k].splitlines() if "Page " not in line
               for m in re.findall(r"(\d+)\s*$", line)]
    assert [str(i + 1) for i in starts] == numbers
    assert [t for k in listing for t in link_targets(reader, k)] == starts
    assert len(listing) == 1      # 31 figures, 3 tables and 2 maps fit one contents page
    print(f"report.pdf: {total} pages, {len(outline)} outline entries, {len(raw)} bytes")


SUBSCRIPTS, POWERS = "₀₁₂₃₄₅₆₇₈₉", "⁰¹²³⁴⁵⁶⁷⁸⁹"


def _read(text):
    """Text compared as read: spaces and carets left out, index and power digits as digits."""
    digits = str.maketrans(SUBSCRIPTS + POWERS, "0123456789" * 2)
    return re.sub(r"[\s^]", "", text).translate(digits)


def _as_read(text):
    """The spec's plain-text formulas as the PDF's text layer reads them once typeset: a power
    comes before the index under it (u₁² reads u21), a root's bar replaces its brackets."""
    plain = report.notation.plain(text)
    plain = re.sub(f"([{SUBSCRIPTS}]+)([{POWERS}]+)", r"\2\1", plain)
    plain = re.sub(r"√\(([^()]*(?:\([^()]*\)[^()]*)*)\)", r"√\1", plain)
    return _read(plain)


# --------------------------------------------------------------------------- the small build
@pytest.mark.slow
def test_small_tables_have_one_row_per_check_and_claim(small):
    data, out, _, _ = small
    page = parse((out / "report.html").read_text(encoding="utf-8"))
    verify = page.tables["verify-table"]
    assert _cells(verify["rows"]) == _cells([[report.notation.plain(c) for c in r]
                                             for r in rows(data.checks)])
    assert {int(r[0]) for r in verify["rows"]} == {f.number for f in data.figures}
    claims = page.tables["claims-table"]
    assert len(claims["rows"]) == len(data.claims) >= 1
    for row, (claim, finding) in zip(claims["rows"], data.claims):
        assert _cells([row]) == _cells([[claim.key, *(report.notation.plain(c) for c in (
            claim.section, f"“{claim.statement}”", finding.computed,
            finding.verdict, finding.condition))]])


def _cells(table):
    """Table cells compared as read: the formulas typeset (MathML's text drops the spaces and
    the power's caret), so spaces, carets and superscript digits are left out."""
    sup = str.maketrans("⁰¹²³⁴⁵⁶⁷⁸⁹₀₁₂₃₄₅₆₇₈₉⁻", "01234567890123456789−")
    return [[re.sub(r"[\s^]", "", str(c)).translate(sup) for c in row] for row in table]


@pytest.mark.slow
def test_small_sections_and_csv_match_the_figures(small):
    data, out, _, _ = small
    text = (out / "report.html").read_text(encoding="utf-8")
    page = parse(text)
    assert [s for s in page.sections if s.startswith("fig")] == [f.stem for f in data.figures]
    links = [u[2] for u in page.urls if u[2].startswith("data:text/csv")]
    assert [data_url(u, "text/csv") for u in links] == [f.csv for f in data.figures]
    imgs = [data_url(i["src"], "image/png") for i in page.images]
    assert imgs == [f.png for f in data.figures]
    for f in data.figures:
        assert f'download="{f.stem}.csv"' in text
        columns, nrows = report.csv_shape(f.csv)
        assert nrows == len(f.result.data) and columns == list(f.result.columns)
        assert f"({nrows} rows, {len(columns)} columns" in text


@pytest.mark.slow
def test_small_pdf_page_count_outline_and_determinism(small):
    data, out, _, _ = small
    raw = (out / "report.pdf").read_bytes()
    reader = pdf_reader(raw)
    plan = pdf_plan_of(data)
    assert len(reader.pages) == report.pdf_page_count(data) == len(plan.pages)
    kinds = [p.kind for p in plan.pages]
    assert kinds.count("figure") == len(data.figures)
    assert [t for t, _ in top_outline(reader)] == (
        [f"Fig. {f.number}. {f.spec.caption}" for f in data.figures] + list(report.OUTLINE_TABLES)
        + [report.DEVELOPER_TITLE])
    errata = [o for o in reader.outline if isinstance(o, list)]
    # (the table of the tests that prove the errata: in the appendix, not an errata section)
    assert errata and len(errata[0]) == len(re.findall(r"^## ", data.errata, re.M)) - 1
    assert_truetype_only(reader)
    # the same bytes from another build: the CLI's, in another process (test_cli_report_...)
    assert report.html_text(data).encode("utf-8") == (out / "report.html").read_bytes()
    assert reader.metadata["/Title"].startswith("glidecli report")
    assert "/ID" not in reader.trailer or reader.trailer["/ID"][0] == reader.trailer["/ID"][1]
    # every page but the contents links back to the contents
    contents = contents_page(pdf_texts(out / "report.pdf"))
    for k in range(len(reader.pages)):
        if k != contents:
            assert contents in link_targets(reader, k), k


@pytest.mark.slow
def test_pdf_tables_are_ruled_and_wrapped_not_monospace(small):
    data, _, _, _ = small
    plan = pdf_plan_of(data)
    table_pages = [p for p in plan.pages if p.header in ("Verification", "Claims")]
    assert table_pages
    # every row item fits the page width; long cells wrap onto several lines
    metrics = report.Metrics()
    lines = metrics.wrap("word " * 200, 100, 7.0)
    assert len(lines) > 10 and all(metrics.width(x, 7.0) <= 100 for x in lines)
    heads = [item for p in table_pages for item, _ in p.body
             if any(row.head is item for row, _ in p.body)]
    assert len(heads) == len(table_pages)          # the head repeats on every table page


@pytest.mark.slow
def test_errata_section_renders_the_shipped_document(small):
    data, out, _, _ = small
    source = report.errata_text()
    assert source == (ROOT / "glidecli" / "data" / "ERRATA.md").read_text(encoding="utf-8")
    text = (out / "report.html").read_text(encoding="utf-8")
    errata = text[text.index('<section id="errata">'):text.index('<section id="verify">')]
    headings = [(min(len(m) + 2, 6), report.notation.prose(re.sub(r"[`*]", "", t).strip()))
                for m, t in re.findall(r"^(#{1,6})\s+(.+)$", source, re.M)]   # typeset prose
    # the table of the tests that prove the errata is in the appendix for developers
    headings = [h for h in headings if h[1] != "Where each correction is proved"]
    rendered = [(int(level), html.unescape(re.sub(r"<[^>]+>", "", body)).strip())
                for level, body in re.findall(r"<h(\d)>(.*?)</h\1>", errata)][1:]   # [0]: the h2
    assert headings and rendered == headings
    items = re.findall(r"^\s*- ", source, re.M)
    assert errata.count("<li>") == len(items)
    assert "`" not in re.sub(r"<code>.*?</code>", "", errata)   # every code span converted


def test_docs_errata_points_at_the_shipped_file():
    pointer = (ROOT / "docs" / "ERRATA.md").read_text(encoding="utf-8")
    assert "glidecli/data/ERRATA.md" in pointer and len(pointer.splitlines()) < 10
    pyproject = (ROOT / "pyproject.toml").read_text(encoding="utf-8")
    assert re.search(r'^glidecli\s*=\s*\[[^\]]*"data/(ERRATA|\*)\.md"', pyproject, re.M)


# --------------------------------------------------------------------------- units
def test_markdown_subset_escapes_and_renders():
    md = ("# Title <b>\n\nA paragraph with `x < y` and **bold**\ncontinued & [a link](http://x.y).\n\n"
          "- item one\n  continued\n- item `two`\n\n1. first\n2. second\n\n"
          "| a | b |\n|---|---|\n| 1 | <i> |\n\n```\ncode <pre>\n```\n")
    out = report.markdown_html(md)
    assert "<h3>Title &lt;b&gt;</h3>" in out
    assert "<p>A paragraph with <code>x &lt; y</code> and <strong>bold</strong> continued &amp; " \
           "a link.</p>" in out
    assert "<ul><li>item one continued</li><li>item <code>two</code></li></ul>" in out
    assert "<ol><li>first</li><li>second</li></ol>" in out
    assert "<td>&lt;i&gt;</td>" in out and "<th>a</th>" in out
    assert "<pre><code>code &lt;pre&gt;</code></pre>" in out
    assert "http" not in out and "<b>" not in out and "<i>" not in out


@pytest.mark.slow
def test_failed_and_raising_checks_are_shown_not_fatal(small, monkeypatch):
    data, _, _, _ = small
    import glidecli.checks

    def boom(spec, number):
        raise RuntimeError("broken <verify>")

    monkeypatch.setattr(glidecli.checks, "verify_figure", boom)
    raised = glidecli.checks.guarded_verify(load_spec(), data.figures[0].number)
    assert len(raised) == 1 and raised[0].measure == "error" and "broken" in raised[0].note
    bad = Check(data.figures[0].number, "worse", "u", 10 * VERIFICATION_LIMIT, 0.5)
    mixed = report.ReportData(data.spec_file, data.figures, [*data.checks, bad, *raised],
                              data.claims, data.errata)
    page = parse(report.html_text(mixed))
    classes = page.tables["verify-table"]["classes"]
    assert classes[-2:] == ["fail", "fail"] and classes.count("fail") == 2
    assert "broken &lt;verify&gt;" in report.html_text(mixed)
    summary = " ".join(report.summary_lines(mixed))
    assert "2 verification(s) above" in summary and "worse" in summary
    title, head, table_rows, _, _, fills = report.pdf_tables(mixed)[0]
    assert head == report.VERIFY_HEAD and len(table_rows) == len(mixed.checks)
    assert [r[3].endswith(" FAIL") for r in table_rows[-2:]] == [True, True]
    assert fills[-2:] == [report.FAIL_FILL] * 2 and fills.count(report.FAIL_FILL) == 2


def test_png_size_rejects_non_png():
    with pytest.raises(ValueError):
        report.png_size(b"GIF89a" + bytes(30))


# --------------------------------------------------------------------------- Chromium
@pytest.mark.slow
def test_page_loads_in_headless_chromium(full, report_layout, spec):
    """The report opened as a reader opens it, a file in a browser (conftest
    ``report_layout``: headless Chromium): no error, every image loaded, every section, its
    title, and nothing in Chromium's log of its console or of a resource refused."""
    shipped = (full[1] / "report.html").read_text(encoding="utf-8")
    assert "<script" not in shipped
    result = report_layout["load"]
    assert result["errors"] == []
    assert len(result["images"]) == len(spec.figures) + 2     # and the two validity maps
    for img in result["images"]:
        assert img["complete"] and img["w"] > 300 and img["h"] > 200, img
    assert result["sections"] >= len(spec.figures) + 4
    assert result["title"].startswith("glidecli report")
    assert report_layout["console"] == [], report_layout["console"]


# --------------------------------------------------------------------------- CLI errors
def _cli(args):
    """(exit status, stdout, stderr) of ``glidecli report ...`` run in-process through main()
    (the exit statuses of the installed entry point: test_cli_report_writes_both_files)."""
    return run_cli(*args)


def test_report_invalid_spec_is_status_2_and_writes_nothing(tmp_path):
    bad = tmp_path / "bad.yaml"
    src = (ROOT / "glidecli" / "figures.yaml").read_text(encoding="utf-8")
    assert "u: {start: 0, stop: 3, n: 301}" in src
    bad.write_text(src.replace("u: {start: 0, stop: 3, n: 301}", "u: {start: 0, stop: 3, n: 1}"))
    out = tmp_path / "o"
    code, _, err = _cli(["report", "--spec", str(bad), "--out", str(out)])
    assert code == 2 and "bad.yaml:" in err and "Traceback" not in err
    assert len(err.strip().splitlines()) == 1 and not out.exists()


def test_report_output_path_is_a_file_is_status_1(tmp_path):
    target = tmp_path / "file"
    target.write_text("keep")
    code, out, err = _cli(["report", "--out", str(target)])
    assert code == 1 and "not a folder" in err and "Traceback" not in err and out == ""
    assert target.read_text() == "keep"


@pytest.mark.parametrize("args,words", [
    (["--spec", "/nonexistent/s.yaml"], "no such spec file"),
    (["--jobs", "0"], "jobs"),
    (["extra"], "unexpected extra argument"),
])
def test_report_usage_errors_are_status_2(args, words, tmp_path):
    code, _, err = _cli(["report", "--out", str(tmp_path / "o"), *args])
    assert code == 2 and words in err.lower() and "Traceback" not in err
    assert not (tmp_path / "o").exists()


# --------------------------------------------------------------------------- HTML navigation
@pytest.mark.slow
def test_html_back_links_contents_and_provenance(small):
    data, out, _, _ = small
    text = (out / "report.html").read_text(encoding="utf-8")
    page = parse(text)
    back = [u for u in page.urls if u[1] == "href" and u[2] == "#contents"]
    # every figure, errata, verify, claims, the appendix for developers
    assert len(back) == len(data.figures) + 4
    for section in [f.stem for f in data.figures] + ["errata", "verify", "claims", "developers"]:
        start = text.index(f'id="{section}"')
        end = text.index("</section>", start)
        assert report.BACK_LINK in text[start:end], section
    nav = text[text.index('<nav id="contents">'):text.index("</nav>")]
    targets = re.findall(r'href="#([^"]+)"', nav)
    assert targets == [f.stem for f in data.figures] + ["errata", "verify", "claims",
                                                        "developers"]
    footer = text[text.index('<footer id="provenance">'):]
    import platform

    import matplotlib
    import numpy
    import scipy
    for value in (glidecli.__version__, numpy.__version__, scipy.__version__,
                  matplotlib.__version__, platform.python_version(), html.escape(data.spec_file)):
        assert f"<dd>{value}" in footer, value
    assert "<dt>date</dt><dd>1970-01-02</dd>" in footer           # SOURCE_DATE_EPOCH
    assert re.search(r"<dt>git commit</dt><dd>([0-9a-f]{40}( \(with local changes\))?|unknown)"
                     r"</dd>", footer)
    assert f"computed from the spec {html.escape(data.spec_file)}" in text


def test_provenance_names_a_given_spec_file_and_honours_source_date_epoch(monkeypatch):
    monkeypatch.setenv("SOURCE_DATE_EPOCH", "86400")
    got = dict(report.provenance("/some/where/my.yaml"))
    assert got["spec"] == "/some/where/my.yaml" and got["date"] == "1970-01-02"
    assert dict(report.provenance("<default>/figures.yaml"))["spec"] == "default spec"


@pytest.mark.slow
def test_contents_entries_never_overlap_from_390_to_1600_px(report_layout):
    """The full report in iframes of each width (conftest ``report_layout``): every contents
    entry has room, stays inside the page, overlaps no other; the grid reflows."""
    boxes = report_layout["contents"]
    assert sorted(int(w) for w in boxes) == list(CONTENTS_WIDTHS)
    for width, entries in boxes.items():
        assert len(entries) >= 4, width
        for e in entries:
            assert e["r"] - e["l"] > 50 and e["b"] - e["t"] > 5, (width, e)
            assert e["sw"] <= e["cw"] + 1, ("entry overflows its box", width, e)
            assert e["r"] <= int(width) + 0.5, ("entry beyond the page", width, e)
        for i, a in enumerate(entries):
            for b in entries[i + 1:]:
                overlap = (min(a["r"], b["r"]) - max(a["l"], b["l"]) > 0.5
                           and min(a["b"], b["b"]) - max(a["t"], b["t"]) > 0.5)
                assert not overlap, (width, a["text"], b["text"])
    columns = {w: len({round(e["l"]) for e in entries}) for w, entries in boxes.items()}
    assert columns["800"] < columns["1600"], columns       # the grid reflows with the width


# --------------------------------------------------------------------------- verify table formats
def _checks():
    long = ("validation: full Eqs. (45) from eta1 = 10, V1 = 26000 ft/s (u1 = 30.09), "
            "aerodynamic loads (Eq. 97); by gamma1: -40: 0.0435, -30: 0.0643, -20: 0.117 | x")
    return [Check(1, "C = -2", "u(gamma)", 4.29e-12, 0.228, note="short"),
            Check(31, "E = 4", "alpha_low/u1^2 (plotted, K_L sigma1 dropped, a long name)",
                  5.86e-13, 0.602, measure="max rel. dev. of a measure with a long name",
                  note=long),
            Check(5, "all", "-", None, None, note="no numerical check implemented"),
            Check(6, "h = 0", "x", float("nan"), None, measure="error", note=long + "\nline")]


def test_verify_text_fits_the_terminal_width():
    checks = _checks()
    for width in (100, 120, 80):
        text = verify_table.render(checks, "text", width=width)
        assert max(len(line) for line in text.splitlines()) <= width, width
        flat = " ".join(text.split())
        assert "0.0643," in flat and "4.29e-12" in flat   # wrapped, not truncated
    wide = verify_table.render(checks, "text")              # no width: one line per check
    assert len(wide.splitlines()) == 2 + len(checks) + 1   # + the note's own line break
    assert verify_table.table_text(checks) + "\n" == wide
    narrow = verify_table.column_widths(verify_table.rows(checks), 60)
    assert narrow[-1] >= verify_table.NOTE_MIN


def test_verify_markdown_is_a_pipe_table_with_one_row_per_check():
    checks = _checks()
    text = verify_table.render(checks, "markdown")
    lines = text.splitlines()
    assert len(lines) == 2 + len(checks)
    assert re.fullmatch(r"\|(\s*-+:?\s*\|)+", lines[1].replace("---:", "---"))
    cells = [re.split(r"(?<!\\)\|", line.strip())[1:-1] for line in lines]
    assert all(len(c) == len(verify_table.HEAD) for c in cells)
    assert [c.strip() for c in cells[0]] == list(verify_table.HEAD)
    assert "\\| x" in lines[3]


def test_verify_csv_round_trips():
    checks = _checks()
    text = verify_table.render(checks, "csv")
    assert text == verify_table.csv_text(checks)
    table = list(csv.reader(io.StringIO(text)))
    assert table[0] == list(verify_table.COLUMNS) and len(table) == 1 + len(checks)
    for row, c in zip(table[1:], checks):
        assert row[:3] == [str(c.figure), c.curve, c.quantity] and row[-1] == c.note
        assert row[3] == ("" if c.verification is None else "%.12g" % c.verification)
    with pytest.raises(ValueError):
        verify_table.render(checks, "html")


@pytest.mark.slow
def test_small_figures_show_their_column_meanings(small):
    """Each figure's section carries its data dictionary (column, unit, meaning) from the
    declarations beside its builder, the same that docs/CSV.md and `glidecli columns` show."""
    from glidecli.datadict import columns_of

    data, _, _, _ = small
    text = report.html_text(data)
    for entry in data.figures:
        section = text.split(f'id="{entry.stem}"', 1)[1].split("</section>", 1)[0]
        assert f'aria-label="the columns of {entry.stem}.csv"' in section
        for name, col in columns_of(entry.number).items():
            unit = report.notation.html(report.content.unit_text(col.unit))
            assert f"<code>{html.escape(name)}</code></td><td>{unit}</td>" \
                in section, (entry.number, name)
            assert report.notation.html(col.description) in section, (entry.number, name)
