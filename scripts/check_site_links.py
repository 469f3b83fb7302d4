"""``make docs-html``, last step: every link inside the built site resolves.  For each HTML page
of the site, every relative ``href``/``src`` must name a file of the site, and every
``#anchor`` an id of the page it points at; external links (http, mailto) are not followed
(the build is offline) and are listed.  Exit 1 with one line per broken link.

usage: python scripts/check_site_links.py [SITE]      (default docs/_build/html)
"""
import pathlib
import sys
from html.parser import HTMLParser
from urllib.parse import unquote, urlsplit

ROOT = pathlib.Path(__file__).resolve().parent.parent
SITE = ROOT / "docs" / "_build" / "html"


class Page(HTMLParser):
    def __init__(self):
        super().__init__(convert_charrefs=True)
        self.ids, self.links = set(), []

    def handle_starttag(self, tag, attrs):
        a = dict(attrs)
        for key in ("id", "name"):
            if a.get(key):
                self.ids.add(a[key])
        for key in ("href", "src"):
            if a.get(key):
                self.links.append((tag, a[key]))


def parse(path):
    page = Page()
    page.feed(path.read_text(encoding="utf-8"))
    return page


def _pages(site):
    """The site's pages: its HTML files but the theme's assets under ``_static`` (the PyData
    theme ships a Jinja template there, webpack-macros.html, that no page links to)."""
    return [p for p in site.rglob("*.html") if "_static" not in p.relative_to(site).parts]


def broken_links(site):
    """[(page, link, why)] of the site's relative links that do not resolve."""
    pages = {p: parse(p) for p in _pages(site)}
    bad, external = [], set()
    for path, page in pages.items():
        for _, link in page.links:
            parts = urlsplit(link)
            if parts.scheme or parts.netloc:
                if parts.scheme not in ("data",):
                    external.add(link)
                continue
            target = path if not parts.path else (path.parent / unquote(parts.path)).resolve()
            if not target.exists():
                bad.append((path.relative_to(site), link, "no such file"))
                continue
            if parts.fragment and target.suffix == ".html":
                ids = pages[target].ids if target in pages else parse(target).ids
                if unquote(parts.fragment) not in ids:
                    bad.append((path.relative_to(site), link, "no such anchor"))
    return bad, sorted(external)


def main(argv=None):
    site = pathlib.Path((argv or sys.argv[1:] or [SITE])[0])
    bad, external = broken_links(site)
    for page, link, why in bad:
        print(f"{page}: {link}: {why}")
    pages = len(_pages(site))
    print(f"check_site_links: {pages} pages, {len(bad)} broken links, {len(external)} external "
          "links not followed")
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main())
