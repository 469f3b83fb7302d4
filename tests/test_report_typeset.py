"""The report typeset (issue 22): each caption once per figure page, no ASCII pseudo-notation
in the PDF's text or the HTML's (``sqrt(``, ``eta_low``, ``kg/m^3``, ``|gamma1|``,
``V1/V_circ``, ``[1]``), the HTML no wider than a 390 px phone in headless Chromium, and the
validity map's entry-angle axis labelled in degrees.

The session's two report builds (conftest ``full`` and ``small``), no build of its own."""
import html
import re

import pytest
from helpers import ASCII_FORMS, pdf_texts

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
    plan = report.pdf_plan(data)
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
    plan = report.pdf_plan(data)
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


# --------------------------------------------------------------------------- mathtext parses
def _page_pdf(formula, shared):
    """One report page drawing ``formula`` (9 pt text), as PDF bytes (fixed metadata)."""
    import io

    from matplotlib.figure import Figure

    from glidecli.report.pdf.layout import PAGE_SIZE, _text
    from glidecli.writers.mathtext import share_mathtext

    page = Figure(figsize=PAGE_SIZE, dpi=72)
    if shared:
        share_mathtext(page)
    _text(page, 100, 100, formula, 9)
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
