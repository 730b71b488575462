"""The field's features a camera may see, as arrays computed once per ``FieldGeometry``, and
how robots look to a camera."""

from __future__ import annotations

import math
from dataclasses import dataclass
from functools import lru_cache

import numpy as np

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
    """Field-frame arrays of one ``FieldGeometry``, computed once."""

    segments: np.ndarray  # (M, 2, 2) line centre segments, centre circle as a polygon
    crossings: np.ndarray  # (P, 2)
    crossing_kinds: tuple[str, ...]
    landmarks: tuple[Landmark, ...]
    landmark_xy: np.ndarray  # (L, 2)
    goal_posts: tuple[tuple[int, int, int], ...]  # (goal, left post, right post) landmark rows
    landmark_mid: np.ndarray  # (L,) middle height of each landmark's coloured part
    stripe_ends: np.ndarray  # (M, 2, 3) line ends, each lengthened by half the line width
    stripe_sides: np.ndarray  # (M, 3) half the line width across each line
    stripe_corners: np.ndarray  # (4M, 3) a + side, b + side, b - side, a - side per line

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
    _, z0, z1 = object_extents(field, RobotLook(), [m.kind for m in marks])
    segments = np.array(segs)
    crossings = np.array(points, dtype=float)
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
        segments=segments,
        crossings=crossings,
        crossing_kinds=tuple(kinds),
        landmarks=marks,
        landmark_xy=lm,
        goal_posts=goals,
        landmark_mid=(z0 + z1) / 2,
        stripe_ends=ends,
        stripe_sides=sides,
        stripe_corners=corners,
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


def object_extents(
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
