"""The stepping loop: observations out, commands in, physics, rules, radio and the log.

One cognition tick (``timing.cognition_hz``): deliver radio messages, give every controller its
:class:`~sim2d.controller.Observation`, apply the returned commands (head, walk, kick, sound,
message), step the physics ``timing.physics_substeps`` times, update odometry, run the rules
and write a log frame when one is due. Everything random comes from streams seeded by the
match seed, so the same seed and controllers give the same log, byte for byte.
"""

from __future__ import annotations

import logging
import math
import time as wallclock
from collections.abc import Mapping
from dataclasses import dataclass, field, replace
from typing import Any

from sim2d.commands import CommandError, check_command, plain
from sim2d.config import ConfigError, MatchConfig
from sim2d.controller import (
    Command,
    Controller,
    GameInfo,
    Message,
    Observation,
    Pose2D,
    RobotId,
    RobotTruth,
    SensorFrame,
    SoundEmission,
)
from sim2d.game import FINISHED, Game
from sim2d.geometry import wrap_angle
from sim2d.log import FORMAT, VERSION, LoggedMatch, MatchLog, dumps
from sim2d.physics import Physics
from sim2d.radio import SENT, TOO_SOON, Radio
from sim2d.robot import Robot
from sim2d.scripted import scripted_settings

__all__ = ["Match", "MatchResult", "CommandError", "check_command", "rerun", "robot_key"]

MAX_LOGGED_ERRORS = 10  # per robot; later errors are only counted
LOG_FLUSH_SECONDS = 1.0  # simulated time between log flushes, for readers following the file
LOG = logging.getLogger("sim2d")
# controllers by robot key ("red2") or RobotId
Controllers = (
    Mapping[str, Controller] | Mapping[RobotId, Controller] | Mapping[str | RobotId, Controller]
)


@dataclass
class MatchResult:
    score: dict[str, int]
    events: list[dict[str, Any]]
    log: MatchLog
    ticks: int
    time: float  # simulated seconds
    controller_errors: dict[str, int] = field(default_factory=dict)
    profile: dict[str, float] = field(default_factory=dict)  # wall seconds per phase


def robot_key(rid: RobotId) -> str:
    return f"{rid.team}{rid.number}"


class Match:
    """``Match(config, seed, controllers).run()``; controllers map robot keys or ids to
    controllers (robots without one stand still)."""

    def __init__(
        self,
        config: MatchConfig | None = None,
        seed: int = 0,
        controllers: Controllers | None = None,
        log: MatchLog | None = None,
        team_names: Mapping[str, str] | None = None,
    ) -> None:
        """``log`` receives the lines (default: an in-memory :class:`MatchLog`); a file log
        is closed by :meth:`close`. ``team_names`` (team colour -> name) go into the log's
        header for pictures and viewers."""
        self.config = config = config if config is not None else MatchConfig()
        if isinstance(seed, bool) or not isinstance(seed, int):
            raise ConfigError("seed", f"{seed!r} must be a whole number")
        self.seed = seed
        self.dt = 1.0 / config.timing.cognition_hz
        self.substeps = config.timing.physics_substeps
        self.physics = Physics(config)
        self.robots: list[Robot] = []
        for team in config.teams:
            for number in range(1, config.robots_per_team + 1):
                rid = RobotId(team, number)
                self.robots.append(Robot(rid, self.physics, config.robot, seed))
        self.by_key = {r.key: r for r in self.robots}
        self.controllers: dict[str, Controller | None] = {r.key: None for r in self.robots}
        for key, controller in (controllers or {}).items():
            name = robot_key(key) if isinstance(key, RobotId) else key
            if name not in self.controllers:
                known = ", ".join(self.controllers)
                raise KeyError(f"controllers: no robot {name!r} in this match (robots: {known})")
            self.controllers[name] = controller
        self._active: list[tuple[int, Controller]] = [
            (i, active)
            for i, r in enumerate(self.robots)
            if (active := self.controllers[r.key]) is not None
        ]
        self._truth_cache: list[tuple[Any, ...] | None] = [None] * len(self.robots)
        self.radio = Radio(config.radio, [r.id for r in self.robots], seed)
        self.log = log if log is not None else MatchLog()
        self.events: list[dict[str, Any]] = []
        self.errors: dict[str, int] = {}
        self.sounds: list[SoundEmission] = []
        self.overlays: dict[str, dict[Any, Any]] = {}
        self.tick = 0
        self.time = 0.0
        self.profile = {
            "controllers": 0.0,  # building observations and running the controllers
            "physics": 0.0,  # applying commands (walk, head, kicks) and stepping pymunk
            "rules": 0.0,  # odometry and the game controller
            "radio": 0.0,
            "log": 0.0,
        }
        self._log_every = max(1, round(config.timing.cognition_hz / config.timing.log_rate_hz))
        self._flush_every = max(1, round(LOG_FLUSH_SECONDS * config.timing.cognition_hz))
        header = {
            "type": "header",
            "format": FORMAT,
            "version": VERSION,
            "seed": seed,
            "config": config.to_dict(),
            "robots": list(self.by_key),
            "controllers": {
                k: type(c).__name__ if c is not None else None for k, c in self.controllers.items()
            },
            "scripted": scripted_settings(self.controllers),
        }
        if team_names:
            header["team_names"] = {str(k): str(v) for k, v in team_names.items()}
        self.log.add(header)
        self.game = Game(config, self.physics, self.robots, self._emit)
        self.game.start(0.0)
        self._log_frame()

    # -- running ----------------------------------------------------------------------------

    @property
    def finished(self) -> bool:
        return self.game.state == FINISHED

    def run(self, duration: float | None = None) -> MatchResult:
        """Step until FINISHED (or ``duration`` simulated seconds more) and return the result."""
        stop = math.inf if duration is None else self.time + duration - 1e-9
        while not self.finished and self.time < stop:
            self.step()
        return self.result()

    def result(self) -> MatchResult:
        """The result so far; the log ends with an ``end`` line (taken back if play goes on)."""
        self.log.set_end(
            {
                "type": "end",
                "tick": self.tick,
                "time": round(self.time, 4),
                "score": dict(self.game.score),
            }
        )
        return MatchResult(
            dict(self.game.score),
            list(self.events),
            self.log,
            self.tick,
            self.time,
            dict(self.errors),
            dict(self.profile),
        )

    def step(self) -> None:
        """One cognition tick."""
        if self.log.has_end:  # playing on after result(): the end line moves to the end
            self.log.clear_end()
        clock = wallclock.perf_counter
        t0 = clock()
        now = self.time
        inbox = self.radio.deliver_indexed(now)
        t1 = clock()
        commands = self._think(now, inbox)
        t2 = clock()
        outgoing = self._act(commands, now)
        physics = self.physics
        sub = self.dt / self.substeps
        for _ in range(self.substeps):
            physics.step(sub)
        physics.snapshot()
        t3 = clock()
        for index, message in outgoing:
            status = self.radio.send(index, message, now)
            if status != SENT and status != TOO_SOON:
                self._emit("radio", robot=self.robots[index].key, status=status)
        t4 = clock()
        self.tick += 1
        self.time = self.tick * self.dt
        for robot in self.robots:
            if not robot.penalized:
                robot.update_odometry()
        self.game.update(self.time, self.dt)
        t5 = clock()
        if self.tick % self._log_every == 0:
            self._log_frame()
        if self.tick % self._flush_every == 0:
            self.log.flush()
        prof = self.profile
        prof["radio"] += t1 - t0 + t4 - t3
        prof["controllers"] += t2 - t1
        prof["physics"] += t3 - t2
        prof["rules"] += t5 - t4
        prof["log"] += clock() - t5

    def close(self) -> None:
        """Finish the log: its end line (when :meth:`result` was called) and its file."""
        self.log.close()

    # -- controllers ------------------------------------------------------------------------

    def _think(self, now: float, inbox: list[list[Message]] | None) -> list[Command | None]:
        """Ask every controller; the commands are in robot order (None: stand still)."""
        keep = self.config.robot.sound_keep
        if self.sounds and now - self.sounds[0].start_time > keep:
            self.sounds = [s for s in self.sounds if now - s.start_time <= keep]
        robots = self.robots
        commands: list[Command | None] = [None] * len(robots)
        if not self._active:
            return commands
        truths = self._truths()
        ball = self.physics.ball_xy
        sounds = tuple(self.sounds)
        game = self.game
        infos: dict[str, GameInfo] = {}
        for team in self.config.teams:
            infos[team] = GameInfo(
                game.state,
                team,
                game.attack_sign(team),
                game.kickoff_team,
                dict(game.score),
                game.half,
                game.seconds_remaining,
                False,
            )
        tick = self.tick
        for i, controller in self._active:
            robot = robots[i]
            head = robot.head()
            info = infos[robot.id.team]
            if robot.penalized:
                info = replace(
                    info, penalized=True, penalty_seconds_remaining=robot.penalty_until - now
                )
            truth = truths[i]
            sensors = _build(
                SensorFrame,
                time=now,
                pose=truth.pose,
                head=head,
                ball=ball,
                robots=truths,
                sounds=sounds,
            )
            obs = _build(
                Observation,
                robot=robot.id,
                tick=tick,
                time=now,
                odometry=robot.odometry,
                head=head,
                messages=tuple(inbox[i]) if inbox is not None else (),
                game=info,
                sensors=sensors,
            )
            try:
                command = controller.step(obs)
                check_command(command)
            except Exception as exc:  # a controller's failure must not stop the match
                self._controller_error(robot.key, exc)
                command = None
            else:
                if command is not None and command.record:
                    self._log_record(robot.key, tick, now, command.record)
            commands[i] = command
        return commands

    def _truths(self) -> tuple[RobotTruth, ...]:
        """Every robot's true pose; unchanged entries are reused from the previous tick."""
        cache = self._truth_cache
        out = []
        for i, robot in enumerate(self.robots):
            xya = robot.xya
            entry = cache[i]
            if entry is None or entry[0] != xya or entry[1].penalized != robot.penalized:
                x, y, a = xya
                pose = _build(Pose2D, x=x, y=y, theta=wrap_angle(a))
                truth = _build(RobotTruth, id=robot.id, pose=pose, penalized=robot.penalized)
                entry = (xya, truth)
                cache[i] = entry
            out.append(entry[1])
        return tuple(out)

    def _controller_error(
        self, key: str, exc: Exception, consequence: str = "it stands still"
    ) -> None:
        count = self.errors.get(key, 0) + 1
        self.errors[key] = count
        error = f"{type(exc).__name__}: {exc}"
        if count == 1:
            LOG.warning(
                "controller of %s failed at tick %d: %s (%s)", key, self.tick, error, consequence
            )
        if count <= MAX_LOGGED_ERRORS:
            self._emit("controller_error", robot=key, error=error, count=count)

    def _act(self, commands: list[Command | None], now: float) -> list[tuple[int, bytes]]:
        """Apply the commands; returns the outgoing radio messages (robot index, bytes)."""
        game = self.game
        dt = self.dt
        can_walk, can_kick = game.can_walk, game.can_kick
        physics = self.physics
        overlays: dict[str, dict[Any, Any]] = {}
        outgoing: list[tuple[int, bytes]] = []
        for robot, command in zip(self.robots, commands, strict=True):
            penalized = robot.penalized  # off the field: head, sound and radio still work
            if command is None:
                robot.stop()
            else:
                pan, tilt = command.head_pan, command.head_tilt
                if pan != robot.pan or tilt != robot.tilt:
                    robot.move_head(pan, tilt, dt)
                if not can_walk or penalized:
                    robot.stop()
                elif command.walk != robot.last_request:
                    robot.request_walk(*command.walk)
                if command.kick is not None and can_kick and not penalized:
                    velocity = robot.try_kick(
                        command.kick, physics.ball_xy, self.config.field.ball_radius, now
                    )
                    if velocity is not None:
                        physics.set_ball_velocity(*velocity)
                        physics.last_touch = robot.index
                        speed = round(math.hypot(*velocity), 3)
                        self._emit("kick", robot=robot.key, kick=command.kick.kind, speed=speed)
                if command.sound:
                    x, y, _ = robot.xya
                    self.sounds.append(SoundEmission(robot.id, (x, y), now))
                if command.message is not None:
                    outgoing.append((robot.index, command.message))
                if command.overlay:
                    overlays[robot.key] = command.overlay
            if not penalized:
                robot.update_walk(dt, now)
        self.overlays = overlays
        return outgoing

    # -- log --------------------------------------------------------------------------------

    def _emit(self, kind: str, **data: Any) -> None:
        record = {"type": "event", "tick": self.tick, "time": round(self.time, 4), "kind": kind}
        record.update(data)
        self.events.append(record)
        self.log.add(record)

    def _log_record(self, key: str, tick: int, now: float, data: dict[str, Any]) -> None:
        """A controller's own record, as it gave it (only checked to be JSON)."""
        try:
            line = dumps(
                {"type": "record", "tick": tick, "time": round(now, 4), "robot": key, "data": data}
            )
        except (TypeError, ValueError, RecursionError) as exc:
            self._controller_error(key, CommandError(f"record: {exc}"), "the record is left out")
            return
        self.log.add_line(line)

    def _log_frame(self) -> None:
        """One frame line, formatted by hand (fixed decimals) because it is the hot path."""
        game = self.game
        bx, by = self.physics.ball_xy
        two_pi, pi = 2 * math.pi, math.pi
        robots = ",".join(
            f"[{x:.3f},{y:.3f},{(a + pi) % two_pi - pi:.3f},{r.pan:.3f},{r.penalized:d}]"
            for r in self.robots
            for x, y, a in (r.xya,)
        )
        score = ",".join(str(game.score[t]) for t in self.config.teams)
        line = (
            f'{{"type":"frame","tick":{self.tick},"time":{self.time:.4f},"state":"{game.state}",'
            f'"half":{game.half},"score":[{score}],"ball":[{bx:.3f},{by:.3f}],"robots":[{robots}]'
        )
        if self.overlays:
            clean = {}
            for key, overlay in sorted(self.overlays.items()):
                try:
                    clean[key] = plain(overlay)
                except (TypeError, ValueError) as exc:
                    self._controller_error(
                        key, CommandError(f"overlay: {exc}"), "the overlay is left out"
                    )
            if clean:
                line += ',"overlays":' + dumps(clean)
        self.log.add_line(line + "}")


def _build(cls: type, **fields: Any) -> Any:
    """A frozen dataclass without running its ``__init__`` (three times cheaper, hot path).

    Only for the plain data classes of :mod:`sim2d.controller`: no ``__post_init__``, no slots,
    and every field given.
    """
    obj: Any = object.__new__(cls)
    obj.__dict__.update(fields)
    return obj


def rerun(logged: LoggedMatch, controllers: Controllers) -> MatchResult:
    """Play a logged match again from its seed and configuration, as far as the log went.

    With the same controllers the new log equals the old one byte for byte.
    """
    config = MatchConfig.from_dict(logged.header["config"])
    match = Match(config, logged.header["seed"], controllers)
    last = logged.end["tick"] if logged.end else (logged.frames[-1]["tick"] if logged.frames else 0)
    while match.tick < last and not match.finished:
        match.step()
    return match.result()
