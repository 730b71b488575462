"""Pose-space constraints: each narrows the box conservatively (truth never cut away)."""

from __future__ import annotations

import math

import numpy as np
import pytest

from world.localization.angles import cos_range, cos_sin_range, restrict_cos, sin_range
from world.localization.constraints import (
    BearingConstraint,
    PolarConstraint,
    RingConstraint,
    clip_ring,
)


def test_cos_range_finds_extremes_inside_the_interval() -> None:
    assert cos_range(-0.5, 0.5) == pytest.approx((math.cos(0.5), 1.0))
    assert cos_range(3.0, 3.5)[0] == -1.0
    assert cos_range(0.0, 7.0) == (-1.0, 1.0)
    assert sin_range(0.2, 0.4) == pytest.approx((math.sin(0.2), math.sin(0.4)))


def test_cos_sin_range_is_cos_range_and_sin_range_at_once() -> None:
    rng = np.random.default_rng(2)
    for _ in range(500):
        lo = rng.uniform(-10.0, 10.0)
        hi = lo + rng.choice([0.0, rng.uniform(0.0, 0.5), rng.uniform(0.0, 7.0)])
        want = (*cos_range(lo, hi), *sin_range(lo, hi))
        assert cos_sin_range(lo, hi) == pytest.approx(want, abs=1e-12)


def test_restrict_cos_keeps_only_matching_angles() -> None:
    lo, hi = restrict_cos(-1.0, 1.0, 0.9, 1.0)
    assert lo == pytest.approx(-math.acos(0.9)) and hi == pytest.approx(math.acos(0.9))
    assert restrict_cos(2.0, 3.0, 0.5, 1.0) is None


def test_ring_clip_is_exact_on_an_axis_aligned_case() -> None:
    # ring of radius 1 around the origin, box right of it: x in [0.9, 1]
    assert clip_ring(0.5, 2.0, -0.1, 0.1, 0.0, 0.0, 0.9, 1.0) == pytest.approx(
        (math.sqrt(0.9**2 - 0.01), 1.0, -0.1, 0.1)
    )
    assert clip_ring(2.0, 3.0, 2.0, 3.0, 0.0, 0.0, 0.5, 1.0) is None


def test_ring_constraint_never_cuts_a_point_of_the_ring() -> None:
    rng = np.random.default_rng(3)
    ring = RingConstraint(1.0, -0.5, 1.5, 1.7)
    for _ in range(200):
        r, a = rng.uniform(1.5, 1.7), rng.uniform(-math.pi, math.pi)
        x, y = 1.0 + r * math.cos(a), -0.5 + r * math.sin(a)
        box = (x - rng.uniform(0, 1), x + rng.uniform(0, 1), y - 0.3, y + 0.2, -1.0, 1.0)
        got = ring.apply(box)
        assert got is not None and got[0] <= x <= got[1] and got[2] <= y <= got[3]


def test_bearing_constraint_narrows_heading() -> None:
    # robot near the origin sees a point at (3, 0) straight ahead (+-0.05 rad)
    got = BearingConstraint(3.0, 0.0, -0.05, 0.05).apply((-0.1, 0.1, -0.1, 0.1, -1.0, 1.0))
    assert got is not None
    assert -0.12 < got[4] < 0.0 < got[5] < 0.12


def test_polar_constraint_keeps_the_true_pose_and_rejects_impossible() -> None:
    rng = np.random.default_rng(5)
    region = (("box", 2.95, 3.05, -9.0, 9.0),)  # the line x = 3
    for _ in range(100):
        x, y, th = rng.uniform(-1, 1), rng.uniform(-1, 1), rng.uniform(-0.5, 0.5)
        b = rng.uniform(-0.5, 0.5)
        d = (3.0 - x) / math.cos(th + b)  # the seen point lies on x = 3
        c = PolarConstraint(d * 0.97, d * 1.03, b - 0.01, b + 0.01, region)
        box = (x - 0.5, x + 0.5, y - 0.5, y + 0.5, th - 0.3, th + 0.3)
        got = c.apply(box)
        assert got is not None
        assert got[0] <= x <= got[1] and got[2] <= y <= got[3] and got[4] <= th <= got[5]
    far = PolarConstraint(0.5, 0.6, -0.1, 0.1, region)
    assert far.apply((-0.1, 0.1, -0.1, 0.1, -0.1, 0.1)) is None


def test_gating_drops_regions_out_of_reach() -> None:
    regions = (("box", 2.95, 3.05, -2.0, 2.0), ("box", -3.05, -2.95, -2.0, 2.0))
    c = PolarConstraint(1.9, 2.1, -0.1, 0.1, regions)
    assert len(c.gate((0.9, 1.1, -0.1, 0.1, -0.1, 0.1)).regions) == 1
