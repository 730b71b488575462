"""Match logs for the viewer's tests: a small hand-written one in the format of
docs/match_log.md (any names, also hostile ones), and the way to start a browser."""

from __future__ import annotations

import json
import math
import shutil
from pathlib import Path
from typing import Any

import pytest

from sim2d.config import MatchConfig
from sim2d.log import iter_log

CHROMIUM = "/usr/bin/chromium"
NO_BROWSER = (
    "the viewer's browser tests need Playwright and Debian's chromium: "
    "`pip install -e '.[dev]'` and `apt-get install -y chromium`"
)
ROBOTS = [f"{team}{n}" for team in ("red", "blue") for n in range(1, 5)]
RATE = 10.0  # frames and cycles a second


def browser_or_skip() -> Any:
    """A started Playwright (the caller stops it) and a headless chromium, or a skip."""
    try:
        from playwright.sync_api import sync_playwright
    except ImportError:
        pytest.skip(NO_BROWSER)
    if not Path(CHROMIUM).is_file() and shutil.which("chromium") is None:
        pytest.skip(NO_BROWSER)
    playwright = sync_playwright().start()
    executable = CHROMIUM if Path(CHROMIUM).is_file() else shutil.which("chromium")
    browser = playwright.chromium.launch(executable_path=executable, args=["--no-sandbox"])
    return playwright, browser


def _line(record: dict[str, Any]) -> str:
    return json.dumps(record, separators=(",", ":")) + "\n"


def handmade_log(
    path: Path, option: str = "pass_play", seconds: float = 3.0, spread: float = 0.55
) -> list[str]:
    """Write a log of ``seconds`` of play where red2 runs ``option``: state ``approach`` until
    1 s, then ``execute_pass``; the robots stand in a row ``spread`` m apart. Returns its
    lines."""
    config = MatchConfig().to_dict()
    lines = [
        _line(
            {
                "type": "header", "format": "sim2d-match-log", "version": 2, "seed": 7,
                "config": config, "robots": ROBOTS, "controllers": {}, "scripted": {},
            }
        )
    ]  # fmt: skip
    tables = {
        "format": "xabsl-behaviour", "version": 1, "team": "handmade",
        "agent": "soccer", "inputs": ["ball.distance", "ball.seen"], "outputs": ["role"],
        "coop": [{"option": option, "state": "execute_pass", "kind": "capacity", "number": 1}],
        "branches": [
            {"option": option, "state": "approach", "to": "approach", "leaf": 1,
             "file": "options/pass.xabsl", "line": 12, "common": False,
             "path": [["ball.distance < 0.3", False, 11]]},
            {"option": option, "state": "approach", "to": "execute_pass", "leaf": 0,
             "file": "options/pass.xabsl", "line": 11, "common": False,
             "path": [["ball.distance < 0.3", True, 11]]},
            {"option": "play_soccer", "state": "playing", "to": "playing", "leaf": 0,
             "file": "agents.xabsl", "line": 3, "common": False, "path": []},
        ],
    }  # fmt: skip
    tree = [
        {"depth": 0, "option": "play_soccer", "state": "playing", "target": False, "params": []},
        {"depth": 1, "option": option, "state": "approach", "target": False, "params": ["speed"]},
        {"depth": 2, "behavior": "walk_to", "params": ["x"]},
    ]
    passing = [dict(node) for node in tree]
    passing[1]["state"] = "execute_pass"
    passing[2] = {"depth": 2, "behavior": "kick", "params": ["x"]}
    ticks = round(seconds * RATE)
    for tick in range(ticks + 1):
        time = round(tick / RATE, 4)
        robots = [[spread * (i - 3.5), 0.4 * spread * math.sin(i), 0.0, 0.0, 0] for i in range(8)]
        robots[1][0] += 0.1 * time
        passed = tick >= RATE
        since = 100 * (tick - RATE if passed else tick)  # ms in the state and its behaviour
        cycle: dict[str, Any] = {
            "kind": "cycle",
            "cycle": tick + 1,
            "tree": {"id": 0, "nodes": tree} if tick == 0 else (0 if not passed else 1),
            "inputs": {"0": round(1.0 - 0.1 * tick, 3)},
        }
        if tick in (0, RATE):  # otherwise left out: the same, times advanced by 100 ms
            cycle["times"] = [100 * tick, 100 * tick, since, 100 * tick, since]
            cycle["params"] = [0.5, 2.0 if passed else 1.0]
            cycle["branches"] = [2, 1 if passed else 0]
        if tick == 0:
            cycle["behaviour"] = tables
            cycle["read"] = [0, 1]
            cycle["inputs"]["1"] = True
            cycle["outputs"] = {"0": "role.supporter"}
            cycle["coop"] = {"sent": [[], [], [0]], "received": {}, "engine": [[0, 0, 0]]}
        if tick == RATE:
            cycle["tree"] = {"id": 1, "nodes": passing}
            cycle["transitions"] = [
                {"option": option, "from": "approach", "to": "execute_pass", "branch": 1}
            ]
            cycle["outputs"] = {"0": "role.striker"}
            cycle["coop"] = {"sent": [[0], [], [0]], "received": {"3": [[], [0], [0]]},
                             "engine": [[1, 1, 1]]}  # fmt: skip
            cycle["priorities"] = {"3": 2}
        lines.append(_line({"type": "record", "tick": tick, "time": time, "robot": "red2",
                            "data": cycle}))  # fmt: skip
        lines.append(_line({"type": "frame", "tick": tick, "time": time, "state": "PLAYING",
                            "half": 1, "score": [0, 0], "ball": [0.1 * time, 0.0],
                            "robots": robots}))  # fmt: skip
        if tick == 5:
            lines.append(_line({"type": "event", "tick": tick, "time": time, "kind": "kick",
                                "robot": "red2", "kick": "forward", "speed": 2.0}))  # fmt: skip
    lines.append(_line({"type": "end", "tick": ticks, "time": ticks / RATE,
                        "score": {"red": 0, "blue": 0}}))  # fmt: skip
    path.write_text("".join(lines), encoding="utf-8")
    return lines


def logged_tree(log: Path, robot: str, time: float) -> list[tuple[str, str]]:
    """What the log says robot's activation tree was at ``time`` (its last cycle before)."""
    trees: dict[int, list[dict[str, Any]]] = {}
    nodes: list[dict[str, Any]] = []
    for _, record in iter_log(log):
        if record["type"] != "record" or record["robot"] != robot or record["time"] > time:
            continue
        data = record["data"]
        if data["kind"] == "cycle" and "tree" in data:  # left out: the previous cycle's
            if isinstance(data["tree"], dict):
                trees[data["tree"]["id"]] = data["tree"]["nodes"]
            nodes = trees[data["tree"]["id"] if isinstance(data["tree"], dict) else data["tree"]]
    return [(n["option"], n["state"]) for n in nodes if "option" in n]
