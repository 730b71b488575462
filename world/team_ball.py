"""The team ball from several Kalman filters (GermanTeam 2008, section 4).

Every ball estimate a teammate sends (mean and covariance in field coordinates) is checked for
valid coordinates, then fused into the filter whose mean lies within ``gate_distance`` of it,
or starts a new filter. All filters are time-updated every iteration; one without a
measurement for ``max_missed`` iterations is dropped. The team ball is the filter with the
smallest variance, so a teammate with a wrong self-localisation only feeds a hypothesis of its
own.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from sim2d.field import FieldGeometry
from world.messages import BallMessage


@dataclass(frozen=True)
class TeamBallConfig:
    gate_distance: float = 1.0  # m between a message's mean and a filter's mean
    max_missed: int = 10  # iterations without a measurement before a filter is dropped
    accel_noise: float = 4.0  # m/s^2: process noise of the ball's velocity (kicks)
    position_noise: float = 0.0  # m^2/s: random walk of the position on top
    friction: float = 0.8  # 1/s, as in the own ball model
    initial_speed_sigma: float = 0.5  # m/s for a new filter
    field_margin: float = 0.5  # valid coordinates lie at most this far outside the lines
    max_variance: float = 25.0  # m^2: a message claiming less certainty is not valid


class BallFilter:
    """A Kalman filter of the ball's field position and velocity, started on one message."""

    def __init__(self, z: np.ndarray, R: np.ndarray, speed_sigma: float) -> None:
        self.x = np.array([z[0], z[1], 0.0, 0.0])
        self.P = np.zeros((4, 4))
        self.P[:2, :2] = R
        self.P[2, 2] = self.P[3, 3] = speed_sigma**2
        self.missed = 0
        self.measurements = 1

    @property
    def position(self) -> tuple[float, float]:
        return float(self.x[0]), float(self.x[1])

    @property
    def variance(self) -> float:
        return float(self.P[0, 0] + self.P[1, 1])

    def time_update(
        self, dt: float, friction: float, accel_noise: float, position_noise: float = 0.0
    ) -> None:
        decay = math.exp(-friction * dt)
        F = np.eye(4)
        F[0, 2] = F[1, 3] = (1.0 - decay) / friction if friction > 0 else dt
        F[2, 2] = F[3, 3] = decay
        q = accel_noise**2
        walk = position_noise * dt
        Q = np.diag([0.25 * dt**4 * q + walk, 0.25 * dt**4 * q + walk, dt * dt * q, dt * dt * q])
        self.x = F @ self.x
        self.P = F @ self.P @ F.T + Q
        self.missed += 1

    def distance(self, z: np.ndarray, age: float) -> float:
        """Between an observation ``age`` seconds old and where this filter had the ball."""
        x = self.x
        return math.hypot(x[0] - age * x[2] - z[0], x[1] - age * x[3] - z[1])

    def aged(self, z: np.ndarray, R: np.ndarray, age: float) -> tuple[np.ndarray, np.ndarray]:
        """An old observation moved forward by the filter's velocity, its covariance widened
        by the velocity's uncertainty over that time."""
        if age <= 0.0:
            return z, R
        return z + age * self.x[2:], R + age * age * self.P[2:, 2:]

    def measure(self, z: np.ndarray, R: np.ndarray) -> None:
        """Fuse one position measurement."""
        y = z - self.x[:2]
        S = self.P[:2, :2] + R
        K = self.P[:, :2] @ np.linalg.inv(S)
        self.x = self.x + K @ y
        self.P = self.P - K @ self.P[:2, :]
        self.missed = 0
        self.measurements += 1


@dataclass(frozen=True)
class TeamBall:
    position: tuple[float, float]
    covariance: tuple[float, float, float]
    hypotheses: int  # filters alive
    measurements: int  # measurements the chosen filter has fused


class TeamBallModel:
    def __init__(
        self, config: TeamBallConfig | None = None, field_geometry: FieldGeometry | None = None
    ) -> None:
        self.config = config or TeamBallConfig()
        self.field = field_geometry or FieldGeometry()
        self.filters: list[BallFilter] = []
        self.rejected = 0  # messages with invalid coordinates or covariance

    def valid(self, m: BallMessage) -> bool:
        (x, y), (cxx, cxy, cyy) = m.position, m.covariance
        if not all(math.isfinite(v) for v in (x, y, cxx, cxy, cyy)):
            return False
        if not self.field.inside((x, y), self.config.field_margin):
            return False
        det = cxx * cyy - cxy * cxy
        return cxx > 0 and cyy > 0 and det > 0 and cxx + cyy <= self.config.max_variance

    def update(self, messages: list[BallMessage], dt: float) -> TeamBall | None:
        """One iteration: time update, then every valid message as a measurement."""
        cfg = self.config
        for f in self.filters:
            f.time_update(dt, cfg.friction, cfg.accel_noise, cfg.position_noise)
        for m in messages:
            if not self.valid(m):
                self.rejected += 1
                continue
            z, R = self._measurement(m)
            near = min(self.filters, key=lambda f: f.distance(z, m.age), default=None)
            if near is not None and near.distance(z, m.age) <= cfg.gate_distance:
                near.measure(*near.aged(z, R, m.age))
            else:
                self.filters.append(BallFilter(z, R, cfg.initial_speed_sigma))
        # "not updated by a measurement within max_missed iterations": erased
        self.filters = [f for f in self.filters if f.missed < cfg.max_missed]
        return self.best()

    @staticmethod
    def _measurement(m: BallMessage) -> tuple[np.ndarray, np.ndarray]:
        (zx, zy), (rxx, rxy, ryy) = m.position, m.covariance
        return np.array([zx, zy]), np.array([[rxx, rxy], [rxy, ryy]])

    def best(self) -> TeamBall | None:
        """The filter with the smallest variance."""
        if not self.filters:
            return None
        f = min(self.filters, key=lambda f: f.variance)
        P = f.P
        cov = (float(P[0, 0]), float(P[0, 1]), float(P[1, 1]))
        return TeamBall(f.position, cov, len(self.filters), f.measurements)
