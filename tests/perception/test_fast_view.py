"""The geometric mode's fast view finds exactly what the full scene model finds."""

from __future__ import annotations

import math

import numpy as np
import pytest

from perception.camera import CameraError, CameraIntrinsics
from perception.evaluate import random_frame
from perception.fast_view import FastView
from perception.scanlines import ROW_STEP
from perception.scene import LANDMARK_KINDS, RobotLook, Scene
from sim2d.controller import HeadState, SensorFrame
from sim2d.field import FieldGeometry

K = CameraIntrinsics()
MIN_WIDTH = 0.03


def fast_view(step: int = 4, look: RobotLook | None = None) -> tuple[FastView, np.ndarray]:
    columns = np.arange(step // 2, K.width, step) + 0.5
    view = FastView(FieldGeometry(), K, look or RobotLook(), columns.tolist(), ROW_STEP, MIN_WIDTH)
    return view, columns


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
    return objects, crossings, sorted(map(tuple, np.round(lines, 7).tolist()))


def found(view: FastView, frame: SensorFrame):
    v = view.view(frame)
    objects = [
        (o.kind, o.name, round(o.x, 9), round(o.y, 9), o.cut, o.foot_in_image) for o in v.objects
    ]
    crossings = sorted((round(x, 9), round(y, 9)) for x, y, _ in v.crossings)
    lines = sorted(zip(np.round(v.line_x, 7).tolist(), np.round(v.line_y, 7).tolist(), strict=True))
    return objects, crossings, lines


@pytest.mark.parametrize("step", [4, 16])
def test_random_frames_match_the_scene_model(step):
    view, columns = fast_view(step)
    rng = np.random.default_rng(11)
    points = 0
    for _ in range(300):
        frame = random_frame(rng)
        want = expected(frame, columns)
        assert found(view, frame) == want
        points += len(want[2])
    assert points > 300 * (60 if step == 4 else 15)  # the frames do show lines


def test_axis_aligned_view_with_lines_parallel_to_the_image_sides(frame):
    """theta = pan = 0: field lines run exactly parallel to frustum planes (zero divisors)."""
    view, columns = fast_view()
    for x, y in ((-2.0, 0.0), (0.0, 0.0), (1.5, -1.0), (-2.7, 1.2)):
        for tilt in (0.0, 0.3):
            f = frame(x=x, y=y, theta=0.0, pan=0.0, tilt=tilt, ball=(x + 1.0, y))
            assert found(view, f) == expected(f, columns)


def test_a_camera_above_the_robots_sees_over_them(frame):
    """With the camera higher than a robot, rays may pass over it: points are tested one by one."""
    low = RobotLook(height=0.15)
    view, columns = fast_view(look=low)
    others = (("blue", 1, 0.8, 0.0), ("red", 3, 1.6, 0.3))
    f = frame(x=-1.0, tilt=0.2, height=0.25, others=others)
    assert found(view, f) == expected(f, columns, low)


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
