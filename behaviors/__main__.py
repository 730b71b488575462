"""Command line: ``python -m behaviors match ...``, ``... tournament ...`` and ``... explain LOG``.

Exit status: 0 played, 1 a behaviour does not compile (the compiler's diagnostics are
printed, nothing is played), 2 misuse (bad option or value).
"""

from __future__ import annotations

import argparse
import json
import sys
import warnings
from collections.abc import Sequence
from pathlib import Path

from behaviors import explain
from behaviors.build import DEFAULT_BEHAVIOR, BehaviorError, agents_file, load_behavior
from behaviors.cli_checks import check_options, match_spec
from behaviors.match import MatchReport, format_report, format_tournament, run_match
from behaviors.sensors import PERCEPTION_MODES
from behaviors.tournament import add_options as add_tournament_options
from behaviors.tournament import play_from_options
from behaviors.viewer import command as viewer
from sim2d.config import ConfigError
from sim2d.log import LogError, check_log_path
from xabsl_soccer.extras import MissingExtra


def _common(p: argparse.ArgumentParser) -> None:
    p.add_argument("--home", default=str(DEFAULT_BEHAVIOR), help="home behaviour folder (red)")
    p.add_argument("--away", default=str(DEFAULT_BEHAVIOR), help="away behaviour folder (blue)")
    p.add_argument(
        "--duration", type=float, default=600.0, help="playing seconds in all (default 600)"
    )
    p.add_argument("--halves", type=int, default=2, help="halves (default 2)")
    p.add_argument(
        "--perception",
        choices=PERCEPTION_MODES,
        default="geometric",
        help="camera mode (default geometric)",
    )
    p.add_argument("--radio-loss", type=float, default=0.0, help="message loss 0..1 (default 0)")
    p.add_argument("--no-acoustic", action="store_true", help="no acoustic robot detection")
    p.add_argument("--json", action="store_true", help="also print the report as JSON")
    p.add_argument("-q", "--quiet", action="store_true", help="no progress on standard error")


def parser() -> argparse.ArgumentParser:
    p = argparse.ArgumentParser(
        prog="python -m behaviors",
        description="Matches and tournaments between XABSL behaviour folders (4-a-side soccer).",
    )
    sub = p.add_subparsers(dest="command", required=True)
    m = sub.add_parser("match", help="play one match and print the score and statistics")
    _common(m)
    m.add_argument("--seed", type=int, default=0, help="random seed (default 0)")
    m.add_argument("--video", metavar="PATH", help="write a top-down video (.mp4 or .gif)")
    m.add_argument(
        "--log", metavar="PATH", help="write the match log (.jsonl, or .jsonl.gz compressed)"
    )
    m.add_argument(
        "--no-behaviour-log",
        action="store_true",
        help="leave the robots' behaviour records out of the log",
    )
    m.add_argument("--view", action="store_true", help="watch the match in the browser")
    m.add_argument("--docs", metavar="DIR", help="write each team's xabslc --doc site there")
    viewer.add_view_options(m)
    t = sub.add_parser("tournament", help="play seeded matches in parallel processes")
    _common(t)
    t.add_argument("--matches", type=int, default=4, help="number of matches (default 4)")
    t.add_argument("--first-seed", type=int, default=0, help="seed of the first match")
    t.add_argument("--jobs", type=int, default=2, help="parallel processes (default 2)")
    add_tournament_options(t)
    t.add_argument(
        "--log-dir",
        metavar="DIR",
        help="write one log with behaviour per match into this folder (seed<N>.jsonl.gz)",
    )
    explain.add_parser(sub)
    v = sub.add_parser("view", help="show a match log in the browser (docs/viewer.md)")
    viewer.add_arguments(v)
    return p


def _tournament_log(folder: str | None, seed: int) -> str | None:
    """The log of one tournament match, in ``folder`` (which must exist)."""
    if folder is None:
        return None
    if not Path(folder).is_dir():
        raise ConfigError("--log-dir", f"{folder} is not a folder")
    return str(check_log_path(Path(folder) / f"seed{seed}.jsonl.gz"))


def main(argv: Sequence[str] | None = None) -> int:
    ns = parser().parse_args(argv)
    # numpy's invalid-value warnings from perception's projections are not the user's business
    warnings.filterwarnings("ignore", category=RuntimeWarning, module=r"perception\.")
    if ns.command == "view":
        return viewer.run(ns)
    if ns.command == "explain":
        try:
            explain.run(ns, sys.stdout)
        except (explain.ExplainError, LogError) as exc:
            print(f"error: {exc}", file=sys.stderr)
            return 2
        return 0
    try:
        # check every option and compile both teams first: errors stop everything before kick-off
        check_options(ns)
        load_behavior(ns.home)
        load_behavior(ns.away)
        if ns.command == "match":
            view = viewer.MatchView.prepare(ns, agents_file(ns.home), agents_file(ns.away))
            spec = match_spec(
                ns,
                ns.seed,
                "--seed",
                video=ns.video,
                log=view.log,
                behaviour_log=not ns.no_behaviour_log,
            )
            view.start()
            report = run_match(spec, out=None if ns.quiet else sys.stderr)
            print(format_report(report))
            if ns.video:
                print(f"video written to {ns.video}")
            if ns.log:
                print(f"log written to {ns.log}")
            if ns.json:
                print(json.dumps(report.to_dict()))
            view.serve()
            return 0
        specs = [
            match_spec(
                ns,
                ns.first_seed + i,
                "--first-seed",
                log=_tournament_log(ns.log_dir, ns.first_seed + i),
            )
            for i in range(ns.matches)
        ]
        results = play_from_options(ns, specs, out=None if ns.quiet else sys.stderr)
        print(format_tournament(results))
        if ns.json:
            print(json.dumps([r.to_dict() for r in results if isinstance(r, MatchReport)]))
        return 0
    except BehaviorError as exc:
        print(exc, file=sys.stderr)
        return 1
    except (ConfigError, ValueError, MissingExtra) as exc:
        print(f"error: {exc}", file=sys.stderr)
        return 2


if __name__ == "__main__":
    sys.exit(main())
