"""The options of a run, stated once: what a command line (or a caller of the Python API)
chooses about how figures are built and written, as one frozen value passed down the layers
instead of a row of positional parameters."""
from __future__ import annotations

import os
from dataclasses import dataclass

from . import FIGURE_DPI

IMAGE_FORMATS = ("png", "svg", "pdf")
DEBUG_VARIABLE = "GLIDECLI_DEBUG"
# the words click reads as true for a boolean (click.BOOL; it reads the others as false)
TRUE_WORDS = frozenset(("1", "true", "t", "yes", "y", "on"))


def debugging() -> bool:
    """Whether GLIDECLI_DEBUG asks for tracebacks, read as click reads a boolean (``1``,
    ``true``, ``yes``, ``on``, any case): ``false``, ``no``, ``off`` or ``0`` do not."""
    return os.environ.get(DEBUG_VARIABLE, "").strip().lower() in TRUE_WORDS


@dataclass(frozen=True)
class RunOptions:
    """``formats``: the image formats written beside each CSV; ``dpi``: the resolution of PNG
    images; ``overlay``: draw and write the full equations' curves; ``jobs``: worker
    processes; ``force``: rebuild what is up to date."""
    formats: tuple[str, ...] = ("png",)
    dpi: int = FIGURE_DPI
    overlay: bool = False
    jobs: int = 1
    force: bool = False


DEFAULTS = RunOptions()
