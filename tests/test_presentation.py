"""What a reader sees: every drawn text is typeset (mathtext that parses, no raw underscore, no
hyphen-minus before a digit), no legend covers a plotted point, and every secondary (physical)
scale maps its ticks back onto the primary axis exactly."""
import re

import numpy as np
import pytest

from glidecli.spec import load_spec

SPEC = load_spec()
NUMBERS = list(SPEC.figures)
# every figure drawn and inspected (conftest ``rendered``, ~9 CPU-s): not for make test-fast
pytestmark = pytest.mark.slow


@pytest.fixture(scope="module")
def drawn(rendered):
    """{N: (FigureSpec, FigureResult, matplotlib Figure)} for every figure: the Figure that
    glidecli's Renderer drew and saved as figNN.svg (conftest ``rendered``)."""
    return {n: (d.spec, d.result, d.figure) for n, d in rendered.items()}


def test_the_inspected_figures_are_the_written_ones(rendered):
    """The kept Figures gave the bytes that `glidecli fig N --format svg --dpi 72` writes (the
    Renderer's reused Figure)."""
    from glidecli.options import RunOptions
    from glidecli.pipeline import render_figure

    for n in (NUMBERS[0], NUMBERS[-1]):
        files = render_figure(SPEC, n, RunOptions(formats=("svg",), dpi=72)).files
        assert rendered[n].svg.encode("utf-8") == files[f"fig{n:02d}.svg"], n


def test_vector_images_parse_each_formula_once_per_process(figure, monkeypatch):
    """An SVG or PDF figure lends its renderer the process's one mathtext parser
    (glidecli.writers.mathtext): a figure drawn again, as SVG or as PDF, parses none of its
    formulas again (matplotlib alone parses each string up to three times per image), and
    the bytes are those of a renderer with a parser of its own."""
    from matplotlib import _mathtext

    from glidecli.writers.plot import Renderer

    fig, result = figure(2)
    renderer = Renderer()
    first = renderer.render(fig, result, "svg", 72)
    parses = []
    real = _mathtext.Parser.parse
    monkeypatch.setattr(_mathtext.Parser, "parse",
                        lambda self, s, *args: parses.append(s) or real(self, s, *args))
    assert renderer.render(fig, result, "svg", 72) == first
    renderer.render(fig, result, "pdf", 72)
    assert parses == []
    import glidecli.writers.plot as plot

    monkeypatch.setattr(plot, "share_mathtext", lambda figure: None)
    assert renderer.render(fig, result, "svg", 72) == first
    assert len(parses) >= 3          # matplotlib alone: its formulas parsed again


def test_png_images_parse_each_formula_once_per_process(figure, monkeypatch):
    """Where Agg parses mathtext to glyph positions, as the vector renderers do (matplotlib
    3.11 and newer), a PNG lends its Agg renderer the process's one parser too: a figure drawn
    again by a new Renderer (a new canvas, a new Agg renderer) parses none of its formulas
    again, and the bytes are those of a renderer with a parser of its own.  (matplotlib 3.10's
    Agg parses to a raster of its own, which is left as it is: the same bytes either way.)"""
    from matplotlib import _mathtext
    from matplotlib.backends.backend_agg import RendererAgg

    import glidecli.writers.plot as plot

    fig, result = figure(2)
    first = plot.Renderer().render(fig, result, "png", 100)
    parses = []
    real = _mathtext.Parser.parse
    monkeypatch.setattr(_mathtext.Parser, "parse",
                        lambda self, s, *args: parses.append(s) or real(self, s, *args))
    assert plot.Renderer().render(fig, result, "png", 100) == first
    glyphs = getattr(RendererAgg(8, 8, 72).mathtext_parser, "_output_type", None) == "vector"
    assert (parses == []) is glyphs, parses
    _own_parsers(monkeypatch)
    parses.clear()
    assert plot.Renderer().render(fig, result, "png", 100) == first
    assert parses                    # matplotlib alone: its formulas parsed again


def _own_parsers(monkeypatch):
    """Every renderer keeps matplotlib's own parser (nothing lends it the process's)."""
    import glidecli.writers.mathtext as mathtext
    import glidecli.writers.plot as plot

    for module in (mathtext, plot):
        monkeypatch.setattr(module, "lend_parser", lambda renderer: None)


@pytest.mark.parametrize("fmt", ["png", "svg", "pdf"])
def test_a_picture_is_the_same_with_the_shared_parser_or_matplotlibs_own(fmt, monkeypatch):
    """writers.plot.image_bytes (simulate's, montecarlo's and the maps' pictures, the
    report's PNGs) with the process's parser gives the bytes of matplotlib's own parse, even
    when the shared parser has just parsed the same formulas at another size and dpi."""
    import glidecli.writers.plot as plot

    def picture(size, dpi):
        figure = plot.new_figure(dpi, (3.0, 2.0))
        figure.text(0.05, 0.5, r"entry at $\gamma_1 = -\sqrt{2}\,\bar{u}^{2}$ deg, $E = 0.3$",
                    fontsize=size)
        return plot.image_bytes(figure, fmt, dpi)

    picture(11, 72)
    shared = picture(9, 100)
    _own_parsers(monkeypatch)
    assert picture(9, 100) == shared
    assert picture(11, 100) != shared


def test_a_parse_is_keyed_by_the_hinting_factor_of_the_fonts():
    """A parse depends on text.hinting_factor (the fonts' horizontal hinting) beside the
    mathtext settings: the shared parser's key (math_setting) changes with it."""
    import warnings

    import matplotlib

    from glidecli.writers.mathtext import math_setting

    if "text.hinting_factor" not in matplotlib.rcParams:      # gone (matplotlib 3.13)
        pytest.skip("this matplotlib has no text.hinting_factor")
    here = math_setting()
    with warnings.catch_warnings():         # (deprecated in 3.11: glidecli never sets it)
        warnings.simplefilter("ignore", matplotlib.MatplotlibDeprecationWarning)
        with matplotlib.rc_context({"text.hinting_factor": 1}):
            assert math_setting() != here
    assert math_setting() == here


def _texts(figure):
    from matplotlib.text import Text

    return [t for t in figure.findobj(Text) if t.get_visible() and t.get_text().strip()]


def _outside_math(text):
    """``text`` with its $...$ segments removed."""
    return re.sub(r"\$[^$]*\$", "", text)


# the mathtext strings that matplotlib's own parser (not glidecli's shared one) parsed in
# this module: a label that several figures draw (an axis, a legend entry) is parsed once
_PARSED = set()


@pytest.mark.parametrize("n", [6, 10, 14])      # a twin axis; secondary and inset; log-log
def test_drawn_texts_are_findobj_texts_but_the_empty_tick_labels(figure, n):
    """glidecli.writers.svgtext.drawn_texts, which the '=' spacing and the SVG labels walk before
    drawing: every Text of ``findobj(Text)`` that is not a tick's, in findobj's order (the
    SVG's text-label-N ids are numbered in it), and the tick labels it leaves out are empty
    then (nothing to respace or to label)."""
    from matplotlib.axis import Tick
    from matplotlib.text import Text

    from glidecli.writers.plot import draw, style
    from glidecli.writers.svgtext import drawn_texts

    drawing = draw(*figure(n), dpi=72)
    with style():
        mine = drawn_texts(drawing)
        ticks = [t for tick in drawing.findobj(Tick) for t in tick.get_children()
                 if isinstance(t, Text)]
        tick_ids = {id(t) for t in ticks}
        theirs = [t for t in drawing.findobj(Text) if id(t) not in tick_ids]
    assert ticks and all(t.get_text() == "" for t in ticks)
    assert [id(t) for t in mine] == [id(t) for t in theirs]
    assert any("\n" in t.get_text() or "$" in t.get_text() for t in mine)


@pytest.mark.parametrize("n", NUMBERS)
def test_every_text_is_typeset(drawn, n):
    from matplotlib.mathtext import MathTextParser

    parser = MathTextParser("path")
    _, _, figure = drawn[n]
    for artist in _texts(figure):
        text = artist.get_text()
        if text.count("$") >= 2 and text not in _PARSED:
            parser.parse(text, dpi=72)                      # raises if it is broken
            _PARSED.add(text)
        plain = _outside_math(text)
        assert "_" not in plain, f"fig {n}: raw underscore in {text!r}"
        assert not re.search(r"(^|[\s(=])-\d", plain), f"fig {n}: hyphen-minus in {text!r}"
        assert "sqrt(" not in plain, f"fig {n}: untypeset root in {text!r}"


@pytest.mark.parametrize("n", NUMBERS)
def test_no_legend_covers_a_plotted_point(drawn, n):
    """helpers.legend_overlaps: no legend covers a point or a segment of a curve, a mark, a
    span, a text or another legend (the simulate figure is held to the same check)."""
    from helpers import legend_overlaps

    _, _, figure = drawn[n]
    assert legend_overlaps(figure) == [], f"fig {n}"


@pytest.mark.parametrize("n", NUMBERS)
def test_a_single_curve_has_no_legend(drawn, n):
    _, result, figure = drawn[n]
    labelled = [c for c in result.curves if c.label]
    if len(labelled) <= 1 and "legend_loc" not in SPEC.figures[n].plot:
        assert all(ax.get_legend() is None for ax in figure.axes), f"fig {n}"


@pytest.mark.parametrize("n", NUMBERS)
def test_secondary_scales_map_back_exactly(drawn, n):
    _, result, figure = drawn[n]
    main = figure.axes[0]
    for extra in result.secondary:
        sec = [a for a in main.child_axes if getattr(a, "_orientation", None)
               in (("x", "top", "bottom") if extra.side == "x" else ("y", "right", "left"))]
        assert sec, f"fig {n}: secondary {extra.side} axis not drawn"
        lo, hi = main.get_xlim() if extra.side == "x" else main.get_ylim()
        for value in np.linspace(lo, hi, 5):
            physical = extra.forward(value)
            assert extra.inverse(physical) == pytest.approx(value, rel=1e-12, abs=1e-12)
        # each tick of the drawn secondary axis sits where its value maps on the primary axis
        axis = sec[0].xaxis if extra.side == "x" else sec[0].yaxis
        ticks = [t for t in axis.get_majorticklocs() if np.isfinite(t)]
        assert ticks, f"fig {n}: no ticks on the secondary axis"
        for tick in ticks:
            assert extra.forward(extra.inverse(tick)) == pytest.approx(tick, rel=1e-12, abs=1e-9)


def test_pdf_and_svg_keep_their_text_in_truetype(subset_vectors, tmp_path):
    """Figure PDFs embed TrueType (Type0/CIDFontType2, no Type 3) and their text can be
    extracted; SVGs keep text as <text> elements (svg.fonttype none).  Fig. 31 as `glidecli fig`
    writes it (conftest ``subset_vectors``: mathtext labels, a secondary scale, a legend)."""
    from pypdf import PdfReader

    (tmp_path / "fig31.pdf").write_bytes(subset_vectors["fig31.pdf"])
    reader = PdfReader(tmp_path / "fig31.pdf")
    fonts = {}
    for page in reader.pages:
        for ref in page["/Resources"].get("/Font", {}).values():
            font = ref.get_object()
            fonts[font["/BaseFont"]] = font["/Subtype"]
            if font["/Subtype"] == "/Type0":
                descendant = font["/DescendantFonts"][0].get_object()
                assert descendant["/Subtype"] == "/CIDFontType2", font["/BaseFont"]
    assert fonts and "/Type3" not in fonts.values(), fonts
    assert "entrance angle" in reader.pages[0].extract_text()
    svg = subset_vectors["fig31.svg"].decode("utf-8")
    assert svg.count("<text") > 20 and "Total acceleration at the lowest point" in svg


def test_fig16_alpha_max_label_stands_off_the_peak_markers(drawn):
    """The label of the deceleration maxima (Fig. 16) stands at least 20 points off every
    marker at the peak (each C's maximum, the light body's cross: it ended 8 points from them,
    read as one of their labels) and touches no inset."""
    _, result, figure = drawn[16]
    figure.canvas.draw()
    ax = figure.axes[0]
    (label,) = [t for t in ax.texts if t.get_text().startswith(r"$\alpha_{\max}$")]
    box = label.get_window_extent().expanded(1.0, 1.0)
    peaks = [(m.x, m.y) for m in result.marks if m.y > 0.3]
    assert len(peaks) >= 3
    clear = 20 * figure.dpi / 72
    for x, y in peaks:
        px, py = ax.transData.transform((x, y))
        dx = max(box.x0 - px, 0.0, px - box.x1)
        dy = max(box.y0 - py, 0.0, py - box.y1)
        assert (dx * dx + dy * dy) ** 0.5 >= clear, (x, y, dx, dy)
    for inset in figure.axes[1:]:
        assert not box.overlaps(inset.get_window_extent()), "the label touches the inset"
