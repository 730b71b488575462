import math

import numpy as np
import pytest

from perception.camera import Camera, CameraError, CameraIntrinsics, clip_segment


def test_ers7_defaults_and_focal_lengths():
    k = CameraIntrinsics()
    assert (k.width, k.height) == (208, 160)
    assert math.degrees(2 * math.atan(k.width / 2 / k.fx)) == pytest.approx(56.9)
    assert math.degrees(2 * math.atan(k.height / 2 / k.fy)) == pytest.approx(45.2)


def test_point_straight_ahead_lands_on_the_image_centre_row_below_when_tilted():
    cam = Camera(height=0.2, tilt=0.0)
    u, v = cam.project_point((2.0, 0.0, 0.2))
    assert (u, v) == pytest.approx((104.0, 80.0))
    u, v = cam.project_point((2.0, 0.5, 0.2))  # to the left -> smaller u
    assert u < 104.0


@pytest.mark.parametrize("pan,tilt", [(0.0, 0.2), (0.5, 0.4), (-0.8, 0.1), (0.3, -0.1)])
def test_back_projection_inverts_projection_on_the_ground(pan, tilt):
    cam = Camera(height=0.25, pan=pan, tilt=tilt)
    rng = np.random.default_rng(1)
    pts = np.column_stack([rng.uniform(0.5, 3, 50), rng.uniform(-2, 2, 50), np.zeros(50)])
    uv, front = cam.project(pts)
    xy, valid = cam.back_project(uv[front], 0.0)
    assert valid.all()
    np.testing.assert_allclose(xy, pts[front, :2], atol=1e-9)


def test_horizon_is_where_far_ground_points_go():
    cam = Camera(height=0.2, pan=0.3, tilt=0.25)
    far = cam.project_point((1000 * math.cos(0.3), 1000 * math.sin(0.3), 0.0))
    assert cam.horizon_v(far[0]) == pytest.approx(far[1], abs=0.1)
    (u0, _), (u1, _) = cam.horizon()
    assert u0 < u1
    tilted = Camera(height=0.2, tilt=0.25, roll=0.1).horizon()
    assert tilted[0][1] != pytest.approx(tilted[1][1])


def test_segment_crossing_the_near_plane_is_clipped_to_what_is_in_front():
    cam = Camera(height=0.2, tilt=0.3)
    seg = cam.project_segment((-1.0, 0.0, 0.0), (1.0, 0.0, 0.0))
    assert seg is not None
    (ua, va), (ub, vb) = seg
    assert 0 <= ua <= 208 and 0 <= va <= 160 and 0 <= vb <= 160
    assert cam.project_segment((-1.0, 0.0, 0.0), (-2.0, 0.0, 0.0)) is None


def test_clip_segment_to_the_image():
    assert clip_segment((-10, 50), (300, 50), 208, 160) == ((0, 50), (208, 50))
    assert clip_segment((-10, -10), (-5, -20), 208, 160) is None


@pytest.mark.parametrize(
    "kwargs,word",
    [
        ({"height": -0.1}, "camera_height=-0.1"),
        ({"height": float("nan")}, "camera_height=nan"),
        ({"height": 0.2, "tilt": 2.0}, "tilt=2.0"),
        ({"height": 0.2, "pan": float("inf")}, "pan=inf"),
    ],
)
def test_impossible_camera_parameters_name_the_value(kwargs, word):
    with pytest.raises(CameraError, match=word.replace("(", r"\(")):
        Camera(**kwargs)


def test_impossible_intrinsics_name_the_value():
    with pytest.raises(CameraError, match="hfov=4.0"):
        CameraIntrinsics(hfov=4.0)
    with pytest.raises(CameraError, match="width=0"):
        CameraIntrinsics(width=0)
