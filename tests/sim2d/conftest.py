"""Helpers for the simulator tests (the `sim` fixture): short matches that reach PLAYING fast."""

from __future__ import annotations

import dataclasses
from collections.abc import Callable

import pytest

from sim2d.config import MatchConfig, RulesConfig
from sim2d.controller import Command, Observation
from sim2d.match import Match


def quick_config(**rules: object) -> MatchConfig:
    """Robots start on their kick-off spots; INITIAL, READY and SET pass within a second."""
    base = RulesConfig(
        initial_duration=0.0, ready_duration=0.5, set_duration=0.2, start_positions="kickoff"
    )
    return MatchConfig(rules=dataclasses.replace(base, **rules))


def play_until(match: Match, done: Callable[[Match], bool], seconds: float = 30.0) -> None:
    end = match.time + seconds
    while not done(match):
        assert match.time < end, f"condition not reached within {seconds} s"
        match.step()


def to_playing(match: Match) -> None:
    play_until(match, lambda m: m.game.state == "PLAYING", 10.0)


class Walk:
    """Walks with a constant velocity (robot frame) all the time."""

    def __init__(self, vx: float = 0.0, vy: float = 0.0, omega: float = 0.0) -> None:
        self.walk = (vx, vy, omega)

    def step(self, observation: Observation) -> Command:
        return Command(walk=self.walk)


class Helpers:
    """The helpers above, handed to tests by the ``sim`` fixture."""

    config = staticmethod(quick_config)
    play_until = staticmethod(play_until)
    to_playing = staticmethod(to_playing)
    Walk = Walk


@pytest.fixture
def sim() -> Helpers:
    return Helpers()
