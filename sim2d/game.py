"""The game controller and the rules: states, kick-off, goals, halves, ball out, penalties.

States follow the 2008 league: INITIAL -> READY (robots walk to their kick-off positions) ->
SET (robots that are not on a legal position are placed by hand; the ball is on the centre
spot) -> PLAYING -> (goal: READY again, the conceding team kicks off) ... -> FINISHED.
Sides swap at half time.

Simplified rules (documented in the README): a ball that leaves the field is replaced on the
throw-in line ``ball_out_inset`` inside the side line, ``ball_out_distance`` from where it
left towards the own goal of the team that touched it last; a robot whose centre is more than
``leaving_margin`` beyond a field line, or that walks into a touching opponent for
``pushing_duration``, is taken off the field for ``penalty_duration`` and then placed on the
side line in its own half, on the side away from the ball. A ball that stays within
``stuck_radius`` for ``stuck_duration`` (robots jammed around it) is put on the centre spot, or
on the throw-in line of the other side when it is stuck near the centre.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from typing import Any

from sim2d.config import MatchConfig
from sim2d.physics import Physics
from sim2d.robot import Robot

INITIAL, READY, SET, PLAYING, FINISHED = "INITIAL", "READY", "SET", "PLAYING", "FINISHED"

Emit = Callable[..., None]  # emit(kind, **data)


def kickoff_pose(
    config: MatchConfig, attack_sign: int, number: int, kicks_off: bool
) -> tuple[float, float, float]:
    """Where robot ``number`` is placed for a kick-off (field frame: x, y, theta)."""
    geo = config.field
    hl, r = geo.half_length, geo.centre_circle_radius
    if kicks_off:
        spots = [(-hl + 0.3, 0.0), (-0.27, 0.0), (-1.0, 1.0), (-1.0, -1.0), (-1.8, 0.5)]
    else:
        spots = [(-hl + 0.3, 0.0), (-r - 0.3, 0.0), (-1.4, 0.9), (-1.4, -0.9), (-2.0, 0.5)]
    spots.append((-2.0, -0.5))
    x, y = spots[min(number, len(spots)) - 1]
    s = attack_sign
    return s * x, s * y, 0.0 if s > 0 else math.pi


def sideline_pose(config: MatchConfig, attack_sign: int, number: int) -> tuple[float, float, float]:
    """Where robot ``number`` stands in INITIAL with ``rules.start_positions == "sideline"``."""
    geo = config.field
    spacing = min(0.6, (geo.half_length - 0.6) / max(1, config.robots_per_team - 1))
    x = -attack_sign * (0.5 + spacing * (number - 1))
    return x, -geo.half_width, math.pi / 2


def start_pose(
    config: MatchConfig, attack_sign: int, number: int, kicks_off: bool = False
) -> tuple[float, float, float]:
    """Where the referee puts a robot at the start of a half (odometry starts there)."""
    if config.rules.start_positions == "sideline":
        return sideline_pose(config, attack_sign, number)
    return kickoff_pose(config, attack_sign, number, kicks_off)


class Game:
    """Rules and game state; :meth:`update` runs once per cognition tick after the physics."""

    def __init__(
        self, config: MatchConfig, physics: Physics, robots: list[Robot], emit: Emit
    ) -> None:
        self.config = config
        self.rules = config.rules
        self.physics = physics
        self.robots = robots
        self.emit = emit
        self.teams = config.teams
        self.state = INITIAL
        self.state_since = 0.0
        self.half = 1
        self.half_played = 0.0  # PLAYING seconds of the current half
        self.score = {team: 0 for team in self.teams}
        self.kickoff_team: str | None = self.rules.first_kickoff
        # the referee looks at the robots (leaving the field, pushing) ten times a second
        self._referee_period = max(1, round(config.timing.cognition_hz / 10))
        self._ticks = 0
        self._stuck_at = (0.0, 0.0)  # where the ball was when it last moved away
        self._stuck_since = 0.0
        self._first_positive = self.teams[0] if self.rules.red_attacks_positive_x else self.teams[1]

    # -- queries ----------------------------------------------------------------------------

    def attack_sign(self, team: str) -> int:
        """+1 when ``team`` attacks towards +x in the current half."""
        first = 1 if team == self._first_positive else -1
        return first if self.half % 2 == 1 else -first

    @property
    def can_walk(self) -> bool:
        return self.state in (READY, PLAYING)

    @property
    def can_kick(self) -> bool:
        return self.state == PLAYING

    @property
    def seconds_remaining(self) -> float:
        return max(0.0, self.rules.half_duration - self.half_played)

    def kickoff_pose(self, robot: Robot) -> tuple[float, float, float]:
        kicks_off = robot.id.team == self.kickoff_team
        return kickoff_pose(
            self.config, self.attack_sign(robot.id.team), robot.id.number, kicks_off
        )

    def sideline_pose(self, robot: Robot) -> tuple[float, float, float]:
        return sideline_pose(self.config, self.attack_sign(robot.id.team), robot.id.number)

    def is_legal(self, robot: Robot) -> bool:
        """May the robot stay where it is for the kick-off?"""
        geo = self.config.field
        x, y, _ = robot.xya
        s = self.attack_sign(robot.id.team)
        if not geo.inside((x, y)) or s * x > 0.0:
            return False
        if robot.id.team != self.kickoff_team:
            return math.hypot(x, y) >= geo.centre_circle_radius
        return True

    # -- state changes ----------------------------------------------------------------------

    def start(self, time: float) -> None:
        """Place robots and ball for the beginning of a half."""
        self.state, self.state_since = INITIAL, time
        self.emit("state", state=INITIAL, half=self.half)
        for robot in self.robots:
            if robot.penalized:
                robot.penalized = False
                robot.penalty_until = 0.0
            kicks_off = robot.id.team == self.kickoff_team
            sign = self.attack_sign(robot.id.team)
            x, y, theta = start_pose(self.config, sign, robot.id.number, kicks_off)
            self._place(robot, x, y, theta)
        self.physics.set_ball(0.0, 0.0)

    def _set_state(self, state: str, time: float) -> None:
        self.state, self.state_since = state, time
        self.emit("state", state=state, half=self.half)
        if state == PLAYING:
            self._stuck_at, self._stuck_since = self.physics.ball_xy, time
        elif state == READY:
            self.physics.set_ball(0.0, 0.0)
        elif state == SET:
            for robot in self.robots:
                if not robot.penalized and not self.is_legal(robot):
                    x, y, theta = self.kickoff_pose(robot)
                    self._place(robot, x, y, theta)
                    self.emit("placed", robot=robot.key, x=round(x, 3), y=round(y, 3))
            self.physics.set_ball(0.0, 0.0)

    def _place(self, robot: Robot, x: float, y: float, theta: float) -> None:
        self.physics.place_robot(robot.index, x, y, theta)
        robot.halt()
        robot.reset_odometry_reference()

    def update(self, time: float, dt: float) -> None:
        state, elapsed, rules = self.state, time - self.state_since, self.rules
        self._expire_penalties(time)
        if state == PLAYING:
            self.half_played += dt
            self._check_ball(time)
            self._ticks += 1
            if self.state == PLAYING and self._ticks % self._referee_period == 0:
                self._check_robots(time, dt * self._referee_period)
                self._check_stuck(time)
            if self.half_played >= rules.half_duration - 1e-9:
                self._end_half(time)
        elif state == INITIAL:
            if elapsed >= rules.initial_duration - 1e-9:
                self._set_state(READY, time)
        elif state == READY:
            if elapsed >= rules.ready_duration - 1e-9 or (elapsed >= 1.0 and self._all_ready()):
                self._set_state(SET, time)
        elif state == SET:
            if elapsed >= rules.set_duration - 1e-9:
                self._set_state(PLAYING, time)

    def _all_ready(self) -> bool:
        """Every robot on the field stands (nearly) still on a legal kick-off spot."""
        for robot in self.robots:
            if robot.penalized:
                continue
            vx, vy, w = robot.walk
            if abs(vx) + abs(vy) > 0.02 or abs(w) > 0.1 or not self.is_legal(robot):
                return False
        return True

    def _end_half(self, time: float) -> None:
        self.emit("half_end", half=self.half, score=dict(self.score))
        if self.half >= self.rules.halves:
            self.kickoff_team = None
            self._set_state(FINISHED, time)
            return
        self.half += 1
        self.half_played = 0.0
        first = self.rules.first_kickoff
        other = self.teams[1] if first == self.teams[0] else self.teams[0]
        self.kickoff_team = first if self.half % 2 == 1 else other
        self.start(time)

    # -- ball -------------------------------------------------------------------------------

    def _check_ball(self, time: float) -> None:
        geo = self.config.field
        hl, hw, r = geo.half_length, geo.half_width, geo.ball_radius
        bx, by = self.physics.ball_xy
        if abs(bx) > hl + r:
            if abs(by) < geo.goal_width / 2:
                self._goal(bx, time)
            else:
                self._ball_out(bx, by, over_side=False)
        elif abs(by) > hw + r:
            self._ball_out(bx, by, over_side=True)

    def _goal(self, bx: float, time: float) -> None:
        scorer = next(t for t in self.teams if self.attack_sign(t) * bx > 0)
        conceding = next(t for t in self.teams if t != scorer)
        self.score[scorer] += 1
        last = self.physics.last_touch
        self.emit(
            "goal",
            team=scorer,
            by=self.robots[last].key if last is not None else None,
            score=dict(self.score),
        )
        self.kickoff_team = conceding
        self._set_state(READY, time)

    def _ball_out(self, bx: float, by: float, over_side: bool) -> None:
        geo, rules = self.config.field, self.rules
        hl, hw, inset = geo.half_length, geo.half_width, rules.ball_out_inset
        last = self.physics.last_touch
        team = self.robots[last].id.team if last is not None else None
        towards = -self.attack_sign(team) if team is not None else 0
        px = max(-(hl - inset), min(hl - inset, bx + towards * rules.ball_out_distance))
        py = math.copysign(hw - inset, by)
        self.physics.set_ball(px, py)
        self.emit(
            "ball_out",
            line="side" if over_side else "goal",
            at=[round(bx, 3), round(by, 3)],
            touched=team,
            replaced=[round(px, 3), round(py, 3)],
        )

    def _check_stuck(self, time: float) -> None:
        """A ball that has not left a small circle for ``stuck_duration`` is moved."""
        rules = self.rules
        bx, by = self.physics.ball_xy
        ax, ay = self._stuck_at
        if (bx - ax) ** 2 + (by - ay) ** 2 > rules.stuck_radius**2:
            self._stuck_at, self._stuck_since = (bx, by), time
            return
        if time - self._stuck_since < rules.stuck_duration - 1e-9:
            return
        geo = self.config.field
        if math.hypot(bx, by) > 0.6:
            px, py = 0.0, 0.0
        else:
            py = -math.copysign(geo.half_width - rules.ball_out_inset, by or 1.0)
            px = 0.0
        self.physics.set_ball(px, py)
        self._stuck_at, self._stuck_since = (px, py), time
        self.emit("ball_stuck", at=[round(bx, 3), round(by, 3)], replaced=[px, round(py, 3)])

    # -- robots -----------------------------------------------------------------------------

    def _check_robots(self, time: float, dt: float) -> None:
        geo, rules = self.config.field, self.rules
        limit_x = geo.half_length + rules.leaving_margin
        limit_y = geo.half_width + rules.leaving_margin
        for robot in self.robots:
            if robot.penalized:
                continue
            x, y, _ = robot.xya
            if abs(x) > limit_x or abs(y) > limit_y:
                self.penalize(robot, "leaving_field", time)
        pushing: set[int] = set()
        touching = sorted(self.physics.touching)
        robots = self.robots
        for i, j in touching:
            a, b = robots[i], robots[j]
            if a.id.team == b.id.team or a.penalized or b.penalized:
                continue
            for p, q in ((a, b), (b, a)):
                px, py, _ = p.xya
                qx, qy, _ = q.xya
                vx, vy = p.world_walk()
                if vx * (qx - px) + vy * (qy - py) > 0.05 * math.hypot(qx - px, qy - py):
                    pushing.add(p.index)
        for robot in robots:
            if robot.index in pushing and not robot.penalized:
                robot.push_time += dt
                if robot.push_time >= rules.pushing_duration - 1e-9:
                    self.penalize(robot, "pushing", time)
            else:
                robot.push_time = 0.0

    def penalize(self, robot: Robot, reason: str, time: float) -> None:
        """Take a robot off the field for the penalty time."""
        robot.penalized = True
        robot.penalty_until = time + self.rules.penalty_duration
        robot.penalty_reason = reason
        robot.push_time = 0.0
        robot.halt()
        self.physics.remove_robot(robot.index)
        x, side = self._return_spot(robot)
        geo = self.config.field
        bench_y = side * (geo.half_width + geo.border + 0.4)
        self.physics.park_robot(robot.index, x, bench_y, -side * math.pi / 2)
        self.emit("penalty", robot=robot.key, reason=reason, until=round(robot.penalty_until, 3))

    def _return_spot(self, robot: Robot) -> tuple[float, float]:
        """x on the side line and the side (+1/-1) for a robot's return from a penalty."""
        geo = self.config.field
        by = self.physics.ball_xy[1]
        side = -1.0 if by > 0 else 1.0
        s = self.attack_sign(robot.id.team)
        x = -s * geo.half_length / 2
        others = [r.xya for r in self.robots if not r.penalized and r is not robot]
        for _ in range(8):
            if all(math.hypot(ox - x, oy - side * geo.half_width) > 0.4 for ox, oy, _ in others):
                break
            x += s * 0.4
        return x, side

    def _expire_penalties(self, time: float) -> None:
        for robot in self.robots:
            if robot.penalized and time >= robot.penalty_until - 1e-9:
                robot.penalized = False
                x, side = self._return_spot(robot)
                y = side * self.config.field.half_width
                self._place(robot, x, y, -side * math.pi / 2)
                self.emit("unpenalized", robot=robot.key, x=round(x, 3), y=round(y, 3))

    def info(self) -> dict[str, Any]:
        return {
            "state": self.state,
            "half": self.half,
            "score": dict(self.score),
            "kickoff_team": self.kickoff_team,
            "seconds_remaining": self.seconds_remaining,
        }
