"""Helpers shared by the test modules (conftest.py keeps only fixtures and hooks): running the
command line in-process or as the installed entry point, spec subsets, guards against a hang
or a runaway allocation."""
from __future__ import annotations

import os
import pathlib
import re
import sys

import glidecli
from glidecli.results import Check

ROOT = pathlib.Path(__file__).resolve().parent.parent      # the source tree (a checkout, an sdist)
DEFAULT_SPEC = pathlib.Path(glidecli.__file__).with_name("figures.yaml")
EXE = pathlib.Path(sys.executable).with_name("glidecli")
EXAMPLES = sorted((ROOT / "examples").glob("*.yaml"))     # the shipped case files
# A process that the suite starts is given this long before it counts as hung: generous, so
# that a loaded machine never fails a test (how fast things are is `make bench`'s business).
PROCESS_TIMEOUT = 600
# How many examples each fuzzer draws: its base count in `make test`, GLIDECLI_FUZZ times as
# many in `make fuzz` (which CI runs too).  The fuzzers are derandomized: a fixed set of
# examples that a larger factor extends.
FUZZ = max(1, int(os.environ.get("GLIDECLI_FUZZ", "1") or 1))
# Figures that cover every section of the report (4.2, 4.4, 5.1, 5.2, 5.3, 5.3.1, 5.4) and
# every feature of the drawing: families with a legend and single curves, linear and log axes
# on x and y, secondary x and y scales, marks, shaded spans, annotations, an inset, notes under
# the axes, equal scales (Fig. 3), fixed limits.  Where a property is about what is drawn
# (byte-identical files from run to run), a run of these stands for a run of all 31.
SUBSET = (3, 6, 9, 11, 18, 20, 31)
# The seven figures that are cheapest to render (~0.25 s each, at 150 dpi), for the runs where
# only the files matter, not what they show (atomic writes, concurrent runs, signals).
CHEAP = (2, 3, 4, 5, 18, 25, 26)

# a cheap case file (a steep ballistic capsule with heating: a sample costs little), named
# ``name``: the Monte Carlo tests' subject
def cheap_case_text(name="cheap"):
    return f"""\
name: {name}
units: SI
planet: {{model: both}}
atmosphere: {{model: exponential, rho0: 1.225, scale_height: 7200}}
vehicle: {{mass: 2000, area: 2, cd: 1.2, cl: 0, nose_radius: 1.0}}
entry: {{altitude: 120000, speed: 7000, flight_path_angle_deg: -30}}
stop: {{altitude: 0}}
"""

# The small report's figures: the two cheapest to render and check (Sec. 4.4), no validity map.
SMALL = (5, 6)
# The figures whose PNG and CSV the session's own rendering must reproduce byte for byte
# (conftest ``entries``): the byte-identity and concurrency runs of tests/test_integrity.py.
REFERENCED = tuple(sorted(set(SUBSET) | set(CHEAP)))
# Notation a reader should never see (the typeset forms replace it): sqrt( for a root, _low and
# ^2 for an index and a power, gamma1 for a Greek letter, -> for an arrow.
ASCII_FORMS = [r"sqrt\(", r"_low\b", r"\^\d", r"kg/m\^", r"\|gamma", r"V1/V_circ", r"\[1\]",
               r"\bgamma\d?\b", r"\beta_?\d\b", r"\bsigma1\b", r"\bu1\^", r"->"]


# --------------------------------------------------------------------------- results
def curves_of(result, family_column):
    """{family value: row mask} of a long-format result."""
    fam = result.column(family_column)
    return {v: fam == v for v in dict.fromkeys(fam.tolist())}


# --------------------------------------------------------------------------- drawn figures
def legend_overlaps(figure):
    """What the legends of ``figure`` cover, after a draw: [description], empty when no legend
    (an axes' or the figure's own) overlaps another artist, in display coordinates.

    Each legend's window extent is checked against every point of every plotted line (its
    vertices, not its bounding box; half the marker's size and half the line's width added
    around the legend), every segment that a line draws between two points (a peak sampled
    on both sides of the legend crosses it between its points), every patch and collection
    (shading, scatter markers), every text drawn (titles, axis labels, the tick labels of the
    ticks drawn, notes) and every other legend.  Only what is drawn counts: an artist clipped
    to its axes is checked against the part of the legend inside them."""
    import numpy as np
    from matplotlib.path import Path
    from matplotlib.text import Text
    from matplotlib.transforms import Bbox

    every_axes = [a for ax in figure.axes for a in (ax, *ax.child_axes)]
    legends = [lg for ax in every_axes for lg in [ax.get_legend()] if lg is not None]
    legends += list(figure.legends)
    if not legends:             # made by legend() calls, not by drawing: nothing can cover
        return []
    figure.canvas.draw()
    renderer = figure.canvas.get_renderer()
    in_legend = {id(a) for lg in legends for a in lg.findobj()}
    px = figure.dpi / 72.0          # pixels per point
    lines = [ln for ax in every_axes for ln in ax.get_lines()] + list(figure.lines)
    shapes = [a for ax in every_axes for a in (*ax.patches, *ax.collections)]
    shapes += list(figure.patches)
    ticks = [t for ax in every_axes for axis in (ax.xaxis, ax.yaxis)
             for t in (*axis.get_major_ticks(), *axis.get_minor_ticks())]
    tick_labels = {id(lab) for t in ticks for lab in (t.label1, t.label2)}
    texts = [t for t in figure.findobj(Text) if id(t) not in tick_labels]
    for ax in every_axes:
        for axis in (ax.xaxis, ax.yaxis):
            lo, hi = sorted(axis.get_view_interval())
            span = (hi - lo) * 1e-9
            texts += [lab for t in (*axis.get_major_ticks(), *axis.get_minor_ticks())
                      if lo - span <= t.get_loc() <= hi + span for lab in (t.label1, t.label2)]

    def shown(artist):
        return (artist.get_visible() and id(artist) not in in_legend
                and (artist.axes is None or artist.axes.get_visible()))

    def area(box, artist, pad=0.0):
        """The legend's box grown by ``pad`` pixels, cut to the artist's clip box."""
        grown = box.padded(pad)
        clip = artist.get_clip_box() if artist.get_clip_on() else None
        return grown if clip is None else Bbox.intersection(grown, clip)

    def inside(points, box):
        return ((points[:, 0] > box.x0) & (points[:, 0] < box.x1)
                & (points[:, 1] > box.y0) & (points[:, 1] < box.y1))

    found = []
    for legend in legends:
        box = legend.get_window_extent(renderer)
        name = f"the legend of {[t.get_text() for t in legend.get_texts()][:2]}"
        for line in filter(shown, lines):
            xy = np.asarray(line.get_xydata(), dtype=float)
            xy = xy[np.all(np.isfinite(xy), axis=1)]
            marker = line.get_marker() not in (None, "None", "none", "", " ")
            pad = px * (line.get_linewidth() / 2 + (line.get_markersize() / 2 if marker else 0))
            where = area(box, line, pad)
            if not len(xy) or where is None:
                continue
            points = line.get_transform().transform(xy)
            covered = int(inside(points, where).sum()) if marker or len(points) > 1 else 0
            crossed = (line.get_linestyle() not in ("None", "none", "", " ")
                       and len(points) > 1 and Path(points).intersects_bbox(where, False))
            if covered or crossed:
                found.append(f"{name} covers {covered} of the {len(points)} points of "
                             f"{line.get_label()!r}" + (", and a segment" if crossed else ""))
        for shape in filter(shown, shapes):
            where = area(box, shape)
            if where is None:
                continue
            offsets = np.asarray(getattr(shape, "get_offsets", lambda: ())(), dtype=float)
            if offsets.size and not np.allclose(offsets, 0.0):      # markers at points
                sizes = shape.get_sizes()
                pad = px * float(np.sqrt(np.max(sizes))) / 2 if len(sizes) else 0.0
                points = shape.get_offset_transform().transform(offsets.reshape(-1, 2))
                if inside(points, where.padded(pad)).any():
                    found.append(f"{name} covers a marker of {shape.get_label()!r}")
                continue
            paths = shape.get_paths() if hasattr(shape, "get_paths") else [shape.get_path()]
            if any(p.transformed(shape.get_transform()).intersects_bbox(where, True)
                   for p in paths):
                found.append(f"{name} covers the shape {shape.get_label()!r}")
        for text in filter(shown, texts):
            if text.get_text().strip() and text.get_window_extent(renderer).overlaps(box):
                found.append(f"{name} covers the text {text.get_text()!r}")
        for other in legends:
            if other is not legend and other.get_window_extent(renderer).overlaps(box):
                found.append(f"{name} overlaps another legend")
    return found


# --------------------------------------------------------------------------- PDF text
_PDF_TEXTS: dict = {}


def pdf_texts(path):
    """The text of each page of the PDF at ``path``, as pypdf extracts it: read once per file
    and content for the session (the extraction is the costly part of reading a PDF, ~0.1
    CPU-s a page, and several modules read the session's two report builds)."""
    import hashlib
    import io

    from pypdf import PdfReader

    raw = pathlib.Path(path).read_bytes()
    key = (str(path), hashlib.sha256(raw).hexdigest())
    if key not in _PDF_TEXTS:
        reader = PdfReader(io.BytesIO(raw))
        _PDF_TEXTS[key] = tuple(page.extract_text() for page in reader.pages)
    return _PDF_TEXTS[key]


_PDF_PLANS: dict = {}


def pdf_plan_of(data):
    """``report.pdf_plan(data)`` of a session's report build (a ReportData no test changes),
    planned once for the session: eight tests read the plans of the two builds, ~0.2 CPU-s a
    plan once its formulas are parsed (test_small_pdf_page_count_... holds this plan to
    report.pdf_page_count's own)."""
    from glidecli import report

    kept = _PDF_PLANS.get(id(data))
    if kept is None or kept[0] is not data:
        kept = _PDF_PLANS[id(data)] = (data, report.pdf_plan(data))
    return kept[1]


# --------------------------------------------------------------------------- the command line
def run_cli(*args):
    """Run ``glidecli ARGS`` in this process as the console script would (main() with its
    error mapping): returns (exit status, stdout, stderr).  The process is not the point of
    such a test; tests about the process itself start a real one (:func:`glidecli_argv`)."""
    import contextlib
    import io

    from glidecli.cli import main

    out, err = io.StringIO(), io.StringIO()
    with signals_restored(), contextlib.redirect_stdout(out), contextlib.redirect_stderr(err):
        try:
            main([str(a) for a in args])
            status = 0
        except SystemExit as exit_:
            status = exit_.code if isinstance(exit_.code, int) else 1
    return status, out.getvalue(), err.getvalue()


def signals_restored():
    """A context in which glidecli's main() may install its handlers of SIGINT, SIGTERM and
    SIGHUP (as the console script does): the test process's handlers are back after it, so
    no later test finds glidecli's handlers already installed."""
    import contextlib
    import signal

    @contextlib.contextmanager
    def restored():
        names = ("SIGINT", "SIGTERM", "SIGHUP")
        signals = [getattr(signal, n) for n in names if hasattr(signal, n)]
        handlers = {signum: signal.getsignal(signum) for signum in signals}
        try:
            yield
        finally:
            for signum, handler in handlers.items():
                signal.signal(signum, handler)

    return restored()


def glidecli_argv(*args):
    """The argv of the installed console script (``python -m glidecli`` without one)."""
    head = [str(EXE)] if EXE.exists() else [sys.executable, "-m", "glidecli"]
    return [*head, *map(str, args)]


def timestamped_run(argv, timeout=PROCESS_TIMEOUT, **popen):
    """Run ``argv`` with its stderr read as it arrives, each line timestamped: (the finished
    process as subprocess.run returns it, [(seconds since the start, line)], seconds from
    the start to the exit).  Standard output goes to a file (read at the end)."""
    import select
    import subprocess
    import tempfile
    import time

    start = time.monotonic()
    deadline = start + timeout              # a hang guard, not a speed limit
    with tempfile.TemporaryFile() as out:
        proc = subprocess.Popen(argv, stdout=out, stderr=subprocess.PIPE, **popen)
        fd, chunks, stamps, pending = proc.stderr.fileno(), [], [], b""
        while time.monotonic() < deadline:
            if not select.select([fd], [], [], 1.0)[0]:
                continue
            chunk = os.read(fd, 65536)
            arrived = time.monotonic() - start
            if not chunk:
                break
            chunks.append(chunk)
            *whole, pending = (pending + chunk).split(b"\n")
            stamps += [(arrived, line.decode("utf-8", "replace")) for line in whole]
        else:
            proc.kill()
        if pending:
            stamps.append((arrived, pending.decode("utf-8", "replace")))
        proc.stderr.close()
        code = proc.wait(timeout=60)
        until_exit = time.monotonic() - start
        out.seek(0)
        stdout = out.read().decode("utf-8", "replace")
    stderr = b"".join(chunks).decode("utf-8", "replace")
    return subprocess.CompletedProcess(argv, code, stdout, stderr), stamps, until_exit


def child_env(seed=None):
    """The environment of a glidecli process that a test starts: this one's, with
    PYTHONHASHSEED set to ``seed`` (when given) and bytecode caching allowed as on a user's
    machine (a sandbox's PYTHONDONTWRITEBYTECODE would make every process compile glidecli's
    modules again, ~0.6 CPU-s each)."""
    env = {k: v for k, v in os.environ.items() if k != "PYTHONDONTWRITEBYTECODE"}
    if seed is not None:
        env["PYTHONHASHSEED"] = str(seed)
    return env


def hash_seed_env(seed):
    """:func:`child_env` with PYTHONHASHSEED set to ``seed``."""
    return child_env(seed)


# --------------------------------------------------------------------------- specs
def subset_spec_text(numbers, text=None):
    """The default spec's text (comments and all) declaring only the figures ``numbers``."""
    text = text or DEFAULT_SPEC.read_text(encoding="utf-8")
    head, body = text.split("\nfigures:\n", 1)
    blocks = re.split(r"(?m)^(?=  \d+:\s*$)", body)
    keep = [blk for blk in blocks if re.match(r"  (\d+):", blk)
            and int(re.match(r"  (\d+):", blk).group(1)) in set(numbers)]
    assert len(keep) == len(set(numbers)), f"figures {numbers} not all in the spec"
    return head + "\nfigures:\n" + "".join(keep)


def subset_spec(path, numbers, text=None):
    """Write :func:`subset_spec_text` to ``path``; returns ``path``."""
    path = pathlib.Path(path)
    path.write_text(subset_spec_text(numbers, text), encoding="utf-8")
    return path


def evaluated_as(spec_file, results, skipped_claims=()):
    """A stand-in for glidecli.statements.evaluate_all that gives ``results`` (already evaluated by
    it for ``spec_file``; any other spec is refused) the way it does: on_done after every
    claim, ``skipped_claims`` appended to ``skipped``."""
    from glidecli.statements import all_claims

    def evaluate_all(spec, on_done=None, skipped=None):
        assert str(spec.file) == str(spec_file), spec.file
        if skipped is not None:
            skipped.extend(skipped_claims)
        for claim in all_claims():
            if on_done:
                on_done(claim)
        return list(results)

    return evaluate_all


# --------------------------------------------------------------------------- hostile specs
def plain(node):
    """LineDict/LineList trees to plain dicts and lists (for yaml.safe_dump)."""
    if isinstance(node, dict):
        return {k: plain(v) for k, v in node.items()}
    if isinstance(node, list):
        return [plain(v) for v in node]
    return node


def canonical_tree():
    """The default spec as plain dicts and lists (a fresh copy on every call)."""
    from glidecli.spec import default_spec_text, parse_yaml

    return plain(parse_yaml(default_spec_text(), "<default>"))


def dump(tree):
    """A spec tree as YAML text (one line per scalar, the order kept)."""
    import yaml

    return yaml.dump(tree, Dumper=getattr(yaml, "CSafeDumper", yaml.SafeDumper), sort_keys=False,
                     allow_unicode=True, width=10**6, default_flow_style=False)


def alias_bomb(levels=9, width=9):
    """A flow sequence whose last item has ``width**levels`` leaves, in ~400 bytes: anchors
    make it a small DAG in memory, but its full repr would need gigabytes."""
    names = [chr(97 + i) for i in range(levels)]
    items = [f"&{names[0]} [{', '.join(['lol'] * width)}]"]
    items += [f"&{n} [{', '.join(['*' + p] * width)}]" for p, n in zip(names, names[1:])]
    return "[" + ", ".join(items) + "]"


BOMB_FIELDS = [   # (figure asked for, field set to the bomb, key path the error must name)
    (5, "figures.5.caption", "figures.5.caption"),
    (5, "figures.5.notes", "figures.5.notes"),
    (5, "figures.5.equations", "figures.5.equations"),
    (5, "figures.5.section", "figures.5.section"),
    (5, "figures.5", "figures.5"),
    (5, "figures.5.plot.xlim", "figures.5.plot.xlim"),
    (1, "figures.1.plot.xlim.1", "figures.1.plot.xlim[1]"),
    (5, "figures.5.plot.xlabel", "figures.5.plot.xlabel"),
    (5, "figures.5.plot.xscale", "figures.5.plot.xscale"),
    (5, "figures.5.plot.legend_loc", "figures.5.plot.legend_loc"),
    (5, "figures.5.plot.invert_x", "figures.5.plot.invert_x"),
    (1, "figures.1.family.C", "figures.1.family.C[0]"),
    (1, "figures.1.family.C.1", "figures.1.family.C[1]"),
    (5, "constants.lambda_ft", "constants.lambda_ft"),
    (5, "constants.g_ft_s2", "constants.g_ft_s2"),
    (5, "figures.5.grid.u", "figures.5.grid.u"),
    (5, "figures.5.grid.u.start", "figures.5.grid.u.start"),
    (5, "figures.5.grid.u.n", "figures.5.grid.u.n"),
    (5, "figures.5.grid.u.spacing", "figures.5.grid.u.spacing"),
    (6, "figures.6.params.CD0", "figures.6.params.CD0"),
    (1, "figures.1.params.reference_speed_ft_s", "figures.1.params.reference_speed_ft_s"),
]


def bomb_spec(path, tree=None):
    """The default spec's text with ``path`` (``a.b.1`` indexes a list) replaced by an alias
    bomb (of :data:`BOMB_FIELDS`)."""
    tree = canonical_tree() if tree is None else tree
    *parents, last = [int(p) if p.isdigit() else p for p in path.split(".")]
    node = tree
    for p in parents:
        node = node[p]
    node[last] = "BOMB_HERE"
    text = dump(tree)
    assert text.count("BOMB_HERE") == 1
    return text.replace("BOMB_HERE", alias_bomb())


# --------------------------------------------------------------------------- guards
class Hung(BaseException):
    """Raised by the alarm of :class:`no_hang`; not an OSError (which a loader would catch)."""


class no_hang:
    """Fail a test whose body blocks (a FIFO opened for reading, a runaway loop) for more than
    ``seconds``, instead of hanging the suite.  A guard, not a speed test: keep it generous
    (>= 60 s) where a loaded machine could make honest work slow."""

    def __init__(self, seconds=60):
        self.seconds = seconds

    def __enter__(self):
        import signal

        def alarm(signum, frame):
            raise Hung(f"blocked for {self.seconds} s")

        self.old = signal.signal(signal.SIGALRM, alarm)
        signal.alarm(self.seconds)

    def __exit__(self, *exc):
        import signal

        signal.alarm(0)
        signal.signal(signal.SIGALRM, self.old)


class memory_cap:
    """Cap this process's address space at its current size + ``extra`` bytes (Linux), so
    that a regression raises MemoryError instead of swapping the shared machine to death."""

    def __init__(self, extra=1 << 30):
        self.extra = extra

    def __enter__(self):
        self.old = None
        try:
            import resource

            with open("/proc/self/status") as status:
                size = next(int(line.split()[1]) * 1024 for line in status
                            if line.startswith("VmSize:"))
        except (ImportError, OSError, StopIteration):
            return self
        self.old = resource.getrlimit(resource.RLIMIT_AS)
        hard = self.old[1]
        cap = size + self.extra
        if hard == resource.RLIM_INFINITY or cap <= hard:
            resource.setrlimit(resource.RLIMIT_AS, (cap, hard))
        return self

    def __exit__(self, *exc):
        if self.old is not None:
            import resource

            resource.setrlimit(resource.RLIMIT_AS, self.old)


# --------------------------------------------------------------------------- report builds
BUILD_DATE = "86400"        # SOURCE_DATE_EPOCH of the small builds: 1970-01-02 in both


# The figures whose real checks the full build shows among the stand-ins: Fig. 22, a family
# figure of Sec. 5.4 (~1.5 CPU-s), whose rows once printed their legend's mathtext source.
REAL_CHECKED = (22,)


def stand_in_checks(spec, numbers, jobs=1, guard=False, on_done=None, on_wait=None):
    """What pipeline.run_verify returns (two Checks a figure, values of every kind), without
    the integrations, but for :data:`REAL_CHECKED`'s real checks: the full build shows them,
    the small build shows the real ones of its two figures."""
    from glidecli.checks import verify_figure

    checks = []
    for n in numbers:
        if n in REAL_CHECKED:
            checks += verify_figure(spec, n)
            continue
        checks.append(Check(n, f"stand-in {n}", "u(gamma)", n * 1e-13, n * 1e-3,
                            note=f"stand-in check of fig {n} <&>"))
        checks.append(Check(n, "all", "-", None, None, note="no numerical check implemented"))
    return checks


class Recorder:
    """A Progress that remembers its phases and steps."""

    def __init__(self):
        self.phases = []

    def phase(self, label, total):
        self.phases.append([label, total, 0])

    def advance(self, steps=1):
        self.phases[-1][2] += steps

    def step(self, *_):
        self.advance()

    def beat(self):
        pass

    def close(self):
        pass


# --------------------------------------------------------------------------- headless Chromium
def chromium_or_skip():
    """The Chromium binary; the test skips without one (fails in CI, which installs it)."""
    import shutil

    import pytest

    binary = shutil.which("chromium") or shutil.which("chromium-browser")
    if binary is None:
        if os.environ.get("CI"):
            pytest.fail("chromium is not installed (CI must install the Debian chromium package)")
        pytest.skip("chromium is not installed (apt-get install chromium); CI installs it")
    return binary


def probe_in_chromium(page, tmp_path):
    """Open ``page`` (a test page whose script writes JSON into ``<pre id="probe">``) in
    headless Chromium with --dump-dom: that JSON, parsed, and the lines of Chromium's log
    that tell of the page's console, an uncaught error or a resource it did not load."""
    import html
    import json
    import subprocess

    cmd = [chromium_or_skip(), "--headless", "--no-sandbox", "--disable-gpu",
           "--disable-background-networking", "--no-first-run", "--disable-component-update",
           "--disable-sync", "--disable-quic", "--disable-extensions", "--disable-dev-shm-usage",
           f"--user-data-dir={tmp_path / 'p'}", "--run-all-compositor-stages-before-draw",
           "--enable-logging=stderr", "--v=0", "--virtual-time-budget=10000", "--dump-dom",
           page.as_uri()]
    proc = subprocess.run(cmd, capture_output=True, text=True, timeout=180,
                          env={**os.environ, "HOME": str(tmp_path)})
    assert proc.returncode == 0, proc.stderr[-2000:]
    found = re.search(r'<pre id="probe">(.*?)</pre>', proc.stdout, re.S)
    assert found, "the probe did not run (no load event before the dump): " + proc.stderr[-2000:]
    console = [line for line in proc.stderr.splitlines()
               if ":CONSOLE" in line or "Uncaught" in line or "Not allowed to load" in line
               or "net::ERR" in line]
    return json.loads(html.unescape(found.group(1))), console


# The report's HTML opened by headless Chromium, once for the session (conftest
# ``report_layout``): the page itself as a reader opens it (a file; its errors, images,
# sections and title, and what Chromium logs of it), the contents entries' boxes at each width
# of CONTENTS_WIDTHS and the page's widths at PAGE_WIDTHS (a phone, a desktop), measured in
# one iframe added at the end of the page and set to each width in turn (each measure forces
# a layout at that width: the boxes are those of an iframe made at that width, a document
# parsed once instead of eight times).  One Chromium run serves test_report and
# test_report_typeset.
CONTENTS_WIDTHS = (390, 800, 1000, 1200, 1400, 1600)
PAGE_WIDTHS = (390, 1200)
ERROR_PROBE = """<script>
window.__errors = [];
window.addEventListener("error", function (e) {
  var t = e.target && e.target.tagName ? " <" + e.target.tagName + ">" : "";
  window.__errors.push(String(e.message || "resource error") + t);
}, true);
window.addEventListener("unhandledrejection", function (e) { window.__errors.push("rejection"); });
console.error = function () {
  window.__errors.push("console.error: " + Array.from(arguments).join(" "));
};
</script>"""
LAYOUT_PROBE = """%(frames)s
<script>
window.addEventListener("load", function () {
  var out = {contents: {}, page: {}, load: {
    errors: window.__errors,
    images: Array.from(document.images).map(function (i) {
      return {alt: i.alt, complete: i.complete, w: i.naturalWidth, h: i.naturalHeight}; }),
    sections: document.querySelectorAll("section").length, title: document.title}};
  var f = document.querySelector("iframe[data-probe]"), doc = f.contentDocument,
      root = doc.documentElement;
  out.viewports = {};
  function resize(width, height) {          // the viewport's size read back: laid out anew
    f.width = String(width);
    f.height = String(height);
    out.viewports[width + "x" + height] = [doc.defaultView.innerWidth,
                                           doc.defaultView.innerHeight];
  }
  %(contents_widths)s.forEach(function (width) {
    resize(width, 900);
    out.contents[width] = Array.from(doc.querySelectorAll("nav#contents li")).map(
      function (li) {
        var r = li.getBoundingClientRect(), a = li.querySelector("a");
        return {l: r.left, t: r.top, r: r.right, b: r.bottom, sw: a.scrollWidth,
                cw: a.clientWidth, text: li.textContent.slice(0, 40)};
      });
  });
  %(page_widths)s.forEach(function (width) {
    resize(width, 800);
    var wide = Array.from(doc.querySelectorAll("table")).filter(function (t) {
      var r = t.getBoundingClientRect();
      var box = t.parentElement.getBoundingClientRect();
      return r.right > root.clientWidth + 0.5 && t.parentElement.scrollWidth <=
        t.parentElement.clientWidth + 0.5 && box.right > root.clientWidth + 0.5;
    }).length;
    out.page[width] = {doc: root.scrollWidth, body: doc.body.scrollWidth,
                       client: root.clientWidth, spill: wide,
                       imgs: Array.from(doc.images).map(function (i) {
                         return i.getBoundingClientRect().right; })};
  });
  var walker = document.createTreeWalker(document.body, NodeFilter.SHOW_TEXT), node,
      shown = [];
  while ((node = walker.nextNode())) {
    var parent = node.parentElement;
    if (parent.closest("math, script, style, iframe") || !parent.getClientRects().length) {
      continue;
    }
    shown.push(node.nodeValue);
  }
  out.text = shown.join("");
  var p = document.createElement("pre");
  p.id = "probe";
  p.textContent = JSON.stringify(out);
  document.body.appendChild(p);
});
</script>"""


def report_layout(shipped, tmp_path):
    """{"load": {errors, images, sections, title}, "console": [log lines], "contents":
    {width: [entry box]}, "page": {width: sizes}, "text": the text Chromium renders outside
    the MathML formulas} of the report HTML ``shipped`` (which has
    no script), opened as a file with a probe added: an error listener at the end of its
    head, and at the end of its body an iframe and a script that sets it to each width,
    measures, and writes what it measured into the DOM for --dump-dom."""
    import html

    assert shipped.count("</head>") == 1 and shipped.count("</body>") == 1
    frame = (f'<iframe data-probe="widths" width="{CONTENTS_WIDTHS[0]}" height="900" '
             f'srcdoc="{html.escape(shipped)}"></iframe>')
    probe = LAYOUT_PROBE % {"frames": frame, "contents_widths": list(CONTENTS_WIDTHS),
                            "page_widths": list(PAGE_WIDTHS)}
    probed = shipped.replace("</head>", ERROR_PROBE + "\n</head>").replace(
        "</body>", probe + "\n</body>")
    page = tmp_path / "report-probed.html"
    page.write_text(probed, encoding="utf-8")
    result, console = probe_in_chromium(page, tmp_path)
    sizes = [(w, 900) for w in CONTENTS_WIDTHS] + [(w, 800) for w in PAGE_WIDTHS]
    assert result.pop("viewports") == {f"{w}x{h}": [w, h] for w, h in sizes}, "not resized"
    return {**result, "console": console}


def leftover_processes(marker):
    """Processes (other than this one) whose command line mentions ``marker``."""
    found = []
    for pid in os.listdir("/proc"):
        if not pid.isdigit() or int(pid) == os.getpid():
            continue
        try:
            with open(f"/proc/{pid}/cmdline", "rb") as handle:
                if marker.encode() in handle.read():
                    found.append(int(pid))
        except OSError:
            pass
    return found
