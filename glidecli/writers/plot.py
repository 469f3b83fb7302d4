"""Figures as images through matplotlib's Agg canvas, deterministically (no timestamps, no
version metadata, fixed SVG ids): the same inputs give byte-identical files.

No pyplot and no global matplotlib state: figures are ``matplotlib.figure.Figure`` objects
drawn by an explicit :class:`Renderer`, and the style (:data:`RC`) is applied in an
``rc_context`` around drawing and saving only, one thread at a time (:func:`rc_style`), so
that callers of the Python API in threads find matplotlib's rcParams as they left them.
"""
from __future__ import annotations

import contextlib
import io
import math
import textwrap
import threading
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any

import matplotlib
from matplotlib.axes import Axes
from matplotlib.backends.backend_agg import FigureCanvasAgg, RendererAgg
from matplotlib.figure import Figure

from .. import FIGURE_DPI, NOTEBOOK_DPI
from .mathtext import lend_parser, share_mathtext
from .svgtext import drawn_texts, label_texts, readable_svg

if TYPE_CHECKING:
    from matplotlib.typing import RcKeyType

LINESTYLES = {"solid": "-", "dotted": ":", "dashdot": "-.", "dashed": "--"}
METADATA = {
    "png": {"Software": None},
    "svg": {"Date": None, "Creator": None},
    "pdf": {"CreationDate": None, "ModDate": None, "Producer": None, "Creator": None},
}
FORMATS = tuple(METADATA)
# zlib level 1: a PNG 5% larger, encoded in half the time (a fifth of the time of a figure).
SAVE_KW = {"png": {"pil_kwargs": {"compress_level": 1}}}
# Embedded TrueType in PDF (fonttype 42: text stays selectable, no Type 3), text as text in SVG.
RC: dict[RcKeyType, Any] = {
    "svg.hashsalt": "glidecli", "font.size": 9, "axes.titlesize": 9.5, "legend.fontsize": 8,
    "path.simplify": False, "pdf.fonttype": 42, "ps.fonttype": 42, "svg.fonttype": "none",
    "axes.unicode_minus": True,
    # one size for every tick label: decades and minor labels of a log axis, twin, secondary
    # axes and insets alike
    "xtick.labelsize": 8, "ytick.labelsize": 8}
FIGSIZE = (7.0, 5.0)   # inches


_RC_LOCK = threading.RLock()


@contextlib.contextmanager
def rc_style(params):
    """``matplotlib.rc_context(params)``, one thread at a time: rc_context saves and restores
    the whole of rcParams, so two threads that overlap restore each other's copies and leave
    glidecli's style behind in the caller's process (matplotlib's drawing is not thread-safe
    in any case).  Re-entrant in one thread."""
    with _RC_LOCK, matplotlib.rc_context(params):
        yield


def style():
    """The context in which glidecli draws and saves its figures (:data:`RC`)."""
    return rc_style(RC)


def new_figure(dpi: float = NOTEBOOK_DPI, figsize: tuple[float, float] = FIGSIZE,
               shown: bool = False) -> Figure:
    """A Figure of glidecli's size (or ``figsize``, inches) on its own Agg canvas (no
    pyplot): the one figure factory of the figures glidecli draws, for files and for the
    Python API alike.  ``shown``: a :class:`ShownFigure`, whose main Axes (:func:`draw`'s)
    are :class:`ShownAxes`, for a notebook to display."""
    figure = (ShownFigure if shown else Figure)(figsize=figsize, dpi=dpi)
    SharedParserCanvas(figure)
    return figure


class SharedParserCanvas(FigureCanvasAgg):
    """matplotlib's Agg canvas, whose renderers parse mathtext with the process's one parser
    (writers.mathtext.lend_parser: the same pixels), from the first text measured: a formula
    is parsed once per process, not once per figure."""

    def get_renderer(self) -> RendererAgg:
        renderer = super().get_renderer()
        lend_parser(renderer)
        return renderer


def png_bytes(figure, dpi=None, tight=False):
    """``figure`` as PNG bytes through its own Agg canvas (no pyplot; no version metadata);
    ``tight``: cropped to what is drawn, as a notebook's inline backend saves it."""
    buffer = io.BytesIO()
    figure.savefig(buffer, format="png", dpi=dpi or figure.dpi, metadata=METADATA["png"],
                   **({"bbox_inches": "tight"} if tight else {}))
    return buffer.getvalue()


def image_bytes(figure: Figure, fmt: str = "png", dpi: float = FIGURE_DPI) -> bytes:
    """A figure glidecli drew for a file (not one the caller keeps) as ``fmt`` bytes, with
    no version metadata; its formulas parsed by the process's one parser (share_mathtext:
    the same bytes)."""
    buffer = io.BytesIO()
    share_mathtext(figure)
    figure.savefig(buffer, format=fmt, dpi=dpi, metadata=METADATA[fmt])
    return buffer.getvalue()


class ShownFigure(Figure):
    """A Figure that shows itself in a notebook (Jupyter calls ``_repr_png_``): the API's
    figures display without pyplot and without an inline backend."""

    def _repr_png_(self):
        return png_bytes(self, dpi=NOTEBOOK_DPI, tight=True)


class ShownAxes(Axes):
    """An Axes that shows its Figure in a notebook, as :class:`ShownFigure` does: the
    return value of ``FigureData.plot()`` at the end of a cell is the figure."""

    def _repr_png_(self):
        return png_bytes(self.figure, dpi=NOTEBOOK_DPI, tight=True)


def draw(fig_spec, result, dpi=NOTEBOOK_DPI, figure=None, title=True):
    """A matplotlib Figure for a FigureResult; titles, labels and scales from the spec.
    ``dpi`` should be the output's: the layout pass then shares the text caches of savefig.
    ``figure``: a Figure (or a SubFigure, of a report page) to clear and draw into, instead
    of a new one.  ``title`` False: no "Fig. N. caption" above the axes, and no room kept
    for it (the report prints the caption below, typeset)."""
    with style():
        return _draw(fig_spec, result, dpi, figure, title)


# Layout (figure fractions).  Fixed margins instead of tight_layout(): the layout pass would
# draw every tick label an extra time (a third of the rendering).  The legend sits outside the
# axes, on the right, so it never covers data, whatever the curves do.
LEFT, BOTTOM, NOTE_LINE = 0.105, 0.095, 0.034
NOTE_GAP_PT = 6.5                # the note's first line below the x label: at least 4 pt clear
NOTE_HEIGHT = 0.035 + NOTE_GAP_PT / 72 / FIGSIZE[1]
RIGHT_PLAIN, RIGHT_WITH_LEGEND, RIGHT_AXIS_ROOM = 0.975, 0.77, 0.075
TITLE_LINE, SECONDARY_X_ROOM = 0.038, 0.085
TITLE_WRAP = 80                  # characters of a title line on a 7 in figure
NOTE_CHAR = 0.056                # inches per character of the note (7.5 pt, math counted as drawn)
WIDTH_RANGE = (4.0, 8.0)          # inches: a figure sized to axes of a fixed aspect


LEGEND_WRAP = 24            # characters of a legend line (mathtext counted as drawn, roughly)
CHAR_WIDTH = 0.0088         # figure fraction per legend character at 8 pt on a 7 in figure
HANDLE_WIDTH = 0.075        # figure fraction of the line sample, its padding and the gap


def _visible_length(text):
    """About how many characters ``text`` takes when drawn (math markup not counted)."""
    import re

    plain = re.sub(r"\\[a-zA-Z]+", "x", text)      # \gamma -> one glyph
    return len(re.sub(r"[${}_^]", "", plain))


def wrap_label(text, width=LEGEND_WRAP):
    """A legend label wrapped at spaces outside $...$ math, to lines of about ``width`` (a
    no-break space joins its two words: "Eqs.\u00a0(84)")."""
    import re

    if _visible_length(text) <= width:
        return text
    words = re.findall(r"(?:\$[^$]*\$|[^ \t\n$])+", text)
    lines, line = [], ""
    for word in words:
        trial = f"{line} {word}" if line else word
        if line and _visible_length(trial) > width:
            lines.append(line)
            line = word
        else:
            line = trial
    lines.append(line)
    return "\n".join(lines)


RELATIONS = {"=": "=", r"\approx": "\u2248"}     # cut out of a formula, drawn as text


def _split_at_relations(math):
    """The parts of one formula's source between its relations (:data:`RELATIONS`) outside
    braces, and the relations, as text: [part, relation, part, ...] (none split where the
    formula uses ``\\left``, whose pair must stay in one formula)."""
    import re

    if r"\left" in math:
        return [math]
    parts, depth, start, k = [], 0, 0, 0
    while k < len(math):
        c = math[k]
        command = re.match(r"\\approx(?![A-Za-z])", math[k:]) if c == "\\" else None
        if depth == 0 and (c == "=" or command):
            parts += [math[start:k], RELATIONS[command.group() if command else "="]]
            k += len(command.group()) if command else 1
            start = k
            continue
        depth += {"{": 1, "}": -1}.get(c, 0)
        k += 2 if c == "\\" else 1
    return parts + [math[start:]]


def text_equals(text):
    """``text`` (mathtext allowed) with every "=" (and "\u2248") drawn as text between one
    space on each side: the figures' one spacing of "=" ("$K_L$ = 0.1", as the legends write
    it).  A relation inside a formula is drawn tighter by mathtext ("$K_L = 0.1$" reads
    "K_L=0.1"), so the formula is cut there: "$u = V/V_R$" -> "$u$ = $V/V_R$" (what a reader
    or grep finds is the same, "u = V/V_R")."""
    import re

    parts = re.split(r"(?<!\\)\$", text)
    if len(parts) % 2 == 0:             # an unpaired dollar: not mathtext, left as it is
        return text
    for k in range(1, len(parts), 2):
        pieces = _split_at_relations(parts[k])
        parts[k] = "".join(f" {p} " if j % 2 else _formula_or_number(p.strip())
                           for j, p in enumerate(pieces))
    text = re.sub(r"[ \t]*(?<![<>!=\\])=(?!=)[ \t]*", " = ", "".join(parts))
    return re.sub(r"[ \t]*\u2248[ \t]*", " \u2248 ", text)


def _formula_or_number(piece):
    """A part of a cut formula: a plain number as text ("0", "\u22121.5"), else a formula."""
    import re

    if re.fullmatch(r"[-\u2212]?\d+(?:\.\d+)?", piece):
        return piece.replace("-", "\u2212")
    return f"${piece}$" if piece else ""


def equals_as_text(figure):
    """Every text drawn on ``figure`` (a Figure, a SubFigure or an Axes: labels, legend,
    notes, marks, annotations, insets) through :func:`text_equals`."""
    for artist in drawn_texts(figure):
        text = artist.get_text()
        if "=" in text or "\\approx" in text or "\u2248" in text:
            artist.set_text(text_equals(text))


def _label_short_log_axes(ax):
    """On a log axis spanning at most three decades, label the minor ticks too (2, 5 of each
    decade): with decade labels alone such an axis cannot be read."""
    import math

    for axis, (lo, hi) in ((ax.xaxis, ax.get_xlim()), (ax.yaxis, ax.get_ylim())):
        if axis.get_scale() == "log" and lo > 0 and hi > 0:
            decades = abs(math.log10(hi / lo))
            if decades <= 3.0:
                _plain_log_labels(axis, decades)


def _plain_log_labels(axis, decades):
    """Plain numbers (20, 0.002) on a log axis's decades and on some of its minor ticks: 2, 3
    and 5 of each decade, or more where the axis spans under 1.5 decades."""
    import math

    from matplotlib.ticker import FuncFormatter

    from ..results import display_number

    keep = ({2, 3, 5} if decades > 1.5 else {2, 3, 4, 5, 6, 8}) | {1}

    def label(value, pos):
        if value <= 0:
            return ""
        mantissa = round(value / 10.0 ** math.floor(math.log10(value) + 1e-9))
        return display_number(value, 6) if mantissa in keep else ""

    axis.set_major_formatter(FuncFormatter(label))
    axis.set_minor_formatter(FuncFormatter(label))
    # a minor tick is shorter than a major one: its label is moved out by the difference, so
    # every label of the axis sits on one line (a decade's label no higher than its neighbours)
    rc = matplotlib.rcParams
    if axis.axis_name == "x":
        pad = rc["xtick.minor.pad"] + rc["xtick.major.size"] - rc["xtick.minor.size"]
    else:
        pad = rc["ytick.minor.pad"] + rc["ytick.major.size"] - rc["ytick.minor.size"]
    axis.set_tick_params(which="minor", pad=pad)


def _grouped_formatter():
    """matplotlib's own tick labels of a linear axis with the thousands grouped (10,000, as
    :func:`~glidecli.results.display_number` writes every other number of the figure)."""
    import re

    from matplotlib.ticker import ScalarFormatter

    class Grouped(ScalarFormatter):
        def __call__(self, x, pos=None):
            text = super().__call__(x, pos)
            # the integer part only: "0.00025" has four digits after its point, not a thousand
            return re.sub(r"(?<![.\d])\d{4,}", lambda m: f"{int(m.group()):,}", text, count=1)

    return Grouped()


def group_thousands(*axes):
    """Grouped thousands on each of ``axes`` (matplotlib Axis objects) that is linear."""
    for axis in axes:
        if axis.get_scale() in ("linear", "function"):     # "function": a secondary axis
            axis.set_major_formatter(_grouped_formatter())


def _few_ticks(axis):
    """At most five intervals on ``axis`` (a matplotlib Axis)."""
    from matplotlib.ticker import MaxNLocator

    axis.set_major_locator(MaxNLocator(nbins=5, steps=[1, 2, 2.5, 5, 10]))


def _spread_long_labels(ax):
    """On a linear x axis reaching 10,000, at most five intervals: "10,000" labels side by
    side would touch."""
    if ax.get_xscale() == "linear" and max(abs(v) for v in ax.get_xlim()) >= 10_000:
        _few_ticks(ax.xaxis)


def _legend_entries(axes):
    """The handles and labels of every labelled line of ``axes`` (the main axes, then the
    twin), as matplotlib's own legend would collect them."""
    handles, labels = [], []
    for a in axes:
        h, lab = a.get_legend_handles_labels()
        handles += h
        labels += lab
    return handles, labels


@dataclass(frozen=True)
class Legend:
    """The legend to draw: its entries (labels wrapped) and the spec's place for it inside the
    axes (``loc``), or None for the default place, outside the axes on the right."""
    handles: tuple
    labels: tuple
    loc: str | None


@dataclass(frozen=True)
class Layout:
    """What shares the figure with the axes, and where the axes sit (figure fractions):
    decided once, from the spec, the result and the legend entries, before the painters that
    need it.  ``legend`` is None when no legend is drawn; ``right_axis``: an axis on the right
    (a twin or a secondary y axis) whose labels need room; ``title`` and ``note``: their lines;
    ``width``: the figure's width in inches (:data:`FIGSIZE`, or sized to axes of a fixed
    aspect)."""
    title: tuple
    note: tuple
    legend: Legend | None
    right_axis: bool
    left: float
    bottom: float
    right: float
    top: float
    width: float = FIGSIZE[0]


def _legend(plot, entries):
    """The :class:`Legend` of legend entries ``entries`` (handles, labels), or None: one is
    drawn for two entries or more, or for one when the spec places it (``legend_loc``)."""
    handles, labels = entries
    if not handles or (len(handles) == 1 and "legend_loc" not in plot):
        return None
    return Legend(tuple(handles), tuple(wrap_label(label) for label in labels),
                  plot.get("legend_loc"))


def _right_margin(legend, right_axis):
    """The right edge of the axes: room for a legend outside the axes (as wide as its longest
    line, at most down to :data:`RIGHT_WITH_LEGEND`) and for the labels of a right axis."""
    right = RIGHT_PLAIN
    if legend is not None and legend.loc is None:
        longest = max((_visible_length(line) for label in legend.labels
                       for line in label.split("\n")), default=0)
        right = min(RIGHT_WITH_LEGEND, 0.985 - HANDLE_WIDTH - CHAR_WIDTH * longest)
    if right_axis:
        right -= RIGHT_AXIS_ROOM
    return right


def _aspect_ratio(aspect):
    """The drawn length of a y unit over that of an x unit: 1 for "equal"."""
    return 1.0 if aspect == "equal" else float(aspect)


def _layout(fig_spec, result, entries, limits=None):
    """The :class:`Layout` of a figure whose legend entries are ``entries`` (handles, labels).

    Fixed margins instead of tight_layout() (see :data:`LEFT`): the bottom makes room for the
    note's lines, the top for the title's lines and a secondary x axis, the right for the
    legend (outside the axes, as wide as its longest line) and for an axis on the right.  The
    margins are kept in inches; a figure of a fixed aspect (``result.aspect``, its data
    ``limits`` ((x0, x1), (y0, y1))) is as wide as its axes then need, so no canvas is left
    empty beside them, and its title and note wrap to that width."""
    plot = fig_spec.plot
    legend = _legend(plot, entries)
    right_axis = (any(c.axis == 1 for c in result.curves)
                  or any(a.side != "x" for a in result.secondary))
    secondary_x = any(a.side == "x" for a in result.secondary)
    left_in = LEFT * FIGSIZE[0]
    right_in = (1.0 - _right_margin(legend, right_axis)) * FIGSIZE[0]
    width = FIGSIZE[0]
    for _ in range(2):            # the title's lines set the axes' height, which sets the width
        scale = width / FIGSIZE[0]
        title = tuple(textwrap.wrap(fig_spec.caption, int(TITLE_WRAP * scale)))
        chars = int((width - left_in - 0.15) / NOTE_CHAR)
        note = _note_lines(plot, result, chars)
        bottom = BOTTOM + (NOTE_HEIGHT + NOTE_LINE * (len(note) - 1) if note else 0.0)
        top = 0.945 - TITLE_LINE * len(title) - (SECONDARY_X_ROOM if secondary_x else 0.0)
        if not result.aspect or limits is None:
            break
        (x0, x1), (y0, y1) = limits
        axes_w = (top - bottom) * FIGSIZE[1] * abs(x1 - x0) / (
            abs(y1 - y0) * _aspect_ratio(result.aspect))
        width = min(max(left_in + axes_w + right_in, WIDTH_RANGE[0]), WIDTH_RANGE[1])
    return Layout(title=title, note=note, legend=legend, right_axis=right_axis,
                  left=left_in / width, bottom=bottom, right=1.0 - right_in / width, top=top,
                  width=width)


def _data_limits(ax, plot):
    """The limits the main axes will have: the spec's, else matplotlib's autoscaled ones
    (the curves are drawn)."""
    return (tuple(plot["xlim"]) if "xlim" in plot else ax.get_xlim(),
            tuple(plot["ylim"]) if "ylim" in plot else ax.get_ylim())


# ------------------------------------------------------------------------------ the painters
# Each paints one kind of thing, in the order _draw calls them: that order is the order in
# which matplotlib draws artists of equal zorder, and the order of the SVG ids, so it is part
# of the output's bytes.

def _paint_axes(figure, result):
    """The main axes, and a twin y axis on the right when a curve is on axis 1: the list of
    y axes a curve's ``axis`` indexes."""
    ax = figure.add_subplot(111, axes_class=ShownAxes if isinstance(figure, ShownFigure)
                            else None)      # a notebook's figure shows itself from its Axes
    axes = [ax]
    if any(c.axis == 1 for c in result.curves):
        axes.append(ax.twinx())
    return axes


def _palette():
    """``colour_of(group)``: the style's colour cycle by family group; black for None (a mark
    that belongs to no family)."""
    colours = matplotlib.rcParams["axes.prop_cycle"].by_key()["color"]

    def colour_of(group):
        return "black" if group is None else colours[group % len(colours)]

    return colour_of


def _paint_spans(ax, spans):
    """The shaded bands, light grey behind everything (zorder 0)."""
    for span in spans:
        if span.axis == "x":
            ax.axvspan(span.lo, span.hi, color="0.88", zorder=0, lw=0)
        else:
            ax.axhspan(span.lo, span.hi, color="0.88", zorder=0, lw=0)


def _paint_curves(axes, curves, colour_of):
    """The curves, each on its y axis: family members in their group's colour, reference
    lines (guides) thin and grey."""
    for curve in curves:
        colour = "0.45" if curve.guide else colour_of(curve.group)
        axes[curve.axis].plot(curve.x, curve.y, LINESTYLES[curve.style], color=colour,
                              lw=1.0 if curve.guide else curve.width, label=curve.label)


def _paint_marks(axes, marks, colour_of):
    """The marked points above the curves (zorder 5; a circle hollow), each with its text."""
    for mark in marks:
        target = axes[mark.axis]
        # not clipped: a mark on the edge of the axes (a sea-level maximum) is whole
        target.plot([mark.x], [mark.y], mark.marker, color=colour_of(mark.group), ms=4.5,
                    mfc="white" if mark.marker == "o" else None, mew=1.2, zorder=5,
                    clip_on=False)
        if mark.text:
            target.annotate(mark.text, (mark.x, mark.y), xytext=mark.offset,
                            textcoords="offset points", fontsize=7.5, ha=mark.align,
                            color=colour_of(mark.group))


def _paint_annotations(ax, annotations):
    """The texts placed in axes coordinates (the names of regions), grey italic."""
    for note in annotations:
        ax.text(note.x, note.y, note.text, transform=ax.transAxes, ha=note.align,
                va="center", fontsize=8, color="0.25", style="italic")


def _paint_span_texts(ax, spans):
    """The texts of the shaded bands: an x band's at the top of the axes, centred on it; a y
    band's in the middle of the axes, centred on it."""
    for span in spans:
        if not span.text:
            continue
        if span.axis == "x":
            ax.text(0.5 * (span.lo + span.hi), 0.97, span.text, transform=ax.get_xaxis_transform(),
                    ha="center", va="top", fontsize=7.5, color="0.3")
        else:
            ax.text(0.5, 0.5 * (span.lo + span.hi), span.text,
                    transform=ax.get_yaxis_transform(), ha="center", va="center",
                    fontsize=7.5, color="0.3")


def _paint_title(figure, number, layout):
    """The title, "Fig. N. caption" above the axes, the caption wrapped at 80 characters.

    An explicit position switches off matplotlib's automatic title placement, which measures
    every tick label of the axes at draw time (15% of the rendering); nothing sits above the
    axes.  The title is centred on the figure (its whole width, whatever the legend and the
    right axis take), at a fixed place: the top margin (:class:`Layout`) makes room for its
    lines."""
    figure.text(0.5, 0.975, f"Fig. {number}. " + "\n".join(layout.title), ha="center",
                va="top", fontsize=matplotlib.rcParams["axes.titlesize"])


def _paint_scales(ax, plot, aspect):
    """The main axes' labels, scales and limits from the spec (x inverted on request), and the
    result's aspect ratio."""
    ax.set_xlabel(plot.get("xlabel", ""))
    ax.set_ylabel(plot.get("ylabel", ""))
    ax.set_xscale(plot.get("xscale", "linear"))
    ax.set_yscale(plot.get("yscale", "linear"))
    if "xlim" in plot:
        ax.set_xlim(*plot["xlim"])
    if "ylim" in plot:
        ax.set_ylim(*plot["ylim"])
    if plot.get("invert_x"):
        ax.invert_xaxis()
    if aspect:
        ax.set_aspect(_aspect_ratio(aspect), adjustable="box")   # shrink the box, keep limits
    group_thousands(ax.xaxis, ax.yaxis)
    _spread_long_labels(ax)


def _paint_twin_scale(axes, plot):
    """The twin (right) y axis's label, scale and limits (y2label, y2scale, y2lim), if any."""
    if len(axes) > 1:
        axes[1].set_ylabel(plot.get("y2label", ""))
        axes[1].set_yscale(plot.get("y2scale", "linear"))
        if "y2lim" in plot:
            axes[1].set_ylim(*plot["y2lim"])
        group_thousands(axes[1].yaxis)
        # one spine on each side: the twin draws the right one, the main axes the others
        axes[0].spines["right"].set_visible(False)
        for side in ("left", "top", "bottom"):
            axes[1].spines[side].set_visible(False)


def _paint_secondary(ax, plot, secondary):
    """The physical scales: on top for an x axis (with the main axis's plain log labels when
    it is logarithmic), on the right for a y axis.  After the limits: they follow them."""
    for extra in secondary:
        functions = (extra.forward, extra.inverse)
        # the secondary axis draws the spine of its side: the main axes' is hidden, not
        # drawn twice (a thicker line)
        if extra.side == "x":
            sec = ax.secondary_xaxis("top", functions=functions)
            sec.set_xlabel(extra.label)
            ax.spines["top"].set_visible(False)
            if plot.get("xscale") == "log":        # the same plain labels as the main axis
                lo, hi = (abs(extra.forward(v)) for v in ax.get_xlim())
                if lo > 0 and hi > 0:
                    _plain_log_labels(sec.xaxis, abs(math.log10(hi / lo)))
            else:
                group_thousands(sec.xaxis)
                if max(abs(float(extra.forward(v))) for v in ax.get_xlim()) >= 1000:
                    _few_ticks(sec.xaxis)       # "1,000" labels side by side would touch
        else:
            sec = ax.secondary_yaxis("right", functions=functions)
            sec.set_ylabel(extra.label)
            ax.spines["right"].set_visible(False)
            if plot.get("yscale") != "log":
                group_thousands(sec.yaxis)


def _paint_insets(ax, insets, colour_of):
    """The small plots inside the axes: thin curves, hollow marks with their texts, small
    labels and ticks, a light grid."""
    for inset in insets:
        sub = ax.inset_axes(inset.bounds)
        for curve in inset.curves:      # a guide in the main plot's grey
            sub.plot(curve.x, curve.y, LINESTYLES[curve.style], lw=1.0,
                     color="0.45" if curve.guide else colour_of(curve.group))
        for mark in inset.marks:
            sub.plot([mark.x], [mark.y], mark.marker, color=colour_of(mark.group), ms=4,
                     mfc="white", mew=1.0)
            if mark.text:
                sub.annotate(mark.text, (mark.x, mark.y), xytext=mark.offset,
                             textcoords="offset points", fontsize=7, ha=mark.align)
        sub.set_xscale(inset.xscale)
        sub.set_yscale(inset.yscale)
        if inset.xlim is not None:
            sub.set_xlim(*inset.xlim)
        if inset.ylim is not None:
            sub.set_ylim(*inset.ylim)
        sub.set_xlabel(inset.xlabel, fontsize=7.5, labelpad=1)
        sub.set_ylabel(inset.ylabel, fontsize=7.5, labelpad=1)
        sub.tick_params(pad=1.5)            # the tick labels' size: the figure's one (RC)
        sub.grid(True, lw=0.3, alpha=0.5)


def _paint_grid(ax, plot):
    """The major grid; on a log axis the minor grid too, and plain labels on a short log axis
    (:func:`_label_short_log_axes`: after the limits, which it reads)."""
    log_axis = any(plot.get(k) == "log" for k in ("xscale", "yscale"))
    ax.grid(True, which="major", lw=0.4, alpha=0.5)
    if log_axis:
        ax.grid(True, which="minor", lw=0.25, alpha=0.3)
        _label_short_log_axes(ax)


def _paint_legend(ax, layout):
    """The legend: where the spec asked, inside the axes and framed; by default outside the
    axes, on the right, unframed, so it never covers data whatever the curves do (the right
    margin of :class:`Layout` makes room for it, beyond the right axis's labels)."""
    legend = layout.legend
    if legend is None:
        return
    if legend.loc is not None:      # the spec asked for a place inside the axes
        ax.legend(legend.handles, legend.labels, loc=legend.loc, frameon=True)
    else:
        anchor = 1.02 + (RIGHT_AXIS_ROOM / (layout.right - layout.left) if layout.right_axis
                         else 0.0)
        ax.legend(legend.handles, legend.labels, loc="upper left", bbox_to_anchor=(anchor, 1.0),
                  borderaxespad=0.0, frameon=False, handlelength=2.2)


def _paint_note(figure, layout):
    """The note (the spec's and the result's: normalisation, reference speed) under the axes,
    at the bottom left of the figure, in the room the bottom margin keeps for it."""
    if layout.note:
        figure.text(layout.left, 0.012, "\n".join(layout.note), fontsize=7.5, color="0.25",
                    ha="left", va="bottom")


def _paint_data(axes, result):
    """The data painters, in drawing order: spans, curves, marks, annotations and the spans'
    texts; returns the palette the curves took their colours from (the insets share it)."""
    ax = axes[0]
    colour_of = _palette()
    _paint_spans(ax, result.spans)
    _paint_curves(axes, result.curves, colour_of)
    _paint_marks(axes, result.marks, colour_of)
    _paint_annotations(ax, result.annotations)
    _paint_span_texts(ax, result.spans)
    return colour_of


def _paint_frame(axes, plot, result, colour_of):
    """The frame painters, in drawing order: scales, twin and secondary axes, insets, grid."""
    ax = axes[0]
    _paint_scales(ax, plot, result.aspect)
    _paint_twin_scale(axes, plot)
    _paint_secondary(ax, plot, result.secondary)
    _paint_insets(ax, result.insets, colour_of)
    _paint_grid(ax, plot)


def _draw(fig_spec, result, dpi, figure, title=True):
    """Draw a figure into ``figure`` (cleared; a new one when None), painter by painter."""
    if not title:
        import dataclasses

        fig_spec = dataclasses.replace(fig_spec, caption="")     # no title lines to make room for
    plot = fig_spec.plot
    if figure is None:
        figure = new_figure(dpi)
    else:
        figure.clear()
    axes = _paint_axes(figure, result)
    ax = axes[0]
    colour_of = _paint_data(axes, result)
    # a Figure of its own is sized to axes of a fixed aspect; a SubFigure (a page of the
    # report) keeps the size it was given
    own = isinstance(figure, Figure)
    layout = _layout(fig_spec, result, _legend_entries(axes),   # every labelled line is drawn
                     _data_limits(ax, plot) if result.aspect and own else None)
    if own:
        figure.set_size_inches(layout.width, FIGSIZE[1])    # the Renderer's figure is reused
    if title:
        _paint_title(figure, result.number, layout)
    _paint_frame(axes, plot, result, colour_of)
    _paint_legend(ax, layout)
    _paint_note(figure, layout)
    equals_as_text(figure)
    figure.subplots_adjust(left=layout.left, bottom=layout.bottom, right=layout.right,
                           top=layout.top)
    return figure


def draw_on_axes(fig_spec, result, ax):
    """The figure's content drawn on an Axes of the caller's (a notebook's subplot, a figure
    of several panels): the same spans, curves, marks, annotations, scales, twin and secondary
    axes, insets, grid and legend as :func:`draw`, with the caption as the Axes' title and the
    note under it; the caller's figure keeps its own size and layout (no margins are set, no
    pyplot state is touched).  Returns ``ax``."""
    plot = fig_spec.plot
    with style():
        axes = [ax] + ([ax.twinx()] if any(c.axis == 1 for c in result.curves) else [])
        colour_of = _paint_data(axes, result)
        legend = _legend(plot, _legend_entries(axes))
        _paint_frame(axes, plot, result, colour_of)
        if legend is not None:
            ax.legend(legend.handles, legend.labels, loc=legend.loc or "best", frameon=True,
                      fontsize=7)
        note = "\n".join(_note_lines(plot, result, 70))
        title = textwrap.wrap(fig_spec.caption, 60, break_on_hyphens=False)
        ax.set_title(f"Fig. {result.number}. " + "\n".join(title)
                     + (f"\n{note}" if note else ""), fontsize=8.5)
        for each in axes:
            equals_as_text(each)
    return ax


def _note_lines(plot, result, chars):
    """The lines of the note under a figure: the spec's note, then the result's, joined by
    "; ", each of their paragraphs (a "\\n" in either) wrapped to ``chars`` characters."""
    text = footnote("; ".join(t for t in (plot.get("note", ""), result.note) if t))
    return tuple(line for part in text.split("\n") if part.strip()
                 for line in wrap_label(part.strip(), chars).split("\n"))


def footnote(text):
    """The note under a figure punctuated as every figure's is: phrases separated by "; ",
    so each paragraph but the last ends with ";" (a line break alone would run the two
    together: "864 ft/s ballistic factor"); no full stop at the end (the builders write
    none)."""
    paragraphs = [p.strip() for p in text.split("\n") if p.strip()]
    return "\n".join(p if k == len(paragraphs) - 1 or p.endswith(";") else p + ";"
                     for k, p in enumerate(paragraphs))


def _check_mathtext(fig_spec):
    """Fail (SpecError at its key) on a caption or axis label that is broken mathtext."""
    from matplotlib import cbook
    from matplotlib.mathtext import MathTextParser

    parser = MathTextParser("path")
    texts: list[tuple[tuple[str, ...], Any]] = [(("caption",), fig_spec.caption)]
    texts += [(("plot", k), fig_spec.plot.get(k)) for k in ("xlabel", "ylabel", "y2label")]
    for path, text in texts:
        if isinstance(text, str) and cbook.is_math_text(text):
            try:
                parser.parse(text, dpi=72)
            except ValueError as err:
                reason = " ".join(str(err).split())
                fig_spec.fail(f"not valid matplotlib mathtext (write \\$ for a dollar sign): "
                              f"{reason}", *path)


class Renderer:
    """Renders figures to image bytes.  It keeps one Figure per dpi and clears and reuses it
    from figure to figure, so its renderer and text caches stay warm (~15% less time per
    figure, the same bytes as a new Figure).  One per process; not for several threads."""

    def __init__(self):
        self._figures = {}

    def render(self, fig_spec, result, fmt="png", dpi=FIGURE_DPI):
        """The image bytes of a figure in ``fmt`` (png, svg or pdf)."""
        buffer = io.BytesIO()
        if dpi not in self._figures:
            self._figures[dpi] = new_figure(dpi)
        figure = self._figures[dpi]
        try:
            with style():
                _draw(fig_spec, result, dpi, figure)
                labels = label_texts(figure) if fmt == "svg" else {}
                share_mathtext(figure)
                figure.savefig(buffer, format=fmt, dpi=dpi, metadata=METADATA[fmt],
                               **SAVE_KW.get(fmt, {}))
        except ValueError:
            _check_mathtext(fig_spec)    # a spec text that matplotlib cannot parse: exit 2
            raise
        finally:
            figure.clear()
        if fmt == "svg":
            return readable_svg(buffer.getvalue(), labels)
        return buffer.getvalue()
