"""The match log: JSON lines, one record a line, written in a fixed order so that the same
seed and controllers give the same bytes.

Records (``"type"`` tells which):

- ``header`` (first line): ``format`` ("sim2d-match-log"), ``version``, ``seed``, ``config``
  (the whole :class:`~sim2d.config.MatchConfig` as nested mappings), ``robots`` (keys such as
  "red1" in body order), ``controllers`` (class name per robot key), ``scripted`` (class and
  settings of the controllers from :mod:`sim2d.scripted`, so ``replay --verify`` can rebuild
  them).
- ``frame``: ``tick``, ``time`` (s), ``state``, ``half``, ``score`` ([first team, second team]),
  ``ball`` ([x, y]), ``robots`` (per robot in header order: [x, y, theta, head pan,
  penalized 0/1]) and, when a controller drew something, ``overlays`` (robot key -> overlay).
  Frames are written at ``timing.log_rate_hz``; lengths are rounded to 0.1 mm, angles to 0.1 mrad.
- ``event``: ``tick``, ``time``, ``kind`` (state, goal, ball_out, ball_stuck, kick, penalty,
  unpenalized, placed, half_end, controller_error, radio) and the fields of that kind.
- ``end`` (last line): ``tick``, ``time``, ``score`` (mapping team -> goals).
"""

from __future__ import annotations

import gzip
import hashlib
import json
from collections.abc import Iterator
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

FORMAT = "sim2d-match-log"
VERSION = 1


class LogError(ValueError):
    """A match log cannot be read; names the file and line."""


_ENCODER = json.JSONEncoder(separators=(",", ":"), allow_nan=False)


def dumps(record: dict[str, Any]) -> str:
    """One record as one compact line (a shared encoder: much cheaper than json.dumps)."""
    return _ENCODER.encode(record)


class MatchLog:
    """Collects the lines of a match log in memory."""

    def __init__(self) -> None:
        self.lines: list[str] = []

    def add(self, record: dict[str, Any]) -> None:
        self.lines.append(dumps(record))

    def text(self) -> str:
        return "".join(line + "\n" for line in self.lines)

    def sha256(self) -> str:
        return hashlib.sha256(self.text().encode()).hexdigest()

    def write(self, path: str | Path) -> None:
        """Write the log; a name ending in ``.gz`` is gzip-compressed."""
        data = self.text().encode("utf-8")
        Path(path).write_bytes(gzip.compress(data, mtime=0) if str(path).endswith(".gz") else data)


@dataclass
class LoggedMatch:
    """A match log read back: header, frames and events in log order."""

    header: dict[str, Any]
    frames: list[dict[str, Any]] = field(default_factory=list)
    events: list[dict[str, Any]] = field(default_factory=list)
    end: dict[str, Any] | None = None

    @property
    def robots(self) -> list[str]:
        return list(self.header["robots"])

    def replay(self) -> Iterator[ReplayFrame]:
        """Frame by frame, each with the events that happened since the previous frame."""
        pending = iter(self.events)
        nxt = next(pending, None)
        for frame in self.frames:
            happened = []
            while nxt is not None and nxt["tick"] <= frame["tick"]:
                happened.append(nxt)
                nxt = next(pending, None)
            yield ReplayFrame(frame, happened)


@dataclass
class ReplayFrame:
    frame: dict[str, Any]
    events: list[dict[str, Any]]


def read_log(source: str | Path) -> LoggedMatch:
    """Read a match log file; a damaged line is reported with its file and line number."""
    path = Path(source)
    try:
        text = path.read_text(encoding="utf-8")
    except OSError as exc:
        raise LogError(f"{path}: cannot read the match log ({exc.strerror})") from None
    return parse_log(text, str(path))


def parse_log(text: str, name: str = "<log>") -> LoggedMatch:
    match: LoggedMatch | None = None
    for number, line in enumerate(text.splitlines(), start=1):
        if not line.strip():
            continue
        try:
            record = json.loads(line)
        except json.JSONDecodeError as exc:
            raise LogError(f"{name}:{number}:{exc.colno}: not JSON ({exc.msg})") from None
        kind = record.get("type") if isinstance(record, dict) else None
        if match is None:
            if kind != "header" or record.get("format") != FORMAT:
                raise LogError(f"{name}:{number}: expected a {FORMAT} header line")
            if record.get("version") != VERSION:
                raise LogError(
                    f"{name}:{number}: unsupported log version {record.get('version')!r}"
                )
            _check_header(record, f"{name}:{number}")
            match = LoggedMatch(record)
        elif kind == "frame":
            _check_frame(record, len(match.header["robots"]), f"{name}:{number}")
            match.frames.append(record)
        elif kind == "event":
            if not isinstance(record.get("tick"), int) or not isinstance(record.get("kind"), str):
                raise LogError(f"{name}:{number}: an event needs an integer tick and a kind")
            match.events.append(record)
        elif kind == "end":
            match.end = record
        else:
            raise LogError(f"{name}:{number}: unknown record type {kind!r}")
    if match is None:
        raise LogError(f"{name}: empty match log")
    return match


def _number(value: Any) -> bool:
    return isinstance(value, int | float) and not isinstance(value, bool)


def _check_header(record: dict[str, Any], where: str) -> None:
    robots = record.get("robots")
    if not isinstance(robots, list) or not all(isinstance(r, str) for r in robots):
        raise LogError(f"{where}: header.robots must be a list of robot keys")
    if not isinstance(record.get("config"), dict) or not isinstance(record.get("seed"), int):
        raise LogError(f"{where}: the header needs a config mapping and an integer seed")


def _check_frame(record: dict[str, Any], robots: int, where: str) -> None:
    """Frames are read by the renderer: check the fields it relies on."""
    if not isinstance(record.get("tick"), int) or not _number(record.get("time")):
        raise LogError(f"{where}: frame.tick and frame.time must be numbers")
    if not isinstance(record.get("state"), str) or not isinstance(record.get("half"), int):
        raise LogError(f"{where}: frame.state must be a name and frame.half a whole number")
    score = record.get("score")
    if not isinstance(score, list) or len(score) != 2 or not all(_number(v) for v in score):
        raise LogError(f"{where}: frame.score must be two numbers")
    ball = record.get("ball")
    if not isinstance(ball, list) or len(ball) != 2 or not all(_number(v) for v in ball):
        raise LogError(f"{where}: frame.ball must be [x, y]")
    rows = record.get("robots")
    if not isinstance(rows, list) or len(rows) != robots:
        raise LogError(f"{where}: frame.robots must list the {robots} robots of the header")
    for i, row in enumerate(rows):
        if not isinstance(row, list) or len(row) != 5 or not all(_number(v) for v in row):
            raise LogError(f"{where}: frame.robots[{i}] must be [x, y, theta, pan, penalized]")
    if "overlays" in record and not isinstance(record["overlays"], dict):
        raise LogError(f"{where}: frame.overlays must be a mapping")
