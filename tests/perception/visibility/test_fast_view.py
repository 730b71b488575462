"""The geometric mode's fast view finds exactly what the full scene model finds."""

from __future__ import annotations

import math

import numpy as np
import pytest

from perception.camera import CameraError, CameraIntrinsics
from perception.fitting.evaluate import random_frame
from perception.image.scanlines import ROW_STEP
from perception.visibility.fast_view import FastView, FrameNumbers
from perception.visibility.scene import LANDMARK_KINDS, RobotLook, Scene
from perception.visibility.view_lines import ScanGrid
from sim2d.controller import HeadState, SensorFrame
from sim2d.field import FieldGeometry

K = CameraIntrinsics()
MIN_WIDTH = 0.03


def fast_view(step: int = 4, look: RobotLook | None = None) -> tuple[FastView, np.ndarray]:
    columns = np.arange(step // 2, K.width, step) + 0.5
    grid = ScanGrid(tuple(columns.tolist()), ROW_STEP, MIN_WIDTH)
    view = FastView(FieldGeometry(), K, look or RobotLook(), grid)
    return view, columns


def unmatched(a: np.ndarray, b: np.ndarray, tol: float = 0.003) -> int:
    """How many points of a have no point of b within ``tol`` metres."""
    if not len(a) or not len(b):
        return len(a)
    gap = np.hypot(a[:, None, 0] - b[None, :, 0], a[:, None, 1] - b[None, :, 1])
    return int((gap.min(axis=1) > tol).sum())


def expected(frame: SensorFrame, columns: np.ndarray, look: RobotLook | None = None):
    scene = Scene(frame, look=look)
    objects = [
        (o.kind, o.name, round(o.x, 9), round(o.y, 9), o.cut, o.box[3] <= K.height)
        for o in scene.objects()
        if not o.occluded
        and (o.kind not in LANDMARK_KINDS or (o.box[0] >= 0 and o.box[2] <= K.width))
    ]
    crossings = sorted((round(x, 9), round(y, 9)) for x, y in scene.crossing_table()[0].tolist())
    lines = scene.line_points(columns, MIN_WIDTH, True, scene.scan_rows(ROW_STEP))
    return objects, crossings, lines


def found(view: FastView, frame: SensorFrame):
    v = view.view(frame)
    objects = [
        (o.kind, o.name, round(o.x, 9), round(o.y, 9), o.cut, o.foot_in_image) for o in v.objects
    ]
    crossings = sorted((round(x, 9), round(y, 9)) for x, y, _ in v.crossings)
    return objects, crossings, np.column_stack([v.line_x, v.line_y]).reshape(-1, 2)


def assert_same_view(view: FastView, frame: SensorFrame, columns, look=None) -> tuple[int, int]:
    """Objects and crossings exactly as the scene model has them; line points at the same
    places (the scene's centre circle is a polygon, the fast view's a circle, less than a
    millimetre apart, which near-tangent scan lines can move by more along the line).
    Returns (points, points without a partner) for the caller to bound."""
    objects, crossings, lines = found(view, frame)
    want_objects, want_crossings, want_lines = expected(frame, columns, look)
    assert objects == want_objects
    assert crossings == want_crossings
    return len(want_lines), unmatched(want_lines, lines) + unmatched(lines, want_lines)


@pytest.mark.parametrize("step", [4, 16])
def test_random_frames_match_the_scene_model(step):
    view, columns = fast_view(step)
    rng = np.random.default_rng(11)
    points = strays = 0
    for _ in range(300):
        n, odd = assert_same_view(view, random_frame(rng), columns)
        points, strays = points + n, strays + odd
    assert points > 300 * (60 if step == 4 else 15)  # the frames do show lines
    assert strays <= 0.01 * points


def test_axis_aligned_view_with_lines_parallel_to_the_image_sides(frame):
    """theta = pan = 0: field lines run exactly parallel to frustum planes (zero divisors)."""
    view, columns = fast_view()
    for x, y in ((-2.0, 0.0), (0.0, 0.0), (1.5, -1.0), (-2.7, 1.2)):
        for tilt in (0.0, 0.3):
            f = frame(x=x, y=y, theta=0.0, pan=0.0, tilt=tilt, ball=(x + 1.0, y))
            n, strays = assert_same_view(view, f, columns)
            assert strays <= max(2, 0.02 * n)


def test_a_camera_above_the_robots_sees_over_them(frame):
    """With the camera higher than a robot, rays may pass over it: points are tested one by one."""
    low = RobotLook(height=0.15)
    view, columns = fast_view(look=low)
    others = (("blue", 1, 0.8, 0.0), ("red", 3, 1.6, 0.3))
    f = frame(x=-1.0, tilt=0.2, height=0.25, others=others)
    n, strays = assert_same_view(view, f, columns, low)
    assert n > 20 and strays <= 2


def test_robots_in_front_hide_lines_and_crossings(frame):
    view, _ = fast_view()
    clear = frame(x=-1.5, y=0.0, tilt=0.3)
    blocked = frame(x=-1.5, y=0.0, tilt=0.3, others=(("blue", 1, -1.0, 0.0),))
    assert len(view.view(blocked).line_x) < len(view.view(clear).line_x)


@pytest.mark.parametrize(
    "head, field",
    [
        (HeadState(0.0, 0.1, -0.2), "camera_height"),
        (HeadState(0.0, 0.1, 9.0), "camera_height"),
        (HeadState(4.0, 0.1, 0.2), "pan"),
        (HeadState(0.0, math.nan, 0.2), "tilt"),
        (HeadState(0.0, 2.0, 0.2), "tilt"),
    ],
)
def test_impossible_camera_parameters_are_named(frame, head, field):
    view, _ = fast_view()
    f = frame()
    bad = SensorFrame(f.time, f.pose, head, f.ball, f.robots, f.sounds)
    with pytest.raises(CameraError, match=field):
        view.view(bad)


def test_centre_circle_points_lie_on_the_circle(frame):
    view, _ = fast_view()
    x0 = -1.4
    v = view.view(frame(x=x0, y=0.0, theta=0.0, tilt=0.35, ball=(-2.5, 1.5)))
    radius = FieldGeometry().circles[0][1]
    on_circle = [
        abs(math.hypot(x + x0, y) - radius) < 1e-9 for x, y in zip(v.line_x, v.line_y, strict=True)
    ]
    assert sum(on_circle) >= 10


def test_a_frame_is_one_array_of_pose_camera_ball_and_robots(frame):
    f = frame(others=(("blue", 1, 1.0, 0.3),))
    numbers = FrameNumbers()
    head = f.head
    assert numbers(f).dtype == np.float64
    assert numbers(f).tolist() == [
        f.pose.x, f.pose.y, f.pose.theta, head.camera_height, head.pan, head.tilt, *f.ball,
        0.0, 0.0, 0.0, 1.0, 0.3, 0.0,
    ]  # fmt: skip
    alone = frame()
    assert numbers(alone).tolist()[-3:] == [0.0, 0.0, 0.0]
    assert numbers(f).tolist()[-3:] == [1.0, 0.3, 0.0]
