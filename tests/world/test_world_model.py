"""The facade: bad percepts are dropped and counted, the state carries every model's output."""

from __future__ import annotations

import math

import numpy as np
import pytest

from perception.percepts import (
    BallPercept,
    LandmarkPercept,
    LineCrossing,
    LinePoint,
    Percepts,
    line_points,
)
from sim2d.controller import Pose2D
from sim2d.field import FieldGeometry
from world import PoseBox, TeamBall, WorldModel, best_ball, clean_percepts
from world.messages import BallMessage
from world.synthetic import SyntheticCamera, Walker


def test_nan_and_impossible_percepts_are_rejected_and_counted() -> None:
    bad = Percepts(
        time=0.0,
        ball=BallPercept(math.nan, 0.0),
        landmarks=[
            LandmarkPercept("yellow_goal", "goal", -1.0, 0.0),
            LandmarkPercept("no_such_flag", "beacon", 2.0, 0.0),
            LandmarkPercept("beacon_left", "beacon", 2.0, 9.0),
            LandmarkPercept("beacon_left", "beacon", 2.0, 0.1),
        ],
        line_points=[LinePoint(math.inf, 0.0), LinePoint(1.0, 0.0)],
    )
    cleaned, dropped = clean_percepts(bad, FieldGeometry())
    assert dropped == 5
    assert cleaned.ball is None and len(cleaned.landmarks) == 1 and len(cleaned.line_points) == 1
    model = WorldModel(1)
    state = model.update(bad, Pose2D())
    assert state.rejected_percepts == 5
    assert all(math.isfinite(v) for v in (state.pose.x, state.pose.y, state.pose.theta))


def test_values_that_are_no_numbers_are_rejected_and_counted() -> None:
    bad = Percepts(
        time=0.0,
        landmarks=[LandmarkPercept("beacon_left", "beacon", "far", 0.1)],  # type: ignore[arg-type]
        line_points=[LinePoint("1", 0.0), LinePoint(None, 1.0), LinePoint(1.0, 0.5)],  # type: ignore[arg-type]
        crossings=[LineCrossing(math.nan, 0.0, "L"), LineCrossing(1.0, 0.0, "Y")],
    )
    cleaned, dropped = clean_percepts(bad, FieldGeometry())
    assert dropped == 5
    assert cleaned.line_points == [LinePoint(1.0, 0.5)] and not cleaned.landmarks
    assert not cleaned.crossings
    good = Percepts(time=0.0, line_points=[LinePoint(1.0, 0.5)], crossings=[LineCrossing(1, 0)])
    assert clean_percepts(good, FieldGeometry()) == (good, 0)


def test_world_state_tracks_pose_ball_and_team_ball() -> None:
    rng = np.random.default_rng(7)
    cam, walker = SyntheticCamera(outlier_rate=0.0), Walker(rng, Pose2D(0.0, -1.0, 0.5))
    model = WorldModel(2, start=PoseBox(-0.2, 0.2, -1.2, -0.8, 0.3, 0.7))
    ball = (1.0, -0.3)
    for k in range(90):
        walker.step(1 / 30)
        bearing = math.atan2(ball[1] - walker.pose.y, ball[0] - walker.pose.x) - walker.pose.theta
        pan = (bearing + math.pi) % (2 * math.pi) - math.pi if k % 30 < 20 else math.sin(k)
        percepts = cam.perceive(walker.pose, pan, rng, k / 30, ball)
        state = model.update(
            percepts, walker.odometry, [BallMessage(3, (1.05, -0.3), (0.05, 0, 0.05))]
        )
    assert math.hypot(state.pose.x - walker.pose.x, state.pose.y - walker.pose.y) < 0.3
    assert state.ball.valid and math.dist(state.ball.field_position, ball) < 0.3
    assert state.team_ball is not None and math.dist(state.team_ball.position, ball) < 0.3
    assert model.ball_message().sender == 2 and model.pose_message().sender == 2


def test_percept_message_is_the_seen_ball_in_field_coordinates() -> None:
    model = WorldModel(
        1, start=PoseBox(0.95, 1.05, -0.05, 0.05, math.pi / 2 - 0.02, math.pi / 2 + 0.02)
    )
    percepts = Percepts(time=0.0, ball=BallPercept(1.0, 0.0))
    model.update(percepts, Pose2D())
    m = model.percept_message()
    assert m is not None and m.sender == 1
    assert m.position[0] == pytest.approx(1.0, abs=0.06) and m.position[1] == pytest.approx(
        1.0, abs=0.06
    )
    assert m.covariance[0] > 0 and m.covariance[2] > 0
    model.update(Percepts(time=0.1), Pose2D())
    assert model.percept_message() is None


def test_nan_odometry_and_bad_dt_do_not_poison_the_pose() -> None:
    model = WorldModel(1, start=PoseBox(-0.1, 0.1, -0.1, 0.1, -0.1, 0.1))
    model.update(Percepts(time=0.0), Pose2D())
    state = model.update(Percepts(time=0.1), Pose2D(math.nan, 0.0, 0.0), dt=-5.0)
    assert state.rejected_percepts == 2
    assert all(math.isfinite(v) for v in (state.pose.x, state.pose.y, state.pose.theta))
    assert state.pose_box.contains(0.0, 0.0, 0.0)


def test_cleaning_checks_a_cameras_line_points_and_drops_impossible_ones() -> None:
    good = Percepts(time=0.0, line_points=line_points([1.0, 2.0], [0.0, 1.0]))
    assert clean_percepts(good, FieldGeometry()) == (good, 0)
    bad = Percepts(time=0.0, line_points=line_points([1.0, math.nan, 99.0], [0.0, 1.0, 0.0]))
    cleaned, dropped = clean_percepts(bad, FieldGeometry())
    assert dropped == 2 and cleaned.line_points == [LinePoint(1.0, 0.0)]


def test_the_best_ball_is_the_team_ball_then_the_own_models_last_place() -> None:
    model = WorldModel(1, start=PoseBox(-0.1, 0.1, -0.1, 0.1, -0.05, 0.05))
    never = model.update(Percepts(0.0), Pose2D())
    assert best_ball(never.ball, None) is None  # never seen
    seen = model.update(Percepts(0.1, ball=BallPercept(1.0, 0.0)), Pose2D())
    own = seen.ball.field_position
    assert best_ball(seen.ball, None) == own
    team = TeamBall((2.0, 1.0), (0.01, 0.0, 0.01), 1, 5)
    assert best_ball(seen.ball, team) == (2.0, 1.0)  # it fuses the own percepts too
    state = seen
    for k in range(40):  # 4 s unseen: the own model is no longer valid...
        state = model.update(Percepts(0.2 + 0.1 * k), Pose2D(), dt=0.1)
    assert not state.ball.valid
    assert best_ball(state.ball, None) == state.ball.field_position  # ...but the last place
