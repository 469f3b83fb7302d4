"""From a spec to files: validate a figure's entry, compute it, render it, write it.

Everything a run will write is computed in memory first and written only when every figure has
succeeded, in two phases (every temporary file written and flushed, then all renamed), so a
failing run leaves the output folder as it was.  The output folder is created only when files
are about to be written.

Incremental builds: :mod:`glidecli.buildcache` keys each figure's outputs on everything that can
change them; a figure whose key and files are unchanged is not computed again, and a file whose
new bytes equal the old ones is not rewritten (its mtime stays).
"""
from __future__ import annotations

import os
from collections.abc import Callable, Iterable, Mapping, Sequence
from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Any, Union

from .options import DEFAULTS, RunOptions, debugging
from .processes import parallel_map
from .progress import SILENT, Progress
from .spec import SpecError

if TYPE_CHECKING:
    # The types the pipeline hands on, named for its callers too (the report imports neither
    # the spec nor the results layer).
    from .figures import Definition
    from .results import Check as Check
    from .results import FigureResult as FigureResult
    from .spec import Constants
    from .spec import FigureSpec as FigureSpec
    from .spec import Spec as Spec
    from .writers.atomic import StagedFile
    from .writers.plot import Renderer

# An output folder, as the command line or a caller of the Python API names it
OutPath = Union[str, "os.PathLike[str]"]
# Told the paths a write will change, before the first of them changes (-v lists them)
Announce = Callable[[list[str]], object]


class OutputError(Exception):
    """The output folder cannot be used (exit status 1)."""


@dataclass
class Rendered:
    number: int
    files: dict[str, bytes]        # file name -> bytes
    notes: tuple[str, ...] = ()  # remarks for the user (e.g. an overlay that does not apply)


@dataclass
class Outcome:
    """What a run did: figures rebuilt and up to date, files written (paths), notes."""
    rebuilt: list[int] = field(default_factory=list)
    up_to_date: list[int] = field(default_factory=list)
    written: list[str] = field(default_factory=list)
    unchanged: list[str] = field(default_factory=list)
    notes: list[str] = field(default_factory=list)


def prepared(spec: Spec, number: int) -> tuple[FigureSpec, Definition]:
    """The validated FigureSpec and the FigureDef of figure ``number``: the figure validated
    by its own schema alone (:func:`glidecli.figures.figure_entry`: no check is imported)."""
    from .figures import figure_def, figure_entry

    return figure_entry(spec, number), figure_def(number)


def validate_all(spec: Spec, numbers: Iterable[int],
                 on_each: Callable[[], object] | None = None, checks: bool = True) -> None:
    """Validate every requested figure (:func:`prepared`), with ``checks`` its check's
    validation inputs too (verify, an overlay), and its plot before any work starts;
    ``on_each()`` after each figure (a progress heartbeat: the first figures import the
    numerical and plotting libraries)."""
    for number in numbers:
        fig, _ = prepared(spec, number)
        if checks:
            from .checks import checked

            checked(fig)
        _validate_plot(fig)
        if on_each:
            on_each()


def _validate_plot(fig: FigureSpec) -> None:
    from .writers.plot_validation import validate_plot

    validate_plot(fig)


def compute(spec: Spec, number: int) -> tuple[FigureSpec, FigureResult]:
    """(FigureSpec, FigureResult) of figure ``number``; floating-point trouble is a spec error."""
    fig, definition = prepared(spec, number)
    return fig, checked_compute(fig, definition, spec.constants)


def checked_compute(fig: FigureSpec, definition: Definition,
                    constants: Constants) -> FigureResult:
    """Run a figure's builder; a non-finite result or a numerical failure becomes a SpecError
    at the figure (the spec's values drove the computation there)."""
    import numpy as np

    from .processes import warnings_filtered

    with warnings_filtered("ignore"):        # numpy warnings never reach the terminal
        with np.errstate(all="ignore"):
            try:
                return definition.compute(fig, constants)
            except (SpecError, MemoryError):
                raise
            except Exception as err:   # values the schema let through but the closed forms
                if debugging():                                           # cannot take
                    raise
                reason = " ".join(f"{type(err).__name__}: {err}".split())[:200]
                fig.fail(f"the figure cannot be computed with these values ({reason}); "
                         "check its grid, family and params")


_RENDERER: Renderer | None = None


def renderer() -> Renderer:
    """This process's :class:`glidecli.writers.plot.Renderer` (made on first use)."""
    global _RENDERER
    if _RENDERER is None:
        from .writers.plot import Renderer

        _RENDERER = Renderer()
    return _RENDERER


def output_names(number: int, options: RunOptions = DEFAULTS) -> list[str]:
    """The names of the files :func:`render_figure` writes for figure ``number`` (what an up
    to date entry of the manifest must list): its CSV, an image per format, and the overlay's
    CSV when the overlay is asked and the figure has one."""
    stem = f"fig{number:02d}"
    names = [f"{stem}.csv"] + [f"{stem}.{fmt}" for fmt in options.formats]
    if options.overlay:
        from .checks import overlay_function

        if overlay_function(number) is not None:
            names.append(f"{stem}-overlay.csv")
    return names


def render_figure(spec: Spec, number: int, options: RunOptions = DEFAULTS) -> Rendered:
    """Compute figure ``number`` and render its CSV and images (``options.formats`` at
    ``options.dpi``, with the overlay if asked) into memory."""
    formats, dpi, overlay = options.formats, options.dpi, options.overlay
    from .writers.csvfile import csv_text

    fig, definition = prepared(spec, number)
    result = checked_compute(fig, definition, spec.constants)
    notes: list[str] = []
    curves = None
    if overlay:                          # the checks are imported only for an overlay
        from .checks import overlay_curves

        curves = overlay_curves(spec, number)
    stem = f"fig{number:02d}"
    files = {f"{stem}.csv": csv_text(result).encode("utf-8")}
    if overlay and curves is None:
        notes.append(f"fig{number:02d}: no overlay: its closed form has no trajectory of the "
                     "full equations to draw (see `glidecli verify` for its checks)")
    elif curves is not None:          # overlay asked, and the figure has one
        from .results import overlay_table

        result.curves.extend(curves)
        files[f"{stem}-overlay.csv"] = csv_text(overlay_table(number, fig, curves)).encode()
    for fmt in formats:
        files[f"{stem}.{fmt}"] = renderer().render(fig, result, fmt, dpi)
    return Rendered(number, files, tuple(notes))


def run_verify(spec: Spec, numbers: Sequence[int], jobs: int = 1, guard: bool = False,
               on_done: Callable[[Any], object] | None = None,
               on_wait: Callable[[], object] | None = None) -> list[Check]:
    """Checks for ``numbers``, in figure order (worker processes when jobs > 1).  With
    ``guard``, a figure whose verification raises becomes a failed row instead of an error.
    ``on_done``, ``on_wait``: progress (:func:`parallel_map`)."""
    from .checks import guarded_verify, verify_figure

    validate_all(spec, numbers)
    parts = parallel_map(guarded_verify if guard else verify_figure,
                         [(spec, n) for n in numbers], jobs, on_done=on_done, on_wait=on_wait)
    return [c for part in parts for c in part]


# --------------------------------------------------------------------------- output folder
def check_output_path(out: OutPath) -> None:
    """Refuse, before any work, an output path where files could not be written: a file, a
    dangling symlink, a folder without write permission, on a read-only mount or a kernel
    file system (``/proc``), or a missing folder that could not be made.  Proven by doing:
    a probe file made (and removed at once) in the folder, which is made for the probe and
    removed again when it was missing.  Leaves nothing behind."""
    out = os.fspath(out)
    if os.path.islink(out) and not os.path.exists(out):
        raise OutputError(f"{out}: a symbolic link to {os.readlink(out)!r}, which does not "
                          "exist (create its target, or choose another folder)")
    if os.path.exists(out) and not os.path.isdir(out):
        raise OutputError(f"{out}: the output path exists and is not a folder")
    probe = os.path.abspath(out)
    while not os.path.lexists(probe):
        parent = os.path.dirname(probe)
        if parent == probe:
            break
        probe = parent
    if not os.path.isdir(probe):
        raise OutputError(f"{out}: cannot create the output folder: {probe} is not a folder")
    existing = probe if probe != os.path.abspath(out) else None
    for _ in range(3):                # another run's probe may remove a folder it made
        try:
            _probe(out, existing)
            return
        except _Vanished:
            continue
    _probe(out, existing, last=True)


class _Vanished(Exception):
    """The folder went away during the probe (another run's probe removed it)."""


def _probe(out: str, existing: str | None, last: bool = False) -> None:
    """Make a probe file in ``out`` (its missing folders too, below ``existing``) and remove
    everything made again; OutputError naming what failed."""
    import contextlib
    import tempfile

    made: list[str] = []
    try:
        folder = os.path.abspath(out)
        chain = []
        while existing is not None and folder != existing:
            chain.append(folder)
            folder = os.path.dirname(folder)
        for folder in reversed(chain):
            try:
                os.mkdir(folder)
            except FileExistsError:
                if os.path.isdir(folder):     # another run made it meanwhile: it stays
                    continue
                raise OutputError(f"{out}: cannot create the output folder: {folder} is not "
                                  "a folder") from None
            except OSError as err:
                if isinstance(err, FileNotFoundError) and not last:
                    raise _Vanished() from None          # a parent went: try again
                raise OutputError(f"{out}: cannot create the output folder in "
                                  f"{os.path.dirname(folder)}: {_why(err)}") from None
            made.append(folder)
        try:
            with tempfile.TemporaryFile(prefix=".glidecli-check.", suffix=".tmp", dir=out):
                pass
        except FileNotFoundError as err:
            if not last and existing is not None and not os.path.lexists(out):
                raise _Vanished() from None
            raise OutputError(f"{out}: cannot write in the output folder: {_why(err)}"
                              ) from None
        except OSError as err:
            raise OutputError(f"{out}: cannot write in the output folder: {_why(err)}"
                              ) from None
    finally:
        for folder in reversed(made):
            with contextlib.suppress(OSError):
                os.rmdir(folder)


def _why(err: OSError) -> str:
    """An OSError's reason, with what it means for an output folder where that is unclear."""
    import errno

    reason = err.strerror or str(err)
    if err.errno in (errno.ENOENT, errno.EPERM, errno.EACCES) and _virtual(err.filename):
        return f"{reason} (a file system of the kernel, such as /proc or /sys, takes no files)"
    return reason


def _virtual(path: object) -> bool:
    """Whether ``path`` lies on a kernel file system (proc, sysfs, ...), from /proc/mounts."""
    if not isinstance(path, str):
        return False
    try:
        with open("/proc/mounts", encoding="utf-8", errors="replace") as mounts:
            table = [line.split()[:3] for line in mounts]
    except OSError:
        return False
    path = os.path.abspath(path)
    best = ("", "")
    for fields in table:
        if len(fields) == 3:
            point = fields[1]
            if (path == point or path.startswith(point.rstrip("/") + "/")) and \
                    len(point) > len(best[0]):
                best = (point, fields[2])
    return best[1] in ("proc", "sysfs", "devpts", "cgroup", "cgroup2", "debugfs", "securityfs",
                       "configfs", "tracefs", "pstore", "bpf")


def check_output_dir(out: OutPath) -> None:
    """:func:`check_output_path` again, just before the files are written (the folder may
    have changed while the work ran)."""
    check_output_path(out)


def write_files(out: OutPath, files: Mapping[str, bytes],
                announce: Announce | None = None,
                staged: Sequence[StagedFile] = ()) -> tuple[list[str], list[str]]:
    """Write ``{name: bytes}`` into folder ``out`` in two phases (all temporaries, then all
    renames), skipping files whose bytes are already there; returns (written, unchanged)
    paths.  ``announce`` is given the paths that will change before anything in the folder
    does (the command line's ``-v`` prints them then: a standard output that cannot take
    them fails the run with the folder as it was).  On any failure the folder is left as it
    was.  ``staged``: files of ``out`` already written to their temporaries as the work went
    (:class:`~glidecli.writers.atomic.StagedFile`, too large to hold in memory), listed
    first, renamed in with the others (an unchanged one is discarded)."""
    from .buildcache import same_bytes
    from .writers.atomic import sweep_stale, write_all

    out = os.fspath(out)
    check_output_dir(out)
    changed, unchanged = {}, []
    moving, order = [], []
    for item in staged:
        try:
            item.seal()
        except OSError as err:
            raise OutputError(f"{err.filename or item.path}: cannot write: "
                              f"{err.strerror or err}") from None
        if item.same_as_target():
            item.discard()
            unchanged.append(item.path)
        else:
            moving.append(item)
            order.append(item.path)
    for name, data in files.items():
        path = os.path.join(out, name)
        if same_bytes(path, data):
            unchanged.append(path)
        else:
            changed[path] = data
    if announce is not None:
        announce([*order, *changed])
    sweep_stale(out)                  # what a killed run left, even when nothing changes
    existed = os.path.isdir(out)
    try:
        write_all(changed, moving)
    except OSError as err:
        # the folder itself could not be made (a failed file write names its file instead)
        if not existed and not os.path.isdir(out) and err.filename not in changed:
            raise OutputError(f"{out}: cannot create the output folder: "
                              f"{err.strerror or err}") from None
        where = err.filename or out
        raise OutputError(f"{where}: cannot write: {err.strerror or err}") from None
    return [*order, *changed], unchanged


# --------------------------------------------------------------------------- produce
def produce(spec: Spec, numbers: Sequence[int], out: OutPath, options: RunOptions = DEFAULTS,
            progress: Progress = SILENT, announce: Announce | None = None) -> Outcome:
    """Build figures ``numbers`` into ``out``, incrementally: the one path of ``fig`` and
    ``all`` (and of the report's figures).  ``announce``: :func:`write_files`'.  Returns an
    :class:`Outcome`.

    A figure whose key (spec entry, constants, options, code, library versions) and output
    files match the manifest is up to date and not computed; the others are validated,
    computed and rendered in memory (worker processes when jobs > 1), then every new or
    changed file is written in two phases and the manifest updated.
    """
    from .buildcache import Manifest, figure_key

    outcome = Outcome()
    manifest = Manifest.load(out)
    keys = {n: figure_key(spec, n, options.formats, options.dpi, options.overlay)
            for n in numbers}
    todo = []
    for n in numbers:
        if not options.force and manifest.is_current(n, keys[n], out, output_names(n, options)):
            outcome.up_to_date.append(n)
        else:
            todo.append(n)
    if todo:
        progress.phase("figures", len(todo))
        # an invalid spec must not create the folder; a figure's check's inputs are validated
        # only where they are used (an overlay)
        validate_all(spec, todo, progress.beat, checks=options.overlay)
        rendered = parallel_map(render_figure, [(spec, n, options) for n in todo], options.jobs,
                                on_done=progress.step, on_wait=progress.beat)
        files = {name: data for item in rendered for name, data in item.files.items()}
        written, unchanged = write_files(out, files, announce)
        outcome.written, outcome.unchanged = written, unchanged
        outcome.rebuilt = todo
        for item in rendered:
            outcome.notes.extend(item.notes)
            manifest.record(item.number, keys[item.number], item.files)
        manifest.save(out)
    return outcome


# --------------------------------------------------------------------------- verify
def _check_to_dict(check: Check) -> dict[str, Any]:
    from dataclasses import asdict

    return asdict(check)


def checks_from_payload(payload: Any) -> list[Check] | None:
    """The Checks a verify entry of the manifest holds, or None when anything in it is not
    what :func:`verify_cached` wrote (:meth:`Check.from_dict`: the figure is then verified
    again, never an error)."""
    from .results import Check

    if not isinstance(payload, list):
        return None
    checks = [Check.from_dict(row) for row in payload]
    return None if any(c is None for c in checks) else [c for c in checks if c is not None]


def verify_cached(spec: Spec, numbers: Sequence[int], out: OutPath,
                  options: RunOptions = DEFAULTS, progress: Progress = SILENT,
                  before_write: Callable[[list[Check]], object] | None = None,
                  announce: Announce | None = None) -> tuple[list[Check], Outcome]:
    """The checks of ``numbers`` (cached in the manifest per figure, like the figures), and
    DIR/verify.csv written (not rewritten when its bytes are unchanged).  ``before_write``
    is given the checks before anything is written (the command line prints them then, so a
    standard output that fails leaves the folder as it was), then ``announce`` the paths
    that will change (:func:`write_files`).  Returns (checks, Outcome)."""
    from .buildcache import Manifest, figure_key
    from .checks import guarded_verify
    from .writers.verify_table import csv_text

    outcome = Outcome()
    manifest = Manifest.load(out)
    keys = {n: figure_key(spec, n, kind="verify") for n in numbers}
    cached: dict[int, list[Check]] = {}
    todo: list[int] = []
    for n in numbers:
        payload = checks_from_payload(manifest.payload(f"verify-{n}"))
        current = payload is not None and manifest.is_current(f"verify-{n}", keys[n], out)
        if payload is not None and current and not options.force:
            cached[n] = payload
            outcome.up_to_date.append(n)
        else:
            todo.append(n)
    if todo:
        progress.phase("checks", len(todo))
        validate_all(spec, todo, progress.beat)
        # a check that raises is a failed row (exit 1) naming the error, not an internal error
        parts = parallel_map(guarded_verify, [(spec, n) for n in todo], options.jobs,
                             on_done=progress.step, on_wait=progress.beat)
        for n, part in zip(todo, parts):
            cached[n] = part
            manifest.record(f"verify-{n}", keys[n], {}, [_check_to_dict(c) for c in part])
        outcome.rebuilt = todo
    checks = [c for n in numbers for c in cached[n]]
    if before_write is not None:
        before_write(checks)
    written, unchanged = write_files(out, {"verify.csv": csv_text(checks).encode("utf-8")},
                                     announce)
    outcome.written, outcome.unchanged = written, unchanged
    manifest.save(out)
    return checks, outcome

