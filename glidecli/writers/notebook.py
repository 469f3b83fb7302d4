"""The Python API's objects as a notebook shows them: short one-line texts and HTML fragments
(every text escaped, every element closed) of a figure's caption, columns with their units and
marks, of a table's rows, and of a simulation's summary and notes, with the image embedded as
a PNG (``data:`` URI).  No matplotlib here (the PNG is made by the caller): a table's HTML
costs no import."""
from __future__ import annotations

import base64
import html
import math
import re
from collections.abc import Mapping, Sequence
from typing import Any

REPR_LIMIT = 300             # characters of a text repr at most
FULL_ROWS = 30                # a table's HTML shows every row up to this many, else
HEAD_ROWS, TAIL_ROWS = 10, 5  # its first and last rows, around one row of ellipses
STYLE = "border-collapse:collapse;font-size:90%;margin:0.3em 0"


def shorten(text: str, limit: int) -> str:
    """``text`` on one line, cut at a space to at most ``limit`` characters (an ellipsis
    marks the cut)."""
    text = " ".join(str(text).split())
    if len(text) <= limit:
        return text
    cut = text[:limit - 1].rsplit(" ", 1)[0] if " " in text[:limit - 1] else text[:limit - 1]
    return cut.rstrip(",;: ") + "…"


def plain(text: str) -> str:
    """Matplotlib mathtext as plain text: ``$\\alpha_{\\max}$`` -> ``alpha_max``."""
    return re.sub(r"\\([A-Za-z]+)", r"\1", str(text)).replace("$", "").replace(
        "{", "").replace("}", "")


def number(value: Any, digits: int = 4) -> str:
    """A number for a text repr: ``digits`` significant digits; "-" where it does not exist."""
    try:
        v = float(value)
    except (TypeError, ValueError):
        return str(value)
    return f"{v:.{digits}g}" if math.isfinite(v) else "-"


def listing(values: Sequence[str], limit: int) -> str:
    """``a, b, c`` of as many of ``values`` as fit ``limit`` characters, then "… (N more)"."""
    out: list[str] = []
    for k, v in enumerate(values):
        rest = len(values) - k - 1
        tail = f", … ({rest + 1} more)" if k else f"… ({rest + 1} more)"
        if len(", ".join(out + [v])) + (len(tail) + 2 if rest else 0) > limit:
            return ", ".join(out) + tail
        out.append(v)
    return ", ".join(out)


def fit(text: str) -> str:
    """A repr cut to :data:`REPR_LIMIT` characters (its closing ``>`` kept)."""
    return text if len(text) <= REPR_LIMIT else text[:REPR_LIMIT - 2] + "…>"


# --------------------------------------------------------------------------- HTML
def esc(value: Any) -> str:
    return html.escape(str(value), quote=True)


def cell(value: Any) -> str:
    """A table cell's text: numbers to 6 significant digits, empty where NaN."""
    if isinstance(value, str):
        return esc(value)
    try:
        v = float(value)
    except (TypeError, ValueError):
        return esc(value)
    if math.isnan(v):
        return ""
    if v == int(v) and abs(v) < 1e15 and not isinstance(value, float):
        return str(int(v))
    return esc(f"{v:.6g}")


def row(cells: Sequence[Any], tag: str = "td", raw: bool = False) -> str:
    """One ``<tr>``; ``raw``: the cells are HTML already."""
    return "<tr>" + "".join(f"<{tag}>{c if raw else cell(c)}</{tag}>" for c in cells) + "</tr>"


def table(head: Sequence[str], rows: Sequence[Sequence[Any]], caption: str = "",
          subhead: Sequence[str] | None = None, omitted: int = 0, at: int = 0) -> str:
    """A ``<table>``: ``head`` (and a second header row ``subhead``, e.g. the units), the
    ``rows``; ``omitted`` rows left out after row ``at``, marked by one row of ellipses."""
    parts = [f'<table style="{STYLE}">']
    if caption:
        parts.append(f'<caption style="text-align:left">{esc(caption)}</caption>')
    parts.append("<thead>" + row([esc(h) for h in head], "th", raw=True))
    if subhead is not None:
        parts.append(row([f"<i>{esc(u)}</i>" if u else "" for u in subhead], "th", raw=True))
    parts.append("</thead><tbody>")
    for k, r in enumerate(rows):
        if omitted and k == at:
            parts.append(row(["…"] * len(head)))
        parts.append(row(r))
    parts.append("</tbody></table>")
    return "".join(parts)


def columns_table(columns: Sequence[str], data: Mapping[str, Any],
                  units: Mapping[str, str] | None = None, caption: str = "",
                  full: int = FULL_ROWS) -> str:
    """The rows of a table of named columns, the units (when known) under the names; one of
    more than ``full`` rows as its first :data:`HEAD_ROWS` and last :data:`TAIL_ROWS` rows."""
    n = len(data[columns[0]]) if columns else 0
    shown = list(range(n)) if n <= full else \
        list(range(HEAD_ROWS)) + list(range(n - TAIL_ROWS, n))
    rows = [[data[c][k] for c in columns] for k in shown]
    subhead = [units.get(c, "") for c in columns] if units else None
    return table(columns, rows, caption, subhead, omitted=n - len(shown), at=HEAD_ROWS)


def image(png: bytes, alt: str) -> str:
    """An ``<img>`` of PNG bytes, embedded, as wide as the notebook allows."""
    data = base64.b64encode(png).decode("ascii")
    return (f'<img src="data:image/png;base64,{data}" alt="{esc(alt)}" '
            f'style="max-width:100%;height:auto">')


def figure_html(heading: str, details: str, png: bytes, columns: Sequence[tuple[str, str, str]],
                marks: Sequence[Mapping[str, Any]], size: str) -> str:
    """A figure: its heading (``Fig. N.`` and the caption) and details (section, equations),
    the image, its columns (name, unit, meaning) and its marks (x, y, text)."""
    parts = ['<div class="glidecli-figure">',
             f"<p><b>{esc(heading)}</b><br><small>{esc(details)}</small></p>",
             image(png, heading),
             table(("column", "unit", "meaning"), columns, size)]
    if marks:
        parts.append(table(("x", "y", "axis", "text"),
                           [(m["x"], m["y"], "right" if m.get("axis") else "left",
                             m.get("text") or "") for m in marks], f"{len(marks)} marks"))
    parts.append("</div>")
    return "".join(parts)


def simulation_html(heading: str, png: bytes, summary: str, notes: Sequence[str],
                    corridor: str | None = None) -> str:
    """A simulation: its heading, the image, the summary table (HTML already), the corridor
    (text) when one was searched, and the notes."""
    parts = ['<div class="glidecli-simulation">', f"<p><b>{esc(heading)}</b></p>",
             image(png, heading), summary]
    if corridor:
        parts.append(f"<pre>{esc(corridor.rstrip())}</pre>")
    if notes:
        parts.append("<p>notes:</p><ul>" + "".join(f"<li>{esc(n)}</li>" for n in notes)
                     + "</ul>")
    parts.append("</div>")
    return "".join(parts)
