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
from world.kalman import Cov2, rotate


@dataclass(frozen=True)
class PoseUncertainty:
    """Standard deviations of a pose estimate: field x and y in m, heading in rad."""

    x: float = 0.0
    y: float = 0.0
    theta: float = 0.0

    def __post_init__(self) -> None:
        if 0.0 <= self.x < math.inf and 0.0 <= self.y < math.inf and 0.0 <= self.theta < math.inf:
            return  # (false for NaN too) the usual case, checked without a loop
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


def field_point(
    bx: float, by: float, covariance: Cov2, pose: Pose2D, sigma: PoseUncertainty
) -> tuple[float, float, Cov2]:
    """The body point (bx, by) with its covariance (xx, xy, yy) seen from ``pose``: the field
    point and its field covariance (first-order propagation, see the module docstring)."""
    c, s = math.cos(pose.theta), math.sin(pose.theta)
    ox, oy = c * bx - s * by, s * bx + c * by  # the offset R b; the tangent is (-oy, ox)
    xx, xy, yy = rotate(covariance, c, s)
    st2 = sigma.theta * sigma.theta
    return (
        pose.x + ox,
        pose.y + oy,
        (
            xx + sigma.x * sigma.x + st2 * oy * oy,
            xy - st2 * ox * oy,
            yy + sigma.y * sigma.y + st2 * ox * ox,
        ),
    )


def to_field(
    body: np.ndarray, covariance: np.ndarray, pose: Pose2D, sigma: PoseUncertainty
) -> tuple[np.ndarray, np.ndarray]:
    """``field_point`` on arrays: the body point ``body`` (2) with its covariance (2x2) as a
    field point (2) and its field covariance (2x2)."""
    (bx, by), C = np.asarray(body, dtype=float), np.asarray(covariance, dtype=float)
    fx, fy, (xx, xy, yy) = field_point(
        float(bx), float(by), (float(C[0, 0]), float(C[0, 1]), float(C[1, 1])), pose, sigma
    )
    return np.array([fx, fy]), np.array([[xx, xy], [xy, yy]])
