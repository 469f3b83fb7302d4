"""The CSV contract (docs/CSV.md): UTF-8, comma-separated, one header row, LF line
ends, numbers as %.12g, an empty field where a value does not exist."""
from __future__ import annotations

import math

from .atomic import atomic_write_text


def format_number(value):
    """%.12g, or an empty field for NaN; an infinity is a bug upstream and raises."""
    if math.isnan(value):
        return ""
    if math.isinf(value):
        raise ValueError("refusing to write an infinite value to a CSV")
    text = "%.12g" % value
    return "0" if text == "-0" else text


def csv_text(result):
    """The CSV of a FigureResult as text."""
    lines = [",".join(result.columns)]
    lines.extend(",".join(format_number(v) for v in row) for row in result.data.tolist())
    return "\n".join(lines) + "\n"


def write_csv(result, path):
    atomic_write_text(path, csv_text(result))
