"""``make docs-html``, first step: the gallery of the documentation site, into docs/site/gallery/
(generated, not tracked).  For every figure the default spec declares: a page with the
full-size PNG and the CSV as ``glidecli fig N`` writes them (to download), the caption and the
equations typeset as in the report (its notation converter, glidecli.report.notation: MathML),
the data dictionary, and the ``glidecli.figure(N)`` snippet, run here and its output shown (a
snippet that raises stops the build); and the index, a grid of thumbnails linking to them.
Then Sphinx builds the site (MyST-NB runs the code cells of the other pages).

usage: python scripts/make_site.py [--out FOLDER]
"""
import argparse
import contextlib
import io
import os
import pathlib
import sys
import tempfile

from glidecli.datadict import columns_of
from glidecli.options import RunOptions
from glidecli.pipeline import render_figure
from glidecli.report import notation
from glidecli.spec import load_spec

ROOT = pathlib.Path(__file__).resolve().parent.parent
OUT = ROOT / "docs" / "site" / "gallery"
THUMB_SCALE = 0.3          # of the 150-dpi PNG: 315 px wide


class SnippetError(RuntimeError):
    """A gallery snippet raised: the site is not built."""


def snippet(n):
    """The Python code shown on figure ``n``'s page (and run to build it)."""
    name = f"fig{n:02d}"
    return (f"import glidecli\n\n"
            f"{name} = glidecli.figure({n})    # its data: the columns of {name}.csv, as arrays\n"
            f"print({name}.table)\n"
            f"ax = {name}.plot()              # the figure, drawn on a matplotlib Axes\n")


def run_snippet(code, where):
    """Run ``code`` as a script would, in the folder ``where``; returns what it printed.
    Raises SnippetError (with the snippet's own error) when it raises, or when it does not
    leave the Axes ``ax`` it promises."""
    namespace = {"__name__": "__main__"}
    printed = io.StringIO()
    here = os.getcwd()
    try:
        os.chdir(where)
        with contextlib.redirect_stdout(printed):
            exec(compile(code, "<gallery snippet>", "exec"), namespace)
    except Exception as error:
        raise SnippetError(f"{type(error).__name__}: {error}\nin the snippet:\n{code}") from error
    finally:
        os.chdir(here)
    if not hasattr(namespace.get("ax"), "figure"):
        raise SnippetError(f"the snippet left no matplotlib Axes 'ax':\n{code}")
    return printed.getvalue()


def _cell(text):
    """A table cell: one line, its pipes escaped (MathML's too, whose ``|`` is text)."""
    return " ".join(str(text).split()).replace("|", "&#124;")


def _math(text):
    """``text`` with its formulas typeset as the HTML report does (inline MathML)."""
    return _cell(notation.html(text))


def _title(n, caption):
    return f"Fig. {n}. {notation.plain(' '.join(caption.split()))}"


def figure_page(n, fig, printed):
    """The MyST page of figure ``n`` (spec entry ``fig``)."""
    stem = f"fig{n:02d}"
    lines = [f"({stem})=", f"# {_title(n, fig.caption)}", "",
             f"```{{figure}} {stem}.png", ":class: gallery-figure", f":alt: Fig. {n}", "",
             f"Sec. {fig.section} of the report; {_math(fig.equations)}.", "```", "",
             f"Download {{download}}`{stem}.png <{stem}.png>` (150 dpi) and its data "
             f"{{download}}`{stem}.csv <{stem}.csv>`, as `glidecli fig {n}` writes them into "
             f"`out/` (`--format svg`, `--format pdf` for vector images).", "",
             "## Data dictionary", "",
             f"The columns of `{stem}.csv` (unit `1`: nondimensional, as in the report; an "
             "empty cell: no value at that point). `glidecli columns "
             f"{n}` prints the same.", "",
             "| column | unit | meaning |", "|---|---|---|"]
    lines += [f"| `{name}` | {_cell(col.unit)} | {_math(col.description)} |"
              for name, col in columns_of(n).items()]
    lines += ["", "## In Python", "",
              "The same data and the same figure (this code was run when this page was built; "
              "below it, what it printed):", "",
              "```python", snippet(n).rstrip("\n"), "```", "",
              "```text", printed.rstrip("\n"), "```", "",
              "{doc}`../python` shows more; {doc}`../csv` is the contract of every CSV.", ""]
    return "\n".join(lines)


def index_page(spec, numbers):
    lines = ["# Gallery", "",
             f"Every figure of the report ({len(numbers)}), as `glidecli fig N` draws it. "
             "Each page has the full-size picture, its data as a CSV, what every column "
             "means and the Python code that makes it.", "",
             "::::{grid} 2 3 3 4", ":gutter: 2", ""]
    for n in numbers:
        stem = f"fig{n:02d}"
        lines += [f":::{{grid-item-card}} Fig. {n}", f":link: {stem}", ":link-type: doc",
                  f":img-top: {stem}-thumb.png", f":img-alt: Fig. {n}", "",
                  notation.plain(" ".join(spec.figures[n].caption.split())), ":::", ""]
    lines += ["::::", "", "```{toctree}", ":hidden:", ""]
    lines += [f"fig{n:02d}" for n in numbers]
    lines += ["```", ""]
    return "\n".join(lines)


def _thumbnail(png, path):
    from PIL import Image  # matplotlib's own dependency

    with Image.open(io.BytesIO(png)) as image:
        image.thumbnail((round(image.width * THUMB_SCALE), round(image.height * THUMB_SCALE)))
        image.save(path, optimize=True)


def gallery(out, spec=None):
    """Write the gallery into ``out`` (index.md; figNN.md, figNN.png, figNN-thumb.png and
    figNN.csv per figure) for every figure ``spec`` (default: the shipped one) declares;
    returns the figure numbers.  Raises SnippetError when a page's snippet raises."""
    spec = spec or load_spec()
    out.mkdir(parents=True, exist_ok=True)
    for old in out.glob("fig*"):           # a figure no longer declared leaves no page behind
        old.unlink()
    numbers = list(spec.figures)
    with tempfile.TemporaryDirectory() as scratch:
        for n in numbers:
            stem = f"fig{n:02d}"
            files = render_figure(spec, n, RunOptions()).files
            (out / f"{stem}.png").write_bytes(files[f"{stem}.png"])
            (out / f"{stem}.csv").write_bytes(files[f"{stem}.csv"])
            _thumbnail(files[f"{stem}.png"], out / f"{stem}-thumb.png")
            printed = run_snippet(snippet(n), scratch)
            (out / f"{stem}.md").write_text(figure_page(n, spec.figures[n], printed),
                                            encoding="utf-8")
    (out / "index.md").write_text(index_page(spec, numbers), encoding="utf-8")
    return numbers


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--out", default=str(OUT))
    args = parser.parse_args(argv)
    try:
        numbers = gallery(pathlib.Path(args.out))
    except SnippetError as error:
        print(f"make_site: a gallery snippet raised, the site is not built: {error}",
              file=sys.stderr)
        return 1
    print(f"make_site: {len(numbers)} figure pages in {args.out}/")
    return 0


if __name__ == "__main__":
    sys.exit(main())
