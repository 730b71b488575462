"""The robot's own ball model: a Kalman filter on ball percepts and odometry.

The state is the ball's position and velocity in the body frame; rolling friction slows the
ball exponentially. Odometry moves the state into the new body frame. Percepts far off the
prediction are gated out; when they keep coming the ball has moved (a kick, a referee) and the
filter restarts on the percept.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from perception.percepts import BallPercept
from sim2d.controller import Pose2D
from world.frames import PoseUncertainty, field_point
from world.kalman import Cov2, RollingBall, rotate
from world.localization.noise import SensorNoise


@dataclass(frozen=True)
class BallModelConfig:
    friction: float = 0.8  # 1/s: the velocity decays as exp(-friction * t)
    accel_noise: float = 1.0  # m/s^2, process noise of the velocity
    odometry_noise: float = 0.05  # relative error of the odometry motion
    gate: float = 16.0  # Mahalanobis distance squared beyond which a percept is an outlier
    reset_after: int = 3  # consecutive gated percepts that restart the filter
    max_inflation: float = 100.0  # a gated percept scales the covariance by up to this
    lost_after: float = 3.0  # seconds without a percept after which the ball is "lost"
    initial_speed_sigma: float = 1.0
    max_speed: float = 5.0


@dataclass(frozen=True)
class BallEstimate:
    position: tuple[float, float]  # body frame, m
    velocity: tuple[float, float]  # body frame, m/s
    field_position: tuple[float, float]
    field_velocity: tuple[float, float]
    field_covariance: tuple[float, float, float]  # xx, xy, yy in the field frame
    field_velocity_covariance: tuple[float, float, float]
    seen_age: float  # seconds since the last accepted percept (inf: never)
    valid: bool  # False before the first percept and once the ball is lost


class BallModel:
    def __init__(
        self, config: BallModelConfig | None = None, noise: SensorNoise | None = None
    ) -> None:
        self.config = config or BallModelConfig()
        self.noise = noise or SensorNoise()
        self.filter = RollingBall(0.0, 0.0, (100.0, 0.0, 100.0), 10.0)
        self.initialised = False
        self.seen_age = math.inf
        self.gated = 0  # consecutive gated percepts
        self.rejected = 0  # all gated percepts

    @property
    def x(self) -> list[float]:
        """The state: body-frame position and velocity (x, y, vx, vy)."""
        return self.filter.x

    @property
    def P(self) -> list[list[float]]:
        """The state's covariance (4x4)."""
        return self.filter.P

    def predict(self, odometry: Pose2D, dt: float) -> None:
        """Friction over ``dt``, then the robot's own body-frame motion ``odometry``."""
        self.seen_age += dt
        if not self.initialised:
            return
        cfg, kf = self.config, self.filter
        q = cfg.accel_noise**2
        dt2 = dt * dt
        kf.predict(dt, cfg.friction, 0.25 * dt2 * dt2 * q, dt2 * q)
        kf.change_frame(odometry.x, odometry.y, odometry.theta)
        n = cfg.odometry_noise
        moved = math.hypot(odometry.x, odometry.y)
        dist = math.hypot(kf.x[0], kf.x[1])
        s_pos = (n * moved) ** 2 + (n * abs(odometry.theta) * dist) ** 2
        P = kf.P
        P[0][0] += s_pos
        P[1][1] += s_pos

    def measurement(
        self, percept: BallPercept, distance_scale: float = 1.0
    ) -> tuple[float, float, Cov2]:
        """The percept as a body point (x, y) with its covariance (the distance spread times
        ``distance_scale``)."""
        noise = self.noise
        d, b = noise.correct("ball", percept.distance), percept.bearing
        sd = distance_scale * noise.distance_sigma("ball", d)
        sb = d * noise.bearing_sigma("ball", d)
        c, s = math.cos(b), math.sin(b)
        return d * c, d * s, rotate((sd * sd, 0.0, sb * sb), c, s)

    def update(self, percept: BallPercept) -> bool:
        """Fuse one percept; False when it was gated out as an outlier."""
        zx, zy, r = self.measurement(percept)
        if not self.initialised:
            self._start(zx, zy, r)
            return True
        cfg, kf = self.config, self.filter
        nis = kf.nis(zx, zy, r)
        if nis > cfg.gate:
            self.gated += 1
            if self.gated >= cfg.reset_after:
                self._start(zx, zy, r)
                return True
            self.rejected += 1
            # a surprise: the ball may have been kicked, so trust the prediction less
            kf.scale(min(4.0 * nis / cfg.gate, cfg.max_inflation))
            return False
        kf.correct(zx, zy, r)
        x = kf.x
        speed = math.hypot(x[2], x[3])
        if speed > cfg.max_speed:
            x[2] *= cfg.max_speed / speed
            x[3] *= cfg.max_speed / speed
        self.gated, self.seen_age = 0, 0.0
        return True

    def _start(self, zx: float, zy: float, r: Cov2) -> None:
        self.filter = RollingBall(zx, zy, r, self.config.initial_speed_sigma)
        self.initialised, self.gated, self.seen_age = True, 0, 0.0

    def estimate(
        self, pose: Pose2D, pose_sigma: PoseUncertainty | tuple[float, float] = (0.0, 0.0)
    ) -> BallEstimate:
        """The ball in both frames; ``pose_sigma`` (the robot's own localisation uncertainty,
        or the older (position m, heading rad) pair) widens the field covariance."""
        (bx, by, vx, vy), P = self.filter.x, self.filter.P
        c, s = math.cos(pose.theta), math.sin(pose.theta)
        fx, fy, cov = field_point(
            bx, by, (P[0][0], P[0][1], P[1][1]), pose, PoseUncertainty.of(pose_sigma)
        )
        valid = self.initialised and self.seen_age <= self.config.lost_after
        return BallEstimate(
            (bx, by),
            (vx, vy),
            (fx, fy),
            (c * vx - s * vy, s * vx + c * vy),
            cov,
            rotate((P[2][2], P[2][3], P[3][3]), c, s),
            self.seen_age,
            valid,
        )
