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

from sim2d.field import FieldGeometry
from world.messages import BallMessage


@dataclass(frozen=True)
class TeamBallConfig:
    gate_distance: float = 1.0  # m between a message's mean and a filter's mean
    max_missed: int = 10  # iterations without a measurement before a filter is dropped
    process_noise: float = 0.5  # m^2/s: how fast a filter's variance grows
    field_margin: float = 0.5  # valid coordinates lie at most this far outside the lines
    max_variance: float = 25.0  # m^2: a message claiming less certainty is not valid


@dataclass
class BallFilter:
    """A position Kalman filter on the field (plain floats: 2x2 algebra stays cheap)."""

    x: float
    y: float
    pxx: float
    pxy: float
    pyy: float
    missed: int = 0
    measurements: int = 1

    @property
    def variance(self) -> float:
        return self.pxx + self.pyy

    def time_update(self, q: float) -> None:
        self.pxx += q
        self.pyy += q

    def measure(self, zx: float, zy: float, rxx: float, rxy: float, ryy: float) -> None:
        sxx, sxy, syy = self.pxx + rxx, self.pxy + rxy, self.pyy + ryy
        det = sxx * syy - sxy * sxy
        ixx, ixy, iyy = syy / det, -sxy / det, sxx / det
        # K = P S^-1
        kxx = self.pxx * ixx + self.pxy * ixy
        kxy = self.pxx * ixy + self.pxy * iyy
        kyx = self.pxy * ixx + self.pyy * ixy
        kyy = self.pxy * ixy + self.pyy * iyy
        dx, dy = zx - self.x, zy - self.y
        self.x += kxx * dx + kxy * dy
        self.y += kyx * dx + kyy * dy
        # P = (I - K) P
        pxx = (1 - kxx) * self.pxx - kxy * self.pxy
        pxy = (1 - kxx) * self.pxy - kxy * self.pyy
        pyy = -kyx * self.pxy + (1 - kyy) * self.pyy
        self.pxx, self.pxy, self.pyy = pxx, pxy, pyy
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
            f.time_update(cfg.process_noise * dt)
            f.missed += 1
        for m in messages:
            if not self.valid(m):
                self.rejected += 1
                continue
            (zx, zy), (rxx, rxy, ryy) = m.position, m.covariance
            near = min(self.filters, key=lambda f: math.hypot(f.x - zx, f.y - zy), default=None)
            if near is not None and math.hypot(near.x - zx, near.y - zy) <= cfg.gate_distance:
                near.measure(zx, zy, rxx, rxy, ryy)
            else:
                self.filters.append(BallFilter(zx, zy, rxx, rxy, ryy))
        # "not updated by a measurement within max_missed iterations": erased
        self.filters = [f for f in self.filters if f.missed < cfg.max_missed]
        return self.best()

    def best(self) -> TeamBall | None:
        if not self.filters:
            return None
        f = min(self.filters, key=lambda f: f.variance)
        return TeamBall((f.x, f.y), (f.pxx, f.pxy, f.pyy), len(self.filters), f.measurements)
