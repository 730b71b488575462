import math

import numpy as np

from perception.geometric import GeometricPerception
from perception.noise import NoiseModel, default_errors
from perception.percepts import Percepts


def exact_model() -> NoiseModel:
    n = 8
    errs = default_errors(n)
    errs.detect = [1.0] * n
    errs.dist_sigma = [0.0] * n
    errs.bearing_sigma = [0.0] * n
    return NoiseModel(
        kinds={k: errs for k in ("ball", "goal", "post", "beacon", "robot")}
        | {"crossing": errs, "line_point": errs},
        line_min_width_px=0.0,
    )


def test_without_noise_percepts_are_the_truth_in_the_body_frame(frame):
    geo = GeometricPerception(noise=exact_model())
    p = geo.perceive(frame(x=-1.0, y=0.5, theta=-0.1, tilt=0.1, ball=(0.0, 0.4)))
    assert isinstance(p, Percepts)
    dx, dy = 1.0, -0.1
    c, s = math.cos(0.1), math.sin(0.1)
    bx, by = c * dx - s * dy, s * dx + c * dy
    assert math.isclose(p.ball.distance, math.hypot(bx, by), rel_tol=1e-9)
    assert math.isclose(p.ball.bearing, math.atan2(by, bx), abs_tol=1e-9)
    names = {m.name for m in p.landmarks}
    assert "yellow_goal" in names
    assert p.line_points and p.crossings


def test_seeded_runs_repeat_and_noise_is_fitted_size(frame):
    f = frame(x=-1.0, tilt=0.1, ball=(0.5, 0.0))
    a = GeometricPerception(seed=3).perceive(f)
    b = GeometricPerception(seed=3).perceive(f)
    assert a == b
    geo = GeometricPerception(seed=1)
    dists = [p.ball.distance for p in (geo.perceive(f) for _ in range(200)) if p.ball]
    assert len(dists) > 100
    assert abs(np.median(dists) - 1.5) < 0.2


def test_robots_are_seen_by_team(frame):
    geo = GeometricPerception(noise=exact_model())
    p = geo.perceive(frame(others=(("blue", 1, 1.0, 0.3), ("red", 3, 1.5, -0.4))))
    assert sorted(r.team for r in p.robots) == ["blue", "red"]


def test_bulk_line_points_equal_constructed_ones():
    from perception.percepts import LinePoint, line_points

    pts = line_points([1.0, 2.0], [3.0, -4.0])
    assert pts == [LinePoint(1.0, 3.0), LinePoint(2.0, -4.0)]
    assert hash(pts[0]) == hash(LinePoint(1.0, 3.0))
