"""One simulated robot: walking with limits, head joints, kicks and noisy odometry.

The body itself lives in :mod:`sim2d.physics`; this module turns a controller's requests into
velocities of the robot's control body and keeps what the robot's own sensors report.
"""

from __future__ import annotations

import hashlib
import math
import random

import numpy as np

from sim2d.config import RobotConfig
from sim2d.controller import HeadState, Kick, Pose2D, RobotId
from sim2d.geometry import to_body, to_field, wrap_angle
from sim2d.physics import Physics, cp

KICK_KINDS = ("forward", "left", "right", "dribble")
_KICK_ANGLE = {"forward": 0.0, "left": math.pi / 2, "right": -math.pi / 2, "dribble": 0.0}


def _clamp(value: float, lo: float, hi: float) -> float:
    return lo if value < lo else hi if value > hi else value


def _approach(current: float, target: float, step: float) -> float:
    if target > current + step:
        return current + step
    if target < current - step:
        return current - step
    return target


class NormalStream:
    """Standard normal numbers drawn in batches from a seeded numpy generator (fast per draw)."""

    def __init__(self, seed: str, batch: int = 1024) -> None:
        digest = hashlib.sha256(seed.encode()).digest()
        self._gen = np.random.default_rng(int.from_bytes(digest[:8], "little"))
        self._batch = batch
        self._values: list[float] = []
        self._i = 0

    def __call__(self) -> float:
        i = self._i
        if i >= len(self._values):
            self._values = self._gen.standard_normal(self._batch).tolist()
            i = 0
        self._i = i + 1
        return self._values[i]


class Robot:
    """Walking, head and kick state of one robot; its body is ``physics.robots[index]``."""

    def __init__(self, rid: RobotId, physics: Physics, config: RobotConfig, seed: int) -> None:
        self.id = rid
        self.key = f"{rid.team}{rid.number}"
        self.rb = physics.add_robot()
        self.index = self.rb.index
        self._poses = physics.poses  # shared, refreshed by Physics.snapshot()
        self._control = self.rb.control_ptr
        self._control_moving = False
        self._control_w = 0.0
        self.config = config
        self.rng = random.Random(f"{seed}:robot:{self.key}")
        self.normal = NormalStream(f"{seed}:odometry:{self.key}")
        self._head = HeadState(0.0, 0.0, config.camera_height)
        self.pan = 0.0
        self.tilt = 0.0
        self.walk = (0.0, 0.0, 0.0)  # current walking velocity in the robot frame
        self.target = (0.0, 0.0, 0.0)  # requested walking velocity, already limited
        self.last_request: tuple[float, float, float] | None = None  # raw, before the limits
        self.busy_until = 0.0  # a kick in progress: no walking until then
        self._odometry = (0.0, 0.0, 0.0)
        self._odometry_pose: Pose2D | None = None
        self._noise_t = config.odometry_noise_translation
        self._noise_r = config.odometry_noise_rotation
        self.penalized = False
        self.penalty_until = 0.0
        self.penalty_reason = ""
        self.push_time = 0.0
        self._last_true = (0.0, 0.0, 0.0)

    # -- truth ------------------------------------------------------------------------------

    @property
    def xya(self) -> tuple[float, float, float]:
        """True x, y and (unwrapped) angle after the last physics step."""
        return self._poses[self.index]

    def pose(self) -> Pose2D:
        x, y, a = self._poses[self.index]
        return Pose2D(x, y, wrap_angle(a))

    def head(self) -> HeadState:
        head = self._head
        if head.pan != self.pan or head.tilt != self.tilt:
            head = self._head = HeadState(self.pan, self.tilt, self.config.camera_height)
        return head

    # -- requests ---------------------------------------------------------------------------

    def request_walk(self, vx: float, vy: float, omega: float) -> None:
        request = (vx, vy, omega)
        if request == self.last_request:
            return
        self.last_request = request
        c = self.config
        self.target = (
            _clamp(float(vx), -c.max_backward, c.max_forward),
            _clamp(float(vy), -c.max_sideways, c.max_sideways),
            _clamp(float(omega), -c.max_turn, c.max_turn),
        )

    def stop(self) -> None:
        self.target = (0.0, 0.0, 0.0)
        self.last_request = None

    def halt(self) -> None:
        """Stand still at once (after Physics.place_robot, which stops the control body)."""
        self.walk = self.target = (0.0, 0.0, 0.0)
        self.last_request = None
        self._control_moving = False
        self._control_w = 0.0

    def move_head(self, pan: float, tilt: float, dt: float) -> None:
        if pan == self.pan and tilt == self.tilt:
            return
        c = self.config
        step = c.head_speed * dt
        pan = _clamp(float(pan), -c.head_pan_limit, c.head_pan_limit)
        tilt = _clamp(float(tilt), c.head_tilt_min, c.head_tilt_max)
        self.pan = _approach(self.pan, pan, step)
        self.tilt = _approach(self.tilt, tilt, step)

    def update_walk(self, dt: float, time: float) -> None:
        """Ramp the walking velocity towards the target and drive the control body."""
        target = self.target if time >= self.busy_until else (0.0, 0.0, 0.0)
        walk = self.walk
        if walk != target:
            c = self.config
            dv, dw = c.max_acceleration * dt, c.max_angular_acceleration * dt
            vx, vy, w = walk
            tx, ty, tw = target
            vx = tx if -dv <= tx - vx <= dv else vx + (dv if tx > vx else -dv)
            vy = ty if -dv <= ty - vy <= dv else vy + (dv if ty > vy else -dv)
            w = tw if -dw <= tw - w <= dw else w + (dw if tw > w else -dw)
            walk = self.walk = (vx, vy, w)
        else:
            vx, vy, w = walk
        if vx or vy:
            a = self._poses[self.index][2]
            ca, sa = math.cos(a), math.sin(a)
            cp.cpBodySetVelocity(self._control, (vx * ca - vy * sa, vx * sa + vy * ca))
            self._control_moving = True
        elif self._control_moving:
            cp.cpBodySetVelocity(self._control, (0.0, 0.0))
            self._control_moving = False
        if w != self._control_w:
            cp.cpBodySetAngularVelocity(self._control, w)
            self._control_w = w

    def world_walk(self) -> tuple[float, float]:
        """The current walking velocity in the field frame."""
        vx, vy, _ = self.walk
        a = self._poses[self.index][2]
        ca, sa = math.cos(a), math.sin(a)
        return vx * ca - vy * sa, vx * sa + vy * ca

    def try_kick(
        self, kick: Kick, ball: tuple[float, float], ball_radius: float, time: float
    ) -> tuple[float, float] | None:
        """The ball's new velocity when the ball is in reach in front, else ``None``."""
        if time < self.busy_until:
            return None
        c = self.config
        x, y, a = self._poses[self.index]
        ca, sa = math.cos(a), math.sin(a)
        dx, dy = ball[0] - x, ball[1] - y
        fx, fy = dx * ca + dy * sa, -dx * sa + dy * ca  # ball in the robot frame
        front = c.length / 2
        if not (0.0 < fx - front <= c.kick_reach + ball_radius and abs(fy) <= c.kick_half_width):
            return None
        if kick.kind == "dribble":
            speed, duration = c.dribble_speed, c.dribble_duration
        elif kick.kind == "forward":
            speed, duration = c.forward_kick_speed, c.kick_duration
        else:
            speed, duration = c.side_kick_speed, c.kick_duration
        strength = _clamp(float(kick.strength), 0.0, 1.0)
        speed *= max(0.0, strength * (1.0 + self.rng.gauss(0.0, c.kick_strength_noise)))
        angle = a + _KICK_ANGLE[kick.kind] + kick.direction
        angle += self.rng.gauss(0.0, c.kick_direction_noise)
        self.busy_until = time + duration
        return speed * math.cos(angle), speed * math.sin(angle)

    # -- odometry ---------------------------------------------------------------------------

    def reset_odometry_reference(self) -> None:
        """Forget the motion since the last update (after the robot was placed by hand)."""
        self._last_true = self._poses[self.index]

    def update_odometry(self) -> None:
        """Add the true motion since the last update, with noise, in the odometry frame."""
        pose = self._poses[self.index]
        last = self._last_true
        if pose == last:
            return
        self._last_true = pose
        x, y, a = pose
        da = a - last[2]
        fx, fy = to_body(last, x, y)  # the step in the previous robot frame
        g = self.normal
        fx *= 1.0 + self._noise_t * g()
        fy *= 1.0 + self._noise_t * g()
        da *= 1.0 + self._noise_r * g()
        ot = self._odometry[2]
        self._odometry = (*to_field(self._odometry, fx, fy), wrap_angle(ot + da))
        self._odometry_pose = None

    @property
    def odometry(self) -> Pose2D:
        """The accumulated noisy odometry (the robot's own frame starts where it was placed)."""
        pose = self._odometry_pose
        if pose is None:
            pose = self._odometry_pose = Pose2D(*self._odometry)
        return pose
