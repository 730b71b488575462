"""Coverage over the program: the compiler's leaves of each decision are the engine's leaves,
in the engine's order, and the report names what the tests missed."""

from __future__ import annotations

from pathlib import Path

from runtime.declarations import compile_behaviour
from runtime.engine import Engine
from runtime.graph import If, Statement
from runtime.replay import declared_host
from xabslc import compile_file
from xabslc.coverage import coverage, report, state_leaves

ROOT = Path(__file__).resolve().parents[2]
SOCCER = ROOT / "behaviors" / "soccer" / "agents.xabsl"


def _engine_leaves(node: Statement) -> list[str]:
    if isinstance(node, If):
        return _engine_leaves(node.then) + _engine_leaves(node.otherwise)
    return [node.state]


def test_the_compiler_numbers_decision_leaves_as_the_engine_does() -> None:
    program = compile_file(SOCCER).model
    assert program is not None
    code, _ = compile_behaviour(SOCCER)
    graph = Engine(code, declared_host(SOCCER)).graph
    for option in program.options.values():
        engine_option = next(o for o in graph.options if o.name == option.name)
        for state in option.states:
            engine_state = next(s for s in engine_option.states if s.name == state.name)
            leaves = [leaf.target for leaf in state_leaves(option, state)]
            assert engine_state.decision is not None
            assert leaves == _engine_leaves(engine_state.decision), (option.name, state.name)


def test_the_engine_reports_the_leaves_it_takes() -> None:
    code, _ = compile_behaviour(SOCCER)
    engine = Engine(code, declared_host(SOCCER))
    engine.explaining = True
    engine.set_input("game.state", "game_state.playing")
    engine.execute(0)
    # play_soccer's common decision has five leaves; wait_for_ready's own `goto play` is the 7th
    assert ("play_soccer", "wait_for_ready", 6) in engine.decisions


def test_the_report_lists_states_never_entered_and_branches_never_taken() -> None:
    program = compile_file(ROOT / "examples" / "hello" / "agents.xabsl").model
    assert program is not None
    observed = {
        "states": [["play", "search", 5], ["go_to_ball", "walking", 2]],
        "branches": [
            ["play", "search", 2, 4],
            ["play", "search", 1, 1],
            ["go_to_ball", "walking", 1, 2],
        ],
    }
    options = coverage(program, observed)
    text = report(options)
    play = next(o for o in options if o.name == "play")
    assert (play.states_entered, len(play.states)) == (1, 3)
    assert (play.branches_taken, play.branches) == (2, 8)
    assert "never entered: fetch, line_up" in text
    assert "never taken: search: goto line_up (common decision, line 6)" in text
    assert "never taken: walking: goto arrived (line 8)" in text
    assert text.splitlines()[-1].startswith("total")
