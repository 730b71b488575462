"""The image mode's compiled vision steps against plain references."""

import math

import cv2
import numpy as np
import pytest

from perception.camera import Camera
from perception.image.detect.components import blob_table
from perception.image.detect.line_fits import _bounded, draw_pairs, take_lines
from perception.image.detect.stripes import ground_points, ray_map

WANTED = np.zeros(256, dtype=np.bool_)
WANTED[[3, 4, 5]] = True


def _reference_blobs(classes: np.ndarray) -> list[tuple[int, int, list, list, list]]:
    """Blobs by OpenCV's labelling (8-connected wanted samples, split by class), ordered by
    class, area (largest first) and label: class, area and per-line extents of each."""
    mask = WANTED[classes].astype(np.uint8)
    _, labels = cv2.connectedComponents(mask, connectivity=8)
    out = []
    for label in range(1, labels.max() + 1):
        for cls in (3, 4, 5):
            lines, samples = np.nonzero((labels == label) & (classes == cls))
            if not len(lines):
                continue
            per_line = sorted({li: None for li in lines.tolist()})
            first = [int(samples[lines == li].min()) for li in per_line]
            last = [int(samples[lines == li].max()) for li in per_line]
            out.append((label, cls, len(lines), per_line, first, last))
    out.sort(key=lambda b: (b[1], -b[2], b[0]))
    return [b[1:] for b in out]


def _blobs(classes: np.ndarray) -> list[tuple[int, int, list, list, list]]:
    blobs, extents = blob_table(classes, WANTED)
    out, a = [], 0
    for cls, area, z in blobs.tolist():
        line, first, last = extents[a:z].T.tolist()
        out.append((cls, area, line, first, last))
        a = z
    return out


@pytest.mark.parametrize("seed", range(12))
def test_blobs_match_connected_components_of_opencv(seed):
    rng = np.random.default_rng(seed)
    shape = (int(rng.integers(1, 40)), int(rng.integers(1, 60)))
    classes = rng.choice([1, 1, 1, 2, 3, 4, 5], size=shape).astype(np.uint8)
    if seed % 2:  # blocky: larger blobs, classes touching
        classes = np.repeat(np.repeat(classes[::3, ::3], 3, 0), 3, 1)[: shape[0], : shape[1]]
        classes = np.ascontiguousarray(classes)
    assert _blobs(classes) == _reference_blobs(classes)


def test_a_blob_of_one_class_may_be_joined_through_another():
    classes = np.ones((3, 5), np.uint8)
    classes[0, 0] = classes[0, 2] = 3  # two orange samples joined by a yellow one below
    classes[1, 1] = 4
    blobs = _blobs(classes)
    assert blobs == [(3, 2, [0], [0], [2]), (4, 1, [1], [1], [1])]
    assert _blobs(np.ones((4, 4), np.uint8)) == []


def test_pairs_are_those_of_numpy_integers_and_leave_the_same_state():
    def state(rng):
        s = rng.bit_generator.state
        if not s["has_uint32"]:
            s["uinteger"] = 0  # stale then: never read
        return s

    for seed in range(40):
        a, b = np.random.default_rng(seed), np.random.default_rng(seed)
        for n in (2, 7, 90, 221, 2**31 + 7, 2**32):
            if seed % 3 == 0:  # an odd number of halves drawn: numpy keeps a spare one
                assert a.integers(n) == b.integers(n)
            np.testing.assert_array_equal(a.integers(n, size=(33, 2)), draw_pairs(b, n, 33))
            assert state(a) == state(b)


def test_a_rejected_draw_takes_the_next_half():
    n = 2**32 - 5  # leftovers below (2**32 - n) % n = 5 are rejected: a half of 0 is
    raw = np.array([0 | (7 << 32), 123 | (456 << 32)], np.uint64)
    out, used = _bounded(raw, n, 2)
    assert out.tolist() == [6, 122] and used == 3
    assert _bounded(raw[:1], n, 2)[1] == -1  # too few halves: the caller fetches more


def test_ransac_takes_the_lines_of_two_crossing_stripes():
    t = np.linspace(0.0, 60.0, 31)
    points = np.concatenate(
        [np.column_stack([20 + t, 40 + 0 * t]), np.column_stack([50 + 0 * t, 10 + t])]
    )
    rng = np.random.default_rng(4)
    free = np.ones(len(points), np.bool_)
    lines, _ = take_lines(points, draw_pairs(rng, len(points), 64), free, 4, 5)
    directions = sorted(round(abs(math.atan2(line[3], line[2])), 6) for line in lines)
    assert directions == [0.0, round(math.pi / 2, 6)]
    assert not free.any()  # every point explained


def test_ground_points_are_the_cameras_back_projection():
    camera = Camera(0.22, pan=0.3, tilt=0.25)
    uv = np.random.default_rng(1).uniform([0, 0], [208, 160], (200, 2))
    xy, valid = ground_points(uv, ray_map(camera), camera.height)
    want, want_valid = camera.back_project(uv, 0.0)
    np.testing.assert_array_equal(valid, want_valid)
    np.testing.assert_allclose(xy[valid], want[valid], rtol=1e-12, atol=1e-12)
    assert 0 < valid.sum() < len(uv)  # some rays above the horizon
