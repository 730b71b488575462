"""The match log: JSON lines, one record a line, written in a fixed order so that the same
seed and controllers give the same bytes. The format is documented in ``docs/match_log.md``.

Records (``"type"`` tells which):

- ``header`` (first line): ``format`` ("sim2d-match-log"), ``version``, ``seed``, ``config``
  (the whole :class:`~sim2d.config.MatchConfig` as nested mappings), ``robots`` (keys such as
  "red1" in body order), ``controllers`` (class name per robot key), ``scripted`` (class and
  settings of the controllers from :mod:`sim2d.scripted`, so ``replay --verify`` can rebuild
  them).
- ``frame``: ``tick``, ``time`` (s), ``state``, ``half``, ``score`` ([first team, second team]),
  ``ball`` ([x, y]), ``robots`` (per robot in header order: [x, y, theta, head pan,
  penalized 0/1]) and, when a controller drew something, ``overlays`` (robot key -> overlay).
  Frames are written at ``timing.log_rate_hz``; lengths are rounded to 1 mm, angles to 1 mrad.
- ``event``: ``tick``, ``time``, ``kind`` (state, goal, ball_out, ball_stuck, kick, penalty,
  unpenalized, placed, half_end, controller_error, radio) and the fields of that kind.
- ``record``: ``tick``, ``time``, ``robot`` and ``data``: a controller's own record
  (``Command.record``), passed through unchanged; sim2d does not know what it means.
- ``end`` (last line): ``tick``, ``time``, ``score`` (mapping team -> goals).

A log is streamed to its file as it is written; a name ending in ``.gz`` is gzip-compressed
(without name or time in the gzip header, so the bytes stay deterministic). Reading accepts
plain and gzip logs alike and refuses anything that is not a regular file.
"""

from __future__ import annotations

import gzip
import hashlib
import io
import json
import os
import stat
import zlib
from collections.abc import Iterable, Iterator
from dataclasses import dataclass, field
from pathlib import Path
from typing import IO, Any

FORMAT = "sim2d-match-log"
VERSION = 2
READABLE_VERSIONS = (1, 2)  # version 1: the same without record lines
SUFFIXES = (".jsonl", ".jsonl.gz")
MAX_LINE_BYTES = 16 * 2**20  # one line of a log (a frame is about 400 bytes)
MAX_LOG_BYTES = 2**32  # the whole log, uncompressed
_GZIP_MAGIC = b"\x1f\x8b"


class LogError(ValueError):
    """A match log cannot be read or written; names the file and line."""


_ENCODER = json.JSONEncoder(separators=(",", ":"), allow_nan=False)


def dumps(record: dict[str, Any]) -> str:
    """One record as one compact line (a shared encoder: much cheaper than json.dumps)."""
    return _ENCODER.encode(record)


def check_log_path(path: str | os.PathLike[str]) -> Path:
    """``path`` as a log name to write: it must end in .jsonl or .jsonl.gz (LogError)."""
    p = Path(path)
    if not p.name.endswith(SUFFIXES) or p.name in SUFFIXES:
        raise LogError(f"{p}: a match log must end in .jsonl or .jsonl.gz")
    return p


class MatchLog:
    """The lines of a match log, written as they come.

    ``MatchLog(path)`` streams them into ``path`` (gzip when it ends in ``.gz``);
    ``MatchLog()`` keeps them in memory (short matches, tests). Either way the log keeps a
    running SHA-256 of its text. The ``end`` line is held back until :meth:`close` (or
    :meth:`text`), so a match that plays on after :meth:`set_end` simply replaces it.
    """

    def __init__(self, path: str | os.PathLike[str] | None = None) -> None:
        self.path = None if path is None else check_log_path(path)
        self._hash = hashlib.sha256()
        self._end: str | None = None
        self.count = 0  # lines written, the end line not counted
        self._memory: io.StringIO | None = None
        self._raw: IO[bytes] | None = None
        self._out: IO[str]
        if self.path is None:
            self._memory = self._out = io.StringIO()
            return
        try:
            self._raw = open(self.path, "wb")  # noqa: SIM115 - closed by close()
        except OSError as exc:
            raise LogError(f"{self.path}: cannot write the match log ({exc.strerror})") from None
        binary: IO[bytes] | gzip.GzipFile = self._raw
        if self.path.name.endswith(".gz"):
            binary = gzip.GzipFile(filename="", mode="wb", fileobj=self._raw, mtime=0)
        self._out = io.TextIOWrapper(binary, encoding="utf-8", newline="\n")

    def add(self, record: dict[str, Any]) -> None:
        self.add_line(dumps(record))

    def add_line(self, line: str) -> None:
        """One line (without its newline), already JSON."""
        line += "\n"
        self._out.write(line)
        self._hash.update(line.encode())
        self.count += 1

    def set_end(self, record: dict[str, Any]) -> None:
        """The closing line, written by :meth:`close`; a later call replaces it."""
        self._end = dumps(record) + "\n"

    def clear_end(self) -> None:
        self._end = None

    @property
    def has_end(self) -> bool:
        return self._end is not None

    def sha256(self) -> str:
        """The hash of the log's text so far, the end line included."""
        h = self._hash.copy()
        if self._end is not None:
            h.update(self._end.encode())
        return h.hexdigest()

    def text(self) -> str:
        """The whole text of an in-memory log."""
        if self._memory is None:
            raise LogError(f"{self.path}: the log was streamed to its file; read it from there")
        return self._memory.getvalue() + (self._end or "")

    def write(self, path: str | os.PathLike[str]) -> None:
        """Copy an in-memory log into a file (gzip when the name ends in .gz)."""
        out = MatchLog(path)
        out._out.write(self.text())
        out.close()

    def flush(self) -> None:
        """Hand what was written to the operating system (for readers following the file)."""
        self._out.flush()

    def close(self) -> None:
        """Write the end line (when set) and close the file; idempotent."""
        if self._memory is not None or self._out.closed:
            return
        try:
            if self._end is not None:
                self._out.write(self._end)
            self._out.close()
            if self._raw is not None:
                self._raw.close()
        except OSError as exc:
            raise LogError(f"{self.path}: cannot write the match log ({exc.strerror})") from None

    def discard(self) -> None:
        """Close and delete a file log (a match that could not be played)."""
        if self.path is None:
            return
        try:
            self._out.close()
            if self._raw is not None:
                self._raw.close()
        except OSError:
            pass
        self.path.unlink(missing_ok=True)


@dataclass
class LoggedMatch:
    """A match log read back: header, frames and events (and, when asked, the controllers'
    records) in log order."""

    header: dict[str, Any]
    frames: list[dict[str, Any]] = field(default_factory=list)
    events: list[dict[str, Any]] = field(default_factory=list)
    end: dict[str, Any] | None = None
    records: list[dict[str, Any]] = field(default_factory=list)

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


def read_log(source: str | os.PathLike[str], records: bool = False) -> LoggedMatch:
    """Read a match log file (plain or gzip); ``records`` keeps the controllers' records.

    A damaged line is reported with its file and line number (:class:`LogError`)."""
    return _collect(iter_log(source), records)


def parse_log(text: str, name: str = "<log>", records: bool = False) -> LoggedMatch:
    """Read a match log from its text (an in-memory :class:`MatchLog`)."""
    lines = enumerate(io.StringIO(text), start=1)
    return _collect(check_records(lines, name), records)


def iter_log(source: str | os.PathLike[str]) -> Iterator[tuple[int, dict[str, Any]]]:
    """The checked records of a log file, one at a time with their line numbers, the header
    first: for readers that must not hold a whole log."""
    return check_records(log_lines(source), str(source))


def log_lines(source: str | os.PathLike[str]) -> Iterator[tuple[int, str]]:
    """The text lines of a log file (plain or gzip) with their numbers; refuses what is not a
    regular file, lines over :data:`MAX_LINE_BYTES`, bytes that are not UTF-8."""
    path = Path(source)
    try:
        info = os.stat(path)
    except OSError as exc:
        raise LogError(f"{path}: cannot read the match log ({exc.strerror})") from None
    if stat.S_ISDIR(info.st_mode):
        raise LogError(f"{path}: is a folder, not a match log")
    if not stat.S_ISREG(info.st_mode):
        raise LogError(f"{path}: not a regular file (a device or pipe), not a match log")
    try:
        raw = open(path, "rb")  # noqa: SIM115 - closed when the generator ends
    except OSError as exc:
        raise LogError(f"{path}: cannot read the match log ({exc.strerror})") from None
    return _lines(raw, str(path))


def _lines(raw: IO[bytes], name: str) -> Iterator[tuple[int, str]]:
    with raw:
        binary: IO[bytes] | gzip.GzipFile = raw
        if raw.read(2) == _GZIP_MAGIC:
            raw.seek(0)
            binary = gzip.GzipFile(fileobj=raw, mode="rb")
        else:
            raw.seek(0)
        number = total = 0
        while True:
            try:
                line = binary.readline(MAX_LINE_BYTES + 1)
            except (OSError, EOFError, zlib.error) as exc:
                raise LogError(f"{name}:{number + 1}: damaged gzip data ({exc})") from None
            if not line:
                return
            number += 1
            total += len(line)
            if len(line) > MAX_LINE_BYTES:
                raise LogError(f"{name}:{number}: line longer than {MAX_LINE_BYTES} bytes")
            if total > MAX_LOG_BYTES:
                raise LogError(f"{name}:{number}: the log is longer than {MAX_LOG_BYTES} bytes")
            try:
                text = line.decode("utf-8")
            except UnicodeDecodeError as exc:
                raise LogError(f"{name}:{number}:{exc.start + 1}: not UTF-8 text") from None
            yield number, text


def _no_constant(name: str) -> Any:
    raise ValueError(f"{name} is not a number in JSON")


# One decoder for every line: json.loads with an option builds a new decoder each call.
_DECODE = json.JSONDecoder(parse_constant=_no_constant).decode


def check_records(
    lines: Iterable[tuple[int, str]], name: str
) -> Iterator[tuple[int, dict[str, Any]]]:
    """Each line parsed and checked: the header first, then frames, events, records, end."""
    robots: list[str] | None = None
    for number, line in lines:
        if not line.strip():
            continue
        where = f"{name}:{number}"
        try:
            record = _DECODE(line)
        except json.JSONDecodeError as exc:
            raise LogError(f"{where}:{exc.colno}: not JSON ({exc.msg})") from None
        except ValueError as exc:
            raise LogError(f"{where}: not JSON ({exc})") from None
        except RecursionError:
            raise LogError(f"{where}: JSON nested too deeply") from None
        kind = record.get("type") if isinstance(record, dict) else None
        if robots is None:
            if kind != "header" or record.get("format") != FORMAT:
                raise LogError(f"{where}: expected a {FORMAT} header line")
            if record.get("version") not in READABLE_VERSIONS:
                raise LogError(f"{where}: unsupported log version {record.get('version')!r}")
            _check_header(record, where)
            robots = record["robots"]
        elif kind == "frame":
            _check_frame(record, len(robots), where)
        elif kind == "event":
            if not _whole(record.get("tick")) or not isinstance(record.get("kind"), str):
                raise LogError(f"{where}: an event needs an integer tick and a kind")
        elif kind == "record":
            if not _whole(record.get("tick")) or not _number(record.get("time")):
                raise LogError(f"{where}: a record needs an integer tick and a time")
            if record.get("robot") not in robots:
                raise LogError(f"{where}: record.robot must be one of the header's robots")
            if not isinstance(record.get("data"), dict):
                raise LogError(f"{where}: record.data must be a mapping")
        elif kind == "end":
            if not _whole(record.get("tick")) or not isinstance(record.get("score"), dict):
                raise LogError(f"{where}: the end line needs an integer tick and a score")
        else:
            raise LogError(f"{where}: unknown record type {kind!r}")
        yield number, record
    if robots is None:
        raise LogError(f"{name}: empty match log")


def _collect(records: Iterable[tuple[int, dict[str, Any]]], keep: bool) -> LoggedMatch:
    match: LoggedMatch | None = None
    for _, record in records:
        kind = record["type"]
        if match is None:
            match = LoggedMatch(record)
        elif kind == "frame":
            match.frames.append(record)
        elif kind == "event":
            match.events.append(record)
        elif kind == "record":
            if keep:
                match.records.append(record)
        elif kind == "end":
            match.end = record
    assert match is not None  # check_records raises on an empty log
    return match


def _number(value: Any) -> bool:
    return isinstance(value, int | float) and not isinstance(value, bool)


_NUMBER_TYPES = frozenset((int, float))  # the exact types JSON numbers decode to (not bool)


def all_numbers(values: list[Any]) -> bool:
    """Every one of the decoded JSON ``values`` a number (a set of types: quick on frame rows)."""
    return _NUMBER_TYPES.issuperset(map(type, values))


def _whole(value: Any) -> bool:
    return isinstance(value, int) and not isinstance(value, bool)


def _check_header(record: dict[str, Any], where: str) -> None:
    robots = record.get("robots")
    if not isinstance(robots, list) or not all(isinstance(r, str) for r in robots):
        raise LogError(f"{where}: header.robots must be a list of robot keys")
    if len(set(robots)) != len(robots):
        raise LogError(f"{where}: header.robots names a robot twice")
    if not isinstance(record.get("config"), dict) or not _whole(record.get("seed")):
        raise LogError(f"{where}: the header needs a config mapping and an integer seed")
    controllers = record.get("controllers", {})
    if not isinstance(controllers, dict) or not all(
        key in robots and (value is None or isinstance(value, str))
        for key, value in controllers.items()
    ):
        raise LogError(f"{where}: header.controllers must map robot keys to class names")
    names = record.get("team_names", {})
    if not isinstance(names, dict) or not all(isinstance(v, str) for v in names.values()):
        raise LogError(f"{where}: header.team_names must map team colours to names")
    scripted = record.get("scripted", {})
    if not isinstance(scripted, dict) or not all(
        key in robots and isinstance(value, dict) for key, value in scripted.items()
    ):
        raise LogError(f"{where}: header.scripted must map robot keys to settings")


def _check_frame(record: dict[str, Any], robots: int, where: str) -> None:
    """Frames are read by the renderer: check the fields it relies on."""
    if not _whole(record.get("tick")) or not _number(record.get("time")):
        raise LogError(f"{where}: frame.tick and frame.time must be numbers")
    if not isinstance(record.get("state"), str) or not _whole(record.get("half")):
        raise LogError(f"{where}: frame.state must be a name and frame.half a whole number")
    score = record.get("score")
    if not isinstance(score, list) or len(score) != 2 or not all_numbers(score):
        raise LogError(f"{where}: frame.score must be two numbers")
    ball = record.get("ball")
    if not isinstance(ball, list) or len(ball) != 2 or not all_numbers(ball):
        raise LogError(f"{where}: frame.ball must be [x, y]")
    rows = record.get("robots")
    if not isinstance(rows, list) or len(rows) != robots:
        raise LogError(f"{where}: frame.robots must list the {robots} robots of the header")
    for i, row in enumerate(rows):
        if not isinstance(row, list) or len(row) != 5 or not all_numbers(row):
            raise LogError(f"{where}: frame.robots[{i}] must be [x, y, theta, pan, penalized]")
    if "overlays" in record and not isinstance(record["overlays"], dict):
        raise LogError(f"{where}: frame.overlays must be a mapping")
