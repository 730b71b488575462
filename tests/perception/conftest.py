"""SensorFrames built by hand for perception tests (no simulator needed)."""

from __future__ import annotations

import pytest

from sim2d.controller import HeadState, Pose2D, RobotId, RobotTruth, SensorFrame, SoundEmission

ME = RobotId("red", 2)


def make_frame(
    x: float = 0.0,
    y: float = 0.0,
    theta: float = 0.0,
    *,
    pan: float = 0.0,
    tilt: float = 0.15,
    height: float = 0.22,
    ball: tuple[float, float] = (1.0, 0.0),
    others: tuple[tuple[str, int, float, float], ...] = (),
    sounds: tuple[SoundEmission, ...] = (),
    time: float = 0.0,
    me: RobotId = ME,
) -> SensorFrame:
    """A frame for robot ``me`` at (x, y, theta); ``others`` are (team, number, x, y)."""
    robots = [RobotTruth(me, Pose2D(x, y, theta))]
    robots += [RobotTruth(RobotId(t, n), Pose2D(px, py, 0.0)) for t, n, px, py in others]
    return SensorFrame(
        time, Pose2D(x, y, theta), HeadState(pan, tilt, height), ball, tuple(robots), sounds
    )


@pytest.fixture
def frame():
    """The ``make_frame`` builder."""
    return make_frame
