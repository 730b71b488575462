"""The geometric mode's random numbers: the ziggurat's normal draws are standard normal."""

from __future__ import annotations

import math

import numpy as np

from perception.geometric.errors import (
    ZIGGURAT_AREA,
    ZIGGURAT_TAIL,
    normal,
    random_state,
    ziggurat_table,
)


def test_the_ziggurat_layers_have_equal_areas():
    x, height = ziggurat_table()
    assert x[1] == ZIGGURAT_TAIL and x[256] == 0.0 and np.all(np.diff(x[1:]) < 0)
    layers = x[1:256] * (height[2:] - height[1:256])  # layer i: width x_i, f(x_i)..f(x_i+1)
    assert np.allclose(layers, ZIGGURAT_AREA, rtol=1e-9, atol=0.0)
    tail = math.sqrt(math.pi / 2) * math.erfc(ZIGGURAT_TAIL / math.sqrt(2))
    assert math.isclose(ZIGGURAT_TAIL * height[1] + tail, ZIGGURAT_AREA, rel_tol=1e-9)
    assert math.isclose(x[0] * height[1], ZIGGURAT_AREA, rel_tol=1e-12)  # the base's width


def draws(n: int, seed: int) -> np.ndarray:
    state = random_state(seed)
    return np.array([normal(state) for _ in range(n)])


def test_normal_draws_have_the_standard_normal_distribution():
    n = 200_000
    z = draws(n, seed=3)
    assert abs(z.mean()) < 4 / math.sqrt(n)
    assert abs(z.var() - 1) < 4 * math.sqrt(2 / n)
    for t in (0.5, 1.0, 2.0, 3.0, ZIGGURAT_TAIL):  # tails, the one beyond the ziggurat too
        p = math.erfc(t / math.sqrt(2))
        assert abs(np.mean(np.abs(z) > t) - p) < 4 * math.sqrt(p * (1 - p) / n), t
    assert abs(np.mean(z > 0) - 0.5) < 4 * math.sqrt(0.25 / n)  # both signs alike
    edges = np.linspace(-4, 4, 41)
    counts, _ = np.histogram(z, edges)
    cdf = np.array([0.5 * math.erfc(-e / math.sqrt(2)) for e in edges])
    expected = n * np.diff(cdf)
    chi2 = float(np.sum((counts - expected) ** 2 / expected))
    assert chi2 < 80.0  # 40 bins: the 0.1% point of chi-square with 39 degrees is 72.1


def test_normal_draws_repeat_with_the_seed():
    assert np.array_equal(draws(1000, seed=8), draws(1000, seed=8))
    assert not np.array_equal(draws(1000, seed=8), draws(1000, seed=9))
