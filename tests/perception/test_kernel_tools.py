"""The small kernels that stand in for numba's generic ones give the same answers."""

from __future__ import annotations

import bisect

import numpy as np

from perception.kernel_tools import bisect_left, bisect_right, set_row
from perception.visibility.object_images import farthest_first


def test_bisection_is_pythons():
    a = np.array([0.5, 1.0, 1.0, 2.5, 7.0])
    for x in (-1.0, 0.5, 0.7, 1.0, 2.5, 3.0, 7.0, 9.0):
        assert bisect_left(a, x) == bisect.bisect_left(a.tolist(), x)
        assert bisect_right(a, x) == bisect.bisect_right(a.tolist(), x)
    assert bisect_left(a[:0], 1.0) == bisect_right(a[:0], 1.0) == 0


def test_rows_are_set_and_ordered_farthest_first_keeping_ties_in_order():
    rows = np.zeros((5, 2))
    for i, (key, tag) in enumerate([(1.0, 0.0), (3.0, 1.0), (1.0, 2.0), (2.0, 3.0), (9.0, 4.0)]):
        set_row(rows, np.int64(i), (key, tag))
    order = farthest_first(rows[:, 0].copy(), np.int64(4))  # the last is not among the four
    assert rows[order, 1].tolist() == [1.0, 3.0, 0.0, 2.0]
