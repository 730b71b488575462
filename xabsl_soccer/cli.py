"""``xabsl-soccer``: matches, tournaments, the viewer, explanations and the demo.

    xabsl-soccer match --home my_team --duration 60
    xabsl-soccer tournament --matches 8 --jobs 2
    xabsl-soccer demo

Every command but ``demo`` is the behaviours' command line (``python -m behaviors``), which
says what each one takes (``xabsl-soccer match --help``). Exit status as there: 0 done,
1 a behaviour does not compile, 2 misuse, and 2 when the extra a command needs is missing.
"""

from __future__ import annotations

import os
import sys
from collections.abc import Sequence

from xabsl_soccer.extras import MissingExtra

COMMANDS = ("match", "tournament", "view", "explain", "demo")


def main(argv: Sequence[str] | None = None) -> int:
    try:
        return _run(list(sys.argv[1:] if argv is None else argv))
    except BrokenPipeError:  # the reader went away (``xabsl-soccer ... | head``)
        os.dup2(os.open(os.devnull, os.O_WRONLY), sys.stdout.fileno())
        return 1


def _run(args: list[str]) -> int:
    if not args or args[0] in ("-h", "--help"):
        print(__doc__.strip().split("\n\n")[0])
        print(f"\ncommands: {', '.join(COMMANDS)}; `xabsl-soccer COMMAND --help` for each")
        return 0 if args else 2
    try:
        if args[0] == "demo":
            if len(args) > 1:
                print("xabsl-soccer: error: demo takes no options", file=sys.stderr)
                return 2
            from behaviors.demo import main as demo

            return demo()
        from behaviors.__main__ import main as behaviors

        return behaviors(args)
    except MissingExtra as error:
        print(f"xabsl-soccer: error: {error}", file=sys.stderr)
        return 2
    except ModuleNotFoundError as error:  # a library no extra check caught
        print(
            f"xabsl-soccer: error: {error.name} is not installed: pip install 'xabsl-soccer[all]'",
            file=sys.stderr,
        )
        return 2


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
