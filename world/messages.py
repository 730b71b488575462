"""What teammates tell each other, as world-model data (the byte layout is behaviour's)."""

from __future__ import annotations

from dataclasses import dataclass


@dataclass(frozen=True)
class BallMessage:
    """A teammate's ball estimate (or ball percept) in field coordinates."""

    sender: int
    position: tuple[float, float]
    covariance: tuple[float, float, float]  # xx, xy, yy
    age: float = 0.0  # s between the observation and its use (radio rate, latency)


@dataclass(frozen=True)
class TeammateMessage:
    """A teammate's own pose estimate with its uncertainty."""

    sender: int
    x: float
    y: float
    theta: float
    position_sigma: float = 0.2  # m
    theta_sigma: float = 0.1  # rad
