"""Regression guard of glidecli's outputs beside the figure CSVs (those are test_golden's):
what a refactoring must leave unchanged, against tests/snapshot/, taken from the code before
it (regenerate deliberately with ``make snapshot``, after a reviewed change of output).

Exact where exactness holds on every machine, within a stated relative tolerance where it
cannot: numpy's SIMD kernels differ from CPU to CPU in the last ulp, and an adaptive
integration carries such a difference into a number's last digits, so raw bytes hold on one
machine only (``make test-baseline-cpu`` runs this module with numpy's dispatch limited to its
baseline).  Compared:

- every figure's drawn text (each ``<text>`` string and ``aria-label`` of the SVG that
  `glidecli fig N --format svg` writes, in document order: labels, tick labels, legend
  entries, notes, the title) exactly;
- `glidecli verify --format csv`: the columns, the figures, curves, quantities, measures and
  notes exactly, the pass/fail verdict of each row exactly, its numbers within
  :data:`RTOL` (relative) plus :data:`ATOL` (the deviations are relative numbers themselves:
  a verification of 4e-12 is a difference of near-equal integrations, whose last digits no
  CPU guarantees);
- `glidecli simulate examples/*.yaml`: its text summary exactly, and each case's
  ``CASE-summary.csv`` and ``CASE-corridor.csv`` (the numbers of the ``--summary csv``
  table, whose relative columns are their ratios) within :data:`RTOL`;
- `glidecli list`, `glidecli columns` and `glidecli claims` exactly.

The costly inputs are the session's (conftest ``rendered``, ``examples_at_once``,
``claim_results``); only the verify table is computed here (~15 CPU-s: every figure's checks,
which no other test runs whole).
"""
from __future__ import annotations

import csv
import json
import math
import os
import pathlib
import xml.etree.ElementTree as ET

import pytest
from helpers import EXAMPLES, run_cli

from glidecli.spec import load_spec

SNAPSHOT = pathlib.Path(__file__).parent / "snapshot"
NUMBERS = list(load_spec().figures)
WRITE = os.environ.get("GLIDECLI_SNAPSHOT") == "write"     # `make snapshot`
# Measured on one machine, numpy's dispatch to AVX-512 against its baseline (make
# test-baseline-cpu): the verify table's numbers moved by up to 2.2e-15 absolute (0.5% of a
# verification of 4.5e-14; 4.7e-12 relative of the larger numbers), every other output not at all.
RTOL = 1e-10      # relative: a number's last digits may differ from CPU to CPU
ATOL = 2e-14      # absolute, for the verify table's deviations (failure above 1e-7)


def _compare_text(name, new):
    """``new`` is tests/snapshot/NAME exactly (``make snapshot``: becomes it)."""
    path = SNAPSHOT / name
    if WRITE:
        path.parent.mkdir(parents=True, exist_ok=True)
        path.write_text(new, encoding="utf-8", newline="")
        return
    assert path.exists(), f"no snapshot {name}: run `make snapshot` deliberately"
    old = path.read_text(encoding="utf-8")
    if new != old:
        new_lines, old_lines = new.splitlines(), old.splitlines()
        first = next((k for k, (a, b) in enumerate(zip(new_lines, old_lines)) if a != b),
                     min(len(new_lines), len(old_lines)))
        pytest.fail(f"{name} changed at line {first + 1}:\n"
                    f"  was: {old_lines[first] if first < len(old_lines) else '(end)'}\n"
                    f"  now: {new_lines[first] if first < len(new_lines) else '(end)'}")


def _number(cell):
    try:
        value = float(cell)
    except ValueError:
        return None
    return value if cell.strip() else None


def _compare_table(name, new, atol=0.0, verdicts=None):
    """The CSV ``new`` against tests/snapshot/NAME: the same header, rows and text cells
    exactly, numbers within RTOL (relative, of the larger) + ``atol``; ``verdicts(row)`` (a
    dict of the header's names) the same for every row."""
    path = SNAPSHOT / name
    if WRITE:
        return _compare_text(name, new)
    assert path.exists(), f"no snapshot {name}: run `make snapshot` deliberately"
    old_rows = list(csv.reader(path.read_text(encoding="utf-8").splitlines()))
    new_rows = list(csv.reader(new.splitlines()))
    assert new_rows[:1] == old_rows[:1], f"{name}: the columns changed"
    assert len(new_rows) == len(old_rows), f"{name}: {len(old_rows)} rows, now {len(new_rows)}"
    head = old_rows[0]
    for k, (now, was) in enumerate(zip(new_rows[1:], old_rows[1:]), start=2):
        where = f"{name} line {k}"
        assert len(now) == len(was), f"{where}: {was} -> {now}"
        for column, a, b in zip(head, now, was):
            x, y = _number(a), _number(b)
            if y is None or math.isnan(y):
                assert a == b, f"{where}, {column}: {b!r} -> {a!r}"
                continue
            assert x is not None, f"{where}, {column}: {b!r} -> {a!r}"
            bound = RTOL * max(abs(x), abs(y)) + atol
            assert abs(x - y) <= bound, f"{where}, {column}: {b} -> {a} (more than {bound:.3g})"
        if verdicts is not None:
            assert verdicts(dict(zip(head, now))) == verdicts(dict(zip(head, was))), \
                f"{where}: the verdict changed: {was} -> {now}"


# --------------------------------------------------------------------------- the figures
def svg_strings(svg):
    """The strings of an SVG as a reader finds them, in document order: each <text>
    element's text and each group's aria-label (a mathtext label is drawn as glyphs, named
    by its group's aria-label)."""
    strings = []
    for element in ET.fromstring(svg).iter():
        if element.tag.rsplit("}", 1)[-1] == "text":
            strings.append("".join(element.itertext()))
        if "aria-label" in element.attrib:
            strings.append(element.attrib["aria-label"])
    return strings


@pytest.mark.slow           # conftest ``rendered``: every figure drawn (shared, ~9 CPU-s)
@pytest.mark.parametrize("n", NUMBERS)
def test_figure_text_is_the_snapshot(rendered, n):
    lines = [json.dumps(s, ensure_ascii=False) for s in svg_strings(rendered[n].svg)]
    _compare_text(f"figures/fig{n:02d}.txt", "".join(f"{line}\n" for line in lines))


# --------------------------------------------------------------------------- the commands
@pytest.mark.parametrize("command", ["list", "columns"])
def test_listing_is_the_snapshot(command):
    status, out, err = run_cli(command)
    assert status == 0, err
    _compare_text(f"{command}.txt", out)


@pytest.mark.slow           # conftest ``claim_results``: the claims evaluated (shared)
def test_claims_are_the_snapshot(claim_results):
    from glidecli.statements import render

    _compare_text("claims.txt", render(claim_results, "text"))   # `glidecli claims` | cat


def _fails(row):
    """The row's verdict as `glidecli verify` gives it (glidecli.checks.is_failure)."""
    value = row["verification"]
    return value != "" and not float(value) <= 1e-7


@pytest.mark.slow           # ~15 CPU-s: every figure's checks
def test_verify_table_is_the_snapshot(tmp_path):
    from glidecli.checks import VERIFICATION_LIMIT

    assert VERIFICATION_LIMIT == 1e-7       # the verdict of _fails
    status, out, err = run_cli("verify", "--format", "csv", "--out", tmp_path, "--jobs", 1)
    assert status == 0, err
    _compare_table("verify.csv", out, atol=ATOL, verdicts=_fails)


@pytest.mark.slow           # conftest ``examples_at_once``: every example simulated (shared)
def test_simulate_summaries_are_the_snapshot(examples_at_once):
    result, out = examples_at_once
    assert result.exit_code == 0, result.output
    _compare_text("simulate.txt", result.stdout)
    for example in EXAMPLES:
        for suffix in ("summary", "corridor"):
            path = out / f"{example.stem}-{suffix}.csv"
            name = f"simulate/{path.name}"
            if path.exists() or (SNAPSHOT / name).exists():
                assert path.exists(), f"{path.name} is no longer written"
                _compare_table(name, path.read_text(encoding="utf-8"))
