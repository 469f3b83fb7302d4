"""Incremental builds: a figure is rebuilt only when something its outputs depend on changed,
and a file whose bytes would be identical is never rewritten (its mtime and inode stay)."""
import json
import os
import pathlib
import shutil

import pytest
from helpers import PROCESS_TIMEOUT, run_cli, subset_spec

import glidecli
from glidecli import buildcache

MANIFEST = buildcache.MANIFEST_NAME
PICK = (2, 5, 13, 26)         # cheap figures of four sections: Secs. 4.2, 4.4, 5.3, 5.4
FEW = (2, 5)                  # the two cheapest, for the tests that rebuild every figure


def small_spec(tmp_path, text=None, numbers=PICK):
    """A spec copy (the default's text, comments and all) that declares only PICK's figures."""
    return subset_spec(tmp_path / "spec.yaml", numbers, text)


def stamps(folder):
    """{file: (inode, mtime_ns)} of the visible files: what a rewrite would change."""
    out = {}
    for entry in os.scandir(folder):
        if not entry.name.startswith("."):
            st = entry.stat()
            out[entry.name] = (st.st_ino, st.st_mtime_ns)
    return out


def build(spec, out, *extra):
    status, stdout, err = run_cli("all", "--spec", spec, "--out", out, "--jobs", 1, *extra)
    assert status == 0, err
    return err.strip().splitlines()[-1]          # the summary line


def first_build_of(folder, numbers):
    """``numbers``' figures built into an empty folder: every figure rebuilt."""
    spec = small_spec(folder, numbers=numbers)
    out = folder / "out"
    summary = build(spec, out)
    assert summary.startswith(f"{len(numbers)} figures: {len(numbers)} rebuilt, 0 up to date")
    return spec, out


def copy_of(first, tmp_path):
    """A test's own copy of a first build: the spec and the output folder with its manifest
    (the manifest keys the spec's values, not its path, and the files' bytes)."""
    spec, out = tmp_path / "spec.yaml", tmp_path / "out"
    shutil.copy2(first[0], spec)
    shutil.copytree(first[1], out)
    return spec, out


@pytest.fixture(scope="module")
def first_build(tmp_path_factory):
    return first_build_of(tmp_path_factory.mktemp("first_build"), PICK)


@pytest.fixture(scope="module")
def first_build_of_few(tmp_path_factory):
    return first_build_of(tmp_path_factory.mktemp("first_build_of_few"), FEW)


@pytest.fixture()
def built(first_build, tmp_path):
    """A copy of the first build of PICK's figures."""
    return copy_of(first_build, tmp_path)


@pytest.fixture()
def built_few(first_build_of_few, tmp_path):
    """A copy of the first build of FEW's figures (for a test that rebuilds every figure)."""
    return copy_of(first_build_of_few, tmp_path)


def test_nothing_changed_nothing_rebuilt_nothing_rewritten(built):
    spec, out = built
    before = stamps(out)
    summary = build(spec, out)
    assert summary.startswith(f"{len(PICK)} figures: 0 rebuilt, {len(PICK)} up to date")
    assert stamps(out) == before


@pytest.mark.slow        # a real process: what it imports is the point
def test_a_run_with_nothing_to_do_imports_neither_numpy_nor_matplotlib(built):
    """`glidecli all` with every figure up to date reads the spec and the manifest and hashes
    a few files, and `glidecli verify` with every check cached reads them back: neither needs
    the solver or the plotting, so neither loads them (the time they take to import, ~0.2 s,
    is most of such a run)."""
    import subprocess
    import sys

    from helpers import run_cli

    spec, out = built
    status, _, err = run_cli("verify", "--spec", str(spec), "--out", str(out), "--jobs", "1")
    assert status == 0 and f"{len(PICK)} computed" in err, err
    code = ("import sys\nfrom glidecli.entry import main\n"
            "for command in ('all', 'verify'):\n"
            f"    sys.argv = ['glidecli', command, '--spec', {str(spec)!r},"
            f" '--out', {str(out)!r}]\n"
            "    try:\n        main()\n    except SystemExit as end:\n"
            "        assert not end.code, end.code\n"
            "print(sorted(m for m in ('numpy', 'matplotlib', 'scipy') if m in sys.modules))\n")
    proc = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                          timeout=PROCESS_TIMEOUT)
    assert proc.returncode == 0, proc.stderr
    assert "0 rebuilt" in proc.stderr and "0 computed" in proc.stderr, proc.stderr
    assert proc.stdout.splitlines()[-1] == "[]", (proc.stdout, proc.stderr)


def test_an_edited_caption_rebuilds_only_that_figure(built, tmp_path):
    spec, out = built
    before = stamps(out)
    text = spec.read_text(encoding="utf-8")
    edited = text.replace("The functions A(u) and B(u).", "The functions A(u) and B(u), edited.")
    assert edited != text
    spec.write_text(edited, encoding="utf-8")
    summary = build(spec, out)
    assert summary.startswith(f"{len(PICK)} figures: 1 rebuilt, {len(PICK) - 1} up to date")
    after = stamps(out)
    changed = sorted(name for name in before if after[name] != before[name])
    # the picture shows the caption; the CSV's bytes are the same, so it is not rewritten
    assert changed == ["fig05.png"]


@pytest.mark.slow
def test_an_edited_constant_rebuilds_every_figure_that_uses_it(built):
    spec, out = built
    text = spec.read_text(encoding="utf-8")
    spec.write_text(text.replace("lambda_ft: 23200", "lambda_ft: 24000"), encoding="utf-8")
    old = (out / "fig13.csv").read_bytes()
    summary = build(spec, out)
    assert summary.startswith(f"{len(PICK)} figures: {len(PICK)} rebuilt, 0 up to date")
    assert (out / "fig13.csv").read_bytes() != old     # V_ft_s = u sqrt(lambda g) changed


def test_a_deleted_png_comes_back_alone_and_identical(built):
    spec, out = built
    original = (out / "fig02.png").read_bytes()
    (out / "fig02.png").unlink()
    before = stamps(out)
    summary = build(spec, out)
    assert summary.startswith(f"{len(PICK)} figures: 1 rebuilt, {len(PICK) - 1} up to date")
    assert (out / "fig02.png").read_bytes() == original
    after = stamps(out)
    assert {n for n in after if after[n] != before.get(n)} == {"fig02.png"}


def test_an_edited_output_file_is_rebuilt(built):
    spec, out = built
    original = (out / "fig26.csv").read_bytes()
    (out / "fig26.csv").write_bytes(original.replace(b"0.1,", b"0.2,", 1))
    summary = build(spec, out)
    assert summary.startswith(f"{len(PICK)} figures: 1 rebuilt")
    assert (out / "fig26.csv").read_bytes() == original


@pytest.mark.slow
@pytest.mark.parametrize("damage", [b"", b"{not json", b'{"format": 99}', b"[1, 2]",
                                    b'{"format": 1, "entries": {"5": {"key": 3}}}'])
def test_a_corrupted_manifest_means_a_full_rebuild(built_few, damage):
    spec, out = built_few
    (out / MANIFEST).write_bytes(damage)
    summary = build(spec, out)
    assert summary.startswith(f"{len(FEW)} figures: {len(FEW)} rebuilt, 0 up to date")
    assert json.loads((out / MANIFEST).read_text())["format"] == buildcache.FORMAT_VERSION


@pytest.mark.slow
def test_a_change_of_the_code_means_a_full_rebuild(built_few, monkeypatch):
    spec, out = built_few
    monkeypatch.setitem(buildcache._CODE, "key", "another version of the code")
    summary = build(spec, out)
    assert summary.startswith(f"{len(FEW)} figures: {len(FEW)} rebuilt, 0 up to date")


def _edit(monkeypatch, source):
    """From here on, glidecli's code fingerprint reads ``source`` with a line appended (as if
    it were edited), computed afresh."""
    real_open = open

    def patched(path, *args, **kwargs):
        handle = real_open(path, *args, **kwargs)
        if os.fspath(path) == os.fspath(source):
            import io

            return io.BytesIO(handle.read() + b"# edited\n")
        return handle

    monkeypatch.setattr(buildcache, "_CODE", {})
    monkeypatch.setattr("builtins.open", patched)


def test_the_code_fingerprint_covers_every_source_file(monkeypatch):
    monkeypatch.setattr(buildcache, "_CODE", {})
    first = buildcache.code_fingerprint()
    monkeypatch.setattr(buildcache, "_CODE", {})
    assert buildcache.code_fingerprint() == first          # deterministic
    source = pathlib.Path(glidecli.__file__).with_name("units.py")
    _edit(monkeypatch, source)
    assert buildcache.code_fingerprint() != first


@pytest.mark.parametrize("module", ["simulation/second_order.py", "solver/chapman.py",
                                    "motion/chapman.py"])
def test_the_report_key_covers_the_second_order_map(module, monkeypatch):
    """The report shows the second-order validity map, computed from nothing but the code
    (its grid, Chapman's theory, the spherical integration): an edit of the theory's modules
    is another report key (glidecli report rebuilds), as a spec's edit is."""
    from glidecli.report.cache import report_key
    from glidecli.spec import load_spec

    spec = load_spec()
    monkeypatch.setattr(buildcache, "_CODE", {})
    first = report_key(spec)
    source = pathlib.Path(glidecli.__file__).parent / module
    assert source.is_file()
    _edit(monkeypatch, source)
    assert report_key(spec) != first


@pytest.mark.slow
def test_force_and_options_rebuild(built_few):
    spec, out = built_few
    assert build(spec, out, "--force").startswith(f"{len(FEW)} figures: {len(FEW)} rebuilt")
    summary = build(spec, out, "--format", "svg")        # another format: another key
    assert summary.startswith(f"{len(FEW)} figures: {len(FEW)} rebuilt")
    assert (out / "fig05.svg").exists()


def test_key_ignores_layout_but_not_values(tmp_path):
    from glidecli.spec import load_spec

    spec_a = load_spec(small_spec(tmp_path))
    text = small_spec(tmp_path).read_text(encoding="utf-8")
    (tmp_path / "b.yaml").write_text("# a comment\n" + text.replace("n: 301", "n: 301.0"),
                                     encoding="utf-8")
    spec_b = load_spec(tmp_path / "b.yaml")
    assert buildcache.figure_key(spec_a, 5) == buildcache.figure_key(spec_b, 5)
    (tmp_path / "c.yaml").write_text(text.replace("n: 301", "n: 302"), encoding="utf-8")
    assert buildcache.figure_key(load_spec(tmp_path / "c.yaml"), 5) != buildcache.figure_key(
        spec_a, 5)


def test_verify_is_cached_like_the_figures(tmp_path):
    spec = small_spec(tmp_path)
    out = tmp_path / "v"
    status, first, err = run_cli("verify", "5", "2", "--spec", spec, "--out", out, "--jobs", 1)
    assert status == 0, err and "2 computed, 0 up to date" in err
    stamp = (out / "verify.csv").stat().st_mtime_ns
    status, second, err = run_cli("verify", "5", "2", "--spec", spec, "--out", out, "--jobs", 1)
    assert status == 0 and "0 computed, 2 up to date" in err
    assert second == first and (out / "verify.csv").stat().st_mtime_ns == stamp
