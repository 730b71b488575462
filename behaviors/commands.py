"""The basic behaviours' requests as walk, head and kick commands, at a cognition cycle and
between cycles (the simulator ticks faster than cognition runs).

Between two cycles motion keeps the last requests and the cycle's :class:`Situation`, moved
on by odometry, so kicks and approaches do not wait for the next cycle.
"""

from __future__ import annotations

import math

from behaviors import motion as walk
from behaviors.bindings import Requests
from behaviors.frames import TeamFrame
from behaviors.kicks import KickModel
from behaviors.options import AgentOptions
from behaviors.situation import Situation
from sim2d.config import MatchConfig
from sim2d.controller import Command, Kick, Observation
from sim2d.geometry import to_body, to_field, wrap_angle

Walk = tuple[float, float, float]
Pose = tuple[float, float, float]


class MotionControl:
    """One robot's motion: the requests of the last cycle turned into commands."""

    def __init__(self, config: MatchConfig, options: AgentOptions) -> None:
        self.field = config.field
        self.options = options
        self.kicks = KickModel.of(config)
        self.pushing = walk.PushingGuard()
        self.frame = TeamFrame(1)  # the half's, set by the agent
        self.situation: Situation | None = None  # the last cycle's
        self.last: Command | None = None  # the last command sent
        self.kicked_at = -math.inf  # s, when the last kick was commanded

    def at_cycle(self, requests: Requests, situation: Situation) -> Command:
        """The command of a cognition cycle (the caller adds sound, message and overlay)."""
        self.situation = situation
        return self.command(requests, situation)

    def sent(self, command: Command, time: float) -> None:
        """``command`` went to the robot at ``time``."""
        self.last = command
        if command.kick is not None:
            self.kicked_at = time

    def between_cycles(self, obs: Observation, requests: Requests) -> Command:
        """Motion between cognition cycles, on every ``motion_every_ticks``-th tick: the last
        situation moved on by odometry, the same requests; on the ticks between, the same walk
        and head. At most one kick per cognition cycle."""
        sit, last = self.situation, self.last
        if sit is None or last is None:
            return Command()
        if obs.tick % self.options.motion_every_ticks:
            return Command(last.walk, last.head_pan, last.head_tilt, overlay=last.overlay)
        command = self.command(requests, sit.moved(obs.odometry, obs.time))
        if command.kick is not None and self.kicked_at > sit.time:
            command.kick = None
        command.overlay = last.overlay
        self.sent(command, obs.time)
        return command

    def command(self, requests: Requests, sit: Situation) -> Command:
        """Walk, head and kick for the basic behaviours' requests in situation ``sit``."""
        frame, opts = self.frame, self.options
        me, ball_body, obstacles = sit.pose, sit.ball, sit.obstacles
        fresh = sit.time - sit.seen_at < opts.kick_ball_seen_within
        name, args = requests.motion
        command = Command()
        if name == "walk_to":
            tx, ty = frame.point_to_field(args[0], args[1])
            heading = frame.angle_to_field(args[2])
            command.walk = walk.go_to(to_body(me, tx, ty), wrap_angle(heading - me[2]), obstacles)
        elif name == "approach_ball" and ball_body is not None:
            ax, ay = frame.point_to_field(args[0], args[1])
            command.walk = walk.approach_ball(ball_body, to_body(me, ax, ay), obstacles)
        elif name == "kick" and ball_body is not None:
            if fresh and walk.ball_in_reach(ball_body):
                kind = str(args[0]).removeprefix("kick_kind.")
                command.kick = Kick(kind, float(args[1]))
            else:
                command.walk = walk.creep_to_ball(ball_body)
        elif name == "kick_to" and ball_body is not None:
            aim = to_body(me, *frame.point_to_field(args[0], args[1]))
            kick = self.kicks.kick_towards(ball_body, aim, float(args[2]))
            if kick is not None and fresh and walk.ball_in_reach(ball_body):
                command.kick = kick
            elif kick is not None and walk.ball_close_in_front(ball_body):
                command.walk = walk.creep_to_ball(ball_body)
            else:
                command.walk = walk.approach_ball(ball_body, aim, obstacles)
        elif name == "intercept_ball" and ball_body is not None:
            command.walk = walk.intercept(ball_body, sit.ball_velocity, obstacles)
        elif name == "turn":
            command.walk = walk.limit(0.0, 0.0, math.radians(args[0]))
        command.walk = self.keep_inside(self.pushing.limit(command.walk, sit), me)
        head, head_args = requests.head
        if head == "scan_head":
            command.head_pan, command.head_tilt = walk.scan(sit.time, head_args[0])
        else:
            command.head_pan, command.head_tilt = walk.look_at(ball_body)
        return command

    def keep_inside(self, request: Walk, me: Pose) -> Walk:
        """Drop the part of a walk that would carry the robot over a field line."""
        vx, vy, omega = (float(v) for v in request)
        geo, margin = self.field, self.options.line_margin
        x, y, th = me
        turn = (0.0, 0.0, th)
        fx, fy = to_field(turn, vx, vy)  # field-frame velocity
        if (x > geo.half_length - margin and fx > 0) or (x < -geo.half_length + margin and fx < 0):
            fx = 0.0
        if (y > geo.half_width - margin and fy > 0) or (y < -geo.half_width + margin and fy < 0):
            fy = 0.0
        return (*to_body(turn, fx, fy), omega)
