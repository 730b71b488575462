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
        self.P = [
            [n00, n01, n02, n03],
            [n01, n11, n12, n13],
            [n02, n12, n22, n23],
            [n03, n13, n23, n33],
        ]

    def change_frame(self, dx: float, dy: float, dtheta: float) -> None:
        """The same ball in a frame moved by (dx, dy) and turned by ``dtheta`` (given in the old
        frame): the own robot's odometry."""
        c, s = math.cos(dtheta), math.sin(dtheta)
        x, y, vx, vy = self.x
        x, y = x - dx, y - dy
        self.x = [c * x + s * y, c * y - s * x, c * vx + s * vy, c * vy - s * vx]
        # J P J^T with J = diag(R, R), R the rotation by -dtheta; J (J P)^T as P is symmetric
        self.P = _turn(list(zip(*_turn(self.P, c, s), strict=True)), c, s)

    def innovation(self, zx: float, zy: float, r: Cov2) -> tuple[float, float, Cov2]:
        """Measurement minus prediction and its covariance S = P_xy + R."""
        x, P = self.x, self.P
        return zx - x[0], zy - x[1], (P[0][0] + r[0], P[0][1] + r[1], P[1][1] + r[2])

    def nis(self, zx: float, zy: float, r: Cov2) -> float:
        """Squared Mahalanobis distance of a position measurement to the prediction."""
        ex, ey, (sxx, sxy, syy) = self.innovation(zx, zy, r)
        return (syy * ex * ex - 2.0 * sxy * ex * ey + sxx * ey * ey) / (sxx * syy - sxy * sxy)

    def correct(self, zx: float, zy: float, r: Cov2) -> None:
        """Fuse one position measurement: x += K e, P -= K P_xy-rows, K = P[:, :2] S^-1."""
        ex, ey, (sxx, sxy, syy) = self.innovation(zx, zy, r)
        det = sxx * syy - sxy * sxy
        P = self.P
        gain = [((p[0] * syy - p[1] * sxy) / det, (p[1] * sxx - p[0] * sxy) / det) for p in P]
        self.x = [v + k0 * ex + k1 * ey for v, (k0, k1) in zip(self.x, gain, strict=True)]
        top, second = P[0], P[1]
        self.P = [
            [p - k0 * a - k1 * b for p, a, b in zip(row, top, second, strict=True)]
            for row, (k0, k1) in zip(P, gain, strict=True)
        ]

    def scale(self, factor: float) -> None:
        """Multiply the covariance (less trust in the prediction)."""
        self.P = [[factor * p for p in row] for row in self.P]


def _turn(rows: list, c: float, s: float) -> list[list[float]]:
    """diag(R, R) times the 4-row matrix ``rows``, R = [[c, s], [-s, c]]."""
    r0, r1, r2, r3 = rows
    return [
        [c * a + s * b for a, b in zip(r0, r1, strict=True)],
        [c * b - s * a for a, b in zip(r0, r1, strict=True)],
        [c * a + s * b for a, b in zip(r2, r3, strict=True)],
        [c * b - s * a for a, b in zip(r2, r3, strict=True)],
    ]


def rotate(cov: Cov2, c: float, s: float) -> Cov2:
    """R C R^T for the rotation R = [[c, -s], [s, c]]."""
    xx, xy, yy = cov
    cc, ss, cs = c * c, s * s, c * s
    return (
        cc * xx - 2.0 * cs * xy + ss * yy,
        cs * (xx - yy) + (cc - ss) * xy,
        ss * xx + 2.0 * cs * xy + cc * yy,
    )
