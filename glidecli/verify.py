"""``glidecli verify``: each figure's closed forms against numerical integrations.

For every curve family: *verification* (the closed form against a numerical integration of the
same simplified model: should agree to ~1e-8, anything worse is a bug) and *validation* (the
closed form against the unsimplified equations of motion from the same state: what the report's
approximation costs).  The per-figure science is each figure module's ``FigureDef.verify``.
"""
from __future__ import annotations

import math

from .model import Check

COLUMNS = ("figure", "curve", "quantity", "verification", "validation", "measure", "note")
VERIFICATION_LIMIT = 1e-7   # above this the closed form and its own model disagree: a bug


def verify_figure(spec, number):
    """The Checks of one figure (a single explanatory row where it has no verify function)."""
    from .pipeline import prepared

    fig, definition = prepared(spec, number)
    if definition.verify is None:
        return [Check(number, "all", "-", None, None, note="no numerical check implemented")]
    return list(definition.verify(fig, spec.constants))


def guarded_verify(spec, number):
    """The Checks of one figure; a verify function that raises gives one failed row (NaN
    verification) that names the error, so a report can show it instead of stopping."""
    try:
        return verify_figure(spec, number)
    except Exception as err:  # noqa: BLE001 - reported as a failed check
        return [Check(number, "all", "-", float("nan"), None, measure="error",
                      note=f"verify raised {type(err).__name__}: {err}")]


def run_verify(spec, numbers, jobs=1, guard=False):
    """Checks for ``numbers``, in figure order (worker processes when jobs > 1).  With
    ``guard``, a figure whose verification raises becomes a failed row instead of an error."""
    from .pipeline import parallel_map, validate_all

    validate_all(spec, numbers)
    parts = parallel_map(guarded_verify if guard else verify_figure,
                         [(spec, n) for n in numbers], jobs)
    return [c for part in parts for c in part]


def failures(checks, limit=VERIFICATION_LIMIT):
    """Checks whose verification number exceeds ``limit`` (NaN counts as a failure)."""
    return [c for c in checks if c.verification is not None
            and not (c.verification <= limit)]


def _fmt(value):
    if value is None:
        return ""
    if isinstance(value, float) and math.isnan(value):
        return "nan"
    return f"{value:.3g}"


def rows(checks):
    return [(str(c.figure), c.curve, c.quantity, _fmt(c.verification), _fmt(c.validation),
             c.measure, c.note) for c in checks]


def table_text(checks):
    """A plain-text table for the terminal."""
    head = ("fig", "curve", "quantity", "verification", "validation", "measure", "note")
    body = rows(checks)
    widths = [max(len(r[i]) for r in [head, *body]) for i in range(6)]
    lines = ["  ".join(h.ljust(w) for h, w in zip(head[:6], widths)) + "  note"]
    lines.append("  ".join("-" * w for w in widths) + "  ----")
    for r in body:
        lines.append("  ".join(v.ljust(w) for v, w in zip(r[:6], widths)) + "  " + r[6])
    return "\n".join(lines)


def csv_text(checks):
    """verify.csv: one row per check; numbers %.12g, empty where not applicable."""
    import csv
    import io

    buffer = io.StringIO()
    writer = csv.writer(buffer, lineterminator="\n")
    writer.writerow(COLUMNS)
    for c in checks:
        writer.writerow([c.figure, c.curve, c.quantity,
                         "" if c.verification is None else "%.12g" % c.verification,
                         "" if c.validation is None else "%.12g" % c.validation,
                         c.measure, c.note])
    return buffer.getvalue()
