"""``glidecli report``: the HTML page parsed (structure, figures, images, tables, no URL), the page
opened in a real headless Chromium (images loaded, no errors), and the PDF's pages counted.

Two builds: the full report through the installed CLI (every declared figure), and a small one
in-process (a few figures) whose tables are compared row by row with the Check objects."""
import base64
import binascii
import html
import json
import os
import pathlib
import re
import shutil
import struct
import subprocess
import sys
import zlib
from html.parser import HTMLParser

import pytest

import glidecli
from glidecli import report
from glidecli.claims import evaluate_all
from glidecli.model import Check
from glidecli.spec import load_spec
from glidecli.checks import VERIFICATION_LIMIT
from glidecli.writers.verify_table import rows

ROOT = pathlib.Path(glidecli.__file__).resolve().parent.parent
PNG_SIGNATURE = b"\x89PNG\r\n\x1a\n"
VOID = {"area", "base", "br", "col", "embed", "hr", "img", "input", "link", "meta", "source",
        "track", "wbr"}
FIGURE_PAGE = b"/MediaBox [ 0 0 504 360 ]"          # 7 x 5 in: plot.draw's figure size
TABLE_PAGE = b"/MediaBox [ 0 0 841.68 595.44 ]"     # A4 landscape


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


# --------------------------------------------------------------------------- the builds
@pytest.fixture(scope="session")
def spec():
    return load_spec()


@pytest.fixture(scope="session")
def full(tmp_path_factory, spec):
    """The whole report, through the installed command line, as `make report` runs it."""
    out = tmp_path_factory.mktemp("report_full")
    exe = pathlib.Path(sys.executable).with_name("glidecli")
    cmd = [str(exe)] if exe.exists() else [sys.executable, "-m", "glidecli"]
    proc = subprocess.run(cmd + ["report", "--out", str(out), "--jobs", "2"],
                          capture_output=True, text=True, timeout=600)
    return proc, out


@pytest.fixture(scope="session")
def small(tmp_path_factory, spec):
    """A report of a few figures, built in-process: the data and the written files."""
    numbers = [n for n in (2, 5, 6) if n in spec.figures] or list(spec.figures)[:2]
    out = tmp_path_factory.mktemp("report_small")
    data = report.build(spec, numbers, jobs=2)
    paths = report.write_report(out, data)
    return data, out, paths


# --------------------------------------------------------------------------- the full report
def test_cli_report_writes_both_files(full):
    proc, out = full
    assert proc.returncode == 0, proc.stderr
    assert "Traceback" not in proc.stderr
    assert proc.stdout.split() == [str(out / "report.html"), str(out / "report.pdf")]
    assert sorted(p.name for p in out.iterdir()) == ["report.html", "report.pdf"]


def test_full_html_has_every_declared_figure_once(full, spec):
    _, out = full
    text = (out / "report.html").read_text(encoding="utf-8")
    page = parse(text)
    assert page.doctype and page.doctype.lower() == "doctype html"
    assert not page.errors and not page.stack, (page.errors[:5], page.stack)
    assert len(page.ids) == len(set(page.ids)), "duplicate ids"
    expected = [f"fig{n:02d}" for n in spec.figures]
    assert [s for s in page.sections if re.fullmatch(r"fig\d\d", s)] == expected
    for n, fig in spec.figures.items():
        assert html.escape(fig.caption, quote=False) in text, f"caption of Fig. {n}"
        assert html.escape(fig.equations, quote=False) in text, f"equations of Fig. {n}"
    for name in ("summary", "errata", "verify", "claims"):
        assert name in page.sections


def test_full_html_images_decode_and_csvs_are_embedded(full, spec):
    _, out = full
    page = parse((out / "report.html").read_text(encoding="utf-8"))
    assert len(page.images) == len(spec.figures)
    for img in page.images:
        width, height = png_info(data_url(img["src"], "image/png"))
        assert width > 300 and height > 200, (img["alt"], width, height)
        assert (int(img["width"]), int(img["height"])) == (width, height)
        assert img.get("alt")
    csvs = {u[2] for u in page.urls if u[2].startswith("data:text/csv")}
    assert len(csvs) == len(spec.figures)
    for url in csvs:
        lines = data_url(url, "text/csv").decode("utf-8").split("\n")
        assert lines[-1] == "" and len(lines) > 200 and "," in lines[0]


def test_full_html_names_no_external_url(full):
    _, out = full
    text = (out / "report.html").read_text(encoding="utf-8")
    page = parse(text)
    for tag, key, value in page.urls:
        assert value.startswith(("data:", "#")), (tag, key, value[:80])
    assert not re.search(r"(?:src|href)\s*=\s*[\"']?\s*(?:https?:|//)", text, re.I)
    styles = "".join(re.findall(r"<style>(.*?)</style>", text, re.S))
    assert styles and "@import" not in styles and "url(" not in styles
    assert "<script" not in text.lower() and "<link" not in text.lower()


def test_full_tables_cover_every_figure_and_claim(full, spec):
    _, out = full
    page = parse((out / "report.html").read_text(encoding="utf-8"))
    verify = page.tables["verify-table"]
    assert verify["head"] == list(report.VERIFY_HEAD)
    assert all(len(r) == len(report.VERIFY_HEAD) for r in verify["rows"])
    # verify_figure gives every figure at least one row (an explanatory one without checks)
    assert {int(r[0]) for r in verify["rows"]} == set(spec.figures)
    claims = page.tables["claims-table"]
    assert claims["head"] == list(report.CLAIMS_HEAD)
    assert [r[0] for r in claims["rows"]] == [c.key for c, _ in evaluate_all(spec)]


def test_full_pdf_one_page_per_figure_plus_tables(full, spec):
    _, out = full
    pdf = (out / "report.pdf").read_bytes()
    assert pdf.startswith(b"%PDF-") and pdf.rstrip().endswith(b"%%EOF")
    pages, counts = pdf_pages(pdf)
    assert counts == [pages]
    assert pdf.count(FIGURE_PAGE) == len(spec.figures)
    assert pdf.count(TABLE_PAGE) == pages - len(spec.figures) >= 3   # cover, verify, claims
    assert b"/CreationDate" not in pdf


# --------------------------------------------------------------------------- the small build
def test_small_tables_have_one_row_per_check_and_claim(small):
    data, out, _ = small
    page = parse((out / "report.html").read_text(encoding="utf-8"))
    verify = page.tables["verify-table"]
    assert verify["rows"] == [list(r) for r in rows(data.checks)]
    assert {int(r[0]) for r in verify["rows"]} == {f.number for f in data.figures}
    claims = page.tables["claims-table"]
    assert len(claims["rows"]) == len(data.claims) >= 1
    for row, (claim, finding) in zip(claims["rows"], data.claims):
        assert row == [claim.key, claim.section, f"“{claim.statement}”", finding.computed,
                       finding.verdict, finding.condition]


def test_small_sections_and_csv_match_the_figures(small):
    data, out, _ = small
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


def test_small_pdf_page_count_and_determinism(small):
    data, out, _ = small
    pdf = (out / "report.pdf").read_bytes()
    pages, counts = pdf_pages(pdf)
    assert pages == report.pdf_page_count(data) == counts[0]
    table_pages = sum(len(p) for _, p in report.pdf_tables(data))
    assert pages == 1 + len(data.figures) + table_pages
    assert pdf.count(FIGURE_PAGE) == len(data.figures)
    assert report.pdf_bytes(data) == pdf
    assert report.html_text(data).encode("utf-8") == (out / "report.html").read_bytes()


def test_errata_section_renders_the_shipped_document(small):
    data, out, _ = small
    source = report.errata_text()
    assert source == (ROOT / "glidecli" / "data" / "ERRATA.md").read_text(encoding="utf-8")
    text = (out / "report.html").read_text(encoding="utf-8")
    errata = text[text.index('<section id="errata">'):text.index('<section id="verify">')]
    headings = [(min(len(m) + 2, 6), re.sub(r"[`*]", "", t).strip())
                for m, t in re.findall(r"^(#{1,6})\s+(.+)$", source, re.M)]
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
    assert re.search(r'^glidecli\s*=\s*\[[^\]]*"data/ERRATA\.md"', pyproject, re.M)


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


def test_failed_and_raising_checks_are_shown_not_fatal(small, monkeypatch):
    data, _, _ = small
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
    assert any("FAIL" in line for _, pages in report.pdf_tables(mixed) for p in pages for line in p)


def test_png_size_rejects_non_png():
    with pytest.raises(ValueError):
        report.png_size(b"GIF89a" + bytes(30))


# --------------------------------------------------------------------------- Chromium
PROBE = """<script>
window.__errors = [];
window.addEventListener("error", function (e) {
  var t = e.target && e.target.tagName ? " <" + e.target.tagName + ">" : "";
  window.__errors.push(String(e.message || "resource error") + t);
}, true);
window.addEventListener("unhandledrejection", function (e) { window.__errors.push("rejection"); });
var __console_error = console.error;
console.error = function () { window.__errors.push("console.error: " + Array.from(arguments).join(" ")); };
window.addEventListener("load", function () {
  var imgs = Array.from(document.images).map(function (i) {
    return {alt: i.alt, complete: i.complete, w: i.naturalWidth, h: i.naturalHeight};
  });
  var p = document.createElement("pre");
  p.id = "probe";
  p.textContent = JSON.stringify({images: imgs, errors: window.__errors,
                                  sections: document.querySelectorAll("section").length,
                                  title: document.title});
  document.body.appendChild(p);
});
</script>"""


def chromium():
    return shutil.which("chromium") or shutil.which("chromium-browser")


def test_page_loads_in_headless_chromium(full, spec, tmp_path):
    binary = chromium()
    if binary is None:
        if os.environ.get("CI"):
            pytest.fail("chromium is not installed (CI must install the Debian chromium package)")
        pytest.skip("chromium is not installed (apt-get install chromium); CI installs it")
    _, out = full
    shipped = (out / "report.html").read_text(encoding="utf-8")
    assert "<script" not in shipped
    probe_page = tmp_path / "probe.html"
    probe_page.write_text(shipped.replace("</head>", PROBE + "\n</head>", 1), encoding="utf-8")
    profile = tmp_path / "profile"
    cmd = [binary, "--headless", "--no-sandbox", "--disable-gpu", "--disable-background-networking",
           "--disable-component-update", "--disable-sync", "--no-first-run", "--disable-quic",
           "--disable-extensions", "--disable-dev-shm-usage", f"--user-data-dir={profile}",
           "--enable-logging=stderr", "--v=0", "--virtual-time-budget=10000",
           "--dump-dom", probe_page.as_uri()]
    proc = subprocess.run(cmd, capture_output=True, text=True, timeout=180,
                          env={**os.environ, "HOME": str(tmp_path)})
    assert proc.returncode == 0, proc.stderr[-2000:]
    found = re.search(r'<pre id="probe">(.*?)</pre>', proc.stdout, re.S)
    assert found, "the probe did not run (no load event before the dump): " + proc.stderr[-2000:]
    result = json.loads(html.unescape(found.group(1)))
    assert result["errors"] == []
    assert len(result["images"]) == len(spec.figures)
    for img in result["images"]:
        assert img["complete"] and img["w"] > 300 and img["h"] > 200, img
    assert result["sections"] >= len(spec.figures) + 4
    assert result["title"].startswith("glidecli report")
    console = [line for line in proc.stderr.splitlines()
               if ":CONSOLE" in line or "Uncaught" in line or "Not allowed to load" in line
               or "net::ERR" in line]
    assert console == [], console


# --------------------------------------------------------------------------- CLI errors
def _cli(args):
    proc = subprocess.run([sys.executable, "-m", "glidecli", *args], capture_output=True,
                          text=True, timeout=120)
    return proc.returncode, proc.stdout, proc.stderr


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
