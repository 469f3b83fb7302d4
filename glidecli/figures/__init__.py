"""The registry of figures: which module holds each figure's science.

Each module (one per section of the report) has a ``FIGURES`` dict: number -> FigureDef.  The
modules are imported only when a figure is asked for, so listing figures stays instant.
"""
from importlib import import_module

MODULES = {
    **{n: "homogeneous" for n in range(1, 7)},        # Sec. 4
    **{n: "shallow_sounding" for n in range(7, 12)},  # Secs. 5.1-5.2
    **{n: "reentry" for n in range(12, 22)},          # Sec. 5.3
    **{n: "skip" for n in range(22, 32)},             # Sec. 5.4
}


def figure_def(number):
    """The FigureDef of figure ``number`` (KeyError if no module provides it)."""
    module = import_module(f"glidecli.figures.{MODULES[number]}")
    return module.FIGURES[number]
