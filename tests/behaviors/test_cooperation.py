"""Reading the teammates' cooperative states from their team messages."""

from __future__ import annotations

from behaviors.bindings import Inputs, Requests, register
from behaviors.build import CHASE_BEHAVIOR, load_behavior
from behaviors.cooperation import SharedDecodings, TeammateStates
from behaviors.message import TeamMessage
from runtime import Engine, Host


def engine(code: str) -> Engine:
    host = Host()
    register(host, Inputs(), Requests())
    return Engine(code, host)


def message(sender: int, coop: bytes) -> TeamMessage:
    return TeamMessage(sender, (0.0, 0.0, 0.0), (0.0, 0.0), (0.01, 0.0, 0.01), 0, coop=coop)


def test_robots_of_one_match_share_decodings_and_count_foreign_messages() -> None:
    soccer, chase = load_behavior().code, load_behavior(CHASE_BEHAVIOR).code
    sender = engine(soccer)
    sender.execute(0.0)
    data = sender.message_bytes()
    shared = SharedDecodings()
    first, second = TeammateStates(engine(soccer), shared), TeammateStates(engine(soccer), shared)
    decoded = first.of(message(2, data))
    assert decoded is not None and second.of(message(2, data)) is decoded  # decoded once
    assert first.by_sender([message(2, data), message(3, b"")]) == {2: decoded}
    other = TeammateStates(engine(chase), shared)  # another behaviour: foreign bytes
    assert other.of(message(2, data)) is None and other.foreign_messages == 1
    assert other.of(message(2, data)) is None and other.foreign_messages == 1  # counted once
