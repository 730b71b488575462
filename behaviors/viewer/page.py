"""The viewer's HTML page: linked to its script and style (served) or with them and the match
inside (one self-contained file, ``view --html``).

The page's skeleton, script and style are the files of ``static/``. Inside the file, the
match is JSON in a ``<script type="application/json">`` element with every ``<``, ``>`` and
``&`` written as a JSON escape, so no text of the log can close the element or become markup.
"""

from __future__ import annotations

import os
from pathlib import Path
from typing import Any

from behaviors.viewer.loader import to_json

STATIC = Path(__file__).parent / "static"
SCRIPT, STYLE, SKELETON = "viewer.js", "viewer.css", "viewer.html"
_MARKERS = ("<!--STYLE-->", "<!--DATA-->", "<!--SCRIPT-->")


def _static(name: str) -> str:
    return (STATIC / name).read_text(encoding="utf-8")


def _fill(style: str, data: str, script: str) -> str:
    page = _static(SKELETON)
    for marker, text in zip(_MARKERS, (style, data, script), strict=True):
        page = page.replace(marker, text, 1)
    return page


def served_page() -> str:
    """The page the server sends: script, style and data fetched from the server."""
    return _fill(
        f'<link rel="stylesheet" href="static/{STYLE}">',
        "",
        f'<script type="module" src="static/{SCRIPT}"></script>',
    )


def json_for_script(value: Any) -> str:
    """``value`` as JSON that is safe inside a ``<script>`` element."""
    text = to_json(value)
    return text.replace("<", "\\u003c").replace(">", "\\u003e").replace("&", "\\u0026")


def standalone_page(chunks: list[dict[str, Any]]) -> str:
    """One file holding the viewer and the match: it works offline, from any folder."""
    script, style = _static(SCRIPT), _static(STYLE)
    for name, text, closing in ((SCRIPT, script, "</script"), (STYLE, style, "</style")):
        if closing in text.lower():  # the project's own files; never true for a released one
            raise ValueError(f"{STATIC / name} contains {closing}, which would end its element")
    return _fill(
        f"<style>\n{style}</style>",
        f'<script type="application/json" id="match-data">{json_for_script(chunks)}</script>',
        f'<script type="module">\n{script}</script>',
    )


def write_standalone(path: str | os.PathLike[str], chunks: list[dict[str, Any]]) -> None:
    """Write :func:`standalone_page` to ``path`` whole or not at all (a temporary file renamed)."""
    target = Path(path)
    text = standalone_page(chunks)
    partial = target.with_name(f".{target.name}.part")
    try:
        partial.write_text(text, encoding="utf-8")
        os.replace(partial, target)
    finally:
        partial.unlink(missing_ok=True)
