"""Odometry arrives accumulated in the robot's own frame; the models want per-step motion."""

from __future__ import annotations

import math

from sim2d.controller import Pose2D


def _wrap(a: float) -> float:
    return (a + math.pi) % (2 * math.pi) - math.pi


def odometry_delta(previous: Pose2D, current: Pose2D) -> Pose2D:
    """The body-frame motion between two accumulated odometry poses."""
    dx, dy = current.x - previous.x, current.y - previous.y
    c, s = math.cos(previous.theta), math.sin(previous.theta)
    return Pose2D(c * dx + s * dy, -s * dx + c * dy, _wrap(current.theta - previous.theta))
