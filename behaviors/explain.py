"""``python -m behaviors explain LOG``: a robot's behaviour at a moment, read from a match log.

    python -m behaviors explain m.jsonl --robot red3 --time 83.2
    python -m behaviors explain m.jsonl --find pass_play.execute_pass

The log is read line by line (never whole); the behaviour records are folded into each robot's
state as ``docs/match_log.md`` describes: the last value seen of every input and output, the
trees by id, the transitions so far.
"""

from __future__ import annotations

import argparse
import math
import os
from collections import deque
from collections.abc import Iterator
from dataclasses import dataclass, field
from typing import Any, TextIO

from behaviors.recording import FORMAT
from sim2d.log import LogError, iter_log

RECENT_TRANSITIONS = 8  # shown by default


class ExplainError(ValueError):
    """The question cannot be answered from this log (names the log and what is missing)."""


@dataclass
class Transition:
    time: float
    option: str
    source: str
    target: str
    branch: dict[str, Any]
    blocked: str | None = None


@dataclass
class RobotBehaviour:
    """One robot's behaviour as its records so far tell it."""

    robot: str
    tables: dict[str, Any] = field(default_factory=dict)
    trees: dict[int, list[dict[str, Any]]] = field(default_factory=dict)
    cycles: int = 0
    time: float = 0.0
    tree: list[dict[str, Any]] = field(default_factory=list)
    times: list[int] = field(default_factory=list)
    params: list[Any] = field(default_factory=list)
    branches: list[int] = field(default_factory=list)
    read: list[int] = field(default_factory=list)
    inputs: dict[int, Any] = field(default_factory=dict)
    calls: list[Any] = field(default_factory=list)
    outputs: dict[int, Any] = field(default_factory=dict)
    internals: dict[int, Any] = field(default_factory=dict)
    coop: dict[str, Any] = field(default_factory=dict)
    priority: int | None = None
    priorities: dict[str, int] = field(default_factory=dict)
    transitions: deque[Transition] = field(default_factory=lambda: deque(maxlen=1000))

    def apply(self, time: float, data: dict[str, Any], where: str) -> None:
        """Fold one cycle record in; ``where`` (file:line) names it in errors."""
        try:
            self._apply(time, data)
        except (KeyError, IndexError, TypeError, ValueError, AttributeError) as exc:
            raise LogError(f"{where}: not a valid {FORMAT} cycle record ({exc!r})") from None

    def _apply(self, time: float, data: dict[str, Any]) -> None:
        if "behaviour" in data:
            tables = data["behaviour"]
            if tables.get("format") != FORMAT or tables.get("version") != 1:
                raise ValueError(f"behaviour tables of format {tables.get('format')!r}")
            self.tables = tables
        if not self.tables:
            raise ValueError("a cycle before the robot's behaviour tables")
        elapsed = round(1000 * (time - self.time)) if self.cycles else 0
        self.cycles += 1
        self.time = time
        tree = data["tree"]
        if isinstance(tree, dict):
            self.trees[int(tree["id"])] = list(tree["nodes"])
            tree = tree["id"]
        self.tree = self.trees[int(tree)]
        self.times = list(data["times"]) if "times" in data else [t + elapsed for t in self.times]
        self.params = list(data.get("params", self.params))
        self.branches = list(data.get("branches", self.branches))
        self.read = [int(k) for k in data.get("read", self.read)]
        self.inputs.update({int(k): v for k, v in data.get("inputs", {}).items()})
        self.calls = list(data.get("calls", self.calls))
        self.outputs.update({int(k): v for k, v in data.get("outputs", {}).items()})
        self.internals.update({int(k): v for k, v in data.get("internals", {}).items()})
        if "coop" in data:
            self.coop = dict(data["coop"])
        self.priority = data.get("priority")
        self.priorities = dict(data.get("priorities", {}))
        table = self.tables["branches"]
        for change in data.get("transitions", []):
            self.transitions.append(
                Transition(
                    time,
                    str(change["option"]),
                    str(change["from"]),
                    str(change["to"]),
                    table[int(change["branch"])],
                    change.get("blocked"),
                )
            )

    def states(self) -> set[tuple[str, str]]:
        """(option, state) of every option in the current tree."""
        return {(n["option"], n["state"]) for n in self.tree if "option" in n}


def behaviour_records(path: str) -> Iterator[tuple[str, float, dict[str, Any], str]]:
    """(robot, time, data, file:line) of every behaviour record of the log, in log order."""
    for number, record in iter_log(path):
        if record["type"] == "record" and record["data"].get("kind") == "cycle":
            yield record["robot"], float(record["time"]), record["data"], f"{path}:{number}"


def robots_of(path: str) -> list[str]:
    for _, record in iter_log(path):
        return list(record["robots"])
    return []


def state_at(path: str, robot: str, time: float) -> RobotBehaviour:
    """``robot``'s behaviour after its last cycle at or before ``time`` (s)."""
    robots = robots_of(path)
    if robot not in robots:
        raise ExplainError(f"--robot: no robot {robot!r} in {path} (robots: {', '.join(robots)})")
    state = RobotBehaviour(robot)
    for key, at, data, where in behaviour_records(path):
        if key != robot:
            continue
        if at > time + 1e-9:
            break
        state.apply(at, data, where)
    if state.cycles == 0:
        raise ExplainError(
            f"{path}: no behaviour record of {robot} at or before {time:g} s "
            "(a log written with --no-behaviour-log, or a time before the first cycle)"
        )
    return state


def find_entries(path: str, target: str) -> dict[str, list[float]]:
    """When each robot entered ``option.state`` (or the option, given alone)."""
    option, _, wanted = target.partition(".")
    found: dict[str, list[float]] = {}
    robots: dict[str, RobotBehaviour] = {}
    inside: dict[str, bool] = {}
    for key, at, data, where in behaviour_records(path):
        state = robots.setdefault(key, RobotBehaviour(key))
        state.apply(at, data, where)
        now = any(
            n.get("option") == option and (not wanted or n.get("state") == wanted)
            for n in state.tree
        )
        if now and not inside.get(key, False):
            found.setdefault(key, []).append(at)
        inside[key] = now
    if not robots:
        raise ExplainError(f"{path}: no behaviour records (a log written with --no-behaviour-log)")
    return found


# -- text -------------------------------------------------------------------------------------


def _show(value: Any) -> str:
    if isinstance(value, bool):
        return "true" if value else "false"
    if value is None:
        return "not a number"
    if isinstance(value, float) and value.is_integer():
        return str(int(value))
    return str(value)


def because(branch: dict[str, Any]) -> str:
    """Why a branch fired, with its place: ``because a && b (options/striker.xabsl:31)``."""
    path = branch.get("path") or []
    taken = [text for text, held, _ in path if held]
    if taken:
        reason = f"because {taken[-1]}"
    elif path:
        reason = f"because not ({path[-1][0]})"
    else:
        reason = "unconditionally"
    where = f"{branch['file']}:{branch['line']}" if branch.get("file") else "source unknown"
    return f"{reason} ({where})"


def format_state(state: RobotBehaviour, recent: int = RECENT_TRANSITIONS) -> str:
    tables = state.tables
    lines = [
        f"{state.robot} at {state.time:.2f} s (cycle {state.cycles}), "
        f"behaviour {tables.get('team')}, agent {tables.get('agent')}",
        "",
        "activation tree",
    ]
    times, params, branches = iter(state.times), iter(state.params), iter(state.branches)
    table = tables["branches"]
    for node in state.tree:
        pad = "  " * (int(node["depth"]) + 1)
        values = ", ".join(f"{name}={_show(next(params, None))}" for name in node["params"])
        values = f"({values})" if values else ""
        if "option" in node:
            state_time, option_time = next(times, 0), next(times, 0)
            target = " [target]" if node.get("target") else ""
            branch = next(branches, -1)
            why = f"  {because(table[branch])}" if 0 <= branch < len(table) else ""
            lines.append(
                f"{pad}{node['option']}{values} -> {node['state']}{target}"
                f"  (state {state_time} ms, option {option_time} ms){why}"
            )
        else:
            lines.append(f"{pad}{node['behavior']}{values}  (basic behaviour, {next(times, 0)} ms)")
    inputs = tables["inputs"]
    lines += ["", "input symbols read"]
    lines += [f"  {inputs[k]} = {_show(state.inputs.get(k))}" for k in state.read] or ["  none"]
    names = tables.get("input_params", {})
    for k, args, value in state.calls:
        shown = ", ".join(
            f"{n}={_show(a)}" for n, a in zip(names.get(str(k), []), args, strict=False)
        )
        lines.append(f"  {inputs[k]}({shown}) = {_show(value)}")
    for title, key, values in (
        ("output symbols", "outputs", state.outputs),
        ("internal symbols", "internals", state.internals),
    ):
        if tables.get(key):
            lines += ["", title]
            lines += [f"  {name} = {_show(values.get(i))}" for i, name in enumerate(tables[key])]
    lines += _coop_lines(state)
    lines += ["", "last transitions"]
    shown = list(state.transitions)[-recent:]
    for t in shown:
        blocked = f" (wanted {t.blocked}, not allowed yet)" if t.blocked else ""
        lines.append(
            f"  {t.time:8.2f} s  {t.option}: {t.source} -> {t.target}{blocked}  {because(t.branch)}"
        )
    if not shown:
        lines.append("  none yet")
    return "\n".join(lines)


def _coop_lines(state: RobotBehaviour) -> list[str]:
    states = state.tables.get("coop", [])
    if not states:
        return []
    coop = state.coop
    lines = ["", "cooperative states (who, by the messages this robot's engine got)"]
    sent = coop.get("sent", [[], [], []])
    received = coop.get("received", {})
    counts = coop.get("engine", [])
    for i, info in enumerate(states):
        holders = [f"{mate}" for mate, lists in sorted(received.items()) if i in lists[0]]
        entering = [f"{mate}" for mate, lists in sorted(received.items()) if i in lists[1]]
        own = "executing" if i in sent[0] else "entering" if i in sent[1] else "-"
        count = counts[i] if i < len(counts) else [0, 0, 0]
        lines.append(
            f"  {info['option']}.{info['state']} ({info['kind']} {info['number']}): "
            f"this robot {own}; teammates executing {','.join(holders) or '-'}, "
            f"entering {','.join(entering) or '-'}; engine counted {count[0]} executing, "
            f"{count[1]} entering, {count[2]} in the option"
        )
    if state.priority is not None or state.priorities:
        mates = ", ".join(f"{k}: {v}" for k, v in sorted(state.priorities.items()))
        lines.append(f"  priorities: own {state.priority}; entering teammates {mates or '-'}")
    return lines


def format_entries(found: dict[str, list[float]], target: str, order: list[str]) -> str:
    if not found:
        return f"no robot entered {target}"
    lines = [f"robots entering {target}:"]
    for robot in sorted(found, key=order.index):
        times = ", ".join(f"{t:.1f}" for t in found[robot])
        lines.append(f"  {robot:6} {len(found[robot]):4} times at {times} s")
    return "\n".join(lines)


# -- command line -----------------------------------------------------------------------------


def add_parser(sub: Any) -> None:
    """The ``explain`` subcommand, added to ``python -m behaviors``."""
    p = sub.add_parser(
        "explain",
        help="a robot's activation tree, inputs, outputs and transitions at a time of a log",
    )
    p.add_argument("log", help="a match log (.jsonl or .jsonl.gz) written with behaviour")
    p.add_argument("--robot", help="robot key, e.g. red3 (team colour and number, 1 = goalie)")
    p.add_argument("--time", type=float, help="seconds since the start of the match")
    p.add_argument(
        "--find", metavar="OPTION[.STATE]", help="list when each robot entered it instead"
    )
    p.add_argument(
        "--transitions",
        type=int,
        default=RECENT_TRANSITIONS,
        help=f"how many of the last transitions to show (default {RECENT_TRANSITIONS})",
    )


def run(ns: argparse.Namespace, out: TextIO) -> None:
    """Raises ExplainError / LogError (one line each) for what cannot be answered."""
    path = os.fspath(ns.log)
    if ns.find is not None:
        if not ns.find or ns.find.startswith(".") or ns.find.count(".") > 1:
            raise ExplainError(f"--find: {ns.find!r} is not OPTION or OPTION.STATE")
        found = find_entries(path, ns.find)
        print(format_entries(found, ns.find, robots_of(path)), file=out)
        return
    if ns.robot is None or ns.time is None:
        raise ExplainError("explain needs --robot and --time, or --find")
    if not math.isfinite(ns.time) or ns.time < 0:
        raise ExplainError(f"--time: {ns.time} must be a time in seconds, 0 or more")
    if ns.transitions < 0:
        raise ExplainError(f"--transitions: {ns.transitions} must not be negative")
    state = state_at(path, ns.robot, ns.time)
    print(format_state(state, ns.transitions), file=out)
