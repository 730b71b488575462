import math

import numpy as np

from perception.camera import Camera
from perception.geometric.fast_camera import GeometricPerception
from perception.visibility.features import field_features
from perception.visibility.scene import Scene
from sim2d.field import FieldGeometry


def test_field_crossings_have_the_right_kinds():
    feats = field_features(FieldGeometry())
    kinds = dict(zip(map(tuple, np.round(feats.crossings, 3)), feats.crossing_kinds, strict=True))
    assert kinds[(3.0, 2.0)] == "L"  # field corner
    assert kinds[(0.0, 2.0)] == "T"  # halfway line meets the side line
    assert kinds[(3.0, 1.0)] == "T"  # penalty area meets the goal line
    assert kinds[(2.35, 1.0)] == "L"  # penalty area corner


def test_ball_ahead_is_seen_with_its_size(frame):
    scene = Scene(frame(ball=(1.0, 0.0)))
    ball = scene.ball_view()
    assert ball is not None and not ball.cut
    assert ball.distance == 1.0 and abs(ball.bearing) < 1e-12
    # apparent radius ~ f * r / depth
    assert math.isclose(ball.size, scene.camera.intrinsics.fx * 0.04 / 1.0, rel_tol=0.05)


def test_ball_behind_the_robot_is_not_seen(frame):
    assert Scene(frame(ball=(-1.0, 0.0))).ball_view() is None


def test_nearer_robot_hides_the_ball_but_not_when_beside(frame):
    hidden = Scene(frame(ball=(2.0, 0.0), others=(("blue", 1, 1.0, 0.0),)))
    assert hidden.ball_view() is None
    assert [r.name for r in hidden.robot_views()] == ["blue"]
    beside = Scene(frame(ball=(2.0, 0.0), others=(("blue", 1, 1.0, 0.5),)))
    assert beside.ball_view() is not None


def test_goal_and_posts_in_view_from_the_own_half(frame):
    scene = Scene(frame(x=-1.0, tilt=0.05))
    names = {v.name for v in scene.landmark_views()}
    assert {"yellow_goal", "yellow_goal_left_post", "yellow_goal_right_post"} <= names
    assert not names & {"skyblue_goal", "beacon_left"}


def test_a_goal_hides_when_a_post_does_not_when_its_middle_does(frame):
    """The image mode finds a goal by its two posts: a goalie in front of the goal's middle
    leaves it in view, a robot in front of one post hides it (and that post)."""
    geometric = GeometricPerception(seed=0)
    for goalie, seen in (((2.5, 0.0), True), ((2.5, 0.61), False)):
        f = frame(x=0.0, tilt=0.05, ball=(-1.0, 0.0), others=(("blue", 1, *goalie),))
        names = {v.name for v in Scene(f).landmark_views()}
        assert ("yellow_goal" in names) is seen
        assert ("yellow_goal_left_post" in names) is seen
        assert "yellow_goal_right_post" in names
        assert names == {o.name for o in geometric.view.view(f).objects if o.kind != "robot"}


def test_objects_come_farthest_first(frame):
    scene = Scene(frame(x=-1.0, tilt=0.05, others=(("blue", 1, 0.0, 0.2),)))
    names = [o.name for o in scene.objects()]
    assert names[-1] == "blue" and names.index("yellow_goal") < names.index("ball")


def test_line_points_lie_on_field_lines(frame):
    scene = Scene(frame(x=-0.5, tilt=0.3), camera=Camera(0.22, tilt=0.3))
    pts = scene.line_points(np.arange(2.0, 208, 4.0))
    assert len(pts) > 10
    field = FieldGeometry()
    straight = np.zeros(len(pts), dtype=bool)
    for a, b in field.lines:
        a, b = np.asarray(a) + (0.5, 0.0), np.asarray(b) + (0.5, 0.0)  # in the body frame
        t = np.clip(((pts - a) @ (b - a)) / ((b - a) @ (b - a)), 0.0, 1.0)
        straight |= np.hypot(*(pts - (a + t[:, None] * (b - a))).T) < 1e-6
    (cx, cy), radius = field.circles[0]
    circle = np.abs(np.hypot(pts[:, 0] - cx - 0.5, pts[:, 1] - cy) - radius) < 1e-6
    assert (straight | circle).all() and circle.any()


def test_scan_rows_add_line_points_and_a_rolled_camera_has_none(frame):
    f = frame(x=-0.5, tilt=0.3)
    cols = np.arange(2.0, 208, 16.0)
    scene = Scene(f)
    assert len(scene.line_points(cols, row_step=6)) > len(scene.line_points(cols))
    rolled = Scene(f, camera=Camera(0.22, tilt=0.3, roll=0.2))
    assert len(rolled.line_points(cols, row_step=6)) == len(rolled.line_points(cols))


def test_thin_far_lines_are_dropped(frame):
    scene = Scene(frame(x=-0.5, tilt=0.3))
    cols = np.arange(2.0, 208, 4.0)
    near = scene.line_points(cols, min_width_px=1.0)
    assert 0 < len(near) < len(scene.line_points(cols))
    assert np.hypot(near[:, 0], near[:, 1]).max() < 2.5
