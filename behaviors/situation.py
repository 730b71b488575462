"""What motion knows between two cognition cycles, carried on by odometry."""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass

from behaviors.options import AgentOptions
from perception.percepts import RobotPercept
from sim2d.controller import Pose2D
from sim2d.geometry import to_body, to_field, wrap_angle
from world import WorldState, odometry_delta


@dataclass(frozen=True)
class Situation:
    """What motion needs between cognition cycles: pose, ball and obstacles (body frame)."""

    time: float
    odometry: Pose2D  # the accumulated odometry at ``time``
    pose: tuple[float, float, float]  # field frame
    ball: tuple[float, float] | None  # body frame
    ball_velocity: tuple[float, float]  # body frame
    seen_at: float  # when the own camera last saw the ball
    obstacles: tuple[tuple[float, float], ...]
    opponents: tuple[tuple[float, float], ...] = ()  # the obstacles that are opponents

    def moved(self, odometry: Pose2D, time: float) -> Situation:
        """The situation after the motion the odometry measured since (the ball rolls on)."""
        d = odometry_delta(self.odometry, odometry)
        step = (d.x, d.y, d.theta)  # the robot's motion: the new body frame in the old one
        pose = (*to_field(self.pose, d.x, d.y), wrap_angle(self.pose[2] + d.theta))
        turn = (0.0, 0.0, d.theta)

        def body(p: tuple[float, float]) -> tuple[float, float]:
            return to_body(step, p[0], p[1])

        ball = None
        if self.ball is not None:
            dt = time - self.time
            vx, vy = self.ball_velocity
            ball = body((self.ball[0] + vx * dt, self.ball[1] + vy * dt))
        vx, vy = self.ball_velocity
        velocity = to_body(turn, vx, vy)
        obstacles = tuple(body(o) for o in self.obstacles)
        opponents = tuple(body(o) for o in self.opponents)
        return Situation(time, odometry, pose, ball, velocity, self.seen_at, obstacles, opponents)


def situation_at(
    time: float,
    odometry: Pose2D,
    state: WorldState,
    ball_body: tuple[float, float] | None,
    robots: Sequence[RobotPercept],
    team: str,
    options: AgentOptions,
) -> Situation:
    """The situation a cognition cycle leaves to motion: the world state, the ball in the body
    frame (``behaviors.inputs.ball_in_body``) and the robots the camera sees close by."""
    pose, own = state.pose, state.ball
    fresh = own.valid and own.seen_age < options.ball_seen_within
    near = [r for r in robots if r.distance < options.obstacle_radius]
    obstacles = tuple(
        (r.distance * math.cos(r.bearing), r.distance * math.sin(r.bearing)) for r in near
    )
    opponents = tuple(o for o, r in zip(obstacles, near, strict=True) if r.team != team)
    return Situation(
        time=time,
        odometry=odometry,
        pose=(pose.x, pose.y, pose.theta),
        ball=ball_body,
        ball_velocity=own.velocity if fresh else (0.0, 0.0),
        seen_at=time - own.seen_age if own.valid else -math.inf,
        obstacles=obstacles,
        opponents=opponents,
    )
