"""Comparing percepts with the truth: what the benchmarks count."""

from __future__ import annotations

import math

from perception.evaluate import gross_landmark_errors
from perception.percepts import LandmarkPercept, Percepts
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
