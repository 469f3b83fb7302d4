"""The command line in-process (main() with its error mapping, click's CliRunner), and once
through the installed entry point in a real process."""
import os
import pathlib
import subprocess
import sys

import pytest
from click.testing import CliRunner
from helpers import PROCESS_TIMEOUT, child_env, run_cli

import glidecli
from glidecli.cli import cli

MANIFEST = ".glidecli-manifest.json"


def run(args, **kw):
    return run_cli(*args)


def visible(folder):
    return sorted(p.name for p in pathlib.Path(folder).iterdir() if p.name != MANIFEST)


def test_help_and_version():
    r = CliRunner().invoke(cli, ["--help"])
    assert r.exit_code == 0 and "fig" in r.output and "all" in r.output
    r = CliRunner().invoke(cli, ["--version"])
    assert r.exit_code == 0 and glidecli.__version__ in r.output
    for sub in ("fig", "all", "list"):
        r = CliRunner().invoke(cli, [sub, "--help"])
        assert r.exit_code == 0 and "Usage" in r.output


def test_list_shows_sections_and_captions():
    r = CliRunner().invoke(cli, ["list"])
    assert r.exit_code == 0
    assert "Sec. 4.4" in r.output and "typical jet transport" in r.output


@pytest.mark.slow
def test_fig_writes_csv_and_png(tmp_path):
    out = tmp_path / "new" / "dir"
    r = CliRunner().invoke(cli, ["fig", "5", "6", "--out", str(out), "--format", "png",
                                 "--format", "svg"])
    assert r.exit_code == 0, r.output
    names = visible(out)
    assert names == ["fig05.csv", "fig05.png", "fig05.svg", "fig06.csv", "fig06.png", "fig06.svg"]
    assert (out / "fig05.png").read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    assert (out / "fig06.csv").read_text().splitlines()[0].startswith("h_ft,X_mi,t_s")


@pytest.mark.parametrize("args,status,words", [
    (["fig", "32"], 2, "does not exist"),
    (["fig", "0"], 2, "does not exist"),
    (["fig"], 2, "Missing argument"),
    (["fig", "x"], 2, "is not a figure number"),
    (["fig", "5", "--dpi", "0"], 2, "dpi"),
    (["fig", "5", "--format", "gif"], 2, "gif"),
    (["fig", "5", "--spec", "/nonexistent/s.yaml"], 2, "no such spec file"),
    (["nosuch"], 2, "No such command"),
])
def test_usage_errors(args, status, words, tmp_path):
    with_out = args[:1] == ["fig"] and len(args) > 1
    code, out, err = run(args + ["--out", str(tmp_path / "o")] if with_out else args)
    assert code == status, err
    assert words in err
    assert "Traceback" not in err and len(err.strip().splitlines()) <= 3
    assert not (tmp_path / "o").exists() or not any((tmp_path / "o").iterdir())


def test_output_path_is_a_file(tmp_path):
    target = tmp_path / "file"
    target.write_text("keep")
    code, _, err = run(["fig", "5", "--out", str(target)])
    assert code == 1 and "not a folder" in err and "Traceback" not in err
    assert target.read_text() == "keep"


def test_invalid_spec_leaves_output_untouched(tmp_path):
    out = tmp_path / "o"
    out.mkdir()
    (out / "fig05.csv").write_text("old")
    bad = tmp_path / "bad.yaml"
    src = pathlib.Path(glidecli.__file__).with_name("figures.yaml").read_text()
    bad.write_text(src.replace("u: {start: 0, stop: 3, n: 301}", "u: {start: 0, stop: 3, n: 1}"))
    code, _, err = run(["fig", "5", "--spec", str(bad), "--out", str(out)])
    assert code == 2 and f"{bad}:" in err and "figures.5.grid.u.n" in err
    assert (out / "fig05.csv").read_text() == "old" and sorted(os.listdir(out)) == ["fig05.csv"]


def test_internal_errors_are_one_line_or_a_traceback_when_debugging(monkeypatch, tmp_path):
    import glidecli.pipeline as pipeline

    def broken(*args, **kwargs):
        raise ZeroDivisionError("a bug")

    monkeypatch.setattr(pipeline, "produce", broken)
    code, _, err = run(["fig", "5", "--out", str(tmp_path)])
    assert code == 1 and "internal error: ZeroDivisionError: a bug" in err
    assert "GLIDECLI_DEBUG=1" in err and "Traceback" not in err
    monkeypatch.setenv("GLIDECLI_DEBUG", "1")
    with pytest.raises(ZeroDivisionError):
        run(["fig", "5", "--out", str(tmp_path)])


@pytest.mark.slow
def test_installed_entry_point_in_unrelated_folder(tmp_path):
    exe = pathlib.Path(sys.executable).with_name("glidecli")
    assert exe.exists(), "the glidecli console script is not installed"
    proc = subprocess.run([str(exe), "fig", "6"], cwd=tmp_path, capture_output=True, text=True,
                          env=child_env(), timeout=PROCESS_TIMEOUT)
    assert proc.returncode == 0, proc.stderr
    rows = (tmp_path / "out" / "fig06.csv").read_text().splitlines()
    assert len(rows) == 402 and rows[1].split(",")[0] == "0"


@pytest.mark.slow
def test_overlay_draws_full_equations_and_notes_figures_without_one(tmp_path):
    plain, over = tmp_path / "plain", tmp_path / "over"
    assert CliRunner().invoke(cli, ["fig", "4", "--out", str(plain)]).exit_code == 0
    r = CliRunner().invoke(cli, ["fig", "4", "5", "--overlay", "--out", str(over)])
    assert r.exit_code == 0, r.output
    assert "fig05: no overlay" in r.output
    # the curve data are the same; the picture gains the dashed full-equation curve, and its
    # points are written to fig04-overlay.csv
    assert (plain / "fig04.csv").read_bytes() == (over / "fig04.csv").read_bytes()
    assert (plain / "fig04.png").read_bytes() != (over / "fig04.png").read_bytes()
    rows = (over / "fig04-overlay.csv").read_text().splitlines()
    assert rows[0] == "curve,point,x,y" and len(rows) > 10
    assert not (over / "fig05-overlay.csv").exists()


def test_quiet_prints_nothing_but_errors(tmp_path):
    """-q silences progress, the summary line and notes (here: Fig. 5 has no overlay)."""
    code, out, err = run(["fig", "5", "--overlay", "--out", str(tmp_path), "-q"])
    assert code == 0 and out == "" and err == ""
    code, out, err = run(["fig", "5", "--overlay", "--out", str(tmp_path / "b")])
    assert code == 0 and "fig05: no overlay" in err and "1 figure: 1 rebuilt" in err


def test_a_failed_integration_is_one_line_and_status_1(monkeypatch, tmp_path):
    """An IntegrationError from the work (here raised in place of computing Fig. 5) is a
    one-line message and exit status 1, not an internal error; another RuntimeError is not
    dressed up as one."""
    import glidecli.pipeline as pipeline
    from glidecli.motion import IntegrationError

    def fails(*args, **kwargs):
        raise IntegrationError("fig 5: the expected event 'ground' was not reached")

    monkeypatch.setattr(pipeline, "render_figure", fails)
    status, _, err = run_cli("fig", "5", "--out", tmp_path / "o")
    assert status == 1 and err.count("\n") == 1, err
    assert "numerical integration failed: fig 5: the expected event" in err

    def breaks(*args, **kwargs):
        raise RuntimeError("a bug")

    monkeypatch.setattr(pipeline, "render_figure", breaks)
    status, _, err = run_cli("fig", "5", "--out", tmp_path / "o")
    assert status != 0 and "numerical integration failed" not in err


def test_the_code_fingerprint_reads_the_versions_importlib_metadata_reads():
    """buildcache.installed_version finds each library's version without importing
    importlib.metadata: the version it finds is the one importlib.metadata finds (a wrong
    one would key the build cache on the wrong library, a None would key every version
    alike), and an unknown name is None, not another distribution's version."""
    from importlib import metadata

    from glidecli.buildcache import LIBRARIES, installed_version

    for library in (*LIBRARIES, "pip", "glidecli"):
        assert installed_version(library) == metadata.version(library), library
    assert installed_version("glidecli-no-such-distribution") is None
