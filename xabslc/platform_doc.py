"""``python -m xabslc.platform_doc AGENTS_FILE``: the platform's interface as Markdown.

The page lists what the platform files of the behaviour declare (``xabslc/platform.py`` says
which files those are); ``docs/platform.md`` is made by it from the soccer team.
"""

from __future__ import annotations

import sys

TITLE = "The soccer platform's interface"


def main(argv: list[str] | None = None) -> int:
    from . import compile_file
    from .docs.interface import markdown

    args = sys.argv[1:] if argv is None else argv
    if len(args) != 1 or args[0].startswith("-"):
        print("usage: python -m xabslc.platform_doc AGENTS_FILE", file=sys.stderr)
        return 2
    result = compile_file(args[0], lint=False)
    if result.model is None or not result.ok:
        print("\n".join(str(d) for d in result.errors), file=sys.stderr)
        return 1
    command = f"python -m xabslc.platform_doc {args[0]}"
    sys.stdout.write(markdown(result.model, TITLE, command))
    return 0


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
