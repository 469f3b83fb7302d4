"""Figures as images through matplotlib's Agg backend, deterministically (no timestamps, no
version metadata, fixed SVG ids): the same inputs give byte-identical files."""
from __future__ import annotations

import io
import textwrap

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

from .atomic import atomic_write_bytes  # noqa: E402

LINESTYLES = {"solid": "-", "dotted": ":", "dashdot": "-.", "dashed": "--"}
METADATA = {
    "png": {"Software": None},
    "svg": {"Date": None, "Creator": None},
    "pdf": {"CreationDate": None, "ModDate": None, "Producer": None, "Creator": None},
}
FORMATS = tuple(METADATA)
# zlib level 1: a PNG 5% larger, encoded in half the time (a fifth of the time of a figure).
SAVE_KW = {"png": {"pil_kwargs": {"compress_level": 1}}}
plt.rcParams.update({"svg.hashsalt": "glidecli", "font.size": 9, "axes.titlesize": 9.5,
                     "legend.fontsize": 8, "path.simplify": False})


def draw(fig_spec, result, dpi=100, figure=None):
    """A matplotlib Figure for a FigureResult; titles, labels and scales from the spec.
    ``dpi`` should be the output's: the layout pass then shares the text caches of savefig.
    ``figure``: a Figure to clear and draw into, instead of a new one."""
    plot = fig_spec.plot
    if figure is None:
        figure = plt.figure(figsize=(7.0, 5.0), dpi=dpi)
    else:
        figure.clear()
    ax = figure.add_subplot(111)
    axes = [ax]
    if any(c.axis == 1 for c in result.curves):
        axes.append(ax.twinx())
    colours = plt.rcParams["axes.prop_cycle"].by_key()["color"]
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


_REUSED = {}   # dpi -> the Figure that render() clears and draws again in this process


def render(fig_spec, result, fmt="png", dpi=150):
    """The image bytes of a figure in ``fmt`` (png, svg or pdf).

    One Figure per process (and dpi) is cleared and reused: its renderer and text caches stay
    warm from figure to figure, ~15% less time per figure, the same bytes as a new Figure.
    Not for use from several threads at once."""
    buffer = io.BytesIO()
    if dpi not in _REUSED:
        _REUSED[dpi] = plt.figure(figsize=(7.0, 5.0), dpi=dpi)
    figure = _REUSED[dpi]
    try:
        draw(fig_spec, result, dpi, figure=figure)
        figure.savefig(buffer, format=fmt, dpi=dpi, metadata=METADATA[fmt], **SAVE_KW.get(fmt, {}))
    except ValueError:
        _check_mathtext(fig_spec)    # a spec text that matplotlib cannot parse: exit status 2
        raise
    finally:
        figure.clear()
    return buffer.getvalue()


def write_image(fig_spec, result, path, fmt="png", dpi=150):
    atomic_write_bytes(path, render(fig_spec, result, fmt, dpi))
