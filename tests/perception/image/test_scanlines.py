import math

import numpy as np

from perception.camera import Camera
from perception.image.scanlines import FALLING, RISING, edge_runs, runs, scan_lines


def test_level_horizon_gives_columns_starting_at_the_horizon():
    cam = Camera(0.2, tilt=0.2)
    lines = scan_lines(cam, step=4)
    assert lines.columns is not None and len(lines.columns) == 52
    assert (lines.u[:, 0] == lines.columns).all()
    assert lines.horizon[0] == math.ceil(cam.horizon_v(0))


def test_rolled_camera_scans_perpendicular_to_the_horizon():
    cam = Camera(0.2, tilt=0.2, roll=0.2)
    lines = scan_lines(cam, step=4)
    (u0, v0), (u1, v1) = cam.horizon()
    along = np.array([u1 - u0, v1 - v0]) / math.hypot(u1 - u0, v1 - v0)
    i = len(lines.u) // 2
    ok = lines.valid[i]
    pts = np.column_stack([lines.u[i][ok], lines.v[i][ok]]).astype(float)
    direction = pts[-1] - pts[0]
    assert abs(direction @ along) / np.linalg.norm(direction) < 0.05


def test_runs_split_at_changes_and_line_ends():
    seg = runs(np.array([[1, 1, 2, 2, 2], [2, 2, 2, 3, 3]]))
    assert list(zip(seg.line, seg.start, seg.end, seg.value, strict=True)) == [
        (0, 0, 2, 1),
        (0, 2, 5, 2),
        (1, 0, 3, 2),
        (1, 3, 5, 3),
    ]


def test_edge_runs_are_the_runs_of_rising_and_falling_steps():
    y = np.array([[100, 100, 130, 160, 160, 120, 119, 100], [7, 7, 7, 7, 7, 7, 7, 7]])
    edges = edge_runs(y, 10)
    # steps: flat, rise, rise, flat, fall, flat, fall; the flat line has none
    assert list(zip(edges.line, edges.start, edges.end, edges.value, strict=True)) == [
        (0, 1, 3, RISING),
        (0, 4, 5, FALLING),
        (0, 6, 7, FALLING),
    ]
    rng = np.random.default_rng(8)
    y = rng.integers(90, 140, size=(9, 40)).astype(np.int16)
    edges = edge_runs(y, 10)
    as_bytes = edge_runs(y.astype(np.uint8), 10)  # no wrap-around of falling uint8 steps
    assert as_bytes.value.tolist() == edges.value.tolist()


def test_flat_scan_gives_each_sample_by_stride_and_by_index():
    from perception.image.scanlines import flat_scan

    cam = Camera(0.2, tilt=0.2)
    scan = flat_scan(scan_lines(cam, step=4), 208, 160)
    lines = len(scan.start) - 1
    assert lines == 52 + len(scan.row[scan.row >= 0])  # the columns, then the rows
    line = np.repeat(np.arange(lines), np.diff(scan.start))
    by_stride = (
        scan.first[line] + (np.arange(scan.start[-1]) - scan.start[line]) * scan.stride[line]
    )
    np.testing.assert_array_equal(by_stride, scan.pixel)
    # a position on a line maps to its image point; rows above the horizon never count
    assert scan.base[0].tolist() == [2.5, 0.0] and scan.along[0].tolist() == [0.0, 1.0]
    above = scan.row[52:] < math.ceil(cam.horizon_v(0))
    assert np.isinf(scan.lowest[52:][above]).all()
    rolled = flat_scan(scan_lines(Camera(0.2, tilt=0.2, roll=0.2), step=4), 208, 160)
    assert rolled.first.size == 0 and rolled.base.size == 0  # rolled lines: by index only
