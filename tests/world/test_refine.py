"""The point estimate inside the box: Gauss-Newton on line points and landmarks."""

from __future__ import annotations

import math

from sim2d.field import FieldGeometry
from world.localization.constraints import field_features
from world.localization.refine import refine

FIELD = FieldGeometry()
FEATURES = field_features(FIELD, 0.02)


def seen_line_points(pose: tuple[float, float, float]) -> list[tuple]:
    """Exact body-frame observations of points on the yellow goal line and the side line."""
    x, y, t = pose
    out = []
    for fx, fy in ((3.0, 0.4), (3.0, -0.3), (3.0, 0.1), (2.0, 2.0), (1.5, 2.0)):
        dx, dy = fx - x, fy - y
        d, b = math.hypot(dx, dy), math.atan2(dy, dx) - t
        out.append(("line", d, b, 0.01, 0.002, 0.0, 0.0))
    return out


def test_refine_recovers_the_pose_from_a_perturbed_prior() -> None:
    truth = (1.8, 0.7, 0.2)
    prior = (1.72, 0.78, 0.17)
    box = (1.5, 2.1, 0.4, 1.0, 0.0, 0.4)
    got = refine(
        prior, (0.5, 0.5), box, seen_line_points(truth), FEATURES.straight, FEATURES.circles
    )
    assert math.hypot(got[0] - truth[0], got[1] - truth[1]) < 0.01
    assert abs(got[2] - truth[2]) < 0.005


def test_refine_stays_inside_the_box() -> None:
    truth = (1.8, 0.7, 0.2)
    box = (1.9, 2.1, 0.8, 1.0, 0.25, 0.3)  # the truth lies outside this box
    got = refine(
        (2.0, 0.9, 0.27),
        (0.5, 0.5),
        box,
        seen_line_points(truth),
        FEATURES.straight,
        FEATURES.circles,
    )
    assert 1.9 <= got[0] <= 2.1 and 0.8 <= got[1] <= 1.0 and 0.25 <= got[2] <= 0.3


def test_landmark_bearings_and_distance_pull_the_estimate() -> None:
    truth = (0.0, 0.0, 0.0)
    marks = [
        ("mark", 3.0, 0.0, 0.02, 0.002, 3.0, 0.0),
        ("mark", 2.3, math.pi / 2, 0.02, 0.002, 0.0, 2.3),
    ]
    got = refine((0.1, -0.1, 0.05), (1.0, 1.0), (-1, 1, -1, 1, -1, 1), marks, (), ())
    assert math.hypot(got[0] - truth[0], got[1] - truth[1]) < 0.02 and abs(got[2]) < 0.01


def test_the_line_grid_changes_nothing_but_the_speed() -> None:
    truth = (1.8, 0.7, 0.2)
    box = (1.5, 2.1, 0.4, 1.0, 0.0, 0.4)
    args = ((1.72, 0.78, 0.17), (0.5, 0.5), box, seen_line_points(truth))
    plain = refine(*args, FEATURES.straight, FEATURES.circles)
    fast = refine(*args, FEATURES.straight, FEATURES.circles, grid=FEATURES.line_grid)
    assert fast == plain
