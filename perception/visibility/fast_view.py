"""The geometric mode's look at one frame: what is in view and where, in the body frame.

``Scene`` models a whole camera image for the renderer. The geometric mode needs less: which
objects, crossings and line points the image mode could find. This computes the same
visibility as ``Scene`` in one compiled kernel a frame (``look``): the objects one by one
(``perception.visibility.view_objects``), each field line clipped to the camera's view analytically
(``perception.visibility.view_lines``), and robots' shadows cut out as intervals
(``perception.visibility.shadows``). The field's tables become arrays once, in ``FastView``.
``tests/perception/test_fast_view.py`` checks it against ``Scene``.
"""

from __future__ import annotations

import math
import struct
from dataclasses import dataclass
from typing import NamedTuple

import numpy as np

from perception.camera import MAX_CAMERA_HEIGHT, Camera, CameraIntrinsics
from perception.jit import kernel
from perception.kernel_tools import set_row
from perception.visibility.camera_pose import Lens, camera_pose
from perception.visibility.scene import LANDMARK_KINDS, RobotLook, _object_extents, field_features
from perception.visibility.shadows import shadows
from perception.visibility.view_lines import ScanGrid, line_points, scan
from perception.visibility.view_objects import (
    ROW,
    reaches_image,
    visible_crossings,
    visible_objects,
)
from sim2d.controller import SensorFrame
from sim2d.field import FieldGeometry

# ``look``'s numbers: the camera, how robots and the ball look, the centre circle, the scan
FX, FY, CX, CY, WIDTH, HEIGHT = range(6)
RADIUS, ROBOT_TOP, JERSEY_BOTTOM, JERSEY_TOP, BALL_RADIUS = range(6, 11)
CIRCLE_X, CIRCLE_Y, CIRCLE_R = range(11, 14)
ROW_STEP, MIN_WIDTH_PX, LINE_WIDTH = range(14, 17)
# ``FastView.tables`` in order, as ``kernel_tools.pack`` numbers them
NUMBERS, LANDMARKS, GOAL_POSTS, CROSSINGS, SEGMENTS, COLUMNS = range(6)


class Sighting(NamedTuple):
    """A ball, landmark or robot the camera can see, not hidden behind a nearer robot."""

    kind: str  # "ball", "goal", "post", "beacon", "robot"
    name: str  # landmark name, team colour of a robot, or "ball"
    x: float  # body frame, metres
    y: float
    cut: bool  # partly outside the image
    foot_in_image: bool  # its lowest point is inside the image (distance from it is sound)


@dataclass
class FrameView:
    """Everything the geometric mode turns into percepts, all in the body frame."""

    objects: list[Sighting]
    crossings: list[tuple[float, float, str]]  # x, y, kind ("L", "T", "X")
    line_x: list[float]  # ground points where scan lines cross a field line
    line_y: list[float]


# ``FrameNumbers``: the robot's pose, its camera, the ball, then each robot's x, y, penalized
PX, PY, THETA, CAMERA_H, PAN, TILT, BALL_X, BALL_Y, FIRST_ROBOT_NUMBER = range(9)


class FrameNumbers:
    """``frame_numbers(frame)``: ``look``'s frame argument, one float array (one kernel
    argument). One ``struct`` call writes the numbers into an array kept for their count,
    half a microsecond less than a new ``np.array``: the array holds until the next call."""

    def __init__(self) -> None:
        self._layouts: dict[int, tuple[struct.Struct, np.ndarray]] = {}

    def __call__(self, frame: SensorFrame) -> np.ndarray:
        pose, head = frame.pose, frame.head
        flat = [pose.x, pose.y, pose.theta, head.camera_height, head.pan, head.tilt, *frame.ball]
        for r in frame.robots:
            pose = r.pose
            flat += (pose.x, pose.y, r.penalized)
        layout = self._layouts.get(len(flat))
        if layout is None:
            layout = self._layouts[len(flat)] = struct.Struct(f"{len(flat)}d"), np.empty(len(flat))
        layout[0].pack_into(layout[1], 0, *flat)
        return layout[1]


@kernel
def camera_ok(h: float, pan: float, tilt: float) -> bool:
    """Whether ``Camera`` accepts a camera at height h, panned and tilted (nan fails)."""
    return 0.0 < h <= MAX_CAMERA_HEIGHT and abs(pan) <= math.pi and abs(tilt) <= math.pi / 2


def camera_error(frame: SensorFrame, k: CameraIntrinsics) -> None:
    """Raise the camera's own error for a frame ``camera_ok`` refuses, naming the value."""
    Camera.from_head(frame.head, k)
    raise AssertionError(f"camera_ok and Camera disagree on {frame.head}")


class Seen(NamedTuple):
    """``FastView.look_at``'s result: how many of its output rows hold what is seen."""

    objects: int  # rows of ``FastView.objects``: object row, body x, y, cut, foot in image
    crossings: int  # rows of ``FastView.crossings``: body x, y, crossing row
    points: int  # columns of ``FastView.points``: body x, y of line points, their line


class FastView:
    """``view(frame)``: the visible features of one camera frame (``Scene`` semantics).

    ``look_at(frame)`` is the same without Python objects: it fills ``objects``,
    ``crossings`` and ``points`` and returns their counts (``Seen``); ``frame_numbers(frame)``
    (``FrameNumbers``) and ``tables`` are the kernel ``look``'s arguments, for callers that
    compile it into their own kernel. An object row is 0 for the ball, ``1 + i`` for landmark
    i of ``landmarks`` and ``first_robot + j`` for robot j of ``frame.robots``.
    """

    def __init__(self, field: FieldGeometry, k: CameraIntrinsics, look: RobotLook, grid: ScanGrid):
        self.field, self.k, self.look = field, k, look
        feats = field_features(field)
        marks = feats.landmarks
        self.landmarks = [(m.kind, m.name) for m in marks]
        self.first_robot = 1 + len(marks)
        half, z0, z1 = _object_extents(field, look, [m.kind for m in marks])
        self._landmarks = np.column_stack(
            [feats.landmark_xy, z0, z1, half, feats.landmark_mid,
             [m.kind in LANDMARK_KINDS for m in marks]]
        )  # fmt: skip
        self._goal_posts = 1.0 + np.array(feats.goal_posts, dtype=float).reshape(-1, 3)
        self._crossings = np.asarray(feats.crossings, dtype=float).reshape(-1, 2)
        self.crossing_kinds = feats.crossing_kinds
        self._segments = np.array([(*a, b[0] - a[0], b[1] - a[1]) for a, b in field.lines])
        self.line_count = len(self._segments) + 1  # a line point's line: a segment, the circle
        (ccx, ccy), radius = field.circles[0]
        numbers = (
            k.fx, k.fy, k.cx, k.cy, k.width, k.height,
            look.radius, look.height, look.jersey_bottom, look.jersey_top, field.ball_radius,
            ccx, ccy, radius,
            grid.row_step, grid.min_width_px, field.line_width,
        )  # fmt: skip
        columns = np.sort(np.asarray(grid.columns, dtype=float))
        # each straight line meets a scan line at most once, the circle twice
        per_line = len(columns) + k.height // grid.row_step + 2
        self.points = np.empty((3, (len(self._segments) + 2) * per_line))
        self.crossings = np.empty((len(self._crossings), 3))
        self.objects = np.empty((self.first_robot + 16, 5))
        self.frame_numbers = FrameNumbers()
        # ``look``'s arguments after the frame's, in order
        self.tables = (
            np.array(numbers, dtype=float), self._landmarks, self._goal_posts, self._crossings,
            self._segments, columns,
        )  # fmt: skip

    def look_at(self, frame: SensorFrame) -> Seen:
        """Fill ``objects``, ``crossings`` and ``points`` with what ``frame`` shows."""
        numbers = self.frame_numbers(frame)
        rows = self.first_robot + (len(numbers) - FIRST_ROBOT_NUMBER) // 3
        if len(self.objects) < rows:
            self.objects = np.empty((rows, 5))
        seen = Seen(*look(numbers, *self.tables, self.objects, self.crossings, self.points))
        if seen.objects < 0:
            camera_error(frame, self.k)
        return seen

    def view(self, frame: SensorFrame) -> FrameView:
        seen = self.look_at(frame)
        objects = []
        for row, x, y, cut, foot in self.objects[: seen.objects].tolist():
            row = int(row)
            if row == 0:
                kind, name = "ball", "ball"
            elif row < self.first_robot:
                kind, name = self.landmarks[row - 1]
            else:
                kind, name = "robot", frame.robots[row - self.first_robot].id.team
            objects.append(Sighting(kind, name, x, y, bool(cut), bool(foot)))
        crossings = [
            (x, y, self.crossing_kinds[int(i)])
            for x, y, i in self.crossings[: seen.crossings].tolist()
        ]
        xs, ys = self.points[:2, : seen.points].tolist()
        return FrameView(objects, crossings, xs, ys)


@kernel
def look(
    frame: np.ndarray, numbers: np.ndarray, landmarks: np.ndarray, goal_posts: np.ndarray,
    crossings: np.ndarray, segments: np.ndarray, columns: np.ndarray,
    objects_out: np.ndarray, crossings_out: np.ndarray, points_out: np.ndarray,
) -> tuple[int, int, int]:  # fmt: skip
    """One frame's view (see ``FastView``) of ``FrameNumbers``: the robot's pose, its
    camera, the ball and every robot (the robot itself among them); ``numbers`` as ``FX``
    and the other indices above say. Returns the counts of objects, crossings and points,
    or -1 objects for a camera ``camera_ok`` refuses."""
    px, py, theta, h = frame[PX], frame[PY], frame[THETA], frame[CAMERA_H]
    pan, tilt, bx, by = frame[PAN], frame[TILT], frame[BALL_X], frame[BALL_Y]
    if not camera_ok(h, pan, tilt):
        return -1, 0, 0
    robots = frame[FIRST_ROBOT_NUMBER:]
    fr = camera_pose(px, py, theta, h, pan, tilt)
    p = numbers
    k = Lens(p[FX], p[FY], p[CX], p[CY], p[WIDTH], p[HEIGHT])
    radius, top, rb = p[RADIUS], p[ROBOT_TOP], p[BALL_RADIUS]
    # the other robots on the field: the object rows after the landmarks
    first, n_robots = 1 + len(landmarks), len(robots) // 3
    items = np.empty((first + n_robots, 7))
    set_row(items, np.int64(0), (bx, by, 0.0, 2 * rb, rb, rb, 0.0))  # the ball
    for i in range(len(landmarks)):
        for j in range(landmarks.shape[1]):
            items[1 + i, j] = landmarks[i, j]
    which = np.empty(n_robots, dtype=np.int64)
    everyone = np.empty((n_robots, 2))
    near = np.empty((n_robots, 2))
    n_others = n_near = np.int64(0)  # (not literals: see perception.kernel_tools)
    jersey = p[JERSEY_BOTTOM]
    for j in range(n_robots):
        x, y, penalized = robots[3 * j], robots[3 * j + 1], robots[3 * j + 2]
        ex, ey = x - px, y - py
        if penalized or ex * ex + ey * ey <= 1e-12:
            continue
        set_row(items, first + n_others, (x, y, jersey, p[JERSEY_TOP], radius, jersey, 0.0))
        which[n_others] = j
        set_row(everyone, n_others, (fr.c * ex + fr.s * ey, -fr.s * ex + fr.c * ey))
        if reaches_image(fr, k, x, y, radius, top):
            set_row(near, n_near, (everyone[n_others, 0], everyone[n_others, 1]))
            n_near += 1
        n_others += 1
    # any robot may hide an object (whose reference point may be outside the image); a
    # point inside the image only a robot reaching into the image
    sh = shadows(everyone[:n_others], h, pan, radius, top)
    n_obj = visible_objects(fr, k, sh, items[: first + n_others], goal_posts, objects_out)
    for i in range(n_obj):
        row = int(objects_out[i, ROW])
        if row >= first:
            objects_out[i, ROW] = first + which[row - first]
    sh = shadows(near[:n_near], h, pan, radius, top)
    n_cross = visible_crossings(fr, k, sh, crossings, crossings_out)
    sc = scan(fr, k, columns, p[ROW_STEP], p[MIN_WIDTH_PX], p[LINE_WIDTH])
    n_pts = line_points(fr, k, sc, sh, segments, p[CIRCLE_X : CIRCLE_R + 1], points_out)
    return n_obj, n_cross, n_pts
