"""Comparing percepts with the truth: what the benchmarks count."""

from __future__ import annotations

import math

import numpy as np
import pytest

from perception.fitting.evaluate import (
    gross_landmark_errors,
    line_point_matches,
    random_walk,
    shared_error_share,
    view_change,
)
from perception.percepts import LandmarkPercept, Percepts
from perception.visibility.scene import Scene
from sim2d.controller import HeadState, Pose2D, SensorFrame
from sim2d.field import FieldGeometry

FIELD = FieldGeometry()


def seen_as(name: str, pose: Pose2D, like: str, reliable: bool = True) -> LandmarkPercept:
    """A percept named ``name`` at the true place of landmark ``like``."""
    x, y = FIELD.landmark(like).position
    d = math.hypot(x - pose.x, y - pose.y)
    b = math.atan2(y - pose.y, x - pose.x) - pose.theta
    return LandmarkPercept(name, FIELD.landmark(name).kind, d, b, reliable)


def test_a_landmark_given_another_ones_name_is_a_gross_error():
    pose = Pose2D(1.0, -0.5, 0.2)
    frame = SensorFrame(0.0, pose, HeadState(0.0, 0.2, 0.2), (0.0, 0.0), ())
    right, left = "yellow_goal_right_post", "yellow_goal_left_post"
    exact = Percepts(0.0, landmarks=[seen_as(right, pose, right), seen_as(left, pose, left)])
    assert gross_landmark_errors(frame, exact, FIELD) == 0
    swapped = Percepts(0.0, landmarks=[seen_as(left, pose, right), seen_as(right, pose, right)])
    assert gross_landmark_errors(frame, swapped, FIELD) == 1
    bearing_only = Percepts(0.0, landmarks=[seen_as(left, pose, right, reliable=False)])
    assert gross_landmark_errors(frame, bearing_only, FIELD) == 0


def test_the_shared_share_of_grouped_errors_is_their_intraclass_correlation():
    rng = np.random.default_rng(0)
    for share in (0.0, 0.5, 0.8):
        frames = []
        for _ in range(600):
            sizes = rng.integers(1, 25, rng.integers(1, 6))
            group = np.repeat(np.arange(len(sizes)), sizes)
            z = math.sqrt(share) * rng.normal(size=len(sizes))[group]
            frames.append((z + math.sqrt(1 - share) * rng.normal(size=len(group)), group))
        assert abs(shared_error_share(frames) - share) < 0.04
    assert shared_error_share([(np.zeros(2), np.zeros(2))]) == 0.0  # no group of three


def test_line_points_are_matched_to_their_field_line(frame):
    """Points on the halfway line and on the centre circle, seen from the own half."""
    f = frame(x=-1.5, tilt=0.3)
    scene = Scene(f)
    lines = FieldGeometry().lines
    halfway = next(i for i, (a, b) in enumerate(lines) if a[0] == b[0] == 0.0)
    on_halfway = np.array([[1.5, 0.3], [1.5, -0.2]])  # body frame: x = 0 on the field
    on_circle = np.array([[1.5 - 0.625, 0.0]])
    matches = line_point_matches(scene, np.vstack([on_halfway, on_circle]))
    assert matches[:, 2].tolist() == [halfway, halfway, len(lines)]
    assert np.allclose(matches[:, 1], 0.0, atol=1e-9)


def test_a_random_walk_moves_one_robot_smoothly():
    rng = np.random.default_rng(2)
    for _ in range(20):
        frames = random_walk(rng, 4)
        assert [f.time for f in frames] == pytest.approx([1.0, 1.1, 1.2, 1.3])
        steps = [view_change(a, b) for a, b in zip(frames, frames[1:], strict=False)]
        assert max(steps) < 0.25  # turn, tilt and walk of one step
        assert frames[0].robots[1:] == frames[-1].robots[1:] and frames[0].ball == frames[-1].ball
        assert all(f.robots[0].pose == f.pose for f in frames)
