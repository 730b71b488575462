"""A ball seen through an uncertain pose: the field covariance the robot sends must be honest."""

from __future__ import annotations

import math
from dataclasses import astuple

import numpy as np
import pytest

from perception.percepts import BallPercept, Percepts
from sim2d.controller import Pose2D
from world import PoseBox, WorldModel, WorldModelConfig
from world.frames import PoseUncertainty, to_field


def test_an_exact_pose_only_rotates_the_body_covariance() -> None:
    body_cov = np.diag([0.04, 0.01])  # along and across the view
    p, C = to_field(
        np.array([2.0, 0.0]), body_cov, Pose2D(1.0, 1.0, math.pi / 2), PoseUncertainty()
    )
    assert p == pytest.approx((1.0, 3.0))
    assert C == pytest.approx(np.diag([0.01, 0.04]))


def test_pose_uncertainty_adds_position_and_heading_times_distance() -> None:
    pose, sigma = Pose2D(0.0, 0.0, 0.0), PoseUncertainty(0.03, 0.05, 0.02)
    near = to_field(np.array([0.5, 0.0]), np.zeros((2, 2)), pose, sigma)[1]
    far = to_field(np.array([4.0, 0.0]), np.zeros((2, 2)), pose, sigma)[1]
    assert near[0, 0] == pytest.approx(0.03**2)  # along the view: the position only
    assert far[0, 0] == pytest.approx(0.03**2)
    assert near[1, 1] == pytest.approx(0.05**2 + (0.5 * 0.02) ** 2)  # across: plus heading
    assert far[1, 1] == pytest.approx(0.05**2 + (4.0 * 0.02) ** 2)


def test_field_covariance_matches_sampled_poses() -> None:
    rng = np.random.default_rng(3)
    pose, sigma = Pose2D(1.0, -0.5, 0.7), PoseUncertainty(0.04, 0.02, 0.03)
    body, body_cov = np.array([2.5, 1.0]), np.array([[0.01, 0.002], [0.002, 0.004]])
    mean, C = to_field(body, body_cov, pose, sigma)
    n = 20000
    b = rng.multivariate_normal(body, body_cov, n)
    x = pose.x + rng.normal(0.0, sigma.x, n)
    y = pose.y + rng.normal(0.0, sigma.y, n)
    th = pose.theta + rng.normal(0.0, sigma.theta, n)
    pts = np.column_stack(
        (
            x + np.cos(th) * b[:, 0] - np.sin(th) * b[:, 1],
            y + np.sin(th) * b[:, 0] + np.cos(th) * b[:, 1],
        )
    )
    assert pts.mean(axis=0) == pytest.approx(mean, abs=0.01)
    assert np.cov(pts.T) == pytest.approx(C, rel=0.05, abs=2e-4)


def test_pose_uncertainty_rejects_impossible_values() -> None:
    with pytest.raises(ValueError, match="theta"):
        PoseUncertainty(0.1, 0.1, math.nan)
    with pytest.raises(ValueError, match="x"):
        PoseUncertainty(-0.1, 0.1, 0.1)
    assert PoseUncertainty.of((0.2, 0.1)) == PoseUncertainty(0.2, 0.2, 0.1)


def test_a_tiny_pose_box_is_floored_by_what_localisation_can_guarantee() -> None:
    config = WorldModelConfig(min_position_sigma=0.02, min_heading_sigma=0.01)
    model = WorldModel(1, config=config)
    tiny = PoseBox(0.0, 0.001, 0.0, 0.001, 0.0, 0.0001)
    assert model.pose_uncertainty(tiny) == PoseUncertainty(0.02, 0.02, 0.01)
    wide = PoseBox(-1.0, 1.0, -0.5, 0.5, -0.5, 0.5)  # half-widths 1, 0.5, 0.5
    s = config.box_sigma
    assert astuple(model.pose_uncertainty(wide)) == pytest.approx((s, 0.5 * s, 0.5 * s))


def test_the_sent_percept_is_less_certain_the_farther_the_ball() -> None:
    start = PoseBox(-0.05, 0.05, -0.05, 0.05, -0.02, 0.02)
    sent = []
    for distance in (0.5, 3.0):
        model = WorldModel(1, start=start)
        model.update(Percepts(time=0.0, ball=BallPercept(distance, 0.0)), Pose2D())
        m = model.percept_message()
        assert m is not None
        sent.append(m.covariance)
    (nxx, _, nyy), (fxx, _, fyy) = sent
    assert fxx > nxx and fyy > 4 * nyy  # across the view: heading uncertainty times distance
    floor = WorldModelConfig().message_pose_scale * 0.02
    assert min(nxx, nyy) >= floor**2  # never below the (scaled) pose floor


def test_the_sent_pose_part_is_scaled_by_message_pose_scale() -> None:
    start = PoseBox(-0.05, 0.05, -0.05, 0.05, -0.02, 0.02)
    sent = []
    for scale in (1.0, 0.5):
        model = WorldModel(1, config=WorldModelConfig(message_pose_scale=scale), start=start)
        model.update(Percepts(time=0.0, ball=BallPercept(2.0, 0.0)), Pose2D())
        m = model.percept_message()
        assert m is not None
        sent.append(m.covariance)
        sigma = model.pose_uncertainty(model.state.pose_box)
    (wxx, _, _), (nxx, _, _) = sent
    # along x (the ball lies ahead) the pose adds its x variance: a quarter of it at 0.5
    assert wxx - nxx == pytest.approx(0.75 * sigma.x**2, rel=0.05)
