"""Generated code agrees with a plain reading of ENGINE.md on random expressions."""

from __future__ import annotations

import math
import sys
from pathlib import Path

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from runtime import Engine, ExecutionError

sys.path.insert(0, str(Path(__file__).parent))
from runtime_cases import host_with, one_state  # noqa: E402

INPUTS = {"x": 3.5, "y": -2.0}


class Undefined(Exception):
    """Modulo by a divisor between -1 and 1."""


def _div(a: float, b: float) -> float:
    return a / (b if b != 0 else 1e-07)


def _mod(a: float, b: float) -> float:
    if math.trunc(b) == 0:
        raise Undefined
    rest = abs(math.trunc(a)) % abs(math.trunc(b))
    return float(-rest if a <= -1 else rest)


_ARITH = {"+": lambda a, b: a + b, "-": lambda a, b: a - b, "*": lambda a, b: a * b}
_ARITH |= {"d": _div, "%": _mod}
_COMPARE = {"=": "__eq__", "n": "__ne__", "<": "__lt__", "l": "__le__", ">": "__gt__"}
_COMPARE["g"] = "__ge__"

# an expression is (tokens, reference function of nothing)
_leaf_decimal = st.one_of(
    st.sampled_from([-2.5, -1.0, 0.0, 0.5, 1.0, 2.0, 7.0]).map(
        lambda v: (f"v {v!r}", lambda v=v: v)
    ),
    st.sampled_from(sorted(INPUTS)).map(lambda n: (f"i {n} 0", lambda n=n: INPUTS[n])),
)
_leaf_boolean = st.sampled_from([True, False]).map(
    lambda v: (f"v {'true' if v else 'false'}", lambda v=v: v)
)


def _decimal(children):
    binary = st.tuples(st.sampled_from(sorted(_ARITH)), children, children).map(
        lambda t: (f"{t[0]} {t[1][0]} {t[2][0]}", lambda t=t: _ARITH[t[0]](t[1][1](), t[2][1]()))
    )
    return binary


def _boolean(decimal, children):
    compare = st.tuples(st.sampled_from(sorted(_COMPARE)), decimal, decimal).map(
        lambda t: (
            f"{t[0]} {t[1][0]} {t[2][0]}",
            lambda t=t: getattr(t[1][1](), _COMPARE[t[0]])(t[2][1]()),
        )
    )
    logic = st.tuples(st.sampled_from(["&", "|"]), st.lists(children, min_size=1, max_size=3)).map(
        lambda t: (
            f"{t[0]} {len(t[1])} " + " ".join(c[0] for c in t[1]),
            lambda t=t: (all if t[0] == "&" else any)(c[1]() for c in t[1]),
        )
    )
    negation = children.map(lambda c: (f"! {c[0]}", lambda c=c: not c[1]()))
    ternary = st.tuples(children, children, children).map(
        lambda t: (
            f"q {t[0][0]} {t[1][0]} {t[2][0]}",
            lambda t=t: (t[1] if t[0][1]() else t[2])[1](),
        )
    )
    return st.one_of(compare, logic, negation, ternary)


DECIMALS = st.recursive(_leaf_decimal, _decimal, max_leaves=12)
BOOLEANS = st.recursive(_leaf_boolean, lambda children: _boolean(DECIMALS, children), max_leaves=8)


def _run(kind: str, tokens: str):
    host = host_with(out=float if kind == "d" else bool)
    for name, value in INPUTS.items():
        host.input(name, float, value)
    engine = Engine(one_state(1, f"{kind} out", tokens), host)
    engine.execute(0)
    return engine.outputs["out"]


def _expect(reference):
    try:
        return reference()
    except Undefined:
        return Undefined


@settings(max_examples=120, deadline=None)
@given(DECIMALS)
def test_decimal_expressions(expression):
    tokens, reference = expression
    expected = _expect(reference)
    if expected is Undefined:
        with pytest.raises(ExecutionError, match="modulo"):
            _run("d", tokens)
        return
    got = _run("d", tokens)
    assert got == expected or (math.isnan(got) and math.isnan(expected))


@settings(max_examples=120, deadline=None)
@given(BOOLEANS)
def test_boolean_expressions(expression):
    tokens, reference = expression
    try:
        expected = reference()
    except Undefined:
        with pytest.raises(ExecutionError):
            _run("b", tokens)
        return
    assert _run("b", tokens) is expected
