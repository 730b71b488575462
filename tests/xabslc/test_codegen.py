"""Intermediate code details and the readable text of checked expressions."""

from __future__ import annotations

import sys
from pathlib import Path

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from xabslc import model as m
from xabslc.numbers import float_text, literal_text, negated_text

sys.path.insert(0, str(Path(__file__).parent))
from xabslc_cases import state_program, with_main  # noqa: E402


@pytest.mark.parametrize(
    ("text", "printed"),
    [
        ("3.", "3"),
        ("2.50", "2.5"),
        ("0.00001", "1.0e-05"),
        ("100000000000000000000", "100000000000000000000"),
        ("1234567890123456.5", "1.23456789012346e+15"),
    ],
)
def test_literal_printing(text: str, printed: str) -> None:
    assert literal_text(text) == printed


def test_negation_folds_through_text() -> None:
    assert literal_text(negated_text("1234567890123456.5")) == "-1234567890123460"
    assert literal_text(negated_text(negated_text("5"))) == "5"
    assert literal_text(negated_text("0")) == "0"


def code_of(tmp_path: Path, expression: str) -> list[str]:
    result = with_main(tmp_path, state_program(f"head.pan = {expression};"))
    assert result.ok, [d.render() for d in result.errors]
    lines = result.code.split("\r\n")
    start = lines.index("d head.pan") + 1
    return lines[start : lines.index("t s")]


def test_unary_minus_of_a_symbol_is_a_subtraction(tmp_path: Path) -> None:
    assert code_of(tmp_path, "-counter * 2") == ["*", "-", "v 0", "o counter", "v 2"]
    assert code_of(tmp_path, "-(5)") == ["v -5"]
    assert code_of(tmp_path, "max.speed / 2 % 3") == ["%", "d", "c 300", "v 2", "v 3"]


def test_enum_inequality_and_ternary(tmp_path: Path) -> None:
    code = code_of(tmp_path, "color.seen != color.red ? 1 : obstacle.at(near = true)")
    assert code == [
        "q",
        "!",
        "c",
        "i color.seen",
        "0",
        "v color.red ",
        "v 1",
        "i obstacle.at",
        "1",
        "b obstacle.at.near",
        "v true",
    ]


def test_expressions_give_back_readable_text(tmp_path: Path) -> None:
    main = state_program(
        "led.on = !(ball.seen || led.on) && (ball.distance + 1) * 2 < -max.speed - -3;"
        " head.pan = ball.seen ? (led.on ? 1 : 2) : obstacle.at(angle = 3, near = false);"
    )
    result = with_main(tmp_path, main)
    assert result.ok
    actions = result.model.options["main"].states[0].actions
    texts = [a.value.to_text() for a in actions]
    assert texts == [
        "!(ball.seen || led.on) && (ball.distance + 1) * 2 < -max.speed - -3",
        "ball.seen ? (led.on ? 1 : 2) : obstacle.at(angle = 3, near = false)",
    ]


def test_logic_is_flattened_in_the_model(tmp_path: Path) -> None:
    result = with_main(
        tmp_path, state_program("led.on = (ball.seen && led.on) && (ball.seen && !led.on);")
    )
    value = result.model.options["main"].states[0].actions[0].value
    assert isinstance(value, m.Logic) and len(value.operands) == 4


def test_common_decision_is_lowered_into_every_state(tmp_path: Path) -> None:
    main = """option main {
  common decision { if (ball.seen) goto b; }
  initial state a { decision { else if (led.on) goto b; else stay; } action { } }
  target state b { action { } }
}
"""
    result = with_main(tmp_path, main)
    option = result.model.options["main"]
    full = option.decision_of(option.state("b"))
    assert isinstance(full, m.If) and isinstance(full.else_, m.Transition)
    assert full.else_.state == "b" and full.else_.stay


def _reference_float_text(x: float) -> str:
    """INTERMEDIATE_CODE.md 5.1, step 2, as the specification writes it."""
    s = "%#.15g" % x  # noqa: UP031 (the specification's own formulation)
    k = s.find("e") if "e" in s else len(s)
    if not s[k - 1].isdigit():
        s = "%#.14e" % x  # noqa: UP031
        k = s.find("e") if "e" in s else len(s)
    m_, e = s[:k], s[k:]
    while len(m_) >= 2 and m_[-1] == "0" and m_[-2].isdigit():
        m_ = m_[:-1]
    return m_ + e


@settings(max_examples=300, derandomize=True)
@given(st.floats(allow_nan=False, allow_infinity=False))
def test_float_text_follows_the_specification(x: float) -> None:
    assert float_text(x) == _reference_float_text(x)


def test_doc_comments_reach_the_model(tmp_path: Path) -> None:
    main = """/** the main option */
option main {
  /** a limit */
  float @limit;
  common decision { /** seen */ if (ball.seen) goto b; }
  initial state a {
    decision { /** go on */ else /** lit */ if (led.on && head.pan < @limit) goto b;
               /** or stay */ else stay; }
    action { }
  }
  target state b { action { } }
}
"""
    result = with_main(tmp_path, main)
    option = result.model.options["main"]
    assert option.doc == "the main option" and option.parameters[0].doc == "a limit"
    assert option.common_decision.doc == "seen"
    a = option.state("a")
    assert a.decision_doc == "go on"
    assert (a.decision.doc, a.decision.else_doc) == ("lit", "or stay")
