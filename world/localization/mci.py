"""Constraint-based localisation with minimal conservative intervals (GermanTeam 2008, Alg. 1).

The belief is a box in pose space. Each update moves and widens it by odometry, turns the
percepts into constraints and propagates them with the belief until the box stops changing, is
empty, or the iteration bound is reached. A belief inconsistent with the percepts is widened
first; when that does not help for a few updates it is reset to the percepts' own box.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field, replace

from perception.percepts import Percepts
from sim2d.controller import Pose2D
from sim2d.field import FieldGeometry
from sim2d.geometry import to_field
from world.localization.angles import TAU, cos_sin_range
from world.localization.box import Box, PoseBox, centre, contains, half_widths, normalise, widen
from world.localization.constraints import (
    Constraint,
    PolarConstraint,
    build_constraints,
    field_features,
    observations,
)
from world.localization.noise import SensorNoise
from world.localization.refine import refine


@dataclass(frozen=True)
class MciConfig:
    noise: SensorNoise = field(default_factory=SensorNoise)
    max_iterations: int = 4  # the time bound T of Algorithm 1
    epsilon: float = 1e-3  # changes below this (m or rad) count as "nothing changed"
    max_line_points: int = 4
    # a crossing constrains the pose to a crossing spot (True) or only to a field line: the
    # image mode reports lines meeting by chance as crossings (perception fits 0.13 a frame),
    # and a hard constraint on a spot that is none puts the truth outside the box
    crossing_spots: bool = False
    odometry_trans_rel: float = 0.15  # worst-case odometry error per metre walked
    odometry_rot_rel: float = 0.15  # worst-case rotation error per radian turned
    odometry_rot_per_m: float = 0.10  # rad of heading error per metre walked
    drift_xy: float = 0.002  # m added every update (slips, pushes)
    drift_theta: float = math.radians(0.2)
    widen_xy: float = 0.15  # first widening on inconsistency, doubled each further time
    widen_theta: float = math.radians(10.0)
    patience: int = 3  # inconsistent updates before the reset to the sensor box
    refine_iterations: int = 2  # Gauss-Newton steps for the point estimate (0: box centre)
    refine_line_points: int = 6
    refine_prior_xy: float = 0.05  # m: weight of the previous estimate moved by odometry
    refine_prior_theta: float = 0.03  # rad
    gate_xy: float = 0.15  # line points must fit a line this near their predicted place...
    gate_rel: float = 0.08  # ... plus this share of their distance
    gate_box_xy: float = 0.5  # (only while the box's half-widths are below these)
    gate_box_theta: float = 0.35
    # one landmark alone contradicting a tight belief the other percepts agree with is dropped
    # as a vision glitch (a goal's back corner taken for a post, a scrap of goal colour), for
    # this many updates in a row; a contradiction that lasts is the belief's fault
    outlier_patience: int = 3


@dataclass(frozen=True)
class MciEstimate:
    pose: Pose2D
    box: PoseBox
    confidence: float  # 1 for a tight box, towards 0 for a box as large as the field
    consistent: bool  # False when this update's percepts disagreed with the belief
    reset: bool  # True when the belief was reset to the sensor constraints this update


Group = list[Constraint]  # the constraints of one percept


def propagate(box: Box, groups: list[Group], iterations: int, eps: float) -> Box | None:
    """Algorithm 1: narrow each variable by each constraint in turn until nothing changes,
    the box is empty (None) or the iteration bound is reached."""
    constraints = [c for g in groups for c in g]
    for _ in range(iterations):
        old = box
        for constraint in constraints:
            got = constraint.apply(box)
            if got is None:
                return None
            box = got
        if (
            old[0] - box[0] < eps
            and box[1] - old[1] < eps
            and old[2] - box[2] < eps
            and box[3] - old[3] < eps
            and old[4] - box[4] < eps
            and box[5] - old[5] < eps
        ):  # boxes only shrink: nothing changed by more than eps
            break
    return box


def move(box: Box, dx: float, dy: float, dtheta: float, config: MciConfig) -> Box:
    """The box after a body-frame motion (dx, dy, dtheta), widened by the odometry error."""
    x0, x1, y0, y1, t0, t1 = box
    dist = math.hypot(dx, dy)
    if dist > 0.0:
        phi = math.atan2(dy, dx)
        c0, c1, s0, s1 = cos_sin_range(t0 + phi, t1 + phi)
        x0, x1, y0, y1 = x0 + dist * c0, x1 + dist * c1, y0 + dist * s0, y1 + dist * s1
    e_xy = config.odometry_trans_rel * dist + config.drift_xy
    e_t = (
        config.odometry_rot_rel * abs(dtheta)
        + config.odometry_rot_per_m * dist
        + config.drift_theta
    )
    return widen((x0, x1, y0, y1, t0 + dtheta, t1 + dtheta), e_xy, e_t)


class ConstraintLocalizer:
    """One robot's constraint-based self-localisation."""

    def __init__(
        self,
        field_geometry: FieldGeometry | None = None,
        config: MciConfig | None = None,
        start: PoseBox | None = None,
    ) -> None:
        self.field = field_geometry or FieldGeometry()
        self.config = config or MciConfig()
        hl = self.field.half_length + self.field.border
        hw = self.field.half_width + self.field.border
        self.universe: Box = (-hl, hl, -hw, hw, -math.pi, math.pi)
        self.features = field_features(self.field, self.config.noise.line_tolerance)
        self.belief: Box = start.as_tuple() if start else self.universe
        self.inconsistent = 0
        self.resets = 0
        self.rejected = 0  # constraints skipped as outliers
        self.outlier_updates = 0  # updates in a row that dropped a landmark (``MciConfig``)
        self.point: tuple[float, float, float] | None = None  # the refined pose in the box

    def reset(self, box: PoseBox | None = None) -> None:
        self.belief = box.as_tuple() if box else self.universe
        self.inconsistent = 0
        self.outlier_updates = 0
        self.point = None

    def update(
        self,
        percepts: Percepts,
        odometry: Pose2D,
        extra: list[Group] | None = None,
    ) -> MciEstimate:
        """One cognition step; ``odometry`` is the body-frame motion since the last step."""
        cfg = self.config
        belief = self._clamp(move(self.belief, odometry.x, odometry.y, odometry.theta, cfg))
        groups = build_constraints(
            percepts, self.field, cfg.noise, cfg.max_line_points, cfg.crossing_spots, self.features
        )
        groups += extra or []
        groups = self._gate(groups, belief)
        result = propagate(belief, groups, cfg.max_iterations, cfg.epsilon)
        outlier = None  # the index of a landmark dropped as a glitch
        if result is None:
            found = self._without_outlier(belief, groups, len(percepts.landmarks))
            if found is not None:
                result, outlier = found
                self.outlier_updates += 1
        else:
            self.outlier_updates = 0
        consistent, was_reset = result is not None, False
        if result is None:
            result, was_reset = self._inconsistent(belief, groups)
        else:
            self.inconsistent = 0
        self.belief = normalise(result)
        if outlier is not None:
            marks = percepts.landmarks
            percepts = replace(percepts, landmarks=marks[:outlier] + marks[outlier + 1 :])
        self._refine(percepts, odometry, was_reset)
        return self._estimate(consistent, was_reset)

    def _refine(self, percepts: Percepts, odometry: Pose2D, was_reset: bool) -> None:
        """The point estimate: the previous one moved by odometry (or the box centre when it
        left the box) refined on this tick's percepts, kept inside the box."""
        cfg, box = self.config, self.belief
        prior = centre(box)
        if self.point is not None and not was_reset:
            x, y, t = self.point
            moved = to_field((x, y, t), odometry.x, odometry.y)
            moved_t = t + odometry.theta
            if contains(box, moved[0], moved[1], moved_t):
                prior = (moved[0], moved[1], moved_t)
        if cfg.refine_iterations <= 0:
            self.point = prior
            return
        features = self.features
        seen = observations(percepts, self.field, cfg.noise, cfg.refine_line_points, features)
        self.point = refine(
            prior,
            (cfg.refine_prior_xy, cfg.refine_prior_theta),
            box,
            seen,
            features.straight,
            features.circles,
            cfg.refine_iterations,
            grid=features.line_grid,
        )

    def _without_outlier(
        self, belief: Box, groups: list[Group], n_landmarks: int
    ) -> tuple[Box, int] | None:
        """The belief propagated without the one landmark (of the first ``n_landmarks``
        groups) that alone contradicts it, and that landmark's index; ``None`` when the
        belief is not tight, the patience is used up, no landmark or several contradict it,
        or the rest disagrees with it too."""
        cfg = self.config
        if not self._tight(belief) or self.outlier_updates >= cfg.outlier_patience:
            return None
        eps, steps = cfg.epsilon, cfg.max_iterations
        alone = [
            i for i in range(n_landmarks) if propagate(belief, [groups[i]], steps, eps) is None
        ]
        if len(alone) != 1 or len(groups) == 1:
            return None  # none, or several: then it is the belief that is wrong
        (outlier,) = alone
        result = propagate(belief, groups[:outlier] + groups[outlier + 1 :], steps, eps)
        if result is None:
            return None
        self.rejected += 1
        return result, outlier

    def _tight(self, box: Box) -> bool:
        """Whether the box is small enough for its centre to predict what is seen."""
        cfg = self.config
        hx, hy, ht = half_widths(box)
        return hx <= cfg.gate_box_xy and hy <= cfg.gate_box_xy and ht <= cfg.gate_box_theta

    def _inconsistent(self, belief: Box, groups: list[Group]) -> tuple[Box, bool]:
        """Widen a belief that contradicts the percepts; reset it when that keeps failing."""
        cfg = self.config
        sensor = propagate(self.universe, groups, cfg.max_iterations, cfg.epsilon)
        if sensor is None:  # the percepts contradict each other: trust none of them
            self.rejected += len(groups)
            return belief, False
        self.inconsistent += 1
        if self.inconsistent > cfg.patience:
            self.inconsistent = 0
            self.resets += 1
            return sensor, True
        grow = 2.0 ** (self.inconsistent - 1)
        wider = self._clamp(widen(belief, cfg.widen_xy * grow, cfg.widen_theta * grow))
        got = propagate(wider, groups, cfg.max_iterations, cfg.epsilon)
        return (got if got is not None else wider), False

    def _gate(self, groups: list[Group], belief: Box) -> list[Group]:
        """Keep only the field regions a seen point can match from the belief box and near its
        place predicted from the box centre; a point matching none is an outlier."""
        cfg = self.config
        # the centre of a wide box predicts nothing
        middle = centre(belief) if self._tight(belief) else None
        gated: list[Group] = []
        for group in groups:
            if len(group) == 1 and isinstance(group[0], PolarConstraint):
                c = group[0].gate(belief, middle, cfg.gate_xy, cfg.gate_rel)
                if not c.regions:
                    self.rejected += 1
                    continue
                group = [c]
            gated.append(group)
        return gated

    def _clamp(self, box: Box) -> Box:
        u = self.universe
        x0, x1 = max(box[0], u[0]), min(box[1], u[1])
        y0, y1 = max(box[2], u[2]), min(box[3], u[3])
        if x0 > x1:
            x0 = x1 = min(max(box[0], u[0]), u[1])
        if y0 > y1:
            y0 = y1 = min(max(box[2], u[2]), u[3])
        t0, t1 = box[4], box[5]
        if t1 - t0 > TAU:
            t0, t1 = -math.pi, math.pi
        return (x0, x1, y0, y1, t0, t1)

    def estimate(self) -> MciEstimate:
        """The current belief (as after a consistent update): the box and the point in it."""
        return self._estimate(True, False)

    def pose(self) -> Pose2D:
        """The current point estimate (the box centre before the first update)."""
        return Pose2D(*(self.point if self.point is not None else centre(self.belief)))

    def _estimate(self, consistent: bool, was_reset: bool) -> MciEstimate:
        box = PoseBox.from_tuple(self.belief)
        x, y, theta = self.point if self.point is not None else centre(self.belief)
        hx, hy, ht = half_widths(self.belief)
        u = self.universe
        area = (2 * hx * 2 * hy) / ((u[1] - u[0]) * (u[3] - u[2]))
        confidence = max(0.0, 1.0 - math.sqrt(area)) * max(0.0, 1.0 - ht / math.pi)
        return MciEstimate(Pose2D(x, y, theta), box, confidence, consistent, was_reset)
