"""One mathtext parser for the renderers of a process (SVG, PDF and, with matplotlib 3.11 and
newer, Agg's PNG: figures, pictures and the report's pages).

matplotlib parses a mathtext string (~5-10 ms, most of it pyparsing) in the renderer that draws
it, and every savefig on a new canvas makes a renderer whose parses start from nothing (Agg
keeps the last 50 of a renderer); an SVG renderer even parses each string three times (its
size, its layout, its outline).  A figure that carries :func:`share_mathtext`'s artist lends
its renderer the process's one parser (the parser of one TextToPath), which keeps its parses
(bounded): a formula is parsed once per process.  A parse is plain data (glyph positions in
matplotlib's own cached fonts), so the files do not change.  (matplotlib 3.10's Agg parses to
a raster image of its own; it is left as it is.)
"""
from __future__ import annotations

import functools
from typing import Any

PARSES = 4096           # parses kept per process: the report draws ~1,000 formulas
Extent = tuple[float, float, float]     # a formula's (width, height, depth) in points


# the rcParam beside mathtext.* that a parse to glyph positions reads: the fonts' horizontal
# hinting factor (not text.hinting, which such a parse overrides, nor text.antialiased)
_TEXT_KEYS = ("text.hinting_factor",)


@functools.lru_cache(maxsize=1)
def _math_keys() -> tuple[str, ...]:
    """The names of the rcParams a parse depends on beside the font properties: every
    mathtext one and :data:`_TEXT_KEYS` (a fixed set: matplotlib validates every key)."""
    from matplotlib import rcParams

    return tuple(sorted(k for k in rcParams if k.startswith("mathtext.") or k in _TEXT_KEYS))


def math_setting() -> tuple[tuple[str, str], ...]:
    """The rcParams of :func:`_math_keys` as they are now: part of a parse's key (a parse
    depends on them beside the font properties).  Read on every parse, so by name and as the
    dict it is (RcParams subclasses dict), not through its validating lookup: 3 us, not 1 ms,
    a call."""
    from matplotlib import rcParams

    values: dict[str, Any] = rcParams      # type: ignore[assignment]
    return tuple((k, str(dict.__getitem__(values, k))) for k in _math_keys())


@functools.lru_cache(maxsize=1)
def text_to_path() -> Any:
    """The process's one TextToPath, its mathtext parses kept (its ``mathtext_parser`` also
    tells a formula's unrounded extent: ``mathtext_parser.extent(s, dpi, prop)``)."""
    from matplotlib.mathtext import MathTextParser
    from matplotlib.textpath import TextToPath

    class RememberingParser(MathTextParser):
        """matplotlib's parser (output "path", as every TextToPath's), each parse kept with the
        extent of its box before the parse rounds it up to whole points (a line drawn formula
        by formula needs the width that mathtext would lay its next word at)."""

        def __init__(self) -> None:
            super().__init__("path")
            self._parses: dict[Any, tuple[Any, Extent | None]] = {}

        def _entry(self, s: str, dpi: float, prop: Any,
                   antialiased: bool | None) -> tuple[Any, Extent | None]:
            # (not keyed by ``antialiased``: a parse to glyph positions does not read it, and
            # Agg asks for a size without it, for the drawing with it)
            key = (s, dpi, None if prop is None else prop.copy(), math_setting())
            found = self._parses.get(key)
            if found is None:
                found = _parse_with_extent(self, s, dpi, prop)
                if found is None:           # not the matplotlib this was written against
                    found = (super().parse(s, dpi, prop, antialiased=antialiased), None)
                if len(self._parses) >= PARSES:
                    self._parses.clear()
                self._parses[key] = found
            return found

        def parse(self, s: str, dpi: float = 72, prop: Any = None, *,
                  antialiased: bool | None = None) -> Any:
            return self._entry(s, dpi, prop, antialiased)[0]

        def extent(self, s: str, dpi: float = 72, prop: Any = None) -> Extent:
            """(width, height above the baseline, depth below it) of ``s`` in points (at
            ``dpi`` 72) as mathtext lays it out: the parse's box, which the parse rounds up to
            whole points.  (Where the box cannot be had, the parse at 100 times the dpi,
            rounded up to 1/100 point.)"""
            extent = self._entry(s, dpi, prop, None)[1]
            if extent is None:
                fine = self._entry(s, dpi * 100, prop, None)[0]
                extent = (fine.width / 100, (fine.height - fine.depth) / 100, fine.depth / 100)
            return extent

    shared = TextToPath()
    shared.mathtext_parser = RememberingParser()
    return shared


def _parse_with_extent(parser: Any, s: str, dpi: float,
                       prop: Any) -> tuple[Any, Extent] | None:
    """(``parser.parse(s, dpi, prop)`` as matplotlib's MathTextParser makes it for vector
    output, its box's unrounded extent): the steps of MathTextParser._parse_cached as matplotlib
    3.10 and 3.11 take them (test_report_typeset holds the parse to matplotlib's own), keeping
    the box that they drop.  None where this matplotlib's private pieces differ: the caller
    asks matplotlib for the parse instead, and a width costs a second parse."""
    try:
        from matplotlib import _mathtext
        from matplotlib.font_manager import FontProperties
        from matplotlib.ft2font import LoadFlags

        prop = FontProperties() if prop is None else prop
        fontset = parser._font_type_mapping[prop.get_math_fontfamily()](prop,
                                                                       LoadFlags.NO_HINTING)
        if parser._parser is None:            # one for the class, as matplotlib keeps it
            type(parser)._parser = _mathtext.Parser()
        box = parser._parser.parse(s, fontset, prop.get_size_in_points(), dpi)
        return (_mathtext.ship(box).to_vector(),
                (float(box.width), float(box.height), float(box.depth)))
    except (ImportError, AttributeError, KeyError, TypeError):
        return None


def lend_parser(renderer: Any) -> None:
    """Hand ``renderer`` the process's TextToPath (:func:`text_to_path`), and an Agg renderer
    that parses to glyph positions (matplotlib 3.11 and newer) the TextToPath's parser.

    The renderer's ``_text2path`` and Agg's ``mathtext_parser`` are matplotlib's own attributes
    (there is no public way to pass a parser); where a matplotlib has neither, or an Agg parser
    of another kind (3.10's raster one), the renderer is left as it is: the same file, only
    slower."""
    from matplotlib.mathtext import MathTextParser
    from matplotlib.textpath import TextToPath

    # a MixedModeRenderer's own vector renderer, else the renderer (Agg's ``_renderer`` is
    # its C++ half)
    inner: Any = getattr(renderer, "_renderer", None)
    base: Any = inner if isinstance(getattr(inner, "_text2path", None), TextToPath) else renderer
    if isinstance(getattr(base, "_text2path", None), TextToPath):
        base._text2path = text_to_path()
    own = getattr(base, "mathtext_parser", None)
    # (the shared parser's output, "path", is what such a parser makes: the same parse)
    if isinstance(own, MathTextParser) and getattr(own, "_output_type", None) == "vector":
        base.mathtext_parser = text_to_path().mathtext_parser


def share_mathtext(figure: Any) -> None:
    """Add to ``figure`` an invisible artist, drawn before all others, that lends the renderer
    drawing it the process's parser (:func:`lend_parser`): for SVG and PDF, whose renderers
    exist only while a file is written (an Agg canvas of writers.plot lends its renderers the
    parser when it makes them, before any text is measured)."""
    import math

    from matplotlib.artist import Artist

    class ShareMathtext(Artist):
        zorder = -math.inf

        def draw(self, renderer: Any) -> None:
            lend_parser(renderer)

    figure.add_artist(ShareMathtext())
