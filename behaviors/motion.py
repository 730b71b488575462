"""Walking and head control in the robot's body frame: what the basic behaviours ask for.

Every function returns a walk request ``(vx, vy, omega)`` (m/s, m/s, rad/s) within the
robot's limits, computed from targets in the body frame (x forward, y left). Obstacles are
robots seen nearby (body-frame points); the walk steps sideways around them.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass

from behaviors.situation import Situation
from sim2d.geometry import wrap_angle

Walk = tuple[float, float, float]
Point = tuple[float, float]


@dataclass(frozen=True)
class Limits:
    forward: float = 0.35
    backward: float = 0.2
    sideways: float = 0.2
    turn: float = 2.0
    pan: float = 1.5
    tilt_min: float = -0.3
    tilt_max: float = 1.3
    camera_height: float = 0.2


LIMITS = Limits()
KICK_X = (0.17, 0.27)  # body-frame x range of the ball centre in which a kick reaches it
KICK_Y = 0.075  # |y| of the ball centre in which a kick reaches it
BEHIND = 0.21  # the ball centre this far ahead of the robot centre before a kick


def _clamp(v: float, lo: float, hi: float) -> float:
    return lo if v < lo else hi if v > hi else v


def limit(vx: float, vy: float, omega: float, lim: Limits = LIMITS) -> Walk:
    """Scale (vx, vy) together so that the walking direction survives the limits."""
    scale = 1.0
    cap_x = lim.forward if vx > 0 else lim.backward
    if abs(vx) > cap_x:
        scale = cap_x / abs(vx)
    if abs(vy) * scale > lim.sideways:
        scale = lim.sideways / abs(vy)
    return (vx * scale, vy * scale, _clamp(omega, -lim.turn, lim.turn))


def avoid(vx: float, vy: float, obstacles: Sequence[Point], radius: float = 0.45) -> Point:
    """Bend the walking direction away from obstacles close ahead of it."""
    speed = math.hypot(vx, vy)
    if speed < 1e-6 or not obstacles:
        return vx, vy
    ux, uy = vx / speed, vy / speed
    side = 0.0
    for ox, oy in obstacles:
        ahead = ox * ux + oy * uy
        lateral = -ox * uy + oy * ux  # obstacle to the left of the path is positive
        if 0.0 < ahead < radius and abs(lateral) < 0.3:
            push = (radius - ahead) / radius
            side += -push if lateral >= 0 else push
    if side == 0.0:
        return vx, vy
    side = _clamp(side, -1.0, 1.0)
    return vx * (1 - 0.5 * abs(side)) - uy * side * speed, vy * (
        1 - 0.5 * abs(side)
    ) + ux * side * speed


def go_to(
    target: Point, heading: float, obstacles: Sequence[Point] = (), speed: float = 0.35
) -> Walk:
    """Walk to a body-frame point and turn to a body-frame heading (rad) on the way."""
    tx, ty = target
    dist = math.hypot(tx, ty)
    if dist < 0.04:
        turn = wrap_angle(heading)
        return (0.0, 0.0, 3.0 * turn) if abs(turn) > 0.06 else (0.0, 0.0, 0.0)
    v = min(speed, 1.2 * dist + 0.05)
    vx, vy = v * tx / dist, v * ty / dist
    vx, vy = avoid(vx, vy, obstacles)
    # far away: face where we walk (walking forwards is fastest); near: the final heading
    face = math.atan2(ty, tx) if dist > 0.6 else heading
    if dist > 0.6 and abs(wrap_angle(face)) > 2.3:  # target behind: walk backwards a little first
        face = wrap_angle(heading)
    return limit(vx, vy, 2.5 * wrap_angle(face))


def approach_ball(ball: Point, aim: Point, obstacles: Sequence[Point] = ()) -> Walk:
    """Get behind the ball (body frame) on the line from ``aim`` through the ball, facing aim."""
    bx, by = ball
    ax, ay = aim
    dx, dy = ax - bx, ay - by
    n = math.hypot(dx, dy) or 1.0
    ux, uy = dx / n, dy / n
    heading = math.atan2(uy, ux)
    # where the robot stands relative to the ball, along and across the kick line
    along = -bx * ux - by * uy  # > 0: robot is past the ball (on the aim side)
    across = -bx * -uy + -by * ux
    dist = math.hypot(bx, by)
    if along > -0.12 and (dist < 0.8 or abs(across) < 0.4):
        # on the wrong side: walk around the ball at a safe distance (near it, or when the
        # straight way to the place behind it would push it towards the own side)
        side = 1.0 if across >= 0 else -1.0
        px = bx - 0.25 * ux + side * 0.35 * -uy
        py = by - 0.25 * uy + side * 0.35 * ux
        return go_to((px, py), math.atan2(by, bx), obstacles)
    if dist > 0.7:
        px, py = bx - 0.35 * ux, by - 0.35 * uy
        return go_to((px, py), heading, [o for o in obstacles if math.dist(o, ball) > 0.25])
    px, py = bx - BEHIND * ux, by - BEHIND * uy
    turn = wrap_angle(heading)
    err = math.hypot(px, py)
    v = min(0.25, 1.5 * err + 0.03)
    vx, vy = (v * px / err, v * py / err) if err > 1e-6 else (0.0, 0.0)
    if abs(turn) > 0.5:
        vx, vy = 0.5 * vx, 0.5 * vy
    return limit(vx, vy, 2.5 * turn)


def ball_in_reach(ball: Point) -> bool:
    return KICK_X[0] < ball[0] < KICK_X[1] and abs(ball[1]) < KICK_Y


def ball_close_in_front(ball: Point) -> bool:
    """Near enough in front for small steps to bring the ball to the feet."""
    return 0.1 < ball[0] < 0.45 and abs(ball[1]) < 0.2


def creep_to_ball(ball: Point) -> Walk:
    """Small steps that bring the ball in front of the feet for a kick."""
    bx, by = ball
    return limit(1.2 * (bx - BEHIND), 1.5 * by, 2.0 * math.atan2(by, max(bx, 0.05)))


def intercept(ball: Point, velocity: Point, obstacles: Sequence[Point] = ()) -> Walk:
    """Step into the path of a ball rolling towards the robot; face the ball."""
    bx, by = ball
    vx, vy = velocity
    face = math.atan2(by, bx)
    speed2 = vx * vx + vy * vy
    if speed2 > 0.04 and bx * vx + by * vy < 0:
        # closest point of the ball's path to the robot
        t = -(bx * vx + by * vy) / speed2
        px, py = bx + vx * t, by + vy * t
        return go_to((px, py), face, obstacles)
    return limit(0.0, 0.0, 2.5 * face)


def look_at(point: Point | None, lim: Limits = LIMITS) -> tuple[float, float]:
    """Head pan and tilt (rad) that centre a body-frame ground point in the image."""
    if point is None:
        return 0.0, 0.3
    x, y = point
    d = math.hypot(x, y)
    pan = _clamp(math.atan2(y, x), -lim.pan, lim.pan)
    tilt = _clamp(math.atan2(lim.camera_height - 0.04, max(d, 0.05)), 0.05, lim.tilt_max)
    return pan, tilt


def scan(time: float, speed_deg: float, lim: Limits = LIMITS) -> tuple[float, float]:
    """A triangle sweep of the pan across its range at ``speed_deg`` deg/s, tilt for far."""
    span = 2 * lim.pan
    period = 2 * span / max(math.radians(speed_deg), 1e-3)
    phase = (time % period) / period
    pan = -lim.pan + span * (2 * phase if phase < 0.5 else 2 - 2 * phase)
    return pan, 0.2


@dataclass
class PushingGuard:
    """Keeps a robot from pushing an opponent long enough to be penalised for it.

    The referee takes off a robot that walks into a touching opponent for some seconds; a
    robot that has walked into one for ``patience`` s stops walking towards it for ``pause`` s
    (it may still step sideways or turn), which breaks the referee's count."""

    patience: float = 1.5  # s
    pause: float = 0.6  # s
    touch: float = 0.4  # m between the robots' centres
    pushing_since: float | None = None
    paused_until: float = -math.inf

    def limit(self, request: Walk, sit: Situation) -> Walk:
        vx, vy, omega = request
        near = [o for o in sit.opponents if math.hypot(*o) < self.touch]
        if sit.time < self.paused_until:
            for ox, oy in near:
                n = math.hypot(ox, oy) or 1.0
                ux, uy = ox / n, oy / n
                towards = vx * ux + vy * uy
                if towards > 0:
                    vx, vy = vx - towards * ux, vy - towards * uy
            return (vx, vy, omega)
        if not any(vx * ox + vy * oy > 0 for ox, oy in near):
            self.pushing_since = None
        elif self.pushing_since is None:
            self.pushing_since = sit.time
        elif sit.time - self.pushing_since > self.patience:
            self.pushing_since, self.paused_until = None, sit.time + self.pause
        return request
