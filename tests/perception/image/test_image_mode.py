import math

import numpy as np
import pytest

from perception.camera import Camera
from perception.fitting.evaluate import line_point_errors
from perception.image.colors import ColorClass
from perception.image.debug import save_debug_image
from perception.image.pipeline import ImagePerception, Vision
from perception.image.render import Lighting, Renderer
from perception.visibility.scene import Scene
from sim2d.controller import HeadState, Pose2D, RobotId, RobotTruth, SensorFrame
from sim2d.field import FieldGeometry


def test_render_gives_a_yuv_image_with_the_ball_where_it_projects(frame):
    f = frame(ball=(1.0, 0.1))
    scene = Scene(f)
    renderer = Renderer(seed=3)
    image = renderer.render(scene)
    assert image.shape == (160, 208, 3) and image.dtype == np.uint8
    ball = scene.ball_view()
    labels = renderer.labels(scene)
    assert labels[int(ball.v), int(ball.u)] == ColorClass.ORANGE
    assert labels[159, 5] == ColorClass.GREEN


def test_lighting_varies_per_match_and_repeats_with_the_seed(frame):
    scene = Scene(frame())
    assert Lighting.for_match(1) != Lighting.for_match(2)
    a, b = Renderer(seed=5).render(scene), Renderer(seed=5).render(scene)
    np.testing.assert_array_equal(a, b)
    assert not np.array_equal(a, Renderer(seed=6).render(scene))


@pytest.mark.parametrize("distance,side", [(0.6, 0.1), (1.2, -0.2), (2.0, 0.3)])
def test_ball_distance_and_bearing_from_the_image(frame, distance, side):
    f = frame(x=-1.0, ball=(distance - 1.0, side), tilt=0.15)
    ball = ImagePerception(seed=1).perceive(f).ball
    assert ball is not None
    assert ball.distance == pytest.approx(math.hypot(distance, side), rel=0.05)
    assert ball.bearing == pytest.approx(math.atan2(side, distance), abs=0.02)
    assert ball.distance_from_size == pytest.approx(math.hypot(distance, side), rel=0.12)


def test_robots_are_told_apart_by_team_colour(frame):
    f = frame(x=-1.0, others=(("blue", 1, 0.0, 0.35), ("red", 3, 0.5, -0.5)), ball=(3.0, 1.9))
    robots = sorted(ImagePerception(seed=2).perceive(f).robots, key=lambda r: r.team)
    assert [r.team for r in robots] == ["blue", "red"]
    assert robots[0].distance == pytest.approx(math.hypot(1.0, 0.35), rel=0.1)
    assert robots[1].bearing == pytest.approx(math.atan2(-0.5, 1.5), abs=0.03)


def test_goal_posts_and_goal_from_the_image(frame):
    f = frame(x=0.5, y=-0.3, tilt=0.05, ball=(2.5, 1.8))
    marks = {m.name: m for m in ImagePerception(seed=1).perceive(f).landmarks}
    assert {"yellow_goal", "yellow_goal_left_post", "yellow_goal_right_post"} <= set(marks)
    left = marks["yellow_goal_left_post"]
    assert left.distance == pytest.approx(math.hypot(2.5, 1.0), rel=0.08)
    assert left.bearing == pytest.approx(math.atan2(1.0, 2.5), abs=0.02)


def test_beacon_is_named_by_its_upper_colour(frame):
    f = frame(x=-1.5, y=0.0, theta=math.atan2(2.3, 1.5), tilt=-0.05, ball=(-2.5, 0.0))
    marks = {m.name: m for m in ImagePerception(seed=1).perceive(f).landmarks}
    assert "beacon_left" in marks
    assert marks["beacon_left"].distance == pytest.approx(math.hypot(1.5, 2.3), rel=0.1)


def test_line_points_lie_on_the_field_lines(frame):
    f = frame(x=-0.4, tilt=0.3, ball=(-2.0, 1.0))
    perception = ImagePerception(seed=1)
    pts = perception.perceive(f).line_points
    assert len(pts) > 20
    xy = np.array([(p.x, p.y) for p in pts])
    errors = line_point_errors(Scene(f), xy)
    assert len(errors) == len(xy)
    near = errors[:, 0] < 1.5
    assert np.abs(errors[near, 1]).max() < 0.03
    assert np.median(np.abs(errors[:, 1])) < 0.03


def test_vision_rejects_an_image_of_the_wrong_size():
    with pytest.raises(ValueError, match=r"image shape=\(10, 10, 3\)"):
        Vision().process(np.zeros((10, 10, 3), np.uint8), Camera(0.2))


def test_debug_image_is_written(frame, tmp_path):
    f = frame(others=(("blue", 1, 1.5, 0.3),))
    perception = ImagePerception(seed=1)
    perception.perceive(f)
    out = save_debug_image(tmp_path / "dbg" / "cam.png", perception.last, Camera.from_head(f.head))
    assert out.exists() and out.stat().st_size > 1000


def test_lines_only_behind_the_lens_are_not_drawn(frame):
    # a view where a field line lies next to the camera but wholly behind its near plane,
    # and no line is cut by it
    f = frame(x=-1.4507, y=-1.6612, theta=-2.4329, pan=0.8266, tilt=-0.0381, height=0.2569)
    perception = ImagePerception(seed=1)
    perception.perceive(f)
    assert perception.last is not None and perception.last.image.shape == (160, 208, 3)


PLANE = 2 * 0.01 + 0.025  # the depth at which stripes are cut (2 * NEAR + line width)


@pytest.mark.parametrize(
    "pose,head",
    [
        ((3.0, 2.0, math.pi), (0.0, 0.0, 0.22)),  # on a field corner, along the side line
        ((0.0, 0.0, math.pi / 2), (0.0, math.pi / 2, 0.22)),  # on the halfway line, down
        ((0.0, 0.5, 0.0), (0.0, -math.pi / 2, 0.22)),  # straight up: no ground in view
        ((0.0, -2.0, 0.0), (math.pi, math.pi / 2, 0.001)),  # lens on the side line
        ((2.35 - PLANE, 1.0 - 0.0125, 0.0), (0.0, 0.0, 0.22)),  # a line end at the cut plane
        ((-3.0 - 0.0125 - PLANE, 0.0, 0.0), (0.0, 0.0, 0.22)),  # a whole line at the plane
        ((1.0, 1.0, 0.0), (0.0, 0.3, 3.0)),  # the highest camera
    ],
)
def test_field_line_stripes_in_degenerate_views(frame, pose, head):
    import warnings

    from perception.image.render import LIMIT, _ground_quads

    x, y, theta = pose
    pan, tilt, height = head
    scene = Scene(frame(x, y, theta, pan=pan, tilt=tilt, height=height, ball=(x + 1.0, y)))
    with warnings.catch_warnings():
        warnings.simplefilter("error")  # no division by zero, no invalid casts
        quads = _ground_quads(scene)
        image = Renderer(seed=1).render(scene)
    assert quads.dtype == np.int32 and quads.shape[1:] == (4, 2)
    assert np.abs(quads).max(initial=0) <= LIMIT
    assert image.shape == (160, 208, 3)


def test_field_line_stripes_for_any_camera_pose():
    import warnings

    from hypothesis import given, settings
    from hypothesis import strategies as st

    from perception.image.render import LIMIT, _ground_quads
    from tests.perception.conftest import make_frame

    @settings(max_examples=150, deadline=None)
    @given(
        st.floats(-3.5, 3.5),
        st.floats(-2.5, 2.5),
        st.floats(-math.pi, math.pi),
        st.floats(-math.pi, math.pi),
        st.floats(-math.pi / 2, math.pi / 2),
        st.floats(0.001, 3.0),
    )
    def check(x, y, theta, pan, tilt, height):
        f = make_frame(x, y, theta, pan=pan, tilt=tilt, height=height, ball=(x + 1.0, y))
        with warnings.catch_warnings():
            warnings.simplefilter("error")
            quads = _ground_quads(Scene(f))
        assert quads.dtype == np.int32 and quads.shape[1:] == (4, 2)
        assert np.abs(quads).max(initial=0) <= LIMIT

    check()


def test_line_points_of_a_painted_stripe_lie_on_its_centre(frame):
    # a level camera over plain carpet; a white stripe painted across the image below the
    # horizon is found on every column scan, a stripe down the image on the row scans
    from perception.image.colortable import default_table
    from perception.image.render import Renderer as R

    f = frame(tilt=0.3, ball=(-2.0, 0.0))
    scene = Scene(f)
    renderer = R(seed=1)
    carpet, line = renderer.colors["carpet"], renderer.colors["line"]
    image = np.empty((160, 208, 3), np.uint8)
    image[:] = carpet
    image[120:124] = line  # rows 120..123: centre 122.0
    image[140:, 101:104] = line  # columns 101..103 below row 140: centre 102.5
    vision = Vision(default_table())
    result = vision.process(image, scene.camera)
    assert len(result.line_points) > 40
    uv = _image_points(result, scene.camera)
    across = np.abs(uv[:, 1] - 122.0) < 1e-9
    assert across.sum() == 52  # every column scan
    down = uv[~across]  # the rest: on the row scans below row 140, on the stripe's centre
    assert len(down) >= 2 and (down[:, 1] > 140).all()
    np.testing.assert_allclose(down[:, 0], 102.5, atol=1e-9)


def _image_points(result, camera: Camera) -> np.ndarray:
    """The image points of a result's ground line points."""
    pts = [camera.project_point((x, y, 0.0)) for x, y in result.line_points]
    return np.round(np.array(pts), 6)


def test_line_points_of_a_rolled_camera_lie_on_the_field_lines(frame):
    # rolled scan lines are not image columns: the flat scan interpolates their pixels
    f = frame(x=-0.4, tilt=0.3, ball=(-2.0, 1.0))
    camera = Camera(f.head.camera_height, f.head.pan, f.head.tilt, roll=0.15)
    scene = Scene(f, camera=camera)
    result = Vision(seed=1).process(Renderer(seed=1).render(scene), camera)
    xy = np.array([(p.x, p.y) for p in result.percepts.line_points])
    assert len(xy) > 20
    errors = line_point_errors(scene, xy)
    assert np.median(np.abs(errors[:, 1])) < 0.03


def test_a_scrap_of_goal_colour_at_the_image_edge_is_no_goal():
    """At kick-off, looking down at the ball: a few yellow pixels of the far goal at the top
    corner of the image. Their two ends once made two posts 5 cm apart, and a goal."""

    me = Pose2D(-0.32, -0.08, 0.007)
    others = [
        ("red", 1, -1.53, -0.63, 2.64), ("red", 3, -1.14, 0.36, 1.33),
        ("red", 4, -1.18, -1.05, 0.0), ("blue", 1, 1.73, -0.79, 0.63),
        ("blue", 2, 0.95, -0.07, 3.13), ("blue", 3, 1.99, -0.58, 3.14),
        ("blue", 4, 1.6, 0.32, 1.91),
    ]  # fmt: skip
    robots = [RobotTruth(RobotId("red", 2), me)]
    robots += [RobotTruth(RobotId(t, n), Pose2D(x, y, th)) for t, n, x, y, th in others]
    frame = SensorFrame(8.1, me, HeadState(0.233, 0.4514, 0.2), (0.0, 0.0), tuple(robots))
    assert Scene(frame).landmark_views() == []  # no goal post is in view
    for seed in range(3):
        percepts = ImagePerception(seed=seed).perceive(frame)
        assert percepts.ball is not None and percepts.landmarks == []


def _match_frame(me: tuple, head: tuple, ball: tuple, others: list, who: tuple) -> SensorFrame:
    """A frame of robot ``who`` (team, number) from a match: its pose, head pan and tilt,
    the ball and the others (team, number, x, y, theta)."""
    robots = [RobotTruth(RobotId(*who), Pose2D(*me))]
    robots += [RobotTruth(RobotId(t, n), Pose2D(x, y, th)) for t, n, x, y, th in others]
    return SensorFrame(1.0, Pose2D(*me), HeadState(*head, 0.2), ball, tuple(robots))


def _misnamed(frame: SensorFrame, seeds: range) -> list[str]:
    """Landmarks the image mode reports more than 30% or 0.2 rad from the one they name."""
    field, pose, wrong = FieldGeometry(), frame.pose, []
    for seed in seeds:
        for m in ImagePerception(seed=seed).perceive(frame).landmarks:
            x, y = field.landmark(m.name).position
            true_d = math.hypot(x - pose.x, y - pose.y)
            true_b = math.atan2(y - pose.y, x - pose.x) - pose.theta
            off = math.remainder(m.bearing - true_b, math.tau)
            if abs(m.distance / true_d - 1) > 0.3 or abs(off) > 0.2:
                wrong.append(m.name)
    return wrong


def test_a_goal_foot_alone_at_the_top_corner_names_no_post():
    """Looking down near the centre: the yellow goal's right post's foot pokes into the
    image's top right corner. It was reported as the left post in every lighting."""
    others = [
        ("red", 1, 1.94, -0.7, 0.75), ("red", 2, 0.96, -0.08, 3.14), ("red", 3, 2.1, -0.41, -2.51),
        ("red", 4, 1.51, 0.64, 3.08), ("blue", 1, -1.76, -0.49, 2.7),
        ("blue", 3, -1.07, 0.69, 0.11), ("blue", 4, -1.07, -1.06, 0.01),
    ]  # fmt: skip
    frame = _match_frame((-0.32, -0.089, 0.008), (0.262, 0.4519), (0.0, 0.0), others, ("blue", 2))
    assert _misnamed(frame, range(6)) == []


def test_goal_colour_off_the_ground_is_no_goal():
    """A beacon's yellow part, not paired with its sky-blue part, once became a goal and two
    posts ten times too far (their feet at the horizon)."""
    others = [
        ("red", 1, -2.81, -0.55, 0.0), ("red", 3, -0.82, -0.59, -0.46),
        ("red", 4, -1.69, -0.38, -0.36), ("blue", 1, 2.81, -0.52, -3.13),
        ("blue", 2, -0.11, -0.58, 2.83), ("blue", 3, 0.02, -0.81, -3.03),
        ("blue", 4, 0.94, -0.39, -2.83),
    ]  # fmt: skip
    me, head, ball = (-0.594, -0.451, -0.163), (-0.8828, 0.377), (-0.39, -0.8)
    frame = _match_frame(me, head, ball, others, ("red", 2))
    assert _misnamed(frame, range(6)) == []
