"""A body-frame point and its covariance carried into the field frame through an uncertain pose.

The field point is ``p = t + R(theta) b`` for the robot's position ``t``, heading ``theta`` and
the body point ``b``. To first order its covariance is

    R C_b R^T  +  C_t  +  sigma_theta^2 g g^T,   with  g = dp/dtheta = (-(R b)_y, (R b)_x),

the rotated body covariance, the pose's position covariance, and the heading uncertainty
stretched by the distance along the tangent. Pose errors are independent of the percept's.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from sim2d.controller import Pose2D


@dataclass(frozen=True)
class PoseUncertainty:
    """Standard deviations of a pose estimate: field x and y in m, heading in rad."""

    x: float = 0.0
    y: float = 0.0
    theta: float = 0.0

    def __post_init__(self) -> None:
        for name in ("x", "y", "theta"):
            value = getattr(self, name)
            if not (math.isfinite(value) and value >= 0.0):
                raise ValueError(f"PoseUncertainty.{name} must be finite and >= 0, got {value}")

    @classmethod
    def of(cls, sigma: PoseUncertainty | tuple[float, float]) -> PoseUncertainty:
        """Also from the older (position, heading) pair: the same sigma on x and y."""
        if isinstance(sigma, PoseUncertainty):
            return sigma
        position, heading = sigma
        return cls(position, position, heading)


def rotation(angle: float) -> np.ndarray:
    c, s = math.cos(angle), math.sin(angle)
    return np.array([[c, -s], [s, c]])


def to_field(
    body: np.ndarray, covariance: np.ndarray, pose: Pose2D, sigma: PoseUncertainty
) -> tuple[np.ndarray, np.ndarray]:
    """The body point ``body`` (covariance ``covariance``) seen from ``pose`` as a field point
    with its field covariance (first-order propagation, see the module docstring)."""
    R = rotation(pose.theta)
    offset = R @ np.asarray(body, dtype=float)
    tangent = np.array([-offset[1], offset[0]])
    C = R @ np.asarray(covariance, dtype=float) @ R.T
    C = C + np.diag([sigma.x**2, sigma.y**2]) + sigma.theta**2 * np.outer(tangent, tangent)
    return np.array([pose.x, pose.y]) + offset, C
