"""The line grid finds the same nearest field line as a scan of all lines, ties included."""

from __future__ import annotations

import numpy as np

from sim2d.field import FieldGeometry
from world.localization.constraints import field_features
from world.localization.nearest import scan


def test_grid_and_scan_agree_everywhere_on_the_field_and_beyond() -> None:
    features = field_features(FieldGeometry(), 0.02)
    grid, lines, circles = features.line_grid, features.straight, features.circles
    rng = np.random.default_rng(4)
    points = [(float(x), float(y)) for x, y in rng.uniform((-6.0, -5.0), (6.0, 5.0), (4000, 2))]
    # beside the outer corners two lines are equally near: the first in the field's order wins
    points += [(3.1, 2.1), (-3.2, -2.05), (3.0, 2.0), (0.0, 0.625), (2.35, 1.0)]
    inside = 0
    for qx, qy in points:
        got = grid.nearest(qx, qy)
        if got is None:  # outside the grid: the caller scans
            continue
        inside += 1
        assert got == scan(qx, qy, lines, circles)
    assert inside > 2000
    assert grid.nearest(40.0, 0.0) is None and grid.nearest(float("nan"), 0.0) is None
