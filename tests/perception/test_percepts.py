"""The percept types world models read."""

from __future__ import annotations

import pytest

from perception.percepts import LinePoint, LinePoints, line_points


def test_line_points_read_like_a_list_of_points() -> None:
    pts = line_points([1.0, 2.0, 3.0], [0.5, -0.5, 0.0])
    assert isinstance(pts, LinePoints) and len(pts) == 3
    assert pts[1] == LinePoint(2.0, -0.5) and pts[-1].x == 3.0
    assert pts[::2] == [LinePoint(1.0, 0.5), LinePoint(3.0, 0.0)]
    assert list(pts) == [LinePoint(1.0, 0.5), LinePoint(2.0, -0.5), LinePoint(3.0, 0.0)]
    assert pts == line_points((1.0, 2.0, 3.0), (0.5, -0.5, 0.0))  # any iterables
    assert LinePoint(2.0, -0.5) in pts and pts != [LinePoint(1.0, 0.5)]
    assert not line_points([], [])


def test_line_points_need_as_many_x_as_y() -> None:
    with pytest.raises(ValueError, match="2 x but 1 y"):
        line_points([1.0, 2.0], [0.0])
