"""Field line points from intensity segments, and line crossings from the points.

Along each scan line below the horizon, a line is a rise in brightness followed, within a
few samples, by a fall, on green carpet, with a bright and grey (unsaturated) middle. Its
centre is back-projected onto the ground. Crossings come from straight lines fitted to the
ground points (RANSAC): two lines meeting at a steep angle cross where they intersect; an
L, T or X by whether each line ends there or runs on.
"""

from __future__ import annotations

import math
from operator import mul

import cv2
import numpy as np

from perception.camera import Camera
from perception.colors import ColorClass
from perception.detect.context import VisionContext
from perception.percepts import LineCrossing, LinePoint, line_points
from perception.scanlines import FlatScan, ScanLines, flat_scan

# a fitted image line: point (u, v), unit direction (du, dv), range of t along it
FittedLine = tuple[float, float, float, float, float, float]

THRESHOLD = 10  # Y step that counts as a rise or fall
MAX_GAP = 30  # flat samples allowed on top of a (near, thick) line
MAX_CHROMA = 40  # |U - 128| + |V - 128| of a white line's middle
HYPOTHESES = 64  # RANSAC point pairs per image
THROUGH_PX = 5.0  # a line runs through a crossing when it goes on this far both ways
END_GAP_PX = 20.0  # ... and ends there when it stops at most this far short of it
MAX_SKEW_DEG = 25.0  # how far from square two lines may meet on the ground
MIN_ANGLE_DEG = 8.0  # image angle between two lines that may cross
TOLERANCE_PX = 1.2  # RANSAC inlier distance from a line in the image
MIN_LENGTH_PX = 16
MAX_SAGITTA_PX = 0.4  # a straight line's middle may lie this far off its ends' line
MAX_BEND = 0.002  # ... plus this fraction of its length (an arc bends more)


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
    line, centre = _stripes(ctx, scan)
    if scan.base is not None and scan.along is not None:
        uv = scan.base.take(line, axis=0) + centre[:, None] * scan.along.take(line, axis=0)
    else:  # rolled scan lines: the pixel of the sample, moved on by the fraction
        at = centre.astype(np.intp)
        pixel = scan.pixel.take(at)
        uv = np.column_stack([pixel % k.width + 0.5, pixel // k.width + (centre - at)])
    xy, valid = ctx.camera.back_project(uv, 0.0)
    return uv[valid], xy[valid]


# how a step code difference (see ``_stripes``) at a run boundary pairs the runs: 0 a rise met
# directly by a fall, 1 a rise and a fall with 1 .. MAX_GAP flat steps between, 2 no pair
_PAIR_RANK = np.full(3 * (MAX_GAP + 1) + 1, 2, dtype=np.int8)
_PAIR_RANK[5 : 3 * (MAX_GAP + 1) : 3] = 1
_PAIR_RANK[2] = 0
_GREEN = int(ColorClass.GREEN)  # a plain int: enum members are looked up slowly
# whether a pixel's chroma is grey enough for a line, by ``U | V << 8``
_U, _V = np.meshgrid(np.arange(256), np.arange(256))
_GREY_UV = (np.abs(_U - 128) + np.abs(_V - 128) <= MAX_CHROMA).ravel()
del _U, _V


def _stripes(ctx: VisionContext, scan: FlatScan) -> tuple[np.ndarray, np.ndarray]:
    """Bright, grey stripes on green along the scan: line index and centre (a continuous
    position in ``scan``) of each, nearest pairs of edges first.

    A stripe is a run of rising steps followed by a run of falling ones, at most MAX_GAP flat
    steps apart. The non-flat steps are coded ``3 * position + rising``, so that the code
    difference of two neighbours tells all: 3 within one run, ``3 d - 1`` from a rise to a
    fall ``d`` steps on; every other difference is some other run boundary.
    """
    y = ctx.image.reshape(-1).take(scan.y_index)
    up, down = y[1:], y[:-1]
    step = cv2.absdiff(up, down).reshape(-1)
    step[scan.breaks] = 0
    idx = (step > THRESHOLD).nonzero()[0]
    if len(idx) < 2:
        return np.zeros(0, dtype=np.intp), np.zeros(0)
    code = idx * 3 + (cv2.subtract(up, down).reshape(-1).take(idx) > 0)
    diff = code[1:] - code[:-1]
    cut = (diff != 3).nonzero()[0]  # element cut[j] ends a run, cut[j] + 1 starts one
    rank = _PAIR_RANK.take(diff.take(cut), mode="clip")  # beyond its end: no pair
    pairs = rank.argsort(kind="stable")[: np.count_nonzero(rank < 2)]
    # the rise's first and last and the fall's first and last step of each pair
    ends = np.concatenate(([-1], cut, [len(idx) - 1]))
    pos = idx.take(ends.take(pairs[:, None] + (0, 1, 1, 2)) + (1, 0, 1, 0))
    centre = (pos.sum(axis=1) + 4) / 4  # the middle of the rise's and the fall's middles
    line = scan.line.take(pos[:, 0])
    n = len(pairs)
    # the middle pixel must be bright and grey, the pixel before the rise green
    pixels = ctx.packed.reshape(-1).take(
        scan.pixel.take(np.concatenate([centre.astype(np.intp), scan.before.take(pos[:, 0])]))
    )
    middle, before = pixels[:n], pixels[n:]
    ok = _GREY_UV.take(middle >> 8) & ((middle & 255) >= (before & 255) + 2 * THRESHOLD)
    ok &= ctx.table.classify_packed(before) == _GREEN
    ok &= (scan.line.take(pos[:, 3]) == line) & (centre >= scan.lowest.take(line))
    return line[ok], centre[ok]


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


def _fit_lines(
    points: np.ndarray, rng: np.random.Generator, max_lines: int, min_points: int = 5
) -> list[FittedLine]:
    """Straight image lines: RANSAC hypotheses through random point pairs, scored against
    all points and taken greedily (most inliers among the points not yet explained first);
    fresh hypotheses from the unexplained points when the first ones run out. Inlier counts
    are one matrix product per line taken; the lines through the inliers are fitted only
    when the count of lines taken so far matters (no line may come of a bent set)."""
    n = len(points)
    homogeneous = np.empty((n, 3))
    homogeneous[:, :2] = points
    homogeneous[:, 2] = 1.0
    inliers = _hypotheses(points, homogeneous, np.arange(n), rng, HYPOTHESES)
    free = np.empty(n)
    free.fill(1.0)
    out: list[FittedLine] = []
    taken: list[np.ndarray] = []  # inlier masks of lines taken but not fitted yet
    redrawn = False
    while len(out) < max_lines:
        counts = inliers.dot(free)
        best = int(counts.argmax())
        if counts[best] < min_points:
            out += _lines_through(points, taken)
            taken = []
            left = free.nonzero()[0]
            if len(out) >= max_lines or redrawn or len(left) < min_points:
                break
            inliers = _hypotheses(points, homogeneous, left, rng, HYPOTHESES // 2)
            redrawn = True
            continue
        mask = inliers[best] * free
        free -= mask  # the taken line's count among the free points is 0 from now on
        taken.append(mask)
        if len(out) + len(taken) == max_lines:
            out += _lines_through(points, taken)
            taken = []
    return out


def _hypotheses(
    points: np.ndarray,
    homogeneous: np.ndarray,
    among: np.ndarray,
    rng: np.random.Generator,
    count: int,
) -> np.ndarray:
    """Inlier masks (H, N) as 0/1 of lines through random pairs of the points ``among``
    (a pair closer than 6 pixels gives no line: its row is all 0)."""
    pairs = among[rng.integers(len(among), size=(count, 2))]
    ends = points.take(pairs, axis=0)  # (H, 2, 2)
    p, d = ends[:, 0], ends[:, 1] - ends[:, 0]
    norm = np.hypot(d[:, 0], d[:, 1])
    inv = np.empty(count)
    inv.fill(np.nan)
    np.divide(1.0, norm, out=inv, where=norm > 6.0)
    lines = np.empty((count, 3))  # a u + b v + c = 0 with (a, b) of unit length
    lines[:, 0] = -d[:, 1] * inv
    lines[:, 1] = d[:, 0] * inv
    lines[:, 2] = -(lines[:, 0] * p[:, 0] + lines[:, 1] * p[:, 1])
    # -|distance| > -tolerance: 1 for inliers, 0 for the others and for NaN rows
    near = np.negative(np.abs(lines.dot(homogeneous.T)))
    return cv2.threshold(near, -TOLERANCE_PX, 1.0, cv2.THRESH_BINARY)[1]


def _lines_through(points: np.ndarray, masks: list[np.ndarray]) -> list[FittedLine]:
    """The principal lines of the points of each inlier mask (0/1, N), without those that
    are short or bent (an arc)."""
    out = []
    for mask in masks:
        xs, ys = points[mask > 0].T.tolist()
        line = _line_through(xs, ys)
        if line is not None:
            out.append(line)
    return out


def _line_through(xs: list[float], ys: list[float]) -> FittedLine | None:
    """The principal line of points, or None when it is short or bent: when the middle third
    of the points lies off the line through the outer thirds (its sagitta). Plain Python: a
    few dozen points cost less so than in many small array calls."""
    n = len(xs)
    mx = sum(xs) / n
    my = sum(ys) / n
    cx = [x - mx for x in xs]
    cy = [y - my for y in ys]
    sxx = sum(map(mul, cx, cx))
    syy = sum(map(mul, cy, cy))
    sxy = sum(map(mul, cx, cy))
    angle = 0.5 * math.atan2(2 * sxy, sxx - syy)
    dx, dy = math.cos(angle), math.sin(angle)
    t = [x * dx + y * dy for x, y in zip(cx, cy, strict=True)]
    t0, t1 = min(t), max(t)
    length = t1 - t0
    if length < MIN_LENGTH_PX:
        return None
    lo, hi = t0 + length / 3, t0 + 2 * length / 3
    inner = outer = 0.0
    k = 0
    for x, y, ti in zip(cx, cy, t, strict=True):
        off = y * dx - x * dy
        if lo <= ti <= hi:
            inner += off
            k += 1
        else:
            outer += off
    if 0 < k < n and abs(inner / k - outer / (n - k)) > MAX_SAGITTA_PX + length * MAX_BEND:
        return None
    return mx, my, dx, dy, t0, t1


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
