"""A rolling ball's position and velocity: the Kalman filter under both the own ball model (body
frame) and each team ball hypothesis (field frame).

The state is (x, y, vx, vy); rolling friction slows the velocity exponentially; measurements are
positions. Plain floats throughout: the matrices are 4x4 and 2x2, where numpy's overhead per
call costs more than the arithmetic. ``P`` is the symmetric covariance as a 4x4 nested list; a
2x2 covariance is passed as its three entries (xx, xy, yy).
"""

from __future__ import annotations

import math

Cov2 = tuple[float, float, float]  # xx, xy, yy


class RollingBall:
    __slots__ = ("x", "P")

    def __init__(self, zx: float, zy: float, r: Cov2, speed_sigma: float) -> None:
        """Started on one position measurement, at rest with ``speed_sigma`` (m/s) in each
        velocity component."""
        rxx, rxy, ryy = r
        v = speed_sigma * speed_sigma
        self.x = [zx, zy, 0.0, 0.0]
        self.P = [
            [rxx, rxy, 0.0, 0.0],
            [rxy, ryy, 0.0, 0.0],
            [0.0, 0.0, v, 0.0],
            [0.0, 0.0, 0.0, v],
        ]

    def predict(self, dt: float, friction: float, q_position: float, q_velocity: float) -> None:
        """``dt`` seconds of rolling with ``friction`` (1/s; the velocity decays as
        exp(-friction t)), plus the process noise variances on the diagonal."""
        decay = math.exp(-friction * dt)
        a = (1.0 - decay) / friction if friction > 0 else dt
        d, dd = decay, decay * decay
        x, y, vx, vy = self.x
        self.x = [x + a * vx, y + a * vy, d * vx, d * vy]
        (p00, p01, p02, p03), (_, p11, p12, p13), (_, _, p22, p23), (_, _, _, p33) = self.P
        # F P F^T for F = [[1, 0, a, 0], [0, 1, 0, a], [0, 0, d, 0], [0, 0, 0, d]], written out
        n00 = p00 + a * (2.0 * p02 + a * p22) + q_position
        n01 = p01 + a * (p03 + p12 + a * p23)
        n02, n03 = d * (p02 + a * p22), d * (p03 + a * p23)
        n11 = p11 + a * (2.0 * p13 + a * p33) + q_position
        n12, n13 = d * (p12 + a * p23), d * (p13 + a * p33)
        n22, n23, n33 = dd * p22 + q_velocity, dd * p23, dd * p33 + q_velocity
        self.P = _symmetric(n00, n01, n02, n03, n11, n12, n13, n22, n23, n33)

    def change_frame(self, dx: float, dy: float, dtheta: float) -> None:
        """The same ball in a frame moved by (dx, dy) and turned by ``dtheta`` (given in the old
        frame): the own robot's odometry."""
        c, s = math.cos(dtheta), math.sin(dtheta)
        x, y, vx, vy = self.x
        x, y = x - dx, y - dy
        self.x = [c * x + s * y, c * y - s * x, c * vx + s * vy, c * vy - s * vx]
        # J P J^T, J = diag(R, R) with R = [[c, s], [-s, c]] the rotation by -dtheta: the
        # position and velocity blocks turn as covariances, the cross block B as R B R^T
        (p00, p01, p02, p03), (_, p11, p12, p13), (_, _, p22, p23), (_, _, _, p33) = self.P
        n00, n01, n11 = rotate((p00, p01, p11), c, -s)
        n22, n23, n33 = rotate((p22, p23, p33), c, -s)
        u0, u1 = c * p02 + s * p12, c * p03 + s * p13  # R B
        v0, v1 = c * p12 - s * p02, c * p13 - s * p03
        n02, n03 = c * u0 + s * u1, c * u1 - s * u0  # (R B) R^T
        n12, n13 = c * v0 + s * v1, c * v1 - s * v0
        self.P = _symmetric(n00, n01, n02, n03, n11, n12, n13, n22, n23, n33)

    def nis(self, zx: float, zy: float, r: Cov2) -> float:
        """Squared Mahalanobis distance of a position measurement to the prediction."""
        x, P = self.x, self.P
        ex, ey = zx - x[0], zy - x[1]
        sxx, sxy, syy = P[0][0] + r[0], P[0][1] + r[1], P[1][1] + r[2]  # S = P_xy + R
        return (syy * ex * ex - 2.0 * sxy * ex * ey + sxx * ey * ey) / (sxx * syy - sxy * sxy)

    def correct(self, zx: float, zy: float, r: Cov2) -> None:
        """Fuse one position measurement: x += K e and P -= K P[:2, :], K = P[:, :2] S^-1."""
        x, y, vx, vy = self.x
        (p00, p01, p02, p03), (_, p11, p12, p13), (_, _, p22, p23), (_, _, _, p33) = self.P
        ex, ey = zx - x, zy - y
        sxx, sxy, syy = p00 + r[0], p01 + r[1], p11 + r[2]
        det = sxx * syy - sxy * sxy
        i00, i01, i11 = syy / det, -sxy / det, sxx / det  # S^-1
        k00, k01 = p00 * i00 + p01 * i01, p00 * i01 + p01 * i11  # K, row by row
        k10, k11 = p01 * i00 + p11 * i01, p01 * i01 + p11 * i11
        k20, k21 = p02 * i00 + p12 * i01, p02 * i01 + p12 * i11
        k30, k31 = p03 * i00 + p13 * i01, p03 * i01 + p13 * i11
        self.x = [
            x + k00 * ex + k01 * ey,
            y + k10 * ex + k11 * ey,
            vx + k20 * ex + k21 * ey,
            vy + k30 * ex + k31 * ey,
        ]
        n00, n01 = p00 - (k00 * p00 + k01 * p01), p01 - (k00 * p01 + k01 * p11)
        n02, n03 = p02 - (k00 * p02 + k01 * p12), p03 - (k00 * p03 + k01 * p13)
        n11, n12 = p11 - (k10 * p01 + k11 * p11), p12 - (k10 * p02 + k11 * p12)
        n13, n22 = p13 - (k10 * p03 + k11 * p13), p22 - (k20 * p02 + k21 * p12)
        n23, n33 = p23 - (k20 * p03 + k21 * p13), p33 - (k30 * p03 + k31 * p13)
        self.P = _symmetric(n00, n01, n02, n03, n11, n12, n13, n22, n23, n33)

    def scale(self, factor: float) -> None:
        """Multiply the covariance (less trust in the prediction)."""
        self.P = [[factor * p for p in row] for row in self.P]


def rotate(cov: Cov2, c: float, s: float) -> Cov2:
    """R C R^T for the rotation R = [[c, -s], [s, c]]."""
    xx, xy, yy = cov
    cc, ss, cs = c * c, s * s, c * s
    return (
        cc * xx - 2.0 * cs * xy + ss * yy,
        cs * (xx - yy) + (cc - ss) * xy,
        ss * xx + 2.0 * cs * xy + cc * yy,
    )


def _symmetric(*upper: float) -> list[list[float]]:
    """The 4 x 4 symmetric matrix of its upper triangle, row by row (10 values)."""
    n00, n01, n02, n03, n11, n12, n13, n22, n23, n33 = upper
    return [
        [n00, n01, n02, n03],
        [n01, n11, n12, n13],
        [n02, n12, n22, n23],
        [n03, n13, n23, n33],
    ]
