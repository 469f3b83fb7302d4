"""The documentation site, built as ``make docs-html`` builds it (with warnings as errors), on a
copy of docs/ whose gallery holds three figures: one page per declared figure, every code cell
of the executed pages run with its output shown, no broken link; and a page whose code raises
fails the build.  Needs the ``docs`` extra (``make docs-html`` installs it; ``make docs-test``
runs these tests, and CI runs it after ``make docs-html``); without it they are skipped."""
import pathlib
import re
import shutil
import subprocess
import sys

import pytest
import yaml

pytest.importorskip("myst_nb", reason="the docs extra is not installed (make docs-html)")
pytest.importorskip("pydata_sphinx_theme", reason="the docs extra is not installed")

import glidecli  # noqa: E402

ROOT = pathlib.Path(__file__).resolve().parent.parent
KEEP = (1, 19, 26)
pytestmark = [pytest.mark.slow, pytest.mark.docs]     # make docs-test, not make test


def _scripts():
    sys.path.insert(0, str(ROOT / "scripts"))
    try:
        import check_site_links
        import make_site
    finally:
        sys.path.pop(0)
    return make_site, check_site_links


def _sphinx(source, out):
    return subprocess.run([sys.executable, "-m", "sphinx", "-T", "-W", "--keep-going", "-q", "-b",
                           "html", str(source), str(out)], capture_output=True, text=True,
                          timeout=900)


@pytest.fixture(scope="module")
def site(tmp_path_factory):
    """The site built from a copy of docs/ (its relative includes resolved by a link to the
    package's data), the gallery made by scripts/make_site.py for the figures KEEP."""
    from glidecli.spec import default_spec_text, load_spec

    make_site, _ = _scripts()
    tree = tmp_path_factory.mktemp("docs")
    shutil.copytree(ROOT / "docs", tree / "docs",
                    ignore=shutil.ignore_patterns("_build", "gallery"))
    (tree / "glidecli").symlink_to(ROOT / "glidecli")
    spec = yaml.safe_load(default_spec_text())
    spec["figures"] = {n: e for n, e in spec["figures"].items() if n in KEEP}
    spec_file = tree / "spec.yaml"
    spec_file.write_text(yaml.safe_dump(spec, allow_unicode=True), encoding="utf-8")
    assert make_site.gallery(tree / "docs" / "site" / "gallery",
                             load_spec(spec_file)) == list(KEEP)
    html = tree / "html"
    done = _sphinx(tree / "docs" / "site", html)
    assert done.returncode == 0, done.stdout + done.stderr
    return html


def _text(page):
    return page.read_text(encoding="utf-8")


def test_the_gallery_has_one_page_per_figure_linked_from_its_grid(site):
    index = _text(site / "gallery" / "index.html")
    linked = sorted(set(re.findall(r'href="(fig\d\d)\.html"', index)))
    assert linked == [f"fig{n:02d}" for n in KEEP]
    assert sorted(p.stem for p in (site / "gallery").glob("fig*.html")) == linked
    for n in KEEP:
        page = _text(site / "gallery" / f"fig{n:02d}.html")
        assert f"Fig. {n}." in page and re.search(rf'<img[^>]+src="[^"]*fig{n:02d}\.png"', page)
        csv = re.search(rf'href="(\.\./_downloads/[0-9a-f]+/fig{n:02d}\.csv)"', page)
        assert csv, page
        downloaded = (site / "gallery" / csv.group(1)).resolve()
        assert downloaded.read_text(encoding="utf-8") == glidecli.figure(n).csv_text()
        assert "glidecli</span><span class=\"o\">.</span><span class=\"n\">figure" in page
        assert "<math>" in page and "sqrt(" not in page
    assert "<msqrt>" in _text(site / "gallery" / "fig01.html")     # u = sqrt(-sin gamma)


def _cells(page):
    """[(input text, output html)] of the executed code cells of an HTML page (MyST-NB)."""
    html = _text(page)
    cells = re.split(r'<div class="cell docutils container"[^>]*>', html)[1:]
    out = []
    for cell in cells:
        source = re.search(r'<div class="cell_input.*?<pre>(.*?)</pre>', cell, re.S)
        output = cell.split('<div class="cell_output', 1)
        out.append((re.sub(r"<[^>]+>", "", source.group(1)) if source else "",
                    output[1] if len(output) > 1 else ""))
    return out


def test_every_code_cell_of_the_pages_ran_and_shows_its_output(site):
    python = _cells(site / "python.html")
    assert len(python) >= 6
    for source, output in python:
        assert output and "Traceback" not in output and "Error" not in output, source
    assert any("<img" in output for _, output in python)          # the plot of plot(ax)
    started = _text(site / "getting-started.html")
    for command, printed in (("glidecli fig 19", "1 figure: 1 rebuilt"),
                             ("head -n 4 out/fig19.csv", "C,K_B,alpha_env"),
                             ("glidecli examples --out my-cases", "11 examples"),
                             ("glidecli simulate my-cases/capsule.yaml", "peak_load_factor_g")):
        assert re.search(re.escape(f"$ {command}") + r"\n" + r"(.|\n)*?" + re.escape(printed),
                         started), command
    assert len(re.findall(r'<img[^>]+src="_images/', started)) >= 2
    three = [c for c in _cells(site / "getting-started.html") if "glidecli.figure(19)" in c[0]]
    assert len(three) == 1 and three[0][1] and "Traceback" not in three[0][1]
    assert "<img" in three[0][1]           # the Axes of plot() shows its figure (_repr_png_)


def test_the_site_has_no_broken_link(site):
    _, check_site_links = _scripts()
    bad, _ = check_site_links.broken_links(site)
    assert bad == []


def test_a_page_whose_code_raises_fails_the_build(tmp_path):
    """The site's own configuration: a code cell that raises stops the build, naming the
    error (the NameError of an undefined ``ax`` once went unnoticed)."""
    source = tmp_path / "site"
    source.mkdir()
    shutil.copy(ROOT / "docs" / "site" / "conf.py", source / "conf.py")
    (source / "_static").mkdir()
    shutil.copy(ROOT / "docs" / "site" / "_static" / "glidecli.css", source / "_static")
    (source / "index.md").write_text(
        "---\nfile_format: mystnb\nkernelspec:\n  name: python3\n  display_name: Python 3\n"
        "---\n\n# A page\n\n```{code-cell} ipython3\nimport glidecli\n\n"
        "fig19 = glidecli.figure(19)\nfig19.plot(ax)\n```\n", encoding="utf-8")
    done = _sphinx(source, tmp_path / "html")
    assert done.returncode != 0
    assert "NameError" in done.stdout + done.stderr
    assert not (tmp_path / "html" / "index.html").exists()
