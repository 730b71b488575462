"""Contact: robots push the ball, robots collide, the ball bounces off posts and walls."""

from __future__ import annotations

import math

from sim2d.config import MatchConfig
from sim2d.physics import Physics


def settle(physics: Physics, seconds: float, dt: float = 1 / 60) -> None:
    for _ in range(round(seconds / dt)):
        physics.step(dt)
    physics.snapshot()


def drive(physics: Physics, index: int, vx: float, vy: float = 0.0) -> None:
    physics.robots[index].control.velocity = (vx, vy)


def test_robot_walking_into_the_ball_pushes_it_and_is_recorded() -> None:
    physics = Physics(MatchConfig())
    physics.add_robot()
    physics.place_robot(0, 0.0, 0.0, 0.0)
    physics.set_ball(0.3, 0.0)
    drive(physics, 0, 0.3)
    settle(physics, 1.0)
    assert physics.ball_xy[0] > 0.45  # pushed forward
    assert physics.last_touch == 0 and physics.touch_count >= 1


def test_robots_collide_instead_of_passing_through() -> None:
    cfg = MatchConfig()
    physics = Physics(cfg)
    physics.add_robot()
    physics.add_robot()
    physics.place_robot(0, -0.5, 0.0, 0.0)
    physics.place_robot(1, 0.5, 0.0, math.pi)
    physics.set_ball(0.0, 1.5)  # out of the way
    drive(physics, 0, 0.3)
    drive(physics, 1, -0.3)
    settle(physics, 3.0)
    (x0, _, _), (x1, _, _) = physics.poses
    assert x1 - x0 >= cfg.robot.length - 0.01  # the boxes do not overlap
    assert physics.touching == {(0, 1)}
    drive(physics, 0, -0.3)
    drive(physics, 1, 0.3)
    settle(physics, 1.0)
    assert physics.touching == set()


def test_ball_bounces_off_a_goal_post() -> None:
    cfg = MatchConfig()
    geo = cfg.field
    physics = Physics(cfg)
    post_y = geo.goal_width / 2
    physics.set_ball(geo.half_length - 0.5, post_y, 2.0, 0.0)
    settle(physics, 0.6)
    vx = physics.ball.velocity.x
    assert vx < -0.3  # came back from the post
    assert physics.ball_xy[0] < geo.half_length


def test_ball_stays_inside_the_border_wall_and_rolls_to_a_stop() -> None:
    cfg = MatchConfig()
    geo = cfg.field
    physics = Physics(cfg)
    physics.set_ball(0.0, 0.0, 0.0, 4.0)
    settle(physics, 10.0)
    x, y = physics.ball_xy
    assert abs(y) < geo.half_width + geo.border
    assert tuple(physics.ball.velocity) == (0.0, 0.0)


def test_rolling_friction_gives_the_configured_deceleration() -> None:
    cfg = MatchConfig()
    physics = Physics(cfg)
    physics.set_ball(-2.0, 0.0, 1.0, 0.0)
    settle(physics, 1.0)
    expected = 1.0 - cfg.ball.rolling_deceleration * 1.0
    assert abs(physics.ball.velocity.x - expected) < 0.02
