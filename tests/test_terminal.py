"""What a user sees: every line a command prints on a 60-column terminal fits it (a real
pseudo-terminal of 60 columns, the output laid out as a terminal lays it out: a line wider
than the terminal wraps, a carriage return goes back to the start of the row it is on), and
a log (stderr a pipe) hears of a long command at least every 10 seconds.  Real processes:
the terminal and the pipe are the point."""
import fcntl
import os
import re
import select
import struct
import subprocess
import termios
import time

import pytest
from helpers import CHEAP, PROCESS_TIMEOUT, child_env, glidecli_argv, run_cli, subset_spec

from glidecli.statements import render

pytestmark = pytest.mark.slow

COLUMNS = 60
ESCAPE = re.compile(r"\x1b\[[0-9;?]*[A-Za-z]")      # click hides and shows the cursor


def in_terminal(argv, cwd, columns=COLUMNS, stderr_too=True, stdout_too=True):
    """Run ``argv`` with standard output and error on a pseudo-terminal ``columns`` wide
    (either one to /dev/null instead without ``stdout_too`` or ``stderr_too``), COLUMNS and
    LINES unset: (exit status, everything written to the terminal)."""
    master, slave = os.openpty()
    fcntl.ioctl(slave, termios.TIOCSWINSZ, struct.pack("HHHH", 24, columns, 0, 0))
    env = {k: v for k, v in child_env().items() if k not in ("COLUMNS", "LINES")}
    env["PYTHONIOENCODING"] = "utf-8"
    proc = subprocess.Popen(argv, stdin=slave, stdout=slave if stdout_too else subprocess.DEVNULL,
                            stderr=slave if stderr_too else subprocess.DEVNULL, cwd=cwd,
                            env=env)
    os.close(slave)
    chunks, deadline = [], time.monotonic() + PROCESS_TIMEOUT
    try:
        while time.monotonic() < deadline:
            if not select.select([master], [], [], 1.0)[0]:
                continue
            try:
                chunk = os.read(master, 65536)
            except OSError:          # EIO: the last writer closed the terminal
                break
            if not chunk:
                break
            chunks.append(chunk)
        else:
            proc.kill()
    finally:
        os.close(master)
    return proc.wait(timeout=60), b"".join(chunks).decode("utf-8")


def displayed_lines(text):
    """The lines as they stand once drawn: escapes dropped, each line what follows its last
    carriage return (a redrawn bar: its last drawing)."""
    text = ESCAPE.sub("", text).replace("\r\n", "\n")
    return [line.rstrip("\r").rsplit("\r", 1)[-1].rstrip() for line in text.split("\n")]


def screen_rows(text, columns=COLUMNS):
    """The rows of a terminal ``columns`` wide after ``text``: a character written past the
    last column starts a new row (the line wraps), a carriage return goes back to the start
    of the current row, a line feed starts a new row."""
    rows, col = [[]], 0
    for ch in ESCAPE.sub("", text):
        if ch == "\r":
            col = 0
        elif ch == "\n":
            rows.append([])
            col = 0
        else:
            if col == columns:
                rows.append([])
                col = 0
            row = rows[-1]
            row[col:col + 1] = [ch]
            col += 1
    return ["".join(row).rstrip() for row in rows]


def test_the_emulated_terminal_shows_a_staircase_for_a_bar_too_wide():
    """(The yardstick.)  Ten redraws of a 63-character bar on 60 columns leave ten rows; of a
    59-character one, one."""
    wide = "".join("\r" + "x" * 63 for _ in range(10)) + "\n"
    narrow = "".join("\r" + "x" * 59 for _ in range(10)) + "\n"
    assert len([r for r in screen_rows(wide) if r]) == 11
    assert len([r for r in screen_rows(narrow) if r]) == 1


def test_all_on_a_60_column_terminal_fits_and_leaves_no_staircase(tmp_path):
    """`glidecli all --force` (a bar redrawn at each figure, then the summary): no line wider
    than 59 characters, and on the screen one row for the bar and one for the summary.  On a
    spec of two of the cheapest figures: the bar is as wide with two figures as with 31 (its
    width is the terminal's less the label and the percentage, not the count), and its three
    drawings (0%, 50%, 100%) leave three rows if it is too wide, as 32 would."""
    spec = subset_spec(tmp_path / "two.yaml", CHEAP[:2])
    status, text = in_terminal(glidecli_argv("all", "--force", "--out", "out", "--spec", spec,
                                             "--jobs", "1"),
                               tmp_path)
    assert status == 0, text
    lines = [line for line in displayed_lines(text) if line]
    assert max(len(line) for line in lines) <= COLUMNS - 1, lines
    rows = [row for row in screen_rows(text) if row]
    assert [row.split("  [")[0] for row in rows[:-1]] == ["figures"], rows
    assert rows[-1].startswith("2 figures: 2 rebuilt, 0 up to date -> out/ in "), rows
    assert "100%" in rows[0]


def test_the_bar_fits_the_terminal_of_stderr_when_stdout_is_redirected(tmp_path):
    """`glidecli fig 5 6 --force > file`: stderr alone on the 60-column terminal (shutil would
    measure stdout's and fall back to 80 columns): the bar and the summary fit."""
    status, text = in_terminal(glidecli_argv("fig", "5", "6", "--force", "--out", "out"),
                               tmp_path, stdout_too=False)
    assert status == 0, text
    rows = [row for row in screen_rows(text) if row]
    assert max(len(line) for line in displayed_lines(text)) <= COLUMNS - 1, rows
    assert [row.split("  [")[0] for row in rows] == ["figures", rows[-1]], rows
    assert rows[-1].startswith("2 figures: 2 rebuilt")


def _same_words(shown, whole):
    """The terminal's text holds the words of the whole lines, in order, none cut in two."""
    assert shown.split() == whole.split()


@pytest.mark.parametrize("args", [["list"], ["columns"], ["columns", "19", "24"], ["docs"]])
def test_list_columns_and_docs_wrap_at_spaces_on_a_60_column_terminal(args, tmp_path):
    status, shown = in_terminal(glidecli_argv(*args), tmp_path, stderr_too=False)
    assert status == 0, shown
    whole_status, whole, _ = run_cli(*args)          # stdout not a terminal: whole lines
    assert whole_status == 0
    assert max(len(line) for line in whole.splitlines()) > COLUMNS     # something to wrap
    lines = displayed_lines(shown)
    assert max(len(line) for line in lines) <= COLUMNS - 1, max(lines, key=len)
    _same_words(shown, whole)


def test_simulate_fits_a_60_column_terminal_with_every_number_shown(tmp_path):
    """`glidecli simulate` of the capsule (a summary table 120 and more columns wide) on 60
    columns: each quantity a block of lines, every line at most 59 wide, every number and
    word of the whole table (stdout a pipe) on the screen, none cut in two."""
    capsule = os.path.join(os.path.dirname(__file__), "..", "examples", "capsule.yaml")
    status, shown = in_terminal(glidecli_argv("simulate", capsule, "--out", "out", "-q"),
                                tmp_path, stderr_too=False)
    assert status == 0, shown
    whole_status, whole, _ = run_cli("simulate", capsule, "--out", tmp_path / "o", "-q")
    assert whole_status == 0
    assert max(len(line) for line in whole.splitlines()) > 100
    lines = displayed_lines(shown)
    assert max(len(line) for line in lines) <= COLUMNS - 1, max(lines, key=len)
    head = {"quantity", "unit", "closed_form", "flat", "spherical", "flat/closed-1",
            "sph/closed-1", "sph/flat-1"}
    words = [w.strip("[]") for w in shown.split()]
    wanted = [w for w in whole.split() if w not in head]
    assert sorted(set(wanted) - set(words)) == []


def test_claims_wrap_at_spaces_on_a_60_column_terminal(tmp_path, claim_results):
    """The claims on 60 columns: the words of the whole lines (the text of the session's
    claims, rendered without a width), none cut in two, each line at most 59 wide."""
    status, shown = in_terminal(glidecli_argv("claims"), tmp_path, stderr_too=False)
    assert status == 0, shown
    whole = render(claim_results, "text")
    assert max(len(line) for line in whole.splitlines()) > COLUMNS
    lines = displayed_lines(shown)
    assert max(len(line) for line in lines) <= COLUMNS - 1, max(lines, key=len)
    _same_words(shown, whole)


def test_verify_fits_a_60_column_terminal_with_every_word_whole(tmp_path):
    """`glidecli verify 4 18` on 60 columns (each check a block of lines: the table's columns
    do not fit): no line over 59, every word one of the table's whole lines (or a heading)."""
    from glidecli.writers import verify_table

    status, shown = in_terminal(glidecli_argv("verify", "4", "18", "--out", "out"), tmp_path,
                                stderr_too=False)
    assert status == 0, shown
    whole_status, whole, _ = run_cli("verify", "4", "18", "--out", tmp_path / "out")
    assert whole_status == 0 and max(len(line) for line in whole.splitlines()) > COLUMNS
    lines = displayed_lines(shown)
    assert max(len(line) for line in lines) <= COLUMNS - 1, max(lines, key=len)
    words = set(whole.split()) | set(verify_table.HEAD) | set(verify_table.SHORT_HEAD)
    shown_words = {w for w in shown.split() if set(w) != {"-"}}      # (the rules: "----")
    assert shown_words <= words, sorted(shown_words - words)
    assert shown_words >= {w for line in whole.splitlines()[2:] for w in line.split()}


def test_a_log_of_the_report_is_never_silent_for_10_s(small_cli):
    """`glidecli report` with stderr a pipe (conftest ``small_cli``: the small report, ~20-40
    s, in its own process), each line timestamped as it arrived: from the start to the exit
    no gap of more than 10 s, the lines being progress lines (`report: checks 1/2 (11 s)`)
    and the summary last."""
    proc, _ = small_cli
    assert proc.returncode == 0, proc.stderr
    times = [0.0] + [t for t, _ in small_cli.stamps] + [small_cli.seconds]
    gaps = [b - a for a, b in zip(times, times[1:])]
    assert max(gaps) <= 10.0, small_cli.stamps
    *progress, summary = [line for _, line in small_cli.stamps]
    assert summary.startswith("report: rebuilt -> "), small_cli.stamps
    assert all(re.fullmatch(r"report: [\w -]+ \d+/\d+ \(\d+ s\)", line) for line in progress), \
        progress
