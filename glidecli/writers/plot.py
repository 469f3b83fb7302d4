"""Figures as images through matplotlib's Agg canvas, deterministically (no timestamps, no
version metadata, fixed SVG ids): the same inputs give byte-identical files.

No pyplot and no global matplotlib state: figures are ``matplotlib.figure.Figure`` objects
drawn by an explicit :class:`Renderer`, and the style (:data:`RC`) is applied in an
``rc_context`` around drawing and saving only.
"""
from __future__ import annotations

import io
import textwrap

import matplotlib
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.figure import Figure

LINESTYLES = {"solid": "-", "dotted": ":", "dashdot": "-.", "dashed": "--"}
METADATA = {
    "png": {"Software": None},
    "svg": {"Date": None, "Creator": None},
    "pdf": {"CreationDate": None, "ModDate": None, "Producer": None, "Creator": None},
}
FORMATS = tuple(METADATA)
# zlib level 1: a PNG 5% larger, encoded in half the time (a fifth of the time of a figure).
SAVE_KW = {"png": {"pil_kwargs": {"compress_level": 1}}}
RC = {"svg.hashsalt": "glidecli", "font.size": 9, "axes.titlesize": 9.5, "legend.fontsize": 8,
      "path.simplify": False}
FIGSIZE = (7.0, 5.0)   # inches


def style():
    """The context in which glidecli draws and saves its figures (:data:`RC`)."""
    return matplotlib.rc_context(RC)


def new_figure(dpi=100):
    """A Figure of glidecli's size on its own Agg canvas (no pyplot)."""
    figure = Figure(figsize=FIGSIZE, dpi=dpi)
    FigureCanvasAgg(figure)
    return figure


def draw(fig_spec, result, dpi=100, figure=None):
    """A matplotlib Figure for a FigureResult; titles, labels and scales from the spec.
    ``dpi`` should be the output's: the layout pass then shares the text caches of savefig.
    ``figure``: a Figure to clear and draw into, instead of a new one."""
    with style():
        return _draw(fig_spec, result, dpi, figure)


def _draw(fig_spec, result, dpi, figure):
    plot = fig_spec.plot
    if figure is None:
        figure = new_figure(dpi)
    else:
        figure.clear()
    ax = figure.add_subplot(111)
    axes = [ax]
    if any(c.axis == 1 for c in result.curves):
        axes.append(ax.twinx())
    colours = matplotlib.rcParams["axes.prop_cycle"].by_key()["color"]
    for curve in result.curves:
        colour = "0.45" if curve.guide else colours[curve.group % len(colours)]
        axes[curve.axis].plot(curve.x, curve.y, LINESTYLES[curve.style], color=colour,
                              lw=1.0 if curve.guide else curve.width, label=curve.label)
    title = textwrap.wrap(fig_spec.caption, 80)
    # an explicit y switches off matplotlib's automatic title placement, which measures every
    # tick label of the axes at draw time (15% of the rendering); nothing sits above the axes
    ax.set_title(f"Fig. {result.number}. " + "\n".join(title), y=1.0)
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
    if len(axes) > 1:
        axes[1].set_ylabel(plot.get("y2label", ""))
        axes[1].set_yscale(plot.get("y2scale", "linear"))
        if "y2lim" in plot:
            axes[1].set_ylim(*plot["y2lim"])
    ax.grid(True, which="major", lw=0.4, alpha=0.5)
    handles, labels = [], []
    for a in axes:
        h, lab = a.get_legend_handles_labels()
        handles += h
        labels += lab
    if handles:
        ax.legend(handles, labels, loc=plot.get("legend_loc", "best"), frameon=True)
    # Fixed margins instead of tight_layout(): the layout pass would draw every tick label an
    # extra time (a third of the rendering); the margins fit the spec's labels at 9 pt.
    figure.subplots_adjust(left=0.125, bottom=0.095, right=0.9 if len(axes) > 1 else 0.975,
                           top=0.945 - 0.038 * len(title))
    return figure


def _check_mathtext(fig_spec):
    """Fail (SpecError at its key) on a caption or axis label that is broken mathtext."""
    from matplotlib import cbook
    from matplotlib.mathtext import MathTextParser

    parser = MathTextParser("path")
    texts = [(("caption",), fig_spec.caption)]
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

    def render(self, fig_spec, result, fmt="png", dpi=150):
        """The image bytes of a figure in ``fmt`` (png, svg or pdf)."""
        buffer = io.BytesIO()
        if dpi not in self._figures:
            self._figures[dpi] = new_figure(dpi)
        figure = self._figures[dpi]
        try:
            with style():
                _draw(fig_spec, result, dpi, figure)
                figure.savefig(buffer, format=fmt, dpi=dpi, metadata=METADATA[fmt],
                               **SAVE_KW.get(fmt, {}))
        except ValueError:
            _check_mathtext(fig_spec)    # a spec text that matplotlib cannot parse: exit 2
            raise
        finally:
            figure.clear()
        return buffer.getvalue()


def render(fig_spec, result, fmt="png", dpi=150):
    """The image bytes of one figure with a fresh :class:`Renderer`."""
    return Renderer().render(fig_spec, result, fmt, dpi)
