"""Match statistics from the simulator's truth and the agents' beliefs, counted while PLAYING.

- possession: share of playing time in which the team touched the ball last;
- shots: kicks whose straight path crosses the opponent goal line between the posts (with a
  ball-width margin), whether or not they score;
- passes completed: the ball touched by one robot and next by a teammate at least
  ``PASS_MIN_DISTANCE`` away, with no opponent touch in between;
- localisation error: mean distance between each field robot's pose estimate and its true
  pose (robots in play only);
- multi-striker share: share of playing time in which two or more robots of the team were in
  the striker state at once.
"""

from __future__ import annotations

import math
from dataclasses import asdict, dataclass, field
from typing import Any

PASS_MIN_DISTANCE = 0.5  # m between the touching robots
KICK_SPEEDUP = 0.4  # m/s: a jump in ball speed this large after a touch is a kick


@dataclass
class TeamStats:
    goals: int = 0
    possession: float = 0.0  # share of playing time
    shots: int = 0
    passes: int = 0
    localization_error: float = 0.0  # m, mean
    multi_striker_share: float = 0.0  # share of playing time
    striker_time: float = 0.0  # s with at least one striker

    def to_dict(self) -> dict[str, Any]:
        return asdict(self)


@dataclass
class _Tally:
    touch_time: float = 0.0
    shots: int = 0
    passes: int = 0
    loc_sum: float = 0.0
    loc_count: int = 0
    multi: float = 0.0
    striker: float = 0.0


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
        strikers: dict[str, int] = {}
        for robot in robots:
            agent = self.agents.get(robot.key)
            if agent is None or robot.penalized:
                continue
            team = robot.id.team
            if agent.is_striker:
                strikers[team] = strikers.get(team, 0) + 1
            pose = agent.pose
            if pose is not None and robot.id.number != 1:
                x, y, _ = robot.xya
                tally = self.tallies[team]
                tally.loc_sum += math.hypot(pose.x - x, pose.y - y)
                tally.loc_count += 1
        for team, count in strikers.items():
            self.tallies[team].striker += dt
            if count >= 2:
                self.tallies[team].multi += dt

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
                multi_striker_share=t.multi / total,
                striker_time=t.striker,
            )
        return out
