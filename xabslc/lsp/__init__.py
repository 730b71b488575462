"""``xabslc lsp``: the language server for editors, over stdio (needs the ``lsp`` extra).

The server (server.py) answers from a workspace of programs (workspace.py), an index of where
names are declared and used (index.py), and the features built on them (features.py,
completion.py).
"""

from __future__ import annotations

import sys

USAGE = "usage: xabslc lsp [--stdio]"
_EXTRA = frozenset({"pygls", "lsprotocol", "cattrs", "attrs", "attr"})  # and what they need


def run(argv: list[str]) -> int:
    """Serve the language server protocol on stdin and stdout until the editor exits."""
    if argv in (["-h"], ["--help"]):
        print(f"{USAGE}\n\nThe XABSL language server for editors, speaking over stdin and stdout.")
        return 0
    if argv not in ([], ["--stdio"]):
        print(f"{USAGE}\nxabslc: error: unknown arguments: {' '.join(argv)}", file=sys.stderr)
        return 2
    try:
        from .server import server
    except ImportError as err:
        missing = (err.name or "").split(".")[0]
        if missing not in _EXTRA:
            raise
        print(
            f"xabslc: error: the language server needs pygls and lsprotocol ({missing} is "
            "missing): pip install 'xabsl-soccer[lsp]'",
            file=sys.stderr,
        )
        return 2
    server.start_io()
    return 0
