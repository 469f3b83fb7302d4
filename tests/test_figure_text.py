"""What a figure says, and how: each states its defining parameters in its drawn text, in the
report's language (no tool words, no erratum numbers, no command names); its tick labels share
one size, no spine is drawn twice, and its SVG holds every plain-language label as a string a
machine can find (grep, a screen reader), with a generic family after every font.

Every figure is drawn once for the session (conftest ``rendered``: SVG, in-process, through
glidecli's Renderer); the texts are read from that same drawn Figure."""
from __future__ import annotations

import html
import re
import xml.etree.ElementTree as ET

import pytest

from glidecli.results import display_number
from glidecli.spec import load_spec

SPEC = load_spec()
NUMBERS = list(SPEC.figures)


def _axes_tree(figure):
    """Every Axes of ``figure``: the main ones, twins, secondary axes and insets."""
    todo, seen = list(figure.axes), []
    while todo:
        ax = todo.pop(0)
        if ax not in seen:
            seen.append(ax)
            todo.extend(ax.child_axes)
    return seen


def _tick_labels(figure):
    """The visible, non-empty tick labels of every axis of ``figure``."""
    labels = []
    for ax in _axes_tree(figure):
        for axis in (ax.xaxis, ax.yaxis):
            if not axis.get_visible():
                continue
            for tick in axis.get_major_ticks() + axis.get_minor_ticks():
                for label in (tick.label1, tick.label2):
                    if label.get_visible() and label.get_text().strip():
                        labels.append(label)
    return labels


def _read(figure):
    """What the tests need of a drawn Figure (kept as drawn: conftest ``rendered``)."""
    from matplotlib.text import Text

    from glidecli.writers.svgtext import plain_text

    ticks = _tick_labels(figure)
    tick_ids = {id(t) for t in ticks}
    texts = [t.get_text() for t in figure.findobj(Text)
             if t.get_visible() and t.get_text().strip() and id(t) not in tick_ids]
    spines = []
    for ax in _axes_tree(figure):
        for side, spine in ax.spines.items():
            if spine.get_visible():       # the line itself, in pixels (not its ticks)
                xy = spine.get_transform().transform(spine.get_path().vertices)
                spines.append((side, *(round(float(v)) for v in (*xy.min(axis=0),
                                                                  *xy.max(axis=0)))))
    return {"texts": texts, "plain": [plain_text(t) for t in texts],
            "tick_sizes": sorted({round(t.get_fontsize(), 3) for t in ticks}),
            "tick_texts": [t.get_text() for t in ticks], "spines": spines}


# every figure drawn once for the session (~9 CPU-s): the tests that read it are slow
slow = pytest.mark.slow


@pytest.fixture(scope="module")
def read_back(rendered):
    """{N: (what _read finds in the drawn Figure, the SVG text)} for every figure, from the
    session's drawing of each (conftest ``rendered``: SVG at 72 dpi, the Figure kept)."""
    return {n: (_read(d.figure), d.svg) for n, d in rendered.items()}


def _drawn(read_back, n):
    """Every drawn text of figure ``n`` (tick labels aside) in plain language, one string."""
    return " | ".join(read_back[n][0]["plain"])


# --------------------------------------------------------------------------- what is stated
def _p(n, key):
    """A parameter of figure ``n`` as the figures write it (validated: defaults filled in)."""
    from glidecli.pipeline import prepared

    return display_number(getattr(prepared(SPEC, n)[0].params, key))


def _stated():
    """{figure: [plain-language strings its drawn text must contain]}: the parameters that
    define what it shows, which the axes and the legend alone do not say."""
    kb_sigma = ["ballistic factor K_B = -2K_D/sin γ", "relative density σ = e^-h/λ"]
    table = {
        1: ["horizontal start at u_1 has C = 1/u_1^2", "C = 4 (u_1 = 0.5)",
            "terminal speed"],
        3: ["equal scales", "units of V_R^2/g"],
        4: ["units of V_R^2/g"],
        6: [f"V_1 = {_p(6, 'V1_ft_s')} ft/s", f"V_2 = {_p(6, 'V2_ft_s')} ft/s",
            f"W/S = {_p(6, 'wing_loading_lb_ft2')} lb/ft^2",
            f"C_D = {_p(6, 'CD0')} + {_p(6, 'K')} C_L^2", "(left)", "(right)"],
        7: ["start on the ground", "Eq. (49)"],
        8: ["γ → -1/E"],
        11: [f"K_D = {_p(11, 'K_D')}"],
        12: kb_sigma, 13: kb_sigma, 16: kb_sigma + ["the peak magnified"],
        19: kb_sigma + ["light body, Eqs. (84)–(85)"],
        20: ["velocity V (ft/s) for an entry at V_1 = 19,007 ft/s", "velocity loss 1 - u/√(2C)"],
        22: ["vertical exaggeration 10×", f"K_L = {_p(22, 'K_L')}",
             f"η_1 = {_p(22, 'eta1')}"],
        23: ["vertical exaggeration 5×", f"γ_1 = {_p(23, 'gamma1_deg')}°",
             f"η_1 = {_p(23, 'eta1')}"],
        25: ["bound |γ^*| = |γ_1|", "Eq. (99)"],
        28: ["inset: 20°", "α_max (g) at V_1 = 26,000 ft/s"],
    }
    for n in (26, 27, 28):
        table.setdefault(n, []).append("the report's Eq. (98) with u_1^2 for u_1")
    for n in (29, 30, 31):
        table.setdefault(n, []).append("the report's Eq. (100) with u_1^2 for u_1")
    return table


STATED = _stated()


@slow
@pytest.mark.parametrize("n", sorted(STATED))
def test_each_figure_states_its_defining_parameters(read_back, n):
    drawn = _drawn(read_back, n)
    missing = [s for s in STATED[n] if s not in drawn]
    assert not missing, f"fig {n} does not state {missing}; it draws: {drawn}"


# Tool words: the report's sidebars and the docs name commands, checks and errata; a figure
# speaks the report's language.
TOOL_WORDS = re.compile(r"\bverif|\bvalidation\b|\bE\d+\b|\bglidecli\b|--[a-z]|\bspec\b"
                        r"|\bCSV\b|\bgrid\b|\b(?:claims|simulate|columns)\b", re.IGNORECASE)


@slow
@pytest.mark.parametrize("n", NUMBERS)
def test_no_tool_words_on_a_figure(read_back, n):
    found = [t for t in read_back[n][0]["plain"] if TOOL_WORDS.search(t)]
    assert not found, f"fig {n}: {found}"


def _ascii_notation(text):
    """helpers.ASCII_FORMS found in the text of ``text`` that is not mathtext (a formula
    ``$...$`` is typeset: its ``^2`` is a superscript in every format)."""
    from helpers import ASCII_FORMS

    plain = re.sub(r"(?<!\\)\$.*?(?<!\\)\$", " ", text)
    return [m.group() for form in ASCII_FORMS for m in re.finditer(form, plain)]


@slow
@pytest.mark.parametrize("n", NUMBERS)
def test_no_ascii_notation_on_a_figure(read_back, n):
    """What a reader sees of each figure (labels, legend, notes, marks, ticks) has no ASCII
    pseudo-notation: the figure's part of the report's typesetting (test_report_typeset reads
    the PDF pages of helpers.REFERENCED's plots; this reads every figure)."""
    seen = read_back[n][0]
    found = {t: _ascii_notation(t) for t in seen["texts"] + seen["tick_texts"]
             if _ascii_notation(t)}
    assert not found, f"fig {n}: {found}"


def test_the_ascii_notation_pattern_skips_mathtext_only():
    assert _ascii_notation("speed ratio u1^2 at gamma1 -> 0") == ["^2", "gamma1", "u1^", "->"]
    assert _ascii_notation(r"$u_1^2$ at $\gamma_1 \to 0$, 5 $ \$ 2") == []


def test_the_tool_word_pattern_catches_what_the_figures_used_to_say():
    for old in ("verify: V_R = 300 ft/s", "(validation u_1 = 22, Eq. 79)",
                "K_L σ_1 dropped (corrected per E25)", "Dashed (--overlay): full Eqs. (45)"):
        assert TOOL_WORDS.search(old), old
    assert not TOOL_WORDS.search("E = 0.5, E_max = 19.9, Eq. (75), the report's Eq. (98)")


# --------------------------------------------------------------------------- typography
@slow
@pytest.mark.parametrize("n", NUMBERS)
def test_all_tick_labels_share_one_font_size(read_back, n):
    sizes = read_back[n][0]["tick_sizes"]
    assert len(sizes) == 1, f"fig {n}: tick labels in sizes {sizes}"


@slow
@pytest.mark.parametrize("n", NUMBERS)
def test_no_spine_is_drawn_twice(read_back, n):
    """A twin or secondary axis draws the spine of its side; the main axes' is hidden there
    (one line, not two antialiased over each other)."""
    spines = read_back[n][0]["spines"]
    doubled = {s for s in spines if spines.count(s) > 1}
    assert not doubled, f"fig {n}: spines drawn twice: {sorted(doubled)}"


@slow
@pytest.mark.parametrize("n", NUMBERS)
def test_one_number_format(read_back, n):
    """Thousands grouped in every drawn number (23,200 ft), tick labels included."""
    seen = read_back[n][0]
    ungrouped = [t for t in seen["texts"] + seen["tick_texts"]
                 if re.search(r"(?<![\d.,^{])\d{4,}(?![\d}])", re.sub(r"Eq[s]?\. \(?\d+", "", t))]
    assert not ungrouped, f"fig {n}: {ungrouped}"


# --------------------------------------------------------------------------- SVG text
def _readable_strings(svg):
    """The strings of an SVG as a machine reads them: each <text> element's text, and each
    group's aria-label."""
    root = ET.fromstring(svg)
    strings = []
    for element in root.iter():
        tag = element.tag.rsplit("}", 1)[-1]
        if tag == "text":
            strings.append("".join(element.itertext()))
        if "aria-label" in element.attrib:
            strings.append(element.attrib["aria-label"])
    return strings


@slow
@pytest.mark.parametrize("n", NUMBERS)
def test_every_label_is_a_plain_string_in_the_svg(read_back, n):
    """Axis labels, title, legend entries, notes, marks and annotations: each text artist's
    plain-language string is one string of the SVG, in reading order (not one <tspan> per
    glyph), and a labelled group is named once."""
    seen, svg = read_back[n]
    strings = _readable_strings(svg)
    missing = [p for p in seen["plain"] if p not in strings]
    assert not missing, f"fig {n}: not found as strings in the SVG: {missing}"
    from collections import Counter

    from glidecli.writers.svgtext import plain_text

    named = Counter(html.unescape(label) for label in re.findall(r'aria-label="([^"]*)"', svg))
    needing = Counter(plain_text(t) for t in seen["texts"] if "$" in t or "\n" in t)
    assert named == needing, f"fig {n}: {named - needing} {needing - named}"


@slow
@pytest.mark.parametrize("n", NUMBERS)
def test_every_font_has_a_generic_fallback(read_back, n):
    families = re.findall(r"font-family: ([^;\"]+)", read_back[n][1])
    assert families
    bare = sorted({f for f in families
                   if f.split(",")[-1].strip() not in ("sans-serif", "serif", "monospace")})
    assert not bare, f"fig {n}: fonts without a generic family: {bare}"


@slow
def test_grep_finds_a_mathtext_label(read_back):
    """The issue's example: "velocity u = V/V_R" (Fig. 1's y label) can be found in the SVG."""
    assert "velocity u = V/V_R" in read_back[1][1]


def test_plain_text_reads_mathtext_in_order():
    from glidecli.writers.svgtext import plain_text

    assert plain_text("velocity $u = V/V_R$") == "velocity u = V/V_R"
    assert plain_text(r"$\gamma \to {-1/E}$ rad") == "γ → -1/E rad"
    assert plain_text(r"$u_{\max}/\sqrt{2C}$ (Eq. 71)") == "u_max/√(2C) (Eq. 71)"
    assert plain_text("minimum speed,\n$u = \\sqrt{-\\sin\\gamma}$") == \
        "minimum speed, u = √(-sin γ)"
    assert plain_text(r"$\alpha$ = deceleration/($g\,|\sin\gamma|$)") == \
        "α = deceleration/(g |sin γ|)"


# --------------------------------------------------------------------------- mathtext spacing
@slow
@pytest.mark.parametrize("n", NUMBERS)
def test_a_minus_after_an_arrow_is_unary(read_back, n):
    r"""After \to or \rightarrow mathtext spaces a '-' as a binary operator ("γ → − 1/E"):
    write it in a group, {-1/E}."""
    bad = [t for t in read_back[n][0]["texts"] if re.search(r"\\(?:to|rightarrow)\s*-", t)]
    assert not bad, f"fig {n}: {bad}"


# --------------------------------------------------------------------------- sizing
def test_a_fixed_aspect_figure_is_sized_to_its_axes_but_a_subfigure_keeps_its_size():
    """Figs. 3 and 22: a Figure of its own is as wide as its axes need (no empty canvas); a
    SubFigure (a page of the report) cannot be resized and keeps the room it was given."""
    from matplotlib.figure import Figure

    from glidecli.pipeline import compute
    from glidecli.writers.plot import FIGSIZE, draw

    widths = {}
    for n in (3, 22):
        fig, result = compute(SPEC, n)
        widths[n] = draw(fig, result, dpi=72).get_size_inches()[0]
        page = Figure(figsize=(8.27, 11.69), dpi=72)
        sub = page.add_subfigure(page.add_gridspec(2, 1)[1])
        draw(fig, result, dpi=72, figure=sub)
        assert tuple(page.get_size_inches()) == (8.27, 11.69)
    assert widths[3] < 0.75 * FIGSIZE[0] and widths[22] != FIGSIZE[0]


def test_grouped_tick_labels_group_the_integer_part_only():
    """Thousands are grouped in a tick label's integer part; the digits after its point stay
    as matplotlib wrote them (an axis from 0 to 0.002 once read 0.25 for 0.00025)."""
    from glidecli.writers.plot import _grouped_formatter

    def labels(values):
        formatter = _grouped_formatter()
        formatter.create_dummy_axis()
        formatter.axis.set_view_interval(min(values), max(values))
        formatter.set_locs(values)
        return [formatter(v) for v in values]

    assert labels([0.0, 0.00025, 0.0005]) == ["0.00000", "0.00025", "0.00050"]
    assert labels([0.0, 10000.0, 20000.0]) == ["0", "10,000", "20,000"]
    assert labels([1000.5, 1001.0, 1001.5]) == ["1,000.5", "1,001.0", "1,001.5"]


def test_display_number_groups_what_it_prints():
    """One number format for every drawn text: %g digits, thousands grouped in the integer
    part as printed (999.9999999 prints as 1,000), a true minus, and infinity and NaN as
    words (a hand-made grouping once failed on infinity and missed the rounded 1,000)."""
    assert [display_number(v) for v in (23200.0, -1234.5, 0.5, 1e20, -0.00025)] == [
        "23,200", "\u22121,234.5", "0.5", "1e+20", "\u22120.00025"]
    assert display_number(999.9999999) == "1,000" and display_number(999.99, 3) == "1e+03"
    assert [display_number(v) for v in (float("inf"), -float("inf"), float("nan"))] == [
        "inf", "\u2212inf", "nan"]


def test_a_signed_zero_is_printed_0():
    """-0.0 (an angle's sign of 0, a product with a negative) is printed 0, not "−0" or
    "0.0", by every number renderer: the drawn texts', the computed texts' lists and family
    values, the verification table's cells, and the report's notation (issue 31)."""
    from glidecli.results import family_text, number_list
    from glidecli.writers import notation
    from glidecli.writers.verify_table import rows

    assert display_number(-0.0) == "0" and display_number(-0.0, 3) == "0"
    assert number_list([-0.0, -5.0]) == "0, -5"
    from glidecli.pipeline import prepared

    fig = prepared(SPEC, 22)[0]                  # the family gamma1_deg
    assert family_text(fig, -0.0) == "gamma1 = 0 deg"
    from glidecli.results import Check

    cells = rows([Check(22, "c", "q", -0.0, -0.0)])[0]
    assert cells[3:5] == ("0", "0"), cells
    for source in ("x = -0.0", "x = −0.00", "-0.0"):
        assert notation.plain(source).endswith(" 0") or notation.plain(source) == "0", source
        assert "0.0" not in notation.mathtext(source) and "−0" not in notation.html(source)
    assert notation.plain("x = -0.5, y = -2.5e-05") == "x = −0.5, y = −2.5 × 10⁻⁵"


@pytest.mark.parametrize("n", [6, 16])
def test_a_note_drawn_on_an_axes_keeps_its_paragraphs(n):
    """draw_on_axes (a notebook's subplot) puts the note under the title as draw does: each of
    its paragraphs starts a line of its own."""
    from matplotlib.figure import Figure

    from glidecli.pipeline import compute
    from glidecli.writers.plot import draw_on_axes, text_equals

    fig, result = compute(SPEC, n)
    note = " ".join(t for t in (fig.plot.get("note", ""), result.note) if t)
    paragraphs = [text_equals(p.strip()) for p in note.split("\n") if p.strip()]
    assert len(paragraphs) == 2
    ax = Figure().add_subplot()
    lines = draw_on_axes(fig, result, ax).get_title().split("\n")
    for paragraph in paragraphs:
        first = paragraph.split()[:3]
        assert any(line.split()[:3] == first for line in lines), (paragraph, lines)


# --------------------------------------------------------------------------- notes and picture
# A line style a text names, as matplotlib reports the drawn line's (Line2D.get_linestyle).
STYLE_WORDS = {"solid": "-", "dotted": ":", "dashed": "--", "dot-dash": "-.", "dash-dot": "-."}


def _line_styles(figure):
    """The line styles of the data lines of every Axes of ``figure`` (insets included)."""
    return {line.get_linestyle() for ax in _axes_tree(figure) for line in ax.lines
            if line.get_visible() and len(line.get_xdata())} - {"None", "none", ""}


@slow
@pytest.mark.parametrize("n", NUMBERS)
def test_a_note_describes_only_what_its_picture_shows(rendered, n):
    """The figure's texts (the spec's equations and notes, which the report prints beside the
    plot, its computed notes and what it draws) name a line style only where a line of that
    style is drawn, as `glidecli fig N` draws it (without --overlay); "solid" only where
    another style is drawn beside it; nothing is described "where drawn"."""
    drawing = rendered[n]
    spec = drawing.spec
    texts = [str(spec.notes), str(spec.equations), *(drawing.result.notes or []),
             *_read(drawing.figure)["texts"]]
    text = " ".join(" ".join(texts).split())
    styles = _line_styles(drawing.figure)
    assert "where drawn" not in text.lower(), text
    for word, style in STYLE_WORDS.items():
        if re.search(rf"\b{word}\b", text, re.I):
            assert style in styles, (word, sorted(styles))
            if word == "solid":
                assert len(styles) > 1, (word, sorted(styles))   # every line is solid


# --------------------------------------------------------------------------- equation references
BARE_REFERENCE = re.compile(r"\bEqs?\.(?![ \u00a0]\(\d)")   # "Eq. 68", not "Eq. (68)"


def test_the_bare_reference_pattern_catches_what_the_figures_used_to_say():
    for old in ("(Eq. 81)", "light body (Eqs. 84–85)", "Eq.68"):
        assert BARE_REFERENCE.search(old), old
    for new in ("Eq. (81)", "Eqs. (84)–(85)", "Eqs. (69), (73)", "Eq. (35-2)"):
        assert not BARE_REFERENCE.search(new), new


@slow
@pytest.mark.parametrize("n", NUMBERS)
def test_one_style_of_equation_reference_in_the_svg(read_back, n):
    """Every equation a figure cites in its SVG's text (each <text> and each labelled group's
    string: axis labels, legend, notes, marks, annotations) is written "Eq. (n)" or
    "Eqs. (n)–(m)", never "Eq. n", and nowhere in parentheses inside parentheses alone."""
    strings = _readable_strings(read_back[n][1])
    bare = [s for s in strings if BARE_REFERENCE.search(s)]
    assert not bare, f"fig {n}: {bare}"
    nested = [s for s in strings if re.search(r"\(Eqs?\. \([^()]*\)\)", s)]
    assert not nested, f"fig {n}: {nested}"


@slow
@pytest.mark.parametrize("n", NUMBERS)
def test_the_note_keeps_clear_of_the_x_label(rendered, n):
    """The note under the axes starts at least 4 pt below the lowest x label (Figs. 7-11 and
    20 touched it or ran into it)."""
    figure = rendered[n].figure
    notes = [t for t in figure.texts if t.get_text().strip() and t.get_position()[1] < 0.05]
    if not notes:
        return
    scale = 72.0 / figure.dpi                     # display units to points
    top = max(t.get_window_extent().y1 for t in notes) * scale
    labels = [ax.xaxis.label for ax in _axes_tree(figure)
              if ax.xaxis.label.get_text().strip() and ax.get_position().y0 < 0.3]
    bottom = min(label.get_window_extent().y0 for label in labels) * scale
    assert bottom - top >= 4.0, (n, bottom - top)


@slow
def test_an_inset_draws_a_curve_in_the_main_plots_colour(rendered):
    """Fig. 16's inset magnifies the peak: its light-body curve (dotted) has the colour of the
    main plot's light-body curve, not a colour of its own."""
    from matplotlib.colors import to_hex

    figure = rendered[16].figure
    main, *insets = _axes_tree(figure)
    dotted = {ax: {to_hex(line.get_color()) for line in ax.lines
                   if line.get_linestyle() == ":" and len(line.get_xdata())}
              for ax in (main, *insets)}
    inset = next(ax for ax in insets if dotted[ax])
    assert dotted[main] and dotted[inset] == dotted[main], dotted


# --------------------------------------------------------------------------- one "=", one footnote
# The house style of the figures' drawn text (issue 31: most figures already wrote it so):
# "=" is text between spaced words, "$K_L$ = 0.1", never inside a formula, where mathtext
# spaces it tighter ("K_L=0.1" beside "K_L = 0.1"), and so is "≈"; the footnote under the
# axes is one list of phrases separated by "; ", with no full stop at its end and no
# sentence inside it.
UNSPACED_EQUALS = re.compile(r"(?<![ <>!=])[=≈]|[=≈](?![ =])|  [=≈]|[=≈]  ")
ABBREVIATIONS = ("Eq", "Eqs", "Sec", "Secs", "Fig", "Figs", "e.g", "i.e", "cf")


def _svg_formulas(svg):
    """The mathtext formulas ``$...$`` of an SVG: matplotlib writes the source of every
    mathtext text it draws as a comment before its glyphs."""
    sources = [html.unescape(c) for c in re.findall(r"<!-- (.*?) -->", svg, flags=re.S)]
    return [p for s in sources for i, p in enumerate(re.split(r"(?<!\\)\$", s)) if i % 2]


def _sentence_breaks(text):
    """The full stops of ``text`` followed by a space that do not end an abbreviation."""
    return [m.start() for m in re.finditer(r"\.(?= )", text)
            if not text[:m.start()].endswith(ABBREVIATIONS)]


def test_the_equals_pattern_catches_what_the_figures_used_to_say():
    for old in ("K_L=0.1", "K_L =0.1", "K_L= 0.1", "K_L  = 0.1", "C≈u_1^2/2"):
        assert UNSPACED_EQUALS.search(old), old
    for new in ("K_L = 0.1", "α ≤ 1, x == y", "u = V/V_R, V_R = √(2W/(C_Dρ S))"):
        assert not UNSPACED_EQUALS.search(new), new
    svg = "<g><!-- velocity $u = V/V_R$ --><text>x</text><!-- $C$ = 100 --></g>"
    assert _svg_formulas(svg) == ["u = V/V_R", "C"]
    assert _sentence_breaks("Eq. (95) is 8.9% above Eq. (93) at K_L = 10. η_1 = 10") == [43]
    assert _sentence_breaks("α, Eq. (72); Sec. 5.3; Figs. 26–30") == []


@slow
@pytest.mark.parametrize("n", NUMBERS)
def test_one_spacing_of_equals_in_the_svg(read_back, n):
    """Every "=" and "≈" of a figure's SVG text (each <text> and labelled group: labels,
    legend, notes, marks, annotations) stands between one space on each side, and none is
    drawn inside a formula (the SVG's comment of each mathtext text is its source)."""
    seen, svg = read_back[n]
    unspaced = [s for s in _readable_strings(svg)      # (not a formula's glyphs, one a line)
                if "\n" not in s and UNSPACED_EQUALS.search(s)]
    assert not unspaced, f"fig {n}: {unspaced}"
    in_math = [f for f in _svg_formulas(svg) if "=" in f or re.search(r"\\approx|≈", f)]
    assert not in_math, f"fig {n}: '=' or '≈' drawn inside formulas {in_math}"


def _footnote(rendered, n):
    """(the footnote's plain string as drawn, its paragraphs as the spec and the builder wrote
    them) of figure ``n``, or None: the note under the axes."""
    from glidecli.writers.svgtext import plain_text

    drawing = rendered[n]
    notes = [t for t in drawing.figure.texts if t.get_text().strip()
             and t.get_position()[1] < 0.05]
    if not notes:
        return None
    paragraphs = [plain_text(p) for t in (drawing.spec.plot.get("note", ""), drawing.result.note)
                  for p in (t or "").split("\n") if p.strip()]
    return plain_text(notes[0].get_text()), paragraphs


@slow
@pytest.mark.parametrize("n", NUMBERS)
def test_one_punctuation_of_the_footnote_in_the_svg(read_back, rendered, n):
    """The footnote (found in the SVG's strings) is phrases separated by "; ": it ends with
    no full stop (nor a separator), holds no sentence break ("10. η_1"; "Eq. (72)" is an
    abbreviation), and each of its paragraphs (the spec's note, the builder's lines) is
    joined to the next by "; ", never by a bare line break ("864 ft/s ballistic factor")."""
    found = _footnote(rendered, n)
    if found is None:
        return
    drawn, paragraphs = found
    assert drawn in _readable_strings(read_back[n][1]), (n, drawn)
    assert drawn[-1] not in ".;,:", f"fig {n}: the footnote ends with {drawn[-1]!r}: {drawn}"
    breaks = _sentence_breaks(drawn)
    assert not breaks, f"fig {n}: a sentence ends inside the footnote: {drawn}"
    for before, after in zip(paragraphs, paragraphs[1:]):
        joint = drawn[drawn.index(after[:12]) - 2:drawn.index(after[:12])]
        assert joint == "; ", f"fig {n}: {before!r} runs into {after!r}: {drawn}"
