"""Teammates from communicated poses and acoustic detections; where both agree they also
constrain the robot's own pose (a teammate heard at a bearing and distance is a landmark)."""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass

from perception.percepts import AcousticDetection
from sim2d.controller import Pose2D
from world.localization.constraints import BearingConstraint, Constraint, RingConstraint
from world.localization.noise import SensorNoise
from world.messages import TeammateMessage


@dataclass(frozen=True)
class TeammateConfig:
    max_age: float = 2.0  # s a communicated pose stays usable
    min_score: float = 0.3  # acoustic detections below this correlation peak are ignored
    agree_sigmas: float = 3.0  # acoustic and communicated positions agree within this many sigma


@dataclass(frozen=True)
class Teammate:
    number: int
    position: tuple[float, float]  # field frame
    sigma: float  # m
    source: str  # "message", "acoustic" or "both"
    age: float  # s since the communicated pose (0 for a fresh acoustic detection)


class TeammateTracker:
    def __init__(
        self,
        own_number: int,
        config: TeammateConfig | None = None,
        noise: SensorNoise | None = None,
    ) -> None:
        self.own_number = own_number
        self.config = config or TeammateConfig()
        self.noise = noise or SensorNoise()
        self.poses: dict[int, tuple[TeammateMessage, float]] = {}  # number -> (message, time)
        self.agreements = 0

    def receive(self, messages: Sequence[TeammateMessage], time: float) -> None:
        for m in messages:  # (a sum is finite only when each term is)
            if m.sender != self.own_number and math.isfinite(
                m.x + m.y + m.theta + m.position_sigma + m.theta_sigma
            ):
                self.poses[m.sender] = (m, time)

    def update(
        self,
        own: Pose2D,
        own_sigma: float,
        acoustic: list[AcousticDetection],
        time: float,
    ) -> tuple[list[Teammate], list[list[Constraint]]]:
        """Teammates seen from ``own`` pose, and constraints on the own pose from those whose
        acoustic detection agrees with their communicated pose."""
        cfg, nz = self.config, self.noise
        self.poses = {n: mt for n, mt in self.poses.items() if time - mt[1] <= cfg.max_age}
        heard = {
            a.sender: a
            for a in acoustic
            if a.score >= cfg.min_score and a.sender != self.own_number
        }
        mates: dict[int, Teammate] = {}
        groups: list[list[Constraint]] = []
        for number, (m, t) in self.poses.items():
            mates[number] = Teammate(number, (m.x, m.y), m.position_sigma, "message", time - t)
        for number, a in heard.items():
            d = a.distance
            angle = own.theta + a.bearing
            if d is None:
                told = self.poses.get(number)
                if told is None:
                    continue
                m = told[0]
                d = math.hypot(m.x - own.x, m.y - own.y)
            ax, ay = own.x + d * math.cos(angle), own.y + d * math.sin(angle)
            sigma = math.hypot(own_sigma, nz.acoustic_distance, d * nz.acoustic_bearing)
            told = self.poses.get(number)
            if told is None:
                if a.distance is not None:
                    mates[number] = Teammate(number, (ax, ay), sigma, "acoustic", 0.0)
                continue
            m, t = told
            gap = math.hypot(ax - m.x, ay - m.y)
            if gap > cfg.agree_sigmas * math.hypot(sigma, m.position_sigma):
                continue  # they disagree: keep the communicated pose, trust neither for us
            self.agreements += 1
            w_a, w_m = 1.0 / sigma**2, 1.0 / m.position_sigma**2
            fused = ((w_a * ax + w_m * m.x) / (w_a + w_m), (w_a * ay + w_m * m.y) / (w_a + w_m))
            mates[number] = Teammate(number, fused, (w_a + w_m) ** -0.5, "both", time - t)
            if a.distance is not None:
                groups.append(self._constraints(a.bearing, a.distance, m))
        return sorted(mates.values(), key=lambda t: t.number), groups

    def _constraints(self, bearing: float, d: float, m: TeammateMessage) -> list[Constraint]:
        """The heard teammate as a landmark at its communicated position."""
        k, nz = self.noise.sigmas, self.noise
        spread = k * m.position_sigma
        b_half = k * nz.acoustic_bearing + math.asin(min(1.0, spread / max(d, 1e-6)))
        half = k * nz.acoustic_distance + spread
        return [
            BearingConstraint(m.x, m.y, bearing - b_half, bearing + b_half),
            RingConstraint(m.x, m.y, d - half, d + half),
        ]
