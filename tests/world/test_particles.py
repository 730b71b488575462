"""Particle baseline: converges from a known start box and follows odometry."""

from __future__ import annotations

import math

import numpy as np

from sim2d.controller import Pose2D
from world.localization import ParticleConfig, ParticleLocalizer, PoseBox
from world.odometry import odometry_delta
from world.synthetic import SyntheticCamera, Walker


def test_particles_track_a_walking_robot() -> None:
    rng = np.random.default_rng(2)
    cam, walker = SyntheticCamera(outlier_rate=0.0), Walker(rng, Pose2D(0.5, -0.5, 1.0))
    pf = ParticleLocalizer(
        config=ParticleConfig(seed=4), start=PoseBox(0.2, 0.8, -0.8, -0.2, 0.7, 1.3)
    )
    previous, errors = walker.odometry, []
    for k in range(150):
        walker.step(1 / 30)
        est = pf.update(
            cam.perceive(walker.pose, math.sin(k / 10), rng),
            odometry_delta(previous, walker.odometry),
        )
        previous = walker.odometry
        errors.append(math.hypot(est.pose.x - walker.pose.x, est.pose.y - walker.pose.y))
    assert np.mean(errors[-50:]) < 0.3


def test_same_seed_gives_same_estimate() -> None:
    def run() -> Pose2D:
        rng = np.random.default_rng(0)
        cam = SyntheticCamera()
        pf = ParticleLocalizer(config=ParticleConfig(seed=1))
        for k in range(20):
            est = pf.update(cam.perceive(Pose2D(0, 0, 0), k / 10, rng), Pose2D(0.01, 0, 0))
        return est.pose

    assert run() == run()
