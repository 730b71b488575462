"""Cooperative states through the engine, and the team message's byte form."""

from __future__ import annotations

import sys
from pathlib import Path

import pytest
from hypothesis import given
from hypothesis import strategies as st

from runtime import Engine, Host, MessageError, TeamMessage, decode_message, encode_message

sys.path.insert(0, str(Path(__file__).parent))
from runtime_cases import dat  # noqa: E402

# root: idle -> busy (capacity 1) while `want`; busy writes role = 1.
CAPACITY = dat(
    "0", "0", "1", "root 0", "2", "idle n", "busy c 1", "idle",
    "0", "1", "d role", "v 0", "i i want 0 t busy t idle",
    "0", "1", "d role", "v 1", "i ! i want 0 t idle t busy",
    "1", "main root",
)  # fmt: skip


def _robot(priority: int, ticks: int = 1) -> Engine:
    host = Host()
    host.input("want", bool, True)
    host.output("role", float)
    engine = Engine(CAPACITY, host)
    engine.priority, engine.synchronization_ticks = priority, ticks
    return engine


def test_capacity_one_goes_to_the_higher_priority_over_the_byte_radio():
    robots = [_robot(1), _robot(2)]
    radio: list[bytes | None] = [None, None]
    roles = []
    for now in range(0, 500, 100):
        sent = []
        for r, engine in enumerate(robots):
            engine.execute(now, [m for i, m in enumerate(radio) if i != r and m is not None])
            sent.append(engine.message_bytes())
        radio = sent
        roles.append([e.outputs["role"] for e in robots])
    assert roles[-1] == [0.0, 1.0]
    assert robots[1].message.executing == (0,) and robots[0].message.entering == (0,)


def test_message_bytes_of_other_code_are_rejected():
    engine = _robot(1)
    other = TeamMessage((0,), (), (0,), 3)
    with pytest.raises(MessageError, match="other behaviour code"):
        engine.execute(0, [encode_message(other, engine.fingerprint ^ 1)])
    with pytest.raises(MessageError, match="behaviour has 1"):
        engine.execute(0, [TeamMessage((5,), (), (5,), 3)])


@given(
    st.lists(st.integers(0, 500), unique=True).map(sorted),
    st.lists(st.integers(0, 500), unique=True).map(sorted),
    st.lists(st.integers(0, 500), unique=True).map(sorted),
    st.integers(-(2**63), 2**63 - 1),
    st.integers(0, 2**32 - 1),
)
def test_messages_survive_their_byte_form(executing, entering, in_option, priority, table):
    message = TeamMessage(tuple(executing), tuple(entering), tuple(in_option), priority)
    data = encode_message(message, table)
    assert decode_message(data, table) == message


def test_message_is_compact():
    assert len(encode_message(TeamMessage((3,), (7,), (3, 7), 4), 0)) <= 16


@pytest.mark.parametrize(
    ("data", "words"),
    [
        (b"", "truncated"),
        (b"\x02\x00\x00\x00\x00\x02\x00\x00\x00", "version 2"),
        (b"\x01\x00\x00\x00\x00\x02\x01", "truncated"),
        (b"\x01\x00\x00\x00\x00\x02\x00\x00\x00\xff", "trailing"),
        (b"\x01\x00\x00\x00\x00" + b"\xff" * 12, "longer than"),
        (b"\x01\x00\x00\x00\x00\x02\x01\x09\x00\x00", "names cooperative state 9"),
        ("text", "bytes"),
    ],
)
def test_malformed_messages_are_rejected_clearly(data, words):
    with pytest.raises(MessageError, match=words):
        decode_message(data, 0, states=4)


def test_encoding_refuses_unsorted_lists():
    with pytest.raises(MessageError, match="ascending"):
        encode_message(TeamMessage((2, 1)), 0)


@given(st.binary(max_size=40))
def test_random_bytes_decode_or_raise_message_error(data):
    try:
        message = decode_message(data, None, states=8)
    except MessageError:
        return
    assert all(0 <= i < 8 for i in message.executing + message.entering + message.in_option)
