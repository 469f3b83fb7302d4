"""Integrity of the output folder: atomic writes (a real ``glidecli all`` killed with SIGKILL at
several moments leaves every figNN.* as it was or complete), two concurrent runs into one
folder, and byte-identical CSV, PNG, SVG and PDF files from run to run.

These run real processes (the installed console script), where the process is the point: its
hash seed and worker processes, signals, a kill, two at once; they are not timed tests.  They
run on specs of seven figures instead of all 31 (a run of all 31 in three formats costs ~45
CPU-s): byte identity on helpers.SUBSET, which covers every section of the report and every
feature of the drawing; the kills, concurrent runs and signals on helpers.CHEAP, the cheapest
figures to render (what they show does not matter there, the 14 files written do).  Those
figures' PNG and CSV as rendered in this process (conftest ``entries``) are the references.
"""
from __future__ import annotations

import csv
import io
import os
import re
import signal
import subprocess
import time
from pathlib import Path

import pytest
from helpers import (
    CHEAP,
    PROCESS_TIMEOUT,
    REFERENCED,
    SUBSET,
    child_env,
    glidecli_argv,
    leftover_processes,
    subset_spec,
)

from glidecli.writers.atomic import atomic_write_bytes

DECLARED = sorted(CHEAP)            # the figures of the runs that are killed or interrupted
IEND = b"\x00\x00\x00\x00IEND\xaeB`\x82"
VISIBLE = re.compile(r"^fig(\d\d)\.(csv|png|svg|pdf)$")
# What a killed run may leave behind: hidden temporary files, named so (see atomic.py: "."
# + the file's name + "." + random + ".tmp"; the manifest's name starts with a dot itself).
HIDDEN_TMP = re.compile(r"^\.(fig\d\d(-overlay)?\.(csv|png|svg|pdf)|glidecli-check|"
                        r"\.?glidecli-manifest\.json)\..+\.tmp$")
MANIFEST = ".glidecli-manifest.json"


def glidecli(*args):
    return glidecli_argv(*args)


def env(seed):
    return child_env(seed)


def run_ok(*args, seed=0):
    proc = subprocess.run(glidecli(*args), capture_output=True, text=True, env=env(seed),
                          timeout=PROCESS_TIMEOUT)
    assert proc.returncode == 0, proc.stderr
    assert "Traceback" not in proc.stderr
    return proc


def names(folder):
    """The files of ``folder``, without the build manifest."""
    return sorted(p.name for p in Path(folder).iterdir() if p.name != MANIFEST)


def expected_names(exts, numbers=DECLARED):
    return sorted(f"fig{n:02d}.{e}" for n in numbers for e in exts)


def png_complete(data):
    return data.startswith(b"\x89PNG\r\n\x1a\n") and data.endswith(IEND)


def csv_rows(data):
    rows = list(csv.reader(io.StringIO(data.decode("utf-8"), newline="")))
    assert rows and all(len(r) == len(rows[0]) for r in rows), "ragged CSV"
    return rows


@pytest.fixture(scope="module")
def cheap_spec(tmp_path_factory):
    """The default spec's text declaring only CHEAP's figures."""
    return subset_spec(tmp_path_factory.mktemp("cheap_spec") / "cheap.yaml", CHEAP)


@pytest.fixture(scope="module")
def pngs(entries):
    """{figNN.csv / figNN.png: bytes} of helpers.REFERENCED's figures (SUBSET and CHEAP), as
    rendered in this process (conftest ``entries``)."""
    files = {}
    for n in REFERENCED:
        entry = entries[n]
        files[f"fig{n:02d}.csv"], files[f"fig{n:02d}.png"] = entry.csv, entry.png
    return files


def process_seed():
    """A hash seed other than this process's (when it was set at all)."""
    return 12345 if os.environ.get("PYTHONHASHSEED") != "12345" else 54321


@pytest.fixture(scope="module")
def reference(tmp_path_factory, subset_spec_file):
    """A complete ``glidecli all`` of SUBSET in every format, in a process of its own (a fixed
    hash seed, two worker processes): {file name: bytes}."""
    out = tmp_path_factory.mktemp("reference")
    run_ok("all", "--spec", subset_spec_file, "--out", out, "--jobs", 2, "--format", "png",
           "--format", "svg", "--format", "pdf", seed=process_seed())
    assert names(out) == expected_names(("csv", "png", "svg", "pdf"), SUBSET)
    return {p.name: p.read_bytes() for p in out.iterdir() if p.name != MANIFEST}


# --------------------------------------------------------------------------- determinism
@pytest.mark.slow
def test_two_runs_are_byte_identical(reference, pngs, subset_vectors):
    """The reference process against this one: another process, another hash seed, another
    split of the figures over the workers (none here).  And rendering state does not leak
    between figures: this (busy) process drew every figure of the default spec in turn (SVG,
    conftest ``rendered``), then the PNG and CSV of `fig N` for SUBSET and CHEAP (conftest
    ``entries``), and ran `glidecli fig SUBSET --format pdf` after that (conftest
    ``subset_vectors``); the files are the bytes of the reference's workers, whose spec
    declares only the subset (and which wrote its SVGs at the default --dpi, 150)."""
    here = dict(subset_vectors)
    assert sorted(here) == expected_names(("csv", "svg", "pdf"), SUBSET)
    for n in SUBSET:
        for ext in ("csv", "png"):
            name = f"fig{n:02d}.{ext}"
            assert here.setdefault(name, pngs[name]) == pngs[name], name
    assert sorted(here) == sorted(reference)
    differ = [name for name in reference if here[name] != reference[name]]
    assert not differ, f"not byte-identical: {differ}"


@pytest.mark.slow
def test_reference_files_are_complete(reference):
    for name, data in reference.items():
        kind = name.rsplit(".", 1)[1]
        if kind == "png":
            assert png_complete(data), name
        elif kind == "csv":
            rows = csv_rows(data)
            assert len(rows) >= 2 and data.endswith(b"\n") and b"\r" not in data, name
        elif kind == "svg":
            assert data.rstrip().endswith(b"</svg>"), name
        else:
            assert data.startswith(b"%PDF-") and data.rstrip().endswith(b"%%EOF"), name


# --------------------------------------------------------------------------- concurrency
@pytest.mark.slow
def test_two_concurrent_runs_into_one_folder(pngs, cheap_spec, tmp_path):
    out = tmp_path / "shared"
    procs = [subprocess.Popen(glidecli("all", "--spec", cheap_spec, "--out", out, "-v"),
                              stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
                              env=env(seed))
             for seed in (1, 2)]
    results = [p.communicate(timeout=PROCESS_TIMEOUT) for p in procs]
    for proc, (stdout, stderr) in zip(procs, results):
        assert proc.returncode == 0, stderr
        assert "error" not in stderr and "Traceback" not in stderr
        written = len(stdout.split())     # -v lists what each run wrote (not what it found)
        assert written <= 2 * len(DECLARED)
    assert names(out) == expected_names(("csv", "png"))     # and no temporary file left
    for name in names(out):
        assert (out / name).read_bytes() == pngs[name], name


# --------------------------------------------------------------------------- kill -9
OLD = {"csv": b"old,csv\n1,2\n", "png": b"old png"}


def prepare(folder):
    """Old content for every other figure, nothing for the rest; returns {name: bytes|None}."""
    folder.mkdir()
    before = {}
    for i, n in enumerate(DECLARED):
        for ext in ("csv", "png"):
            name = f"fig{n:02d}.{ext}"
            if i % 2 == 0:
                (folder / name).write_bytes(OLD[ext])
                before[name] = OLD[ext]
            else:
                before[name] = None
    (folder / "notes.txt").write_text("keep\n")
    return before


def inodes(folder):
    out = {}
    with os.scandir(folder) as it:
        for entry in it:
            try:
                out[entry.name] = entry.inode()
            except OSError:
                pass
    return out


def wait_for_no_process(folder, seconds=60):
    """Wait (at most ``seconds``, generous for a loaded machine) until no process mentions
    ``folder`` on its command line."""
    deadline = time.monotonic() + seconds
    while leftover_processes(str(folder)) and time.monotonic() < deadline:
        time.sleep(0.05)


def kill_run(folder, moment, spec_file, stopped=None):
    """Start ``glidecli all --spec spec_file --out folder`` and SIGKILL it at ``moment``; True
    if it was killed (False if it finished first).  Moments: a delay in seconds; 'write:0' = as
    soon as the first temporary file appears (phase 1 of the two-phase write); 'write:K' = once
    K visible files have been replaced or created (phase 2, the renames).  For these, the
    folder is watched every 0.5 ms (a run on a non-terminal prints nothing before its summary
    line, so there is no earlier sign that the writes are near).

    ``stopped``: the run is first stopped (SIGSTOP) at 'write:0' and ``stopped()`` called, then
    continued (SIGCONT) to ``moment``; returns (stopped at write:0, killed).  A stopped run
    leaves the folder as a SIGKILL at that moment would (the writes are the main process's own,
    after the workers have ended; a killed process writes nothing more, nor does a stopped
    one): one run checks both moments."""
    start = inodes(folder)
    proc = subprocess.Popen(glidecli("all", "--spec", spec_file, "--out", folder),
                            stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, env=env(None))
    was_stopped = False

    def reached(k):
        now = inodes(folder)
        touched = [n for n, ino in now.items()
                   if start.get(n) != ino and not n.startswith(".glidecli-check.")]
        replaced = [n for n in touched if VISIBLE.match(n)]
        return (touched and k == 0) or (k and len(replaced) >= k)

    try:
        if isinstance(moment, float):
            time.sleep(moment)
        else:
            if stopped is not None:
                while proc.poll() is None and not reached(0):
                    time.sleep(0.0005)
                proc.send_signal(signal.SIGSTOP)
                if proc.poll() is None:
                    was_stopped = True
                    try:
                        stopped()
                    finally:
                        proc.send_signal(signal.SIGCONT)
            k = int(moment.split(":")[1])
            while proc.poll() is None:
                if reached(k):
                    break
                time.sleep(0.0005)
        proc.send_signal(signal.SIGKILL)
    finally:
        if proc.poll() is None:        # a failed check while stopped: end the run
            proc.kill()
        proc.wait(timeout=PROCESS_TIMEOUT)
    killed = proc.returncode == -signal.SIGKILL
    return (was_stopped, killed) if stopped is not None else killed


def check_after_kill(folder, before, reference):
    """Every figNN.* is as it was or complete; only hidden, so-named temporary files added."""
    fresh = old = 0
    for name in os.listdir(folder):
        if name in ("notes.txt", MANIFEST) or VISIBLE.match(name):
            continue
        assert HIDDEN_TMP.match(name), f"unexpected file left by a killed run: {name}"
    assert (folder / "notes.txt").read_text() == "keep\n"
    for name, was in before.items():
        path = folder / name
        if not path.exists():
            assert was is None, f"{name} disappeared"
            continue
        data = path.read_bytes()
        if data == was:
            old += 1
            continue
        assert data == reference[name], f"{name} is neither its old content nor complete"
        if name.endswith(".png"):
            assert png_complete(data), name
        else:
            assert len(csv_rows(data)) == len(csv_rows(reference[name])), name
        fresh += 1
    return fresh, old


@pytest.mark.slow
@pytest.mark.skipif(not os.path.isdir("/proc/self"), reason="finds leftover workers in /proc")
def test_killed_runs_leave_old_or_complete_files(pngs, cheap_spec, tmp_path):
    """Killed at 0.3 s (the compute phase), at 'write:0' (phase 1, temporaries only: every
    visible file untouched) and at 'write:1' (phase 2, the renames).  The last two are one run:
    stopped at 'write:0', the folder checked as a kill there would leave it, then continued
    and killed at 'write:1' (see kill_run)."""
    for attempt in range(3):          # on a busy machine the run may finish first: retry
        folder = tmp_path / f"k0-{attempt}"
        before = prepare(folder)
        if kill_run(folder, 0.3, cheap_spec):
            break
    else:
        raise AssertionError("could not kill glidecli all at 0.3 s")
    wait_for_no_process(folder)
    assert not leftover_processes(str(folder)), "worker processes outlived the killed run"
    fresh, old = check_after_kill(folder, before, pngs)
    assert fresh == 0, f"{fresh} files changed by a run killed at 0.3 s"

    for attempt in range(3):
        folder = tmp_path / f"k1-{attempt}"
        before = prepare(folder)
        at_write0 = []
        was_stopped, killed = kill_run(
            folder, "write:1", cheap_spec,
            stopped=lambda f=folder, b=before, seen=at_write0: seen.append(
                check_after_kill(f, b, pngs)))
        if was_stopped:
            break
    assert was_stopped, "could not stop glidecli all at write:0"
    # before or during phase 1 (temporaries only): every visible file is untouched
    assert at_write0[0][0] == 0, f"{at_write0[0][0]} files changed by a run stopped at write:0"
    if killed:        # the renames take microseconds: a kill may miss them (then the run
        wait_for_no_process(folder)      # finished: every file is its complete new bytes)
        assert not leftover_processes(str(folder)), "worker processes outlived the killed run"
    check_after_kill(folder, before, pngs)


# --------------------------------------------------------------------------- atomic writes
def test_atomic_write_failure_keeps_the_old_file(tmp_path):
    target = tmp_path / "fig01.csv"
    target.write_bytes(b"old\n")

    class Boom(Exception):
        pass

    import glidecli.writers.atomic as atomic

    with pytest.raises(Boom):
        with atomic.atomic_open(target, "wb") as handle:
            handle.write(b"partial")
            raise Boom
    assert target.read_bytes() == b"old\n"
    assert names(tmp_path) == ["fig01.csv"]
    atomic_write_bytes(target, b"new\n")
    assert target.read_bytes() == b"new\n" and names(tmp_path) == ["fig01.csv"]


# --------------------------------------------------------------------------- Ctrl-C, SIGTERM
@pytest.mark.slow
@pytest.mark.skipif(not os.path.isdir("/proc/self"), reason="finds leftover workers in /proc")
@pytest.mark.parametrize("signum,status", [(signal.SIGINT, 130), (signal.SIGTERM, 143),
                                           (signal.SIGHUP, 129)])
def test_an_interrupted_run_stops_its_workers_and_leaves_nothing(tmp_path, signum, status):
    """Interrupted in the compute phase: exit 130 (Ctrl-C), 143 (SIGTERM) or 129 (SIGHUP, a
    closed terminal) with one line, no
    worker left, no temporary or changed file.  (How fast it stops is measured by the bench;
    the timeout here only keeps a broken build from hanging the suite.)"""
    folder = tmp_path / "out"
    before = prepare(folder)
    proc = subprocess.Popen(glidecli("all", "--out", folder, "--force", "--jobs", 2),
                            stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True,
                            env=env(None))
    # the compute phase has begun when the two workers exist beside the run (the default
    # spec's 31 figures keep it there for seconds; the run is interrupted at once, so they
    # cost little).  The deadline is a hang guard only: a broken build fails below instead
    # of hanging the suite.
    deadline = time.monotonic() + PROCESS_TIMEOUT
    while (len(leftover_processes(str(folder))) < 3 and proc.poll() is None
           and time.monotonic() < deadline):
        time.sleep(0.02)
    assert proc.poll() is None, "the run ended before it could be interrupted"
    assert len(leftover_processes(str(folder))) >= 3, "the workers never started"
    proc.send_signal(signum)
    rest = proc.stderr.read()
    assert proc.wait(timeout=PROCESS_TIMEOUT) == status
    # (a run slower than progress.LOG_INTERVAL, on a busy machine, has logged its progress,
    # "figures 0/31 (5 s)", before the signal: the log's lines, not the message)
    message = [line for line in rest.splitlines()
               if not re.fullmatch(r"figures \d+/\d+ \(\d+ s\)", line)]
    assert len(message) == 1 and message[0].startswith("glidecli: "), rest
    wait_for_no_process(folder)
    assert not leftover_processes(str(folder)), "worker processes outlived the run"
    assert sorted(os.listdir(folder)) == sorted(["notes.txt", *(n for n, v in before.items()
                                                                if v is not None)])
    for name, was in before.items():
        if was is not None:
            assert (folder / name).read_bytes() == was, name
