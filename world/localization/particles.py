"""Monte Carlo localisation on the same percepts: the baseline for the constraint-based one.

Vectorised with numpy: motion with sampled odometry noise, a likelihood from landmarks
(distance and bearing) and line points (distance to the nearest field line), low-variance
resampling, and random particles injected when the percepts stop fitting (augmented MCL).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from perception.percepts import Percepts
from sim2d.controller import Pose2D
from sim2d.field import FieldGeometry
from world.localization.box import PoseBox
from world.localization.noise import SensorNoise


@dataclass(frozen=True)
class ParticleConfig:
    count: int = 200
    noise: SensorNoise = field(default_factory=SensorNoise)
    trans_noise_rel: float = 0.1  # odometry noise sigma per metre walked
    rot_noise_rel: float = 0.1
    drift_xy: float = 0.005
    drift_theta: float = math.radians(0.5)
    outlier_weight: float = 0.05  # the floor of every percept's likelihood
    max_line_points: int = 6
    cluster_radius: float = 0.5  # m around the best particle that the estimate averages
    cluster_angle: float = 0.3  # rad around it
    alpha_slow: float = 0.01
    alpha_fast: float = 0.2
    seed: int = 0


@dataclass(frozen=True)
class ParticleEstimate:
    pose: Pose2D
    spread: tuple[float, float, float]  # weighted standard deviations (m, m, rad)


def _wrap(a: np.ndarray) -> np.ndarray:
    """sim2d.geometry.wrap_angle on arrays of angles."""
    wrapped: np.ndarray = (a + np.pi) % (2 * np.pi) - np.pi
    return wrapped


class ParticleLocalizer:
    def __init__(
        self,
        field_geometry: FieldGeometry | None = None,
        config: ParticleConfig | None = None,
        start: PoseBox | None = None,
    ) -> None:
        self.field = field_geometry or FieldGeometry()
        self.config = config or ParticleConfig()
        self.rng = np.random.default_rng(self.config.seed)
        segs = np.array(self.field.lines, dtype=float)  # (S, 2, 2)
        self._seg_lo = segs.min(axis=1)  # axis-aligned segments: their bounding boxes
        self._seg_hi = segs.max(axis=1)
        self._circles = [(c[0], c[1], r) for c, r in self.field.circles]
        self._marks = {m.name: m.position for m in self.field.landmarks}
        self.w_slow = self.w_fast = 0.0
        n = self.config.count
        self.particles = self._random(n)
        if start is not None:  # spread uniformly over the known start box
            lo, hi = np.array(start.as_tuple()[0::2]), np.array(start.as_tuple()[1::2])
            self.particles = lo + (hi - lo) * self.rng.random((n, 3))
            self.particles[:, 2] = _wrap(self.particles[:, 2])
        self.weights = np.full(n, 1.0 / n)

    def _random(self, n: int) -> np.ndarray:
        hl, hw = self.field.half_length, self.field.half_width
        return np.column_stack(
            (
                self.rng.uniform(-hl, hl, n),
                self.rng.uniform(-hw, hw, n),
                self.rng.uniform(-np.pi, np.pi, n),
            )
        )

    def update(self, percepts: Percepts, odometry: Pose2D) -> ParticleEstimate:
        self._move(odometry)
        log_w = self._log_likelihood(percepts)
        if log_w is None:
            return self.estimate()
        self._reweight(log_w)
        estimate = self.estimate()  # before resampling injects random particles
        if 1.0 / float(np.sum(self.weights**2)) < self.config.count / 2:
            self._resample()
        return estimate

    def _move(self, odo: Pose2D) -> None:
        cfg, p, n = self.config, self.particles, self.config.count
        dist = math.hypot(odo.x, odo.y)
        s_t = cfg.trans_noise_rel * dist + cfg.drift_xy
        s_r = cfg.rot_noise_rel * abs(odo.theta) + cfg.drift_theta
        dx = odo.x + self.rng.normal(0.0, s_t, n)
        dy = odo.y + self.rng.normal(0.0, s_t, n)
        c, s = np.cos(p[:, 2]), np.sin(p[:, 2])
        p[:, 0] += c * dx - s * dy
        p[:, 1] += s * dx + c * dy
        p[:, 2] = _wrap(p[:, 2] + odo.theta + self.rng.normal(0.0, s_r, n))

    def _log_likelihood(self, percepts: Percepts) -> np.ndarray | None:
        cfg, noise, p = self.config, self.config.noise, self.particles
        floor = math.log(cfg.outlier_weight)
        total = np.zeros(len(p))
        used = False
        for mark in percepts.landmarks:
            mx, my = self._marks[mark.name]
            d = noise.correct(mark.kind, mark.distance)
            vx, vy = mx - p[:, 0], my - p[:, 1]
            bearing_err = _wrap(np.arctan2(vy, vx) - p[:, 2] - mark.bearing)
            ll = -0.5 * (bearing_err / noise.bearing_sigma(mark.kind, d)) ** 2
            if mark.distance_reliable:
                sd = noise.distance_sigma(mark.kind, d)
                ll = ll - 0.5 * ((np.hypot(vx, vy) - d) / sd) ** 2
            total += np.maximum(ll, floor)
            used = True
        points = percepts.line_points
        if points:
            step = max(1, len(points) // cfg.max_line_points)
            raw = [(q.x, q.y) for q in points[::step]][: cfg.max_line_points]
            dist = [math.hypot(x, y) for x, y in raw]
            fixed = [noise.correct("line_point", r) / r for r in dist]
            pts = np.array([(x * f, y * f) for (x, y), f in zip(raw, fixed, strict=True)])
            spread = np.array(
                [
                    math.hypot(
                        noise.distance_sigma("line_point", r),
                        r * noise.bearing_sigma("line_point", r),
                    )
                    + noise.line_tolerance
                    for r in dist
                ]
            )
            c, s = np.cos(p[:, 2])[:, None], np.sin(p[:, 2])[:, None]
            fx = p[:, 0:1] + c * pts[:, 0] - s * pts[:, 1]  # (N, P)
            fy = p[:, 1:2] + s * pts[:, 0] + c * pts[:, 1]
            gx = np.maximum(np.maximum(self._seg_lo[:, 0] - fx[..., None], 0.0),
                            fx[..., None] - self._seg_hi[:, 0])  # fmt: skip
            gy = np.maximum(np.maximum(self._seg_lo[:, 1] - fy[..., None], 0.0),
                            fy[..., None] - self._seg_hi[:, 1])  # fmt: skip
            near = np.sqrt(gx * gx + gy * gy).min(axis=2)
            for cx, cy, r in self._circles:
                near = np.minimum(near, np.abs(np.hypot(fx - cx, fy - cy) - r))
            total += np.maximum(-0.5 * (near / spread) ** 2, floor).sum(axis=1)
            used = True
        return total if used else None

    def _reweight(self, log_w: np.ndarray) -> None:
        cfg = self.config
        peak = float(log_w.max())
        w = self.weights * np.exp(log_w - peak)
        mean_like = float(w.sum()) * math.exp(peak)
        self.w_slow += cfg.alpha_slow * (mean_like - self.w_slow)
        self.w_fast += cfg.alpha_fast * (mean_like - self.w_fast)
        self.weights = w / w.sum()

    def _resample(self) -> None:
        n = self.config.count
        positions = (self.rng.random() + np.arange(n)) / n
        idx = np.minimum(np.searchsorted(np.cumsum(self.weights), positions), n - 1)
        self.particles = self.particles[idx]
        inject = 0.0 if self.w_slow <= 0 else max(0.0, 1.0 - self.w_fast / self.w_slow)
        k = int(min(0.25, inject) * n)
        if k:
            self.particles[self.rng.choice(n, k, replace=False)] = self._random(k)
        self.weights = np.full(n, 1.0 / n)

    def estimate(self) -> ParticleEstimate:
        """The weighted mean of the particles near the best one (a mean over all of them would
        be pulled by stray hypotheses)."""
        w, p = self.weights, self.particles
        top = p[int(np.argmax(w))]
        near = np.hypot(p[:, 0] - top[0], p[:, 1] - top[1]) <= self.config.cluster_radius
        near &= np.abs(_wrap(p[:, 2] - top[2])) <= self.config.cluster_angle
        w = np.where(near, w, 0.0)
        w = w / w.sum()
        x, y = float(w @ p[:, 0]), float(w @ p[:, 1])
        c, s = float(w @ np.cos(p[:, 2])), float(w @ np.sin(p[:, 2]))
        theta = math.atan2(s, c)
        sx = math.sqrt(max(0.0, float(w @ (p[:, 0] - x) ** 2)))
        sy = math.sqrt(max(0.0, float(w @ (p[:, 1] - y) ** 2)))
        st = math.sqrt(max(0.0, -2.0 * math.log(max(1e-12, math.hypot(c, s)))))
        return ParticleEstimate(Pose2D(x, y, theta), (sx, sy, st))
