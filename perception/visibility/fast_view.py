"""What one camera sees, in one compiled kernel call a frame (``look``; ``look_from`` for any
camera pose): the ball, landmarks and robots reaching into the image with their image boxes
and occlusion (``view_objects``), the line crossings clear of the border and of robots, and
where the scan lines cross the field lines (``view_lines``: each line clipped to the view
analytically, robots' shadows cut out as intervals, ``shadows``). The geometric mode's frames
call it (``perception.geometric.frame``), and so does ``scene.Scene`` for the renderer and
the evaluation. The field's tables become arrays once, in ``FastView``.
"""

from __future__ import annotations

import math
import operator
from collections.abc import Callable
from dataclasses import dataclass
from typing import Any, NamedTuple, NoReturn

import numpy as np

from perception.camera import MAX_CAMERA_HEIGHT, Camera, CameraIntrinsics
from perception.jit import kernel
from perception.kernel_tools import set_row
from perception.visibility.camera_pose import CameraPose, Lens, camera_pose
from perception.visibility.features import (
    LANDMARK_KINDS,
    RobotLook,
    field_features,
    object_extents,
)
from perception.visibility.shadows import shadows
from perception.visibility.view_lines import ScanGrid, line_points, scan
from perception.visibility.view_objects import (
    SIGHTING,
    reaches_image,
    visible_crossings,
    visible_objects,
)
from sim2d.controller import SensorFrame
from sim2d.field import FieldGeometry

# What ``look`` reads of a ``SensorFrame``: one ``FRAME`` record, then a ``ROBOT`` record per
# robot; each field read from the attributes (a number: the item) its path names. This is
# the one definition of the layout: ``FrameRecords`` reads a frame by it, and so do the
# geometric mode's C steps (perception/geometric/percept_glue.c), to which it is handed.
FRAME_SOURCES: dict[str, tuple[str | int, ...]] = {
    "x": ("pose", "x"),
    "y": ("pose", "y"),
    "theta": ("pose", "theta"),
    "camera_height": ("head", "camera_height"),
    "pan": ("head", "pan"),
    "tilt": ("head", "tilt"),
    "ball_x": ("ball", 0),
    "ball_y": ("ball", 1),
}
ROBOT_SOURCES: dict[str, tuple[str | int, ...]] = {
    "x": ("pose", "x"),
    "y": ("pose", "y"),
    "penalized": ("penalized",),
}
ROBOTS_SOURCE = ("robots",)  # the frame's robots
TEAM_SOURCE = ("id", "team")  # a robot's team
TIME_SOURCE = ("time",)  # the frame's time
FRAME = np.dtype([(name, np.float64) for name in FRAME_SOURCES])
ROBOT = np.dtype([(name, np.float64) for name in ROBOT_SOURCES])
# ``look``'s settings: the camera (pixels), how robots and the ball look and the centre
# circle (metres), the scan (``ScanGrid``)
VIEW_SETTINGS = np.dtype(
    [
        (name, np.float64)
        for name in (
            "fx",
            "fy",
            "cx",
            "cy",
            "width",
            "height",
            "robot_radius",
            "robot_top",
            "jersey_bottom",
            "jersey_top",
            "ball_radius",
            "circle_x",
            "circle_y",
            "circle_radius",
            "row_step_px",
            "min_width_px",
            "line_width",
        )  # fmt: skip
    ]
)
# ``FastView.tables`` in order, as ``kernel_tools.pack`` numbers them
LANDMARKS, GOAL_POSTS, CROSSINGS, SEGMENTS, COLUMNS = range(5)


class Sighting(NamedTuple):
    """A ball, landmark or robot the camera can see, not hidden behind a nearer robot."""

    kind: str  # "ball", "goal", "post", "beacon", "robot"
    name: str  # landmark name, team colour of a robot, or "ball"
    x: float  # body frame, metres
    y: float
    cut: bool  # partly outside the image
    foot_in_image: bool  # its lowest point is inside the image (distance from it is sound)


@dataclass
class VisibleFeatures:
    """Everything the geometric mode turns into percepts, all in the body frame."""

    objects: list[Sighting]
    crossings: list[tuple[float, float, str]]  # x, y, kind ("L", "T", "X")
    line_x: list[float]  # ground points where scan lines cross a field line
    line_y: list[float]


def reader(path: tuple[str | int, ...]) -> Callable[[object], Any]:
    """A function giving the value a ``FRAME_SOURCES`` path names, from an object on."""
    names = ".".join(step for step in path if isinstance(step, str))
    if not isinstance(path[-1], int):
        return operator.attrgetter(names)
    get, item = operator.attrgetter(names), path[-1]
    return lambda obj: get(obj)[item]


_FRAME_READERS = tuple(reader(path) for path in FRAME_SOURCES.values())
_ROBOT_READERS = tuple(reader(path) for path in ROBOT_SOURCES.values())
_ROBOTS_READER = reader(ROBOTS_SOURCE)


class FrameRecords:
    """``frame_records(frame)``: ``look``'s frame arguments, a ``FRAME`` record and the
    robots' ``ROBOT`` records (arrays kept for the robots' count: they hold until the next
    call)."""

    def __init__(self) -> None:
        self._frame = np.empty(1, FRAME)
        self._robots: dict[int, np.ndarray] = {}

    def __call__(self, frame: SensorFrame) -> tuple[np.ndarray, np.ndarray]:
        self._frame.view(np.float64)[:] = [read(frame) for read in _FRAME_READERS]
        return self._frame, self.robots(frame)

    def robots(self, frame: SensorFrame) -> np.ndarray:
        """The frame's ``ROBOT`` records alone."""
        each = _ROBOTS_READER(frame)
        robots = self._robots.get(len(each))
        if robots is None:
            robots = self._robots[len(each)] = np.empty(len(each), ROBOT)
        robots.view(np.float64)[:] = [read(r) for r in each for read in _ROBOT_READERS]
        return robots


@kernel
def camera_ok(h: float, pan: float, tilt: float) -> bool:
    """Whether ``Camera`` accepts a camera at height h, panned and tilted (nan fails)."""
    return 0.0 < h <= MAX_CAMERA_HEIGHT and abs(pan) <= math.pi and abs(tilt) <= math.pi / 2


def camera_error(frame: SensorFrame, k: CameraIntrinsics) -> NoReturn:
    """Raise the camera's own error for a frame ``camera_ok`` refuses, naming the value."""
    Camera.from_head(frame.head, k)
    raise AssertionError(f"camera_ok and Camera disagree on {frame.head}")


class Seen(NamedTuple):
    """``FastView.look_at``'s result: how many of its output rows hold what is seen."""

    objects: int  # rows of ``FastView.objects``: object row, body x, y, cut, foot in image
    crossings: int  # rows of ``FastView.crossings``: body x, y, crossing row
    points: int  # columns of ``FastView.points``: body x, y of line points, their line


class FastView:
    """``view(frame)``: what the geometric mode turns into percepts of one camera frame (the
    objects not hidden and, where the image mode needs them, with both edges in the image).

    ``look_at(frame)`` is the same without Python objects: it fills ``objects``,
    ``crossings`` and ``points`` and returns their counts (``Seen``); ``frame_records(frame)``
    (``FrameRecords``), ``settings`` and ``tables`` are the kernel ``look``'s arguments, for
    callers that compile it into their own kernel. An object row is 0 for the ball, ``1 + i``
    for landmark i of ``landmarks`` and ``first_robot + j`` for robot j of ``frame.robots``.
    """

    def __init__(self, field: FieldGeometry, k: CameraIntrinsics, look: RobotLook, grid: ScanGrid):
        self.field, self.k, self.look = field, k, look
        feats = field_features(field)
        marks = feats.landmarks
        self.landmarks = [(m.kind, m.name) for m in marks]
        self.first_robot = 1 + len(marks)
        half, z0, z1 = object_extents(field, look, [m.kind for m in marks])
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
        self.settings = np.array(
            [(
                k.fx, k.fy, k.cx, k.cy, k.width, k.height,
                look.radius, look.height, look.jersey_bottom, look.jersey_top, field.ball_radius,
                ccx, ccy, radius,
                grid.row_step, grid.min_width_px, field.line_width,
            )],
            dtype=VIEW_SETTINGS,
        )  # fmt: skip
        columns = np.sort(np.asarray(grid.columns, dtype=float))
        # each straight line meets a scan line at most once, the circle twice
        per_line = len(columns) + k.height // grid.row_step + 2
        self.points = np.empty((3, (len(self._segments) + 2) * per_line))
        self.crossings = np.empty((len(self._crossings), 3))
        self.objects = np.empty(self.first_robot + 16, SIGHTING)
        self.frame_records = FrameRecords()
        # ``look``'s tables, after the frame's records and ``settings``, in order
        self.tables = (self._landmarks, self._goal_posts, self._crossings, self._segments, columns)

    def look_at(self, frame: SensorFrame) -> Seen:
        """Fill ``objects``, ``crossings`` and ``points`` with what ``frame`` shows."""
        record, robots = self.frame_records(frame)
        rows = self.first_robot + len(robots)
        if len(self.objects) < rows:
            self.objects = np.empty(rows, SIGHTING)
        seen = Seen(
            *look(record, robots, self.settings, *self.tables, self.objects, self.crossings,
                  self.points)
        )  # fmt: skip
        if seen.objects < 0:
            camera_error(frame, self.k)
        return seen

    def view(self, frame: SensorFrame) -> VisibleFeatures:
        seen = self.look_at(frame)
        objects = []
        for s in self.objects[: seen.objects]:
            if s["hidden"] or not s["edges_seen"]:
                continue
            row, x, y, cut, foot = int(s["row"]), s["x"], s["y"], s["cut"], s["foot_in_image"]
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
        return VisibleFeatures(objects, crossings, xs, ys)


@kernel
def look(
    frame: np.ndarray, robots: np.ndarray, settings: np.ndarray, landmarks: np.ndarray,
    goal_posts: np.ndarray, crossings: np.ndarray, segments: np.ndarray, columns: np.ndarray,
    objects_out: np.ndarray, crossings_out: np.ndarray, points_out: np.ndarray,
) -> tuple[int, int, int]:  # fmt: skip
    """One frame's view (see ``FastView``) of its ``FRAME`` record (the robot's pose, its
    camera, the ball) and ``ROBOT`` records (every robot, the robot itself among them);
    ``settings`` a ``VIEW_SETTINGS`` record. Returns the counts of objects, crossings and
    points, or -1 objects for a camera ``camera_ok`` refuses."""
    f = frame[0]
    if not camera_ok(f.camera_height, f.pan, f.tilt):
        return -1, 0, 0
    fr = camera_pose(f.x, f.y, f.theta, f.camera_height, f.pan, f.tilt, 0.0)
    return look_from(
        fr, f.ball_x, f.ball_y, robots, settings, landmarks, goal_posts, crossings, segments,
        columns, objects_out, crossings_out, points_out,
    )  # fmt: skip


@kernel
def look_from(
    fr: CameraPose, bx: float, by: float, robots: np.ndarray, settings: np.ndarray,
    landmarks: np.ndarray, goal_posts: np.ndarray, crossings: np.ndarray, segments: np.ndarray,
    columns: np.ndarray, objects_out: np.ndarray, crossings_out: np.ndarray,
    points_out: np.ndarray,
) -> tuple[int, int, int]:  # fmt: skip
    """``look`` from a camera pose (any camera: ``perception.camera.Camera``'s roll too),
    the ball at (bx, by)."""
    p = settings[0]
    px, py, h, pan = fr.px, fr.py, fr.h, fr.pan
    k = Lens(p.fx, p.fy, p.cx, p.cy, p.width, p.height)
    radius, top, rb = p.robot_radius, p.robot_top, p.ball_radius
    # the other robots on the field: the object rows after the landmarks
    first, n_robots = 1 + len(landmarks), len(robots)
    items = np.empty((first + n_robots, 7))
    set_row(items, np.int64(0), (bx, by, 0.0, 2 * rb, rb, rb, 0.0))  # the ball
    for i in range(len(landmarks)):
        for j in range(landmarks.shape[1]):
            items[1 + i, j] = landmarks[i, j]
    which = np.empty(n_robots, dtype=np.int64)
    everyone = np.empty((n_robots, 2))
    near = np.empty((n_robots, 2))
    n_others = n_near = np.int64(0)  # (not literals: see perception.kernel_tools)
    jersey = p.jersey_bottom
    for j in range(n_robots):
        x, y, penalized = robots[j].x, robots[j].y, robots[j].penalized
        ex, ey = x - px, y - py
        if penalized or ex * ex + ey * ey <= 1e-12:
            continue
        set_row(items, first + n_others, (x, y, jersey, p.jersey_top, radius, jersey, 0.0))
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
        row = int(objects_out[i].row)
        if row >= first:
            objects_out[i].row = first + which[row - first]
    sh = shadows(near[:n_near], h, pan, radius, top)
    n_cross = visible_crossings(fr, k, sh, crossings, crossings_out)
    sc = scan(fr, k, columns, p.row_step_px, p.min_width_px, p.line_width)
    circle = np.array((p.circle_x, p.circle_y, p.circle_radius))
    n_pts = line_points(fr, k, sc, sh, segments, circle, points_out)
    return n_obj, n_cross, n_pts
