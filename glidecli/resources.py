"""What ships inside the package besides the code, for a user who installed glidecli rather
than cloned it: the example case files of ``glidecli simulate`` (``glidecli examples``) and the
documents (``glidecli docs``).  Read with :mod:`importlib.resources`, so they are found wherever
the package is installed (a wheel, pipx, an editable checkout)."""
from __future__ import annotations

from importlib import resources

EXAMPLES_FOLDER = ("data", "examples")
# topic -> (where, what): a file under glidecli/data, or "generated" (made from the code)
DOCUMENTS = {
    "csv": ("generated", "the CSV contract and every figure's columns (docs/CSV.md)"),
    "simulate": ("SIMULATE.md", "the case file, models and closed forms of glidecli simulate"),
    "nomenclature": ("NOMENCLATURE.md", "the report's symbols and reference quantities"),
    "errata": ("ERRATA.md", "the report's printed equations that glidecli corrects"),
}


def _data():
    return resources.files("glidecli").joinpath("data")


def example_files():
    """{file name: bytes} of every shipped example, in name order: the case files of
    ``glidecli simulate`` (``*.yaml``) and the scripts of the Python API (``*.py``)."""
    folder = resources.files("glidecli")
    for part in EXAMPLES_FOLDER:      # one part a call: Traversable.joinpath takes one before 3.11
        folder = folder.joinpath(part)
    return {entry.name: entry.read_bytes() for entry in sorted(folder.iterdir(),
                                                               key=lambda e: e.name)
            if entry.name.endswith((".yaml", ".py")) and entry.is_file()}


def document_text(topic):
    """The Markdown text of document ``topic`` (a key of :data:`DOCUMENTS`)."""
    where, _ = DOCUMENTS[topic]
    if where == "generated":
        from .datadict import csv_markdown

        return csv_markdown()
    return _data().joinpath(where).read_text(encoding="utf-8")


def html_documentation(root=None) -> str:
    """Where glidecli's HTML documentation site is, as one line: the built site's index
    when this glidecli runs from a source tree (``root``: the folder above the package) in
    which ``make docs-html`` has built it; how to build it there when not yet; otherwise the
    documentation URL the package declares (its Project-URL metadata), or how to build the
    site from glidecli's source."""
    import pathlib

    root = pathlib.Path(root) if root else pathlib.Path(__file__).resolve().parent.parent
    index = root / "docs" / "_build" / "html" / "index.html"
    if index.is_file():
        return f"HTML documentation: {index}"
    if (root / "docs" / "site" / "conf.py").is_file():
        return f"HTML documentation: not built yet; 'make docs-html' in {root} builds it"
    url = _declared_documentation_url()
    if url:
        return f"HTML documentation: {url}"
    return ("HTML documentation: built from glidecli's source by 'make docs-html' (in a clone "
            "or the unpacked source archive)")


def _declared_documentation_url() -> str | None:
    """The package's declared documentation URL (``[project.urls]``), if any: the one labelled
    Documentation, else the first."""
    from importlib import metadata

    try:
        urls = metadata.metadata("glidecli").get_all("Project-URL") or []
    except metadata.PackageNotFoundError:
        return None
    pairs = [tuple(part.strip() for part in entry.split(",", 1)) for entry in urls
             if "," in entry]
    for label, url in pairs:
        if label.lower() in ("documentation", "docs"):
            return url
    return pairs[0][1] if pairs else None
