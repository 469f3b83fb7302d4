"""Hostile input: a corpus of bad specs and command lines, and random mutations of the default
spec (hypothesis).  Every failure must exit 2 (spec or usage) or 1 (I/O) with one line on
stderr that names the file, line and key where there is one, no traceback, and no file
created or changed in the output folder.

The CLI runs in-process through ``glidecli.cli.main`` (the console script's entry point) inside
click's CliRunner isolation, so the exit-status mapping and the stderr line are the real ones.
"""
from __future__ import annotations

import copy
import math
import os
import re
import socket
import tempfile
from dataclasses import dataclass
from pathlib import Path

import pytest
from click.testing import CliRunner
from helpers import (
    BOMB_FIELDS,
    FUZZ,
    alias_bomb,
    bomb_spec,
    canonical_tree,
    dump,
    memory_cap,
    no_hang,
    plain,
    signals_restored,
)
from hypothesis import HealthCheck, event, given, settings
from hypothesis import strategies as st

from glidecli.cli import main
from glidecli.spec import load_spec, parse_yaml

DECLARED = sorted(load_spec().figures)
FIG_NAME = re.compile(r"^fig\d\d\.(csv|png|svg|pdf)$")


# --------------------------------------------------------------------------- helpers
def run(argv):
    """(exit status, stdout, stderr) of ``glidecli ARGV``, run in-process through main()."""
    runner = CliRunner()
    with signals_restored(), runner.isolation() as (out, err, _):
        try:
            main([str(a) for a in argv])
            status = 0
        except SystemExit as exc:
            status = exc.code if isinstance(exc.code, int) else 1
    return status, out.getvalue().decode(errors="replace"), err.getvalue().decode(errors="replace")


CANONICAL_TREE = canonical_tree()
CANONICAL = dump(CANONICAL_TREE)


def snapshot(folder):
    """Every entry of ``folder`` (hidden ones too) with its bytes and mtime; None if absent."""
    folder = Path(folder)
    try:
        folder.stat()
    except OSError:       # absent, or not even a valid name (ENAMETOOLONG, ENOTDIR)
        return None
    if not folder.is_dir():
        return ("file", folder.read_bytes(), folder.stat().st_mtime_ns)
    return {p.name: (p.read_bytes() if p.is_file() else "dir", p.stat().st_mtime_ns)
            for p in folder.iterdir()}


def populate(out, numbers):
    """An output folder with old files that a failing run must leave alone."""
    out.mkdir(parents=True, exist_ok=True)
    for n in numbers:
        (out / f"fig{n:02d}.csv").write_bytes(b"old,csv\n1,2\n")
        (out / f"fig{n:02d}.png").write_bytes(b"old png")
    (out / "notes.txt").write_text("keep me\n")


_TOKEN = re.compile(r"([^.\[\]]+)|\[(\d+)\]")


def line_of(text, keypath):
    """The line where ``keypath`` (``figures.5.grid.u.n``, ``...K_B[0]``) sits in ``text``."""
    node, line = parse_yaml(text, "<t>"), None
    for name, index in _TOKEN.findall(keypath):
        if index:
            i = int(index)
            line, node = node.lines[i], node[i]
            continue
        key = name
        if key not in node and key.lstrip("-").isdigit() and int(key) in node:
            key = int(key)
        line, node = node.lines[key], node[key]
    return line


def bind_socket(path):
    """A Unix socket file at ``path`` (AF_UNIX paths have at most 107 bytes)."""
    if len(os.fsencode(path)) > 100:
        pytest.skip("the temporary path is too long for a Unix socket")
    with socket.socket(socket.AF_UNIX) as sock:
        sock.bind(str(path))


def one_error_line(err):
    lines = err.strip().splitlines()
    assert len(lines) == 1, f"expected one line on stderr, got:\n{err}"
    assert "Traceback" not in err
    assert lines[0].startswith("glidecli: error: "), lines[0]
    return lines[0]


# --------------------------------------------------------------------------- the corpus
def setp(path, value):
    """A mutation of the spec tree: set ``a.b.c`` (figure numbers as ints) to ``value``."""
    def mutate(tree):
        *parents, last = [int(p) if p.isdigit() else p for p in path.split(".")]
        node = tree
        for p in parents:
            node = node[p]
        node[last] = value
    return mutate


def delp(path):
    def mutate(tree):
        *parents, last = [int(p) if p.isdigit() else p for p in path.split(".")]
        node = tree
        for p in parents:
            node = node[p]
        del node[last]
    return mutate


def first_fig(tree):
    return tree["figures"][DECLARED[0]]


@dataclass
class Case:
    id: str
    status: int
    words: tuple = ()                 # substrings of the error line
    mutate: object = None             # tree -> None (structural change of the default spec)
    text: object = None               # canonical text -> text, or bytes for the file itself
    args: tuple = ("fig", "{fig}", "--spec", "{spec}", "--out", "{out}")
    fig: int = 5                      # the figure the command asks for
    needs: int | None = None          # a figure that must be declared in the default spec
    key: str | None = None            # the key path the error must name (prefix)
    at: tuple | None = None           # (substring, occurrence): the line the error must name
    has_line: bool = False            # the error names a line (where the exact one is moot)
    spec_named: bool = True           # the error line names the spec file
    setup: object = None              # tmp folder -> None (a FIFO, a socket...)
    words_key: str | None = None      # the key path the error names (where parse_yaml fails)


def xfail_unless(n):
    return [] if n in DECLARED else [
        pytest.mark.xfail(strict=False, reason=f"figure {n} not implemented yet")]


def fig_case(n, id, path, value, key, words, status=2):
    """A domain check of figure ``n``: set ``figures.n.path`` and expect an error at ``key``."""
    return pytest.param(Case(id, status, words, mutate=setp(f"figures.{n}.{path}", value),
                             fig=n, needs=n, key=f"figures.{n}.{key}"),
                        id=id, marks=xfail_unless(n))


def tag(text):
    return text.replace("\n  g_ft_s2:", "\n  g_ft_s2: !!python/object/apply:os.system "
                        "['touch PWNED']\n  g_old:", 1)


BILLION_LAUGHS = "a: &a [lol,lol,lol,lol,lol,lol,lol,lol,lol]\n" + "".join(
    f"{chr(98 + i)}: &{chr(98 + i)} [{', '.join(['*' + chr(97 + i)] * 9)}]\n" for i in range(8))

CASES = [
    # ---- malformed YAML, tabs, duplicates, code
    Case("malformed-yaml", 2, ("malformed YAML",),
         text=lambda t: t.replace("caption: ", "caption: [unclosed ", 1), has_line=True),
    Case("unclosed-flow-mapping", 2, ("malformed YAML",), text=lambda t: t + "extra: {a: 1\n"),
    Case("tab-indentation", 2, ("malformed YAML", "tab"),
         text=lambda t: t.replace("\n  g_ft_s2:", "\n\tg_ft_s2:", 1), at=("\tg_ft_s2", 1)),
    Case("duplicate-constant", 2, ("constants.lambda_ft: duplicate key (first on line 2)",),
         text=lambda t: t.replace("constants:\n", "constants:\n  lambda_ft: 1\n", 1),
         at=("lambda_ft:", 2)),
    Case("duplicate-figure", 2, ("figures.5: duplicate key (first on line",), fig=1,
         text=lambda t: t + "  5:\n    caption: again\n", at=("  5:\n", 2)),
    Case("duplicate-figure-leading-zero", 2, ("figures.5: duplicate key (first on line",),
         fig=1, text=lambda t: t + "  05:\n    caption: again\n", at=("  05:\n", 1)),
    Case("duplicate-grid-key", 2, ("figures.5.grid.u.n: duplicate key (first on line",),
         text=lambda t: re.sub(r"(\n  5:\n(?:    .*\n)*?        n: .*\n)",
                               r"\g<1>        n: 1234567\n", t, count=1), at=("n: 1234567", 1)),
    # ---- huge integers (OverflowError in math.isfinite; ValueError of the int-string limit)
    Case("constant-2-to-the-1024", 2, ("number too large",),
         mutate=setp("constants.lambda_ft", 2**1024), key="constants.lambda_ft"),
    Case("param-huge-negative", 2, ("number too large",), fig=6,
         mutate=setp("figures.6.params.CD0", -(2**1100)), key="figures.6.params.CD0"),
    Case("family-item-huge", 2, ("number too large",), fig=1,
         mutate=setp("figures.1.family.C", [1, 2**1024]), key="figures.1.family.C[1]"),
    Case("xlim-item-huge", 2, ("number too large",),
         mutate=setp("figures.5.plot.xlim", [0, 2**1024]), key="figures.5.plot.xlim[1]"),
    Case("n-huge", 2, ("number too large",), mutate=setp("figures.5.grid.u.n", 2**1500),
         key="figures.5.grid.u.n"),
    Case("constant-5000-digits", 2, ("number too large",),
         text=lambda t: t.replace("lambda_ft: 23200", "lambda_ft: " + "7" * 5000, 1),
         at=("lambda_ft: 7", 1), words_key="constants.lambda_ft"),
    Case("caption-4301-digits", 2, ("number too large",),
         text=lambda t: t.replace("caption: ", "caption: " + "1" * 4301 + " #", 1),
         at=("caption: 1", 1), words_key="figures.1.caption"),
    Case("family-item-5000-digits", 2, ("number too large",), fig=1,
         text=lambda t: re.sub(r"(\n    family:\n      C:\n      - )", r"\g<1>" + "9" * 5000
                               + r"\n      - ", t, count=1),
         at=("- 9999", 1), words_key="figures.1.family.C[0]"),
    Case("hex-integer-huge", 2, ("number too large",),
         text=lambda t: t.replace("lambda_ft: 23200", "lambda_ft: 0x" + "f" * 4000, 1),
         at=("lambda_ft: 0x", 1), words_key="constants.lambda_ft"),
    Case("section-hex-huge", 2, ("number too large",),
         text=lambda t: re.sub(r"section: '?[0-9.]+'?", "section: 0x" + "f" * 40, t, count=1),
         at=("section: 0x", 1), words_key="figures.1.section"),
    Case("python-tag-not-evaluated", 2, ("malformed YAML",), text=tag),
    Case("billion-laughs", 2, ("unknown key",), text=lambda t: BILLION_LAUGHS + t, key="a"),
    Case("recursive-alias", 2, ("malformed YAML",), text=lambda t: "a: &x [*x]\n" + t),
    Case("deeply-nested-flow", 2, ("malformed YAML",), text=lambda t: "[" * 5000 + "]" * 5000),
    Case("deeply-nested-block", 2, ("malformed YAML",), text=lambda t: "- " * 5000 + "1\n"),
    Case("two-documents", 2, ("malformed YAML",), text=lambda t: t + "---\n" + t),
    Case("not-utf8", 2, ("not UTF-8",), text=b"constants: \xff\xfe\n"),
    Case("empty-file", 2, ("must be a mapping",), text=b""),
    Case("top-level-list", 2, ("must be a mapping",), text=b"- 1\n- 2\n"),
    # ---- unknown and missing keys
    Case("unknown-top-level-key", 2, ("unknown key",), mutate=setp("colour", "red"), key="colour"),
    Case("unknown-constant", 2, ("unknown constant",), mutate=setp("constants.g_si", 9.8),
         key="constants.g_si"),
    Case("unknown-figure-key", 2, ("unknown key",), mutate=setp("figures.5.colour", "red"),
         key="figures.5.colour"),
    Case("unknown-grid-key", 2, ("unknown key",), mutate=setp("figures.5.grid.u.step", 0.1),
         key="figures.5.grid.u.step"),
    Case("unknown-plot-key", 2, ("unknown key",), mutate=setp("figures.5.plot.colour", "red"),
         key="figures.5.plot.colour"),
    Case("missing-caption", 2, ("missing key 'caption'",), mutate=delp("figures.5.caption"),
         key="figures.5"),
    Case("missing-constants", 2, ("missing key 'constants'",), mutate=delp("constants")),
    Case("missing-grid-n", 2, ("missing key 'n'",), mutate=delp("figures.5.grid.u.n"),
         key="figures.5.grid.u"),
    # ---- wrong types, strings for numbers
    Case("family-not-a-mapping", 2, ("expected a mapping",), fig=1,
         mutate=setp("figures.1.family", [1, 2]), key="figures.1.family"),
    Case("family-a-string", 2, ("expected a list of numbers",), fig=1,
         mutate=setp("figures.1.family.C", "1, 2"), key="figures.1.family.C"),
    Case("grid-a-list", 2, ("expected a mapping with start",),
         mutate=setp("figures.5.grid.u", [0, 3]), key="figures.5.grid.u"),
    Case("caption-a-list", 2, ("expected text",), mutate=setp("figures.5.caption", ["a"]),
         key="figures.5.caption"),
    Case("figure-entry-a-list", 2, ("expected a mapping",), mutate=setp("figures.5", [1]),
         key="figures.5"),
    Case("xlim-a-number", 2, ("expected [low, high]",), mutate=setp("figures.5.plot.xlim", 3),
         key="figures.5.plot.xlim"),
    Case("xlim-reversed", 2, ("low must be below high",),
         mutate=setp("figures.5.plot.xlim", [3, 0]), key="figures.5.plot.xlim"),
    Case("xscale-unknown", 2, ("must be one of",), mutate=setp("figures.5.plot.xscale", "symlog"),
         key="figures.5.plot.xscale"),
    Case("invert-x-a-number", 2, ("true or false",), mutate=setp("figures.5.plot.invert_x", 3),
         key="figures.5.plot.invert_x"),
    Case("n-a-string", 2, ("expected an integer",), mutate=setp("figures.5.grid.u.n", "301"),
         key="figures.5.grid.u.n"),
    Case("family-value-a-string", 2, ("expected a number",), fig=1,
         mutate=setp("figures.1.family.C", [0, "4"]), key="figures.1.family.C[1]"),
    Case("family-value-a-bool", 2, ("expected a number",), fig=1,
         mutate=setp("figures.1.family.C", [True]), key="figures.1.family.C[0]"),
    Case("constant-a-string", 2, ("expected a number",),
         mutate=setp("constants.lambda_ft", "23200 ft"), key="constants.lambda_ft"),
    Case("constant-null", 2, ("expected a number",), mutate=setp("constants.g_ft_s2", None),
         key="constants.g_ft_s2"),
    Case("param-a-bool", 2, ("expected a number",), fig=6,
         mutate=setp("figures.6.params.CD0", True), key="figures.6.params.CD0"),
    Case("stop-nan", 2, ("finite",), mutate=setp("figures.5.grid.u.stop", float("nan")),
         key="figures.5.grid.u.stop"),
    Case("stop-inf", 2, ("finite",), mutate=setp("figures.5.grid.u.stop", float("inf")),
         key="figures.5.grid.u.stop"),
    Case("stop-1e400", 2, ("finite",), mutate=setp("figures.5.grid.u.stop", "HUGE"),
         text=lambda t: t.replace("stop: HUGE\n", "stop: 1e400\n"), key="figures.5.grid.u.stop"),
    Case("bad-spacing", 2, ("must be one of",), mutate=setp("figures.5.grid.u.spacing", "cubic"),
         key="figures.5.grid.u.spacing"),
    # ---- empty families, repeated values
    Case("empty-family", 2, ("at least 1",), fig=1, mutate=setp("figures.1.family.C", []),
         key="figures.1.family.C"),
    Case("family-without-name", 2, ("missing key 'C'",), fig=1,
         mutate=setp("figures.1.family", {}), key="figures.1.family"),
    Case("repeated-family-values", 2, ("values repeat",), fig=1,
         mutate=setp("figures.1.family.C", [1, 1]), key="figures.1.family.C"),
    Case("no-figures", 2, ("non-empty mapping",), mutate=setp("figures", {}), key="figures"),
    # ---- grid sizes
    Case("grid-n-1", 2, (">= 2",), mutate=setp("figures.5.grid.u.n", 1), key="figures.5.grid.u.n"),
    Case("grid-n-0", 2, (">= 2",), mutate=setp("figures.5.grid.u.n", 0), key="figures.5.grid.u.n"),
    Case("grid-n-negative", 2, (">= 2",), mutate=setp("figures.5.grid.u.n", -300),
         key="figures.5.grid.u.n"),
    Case("grid-n-above-1e6", 2, ("at most 20,000 points per curve",),
         mutate=setp("figures.5.grid.u.n", 1_000_001),
         key="figures.5.grid.u.n"),
    Case("grid-n-1e9", 2, ("at most 20,000 points per curve",),
         mutate=setp("figures.5.grid.u.n", 10**9),
         key="figures.5.grid.u.n"),
    Case("grid-n-fraction", 2, ("expected an integer",), mutate=setp("figures.5.grid.u.n", 2.5),
         key="figures.5.grid.u.n"),
    Case("grid-empty-range", 2, ("differ",), mutate=setp("figures.5.grid.u.stop", 0),
         key="figures.5.grid.u.stop"),
    # ---- zero or negative where positive is required (constants, Sec. 4)
    Case("lambda-zero", 2, ("> 0",), mutate=setp("constants.lambda_ft", 0),
         key="constants.lambda_ft"),
    Case("lambda-negative", 2, ("> 0",), mutate=setp("constants.lambda_ft", -23200),
         key="constants.lambda_ft"),
    Case("g-negative", 2, ("> 0",), mutate=setp("constants.g_ft_s2", -32.174),
         key="constants.g_ft_s2"),
    Case("u1-zero", 2, ("must be >=",), fig=3, mutate=setp("figures.3.family.u1", [0.5, 0]),
         key="figures.3.family.u1[1]"),
    Case("u1-negative", 2, ("must be >=",), fig=3, mutate=setp("figures.3.family.u1", [-1]),
         key="figures.3.family.u1[0]"),
    Case("u1-grid-negative", 2, ("must be >=",), fig=4, mutate=setp("figures.4.grid.u1.start", -1),
         key="figures.4.grid.u1.start"),
    # ---- figure numbers
    Case("figure-number-40", 2, ("integer 1-31",),
         mutate=lambda t: t["figures"].__setitem__(40, copy.deepcopy(first_fig(t))),
         key="figures.40"),
    Case("figure-number-0", 2, ("integer 1-31",),
         mutate=lambda t: t["figures"].__setitem__(0, copy.deepcopy(first_fig(t))),
         key="figures.0"),
    Case("figure-number-a-word", 2, ("integer 1-31",),
         mutate=lambda t: t["figures"].__setitem__("five", copy.deepcopy(first_fig(t))),
         key="figures.five"),
    Case("figure-not-declared", 2, ("not declared",),
         mutate=lambda t: t.__setitem__("figures", {5: t["figures"][5]}), fig=6),
    # ---- spec files that are not files
    Case("missing-spec-file", 2, ("no such spec file",),
         args=("fig", "5", "--spec", "{tmp}/nope.yaml", "--out", "{out}")),
    Case("spec-is-a-folder", 2, ("is a folder",),
         args=("fig", "5", "--spec", "{tmp}", "--out", "{out}")),
    Case("spec-is-dev-zero", 2, ("is a device",),
         args=("fig", "5", "--spec", "/dev/zero", "--out", "{out}")),
    Case("spec-is-dev-null", 2, ("is a device",),
         args=("fig", "5", "--spec", "/dev/null", "--out", "{out}")),
    Case("spec-is-a-fifo", 2, ("named pipe (FIFO)",), setup=lambda tmp: os.mkfifo(tmp / "fifo"),
         args=("fig", "5", "--spec", "{tmp}/fifo", "--out", "{out}")),
    Case("list-spec-is-a-fifo", 2, ("named pipe (FIFO)",),
         setup=lambda tmp: os.mkfifo(tmp / "fifo"), args=("list", "--spec", "{tmp}/fifo")),
    Case("spec-is-a-socket", 2, ("is a socket",), setup=lambda tmp: bind_socket(tmp / "sock"),
         args=("fig", "5", "--spec", "{tmp}/sock", "--out", "{out}")),
    Case("spec-empty-path", 2, ("--spec: empty path",),
         args=("fig", "5", "--spec", "", "--out", "{out}"), spec_named=False),
    Case("list-spec-empty-path", 2, ("--spec: empty path",), args=("list", "--spec", ""),
         spec_named=False),
    Case("list-missing-spec", 2, ("no such spec file",),
         args=("list", "--spec", "{tmp}/nope.yaml")),
    Case("all-invalid-spec", 2, ("> 0",), mutate=setp("constants.lambda_ft", 0),
         args=("all", "--spec", "{spec}", "--out", "{out}"), key="constants.lambda_ft"),
    Case("all-malformed-spec", 2, ("malformed YAML",),
         text=lambda t: t.replace("caption: ", "caption: [unclosed ", 1),
         args=("all", "--spec", "{spec}", "--out", "{out}"), has_line=True),
    # ---- command lines
    Case("unknown-figure-32", 2, ("does not exist",), args=("fig", "32", "--out", "{out}"),
         spec_named=False),
    Case("unknown-figure-0", 2, ("does not exist",), args=("fig", "0", "--out", "{out}"),
         spec_named=False),
    Case("figure-negative", 2, ("No such option",), args=("fig", "-3", "--out", "{out}"),
         spec_named=False),
    Case("figure-a-word", 2, ("is not a figure number",), args=("fig", "five", "--out", "{out}"),
         spec_named=False),
    Case("figure-missing", 2, ("Missing argument",), args=("fig", "--out", "{out}"),
         spec_named=False),
    Case("dpi-zero", 2, ("dpi",), args=("fig", "5", "--dpi", "0", "--out", "{out}"),
         spec_named=False),
    Case("dpi-huge", 2, ("dpi",), args=("fig", "5", "--dpi", "100000", "--out", "{out}"),
         spec_named=False),
    Case("format-gif", 2, ("gif",), args=("fig", "5", "--format", "gif", "--out", "{out}"),
         spec_named=False),
    Case("jobs-zero", 2, ("jobs",), args=("all", "--jobs", "0", "--out", "{out}"),
         spec_named=False),
    Case("jobs-word", 2, ("jobs",), args=("all", "--jobs", "many", "--out", "{out}"),
         spec_named=False),
    Case("unknown-option", 2, ("No such option",), args=("all", "--bogus", "--out", "{out}"),
         spec_named=False),
    Case("unknown-command", 2, ("No such command",), args=("draw", "5"), spec_named=False),
    # ---- output folders that cannot be used
    Case("out-is-a-file", 1, ("not a folder",), args=("fig", "5", "--out", "{tmp}/afile"),
         spec_named=False),
    Case("out-inside-a-file", 1, ("cannot create",), args=("fig", "5", "--out", "{tmp}/afile/sub"),
         spec_named=False),
    Case("out-name-too-long", 1, ("cannot create",),
         args=("fig", "5", "--out", "{tmp}/" + "x" * 300), spec_named=False),
    Case("out-under-proc", 1, ("cannot create",),
         args=("fig", "5", "--out", "/proc/glidecli-out/x"),
         spec_named=False),
    Case("out-unwritable-folder", 1, ("cannot write",), args=("fig", "5", "--out", "/sys/kernel"),
         spec_named=False),
    Case("all-out-is-a-file", 1, ("not a folder",), args=("all", "--out", "{tmp}/afile"),
         spec_named=False),
]

# Domain checks of Secs. 5.1-5.4 of the report: zero or negative K_B, C, K_L; entrance angles
# >= 0; K_L below the ground-clearance limit; C too small for the maxima to exist.
DOMAIN = [
    fig_case(7, "shallow-K_L-zero", "family.K_L", [5, 0], "family.K_L[1]", ("> 0",)),
    fig_case(10, "sounding-u1-negative", "grid.u1.start", -1, "grid.u1.start", (">= 0",)),
    fig_case(12, "reentry-C-zero", "family.C", [0], "family.C[0]", (">= 1",)),
    fig_case(14, "reentry-C-too-small-for-a-maximum", "grid.C.start", 0.5, "grid.C.start",
             (">= 1",)),
    fig_case(17, "reentry-C-negative", "grid.C.start", -10, "grid.C.start", (">= 1",)),
    fig_case(19, "reentry-K_B-zero", "grid.K_B.start", 0, "grid.K_B.start", ("must be >= 0.001",)),
    fig_case(20, "reentry-K_B-negative", "family.K_B", [-1], "family.K_B[0]",
             ("must be >= 0.001",)),
    fig_case(21, "reentry-K_B-zero-in-family", "family.K_B", [0.1, 0], "family.K_B[1]",
             ("must be >= 0.001",)),
    fig_case(22, "skip-entrance-angle-positive", "family.gamma1_deg", [5], "family.gamma1_deg[0]",
             ("must be <=",)),
    fig_case(22, "skip-entrance-angle-zero", "family.gamma1_deg", [-5, 0],
             "family.gamma1_deg[1]", ("must be <=",)),
    fig_case(23, "skip-K_L-below-ground-clearance", "family.K_L", [1e-3], "family.K_L",
             ("ground",)),
    fig_case(23, "skip-K_L-negative", "family.K_L", [-1], "family.K_L[0]", ("> 0",)),
    fig_case(25, "skip-entrance-angle-grid-zero", "grid.gamma1_deg.stop", 0,
             "grid.gamma1_deg.stop", ("must be <=",)),
]


_CASE_TEXTS = {}      # case id -> its spec text: each case runs in two tests


def case_text(case):
    """The spec text of a corpus case (the canonical spec mutated), made once per case."""
    if case.id not in _CASE_TEXTS:
        text = CANONICAL
        if case.mutate is not None:
            tree = copy.deepcopy(CANONICAL_TREE)
            case.mutate(tree)
            text = dump(tree)
        if case.text is not None:
            text = case.text(text)
        _CASE_TEXTS[case.id] = text
    return _CASE_TEXTS[case.id]


def materialise(case, tmp):
    """Write the case's spec and folders; returns (argv, spec path, spec text or None, out)."""
    tmp = Path(tmp)
    spec = tmp / "spec.yaml"
    text = None
    if isinstance(case.text, bytes):
        spec.write_bytes(case.text)
    else:
        text = case_text(case)
        spec.write_text(text, encoding="utf-8")
    (tmp / "afile").write_text("a file, not a folder\n")
    if case.setup is not None:
        case.setup(tmp)
    out = tmp / "out"
    argv = [a.format(fig=case.fig, spec=spec, out=out, tmp=tmp) for a in case.args]
    return argv, spec, text, out


def check_case(case, tmp, out_exists):
    tmp = Path(tmp)
    argv, spec, text, out = materialise(case, tmp)
    if out_exists:
        populate(out, DECLARED)
    watched = {p: snapshot(p) for p in {Path(argv[i + 1]) for i, a in enumerate(argv)
                                        if a == "--out"} | {out}}
    cwd = os.getcwd()
    os.chdir(tmp)      # a relative path that a spec could smuggle in would land here
    try:
        with no_hang(60):
            status, stdout, stderr = run(argv)
    finally:
        os.chdir(cwd)
    assert status == case.status, f"exit {status}, stderr: {stderr}"
    line = one_error_line(stderr)
    for word in case.words:
        assert word in line, line
    if case.spec_named and "--spec" in argv:
        file = argv[argv.index("--spec") + 1]
        assert line.startswith(f"glidecli: error: {file}"), line
        m = re.match(rf"glidecli: error: {re.escape(file)}(?::(\d+))?: (?:(\S+): )?", line)
        assert m, line
        reported_line, reported_key = m.group(1), m.group(2)
        if case.has_line:
            assert reported_line is not None, line
        if case.key is not None:
            assert reported_key is not None and reported_key.startswith(case.key), line
            assert reported_line is not None, line
            if text is not None:
                assert int(reported_line) == line_of(text, reported_key), line
        if case.words_key is not None:
            assert reported_key == case.words_key, line
        if case.at is not None:
            sub, nth = case.at
            pos = -1
            for _ in range(nth):
                pos = text.index(sub, pos + 1)
            assert reported_line is not None, line
            assert int(reported_line) == text[:pos].count("\n") + 1, line
    for path, before in watched.items():
        assert snapshot(path) == before, f"{path} changed"
    assert not (tmp / "PWNED").exists() and not Path("PWNED").exists()


@pytest.mark.parametrize("case", [pytest.param(c, id=c.id) for c in CASES] + DOMAIN)
def test_corpus_into_existing_folder(case, tmp_path):
    if case.id in ("out-unwritable-folder", "out-under-proc") and not os.path.isdir("/proc/self"):
        pytest.skip("needs Linux /proc and /sys")
    if case.id == "out-unwritable-folder":
        probe_unwritable("/sys/kernel")
    check_case(case, tmp_path, out_exists=True)


@pytest.mark.slow
@pytest.mark.parametrize("case", [pytest.param(c, id=c.id) for c in CASES
                                  if "{out}" in c.args] + DOMAIN)
def test_corpus_creates_no_folder(case, tmp_path):
    check_case(case, tmp_path, out_exists=False)
    assert not (tmp_path / "out").exists()


def probe_unwritable(folder):
    """The test must exercise a real failure: make sure even root cannot write in ``folder``."""
    try:
        with tempfile.TemporaryFile(dir=folder):
            pass
    except OSError:
        return
    pytest.skip(f"{folder} is writable here; the unwritable-folder case needs another path")


def test_corpus_is_large_enough():
    assert len(CASES) + len(DOMAIN) >= 25


def test_canonical_spec_is_the_default_spec():
    """The corpus mutates a re-dumped copy of the default spec: it must be the same spec."""
    with tempfile.TemporaryDirectory() as tmp:
        path = Path(tmp) / "spec.yaml"
        path.write_text(CANONICAL, encoding="utf-8")
        ours, default = load_spec(path), load_spec()
    assert list(ours.figures) == list(default.figures)
    assert ours.constants == default.constants
    for n, fig in default.figures.items():
        assert plain(ours.figures[n].raw) == plain(fig.raw)


# --------------------------------------------------------------------------- no code, no paths
def test_spec_strings_never_become_paths(tmp_path):
    """Path-like and format-like strings in every text field: files are named by number only,
    nothing lands outside the output folder, and a symlink there is replaced, not followed."""
    n = DECLARED[0]
    tree = copy.deepcopy(CANONICAL_TREE)
    fig = tree["figures"][n]
    hostile = "../../escaped/%s {0} ${HOME} `id` $(id) ~/x \\..\\x"
    fig["caption"] = fig["notes"] = fig["equations"] = hostile.replace("$", "\\$")
    fig.setdefault("plot", {})["xlabel"] = "../x/fig99"
    spec = tmp_path / "spec.yaml"
    spec.write_text(dump(tree), encoding="utf-8")
    out = tmp_path / "a" / "out"
    out.mkdir(parents=True)
    outside = tmp_path / "outside.csv"
    outside.write_text("do not touch\n")
    (out / f"fig{n:02d}.csv").symlink_to(outside)
    before = sorted(p.relative_to(tmp_path) for p in tmp_path.rglob("*"))
    status, stdout, stderr = run(["fig", n, "--spec", spec, "--out", out])
    assert status == 0, stderr
    assert outside.read_text() == "do not touch\n"
    assert not (out / f"fig{n:02d}.csv").is_symlink()
    after = sorted(p.relative_to(tmp_path) for p in tmp_path.rglob("*"))
    new = set(after) - set(before)
    assert new == {Path("a/out") / f"fig{n:02d}.png", Path("a/out") / ".glidecli-manifest.json"}, \
        new


# --------------------------------------------------------------------------- random mutations
HOSTILE_VALUES = [0, -1, 1, 2, 3, 0.5, -0.5, 1e-300, 1e300, -1e300, 1_000_001, True, False,
                  None, "", "x", "1e3", "nan", ".inf", [], {}, [0], [1, 1], [1, "a"], {"start": 0},
                  {"a": {"b": [1]}}, float("nan"), float("inf"), float("-inf"),
                  "../../outside", "$\\frac$", "ü€ \\$ %s {}", "a" * 300]


def _children(node):
    if isinstance(node, dict):
        return list(node)
    if isinstance(node, list):
        return list(range(len(node)))
    return []


@pytest.mark.slow
@pytest.mark.fuzz
@settings(max_examples=40 * FUZZ, deadline=None, derandomize=True, database=None,
          suppress_health_check=[HealthCheck.too_slow, HealthCheck.data_too_large])
@given(data=st.data())
def test_random_mutations_of_the_default_spec(data):
    """Never a traceback; on failure one line and an untouched folder; on success the files."""
    tree = copy.deepcopy(CANONICAL_TREE)
    where = data.draw(st.sampled_from(["constants"] + DECLARED), label="where")
    fig = where if isinstance(where, int) else data.draw(st.sampled_from(DECLARED), label="fig")
    parent, key = (tree, "constants") if where == "constants" else (tree["figures"], where)
    while _children(parent[key]) and data.draw(st.booleans(), label="descend"):
        parent, key = parent[key], data.draw(st.sampled_from(_children(parent[key])), label="key")
    op = data.draw(st.sampled_from(["replace", "replace", "delete", "add", "grow"]), label="op")
    if op == "replace":
        parent[key] = data.draw(st.sampled_from(HOSTILE_VALUES), label="value")
    elif op == "delete":
        del parent[key]
    elif op == "add" and isinstance(parent[key], dict):
        parent[key]["unexpected"] = data.draw(st.sampled_from(HOSTILE_VALUES), label="value")
    elif op == "grow" and isinstance(parent[key], list):
        parent[key].append(data.draw(st.sampled_from(HOSTILE_VALUES), label="value"))
    else:
        parent[key] = data.draw(st.sampled_from(HOSTILE_VALUES), label="value")
    text = dump(tree)
    with tempfile.TemporaryDirectory() as tmp:
        tmp = Path(tmp)
        spec, out = tmp / "spec.yaml", tmp / "out"
        spec.write_text(text, encoding="utf-8")
        populate(out, [fig])
        before = snapshot(out)
        status, stdout, stderr = run(["fig", fig, "--spec", spec, "--out", out])
        assert "Traceback" not in stderr
        assert status in (0, 1, 2), stderr
        event(f"exit {status}" + (" internal error" if "internal error" in stderr else ""))
        if status != 0:
            assert len(stderr.strip().splitlines()) == 1, stderr
            assert stderr.startswith("glidecli: "), stderr
            assert snapshot(out) == before, "a failing run changed the output folder"
            if status == 2 and "does not exist" not in stderr:
                assert f"{spec}" in stderr, stderr
            return
        after = snapshot(out)
        names = {n for n in after if not n.startswith(".")}
        assert names == set(before), names        # only figNN.csv/png, replaced in place
        assert not [n for n in after if n.startswith(".") and n != ".glidecli-manifest.json"], \
            "temporary files left behind"
        csv = after[f"fig{fig:02d}.csv"][0].decode()
        assert csv.endswith("\n") and "\r" not in csv and len(csv.splitlines()) >= 2
        body = csv.lower().split("\n", 1)[1]
        assert "nan" not in body and "inf" not in body
        assert after[f"fig{fig:02d}.png"][0].endswith(b"IEND\xaeB`\x82")
        assert after["notes.txt"] == before["notes.txt"]


# --------------------------------------------------------------------------- alias bombs
BOMB_MEMORY = 256 << 20     # bytes of address space a refused bomb may add (its repr: gigabytes)


@pytest.mark.slow
def test_alias_bombs_under_typed_fields_are_one_short_line(tmp_path):
    """A 417-byte spec used to exhaust the memory through its error message: every validator
    put ``{value!r}`` of a 9**9-leaf DAG of aliases into it.  All fields, each refused within
    BOMB_MEMORY more address space, with a short line.  (How fast: ``make bench``.)"""
    assert len(alias_bomb()) < 420
    cases = []
    for k, (fig, path, key) in enumerate(BOMB_FIELDS):
        spec, out = tmp_path / f"bomb{k}.yaml", tmp_path / f"out{k}"
        text = bomb_spec(path, copy.deepcopy(CANONICAL_TREE))
        spec.write_text(text, encoding="utf-8")
        cases.append((fig, spec, out, key, line_of(text, key)))
    fig, spec, out, _, _ = cases[0]
    run(["fig", 1, "--spec", spec, "--out", out])    # the imports, outside the memory cap
    with memory_cap(BOMB_MEMORY), no_hang(60):
        results = [run(["fig", fig, "--spec", spec, "--out", out])
                   for fig, spec, out, _, _ in cases]
    for (_, spec, out, key, line), (status, stdout, stderr) in zip(cases, results):
        assert status == 2, stderr[:500]
        error = one_error_line(stderr)
        assert len(error) < len(str(spec)) + 450, error
        assert stdout == ""
        assert error.startswith(f"glidecli: error: {spec}:{line}: {key}: "), error
        assert not out.exists()


# --------------------------------------------------------------------------- control characters
ESCAPES = '"\\e[2J\\e]0;pwn\\a"'          # YAML for ESC [2J ESC ]0;pwn BEL


def spec_with(tmp_path, mutate=None, text=None):
    tree = copy.deepcopy(CANONICAL_TREE)
    if mutate is not None:
        mutate(tree)
    body = dump(tree)
    if text is not None:
        body = text(body)
    path = tmp_path / "spec.yaml"
    path.write_text(body, encoding="utf-8")
    return path


def assert_no_control(text):
    bad = sorted({c for c in text if (ord(c) < 32 and c != "\n") or 0x7f <= ord(c) <= 0x9f})
    assert not bad, f"raw control characters {bad} in {text!r}"


def test_control_characters_in_a_key_are_escaped_in_the_error(tmp_path):
    spec = spec_with(tmp_path, text=lambda t: t.replace(
        "\n    plot:\n", f"\n    {ESCAPES}: red\n    plot:\n", 1))
    status, stdout, stderr = run(["fig", 1, "--spec", spec, "--out", tmp_path / "out"])
    assert status == 2
    assert_no_control(stderr)
    line = one_error_line(stderr)
    assert ".\\x1b[2J\\x1b]0;pwn\\x07: unknown key" in line, line


def test_control_characters_in_a_value_are_escaped_in_the_error(tmp_path):
    spec = spec_with(tmp_path, setp("figures.5.plot.xscale", "\x1b[2J\x1b]0;pwn\x07\u2028\x9b"))
    status, stdout, stderr = run(["fig", 5, "--spec", spec, "--out", tmp_path / "out"])
    assert status == 2
    assert_no_control(stderr)
    assert "\u2028" not in stderr
    assert "figures.5.plot.xscale: must be one of linear, log" in one_error_line(stderr)


def test_control_characters_in_the_spec_path_are_escaped(tmp_path):
    status, stdout, stderr = run(["list", "--spec", tmp_path / "no\x1b[2Jpe\n.yaml"])
    assert status == 2
    assert_no_control(stderr)
    assert "no\\x1b[2Jpe\\x0a.yaml: no such spec file" in one_error_line(stderr)


def test_escape_control_of_a_caption():
    from glidecli.spec import escape_control

    spec_text = CANONICAL.replace("caption: ", f"caption: {ESCAPES} # ", 1)
    caption = plain(parse_yaml(spec_text, "<t>"))["figures"][DECLARED[0]]["caption"]
    assert caption == "\x1b[2J\x1b]0;pwn\x07"
    assert escape_control(caption) == "\\x1b[2J\\x1b]0;pwn\\x07"


def test_list_escapes_control_characters(tmp_path):
    spec = spec_with(tmp_path, text=lambda t: t.replace("caption: ", f"caption: {ESCAPES} # ", 1)
                     .replace("equations: ", "equations: \"\\e[31m\" # ", 1))
    status, stdout, stderr = run(["list", "--spec", spec])
    assert status == 0, stderr
    assert_no_control(stdout)
    assert "\\x1b[2J\\x1b]0;pwn\\x07" in stdout and "\\x1b[31m" in stdout


# --------------------------------------------------------------------------- stdin, '' path
def test_spec_from_standard_input_through_the_cli():
    runner = CliRunner()
    with runner.isolation(input=CANONICAL.encode("utf-8")) as (out, err, _):
        try:
            main(["list", "--spec", "-"])
        except SystemExit as exc:
            assert exc.code == 0, err.getvalue()
    assert out.getvalue().decode().count("Sec. ") == len(DECLARED)


# --------------------------------------------------------------------------- plot fields
def prepared_fig(tmp_path, n, mutate=None, text=None):
    """Figure ``n`` of a mutated canonical spec, loaded and schema-checked (not plotted)."""
    from glidecli.pipeline import prepared

    return prepared(load_spec(spec_with(tmp_path, mutate, text)), n)[0]


def with_legend_title():
    for n in DECLARED:
        fig = CANONICAL_TREE["figures"][n]
        if "legend_title" in fig.get("plot", {}) and fig.get("family"):
            return n
    pytest.skip("no declared figure has a family with a legend title")


SQRT_30 = "$" + "\\sqrt{" * 30 + "x" + "}" * 30 + "$"      # 212 characters
BRACES_60 = "$" + "{" * 60 + "x" + "}" * 60 + "$"            # 123 characters
NINE_LINES = " ".join(["w" * 41] * 9)

PLOT_CASES = [   # (id, figure, path, value, key, words)
    ("legend-loc-unknown", 5, "plot.legend_loc", "top left", "plot.legend_loc",
     "not a legend location"),
    ("legend-loc-figure-only", 5, "plot.legend_loc", "outside upper right", "plot.legend_loc",
     "one of: best, upper right"),
    ("caption-broken-mathtext", 5, "caption", "speed $\\frac$ here", "caption",
     "not valid matplotlib mathtext"),
    ("caption-nested-sqrt", 5, "caption", SQRT_30, "caption", "nested too deeply"),
    ("xlabel-broken-mathtext", 5, "plot.xlabel", "$x^$", "plot.xlabel", "mathtext"),
    ("ylabel-unknown-symbol", 5, "plot.ylabel", "$\\foo$", "plot.ylabel", "Unknown symbol"),
    ("y2label-nested-braces", 5, "plot.y2label", BRACES_60, "plot.y2label", "nested too deeply"),
    ("legend-title-broken", None, "plot.legend_title", "$\\alpha_$", "plot.legend_title",
     "mathtext"),
    ("caption-too-long", 5, "caption", "x " * 201, "caption", "at most 400"),
    ("caption-too-many-lines", 5, "caption", NINE_LINES, "caption", "wraps to 9 lines"),
    ("xlabel-too-long", 5, "plot.xlabel", "x" * 201, "plot.xlabel", "at most 200"),
]


@pytest.mark.parametrize("case", [pytest.param(c, id=c[0]) for c in PLOT_CASES])
def test_validate_plot_fails_at_the_key(tmp_path, case):
    """Fields that only matplotlib checked, at draw time (after the computation), or never:
    a RecursionError for nested mathtext, an unusable legend location, an overlong title."""
    from glidecli.spec import SpecError
    from glidecli.writers.plot_validation import validate_plot

    _, n, path, value, key, words = case
    n = n or with_legend_title()
    fig = prepared_fig(tmp_path, n, setp(f"figures.{n}.{path}", value))
    with pytest.raises(SpecError) as info:
        validate_plot(fig)
    err = info.value
    assert err.key == f"figures.{n}.{key}" and words in err.message, str(err)
    text = (tmp_path / "spec.yaml").read_text(encoding="utf-8")
    assert err.line == line_of(text, err.key)
    assert len(str(err).splitlines()) == 1 and len(str(err)) < 500


def test_mathtext_recursion_is_a_message_not_a_crash():
    """400 nested ``\\sqrt{`` raised RecursionError out of matplotlib's parser."""
    from glidecli.writers.plot_validation import mathtext_error

    deep = "$" + "\\sqrt{" * 400 + "x" + "}" * 400 + "$"
    assert mathtext_error(deep) == "mathtext nested too deeply for matplotlib"
    assert mathtext_error("$\\sqrt{x}$ costs \\$5") is None
    assert mathtext_error("5 $ and 6") is None           # one $: not math, drawn as is
    assert "mathtext" in mathtext_error("$x_$")


@pytest.mark.parametrize("key,limits,scale,words", [
    ("xlim", (0.0, math.inf), None, "finite"),
    ("ylim", (2.0, 2.0), None, "low must be below high"),
    ("ylim", (3.0, 1.0), None, "low must be below high"),
    ("xlim", (-1e13, 0.0), None, "within +-1e+12"),
    ("ylim", (0.0, 10.0), "yscale", "both limits must be > 0"),
    ("y2lim", (-1.0, 10.0), "y2scale", "both limits must be > 0"),
])
def test_validate_plot_limits(key, limits, scale, words):
    """The limits again, for a FigureSpec whose plot was set in code (not through the loader)."""
    from glidecli.pipeline import prepared
    from glidecli.spec import SpecError
    from glidecli.writers.plot_validation import validate_plot

    fig = prepared(load_spec(), 5)[0]
    fig.plot[key] = limits
    if scale:
        fig.plot[scale] = "log"
    with pytest.raises(SpecError) as info:
        validate_plot(fig)
    assert info.value.key == f"figures.5.plot.{key}" and words in info.value.message


def test_validate_plot_checks_family_labels():
    """``<legend_title or family name> = value``, as writers.plot draws each family member."""
    from glidecli.pipeline import prepared
    from glidecli.spec import SpecError
    from glidecli.writers.plot_validation import validate_plot

    fig = prepared(load_spec(), 1)[0]
    assert fig.family and "legend_title" not in fig.plot
    fig.family_name = "$\\foo$"
    with pytest.raises(SpecError) as info:
        validate_plot(fig)
    assert info.value.key == "figures.1.family.$\\foo$" and "legend entry" in info.value.message


def test_validate_plot_passes_the_default_spec():
    """Every figure of the default spec passes; a label with mathtext and an escaped dollar
    too.  (That this takes milliseconds per figure is a row of ``make bench``.)"""
    from glidecli.pipeline import prepared
    from glidecli.writers.plot_validation import validate_plot

    spec = load_spec()
    figs = [prepared(spec, n)[0] for n in spec.figures]
    for fig in figs:
        validate_plot(fig)
    fig = figs[0]
    fig.plot["xlabel"] = "$\\alpha_{max} / u_1^2$ and \\$5"
    validate_plot(fig)


@pytest.mark.slow
def test_alias_bombs_fail_fast_at_load_and_schema(tmp_path):
    """The same bombs through the spec layer alone (load_spec, then the schema checks): a
    SpecError at the key, a short message, within BOMB_MEMORY more address space each."""
    from glidecli.pipeline import validate_all
    from glidecli.spec import SpecError

    validate_all(load_spec(), [1])                    # the imports, outside the memory cap
    for fig, path, key in BOMB_FIELDS:
        spec = tmp_path / "bomb.yaml"
        text = bomb_spec(path, copy.deepcopy(CANONICAL_TREE))
        spec.write_text(text, encoding="utf-8")
        with memory_cap(BOMB_MEMORY), no_hang(60):
            with pytest.raises(SpecError) as info:
                validate_all(load_spec(spec), [fig])
        err = info.value
        assert err.key == key and err.line == line_of(text, key), str(err)
        assert len(str(err)) < len(str(spec)) + 420 and "\n" not in str(err)
