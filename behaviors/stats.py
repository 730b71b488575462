"""Match statistics from the simulator's truth and the agents' beliefs, counted while PLAYING.

- possession: share of playing time in which the team touched the ball last;
- shots: kicks whose straight path crosses the opponent goal line between the posts (with a
  ball-width margin), whether or not they score;
- passes completed: the ball touched by one robot and next by a teammate at least
  ``PASS_MIN_DISTANCE`` away, with no opponent touch in between;
- localisation error: mean distance between each field robot's pose estimate and its true
  pose (robots in play only);
- crowding share: share of playing time in which two or more robots of the team went for the
  ball at once, judged from the simulator's truth alone (the same rule for every team,
  whatever its behaviour calls its states): a robot goes for the ball when it is within
  ``AT_BALL_DISTANCE`` of it, or within ``CHASE_RANGE`` and closing in on it at
  ``CHASE_SPEED`` or faster by its own movement, heading within 30 degrees of it;
- two-strikers share: share of playing time in which two or more robots of the team were in
  the behaviour's ``field_player.striker`` capacity state at once, as their engines executed
  it (None for a behaviour without that state: it is a question about the behaviour's roles).
"""

from __future__ import annotations

import math
from dataclasses import asdict, dataclass, field
from typing import Any

PASS_MIN_DISTANCE = 0.5  # m between the touching robots
KICK_SPEEDUP = 0.4  # m/s: a jump in ball speed this large after a touch is a kick
AT_BALL_DISTANCE = 0.3  # m from the robot's centre to the ball's: at the ball
CHASE_RANGE = 1.5  # m: farther away, walking towards the ball is not going for it
CHASE_SPEED = 0.15  # m/s: the robot's own speed towards the ball that counts as going for it
CHASE_AIM_COSINE = math.cos(math.radians(30.0))  # moving within 30 degrees of the ball's bearing


@dataclass
class TeamStats:
    goals: int = 0
    possession: float = 0.0  # share of playing time
    shots: int = 0
    passes: int = 0
    localization_error: float = 0.0  # m, mean
    crowding_share: float = 0.0  # share of playing time with 2+ robots going for the ball
    chasing_time: float = 0.0  # s with at least one robot going for the ball
    two_strikers_share: float | None = None  # share of playing time; None: no striker state

    def to_dict(self) -> dict[str, Any]:
        return asdict(self)


@dataclass
class _Tally:
    touch_time: float = 0.0
    shots: int = 0
    passes: int = 0
    loc_sum: float = 0.0
    loc_count: int = 0
    crowded: float = 0.0
    chasing: float = 0.0
    two_strikers: float = 0.0
    has_striker_state: bool = False


@dataclass
class StatsRecorder:
    """Call :meth:`tick` after every ``Match.step()``; :meth:`result` gives the statistics."""

    match: Any  # sim2d.Match
    agents: dict[str, Any]  # robot key -> SoccerAgent (robots without one are left out)
    playing_time: float = 0.0
    tallies: dict[str, _Tally] = field(default_factory=dict)

    def __post_init__(self) -> None:
        self.tallies = {team: _Tally() for team in self.match.config.teams}
        self._ball = self.match.physics.ball_xy
        self._speed = 0.0
        self._touch: int | None = None  # robot index of the last touch
        self._touch_at: tuple[float, float] | None = None
        self._touch_team: str | None = None
        self._positions: dict[str, tuple[float, float]] = {}  # robot key -> last tick's x, y

    def tick(self) -> None:
        m = self.match
        dt = m.dt
        ball = m.physics.ball_xy
        speed = math.dist(ball, self._ball) / dt
        previous_ball, previous_speed = self._ball, self._speed
        self._ball, self._speed = ball, speed
        if m.game.state != "PLAYING":
            self._touch = None
            return
        self.playing_time += dt
        robots = m.robots
        touch = m.physics.last_touch
        if touch is not None:
            robot = robots[touch]
            team = robot.id.team
            self.tallies[team].touch_time += dt
            x, y, _ = robot.xya
            if touch != self._touch:
                self._new_touch(touch, team, (x, y))
            if speed > previous_speed + KICK_SPEEDUP and speed > 0.8:
                if self._is_shot(team, previous_ball, ball):
                    self.tallies[team].shots += 1
        chasers: dict[str, int] = {}
        strikers: dict[str, int] = {}
        for robot in robots:
            x, y, _ = robot.xya
            before = self._positions.get(robot.key, (x, y))
            self._positions[robot.key] = (x, y)
            if robot.penalized:
                continue
            team = robot.id.team
            if _goes_for_ball((x, y), before, ball, dt):
                chasers[team] = chasers.get(team, 0) + 1
            agent = self.agents.get(robot.key)
            if agent is None:
                continue
            striker = agent.in_striker_state
            if striker is not None:
                self.tallies[team].has_striker_state = True
                strikers[team] = strikers.get(team, 0) + striker
            pose = agent.pose
            if pose is not None and robot.id.number != 1:
                x, y, _ = robot.xya
                tally = self.tallies[team]
                tally.loc_sum += math.hypot(pose.x - x, pose.y - y)
                tally.loc_count += 1
        for team, count in chasers.items():
            self.tallies[team].chasing += dt
            if count >= 2:
                self.tallies[team].crowded += dt
        for team, count in strikers.items():
            if count >= 2:
                self.tallies[team].two_strikers += dt

    def _new_touch(self, touch: int, team: str, at: tuple[float, float]) -> None:
        if (
            self._touch is not None
            and self._touch_team == team
            and self._touch_at is not None
            and math.dist(at, self._touch_at) >= PASS_MIN_DISTANCE
        ):
            self.tallies[team].passes += 1
        self._touch, self._touch_team, self._touch_at = touch, team, at

    def _is_shot(self, team: str, before: tuple[float, float], now: tuple[float, float]) -> bool:
        m = self.match
        geo = m.config.field
        sign = m.game.attack_sign(team)
        vx, vy = now[0] - before[0], now[1] - before[1]
        if vx * sign <= 0:
            return False
        goal_x = sign * geo.half_length
        t = (goal_x - now[0]) / vx
        y = now[1] + vy * t
        return bool(abs(y) <= geo.goal_width / 2 + geo.ball_radius)

    def result(self, score: dict[str, int]) -> dict[str, TeamStats]:
        total = max(self.playing_time, 1e-9)
        out: dict[str, TeamStats] = {}
        touched = sum(t.touch_time for t in self.tallies.values()) or 1e-9
        for team, t in self.tallies.items():
            out[team] = TeamStats(
                goals=score.get(team, 0),
                possession=t.touch_time / touched,
                shots=t.shots,
                passes=t.passes,
                localization_error=t.loc_sum / t.loc_count if t.loc_count else math.nan,
                crowding_share=t.crowded / total,
                chasing_time=t.chasing,
                two_strikers_share=t.two_strikers / total if t.has_striker_state else None,
            )
        return out


def _goes_for_ball(
    at: tuple[float, float], before: tuple[float, float], ball: tuple[float, float], dt: float
) -> bool:
    """The robot at ``at`` (``before`` one tick earlier) is at the ball or closing in on it."""
    dx, dy = ball[0] - at[0], ball[1] - at[1]
    distance = math.hypot(dx, dy)
    if distance <= AT_BALL_DISTANCE:
        return True
    if distance > CHASE_RANGE:
        return False
    mx, my = at[0] - before[0], at[1] - before[1]
    towards = (mx * dx + my * dy) / distance
    aimed = towards >= CHASE_AIM_COSINE * math.hypot(mx, my)
    return aimed and towards >= CHASE_SPEED * dt
