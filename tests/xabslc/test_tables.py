"""lark's LALR(1) analysis in the shape the compiler's parse tables are built from.

The compiler reads lark's parse table, which lark does not publish as an API; these tests fail
with lark's version and what changed when another lark lays it out differently."""

from __future__ import annotations

from xabslc.tables import LarkRule, lark_analysis

SMALL = """
start: A [B] _tail
_tail: C
%declare A B C
"""


def test_lark_gives_states_with_shifts_gotos_and_reductions() -> None:
    table = lark_analysis(SMALL, ("start",))
    assert set(table.start) == set(table.end) == {"start"}
    assert set(table.states) >= {table.start["start"], table.end["start"]}
    shifts = {sym for row in table.states.values() for sym, a in row.items() if type(a) is int}
    assert shifts >= {"A", "B", "C", "_tail"}  # terminals shift, the rule name is a goto
    rules = {a for row in table.states.values() for a in row.values() if type(a) is LarkRule}
    assert rules == {
        LarkRule("_tail", None, (("C", True),), False, ()),
        LarkRule("start", None, (("A", True), ("B", True), ("_tail", False)), False, ()),
        # the optional B left out: maybe_placeholders marks where its None goes
        LarkRule("start", None, (("A", True), ("_tail", False)), False, (False, True, False)),
    }


def test_lark_marks_inlined_rules_and_aliases() -> None:
    table = lark_analysis("?start: A | A B -> pair\n%declare A B", ("start",))
    rules = {a for row in table.states.values() for a in row.values() if type(a) is LarkRule}
    assert rules == {
        LarkRule("start", None, (("A", True),), True, ()),
        LarkRule("start", "pair", (("A", True), ("B", True)), True, ()),
    }
