"""Reading intermediate code: the whole suite's files, and bad input with line and token."""

from __future__ import annotations

import sys
from pathlib import Path

import pytest
from conftest import CONFORMANCE, require_conformance

from runtime import CodeError, Kind, read_code
from runtime.graph import Arith, If, InputRef, Logic, Ternary, Transition
from runtime.reader import read_file

sys.path.insert(0, str(Path(__file__).parent))
from runtime_cases import dat, one_state  # noqa: E402


def test_reads_every_conformance_file():
    require_conformance()
    files = sorted(CONFORMANCE.glob("*/*/expected.dat"))
    assert files
    for path in files:
        graph = read_code(path.read_text(encoding="utf-8"), str(path))
        assert graph.options and graph.agents


def test_graph_of_a_small_option():
    code = one_state(1, "d y", "d", "i x 1 d x.a v 2", "v 0", decision="i | 2 v true t t s t s")
    graph = read_code(code)
    assert graph.title == "Test"
    state = graph.options[0].states[0]
    division = state.actions[0].value
    assert isinstance(division, Arith) and division.op == "/"
    assert isinstance(division.left, InputRef) and division.left.args[0].name == "x.a"
    assert isinstance(state.decision, If) and isinstance(state.decision.condition, Logic)
    assert isinstance(state.decision.then, Transition)


def test_boolean_ternary_is_read():
    graph = read_code(one_state(1, "b f", "q v true v false v true"))
    value = graph.options[0].states[0].actions[0].value
    assert isinstance(value, Ternary) and value.kind is Kind.BOOLEAN


@pytest.mark.parametrize(
    ("code", "line", "token", "words"),
    [
        (one_state(1, "d y", "+ v 1"), 14, "s", "expected a decision"),
        (one_state(1, "d y", "v 1.2.3"), 13, "1.2.3", "decimal number"),
        (one_state(1, "d y", "v nan"), 13, "nan", "decimal number"),
        (one_state(1, "z y", "v 1"), 12, "z", "expected an action"),
        (one_state(1, "b y", "& 0"), 13, "0", "at least one operand"),
        (one_state(0, decision="t nowhere"), 12, "nowhere", "lacks"),
        (one_state(0, decision="i v maybe t s t s"), 12, "maybe", "true or false"),
        (dat("0", "0", "1", "root 0", "1", "s q", "s"), 8, "q", "n, c or s"),
        (dat("0", "0", "1", "root 0", "1", "s n", "s", "0", "two"), 11, "two", "number of actions"),
    ],
)
def test_bad_code_names_line_and_token(code, line, token, words):
    with pytest.raises(CodeError) as error:
        read_code(code, "bad.dat")
    assert (error.value.line, error.value.token) == (line, token)
    assert words in str(error.value) and "bad.dat" in str(error.value)


def test_truncated_code_at_every_point_is_a_code_error():
    code = one_state(2, "d y", "* i x 0 v 2", "a walk 1 d walk.s v 1", decision="i v true t s t s")
    tokens = code.split()
    for cut in range(len(tokens) - 1):
        with pytest.raises(CodeError):
            read_code(" ".join(tokens[:cut]))


def test_trailing_tokens_are_rejected():
    with pytest.raises(CodeError, match="after the agent list"):
        read_code(one_state(0) + "extra\r\n")


def test_unknown_root_option_is_rejected():
    code = one_state(0).replace("main root", "main nothing")
    with pytest.raises(CodeError, match="unknown option nothing"):
        read_code(code)


def test_deep_nesting_is_read_without_recursion_up_to_the_limit():
    graph = read_code(one_state(1, "b f", "! " * 190 + "v true"))
    assert graph.options[0].states[0].actions
    with pytest.raises(CodeError, match="nested deeper than 200"):
        read_code(one_state(1, "b f", "! " * 5000 + "v true"))


def test_garbage_is_rejected_cleanly():
    for text in ["", "\x00\x01", "1 2 3", "// only a comment", "0 0 1 root 99999999999"]:
        with pytest.raises(CodeError):
            read_code(text)


def test_bytes_and_files_are_read(tmp_path):
    code = one_state(0)
    assert read_code(code.encode()).options[0].name == "root"
    with pytest.raises(CodeError, match="not UTF-8"):
        read_code(code.encode() + b"\xff\xfe")
    path = tmp_path / "x.dat"
    path.write_bytes(code.encode())
    assert read_file(path).source == str(path)


def test_agents_must_exist_and_be_unique():
    with pytest.raises(CodeError, match="no agent"):
        read_code(one_state(0).replace("1\r\nmain root", "0"))
    with pytest.raises(CodeError, match="agent main is declared twice"):
        read_code(one_state(0).replace("1\r\nmain root", "2\r\nmain root main root"))
