"""The team ball from several Kalman filters (GermanTeam 2008, section 4).

Every ball estimate a teammate sends (mean and covariance in field coordinates) is checked for
valid coordinates, then fused into the filter whose mean lies within ``gate_distance`` of it,
or starts a new filter. All filters are time-updated every iteration; one without a
measurement for ``max_missed`` iterations is dropped. The team ball is the filter with the
smallest variance, so a teammate with a wrong self-localisation only feeds a hypothesis of its
own.

The smallest variance alone cannot tell one mislocalised robot from one correct robot when each
is the only one seeing the ball: the closer one wins. So the model remembers who disagrees with
the majority (the filter fed by the most senders, at least ``corroboration`` others): a sender
whose net count of such disagreements reaches ``distrust_after`` has ``distrust_variance`` added
to its messages, so its lone hypothesis loses on variance; agreeing again wins the trust back.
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
    corroboration: int = 2  # other senders of the majority filter needed to judge one sender
    distrust_after: int = 3  # net disagreements after which a sender's messages are widened
    distrust_memory: int = 30  # the net count saturates here (agreements count it down)
    distrust_variance: float = 1.0  # m^2 added in x and y to a distrusted sender (0: never)
    agree_gate: float = 9.0  # squared Mahalanobis distance to the majority filter: agreeing
    sender_window: int = 10  # iterations a sender counts as feeding a filter after its message


class BallFilter:
    """A Kalman filter of the ball's field position and velocity, started on one message."""

    def __init__(self, z: np.ndarray, R: np.ndarray, speed_sigma: float) -> None:
        self.x = np.array([z[0], z[1], 0.0, 0.0])
        self.P = np.zeros((4, 4))
        self.P[:2, :2] = R
        self.P[2, 2] = self.P[3, 3] = speed_sigma**2
        self.missed = 0
        self.measurements = 1
        self.senders: dict[int, int] = {}  # sender -> iteration of its last measurement here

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

    def fed_by(self, now: int, window: int, besides: int | None = None) -> int:
        """Senders (other than ``besides``) that fed this filter in the last ``window``
        iterations."""
        return sum(1 for s, t in self.senders.items() if s != besides and now - t < window)

    def mahalanobis(self, z: np.ndarray, R: np.ndarray, age: float) -> float:
        """Squared Mahalanobis distance of an observation ``age`` seconds old to this filter."""
        z, R = self.aged(z, R, age)
        y = z - self.x[:2]
        return float(y @ np.linalg.solve(self.P[:2, :2] + R, y))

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
    distrusted: tuple[int, ...] = ()  # senders whose messages are widened (see the module)


class TeamBallModel:
    def __init__(
        self, config: TeamBallConfig | None = None, field_geometry: FieldGeometry | None = None
    ) -> None:
        self.config = config or TeamBallConfig()
        self.field = field_geometry or FieldGeometry()
        self.filters: list[BallFilter] = []
        self.rejected = 0  # messages with invalid coordinates or covariance
        self.iteration = 0
        self.disagreements: dict[int, int] = {}  # sender -> net disagreements (see module)

    def distrusted(self, sender: int) -> bool:
        cfg = self.config
        return cfg.distrust_variance > 0 and self.disagreements.get(sender, 0) >= cfg.distrust_after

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
        self.iteration += 1
        for f in self.filters:
            f.time_update(dt, cfg.friction, cfg.accel_noise, cfg.position_noise)
        fed: list[tuple[BallMessage, BallFilter]] = []
        for m in messages:
            if not self.valid(m):
                self.rejected += 1
                continue
            z, R = self._measurement(m)
            if self.distrusted(m.sender):
                R = R + np.eye(2) * cfg.distrust_variance
            near = min(self.filters, key=lambda f: f.distance(z, m.age), default=None)
            if near is not None and near.distance(z, m.age) <= cfg.gate_distance:
                near.measure(*near.aged(z, R, m.age))
            else:
                near = BallFilter(z, R, cfg.initial_speed_sigma)
                self.filters.append(near)
            near.senders[m.sender] = self.iteration
            fed.append((m, near))
        # "not updated by a measurement within max_missed iterations": erased
        self.filters = [f for f in self.filters if f.missed < cfg.max_missed]
        self._judge(fed)
        return self.best()

    def _judge(self, fed: list[tuple[BallMessage, BallFilter]]) -> None:
        """Against the filter most senders feed, when enough other senders corroborate it: a
        sender that fed another filter disagrees; one whose message is close to it by its own
        claimed covariance agrees (near the mirror point, e.g. at the centre spot, a message
        falls within the gate without agreeing)."""
        cfg, now = self.config, self.iteration
        ref = max(
            self.filters,
            key=lambda f: (f.fed_by(now, cfg.sender_window), -f.variance),
            default=None,
        )
        if ref is None:
            return
        for m, f in fed:
            if ref.fed_by(now, cfg.sender_window, m.sender) < cfg.corroboration:
                continue
            count = self.disagreements.get(m.sender, 0)
            if f is not ref:
                count += 1
            elif ref.mahalanobis(*self._measurement(m), m.age) <= cfg.agree_gate:
                count -= 1
            self.disagreements[m.sender] = max(0, min(cfg.distrust_memory, count))

    @staticmethod
    def _measurement(m: BallMessage) -> tuple[np.ndarray, np.ndarray]:
        (zx, zy), (rxx, rxy, ryy) = m.position, m.covariance
        return np.array([zx, zy]), np.array([[rxx, rxy], [rxy, ryy]])

    def _best_filter(self) -> BallFilter | None:
        return min(self.filters, key=lambda f: f.variance, default=None)

    def best(self) -> TeamBall | None:
        """The filter with the smallest variance."""
        f = self._best_filter()
        if f is None:
            return None
        P = f.P
        cov = (float(P[0, 0]), float(P[0, 1]), float(P[1, 1]))
        distrusted = tuple(sorted(s for s in self.disagreements if self.distrusted(s)))
        return TeamBall(f.position, cov, len(self.filters), f.measurements, distrusted)
