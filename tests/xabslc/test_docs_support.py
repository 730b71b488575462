"""Helpers (no tests) for the documentation tests: link checking over a generated site."""

from __future__ import annotations

from html.parser import HTMLParser
from pathlib import Path
from urllib.parse import unquote


class _Page(HTMLParser):
    def __init__(self) -> None:
        super().__init__(convert_charrefs=True)
        self.ids: set[str] = set()
        self.hrefs: list[str] = []

    def handle_starttag(self, tag: str, attrs: list[tuple[str, str | None]]) -> None:
        for key, value in attrs:
            if value is None:
                continue
            if key == "id":
                self.ids.add(value)
            elif key in ("href", "xlink:href", "src"):
                self.hrefs.append(value)

    handle_startendtag = handle_starttag


def parse(path: Path) -> _Page:
    page = _Page()
    page.feed(path.read_text(encoding="utf-8"))
    return page


def broken_links(site: Path) -> list[str]:
    """Every link of the site's HTML pages whose file or anchor does not exist."""
    pages = {p: parse(p) for p in sorted(site.glob("*.html"))}
    broken = []
    for path, page in pages.items():
        for href in page.hrefs:
            if "://" in href or href.startswith("mailto:"):
                broken.append(f"{path.name}: external link {href}")
                continue
            file_part, _, fragment = href.partition("#")
            target = (path.parent / unquote(file_part)).resolve() if file_part else path
            if not target.is_file():
                broken.append(f"{path.name}: {href} (no file)")
            elif fragment:
                ids = pages[target].ids if target in pages else parse(target).ids
                if unquote(fragment) not in ids:
                    broken.append(f"{path.name}: {href} (no anchor)")
    return broken


def site_bytes(site: Path) -> dict[str, bytes]:
    files = sorted(p for p in site.rglob("*") if p.is_file())
    return {str(p.relative_to(site)): p.read_bytes() for p in files}
