"""Field line points from the line scan, and line crossings from the points.

Line points are where scan lines cross white stripes on green carpet (``stripes``), their
centres back-projected onto the ground. Crossings come from straight lines fitted to the
image points (RANSAC, ``line_fits``): two lines meeting at a steep angle cross where they
intersect; an L, T or X by whether each line ends there or runs on.
"""

from __future__ import annotations

import math

import numpy as np

from perception.camera import Camera
from perception.image.detect.context import VisionContext
from perception.image.detect.line_fits import draw_pairs, take_lines
from perception.image.detect.stripes import ground_point, ray_map, stripe_points
from perception.image.scanlines import ScanLines, flat_scan
from perception.jit import kernel
from perception.percepts import LineCrossing, LinePoints, line_points

HYPOTHESES = 64  # RANSAC point pairs per image
THROUGH_PX = 5.0  # a line runs through a crossing when it goes on this far both ways
END_GAP_PX = 20.0  # ... and ends there when it stops at most this far short of it
MAX_SKEW_DEG = 25.0  # how far from square two lines may meet on the ground
MIN_ANGLE_DEG = 8.0  # image angle between two lines that may cross
MIN_POINTS = 5  # inliers of a line


def detect_line_points(
    ctx: VisionContext, lines: ScanLines | None = None
) -> tuple[np.ndarray, np.ndarray]:
    """Where scan lines cross field lines: image points (N, 2) and their ground points in
    the body frame (N, 2). Scan lines run down the image; lines that run down the image
    too are found on extra scans along image rows below the horizon (one pass for both:
    ``scanlines.flat_scan`` lays all of them end to end). ``lines``: the scan lines to
    use, when not those of ``ctx``."""
    k = ctx.camera.intrinsics
    scan = flat_scan(ctx.lines if lines is None else lines, k.width, k.height)
    return stripe_points(ctx.pixels, k.width, ctx.ray, ctx.camera.height, ctx.table, scan)


def to_line_points(xy: np.ndarray) -> LinePoints:
    return line_points(xy[:, 0].tolist(), xy[:, 1].tolist())


def detect_crossings(
    uv: np.ndarray,
    camera: Camera,
    rng: np.random.Generator,
    max_lines: int = 4,
    ray: tuple[float, ...] | None = None,
) -> list[LineCrossing]:
    """Crossings of straight lines fitted to line points in the image (where their errors
    are about a pixel, unlike on the ground far away), back-projected onto the ground.
    ``ray``: the camera's ray map, when already made (``stripes.ray_map``)."""
    ray = ray_map(camera) if ray is None else ray
    rows = _crossings(_fit_lines(uv, rng, max_lines), ray, camera.height)
    return [LineCrossing(x, y, _KINDS[int(kind)]) for x, y, kind in rows.tolist()]


_KINDS = ("L", "T", "X")  # by how many of the two lines run through
_MIN_SIN = math.sin(math.radians(MIN_ANGLE_DEG))
_MAX_COS = math.cos(math.radians(90 - MAX_SKEW_DEG))


def _fit_lines(points: np.ndarray, rng: np.random.Generator, max_lines: int) -> np.ndarray:
    """Straight image lines (K, 6) as ``line_fits.take_lines`` gives them: RANSAC hypotheses
    through random point pairs, scored against all points and taken greedily (most inliers
    among the points not yet explained first); fresh hypotheses from the unexplained points
    once when the first ones run out."""
    free = np.ones(len(points), dtype=np.bool_)
    pairs = draw_pairs(rng, len(points), HYPOTHESES)
    lines, exhausted = take_lines(points, pairs, free, max_lines, MIN_POINTS)
    if exhausted and len(lines) < max_lines:
        left = free.nonzero()[0]
        if len(left) >= MIN_POINTS:
            pairs = left[draw_pairs(rng, len(left), HYPOTHESES // 2)]
            more, _ = take_lines(points, pairs, free, max_lines - len(lines), MIN_POINTS)
            lines = np.concatenate((lines, more))
    return lines


@kernel
def _crossings(lines: np.ndarray, ray: tuple[float, ...], height: float) -> np.ndarray:
    """(M, 3) rows ``x, y, kind`` (an index of ``_KINDS``) of the crossings of pairs of
    ``lines`` that meet square on the ground, for a camera with ray map ``ray`` (see
    ``stripes.ray_map``) ``height`` above it."""
    k = lines.shape[0]
    out = np.empty((k * (k - 1) // 2, 3))
    n = 0
    for a in range(k):
        for b in range(a + 1, k):
            hit, u, v, through = _crossing(lines[a], lines[b])
            if not hit:
                continue
            on_ground, x, y = ground_point(ray, height, u, v)
            if on_ground and _square_on_ground(ray, height, u, v, lines[a], lines[b]):
                out[n, 0], out[n, 1], out[n, 2] = x, y, through
                n += 1
    return out[:n]


@kernel
def _crossing(a: np.ndarray, b: np.ndarray) -> tuple[bool, float, float, int]:
    """Whether two fitted lines cross in the image, where, and how many of them run through
    it (X 2, T 1, L 0: the others end there). Near a junction the stripes merge and give no
    points, so a line may end up to ``END_GAP_PX`` short of the crossing."""
    cross = a[2] * b[3] - a[3] * b[2]
    if abs(cross) < _MIN_SIN:
        return False, 0.0, 0.0, 0
    wx, wy = b[0] - a[0], b[1] - a[1]
    ta = (wx * b[3] - wy * b[2]) / cross
    tb = (wx * a[3] - wy * a[2]) / cross
    through = 0
    for t, t0, t1 in ((ta, a[4], a[5]), (tb, b[4], b[5])):
        if t0 + THROUGH_PX < t < t1 - THROUGH_PX:
            through += 1
        elif not t0 - END_GAP_PX <= t <= t1 + END_GAP_PX:
            return False, 0.0, 0.0, 0
    return True, a[0] + ta * a[2], a[1] + ta * a[3], through


@kernel
def _square_on_ground(
    ray: tuple[float, ...], height: float, u: float, v: float, a: np.ndarray, b: np.ndarray
) -> bool:
    """Straight field lines meet at right angles on the ground; pieces of the centre circle
    (or chance pairs) do not."""
    on_ground, x, y = ground_point(ray, height, u, v)
    ok_a, xa, ya = ground_point(ray, height, u + 4 * a[2], v + 4 * a[3])
    ok_b, xb, yb = ground_point(ray, height, u + 4 * b[2], v + 4 * b[3])
    if not (on_ground and ok_a and ok_b):
        return False
    ax, ay, bx, by = xa - x, ya - y, xb - x, yb - y
    cos = abs(ax * bx + ay * by) / max(math.hypot(ax, ay) * math.hypot(bx, by), 1e-12)
    return cos < _MAX_COS
