"""Write the documentation sites of the soccer behaviour and of every conformance compile case.

    .venv/bin/python examples/make_docs.py [OUT] [--self-loops]

OUT (default ``out/docs``) receives ``soccer/`` and ``conformance/<case>/``, each a site with its
own ``index.html``, plus an ``index.html`` linking them all.
"""

from __future__ import annotations

import argparse
import html
import os
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))

from xabslc import compile_file  # noqa: E402
from xabslc.docs import DocsError, write_site  # noqa: E402

SHARED = Path(os.environ.get("XABSL_SHARED", ROOT.parent / "shared"))


def sources() -> list[tuple[str, Path]]:
    found = [("soccer", ROOT / "behaviors" / "soccer" / "agents.xabsl")]
    cases = SHARED / "xabsl" / "conformance" / "compile"
    if cases.is_dir():
        for case in sorted(p for p in cases.iterdir() if (p / "agents.xabsl").is_file()):
            found.append((f"conformance/{case.name}", case / "agents.xabsl"))
    return found


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("out", nargs="?", default="out/docs", help="folder of the sites")
    parser.add_argument("--self-loops", action="store_true", help="draw stay transitions")
    args = parser.parse_args(argv)
    out = Path(args.out)
    written: list[tuple[str, str]] = []
    failed = 0
    for name, agents in sources():
        result = compile_file(agents)
        if not result.ok or result.model is None:
            print(f"{name}: does not compile ({len(result.errors)} errors)", file=sys.stderr)
            failed += 1
            continue
        try:
            files = write_site(result.model, out / name, self_loops=args.self_loops)
        except DocsError as err:
            print(f"{name}: {err}", file=sys.stderr)
            failed += 1
            continue
        written.append((name, result.model.title or name))
        print(f"{name:40} {len(files):4} files")
    items = "\n".join(
        f'<li><a href="{html.escape(n)}/index.html">{html.escape(n)}</a> {html.escape(t)}</li>'
        for n, t in written
    )
    out.mkdir(parents=True, exist_ok=True)
    (out / "index.html").write_text(
        f'<!DOCTYPE html>\n<html lang="en"><head><meta charset="utf-8">'
        f"<title>Behaviour documentation</title></head>\n<body><h1>Behaviour documentation</h1>"
        f"\n<ul>\n{items}\n</ul></body></html>\n",
        encoding="utf-8",
    )
    print(f"{len(written)} sites in {out}; open {out / 'index.html'}")
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
