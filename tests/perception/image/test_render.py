import math

import cv2
import numpy as np
import pytest

from perception.camera import NEAR, Camera
from perception.image.colors import ColorClass
from perception.image.render import LIMIT, Renderer, SensorModel
from perception.image.render_kernels import SCALE, blur_and_noise, object_polygons
from perception.visibility.scene import Scene


def _images(rng: np.random.Generator) -> list[np.ndarray]:
    noisy = rng.integers(0, 256, (40, 52, 3), dtype=np.uint8)
    blocks = np.repeat(np.repeat(noisy[::8, ::8], 8, axis=0), 8, axis=1)[:40, :52]
    return [noisy, np.ascontiguousarray(blocks), np.full((40, 52, 3), 255, np.uint8)]


def test_blur_and_noise_match_opencv_blur_and_saturating_add():
    rng = np.random.default_rng(4)
    noise = rng.integers(-40, 41, (56, 68, 3)).astype(np.int16)
    plus, minus = np.maximum(noise, 0).astype(np.uint8), np.maximum(-noise, 0).astype(np.uint8)
    for image in _images(rng):
        for dv, du in ((0, 0), (16, 16), (3, 11)):
            window = (slice(dv, dv + 40), slice(du, du + 52))
            for blur in (True, False):
                want = cv2.GaussianBlur(image, (3, 3), 0) if blur else image.copy()
                cv2.add(want, plus[window], dst=want)
                cv2.subtract(want, minus[window], dst=want)
                got = np.empty_like(image)
                scratch = np.empty((40, 52 * 3), np.int16)
                blur_and_noise(image, noise.reshape(56, -1), dv, du, blur, scratch, got)
                np.testing.assert_array_equal(got, want)


def test_render_is_the_painting_blurred_then_noisy(frame):
    scene = Scene(frame(x=-1.0, tilt=0.1, others=(("blue", 1, 0.0, 0.3),)))
    painted = Renderer(seed=2, sensor=SensorModel(0.0, 0.0, 0.0)).render(scene)
    blurred = Renderer(seed=2, sensor=SensorModel(0.0, 0.0, 0.8)).render(scene)
    np.testing.assert_array_equal(blurred, cv2.GaussianBlur(painted, (3, 3), 0))
    wide = Renderer(seed=2, sensor=SensorModel(0.0, 0.0, 1.5)).render(scene)
    np.testing.assert_array_equal(wide, cv2.GaussianBlur(painted, (3, 3), 1.5))
    renderer = Renderer(seed=2)
    first, second = renderer.render(scene), renderer.render(scene)
    assert not np.array_equal(first, second)  # a fresh noise window each frame
    noise = first.astype(int) - blurred
    assert 2.0 < noise[..., 0].std() < 4.0 and 1.3 < noise[..., 1:].std() < 2.7
    again = Renderer(seed=2)
    np.testing.assert_array_equal(again.render(scene), first)
    np.testing.assert_array_equal(again.render(scene), second)


def _polygons(walls, uprights, m, offset, cam: Camera) -> tuple[np.ndarray, np.ndarray]:
    n = len(walls) + len(uprights)
    pts, spans = np.zeros((5 * n, 2), np.int32), np.zeros((n, 2), np.int64)
    k = cam.intrinsics.vector
    object_polygons(walls, uprights, m, offset, cam.rotation, cam.height, k, pts, spans)
    return pts, spans


def _upright_camera() -> Camera:
    return Camera(0.2, tilt=0.0)  # looking along body x: depth = x


def test_upright_polygons_in_front_project_their_corners():
    cam = _upright_camera()
    k = cam.intrinsics
    uprights = np.array([[2.0, 0.0, 0.1, 0.0, 0.3]])
    m, offset = np.eye(3), np.zeros(3)
    pts, spans = _polygons(np.zeros((0, 4, 3)), uprights, m, offset, cam)
    assert spans.tolist() == [[0, 4]]
    u, v = pts[:4, 0] / SCALE, pts[:4, 1] / SCALE
    # a rectangle 0.2 m wide and 0.3 m high 2 m ahead, centred on the image's column
    assert u.max() - u.min() == pytest.approx(k.fx * 0.2 / 2.0, abs=0.2)
    assert v.max() - v.min() == pytest.approx(k.fy * 0.3 / 2.0, abs=0.2)
    assert (u.max() + u.min()) / 2 == pytest.approx(k.cx, abs=0.1)


def test_polygons_reaching_behind_the_lens_are_clipped_and_wholly_behind_dropped():
    cam = _upright_camera()
    walls = np.array(
        [
            [[-1.0, -0.3, 0.0], [1.0, -0.3, 0.0], [1.0, -0.3, 0.3], [-1.0, -0.3, 0.3]],  # beside
            [[-2.0, -0.3, 0.0], [-1.0, -0.3, 0.0], [-1.0, -0.3, 0.3], [-2.0, -0.3, 0.3]],  # behind
        ]
    )
    # field = body here; camera coordinates (right, down, depth) = rows @ (p - lens)
    rows = cam.rotation
    m, offset = rows.T, -rows @ np.array([0.0, 0.0, cam.height])
    pts, spans = _polygons(walls, np.zeros((0, 5)), m, offset, cam)
    (start, count), (_, behind) = spans.tolist()
    assert behind == 0
    assert start == 0 and 3 <= count <= 5
    assert np.abs(pts[:count]).max() <= LIMIT
    # the clipped side runs at depth 2 * NEAR: its pixels lie where that depth projects
    near_u = cam.intrinsics.cx + cam.intrinsics.fx * 0.3 / (2 * NEAR)
    assert np.abs(pts[:count, 0] / SCALE - near_u).min() < 1.0


def test_a_robot_touching_the_lens_is_painted_over_the_image_bottom(frame):
    f = frame(tilt=0.3, ball=(2.0, 0.0), others=(("blue", 1, 0.11, 0.0),))
    labels = Renderer(seed=1).labels(Scene(f))
    assert labels[150, 104] in (ColorClass.GREY, ColorClass.BLUE)
    image = Renderer(seed=1).render(Scene(f))
    assert image.shape == (160, 208, 3)


@pytest.mark.parametrize("roll", [-0.5, 0.0, 0.5])
def test_the_sky_lies_above_the_horizon_also_rolled(frame, roll):
    # above it the background or landmarks, never the ground; below it never the background
    f = frame(tilt=0.1, ball=(-2.0, 0.0))
    cam = Camera(f.head.camera_height, f.head.pan, f.head.tilt, roll=roll)
    labels = Renderer(seed=1).labels(Scene(f, camera=cam))
    (u0, v0), (u1, v1) = cam.horizon()
    slope = (v1 - v0) / (u1 - u0)
    for u in (30, 104, 180):
        v = v0 + (u - u0) * slope
        if 4 < v < 156:
            assert labels[int(v) - 4, u] not in (ColorClass.GREEN, ColorClass.WHITE)
            assert labels[int(v) + 4, u] != ColorClass.NONE  # no sky below the horizon
    assert math.isfinite(slope)


def test_non_finite_positions_drop_out_without_warnings(frame):
    import warnings

    with warnings.catch_warnings():
        warnings.simplefilter("error")  # no invalid casts or divisions
        lost = Scene(frame(float("nan"), 0.0, 0.0, others=(("blue", 1, 1.0, 0.0),)))
        assert lost.objects() == []
        labels = Renderer(seed=1).labels(lost)
        assert set(np.unique(labels)) <= {ColorClass.NONE, ColorClass.GREEN}
        odd = Scene(frame(ball=(float("nan"), 0.0), others=(("blue", 1, float("inf"), 0.0),)))
        assert {o.kind for o in odd.objects()} == {"goal", "post"}
        assert Renderer(seed=1).render(odd).shape == (160, 208, 3)
