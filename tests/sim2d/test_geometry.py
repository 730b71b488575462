import math

from sim2d.geometry import bearing_from, to_body, to_field, wrap_angle, wrap_degrees


def test_wrap_angle_keeps_the_half_open_range() -> None:
    assert wrap_angle(math.pi) == -math.pi
    assert math.isclose(wrap_angle(3 * math.pi + 0.25), -math.pi + 0.25)
    assert wrap_degrees(190.0) == -170.0


def test_body_and_field_frames_are_inverse() -> None:
    pose = (1.0, -0.5, 0.7)
    bx, by = to_body(pose, 2.0, 1.0)
    fx, fy = to_field(pose, bx, by)
    assert math.isclose(fx, 2.0) and math.isclose(fy, 1.0)


def test_bearing_of_a_point_ahead_and_left() -> None:
    assert math.isclose(bearing_from((0.0, 0.0, math.pi / 2), 0.0, 1.0), 0.0, abs_tol=1e-12)
    assert math.isclose(bearing_from((0.0, 0.0, 0.0), 0.0, 1.0), math.pi / 2)
