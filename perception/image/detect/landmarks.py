"""Goals, goal posts and beacons from yellow and sky-blue blobs.

A beacon is a yellow and a sky-blue blob stacked on the same scan lines; its upper colour
names it, the rays to its top and bottom give its distance. Any other large blob of a goal
colour is a goal: its left and right ends (refined on a full-resolution row) are the posts,
with distances from the rays to their feet on the ground. The goal itself is reported when
both posts are seen.
"""

from __future__ import annotations

import math

import numpy as np

from perception.image.colors import ColorClass
from perception.image.colortable import cell_class
from perception.image.detect.context import Blob, VisionContext
from perception.jit import kernel
from perception.percepts import LandmarkPercept

GOAL_COLORS = {ColorClass.YELLOW: "yellow", ColorClass.SKYBLUE: "skyblue"}
MIN_GOAL_AREA = 6
MAX_BLOBS = 6  # blobs of one colour considered
_GREY, _RED, _BLUE = int(ColorClass.GREY), int(ColorClass.RED), int(ColorClass.BLUE)  # robots
EDGE_REACH = 12  # pixels searched either side of a scan line for a goal's end
# two posts found are a goal's only when their distance apart, as a share of the true one,
# is in this range (their ground points are good to about 10% at 4 m)
POSTS_APART = (0.6, 1.5)
# a goal cut by the image's top and by its other side, seen on fewer rows than this at a
# post, is a scrap of one post's foot: which post it is cannot be told
SCRAP_ROWS = 6


def _median(values: list[int]) -> float:
    ordered = sorted(values)
    n = len(ordered)
    if n % 2:
        return float(ordered[n // 2])
    return (float(ordered[n // 2 - 1]) + float(ordered[n // 2])) / 2


def detect_landmarks(ctx: VisionContext) -> list[LandmarkPercept]:
    # the few largest blobs of each colour: blended scraps at edges are not landmarks
    found = {c: [b for b in ctx.blobs_of(c) if b.area >= 3][:MAX_BLOBS] for c in GOAL_COLORS}
    out: list[LandmarkPercept] = []
    used: set[int] = set()
    for upper_class, lower_class in (
        (ColorClass.YELLOW, ColorClass.SKYBLUE),
        (ColorClass.SKYBLUE, ColorClass.YELLOW),
    ):
        for a in found[upper_class]:
            for b in found[lower_class]:
                if id(a) in used or id(b) in used:
                    continue
                beacon = _beacon(ctx, a, b, GOAL_COLORS[upper_class])
                if beacon is not None:
                    out.append(beacon)
                    used |= {id(a), id(b)}
    for cls, color in GOAL_COLORS.items():
        rest = [b for b in found[cls] if id(b) not in used and b.area >= MIN_GOAL_AREA]
        if rest:  # parts of one goal split by robots in front of it count as one
            out += _goal(ctx, Blob.union(rest), color)
    return out


def _beacon(
    ctx: VisionContext, upper: Blob, lower: Blob, upper_color: str
) -> LandmarkPercept | None:
    common, iu, il = _shared(upper.lines, lower.lines)
    if not common:
        return None
    # stacked: the lower blob starts right where the upper one ends on the shared lines
    rows = ctx.lines.pixels
    v_end_upper = rows(common, [upper.last[i] for i in iu])[1]
    v_start_lower = rows(common, [lower.first[i] for i in il])[1]
    if _median([abs(b - a - 1) for a, b in zip(v_end_upper, v_start_lower, strict=True)]) > 3:
        return None
    name = "beacon_left" if upper_color == "yellow" else "beacon_right"
    mark = ctx.field.landmark(name)
    if mark.color != upper_color:  # a field with swapped beacon colours
        name = "beacon_right" if name == "beacon_left" else "beacon_left"
    k = ctx.camera.intrinsics
    j = len(common) // 2
    line, top, bottom = common[j], upper.first[iu[j]], lower.last[il[j]]
    u: float
    v_top: float
    v_bottom: float
    (u,), (v_top, v_bottom) = rows([line], [0])[0], rows([line, line], [top, bottom])[1]
    u, v_top, v_bottom = u + 0.5, float(v_top), v_bottom + 1.0
    rays = [ctx.camera.ray_point(u, v) for v in (v_top, v_bottom)]
    tan = [r[2] / math.hypot(r[0], r[1]) for r in rays]
    h = ctx.field.beacon_height
    cut_top, cut_bottom = v_top <= 0, v_bottom >= k.height
    if not cut_top and not cut_bottom and tan[0] - tan[1] > 1e-6:
        distance = (h / 2) / (tan[0] - tan[1])
    elif (foot := _pole_foot(ctx, line, bottom)) is not None:
        distance = math.hypot(*ctx.camera.back_project_point(u, foot, 0.0) or (0.0, 0.0))
    else:
        return None  # neither its height nor its foot is seen
    cut_side = common[0] == 0 or common[-1] == len(ctx.lines.u) - 1
    bearing = math.atan2(rays[0][1], rays[0][0])
    reliable = not cut_side
    return LandmarkPercept(name, "beacon", abs(float(distance)), bearing, reliable)


def _shared(a: list[int], b: list[int]) -> tuple[list[int], list[int], list[int]]:
    """The scan lines in both of two ascending lists of distinct lines, and their indices in
    each (``np.intersect1d(a, b, return_indices=True)``)."""
    where = {x: j for j, x in enumerate(b)}
    common, ia, ib = [], [], []
    for i, x in enumerate(a):
        j = where.get(x)
        if j is not None:
            common.append(x)
            ia.append(i)
            ib.append(j)
    return common, ia, ib


def _pole_foot(ctx: VisionContext, line: int, last: int) -> float | None:
    """Image row where the grey pole below a beacon's colours meets the ground, if seen."""
    below = ctx.classes[line, last + 1 :]
    grey = np.nonzero(below[:3] == ColorClass.GREY)[0]  # a blended sample may come first
    if not len(grey):
        return None
    start = int(grey[0])
    ends = np.nonzero(below[start:] != ColorClass.GREY)[0]
    if not len(ends):
        return None  # the pole runs out of the image
    foot = float(ctx.lines.v[line, last + 1 + start + ends[0]])
    return foot if ctx.camera.back_project_point(0.0, foot, 0.0) is not None else None


def _goal(ctx: VisionContext, blob: Blob, color: str) -> list[LandmarkPercept]:
    runs = [b - a + 1 for a, b in zip(blob.first, blob.last, strict=True)]
    least = 0.5 * _median(runs)  # drop blended scraps at the goal's ends
    full = [i for i, r in enumerate(runs) if r >= least]
    lines = [blob.lines[i] for i in full]
    k = ctx.camera.intrinsics
    lv = ctx.lines
    bottoms = [v + 1.0 for v in lv.pixels(lines, [blob.last[i] for i in full])[1]]
    tops = lv.pixels(lines, [blob.first[i] for i in full])[1]
    columns = lv.pixels(lines, [0] * len(lines))[0]
    out = []
    feet = {}
    n_lines, half = len(lv.u), max(1, (len(lines) + 1) // 2)
    cls = int(_class_of(color))
    cells, image = ctx.table.flat, ctx.pixels
    w, h = k.width, k.height
    for side in ("left", "right"):
        # a post stands in front of the goal's side wall: its foot is the lowest bottom
        # on its half of the goal (the outermost one of equal bottoms)
        if side == "left":
            bottom = max(bottoms[:half])
            j = bottoms.index(bottom)
        else:
            part = bottoms[len(lines) - half :]
            bottom = max(part)
            j = len(lines) - 1 - part[::-1].index(bottom)
        left = side == "left"
        outer, other = (lines[0], lines[-1]) if left else (lines[-1], lines[0])
        if outer == (0 if left else n_lines - 1):
            continue  # the goal runs out of the image on this side
        if tops[j] <= 1 and bottom - tops[j] < SCRAP_ROWS and other == (n_lines - 1 if left else 0):
            continue  # the goal's foot alone, at the image's top corner: either post's
        edge = _outer_edge(cells, image, w, h, cls, columns[j], tops[j], int(bottom) - 2, left)
        if edge <= 0.5 or edge >= w - 0.5:
            continue
        if bottom < h - 1 and not _on_goal_line(image, w, h, edge, bottom, left):
            continue  # a back corner of the goal seen from aside, not a post
        foot = ctx.camera.back_project_point(edge, bottom, 0.0)
        if foot is None:
            continue
        d = math.hypot(*foot) + ctx.field.post_radius  # the foot seen is the post's front
        if d > ctx.field.diagonal:
            continue  # a foot at the horizon: goal colour off the ground (a beacon's part)
        # the post's centre is one post radius inside its outer edge
        inward = -1.0 if side == "left" else 1.0
        bearing = math.atan2(foot[1], foot[0]) + inward * ctx.field.post_radius / max(d, 0.1)
        reliable = bottom < h
        out.append(LandmarkPercept(f"{color}_goal_{side}_post", "post", d, bearing, reliable))
        feet[side] = (d * math.cos(bearing), d * math.sin(bearing), reliable)
    if len(feet) == 2:
        (xl, yl, rl), (xr, yr, rr) = feet["left"], feet["right"]
        apart = math.hypot(xl - xr, yl - yr) / (ctx.field.goal_width + 2 * ctx.field.post_radius)
        if not POSTS_APART[0] <= apart <= POSTS_APART[1]:
            return []  # not the two posts of a goal: a scrap of goal colour, a corner
        cx, cy = (xl + xr) / 2, (yl + yr) / 2
        out.append(
            LandmarkPercept(
                f"{color}_goal", "goal", math.hypot(cx, cy), math.atan2(cy, cx), rl and rr
            )
        )
    return out


@kernel
def _outer_edge(
    cells: np.ndarray, image: np.ndarray, width: int, height: int, cls: int, u: int,
    v_top: int, v: int, left: bool,
) -> float:  # fmt: skip
    """Outer end, on image row v, of the run of class ``cls`` that contains column u (its
    left end when ``left``), looked for within ``EDGE_REACH`` pixels; negative when there
    is none there or a robot stands right beside it (then the end is the robot's edge, and
    the goal may go on behind the robot). Beside it means on row v or on the rows up to the
    goal's top (``v_top``) there: a robot's legs may be the carpet's colour, its jersey
    not."""
    u0, u1 = max(u - EDGE_REACH, 0), min(u + EDGE_REACH + 1, width)
    row = min(max(v, 0), height - 1) * width
    if u >= u1 or cell_class(cells, image, row + u) != cls:
        return -1.0
    j = u
    if left:
        while j >= u0 and cell_class(cells, image, row + j) == cls:
            j -= 1
        if j < u0:
            return -1.0
        edge = j + 1
        outside = range(max(edge - 4, u0), edge)
    else:
        while j < u1 and cell_class(cells, image, row + j) == cls:
            j += 1
        if j == u1:
            return -1.0
        edge = j
        outside = range(edge, min(edge + 4, u1))
    # beside a post is carpet, a line or sky; a robot's colours mean it hides the goal's end
    for r in (v, (v_top + v) // 2, v_top):
        row = min(max(r, 0), height - 1) * width
        for i in outside:
            c = cell_class(cells, image, row + i)
            if c == _GREY or c == _RED or c == _BLUE:
                return -1.0
    return float(edge)


@kernel
def _on_goal_line(
    image: np.ndarray, width: int, height: int, u: float, v: float, left: bool
) -> bool:
    """Whether the goal line (white) runs out from a post's foot at (u, v) on its outer
    side: posts stand on it, a goal's back corners do not. A thin far line is blended with
    the carpet: a bright grey pixel is looked for, not a class."""
    u0, u1 = (int(u) - 7, int(u)) if left else (int(u), int(u) + 7)
    r0, r1 = max(int(v) - 3, 0), min(int(v) + 3, height)
    c0, c1 = max(u0, 0), min(max(u1, 0), width)
    if r0 >= r1 or c0 >= c1:
        return False
    counts = np.zeros(256, np.intp)  # of each brightness: their median without a sort
    for r in range(r0, r1):
        for c in range(c0, c1):
            counts[image[3 * (r * width + c)]] += 1
    n = (r1 - r0) * (c1 - c0)
    lower, upper = _ranked(counts, (n - 1) // 2), _ranked(counts, n // 2)
    median = (lower + upper) / 2 if n % 2 == 0 else float(upper)
    bright = min(median + 20, 180)
    for r in range(r0, r1):
        for c in range(c0, c1):
            p = 3 * (r * width + c)
            grey = abs(np.intp(image[p + 1]) - 128) + abs(np.intp(image[p + 2]) - 128) <= 40
            if image[p] >= bright and grey:
                return True
    return False


@kernel
def _ranked(counts: np.ndarray, rank: int) -> int:
    """The value of the given rank (0 the least) of values counted by ``counts``."""
    seen = 0
    for value in range(counts.size):
        seen += counts[value]
        if seen > rank:
            return value
    return counts.size - 1


def _class_of(color: str) -> ColorClass:
    return ColorClass.YELLOW if color == "yellow" else ColorClass.SKYBLUE
