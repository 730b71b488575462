"""The explaining engine: which branch of each decision fired, and every input symbol read,
beside a trace that stays line for line the traced engine's."""

from __future__ import annotations

import json
import sys
from pathlib import Path

import pytest

from runtime import Engine, Host
from runtime.codegen import Branch
from runtime.replay import replay

sys.path.insert(0, str(Path(__file__).parent))
from conftest import conformance_cases  # noqa: E402
from runtime_cases import dat  # noqa: E402

# root, state a: if x > 10 goto b; else if flag goto c; else stay. b and c stay.
THREE_STATES = dat(
    "0", "0", "1", "root 0", "3", "a n", "b n", "c n", "a",
    "0", "0", "i > i x 0 v 10 t b i i flag 0 t c t a",
    "0", "0", "t b",
    "0", "0", "t c",
    "1", "main root",
)  # fmt: skip


def engine_with(x: list[float]) -> Engine:
    host = Host()
    host.input("x", float, lambda: x[0])
    host.input("flag", bool, False)
    return Engine(THREE_STATES, host)


def test_branches_list_every_leaf_depth_first_with_its_target() -> None:
    engine = engine_with([0.0])
    assert engine.branches == [
        Branch("root", "a", 0, "b", engine.branches[0].line),
        Branch("root", "a", 1, "c", engine.branches[1].line),
        Branch("root", "a", 2, "a", engine.branches[2].line),
        Branch("root", "b", 0, "b", engine.branches[3].line),
        Branch("root", "c", 0, "c", engine.branches[4].line),
    ]
    assert all(b.line > 0 for b in engine.branches)


def test_the_fired_branch_and_the_inputs_read_are_recorded() -> None:
    x = [5.0]
    engine = engine_with(x)
    engine.explaining = True
    first = engine.execute(0.0)
    assert first is not None
    entry = first.tree[0]
    assert (entry.state, entry.branch) == ("a", 2)  # neither condition held: stay in a
    assert [(r.symbol, r.value) for r in first.reads] == [("x", 5.0), ("flag", False)]
    engine.set_input("flag", True)
    second = engine.execute(100.0)
    assert second is not None and (second.tree[0].state, second.tree[0].branch) == ("c", 1)
    x[0] = 20.0
    third = engine.execute(200.0)  # in c now: c's own decision runs, reading nothing
    assert third is not None and (third.tree[0].state, third.tree[0].branch) == ("c", 4)
    assert third.reads == []


def test_x_over_ten_takes_the_first_branch_and_stops_reading() -> None:
    engine = engine_with([20.0])
    engine.explaining = True
    activation = engine.execute(0.0)
    assert activation is not None
    assert (activation.tree[0].state, activation.tree[0].branch) == ("b", 0)
    assert [r.symbol for r in activation.reads] == ["x"]  # && and else-if short-circuit


def test_tracing_alone_records_no_branch_and_untraced_nothing() -> None:
    engine = engine_with([20.0])
    assert engine.execute(0.0) is None
    engine.tracing = True
    activation = engine.execute(100.0)
    assert activation is not None and activation.tree[0].branch is None
    assert activation.reads == []


RUN_CASES = conformance_cases("run")


@pytest.mark.parametrize("case", RUN_CASES, ids=[c.name for c in RUN_CASES])
def test_explaining_engines_write_the_conformance_trace_unchanged(case: Path) -> None:
    traced_header, traced = replay(case)
    explained_header, explained = replay(case, explaining=True)
    assert explained_header == traced_header
    for plain, record in zip(traced, explained, strict=True):
        assert json.dumps(record.to_json()) == json.dumps(plain.to_json())
        engine_branches = None
        for entry in record.activation.tree:
            if hasattr(entry, "branch"):
                assert entry.branch is not None
                engine_branches = engine_branches or _branches(case)
                branch = engine_branches[entry.branch]
                assert branch.option == entry.option
                # the decision ran in the branch's state and went where the branch says,
                # unless a cooperative state was not allowed yet (then it stayed)
                assert entry.state in (branch.target, branch.state)


def _branches(case: Path) -> list[Branch]:
    from runtime.reader import read_file
    from runtime.replay import _host, load_declarations

    host, _ = _host(load_declarations(case / "agents.xabsl"), {})
    return Engine(read_file(case / "expected.dat"), host).branches
