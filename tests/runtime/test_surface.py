"""The runtime's command line and entry points with careless or hostile input: one clean error."""

from __future__ import annotations

import json
import math
import os
import shutil
import sys
from pathlib import Path

import pytest
from conftest import CONFORMANCE, require_conformance

from runtime import Engine, Host
from runtime.__main__ import main
from runtime.coop import TeamMessage
from runtime.errors import ExecutionError, FileError, MessageError
from runtime.reader import read_code, read_file
from runtime.replay import ScenarioError, compare_case, replay

sys.path.insert(0, str(Path(__file__).parent))
from runtime_cases import dat, one_state  # noqa: E402

CASE = "11-capacity1-three-robots"


def _case(tmp_path: Path, name: str = "copied") -> Path:
    require_conformance()
    case = tmp_path / name
    shutil.copytree(CONFORMANCE / "run" / CASE, case)
    return case


def _error(capsys: pytest.CaptureFixture[str], argv: list[str]) -> str:
    assert main(argv) == 2
    err = capsys.readouterr().err.strip()
    assert err.startswith("error: ") and "\n" not in err and "Traceback" not in err
    return err


def test_replay_of_a_folder_that_does_not_exist(capsys: pytest.CaptureFixture[str]) -> None:
    assert "does not exist" in _error(capsys, ["replay", "/no/such/case"])


def test_replay_without_options_replays_and_says_so(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    case = _case(tmp_path)
    assert main(["replay", str(case)]) == 0
    assert "robot ticks replayed" in capsys.readouterr().out


def test_a_copied_case_compares_by_what_it_is(tmp_path: Path) -> None:
    assert compare_case(_case(tmp_path, "my copy")) == []


def test_a_truncated_trace_names_its_line(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    case = _case(tmp_path)
    trace = case / "trace.jsonl"
    trace.write_bytes(trace.read_bytes()[:700])
    assert f"{trace}:" in _error(capsys, ["replay", str(case), "--compare"])


@pytest.mark.parametrize(
    ("text", "message"),
    [
        ("[" * 100_000, "nests too deeply"),
        ('{"team_size": 1000000}', "team_size"),
        ('{"ticks": [{"time": 1e400}]}', "out of range"),
        ('{"ticks": [{"time": true}]}', "numeric"),
        ("\xff", "UTF-8"),
        ('{"team_size": 1,', "scenario.json:1:"),
    ],
)
def test_hostile_scenarios_are_refused(tmp_path: Path, text: str, message: str) -> None:
    case = _case(tmp_path)
    (case / "scenario.json").write_bytes(text.encode("latin-1"))
    with pytest.raises(ScenarioError, match=message):
        replay(case)


@pytest.mark.parametrize("target", ["/dev/zero", "fifo", "folder"])
def test_code_that_is_not_a_regular_file_is_not_read(tmp_path: Path, target: str) -> None:
    path = tmp_path / "code.dat"
    if target == "fifo":
        os.mkfifo(path)
    elif target == "folder":
        path.mkdir()
    else:
        path.symlink_to(target)
    with pytest.raises(FileError, match="not a regular file"):
        read_file(path)


def _engine() -> Engine:
    return Engine(one_state(0), Host())


@pytest.mark.parametrize("traced", [False, True])
@pytest.mark.parametrize("now", [math.nan, math.inf, -math.inf])
def test_non_finite_clocks_are_refused_traced_or_not(traced: bool, now: float) -> None:
    engine = _engine()
    engine.tracing = traced
    with pytest.raises(ExecutionError, match="finite"):
        engine.execute(now)


def _coop_engine() -> Engine:
    code = dat(
        "0", "0", "1", "root 0", "2", "a c 1", "b c 1", "a", "0", "0", "t a", "0", "0", "t b",
        "1", "main root",
    )  # fmt: skip
    return Engine(code, Host())


@pytest.mark.parametrize(
    ("message", "problem"),
    [
        (TeamMessage(priority="high"), "priority"),  # type: ignore[arg-type]
        (TeamMessage(priority=True), "priority"),
        (TeamMessage(executing=(0, 0)), "twice"),
        (TeamMessage(entering=(1, 0)), "ascending"),
        (TeamMessage(in_option=(5,)), "behaviour has 2"),
        (TeamMessage(executing=(True,)), "cooperative state True"),
    ],
)
def test_team_message_objects_are_checked_like_decoded_ones(
    message: TeamMessage, problem: str
) -> None:
    with pytest.raises(MessageError, match=problem):
        _coop_engine().execute(0, [message])


def test_a_valid_team_message_object_is_taken() -> None:
    engine = _coop_engine()
    engine.execute(0, [TeamMessage(executing=(0,), in_option=(0,), priority=2)])


def _many_states(count: int) -> str:
    names = [f"s{k}" for k in range(count)]
    body = [item for k in range(count) for item in ("0", "0", f"t s{(k + 1) % count}")]
    return dat(
        "0", "0", "1", "o 0", str(count), *[f"{n} n" for n in names], "s0", *body, "1", "a o"
    )


def test_an_option_with_thousands_of_states_runs() -> None:
    engine = Engine(_many_states(5000), Host())
    engine.tracing = True
    for now in range(3):
        engine.execute(now)
    assert engine.activation is not None
    assert engine.activation.tree[0].state == "s3"  # one transition a cycle


def test_many_options_and_agents_are_read() -> None:
    count = 20_000
    options = [f"o{k} 0" for k in range(count)]
    bodies = [item for _ in range(count) for item in ("1", "s n", "s", "0", "0", "t s")]
    agents = [f"a{k} o{k}" for k in range(count)]
    graph = read_code(dat("0", "0", str(count), *options, *bodies, str(count), *agents))
    assert len(graph.options) == len(graph.agents) == count


def test_trace_output_is_valid_json_for_a_replayed_case(tmp_path: Path) -> None:
    case = _case(tmp_path)
    out = tmp_path / "t.jsonl"
    assert main(["replay", str(case), "--trace", str(out)]) == 0
    assert all(isinstance(json.loads(line), dict) for line in out.read_text().splitlines())
