"""Where the scan lines cross the field lines: the fast view's line points.

The image mode finds a line point where a scan line (an image column, or a row below the
horizon) crosses a field line thick enough to see. Here each straight field line is clipped to
the camera's view analytically, and its crossings with the scan
lines are placed from the line's projective parameter; the centre circle is met by each scan
line's ground line directly. Robots' shadows are cut out as intervals along each line.
"""

from __future__ import annotations

import math
from bisect import bisect_left, bisect_right
from dataclasses import dataclass
from typing import NamedTuple

from perception.camera import NEAR, CameraIntrinsics
from perception.scene import RobotLook
from perception.shadows import shadowed, unshadowed
from perception.view_frame import ViewFrame, to_body
from sim2d.field import FieldGeometry


class _Segment(NamedTuple):
    x0: float  # field frame
    y0: float
    dx: float
    dy: float


@dataclass(frozen=True)
class ScanGrid:
    """The image mode's scan lines: ``columns`` are the scan columns' image u (pixel
    centres); rows start below the horizon every ``row_step`` pixels. A field line is found
    only where it is at least ``min_width_px`` thick in the image."""

    columns: tuple[float, ...]
    row_step: int
    min_width_px: float


class LineSight:
    """``points(frame, tilt)``: body-frame ground points where scan lines cross field lines."""

    def __init__(self, field: FieldGeometry, k: CameraIntrinsics, look: RobotLook, grid: ScanGrid):
        self.field, self.k, self.look = field, k, look
        self.columns = sorted(grid.columns)
        self.row_step = grid.row_step
        self.min_width_px = grid.min_width_px
        self._segments = [_segment(a, b) for a, b in field.lines]
        (ccx, ccy), radius = field.circles[0]
        self._circle = (float(ccx), float(ccy), float(radius))

    def points(self, fr: ViewFrame, tilt: float) -> tuple[list[float], list[float]]:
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

    def _clip(self, fr: ViewFrame, reach2: float) -> list[list[float]]:
        """Every field line clipped to the view: the disk beyond which lines are too thin
        to find, the view frustum and the near plane.

        Each frustum bound is a0 + t a1 >= 0 along a line P0 + t D, t in [0, 1] (Cyrus-Beck):
        the image's four sides, u >= 0 as fx X + cx Z >= 0 and so on, in camera coordinates
        X, Y, Z, and the near plane Z - NEAR >= 0. Returns, for each line reaching into the
        view, ``[t0, t1, a0 of the bounds u >= 0, -, v >= 0, -, near, then -a1 of the same,
        x0, y0, dx, dy in the body frame]``.
        """
        k, h = self.k, fr.h
        fx, fy, cx, cy = k.fx, k.fy, k.cx, k.cy
        wr, hb = k.width - cx, k.height - cy
        (ax, ay, az), (dx, dy, dz), (gx, gy, gz) = fr.axes
        X, Y, Z = (ax, ay, -az * h), (dx, dy, -dz * h), (gx, gy, -gz * h)  # of (ex, ey, 1)
        bounds = (
            tuple(fx * x + cx * z for x, z in zip(X, Z, strict=True)),
            tuple(wr * z - fx * x for x, z in zip(X, Z, strict=True)),
            tuple(fy * y + cy * z for y, z in zip(Y, Z, strict=True)),
            tuple(hb * z - fy * y for y, z in zip(Y, Z, strict=True)),
            (Z[0], Z[1], Z[2] - NEAR),
        )
        px, py = fr.me
        c, s = fr.c, fr.s
        out = []
        for g in self._segments:
            ex, ey = g.x0 - px, g.y0 - py
            # the disk |e + t D|^2 <= reach2 first: it rules most lines out
            qa, qb = g.dx * g.dx + g.dy * g.dy, ex * g.dx + ey * g.dy
            disc = qb * qb - qa * (ex * ex + ey * ey - reach2)
            if disc <= 0:
                continue
            root = math.sqrt(disc)
            t0, t1 = (-qb - root) / qa, (root - qb) / qa
            t0, t1 = (t0 if t0 > 0.0 else 0.0), (t1 if t1 < 1.0 else 1.0)
            starts, ways = [], []
            for b0, b1, b2 in bounds:
                a0, a1 = b0 * ex + b1 * ey + b2, b0 * g.dx + b1 * g.dy
                starts.append(a0)
                ways.append(-a1)
                if a1 > 0:
                    q = -a0 / a1
                    t0 = q if q > t0 else t0
                elif a1 < 0:
                    q = -a0 / a1
                    t1 = q if q < t1 else t1
                elif a0 < 0:  # parallel to the bound, outside it
                    t1 = -1.0
                if t0 >= t1:
                    break
            else:
                body = [
                    c * ex + s * ey,
                    -s * ex + c * ey,
                    c * g.dx + s * g.dy,
                    -s * g.dx + c * g.dy,
                ]
                out.append([t0, t1, *starts, *ways, *body])
        return out

    def _segment_points(
        self,
        fr: ViewFrame,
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
            ts = unshadowed(fr, self.look, ts, t0, t1, bx0, by0, bdx, bdy)
        xs.extend([bx0 + t * bdx for t in ts])
        ys.extend([by0 + t * bdy for t in ts])

    def _circle_points(
        self,
        fr: ViewFrame,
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
        ox, oy = to_body(ccx - fr.me[0], ccy - fr.me[1], fr.c, fr.s)  # its centre, body frame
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
            if not (fr.occluders and shadowed(fr, self.look, x, y)):
                xs.append(x)
                ys.append(y)


def _segment(a: tuple[float, float], b: tuple[float, float]) -> _Segment:
    x0, y0, x1, y1 = float(a[0]), float(a[1]), float(b[0]), float(b[1])
    return _Segment(x0, y0, x1 - x0, y1 - y0)
