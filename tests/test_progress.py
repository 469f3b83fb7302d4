"""Progress a log can read (glidecli.progress.LogProgress, driven by a fake clock), the
Console's choice of a progress (a bar on a terminal, lines in a log, nothing when quiet, the
null object for the API) and the workers' heartbeat (glidecli.processes.parallel_map)."""
import io
import os

import pytest
from helpers import run_cli

import glidecli.cli.console as cli_module
import glidecli.progress
from glidecli.progress import LOG_INTERVAL, SILENT, LogProgress, Progress


class Clock:
    """A fake clock: seconds that pass only when the test says so."""

    def __init__(self, now=100.0):
        self.now = now

    def __call__(self):
        return self.now


def _log(interval=5.0):
    lines, clock = [], Clock()
    return LogProgress(lines.append, clock, interval), lines, clock


def test_a_log_hears_nothing_of_a_run_shorter_than_the_interval():
    progress, lines, clock = _log()
    progress.phase("figures", 31)
    for _ in range(31):
        clock.now += 0.15          # 31 steps in 4.65 s
        progress.advance()
    progress.beat()
    progress.close()
    assert lines == []


def test_a_long_phase_writes_a_line_every_interval_not_one_per_step():
    progress, lines, clock = _log()
    progress.phase("figures", 31)
    stamps = []
    for _ in range(31):
        clock.now += 1.2           # 37.2 s of steps of 1.2 s
        progress.advance()
        if len(lines) > len(stamps):
            stamps.append(clock.now)
    # a line at the first step at least 5 s after the last line: 6.0, 12.0, ... 36.0 s
    assert lines == [f"figures {k}/31 ({1.2 * k:.0f} s)" for k in (5, 10, 15, 20, 25, 30)]
    gaps = [b - a for a, b in zip([100.0, *stamps], stamps)]
    assert all(LOG_INTERVAL <= gap < LOG_INTERVAL + 1.2 for gap in gaps), gaps


def test_a_phase_that_starts_late_says_so_at_once():
    """The first phase starts 7 s after the command (the spec's validation, imports): its
    first line comes when it starts, with 0 steps done; the next phase likewise."""
    progress, lines, clock = _log()
    clock.now += 7.0
    progress.phase("report: figures", 31)
    progress.advance(3)
    clock.now += 6.0
    progress.phase("report: checks", 31)
    assert lines == ["report: figures 0/31 (7 s)", "report: checks 0/31 (13 s)"]


def test_a_heartbeat_keeps_a_log_alive_through_a_long_step():
    """A step of 23 s (one figure verified by a worker): the parent's heartbeat, once a second,
    writes the unchanged count every 5 s; nothing after close."""
    progress, lines, clock = _log()
    progress.phase("checks", 2)
    for _ in range(23):
        clock.now += 1.0
        progress.beat()
    progress.advance()
    assert lines == ["checks 0/2 (5 s)", "checks 0/2 (10 s)", "checks 0/2 (15 s)",
                     "checks 0/2 (20 s)"]
    progress.close()
    clock.now += 60.0
    progress.beat()
    progress.advance()
    assert len(lines) == 4


def test_the_interval_defaults_to_the_module_constant():
    assert LogProgress(print).interval == LOG_INTERVAL == 5.0


def test_the_null_progress_says_nothing_and_takes_every_call():
    for progress in (SILENT, Progress()):
        progress.phase("figures", 3)
        progress.advance()
        progress.step("item")
        progress.beat()
        progress.close()


# --------------------------------------------------------------------------- the console
def test_the_console_picks_lines_off_a_terminal_a_bar_on_one_nothing_when_quiet(monkeypatch):
    monkeypatch.setattr(cli_module.sys, "stderr", io.StringIO())
    log = cli_module.Console().progress()
    log.close()
    assert type(log) is LogProgress
    assert type(cli_module.Console(quiet=True).progress()) is Progress
    monkeypatch.setattr(cli_module, "isatty", lambda stream: True)
    assert type(cli_module.Console().progress()) is cli_module.TerminalProgress
    assert type(cli_module.Console(quiet=True).progress()) is Progress


def test_a_log_gets_progress_lines_and_quiet_gets_none(monkeypatch, tmp_path):
    """Off a terminal: with an interval of 0 the phase's start, each heartbeat (one per figure
    validated) and each step is a line (`figures 0/2 (0 s)` ... `figures 2/2 (1 s)`), then the
    summary; -q leaves stderr empty; with the interval longer than the run, the summary
    alone."""
    import re

    monkeypatch.setattr(glidecli.progress, "LOG_INTERVAL", 0.0)
    monkeypatch.setattr(glidecli.progress, "LOG_TICK", 0)      # only the work's own calls
    status, _, err = run_cli("fig", "5", "6", "--out", tmp_path / "a", "--force")
    *lines, summary = err.splitlines()
    counts = [int(re.fullmatch(r"figures (\d)/2 \(\d+ s\)", line).group(1)) for line in lines]
    assert status == 0 and counts == [0, 0, 0, 1, 2], err
    assert summary.startswith("2 figures: 2 rebuilt")
    status, _, err = run_cli("fig", "5", "6", "--out", tmp_path / "b", "-q")
    assert status == 0 and err == ""
    monkeypatch.setattr(glidecli.progress, "LOG_INTERVAL", 1e9)
    status, _, err = run_cli("fig", "5", "6", "--out", tmp_path / "c")
    assert status == 0 and len(err.splitlines()) == 1 and "2 figures: 2 rebuilt" in err


# --------------------------------------------------------------------------- the heartbeat
def _read_one_byte(fd):
    """(A worker) block until the parent's heartbeat writes a byte to the pipe."""
    return os.read(fd, 1)


def test_a_parent_waiting_for_its_workers_beats_once_a_second():
    """Two workers that each wait for a byte only the parent's heartbeat (on_wait) sends: the
    map ends only if the heartbeat comes while nothing finishes, and each item is reported
    done once, in the order of the results."""
    from glidecli.processes import parallel_map

    read, write = os.pipe()
    beats, done = [], []

    def beat():
        beats.append(1)
        os.write(write, b"x")

    try:
        results = parallel_map(_read_one_byte, [(read,), (read,)], jobs=2, on_done=done.append,
                               on_wait=beat)
    finally:
        os.close(read)
        os.close(write)
    assert results == [b"x", b"x"] and len(beats) == 2 and sorted(done) == [(read,), (read,)]


@pytest.mark.parametrize("columns", [60, 80, 120])
def test_the_terminal_bar_fits_the_terminal_less_one_column(monkeypatch, columns):
    """click's bar, its ETA shown and at 100%, is at most columns - 1 wide: a line as wide
    as the terminal would wrap, and every redraw would leave a line behind."""
    import re

    stream = io.StringIO()
    stream.isatty = lambda: True
    monkeypatch.setattr(cli_module.sys, "stderr", stream)
    monkeypatch.setenv("COLUMNS", str(columns))
    progress = cli_module.TerminalProgress()
    for label in ("figures", "report: flat-Earth map"):
        progress.phase(label, 80)
        progress.bar.eta_known = True          # (click shows the ETA after a few steps)
        progress.bar.avg = [1000.0]            # an ETA of hours: "22:13:20"
        for _ in range(80):
            progress.advance()
    progress.close()
    shown = [line.rsplit("\r", 1)[-1] for line in
             re.sub(r"\x1b\[[0-9;?]*[A-Za-z]", "", stream.getvalue()).split("\n")]
    assert [line.split("  [")[0] for line in shown if line] == ["figures",
                                                                "report: flat-Earth map"]
    assert max(len(line) for line in re.split(r"[\r\n]", re.sub(
        r"\x1b\[[0-9;?]*[A-Za-z]", "", stream.getvalue()))) <= columns - 1


# --------------------------------------------------------------------------- the ticker
def _wait_for(condition, limit=30.0):
    """Poll ``condition`` until it holds (a bound on a hang, not a timing assertion)."""
    import time

    deadline = time.monotonic() + limit
    while not condition() and time.monotonic() < deadline:
        time.sleep(0.01)
    assert condition(), "the condition never held"


def _tickers_alive():
    import threading

    return [t for t in threading.enumerate() if t.name == "glidecli-log-ticker"]


def test_the_ticker_writes_through_a_step_that_never_ends_and_stops_at_close():
    """A phase whose one step never reports (a long PDF page): the command line's ticker beats
    for it, so lines come all the same; after close() the thread is gone and nothing more is
    written."""
    lines = []
    progress = LogProgress(lines.append, interval=0.0, tick=0.01)
    progress.phase("report: PDF pages", 3)
    _wait_for(lambda: len(lines) >= 3)
    assert set(lines[1:3]) <= {f"report: PDF pages 0/3 ({s} s)" for s in range(0, 30)}
    progress.close()
    assert _tickers_alive() == []
    written = len(lines)
    progress.beat()
    assert len(lines) == written


def test_the_ticker_ends_quietly_when_its_log_cannot_be_written():
    import threading

    def broken(line):
        if threading.current_thread().name == "glidecli-log-ticker":
            raise BrokenPipeError("stderr is closed")

    progress = LogProgress(broken, interval=0.0, tick=0.01)
    progress.phase("figures", 31)
    _wait_for(lambda: _tickers_alive() == [])
    progress.close()


def test_a_forked_worker_inherits_no_ticker_and_the_parent_ticks_on():
    """parallel_map forks while the ticker runs: each worker has one thread (no ticker that
    could hold a lock across the fork), and the parent's ticker is back after the fork."""
    import threading

    from glidecli.processes import parallel_map

    lines = []
    progress = LogProgress(lines.append, interval=0.0, tick=0.01)
    progress.phase("figures", 2)
    try:
        counts = parallel_map(threading.active_count, [(), ()], jobs=2)
        assert counts == [1, 1]
        assert len(_tickers_alive()) == 1
        before = len(lines)
        _wait_for(lambda: len(lines) > before)
    finally:
        progress.close()
    assert _tickers_alive() == []


def test_the_command_line_ticks_and_quiet_does_not(monkeypatch):
    monkeypatch.setattr(cli_module.sys, "stderr", io.StringIO())
    progress = cli_module.Console().progress()
    try:
        assert len(_tickers_alive()) == 1
    finally:
        progress.close()
    assert _tickers_alive() == []
    cli_module.Console(quiet=True).progress().close()
    assert _tickers_alive() == []
