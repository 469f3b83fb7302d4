"""The pictures of ``glidecli simulate``: no legend covers what is drawn (helpers'
legend_overlaps, on every shipped example and every panel), every title and label typeset as
the figures are (mathtext, no code notation), the english altitude read right, and the jet
transport example on the equilibrium glide of Eqs. (49)-(50), held to an integration of its
own."""
from __future__ import annotations

import math
import re

import numpy as np
import pytest
from helpers import ASCII_FORMS, EXAMPLES, legend_overlaps

DPI = 120           # glidecli simulate's default: the PNG that ships is the one inspected
_DRAWN: dict = {}


def drawn(path):
    """(case, runs, prediction, Figure) of an example as `glidecli simulate` draws its PNG
    (the figure kept, after a draw, for the inspection): each example simulated once."""
    if path not in _DRAWN:
        import matplotlib

        from glidecli.simulation.batch import prediction_of
        from glidecli.simulation.case import load_case
        from glidecli.simulation.output import SIMULATE_RC, simulation_figure
        from glidecli.simulation.run import simulate_case

        case = load_case(str(path))
        runs = simulate_case(case)
        pred = prediction_of(case)
        with matplotlib.rc_context(SIMULATE_RC):
            figure = simulation_figure(case, runs, pred, DPI)
        _DRAWN[path] = case, runs, pred, figure
    return _DRAWN[path]


IDS = [e.stem for e in EXAMPLES]
# every example's picture, as the session's `glidecli simulate examples/*.yaml` drew it
# (conftest ``examples_at_once``): in make test, not in make test-fast; the three examples
# that the other tests draw here (capsule, jet transport, lunar return) stay fast
slow = pytest.mark.slow


@pytest.fixture(scope="module")
def shipped(examples_at_once):
    """{example path: (case, runs, prediction, Figure)}: the Figure that the session's
    `glidecli simulate examples/*.yaml` saved as CASE.png (at its default dpi, DPI), kept
    after its savefig (conftest ``examples_at_once``): the very picture that run wrote, not
    one drawn again for the inspection."""
    import glidecli

    result, _ = examples_at_once
    assert result.exit_code == 0, result.output
    assert DPI == glidecli.SIMULATE_DPI
    drawings = examples_at_once.drawings
    assert list(drawings) == EXAMPLES
    assert all(figure.dpi == DPI for *_, figure in drawings.values())
    return drawings


# --------------------------------------------------------------------------- the legend
def _figure_with_legend(xs, ys, loc, marker=""):
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure

    fig = Figure(figsize=(4, 3), dpi=100)
    FigureCanvasAgg(fig)
    ax = fig.subplots()
    ax.plot(xs, ys, marker, label="data")
    ax.plot([0, 1], [0, 0], label="floor")
    ax.legend(loc=loc)
    return fig, ax


def test_the_overlap_check_sees_points_segments_markers_and_texts():
    """legend_overlaps finds a point under a legend, a segment crossing it with no point
    inside (a sharp peak sampled on both sides), a lone marker at its edge, and a text
    under a figure legend; it finds nothing where the legend is clear of everything."""
    fig, _ = _figure_with_legend([0.0, 0.5, 1.0], [1.0, 0.5, 1.0], "center", "o")
    found = legend_overlaps(fig)
    assert any("1 of the 3 points of 'data'" in f for f in found), found
    # a straight line through the legend's box, its two points far outside
    fig, ax = _figure_with_legend([0.0, 1.0], [0.0, 1.0], "center")
    found = legend_overlaps(fig)
    assert any("0 of the 2 points of 'data', and a segment" in f for f in found), found
    # one marker, centred just outside the legend's box: its drawn half covers the frame
    fig, ax = _figure_with_legend([0.0, 1.0], [0.0, 1.0], "upper left", "o")
    ax.get_lines()[0].set_linestyle("none")
    renderer = fig.canvas.get_renderer()
    fig.canvas.draw()
    box = ax.get_legend().get_window_extent(renderer)
    edge = ax.transData.inverted().transform([[box.x1 + 2.0, box.y0 + 0.5 * box.height]])[0]
    ax.plot([edge[0]], [edge[1]], "o", ms=8, label="peak")
    ax.set_xlim(ax.get_xlim())
    ax.set_ylim(ax.get_ylim())
    assert any("'peak'" in f for f in legend_overlaps(fig))
    # a figure legend over a text
    fig, ax = _figure_with_legend([0.0, 1.0], [1.0, 1.0], "center")
    ax.get_legend().remove()
    ax.text(0.5, 0.5, "downrange", transform=ax.transAxes, ha="center", va="center")
    fig.legend(loc="center")
    assert any("'downrange'" in f for f in legend_overlaps(fig))
    # outside the axes, clear of everything
    fig, ax = _figure_with_legend([0.0, 1.0], [0.0, 1.0], "upper left")
    ax.get_legend().remove()
    fig.subplots_adjust(right=0.6)
    ax.legend(loc="upper left", bbox_to_anchor=(1.02, 1.0))
    assert legend_overlaps(fig) == []


@slow
@pytest.mark.parametrize("example", EXAMPLES, ids=IDS)
def test_no_legend_covers_a_plotted_point(shipped, example):
    """No legend of the simulate figure covers a line's point or segment, a marker (the
    peaks, the closed form's x), a text or another legend, on any panel; the figure's legend
    lies within the image."""
    figure = shipped[example][3]
    assert legend_overlaps(figure) == []
    page = figure.bbox
    for legend in figure.legends:                   # and it is on the page, whole
        box = legend.get_window_extent(figure.canvas.get_renderer())
        assert page.x0 <= box.x0 and box.x1 <= page.x1 and page.y0 <= box.y0, box


@slow
@pytest.mark.parametrize("example", EXAMPLES, ids=IDS)
def test_every_marker_is_named_once(shipped, example):
    """Each labelled artist of every panel is in the legend, and the legend names each once
    (a label drawn on several panels is one entry)."""
    figure = shipped[example][3]
    labels = {ln.get_label() for ax in figure.axes for ln in (*ax.get_lines(), *ax.collections)
              if not ln.get_label().startswith("_")}
    legends = list(figure.legends) + [ax.get_legend() for ax in figure.axes
                                      if ax.get_legend() is not None]
    entries = [t.get_text() for lg in legends for t in lg.get_texts()]
    assert len(entries) == len(set(entries)), entries
    assert labels == set(entries)


# --------------------------------------------------------------------------- the text
def _texts(figure):
    from matplotlib.text import Text

    return [t for t in figure.findobj(Text) if t.get_visible() and t.get_text().strip()]


def _outside_math(text):
    return re.sub(r"(?<!\\)\$.*?(?<!\\)\$", " ", text)


@slow
@pytest.mark.parametrize("example", EXAMPLES, ids=IDS)
def test_titles_and_labels_are_typeset(shipped, example):
    """Titles, axis labels and legend entries of the simulate figure: mathtext that parses,
    no code notation outside it (``_``, ``^``, gamma, sqrt(, helpers.ASCII_FORMS), the
    case's own name (the user's text, drawn as it is) aside."""
    from matplotlib.mathtext import MathTextParser

    case, _, _, figure = shipped[example]
    parser = MathTextParser("path")
    texts = [t.get_text() for t in _texts(figure)]
    title = [t for t in texts if t.startswith(case.name + ":")]
    assert len(title) == 1, texts
    for text in texts:
        if text.count("$") - text.count(r"\$") >= 2:
            parser.parse(text, dpi=72)                     # raises if it is broken
        plain = _outside_math(text[len(case.name):] if text in title else text)
        for form in ("_", "^", "gamma", "sqrt(", *ASCII_FORMS):
            assert not re.search(re.escape(form) if len(form) < 6 else form, plain), (
                f"{example.stem}: {form!r} outside mathtext in {text!r}")
    # what the reader is told is typeset: the areal mass, the entry's symbols, g0
    joined = " ".join(texts)
    for tex in (r"$m/(C_{D}\,S)$ = ", r"$\gamma_{1}$ = ", r"$h_{1}$ = ", r"$V_{1}$ = ",
                r"$m\,g_{0}$"):
        assert tex in joined, (tex, texts)


def test_heating_panel_typesets_the_nose_radius_and_the_flux_unit():
    case, _, _, figure = drawn(next(e for e in EXAMPLES if e.stem == "lunar_return"))
    texts = [t.get_text() for t in _texts(figure)]
    assert any(r"($R_{n}$ = 4.69 m)" in t for t in texts), texts
    assert any(r"$\mathrm{W}/\mathrm{cm}^{2}$" in t for t in texts), texts


def test_the_english_altitude_is_read_right():
    """The jet transport's title says h1 = 40,000 ft: the case file's value in its own unit
    (not the axis's thousands of feet written after it: "40 1000 ft")."""
    import yaml

    path = next(e for e in EXAMPLES if e.stem == "jet_transport")
    feet = yaml.safe_load(path.read_text())["entry"]["altitude"]
    case, _, _, figure = drawn(path)
    title = figure._suptitle.get_text()
    assert f"$h_{{1}}$ = {feet:,.0f} ft" in title, title
    assert "1000 ft" not in title
    assert case.units.name == "english" and feet == 40000


@pytest.mark.parametrize("units,altitude,speed,said", [
    ("english", 400262, 36089, "$V_{1}$ = 36,089 ft/s, $\\gamma_{1}$ = \u22126.5\u00b0, "
                               "$h_{1}$ = 400,262 ft"),
    ("english", 1500.5, 150, "$h_{1}$ = 1,500.5 ft"),
    ("SI", 122000, 11000.5, "$V_{1}$ = 11,000.5 m/s, $\\gamma_{1}$ = \u22126.5\u00b0, "
                            "$h_{1}$ = 122 km"),
])
def test_the_title_writes_the_entry_as_the_case_file_gives_it(units, altitude, speed, said):
    """The entry's numbers in the title, whole to the foot (no 4.0026e+05 ft), thousands
    grouped, a true minus: as the case file gives them."""
    from glidecli.simulation.case import case_from_tree
    from glidecli.simulation.output import _title

    english = units == "english"
    radius, g0 = (20902231, 32.174) if english else (6371000, 9.80665)
    tree = {"name": "t", "units": units, "planet": {"model": "both", "radius": radius, "g0": g0},
            "atmosphere": {"model": "exponential", "rho0": 0.0023769 if english else 1.225,
                           "scale_height": 23622 if english else 7200},
            "vehicle": {"ballistic_coefficient": 2 if english else 300},
            "entry": {"altitude": altitude, "speed": speed, "flight_path_angle_deg": -6.5}}
    assert said in _title(case_from_tree(tree, "<case>", "t", line=None))


# --------------------------------------------------------------------------- jet transport
def _glide_entry(tree):
    """(V1 [ft/s], gamma1 [rad]) of the equilibrium glide of Eqs. (49)-(50) at the case's
    entry altitude, from the case file's own numbers: lift equals weight, K_L u^2 sigma = 1,
    and gamma = -(1/E) 2 / (2 + u^2) with u = V / sqrt(lambda g)."""
    rho0, H = tree["atmosphere"]["rho0"], tree["atmosphere"]["scale_height"]
    g, ws = tree["planet"]["g0"], tree["vehicle"]["wing_loading"]
    cl, cd = tree["vehicle"]["cl"], tree["vehicle"]["cd"]
    rho = rho0 * math.exp(-tree["entry"]["altitude"] / H)
    V = math.sqrt(2.0 * ws / (rho * cl))
    u2 = V * V / (H * g)
    return V, -(1.0 / (cl / cd)) * 2.0 / (2.0 + u2)


def _flat_glide(tree, V1, gamma1):
    """The flat-Earth glide integrated here, apart from glidecli (solve_ivp, rtol 1e-11):
    dV/dt = -D/m - g sin gamma, V dgamma/dt = L/m - g cos gamma, dh/dt = V sin gamma, in the
    case's exponential atmosphere, to the ground; (t, V, h, load factor)."""
    from scipy.integrate import solve_ivp

    rho0, H = tree["atmosphere"]["rho0"], tree["atmosphere"]["scale_height"]
    g, ws = tree["planet"]["g0"], tree["vehicle"]["wing_loading"]
    cl, cd = tree["vehicle"]["cl"], tree["vehicle"]["cd"]

    def rhs(t, y):
        V, gam, h = y
        q_over_m = 0.5 * rho0 * math.exp(-h / H) * V * V * g / ws     # q S / m
        return [-q_over_m * cd - g * math.sin(gam), (q_over_m * cl - g * math.cos(gam)) / V,
                V * math.sin(gam)]

    def ground(t, y):
        return y[2]

    ground.terminal, ground.direction = True, -1
    sol = solve_ivp(rhs, (0.0, 5000.0), [V1, gamma1, tree["entry"]["altitude"]],
                    method="DOP853", rtol=1e-11, atol=1e-9, events=ground, dense_output=True)

    def load(t):
        """|aerodynamic force| / (m g0) = q sqrt(C_L^2 + C_D^2) / (W/S) at the times t."""
        V, _, h = sol.sol(t)
        return 0.5 * rho0 * np.exp(-h / H) * V * V * math.hypot(cl, cd) / ws

    return sol.t[-1], load


def test_jet_transport_starts_on_the_equilibrium_glide_of_eq_50():
    """examples/jet_transport.yaml enters on the glide of Eqs. (49)-(50) (speed and angle to
    the case file's rounding), so it glides without a phugoid: an integration of its own holds
    the load factor within 0.2% of lift = weight (sqrt(1 + E^2)/E) from 40,000 ft to the
    ground, where the former entry (gamma1 = -1/E, -2.88 deg) swung by 1.8%; and no
    transient of glidecli's run is called the peak."""
    import yaml

    path = next(e for e in EXAMPLES if e.stem == "jet_transport")
    tree = yaml.safe_load(path.read_text())
    V_eq, gamma_eq = _glide_entry(tree)
    entry = tree["entry"]
    assert entry["speed"] == pytest.approx(V_eq, abs=0.05)
    assert math.radians(entry["flight_path_angle_deg"]) == pytest.approx(gamma_eq, abs=1e-5)
    E = tree["vehicle"]["cl"] / tree["vehicle"]["cd"]
    on_glide = math.sqrt(1.0 + E * E) / E
    entry_gamma = math.radians(entry["flight_path_angle_deg"])
    t_end, load = _flat_glide(tree, entry["speed"], entry_gamma)
    grid = np.linspace(0.0, t_end, 20001)
    assert np.max(np.abs(load(grid) / on_glide - 1.0)) < 2e-3
    t_before, before = _flat_glide(tree, entry["speed"], -1.0 / E)      # the former entry
    assert np.max(np.abs(before(np.linspace(0.0, t_before, 20001)) / on_glide - 1.0)) > 1.5e-2
    case, runs, _, figure = drawn(path)
    flat = runs["flat"]
    # glidecli's flat run is this integration (its load factor, its time to the ground), to
    # 1e-7: its tolerance (atol 1e-9 on gamma, 0.038 rad) is 3e-8 of the angle
    assert flat.end["t"] == pytest.approx(t_end, rel=1e-7)
    assert flat.load == pytest.approx(load(flat.t), rel=1e-7)
    assert flat.peak_kind == "entry" and flat.peak["load"] == pytest.approx(load(0.0), rel=1e-12)
    legends = [*figure.legends, *(ax.get_legend() for ax in figure.axes if ax.get_legend())]
    labels = [tx.get_text() for lg in legends for tx in lg.get_texts()]
    assert not any(re.search(r"\bpeak\b", lab) and "flat" in lab for lab in labels), labels


def test_a_label_drawn_in_two_styles_is_one_entry_showing_both():
    """A closed form with a peak altitude but no time is an x on the path panels and a line
    on the load panel: one legend entry, its handle both symbols (HandlerTuple)."""
    import copy

    import matplotlib

    from glidecli.simulation.output import CLOSED_FORM_LABELS, SIMULATE_RC, simulation_figure

    case, runs, pred, _ = drawn(next(e for e in EXAMPLES if e.stem == "capsule"))
    pred = copy.deepcopy(pred)
    pred.values["t_peak"] = math.nan
    with matplotlib.rc_context(SIMULATE_RC):
        figure = simulation_figure(case, runs, pred, DPI)
        assert legend_overlaps(figure) == []
    (legend,) = figure.legends
    label = CLOSED_FORM_LABELS[pred.section]
    texts = [t.get_text() for t in legend.get_texts()]
    assert texts.count(label) == 1
    marks = [ln for ax in figure.axes for ln in ax.get_lines() if ln.get_label() == label]
    assert {(ln.get_marker(), ln.get_linestyle()) for ln in marks} == {("x", "None"),
                                                                         ("None", ":")}
    from matplotlib.lines import Line2D

    drawn_in_legend = {(ln.get_marker(), ln.get_linestyle()) for ln in legend.findobj(Line2D)
                       if ln.get_color() in ("k", "black", (0.0, 0.0, 0.0, 1.0))}
    assert {("x", "None"), ("None", ":")} <= drawn_in_legend, drawn_in_legend


def test_the_case_name_is_drawn_as_written():
    """The name is the user's text: dollar signs, underscores and backslashes in it are
    drawn as written, not read as mathtext (the rest of the title is)."""
    import matplotlib
    import yaml

    from glidecli.api import simulate
    from glidecli.simulation.output import SIMULATE_RC, simulation_figure

    path = next(e for e in EXAMPLES if e.stem == "homogeneous_zero_lift")
    tree = yaml.safe_load(path.read_text())
    tree["name"] = r"store_$2$ \alpha"
    sim = simulate(tree)
    with matplotlib.rc_context(SIMULATE_RC):
        figure = simulation_figure(sim.case, sim.runs, sim.prediction, DPI)
        figure.canvas.draw()
    title = figure._suptitle
    assert title.get_text().startswith(r"store_\$2\$ \alpha:  $m/(C_{D}\,S)$")
    from matplotlib.mathtext import MathTextParser

    parsed = MathTextParser("path").parse(title.get_text(), dpi=72)
    drawn_chars = "".join(chr(glyph[2]) for glyph in parsed.glyphs)   # (font, size, code, x, y)
    assert drawn_chars.startswith("store_$2$ \\alpha:  m/(CDS) = 666.7 kg/m2"), drawn_chars
    assert "entry V1 = 150 m/s, \u03b31 = 0\u00b0, h1 = 1.5 km" in drawn_chars, drawn_chars
