"""Command line: ``python -m sim2d`` plays a scripted match; ``python -m sim2d replay LOG``."""

from __future__ import annotations

import argparse
import dataclasses
import os
import sys
import time
from collections.abc import Sequence

from sim2d.config import ConfigError, MatchConfig, RulesConfig
from sim2d.log import LogError, LoggedMatch, MatchLog, log_lines, parse_log, read_log
from sim2d.match import Match, rerun
from sim2d.outputs import LOG_EXTENSIONS, VIDEO_EXTENSIONS, check_output
from sim2d.render import RenderError, render_log
from sim2d.scripted import chase_team, scripted_from_settings


def _match_parser() -> argparse.ArgumentParser:
    p = argparse.ArgumentParser(
        prog="python -m sim2d",
        description="Play a 4-a-side match with scripted chase-the-ball controllers (headless).",
        epilog="Replay a log: python -m sim2d replay LOG --video PATH",
    )
    p.add_argument("--seed", type=int, default=0, help="random seed (default 0)")
    p.add_argument(
        "--duration", type=float, default=None, help="stop after this many simulated seconds"
    )
    p.add_argument("--halves", type=int, default=None, help="number of halves (default 2)")
    p.add_argument("--half-duration", type=float, default=None, help="seconds per half (600)")
    p.add_argument(
        "--log", metavar="PATH", help="write the match log here (.jsonl, or .jsonl.gz compressed)"
    )
    p.add_argument("--video", metavar="PATH", help="write a video (.mp4 or .gif)")
    p.add_argument("--frames", metavar="DIR", help="write PNG frames into this folder")
    p.add_argument("--every", type=int, default=1, help="draw every n-th log frame (default 1)")
    p.add_argument("--scale", type=float, default=100.0, help="pixels per metre (default 100)")
    return p


def _replay_parser() -> argparse.ArgumentParser:
    p = argparse.ArgumentParser(prog="python -m sim2d replay", description="Replay a match log.")
    p.add_argument("log", help="a match log (.jsonl or .jsonl.gz) written by python -m sim2d --log")
    p.add_argument(
        "--verify",
        action="store_true",
        help="play the match again from the log's seed and settings and compare the logs "
        "(scripted controllers only)",
    )
    p.add_argument("--video", metavar="PATH", help="write a video (.mp4 or .gif)")
    p.add_argument("--frames", metavar="DIR", help="write PNG frames into this folder")
    p.add_argument("--every", type=int, default=1, help="draw every n-th log frame (default 1)")
    p.add_argument("--scale", type=float, default=100.0, help="pixels per metre (default 100)")
    return p


def main(argv: Sequence[str] | None = None) -> int:
    args = list(sys.argv[1:] if argv is None else argv)
    try:
        if args[:1] == ["replay"]:
            return _replay(_replay_parser().parse_args(args[1:]))
        return _play(_match_parser().parse_args(args))
    except (ConfigError, LogError, RenderError) as exc:
        print(f"error: {exc}", file=sys.stderr)
        return 2


def _play(ns: argparse.Namespace) -> int:
    rules: dict = {}
    if ns.halves is not None:
        rules["halves"] = ns.halves
    if ns.half_duration is not None:
        rules["half_duration"] = ns.half_duration
    if ns.every < 1:
        raise ConfigError("--every", f"{ns.every} must be at least 1")
    if ns.duration is not None and not ns.duration > 0:
        raise ConfigError("--duration", f"{ns.duration} must be positive")
    if ns.log:
        check_output(ns.log, "--log", LOG_EXTENSIONS)
    if ns.video:
        check_output(ns.video, "--video", VIDEO_EXTENSIONS)
    _scale(ns.scale)
    config = MatchConfig(rules=dataclasses.replace(RulesConfig(), **rules))
    controllers = chase_team(config)
    log = MatchLog(ns.log) if ns.log else MatchLog()  # a file is checked before kick-off
    start = time.perf_counter()
    match = Match(config, ns.seed, controllers, log)
    result = match.run(ns.duration)
    match.close()
    wall = time.perf_counter() - start
    teams = config.teams
    print(
        f"{teams[0]} {result.score[teams[0]]} : {result.score[teams[1]]} {teams[1]}  "
        f"({result.time:.1f} s simulated in {wall:.2f} s, {result.time / wall:.0f}x real time)"
    )
    for event in result.events:
        if event["kind"] in ("goal", "penalty", "controller_error"):
            details = {k: v for k, v in event.items() if k not in ("type", "tick", "time", "kind")}
            print(f"  {event['time']:7.1f} s  {event['kind']}: {details}")
    print(f"log sha256 {result.log.sha256()}")
    if ns.log:
        print(f"log written to {ns.log}")
    if ns.video or ns.frames:
        logged = read_log(ns.log) if ns.log else parse_log(result.log.text(), "<match>")
        count = render_log(logged, ns.video, ns.frames, ns.every, _scale(ns.scale))
        print(f"{count} frames drawn" + (f" into {ns.video}" if ns.video else ""))
    return 0


def _scale(scale: float) -> float:
    if not 5.0 <= scale <= 1000.0:
        raise ConfigError("--scale", f"{scale} is outside the allowed range [5, 1000]")
    return scale


def _replay(ns: argparse.Namespace) -> int:
    logged = read_log(ns.log)
    if ns.every < 1:
        raise ConfigError("--every", f"{ns.every} must be at least 1")
    end = logged.end or {}
    print(
        f"{ns.log}: {len(logged.frames)} frames, {len(logged.events)} events, "
        f"score {end.get('score')}"
    )
    status = 0
    if ns.verify:
        status = _verify(logged, ns.log)
    if ns.video or ns.frames:
        count = render_log(logged, ns.video, ns.frames, ns.every, _scale(ns.scale))
        print(f"{count} frames drawn" + (f" into {ns.video}" if ns.video else ""))
    return status


def _verify(logged: LoggedMatch, path: str) -> int:
    """Play the logged match again; 0 when the new log is identical, else 1."""
    named = {k: v for k, v in logged.header.get("controllers", {}).items() if v is not None}
    scripted = logged.header.get("scripted", {})
    if set(named) != set(scripted):
        others = sorted(set(named) - set(scripted))
        raise LogError(f"cannot verify: robots {', '.join(others)} ran non-scripted controllers")
    try:
        controllers = scripted_from_settings(scripted)
    except ValueError as exc:
        raise LogError(f"cannot verify: {exc}") from None
    again = rerun(logged, controllers).log.text().splitlines(keepends=True)
    count = 0
    for count, line in log_lines(path):
        if count > len(again) or again[count - 1] != line:
            print(f"the replayed match differs from line {count} on")
            return 1
    if count != len(again):
        print(f"the replayed match differs from line {count + 1} on")
        return 1
    print(f"verified: the match replays identically ({count} lines)")
    return 0


if __name__ == "__main__":
    try:
        sys.exit(main())
    except BrokenPipeError:  # e.g. piped into head: stop quietly
        os.dup2(os.open(os.devnull, os.O_WRONLY), sys.stdout.fileno())
        sys.exit(1)
