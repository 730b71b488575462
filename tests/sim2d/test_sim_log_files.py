"""Match log files: streamed while playing, gzip alike, and damaged files refused in one line."""

from __future__ import annotations

import gzip
import json
import os
import zlib
from pathlib import Path

import pytest

from sim2d.__main__ import main
from sim2d.controller import Command
from sim2d.log import LogError, MatchLog, parse_log, read_log
from sim2d.match import Match


def test_the_log_is_on_disk_while_the_match_is_played(sim, tmp_path) -> None:
    path = tmp_path / "m.jsonl"
    match = Match(sim.config(), seed=1, log=MatchLog(path))
    match.run(1.0)
    match.log.flush()
    lines = path.read_text().splitlines()
    assert json.loads(lines[0])["type"] == "header" and len(lines) > 5
    assert all(json.loads(line)["type"] != "end" for line in lines)  # not finished yet
    match.close()
    assert json.loads(path.read_text().splitlines()[-1])["type"] == "end"


def test_a_gzip_log_can_be_followed_second_by_second_while_it_is_written(sim, tmp_path) -> None:
    path = tmp_path / "m.jsonl.gz"
    match = Match(sim.config(), seed=1, log=MatchLog(path))
    match.run(2.0)  # no flush by hand: the match flushes once a simulated second
    following = zlib.decompressobj(16 + zlib.MAX_WBITS)  # a reader of the unfinished stream
    lines = following.decompress(path.read_bytes()).decode().splitlines()
    frames = [json.loads(line) for line in lines if '"type":"frame"' in line]
    assert json.loads(lines[0])["type"] == "header"
    assert frames and frames[-1]["time"] >= 1.0
    match.close()


def test_a_file_log_has_the_same_text_and_hash_as_one_in_memory(sim, tmp_path) -> None:
    memory = Match(sim.config(), seed=5).run(1.0).log
    path = tmp_path / "m.jsonl.gz"
    match = Match(sim.config(), seed=5, log=MatchLog(path))
    streamed = match.run(1.0).log
    match.close()
    assert gzip.decompress(path.read_bytes()).decode() == memory.text()
    assert streamed.sha256() == memory.sha256()
    assert read_log(path).frames == parse_log(memory.text()).frames


def test_gzip_logs_replay_and_verify_from_the_command_line(tmp_path, capsys) -> None:
    log = tmp_path / "m.jsonl.gz"
    assert main(["--seed", "4", "--duration", "2", "--log", str(log)]) == 0
    assert log.read_bytes()[:2] == b"\x1f\x8b"
    capsys.readouterr()
    assert main(["replay", str(log), "--verify"]) == 0
    assert "replays identically" in capsys.readouterr().out


def test_a_log_name_must_say_what_it_is(tmp_path) -> None:
    with pytest.raises(LogError, match=r"must end in \.jsonl or \.jsonl\.gz"):
        MatchLog(tmp_path / "m.txt")
    with pytest.raises(LogError, match="cannot write"):
        MatchLog(tmp_path / "no" / "such" / "m.jsonl")


class Recording:
    """A controller that keeps a record of its own in the log."""

    def __init__(self, record: dict) -> None:
        self.record = record

    def step(self, observation) -> Command:
        return Command(record={**self.record, "tick": observation.tick})


def test_controller_records_pass_through_unchanged(sim) -> None:
    data = {"kind": "note", "nested": {"values": [1.23456789, True, None, "text"]}}
    result = Match(sim.config(), seed=2, controllers={"red2": Recording(data)}).run(0.5)
    records = read_log_text(result.log.text()).records
    assert records and all(r["robot"] == "red2" for r in records)
    assert [r["data"] for r in records[:2]] == [{**data, "tick": 0}, {**data, "tick": 1}]
    assert records[1]["tick"] == 1


def test_a_record_that_is_not_json_is_reported_and_left_out(sim) -> None:
    result = Match(sim.config(), seed=2, controllers={"blue3": Recording({"x": float("nan")})})
    played = result.run(0.3)
    assert played.controller_errors["blue3"] > 0
    assert not read_log_text(played.log.text()).records
    errors = [e for e in played.events if e["kind"] == "controller_error"]
    assert "record:" in errors[0]["error"]


def read_log_text(text: str):
    return parse_log(text, records=True)


@pytest.fixture()
def good_log(tmp_path) -> Path:
    log = tmp_path / "good.jsonl"
    assert main(["--seed", "1", "--duration", "1", "--log", str(log)]) == 0
    return log


def damaged(tmp_path: Path, good: Path, line: int, text: bytes) -> Path:
    lines = good.read_bytes().splitlines(keepends=True)
    lines[line - 1] = text
    path = tmp_path / "damaged.jsonl"
    path.write_bytes(b"".join(lines))
    return path


def header_with(good: Path, **changes: object) -> bytes:
    header = json.loads(good.read_text().splitlines()[0])
    header.update(changes)
    return json.dumps(header).encode() + b"\n"


@pytest.mark.parametrize(
    ("line", "make", "message"),
    [
        (3, lambda g: b'{"type":"frame","ball":"\xe9t\xe9"}\n', ":3:25: not UTF-8 text"),
        (4, lambda g: b"[" * 100_000 + b"]" * 100_000 + b"\n", ":4: JSON nested too deeply"),
        (5, lambda g: b'{"type":"event","tick":NaN,"kind":"x"}\n', ":5: not JSON (NaN is not"),
        (1, lambda g: header_with(g, controllers=["ChaseBall"]), ":1: header.controllers must"),
        (1, lambda g: header_with(g, scripted=[1]), ":1: header.scripted must"),
        (
            6,
            lambda g: b'{"type":"record","tick":3,"time":0.1,"robot":"x","data":{}}\n',
            ":6: record.robot",
        ),
    ],
)
def test_damaged_logs_give_one_line_naming_file_and_line(
    tmp_path, capsys, good_log, line, make, message
) -> None:
    capsys.readouterr()
    path = damaged(tmp_path, good_log, line, make(good_log))
    assert main(["replay", str(path), "--verify"]) == 2
    err = capsys.readouterr().err
    assert err.startswith(f"error: {path}{message}") and err.count("\n") == 1


def test_a_line_too_long_is_refused_before_it_is_read_whole(
    tmp_path, good_log, monkeypatch
) -> None:
    from sim2d import log as log_module

    long = b'{"type":"event","tick":1,"kind":"' + b"x" * 50_000 + b'"}\n'
    path = damaged(tmp_path, good_log, 2, long)
    monkeypatch.setattr(log_module, "MAX_LINE_BYTES", 20_000)
    with pytest.raises(LogError, match=r"damaged.jsonl:2: line longer than 20000 bytes"):
        read_log(path)


def test_devices_pipes_and_folders_are_not_logs(tmp_path, capsys) -> None:
    fifo = tmp_path / "pipe.jsonl"
    os.mkfifo(fifo)  # reading it would wait for a writer forever
    for path, message in (
        ("/dev/zero", "not a regular file"),
        (str(fifo), "not a regular file"),
        (str(tmp_path), "is a folder"),
        (str(tmp_path / "missing.jsonl"), "cannot read the match log"),
    ):
        assert main(["replay", path]) == 2
        err = capsys.readouterr().err
        assert err == f"error: {path}: {err.split(': ', 2)[2]}" and message in err
        assert err.count("\n") == 1


def test_a_truncated_gzip_log_names_the_line_it_stopped_at(tmp_path, capsys, good_log) -> None:
    packed = gzip.compress(good_log.read_bytes(), mtime=0)
    path = tmp_path / "cut.jsonl.gz"
    path.write_bytes(packed[: len(packed) // 2])
    assert main(["replay", str(path)]) == 2
    err = capsys.readouterr().err
    assert f"error: {path}:" in err and "damaged gzip data" in err and err.count("\n") == 1
