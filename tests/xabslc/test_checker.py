"""Semantic checks: every error names file, line and column, with a hint where one helps."""

from __future__ import annotations

import sys
from pathlib import Path

import pytest

from xabslc.model import Kind, SymbolKind

sys.path.insert(0, str(Path(__file__).parent))
from xabslc_cases import build, state_program, with_main  # noqa: E402


def errors(result) -> list[str]:
    return [d.message for d in result.errors]


def test_valid_program_gives_code_and_model(tmp_path: Path) -> None:
    result = build(tmp_path)
    assert result.ok and result.code is not None and result.code.endswith("\r\n")
    model = result.model
    assert model.title == "Test program"
    assert model.enumerations["color"].values == ["color.red", "color.green", "color.blue"]
    obstacle = next(s for s in model.symbols if s.name == "obstacle.at")
    assert obstacle.kind is SymbolKind.INPUT
    assert [p.name for p in obstacle.parameters] == ["obstacle.at.angle", "obstacle.at.near"]
    assert model.behaviors["walk"].parameters[2].type.enum == "color"
    main = model.options["main"]
    assert main.initial == "approach" and [s.name for s in main.states] == ["approach", "arrived"]
    assert main.parameters[0].name == "main.limit" and main.parameters[0].type.kind is Kind.DECIMAL
    assert model.agents[0].root == "main"


def test_misspelt_symbol_gets_did_you_mean(tmp_path: Path) -> None:
    result = with_main(tmp_path, state_program("head.pan = ball.distanse;"))
    (d,) = result.errors
    assert d.message == "no matching symbol `ball.distanse`"
    assert d.hint == "did you mean `ball.distance`?"
    assert (Path(d.file).name, d.line, d.column) == ("main.xabsl", 5, 18)
    text = d.render()
    assert "main.xabsl:5:18: error: no matching symbol `ball.distanse`" in text
    assert "^~~~~~~~~~~~~" in text


def test_all_semantic_errors_are_reported_in_one_run(tmp_path: Path) -> None:
    action = "head.pan = nope1; led.on = 1 + 2; walk(speeed = 1); stand(); nothing();"
    result = with_main(tmp_path, state_program(action))
    assert len(result.errors) == 4
    assert result.code is None


@pytest.mark.parametrize(
    ("action", "message", "hint"),
    [
        ("led.on = 1;", "wrong type: expected a boolean, found a decimal", None),
        ("size.wanted = color.seen;", "mismatching enumeration", None),
        ("size.wanted = red;", "no matching symbol `red`", "not of `size`"),
        ("ball.distance = 3;", "no matching symbol: no output", "is an input symbol"),
        ("walk(speed = 1, speed = 2);", "parameter `speed` is set more than once", None),
        ("walk(sped = 1);", "`walk` has no parameter `sped`", "did you mean `speed`?"),
        ("walk(careful = 1);", "wrong type: expected a boolean", None),
        ("led.on = ball.seen == ball.seen;", "type mismatch", None),
        ("led.on = !ball.distance;", "wrong type: expected a boolean", None),
        ("head.pan = ball.seen ? 1 : ball.seen;", "the branches differ in type", None),
        ("head.pan = @nothing;", "has no parameter `@nothing`", None),
        ("head.pan = state_time-100;", "no matching symbol `state_time`", "write a blank"),
        ("led.on = green == color.seen;", "no matching symbol `green`", "left of `==`"),
        ("head.pan = counter(x = 1);", "`counter` takes no arguments", None),
        ("led.on = (led.on ? color.seen : color.seen) == red;", "cannot be the left", "left"),
        ("led.on = red == color.seen;", "no matching symbol `red`", "left of `==`"),
    ],
)
def test_semantic_errors(tmp_path: Path, action: str, message: str, hint: str | None) -> None:
    result = with_main(tmp_path, state_program(action))
    assert not result.ok
    first = result.errors[0]
    assert message in first.message
    if hint:
        assert hint in (first.hint or "")


def test_states_goto_and_initial(tmp_path: Path) -> None:
    main = """option main {
  state a { decision { if (ball.seen) goto c; else stay; } action { } }
  state a { action { } }
}
"""
    messages = errors(with_main(tmp_path, main))
    assert "no state `c` in option `main`" in messages
    assert "state `a` is defined more than once" in messages
    assert "option `main` has no initial state" in messages


def test_ambiguous_option_and_behaviour(tmp_path: Path) -> None:
    walk = "option walk {\n  initial state w { action { } }\n}\n"
    agents = (
        'include "io.xabsl";\ninclude "moves.xabsl";\ninclude "main.xabsl";\n'
        'include "walk.xabsl";\nagent t("T", main);\n'
    )
    main = state_program("walk(speed = 1);")
    result = build(tmp_path, walk_xabsl=walk, agents_xabsl=agents, main_xabsl=main)
    (d,) = result.errors
    assert d.message.startswith("multiple matching symbols") and "walk option(" in d.hint
    ok = build(
        tmp_path,
        walk_xabsl=walk,
        agents_xabsl=agents,
        main_xabsl=state_program("walk behavior(speed = 1);"),
    )
    assert ok.ok


def test_unknown_root_option_and_include_problems(tmp_path: Path) -> None:
    agents = 'include "io.xabsl";\ninclude "io.xabsl";\ninclude "gone.xabsl";\n'
    agents += 'include "notes.txt";\nagent t("T", mian);\n'
    messages = errors(build(tmp_path, agents_xabsl=agents))
    assert "`io.xabsl` is included twice" in messages
    assert any(m.startswith("cannot read included file `gone.xabsl`") for m in messages)
    assert "included file `notes.txt` does not end in `.xabsl`" in messages


def test_unknown_root_option(tmp_path: Path) -> None:
    agents = 'include "io.xabsl";\ninclude "moves.xabsl";\ninclude "main.xabsl";\n'
    result = build(tmp_path, agents_xabsl=agents + 'agent t("T", mian);\n')
    (d,) = result.errors
    assert d.message == "no option `mian` for agent `t`" and d.hint == "did you mean `main`?"


def test_syntax_errors_in_two_files_are_both_reported(tmp_path: Path) -> None:
    result = build(
        tmp_path,
        main_xabsl=state_program("head.pan = 1 head.pan = 2;"),
        moves_xabsl='namespace moves("M") { behavior walk { bool target; } }\n',
    )
    files = sorted(Path(d.file).name for d in result.errors)
    assert files == ["main.xabsl", "moves.xabsl"]
    hints = " ".join(d.hint or "" for d in result.errors)
    assert "`target` is a keyword" in hints


def test_namespace_mixing_kinds(tmp_path: Path) -> None:
    moves = 'namespace moves("M") {\n  behavior stand {}\n  float input x;\n}\n'
    result = build(tmp_path, moves_xabsl=moves)
    assert any("mixes symbols and basic behaviours" in m for m in errors(result))


def test_chains_longer_than_the_engine_reads_are_too_deep(tmp_path: Path) -> None:
    long_sum = " + ".join(["counter"] * 3000)
    chain = "\n".join(f"else if (counter > {i}) goto s;" for i in range(2000))
    main = (
        "option main {\n  common decision { if (ball.seen) goto s; }\n  initial state s {\n"
        f"    decision {{ {chain} else stay; }}\n"
        f"    action {{ head.pan = {long_sum}; }}\n  }}\n}}\n"
    )
    result = with_main(tmp_path, main)
    assert [(d.line, "too deep" in d.message) for d in result.errors] == [(2, True), (2004, True)]


def test_absurdly_deep_expression_is_a_clean_error(tmp_path: Path) -> None:
    deep = "- " * 30000 + "1"
    result = with_main(tmp_path, state_program(f"head.pan = {deep};"))
    assert "too deep" in result.errors[0].message


def test_files_that_parse_are_checked_beside_a_syntax_error(tmp_path: Path) -> None:
    broken_moves = 'namespace moves("M") {\n  behavior walk { float speed }\n}\n'
    result = build(
        tmp_path,
        moves_xabsl=broken_moves,
        main_xabsl=state_program("led.on = 1; walk(speed = 1);"),
    )
    found = sorted((Path(d.file).name, d.message.split(":")[0]) for d in result.errors)
    # the syntax error, and the type error in main; not "no basic behaviour `walk`"
    assert found == [("main.xabsl", "wrong type"), ("moves.xabsl", "unexpected `}`")]
    assert result.model is None and result.code is None


def test_stay_inside_a_common_decision_is_an_error(tmp_path: Path) -> None:
    main = """option main {
  common decision { if (ball.seen) { if (led.on) stay; else goto b; } }
  initial state a { decision { else stay; } action { } }
  target state b { action { } }
}
"""
    (d,) = with_main(tmp_path, main).errors
    assert d.message == "`stay` is not possible in a common decision" and d.line == 2


def test_one_file_through_two_spellings_is_read_twice(tmp_path: Path) -> None:
    """Files are identified by the joined path text, as in the original (LANGUAGE.md 3)."""
    agents = (
        'include "io.xabsl";\ninclude "moves.xabsl";\ninclude "main.xabsl";\n'
        'include "sub/../io.xabsl";\nagent t("T", main);\n'
    )
    (tmp_path / "sub").mkdir()
    result = build(tmp_path, agents_xabsl=agents)
    assert any("defined more than once" in m for m in errors(result))
