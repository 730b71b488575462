"""The geometric mode's look at one frame: what is in view and where, in plain floats.

``Scene`` models a whole camera image for the renderer. The geometric mode needs less: which
objects, crossings and line points the image mode could find, in the body frame. At this size
array calls, not arithmetic, cost the time, so this computes the same visibility as ``Scene``
with plain floats and few array calls: the objects one by one, each field line clipped to the
camera's view analytically (``perception.view_lines``), and robots' shadows cut out as
intervals (``perception.shadows``). ``tests/perception/test_fast_view.py`` checks it against
``Scene``.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import NamedTuple

from perception.camera import MAX_CAMERA_HEIGHT, NEAR, Camera, CameraIntrinsics, _rotation_rows
from perception.object_images import ObjectImage, in_view, is_cut, object_image, span_goals
from perception.scene import LANDMARK_KINDS, RobotLook, _object_extents, field_features
from perception.shadows import hidden, wedges
from perception.view_frame import ViewFrame, to_body
from perception.view_lines import LineSight, ScanGrid
from sim2d.controller import RobotTruth, SensorFrame
from sim2d.field import FieldGeometry

CROSSING_MARGIN = 4.0  # px: a crossing nearer the border than this is not recognised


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


class FastView:
    """``view(frame)``: the visible features of one camera frame (``Scene`` semantics).

    The objects and crossings are computed here, the line points on the scan lines of
    ``grid`` by ``LineSight``, occlusion by ``perception.shadows``.
    """

    def __init__(self, field: FieldGeometry, k: CameraIntrinsics, look: RobotLook, grid: ScanGrid):
        self.field, self.k, self.look = field, k, look
        feats = field_features(field)
        marks = feats.landmarks
        half, z0, z1 = _object_extents(field, look, [m.kind for m in marks])
        self._landmarks = [
            (m.kind, m.name, x, y, zb, zt, hw, mid)
            for m, (x, y), zb, zt, hw, mid in zip(
                marks,
                feats.landmark_xy.tolist(),
                z0.tolist(),
                z1.tolist(),
                half.tolist(),
                feats.landmark_mid.tolist(),
                strict=True,
            )
        ]
        self._goal_posts = feats.goal_posts
        self._crossings = [
            (float(x), float(y), kind)
            for (x, y), kind in zip(feats.crossings.tolist(), feats.crossing_kinds, strict=True)
        ]
        self.lines = LineSight(field, k, look, grid)

    # -- one frame -----------------------------------------------------------------------------

    def view(self, frame: SensorFrame) -> FrameView:
        head, pose = frame.head, frame.pose
        h, pan, tilt = head.camera_height, head.pan, head.tilt
        if not (0.0 < h <= MAX_CAMERA_HEIGHT and abs(pan) <= math.pi and abs(tilt) <= math.pi / 2):
            Camera.from_head(head, self.k)  # raises the camera's own error, naming the value
        right, down, forward = _rotation_rows(pan, tilt, 0.0)
        c, s = math.cos(pose.theta), math.sin(pose.theta)
        # field point (X, Y, Z) to camera: axis . (c dX + s dY, -s dX + c dY, Z - h)
        axes = [(a[0] * c - a[1] * s, a[0] * s + a[1] * c, a[2]) for a in (right, down, forward)]
        me = (pose.x, pose.y)
        others = [
            r
            for r in frame.robots
            if not r.penalized and (r.pose.x - me[0]) ** 2 + (r.pose.y - me[1]) ** 2 > 1e-12
        ]
        everyone = [to_body(r.pose.x - me[0], r.pose.y - me[1], c, s) for r in others]
        frame_ = ViewFrame(me, c, s, h, pan, axes, (right, down, forward), everyone, None)
        objects = self._objects(frame_, frame, others)  # (its reference point may be outside)
        # a point inside the image can only hide behind a robot reaching into the image
        near = [q for q, r in zip(everyone, others, strict=True) if self._reaches_image(frame_, r)]
        frame_ = frame_._replace(occluders=near, wedges=wedges(near, h, pan, self.look))
        crossings = self._visible_crossings(frame_)
        xs, ys = self.lines.points(frame_, tilt)
        return FrameView(objects, crossings, xs, ys)

    # -- objects -------------------------------------------------------------------------------

    def _objects(
        self, fr: ViewFrame, frame: SensorFrame, others: list[RobotTruth]
    ) -> list[Sighting]:
        """Ball, landmarks and robots reaching into the image, farthest first (as ``Scene``)."""
        f, lk, k = self.field, self.look, self.k
        bx, by = frame.ball
        rb = f.ball_radius
        items = [("ball", "ball", bx, by, 0.0, 2 * rb, rb, rb)]
        items += self._landmarks
        items += [
            ("robot", r.id.team, r.pose.x, r.pose.y, lk.jersey_bottom, lk.jersey_top, lk.radius,
             lk.jersey_bottom)
            for r in others
        ]  # fmt: skip
        (ax, ay, az), (dx_, dy_, dz), (gx, gy, gz) = fr.axes
        px, py, h = fr.me[0], fr.me[1], fr.h
        images: list[ObjectImage | None] = []
        for i, (_, _, x, y, zb, zt, half, _) in enumerate(items):
            ex, ey = x - px, y - py
            f0 = gx * ex + gy * ey
            hb, ht = zb - h, zt - h
            zcb, zct = f0 + gz * hb, f0 + gz * ht
            if zcb <= NEAR or zct <= NEAR:  # (partly) behind the camera: not drawn
                images.append(None)
                continue
            r0, d0 = ax * ex + ay * ey, dx_ * ex + dy_ * ey
            bottom, top = (r0 + az * hb, d0 + dz * hb, zcb), (r0 + az * ht, d0 + dz * ht, zct)
            images.append(object_image(bottom, top, half, k, ball=i == 0))
        span_goals(images, self._goal_posts, 1)
        seen = []
        for (kind, name, x, y, _, _, _, mid), image in zip(items, images, strict=True):
            if not in_view(image, k):
                continue
            box = image.box
            if kind in LANDMARK_KINDS and (box[0] < 0 or box[2] > k.width):
                continue  # the image mode needs both sides of a goal, post or beacon
            bx, by = to_body(x - px, y - py, fr.c, fr.s)
            if fr.occluders and hidden(fr, lk, bx * (1 - 1e-3), by * (1 - 1e-3), mid):
                continue
            seen.append(
                (image.depth, Sighting(kind, name, bx, by, is_cut(box, k), box[3] <= k.height))
            )
        seen.sort(key=lambda dv: -dv[0])
        return [v for _, v in seen]

    def _reaches_image(self, fr: ViewFrame, robot: RobotTruth) -> bool:
        """Whether a robot's cylinder at field (x, y) may cover some pixel (conservatively):
        only such a robot can hide anything the image shows."""
        k, lk = self.k, self.look
        (ax, ay, az), (dx_, dy_, dz), (gx, gy, gz) = fr.axes
        ex, ey = robot.pose.x - fr.me[0], robot.pose.y - fr.me[1]
        r0, d0, f0 = ax * ex + ay * ey, dx_ * ex + dy_ * ey, gx * ex + gy * ey
        us, vs = [], []
        for z in (-fr.h, lk.height - fr.h):
            depth = f0 + gz * z
            if depth <= lk.radius + NEAR:
                if depth < -lk.radius:
                    return False  # wholly behind the camera
                return True  # too near to bound: keep it
            grow = 2 + 1.5 * max(k.fx, k.fy) * lk.radius / (depth - lk.radius)
            u, v = k.cx + k.fx * (r0 + az * z) / depth, k.cy + k.fy * (d0 + dz * z) / depth
            us += (u - grow, u + grow)
            vs += (v - grow, v + grow)
        return max(us) >= 0 and min(us) <= k.width and max(vs) >= 0 and min(vs) <= k.height

    # -- crossings -----------------------------------------------------------------------------

    def _visible_crossings(self, fr: ViewFrame) -> list[tuple[float, float, str]]:
        k, m = self.k, CROSSING_MARGIN
        (ax, ay, az), (dx_, dy_, dz), (gx, gy, gz) = fr.axes
        px, py, h = fr.me[0], fr.me[1], fr.h
        out = []
        for x, y, kind in self._crossings:
            ex, ey = x - px, y - py
            z = gx * ex + gy * ey - gz * h
            if z <= NEAR:
                continue
            u = k.cx + k.fx * (ax * ex + ay * ey - az * h) / z
            if u < m or u > k.width - m:
                continue
            v = k.cy + k.fy * (dx_ * ex + dy_ * ey - dz * h) / z
            if v < m or v > k.height - m:
                continue
            bx, by = to_body(ex, ey, fr.c, fr.s)
            if fr.occluders and hidden(fr, self.look, bx, by, 0.0):
                continue
            out.append((bx, by, kind))
        return out
