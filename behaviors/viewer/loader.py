"""A match log turned into the viewer page's data: all at once, or chunk by chunk as it grows.

The page's data is a list of *chunks* (JSON objects). The first holds ``match`` (the source's
name, seed, robots, teams, rates and the field to draw); every chunk holds what the log added
since the previous one, in lists the page appends to its own (``append`` in ``viewer.js``):

- ``frames``: columns ``tick``, ``time``, ``state``, ``half``, ``score``, ``clock`` (playing
  seconds left in the half), ``ball`` ([x, y]), ``robots`` (per frame a flat list of
  ``[x, y, theta, pan, penalized]`` per robot) and ``estimates`` (per frame ``null`` or, per
  robot, ``[pose or null, ball or null]``: the controller's overlay);
- ``marks``: timeline marks ``[time, kind, text, robot index or -1]`` (game states, goals, kicks,
  ball out, penalties) and ``roles``: ``[robot index, time, role]`` when a robot's role changes;
- ``behaviour``: per robot index (a string key), that robot's behaviour records decoded into
  lists searched by cycle: ``tables`` (once: ``team``, ``agent``, ``inputs``, ``outputs``,
  ``coop``, ``branches``), ``trees`` (id -> nodes), ``cycles`` (columns ``tick``, ``time``,
  ``cycle``, ``tree``, ``times``, ``params``, ``branches``), ``transitions`` (``[cycle index,
  option, from, to, branch, activated, blocked or null]``), ``read`` / ``calls`` / ``coop``
  (``[cycle index, value]`` when it changed), ``inputs`` / ``outputs`` (symbol index -> list of
  ``[cycle index, value]`` changes);
- ``links``: ``[team index, "option" | "state" | "behavior", name, href]`` into the
  ``xabslc --doc`` sites (a state's name is ``option.state``);
- ``end`` (the end line) and ``error`` (one line naming file and line, when the log is damaged).

Object keys of the page data are always the loader's own (field names, indices): no text from
the log becomes a key. The behaviour records are those of ``docs/match_log.md`` (format
``xabsl-behaviour``); controllers' records of other kinds are skipped.
"""

from __future__ import annotations

import os
import zlib
from collections.abc import Iterable
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from behaviors.viewer.docs import DocSite
from sim2d.config import ConfigError, MatchConfig
from sim2d.log import LogError, check_records, iter_log

PAGE_FORMAT = 1  # the version of the page data (checked by viewer.js)
BEHAVIOUR_FORMAT = "xabsl-behaviour"
BEHAVIOUR_VERSIONS = (1,)
PLAYING = "PLAYING"
GZIP_MAGIC = b"\x1f\x8b"
_MARKED_EVENTS = ("state", "goal", "kick", "ball_out", "ball_stuck", "penalty", "unpenalized")

Chunk = dict[str, Any]
Json = Any


def _number(value: Any) -> bool:
    return isinstance(value, int | float) and not isinstance(value, bool)


def _whole(value: Any) -> bool:
    return isinstance(value, int) and not isinstance(value, bool)


def _point(value: Any, size: int) -> bool:
    return isinstance(value, list) and len(value) == size and all(_number(v) for v in value)


def _ints(value: Any) -> bool:
    return isinstance(value, list) and all(_whole(v) for v in value)


def _value(value: Any) -> bool:
    return _number(value) or isinstance(value, bool | str)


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
class RobotBehaviour:
    """One robot's behaviour records, decoded as they come (see the module's docstring)."""

    index: int
    where: str = ""
    tables: dict[str, Any] | None = None
    trees: dict[int, list[dict[str, Any]]] = field(default_factory=dict)
    cycles: int = 0
    role: str | None = None
    _read: list[int] | None = None
    _coop: Any = None
    out: Chunk = field(default_factory=dict)

    def take(self) -> Chunk:
        chunk, self.out = self.out, {}
        return chunk

    def _list(self, name: str) -> list[Any]:
        return self.out.setdefault(name, [])  # type: ignore[no-any-return]

    def _fail(self, message: str) -> LogError:
        return LogError(f"{self.where}: {message}")

    def add(self, data: dict[str, Any], where: str) -> list[tuple[str, str, str]]:
        """Decode one record; returns the (kind, option, state) names it brought, for links."""
        self.where = where
        kind = data.get("kind")
        if kind == "behaviour":
            return self._add_tables(data)
        if kind == "cycle":
            if self.tables is None:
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
        self.tables = {
            "team": str(data.get("team", "")),
            "agent": str(data.get("agent", "")),
            "inputs": data["inputs"],
            "outputs": data["outputs"],
            "coop": [
                {"option": c["option"], "state": c["state"], "kind": str(c.get("kind", ""))}
                for c in coop
            ],
            "branches": [
                {
                    "option": b["option"],
                    "state": b["state"],
                    "to": b["to"],
                    "file": b.get("file"),
                    "line": b.get("line", 0),
                    "common": bool(b.get("common", False)),
                    "path": b.get("path", []),
                }
                for b in branches
            ],
        }
        self.out["tables"] = self.tables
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
        clean, names = [], []
        for node in nodes:
            if not isinstance(node, dict) or not _whole(node.get("depth")):
                raise self._fail("a tree node needs a depth")
            params = node.get("params", [])
            if not isinstance(params, list) or not all(isinstance(p, str) for p in params):
                raise self._fail("tree node params must be a list of names")
            if isinstance(node.get("option"), str) and isinstance(node.get("state"), str):
                clean.append(
                    {
                        "depth": node["depth"],
                        "option": node["option"],
                        "state": node["state"],
                        "target": bool(node.get("target", False)),
                        "params": params,
                    }
                )
                names.append(("option", node["option"], node["state"]))
            elif isinstance(node.get("behavior"), str):
                clean.append(
                    {"depth": node["depth"], "behavior": node["behavior"], "params": params}
                )
                names.append(("behavior", node["behavior"], ""))
            else:
                raise self._fail("a tree node is an option with a state or a basic behaviour")
        tree_id: int = value["id"]
        self.trees[tree_id] = clean
        self.out.setdefault("trees", {})[str(tree_id)] = clean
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
        k = self.cycles
        self.cycles += 1
        cycles = self.out.setdefault(
            "cycles",
            {c: [] for c in ("tick", "time", "cycle", "tree", "times", "params", "branches")},
        )
        for column, value in (
            ("tick", data["_tick"]),
            ("time", data["_time"]),
            ("cycle", data.get("cycle", k + 1)),
            ("tree", tree_id),
            ("times", times),
            ("params", params),
            ("branches", branches),
        ):
            cycles[column].append(value)
        for t in data.get("transitions", []):
            if not (
                isinstance(t, dict)
                and all(isinstance(t.get(n), str) for n in ("option", "from", "to"))
                and _whole(t.get("branch", -1))
            ):
                raise self._fail("a transition needs option, from, to and a branch index")
            blocked = t.get("blocked")
            self._list("transitions").append(
                [k, t["option"], t["from"], t["to"], t.get("branch", -1), bool(t.get("activated")),
                 blocked if isinstance(blocked, str) else None]
            )  # fmt: skip
            names += [("option", t["option"], t["from"]), ("option", t["option"], t["to"])]
        if "read" in data:
            if not _ints(data["read"]):
                raise self._fail("cycle.read must be a list of input indices")
            self._read = data["read"]
            self._list("read").append([k, data["read"]])
        for name in ("inputs", "outputs"):
            if name in data:
                if not _symbol_values(data[name]):
                    raise self._fail(f"cycle.{name} must map symbol indices to values")
                column = self.out.setdefault(name, {})
                for index, value in data[name].items():
                    column.setdefault(index, []).append([k, value])
        if "calls" in data:
            if not isinstance(data["calls"], list):
                raise self._fail("cycle.calls must be a list of [input, arguments, value]")
            self._list("calls").append([k, data["calls"]])
        if "coop" in data:
            if not isinstance(data["coop"], dict):
                raise self._fail("cycle.coop must be an object")
            self._coop = data["coop"]
            self._list("coop").append([k, data["coop"]])
        return names

    def current_role(self) -> str:
        """The capacity states this robot's last message said it executes ("" when none)."""
        assert self.tables is not None
        sent = self._coop.get("sent") if isinstance(self._coop, dict) else None
        executing = sent.get("executing") if isinstance(sent, dict) else None
        if not isinstance(executing, list) or not _ints(executing):
            return ""
        coop = self.tables["coop"]
        return "+".join(coop[i]["state"] for i in executing if 0 <= i < len(coop))


class PageData:
    """Builds the page's chunks from checked log records (:func:`sim2d.log.check_records`)."""

    def __init__(self, name: str, docs: dict[str, DocSite] | None = None) -> None:
        self.name = name
        self.docs = docs or {}
        self.header: dict[str, Any] | None = None
        self.robots: list[str] = []
        self.teams: list[str] = []
        self.team_of: list[int] = []
        self.half_duration = 0.0
        self.behaviour: dict[int, RobotBehaviour] = {}
        self.linked: set[tuple[int, str, str]] = set()
        self._played = 0.0  # playing seconds of the current half (from the frames)
        self._last: tuple[float, str, int] | None = None  # time, state and half of the last frame
        self._roles: list[str | None] = []
        self.out: Chunk = {}

    def take(self) -> Chunk:
        """Everything added since the last call (the first chunk holds ``match``)."""
        chunk, self.out = self.out, {}
        behaviour = {str(i): b.take() for i, b in self.behaviour.items()}
        behaviour = {i: b for i, b in behaviour.items() if b}
        if behaviour:
            chunk["behaviour"] = behaviour
        return chunk

    def add(self, number: int, record: dict[str, Any]) -> None:
        where = f"{self.name}:{number}"
        kind = record["type"]
        if kind == "header":
            self._header(record, where)
        elif kind == "frame":
            self._frame(record)
        elif kind == "event":
            self._event(record)
        elif kind == "record":
            self._record(record, where)
        elif kind == "end":
            self.out["end"] = {"time": record.get("time"), "score": record["score"]}

    def _header(self, record: dict[str, Any], where: str) -> None:
        config = record["config"]
        try:
            rules = MatchConfig.from_dict({"rules": config.get("rules", {})}).rules
            timing = MatchConfig.from_dict({"timing": config.get("timing", {})}).timing
            drawn = _field(config.get("field", {}))
        except (ConfigError, TypeError) as exc:
            raise LogError(f"{where}: header.config: {exc}") from None
        self.header = record
        self.robots = list(record["robots"])
        self.teams = list(config.get("field", {}).get("team_colors", ["red", "blue"]))
        self.half_duration = rules.half_duration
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
            "robot": {
                "length": config.get("robot", {}).get("length", 0.3),
                "width": config.get("robot", {}).get("width", 0.18),
            },
            "field": drawn,
            "docs": sorted(self.docs),
        }

    def _columns(self) -> dict[str, list[Any]]:
        return self.out.setdefault(  # type: ignore[no-any-return]
            "frames",
            {
                c: []
                for c in (
                    "tick",
                    "time",
                    "state",
                    "half",
                    "score",
                    "clock",
                    "ball",
                    "robots",
                    "estimates",
                )
            },
        )

    def _frame(self, record: dict[str, Any]) -> None:
        time, state, half = record["time"], record["state"], record["half"]
        if self._last is not None:
            last_time, last_state, last_half = self._last
            if half != last_half:
                self._played = 0.0
            elif last_state == PLAYING:
                self._played += time - last_time
        self._last = (time, state, half)
        columns = self._columns()
        columns["tick"].append(record["tick"])
        columns["time"].append(time)
        columns["state"].append(state)
        columns["half"].append(half)
        columns["score"].append(record["score"])
        columns["clock"].append(round(max(0.0, self.half_duration - self._played), 2))
        columns["ball"].append(record["ball"])
        columns["robots"].append([v for row in record["robots"] for v in row])
        columns["estimates"].append(self._estimates(record.get("overlays")))

    def _estimates(self, overlays: Any) -> list[Any] | None:
        if not isinstance(overlays, dict):
            return None
        out: list[Any] = []
        for index, key in enumerate(self.robots):
            overlay = overlays.get(key)
            if not isinstance(overlay, dict):
                out.append(None)
                continue
            pose, ball = overlay.get("pose"), overlay.get("ball")
            out.append([pose if _point(pose, 3) else None, ball if _point(ball, 2) else None])
            text = overlay.get("text")
            if index not in self.behaviour and isinstance(text, str):
                self._role(index, record_time=self._last[0] if self._last else 0.0, role=text)
        return out

    def _role(self, index: int, record_time: float, role: str) -> None:
        if self._roles[index] != role:
            self._roles[index] = role
            self.out.setdefault("roles", []).append([index, record_time, role])

    def _event(self, record: dict[str, Any]) -> None:
        kind = record["kind"]
        if kind not in _MARKED_EVENTS:
            return
        time = record.get("time", 0.0)
        if not _number(time):
            return
        robot = record.get("robot")
        index = self.robots.index(robot) if robot in self.robots else -1
        self.out.setdefault("marks", []).append([time, kind, _event_text(record), index])

    def _record(self, record: dict[str, Any], where: str) -> None:
        data = record["data"]
        index = self.robots.index(record["robot"])
        behaviour = self.behaviour.get(index)
        if behaviour is None:
            if data.get("kind") != "behaviour":
                return  # another controller's records
            behaviour = self.behaviour[index] = RobotBehaviour(index)
        data = {**data, "_tick": record["tick"], "_time": record["time"]}
        names = behaviour.add(data, where)
        if data.get("kind") == "cycle":
            self._role(index, record["time"], behaviour.current_role())
        self._links(self.team_of[index], names)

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
    for number, record in iter_log(path):
        data.add(number, record)
    return data.take()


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
            records = check_records(lines, str(self.path))
            if known is not None:
                next(records)
            for number, record in records:
                self.data.add(number, record)
        except LogError as exc:
            self.error = str(exc)
            chunk = self.data.take()
            chunk["error"] = self.error
            return chunk
        return self.data.take()
