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
    """Each PDF page has a renderer of its own; the pages lend theirs the process's mathtext
    parser (glidecli.writers.mathtext.share_mathtext), so a formula drawn on two pages is parsed
    once, not twice, and drawn to the same bytes as matplotlib draws it unshared."""
    import uuid

    from matplotlib import _mathtext

    parses = []
    real = _mathtext.Parser.parse
    monkeypatch.setattr(_mathtext.Parser, "parse",
                        lambda self, s, *args: parses.append(s) or real(self, s, *args))
    # a formula no other test draws (a parse kept from before would hide a second one)
    formula = rf"see $\gamma^{{*}}_{{\mathrm{{{uuid.uuid4().hex[:8]}}}}}=\sqrt{{2/E}}$ here"
    shared = [_page_pdf(formula, shared=True) for _ in range(2)]
    assert parses.count(formula) == 1, parses
    parses.clear()
    alone = [_page_pdf(formula, shared=False) for _ in range(2)]
    assert parses.count(formula) == 2, parses            # matplotlib alone: once per page
    assert shared == alone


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
