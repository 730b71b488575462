"""Radio: delivered to teammates only, with latency, loss, size limit and send rate."""

from __future__ import annotations

import dataclasses

from sim2d.config import RadioConfig
from sim2d.controller import Command, Observation, RobotId
from sim2d.match import Match
from sim2d.radio import NOT_BYTES, SENT, TOO_LONG, TOO_SOON, Radio

ROBOTS = [RobotId(team, n) for team in ("red", "blue") for n in (1, 2, 3)]
RED1 = ROBOTS[0]


def test_messages_reach_teammates_only_never_the_sender_or_opponents() -> None:
    radio = Radio(RadioConfig(latency=0.0), ROBOTS, seed=1)
    assert radio.send(RED1, b"hello", 0.0) == SENT
    got = radio.deliver(0.0)
    assert sorted((r.team, r.number) for r in got) == [("red", 2), ("red", 3)]
    assert all(m.sender == 1 and m.payload == b"hello" for ms in got.values() for m in ms)


def test_latency_delays_delivery() -> None:
    radio = Radio(RadioConfig(latency=0.2), ROBOTS, seed=1)
    radio.send(RED1, b"x", 1.0)
    assert radio.deliver(1.1) == {}
    assert len(radio.deliver(1.2)) == 2


def test_loss_drops_messages_deterministically_by_seed() -> None:
    def delivered(seed: int) -> int:
        radio = Radio(RadioConfig(latency=0.0, loss=0.5, send_rate_hz=1000), ROBOTS, seed)
        for i in range(200):
            radio.send(RED1, b"x", i * 0.01)
        return sum(len(v) for v in radio.deliver(10.0).values())

    assert 150 < delivered(1) < 250  # about half of 400
    assert delivered(1) == delivered(1)
    assert Radio(RadioConfig(loss=1.0), ROBOTS, 1).send(RED1, b"x", 0.0) == SENT
    lossy = Radio(RadioConfig(loss=1.0, latency=0.0), ROBOTS, 1)
    lossy.send(RED1, b"x", 0.0)
    assert lossy.deliver(1.0) == {}


def test_size_limit_rate_limit_and_type() -> None:
    radio = Radio(RadioConfig(max_bytes=4, send_rate_hz=10), ROBOTS, seed=1)
    assert radio.send(RED1, b"12345", 0.0) == TOO_LONG
    assert radio.send(RED1, b"1234", 0.0) == SENT
    assert radio.send(RED1, b"1234", 0.05) == TOO_SOON
    assert radio.send(RED1, b"1234", 0.1) == SENT
    assert radio.send(RED1, "text", 0.5) == NOT_BYTES


class Talker:
    def __init__(self) -> None:
        self.inbox: list[tuple[int, bytes]] = []

    def step(self, observation: Observation) -> Command:
        self.inbox += [(m.sender, m.payload) for m in observation.messages]
        me = observation.robot
        return Command(message=f"{me.team}{me.number}".encode())


def test_in_a_match_robots_hear_their_teammates() -> None:
    talkers = {f"{t}{n}": Talker() for t in ("red", "blue") for n in (1, 2, 3, 4)}
    match = Match(seed=2, controllers=talkers)
    cfg = match.config
    match.run(1.0)
    red1 = talkers["red1"].inbox
    assert red1, "no message arrived within a second"
    assert {s for s, _ in red1} == {2, 3, 4}
    assert all(p.startswith(b"red") for _, p in red1)
    # about send_rate_hz messages per teammate and second, minus the latency
    per_sender = sum(1 for s, _ in red1 if s == 2)
    assert per_sender <= cfg.radio.send_rate_hz
    assert match.radio.rejected > 0  # 30 Hz ticks exceed the 10 Hz send rate


def test_oversized_message_is_reported_in_the_log() -> None:
    class Big:
        def step(self, observation: Observation) -> Command:
            return Command(message=bytes(300))

    cfg = dataclasses.replace(Match().config)
    match = Match(cfg, seed=1, controllers={"blue2": Big()})
    match.run(0.2)
    radio_events = [e for e in match.events if e["kind"] == "radio"]
    assert radio_events and radio_events[0]["robot"] == "blue2"
    assert radio_events[0]["status"] == TOO_LONG


def test_a_penalized_robot_still_talks_but_does_not_walk(sim) -> None:
    class Runner(Talker):
        def step(self, observation: Observation) -> Command:
            command = super().step(observation)
            command.walk = (0.3, 0.0, 0.0)
            return command

    talkers = {"red2": Runner(), "red3": Talker()}
    match = Match(sim.config(penalty_duration=5.0), seed=2, controllers=talkers)
    sim.to_playing(match)
    red2 = match.by_key["red2"]
    match.game.penalize(red2, "test", match.time)
    parked = red2.xya
    talkers["red3"].inbox.clear()
    match.run(1.0)
    assert red2.xya == parked and red2.walk == (0.0, 0.0, 0.0)
    assert (2, b"red2") in talkers["red3"].inbox
