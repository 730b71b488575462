"""What one camera image contains, for the renderer and the evaluation.

A ``Scene`` asks the fast view's kernel (``fast_view.look_from``), the one model of what a
camera sees that the geometric mode's frames use too, which objects reach into the image
(with their image boxes, border cuts and occlusion by nearer robots), which line crossings
it shows and where scan lines cross the field lines; and it gives the renderer the map from
field to camera coordinates.
"""

from __future__ import annotations

import math
from typing import NamedTuple

import numpy as np

from perception.camera import Camera, CameraIntrinsics
from perception.jit import kernel
from perception.visibility.camera_pose import camera_pose
from perception.visibility.fast_view import FastView, look_from
from perception.visibility.features import (
    LANDMARK_KINDS,
    FieldFeatures,
    RobotLook,
    field_features,
)
from perception.visibility.view_lines import ScanGrid
from perception.visibility.view_objects import SIGHTING
from sim2d.controller import SensorFrame
from sim2d.field import FieldGeometry


class View(NamedTuple):
    """An object as the camera sees it; ``x, y`` are body-frame ground coordinates (a named
    tuple: a scene makes several a frame)."""

    kind: str  # "ball", "goal", "post", "beacon", "robot", "crossing"
    name: str  # landmark name, team colour of a robot, or crossing kind
    x: float
    y: float
    u: float  # image of the reference point (may lie outside the image when cut)
    v: float
    cut: bool = False  # partly outside the image
    size: float = 0.0  # apparent half width in pixels
    box: tuple[float, float, float, float] = (0.0, 0.0, 0.0, 0.0)  # u0, v0, u1, v1
    occluded: bool = False  # hidden behind a nearer robot

    @property
    def distance(self) -> float:
        return math.hypot(self.x, self.y)

    @property
    def bearing(self) -> float:
        return math.atan2(self.y, self.x)


_VIEWS: dict[tuple[int, CameraIntrinsics, RobotLook], tuple[FastView, FieldFeatures]] = {}


def _view(
    field: FieldGeometry, features: FieldFeatures, k: CameraIntrinsics, look: RobotLook
) -> FastView:
    """The fast view of a field, camera and look for objects and crossings (no scan lines:
    lines are found nowhere thinner than infinitely many pixels). Kept by the identity of
    the field's ``features`` (``field_features`` gives equal fields the same; hashing a
    ``FieldGeometry`` again would cost microseconds), which it holds on to."""
    key = (id(features), k, look)
    kept = _VIEWS.get(key)
    if kept is None:
        if len(_VIEWS) >= 8:
            _VIEWS.clear()
        grid = ScanGrid((), 1, math.inf)
        kept = _VIEWS[key] = (FastView(field, k, look, grid), features)
    return kept[0]


class Scene:
    """Every feature of the field as one robot's camera (by default its head's) sees it."""

    def __init__(
        self,
        frame: SensorFrame,
        field: FieldGeometry | None = None,
        camera: Camera | None = None,
        look: RobotLook | None = None,
    ) -> None:
        self.field = f = field or FieldGeometry()
        self.camera = cam = camera or Camera.from_head(frame.head)
        self.look = lk = look or RobotLook()
        self.features = field_features(f)
        self.pose = frame.pose
        self._view = view = _view(f, self.features, cam.intrinsics, lk)
        self._robots = view.frame_records.robots(frame).copy()  # (its arrays are reused)
        self._teams = [r.id.team for r in frame.robots]
        self._ball = (float(frame.ball[0]), float(frame.ball[1]))
        sightings = np.empty(view.first_robot + len(self._robots), SIGHTING)
        crossings = np.empty((len(view.crossings), 3))
        self._map = np.empty((4, 3))
        n_obj, n_cross, _ = self._look(view.settings, view.tables, sightings, crossings)
        self._sightings, self._crossings = sightings[:n_obj], crossings[:n_cross]
        self._objects: list[View] | None = None

    def _look(
        self, settings: np.ndarray, tables: tuple[np.ndarray, ...], sightings: np.ndarray,
        crossings: np.ndarray, points: np.ndarray | None = None,
    ) -> tuple[int, int, int]:  # fmt: skip
        points = np.empty((3, 0)) if points is None else points
        cam, pose, (bx, by) = self.camera, self.pose, self._ball
        landmarks, goal_posts, field_crossings, segments, columns = tables
        return scene_view(
            pose.x, pose.y, pose.theta, cam.height, cam.pan, cam.tilt, cam.roll, bx, by,
            self._robots, settings, landmarks, goal_posts, field_crossings, segments, columns,
            cam.rotation, sightings, crossings, points, self._map,
        )  # fmt: skip

    @property
    def segments(self) -> np.ndarray:
        """The field lines' centre segments (the circle's pieces among them) in the body
        frame (M, 2, 2)."""
        c, s = math.cos(self.pose.theta), math.sin(self.pose.theta)
        tx, ty = -c * self.pose.x - s * self.pose.y, s * self.pose.x - c * self.pose.y
        p = self.features.segments
        return np.stack(
            [c * p[..., 0] + s * p[..., 1] + tx, -s * p[..., 0] + c * p[..., 1] + ty], -1
        )

    @property
    def field_to_camera_map(self) -> tuple[np.ndarray, np.ndarray]:
        """``(m, offset)``: field points p (N, 3) to camera coordinates ``p @ m + offset``."""
        return self._map[:3].T, self._map[3]

    # -- objects ----------------------------------------------------------------------------

    def objects(self) -> list[View]:
        """Ball, landmarks and robots in front of the camera reaching into the image,
        farthest first (the order a painter draws them), occluded ones flagged."""
        if self._objects is None:
            first, marks = self._view.first_robot, self._view.landmarks
            views = []
            for (
                row,
                x,
                y,
                u0,
                v0,
                u1,
                v1,
                u,
                v,
                size,
                cut,
                hidden,
                _,
                _,
            ) in self._sightings.tolist():
                j = int(row)
                if j == 0:
                    kind, name = "ball", "ball"
                elif j < first:
                    kind, name = marks[j - 1]
                else:
                    kind, name = "robot", self._teams[j - first]
                views.append(
                    View(kind, name, x, y, u, v, cut == 1.0, size, (u0, v0, u1, v1), hidden == 1.0)
                )
            self._objects = views
        return self._objects

    def visible(self, kind: str) -> list[View]:
        return [o for o in self.objects() if o.kind == kind and not o.occluded]

    def ball_view(self) -> View | None:
        balls = self.visible("ball")
        return balls[0] if balls else None

    def landmark_views(self) -> list[View]:
        return [o for o in self.objects() if o.kind in LANDMARK_KINDS and not o.occluded]

    def robot_views(self) -> list[View]:
        return self.visible("robot")

    # -- crossings and lines ----------------------------------------------------------------

    def crossing_table(self) -> tuple[np.ndarray, np.ndarray]:
        """Body points (N, 2) of the line crossings the image shows clear of its border and
        of robots, and their rows in ``features``."""
        return self._crossings[:, :2].copy(), self._crossings[:, 2].astype(np.int64)

    def crossing_views(self) -> list[View]:
        xy, idx = self.crossing_table()
        kinds = self.features.crossing_kinds
        return [
            View("crossing", kinds[i], float(p[0]), float(p[1]), 0.0, 0.0)
            for p, i in zip(xy, idx, strict=True)
        ]

    def line_points(
        self, columns: np.ndarray, min_width_px: float = 0.0, row_step: int | None = None
    ) -> np.ndarray:
        """Ground points (N, 2) where the image columns ``columns`` (pixel centres' u) and,
        given ``row_step``, the image mode's scan rows below the horizon cross a field line
        at least ``min_width_px`` thick in the image, in view and hidden by no robot."""
        view, k = self._view, self.camera.intrinsics
        cols = np.sort(np.asarray(columns, dtype=float))
        settings = view.settings.copy()
        settings["min_width_px"] = min_width_px
        settings["row_step_px"] = math.inf if row_step is None else row_step
        rows = 0 if row_step is None else k.height // row_step
        # each straight line meets a scan line at most once, the circle twice
        points = np.empty((3, (len(self.field.lines) + 2) * (len(cols) + rows + 2)))
        sightings = np.empty(view.first_robot + len(self._robots), SIGHTING)
        crossings = np.empty((len(view.crossings), 3))
        tables = (*view.tables[:-1], cols)
        n = self._look(settings, tables, sightings, crossings, points)[2]
        return points[:2, :n].T.copy()


@kernel
def scene_view(
    x: float, y: float, theta: float, h: float, pan: float, tilt: float, roll: float,
    bx: float, by: float, robots: np.ndarray, settings: np.ndarray, landmarks: np.ndarray,
    goal_posts: np.ndarray, crossings: np.ndarray, segments: np.ndarray, columns: np.ndarray,
    rot: np.ndarray, sightings: np.ndarray, crossings_out: np.ndarray, points: np.ndarray,
    field_map: np.ndarray,
) -> tuple[int, int, int]:  # fmt: skip
    """``fast_view.look_from`` for a camera (axes ``rot`` as rows: ``Camera.rotation``) at
    height h, panned, tilted and rolled, on a robot at (x, y, theta), the ball at (bx, by);
    and into ``field_map`` (4, 3) the map (a, b) of field points to its coordinates (camera
    point = a @ field point + b: a its first three rows, b the fourth)."""
    c, s = math.cos(theta), math.sin(theta)
    rb = np.array(((c, s, 0.0), (-s, c, 0.0), (0.0, 0.0, 1.0)))  # field -> body rotation
    tx, ty = -c * x - s * y, s * x - c * y  # field -> body offset
    for i in range(3):
        field_map[3, i] = rot[i, 0] * tx + rot[i, 1] * ty - rot[i, 2] * h
        for j in range(3):
            field_map[i, j] = rot[i, 0] * rb[0, j] + rot[i, 1] * rb[1, j] + rot[i, 2] * rb[2, j]
    fr = camera_pose(x, y, theta, h, pan, tilt, roll)
    return look_from(
        fr, bx, by, robots, settings, landmarks, goal_posts, crossings, segments, columns,
        sightings, crossings_out, points,
    )  # fmt: skip
