"""The ``glidecli verify`` table as text and CSV (verify.csv): one row per Check."""
from __future__ import annotations

import math

COLUMNS = ("figure", "curve", "quantity", "verification", "validation", "measure", "note")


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
