"""The report's files: both rendered in memory and written atomically (:func:`write_report`),
and the report's incremental build (:func:`report_key`, :func:`report_cached`): rebuilt only
when the spec or the code changed or a file is missing or edited.
"""
from __future__ import annotations

import os

from ..options import DEFAULTS, RunOptions
from ..progress import SILENT
from .content import build
from .html import html_text
from .pdf.pages import pdf_bytes

REPORT_FILES = ("report.html", "report.pdf")    # what write_report writes, in that order


def write_report(out, data, progress=SILENT, announce=None):
    """Render both files in memory, then write DIR/report.html and DIR/report.pdf atomically
    (``announce``: :func:`glidecli.pipeline.write_files`').  Returns the two paths."""
    from ..pipeline import write_files

    html = html_text(data).encode("utf-8")
    progress.beat()
    files = dict(zip(REPORT_FILES, (html, pdf_bytes(data, progress))))
    write_files(out, files, announce)
    return [os.path.join(os.fspath(out), name) for name in files]


def report_key(spec):
    """The key of the report: every figure's entry (and its section as shown: "4.0" is not
    "4"), the constants, the spec's name, the code."""
    import hashlib
    import json

    from ..buildcache import TooLarge, canonical, code_fingerprint

    try:
        payload = {"figures": {str(n): canonical(f.raw) for n, f in spec.figures.items()},
                   "sections": {str(n): f.section for n, f in spec.figures.items()},
                   "constants": canonical(dict(spec.constants)), "spec": str(spec.file),
                   "code": code_fingerprint()}
    except TooLarge:
        return None

    text = json.dumps(payload, sort_keys=True, separators=(",", ":"))
    return hashlib.sha256(text.encode()).hexdigest()


def report_cached(spec, out, options: RunOptions = DEFAULTS, progress=SILENT, announce=None):
    """DIR/report.html and DIR/report.pdf, rebuilt only when the spec or the code changed or a
    file is missing or edited (or ``options.force``), computed in ``options.jobs`` workers.
    ``announce`` is given the paths that will change before any does
    (:func:`glidecli.pipeline.write_files`).  Returns (paths written, rebuilt?)."""
    from ..buildcache import Manifest
    from ..pipeline import check_output_dir, validate_all

    manifest = Manifest.load(out)
    key = report_key(spec)
    if not options.force and manifest.is_current("report", key, out, REPORT_FILES):
        return [], False
    numbers = list(spec.figures)
    progress.phase("report: spec", len(numbers))
    validate_all(spec, numbers, progress.step)
    data = build(spec, numbers, options.jobs, progress=progress)
    check_output_dir(out)
    written = write_report(out, data, progress=progress, announce=announce)
    files = {}
    for path in written:
        with open(path, "rb") as handle:
            files[os.path.basename(path)] = handle.read()
    manifest.record("report", key, files)
    manifest.save(out)
    return written, True
