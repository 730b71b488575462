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
from perception.detect.context import VisionContext
from perception.detect.line_fits import draw_pairs, take_lines
from perception.detect.stripes import stripe_points
from perception.percepts import LineCrossing, LinePoint, line_points
from perception.scanlines import ScanLines, flat_scan

# a fitted image line: point (u, v), unit direction (du, dv), range of t along it
FittedLine = tuple[float, float, float, float, float, float]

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
    return stripe_points(ctx.image, ctx.camera, ctx.table, scan)


def to_line_points(xy: np.ndarray) -> list[LinePoint]:
    return line_points(xy[:, 0].tolist(), xy[:, 1].tolist())


def detect_crossings(
    uv: np.ndarray, camera: Camera, rng: np.random.Generator, max_lines: int = 4
) -> list[LineCrossing]:
    """Crossings of straight lines fitted to line points in the image (where their errors
    are about a pixel, unlike on the ground far away), back-projected onto the ground."""
    lines = _fit_lines(uv, rng, max_lines)
    out = []
    for a in range(len(lines)):
        for b in range(a + 1, len(lines)):
            hit = _crossing(lines[a], lines[b])
            if hit is None:
                continue
            ground = camera.back_project_point(hit[0], hit[1], 0.0)
            if ground is not None and _square_on_ground(camera, hit, lines[a], lines[b]):
                out.append(LineCrossing(ground[0], ground[1], hit[2]))
    return out


def _square_on_ground(
    camera: Camera, at: tuple[float, float, str], a: FittedLine, b: FittedLine
) -> bool:
    """Straight field lines meet at right angles on the ground; pieces of the centre circle
    (or chance pairs) do not."""
    u, v = at[0], at[1]
    base = camera.back_project_point(u, v, 0.0)
    dirs = []
    for line in (a, b):
        du, dv = line[2], line[3]
        step = camera.back_project_point(u + 4 * du, v + 4 * dv, 0.0)
        if base is None or step is None:
            return False
        dirs.append((step[0] - base[0], step[1] - base[1]))
    (ax, ay), (bx, by) = dirs
    cos = abs(ax * bx + ay * by) / max(math.hypot(ax, ay) * math.hypot(bx, by), 1e-12)
    return cos < math.cos(math.radians(90 - MAX_SKEW_DEG))


def _fit_lines(points: np.ndarray, rng: np.random.Generator, max_lines: int) -> list[FittedLine]:
    """Straight image lines: RANSAC hypotheses through random point pairs, scored against
    all points and taken greedily (most inliers among the points not yet explained first);
    fresh hypotheses from the unexplained points once when the first ones run out."""
    free = np.ones(len(points), dtype=np.bool_)
    pairs = draw_pairs(rng, len(points), HYPOTHESES)
    lines, exhausted = take_lines(points, pairs, free, max_lines, MIN_POINTS)
    if exhausted and len(lines) < max_lines:
        left = free.nonzero()[0]
        if len(left) >= MIN_POINTS:
            pairs = left[draw_pairs(rng, len(left), HYPOTHESES // 2)]
            more, _ = take_lines(points, pairs, free, max_lines - len(lines), MIN_POINTS)
            lines = np.concatenate((lines, more))
    return [tuple(line) for line in lines.tolist()]


def _crossing(a: FittedLine, b: FittedLine) -> tuple[float, float, str] | None:
    """Where two fitted lines cross in the image and whether each runs through (X, T) or
    ends there (T, L). Near a junction the stripes merge and give no points, so a line may
    end up to ``END_GAP_PX`` short of the crossing."""
    (pax, pay, dax, day, a0, a1), (pbx, pby, dbx, dby, b0, b1) = a, b
    cross = dax * dby - day * dbx
    if abs(cross) < math.sin(math.radians(MIN_ANGLE_DEG)):
        return None
    wx, wy = pbx - pax, pby - pay
    ta = (wx * dby - wy * dbx) / cross
    tb = (wx * day - wy * dax) / cross
    through = 0
    for t, t0, t1 in ((ta, a0, a1), (tb, b0, b1)):
        if t0 + THROUGH_PX < t < t1 - THROUGH_PX:
            through += 1
        elif not t0 - END_GAP_PX <= t <= t1 + END_GAP_PX:
            return None
    return pax + ta * dax, pay + ta * day, {2: "X", 1: "T", 0: "L"}[through]
