"""Which extra of ``pip install xabsl-soccer[...]`` a part needs, said at import.

The plain install holds the compiler and the engine. A package whose libraries come with an
extra calls :func:`require` first, so a missing library is one line naming the extra to
install instead of a bare ``ModuleNotFoundError`` deep inside.
"""

from __future__ import annotations

import importlib.util

EXTRAS = {
    "sim": "the 2D simulator",
    "vision": "the cameras, perception and world models",
    "viewer": "the match viewer",
    "cluster": "tournaments on a cluster",
    "lsp": "the language server for editors",
    "plots": "the benchmarks' plots",
}


class MissingExtra(ImportError):
    """A library of an extra is not installed; the message says what to install."""

    def __init__(self, extra: str, part: str, missing: list[str]) -> None:
        self.extra, self.part, self.missing = extra, part, missing
        names = ", ".join(missing)
        super().__init__(
            f"{part} needs {names}, which {'is' if len(missing) == 1 else 'are'} not installed: "
            f"pip install 'xabsl-soccer[{extra}]' (or [all])",
            name=missing[0],
        )


def require(extra: str, part: str, *modules: str) -> None:
    """Raise :class:`MissingExtra` unless every module in ``modules`` can be imported."""
    missing = [name for name in modules if importlib.util.find_spec(name) is None]
    if missing:
        raise MissingExtra(extra, part, missing)
