"""Constraint-based localisation: propagation, widening, reset, bad input."""

from __future__ import annotations

import math

import numpy as np

from perception.percepts import LandmarkPercept, LineCrossing, Percepts
from sim2d.controller import Pose2D
from sim2d.field import FieldGeometry
from world.localization import ConstraintLocalizer, MciConfig, PoseBox
from world.localization.mci import move, propagate
from world.odometry import odometry_delta
from world.synthetic import SyntheticCamera, Walker

FIELD = FieldGeometry()


def seen(pose: Pose2D, names: list[str]) -> Percepts:
    """Exact landmark percepts of ``names`` from ``pose``."""
    out = Percepts(time=0.0)
    for name in names:
        mark = FIELD.landmark(name)
        dx, dy = mark.position[0] - pose.x, mark.position[1] - pose.y
        b = math.atan2(dy, dx) - pose.theta
        b = (b + math.pi) % (2 * math.pi) - math.pi
        out.landmarks.append(LandmarkPercept(name, mark.kind, math.hypot(dx, dy), b))
    return out


def test_landmarks_narrow_a_global_box_around_the_truth() -> None:
    truth = Pose2D(1.0, 0.5, 0.3)
    loc = ConstraintLocalizer(FIELD)
    names = ["yellow_goal", "beacon_left", "beacon_right", "skyblue_goal"]
    for _ in range(3):
        est = loc.update(seen(truth, names), Pose2D())
    assert est.box.contains(truth.x, truth.y, truth.theta)
    hx, hy, ht = est.box.half_widths
    assert hx < 1.5 and hy < 1.5 and ht < 0.5  # rings are wide: 8% distance noise


def test_propagation_stops_empty_on_contradiction() -> None:
    truth = Pose2D(1.0, 0.5, 0.3)
    loc = ConstraintLocalizer(FIELD)
    from world.localization.constraints import build_constraints

    groups = build_constraints(seen(truth, ["yellow_goal"]), FIELD, loc.config.noise)
    wrong = (-2.6, -2.4, -1.6, -1.4, 2.0, 2.2)
    assert propagate(wrong, groups, 4, 1e-3) is None


def test_odometry_moves_and_widens_the_box() -> None:
    box = (0.0, 0.2, 0.0, 0.2, -0.01, 0.01)
    moved = move(box, 0.1, 0.0, 0.05, MciConfig())
    assert moved[0] > 0.05 and moved[1] > 0.3
    assert moved[5] - moved[4] > box[5] - box[4]
    assert moved[4] < 0.05 < moved[5]


def test_inconsistent_belief_is_widened_then_reset() -> None:
    truth = Pose2D(-1.5, 1.0, 1.0)
    wrong = PoseBox(1.9, 2.1, -1.1, -0.9, -0.1, 0.1)
    loc = ConstraintLocalizer(FIELD, MciConfig(patience=2), start=wrong)
    names = ["yellow_goal", "beacon_left", "skyblue_goal", "beacon_right"]
    first = loc.update(seen(truth, names), Pose2D())
    assert not first.consistent and not first.reset
    assert first.box.half_widths[0] > 0.1  # widened
    results = [loc.update(seen(truth, names), Pose2D()) for _ in range(4)]
    assert any(r.reset for r in results) and loc.resets >= 1
    assert results[-1].box.contains(truth.x, truth.y, truth.theta)


def test_tracking_on_synthetic_run_keeps_truth_in_box() -> None:
    rng = np.random.default_rng(11)
    cam = SyntheticCamera(outlier_rate=0.0)
    walker = Walker(rng, Pose2D(-1.0, 0.5, 0.3))
    loc = ConstraintLocalizer(FIELD, start=PoseBox(-1.2, -0.8, 0.3, 0.7, 0.1, 0.5))
    previous = walker.odometry
    inside, errors = 0, []
    for k in range(300):
        walker.step(1 / 30)
        odo = odometry_delta(previous, walker.odometry)
        previous = walker.odometry
        est = loc.update(cam.perceive(walker.pose, 1.2 * math.sin(k / 15), rng), odo)
        p = walker.pose
        inside += est.box.contains(p.x, p.y, p.theta)
        errors.append(math.hypot(est.pose.x - p.x, est.pose.y - p.y))
    assert inside / 300 > 0.7
    assert math.sqrt(np.mean(np.square(errors))) < 0.25


def test_a_spurious_crossing_on_a_line_does_not_push_the_truth_out_of_the_box() -> None:
    # from (-1, 0.4) facing +x the body point (1, 0) is (0, 0.4) on the halfway line, 0.225 m
    # from the centre circle's crossing: lines meeting by chance, reported as an "X"
    truth = Pose2D(-1.0, 0.4, 0.0)
    start = PoseBox(-1.05, -0.95, 0.35, 0.45, -0.05, 0.05)
    percepts = seen(truth, ["yellow_goal", "skyblue_goal"])
    percepts.crossings.append(LineCrossing(1.0, 0.0, "X"))
    safe = ConstraintLocalizer(FIELD, start=start).update(percepts, Pose2D())
    assert safe.box.contains(truth.x, truth.y, truth.theta)
    spots = ConstraintLocalizer(FIELD, MciConfig(crossing_spots=True), start=start)
    trusting = spots.update(percepts, Pose2D())
    assert not trusting.consistent or not trusting.box.contains(truth.x, truth.y, truth.theta)


def wrong_post(truth: Pose2D) -> LandmarkPercept:
    """A vision glitch: a goal post reported at 40% of its distance and 0.6 rad aside."""
    (good,) = seen(truth, ["yellow_goal_left_post"]).landmarks
    return LandmarkPercept(good.name, "post", 0.4 * good.distance, good.bearing + 0.6)


def test_one_glitching_landmark_does_not_move_a_tight_belief() -> None:
    truth = Pose2D(1.0, 0.5, 0.3)
    box = PoseBox(0.95, 1.05, 0.45, 0.55, 0.25, 0.35)
    loc = ConstraintLocalizer(FIELD, start=box)
    percepts = seen(truth, ["beacon_left", "yellow_goal"])
    percepts.landmarks.append(wrong_post(truth))
    est = loc.update(percepts, Pose2D())
    assert est.consistent and not est.reset and loc.rejected == 1
    assert est.box.contains(truth.x, truth.y, truth.theta)
    assert math.dist((est.pose.x, est.pose.y), (truth.x, truth.y)) < 0.05
    # without the rule, the belief is widened towards the glitch
    plain = ConstraintLocalizer(FIELD, MciConfig(outlier_patience=0), start=box)
    assert not plain.update(percepts, Pose2D()).consistent


def test_a_landmark_that_keeps_contradicting_the_belief_is_believed_in_the_end() -> None:
    truth = Pose2D(1.0, 0.5, 0.3)
    box = PoseBox(0.95, 1.05, 0.45, 0.55, 0.25, 0.35)
    loc = ConstraintLocalizer(FIELD, MciConfig(outlier_patience=2), start=box)
    percepts = seen(truth, ["beacon_left"])
    percepts.landmarks.append(wrong_post(truth))
    results = [loc.update(percepts, Pose2D()) for _ in range(3)]
    assert [r.consistent for r in results] == [True, True, False]
