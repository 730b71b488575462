"""Comparing percepts with the truth of their scene: the errors the noise model is fitted to
and the benchmark reports. Also random test situations for both."""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np

from perception.camera import ERS7_HFOV
from perception.geometric.noise import NoiseModel
from perception.percepts import Percepts
from perception.visibility.scene import Scene, View
from sim2d.controller import HeadState, Pose2D, RobotId, RobotTruth, SensorFrame
from sim2d.field import FieldGeometry
from sim2d.geometry import bearing_from, wrap_angle

if TYPE_CHECKING:
    from perception import CameraModel

ErrorPair = tuple[float, float, float]  # view change, z, z'


@dataclass(frozen=True)
class Outcome:
    """One truly visible feature: found or not, and if found, its errors."""

    kind: str
    distance: float  # true distance
    found: bool
    rel_error: float = 0.0  # (measured - true) / true distance
    bearing_error: float = 0.0  # radians


def random_frame(rng: np.random.Generator, field: FieldGeometry | None = None) -> SensorFrame:
    """A robot somewhere on the field looking somewhere, the ball mostly in view (its
    distance spread evenly to 5 m), and three other robots around."""
    f = field or FieldGeometry()
    pose = Pose2D(
        float(rng.uniform(-f.half_length, f.half_length)),
        float(rng.uniform(-f.half_width, f.half_width)),
        float(rng.uniform(-math.pi, math.pi)),
    )
    pan = float(rng.uniform(-0.9, 0.9))
    head = HeadState(pan, float(rng.uniform(-0.1, 0.55)), float(rng.uniform(0.18, 0.26)))
    d = float(rng.uniform(0.15, 5.0))
    a = pose.theta + pan + float(rng.uniform(-0.6, 0.6) * ERS7_HFOV)
    ball = (pose.x + d * math.cos(a), pose.y + d * math.sin(a))
    me = RobotTruth(RobotId("red", 2), pose)
    others = []
    for i in range(3):
        while True:
            x = float(rng.uniform(-f.half_length, f.half_length))
            y = float(rng.uniform(-f.half_width, f.half_width))
            if (
                math.hypot(x - pose.x, y - pose.y) > 0.35
                and math.hypot(x - ball[0], y - ball[1]) > 0.15
            ):
                break
        team = "blue" if i else "red"
        others.append(RobotTruth(RobotId(team, i + 1 if i else 3), Pose2D(x, y, 0.0)))
    return SensorFrame(0.0, pose, head, ball, (me, *others))


def random_walk(
    rng: np.random.Generator, steps: int, field: FieldGeometry | None = None
) -> list[SensorFrame]:
    """``steps`` frames of one robot, 0.1 s apart, from a ``random_frame``: it walks, turns,
    pans and tilts at speeds drawn once (standing still one time in four)."""
    start = random_frame(rng, field)
    still = rng.uniform() < 0.25
    walk, turn, pan, tilt = (0.0, 0.0, 0.0, 0.0) if still else (
        float(rng.uniform(0.0, 0.03)), float(rng.uniform(-0.06, 0.06)),
        float(rng.uniform(-0.15, 0.15)), float(rng.uniform(-0.03, 0.03)),
    )  # fmt: skip
    frames = []
    p, h = start.pose, start.head
    for k in range(steps):
        pose = Pose2D(
            p.x + k * walk * math.cos(p.theta), p.y + k * walk * math.sin(p.theta),
            p.theta + k * turn,
        )  # fmt: skip
        head = HeadState(
            max(-1.5, min(1.5, h.pan + k * pan)), max(-0.3, min(0.7, h.tilt + k * tilt)),
            h.camera_height,
        )  # fmt: skip
        robots = (RobotTruth(start.robots[0].id, pose), *start.robots[1:])
        frames.append(SensorFrame(1.0 + 0.1 * k, pose, head, start.ball, robots))
    return frames


def view_change(a: SensorFrame, b: SensorFrame) -> float:
    """How far the camera's view moved between two frames: its turn and tilt (rad) plus its
    walk (m), as ``perception.geometric.errors.recalled`` measures it."""
    turn = wrap_angle((b.pose.theta + b.head.pan) - (a.pose.theta + a.head.pan))
    walk = math.hypot(b.pose.x - a.pose.x, b.pose.y - a.pose.y)
    return abs(turn) + abs(b.head.tilt - a.head.tilt) + walk


def error_pairs(
    paths: Sequence[Sequence[SensorFrame]], cameras: Sequence[CameraModel], model: NoiseModel
) -> tuple[list[ErrorPair], list[ErrorPair]]:
    """(view change, z, z') of one feature seen in two frames of one walk: the standardised
    distance errors of the ball and of landmarks with reliable distances, and the mean
    standardised range error of one line's points (three or more)."""
    edges = np.asarray(model.bins[1:-1])

    def z(kind: str, measured: float, true: float) -> float:
        _, bias, sigma, _ = model.tables(kind)
        b = int(np.searchsorted(edges, true))
        return float(np.clip((measured / true - 1 - bias[b]) / sigma[b], -4.0, 4.0))

    objects, lines = [], []
    for frames, camera in zip(paths, cameras, strict=True):
        seen = []
        for frame in frames:
            percepts, scene = camera.perceive(frame), Scene(frame)
            found: dict[str, float] = {}
            ball = scene.ball_view()
            if percepts.ball is not None and ball is not None:
                found["ball"] = z("ball", percepts.ball.distance, ball.distance)
            views = {v.name: v for v in scene.landmark_views()}
            for m in percepts.landmarks:
                if m.distance_reliable and m.name in views:
                    found[m.name] = z(m.kind, m.distance, views[m.name].distance)
            xy = np.array([(p.x, p.y) for p in percepts.line_points]).reshape(-1, 2)
            rows = line_point_matches(scene, xy)
            _, bias, sigma, _ = model.tables("line_point")
            b = np.searchsorted(edges, rows[:, 0])
            zs = np.clip((rows[:, 1] - bias[b]) / sigma[b], -4.0, 4.0)
            line_means = {
                int(g): float(zs[rows[:, 2] == g].mean())
                for g in np.unique(rows[:, 2])
                if np.sum(rows[:, 2] == g) >= 3
            }
            seen.append((frame, found, line_means))
        for i, (a, fa, la) in enumerate(seen):
            for b_frame, fb, lb in seen[i + 1 :]:
                c = view_change(a, b_frame)
                objects += [(c, fa[k], fb[k]) for k in fa.keys() & fb.keys()]
                lines += [(c, la[k], lb[k]) for k in la.keys() & lb.keys()]
    return objects, lines


def fully_in_view(view: View, width: int) -> bool:
    """Landmarks count as seen only with both sides in the image (the image mode needs
    the edges)."""
    return view.box[0] >= 0 and view.box[2] <= width


def compare(scene: Scene, percepts: Percepts) -> list[Outcome]:
    """Outcomes of the ball, landmarks, robots and crossings of one frame."""
    out: list[Outcome] = []
    ball = scene.ball_view()
    if ball is not None:
        b = percepts.ball
        out.append(_outcome("ball", ball, None if b is None else (b.distance, b.bearing)))
    width = scene.camera.intrinsics.width
    found = {m.name: m for m in percepts.landmarks}
    for view in scene.landmark_views():
        if not fully_in_view(view, width):
            continue
        m = found.get(view.name)
        out.append(_outcome(view.kind, view, None if m is None else (m.distance, m.bearing)))
    robots = list(percepts.robots)
    for view in sorted(scene.robot_views(), key=lambda v: v.distance):
        if view.cut:
            continue
        best = min(
            (r for r in robots if r.team == view.name),
            key=lambda r: abs(wrap_angle(r.bearing - view.bearing)),
            default=None,
        )
        if best is not None and abs(wrap_angle(best.bearing - view.bearing)) < 0.15:
            robots.remove(best)
            out.append(_outcome("robot", view, (best.distance, best.bearing)))
        else:
            out.append(_outcome("robot", view, None))
    crossings = [(c.x, c.y) for c in percepts.crossings]
    for view in scene.crossing_views():
        near = [c for c in crossings if math.dist(c, (view.x, view.y)) < 0.2 + 0.15 * view.distance]
        hit = min(near, key=lambda c: math.dist(c, (view.x, view.y)), default=None)
        if hit is not None:
            crossings.remove(hit)
        measured = None if hit is None else (math.hypot(*hit), math.atan2(hit[1], hit[0]))
        out.append(_outcome("crossing", view, measured))
    return out


def false_positives(scene: Scene, percepts: Percepts) -> dict[str, int]:
    """Percepts without anything true behind them: ball, landmarks (by name), robots (no
    robot of that team within 0.15 rad) and crossings (none within the matching radius)."""
    names = {v.name for v in scene.landmark_views()}
    robots = scene.robot_views()
    crossings = scene.crossing_views()
    return {
        "ball": int(percepts.ball is not None and scene.ball_view() is None),
        "landmark": sum(1 for m in percepts.landmarks if m.name not in names),
        "robot": sum(
            1
            for r in percepts.robots
            if not any(
                v.name == r.team and abs(wrap_angle(v.bearing - r.bearing)) < 0.15 for v in robots
            )
        ),
        "crossing": sum(
            1
            for c in percepts.crossings
            if not any(
                math.dist((c.x, c.y), (v.x, v.y)) < 0.2 + 0.15 * v.distance for v in crossings
            )
        ),
    }


def gross_landmark_errors(
    frame: SensorFrame, percepts: Percepts, field: FieldGeometry, rel: float = 0.3,
    bearing: float = 0.2,
) -> int:  # fmt: skip
    """Landmark percepts with a reliable distance that are far from the landmark they name:
    distance off by more than ``rel`` of the true one, or bearing by more than ``bearing``
    rad (a post given the other post's name, a goal's corner taken for a post)."""
    pose = frame.pose
    count = 0
    for m in percepts.landmarks:
        if not m.distance_reliable:
            continue
        x, y = field.landmark(m.name).position
        true_d = math.hypot(x - pose.x, y - pose.y)
        true_b = bearing_from((pose.x, pose.y, pose.theta), x, y)
        off = abs(m.distance / max(true_d, 1e-6) - 1)
        if off > rel or abs(wrap_angle(m.bearing - true_b)) > bearing:
            count += 1
    return count


def line_point_errors(scene: Scene, points: np.ndarray) -> np.ndarray:
    """(N, 2) true distance and relative range error of detected ground points: the truth
    is the field line met by the same viewing direction nearest in range."""
    return line_point_matches(scene, points)[:, :2]


def line_point_matches(scene: Scene, points: np.ndarray) -> np.ndarray:
    """``line_point_errors`` and a third column: the field line each point was matched to
    (the index of ``FieldGeometry.lines``; the centre circle's pieces are one line, the
    last index)."""
    if len(points) == 0:
        return np.zeros((0, 3))
    segs = scene.segments
    d = np.hypot(points[:, 0], points[:, 1])
    u = points / d[:, None]
    a, b = segs[:, 0], segs[:, 1]
    e = b - a
    # ray r * u meets a + s e: solve per point and segment
    den = u[:, None, 0] * e[None, :, 1] - u[:, None, 1] * e[None, :, 0]
    with np.errstate(divide="ignore", invalid="ignore"):
        r = (a[None, :, 0] * e[None, :, 1] - a[None, :, 1] * e[None, :, 0]) / den
        s = (a[None, :, 0] * u[:, None, 1] - a[None, :, 1] * u[:, None, 0]) / den
    ok = (s >= -0.02) & (s <= 1.02) & (r > 0) & np.isfinite(r)
    r = np.where(ok, r, np.inf)
    line = np.argmin(np.abs(r - d[:, None]), axis=1)
    nearest = np.take_along_axis(r, line[:, None], 1)[:, 0]
    good = np.isfinite(nearest)
    line = np.minimum(line, len(scene.field.lines))  # the circle's pieces: one line
    return np.column_stack([nearest[good], d[good] / nearest[good] - 1, line[good]])


def line_point_shared(per_frame: list[np.ndarray], model: NoiseModel) -> float:
    """The share of line points' error variance common to one line's points in one frame,
    from each frame's ``line_point_matches`` rows, the errors standardised by the bias and
    spread of their distance bin in ``model`` (and clipped at 4: gross errors would swamp
    the share)."""
    _, bias, sigma, _ = model.tables("line_point")
    edges = np.asarray(model.bins[1:-1])
    standardised = []
    for rows in per_frame:
        b = np.searchsorted(edges, rows[:, 0])
        z = np.clip((rows[:, 1] - bias[b]) / np.maximum(sigma[b], 1e-6), -4.0, 4.0)
        standardised.append((z, rows[:, 2]))
    return min(shared_error_share(standardised), 0.9)


def shared_error_share(errors: list[tuple[np.ndarray, np.ndarray]]) -> float:
    """Of the variance of standardised errors, the share a group's members have in common
    (the intraclass correlation of a one-way analysis of variance), from (values, group)
    array pairs, one pair per frame; groups of fewer than three values are left out."""
    groups = []
    for values, group in errors:
        for g in np.unique(group):
            members = values[group == g]
            if len(members) >= 3:
                groups.append(members)
    if len(groups) < 2:
        return 0.0
    sizes = np.array([len(g) for g in groups], dtype=float)
    means = np.array([g.mean() for g in groups])
    within = float(np.sum([((g - g.mean()) ** 2).sum() for g in groups]) / np.sum(sizes - 1))
    between = float(np.var(means, ddof=1) - np.mean(within / sizes))
    return max(between, 0.0) / (max(between, 0.0) + within) if within > 0 else 0.0


def _outcome(kind: str, view: View, measured: tuple[float, float] | None) -> Outcome:
    if measured is None:
        return Outcome(kind, view.distance, False)
    d, b = measured
    return Outcome(
        kind, view.distance, True, d / max(view.distance, 1e-6) - 1, wrap_angle(b - view.bearing)
    )
