"""The documents that are generated or checked from the code: docs/CSV.md (the data
dictionary), the gallery target, and no pointer outside the repository."""
import pathlib
import subprocess
import sys

import pytest

ROOT = pathlib.Path(__file__).resolve().parent.parent


def test_csv_doc_is_up_to_date():
    from glidecli.datadict import csv_markdown

    path = ROOT / "docs" / "CSV.md"
    assert path.read_text(encoding="utf-8") == csv_markdown(), (
        "docs/CSV.md is out of date: run `make docs`")


def _csv(figure, n):
    from glidecli.writers.csvfile import csv_text

    return csv_text(figure(n)[1])      # the bytes `glidecli fig N` writes (tests/test_cli.py)


def test_every_csv_column_is_described(figure):
    """The declared columns are exactly each CSV's header, in order."""
    from glidecli.datadict import columns_of
    from glidecli.spec import load_spec

    for n in load_spec().figures:
        header = _csv(figure, n).split("\n", 1)[0]
        assert header.split(",") == list(columns_of(n)), f"fig {n}"


def test_every_csv_keeps_the_contract(figure):
    from glidecli.datadict import contract_problems
    from glidecli.spec import load_spec

    found = {n: contract_problems(n, _csv(figure, n)) for n in load_spec().figures}
    assert {n: p for n, p in found.items() if p} == {}


def test_the_contract_check_catches_a_broken_file(figure):
    from glidecli.datadict import contract_problems

    text = _csv(figure, 1)
    assert contract_problems(1, text) == []
    assert contract_problems(1, text.replace("\n-2,", "\nnan,", 1))
    lines = text.split("\n")
    assert contract_problems(1, "\n".join(lines[:100]) + "\n")          # too few points
    assert contract_problems(1, "C,u,gamma_deg\n" + "\n".join(lines[1:]))  # wrong columns


def test_ci_checks_a_folder_of_csvs_against_the_contract(figure, tmp_path):
    """datadict.check_folder, what .ci/run holds `make all-figures`' out/ to: a good file
    passes, a broken one and a missing one are named (CI fails on either)."""
    from glidecli.datadict import check_folder

    good = _csv(figure, 1)
    (tmp_path / "fig01.csv").write_text(good, encoding="utf-8", newline="")
    (tmp_path / "fig02.csv").write_text(_csv(figure, 2).replace("\n", "\nnan,", 1),
                                        encoding="utf-8", newline="")
    found = check_folder(str(tmp_path), [1, 2, 3])
    assert sorted(found) == [2, 3] and found[2]
    assert found[3] == [f"{tmp_path / 'fig03.csv'}: No such file or directory"]
    assert check_folder(str(tmp_path), [1]) == {}


def test_columns_command_prints_the_dictionary():
    from helpers import run_cli

    status, out, err = run_cli("columns", "19")
    assert status == 0, err
    assert "fig19.csv" in out and "alpha_boundary" in out and "[1]" in out


@pytest.mark.slow
def test_gallery_target_runs_and_names_only_declared_figures(tmp_path):
    sys.path.insert(0, str(ROOT / "scripts"))
    try:
        import make_gallery
    finally:
        sys.path.pop(0)
    from glidecli.spec import load_spec

    paths = make_gallery.make(tmp_path)
    declared = set(load_spec().figures)
    assert {int(p.stem[3:]) for p in paths} <= declared and paths
    for path in paths:
        assert path.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    with pytest.raises(SystemExit, match="not declared"):
        make_gallery.make(tmp_path, (99,))
    readme = (ROOT / "README.md").read_text(encoding="utf-8")
    shown = {int(name) for name in __import__("re").findall(r"docs/gallery/fig(\d\d)\.png",
                                                             readme)}
    assert shown and shown <= declared


FORBIDDEN = "sha" + "red/"     # the steering folder beside the repository (spelt apart here)


def test_nothing_points_outside_the_repository():
    tracked = subprocess.run(["git", "ls-files"], cwd=ROOT, capture_output=True, text=True)
    if tracked.returncode != 0:
        pytest.skip("not a git checkout")
    offenders = []
    for name in tracked.stdout.split():
        path = ROOT / name
        if path.suffix in (".png", ".pdf", ".csv") or not path.is_file():
            continue
        text = path.read_text(encoding="utf-8", errors="replace")
        if FORBIDDEN in text:
            offenders.append(name)
    assert not offenders, offenders
