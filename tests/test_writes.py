"""Writing: a failure part-way through the write leaves the output folder exactly as it was
(two phases: every temporary written first, then all renamed), and a successful run prints no
warning."""
import os
import subprocess
import sys
from pathlib import Path

import pytest
from helpers import PROCESS_TIMEOUT, child_env, run_cli

import glidecli
import glidecli.writers.atomic as atomic

MANIFEST = ".glidecli-manifest.json"


def state(folder):
    return {p.name: (p.read_bytes(), p.stat().st_mtime_ns) for p in Path(folder).iterdir()}


def old_folder(tmp_path):
    out = tmp_path / "out"
    out.mkdir()
    (out / "fig05.csv").write_bytes(b"old csv\n")
    (out / "fig05.png").write_bytes(b"old png")
    return out


def test_an_oserror_in_the_middle_of_phase_one_changes_nothing(tmp_path, monkeypatch):
    out = old_folder(tmp_path)
    before = state(out)
    real = os.fdopen
    calls = []

    def failing_fdopen(fd, *args, **kwargs):
        calls.append(fd)
        if len(calls) == 2:                    # the second file: the first is already written
            os.close(fd)
            raise OSError(28, "No space left on device")
        return real(fd, *args, **kwargs)

    monkeypatch.setattr(atomic.os, "fdopen", failing_fdopen)
    status, _, err = run_cli("fig", "5", "--out", out)
    assert status == 1 and "No space left on device" in err and len(err.splitlines()) == 1
    assert state(out) == before                # no new CSV beside the old PNG, no temporary


@pytest.mark.slow
def test_a_file_size_limit_changes_nothing(tmp_path):
    """The issue's reproduction: (ulimit -f 30; glidecli fig 5) over older files."""
    out = old_folder(tmp_path)
    before = state(out)
    exe = Path(sys.executable).with_name("glidecli")
    cmd = f"ulimit -f 30; exec '{exe}' fig 5 --out '{out}'"
    # Under the limit, CPython's own byte-code cache would be cut short too: importlib writes
    # a .pyc with one write() and renames it into place even when the write was short, and
    # every later import of that module fails ("marshal data too short").  The child compiles
    # in memory only, and the package's caches are held unchanged.
    env = {**child_env(), "PYTHONDONTWRITEBYTECODE": "1"}
    caches = Path(glidecli.__file__).parent

    def cached():
        return {p: (p.stat().st_size, p.stat().st_mtime_ns) for p in caches.rglob("*.pyc")}

    before_caches = cached()
    proc = subprocess.run(["bash", "-c", cmd], capture_output=True, text=True, env=env,
                          timeout=PROCESS_TIMEOUT)
    assert proc.returncode == 1, proc.stderr
    assert "File too large" in proc.stderr and "Traceback" not in proc.stderr
    assert state(out) == before
    assert cached() == before_caches


@pytest.mark.slow
def test_a_successful_run_prints_no_warning(tmp_path):
    status, out, err = run_cli("fig", "1", "2", "10", "24", "--out", tmp_path, "-q")
    assert status == 0 and err == "" and out == ""


@pytest.mark.parametrize("args", [("verify", "9", "--out", "{out}"), ("report", "--out", "{out}",
                                  "--spec", "{bad}")])
def test_verify_and_report_create_no_folder_on_a_bad_spec(tmp_path, args):
    bad = tmp_path / "bad.yaml"
    bad.write_text("constants: {g_ft_s2: 32.174, lambda_ft: 23200}\nfigures: {9: {caption: x}}\n")
    out = tmp_path / "new" / "folder"
    filled = [a.format(out=out, bad=bad) for a in args]
    if "--spec" not in filled:
        filled += ["--spec", str(bad)]
    status, _, err = run_cli(*filled)
    assert status == 2 and "figures.9" in err
    assert not (tmp_path / "new").exists()
