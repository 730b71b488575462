"""The robot's own ball model: a Kalman filter on ball percepts and odometry.

The state is the ball's position and velocity in the body frame; rolling friction slows the
ball exponentially. Odometry moves the state into the new body frame. Percepts far off the
prediction are gated out; when they keep coming the ball has moved (a kick, a referee) and the
filter restarts on the percept.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from perception.percepts import BallPercept
from sim2d.controller import Pose2D
from world.frames import PoseUncertainty, rotation, to_field
from world.localization.noise import SensorNoise


@dataclass(frozen=True)
class BallConfig:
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
    def __init__(self, config: BallConfig | None = None, noise: SensorNoise | None = None) -> None:
        self.config = config or BallConfig()
        self.noise = noise or SensorNoise()
        self.x = np.zeros(4)
        self.P = np.eye(4) * 100.0
        self.initialised = False
        self.seen_age = math.inf
        self.gated = 0  # consecutive gated percepts
        self.rejected = 0  # all gated percepts

    def predict(self, odometry: Pose2D, dt: float) -> None:
        """Friction over ``dt``, then the robot's own body-frame motion ``odometry``."""
        self.seen_age += dt
        if not self.initialised:
            return
        cfg = self.config
        decay = math.exp(-cfg.friction * dt)
        travel = (1.0 - decay) / cfg.friction if cfg.friction > 0 else dt
        F = np.eye(4)
        F[0, 2] = F[1, 3] = travel
        F[2, 2] = F[3, 3] = decay
        q = cfg.accel_noise**2
        Q = np.diag([0.25 * dt**4 * q, 0.25 * dt**4 * q, dt**2 * q, dt**2 * q])
        x, P = F @ self.x, F @ self.P @ F.T + Q
        R = rotation(-odometry.theta)
        J = np.zeros((4, 4))
        J[:2, :2] = J[2:, 2:] = R
        x[:2] = R @ (x[:2] - (odometry.x, odometry.y))
        x[2:] = R @ x[2:]
        moved = math.hypot(odometry.x, odometry.y)
        n = cfg.odometry_noise
        dist = math.hypot(x[0], x[1])
        s_pos = (n * moved) ** 2 + (n * abs(odometry.theta) * dist) ** 2
        self.x = x
        self.P = J @ P @ J.T + np.diag([s_pos, s_pos, 0.0, 0.0])

    def measurement(
        self, percept: BallPercept, distance_scale: float = 1.0
    ) -> tuple[np.ndarray, np.ndarray]:
        """The percept as a body point with its covariance (the distance spread times
        ``distance_scale``)."""
        d, b = self.noise.correct("ball", percept.distance), percept.bearing
        sd = distance_scale * self.noise.distance_sigma("ball", d)
        sb = d * self.noise.bearing_sigma("ball", d)
        R = rotation(b)
        return np.array([d * math.cos(b), d * math.sin(b)]), R @ np.diag([sd * sd, sb * sb]) @ R.T

    def update(self, percept: BallPercept) -> bool:
        """Fuse one percept; False when it was gated out as an outlier."""
        z, Rz = self.measurement(percept)
        if not self.initialised:
            self._start(z, Rz)
            return True
        H = np.zeros((2, 4))
        H[0, 0] = H[1, 1] = 1.0
        y = z - self.x[:2]
        S = self.P[:2, :2] + Rz
        nis = float(y @ np.linalg.solve(S, y))
        if nis > self.config.gate:
            self.gated += 1
            if self.gated >= self.config.reset_after:
                self._start(z, Rz)
                return True
            self.rejected += 1
            # a surprise: the ball may have been kicked, so trust the prediction less
            self.P = self.P * min(4.0 * nis / self.config.gate, self.config.max_inflation)
            return False
        K = self.P @ H.T @ np.linalg.inv(S)
        self.x = self.x + K @ y
        self.P = (np.eye(4) - K @ H) @ self.P
        speed = math.hypot(self.x[2], self.x[3])
        if speed > self.config.max_speed:
            self.x[2:] *= self.config.max_speed / speed
        self.gated, self.seen_age = 0, 0.0
        return True

    def _start(self, z: np.ndarray, Rz: np.ndarray) -> None:
        self.x = np.array([z[0], z[1], 0.0, 0.0])
        self.P = np.zeros((4, 4))
        self.P[:2, :2] = Rz
        self.P[2, 2] = self.P[3, 3] = self.config.initial_speed_sigma**2
        self.initialised, self.gated, self.seen_age = True, 0, 0.0

    def estimate(
        self, pose: Pose2D, pose_sigma: PoseUncertainty | tuple[float, float] = (0.0, 0.0)
    ) -> BallEstimate:
        """The ball in both frames; ``pose_sigma`` (the robot's own localisation uncertainty,
        or the older (position m, heading rad) pair) widens the field covariance."""
        R = rotation(pose.theta)
        body, vel = self.x[:2], self.x[2:]
        fp, C = to_field(body, self.P[:2, :2], pose, PoseUncertainty.of(pose_sigma))
        fv = R @ vel
        V = R @ self.P[2:, 2:] @ R.T
        valid = self.initialised and self.seen_age <= self.config.lost_after
        return BallEstimate(
            (float(body[0]), float(body[1])),
            (float(vel[0]), float(vel[1])),
            (float(fp[0]), float(fp[1])),
            (float(fv[0]), float(fv[1])),
            (float(C[0, 0]), float(C[0, 1]), float(C[1, 1])),
            (float(V[0, 0]), float(V[0, 1]), float(V[1, 1])),
            self.seen_age,
            valid,
        )
