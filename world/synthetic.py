"""Seeded synthetic runs for evaluating the world models: trajectories, odometry, percepts.

A small stand-in for the simulator and the camera (tests and benchmarks only): robots walk to
random waypoints while the head scans; percepts are the visible field features with Gaussian
noise of the ``SensorNoise`` sigmas, plus rare outlier line points.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from perception.percepts import BallPercept, LandmarkPercept, LinePoint, Percepts
from sim2d.controller import Pose2D
from sim2d.field import FieldGeometry
from sim2d.geometry import to_body, to_field, wrap_angle
from world.localization.noise import SensorNoise


@dataclass
class SyntheticCamera:
    geometry: FieldGeometry = field(default_factory=FieldGeometry)
    noise: SensorNoise = field(default_factory=SensorNoise)
    fov: float = math.radians(56.9)
    min_range: float = 0.15
    line_range: float = 2.5
    landmark_range: float = 7.5
    ball_range: float = 4.0
    max_line_points: int = 12
    outlier_rate: float = 0.01
    spacing: float = 0.05

    def __post_init__(self) -> None:
        samples: list[tuple[float, float]] = []
        for (ax, ay), (bx, by) in self.geometry.lines:
            n = max(2, int(math.hypot(bx - ax, by - ay) / self.spacing))
            samples += [(ax + (bx - ax) * i / n, ay + (by - ay) * i / n) for i in range(n + 1)]
        for (cx, cy), r in self.geometry.circles:
            n = int(2 * math.pi * r / self.spacing)
            samples += [
                (cx + r * math.cos(2 * math.pi * i / n), cy + r * math.sin(2 * math.pi * i / n))
                for i in range(n)
            ]
        self._line_samples = np.array(samples)

    def _visible(self, distance: float, bearing: float, pan: float, reach: float) -> bool:
        in_range = self.min_range <= distance <= reach
        return in_range and abs(wrap_angle(bearing - pan)) <= self.fov / 2

    def perceive(
        self,
        pose: Pose2D,
        pan: float,
        rng: np.random.Generator,
        time: float = 0.0,
        ball: tuple[float, float] | None = None,
    ) -> Percepts:
        nz = self.noise
        me = (pose.x, pose.y, pose.theta)

        def body(px: float, py: float) -> tuple[float, float]:
            bx, by = to_body(me, px, py)
            return math.hypot(bx, by), math.atan2(by, bx)

        out = Percepts(time=time)
        for mark in self.geometry.landmarks:
            d, b = body(*mark.position)
            if self._visible(d, b, pan, self.landmark_range):
                out.landmarks.append(
                    LandmarkPercept(
                        mark.name,
                        mark.kind,
                        max(0.05, d + rng.normal(0.0, nz.landmark_distance(d))),
                        b + rng.normal(0.0, nz.landmark_bearing),
                    )
                )
        if ball is not None:
            d, b = body(*ball)
            if self._visible(d, b, pan, self.ball_range):
                out.ball = BallPercept(
                    max(0.05, d + rng.normal(0.0, nz.ball_distance(d))),
                    b + rng.normal(0.0, nz.ball_bearing),
                )
        pts = self._line_samples - (pose.x, pose.y)
        c, s = math.cos(pose.theta), math.sin(pose.theta)
        bx, by = c * pts[:, 0] + s * pts[:, 1], -s * pts[:, 0] + c * pts[:, 1]
        dist, bear = np.hypot(bx, by), np.arctan2(by, bx)
        ok = (dist >= self.min_range) & (dist <= self.line_range)
        ok &= np.abs((bear - pan + np.pi) % (2 * np.pi) - np.pi) <= self.fov / 2
        idx = np.flatnonzero(ok)
        if len(idx) > self.max_line_points:
            idx = rng.choice(idx, self.max_line_points, replace=False)
        for i in idx:
            d, b = float(dist[i]), float(bear[i])
            if rng.random() < self.outlier_rate:
                d, b = rng.uniform(0.2, self.line_range), pan + rng.uniform(-0.4, 0.4)
            d = max(0.05, d + rng.normal(0.0, nz.line_distance(d)))
            b += rng.normal(0.0, nz.line_bearing)
            out.line_points.append(LinePoint(d * math.cos(b), d * math.sin(b)))
        return out


@dataclass
class Walker:
    """A robot walking to random waypoints with noisy, accumulated odometry."""

    rng: np.random.Generator
    pose: Pose2D
    geometry: FieldGeometry = field(default_factory=FieldGeometry)
    speed: float = 0.3
    turn_rate: float = 1.5
    odometry_noise: float = 0.05  # relative sigma of translation and rotation
    odometry: Pose2D = field(default_factory=Pose2D)

    def __post_init__(self) -> None:
        self.target = self._waypoint()

    def _waypoint(self) -> tuple[float, float]:
        f = self.geometry
        return (
            float(self.rng.uniform(-f.half_length + 0.3, f.half_length - 0.3)),
            float(self.rng.uniform(-f.half_width + 0.3, f.half_width - 0.3)),
        )

    def step(self, dt: float) -> Pose2D:
        """Advance the true pose; returns the body-frame true motion of this step."""
        p = self.pose
        tx, ty = self.target
        if math.hypot(tx - p.x, ty - p.y) < 0.2:
            self.target = self._waypoint()
        heading = math.atan2(ty - p.y, tx - p.x)
        turn = max(-self.turn_rate * dt, min(self.turn_rate * dt, wrap_angle(heading - p.theta)))
        forward = self.speed * dt * max(0.0, math.cos(wrap_angle(heading - p.theta)))
        self.teleport(
            Pose2D(
                p.x + forward * math.cos(p.theta),
                p.y + forward * math.sin(p.theta),
                wrap_angle(p.theta + turn),
            )
        )
        self._accumulate(forward, 0.0, turn)
        return Pose2D(forward, 0.0, turn)

    def teleport(self, pose: Pose2D) -> None:
        self.pose = pose

    def _accumulate(self, dx: float, dy: float, dtheta: float) -> None:
        n = self.odometry_noise
        dx *= 1.0 + self.rng.normal(0.0, n)
        dtheta = dtheta * (1.0 + self.rng.normal(0.0, n)) + self.rng.normal(0.0, 0.002)
        o = self.odometry
        x, y = to_field((o.x, o.y, o.theta), dx, dy)
        self.odometry = Pose2D(x, y, o.theta + dtheta)
