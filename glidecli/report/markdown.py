"""The small Markdown subset of the errata (glidecli/data/ERRATA.md): parsed into blocks, rendered
as escaped HTML, or reduced to plain text for the PDF.
"""
from __future__ import annotations

import html
import re

from ..writers.notation import html as typeset
from ..writers.notation import mathtext

# --------------------------------------------------------------------------- Markdown
_HEADING = re.compile(r"^(#{1,6})\s+(.*?)\s*#*\s*$")
_ITEM = re.compile(r"^(\s*)([-*+]|\d+[.)])\s+(.*)$")
_FENCE = re.compile(r"^\s*```")
_INLINE = re.compile(r"`([^`]+)`|\*\*(.+?)\*\*|\[([^\]]+)\]\(([^)\s]*)\)")


_DEVELOPER = re.compile(r"tests/|::|\.py\b|^glidecli |scipy\.|^test_|--")


def is_developer(code):
    """Is a code span developer material (a test, a file, a command, a library function)
    rather than a formula as the report prints it?"""
    return bool(_DEVELOPER.search(code))


_REFERENCE = re.compile(r"\*\*(E\d+)\*\*|(?<![\w*])(E\d{1,2})(?![\w(*])")


def _typeset_prose(text):
    """Prose typeset (:mod:`.notation`), an erratum's number (E12, not the function E1(x)) as
    it stands rather than as the formula E with subscript 12."""
    out, pos = [], 0
    for m in _REFERENCE.finditer(text):
        out += [typeset(text[pos:m.start()]), html.escape(m.group(1) or m.group(2))]
        pos = m.end()
    return "".join(out) + typeset(text[pos:])


def inline_markdown(text, math=False):
    """Escape ``text`` and render `code`, **bold** and [links](x) (as their text only, so the
    page names no URL).  ``math``: the prose and the code spans that are not developer
    material typeset (:mod:`.notation`), formulas as MathML."""
    escape = _typeset_prose if math else html.escape
    out, pos = [], 0
    for m in _INLINE.finditer(text):
        out.append(escape(text[pos:m.start()]))
        if m.group(1) is not None:
            code = m.group(1)
            out.append(f"<code>{html.escape(code)}</code>" if not math or is_developer(code)
                       else typeset(code))
        elif m.group(2) is not None:
            out.append(f"<strong>{inline_markdown(m.group(2), math)}</strong>")
        else:
            out.append(inline_markdown(m.group(3), math))
        pos = m.end()
    out.append(escape(text[pos:]))
    return "".join(out)


def plain_markdown(text):
    """The text of inline Markdown without its markers: `code` and **bold** as their text,
    [links](x) as their text only."""
    return _INLINE.sub(lambda m: m.group(1) or plain_markdown(m.group(2) or m.group(3) or ""),
                       text)


def mathtext_markdown(text):
    """Inline Markdown for the PDF: its markers dropped, its formulas as mathtext words; an
    erratum's number (**E12**) as it stands, not as the formula E with subscript 12."""
    out, pos = [], 0
    for m in _REFERENCE.finditer(text):
        out += [mathtext(plain_markdown(text[pos:m.start()])), m.group(1) or m.group(2)]
        pos = m.end()
    return "".join(out) + mathtext(plain_markdown(text[pos:]))


# --------------------------------------------------------------------------- the errata
PROOFS_HEADING = "Where each correction is proved"
_TESTS = re.compile(r"\s*(?:Tests?|Test and claim|Tests and claims?)?:?\s*((?:`[^`]*`[,;]?\s*"
                    r"(?:and\s+|claims?\s+`[^`]*`[,;]?\s*|in\s+`[^`]*`\s*|\([^)]*\)\s*)*)+)\.?\s*$")
_LABEL = re.compile(r"\*\*(E\d+)\*\*")


def _split_proof(item):
    """(the item without its closing "Test: `...`" sentence, [developer code spans])."""
    cut = re.search(r"\s(Tests?|Test and claim)s?:?\s", item)
    if cut is None:
        return item, []
    tail = item[cut.start():]
    spans, kind, end = [], "", 0
    for m in re.finditer(r"`([^`]+)`", tail):        # "claims `a`, `b`": claim a, claim b
        between = tail[end:m.start()]
        found = re.search(r"\b(claim|column)s?\s*$", between)
        kind = found.group(1) + " " if found else kind if re.fullmatch(r",\s*|\s+and\s+",
                                                                         between) else ""
        spans.append(kind + m.group(1))
        end = m.end()
    spans += [f"claim {c}" for c in re.findall(r"claims? `([^`]+)`", item[:cut.start()])]
    head = item[:cut.start()].rstrip()
    head = re.sub(r";?\s*claims?\s+`[^`]+`(?:,\s*`[^`]+`)*(?:\s+in\s+`[^`]+`)?\.?$", ".", head)
    return head if head.endswith(".") else head + ".", spans


def report_errata(text):
    """The errata as the report shows them: no test paths (they move to the appendix, see
    :func:`errata_proofs`), no table of the tests."""
    out, skip = [], False
    for line in text.replace("\r\n", "\n").split("\n"):
        m = _HEADING.match(line)
        if m:
            skip = m.group(2).strip() == PROOFS_HEADING
        if not skip:
            out.append(line)
    blocks = []
    for block in markdown_blocks("\n".join(out)):
        if block[0] == "list":
            block = ("list", block[1], [_split_proof(item)[0] for item in block[2]])
        blocks.append(block)
    return blocks


def errata_proofs(text):
    """[(erratum, [tests])]: the tests (and claims) that prove each erratum, from the items'
    closing "Test:" sentences and the table of the tests."""
    proofs: list[tuple[str, list[str]]] = []
    skip = False
    for block in markdown_blocks(text):
        if block[0] == "heading":
            skip = plain_markdown(block[2]).strip() == PROOFS_HEADING
        elif block[0] == "list":
            for item in block[2]:
                label = _LABEL.search(item)
                spans = _split_proof(item)[1]
                if label and spans:
                    proofs.append((label.group(1), spans))
        elif block[0] == "table" and skip:
            proofs += [(plain_markdown(r[0]), re.findall(r"`([^`]+)`", r[1])) for r in block[2]
                       if len(r) > 1]
    return proofs


def markdown_blocks(text):
    """A small Markdown subset parsed into blocks: ("heading", level, text), ("para", text),
    ("list", ordered, [items]), ("code", text), ("table", head, rows); inline markup is left
    in the texts."""
    blocks = []
    lines = text.replace("\r\n", "\n").split("\n")
    i = 0
    while i < len(lines):
        if not lines[i].strip():
            i += 1
            continue
        block, i = _block_at(lines, i)
        blocks.append(block)
    return blocks


def _block_at(lines, i):
    """The block that starts at line ``i`` (not blank), and the index of the line after it."""
    line = lines[i]
    if _FENCE.match(line):
        return _code_block(lines, i)
    m = _HEADING.match(line)
    if m:
        return ("heading", len(m.group(1)), m.group(2)), i + 1
    if _is_table_row(line):
        return _table_block(lines, i)
    if _ITEM.match(line):
        return _list_block(lines, i)
    return _paragraph_block(lines, i)


def _is_table_row(line):
    return line.lstrip().startswith("|")


def _code_block(lines, i):
    """A fenced code block from its opening fence at ``i`` to its closing fence (or the end)."""
    body = []
    i += 1
    while i < len(lines) and not _FENCE.match(lines[i]):
        body.append(lines[i])
        i += 1
    return ("code", "\n".join(body)), i + 1


def _table_block(lines, i):
    """A pipe table: its first row is the head; separator rows (|---|:--:|) are dropped."""
    rows = []
    while i < len(lines) and _is_table_row(lines[i]):
        cells = [c.strip() for c in lines[i].strip().strip("|").split("|")]
        if not all(re.fullmatch(r":?-{2,}:?", c) for c in cells if c):
            rows.append(cells)
        i += 1
    return ("table", rows[0], rows[1:]), i


def _list_block(lines, i):
    """A bullet or numbered list (ordered when its first marker is a number); an indented line
    continues the item above it; a blank line or another kind of line ends the list."""
    first = _ITEM.match(lines[i])
    assert first is not None, "called at a list item"
    ordered = first.group(2)[0].isdigit()
    items = []
    while i < len(lines) and lines[i].strip():
        m = _ITEM.match(lines[i])
        if m:
            items.append(m.group(3).strip())
        elif items and (lines[i].startswith((" ", "\t"))):
            items[-1] += " " + lines[i].strip()
        else:
            break
        i += 1
    return ("list", ordered, items), i


def _paragraph_block(lines, i):
    """Lines joined up to a blank line or the start of another kind of block."""
    para = []
    while i < len(lines) and lines[i].strip() and not _starts_other_block(lines[i]):
        para.append(lines[i].strip())
        i += 1
    return ("para", " ".join(para)), i


def _starts_other_block(line):
    return bool(_HEADING.match(line) or _ITEM.match(line) or _FENCE.match(line)
                or _is_table_row(line))


def markdown_html(text, shift=2, blocks=None, math=False):
    """A small Markdown subset as HTML: ATX headings (shifted down ``shift`` levels), bullet and
    numbered lists with indented continuation lines, paragraphs, fenced code, `code`, **bold**,
    pipe tables.  Everything is escaped; raw HTML in the source shows as text.  ``blocks``:
    already parsed blocks instead of ``text``; ``math``: the formulas typeset."""
    blocks = markdown_blocks(text) if blocks is None else blocks
    return "\n".join(_BLOCK_HTML.get(block[0], _paragraph_html)(block, shift, math)
                     for block in blocks)


def _code_html(block, shift, math=False):
    return "<pre><code>" + html.escape(block[1]) + "</code></pre>"


def _heading_html(block, shift, math=False):
    level = min(block[1] + shift, 6)
    return f"<h{level}>{inline_markdown(block[2], math)}</h{level}>"


def _pipe_table_html(block, shift, math=False):
    head, body = block[1], block[2]
    table = ("<table class=\"md\"><thead><tr>"
             + "".join(f"<th>{inline_markdown(c, math)}</th>" for c in head)
             + "</tr></thead><tbody>"
             + "".join("<tr>" + "".join(f"<td>{inline_markdown(c, math)}</td>" for c in r)
                       + "</tr>" for r in body)
             + "</tbody></table>")
    return f'<div class="scroll">{table}</div>' if math else table


def _list_html(block, shift, math=False):
    tag = "ol" if block[1] else "ul"
    return (f"<{tag}>" + "".join(f"<li>{_item_html(t, math)}</li>" for t in block[2])
            + f"</{tag}>")


ERRATUM_PARTS = ("Printed", "Corrected", "Proof")


def _item_html(text, math):
    """A list item; an erratum written "... Printed: ... Corrected: ... Proof: ..." as its
    lead and a definition list of the three."""
    parts = re.split(r"\s(" + "|".join(ERRATUM_PARTS) + r"):\s", " " + text)
    if not math or len(parts) < 3:
        return inline_markdown(text, math)
    lead = inline_markdown(parts[0].strip(), math)
    pairs = "".join(f"<dt>{parts[k]}</dt><dd>{inline_markdown(parts[k + 1].strip(), math)}</dd>"
                    for k in range(1, len(parts) - 1, 2))
    return f'{lead}<dl class="errata">{pairs}</dl>'


def _paragraph_html(block, shift, math=False):
    return f"<p>{inline_markdown(block[1], math)}</p>"


_BLOCK_HTML = {"code": _code_html, "heading": _heading_html, "table": _pipe_table_html,
               "list": _list_html}      # and paragraphs
