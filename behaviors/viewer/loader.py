"""A match log checked and turned into the viewer page's data: all at once, or chunk by chunk
as the log grows.

The page's data is a list of *chunks* (JSON objects). The first holds ``match`` (the source's
name, seed, robots, teams, rates and the field to draw); every chunk holds what the log added
since the previous one:

- ``frames``: the log's frames as columns, one flat list of numbers (or names) a field, in
  frame order: ``tick``, ``time``, ``state``, ``half`` (one value a frame), ``score``,
  ``ball`` (two a frame), ``robots`` (five a robot a frame: x, y, theta, head pan, penalized,
  robots in header order) and ``estimates`` (five a robot a frame from its overlay: pose x, y,
  theta and ball x, y, each triple or pair null when the overlay has none);
- ``behaviour``: per robot index (a string key), what the page needs before it reads that
  robot's behaviour records (``docs/match_log.md``, format ``xabsl-behaviour``): ``tables``
  (team, agent, cooperative states), ``trees`` (``[id, nodes]``), ``shape`` (``[time, tree
  id]`` when its tree changed), ``coop`` (``[time, coop]`` when it changed) and ``records``
  (how many the robot has so far). The records themselves, as they are in the log, come
  apart (:meth:`PageData.records`), when the page first needs a robot's; other controllers'
  records are left out;
- ``roles``: ``[robot index, time, role]`` when a robot's role changes (the capacity states its
  messages say it executes; without behaviour records, its overlay's text);
- ``marks``: timeline marks ``[time, kind, text, robot index or -1]`` (game states, goals,
  kicks, balls out, penalties);
- ``links``: ``[team index, "option" | "state" | "behavior", name, href]`` into the
  ``xabslc --doc`` sites (a state's name is ``option.state``);
- ``end`` (the end line's time and score) and ``error`` (one line naming file and line, when
  the log is damaged: the chunk holds what came before it).

Every line is checked here, so that a bad log is refused on the command line; the page then
indexes frames and records by time (``viewer.js``). Columns make the frames a few long lists of
numbers, which the browser parses far faster than one object a frame; behaviour records reach
the page as the log's own text (:class:`Raw`), which costs no second encoding.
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
from sim2d.log import LogError, all_numbers, check_records, log_lines

PAGE_FORMAT = 2  # the version of the page data (checked by viewer.js)
GZIP_MAGIC = b"\x1f\x8b"
_MARKED_EVENTS = ("state", "goal", "kick", "ball_out", "ball_stuck", "penalty", "unpenalized")

Chunk = dict[str, Any]
Name = tuple[str, str, str]  # "option", option, state or "behavior", name, ""
BEHAVIOUR_FORMAT = "xabsl-behaviour"
BEHAVIOUR_VERSIONS = (1,)


def _number(value: Any) -> bool:
    return isinstance(value, int | float) and not isinstance(value, bool)


FRAME_COLUMNS = ("tick", "time", "state", "half", "score", "ball", "robots", "estimates")
_NO_ESTIMATE = [None] * 5


def _point(value: Any, size: int) -> list[Any]:
    """An estimate's coordinates, or ``size`` nulls when it is not ``size`` numbers."""
    if isinstance(value, list) and len(value) == size and all_numbers(value):
        return value
    return [None] * size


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
class RobotIndex:
    """What the page needs of one robot's behaviour records before it reads them: the trees
    (for the search), when the tree changed, its cooperative state when it changed (for the
    team panel and the roles). Checks each record as far as the page relies on it."""

    tables: dict[str, Any] | None = None
    tree: int | None = None
    trees: set[int] = field(default_factory=set)
    lines: list[str] = field(default_factory=list)  # the record lines, for :meth:`records`
    out: Chunk = field(default_factory=dict)

    def take(self) -> Chunk:
        chunk, self.out = self.out, {}
        return chunk

    def records(self, first: int = 0) -> Raw:
        """The record lines from the ``first`` on, as they are in the log."""
        return Raw(self.lines[max(0, first) :])

    def add(self, time: float, data: dict[str, Any], line: str, where: str) -> list[Name]:
        """One cycle record; returns the names it brings (for the doc links)."""
        names: list[Name] = []
        if "behaviour" in data:
            names += self._tables(data["behaviour"], where)
        if self.tables is None:
            raise LogError(f"{where}: a behaviour cycle before the robot's behaviour tables")
        self.lines.append(line.strip())
        self.out["records"] = len(self.lines)
        tree = data.get("tree", self.tree)  # left out while the tree is the previous one
        if isinstance(tree, dict):
            new, nodes = tree.get("id"), tree.get("nodes")
            if isinstance(new, int):
                names += _nodes(nodes, where)
                self.trees.add(new)
                self.out.setdefault("trees", []).append([new, nodes])
            tree = new
        if not isinstance(tree, int) or tree not in self.trees:
            raise LogError(f"{where}: cycle.tree names tree {tree!r}, which this robot has not had")
        if tree != self.tree:
            self.tree = tree
            self.out.setdefault("shape", []).append([time, tree])
        transitions = data.get("transitions", [])
        if not isinstance(transitions, list):
            raise LogError(f"{where}: cycle.transitions must be a list")
        branches = len(self.tables["branches"])
        for t in transitions:
            if not (
                isinstance(t, dict)
                and all(isinstance(t.get(n), str) for n in ("option", "from", "to"))
                and isinstance(t.get("branch"), int)
                and 0 <= t["branch"] < branches
            ):
                raise LogError(f"{where}: a transition needs option, from, to and a branch")
            names += [("option", t["option"], t["from"]), ("option", t["option"], t["to"])]
        coop = data.get("coop")
        if coop is not None:
            if not isinstance(coop, dict):
                raise LogError(f"{where}: cycle.coop must be an object")
            self.out.setdefault("coop", []).append([time, coop])
        return names

    def _tables(self, tables: Any, where: str) -> list[Name]:
        if not isinstance(tables, dict) or tables.get("format") != BEHAVIOUR_FORMAT:
            raise LogError(f"{where}: behaviour tables that are not {BEHAVIOUR_FORMAT}")
        if tables.get("version") not in BEHAVIOUR_VERSIONS:
            raise LogError(f"{where}: {BEHAVIOUR_FORMAT} version {tables.get('version')!r}")
        names: list[Name] = []
        try:
            for c in tables["coop"]:
                names.append(("option", str(c["option"]), str(c["state"])))
            for b in tables["branches"]:
                names += [("option", str(b["option"]), str(b["state"]))]
                names += [("option", str(b["option"]), str(b["to"]))]
            if not all(isinstance(n, str) for n in (*tables["inputs"], *tables["outputs"])):
                raise TypeError("symbol names")
        except (KeyError, TypeError) as exc:
            raise LogError(f"{where}: behaviour tables without their fields ({exc})") from None
        self.tables = tables
        self.out["tables"] = {k: tables.get(k) for k in ("team", "agent", "coop")}
        return names

    def role_of(self, coop: dict[str, Any]) -> str:
        """The capacity states a message says the robot executes ("" when none)."""
        assert self.tables is not None
        sent = coop.get("sent")
        executing = sent[0] if isinstance(sent, list) and sent else []
        states = self.tables["coop"]
        return "+".join(
            str(states[i]["state"])
            for i in executing
            if isinstance(i, int) and 0 <= i < len(states)
        )


def _nodes(nodes: Any, where: str) -> list[Name]:
    if not isinstance(nodes, list):
        raise LogError(f"{where}: cycle.tree.nodes must be a list")
    names: list[Name] = []
    for node in nodes:
        if not isinstance(node, dict) or not isinstance(node.get("depth"), int):
            raise LogError(f"{where}: a tree node needs a depth")
        if isinstance(node.get("option"), str) and isinstance(node.get("state"), str):
            names.append(("option", node["option"], node["state"]))
        elif isinstance(node.get("behavior"), str):
            names.append(("behavior", node["behavior"], ""))
        else:
            raise LogError(f"{where}: a tree node is an option with a state or a basic behaviour")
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
        self.behaviour: dict[int, RobotIndex] = {}
        self._roles: list[str | None] = []
        self.linked: set[tuple[int, str, str]] = set()
        self.out: Chunk = {}

    def records(self, robot: int, first: int = 0) -> Raw:
        """A robot's behaviour record lines from the ``first`` on (none when it has none)."""
        index = self.behaviour.get(robot)
        return index.records(first) if index is not None else Raw()

    def take(self) -> Chunk:
        """Everything added since the last call (the first chunk holds ``match``)."""
        chunk, self.out = self.out, {}
        behaviour = {}
        for index, robot in self.behaviour.items():
            part = robot.take()
            if part:
                behaviour[str(index)] = part
        if behaviour:
            chunk["behaviour"] = behaviour
        return chunk

    def add(self, number: int, record: dict[str, Any], line: str) -> None:
        """One checked record and the text of its line."""
        where = f"{self.name}:{number}"
        kind = record["type"]
        if kind == "header":
            self._header(record, where)
        elif kind == "frame":
            self._frame(record)
            self._overlay_roles(record)
        elif kind == "event":
            self._event(record)
        elif kind == "record":
            self._record(record, line, where)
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
        self._roles = [None] * len(self.robots)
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

    def _frame(self, record: dict[str, Any]) -> None:
        """One frame appended to the chunk's columns (see the module's description)."""
        columns = self.out.get("frames")
        if columns is None:
            columns = self.out["frames"] = {name: [] for name in FRAME_COLUMNS}
        columns["tick"].append(record["tick"])
        columns["time"].append(record["time"])
        columns["state"].append(record["state"])
        columns["half"].append(record["half"])
        columns["score"] += record["score"]
        columns["ball"] += record["ball"]
        robots = columns["robots"]
        for row in record["robots"]:
            robots += row
        estimates = columns["estimates"]
        overlays = record.get("overlays")
        for key in self.robots:
            overlay = overlays.get(key) if overlays is not None else None
            if isinstance(overlay, dict):
                estimates += _point(overlay.get("pose"), 3) + _point(overlay.get("ball"), 2)
            else:
                estimates += _NO_ESTIMATE

    def _event(self, record: dict[str, Any]) -> None:
        kind = record["kind"]
        time = record.get("time")
        if kind not in _MARKED_EVENTS or not _number(time):
            return
        robot = record.get("robot")
        index = self.robots.index(robot) if robot in self.robots else -1
        self.out.setdefault("marks", []).append([time, kind, _event_text(record), index])

    def _record(self, record: dict[str, Any], line: str, where: str) -> None:
        data = record["data"]
        if data.get("kind") != "cycle":
            return  # another controller's records
        index = self.robots.index(record["robot"])
        robot = self.behaviour.get(index)
        if robot is None:
            robot = self.behaviour[index] = RobotIndex()
        self._links(self.team_of[index], robot.add(record["time"], data, line, where))
        if isinstance(data.get("coop"), dict):
            self._role(index, record["time"], robot.role_of(data["coop"]))

    def _overlay_roles(self, frame: dict[str, Any]) -> None:
        """Without behaviour records, a robot's role is the text of its overlay."""
        overlays = frame.get("overlays")
        if not isinstance(overlays, dict):
            return
        for index, key in enumerate(self.robots):
            overlay = overlays.get(key)
            if index not in self.behaviour and isinstance(overlay, dict):
                if isinstance(overlay.get("text"), str):
                    self._role(index, frame["time"], overlay["text"])

    def _role(self, index: int, time: float, role: str) -> None:
        if self._roles[index] != role:
            self._roles[index] = role
            self.out.setdefault("roles", []).append([index, time, role])

    def _links(self, team: int, names: Iterable[Name]) -> None:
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


def load(path: str | os.PathLike[str], docs: dict[str, DocSite] | None = None) -> PageData:
    """A whole log read into page data (``take()`` it as one chunk); raises
    :class:`LogError` naming the file and line of the first damaged record."""
    data = PageData(str(path), docs)
    for number, record, line in _with_lines(log_lines(path), str(path)):
        data.add(number, record, line)
    return data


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
