"""The team ball from several Kalman filters (GermanTeam 2008, section 4).

Every ball estimate a teammate sends (mean and covariance in field coordinates) is checked for
valid coordinates, then fused into the filter whose mean lies within ``gate_distance`` of it,
or starts a new filter. All filters are time-updated every iteration; one without a
measurement for ``max_missed`` iterations is dropped. The team ball is the filter with the
smallest variance, so a teammate with a wrong self-localisation only feeds a hypothesis of its
own.

A ball rolls smoothly between kicks, so each filter is a steady filter with little process
noise, which averages the senders' percept and pose errors over many iterations, beside a kick
tracker with much process noise fed the same measurements. When the two disagree by more than
``kick_gate`` (squared Mahalanobis distance by the tracker's covariance), the ball was kicked or
bounced: the steady filter takes over the tracker's state. One filter with the tracker's process
noise alone follows every kick but averages over a few iterations only; one with the steady
noise alone lags behind a kick for a second.

The smallest variance alone cannot tell one mislocalised robot from one correct robot when each
is the only one seeing the ball: the closer one wins. So the model remembers who disagrees with
the majority (the filter fed by the most senders, at least ``corroboration`` others): a sender
whose net count of such disagreements reaches ``distrust_after`` has ``distrust_variance`` added
to its messages, so its lone hypothesis loses on variance; agreeing again wins the trust back.
A sender whose pose is a little off feeds the majority filter with a constant offset: its
message counts as a disagreement too when it lies beyond ``disagree_gate`` (squared Mahalanobis
distance by its own claimed covariance) while at least ``corroboration`` others feed that
filter, so that once distrusted it no longer drags the steady filter towards its offset.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from sim2d.field import FieldGeometry
from world.kalman import Cov2, RollingBall
from world.messages import BallMessage

Point = tuple[float, float]


@dataclass(frozen=True)
class TeamBallConfig:
    gate_distance: float = 1.0  # m between a message's mean and a filter's mean
    max_missed: int = 10  # iterations without a measurement before a filter is dropped
    accel_noise: float = 6.0  # m/s^2: process noise of the kick tracker's velocity
    steady_accel_noise: float = 0.25  # m/s^2 of the steady filter (0: the tracker alone)
    kick_gate: float = 4.0  # squared Mahalanobis distance steady-to-tracker: a kick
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
    # squared Mahalanobis distance (by the sender's claimed covariance) beyond which a message
    # fed into the majority filter disagrees with it (0: only another filter disagrees)
    disagree_gate: float = 16.0


class BallFilter(RollingBall):
    """A Kalman filter of the ball's field position and velocity, started on one message;
    with ``steady``, its kick ``tracker`` beside it (see the module)."""

    __slots__ = ("missed", "measurements", "senders", "tracker", "kicks")

    def __init__(self, z: Point, r: Cov2, speed_sigma: float, steady: bool = False) -> None:
        super().__init__(z[0], z[1], r, speed_sigma)
        self.tracker = RollingBall(z[0], z[1], r, speed_sigma) if steady else None
        self.kicks = 0
        self.missed = 0
        self.measurements = 1
        self.senders: dict[int, int] = {}  # sender -> iteration of its last measurement here

    @property
    def position(self) -> Point:
        return self.x[0], self.x[1]

    @property
    def variance(self) -> float:
        """What the smallest-variance rule compares: the tracker's position variance when
        there is one. The steady filter's shrinks with every message, even from one distrusted
        sender, since it assumes no kicks; the tracker's stays at what a kick could do."""
        P = (self.tracker or self).P
        return P[0][0] + P[1][1]

    def time_update(
        self,
        dt: float,
        friction: float,
        accel_noise: float,
        position_noise: float = 0.0,
        steady_accel_noise: float = 0.0,
    ) -> None:
        dt2 = dt * dt
        if self.tracker is not None:
            q = accel_noise**2
            self.tracker.predict(dt, friction, 0.25 * dt2 * dt2 * q + position_noise * dt, dt2 * q)
            accel_noise = steady_accel_noise
        q = accel_noise**2
        self.predict(dt, friction, 0.25 * dt2 * dt2 * q + position_noise * dt, dt2 * q)
        self.missed += 1

    def distance(self, z: Point, age: float) -> float:
        """Between an observation ``age`` seconds old and where this filter had the ball (by the
        tracker's velocity when there is one: it knows about kicks)."""
        x = (self.tracker or self).x
        return math.hypot(x[0] - age * x[2] - z[0], x[1] - age * x[3] - z[1])

    def aged(self, z: Point, r: Cov2, age: float) -> tuple[Point, Cov2]:
        """An old observation moved forward by the filter's velocity, its covariance widened
        by the velocity's uncertainty over that time: the tracker's when there is one, since
        after a kick the steady filter's velocity lags until it takes the tracker's state."""
        if age <= 0.0:
            return z, r
        src = self.tracker or self
        x, P, a2 = src.x, src.P, age * age
        return (
            (z[0] + age * x[2], z[1] + age * x[3]),
            (r[0] + a2 * P[2][2], r[1] + a2 * P[2][3], r[2] + a2 * P[3][3]),
        )

    def fed_by(self, now: int, window: int, besides: int | None = None) -> int:
        """Senders (other than ``besides``) that fed this filter in the last ``window``
        iterations."""
        return sum(1 for s, t in self.senders.items() if s != besides and now - t < window)

    def mahalanobis(self, z: Point, r: Cov2, age: float) -> float:
        """Squared Mahalanobis distance of an observation ``age`` seconds old to this filter."""
        (zx, zy), r = self.aged(z, r, age)
        return self.nis(zx, zy, r)

    def measure(self, z: Point, r: Cov2, kick_gate: float = 9.0) -> None:
        """Fuse one position measurement."""
        self.correct(z[0], z[1], r)
        tracker = self.tracker
        if tracker is not None:
            tracker.correct(z[0], z[1], r)
            x, t, P = self.x, tracker.x, tracker.P
            ex, ey = x[0] - t[0], x[1] - t[1]
            sxx, sxy, syy = P[0][0], P[0][1], P[1][1]
            d2 = (syy * ex * ex - 2.0 * sxy * ex * ey + sxx * ey * ey) / (sxx * syy - sxy * sxy)
            if d2 > kick_gate:  # kicked: restart the steady filter where the tracker is
                self.x, self.P = list(t), [list(row) for row in P]
                self.kicks += 1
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
        self._x_max = self.field.half_length + self.config.field_margin
        self._y_max = self.field.half_width + self.config.field_margin
        self.filters: list[BallFilter] = []
        self.rejected = 0  # messages with invalid coordinates or covariance
        self.iteration = 0
        self.disagreements: dict[int, int] = {}  # sender -> net disagreements (see module)

    def distrusted(self, sender: int) -> bool:
        cfg = self.config
        return cfg.distrust_variance > 0 and self.disagreements.get(sender, 0) >= cfg.distrust_after

    def valid(self, m: BallMessage) -> bool:
        """Inside the field (with the margin), the covariance positive definite and not too
        wide; the bounds reject NaN and infinities too."""
        (x, y), (cxx, cxy, cyy) = m.position, m.covariance
        cfg = self.config
        if not (abs(x) <= self._x_max and abs(y) <= self._y_max):
            return False
        return cxx > 0 and cyy > 0 and cxx * cyy - cxy * cxy > 0 and cxx + cyy <= cfg.max_variance

    def update(self, messages: list[BallMessage], dt: float) -> TeamBall | None:
        """One iteration: time update, then every valid message as a measurement."""
        cfg = self.config
        self.iteration += 1
        for f in self.filters:
            f.time_update(
                dt, cfg.friction, cfg.accel_noise, cfg.position_noise, cfg.steady_accel_noise
            )
        fed: list[tuple[BallMessage, BallFilter]] = []
        for m in messages:
            if not self.valid(m):
                self.rejected += 1
                continue
            z, r = m.position, m.covariance
            if self.distrusted(m.sender):
                extra = cfg.distrust_variance
                r = (r[0] + extra, r[1], r[2] + extra)
            near, gap = None, math.inf
            for f in self.filters:
                d = f.distance(z, m.age)
                if d < gap:
                    near, gap = f, d
            if near is not None and gap <= cfg.gate_distance:
                near.measure(*near.aged(z, r, m.age), cfg.kick_gate)
            else:
                near = BallFilter(z, r, cfg.initial_speed_sigma, cfg.steady_accel_noise > 0)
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
        falls within the gate without agreeing). With one other sender only, agreeing still
        counts: otherwise two correct robots, once distrusted, would stay so while only they
        see the ball, and the steady filter would hardly move on their widened messages."""
        if not fed:
            return
        cfg, now = self.config, self.iteration
        ref = max(
            self.filters,
            key=lambda f: (f.fed_by(now, cfg.sender_window), -f.variance),
            default=None,
        )
        if ref is None:
            return
        recent = {s for s, t in ref.senders.items() if now - t < cfg.sender_window}
        for m, f in fed:
            others = len(recent) - (m.sender in recent)  # ref.fed_by(.., besides=m.sender)
            if others < 1 or (others < cfg.corroboration and f is not ref):
                continue
            count = self.disagreements.get(m.sender, 0)
            if f is not ref:
                count += 1
            else:
                d2 = ref.mahalanobis(m.position, m.covariance, m.age)
                if d2 <= cfg.agree_gate:
                    count -= 1
                elif 0 < cfg.disagree_gate < d2 and others >= cfg.corroboration:
                    count += 1
            self.disagreements[m.sender] = max(0, min(cfg.distrust_memory, count))

    def _best_filter(self) -> BallFilter | None:
        return min(self.filters, key=lambda f: f.variance, default=None)

    def best(self) -> TeamBall | None:
        """The filter with the smallest variance."""
        f = self._best_filter()
        if f is None:
            return None
        P = f.P
        cov = (P[0][0], P[0][1], P[1][1])
        distrusted = tuple(sorted(s for s in self.disagreements if self.distrusted(s)))
        return TeamBall(f.position, cov, len(self.filters), f.measurements, distrusted)
