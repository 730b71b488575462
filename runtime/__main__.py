"""``python -m runtime replay CASE_DIR [--trace OUT.jsonl] [--compare] [--show]``."""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

from runtime.errors import RuntimeEngineError
from runtime.replay import check_case, compare_case, replay
from runtime.trace import write_trace


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(prog="python -m runtime", description=__doc__)
    commands = parser.add_subparsers(dest="command", required=True)
    run = commands.add_parser("replay", help="replay a conformance run case")
    run.add_argument(
        "case", type=Path, help="folder with expected.dat, scenario.json, agents.xabsl"
    )
    run.add_argument("--trace", type=Path, help="write the trace (JSON lines) here")
    run.add_argument("--compare", action="store_true", help="compare with the case's trace.jsonl")
    run.add_argument(
        "--show", action="store_true", help="print every tick's activation tree and outputs"
    )
    args = parser.parse_args(argv)
    try:
        check_case(args.case)
        if not (args.show or args.trace or args.compare):  # replaying alone checks the case runs
            _, records = replay(args.case)
            ticks = sum(1 for _ in records)
            print(f"{args.case}: {ticks} robot ticks replayed (more: --show, --trace, --compare)")
        if args.show:
            _, records = replay(args.case)
            for record in records:
                print(f"tick {record.tick} (t = {record.time} ms), robot {record.agent}:")
                print("  " + record.activation.pretty().replace("\n", "\n  "))
                print(f"  outputs: {record.outputs}  message: {record.message}")
        if args.trace:
            header, records = replay(args.case)
            write_trace(args.trace, header, records)
            print(f"wrote {args.trace}")
        if args.compare:
            problems = compare_case(args.case)
            for problem in problems:
                print(f"{args.case.name}: {problem}")
            if problems:
                return 1
            print(f"{args.case.name}: trace matches")
    except (RuntimeEngineError, OSError) as error:
        print(f"error: {error}", file=sys.stderr)
        return 2
    return 0


if __name__ == "__main__":
    sys.exit(main())
