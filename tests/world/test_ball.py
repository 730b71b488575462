"""Own ball model: update, friction, odometry, gating and reset."""

from __future__ import annotations

import math

import pytest

from perception.percepts import BallPercept
from sim2d.controller import Pose2D
from world.ball import BallModel, BallModelConfig


def percept(x: float, y: float) -> BallPercept:
    return BallPercept(math.hypot(x, y), math.atan2(y, x))


def test_first_percept_starts_the_filter_and_estimates_both_frames() -> None:
    model = BallModel()
    model.update(percept(1.0, 0.5))
    est = model.estimate(Pose2D(1.0, 1.0, math.pi / 2))
    assert est.position == pytest.approx((1.0, 0.5))
    assert est.field_position == pytest.approx((0.5, 2.0))
    assert est.valid and est.seen_age == 0.0


def test_repeated_percepts_reduce_the_variance() -> None:
    model = BallModel()
    model.update(percept(2.0, 0.0))
    first = model.P[0][0]
    for _ in range(10):
        model.predict(Pose2D(), 1 / 30)
        model.update(percept(2.0, 0.0))
    assert model.P[0][0] < first / 3


def test_odometry_moves_the_ball_in_the_body_frame() -> None:
    model = BallModel()
    model.update(percept(1.0, 0.0))
    model.predict(Pose2D(0.5, 0.0, math.pi / 2), 1 / 30)  # walked 0.5 m, turned left
    x, y = model.x[:2]
    assert x == pytest.approx(0.0, abs=1e-9) and y == pytest.approx(-0.5)


def test_rolling_ball_slows_down_by_friction() -> None:
    model = BallModel(BallModelConfig(friction=1.0))
    model.update(percept(1.0, 0.0))
    model.x[2] = 1.0
    model.predict(Pose2D(), 1.0)
    assert model.x[2] == pytest.approx(math.exp(-1.0))
    assert model.x[0] == pytest.approx(1.0 + (1 - math.exp(-1.0)))


def test_outlier_is_gated_then_a_persistent_jump_is_followed() -> None:
    model = BallModel(BallModelConfig(reset_after=3))
    for _ in range(5):
        model.update(percept(1.0, 0.0))
    assert not model.update(percept(-2.0, 2.0))  # one surprise: rejected, counted
    assert model.x[0] == pytest.approx(1.0, abs=0.05) and model.rejected == 1
    model.update(percept(-2.0, 2.0))  # the ball really moved (kicked): followed
    model.update(percept(-2.0, 2.0))
    assert model.x[:2] == pytest.approx((-2.0, 2.0), abs=0.3)


def test_far_jump_that_stays_gated_restarts_the_filter() -> None:
    model = BallModel(BallModelConfig(reset_after=2, max_inflation=1.0))
    for _ in range(5):
        model.update(percept(1.0, 0.0))
    assert not model.update(percept(-2.0, 2.0))
    assert model.update(percept(-2.0, 2.0))  # second in a row: restart on the percept
    assert model.x[:2] == pytest.approx((-2.0, 2.0))


def test_ball_is_lost_after_a_while_unseen() -> None:
    model = BallModel(BallModelConfig(lost_after=1.0))
    model.update(percept(1.0, 0.0))
    for _ in range(40):
        model.predict(Pose2D(), 1 / 30)
    assert not model.estimate(Pose2D()).valid
