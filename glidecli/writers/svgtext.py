"""Text of a figure's SVG that a machine can read.

matplotlib writes a mathtext label one ``<tspan>`` per glyph, grouped by font rather than in
reading order, so "velocity $u = V/V_R$" cannot be found with grep, and a screen reader reads
it as loose letters.  :func:`label_texts` gives each such text artist an id before the SVG is
written; :func:`readable_svg` then puts the label's plain-language string (:func:`plain_text`)
on its group (``role="img"``, ``aria-label``) and names a generic family after every font
(``'DejaVu Sans', sans-serif``), so a viewer without DejaVu still draws the text.
"""
from __future__ import annotations

import re

GREEK = {
    "alpha": "α", "beta": "β", "gamma": "γ", "delta": "δ", "epsilon": "ε", "eta": "η",
    "lambda": "λ", "mu": "μ", "pi": "π", "rho": "ρ", "sigma": "σ", "tau": "τ", "phi": "φ",
    "xi": "ξ", "Gamma": "Γ", "Delta": "Δ", "Pi": "Π", "Sigma": "Σ", "Phi": "Φ",
}
SYMBOLS = {
    "to": "→", "rightarrow": "→", "approx": "≈", "infty": "∞", "times": "×", "cdot": "·",
    "leq": "≤", "geq": "≥", "le": "≤", "ge": "≥", "pm": "±", "circ": "°", "prime": "′",
    "ll": "≪", "gg": "≫", "neq": "≠", "sim": "~", "degree": "°",
}
WORDS = {"sin", "cos", "tan", "cot", "ln", "log", "exp", "max", "min", "lim"}
SPACES = {",": " ", ";": " ", ":": " ", "!": "", " ": " ", "quad": " ", "qquad": " "}


def _plain_math(math):
    """The plain form of one $...$ segment: Greek letters and symbols as Unicode, roots as
    √(...), \\mathrm{x} and braces dropped, spacing commands as a space."""
    text = math
    for _ in range(4):                      # nested roots: \sqrt{2/\sqrt{x}}
        text = re.sub(r"\\sqrt\{([^{}]*)\}", r"√(\1)", text)
    text = re.sub(r"\\(?:mathrm|mathit|mathbf|mathsf|text|operatorname)\{([^{}]*)\}", r"\1",
                  text)

    def command(match):
        name = match.group(1)
        if name in GREEK:
            return GREEK[name]
        if name in SYMBOLS:
            return f" {SYMBOLS[name]} " if name in ("to", "rightarrow", "approx") else \
                SYMBOLS[name]
        if name in WORDS:              # \sin\gamma -> "sin γ"; \max} -> "max"
            following = match.string[match.end():match.end() + 1]
            return f"{name} " if following.isalpha() or following == "\\" else name
        if name in SPACES:
            return SPACES[name]
        return name

    text = re.sub(r"\\([A-Za-z]+|[,;:! ])", command, text)
    text = re.sub(r"\\([$%&#_{}|])", r"\1", text)        # escaped characters
    text = re.sub(r"([_^])\{([^{}]*)\}", r"\1\2", text)   # x_{ab} -> x_ab
    text = text.replace("{", "").replace("}", "")
    return text


def plain_text(text):
    """A drawn text (matplotlib mathtext allowed) as plain language, in reading order: the
    string a reader would type to find it ("velocity $u = V/V_R$" -> "velocity u = V/V_R",
    "$\\gamma \\to {-1}/E$" -> "γ → -1/E"); lines joined by a space, spaces collapsed."""
    parts = re.split(r"(?<!\\)\$", text)
    plain = "".join(_plain_math(p) if i % 2 else p.replace("\\$", "$")
                    for i, p in enumerate(parts))
    plain = " ".join(plain.split())
    return re.sub(r"\s+([)\],;.])", r"\1", re.sub(r"([(\[])\s+", r"\1", plain))


def _needs_label(text):
    """A text matplotlib does not write as one readable string: mathtext, or several lines
    (each line is a <text> of its own)."""
    return "\n" in text or text.count("$") - text.count("\\$") >= 2


def drawn_texts(artist):
    """The Text artists of ``artist`` and of its children, in the order of
    ``artist.findobj(Text)`` (each artist's children first, then itself), the tick labels left
    out: ``Axis.get_children`` makes the axis's Ticks (a line, a grid line and two Texts each)
    before their time, and a tick label's text is empty until its formatter sets it when the
    axis is drawn, so a caller that reads or names texts before drawing has nothing to find
    there.  An Axis contributes its label and its offset text."""
    from matplotlib.axis import Axis
    from matplotlib.text import Text

    found = []

    def walk(each):
        for child in ((each.label, each.offsetText) if isinstance(each, Axis)
                      else each.get_children()):
            walk(child)
        if isinstance(each, Text):
            found.append(each)

    walk(artist)
    return found


def label_texts(figure):
    """Give every text artist of ``figure`` whose SVG would not read as its string an id
    (``text-label-N``, in drawing order): {id: plain-language string}.  Call before saving;
    the ids only name groups, the drawing is unchanged."""
    labels: dict[str, str] = {}
    for artist in drawn_texts(figure):
        text = artist.get_text()
        if artist.get_visible() and text.strip() and _needs_label(text):
            gid = f"text-label-{len(labels) + 1}"
            artist.set_gid(gid)
            labels[gid] = plain_text(text)
    return labels


def _font_with_fallback(match):
    family = match.group(1)
    generic = "serif" if family.startswith("'STIX") or "Serif" in family else "sans-serif"
    return f"font-family: {family}, {generic}"


def readable_svg(svg, labels):
    """The SVG bytes ``svg`` with each labelled text's group named by its plain string
    (``role="img" aria-label="..."``: read once, in reading order) and a generic family after
    every font named alone."""
    # imported here: xml.sax.saxutils imports urllib.request and http.client (~40 ms), which
    # every fig/all process would pay for its PNGs alone
    from xml.sax.saxutils import quoteattr

    text = svg.decode("utf-8")
    for gid, plain in labels.items():
        text = text.replace(f'<g id="{gid}">',
                            f'<g id="{gid}" role="img" aria-label={quoteattr(plain)}>', 1)
    text = re.sub(r"font-family: ('[^']+')(?=[;\"])", _font_with_fallback, text)
    return text.encode("utf-8")
