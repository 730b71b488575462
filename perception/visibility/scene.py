"""What one camera image contains: the field's features in the body frame, their images,
clipping against the image border and occlusion by nearer robots.

Both camera modes start here: the renderer draws these features, the geometric mode turns
the visible ones straight into percepts.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from functools import lru_cache
from typing import NamedTuple

import numpy as np

from perception.camera import NEAR, Camera, CameraIntrinsics
from perception.visibility.scene_kernels import object_table, scene_points
from perception.visibility.shadows import points_hidden
from sim2d.controller import SensorFrame
from sim2d.field import FieldGeometry, Landmark, Point

CIRCLE_PIECES = 64  # fine enough that pieces of the circle do not look like corners
LANDMARK_KINDS = ("goal", "post", "beacon")


@dataclass(frozen=True)
class RobotLook:
    """How a robot looks to a camera: a cylinder with a team-coloured jersey band."""

    radius: float = 0.1
    height: float = 0.28
    jersey_bottom: float = 0.08
    jersey_top: float = 0.2


@dataclass(frozen=True)
class FieldFeatures:
    """Field-frame arrays of one ``FieldGeometry``, computed once.

    ``points`` stacks every static 3-D point a camera projects: landmark feet, landmark
    tops, line crossings, then line segment ends (two per segment).
    """

    segments: np.ndarray  # (M, 2, 2) line centre segments, centre circle as a polygon
    crossings: np.ndarray  # (P, 2)
    crossing_kinds: tuple[str, ...]
    landmarks: tuple[Landmark, ...]
    landmark_xy: np.ndarray  # (L, 2)
    points: np.ndarray  # (2L + P + 2M, 3)
    goal_posts: tuple[tuple[int, int, int], ...]  # (goal, left post, right post) landmark rows
    landmark_half: np.ndarray  # (L,) half width of each landmark's coloured part
    landmark_mid: np.ndarray  # (L,) middle height of each landmark's coloured part
    stripe_ends: np.ndarray  # (M, 2, 3) line ends, each lengthened by half the line width
    stripe_sides: np.ndarray  # (M, 3) half the line width across each line
    stripe_corners: np.ndarray  # (4M, 3) a + side, b + side, b - side, a - side per line
    segment_mid: np.ndarray  # (M, 3) middle of each line segment (on the ground)
    segment_reach: np.ndarray  # (M,) half its length: its bounding sphere's radius
    # per landmark as plain values (read by plain Python every frame)
    landmark_kinds: tuple[str, ...] = ()
    landmark_names: tuple[str, ...] = ()
    landmark_half_list: tuple[float, ...] = ()
    landmark_mid_list: tuple[float, ...] = ()
    # for ``object_table``: the ball's (radius) then each landmark's half width and
    # occlusion height (middle of its coloured part), and ``goal_posts`` as an array
    object_half: np.ndarray = field(default_factory=lambda: np.zeros(0))
    object_mid: np.ndarray = field(default_factory=lambda: np.zeros(0))
    goal_post_rows: np.ndarray = field(default_factory=lambda: np.zeros((0, 3), np.int64))

    @property
    def stripe_ends_flat(self) -> np.ndarray:
        """``stripe_ends`` as (2M, 3): a0, b0, a1, b1, ..."""
        return self.stripe_ends.reshape(-1, 3)


@lru_cache(maxsize=8)
def field_features(field: FieldGeometry) -> FieldFeatures:
    segs = [np.array(s, dtype=float) for s in field.lines]
    (cx, cy), r = field.circles[0]
    a = np.linspace(0.0, 2 * math.pi, CIRCLE_PIECES + 1)
    ring = np.stack([cx + r * np.cos(a), cy + r * np.sin(a)], axis=1)
    segs += [ring[i : i + 2] for i in range(CIRCLE_PIECES)]
    points, kinds = _crossings(field)  # of straight lines (the circle's are not detected)
    marks = field.landmarks
    lm = np.array([m.position for m in marks], dtype=float)
    half, z0, z1 = _object_extents(field, RobotLook(), [m.kind for m in marks])
    segments = np.array(segs)
    crossings = np.array(points, dtype=float)
    flat = segments.reshape(-1, 2)
    stack = np.concatenate(
        [
            np.column_stack([lm, z0]),
            np.column_stack([lm, z1]),
            np.column_stack([crossings, np.zeros(len(crossings))]),
            np.column_stack([flat, np.zeros(len(flat))]),
        ]
    )
    names = [m.name for m in marks]
    goals = tuple(
        (
            names.index(f"{c}_goal"),
            names.index(f"{c}_goal_left_post"),
            names.index(f"{c}_goal_right_post"),
        )
        for c in ("yellow", "skyblue")
    )
    ends, sides = _stripes(segments, field.line_width)
    a, b = ends[:, 0], ends[:, 1]
    corners = np.stack([a + sides, b + sides, b - sides, a - sides], axis=1).reshape(-1, 3)
    return FieldFeatures(
        segments,
        crossings,
        tuple(kinds),
        marks,
        lm,
        stack,
        goals,
        half,
        (z0 + z1) / 2,
        ends,
        sides,
        corners,
        np.column_stack([segments.mean(axis=1), np.zeros(len(segments))]),
        np.hypot(*(segments[:, 1] - segments[:, 0]).T) / 2 + 1e-6,
        tuple(m.kind for m in marks),
        tuple(names),
        tuple(half.tolist()),
        tuple(((z0 + z1) / 2).tolist()),
        np.concatenate([[field.ball_radius], half]),
        np.concatenate([[field.ball_radius], (z0 + z1) / 2]),
        np.array(goals, dtype=np.int64).reshape(-1, 3),
    )


def _stripes(segments: np.ndarray, width: float) -> tuple[np.ndarray, np.ndarray]:
    """Lines as stripes: lengthened ends (so corners close) and the half-width side vector."""
    along = segments[:, 1] - segments[:, 0]
    along /= np.linalg.norm(along, axis=1, keepdims=True)
    side = np.stack([-along[:, 1], along[:, 0], np.zeros(len(along))], axis=1) * (width / 2)
    a = segments[:, 0] - along * (width / 2)
    b = segments[:, 1] + along * (width / 2)
    ends = np.stack([a, b], axis=1)
    return np.concatenate([ends, np.zeros((*ends.shape[:2], 1))], axis=2), side


def _crossings(field: FieldGeometry) -> tuple[list[tuple[float, float]], list[str]]:
    """Where two straight lines meet: L (two ends), T (one end), X (no end)."""
    found: dict[tuple[float, float], str] = {}
    lines = field.lines
    for i, (a, b) in enumerate(lines):
        for c, d in lines[i + 1 :]:
            hit = _intersect(a, b, c, d)
            if hit is None:
                continue
            point, end_ab, end_cd = hit
            kind = "L" if end_ab and end_cd else "T" if end_ab or end_cd else "X"
            key = (round(point[0], 6), round(point[1], 6))
            found[key] = kind
    return list(found), list(found.values())


def _intersect(
    a: Point, b: Point, c: Point, d: Point, eps: float = 1e-9
) -> tuple[Point, bool, bool] | None:
    """Where segments ab and cd meet, and whether that is an end of each."""
    r = (b[0] - a[0], b[1] - a[1])
    s = (d[0] - c[0], d[1] - c[1])
    den = r[0] * s[1] - r[1] * s[0]
    if abs(den) < eps:
        return None
    qp = (c[0] - a[0], c[1] - a[1])
    t = (qp[0] * s[1] - qp[1] * s[0]) / den
    u = (qp[0] * r[1] - qp[1] * r[0]) / den
    if not (-eps <= t <= 1 + eps and -eps <= u <= 1 + eps):
        return None
    point = (a[0] + t * r[0], a[1] + t * r[1])
    return point, min(t, 1 - t) < 1e-6, min(u, 1 - u) < 1e-6


def scan_planes(k: CameraIntrinsics, columns: np.ndarray, rows: np.ndarray | None) -> np.ndarray:
    """Planes through the lens (normals in camera coordinates) of image columns and rows."""
    cols = np.asarray(columns, dtype=float)
    planes = [np.column_stack([np.full(len(cols), k.fx), np.zeros(len(cols)), k.cx - cols])]
    if rows is not None and len(rows):
        r = np.asarray(rows, dtype=float)
        planes.append(np.column_stack([np.zeros(len(r)), np.full(len(r), k.fy), k.cy - r]))
    return np.concatenate(planes)


@lru_cache(maxsize=4)
def _frustum(k: CameraIntrinsics) -> np.ndarray:
    """Unit inward normals (3, 4) of the view frustum's sides in camera coordinates; the
    near plane is left out (a sphere behind it is behind the camera, beside the view)."""
    normals = np.array(
        [
            [k.fx, 0.0, k.cx],
            [-k.fx, 0.0, k.width - k.cx],
            [0.0, k.fy, k.cy],
            [0.0, -k.fy, k.height - k.cy],
        ]
    )
    return (normals / np.linalg.norm(normals, axis=1, keepdims=True)).T


@lru_cache(maxsize=4)
def _row_planes(k: CameraIntrinsics) -> np.ndarray:
    """The plane of every pixel row's centre line, by row index."""
    return scan_planes(k, np.zeros(0), np.arange(k.height) + 0.5)


def _object_extents(
    f: FieldGeometry, lk: RobotLook, kinds: list[str]
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Half width and the lowest and highest coloured height of each object kind."""
    table = {
        "ball": (f.ball_radius, 0.0, 2 * f.ball_radius),
        "goal": (f.goal_width / 2, 0.0, f.goal_height),
        "post": (f.post_radius, 0.0, f.goal_height),
        "beacon": (f.beacon_radius, f.beacon_height / 2, f.beacon_height),
        "robot": (lk.radius, lk.jersey_bottom, lk.jersey_top),
    }
    return tuple(np.array([table[k][j] for k in kinds]) for j in range(3))  # type: ignore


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


class Scene:
    """Every feature of the field as one robot's camera sees it.

    All points are moved from the field frame into the camera frame with one affine map;
    ``objects()`` gives the ball, landmarks and robots with their image boxes, border cuts and
    occlusion flags; lines and crossings come as arrays.
    """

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
        self.features = feats = field_features(f)
        self.pose = pose = frame.pose
        me = (pose.x, pose.y)
        others = [
            r
            for r in frame.robots
            if not r.penalized and (r.pose.x - me[0]) ** 2 + (r.pose.y - me[1]) ** 2 > 1e-12
        ]
        self.robot_teams = [r.id.team for r in others]
        n_r = len(others)
        bx, by = frame.ball
        dyn = [bx, by, 0.0, bx, by, 2 * f.ball_radius]
        for z in (lk.jersey_bottom, lk.jersey_top):
            for r in others:
                dyn += (r.pose.x, r.pose.y, z)
        # one array for body points, camera points and the field-to-camera map (a, b)
        n = len(feats.points) + len(dyn) // 3
        out = np.empty((2 * n + 4, 3))
        scene_points(
            feats.points, np.array(dyn).reshape(-1, 3), pose.x, pose.y, pose.theta,
            cam.rotation, cam.height, out,
        )  # fmt: skip
        self._body, self._cam, self._a, self._b = out[:n], out[n : 2 * n], out[2 * n : -1], out[-1]
        n_l = len(feats.landmarks)
        self._n_l, self._n_r = n_l, n_r
        p = len(feats.crossings)
        self._cross = slice(2 * n_l, 2 * n_l + p)
        self._segs = slice(2 * n_l + p, len(feats.points))
        self._dyn = len(feats.points)
        self._objects: list[View] | None = None

    @property
    def ball(self) -> np.ndarray:
        """The ball's body x, y."""
        return self._body[self._dyn, :2]

    @property
    def robot_xy(self) -> np.ndarray:
        """The other robots' body x, y (N, 2), in ``robot_teams`` order."""
        return self._body[self._dyn + 2 : self._dyn + 2 + self._n_r, :2]

    @property
    def landmark_xy(self) -> np.ndarray:
        """Body x, y of ``features.landmarks`` (L, 2)."""
        return self._body[: self._n_l, :2]

    @property
    def segments(self) -> np.ndarray:
        """The field lines' centre segments in the body frame (M, 2, 2)."""
        return self._body[self._segs, :2].reshape(-1, 2, 2)

    def field_to_camera(self, points: np.ndarray) -> np.ndarray:
        """Field-frame points (..., 3) to this camera's coordinates."""
        return points @ self._a.T + self._b

    @property
    def field_to_camera_map(self) -> tuple[np.ndarray, np.ndarray]:
        """``(m, offset)``: field points p (N, 3) to camera coordinates ``p @ m + offset``."""
        return self._a.T, self._b

    # -- occlusion --------------------------------------------------------------------------

    def occluded(self, xy: np.ndarray, z: float | np.ndarray = 0.0) -> np.ndarray:
        """Which body points (N, 2) at height z hide behind a nearer robot's cylinder."""
        xy = np.ascontiguousarray(np.atleast_2d(xy), dtype=float)
        if len(self.robot_xy) == 0:
            return np.zeros(len(xy), dtype=bool)
        heights = np.ascontiguousarray(np.broadcast_to(np.asarray(z, dtype=float), len(xy)))
        robots = np.ascontiguousarray(self.robot_xy, dtype=float)
        return points_hidden(
            robots, xy, heights, self.camera.height, self.look.radius, self.look.height
        )

    # -- objects ----------------------------------------------------------------------------

    def kinds(self) -> list[str]:
        return ["ball", *self.features.landmark_kinds] + ["robot"] * self._n_r

    def names(self) -> list[str]:
        return ["ball", *self.features.landmark_names, *self.robot_teams]

    def objects(self) -> list[View]:
        """Ball, landmarks and robots in front of the camera reaching into the image,
        farthest first (the order a painter draws them), occluded ones flagged."""
        if self._objects is None:
            self._objects = self._compute_objects()
        return self._objects

    def _compute_objects(self) -> list[View]:
        feats, lk = self.features, self.look
        table = np.empty((len(feats.object_half) + self._n_r, 12))
        m = object_table(
            self._body, self._cam, self._dyn, self._n_r, feats.object_half, feats.object_mid,
            feats.goal_post_rows, self.camera.intrinsics.vector,
            lk.radius, lk.height, lk.jersey_bottom, self.camera.height, table,
        )  # fmt: skip
        kinds, names = self.kinds(), self.names()
        views = []
        for i, x, y, u0, v0, u1, v1, u, v, size, cut, hidden in table[:m].tolist():
            j = int(i)
            box = (u0, v0, u1, v1)
            views.append(View(kinds[j], names[j], x, y, u, v, cut == 1.0, size, box, hidden == 1.0))
        return views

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

    def crossing_table(
        self, margin: float = 4.0, occlude: bool = True
    ) -> tuple[np.ndarray, np.ndarray]:
        """Body points (N, 2) of the visible line crossings and their rows in ``features``."""
        c = self._cam[self._cross]
        k = self.camera.intrinsics
        z = np.where(c[:, 2] > NEAR, c[:, 2], -1.0)
        u, v = k.cx + k.fx * c[:, 0] / z, k.cy + k.fy * c[:, 1] / z
        inside = (z > 0) & (u >= margin) & (u <= k.width - margin)
        inside &= (v >= margin) & (v <= k.height - margin)
        idx = np.nonzero(inside)[0]
        xy = self._body[self._cross][idx, :2]
        if occlude and len(idx) and self._n_r:
            keep = ~self.occluded(xy, 0.0)
            idx, xy = idx[keep], xy[keep]
        return xy, idx

    def crossing_views(self, margin: float = 4.0) -> list[View]:
        xy, idx = self.crossing_table(margin)
        kinds = self.features.crossing_kinds
        return [
            View("crossing", kinds[i], float(p[0]), float(p[1]), 0.0, 0.0)
            for p, i in zip(xy, idx, strict=True)
        ]

    def line_points(
        self,
        columns: np.ndarray,
        min_width_px: float = 0.0,
        occlude: bool = True,
        rows: np.ndarray | None = None,
        column_planes: np.ndarray | None = None,
    ) -> np.ndarray:
        """Ground points (N, 2) where the image columns ``columns`` (and image ``rows``)
        cross a field line (``column_planes``: the columns' planes, precomputed).

        Only crossings in front of the camera, inside the image, at least ``min_width_px``
        thick in the image (thin far lines vanish) and, with ``occlude``, not hidden by a
        robot are kept.
        """
        k = self.camera.intrinsics
        c = self._cam[self._segs]
        a, dc = c[0::2], c[1::2] - c[0::2]
        body = self.segments
        seen = self.segments_in_view()
        a, dc, body = a[seen], dc[seen], body[seen]  # segments out of view: none
        # each scan line is a plane through the lens, n . p = 0; a segment A + s D meets it
        # at s = -(n . A) / (n . D)
        planes = scan_planes(k, columns, rows) if column_planes is None else column_planes
        if column_planes is not None and rows is not None and len(rows):
            planes = np.concatenate([planes, _row_planes(k).take(rows.astype(int), axis=0)])
        with np.errstate(divide="ignore", invalid="ignore"):
            s = -(a @ planes.T) / (dc @ planes.T)  # (M, K)
            p = a[:, None, :] + s[..., None] * dc[:, None, :]  # (M, K, 3)
            depth = p[..., 2]
            u = k.cx + k.fx * p[..., 0] / depth
            v = k.cy + k.fy * p[..., 1] / depth
        hit = (s >= 0) & (s <= 1) & (depth > NEAR) & (u >= 0) & (u < k.width)
        hit &= (v >= 0) & (v < k.height)
        idx = np.flatnonzero(hit)
        segs = body.take(idx // hit.shape[1], axis=0)
        ground = segs[:, 0] + s.take(idx)[:, None] * (segs[:, 1] - segs[:, 0])
        if min_width_px > 0 and len(ground):
            # a line of width w at ground distance d is fy h w / (h^2 + d^2) pixels thick
            # (seen across; seen along it looks thicker, which the fitted rates absorb)
            h = self.camera.height
            limit = k.fy * h * self.field.line_width / min_width_px - h * h
            ground = ground[ground[:, 0] ** 2 + ground[:, 1] ** 2 <= limit]
        if occlude and self._n_r and len(ground):
            ground = ground[~self.occluded(ground, 0.0)]
        return ground

    def segments_in_view(self, margin: float = 0.0) -> np.ndarray:
        """Indices of the line segments whose bounding sphere reaches into the view frustum
        (a conservative test in three array calls: most segments, the centre circle's
        pieces above all, are far outside the image); ``margin`` widens the spheres."""
        feats = self.features
        mid = self.field_to_camera(feats.segment_mid)
        reach = feats.segment_reach + margin
        inside = np.dot(mid, _frustum(self.camera.intrinsics)) > -reach[:, None]
        return np.flatnonzero(inside.all(axis=1))

    def scan_rows(self, step: int) -> np.ndarray:
        """The image rows the image mode scans along (below the horizon, without roll)."""
        k, cam = self.camera.intrinsics, self.camera
        if cam.roll != 0 or abs(cam.tilt) >= math.pi / 2 - 1e-6:
            return np.zeros(0)
        hv = k.cy - k.fy * math.tan(cam.tilt)  # the horizon's row without roll
        start = max(int(math.ceil(hv)), 0)
        return np.arange(start + step // 2, k.height, step) + 0.5
