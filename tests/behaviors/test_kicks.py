"""Kicks aimed with the simulator's kick model: which kick, angled how, and how hard."""

from __future__ import annotations

import math

import pytest

from behaviors.kicks import MAX_ANGLE, KickModel
from sim2d.config import MatchConfig

MODEL = KickModel.of(MatchConfig())
BALL = (0.22, 0.0)  # in front of the feet


def rolled(speed: float) -> float:
    """How far a ball kicked at ``speed`` rolls before it stops."""
    return speed**2 / (2 * MODEL.deceleration)


def test_a_shot_ahead_is_a_full_forward_kick_angled_at_the_aim() -> None:
    kick = MODEL.kick_towards(BALL, (3.0, 0.5), speed_there=3.0)
    assert kick is not None and kick.kind == "forward" and kick.strength == 1.0
    assert kick.direction == pytest.approx(math.atan2(0.5, 3.0 - BALL[0]))


def test_a_pass_arrives_slowly_at_the_partner() -> None:
    kick = MODEL.kick_towards(BALL, (1.7, 0.0), speed_there=0.5)
    assert kick is not None and kick.kind == "forward"
    speed = kick.strength * MODEL.forward_speed
    assert rolled(speed) - rolled(0.5) == pytest.approx(1.7 - BALL[0])


def test_an_aim_to_the_side_takes_the_side_kick() -> None:
    left = MODEL.kick_towards(BALL, (0.3, 1.5), speed_there=0.5)
    right = MODEL.kick_towards(BALL, (0.2, -1.5), speed_there=0.5)
    assert left is not None and left.kind == "left"
    assert right is not None and right.kind == "right"
    assert abs(left.direction) <= MAX_ANGLE and abs(right.direction) <= MAX_ANGLE


def test_no_kick_points_behind_or_between_the_kicks() -> None:
    assert MODEL.kick_towards(BALL, (-2.0, 0.0), speed_there=3.0) is None
    assert MODEL.kick_towards(BALL, (1.5, 1.5), speed_there=3.0) is None  # 45 degrees
