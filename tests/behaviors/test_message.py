"""The team message survives the radio byte for byte and bad bytes are named."""

import pytest

from behaviors.message import SoccerMessageError, TeamMessage


def sample(**changes) -> TeamMessage:
    fields = dict(
        sender=3,
        pose=(1.0, -0.5, 0.25),
        ball=(0.5, 0.75),
        ball_covariance=(0.015625, 0.0, 0.03125),  # exact in float32
        ball_age_ms=120,
        ball_seen=True,
        pass_intent=True,
        pass_target=2,
        open_for_pass=False,
        coop=b"\x01\x02\x03",
    )
    fields.update(changes)
    return TeamMessage(**fields)


def test_round_trip_keeps_every_field():
    message = sample()
    assert TeamMessage.decode(message.encode()) == message


def test_ball_age_saturates_instead_of_overflowing():
    assert TeamMessage.decode(sample(ball_age_ms=10**9).encode()).ball_age_ms == 0xFFFF


@pytest.mark.parametrize(
    "mangle, field",
    [
        (lambda b: b[:10], "length"),
        (lambda b: b"\x00" + b[1:], "magic"),
        (lambda b: b[:1] + b"\x09" + b[2:], "version"),
        (lambda b: b[:-1], "coop"),
    ],
)
def test_malformed_bytes_name_the_field(mangle, field):
    with pytest.raises(SoccerMessageError, match=field):
        TeamMessage.decode(mangle(sample().encode()))


def test_non_finite_numbers_are_rejected():
    with pytest.raises(SoccerMessageError, match="finite"):
        TeamMessage.decode(sample(pose=(float("nan"), 0.0, 0.0)).encode())


def test_teammates_receiving_the_same_bytes_share_one_decoded_message():
    data = sample().encode()
    assert TeamMessage.received(data) is TeamMessage.received(bytes(data))
    assert TeamMessage.received(data) == sample()
    with pytest.raises(SoccerMessageError, match="magic"):
        TeamMessage.received(b"\x00" + data[1:])
