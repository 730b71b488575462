"""The geometric mode's look at one frame: what is in view and where, in plain floats.

``Scene`` models a whole camera image for the renderer. The geometric mode needs less: which
objects, crossings and line points the image mode could find, in the body frame. At this size
array calls, not arithmetic, cost the time, so this computes the same visibility as ``Scene``
with plain floats and no arrays: the few objects one by one, each field line clipped to the
camera's view analytically (view frustum, near plane, and the distance beyond which a line is
too thin to find), and the scan lines' crossings with the clipped part placed directly from the
line's projective parameter. ``tests/perception/test_fast_view.py`` checks it against ``Scene``.
"""

from __future__ import annotations

import math
from bisect import bisect_left, bisect_right
from dataclasses import dataclass
from typing import NamedTuple

import numpy as np

from perception.camera import MAX_CAMERA_HEIGHT, NEAR, Camera, CameraIntrinsics, _rotation_rows
from perception.scene import LANDMARK_KINDS, RobotLook, _object_extents, field_features
from sim2d.controller import RobotTruth, SensorFrame
from sim2d.field import FieldGeometry

CROSSING_MARGIN = 4.0  # px: a crossing nearer the border than this is not recognised
Vec = tuple[float, float, float]
Wedge = tuple[float, float, float, float, float, float, float, float]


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


class _Segment(NamedTuple):
    x0: float  # field frame
    y0: float
    dx: float
    dy: float


class FastView:
    """``view(frame)``: the visible features of one camera frame (``Scene`` semantics).

    ``columns`` are the scan columns' image u (pixel centres); scan rows start below the
    horizon every ``row_step`` pixels, as the image mode scans. A line of the field counts
    only where it is at least ``min_width_px`` thick in the image.
    """

    def __init__(
        self,
        field: FieldGeometry,
        intrinsics: CameraIntrinsics,
        look: RobotLook,
        columns: list[float],
        row_step: int,
        min_width_px: float,
    ) -> None:
        self.field, self.k, self.look = field, intrinsics, look
        self.columns = sorted(columns)
        self.row_step = row_step
        self.min_width_px = min_width_px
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
        # the straight lines (the centre circle is met analytically, ``_circle_points``)
        self._segments = [_segment(a, b) for a, b in field.lines]
        (ccx, ccy), radius = field.circles[0]
        self._circle = (float(ccx), float(ccy), float(radius))
        # per line the terms the bounds are linear in: x0, y0, dx, dy, 1, P0 . D, |P0|^2
        self._terms = np.array(
            [
                (g.x0, g.y0, g.dx, g.dy, 1.0, g.x0 * g.dx + g.y0 * g.dy, g.x0**2 + g.y0**2)
                for g in self._segments
            ]
        ).T
        self._qa = np.array([g.dx * g.dx + g.dy * g.dy for g in self._segments])
        self._buffer = np.empty((18, len(self._segments)))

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
        everyone = [_body(r.pose.x - me[0], r.pose.y - me[1], c, s) for r in others]
        frame_ = _Frame(me, c, s, h, pan, axes, (right, down, forward), everyone, None)
        objects = self._objects(frame_, frame, others)  # (its reference point may be outside)
        # a point inside the image can only hide behind a robot reaching into the image
        near = [q for q, r in zip(everyone, others, strict=True) if self._reaches_image(frame_, r)]
        frame_ = frame_._replace(occluders=near, wedges=self._wedges(near, h, pan))
        crossings = self._visible_crossings(frame_)
        xs, ys = self._line_points(frame_, tilt)
        return FrameView(objects, crossings, xs, ys)

    # -- objects -------------------------------------------------------------------------------

    def _objects(self, fr: _Frame, frame: SensorFrame, others: list[RobotTruth]) -> list[Sighting]:
        """Ball, landmarks and robots reaching into the image, farthest first (as ``Scene``)."""
        f, lk, k = self.field, self.look, self.k
        fx, fy, cx, cy, width, height = k.fx, k.fy, k.cx, k.cy, k.width, k.height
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
        boxes: list[tuple[float, float, float, float] | None] = []
        refs, sizes, depths = [], [], []
        for i, (_, _, x, y, zb, zt, half, _) in enumerate(items):
            ex, ey = x - px, y - py
            r0, d0, f0 = ax * ex + ay * ey, dx_ * ex + dy_ * ey, gx * ex + gy * ey
            hb, ht = zb - h, zt - h
            zcb, zct = f0 + gz * hb, f0 + gz * ht
            if zcb <= NEAR or zct <= NEAR:
                boxes.append(None)
                refs.append(None)
                sizes.append(0.0)
                depths.append(0.0)
                continue
            xcb, ycb, xct, yct = r0 + az * hb, d0 + dz * hb, r0 + az * ht, d0 + dz * ht
            ub, vb = cx + fx * xcb / zcb, cy + fy * ycb / zcb
            ut, vt = cx + fx * xct / zct, cy + fy * yct / zct
            depth = min(zcb, zct)
            if i == 0:  # the ball: its centre and a circle's box
                zc = (zcb + zct) / 2
                u = cx + fx * (xcb + xct) / 2 / zc
                v = cy + fy * (ycb + yct) / 2 / zc
                size = fx * rb / math.sqrt(max(zc * zc - rb * rb, NEAR * NEAR))
                boxes.append((u - size, v - size, u + size, v + size))
            else:
                size = fx * half / depth
                boxes.append((min(ub, ut) - size, min(vb, vt), max(ub, ut) + size, max(vb, vt)))
            refs.append((ex, ey))
            sizes.append(size)
            depths.append(depth)
        for g, left, right in self._goal_posts:  # a goal spans its two posts
            bl, br, bg = boxes[left + 1], boxes[right + 1], boxes[g + 1]
            if bg is None or bl is None or br is None:
                boxes[g + 1] = None
                continue
            u0, u1 = min(bl[0], br[0]), max(bl[2], br[2])
            boxes[g + 1] = (u0, bg[1], u1, bg[3])
            sizes[g + 1] = (u1 - u0) / 2
        seen = []
        for i, box in enumerate(boxes):
            if box is None or sizes[i] < 0.5:
                continue
            u0, v0, u1, v1 = box
            if u1 < 0 or u0 > width or v1 < 0 or v0 > height:
                continue
            kind, name, _, _, _, _, _, mid = items[i]
            if kind in LANDMARK_KINDS and (u0 < 0 or u1 > width):
                continue  # the image mode needs both sides of a goal, post or beacon
            x, y = _body(*refs[i], fr.c, fr.s)
            if fr.occluders and self._hidden(fr, x * (1 - 1e-3), y * (1 - 1e-3), mid):
                continue
            cut = u0 < 0 or u1 > width or v0 < 0 or v1 > height
            seen.append((depths[i], Sighting(kind, name, x, y, cut, v1 <= height)))
        seen.sort(key=lambda dv: -dv[0])
        return [v for _, v in seen]

    def _reaches_image(self, fr: _Frame, robot: RobotTruth) -> bool:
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

    def _hidden(self, fr: _Frame, x: float, y: float, z: float) -> bool:
        """Whether body point (x, y, z) hides behind a nearer robot's cylinder."""
        dist = math.hypot(x, y)
        if dist < 1e-9:
            return False
        rad, h, top = self.look.radius, fr.h, self.look.height
        for qx, qy in fr.occluders:
            along = (x * qx + y * qy) / dist
            if along <= 0 or along >= dist or abs(x * qy - y * qx) / dist >= rad:
                continue
            if h + (z - h) * max(along - rad, 0.0) / dist < top:  # not passing over it
                return True
        return False

    # -- crossings -----------------------------------------------------------------------------

    def _visible_crossings(self, fr: _Frame) -> list[tuple[float, float, str]]:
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
            bx, by = _body(ex, ey, fr.c, fr.s)
            if fr.occluders and self._hidden(fr, bx, by, 0.0):
                continue
            out.append((bx, by, kind))
        return out

    # -- line points ---------------------------------------------------------------------------

    def _line_points(self, fr: _Frame, tilt: float) -> tuple[list[float], list[float]]:
        k, h = self.k, fr.h
        # a line of width w at ground distance d is fy h w / (h^2 + d^2) pixels thick
        reach2 = math.inf
        if self.min_width_px > 0:
            reach2 = k.fy * h * self.field.line_width / self.min_width_px - h * h
        xs: list[float] = []
        ys: list[float] = []
        if reach2 <= 0:
            return xs, ys
        rows_v0 = None
        if abs(tilt) < math.pi / 2 - 1e-6:  # scan rows start below the horizon (no roll)
            hv = k.cy - k.fy * math.tan(tilt)
            rows_v0 = max(math.ceil(hv), 0) + self.row_step // 2 + 0.5
        for line in self._clip(fr, reach2):
            self._segment_points(fr, line, rows_v0, xs, ys)
        self._circle_points(fr, reach2, rows_v0, xs, ys)
        return xs, ys

    def _circle_points(
        self,
        fr: _Frame,
        reach2: float,
        rows_v0: float | None,
        xs: list[float],
        ys: list[float],
    ) -> None:
        """Append where scan lines cross the centre circle.

        Each scan line is a plane through the lens; on the ground it is a straight line,
        which meets the circle in at most two points. Only scan lines within the image of the
        circle's bounding square are tried. (The image mode draws the circle as a polygon of
        ``CIRCLE_PIECES`` sides, less than a millimetre inside the circle.)
        """
        k, h = self.k, fr.h
        fx, fy, cx, cy, width, height = k.fx, k.fy, k.cx, k.cy, k.width, k.height
        right, down, forward = fr.rows
        ccx, ccy, r = self._circle
        ox, oy = _body(ccx - fr.me[0], ccy - fr.me[1], fr.c, fr.s)  # its centre, body frame
        dist = math.hypot(ox, oy)
        if (dist - r) ** 2 > reach2 and dist > r:
            return
        # the image of the bounding square: its corners' pixels (all in front) bound it
        umin, vmin, umax, vmax = 0.0, 0.0, float(width), float(height)
        corners = [(ox + a * r, oy + b * r) for a, b in ((-1, -1), (-1, 1), (1, -1), (1, 1))]
        zs = [forward[0] * x + forward[1] * y - forward[2] * h for x, y in corners]
        if min(zs) > NEAR:
            us = [
                cx + fx * (right[0] * x + right[1] * y - right[2] * h) / z
                for (x, y), z in zip(corners, zs, strict=True)
            ]
            vs = [
                cy + fy * (down[0] * x + down[1] * y - down[2] * h) / z
                for (x, y), z in zip(corners, zs, strict=True)
            ]
            umin, umax = max(min(us), 0.0), min(max(us), float(width))
            vmin, vmax = max(min(vs), 0.0), min(max(vs), float(height))
            if umin > umax or vmin > vmax:
                return
        elif max(zs) <= NEAR:
            return
        found: list[tuple[float, float]] = []
        cols = self.columns
        candidates = [
            (cx - cols[i], 0) for i in range(bisect_left(cols, umin), bisect_right(cols, umax))
        ]
        if rows_v0 is not None:
            step = self.row_step
            v = rows_v0 + max(math.ceil((vmin - rows_v0) / step), 0) * step
            while v <= vmax:
                candidates.append((cy - v, 1))
                v += step
        # a column's plane is fx X + a Z = 0 with a = cx - u, a row's fy Y + a Z = 0 with
        # a = cy - v; in the body frame its normal is n = A + a B (A = fx right or fy down,
        # B = forward), on the ground the line n_x x + n_y y = n_z h. With the circle's
        # centre o: its offset along n is (alpha + a beta) / |n|, |n|^2 = gamma + a (2 delta
        # + a epsilon), so most scan lines are ruled out in a few products.
        fwd_o = forward[0] * ox + forward[1] * oy - forward[2] * h
        fwd_xy = forward[0] ** 2 + forward[1] ** 2
        r2 = r * r
        for side, (ax_, ay_, az_) in ((0, right), (1, down)):
            f_ = fx if side == 0 else fy
            A = (f_ * ax_, f_ * ay_, f_ * az_)
            alpha = A[0] * ox + A[1] * oy - A[2] * h
            gamma = A[0] * A[0] + A[1] * A[1]
            delta = A[0] * forward[0] + A[1] * forward[1]
            for a, which in candidates:
                if which != side:
                    continue
                num = alpha + a * fwd_o
                norm2 = gamma + a * (2 * delta + a * fwd_xy)
                if norm2 < 1e-18 or num * num > r2 * norm2:
                    continue  # parallel to the ground, or missing the circle
                nx, ny = A[0] + a * forward[0], A[1] + a * forward[1]
                off = num / norm2
                t = math.sqrt((r2 - off * num) / norm2)
                px, py = ox - off * nx, oy - off * ny  # the centre's foot on the line
                for x, y in ((px - t * ny, py + t * nx), (px + t * ny, py - t * nx)):
                    z = forward[0] * x + forward[1] * y - forward[2] * h
                    if z <= NEAR or x * x + y * y > reach2:
                        continue
                    if side == 0:
                        v = cy + fy * (down[0] * x + down[1] * y - down[2] * h) / z
                        if 0 <= v < height:
                            found.append((x, y))
                    else:
                        u = cx + fx * (right[0] * x + right[1] * y - right[2] * h) / z
                        if 0 <= u < width:
                            found.append((x, y))
        for x, y in found:
            if not (fr.occluders and self._shadowed(fr, x, y)):
                xs.append(x)
                ys.append(y)

    def _shadowed(self, fr: _Frame, x: float, y: float) -> bool:
        """``_hidden`` for a ground point, trying only robots whose shadow's bearings hold it."""
        if fr.wedges is None:
            return self._hidden(fr, x, y, 0.0)
        bearing = _bearing(x, y, fr.pan)
        near = [w[:2] for w in fr.wedges if w[6] <= bearing <= w[7]]
        return bool(near) and self._hidden(fr._replace(occluders=near), x, y, 0.0)

    def _clip(self, fr: _Frame, reach2: float) -> list[list[float]]:
        """Every field line clipped to the view in one array pass (many lines, the centre
        circle's pieces above all, lie outside): the frustum, the near plane and the disk
        beyond which lines are too thin to find.

        Each frustum bound is a0 + t a1 >= 0 along a line P0 + t D, t in [0, 1] (Cyrus-Beck):
        the image's four sides, u >= 0 as fx X + cx Z >= 0 and so on, in camera coordinates
        X, Y, Z, and the near plane Z - NEAR >= 0. The disk is |P0 - me + t D|^2 <= reach2.
        Returns, for each line reaching into the view, ``[t0, t1, a0 of the five bounds, -a1
        of the five bounds, x0, y0, dx, dy in the body frame]``.
        """
        k, h = self.k, fr.h
        fx, fy, cx, cy = k.fx, k.fy, k.cx, k.cy
        wr, hb = k.width - cx, k.height - cy
        (ax, ay, az), (dx, dy, dz), (gx, gy, gz) = fr.axes
        cam = ((ax, ay, -az * h), (dx, dy, -dz * h), (gx, gy, -gz * h))  # X, Y, Z rows
        bounds = [
            [fx * x + cx * z for x, z in zip(cam[0], cam[2], strict=True)],
            [wr * z - fx * x for x, z in zip(cam[0], cam[2], strict=True)],
            [fy * y + cy * z for y, z in zip(cam[1], cam[2], strict=True)],
            [hb * z - fy * y for y, z in zip(cam[1], cam[2], strict=True)],
            [cam[2][0], cam[2][1], cam[2][2] - NEAR],
        ]
        # a0 = bound . (x0 - px, y0 - py, 1); -a1 = -bound[:2] . (dx, dy) (the tiny constant
        # turns an exact zero, a line parallel to a bound, into a consistent sign); the disk's
        # quadratic A t^2 + 2 B t + C: B = e . D and C = |e|^2 - reach2 with e = P0 - me,
        # all linear in the terms of each line (``_terms``)
        px, py = fr.me
        far = reach2 if reach2 < 1e12 else 1e12
        c, s = fr.c, fr.s
        m = np.array(
            [[b[0], b[1], 0.0, 0.0, b[2] - px * b[0] - py * b[1], 0.0, 0.0] for b in bounds]
            + [[0.0, 0.0, -b[0], -b[1], 1e-300, 0.0, 0.0] for b in bounds]
            + [
                [c, s, 0.0, 0.0, -c * px - s * py, 0.0, 0.0],  # start and way, body frame
                [-s, c, 0.0, 0.0, s * px - c * py, 0.0, 0.0],
                [0.0, 0.0, c, s, 0.0, 0.0, 0.0],
                [0.0, 0.0, -s, c, 0.0, 0.0, 0.0],
                [0.0, 0.0, -px, -py, 0.0, 1.0, 0.0],  # the disk's B and C
                [-2 * px, -2 * py, 0.0, 0.0, px * px + py * py - far, 0.0, 1.0],
            ]
        )
        buf = self._buffer  # rows: t0, t1, a0 (5), -a1 (5), body start and way (4), B, C
        np.matmul(m, self._terms, out=buf[2:])
        a0, a1, qb, qc = buf[2:7], buf[7:12], buf[16], buf[17]
        with np.errstate(divide="ignore", over="ignore", invalid="ignore"):
            q = a0 / a1  # the t where each bound is met
            root = np.sqrt(qb * qb - self._qa * qc)  # NaN: the line misses the disk
        np.maximum.reduce(q, axis=0, where=a1 < 0, initial=0.0, out=buf[0])  # t >= q
        np.minimum.reduce(q, axis=0, where=a1 > 0, initial=1.0, out=buf[1])  # t <= q
        np.maximum(buf[0], (-qb - root) / self._qa, out=buf[0])
        np.minimum(buf[1], (root - qb) / self._qa, out=buf[1])
        idx = (buf[0] < buf[1]).nonzero()[0]
        if not len(idx):
            return []
        return buf[:16].take(idx, axis=1).T.tolist()

    def _segment_points(
        self,
        fr: _Frame,
        line: list[float],
        rows_v0: float | None,
        xs: list[float],
        ys: list[float],
    ) -> None:
        """Append the scan-line crossings of one field line's visible part (``_clip``)."""
        t0, t1, L0, _, T0, _, Z0, L1, _, T1, _, Z1, bx0, by0, bdx, bdy = line
        # along the line: fx X + cx Z = L0 + t L1, fy Y + cy Z = T0 + t T1, Z = Z0 + t Z1
        L1, T1, Z0, Z1 = -L1, -T1, Z0 + NEAR, -Z1
        za, zb = Z0 + t0 * Z1, Z0 + t1 * Z1
        # columns: u = (fx X + cx Z) / Z = L / Z along the line is monotonic in t, and
        # column u meets it where L0 + t L1 = u (Z0 + t Z1)
        ua, ub = (L0 + t0 * L1) / za, (L0 + t1 * L1) / zb
        cols, ts = self.columns, []
        lo, hi = (ua, ub) if ua < ub else (ub, ua)
        for i in range(bisect_left(cols, lo), bisect_right(cols, hi)):
            u = cols[i]
            den = L1 - u * Z1
            if den != 0.0:
                t = (u * Z0 - L0) / den
                if t0 <= t <= t1:
                    ts.append(t)
        if rows_v0 is not None:  # rows: v = (fy Y + cy Z) / Z = T / Z, likewise
            va, vb = (T0 + t0 * T1) / za, (T0 + t1 * T1) / zb
            lo, hi = (va, vb) if va < vb else (vb, va)
            height = self.k.height
            lo, hi = (lo if lo > rows_v0 else rows_v0), (hi if hi < height else height)
            step = self.row_step
            v = rows_v0 + math.ceil((lo - rows_v0) / step) * step
            while v <= hi:
                den = T1 - v * Z1
                if den != 0.0:
                    t = (v * Z0 - T0) / den
                    if t0 <= t <= t1:
                        ts.append(t)
                v += step
        if fr.occluders and ts:
            ts = self._unshadowed(fr, ts, t0, t1, bx0, by0, bdx, bdy)
        xs.extend([bx0 + t * bdx for t in ts])
        ys.extend([by0 + t * bdy for t in ts])

    def _wedges(
        self, robots: list[tuple[float, float]], h: float, pan: float
    ) -> list[Wedge] | None:
        """Each robot's position, the two tangents from the camera's foot to its cylinder and
        their bearings from the camera's axis, a little widened (None where the interval test
        does not hold: a camera above the robots' tops, whose rays may pass over them, or a
        robot over the foot)."""
        rad = self.look.radius
        if h >= self.look.height:
            return None
        out = []
        for qx, qy in robots:
            dist = math.hypot(qx, qy)
            if dist <= rad:
                return None
            sw = rad / dist
            cw = math.sqrt(1.0 - sw * sw)
            ux, uy = qx / dist, qy / dist
            bearing, half = _bearing(qx, qy, pan), math.asin(sw) + 1e-6
            e1 = (ux * cw + uy * sw, uy * cw - ux * sw)
            e2 = (ux * cw - uy * sw, uy * cw + ux * sw)
            out.append((qx, qy, *e1, *e2, bearing - half, bearing + half))
        return out

    def _unshadowed(
        self,
        fr: _Frame,
        ts: list[float],
        t0: float,
        t1: float,
        x0: float,
        y0: float,
        dx: float,
        dy: float,
    ) -> list[float]:
        """The parameters t of points x0 + t dx (body frame, on the ground) no robot hides.

        A robot at q hides the ground points p seen past it: those in the wedge of its
        tangents from the camera's foot, |p x q| < r |p| with p . q > 0, and beyond it,
        p . q < |p|^2. Along the line the wedge is an interval of t and the second condition
        a quadratic, so each robot hides at most two intervals.
        """
        if fr.wedges is None:
            return [t for t in ts if not self._hidden(fr, x0 + t * dx, y0 + t * dy, 0.0)]
        # only robots whose shadow's bearings meet the bearings of this part of the line
        a0 = _bearing(x0 + t0 * dx, y0 + t0 * dy, fr.pan)
        a1 = _bearing(x0 + t1 * dx, y0 + t1 * dy, fr.pan)
        left, right = (a0, a1) if a0 < a1 else (a1, a0)
        shadows: list[tuple[float, float]] = []
        for qx, qy, e1x, e1y, e2x, e2y, b0, b1 in fr.wedges:
            if b1 < left or b0 > right:
                continue
            # inside both tangents: cross(e1, p) > 0 and cross(p, e2) > 0, linear in t
            lo, hi = -math.inf, math.inf
            for c0, c1 in ((e1x * y0 - e1y * x0, e1x * dy - e1y * dx),
                           (e2y * x0 - e2x * y0, e2y * dx - e2x * dy)):  # fmt: skip
                if c1 == 0.0:
                    if c0 <= 0:
                        lo, hi = 1.0, 0.0
                elif c1 > 0:
                    lo = max(lo, -c0 / c1)
                else:
                    hi = min(hi, -c0 / c1)
            if lo >= hi:
                continue
            # beyond the robot: |p|^2 - p . q > 0, a quadratic A t^2 + B t + C
            qa = dx * dx + dy * dy
            qb = 2 * (x0 * dx + y0 * dy) - (dx * qx + dy * qy)
            qc = x0 * x0 + y0 * y0 - (x0 * qx + y0 * qy)
            disc = qb * qb - 4 * qa * qc
            if disc <= 0:
                shadows.append((lo, hi))
                continue
            root = math.sqrt(disc)
            r1, r2 = (-qb - root) / (2 * qa), (-qb + root) / (2 * qa)
            shadows += [(lo, min(hi, r1)), (max(lo, r2), hi)]
        lo, hi = min(ts), max(ts)
        for a, b in shadows:
            if a < hi and b > lo:  # a shadow over some of the points
                ts = [t for t in ts if not a < t < b]
        return ts


class _Frame(NamedTuple):
    me: tuple[float, float]  # the robot's field position
    c: float  # cos and sin of its heading
    s: float
    h: float  # camera height
    pan: float
    axes: list[Vec]  # camera right, down, forward rows applied to field offsets
    rows: tuple[Vec, Vec, Vec]  # camera right, down, forward axes in the body frame
    occluders: list[tuple[float, float]]  # other robots in the body frame
    wedges: list[Wedge] | None  # their shadows (None: test points one by one)


def _bearing(x: float, y: float, pan: float) -> float:
    """Bearing of a body point from the camera's axis, in [-pi, pi)."""
    return (math.atan2(y, x) - pan + math.pi) % (2 * math.pi) - math.pi


def _body(ex: float, ey: float, c: float, s: float) -> tuple[float, float]:
    """A field-frame offset turned into the body frame."""
    return c * ex + s * ey, -s * ex + c * ey


def _segment(a: tuple[float, float], b: tuple[float, float]) -> _Segment:
    x0, y0, x1, y1 = float(a[0]), float(a[1]), float(b[0]), float(b[1])
    return _Segment(x0, y0, x1 - x0, y1 - y0)
