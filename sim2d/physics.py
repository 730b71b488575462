"""The pymunk space: field border, goals with posts, robot boxes and the ball.

Units are metres, kilograms and seconds; the collision slop is one millimetre. Gravity is off
(the view is top-down): walking is a velocity servo. Each robot body is dragged towards the
velocity of an invisible kinematic *control body* by a pivot joint and a gear joint whose
forces are limited, so a robot walking into another pushes with a bounded force instead of
teleporting through it (the top-down friction technique of the pymunk examples).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import pymunk

from sim2d.config import MatchConfig

try:  # pymunk's property wrappers cost ~2 us an access; hot paths call Chipmunk directly
    from pymunk._chipmunk import lib as cp  # type: ignore[import-not-found]
except ImportError:  # pragma: no cover - older pymunk
    from pymunk._chipmunk_cffi import lib as cp

ROBOT, BALL, WALL = 1, 2, 3

__all__ = ["BALL", "ROBOT", "WALL", "Physics", "RobotBody", "cp"]


@dataclass
class RobotBody:
    index: int
    body: pymunk.Body
    shape: pymunk.Poly
    control: pymunk.Body
    joints: tuple[pymunk.Constraint, ...]
    in_space: bool = False

    @property
    def ptr(self) -> object:
        """The Chipmunk body (for :data:`cp` calls on hot paths)."""
        return self.body._body

    @property
    def control_ptr(self) -> object:
        return self.control._body


class Physics:
    """Owns the space; tracks robot-robot contacts and which robot touched the ball last."""

    def __init__(self, config: MatchConfig) -> None:
        self.config = config
        geo = config.field
        space = pymunk.Space()
        space.gravity = (0.0, 0.0)
        space.collision_slop = 0.001
        space.iterations = config.timing.solver_iterations
        self.space = space
        self.robots: list[RobotBody] = []
        self.touching: set[tuple[int, int]] = set()  # robot index pairs, smaller first
        self.last_touch: int | None = None  # robot index
        self.touch_count = 0  # robot-ball contacts so far
        self.poses: list[tuple[float, float, float]] = []  # robot x, y, angle after the last step
        self.ball_xy = (0.0, 0.0)  # ball position after the last step
        self._build_walls()
        ball_cfg = config.ball
        r = geo.ball_radius
        self.ball = pymunk.Body(ball_cfg.mass, pymunk.moment_for_circle(ball_cfg.mass, 0, r))
        shape = pymunk.Circle(self.ball, r)
        shape.elasticity = ball_cfg.elasticity
        shape.friction = 0.2
        shape.collision_type = BALL
        self.ball_shape = shape
        space.add(self.ball, shape)
        space.on_collision(ROBOT, ROBOT, begin=self._robots_begin, separate=self._robots_separate)
        space.on_collision(ROBOT, BALL, begin=self._ball_touched)
        self._ball_ptr = self.ball._body
        self._space_ptr = space._space
        self._ptrs: list[object] = []
        self._decel = ball_cfg.rolling_deceleration
        self._max_ball_speed = ball_cfg.max_speed

    # -- building ---------------------------------------------------------------------------

    def _build_walls(self) -> None:
        geo = self.config.field
        hl, hw, b = geo.half_length, geo.half_width, geo.border
        gw, gd = geo.goal_width / 2, geo.goal_depth
        ox, oy = hl + b, hw + b
        gx = max(hl + gd, ox)
        static = self.space.static_body
        segs = [((-ox, -oy), (ox, -oy)), ((-ox, oy), (ox, oy))]
        for s in (-1.0, 1.0):
            segs += [
                ((s * ox, -oy), (s * ox, -gw)),
                ((s * ox, gw), (s * ox, oy)),
                ((s * hl, -gw), (s * gx, -gw)),  # goal side walls
                ((s * hl, gw), (s * gx, gw)),
                ((s * gx, -gw), (s * gx, gw)),  # goal back wall
            ]
        shapes: list[pymunk.Shape] = []
        for a, c in segs:
            if a != c:
                shapes.append(pymunk.Segment(static, a, c, 0.01))
        for s in (-1.0, 1.0):
            for py in (-gw, gw):
                shapes.append(pymunk.Circle(static, geo.post_radius, (s * hl, py)))
        for shape in shapes:
            shape.elasticity = 0.6
            shape.friction = 0.3
            shape.collision_type = WALL
        self.space.add(*shapes)

    def add_robot(self) -> RobotBody:
        """A new robot body (not yet in the space: :meth:`place_robot` puts it there)."""
        rc = self.config.robot
        body = pymunk.Body(rc.mass, pymunk.moment_for_box(rc.mass, (rc.length, rc.width)))
        shape = pymunk.Poly.create_box(body, (rc.length, rc.width), 0.005)
        shape.elasticity = 0.3
        shape.friction = 0.5
        shape.collision_type = ROBOT
        index = len(self.robots)
        shape.robot_index = index  # read by the collision handlers
        control = pymunk.Body(body_type=pymunk.Body.KINEMATIC)
        pivot = pymunk.PivotJoint(control, body, (0, 0), (0, 0))
        pivot.max_bias = 0.0
        pivot.max_force = rc.push_force
        gear = pymunk.GearJoint(control, body, 0.0, 1.0)
        gear.max_bias = 0.0
        gear.max_force = rc.push_torque
        robot = RobotBody(index, body, shape, control, (pivot, gear))
        self.robots.append(robot)
        self._ptrs.append(body._body)
        self.poses.append((0.0, 0.0, 0.0))
        return robot

    def place_robot(self, index: int, x: float, y: float, theta: float) -> None:
        """Put a robot at a pose, standing still, adding it to the space if it was removed."""
        rb = self.robots[index]
        _hold(rb.body, x, y, theta)
        _hold(rb.control, x, y, theta)
        if not rb.in_space:
            self.space.add(rb.body, rb.shape, rb.control, *rb.joints)
            rb.in_space = True
        self.space.reindex_shapes_for_body(rb.body)
        self.poses[index] = (x, y, theta)

    def park_robot(self, index: int, x: float, y: float, theta: float) -> None:
        """Move a robot that is off the field (not in the space), e.g. to the bench."""
        _hold(self.robots[index].body, x, y, theta)
        self.poses[index] = (x, y, theta)

    def remove_robot(self, index: int) -> None:
        """Take a robot off the field (a penalty)."""
        rb = self.robots[index]
        if rb.in_space:
            self.space.remove(rb.body, rb.shape, rb.control, *rb.joints)
            rb.in_space = False
        self.touching = {pair for pair in self.touching if index not in pair}

    def set_ball(self, x: float, y: float, vx: float = 0.0, vy: float = 0.0) -> None:
        self.ball.position = (x, y)
        self.ball.velocity = (vx, vy)
        self.ball.angular_velocity = 0.0
        self.space.reindex_shapes_for_body(self.ball)
        self.ball_xy = (x, y)

    def set_ball_velocity(self, vx: float, vy: float) -> None:
        cp.cpBodySetVelocity(self._ball_ptr, (vx, vy))

    # -- stepping ---------------------------------------------------------------------------

    def step(self, dt: float) -> None:
        """One physics step; rolling friction slows the ball by a constant deceleration."""
        ball = self._ball_ptr
        v = cp.cpBodyGetVelocity(ball)
        vx, vy = v.x, v.y
        if vx or vy:
            speed = math.hypot(vx, vy)
            new = min(speed - self._decel * dt, self._max_ball_speed)
            if new <= 0.0:
                cp.cpBodySetVelocity(ball, (0.0, 0.0))
            elif new != speed:
                k = new / speed
                cp.cpBodySetVelocity(ball, (vx * k, vy * k))
        space = self.space
        if space._add_later or space._remove_later or space._removed_shapes:
            space.step(dt)
        else:  # nothing deferred: skip the wrapper's bookkeeping (the callbacks still run)
            cp.cpSpaceStep(self._space_ptr, dt)

    def snapshot(self) -> None:
        """Read robot poses and the ball position into :attr:`poses` and :attr:`ball_xy`."""
        get_pos, get_angle = cp.cpBodyGetPosition, cp.cpBodyGetAngle
        poses = self.poses
        for i, ptr in enumerate(self._ptrs):
            if self.robots[i].in_space:
                p = get_pos(ptr)
                poses[i] = (p.x, p.y, get_angle(ptr))
        p = get_pos(self._ball_ptr)
        self.ball_xy = (p.x, p.y)

    # -- collision callbacks ----------------------------------------------------------------

    def _robots_begin(self, arbiter: pymunk.Arbiter, space: pymunk.Space, data: object) -> None:
        a, b = arbiter.shapes
        i, j = a.robot_index, b.robot_index
        self.touching.add((i, j) if i < j else (j, i))

    def _robots_separate(self, arbiter: pymunk.Arbiter, space: pymunk.Space, data: object) -> None:
        a, b = arbiter.shapes
        i, j = a.robot_index, b.robot_index
        self.touching.discard((i, j) if i < j else (j, i))

    def _ball_touched(self, arbiter: pymunk.Arbiter, space: pymunk.Space, data: object) -> None:
        shape = (
            arbiter.shapes[0] if arbiter.shapes[0].collision_type == ROBOT else arbiter.shapes[1]
        )
        self.last_touch = shape.robot_index
        self.touch_count += 1


def _hold(body: pymunk.Body, x: float, y: float, theta: float) -> None:
    """Put a body at a pose, standing still."""
    body.position = (x, y)
    body.angle = theta
    body.velocity = (0.0, 0.0)
    body.angular_velocity = 0.0
