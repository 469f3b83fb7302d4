"""The report typeset (issue 22): each caption once per figure page, no ASCII pseudo-notation
in the PDF's text or the HTML's (``sqrt(``, ``eta_low``, ``kg/m^3``, ``|gamma1|``,
``V1/V_circ``, ``[1]``), the HTML no wider than a 390 px phone in headless Chromium, and the
validity map's entry-angle axis labelled in degrees.

The session's two report builds (conftest ``full`` and ``small``), no build of its own."""
import html
import pathlib
import re

import pytest
from helpers import ASCII_FORMS, pdf_plan_of, pdf_texts

from glidecli import report
from glidecli.spec import load_spec


@pytest.fixture(params=["full", "small"])
def built(request):
    """(ReportData, folder) of a report build of the session (conftest): ``full``, every
    figure page (helpers.REFERENCED's plots drawn, the others' stand-ins: every figure's own
    text is read in test_figure_text), two sections of the errata, the appendix, stand-in
    checks; ``small``, two figures with the real verify rows and claims and the whole errata,
    written by the command line."""
    data, out = request.getfixturevalue(request.param)[:2]
    return data, out


def _pdf_pages(out):
    """The text of each page of out/report.pdf, its spaces normalised (helpers.pdf_texts: read
    once per build for the session)."""
    return [" ".join(text.split()) for text in pdf_texts(out / "report.pdf")]


def _found(text):
    return [m.group() for form in ASCII_FORMS for m in re.finditer(form, text)]


@pytest.mark.slow
def test_each_caption_once_per_figure_page(built):
    data, out = built
    pages = _pdf_pages(out)
    plan = pdf_plan_of(data)
    for k, page in enumerate(plan.pages):
        if page.kind == "figure":
            caption = " ".join(page.entry.spec.caption.split())
            assert pages[k].count(caption) == 1, (k + 1, caption, pages[k][:400])
            assert pages[k].count(f"Fig. {page.entry.number}.") == 1, k + 1


def test_the_report_png_has_no_title():
    from glidecli.pipeline import compute
    from glidecli.writers.plot import new_figure, style

    fig, result = compute(load_spec(), 2)
    with style():
        figure = report.draw_untitled(fig, result, 72, new_figure(72))
    assert not [t.get_text() for t in figure.texts if t.get_text().startswith("Fig.")]


@pytest.mark.slow
def test_pdf_text_has_no_ascii_notation(built):
    data, out = built
    pages = _pdf_pages(out)
    plan = pdf_plan_of(data)
    appendix = next(k for k, p in enumerate(plan.pages) if p.header == "Appendix")
    assert appendix == len(plan.pages) - 1 or plan.pages[-1].header == "Appendix"
    for k, text in enumerate(pages[:appendix]):
        assert not _found(text), (k + 1, _found(text))
    assert any("√" in t for t in pages) and any("γ" in t for t in pages)
    assert "tests/test_" in " ".join(pages[appendix:])          # developer material: there
    assert "tests/test_" not in " ".join(pages[:appendix])


def _visible_html(text):
    """The HTML's reader-facing text: no code spans, no appendix for developers, no tags."""
    text = text[text.index("<body>"):]
    text = re.sub(r'<section id="developers">.*?</section>', "", text, flags=re.S)
    text = re.sub(r"<code>.*?</code>", "", text, flags=re.S)
    text = re.sub(r"<[^>]+>", " ", text)
    return html.unescape(text)


@pytest.mark.slow
def test_html_has_no_ascii_notation_and_typesets_mathml(built):
    _, out = built
    shipped = (out / "report.html").read_text(encoding="utf-8")
    visible = _visible_html(shipped)
    assert not _found(visible), _found(visible)
    assert "<math>" in shipped and "<msqrt>" in shipped and "<msub>" in shipped
    assert "dimensionless" in visible
    assert "tests/test_" not in visible
    section = shipped[shipped.index('<section id="developers">'):]
    assert "tests/test_" in section and "glidecli verify" in section
    figure = shipped[shipped.index('<section class="figure"'):]
    figure = figure[:figure.index("</section>")]
    assert figure.count("<figcaption>") == 1


# What a page shows only where a formula went out as its source (issue 31): a dollar sign, a
# backslash command, a power or a braced index, a root written as a call.
SOURCE_TEXT = re.compile(r"\$|\\[A-Za-z]+|\^|_\{|sqrt\(")


def _source_text(text):
    return sorted({text[max(0, m.start() - 30):m.end() + 20]
                   for m in SOURCE_TEXT.finditer(text)})


def _outside_math(shipped):
    """The HTML's text outside its MathML formulas (and its style sheet), tags dropped."""
    text = shipped[shipped.index("<body>"):]
    text = re.sub(r"<math>.*?</math>|<style>.*?</style>", " ", text, flags=re.S)
    return html.unescape(re.sub(r"<[^>]+>", " ", text))


@pytest.mark.slow
def test_no_formula_is_shown_as_its_source(full, report_layout):
    """The full report (conftest ``full``: every figure page, the real rows of Fig. 22 among
    the stand-in checks) shows no text outside a formula that is a formula's source: every
    page of the PDF as its text is extracted, the HTML outside its <math> elements, as written
    and as headless Chromium renders it (conftest ``report_layout``)."""
    from helpers import REAL_CHECKED

    data, out = full
    real = [c for c in data.checks if c.figure in REAL_CHECKED]
    assert real and all(c.family_value is not None for c in real)     # a family's rows
    for k, text in enumerate(pdf_texts(out / "report.pdf")):
        assert not _source_text(text), (k + 1, _source_text(text))
    shipped = (out / "report.html").read_text(encoding="utf-8")
    assert not _source_text(_outside_math(shipped)), _source_text(_outside_math(shipped))
    rendered = report_layout["text"]
    assert "verification along the integrated path" in rendered     # the real rows, shown
    assert not _source_text(rendered), _source_text(rendered)


@pytest.mark.slow
def test_html_fits_a_phone_in_headless_chromium(report_layout):
    """The page in an iframe 390 px wide (conftest ``report_layout``): the document is no wider
    (wide tables scroll in their own container), every image ends inside it."""
    sizes, width = report_layout["page"], 390
    phone = sizes[str(width)]
    assert phone["doc"] <= width and phone["body"] <= width, phone
    assert phone["imgs"] and max(phone["imgs"]) <= phone["client"] + 0.5, phone
    assert sizes["1200"]["doc"] <= 1200, sizes["1200"]


def test_validity_map_labels_the_entry_angle_in_degrees():
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure

    from glidecli.simulation.validity import ANGLES_DEG, QUANTITIES, SPEED_RATIOS, draw_map

    table = [(q, r, g, 1.0, 1.0, 1.0, 1.0, 0.01 * (1 + i), 0.0, "ok")
             for q in QUANTITIES for i, g in enumerate(ANGLES_DEG) for r in SPEED_RATIOS]
    figure = Figure(figsize=(10, 4.2))
    FigureCanvasAgg(figure)
    axes = draw_map(figure, table)
    figure.canvas.draw()
    for ax in axes:
        labels = [t.get_text() for t in ax.get_yticklabels() if t.get_text()]
        assert labels == ["1", "5", "10", "20", "40", "60"], labels
        assert ax.get_yscale() == "log"
        assert not [t for t in ax.get_yticklabels(minor=True) if t.get_text()]
        # a title at the body's size, a labelled colour bar (issue 31)
        assert ax.title.get_fontsize() == pytest.approx(ax.xaxis.label.get_fontsize())
    bars = [a for a in figure.axes if a not in list(axes)]
    assert len(bars) == 2 and all("log_{10}" in bar.get_ylabel() for bar in bars)


# --------------------------------------------------------------------------- mathtext parses
def _page_pdf(formula, shared):
    """One report page drawing ``formula`` (9 pt text), as PDF bytes (fixed metadata)."""
    import io

    from matplotlib.figure import Figure

    from glidecli.report.pdf.layout import PAGE_SIZE, draw_text
    from glidecli.writers.mathtext import share_mathtext

    page = Figure(figsize=PAGE_SIZE, dpi=72)
    if shared:
        share_mathtext(page)
    draw_text(page, 100, 100, formula, 9)
    buffer = io.BytesIO()
    page.savefig(buffer, format="pdf", metadata={"CreationDate": None, "Producer": None})
    return buffer.getvalue()


def test_pages_parse_a_formula_once_and_draw_it_the_same(monkeypatch):
    """A line is drawn run by run (report.pdf.layout._text): its formula is parsed once in the
    process, to measure it and to draw it on two pages (each page's renderer borrows the
    process's parser: glidecli.writers.mathtext.share_mathtext), and the line holding it is
    never parsed; matplotlib alone parses the formula again on each page; the bytes are the
    same."""
    import uuid

    from matplotlib import _mathtext

    from glidecli.report.pdf.layout import Metrics

    parses = []
    real = _mathtext.Parser.parse
    monkeypatch.setattr(_mathtext.Parser, "parse",
                        lambda self, s, *args: parses.append(s) or real(self, s, *args))
    # a formula no other test draws (a parse kept from before would hide a second one)
    formula = rf"$\gamma^{{*}}_{{\mathrm{{{uuid.uuid4().hex[:8]}}}}}=\sqrt{{2/E}}$"
    line = f"see {formula} here"
    Metrics().width(line, 9)
    shared = [_page_pdf(line, shared=True) for _ in range(2)]
    assert parses == [formula], parses
    parses.clear()
    alone = [_page_pdf(line, shared=False) for _ in range(2)]
    assert parses == [formula, formula], parses        # matplotlib alone: once per page
    assert shared == alone


@pytest.mark.parametrize("formula", [r"$K_B$", r"$u_{1}^{2}/2$",
                                     r"$V_R = \sqrt{2W/(\rho\,S)}\,(K/C_{D0})^{1/4}$"])
def test_a_kept_parse_is_matplotlibs_and_its_extent_is_not_rounded(formula):
    """The process's parser returns matplotlib's own parse, and the extent of its box before
    the parse rounds it up to whole points: within 1/100 point of matplotlib's parse at 100
    times the resolution, and rounded up, matplotlib's."""
    import math

    from matplotlib.font_manager import FontProperties
    from matplotlib.mathtext import MathTextParser

    from glidecli.report.pdf.layout import FONT
    from glidecli.writers.mathtext import text_to_path

    ours = text_to_path().mathtext_parser
    for size, weight in ((9, "normal"), (7, "bold")):
        prop = FontProperties(family=FONT, weight=weight, size=size)
        theirs = MathTextParser("path").parse(formula, 72, prop)
        assert ours.parse(formula, 72, prop) == theirs
        width, height, depth = ours.extent(formula, 72, prop)
        assert (math.ceil(width), math.ceil(height) + math.ceil(depth), math.ceil(depth)) \
            == theirs[:3]
        assert width != math.ceil(width) or width == theirs.width     # not rounded up
        if not _RESOLUTION_INDEPENDENT:
            continue
        fine = MathTextParser("path").parse(formula, 7200, prop)
        assert abs(width - fine.width / 100) <= 0.01
        assert abs(height - (fine.height - fine.depth) / 100) <= 0.02
        assert abs(depth - fine.depth / 100) <= 0.01


def _mathtext_is_resolution_independent():
    """matplotlib 3.11 lays a formula out the same at every dpi; 3.10 places scripts on whole
    device pixels ($u_{1}^{2}/2$ at 9 pt: 18.744 pt wide at 72 dpi, 18.806 at 144, 18.798 at
    7200), so there a parse at 100 times the dpi is no reference for the one at 72."""
    import matplotlib
    from packaging.version import Version

    return Version(matplotlib.__version__) >= Version("3.11")


_RESOLUTION_INDEPENDENT = _mathtext_is_resolution_independent()


def test_a_parser_without_matplotlibs_private_steps_still_measures(monkeypatch):
    """Where matplotlib's private steps differ (a later matplotlib), the parse is matplotlib's
    public one and the extent comes from a parse at 100 times the resolution."""
    from matplotlib.font_manager import FontProperties
    from matplotlib.mathtext import MathTextParser

    from glidecli.report.pdf.layout import FONT
    from glidecli.writers import mathtext

    monkeypatch.setattr(mathtext, "_parse_with_extent", lambda *args: None)
    parser = mathtext.text_to_path.__wrapped__().mathtext_parser       # a fresh one
    prop = FontProperties(family=FONT, size=9)
    formula = r"$\sqrt{K_{L}^{2}+K_{D}^{2}}/K_{L}$"
    assert parser.parse(formula, 72, prop) == MathTextParser("path").parse(formula, 72, prop)
    fine = MathTextParser("path").parse(formula, 7200, prop)
    assert parser.extent(formula, 72, prop) == (
        fine.width / 100, (fine.height - fine.depth) / 100, fine.depth / 100)


def test_a_line_is_drawn_run_by_run():
    """report.pdf.layout._runs: the formulas of a line with their dollar signs, the text
    between them with an escaped dollar sign as a dollar sign (as mathtext draws it); a line
    without a formula, or with an odd number of dollar signs, one run as it is."""
    from glidecli.report.pdf.layout import _runs

    assert _runs(r"a \$5 fee, $x$, and $y_{1}$.") == [
        (False, "a $5 fee, "), (True, "$x$"), (False, ", and "), (True, "$y_{1}$"),
        (False, ".")]
    assert _runs(r"$K_B$") == [(True, r"$K_B$")]
    assert _runs(r"costs \$5") == [(False, r"costs \$5")]
    assert _runs("$a$ and $b") == [(False, "$a$ and $b")]


def _ink_rows(item, top):
    """The rows (in points from the page's bottom, highest first) that ``item`` drawn alone
    with its top at ``top`` inks, rasterised by Agg at 4 pixels a point."""
    import numpy as np
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure

    from glidecli.report.pdf.layout import PAGE_SIZE

    figure = Figure(figsize=PAGE_SIZE, dpi=288)
    FigureCanvasAgg(figure)
    item.draw(figure, top)
    figure.canvas.draw()
    ink = np.asarray(figure.canvas.buffer_rgba())[..., :3].min(axis=2) < 160
    rows = np.nonzero(ink.any(axis=1))[0]
    return figure.get_figheight() * 72 - rows / 4.0


def test_a_tall_formula_keeps_clear_of_the_line_above():
    """A square root's bar that reaches into the line above looks like that line's underline
    (the errata's Eq. (34) did): a paragraph line with a tall formula is taller by the room
    its ink needs.  Checked in pixels: two lines drawn where a page puts them, each alone, the
    lower one's ink starts at least half a point below the upper one's descenders, and not
    more than a few points (no room to spare)."""
    import matplotlib

    from glidecli.report.pdf.layout import PDF_RC, Metrics, text_items

    tall = r"so $u = 1/\sqrt{(C - \log\tan|\pi/4 + \gamma/2|)\cos^{2}\gamma}$ holds"
    with matplotlib.rc_context(PDF_RC):
        metrics = Metrics()
        upper, = text_items(metrics, "gypsy jumpy quippy gypsy jumpy quippy")
        lower, = text_items(metrics, tall)
        plain, = text_items(metrics, "jumpy gypsy")
        assert lower.height > plain.height
        for below in (lower, plain):
            gap = _ink_rows(upper, 400.0).min() - _ink_rows(below, 400.0 - upper.height).max()
            assert 0.5 <= gap <= 4.0, gap


# --------------------------------------------------------------------------- formulas whole
SPACED = r"$V_R = \sqrt{2W/(\rho\,S)}\,(K/C_{D0})^{1/4}$"
LONG = r"$\alpha_{n}/u_{1}^{2}=(\cos{}\gamma-\cos{}\gamma_{1})\exp{}(2\,(\gamma_{1}-\gamma)/E)$"


def _balanced(line):
    return (line.count("$") - line.count(r"\$")) % 2 == 0


def test_wrapping_and_cutting_never_split_a_formula():
    """A formula is one word to the PDF's layout (report.pdf.layout.Metrics): wrapped, a line
    never ends inside one, not even at a space of it (drawn, its pieces would show their
    dollar signs), and one wider than the column gets a line of its own instead of being cut;
    cut to fit with an ellipsis, the text stops before a formula, not inside it."""
    from glidecli.report.pdf.layout import Metrics

    metrics = Metrics()
    text = f"the speed {SPACED} (Sec. 4.4): 291 ft/s at 0 ft, and {LONG} of Eq. (98)"
    for width in (40, 70, 120, 200):
        lines = metrics.wrap(text, width, 9)
        assert all(_balanced(line) for line in lines), (width, lines)
        assert " ".join(lines) == text, (width, lines)          # nothing lost, nothing cut
    assert SPACED in metrics.wrap(text, 70, 9) and LONG in metrics.wrap(text, 40, 9)
    for width in (30, 60, 90, 150):
        cut = metrics.fit(f"see {LONG} here", width, 9)
        assert cut.endswith("…") and _balanced(cut), (width, cut)
    assert metrics.fit("a plain sentence that needs cutting", 40, 9).startswith("a plain")


def test_a_formula_is_measured_whole():
    """The width of a formula with spaces is that of the formula (mathtext ignores its
    spaces), not of its pieces measured as text."""
    from glidecli.report.pdf.layout import Metrics

    metrics = Metrics()
    assert metrics.width(SPACED, 9) == metrics.width(SPACED.replace(" = ", "="), 9)
    assert metrics.width(SPACED, 9) < metrics.width(SPACED.replace("$", ""), 9)


# --------------------------------------------------------------------------- the notation
NOTATION = [      # (as the notes and errata write it, mathtext for the PDF, its plain text)
    ("u1^2/2", r"$u_{1}^{2}/2$", "u₁²/2"),
    ("gamma1 -> 0", r"$\gamma_{1}\rightarrow{}0$", "γ₁ → 0"),
    ("sqrt(2W/(rho S))", r"$\sqrt{2W/(\rho\,S)}$", "√(2W/(ρ S))"),
    ("exp(-pi1)", r"$\exp{}(-\pi_{1})$", "exp(−π₁)"),
    ("eta_low", r"$\eta_{\mathrm{low}}$", "ηlow"),
    ("Ei(K0)", r"$\mathrm{Ei}(K_{0})$", "Ei(K₀)"),
    # one renderer each for numbers, lists, ranges and units (issue 31)
    ("above 1e-07", r"above $10^{-7}$", "above 10⁻⁷"),
    ("gamma* = -4.4e-05", r"$\gamma^{*}=-4.4\times10^{-5}$", "γ* = −4.4 × 10⁻⁵"),
    ("R = 20,900,000 ft", r"$R=20{,}900{,}000$ ft", "R = 20,900,000 ft"),
    ("H = 7200 m", r"$H=7200\,\mathrm{m}$", "H = 7200 m"),
    ("u = 0.6-1", "$u=0.6–1$", "u = 0.6–1"),
    ("12.3-15.8 deg, Eqs. (34)-(35)", "12.3–15.8 deg, Eqs. (34)–(35)",
     "12.3–15.8 deg, Eqs. (34)–(35)"),
    ("by gamma1: -40: 0.03, -5: 0.5", r"by $\gamma_{1}$: −40: 0.03, −5: 0.5",
     "by γ₁: −40: 0.03, −5: 0.5"),
    ("within 80% +- 5, r <= 1", r"within 80% ± 5, $r\leq{}1$", "within 80% ± 5, r ≤ 1"),
    ("x = -0.0 here", "$x=0$ here", "x = 0 here"),        # a signed zero is 0 (issue 31)
    ("gamma1 = -0.0 deg, -0.00 in prose", r"$\gamma_{1}=0$ deg, 0 in prose",
     "γ₁ = 0 deg, 0 in prose"),
    ("the report - K_B", "the report – $K_{B}$", "the report – KB"),
    ("on 1970-01-02", "on 1970-01-02", "on 1970-01-02"),
    ("the rule's r ~ 1 - x", "the rule’s $r\\sim{}1-x$", "the rule’s r ∼ 1 − x"),
    ('"about 60%" for x = 0.4', "“about 60%” for $x=0.4$", "“about 60%” for x = 0.4"),
]


@pytest.mark.parametrize("source,tex,text", NOTATION)
def test_the_notation_typesets_what_the_notes_write(source, tex, text):
    """report.notation by literal results: the mathtext the PDF draws and the plain text."""
    assert report.notation.mathtext(source) == tex
    assert report.notation.plain(source) == text


def test_the_notation_writes_mathml_by_element():
    """The HTML's MathML: identifiers <mi>, numbers <mn>, operators <mo>, also for a product
    written without a space (2W is a number and an identifier, not two operators)."""
    html = report.notation.html
    assert html("u1^2/2") == (
        '<span class="formula"><math><msup><msub><mi>u</mi><mrow><mn>1</mn></mrow></msub>'
        "<mrow><mn>2</mn></mrow></msup><mo>/</mo><mn>2</mn></math></span>")
    root = html("sqrt(2W/(rho S))")
    assert "<msqrt><mn>2</mn><mi>W</mi><mo>/</mo><mo>(</mo><mi>ρ</mi>" in root
    assert "<mo>W</mo>" not in root and "<mo>2</mo>" not in root
    # a sign is no binary operator: C = −2 is drawn as −2, not as "C = − 2"
    assert "<mo>=</mo><mn>−2</mn>" in html("C = -2")
    assert '<mo form="prefix">−</mo><msub><mi>π</mi>' in html("exp(-pi1)")
    assert "<mn>1</mn><mo>−</mo><mi>cos</mi>" in html("1 - cos gamma1")      # a subtraction
    assert '<mi mathvariant="normal">m</mi>' in html("H = 7200 m")           # a unit, upright
    assert "<msup><mn>10</mn><mn>−7</mn></msup>" in html("above 1e-07")


# --------------------------------------------------------------------------- tables explained
SCROLL_DIV = '<div class="scroll">'
INTRO = re.compile(r"<p\b[^>]*>((?:(?!<p\b).)*?)</p>\s*$", flags=re.S)
P_TAG = re.compile(r"<p\b")


def _paragraph_before(shipped, end):
    """The match of INTRO at the end of ``shipped[:end]`` (a scroll container's opening tag
    just before ``end`` left out), or None.  The same match as INTRO.search(shipped[:end]):
    a paragraph that ends the text holds no other <p, so it starts at the text's last <p
    (searched there first, and in the whole text only where that finds none): the whole
    text's search for each of the page's ~70 tables was seconds for a 5 MB page."""
    tail = shipped[max(0, end - 4096):end]
    if tail.rstrip().endswith(SCROLL_DIV):
        end -= len(tail) - len(tail.rstrip()[:-len(SCROLL_DIV)].rstrip())
    start = max((m.start() for m in P_TAG.finditer(shipped, max(0, end - 65536), end)),
                default=None)
    if start is not None:
        found = INTRO.search(shipped[start:end])
        if found:
            return found
    return INTRO.search(shipped[:end])


def _tables_with_intros(shipped):
    """[(table's headings, the text of the paragraph just before it or None)] of the HTML."""
    out = []
    for m in re.finditer(r"<table\b.*?</table>", shipped, flags=re.S):
        intro = _paragraph_before(shipped, m.start())
        heads = [html.unescape(re.sub(r"<[^>]+>", "", h)).strip()
                 for h in re.findall(r"<th\b[^>]*>(.*?)</th>", m.group(), flags=re.S)]
        text = intro and " ".join(html.unescape(re.sub(r"<[^>]+>", "", intro.group(1))).split())
        out.append((heads, text))
    return out


@pytest.mark.slow
def test_every_table_is_introduced_by_what_its_columns_are(full):
    """Each table of the HTML stands right after a paragraph; where its headings are words
    (not a CSV's column names), that paragraph names each of them.  The PDF's two tables stand
    after the same paragraphs (one text: report.content), and its cover says what a
    validation deviation is."""
    data, out = full
    shipped = (out / "report.html").read_text(encoding="utf-8")
    tables = _tables_with_intros(shipped)
    assert len(tables) >= 2 * len(data.figures) + 3
    for heads, intro in tables:
        assert intro, heads
        if heads[0] != "column" and heads[:1] != [report.VERIFY_HEAD[0]] and \
                heads[0] not in ("claim", "erratum"):
            assert "rows of" in intro, (heads, intro)          # a CSV's preview
            continue
        words = intro.lower().replace("’", "'")
        assert all(h.lower().rstrip(".") in words for h in heads), (heads, intro)
    intros = (report.content.verify_intro(), report.content.claims_intro())
    assert all(f"<p>{report.notation.html(t)}</p>" in shipped for t in intros)
    verify_intro, claims_intro = (report.notation.plain(t) for t in intros)
    pages = [" ".join(t.split()) for t in pdf_texts(out / "report.pdf")]
    plan = pdf_plan_of(data)
    for title, intro in (("Verification", verify_intro), ("Claims", claims_intro)):
        first = plan.targets[("table", title)]
        head = {"Verification": "fig curve quantity", "Claims": "claim Sec."}[title]
        text = pages[first]
        assert intro[:60] in text and text.index(intro[:60]) < text.index(head), (title, text[:300])
    cover = pages[0]
    assert "a difference between two models, not an error" in cover
    assert "a difference between two models, not an error" in _outside_math(shipped)


# --------------------------------------------------------------------------- figure-page notes
@pytest.mark.slow
def test_figure_page_notes_break_only_between_entries(full):
    """Under each figure's caption (every figure of the full build): the section, equations,
    notes and data in at most three columns, or one block across the page, each column
    starting with an entry's label and holding whole entries (none split between columns,
    none cut), within the room under the caption; at the largest size, 8.5 pt, for the
    default spec."""
    from glidecli.report.pdf import pages
    from glidecli.report.pdf.layout import BODY_W, Metrics, line_room

    data, _ = full
    metrics = Metrics()
    for entry in data.figures:
        blocks = pages._side_blocks(entry)
        room = pages.notes_room(entry, metrics)
        size, width, columns = pages.notes_layout(metrics, blocks, room)
        assert 1 <= len(columns) <= pages.FIGURE_COLUMNS, entry.number
        assert len(columns) * width + (len(columns) - 1) * pages.NOTE_GAP <= BODY_W + 1e-6
        assert all(column and column[0][0] == "label" for column in columns), entry.number
        labels = [line for column in columns for kind, line in column if kind == "label"]
        assert labels == [label for label, _ in blocks], entry.number
        shown = " ".join(line for column in columns for kind, line in column if kind == "text")
        assert "…" not in shown and shown.split() == " ".join(
            " ".join(metrics.wrap(text, width, size)) for _, text in blocks).split()
        for column in columns:
            assert sum(size * 1.3 + sum(line_room(line, size, size * 1.3))
                       for _, line in column) <= room + 1e-6, entry.number
        assert size == pages.NOTE_SIZES[0], entry.number


def test_a_table_never_leaves_its_last_row_alone_on_a_page():
    """Whatever the number of rows, a table that continues on another page takes at least two
    rows there (the claims table's last row stood alone on a page), and no row is lost."""
    metrics = report.Metrics()
    broke = 0
    for count in range(20, 90):
        rows = [(f"row {k}", "a cell") for k in range(count)]
        items = report.table_items(metrics, ("name", "value"), rows, [1, 1])
        pages = report.paginate(items)
        bodies = [[item for item, _ in page if item.head is not None] for page in pages]
        assert sum(len(b) for b in bodies) == count
        if len(pages) > 1:
            broke += 1
            assert len(bodies[-1]) >= 2, (count, [len(b) for b in bodies])
    assert broke       # some of these tables do continue on a second page


def test_a_figure_image_links_to_its_full_size():
    """On a phone a figure's PNG is shrunk to the page; it is a link to its own figure, which
    the style sheet then shows at full size in a container that scrolls sideways (no second
    copy of the image in the page)."""
    from glidecli.report.html import CSS, _figure_html

    section = _figure_html(report.figure_entry(load_spec(), 2, dpi=30))
    found = re.search(r'<figure id="(fig02-image)"><a href="#(fig02-image)"[^>]*>(<img [^>]*>)</a>',
                      section)
    assert found and found.group(1) == found.group(2), section[:400]
    assert section.count("<img ") == 1
    assert "figure:target img{max-width:none}" in CSS and "figure:target{overflow-x:auto}" in CSS


def test_commands_are_monospace_in_both_formats():
    """The developer notes' commands and file names: <code> in the HTML, monospace mathtext
    words in the PDF, the same words in both (report.content.CODE_WORDS)."""
    from glidecli.report.content import DEVELOPER_NOTES, code_mathtext
    from glidecli.report.html import _code_words

    html_words = [w for note in DEVELOPER_NOTES
                  for w in re.findall(r"<code>(.*?)</code>", _code_words(note))]
    pdf_words = [w.replace("\\ ", " ").replace("\u2010", "-").replace("\\_", "_")
                 for note in DEVELOPER_NOTES
                 for w in re.findall(r"\$\\mathtt\{(.*?)\}\$", code_mathtext(note))]
    assert html_words == pdf_words and "glidecli simulate --map" in pdf_words
    assert {"glidecli verify", "docs/CSV.md", "report.html"} <= set(pdf_words)


# --------------------------------------------------------------------------- column names
COLUMN_PROSE = "the climb is climb_over_vacuum; eta_low, K_L and u_max stay symbols"


def test_a_column_name_is_code_in_every_format_and_a_symbol_is_not():
    """report.notation's column-name token (issue 31): a CSV column named in prose is
    monospace mathtext in the PDF, <code> in the HTML (the report's and the docs site's),
    itself in plain text; a symbol with a subscript stays notation."""
    notation = report.notation
    for name in ("gamma_star_deg", "u_over_sqrt2C", "climb_over_vacuum", "eta2_vacuum",
                 "xi_exact", "xi_total_eq94", "h_ft", "alpha_n_max_over_u1sq"):
        text = f"the column {name}, Eq. (99)"
        assert notation.html(text) == f"the column <code>{name}</code>, Eq. (99)"
        assert notation.mathtext(text) == (r"the column $\mathtt{" + name.replace("_", r"\_")
                                           + "}$, Eq. (99)")
        assert notation.plain(text) == text
    for path in ("/tmp/run_1/small_spec0/small.yaml", "my_cases/dive_test.yaml"):
        assert "<code>" not in notation.html(f"the spec {path}"), path   # a path is prose
    for symbol in ("eta_low", "K_L", "u_max", "alpha_n", "V_circ", "C_D0", "t_s", "E_max"):
        assert "<code>" not in notation.html(f"so {symbol} = 1"), symbol
        assert "<math>" in notation.html(f"so {symbol} = 1"), symbol


def _fonts_of_glyphs(pdf):
    """[(text, font name)] of each piece of text pypdf extracts from the first page of
    ``pdf`` (bytes), in drawing order."""
    import io

    from pypdf import PdfReader

    pieces = []

    def visit(text, cm, tm, font, size):
        if text.strip() and font is not None:
            pieces.append((text, str(font.get("/BaseFont", ""))))

    PdfReader(io.BytesIO(pdf)).pages[0].extract_text(visitor_text=visit)
    return pieces


def test_a_column_name_is_drawn_in_a_monospace_font_on_a_pdf_page():
    """The PDF page draws the column name's glyphs, and only them, in DejaVu Sans Mono (the
    text a reader copies is the name)."""
    pieces = _fonts_of_glyphs(_page_pdf(report.notation.mathtext(COLUMN_PROSE), shared=False))
    mono = "".join(t for t, font in pieces if "Mono" in font)
    other = "".join(t for t, font in pieces if "Mono" not in font)
    assert mono.replace(" ", "") == "climb_over_vacuum", pieces
    assert "climb is" in other and "stay symbols" in other and "_" not in other, pieces


@pytest.mark.slow
def test_the_reports_name_a_column_in_monospace(full):
    """Fig. 11's notes name its CSV columns: <code> in report.html, the name whole in the
    PDF's text; the docs site's page of Fig. 24 sets the columns its equations name as
    <code> too."""
    import sys

    data, out = full[:2]
    shipped = (out / "report.html").read_text(encoding="utf-8")
    assert "<code>climb_over_vacuum</code>" in shipped and "<code>eta2_vacuum</code>" in shipped
    assert any("climb_over_vacuum" in page for page in _pdf_pages(out))
    sys.path.insert(0, str(pathlib.Path(__file__).resolve().parent.parent / "scripts"))
    try:
        import make_site
    finally:
        sys.path.pop(0)
    page = make_site.figure_page(24, load_spec().figures[24], "")
    assert "<code>xi_total_eq94</code>" in page and "<code>xi_total_exact</code>" in page


def _map_page_boxes(plan, index):
    """(the map's box, [(text, box)] of the page's own texts) of PDF page ``index`` drawn as
    report.pdf draws it, in points from the page's lower left: the map's box the union of its
    panels, colour bar and legend with their labels."""
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.transforms import Bbox

    from glidecli.report.pdf import pages
    from glidecli.report.pdf.layout import Metrics

    figure, _ = pages._draw_page(plan, index, Metrics())
    FigureCanvasAgg(figure)
    renderer = figure.canvas.get_renderer()
    (sub,) = figure.subfigs
    parts = [a.get_tightbbox(renderer) for a in sub.axes] + [
        legend.get_window_extent(renderer) for legend in sub.legends]
    return Bbox.union(parts), [(t.get_text(), t.get_window_extent(renderer))
                               for t in figure.texts if t.get_text().strip()]


@pytest.mark.slow
def test_each_map_is_introduced_by_what_its_cells_are(full):
    """Both validity maps (issue 31's rule for the figures beyond the report): in the HTML the
    paragraph that says what the map is stands right after the section's heading, before its
    figure; on the PDF page it stands under the title, above the map (the statements below
    it), and no text of the page overlaps the map's panels, colour bar or legend.  The
    second-order map's paragraph says what a cell's colour is (typeset: log10 as a formula),
    its contours and its dots."""
    from glidecli.simulation.second_order import contour_labels

    data, out = full
    shipped = (out / "report.html").read_text(encoding="utf-8")
    plan = pdf_plan_of(data)
    maps = ((report.VALIDITY_TITLE, "validity", report.validity_intro()),
            (report.SECOND_ORDER_TITLE, "second-order",
             report.second_order_intro(data.second_order.cells)))
    for title, anchor, intro in maps:
        section = shipped[shipped.index(f'<section id="{anchor}">'):]
        assert section.startswith(f'<section id="{anchor}"><h2>{html.escape(title)}</h2>\n'
                                  f"<p>{report.notation.html(intro)}</p>\n<figure>"), title
        box, texts = _map_page_boxes(plan, plan.targets[("table", title)])
        for text, where in texts:
            assert where.y0 >= box.y1 or where.y1 <= box.y0, (title, text)    # no overlap
        above = [t for t, where in texts if where.y0 >= box.y1]
        below = [t for t, where in texts if where.y1 <= box.y0]
        assert title in above and any(t.startswith("Beyond the report: how far") for t in above)
        assert "•" in below and not any(t.startswith("Beyond the report") for t in below)
        assert any(t.startswith("Data: ") for t in below)
    words = report.notation.plain(report.second_order_intro(data.second_order.cells))
    assert "A cell’s colour is the log10 of |second order / spherical − 1|" in words
    assert all(f"{t} (" in words for t in contour_labels()) and "a dot marks a cell" in words
    assert "<msub><mi>log</mi><mn>10</mn></msub>" in report.notation.html(
        report.second_order_intro(data.second_order.cells))
