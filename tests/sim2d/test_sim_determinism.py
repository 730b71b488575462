"""Determinism and the match log: same seed, same bytes; the log reads back and replays."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from sim2d.config import ConfigError, MatchConfig, RadioConfig, RulesConfig
from sim2d.log import LogError, parse_log, read_log
from sim2d.match import Match, rerun
from sim2d.scripted import ChaseBall

CONFIG = MatchConfig(
    rules=RulesConfig(halves=1, half_duration=20.0, initial_duration=0.0, ready_duration=3.0),
    radio=RadioConfig(loss=0.3, latency_jitter=0.05),
)


def chasers() -> dict:
    return {
        f"{t}{n}": ChaseBall(talk=True, speak_every=15)
        for t in ("red", "blue")
        for n in (1, 2, 3, 4)
    }


@pytest.fixture(scope="module")
def played() -> str:
    return Match(CONFIG, seed=7, controllers=chasers()).run().log.text()


def test_same_seed_and_controllers_give_the_same_log(played: str) -> None:
    again = Match(CONFIG, seed=7, controllers=chasers()).run().log.text()
    assert again == played


def test_a_different_seed_gives_a_different_log(played: str) -> None:
    other = Match(CONFIG, seed=8, controllers=chasers()).run().log.text()
    assert other != played


def test_log_header_frames_events_and_end(played: str) -> None:
    logged = parse_log(played)
    assert logged.header["seed"] == 7
    assert MatchConfig.from_dict(logged.header["config"]) == CONFIG
    assert logged.robots == [f"{t}{n}" for t in ("red", "blue") for n in (1, 2, 3, 4)]
    assert logged.header["controllers"]["red1"] == "ChaseBall"
    ticks = [f["tick"] for f in logged.frames]
    assert ticks == sorted(ticks) and ticks[1] - ticks[0] == 3  # 10 Hz of 30 Hz ticks
    assert all(len(f["robots"]) == 8 and len(f["robots"][0]) == 5 for f in logged.frames)
    assert logged.end is not None and set(logged.end["score"]) == {"red", "blue"}
    assert [e["state"] for e in logged.events if e["kind"] == "state"][:3] == [
        "INITIAL",
        "READY",
        "SET",
    ]


def test_replay_goes_frame_by_frame_with_the_events_in_between(played: str) -> None:
    logged = parse_log(played)
    replayed = list(logged.replay())
    assert [r.frame for r in replayed] == logged.frames
    attached = [e for r in replayed for e in r.events]
    assert attached == [e for e in logged.events if e["tick"] <= logged.frames[-1]["tick"]]
    for r in replayed:
        assert all(e["tick"] <= r.frame["tick"] for e in r.events)


def test_a_written_log_replays_identically(played: str, tmp_path) -> None:
    path = tmp_path / "match.jsonl"
    path.write_text(played, encoding="utf-8")
    logged = read_log(path)
    assert rerun(logged, chasers()).log.text() == played


def test_damaged_log_is_reported_with_file_and_line(played: str, tmp_path) -> None:
    lines = played.splitlines()
    lines[3] = lines[3][:-5]
    path = tmp_path / "bad.jsonl"
    path.write_text("\n".join(lines), encoding="utf-8")
    with pytest.raises(LogError, match=r"bad.jsonl:4:\d+: not JSON"):
        read_log(path)
    with pytest.raises(LogError, match="header"):
        parse_log(json.dumps({"type": "frame"}))
    with pytest.raises(LogError, match="cannot read"):
        read_log(tmp_path / "missing.jsonl")


@pytest.mark.parametrize(
    ("change", "fragment"),
    [
        (lambda f: f.pop("robots"), "frame.robots must list the 8 robots"),
        (lambda f: f.update(ball="__import__('os')"), "frame.ball must be [x, y]"),
        (lambda f: f["robots"].__setitem__(2, [0, 0, "x", 0, 0]), "frame.robots[2]"),
        (lambda f: f.update(score=[1]), "frame.score must be two numbers"),
        (lambda f: f.update(overlays=[1, 2]), "frame.overlays must be a mapping"),
    ],
)
def test_hostile_frames_are_rejected_with_their_line(played: str, change, fragment: str) -> None:
    lines = played.splitlines()
    number = next(i for i, line in enumerate(lines) if '"type":"frame"' in line)
    frame = json.loads(lines[number])
    change(frame)
    lines[number] = json.dumps(frame)
    with pytest.raises(LogError) as info:
        parse_log("\n".join(lines), "evil.jsonl")
    assert f"evil.jsonl:{number + 1}:" in str(info.value)
    assert fragment in str(info.value)


def test_hostile_header_config_is_a_config_error(played: str) -> None:
    lines = played.splitlines()
    header = json.loads(lines[0])
    header["config"]["radio"]["loss"] = 7
    logged = parse_log("\n".join([json.dumps(header), *lines[1:]]))
    with pytest.raises(ConfigError, match="radio.loss"):
        rerun(logged, {})


def test_same_log_in_another_process_with_another_hash_seed(tmp_path) -> None:
    import os
    import subprocess
    import sys

    script = (
        "from sim2d.match import Match; from sim2d.scripted import ChaseBall;"
        "c={f'{t}{n}': ChaseBall(talk=True) for t in ('red','blue') for n in (1,2,3,4)};"
        "print(Match(seed=4, controllers=c).run(20.0).log.sha256())"
    )
    hashes = set()
    for hash_seed in ("1", "2"):
        env = {**os.environ, "PYTHONHASHSEED": hash_seed}
        root = Path(__file__).resolve().parents[2]
        out = subprocess.run(
            [sys.executable, "-c", script],
            env=env,
            cwd=root,
            capture_output=True,
            text=True,
            check=True,
        )
        hashes.add(out.stdout.strip())
    assert len(hashes) == 1


def test_playing_in_pieces_gives_the_same_log_as_in_one_go() -> None:
    whole = Match(CONFIG, seed=3, controllers=chasers()).run(6.0).log.text()
    match = Match(CONFIG, seed=3, controllers=chasers())
    match.run(2.5)
    match.result()
    assert match.run(3.5).log.text() == whole
