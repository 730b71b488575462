"""Behaviour in the match log: what the engines did, read back cycle by cycle and explained."""

from __future__ import annotations

import gzip
import json
import random
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import pytest

from behaviors.__main__ import main
from behaviors.explain import RobotBehaviour, behaviour_records
from behaviors.match import MatchSpec, run_match
from behaviors.recording import BehaviourRecorder, plain_value
from runtime import OptionEntry
from sim2d.log import read_log

QUICK = (("initial_duration", 0.5), ("ready_duration", 4.0), ("set_duration", 0.5))


def spec(**changes: Any) -> MatchSpec:
    fields: dict[str, Any] = dict(seed=2, duration=4.0, halves=1, rules=QUICK)
    fields.update(changes)
    return MatchSpec(**fields)


@dataclass
class Truth:
    """What each robot's engine did, cycle by cycle, from its own activation entries."""

    cycles: dict[str, list[dict[str, Any]]] = field(default_factory=dict)


@pytest.fixture(scope="module")
def played(tmp_path_factory: pytest.TempPathFactory) -> tuple[Path, Truth]:
    folder = tmp_path_factory.mktemp("behaviour-log")
    truth = Truth()
    blocked: dict[str, set[int]] = {}
    original = BehaviourRecorder.record

    def record(self: BehaviourRecorder, activation: Any, time: float, received: Any) -> Any:
        out = original(self, activation, time, received)
        robot = self.engine.graph.source
        branches = self.engine.branches
        nodes, moves = [], []
        before = blocked.get(robot, set())
        blocked[robot] = set()
        for e in activation.tree:
            name = e.option if isinstance(e, OptionEntry) else e.behavior
            state = e.state if isinstance(e, OptionEntry) else None
            times = [e.state_time, e.option_time] if isinstance(e, OptionEntry) else [e.time]
            params = {k: plain_value(v) for k, v in e.params.items()}
            nodes.append((e.depth, name, state, params, times))
            if isinstance(e, OptionEntry):
                branch = branches[e.branch]
                if branch.target != e.state:  # not allowed yet: logged once a run
                    blocked[robot].add(e.branch)
                    if e.branch in before:
                        continue
                if branch.state != e.state or branch.target != e.state:
                    moves.append((e.option, branch.state, e.state, e.branch))
        reads = {r.symbol: plain_value(r.value) for r in activation.reads}
        truth.cycles.setdefault(robot, []).append(
            {"time": round(time, 4), "nodes": nodes, "moves": moves, "reads": reads}
        )
        return out

    with pytest.MonkeyPatch.context() as patch:
        patch.setenv("XABSL_SOCCER_CACHE", str(folder / "cache"))
        patch.setattr(BehaviourRecorder, "record", record)
        log = folder / "m.jsonl"
        run_match(spec(log=str(log)))
    return log, truth


def folded(log: Path) -> dict[str, list[tuple[float, RobotBehaviour, list[Any]]]]:
    """Every robot's behaviour after each of its cycles, as a reader of the log sees it."""
    robots: dict[str, RobotBehaviour] = {}
    seen: dict[str, list[tuple[float, RobotBehaviour, list[Any]]]] = {}
    for robot, time, data, where in behaviour_records(str(log)):
        state = robots.setdefault(robot, RobotBehaviour(robot))
        before = len(state.transitions)
        state.apply(time, data, where)
        snapshot = RobotBehaviour(robot, state.tables, dict(state.trees))
        snapshot.tree, snapshot.times, snapshot.params = state.tree, state.times, state.params
        snapshot.read, snapshot.inputs = list(state.read), dict(state.inputs)
        seen.setdefault(robot, []).append((time, snapshot, list(state.transitions)[before:]))
    return seen


def test_every_cycle_of_every_robot_is_in_the_log_as_the_engine_ran_it(played) -> None:
    log, truth = played
    seen = folded(log)
    assert (
        set(seen) == set(truth.cycles) == {f"{t}{n}" for t in ("red", "blue") for n in (1, 2, 3, 4)}
    )
    compared = 0
    for robot, cycles in truth.cycles.items():
        assert len(seen[robot]) == len(cycles)
        for want, (time, state, moves) in zip(cycles, seen[robot], strict=True):
            assert time == want["time"]
            params = iter(state.params)
            times = iter(state.times)
            nodes = []
            for node in state.tree:
                name = node.get("option", node.get("behavior"))
                values = {p: next(params) for p in node["params"]}
                count = 2 if "option" in node else 1
                nodes.append(
                    (
                        node["depth"],
                        name,
                        node.get("state"),
                        values,
                        [next(times) for _ in range(count)],
                    )
                )
            assert nodes == want["nodes"], f"{robot} at {time} s"
            names = state.tables["inputs"]
            reads = {names[k]: state.inputs[k] for k in state.read}
            assert reads == want["reads"], f"{robot} at {time} s"
            table = state.tables["branches"]
            assert [(t.option, t.source, t.target, table.index(t.branch)) for t in moves] == want[
                "moves"
            ], f"{robot} at {time} s"
            compared += 1
    assert compared > 500
    assert any(c["moves"] for cycles in truth.cycles.values() for c in cycles)


def test_transitions_name_their_source_line_and_condition(played) -> None:
    log, _ = played
    states = folded(log)["red2"]
    moves = [t for _, _, changes in states for t in changes]
    to_ready = next(t for t in moves if t.option == "play_soccer" and t.target == "get_ready")
    assert to_ready.branch["file"] == "options/play_soccer.xabsl"
    source = (Path("behaviors/soccer") / to_ready.branch["file"]).read_text().splitlines()
    line = source[to_ready.branch["line"] - 1]
    assert "get_ready" in line  # the goto of this branch
    condition = [text for text, held, _ in to_ready.branch["path"] if held][-1]
    assert condition == "game.state == game_state.ready"


def test_explain_prints_the_tree_inputs_outputs_and_transitions(played, capsys) -> None:
    log, truth = played
    want = next(c for c in truth.cycles["red3"] if c["time"] >= 6.0)
    assert main(["explain", str(log), "--robot", "red3", "--time", str(want["time"])]) == 0
    out = capsys.readouterr().out
    assert out.startswith(f"red3 at {want['time']:.2f} s")
    for depth, name, state, _, _ in want["nodes"]:
        line = next(line for line in out.splitlines() if line.strip().startswith(name))
        assert line.startswith("  " * (depth + 1) + name)
        if state is not None:
            assert f"-> {state}" in line and "because" in line
    for symbol in want["reads"]:
        assert f"  {symbol} = " in out
    for section in (
        "input symbols read",
        "output symbols",
        "cooperative states",
        "last transitions",
    ):
        assert section in out


def test_find_lists_when_each_robot_entered_a_state(played, capsys) -> None:
    log, truth = played
    entered = {}
    for robot, cycles in truth.cycles.items():
        inside = False
        for c in cycles:
            now = any(n[1] == "play_soccer" and n[2] == "get_ready" for n in c["nodes"])
            if now and not inside:
                entered.setdefault(robot, []).append(c["time"])
            inside = now
    assert main(["explain", str(log), "--find", "play_soccer.get_ready"]) == 0
    out = capsys.readouterr().out
    assert out.startswith("robots entering play_soccer.get_ready:")
    for robot, times in entered.items():
        line = next(line for line in out.splitlines() if line.split()[0] == robot)
        assert ", ".join(f"{t:.1f}" for t in times) in line


def test_explain_refuses_what_it_cannot_answer_in_one_line(played, tmp_path, capsys) -> None:
    log, _ = played
    cases = [
        (["--robot", "green9", "--time", "3"], "no robot 'green9'"),
        (["--robot", "red3", "--time", "nan"], "--time"),
        (["--robot", "red3"], "needs --robot and --time"),
        (["--find", ".x"], "--find"),
    ]
    for args, fragment in cases:
        assert main(["explain", str(log), *args]) == 2
        err = capsys.readouterr().err
        assert fragment in err and len(err.strip().splitlines()) == 1
    lines = log.read_bytes().splitlines(keepends=True)
    number = next(i for i, line in enumerate(lines) if b'"type":"record"' in line and i > 40)
    broken = tmp_path / "broken.jsonl"
    broken.write_bytes(b"".join(lines[:number] + [b'{"type":"record","tick":\xff}\n']))
    assert main(["explain", str(broken), "--robot", "red1", "--time", "99"]) == 2
    err = capsys.readouterr().err
    assert err == f"error: {broken}:{number + 1}:25: not UTF-8 text\n"


def test_a_log_without_behaviour_says_so(tmp_path, capsys) -> None:
    log = tmp_path / "plain.jsonl"
    run_match(spec(duration=1.0, log=str(log), behaviour_log=False))
    assert not read_log(log, records=True).records
    assert main(["explain", str(log), "--robot", "red2", "--time", "3"]) == 2
    assert "--no-behaviour-log" in capsys.readouterr().err


def test_gzip_logs_hold_the_same_lines_byte_for_byte(tmp_path) -> None:
    plain, packed = tmp_path / "m.jsonl", tmp_path / "m.jsonl.gz"
    run_match(spec(duration=1.0, log=str(plain)))
    run_match(spec(duration=1.0, log=str(packed)))
    assert gzip.decompress(packed.read_bytes()) == plain.read_bytes()
    again = tmp_path / "again.jsonl.gz"
    run_match(spec(duration=1.0, log=str(again)))
    assert again.read_bytes() == packed.read_bytes()  # no name or time in the gzip header
    logged = read_log(packed, records=True)
    assert logged.end is not None and logged.records
    first = logged.records[0]["data"]
    assert first["behaviour"]["format"] == "xabsl-behaviour"
    assert json.loads(json.dumps(first)) == first


def test_tournament_log_dir_writes_one_log_per_match_with_behaviour(tmp_path, capsys) -> None:
    folder = tmp_path / "logs"
    folder.mkdir()
    args = ["tournament", "--matches", "2", "--jobs", "1", "--duration", "1", "--halves", "1"]
    assert main([*args, "--first-seed", "3", "--log-dir", str(folder)]) == 0
    logs = sorted(p.name for p in folder.iterdir())
    assert logs == ["seed3.jsonl.gz", "seed4.jsonl.gz"]
    assert read_log(folder / "seed4.jsonl.gz", records=True).records
    capsys.readouterr()
    assert main([*args, "--log-dir", str(tmp_path / "missing")]) == 2
    assert "--log-dir" in capsys.readouterr().err


HOSTILE = [-1, 10**9, "x\x1b[31m", [], {}, None, True, 1.5, "", [[1, 2, 3]], {"0": "\x00"}]


def mutate(data: Any, rng: random.Random) -> Any:
    """``data`` with one value somewhere inside replaced by a hostile one."""
    if isinstance(data, dict) and data and rng.random() < 0.8:
        key = rng.choice(sorted(data))
        return {**data, key: mutate(data[key], rng)}
    if isinstance(data, list) and data and rng.random() < 0.8:
        i = rng.randrange(len(data))
        return [*data[:i], mutate(data[i], rng), *data[i + 1 :]]
    return rng.choice(HOSTILE)


def test_hostile_behaviour_records_give_one_line_never_a_traceback(played, tmp_path, capsys):
    log, _ = played
    lines = log.read_text().splitlines()[:400]
    records = [i for i, line in enumerate(lines) if '"type":"record"' in line]
    rng = random.Random(16)
    statuses: list[int] = []
    for trial in range(30):
        changed = list(lines)
        i = rng.choice(records[:40] if trial % 2 else records)  # the tables, or any cycle
        record = json.loads(changed[i])
        record["data"] = mutate(record["data"], rng)
        changed[i] = json.dumps(record)
        path = tmp_path / f"hostile{trial}.jsonl"
        path.write_text("\n".join(changed) + "\n")
        for args in (["--robot", record["robot"], "--time", "99"], ["--find", "play_soccer"]):
            status = main(["explain", str(path), *args])
            out, err = capsys.readouterr()
            statuses.append(status)
            assert status in (0, 2)
            if status == 2:
                assert err.startswith("error: ") and err.count("\n") == 1
            assert "\x1b" not in out and "\x00" not in out
    assert statuses.count(2) >= 10  # most mutants are caught, some are harmless
