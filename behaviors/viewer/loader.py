"""A match log checked and turned into the viewer page's data: all at once, or chunk by chunk
as the log grows.

The page's data is a list of *chunks* (JSON objects). The first holds ``match`` (the source's
name, seed, robots, teams, rates and the field to draw); every chunk holds what the log added
since the previous one:

- ``frames``: the log's frame records, as they are in the log;
- ``records``: the log's ``record`` lines that hold behaviour records (``docs/match_log.md``,
  format ``xabsl-behaviour``), as they are in the log; other controllers' records are left out;
- ``marks``: timeline marks ``[time, kind, text, robot index or -1]`` (game states, goals,
  kicks, balls out, penalties);
- ``links``: ``[team index, "option" | "state" | "behavior", name, href]`` into the
  ``xabslc --doc`` sites (a state's name is ``option.state``);
- ``end`` (the end line's time and score) and ``error`` (one line naming file and line, when
  the log is damaged: the chunk holds what came before it).

Every line is checked here, so that a bad log is refused on the command line; the page then
indexes frames and records by time (``viewer.js``). Frames and records reach the page as the
log's own text (:class:`Raw`), which costs no second encoding of their numbers.
"""

from __future__ import annotations

import json
import os
import zlib
from collections.abc import Iterable, Iterator
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from behaviors.viewer.docs import DocSite
from sim2d.config import ConfigError, MatchConfig
from sim2d.log import LogError, check_records, log_lines

PAGE_FORMAT = 1  # the version of the page data (checked by viewer.js)
BEHAVIOUR_FORMAT = "xabsl-behaviour"
BEHAVIOUR_VERSIONS = (1,)
GZIP_MAGIC = b"\x1f\x8b"
_MARKED_EVENTS = ("state", "goal", "kick", "ball_out", "ball_stuck", "penalty", "unpenalized")

Chunk = dict[str, Any]


def _number(value: Any) -> bool:
    return isinstance(value, int | float) and not isinstance(value, bool)


def _whole(value: Any) -> bool:
    return isinstance(value, int) and not isinstance(value, bool)


def _ints(value: Any) -> bool:
    return isinstance(value, list) and all(_whole(v) for v in value)


def _value(value: Any) -> bool:
    """A symbol or parameter value: a number, a truth value, a name, or null (not finite)."""
    return value is None or isinstance(value, int | float | str)


def _symbol_values(value: Any) -> bool:
    return isinstance(value, dict) and all(key.isdigit() and _value(v) for key, v in value.items())


def _field(geometry: dict[str, Any]) -> dict[str, Any]:
    """What the page draws of the field, from :class:`sim2d.field.FieldGeometry`."""
    config = MatchConfig.from_dict({"field": geometry})
    geo = config.field
    return {
        "length": geo.length,
        "width": geo.width,
        "border": geo.border,
        "line_width": geo.line_width,
        "lines": [[*a, *b] for a, b in geo.lines],
        "circles": [[*centre, radius] for centre, radius in geo.circles],
        "goals": [
            {"color": color, "x": geo.goal_x(color), "width": geo.goal_width}
            for color in ("yellow", "skyblue")
        ],
        "goal_depth": geo.goal_depth,
        "post_radius": geo.post_radius,
        "beacons": [
            {"x": m.position[0], "y": m.position[1], "colors": [m.color, m.second_color]}
            for m in geo.landmarks
            if m.kind == "beacon"
        ],
        "beacon_radius": geo.beacon_radius,
        "ball_radius": geo.ball_radius,
    }


def _team_of(key: str, teams: list[str]) -> tuple[int, int]:
    """Team index and number of a robot key such as "red3" (-1, 0 when it is not one)."""
    for index, team in enumerate(teams):
        number = key[len(team) :]
        if key.startswith(team) and number.isdigit():
            return index, int(number)
    return -1, 0


@dataclass
class BehaviourCheck:
    """Checks one robot's behaviour records in order: the fields the page reads, the trees
    they refer to (ids of earlier trees, times and parameters that fit them)."""

    where: str = ""
    tables: bool = False
    trees: dict[int, list[dict[str, Any]]] = field(default_factory=dict)

    def _fail(self, message: str) -> LogError:
        return LogError(f"{self.where}: {message}")

    def add(self, data: dict[str, Any], where: str) -> list[tuple[str, str, str]]:
        """Check one record; returns the (kind, option, state) names it brought, for links."""
        self.where = where
        kind = data.get("kind")
        if kind == "behaviour":
            return self._add_tables(data)
        if kind == "cycle":
            if not self.tables:
                raise self._fail("a behaviour cycle before the robot's behaviour tables")
            return self._add_cycle(data)
        return []

    def _add_tables(self, data: dict[str, Any]) -> list[tuple[str, str, str]]:
        if data.get("format") != BEHAVIOUR_FORMAT or data.get("version") not in BEHAVIOUR_VERSIONS:
            raise self._fail(
                f"behaviour tables of format {data.get('format')!r} version "
                f"{data.get('version')!r}; this viewer reads {BEHAVIOUR_FORMAT} "
                f"{', '.join(map(str, BEHAVIOUR_VERSIONS))}"
            )
        for name in ("inputs", "outputs"):
            names = data.get(name)
            if not isinstance(names, list) or not all(isinstance(n, str) for n in names):
                raise self._fail(f"behaviour.{name} must be a list of symbol names")
        coop = data.get("coop", [])
        if not isinstance(coop, list) or not all(
            isinstance(c, dict)
            and isinstance(c.get("option"), str)
            and isinstance(c.get("state"), str)
            for c in coop
        ):
            raise self._fail("behaviour.coop must list {option, state, kind} objects")
        branches = data.get("branches", [])
        if not isinstance(branches, list) or not all(self._branch_ok(b) for b in branches):
            raise self._fail("behaviour.branches must list {option, state, to, file, line, path}")
        self.tables = True
        names = [("option", c["option"], c["state"]) for c in coop]
        for b in branches:
            names += [("option", b["option"], b["state"]), ("option", b["option"], b["to"])]
        return names

    @staticmethod
    def _branch_ok(b: Any) -> bool:
        if not isinstance(b, dict) or not all(
            isinstance(b.get(k), str) for k in ("option", "state", "to")
        ):
            return False
        path = b.get("path", [])
        return (
            (b.get("file") is None or isinstance(b.get("file"), str))
            and _whole(b.get("line", 0))
            and isinstance(path, list)
            and all(
                isinstance(p, list)
                and len(p) == 3
                and isinstance(p[0], str)
                and isinstance(p[1], bool)
                and _whole(p[2])
                for p in path
            )
        )

    def _tree(self, value: Any) -> tuple[int, list[tuple[str, str, str]]]:
        if _whole(value):
            if value not in self.trees:
                raise self._fail(f"cycle.tree names tree {value}, which this robot has not had")
            return value, []
        if not isinstance(value, dict) or not _whole(value.get("id")):
            raise self._fail("cycle.tree must be a tree id or {id, nodes}")
        nodes = value.get("nodes")
        if not isinstance(nodes, list):
            raise self._fail("cycle.tree.nodes must be a list")
        names = []
        for node in nodes:
            if not isinstance(node, dict) or not _whole(node.get("depth")):
                raise self._fail("a tree node needs a depth")
            params = node.get("params", [])
            if not isinstance(params, list) or not all(isinstance(p, str) for p in params):
                raise self._fail("tree node params must be a list of names")
            if isinstance(node.get("option"), str) and isinstance(node.get("state"), str):
                names.append(("option", node["option"], node["state"]))
            elif isinstance(node.get("behavior"), str):
                names.append(("behavior", node["behavior"], ""))
            else:
                raise self._fail("a tree node is an option with a state or a basic behaviour")
        tree_id: int = value["id"]
        self.trees[tree_id] = nodes
        return tree_id, names

    def _add_cycle(self, data: dict[str, Any]) -> list[tuple[str, str, str]]:
        tree_id, names = self._tree(data.get("tree"))
        tree = self.trees[tree_id]
        times, params, branches = (
            data.get("times", []),
            data.get("params", []),
            data.get("branches", []),
        )
        want_times = sum(2 if "option" in n else 1 for n in tree)
        if not (
            isinstance(times, list) and len(times) == want_times and all(_number(t) for t in times)
        ):
            raise self._fail(f"cycle.times must hold {want_times} numbers for its tree")
        want_params = sum(len(n["params"]) for n in tree)
        if not (
            isinstance(params, list)
            and len(params) == want_params
            and all(_value(p) for p in params)
        ):
            raise self._fail(f"cycle.params must hold {want_params} values for its tree")
        if not _ints(branches):
            raise self._fail("cycle.branches must be a list of branch indices")
        transitions = data.get("transitions", [])
        if not isinstance(transitions, list):
            raise self._fail("cycle.transitions must be a list")
        for t in transitions:
            if not (
                isinstance(t, dict)
                and all(isinstance(t.get(n), str) for n in ("option", "from", "to"))
                and _whole(t.get("branch", -1))
            ):
                raise self._fail("a transition needs option, from, to and a branch index")
            names += [("option", t["option"], t["from"]), ("option", t["option"], t["to"])]
        if "read" in data:
            if not _ints(data["read"]):
                raise self._fail("cycle.read must be a list of input indices")
        for name in ("inputs", "outputs"):
            if name in data:
                if not _symbol_values(data[name]):
                    raise self._fail(f"cycle.{name} must map symbol indices to values")
        if "calls" in data:
            if not isinstance(data["calls"], list):
                raise self._fail("cycle.calls must be a list of [input, arguments, value]")
        if "coop" in data:
            if not isinstance(data["coop"], dict):
                raise self._fail("cycle.coop must be an object")
        return names


class Raw(list[str]):
    """JSON texts that go into the page as they are (:func:`to_json`)."""


def to_json(value: Any) -> str:
    """``value`` as compact JSON, :class:`Raw` lists spliced in unchanged."""
    if isinstance(value, Raw):
        return "[" + ",".join(value) + "]"
    if isinstance(value, dict) and any(isinstance(v, Raw | dict | list) for v in value.values()):
        return "{" + ",".join(f"{_ENCODE(str(k))}:{to_json(v)}" for k, v in value.items()) + "}"
    if isinstance(value, list) and any(isinstance(v, Raw | dict) for v in value):
        return "[" + ",".join(to_json(v) for v in value) + "]"
    return _ENCODE(value)


_ENCODE = json.JSONEncoder(separators=(",", ":"), allow_nan=False, ensure_ascii=False).encode


class PageData:
    """Builds the page's chunks from checked log records and their lines."""

    def __init__(self, name: str, docs: dict[str, DocSite] | None = None) -> None:
        self.name = name
        self.docs = docs or {}
        self.robots: list[str] = []
        self.teams: list[str] = []
        self.team_of: list[int] = []
        self.behaviour: dict[int, BehaviourCheck] = {}
        self.linked: set[tuple[int, str, str]] = set()
        self.out: Chunk = {}

    def take(self) -> Chunk:
        """Everything added since the last call (the first chunk holds ``match``)."""
        chunk, self.out = self.out, {}
        return chunk

    def add(self, number: int, record: dict[str, Any], line: str) -> None:
        """One checked record and the text of its line."""
        where = f"{self.name}:{number}"
        kind = record["type"]
        if kind == "header":
            self._header(record, where)
        elif kind == "frame":
            self.out.setdefault("frames", Raw()).append(line.strip())
        elif kind == "event":
            self._event(record)
        elif kind == "record":
            if self._record(record, where):
                self.out.setdefault("records", Raw()).append(line.strip())
        elif kind == "end":
            self.out["end"] = {"time": record.get("time"), "score": record["score"]}

    def _header(self, record: dict[str, Any], where: str) -> None:
        config = record["config"]
        try:
            rules = MatchConfig.from_dict({"rules": config.get("rules", {})}).rules
            timing = MatchConfig.from_dict({"timing": config.get("timing", {})}).timing
            robot = MatchConfig.from_dict({"robot": config.get("robot", {})}).robot
            drawn = _field(config.get("field", {}))
        except (ConfigError, TypeError, AttributeError) as exc:
            raise LogError(f"{where}: header.config: {exc}") from None
        self.robots = list(record["robots"])
        self.teams = list(config.get("field", {}).get("team_colors", ["red", "blue"]))
        robots = []
        for key in self.robots:
            team, number = _team_of(key, self.teams)
            robots.append({"key": key, "team": team, "number": number})
            self.team_of.append(team)
        self.out["match"] = {
            "format": PAGE_FORMAT,
            "source": self.name,
            "seed": record["seed"],
            "robots": robots,
            "teams": self.teams,
            "halves": rules.halves,
            "half_duration": rules.half_duration,
            "cognition_hz": timing.cognition_hz,
            "log_rate_hz": timing.log_rate_hz,
            "robot": {"length": robot.length, "width": robot.width},
            "field": drawn,
            "docs": sorted(self.docs),
        }

    def _event(self, record: dict[str, Any]) -> None:
        kind = record["kind"]
        time = record.get("time")
        if kind not in _MARKED_EVENTS or not _number(time):
            return
        robot = record.get("robot")
        index = self.robots.index(robot) if robot in self.robots else -1
        self.out.setdefault("marks", []).append([time, kind, _event_text(record), index])

    def _record(self, record: dict[str, Any], where: str) -> bool:
        """Check a controller's record; true when it is a behaviour record (for the page)."""
        data = record["data"]
        index = self.robots.index(record["robot"])
        check = self.behaviour.get(index)
        if check is None:
            if data.get("kind") != "behaviour":
                return False  # another controller's records
            check = self.behaviour[index] = BehaviourCheck()
        if data.get("kind") not in ("behaviour", "cycle"):
            return False
        self._links(self.team_of[index], check.add(data, where))
        return True

    def _links(self, team: int, names: Iterable[tuple[str, str, str]]) -> None:
        site = self.docs.get(self.teams[team]) if 0 <= team < len(self.teams) else None
        if site is None:
            return
        for kind, name, state in names:
            if kind == "option":
                found = [
                    ("option", name, site.option(name)),
                    ("state", f"{name}.{state}", site.state(name, state)),
                ]
            else:
                found = [("behavior", name, site.behavior(name))]
            for link_kind, link_name, href in found:
                key = (team, link_kind, link_name)
                if href is not None and key not in self.linked:
                    self.linked.add(key)
                    self.out.setdefault("links", []).append([team, link_kind, link_name, href])


def _event_text(record: dict[str, Any]) -> str:
    """A short caption of a game event for the timeline."""
    kind = str(record["kind"])
    robot = str(record.get("robot", ""))
    if kind == "state":
        return f"{record.get('state', '?')} (half {record.get('half', '?')})"
    if kind == "goal":
        score = record.get("score")
        tally = " : ".join(str(v) for v in score.values()) if isinstance(score, dict) else ""
        by = f" by {record['by']}" if isinstance(record.get("by"), str) else ""
        return f"goal for {record.get('team', '?')}{by} {tally}".rstrip()
    if kind == "kick":
        return f"{robot} kicks {record.get('kick', '')}".rstrip()
    if kind == "penalty":
        return f"{robot} penalized ({record.get('reason', '')})"
    if kind == "unpenalized":
        return f"{robot} back in play"
    if kind == "ball_out":
        return f"ball out over the {record.get('line', '')} line"
    return kind.replace("_", " ")


def load(path: str | os.PathLike[str], docs: dict[str, DocSite] | None = None) -> Chunk:
    """The page data of a whole log as one chunk; raises :class:`LogError` naming the file and
    line of the first damaged record."""
    data = PageData(str(path), docs)
    for number, record, line in _with_lines(log_lines(path), str(path)):
        data.add(number, record, line)
    return data.take()


def _with_lines(
    lines: Iterable[tuple[int, str]], name: str
) -> Iterator[tuple[int, dict[str, Any], str]]:
    """:func:`sim2d.log.check_records` with each record's line (it checks a line and yields
    its record before it reads the next)."""
    last = [""]

    def remember() -> Iterator[tuple[int, str]]:
        for number, line in lines:
            last[0] = line
            yield number, line

    for number, record in check_records(remember(), name):
        yield number, record, last[0]


class LogFollower:
    """Reads a log that is still being written: each :meth:`poll` returns a chunk of what was
    added since the last one (complete lines only; plain or gzip)."""

    def __init__(
        self,
        path: str | os.PathLike[str],
        docs: dict[str, DocSite] | None = None,
        wait: bool = False,
    ) -> None:
        """``wait``: a log that does not exist yet is one about to be written."""
        self.path = Path(path)
        self.wait = wait
        self.data = PageData(str(path), docs)
        self._offset = 0
        self._pending = b""
        self._gzip: bool | None = None  # known once the first two bytes are there
        self._unzip = zlib.decompressobj(wbits=31)
        self._number = 0
        self._header: tuple[int, str] | None = None
        self.error: str | None = None

    def _new_bytes(self) -> bytes:
        try:
            with open(self.path, "rb") as f:
                f.seek(self._offset)
                raw = f.read()
        except FileNotFoundError:
            if self.wait and self._offset == 0:
                return b""
            raise LogError(f"{self.path}: no such match log") from None
        except OSError as exc:
            raise LogError(f"{self.path}: cannot read the match log ({exc.strerror})") from None
        if self._gzip is None:
            if len(raw) < len(GZIP_MAGIC):
                return b""
            self._gzip = raw.startswith(GZIP_MAGIC)
        self._offset += len(raw)
        if not self._gzip:
            return raw
        try:
            return self._unzip.decompress(raw)
        except zlib.error as exc:
            raise LogError(f"{self.path}:{self._number + 1}: damaged gzip data ({exc})") from None

    def _lines(self) -> list[tuple[int, str]]:
        *complete, self._pending = (self._pending + self._new_bytes()).split(b"\n")
        lines = []
        for raw in complete:
            self._number += 1
            try:
                line = raw.decode("utf-8")
            except UnicodeDecodeError as exc:
                where = f"{self.path}:{self._number}:{exc.start + 1}"
                raise LogError(f"{where}: not UTF-8 text") from None
            if self._header is None and line.strip():
                self._header = (self._number, line)
            lines.append((self._number, line))
        return lines

    def poll(self) -> Chunk:
        """What the log added since the last poll; after a damaged line, only ``error``."""
        if self.error is not None:
            return {}
        try:
            known = self._header
            lines = self._lines()
            if self._header is None:
                return {}  # not even a complete header line yet
            if known is not None:  # the checks need the header before the rest
                lines.insert(0, known)
            records = _with_lines(lines, str(self.path))
            if known is not None:
                next(records)
            for number, record, line in records:
                self.data.add(number, record, line)
        except LogError as exc:
            self.error = str(exc)
            chunk = self.data.take()
            chunk["error"] = self.error
            return chunk
        return self.data.take()
