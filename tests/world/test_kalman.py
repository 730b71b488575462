"""The written-out rolling-ball Kalman filter equals the textbook matrix formulas."""

from __future__ import annotations

import math

import numpy as np
import pytest

from world.kalman import RollingBall, rotate


def random_filter(rng: np.random.Generator) -> tuple[RollingBall, np.ndarray, np.ndarray]:
    a = rng.normal(size=(4, 4))
    P = a @ a.T + 0.1 * np.eye(4)  # symmetric positive definite
    x = rng.normal(size=4)
    kf = RollingBall(0.0, 0.0, (1.0, 0.0, 1.0), 1.0)
    kf.x, kf.P = [float(v) for v in x], [[float(v) for v in row] for row in P]
    return kf, x, P


def r2(angle: float) -> np.ndarray:
    c, s = math.cos(angle), math.sin(angle)
    return np.array([[c, -s], [s, c]])


@pytest.mark.parametrize("seed", range(5))
def test_predict_is_f_p_ft_plus_q(seed: int) -> None:
    kf, x, P = random_filter(np.random.default_rng(seed))
    dt, friction, qp, qv = 0.1, 0.8, 1e-4, 0.02
    decay = math.exp(-friction * dt)
    F = np.eye(4)
    F[0, 2] = F[1, 3] = (1 - decay) / friction
    F[2, 2] = F[3, 3] = decay
    kf.predict(dt, friction, qp, qv)
    assert kf.x == pytest.approx(F @ x)
    assert np.array(kf.P) == pytest.approx(F @ P @ F.T + np.diag([qp, qp, qv, qv]))


@pytest.mark.parametrize("seed", range(5))
def test_change_frame_rotates_position_and_velocity(seed: int) -> None:
    kf, x, P = random_filter(np.random.default_rng(seed))
    dx, dy, dtheta = 0.3, -0.1, 0.7
    R = r2(-dtheta)
    J = np.zeros((4, 4))
    J[:2, :2] = J[2:, 2:] = R
    kf.change_frame(dx, dy, dtheta)
    assert kf.x[:2] == pytest.approx(R @ (x[:2] - (dx, dy)))
    assert kf.x[2:] == pytest.approx(R @ x[2:])
    assert np.array(kf.P) == pytest.approx(J @ P @ J.T)


@pytest.mark.parametrize("seed", range(5))
def test_correct_and_nis_are_the_kalman_update(seed: int) -> None:
    rng = np.random.default_rng(seed)
    kf, x, P = random_filter(rng)
    z, R = rng.normal(size=2), np.array([[0.2, 0.05], [0.05, 0.1]])
    S = P[:2, :2] + R
    y = z - x[:2]
    assert kf.nis(z[0], z[1], (0.2, 0.05, 0.1)) == pytest.approx(y @ np.linalg.solve(S, y))
    K = P[:, :2] @ np.linalg.inv(S)
    kf.correct(z[0], z[1], (0.2, 0.05, 0.1))
    assert kf.x == pytest.approx(x + K @ y)
    assert np.array(kf.P) == pytest.approx(P - K @ P[:2, :])


def test_rotate_is_r_c_rt() -> None:
    C = np.array([[0.04, 0.01], [0.01, 0.02]])
    R = r2(1.1)
    xx, xy, yy = rotate((0.04, 0.01, 0.02), math.cos(1.1), math.sin(1.1))
    assert np.array([[xx, xy], [xy, yy]]) == pytest.approx(R @ C @ R.T)
