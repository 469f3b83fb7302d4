"""One mathtext parser for the vector renderers of a process (SVG and PDF: figures and the
report's pages).

matplotlib parses a mathtext string (~10 ms, most of it pyparsing) in the renderer that draws
it, and every savefig makes a renderer whose parses start from nothing; an SVG renderer even
parses each string three times (its size, its layout, its outline).  A figure or page that
carries :func:`share_mathtext`'s artist lends its renderer the process's one TextToPath, whose
parser keeps its parses (bounded): a formula is parsed once per process.  A parse is plain
data (glyph positions in matplotlib's own cached fonts), so the files do not change.
(Agg, the PNG renderer, keeps a parser of its own and is left as it is.)
"""
from __future__ import annotations

import functools
from typing import Any

PARSES = 4096           # parses kept per process: the report draws ~1,000 formulas


@functools.lru_cache(maxsize=1)
def _math_keys() -> tuple[str, ...]:
    """The names of the mathtext rcParams (a fixed set: matplotlib validates every key)."""
    from matplotlib import rcParams

    return tuple(sorted(k for k in rcParams if k.startswith("mathtext.")))


def math_setting() -> tuple[tuple[str, str], ...]:
    """The mathtext rcParams as they are now: part of a parse's key (a parse depends on them
    beside the font properties).  Read on every parse, so by name and as the dict it is
    (RcParams subclasses dict), not through its validating lookup: 3 us, not 1 ms, a call."""
    from matplotlib import rcParams

    values: dict[str, Any] = rcParams      # type: ignore[assignment]
    return tuple((k, str(dict.__getitem__(values, k))) for k in _math_keys())


@functools.lru_cache(maxsize=1)
def text_to_path() -> Any:
    """The process's one TextToPath, its mathtext parses kept."""
    from matplotlib.mathtext import MathTextParser
    from matplotlib.textpath import TextToPath

    class RememberingParser(MathTextParser):
        """matplotlib's parser (output "path", as every TextToPath's), each parse kept."""

        def __init__(self) -> None:
            super().__init__("path")
            self._parses: dict[Any, Any] = {}

        def parse(self, s: str, dpi: float = 72, prop: Any = None, *,
                  antialiased: bool | None = None) -> Any:
            key = (s, dpi, None if prop is None else prop.copy(), antialiased, math_setting())
            found = self._parses.get(key)
            if found is None:
                found = super().parse(s, dpi, prop, antialiased=antialiased)
                if len(self._parses) >= PARSES:
                    self._parses.clear()
                self._parses[key] = found
            return found

    shared = TextToPath()
    shared.mathtext_parser = RememberingParser()
    return shared


def share_mathtext(figure: Any) -> None:
    """Add to ``figure`` an invisible artist, drawn before all others, that hands the renderer
    drawing it the process's TextToPath (:func:`text_to_path`).

    The renderer's ``_text2path`` is matplotlib's own attribute (there is no public way to
    pass a parser); if a later matplotlib drops it, the artist leaves the renderer as it is:
    the same file, only slower."""
    import math

    from matplotlib.artist import Artist
    from matplotlib.textpath import TextToPath

    class ShareMathtext(Artist):
        zorder = -math.inf

        def draw(self, renderer: Any) -> None:
            base = getattr(renderer, "_renderer", renderer)   # a MixedModeRenderer's own
            if isinstance(getattr(base, "_text2path", None), TextToPath):
                base._text2path = text_to_path()

    figure.add_artist(ShareMathtext())
