"""The engine on damaged intermediate code and team-message bytes: its own errors, nothing else.

The code is examples/hello compiled, damaged token by token; the messages are real messages
of a cooperative behaviour, damaged byte by byte, and random bytes.
"""

from __future__ import annotations

from pathlib import Path

import pytest
from fuzzing import FUZZ, mutate, mutation
from hypothesis import given
from hypothesis import strategies as st

import xabslc
from runtime import Engine
from runtime.coop import decode_message
from runtime.errors import MessageError, RuntimeEngineError
from runtime.reader import read_code
from runtime.replay import declared_host

ROOT = Path(__file__).resolve().parents[2]
HELLO = ROOT / "examples" / "hello" / "agents.xabsl"
CODE = xabslc.compile_file(HELLO).code or ""
PIECES = [
    "9" * 30,
    "1000001",
    "-1",
    "1e400",
    "nan",
    "i " * 500,
    "q " * 300,
    "+ " * 300,
    "& 1000000",
    "\u00ff",
    "t",
    "o",
    "p",
    "0",
    "1",
    "2",
]


@FUZZ
@given(st.lists(mutation, min_size=1, max_size=4))
def test_damaged_code_is_a_runtime_error_or_runs(steps: list) -> None:
    damaged = mutate(CODE, steps, PIECES)
    try:
        read_code(damaged)
        engine = Engine(damaged, declared_host(HELLO))
        engine.tracing = True
        engine.execute(0)
        engine.execute(100)
    except RuntimeEngineError as error:
        assert str(error)  # every error of the runtime says what it is about


@FUZZ
@given(st.binary(max_size=64))
def test_random_bytes_are_a_message_error_or_a_message(data: bytes) -> None:
    try:
        decode_message(data)
    except MessageError as error:
        assert "team message" in str(error)


@pytest.fixture(scope="module")
def coop_engine() -> Engine:
    engine = Engine(CODE, declared_host(HELLO))
    engine.execute(0)
    return engine


@FUZZ
@given(st.lists(st.tuples(st.integers(0, 63), st.integers(0, 255)), min_size=1, max_size=6))
def test_damaged_messages_reach_the_engine_as_message_errors(
    coop_engine: Engine, changes: list[tuple[int, int]]
) -> None:
    data = bytearray(coop_engine.message_bytes())
    for where, value in changes:
        if where < len(data):
            data[where] = value
        else:
            data.append(value)
    try:
        coop_engine.execute(1000, [bytes(data)])
    except MessageError:
        pass
