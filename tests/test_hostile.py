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
import tempfile
from dataclasses import dataclass
from pathlib import Path

import pytest
import yaml
from click.testing import CliRunner
from hypothesis import HealthCheck, event, given, settings
from hypothesis import strategies as st

from glidecli.cli import main
from glidecli.spec import default_spec_text, load_spec, parse_yaml

DECLARED = sorted(load_spec().figures)
FIG_NAME = re.compile(r"^fig\d\d\.(csv|png|svg|pdf)$")


# --------------------------------------------------------------------------- helpers
def run(argv):
    """(exit status, stdout, stderr) of ``glidecli ARGV``, run in-process through main()."""
    runner = CliRunner()
    with runner.isolation() as (out, err, _):
        try:
            main([str(a) for a in argv])
            status = 0
        except SystemExit as exc:
            status = exc.code if isinstance(exc.code, int) else 1
    return status, out.getvalue().decode(errors="replace"), err.getvalue().decode(errors="replace")


def plain(node):
    """LineDict/LineList trees to plain dicts and lists (for yaml.safe_dump)."""
    if isinstance(node, dict):
        return {k: plain(v) for k, v in node.items()}
    if isinstance(node, list):
        return [plain(v) for v in node]
    return node


CANONICAL_TREE = plain(parse_yaml(default_spec_text(), "<default>"))


def dump(tree):
    return yaml.dump(tree, Dumper=getattr(yaml, "CSafeDumper", yaml.SafeDumper), sort_keys=False,
                     allow_unicode=True, width=10**6, default_flow_style=False)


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
    Case("duplicate-constant", 2, ("duplicate key 'lambda_ft'",),
         text=lambda t: t.replace("constants:\n", "constants:\n  lambda_ft: 1\n", 1),
         at=("lambda_ft:", 2)),
    Case("duplicate-figure", 2, ("duplicate key 5",), fig=1,
         text=lambda t: t + "  5:\n    caption: again\n", at=("  5:\n", 2)),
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
    Case("grid-n-above-1e6", 2, ("<= 1000000",), mutate=setp("figures.5.grid.u.n", 1_000_001),
         key="figures.5.grid.u.n"),
    Case("grid-n-1e9", 2, ("<= 1000000",), mutate=setp("figures.5.grid.u.n", 10**9),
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
    Case("u1-zero", 2, ("> 0",), fig=3, mutate=setp("figures.3.family.u1", [0.5, 0]),
         key="figures.3.family.u1[1]"),
    Case("u1-negative", 2, ("> 0",), fig=3, mutate=setp("figures.3.family.u1", [-1]),
         key="figures.3.family.u1[0]"),
    Case("u1-grid-negative", 2, ("> 0",), fig=4, mutate=setp("figures.4.grid.u1.start", -1),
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
    Case("spec-is-a-folder", 2, ("is a folder",), args=("fig", "5", "--spec", "{tmp}", "--out", "{out}")),
    Case("spec-is-dev-zero", 2, ("longer than",),
         args=("fig", "5", "--spec", "/dev/zero", "--out", "{out}")),
    Case("list-missing-spec", 2, ("no such spec file",), args=("list", "--spec", "{tmp}/nope.yaml")),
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
    Case("figure-a-word", 2, ("not a valid integer",), args=("fig", "five", "--out", "{out}"),
         spec_named=False),
    Case("figure-missing", 2, ("Missing argument",), args=("fig", "--out", "{out}"),
         spec_named=False),
    Case("dpi-zero", 2, ("dpi",), args=("fig", "5", "--dpi", "0", "--out", "{out}"),
         spec_named=False),
    Case("dpi-huge", 2, ("dpi",), args=("fig", "5", "--dpi", "100000", "--out", "{out}"),
         spec_named=False),
    Case("format-gif", 2, ("gif",), args=("fig", "5", "--format", "gif", "--out", "{out}"),
         spec_named=False),
    Case("jobs-zero", 2, ("jobs",), args=("all", "--jobs", "0", "--out", "{out}"), spec_named=False),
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
    Case("out-under-proc", 1, ("cannot create",), args=("fig", "5", "--out", "/proc/glidecli-out/x"),
         spec_named=False),
    Case("out-unwritable-folder", 1, ("cannot write",), args=("fig", "5", "--out", "/sys/kernel"),
         spec_named=False),
    Case("all-out-is-a-file", 1, ("not a folder",), args=("all", "--out", "{tmp}/afile"),
         spec_named=False),
]

# Domain checks of Secs. 5.1-5.4 (FIGURES.md): zero or negative K_B, C, K_L; entrance angles
# >= 0; K_L below the ground-clearance limit; C too small for the maxima to exist.
DOMAIN = [
    fig_case(7, "shallow-K_L-zero", "family.K_L", [5, 0], "family.K_L[1]", ("> 0",)),
    fig_case(10, "sounding-u1-negative", "grid.u1.start", -1, "grid.u1.start", (">= 0",)),
    fig_case(12, "reentry-C-zero", "family.C", [0], "family.C[0]", (">= 1",)),
    fig_case(14, "reentry-C-too-small-for-a-maximum", "grid.C.start", 0.5, "grid.C.start",
             (">= 1",)),
    fig_case(17, "reentry-C-negative", "grid.C.start", -10, "grid.C.start", (">= 1",)),
    fig_case(19, "reentry-K_B-zero", "grid.K_B.start", 0, "grid.K_B.start", ("> 0",)),
    fig_case(20, "reentry-K_B-negative", "family.K_B", [-1], "family.K_B[0]", ("> 0",)),
    fig_case(21, "reentry-K_B-zero-in-family", "family.K_B", [0.1, 0], "family.K_B[1]", ("> 0",)),
    fig_case(22, "skip-entrance-angle-positive", "family.gamma1_deg", [5], "family.gamma1_deg[0]",
             ("< 0",)),
    fig_case(22, "skip-entrance-angle-zero", "family.gamma1_deg", [-5, 0],
             "family.gamma1_deg[1]", ("< 0",)),
    fig_case(23, "skip-K_L-below-ground-clearance", "family.K_L", [1e-3], "family.K_L",
             ("ground",)),
    fig_case(23, "skip-K_L-negative", "family.K_L", [-1], "family.K_L[0]", ("> 0",)),
    fig_case(25, "skip-entrance-angle-grid-zero", "grid.gamma1_deg.stop", 0,
             "grid.gamma1_deg.stop", ("< 0",)),
]


def materialise(case, tmp):
    """Write the case's spec and folders; returns (argv, spec path, spec text or None, out)."""
    tmp = Path(tmp)
    spec = tmp / "spec.yaml"
    text = None
    if isinstance(case.text, bytes):
        spec.write_bytes(case.text)
    else:
        text = CANONICAL
        if case.mutate is not None:
            tree = copy.deepcopy(CANONICAL_TREE)
            case.mutate(tree)
            text = dump(tree)
        if case.text is not None:
            text = case.text(text)
        spec.write_text(text, encoding="utf-8")
    (tmp / "afile").write_text("a file, not a folder\n")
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
        if case.at is not None:
            sub, nth = case.at
            pos = -1
            for _ in range(nth):
                pos = text.index(sub, pos + 1)
            assert reported_line is not None and int(reported_line) == text[:pos].count("\n") + 1, line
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
    assert new == {Path("a/out") / f"fig{n:02d}.png"}, new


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


@settings(max_examples=80, deadline=None, derandomize=True, database=None,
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
        assert not [n for n in after if n.startswith(".")], "temporary files left behind"
        csv = after[f"fig{fig:02d}.csv"][0].decode()
        assert csv.endswith("\n") and "\r" not in csv and len(csv.splitlines()) >= 2
        assert "nan" not in csv.lower().split("\n", 1)[1] and "inf" not in csv.lower().split("\n", 1)[1]
        assert after[f"fig{fig:02d}.png"][0].endswith(b"IEND\xaeB`\x82")
        assert after["notes.txt"] == before["notes.txt"]
