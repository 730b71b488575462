"""Odometry arrives accumulated in the robot's own frame; the models want per-step motion."""

from __future__ import annotations

from sim2d.controller import Pose2D
from sim2d.geometry import to_body, wrap_angle


def odometry_delta(previous: Pose2D, current: Pose2D) -> Pose2D:
    """The body-frame motion between two accumulated odometry poses."""
    dx, dy = to_body((previous.x, previous.y, previous.theta), current.x, current.y)
    return Pose2D(dx, dy, wrap_angle(current.theta - previous.theta))
