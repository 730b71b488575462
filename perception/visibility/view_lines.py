"""Where the scan lines cross the field lines: the fast view's line points.

The image mode finds a line point where a scan line (an image column, or a row below the
horizon) crosses a field line thick enough to see. Here each straight field line is clipped to
the camera's view analytically, and its crossings with the scan lines are placed from the
line's projective parameter; the centre circle is met by each scan line's ground line
directly. Robots' shadows are cut out as intervals along each line.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import NamedTuple

import numpy as np

from perception.camera import NEAR, pinhole
from perception.jit import kernel
from perception.kernel_tools import bisect_left, bisect_right
from perception.visibility.camera_pose import CameraPose, Lens, to_body
from perception.visibility.shadows import Shadows, shadowed, unshadowed


@dataclass(frozen=True)
class ScanGrid:
    """The image mode's scan lines: ``columns`` are the scan columns' image u (pixel
    centres); rows start below the horizon every ``row_step`` pixels. A field line is found
    only where it is at least ``min_width_px`` thick in the image."""

    columns: tuple[float, ...]
    row_step: int
    min_width_px: float

    def __post_init__(self) -> None:
        if (
            isinstance(self.row_step, bool)
            or not isinstance(self.row_step, int)
            or self.row_step < 1
        ):
            raise ValueError(f"scan row_step={self.row_step!r}: need a whole number of pixels >= 1")
        if not self.min_width_px >= 0:
            raise ValueError(f"scan min_width_px={self.min_width_px!r}: need a width >= 0")


class Scan(NamedTuple):
    """One frame's scan lines and how far lines are thick enough to find."""

    columns: np.ndarray  # sorted image u of the scan columns
    rows_v0: float  # image v of the first scan row (nan: no rows, the horizon is undefined)
    row_step: float
    reach2: float  # squared ground distance beyond which lines are too thin


@kernel
def scan(
    fr: CameraPose, k: Lens, columns: np.ndarray, row_step: float, min_width_px: float,
    line_width: float,
) -> Scan:  # fmt: skip
    """The scan lines of frame ``fr``."""
    h = fr.h
    # a line of width w at ground distance d is fy h w / (h^2 + d^2) pixels thick
    reach2 = math.inf
    if min_width_px > 0:
        reach2 = k.fy * h * line_width / min_width_px - h * h
    rows_v0 = math.nan
    if fr.roll == 0.0 and abs(fr.tilt) < math.pi / 2 - 1e-6:  # rows start below the horizon
        hv = k.cy - k.fy * math.tan(fr.tilt)
        rows_v0 = max(math.ceil(hv), 0) + row_step // 2 + 0.5
    return Scan(columns, rows_v0, row_step, reach2)


@kernel
def line_points(
    fr: CameraPose, k: Lens, sc: Scan, sh: Shadows, segments: np.ndarray, circle: np.ndarray,
    out: np.ndarray,
) -> int:  # fmt: skip
    """Write into ``out`` (3, n) the body-frame ground points where scan lines cross the
    field lines (``segments`` rows x0, y0, dx, dy) and the centre circle (x, y, radius),
    and the line each is on (the segment's row, the circle's ``len(segments)``); returns n.
    ``out`` must hold every crossing of every scan line."""
    if sc.reach2 <= 0:
        return 0
    clipped = np.empty(16)
    ts = np.empty(len(sc.columns) + int(k.height / sc.row_step) + 2)
    n: int | np.integer = np.int64(0)  # (not a literal: see perception.kernel_tools)
    for i in range(len(segments)):
        if _clip(fr, k, sc.reach2, segments[i], clipped):
            n = _segment_points(fr, k, sc, sh, clipped, ts, out, n, float(i))
    # numba boxes the int64 count as int
    return _circle_points(fr, k, sc, sh, circle, out, n, float(len(segments)))  # type: ignore[return-value]


@kernel
def _clip(fr: CameraPose, k: Lens, reach2: float, g: np.ndarray, line: np.ndarray) -> bool:
    """Clip field line ``g`` (x0, y0, dx, dy) to the view: the disk beyond which lines are
    too thin to find, the view frustum and the near plane. False when nothing is left.

    Each frustum bound is a0 + t a1 >= 0 along a line P0 + t D, t in [0, 1] (Cyrus-Beck):
    the image's four sides, u >= 0 as fx X + cx Z >= 0 and so on, in camera coordinates
    X, Y, Z, and the near plane Z - NEAR >= 0. Writes into ``line``: t0, t1, a0 of the bounds
    u >= 0, -, v >= 0, -, near, then -a1 of the same, x0, y0, dx, dy in the body frame.
    """
    h = fr.h
    fx, fy, cx, cy = k.fx, k.fy, k.cx, k.cy
    wr, hb = k.width - cx, k.height - cy
    ax, dx, gx = fr.axes[0], fr.axes[1], fr.axes[2]
    X0, X1, X2 = ax[0], ax[1], -ax[2] * h  # camera X, Y, Z of field offset (ex, ey, 1)
    Y0, Y1, Y2 = dx[0], dx[1], -dx[2] * h
    Z0, Z1, Z2 = gx[0], gx[1], -gx[2] * h
    bounds = (
        (fx * X0 + cx * Z0, fx * X1 + cx * Z1, fx * X2 + cx * Z2),
        (wr * Z0 - fx * X0, wr * Z1 - fx * X1, wr * Z2 - fx * X2),
        (fy * Y0 + cy * Z0, fy * Y1 + cy * Z1, fy * Y2 + cy * Z2),
        (hb * Z0 - fy * Y0, hb * Z1 - fy * Y1, hb * Z2 - fy * Y2),
        (Z0, Z1, Z2 - NEAR),
    )
    gdx, gdy = g[2], g[3]
    ex, ey = g[0] - fr.px, g[1] - fr.py
    # the disk |e + t D|^2 <= reach2 first: it rules most lines out
    qa, qb = gdx * gdx + gdy * gdy, ex * gdx + ey * gdy
    disc = qb * qb - qa * (ex * ex + ey * ey - reach2)
    if disc <= 0:
        return False
    root = math.sqrt(disc)
    t0, t1 = (-qb - root) / qa, (root - qb) / qa
    t0, t1 = (t0 if t0 > 0.0 else 0.0), (t1 if t1 < 1.0 else 1.0)
    for i in range(5):
        b0, b1, b2 = bounds[i]
        a0, a1 = b0 * ex + b1 * ey + b2, b0 * gdx + b1 * gdy
        line[2 + i] = a0
        line[7 + i] = -a1
        if a1 > 0:
            q = -a0 / a1
            t0 = q if q > t0 else t0
        elif a1 < 0:
            q = -a0 / a1
            t1 = q if q < t1 else t1
        elif a0 < 0:  # parallel to the bound, outside it
            t1 = -1.0
        if t0 >= t1:
            return False
    c, s = fr.c, fr.s
    line[0], line[1] = t0, t1
    line[12], line[13] = c * ex + s * ey, -s * ex + c * ey
    line[14], line[15] = c * gdx + s * gdy, -s * gdx + c * gdy
    return True


@kernel
def _segment_points(
    fr: CameraPose, k: Lens, sc: Scan, sh: Shadows, line: np.ndarray, ts: np.ndarray,
    out: np.ndarray, n: int | np.integer, line_id: float,
) -> int | np.integer:  # fmt: skip
    """Append to ``out`` after its first n points the scan-line crossings of one field
    line's visible part (``_clip``), on line ``line_id``; returns the new count."""
    t0, t1, L0, T0, Z0 = line[0], line[1], line[2], line[4], line[6]
    L1, T1, Z1 = line[7], line[9], line[11]
    bx0, by0, bdx, bdy = line[12], line[13], line[14], line[15]
    # along the line: fx X + cx Z = L0 + t L1, fy Y + cy Z = T0 + t T1, Z = Z0 + t Z1
    L1, T1, Z0, Z1 = -L1, -T1, Z0 + NEAR, -Z1
    za, zb = Z0 + t0 * Z1, Z0 + t1 * Z1
    # columns: u = (fx X + cx Z) / Z = L / Z along the line is monotonic in t, and
    # column u meets it where L0 + t L1 = u (Z0 + t Z1)
    ua, ub = (L0 + t0 * L1) / za, (L0 + t1 * L1) / zb
    cols = sc.columns
    lo, hi = (ua, ub) if ua < ub else (ub, ua)
    m = 0
    for i in range(bisect_left(cols, lo), bisect_right(cols, hi)):
        t = _meets(cols[i], L0, L1, Z0, Z1, t0, t1)
        if not math.isnan(t):
            ts[m] = t
            m += 1
    rows_v0, step = sc.rows_v0, sc.row_step
    if not math.isnan(rows_v0):  # rows: v = (fy Y + cy Z) / Z = T / Z, likewise
        va, vb = (T0 + t0 * T1) / za, (T0 + t1 * T1) / zb
        lo, hi = (va, vb) if va < vb else (vb, va)
        lo, hi = (lo if lo > rows_v0 else rows_v0), (hi if hi < k.height else k.height)
        v = rows_v0 + math.ceil((lo - rows_v0) / step) * step
        while v <= hi:
            t = _meets(v, T0, T1, Z0, Z1, t0, t1)
            if not math.isnan(t):
                ts[m] = t
                m += 1
            v += step
    if len(sh.occluders) and m:
        m = unshadowed(sh, ts, m, t0, t1, bx0, by0, bdx, bdy)
    for i in range(m):
        out[0, n + i] = bx0 + ts[i] * bdx
        out[1, n + i] = by0 + ts[i] * bdy
        out[2, n + i] = line_id
    return n + m


@kernel
def _meets(a: float, p0: float, p1: float, z0: float, z1: float, t0: float, t1: float) -> float:
    """The t in [t0, t1] where the scan line of image coordinate a meets the line,
    p0 + t p1 = a (z0 + t z1), or nan."""
    den = p1 - a * z1
    if den != 0.0:
        t = (a * z0 - p0) / den
        if t0 <= t <= t1:
            return t
    return math.nan


@kernel
def _circle_points(
    fr: CameraPose, k: Lens, sc: Scan, sh: Shadows, circle: np.ndarray, out: np.ndarray,
    n: int | np.integer, line_id: float,
) -> int | np.integer:  # fmt: skip
    """Append to ``out`` after its first n points where scan lines cross the centre circle
    (line ``line_id``); returns the new count.

    Each scan line is a plane through the lens; on the ground it is a straight line,
    which meets the circle in at most two points. Only scan lines within the image of the
    circle's bounding square are tried. (The image mode draws the circle as a polygon of
    ``CIRCLE_PIECES`` sides, less than a millimetre inside the circle.)
    """
    h, reach2 = fr.h, sc.reach2
    fx, fy, cx, cy, width, height = k.fx, k.fy, k.cx, k.cy, k.width, k.height
    right, down, forward = fr.rows[0], fr.rows[1], fr.rows[2]
    ox, oy = to_body(circle[0] - fr.px, circle[1] - fr.py, fr.c, fr.s)  # centre, body frame
    r = circle[2]
    dist = math.hypot(ox, oy)
    if (dist - r) ** 2 > reach2 and dist > r:
        return n
    # the image of the bounding square: its corners' pixels (all in front) bound it
    umin, vmin, umax, vmax = 0.0, 0.0, width, height
    zmin, zmax = math.inf, -math.inf
    cu0, cu1, cv0, cv1 = math.inf, -math.inf, math.inf, -math.inf
    for a, b in ((-1, -1), (-1, 1), (1, -1), (1, 1)):
        x, y = ox + a * r, oy + b * r
        z = forward[0] * x + forward[1] * y - forward[2] * h
        zmin, zmax = min(zmin, z), max(zmax, z)
        u = pinhole(fx, cx, right[0] * x + right[1] * y - right[2] * h, z)
        v = pinhole(fy, cy, down[0] * x + down[1] * y - down[2] * h, z)
        cu0, cu1, cv0, cv1 = min(cu0, u), max(cu1, u), min(cv0, v), max(cv1, v)
    if zmin > NEAR:
        umin, umax = max(cu0, 0.0), min(cu1, width)
        vmin, vmax = max(cv0, 0.0), min(cv1, height)
        if umin > umax or vmin > vmax:
            return n
    elif zmax <= NEAR:
        return n
    # a column's plane is fx X + a Z = 0 with a = cx - u, a row's fy Y + a Z = 0 with
    # a = cy - v; in the body frame its normal is n = A + a B (A = fx right or fy down,
    # B = forward), on the ground the line n_x x + n_y y = n_z h. With the circle's
    # centre o: its offset along n is (alpha + a beta) / |n|, |n|^2 = gamma + a (2 delta
    # + a epsilon), so most scan lines are ruled out in a few products.
    cols = sc.columns
    first, last = bisect_left(cols, umin), bisect_right(cols, umax)
    columns, rows = np.int64(0), np.int64(1)  # the sides (not literals)
    n = _circle_side(fr, k, sh, reach2, columns, cx - cols[first:last], ox, oy, r, out, n, line_id)
    if not math.isnan(sc.rows_v0):
        step = sc.row_step
        v = sc.rows_v0 + max(math.ceil((vmin - sc.rows_v0) / step), 0) * step
        planes = np.empty(int(height / step) + 2)
        m = 0
        while v <= vmax:
            planes[m] = cy - v
            m += 1
            v += step
        n = _circle_side(fr, k, sh, reach2, rows, planes[:m], ox, oy, r, out, n, line_id)
    return n


@kernel
def _circle_side(
    fr: CameraPose, k: Lens, sh: Shadows, reach2: float, side: int | np.integer,
    planes: np.ndarray, ox: float, oy: float, r: float, out: np.ndarray, n: int | np.integer,
    line_id: float,
) -> int | np.integer:  # fmt: skip
    """Append the points where scan lines meet the circle of radius r about body point
    (ox, oy) inside the image and outside shadows: columns (``side`` 0) or rows (1), whose
    planes fx X + a Z = 0 or fy Y + a Z = 0 have the values a of ``planes``."""
    h, rows = fr.h, fr.rows
    f_ = k.fx if side == 0 else k.fy
    A0, A1, A2 = f_ * rows[side, 0], f_ * rows[side, 1], f_ * rows[side, 2]
    F0, F1, F2 = rows[2, 0], rows[2, 1], rows[2, 2]  # forward
    # a point found must lie inside the image along the scan line: v on a column, u on a row
    C0, C1, C2 = rows[1 - side, 0], rows[1 - side, 1], rows[1 - side, 2]
    f_in, c_in, size_in = (k.fy, k.cy, k.height) if side == 0 else (k.fx, k.cx, k.width)
    fwd_o = F0 * ox + F1 * oy - F2 * h
    fwd_xy = F0 * F0 + F1 * F1
    alpha = A0 * ox + A1 * oy - A2 * h
    gamma = A0 * A0 + A1 * A1
    delta = A0 * F0 + A1 * F1
    r2 = r * r
    for a in planes:
        num = alpha + a * fwd_o
        norm2 = gamma + a * (2 * delta + a * fwd_xy)
        if norm2 < 1e-18 or num * num > r2 * norm2:
            continue  # parallel to the ground, or missing the circle
        nx, ny = A0 + a * F0, A1 + a * F1
        off = num / norm2
        t = math.sqrt((r2 - off * num) / norm2)
        px, py = ox - off * nx, oy - off * ny  # the centre's foot on the line
        for x, y in ((px - t * ny, py + t * nx), (px + t * ny, py - t * nx)):
            z = F0 * x + F1 * y - F2 * h
            if z <= NEAR or x * x + y * y > reach2:
                continue
            inside = 0 <= pinhole(f_in, c_in, C0 * x + C1 * y - C2 * h, z) < size_in
            if inside and not (len(sh.occluders) and shadowed(sh, x, y)):
                out[0, n], out[1, n], out[2, n] = x, y, line_id
                n += 1
    return n
