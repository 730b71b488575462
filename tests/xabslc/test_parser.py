"""Syntax errors and the stored parse tables."""

from __future__ import annotations

import json
import os
import subprocess
import sys
from pathlib import Path

import pytest

from xabslc import tables
from xabslc.parser import SyntaxError_, parse_text


def test_stored_tables_match_the_grammar() -> None:
    stored = json.loads(open(tables.STORED, encoding="utf-8").read())
    assert stored["grammar"] == tables.grammar_hash(tables._read(tables.GRAMMAR)), (
        "run `python -m xabslc.tables` after editing xabsl.lark"
    )
    assert tables.build(tables._read(tables.GRAMMAR)) == stored


def test_table_numbering_does_not_depend_on_the_hash_seed() -> None:
    """Regenerating the stored tables gives the same file in every run (a clean diff)."""
    code = (
        "import json; from xabslc import tables; "
        "print(json.dumps(tables.build(tables._read(tables.GRAMMAR))))"
    )
    root = Path(tables.__file__).resolve().parent.parent
    outs = {
        subprocess.run(
            [sys.executable, "-c", code],
            env={**os.environ, "PYTHONHASHSEED": seed},
            cwd=root,
            capture_output=True,
            text=True,
            check=True,
        ).stdout
        for seed in ("1", "2")
    }
    assert len(outs) == 1


@pytest.mark.parametrize(
    ("text", "line", "hint"),
    [
        (
            "option o {\n  initial state s {\n    action { x = 1\n    y = 2; }\n  }\n}",
            4,
            "missing `;`",
        ),
        ("option o {\n  /** d */\n  initial state s { action { } }\n}", 3, "documentation"),
        ("option o { initial state s { action { x = a < b < c; } } }", 1, "do not chain"),
        ("option o { initial state s { action { x = a ? 1 : b ? 2 : 3; } } }", 1, "parentheses"),
        ('namespace n("N") { behavior b { bool target; } }', 1, "is a keyword"),
        ("option o { initial state s { action { x = 1.5E3; } } }", 1, None),
    ],
)
def test_syntax_errors_have_place_and_hint(text: str, line: int, hint: str | None) -> None:
    with pytest.raises(SyntaxError_) as err:
        parse_text(text, "f.xabsl")
    assert err.value.line == line
    if hint:
        assert hint in (err.value.hint or "")


def test_unexpected_end_of_file() -> None:
    with pytest.raises(SyntaxError_) as err:
        parse_text("option o { initial state s { action { }", "f.xabsl")
    assert err.value.message == "unexpected end of file"


def test_parse_keeps_docs_and_structure() -> None:
    f = parse_text(
        "/** top */ option o { /** p */ float @a; initial target state s capacity 02 "
        "{ decision { /** d */ if (x) goto s; else stay; } action { } } }",
        "f.xabsl",
    )
    assert f.body.doc == "top" and f.body.params[0].doc == "p"
    state = f.body.states[0]
    assert state.initial and state.target and (state.coop, state.coop_number) == ("capacity", "02")
    assert state.decision.tree.doc == "d"


def test_later_states_are_reread_after_a_syntax_error() -> None:
    text = """option o {
  initial state a {
    action { x = 1 y = 2; }
  }
  state b {
    decision { if (p) goto a; }
    action { }
  }
  state c capacity 2 {
    action { z = 1; }
  }
  state d {
    action { w = ; }
  }
}
"""
    with pytest.raises(SyntaxError_) as err:
        parse_text(text, "f.xabsl")
    found = [(e.line, e.message) for e in [err.value, *err.value.later]]
    assert found == [(3, "unexpected `y`"), (6, "unexpected `}`"), (13, "unexpected `;`")]


def test_later_agents_are_reread_after_a_syntax_error() -> None:
    text = 'agent a("A" root);\nagent b("B", root);\n/** c */ agent c("C", );\n'
    with pytest.raises(SyntaxError_) as err:
        parse_text(text, "agents.xabsl")
    assert [e.line for e in [err.value, *err.value.later]] == [1, 3]


def test_later_namespace_declarations_are_reread_after_a_syntax_error() -> None:
    text = """namespace io("IO") {
  float input a
  float input b;
  behavior walk {
    float speed;
    bool careful
  }
  /** documented */
  const k = 3
}
"""
    with pytest.raises(SyntaxError_) as err:
        parse_text(text, "io.xabsl")
    found = [(e.line, e.hint) for e in [err.value, *err.value.later]]
    assert [line for line, _ in found] == [3, 7, 10]
    assert all(hint.startswith("missing `;`") for _, hint in found)
