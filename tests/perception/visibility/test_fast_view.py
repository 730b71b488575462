"""The fast view: what a camera sees, in one compiled call a frame."""

from __future__ import annotations

import math

import numpy as np
import pytest

from perception.camera import CameraError, CameraIntrinsics
from perception.fitting.evaluate import random_frame
from perception.image.scanlines import ROW_STEP
from perception.visibility.fast_view import (
    FRAME,
    FRAME_SOURCES,
    ROBOT,
    ROBOT_SOURCES,
    FastView,
    FrameRecords,
)
from perception.visibility.features import RobotLook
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


def on_field_lines(xy: np.ndarray, field: FieldGeometry, tol: float = 1e-6) -> np.ndarray:
    """Which field points (N, 2) lie on a straight field line or on the centre circle."""
    near = np.zeros(len(xy), dtype=bool)
    for a, b in field.lines:
        a, b = np.asarray(a, float), np.asarray(b, float)
        t = np.clip(((xy - a) @ (b - a)) / ((b - a) @ (b - a)), 0.0, 1.0)
        near |= np.hypot(*(xy - (a + t[:, None] * (b - a))).T) < tol
    (cx, cy), radius = field.circles[0]
    return near | (np.abs(np.hypot(xy[:, 0] - cx, xy[:, 1] - cy) - radius) < tol)


def field_points(f: SensorFrame, xs, ys) -> np.ndarray:
    c, s = math.cos(f.pose.theta), math.sin(f.pose.theta)
    x, y = np.asarray(xs), np.asarray(ys)
    return np.column_stack([f.pose.x + c * x - s * y, f.pose.y + s * x + c * y])


@pytest.mark.parametrize("step", [4, 16])
def test_random_frames_give_line_points_on_the_field_lines(step):
    view, _ = fast_view(step)
    rng = np.random.default_rng(11)
    points = 0
    for _ in range(200):
        f = random_frame(rng)
        v = view.view(f)
        xy = field_points(f, v.line_x, v.line_y)
        assert on_field_lines(xy, FieldGeometry()).all()
        points += len(xy)
    assert points > 200 * (60 if step == 4 else 15)  # the frames do show lines


def test_axis_aligned_view_with_lines_parallel_to_the_image_sides(frame):
    """theta = pan = 0: field lines run exactly parallel to frustum planes (zero divisors)."""
    view, _ = fast_view()
    for x, y in ((-2.0, 0.0), (0.0, 0.0), (1.5, -1.0), (-2.7, 1.2)):
        for tilt in (0.0, 0.3):
            f = frame(x=x, y=y, theta=0.0, pan=0.0, tilt=tilt, ball=(x + 1.0, y))
            v = view.view(f)
            xy = field_points(f, v.line_x, v.line_y)
            assert np.isfinite(xy).all() and on_field_lines(xy, FieldGeometry()).all()
            assert len(xy) > 0 or tilt == 0.0


def test_a_camera_above_the_robots_sees_over_them(frame):
    """With the camera higher than a robot, rays may pass over it: points are tested one by one."""
    others = (("blue", 1, -0.6, 0.0), ("red", 3, -0.4, 0.3))  # just ahead
    f = frame(x=-1.0, tilt=0.2, height=0.25, others=others)
    alone = frame(x=-1.0, tilt=0.2, height=0.25)
    seen = {}
    for name, look in (("low", RobotLook(height=0.15)), ("tall", RobotLook())):
        view, _ = fast_view(look=look)
        seen[name] = len(view.view(f).line_x)
    everything = len(fast_view()[0].view(alone).line_x)
    assert seen["tall"] < seen["low"] <= everything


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


def test_a_frame_is_read_into_its_records_by_their_sources(frame):
    f = frame(others=(("blue", 1, 1.0, 0.3),))
    records = FrameRecords()
    record, robots = records(f)
    assert record.dtype == FRAME and robots.dtype == ROBOT
    head = f.head
    assert record[0].tolist() == (
        f.pose.x, f.pose.y, f.pose.theta, head.camera_height, head.pan, head.tilt, *f.ball,
    )  # fmt: skip
    assert robots.tolist() == [(0.0, 0.0, 0.0), (1.0, 0.3, 0.0)]
    assert records(frame())[1].tolist() == [(0.0, 0.0, 0.0)]
    assert list(FRAME.names) == list(FRAME_SOURCES) and list(ROBOT.names) == list(ROBOT_SOURCES)
