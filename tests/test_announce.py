"""``-v`` lists the files a command will change before it changes any (issue 32): a standard
output that cannot take the list (a full disk, ``>/dev/full``) fails the run, exit 1 with one
line on stderr, and the output folder is byte for byte as it was (a new folder: not made).
Without ``-v`` there is nothing to announce and the write succeeds as before.

Run in this process (the process is not the point): standard output is a stream that fills
up as soon as the list of files comes (the tables that verify, simulate and montecarlo print
first go through, as they would on a disk that fills late), or /dev/full itself for the
commands that print nothing else."""
from __future__ import annotations

import contextlib
import errno
import io
import os

import pytest
from helpers import signals_restored, subset_spec

from glidecli.buildcache import MANIFEST_NAME

CASE = ("name: case\nunits: SI\nplanet: {model: both}\n"
        "atmosphere: {model: exponential, rho0: 1.225, scale_height: 7200}\n"
        "vehicle: {mass: 2000, area: 2, cd: 1.2, lift_to_drag: 0.2}\n"
        "entry: {altitude: 120000, speed: 7000, flight_path_angle_deg: -30}\n"
        "stop: {altitude: 0, speed: 300}\n"
        "dispersions:\n  entry.speed: {dist: normal, sigma: 10}\n")


class FillsUp(io.StringIO):
    """A standard output that is full from the first text naming ``marker`` (the output
    folder) on: what came before it was taken."""

    def __init__(self, marker: str) -> None:
        super().__init__()
        self.marker = marker

    def write(self, text: str) -> int:
        if self.marker in text:
            raise OSError(errno.ENOSPC, os.strerror(errno.ENOSPC))
        return super().write(text)


def run(argv, stdout):
    """(exit status, stdout's text, stderr) of ``glidecli ARGV`` in this process with
    ``stdout`` as its standard output."""
    from glidecli.cli import main

    err = io.StringIO()
    with signals_restored(), contextlib.redirect_stdout(stdout), \
            contextlib.redirect_stderr(err):
        try:
            main([str(a) for a in argv])
            status = 0
        except SystemExit as exit_:
            status = exit_.code if isinstance(exit_.code, int) else 1
    return status, stdout.getvalue() if isinstance(stdout, io.StringIO) else "", err.getvalue()


def error_line(err):
    """The one error line of ``err`` (the progress of a log may come before it)."""
    lines = [line for line in err.splitlines() if line.startswith("glidecli: error:")]
    assert len(lines) == 1 and "Traceback" not in err, err
    return lines[0]


FULL = "glidecli: error: cannot write to standard output: No space left on device"


def snapshot(folder):
    """Every entry of ``folder`` with its bytes and mtime; None when there is no folder."""
    if not folder.exists():
        return None
    return {p.name: (p.read_bytes(), p.stat().st_mtime_ns) for p in folder.iterdir()}


@pytest.fixture
def cheap_report(monkeypatch):
    """The report's content and its two renderings replaced by a few bytes: what is tested
    is when the command announces and writes, not what the report shows."""
    import glidecli.report.cache as cache

    monkeypatch.setattr(cache, "build", lambda spec, numbers, jobs, progress: "data")
    monkeypatch.setattr(cache, "html_text", lambda data: "<html>report</html>")
    monkeypatch.setattr(cache, "pdf_bytes", lambda data, progress: b"%PDF-1.4 report")


# command: (its arguments before --out, a file it writes: in an existing folder it holds
# other bytes, which the run rewrites)
COMMANDS = {
    "fig": (["fig", "5"], "fig05.csv"),
    "all": (["all", "--spec", "{spec}", "--jobs", "1"], "fig05.csv"),
    "verify": (["verify", "5", "--jobs", "1"], "verify.csv"),
    "report": (["report", "--spec", "{spec}", "--jobs", "1"], "report.html"),
    "simulate": (["simulate", "{case}", "--format", "svg"], "case.csv"),
    "montecarlo": (["montecarlo", "{case}", "--samples", "1", "--jobs", "1", "--format",
                    "svg"], "case-mc.csv"),
    "examples": (["examples", "--force"], "capsule.yaml"),
}


def arguments(command, tmp_path):
    args, target = COMMANDS[command]
    spec = subset_spec(tmp_path / "spec.yaml", (5,))
    case = tmp_path / "case.yaml"
    case.write_text(CASE, encoding="utf-8")
    return [a.format(spec=spec, case=case) for a in args], target


@pytest.mark.parametrize("command", sorted(COMMANDS))
def test_a_standard_output_that_cannot_take_the_list_leaves_the_folder_as_it_was(
        tmp_path, cheap_report, command):
    args, target = arguments(command, tmp_path)
    new = tmp_path / "new"
    status, _, err = run([*args, "-v", "--out", new], FillsUp(str(new)))
    assert status == 1 and error_line(err) == FULL, err
    assert not new.exists()

    existing = tmp_path / "existing"
    existing.mkdir()
    (existing / target).write_bytes(b"old bytes\n")
    (existing / "notes.txt").write_bytes(b"keep me\n")
    before = snapshot(existing)
    status, _, err = run([*args, "-v", "--out", existing], FillsUp(str(existing)))
    assert status == 1 and error_line(err) == FULL, err
    assert snapshot(existing) == before

    # without -v nothing is announced: the same standard output, and the files are written
    status, stdout, err = run([*args, "--out", existing], FillsUp(str(existing)))
    assert status == 0, err
    assert str(existing) not in stdout
    assert (existing / target).read_bytes() != b"old bytes\n"
    assert (existing / "notes.txt").read_bytes() == b"keep me\n"


@pytest.mark.parametrize("verbose", [True, False])
def test_fig_verbose_into_dev_full(tmp_path, verbose):
    """The issue's example: ``glidecli fig 5 -v --out D >/dev/full``."""
    out = tmp_path / "D"
    with open("/dev/full", "w", encoding="utf-8") as full:
        status, _, err = run(["fig", "5", "--out", out, *(["-v"] if verbose else [])], full)
    if verbose:
        assert status == 1 and error_line(err) == FULL, err
        assert not out.exists()
    else:
        assert status == 0, err
        assert sorted(os.listdir(out)) == [MANIFEST_NAME, "fig05.csv", "fig05.png"]


def test_the_list_comes_before_the_files_and_names_only_what_changes(tmp_path):
    """What -v lists is what the write changes, announced while the folder is untouched."""
    import glidecli.pipeline as pipeline

    out = tmp_path / "o"
    seen = []

    def announce(paths):
        seen.append((sorted(paths), snapshot(out)))

    files = {"a.csv": b"1\n", "b.csv": b"2\n"}
    assert pipeline.write_files(out, files, announce) == (
        [str(out / "a.csv"), str(out / "b.csv")], [])
    assert seen == [([str(out / "a.csv"), str(out / "b.csv")], None)]
    seen.clear()
    before = snapshot(out)
    pipeline.write_files(out, {"a.csv": b"1\n", "b.csv": b"3\n"}, announce)
    assert seen == [([str(out / "b.csv")], before)]
