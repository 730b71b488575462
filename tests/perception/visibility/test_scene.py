import math

import numpy as np

from perception.camera import Camera
from perception.geometric.fast_camera import GeometricPerception
from perception.visibility.scene import Scene, field_features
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


def _distance_to_segments(p: np.ndarray, segs: np.ndarray) -> np.ndarray:
    a, b = segs[:, 0], segs[:, 1]
    ab = b - a
    t = np.clip(((p[:, None] - a) * ab).sum(-1) / (ab * ab).sum(-1), 0, 1)
    closest = a + t[..., None] * ab
    return np.linalg.norm(p[:, None] - closest, axis=-1).min(axis=1)


def test_line_points_lie_on_field_lines(frame):
    scene = Scene(frame(x=-0.5, tilt=0.3), camera=Camera(0.22, tilt=0.3))
    pts = scene.line_points(np.arange(2.0, 208, 4.0))
    assert len(pts) > 10
    field_pts = pts + (-0.5, 0.0)
    assert _distance_to_segments(field_pts, scene.features.segments).max() < 1e-6


def test_thin_far_lines_are_dropped(frame):
    scene = Scene(frame(x=-0.5, tilt=0.3))
    cols = np.arange(2.0, 208, 4.0)
    near = scene.line_points(cols, min_width_px=1.0)
    assert 0 < len(near) < len(scene.line_points(cols))
    assert np.hypot(near[:, 0], near[:, 1]).max() < 2.5


def test_segments_in_view_keep_every_segment_the_image_shows(frame):
    from perception.visibility.scene import scan_planes
    from sim2d.geometry import to_body

    rng = np.random.default_rng(5)
    for _ in range(20):
        f = frame(
            x=float(rng.uniform(-3, 3)),
            y=float(rng.uniform(-2, 2)),
            theta=float(rng.uniform(-3, 3)),
            tilt=float(rng.uniform(-0.1, 0.5)),
        )
        scene = Scene(f)
        k = scene.camera.intrinsics
        seen = set(scene.segments_in_view().tolist())
        # every segment with a sample point inside the image is kept
        for i, (a, b) in enumerate(scene.features.segments):
            for t in np.linspace(0, 1, 21):
                x, y = to_body((f.pose.x, f.pose.y, f.pose.theta), *(a + t * (b - a)))
                uv = scene.camera.project_point((float(x), float(y), 0.0))
                if uv is not None and 0 <= uv[0] <= k.width and 0 <= uv[1] <= k.height:
                    assert i in seen
        cols = np.arange(2, k.width, 4) + 0.5
        pts = scene.line_points(cols, 0.0, False, scene.scan_rows(6), scan_planes(k, cols, None))
        assert len(pts) == 0 or np.isfinite(pts).all()
