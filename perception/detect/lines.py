"""Field line points from intensity segments, and line crossings from the points.

Along each scan line below the horizon, a line is a rise in brightness followed, within a
few samples, by a fall, on green carpet, with a bright and grey (unsaturated) middle. Its
centre is back-projected onto the ground. Crossings come from straight lines fitted to the
ground points (RANSAC): two lines meeting at a steep angle cross where they intersect; an
L, T or X by whether each line ends there or runs on.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from functools import lru_cache
from operator import mul

import numpy as np

from perception.camera import Camera
from perception.colors import ColorClass
from perception.detect.context import VisionContext
from perception.percepts import LineCrossing, LinePoint, line_points
from perception.scanlines import FALLING, RISING, ROW_STEP, edge_runs

FittedLine = tuple[np.ndarray, np.ndarray, float, float]  # point, direction, t range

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


def detect_line_points(ctx: VisionContext) -> tuple[np.ndarray, np.ndarray]:
    """Where scan lines cross field lines: image points (N, 2) and their ground points in
    the body frame (N, 2). Scan lines run down the image; lines that run down the image
    too are found on extra scans along image rows below the horizon (one pass for both:
    the rows are appended to the scan lines, padded with their last value)."""
    lines, k, image = ctx.lines, ctx.camera.intrinsics, ctx.image
    if lines.columns is None:  # rolled scan lines: interpolate the sample's pixel
        samples = ctx.samples
        y = samples[..., 0].astype(np.int16)
        flat_samples = samples.reshape(-1, 3)
        line, centre = _stripes(ctx, y, lambda i: flat_samples[i])
        keep = centre >= lines.horizon[line] + 1
        line, centre = line[keep], centre[keep]
        s = np.floor(centre).astype(int)
        uv = np.column_stack([lines.u[line, s] + 0.5, lines.v[line, s] + (centre - s)])
    else:
        top = int(lines.horizon[0])
        cols = lines.columns
        n_cols = len(cols)
        rows, index, base, along, start = _layout(
            k.width, k.height, lines.step, cols[0], n_cols, top
        )
        y = np.empty(index.shape, dtype=np.int16)
        y[:n_cols, : k.height] = image[:, cols[0] :: lines.step, 0][:, :n_cols].T
        y[:n_cols, k.height :] = y[:n_cols, k.height - 1 : k.height]
        y[n_cols:, : k.width] = image[rows, :, 0]
        y[n_cols:, k.width :] = y[n_cols:, k.width - 1 : k.width]
        flat_image, flat_index = image.reshape(-1, 3), index.ravel()
        line, centre = _stripes(ctx, y, lambda i: flat_image[flat_index.take(i)])
        keep = centre >= start[line]
        line, centre = line[keep], centre[keep]
        uv = base[line] + centre[:, None] * along[line]
    xy, valid = ctx.camera.back_project(uv, 0.0)
    return uv[valid], xy[valid]


@lru_cache(maxsize=256)
def _layout(
    width: int, height: int, step: int, first: int, n_cols: int, top: int
) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """Where the samples of the line scan lie, by the horizon's row ``top``: the extra rows
    scanned, each sample's flat pixel index (L, S), and per scan line the image point of
    sample 0 and the step from one sample to the next (L, 2) and its first sample below
    the horizon (L,). Columns come first (padded to S samples), then rows."""
    rows = np.arange(top + ROW_STEP // 2, height, ROW_STEP)
    n = max(width, height)
    s = np.arange(n)
    cols = first + step * np.arange(n_cols)
    index = np.concatenate(
        [
            np.minimum(s, height - 1)[None, :] * width + cols[:, None],
            rows[:, None] * width + np.minimum(s, width - 1)[None, :],
        ]
    )
    base = np.concatenate(
        [
            np.column_stack([cols + 0.5, np.zeros(n_cols)]),
            np.column_stack([np.zeros(len(rows)), rows + 0.5]),
        ]
    )
    along = np.concatenate([np.tile([0.0, 1.0], (n_cols, 1)), np.tile([1.0, 0.0], (len(rows), 1))])
    start = np.concatenate([np.full(n_cols, top + 1.0), np.full(len(rows), -np.inf)])
    return rows, index, base, along, start


def _stripes(
    ctx: VisionContext, y: np.ndarray, pixels: Callable[[np.ndarray], np.ndarray]
) -> tuple[np.ndarray, np.ndarray]:
    """Bright, grey stripes on green along the rows of the brightness ``y`` (L, S): row
    index and centre position (sample coordinates, continuous). ``pixels(index)`` gives
    the YUV values of samples by flat index ``line * S + sample``."""
    seg = edge_runs(y, THRESHOLD)
    if len(seg) < 2:
        return np.zeros(0, dtype=int), np.zeros(0)
    value, lines, first, end = seg.value, seg.line, seg.start, seg.end
    # a rise, then a fall on the same line with at most MAX_GAP flat steps between (a run
    # between a rise and a fall is flat); direct pairs first, then the others
    pair = (value[:-1] == RISING) & (value[1:] == FALLING) & (lines[:-1] == lines[1:])
    gap = first[1:] - end[:-1]
    rise = np.flatnonzero(pair & (gap <= MAX_GAP))
    rise = rise.take(np.argsort(gap.take(rise) > 0, kind="stable"))
    line = lines.take(rise)
    # edge positions in sample coordinates: step k lies between samples k and k + 1; the
    # centre is the mean of the rise's and the fall's middles
    start = first.take(rise)
    centre = (start + end.take(rise) + first.take(rise + 1) + end.take(rise + 1) + 2) / 4
    n = y.shape[1]
    before = line * n + np.maximum(start - 1, 0)
    middle = line * n + np.minimum(centre.astype(int), n - 1)
    yuv = pixels(np.concatenate([middle, before]))  # both in one gather
    mid = yuv[: len(rise)].astype(int)
    grey = np.abs(mid[:, 1] - 128) + np.abs(mid[:, 2] - 128) <= MAX_CHROMA
    rise_height = mid[:, 0] - y.ravel().take(before)
    on_green = ctx.table.classify(yuv[len(rise) :]) == ColorClass.GREEN
    ok = grey & (rise_height >= 2 * THRESHOLD) & on_green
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
    for _, d, _, _ in (a, b):
        step = camera.back_project_point(u + 4 * d[0], v + 4 * d[1], 0.0)
        if base is None or step is None:
            return False
        dirs.append((step[0] - base[0], step[1] - base[1]))
    (ax, ay), (bx, by) = dirs
    cos = abs(ax * bx + ay * by) / max(math.hypot(ax, ay) * math.hypot(bx, by), 1e-12)
    return cos < math.cos(math.radians(90 - MAX_SKEW_DEG))


def _fit_lines(
    points: np.ndarray, rng: np.random.Generator, max_lines: int, min_points: int = 5
) -> list[FittedLine]:
    """Straight image lines as (point, direction, t_min, t_max): RANSAC hypotheses through
    random point pairs, scored against all points and taken greedily (most inliers among
    the points not yet explained first); fresh hypotheses from the unexplained points when
    the first ones run out. Inlier counts are one matrix product per line taken."""
    n = len(points)
    homogeneous = np.ones((n, 3))
    homogeneous[:, :2] = points
    inliers = _hypotheses(points, homogeneous, np.arange(n), rng, HYPOTHESES)
    free = np.ones(n)
    out: list[FittedLine] = []
    redrawn = False
    while len(out) < max_lines:
        counts = inliers @ free
        best = int(np.argmax(counts))
        if counts[best] < min_points:
            left = np.flatnonzero(free)
            if redrawn or len(left) < min_points:
                break
            inliers = _hypotheses(points, homogeneous, left, rng, HYPOTHESES // 2)
            redrawn = True
            continue
        mask = inliers[best] * free
        free -= mask
        inliers[best] = 0.0
        line = _line_through(points[mask > 0])
        if line is not None:
            out.append(line)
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
    inv = np.divide(1.0, norm, out=np.full(count, np.nan), where=norm > 6.0)
    lines = np.empty((count, 3))  # a u + b v + c = 0 with (a, b) of unit length
    lines[:, 0] = -d[:, 1] * inv
    lines[:, 1] = d[:, 0] * inv
    lines[:, 2] = -(lines[:, 0] * p[:, 0] + lines[:, 1] * p[:, 1])
    return (np.abs(lines @ homogeneous.T) < TOLERANCE_PX).astype(float)  # NaN rows: 0


def _line_through(pts: np.ndarray) -> FittedLine | None:
    """The principal line of points, or None when it is short or bent (an arc). Plain
    Python: a few dozen points cost less so than in many small array calls."""
    xs, ys = pts.T.tolist()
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
    off = [y * dx - x * dy for x, y in zip(cx, cy, strict=True)]
    t0, t1 = min(t), max(t)
    length = t1 - t0
    if length < MIN_LENGTH_PX or _sagitta(t, off, t0, length) > MAX_SAGITTA_PX + length * MAX_BEND:
        return None
    return np.array([mx, my]), np.array([dx, dy]), t0, t1


def _sagitta(t: list[float], off: list[float], t0: float, span: float) -> float:
    """How far the middle third of the points lies off the line through the outer thirds."""
    lo, hi = t0 + span / 3, t0 + 2 * span / 3
    mid, rest = [], []
    for ti, o in zip(t, off, strict=True):
        (mid if lo <= ti <= hi else rest).append(o)
    if not mid or not rest:
        return 0.0
    return abs(sum(mid) / len(mid) - sum(rest) / len(rest))


def _crossing(a: FittedLine, b: FittedLine) -> tuple[float, float, str] | None:
    """Where two fitted lines cross in the image and whether each runs through (X, T) or
    ends there (T, L). Near a junction the stripes merge and give no points, so a line may
    end up to ``END_GAP_PX`` short of the crossing."""
    (pa, da, a0, a1), (pb, db, b0, b1) = a, b
    cross = da[0] * db[1] - da[1] * db[0]
    if abs(cross) < math.sin(math.radians(MIN_ANGLE_DEG)):
        return None
    w = pb - pa
    ta = (w[0] * db[1] - w[1] * db[0]) / cross
    tb = (w[0] * da[1] - w[1] * da[0]) / cross
    through = 0
    for t, t0, t1 in ((ta, a0, a1), (tb, b0, b1)):
        if t0 + THROUGH_PX < t < t1 - THROUGH_PX:
            through += 1
        elif not t0 - END_GAP_PX <= t <= t1 + END_GAP_PX:
            return None
    u, v = pa + ta * da
    return float(u), float(v), {2: "X", 1: "T", 0: "L"}[through]
