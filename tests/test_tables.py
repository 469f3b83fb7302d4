"""The one table renderer (glidecli.writers.tables): its Markdown escaping, its CSV dialect and
its aligned text."""
import csv
import io

import pytest

from glidecli.writers import tables


# ------------------------------------------------------------------------------- markdown
@pytest.mark.parametrize("cell, written", [
    ("a | b", r"a \| b"),                      # a pipe would split the cell in two
    ("C:\\path", r"C:\\path"),                 # a backslash is doubled, never an escape
    ("back\\|slash", r"back\\\|slash"),        # ... even right before a pipe
    ("two\nlines", "two lines"),               # a line break would end the row
    ("  lots \t of\r\n space ", "lots of space"),
    (3, "3"),
    ("", ""),
])
def test_md_cell_escapes_pipes_backslashes_and_line_breaks(cell, written):
    assert tables.md_cell(cell) == written


def _md_cells(line):
    """The cells of a Markdown table line, splitting at unescaped pipes only."""
    cells, cell, k = [], "", 1
    body = line.strip()
    while k < len(body) - 1:
        if body[k] == "\\":
            cell += body[k:k + 2]
            k += 2
            continue
        if body[k] == "|":
            cells.append(cell.strip())
            cell = ""
        else:
            cell += body[k]
        k += 1
    return cells + [cell.strip()]


def test_markdown_table_keeps_its_columns_whatever_the_cells_hold():
    text = tables.markdown(("name", "value"), [("a|b", "1"), ("x\\", "two\nlines"), ("", "3")],
                           "lr")
    lines = text.splitlines()
    assert text.endswith("\n") and len(lines) == 5
    assert lines[0] == "| name | value |"
    assert lines[1] == "|---|---:|"
    assert lines[2] == r"| a\|b | 1 |"
    assert lines[3] == r"| x\\ | two lines |"
    assert lines[4] == "|  | 3 |"
    assert all(len(_md_cells(line)) == 2 for line in lines)


def test_markdown_default_alignment_and_a_bad_one():
    assert tables.markdown(("a", "b", "c"), []) == "| a | b | c |\n|---|---|---|\n"
    with pytest.raises(ValueError, match="per column"):
        tables.markdown(("a", "b"), [], "l")
    with pytest.raises(ValueError, match="per column"):
        tables.markdown(("a", "b"), [], "lc")


# ------------------------------------------------------------------------------------ csv
def test_csv_quotes_what_needs_quoting_and_ends_lines_with_lf():
    rows = [("plain", "1,5", 'say "hi"', "two\nlines", ""), (1, 2.5, None, "x", "y")]
    text = tables.csv_text(("a", "b", "c", "d", "e"), rows)
    assert "\r" not in text and text.endswith("\n")
    assert text.split("\n")[1] == 'plain,"1,5","say ""hi""","two'
    assert text.endswith("1,2.5,,x,y\n")
    back = list(csv.reader(io.StringIO(text, newline="")))
    assert back[0] == ["a", "b", "c", "d", "e"]
    assert back[1] == ["plain", "1,5", 'say "hi"', "two\nlines", ""]
    assert back[2] == ["1", "2.5", "", "x", "y"]


def test_csv_of_no_rows_is_its_header():
    assert tables.csv_text(("a", "b"), []) == "a,b\n"


# ----------------------------------------------------------------------------------- text
def test_text_aligns_columns_left_and_right_and_strips_line_ends():
    text = tables.text(("name", "unit", "value"), [("x", "m", "1.5"), ("longer", "", "-12")],
                       "llr")
    assert text == ("name    unit  value\n"
                    "x       m       1.5\n"
                    "longer          -12\n")


def test_text_without_head_with_indent_gap_and_minimum_widths():
    text = tables.text(None, [("a", "bb"), ("ccc", "")], gap=" | ", indent="  ")
    assert text == "  a   | bb\n  ccc |\n"
    wide = tables.text(("k",), [("1",), ("22",)], "r", min_widths=[5])
    assert wide == "    k\n    1\n   22\n"


def test_text_keeps_trailing_blanks_when_asked():
    rows = [("1", "2"), ("3", "")]
    assert tables.text(("a", "b"), rows, "rr", gap=" ", min_widths=[3, 3],
                       strip=False) == "  a   b\n  1   2\n  3    \n"
    assert tables.text(("a", "b"), rows, "rr", gap=" ", min_widths=[3, 3]).splitlines()[-1] \
        == "  3"


def test_text_of_nothing_is_empty():
    assert tables.text(None, []) == ""
    assert tables.text(("a",), []) == "a\n"



def test_reflow_wraps_only_the_long_lines_at_spaces_under_their_own_indent():
    from glidecli.writers.tables import reflow

    text = "short\n  edges: undershoot -5.6643 deg (10 g), skip band start -6.4760 deg (11 g)"
    out = reflow(text, 30).split("\n")
    assert out[0] == "short" and all(len(line) <= 30 for line in out)
    assert out[1].startswith("  edges:") and all(line.startswith("    ") for line in out[2:])
    assert " ".join(out).split() == text.split()
    assert reflow(text, None) == text


def test_packed_keeps_each_item_whole():
    from glidecli.writers.tables import packed

    items = ["closed_form 5.39281", "flat 25.4629", "spherical 9.96034", "x" * 40]
    lines = packed(items, 40)
    assert lines == ["  closed_form 5.39281   flat 25.4629", "  spherical 9.96034",
                     "  " + "x" * 40]
