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
    tree_id: int = -1
    tree: list[dict[str, Any]] = field(default_factory=list)
    times: list[float] = field(default_factory=list)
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
            if not isinstance(tables, dict) or tables.get("format") != FORMAT:
                raise ValueError("behaviour: not xabsl-behaviour tables")
            if tables.get("version") != 1:
                raise ValueError(f"behaviour: unsupported version {tables.get('version')!r}")
            _check_tables(tables)
            self.tables = tables
        if not self.tables:
            raise ValueError("a cycle before the robot's behaviour tables")
        tables = self.tables
        inputs, branches = len(tables["inputs"]), len(tables["branches"])
        elapsed = round(1000 * (time - self.time)) if self.cycles else 0
        self.cycles += 1
        self.time = time
        if "tree" not in data and not self.tree:
            raise ValueError("the first cycle must name its tree")
        tree = data.get("tree", self.tree_id)
        if isinstance(tree, dict):
            nodes = tree["nodes"]
            if not isinstance(nodes, list) or not all(_node_ok(n) for n in nodes):
                raise ValueError("tree.nodes: not a list of option and behaviour nodes")
            self.trees[_index(tree["id"], 1 << 31, "tree.id")] = nodes
            tree = tree["id"]
        self.tree_id = _index(tree, 1 << 31, "tree")
        self.tree = self.trees[self.tree_id]
        if "times" in data:
            times = data["times"]
            if not isinstance(times, list) or not all(
                isinstance(t, int | float) and not isinstance(t, bool) and math.isfinite(t)
                for t in times
            ):
                raise ValueError("times: not a list of milliseconds")
            self.times = times
        else:
            self.times = [t + elapsed for t in self.times]
        params = data.get("params", self.params)
        if not isinstance(params, list) or not all(_value_ok(v) for v in params):
            raise ValueError("params: not a list of values")
        self.params = params
        self.branches = _indices(data.get("branches", self.branches), branches, "branches")
        self.read = _indices(data.get("read", self.read), inputs, "read")
        self.inputs.update(_values(data.get("inputs", {}), inputs, "inputs"))
        calls = data.get("calls", self.calls)
        if not isinstance(calls, list) or not all(
            isinstance(c, list)
            and len(c) == 3
            and isinstance(c[1], list)
            and all(_value_ok(a) for a in c[1])
            and _value_ok(c[2])
            for c in calls
        ):
            raise ValueError("calls: not a list of [input, arguments, value]")
        _indices([c[0] for c in calls], inputs, "calls")
        self.calls = calls
        self.outputs.update(_values(data.get("outputs", {}), len(tables["outputs"]), "outputs"))
        internals = len(tables["internals"])
        self.internals.update(_values(data.get("internals", {}), internals, "internals"))
        if "coop" in data:
            self.coop = _coop(data["coop"], len(tables["coop"]))
        priority = data.get("priority")
        if priority is not None and not _whole(priority):
            raise ValueError("priority: not a whole number")
        self.priority = priority
        priorities = data.get("priorities", {})
        if not isinstance(priorities, dict) or not all(_whole(v) for v in priorities.values()):
            raise ValueError("priorities: not a mapping of teammates to whole numbers")
        self.priorities = priorities
        table = tables["branches"]
        for change in data.get("transitions", []):
            names = [change["option"], change["from"], change["to"]]
            blocked = change.get("blocked")
            if not all(_name_ok(n) for n in names) or not (blocked is None or _name_ok(blocked)):
                raise ValueError("transitions: option, from, to and blocked must be names")
            self.transitions.append(
                Transition(
                    time,
                    names[0],
                    names[1],
                    names[2],
                    table[_index(change["branch"], branches, "transitions.branch")],
                    blocked,
                )
            )

    def states(self) -> set[tuple[str, str]]:
        """(option, state) of every option in the current tree."""
        return {(n["option"], n["state"]) for n in self.tree if "option" in n}


# -- checks of untrusted records (names are printed: printable text only) ----------------------


def _whole(value: Any) -> bool:
    return isinstance(value, int) and not isinstance(value, bool)


def _name_ok(value: Any) -> bool:
    return isinstance(value, str) and value.isprintable() and len(value) <= 200


def _value_ok(value: Any) -> bool:
    if isinstance(value, str):
        return _name_ok(value)
    return value is None or isinstance(value, bool | int | float)


def _index(value: Any, count: int, what: str) -> int:
    if not _whole(value) or not 0 <= value < count:
        raise ValueError(f"{what}: {value!r} is not an index below {count}")
    return int(value)


def _indices(values: Any, count: int, what: str) -> list[int]:
    if not isinstance(values, list):
        raise ValueError(f"{what}: not a list")
    return [_index(v, count, what) for v in values]


def _values(values: Any, count: int, what: str) -> dict[int, Any]:
    if not isinstance(values, dict) or not all(_value_ok(v) for v in values.values()):
        raise ValueError(f"{what}: not a mapping of indices to values")
    return {_index(int(k), count, what): v for k, v in values.items()}


def _node_ok(node: Any) -> bool:
    if not isinstance(node, dict) or not _whole(node.get("depth")) or node["depth"] < 0:
        return False
    params = node.get("params")
    if not isinstance(params, list) or not all(_name_ok(p) for p in params):
        return False
    if "option" in node:
        return (
            _name_ok(node["option"])
            and _name_ok(node.get("state"))
            and isinstance(node.get("target"), bool)
        )
    return _name_ok(node.get("behavior"))


def _message_ok(message: Any, count: int) -> bool:
    return (
        isinstance(message, list)
        and len(message) == 3
        and all(
            isinstance(m, list) and all(_whole(i) and 0 <= i < count for i in m) for m in message
        )
    )


def _coop(coop: Any, count: int) -> dict[str, Any]:
    if (
        not isinstance(coop, dict)
        or not _message_ok(coop.get("sent"), count)
        or not isinstance(coop.get("received"), dict)
        or not all(_message_ok(m, count) for m in coop["received"].values())
        or not isinstance(coop.get("engine"), list)
        or not all(
            isinstance(c, list) and len(c) == 3 and all(_whole(n) for n in c)
            for c in coop["engine"]
        )
    ):
        raise ValueError("coop: not {sent, received, engine} of cooperative state indices")
    return coop


def _check_tables(tables: dict[str, Any]) -> None:
    for key in ("inputs", "outputs", "internals"):
        names = tables.setdefault(key, [])  # a behaviour without them may leave them out
        if not isinstance(names, list) or not all(_name_ok(n) for n in names):
            raise ValueError(f"behaviour.{key}: not a list of names")
    if not _name_ok(tables.get("team")) or not _name_ok(tables.get("agent")):
        raise ValueError("behaviour.team and behaviour.agent must be names")
    params = tables.get("input_params", {})
    if not isinstance(params, dict) or not all(
        isinstance(v, list) and all(_name_ok(n) for n in v) for v in params.values()
    ):
        raise ValueError("behaviour.input_params: not a mapping of inputs to parameter names")
    coop = tables.get("coop")
    if not isinstance(coop, list) or not all(
        isinstance(c, dict)
        and all(_name_ok(c.get(k)) for k in ("option", "state", "kind"))
        and _whole(c.get("number"))
        for c in coop
    ):
        raise ValueError("behaviour.coop: not a list of cooperative states")
    branches = tables.get("branches")
    if not isinstance(branches, list) or not all(_branch_ok(b) for b in branches):
        raise ValueError("behaviour.branches: not a list of branches")


def _branch_ok(branch: Any) -> bool:
    return (
        isinstance(branch, dict)
        and all(_name_ok(branch.get(k)) for k in ("option", "state", "to"))
        and (branch.get("file") is None or _name_ok(branch["file"]))
        and _whole(branch.get("line"))
        and isinstance(branch.get("path"), list)
        and all(
            isinstance(step, list)
            and len(step) == 3
            and isinstance(step[0], str)
            and step[0].isprintable()
            and isinstance(step[1], bool)
            and _whole(step[2])
            for step in branch["path"]
        )
    )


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
            why = ""
            if 0 <= branch < len(table):
                fired = table[branch]
                wanted = fired.get("to")
                why = f"  {because(fired)}"
                if wanted != node["state"]:
                    why = f"  wanted {wanted}, not allowed yet, {because(fired)}"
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
        arguments = ", ".join(
            f"{n}={_show(a)}" for n, a in zip(names.get(str(k), []), args, strict=False)
        )
        lines.append(f"  {inputs[k]}({arguments}) = {_show(value)}")
    symbols: list[tuple[str, str, dict[int, Any]]] = [
        ("output symbols", "outputs", state.outputs),
        ("internal symbols", "internals", state.internals),
    ]
    for title, key, known in symbols:
        if tables.get(key):
            lines += ["", title]
            lines += [f"  {name} = {_show(known.get(i))}" for i, name in enumerate(tables[key])]
    lines += _coop_lines(state)
    lines += ["", "last transitions"]
    runs = _runs(list(state.transitions))[-recent:] if recent else []
    for t, count, last in runs:
        blocked = f" (wanted {t.blocked}, not allowed yet)" if t.blocked else ""
        again = f"-{last:.2f} s, {count} cycles" if count > 1 else " s"
        lines.append(
            f"  {t.time:8.2f}{again}  {t.option}: {t.source} -> {t.target}{blocked}  "
            f"{because(t.branch)}"
        )
    if not runs:
        lines.append("  none yet")
    return "\n".join(lines)


def _runs(transitions: list[Transition]) -> list[tuple[Transition, int, float]]:
    """Transitions with the same change one cycle after another (a state wanted but not
    allowed yet, cycle after cycle) as one: (first, how many, time of the last)."""
    runs: list[tuple[Transition, int, float]] = []
    for t in transitions:
        if runs:
            first, count, last = runs[-1]
            same = (first.option, first.source, first.target, first.blocked, first.branch)
            if same == (t.option, t.source, t.target, t.blocked, t.branch) and t.blocked:
                runs[-1] = (first, count + 1, t.time)
                continue
        runs.append((t, 1, t.time))
    return runs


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
