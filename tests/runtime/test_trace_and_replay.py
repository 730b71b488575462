"""Activation trees, trace files and the replay command."""

from __future__ import annotations

import json
import sys
from pathlib import Path

import pytest
from conftest import CONFORMANCE, require_conformance

from runtime import Engine, Host, read_trace
from runtime.__main__ import main
from runtime.replay import first_difference, replay
from runtime.trace import TraceWriter, trace_header, write_trace

sys.path.insert(0, str(Path(__file__).parent))
from runtime_cases import dat  # noqa: E402

NESTED = dat(
    "0", "0", "2", "root 1 d root.p", "sub 1 b sub.on",
    "1", "a n", "a", "0", "2", "o sub", "1", "b sub.on", "v true", "a walk 1 d walk.v v 2",
    "t a",
    "1", "x n", "x", "1", "0", "t x",
    "1", "main root",
)  # fmt: skip


def _engine() -> Engine:
    host = Host()
    host.behavior("walk", lambda v: None, params={"v": float})
    engine = Engine(NESTED, host)
    engine.tracing = True
    return engine


def test_activation_tree_prints_indented():
    engine = _engine()
    engine.execute(0)
    activation = engine.execute(250)
    assert activation.pretty().splitlines() == [
        "root(root.p=0) -> a  state_time=250 option_time=250",
        "  sub(sub.on=true) -> x [target]  state_time=250 option_time=250",
        "  walk(walk.v=2)  (basic behaviour, 250 ms)",
    ]
    assert [b.behavior for b in activation.behaviors] == ["walk"]


def test_tracing_off_returns_nothing():
    engine = _engine()
    engine.tracing = False
    assert engine.execute(0) is None


def test_trace_file_is_read_back(tmp_path):
    require_conformance()
    case = CONFORMANCE / "run" / "06-parameters"
    header, records = replay(case)
    records = list(records)
    path = tmp_path / "trace.jsonl"
    write_trace(path, header, records)
    again_header, again = read_trace(path)
    assert again_header == header
    assert [r.to_json() for r in again] == [json.loads(json.dumps(r.to_json())) for r in records]


def test_replay_command_writes_the_case_format(tmp_path, capsys):
    require_conformance()
    case = CONFORMANCE / "run" / "11-capacity1-three-robots"
    out = tmp_path / "out.jsonl"
    assert main(["replay", str(case), "--trace", str(out), "--compare"]) == 0
    written = [json.loads(line) for line in out.read_text().splitlines()]
    golden = [json.loads(line) for line in (case / "trace.jsonl").read_text().splitlines()]
    assert all(first_difference(a, b) is None for a, b in zip(golden, written, strict=True))
    assert "trace matches" in capsys.readouterr().out


def test_replay_reports_the_first_difference(tmp_path, capsys):
    require_conformance()
    case = tmp_path / "case"
    case.mkdir()
    source = CONFORMANCE / "run" / "06-parameters"
    for file in source.iterdir():
        (case / file.name).write_bytes(file.read_bytes())
    lines = (case / "trace.jsonl").read_text().splitlines()
    lines[3] = lines[3].replace('"state": "quick"', '"state": "slow"', 1)
    (case / "trace.jsonl").write_text("\n".join(lines) + "\n")
    assert main(["replay", str(case), "--compare"]) == 1
    out = capsys.readouterr().out
    assert "tick 2, agent 1: tree[1].state: expected 'slow', got 'quick'" in out


def test_replay_of_a_missing_case_is_an_error_not_a_traceback(tmp_path, capsys):
    assert main(["replay", str(tmp_path / "nowhere"), "--compare"]) == 2
    assert "error:" in capsys.readouterr().err


@pytest.mark.parametrize("bad", ["{", '{"type": "tick"}', "[1]"])
def test_unreadable_trace_lines_name_the_line(tmp_path, bad):
    path = tmp_path / "t.jsonl"
    path.write_text('{"type": "header"}\n' + bad + "\n")
    with pytest.raises(ValueError, match=":2:"):
        read_trace(path)


def test_a_live_run_is_written_and_read_back(tmp_path):
    engine = _engine()
    path = tmp_path / "live.jsonl"
    with TraceWriter(path, trace_header("live", engine, 1, 0, [1])) as writer:
        for tick, now in enumerate((0, 100, 200)):
            engine.execute(now)
            writer.write(engine.tick_record(tick, now))
    header, records = read_trace(path)
    assert header["case"] == "live" and header["coop_states"] == []
    assert [r.time for r in records] == [0, 100, 200]
    assert records[2].activation.tree[1].option == "sub"
    assert records[2].activation.behaviors[0].time == 200


def test_replay_show_prints_the_trees(capsys):
    require_conformance()
    case = CONFORMANCE / "run" / "13-capacity-conflict-t0"
    assert main(["replay", str(case), "--show"]) == 0
    out = capsys.readouterr().out
    assert "tick 1 (t = 100 ms), robot 1:\n  root -> on" in out
    assert "contest -> shared  state_time=0 option_time=100" in out
