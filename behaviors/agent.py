"""The soccer agent: one robot's cognition loop, a ``sim2d`` controller.

Each cognition tick: perception (camera percepts and acoustic detections) -> world models (own
ball, team ball from the teammates' messages, localisation, teammates) -> input symbols ->
XABSL engine cycle (with the teammates' cooperative messages and a priority from the approach
cost to the ball) -> the basic behaviours' requests become walk, head, kick and sound commands ->
the outgoing team message.

Only perception's sensor models read ``Observation.sensors`` (the ground truth they simulate
sensors from); behaviour and world models see percepts, odometry and messages.
"""

from __future__ import annotations

import math
import time as wallclock
from dataclasses import dataclass
from typing import Any

from behaviors import motion as walk
from behaviors.bindings import SIM_GAME_STATE, Inputs, Requests, register
from behaviors.frames import TeamFrame, to_body, wrap
from behaviors.kicks import KickModel
from behaviors.message import TeamMessage as SoccerMessage
from behaviors.motion import (
    ball_close_in_front,
    ball_in_reach,
    creep_to_ball,
    look_at,
    scan,
)
from behaviors.recording import BehaviourRecorder
from behaviors.sensors import Camera, make_camera
from behaviors.situation import Situation
from behaviors.team import TeamView, approach_cost, mate_cost
from perception.percepts import Percepts
from runtime import Engine, Host, MessageError, encode_message
from sim2d.config import MatchConfig
from sim2d.controller import Command, Kick, Observation, Pose2D, SensorFrame
from sim2d.game import start_pose as sim2d_start_pose
from world import BallMessage, PoseBox, TeammateMessage, WorldModel, WorldState

# kick-off places in the team frame (mm): the kicking-off team and the other one
KICKOFF_SPOTS = {
    True: ((-2700.0, 0.0), (-270.0, 0.0), (-1000.0, 1000.0), (-1000.0, -1000.0)),
    False: ((-2700.0, 0.0), (-925.0, 0.0), (-1400.0, 900.0), (-1400.0, -900.0)),
}
LAYERS = ("perception", "world", "behaviour")
# cooperative messages decoded for one behaviour (its fingerprint), shared by the teammates that
# receive the same bytes: the runtime's messages are immutable
_COOP_DECODED: dict[tuple[Any, bytes], Any] = {}
CONTEST_RADIUS = 0.5  # m: an opponent this close to the ball contests it
OPEN_RADIUS = 0.8  # m: a robot with no opponent this close is open for a pass


@dataclass(frozen=True)
class AgentOptions:
    perception: str = "geometric"
    acoustic: bool = True  # detect teammates' acoustic codes (and emit the own one)
    synchronization_ticks: int = 2  # cycles a capacity/synchronized state must be wanted first
    cognition_hz: float = 10.0  # perception, world models and behaviour; motion runs every tick
    message_interval: float = 0.1  # s between team messages (the radio allows 10 per second)
    message_max_age: float = 0.6  # s a teammate's message stays valid
    overlay: bool = False  # draw estimates in videos (costs log space)
    uncertain_sigma: float = 0.35  # m: position uncertainty above which we scan for landmarks


class SoccerAgent:
    """A ``sim2d`` controller playing the XABSL behaviour in ``code`` as robot ``number``."""

    def __init__(
        self,
        code: str,
        team: str,
        number: int,
        config: MatchConfig | None = None,
        options: AgentOptions | None = None,
        seed: int = 0,
        camera: Camera | None = None,
        match_seed: int = 0,
    ) -> None:
        self.config = config or MatchConfig()
        self.options = opts = options or AgentOptions()
        self.team, self.number = team, number
        self.inputs = Inputs(is_goalie=number == 1)
        self.requests = Requests()
        host = Host()
        register(host, self.inputs, self.requests)
        self.engine = Engine(code, host, source=f"{team}{number}")
        self.engine.synchronization_ticks = opts.synchronization_ticks
        roles = {(s.option, s.state): s.index for s in self.engine.coop_states}
        self._striker_index = roles.get(("field_player", "striker"))
        self._supporter_index = roles.get(("field_player", "supporter"))
        self._role_names = {s.index: s.state for s in self.engine.coop_states}
        self.kicks = KickModel.of(self.config)
        self.camera = camera or make_camera(opts.perception, self.config, seed, match_seed)
        self.acoustic = None
        if opts.acoustic:
            from perception.acoustic import AcousticDetector
            from sim2d.controller import RobotId

            self.acoustic = AcousticDetector(
                RobotId(team, number),
                range(1, self.config.robots_per_team + 1),
                field=self.config.field,
            )
        self.world: WorldModel | None = None
        self.state: WorldState | None = None
        self.view = TeamView(number, opts.message_max_age)
        self.frame = TeamFrame(1)
        self.half = 0
        self.last_sent = -math.inf
        self.last_sound = -math.inf
        self._sound_was = False
        self._heard: set[tuple[int, float]] = set()
        self.pass_target = 0
        self.open_for_pass = True  # no opponent seen close by (told to teammates)
        self.role = ""  # the capacity state executed in the last tick ("" when none)
        self.kicked = False  # a kick was commanded this tick
        self.foreign_messages = 0
        self.lost_frames = 0  # camera frames the perception failed on (counted, not fatal)
        self.profile = dict.fromkeys(LAYERS, 0.0)
        self.camera_seconds = 0.0  # of the perception time, the camera's (one frame a cycle)
        self.cycles = 0  # cognition cycles run
        self._executing: tuple[int, ...] = ()
        self._situation: Situation | None = None
        self._inbox: list[SoccerMessage] = []
        self._last_ball: tuple[float, float] | None = None
        self._cost = math.inf  # own approach cost to the ball (m), sets the priority
        self._kicked_at = -math.inf
        self._last: Command | None = None
        self._next_cycle = -math.inf
        self._coop: dict[int, tuple[bytes, Any]] = {}  # sender -> (coop bytes, decoded)
        self.pushing = walk.PushingGuard()
        self.recorder: BehaviourRecorder | None = None  # behaviour records for the match log

    # -- the loop ---------------------------------------------------------------------------

    def step(self, obs: Observation) -> Command:
        """A cognition cycle when one is due, else the last walk and head request again."""
        game = obs.game
        if game.half != self.half or self.world is None:
            self._start_half(obs)
            self._next_cycle = -math.inf
        # the radio delivers on any tick: keep what arrives until the next cognition cycle
        self._inbox.extend(self.view.receive(obs.messages, obs.time))
        if obs.time < self._next_cycle - 1e-6 and self._last is not None:
            return self._between_cycles(obs)
        period = 1.0 / self.options.cognition_hz
        self._next_cycle = max(self._next_cycle + period, obs.time)
        self.cycles += 1
        self._last = command = self._think(obs)
        if command.kick is not None:
            self._kicked_at = obs.time
        return command

    def _think(self, obs: Observation) -> Command:
        clock = wallclock.perf_counter
        t0 = clock()
        try:
            percepts = self.camera.perceive(obs.sensors)
        except Exception:  # noqa: BLE001 - a frame the camera model cannot make is a lost frame
            self.lost_frames += 1
            percepts = Percepts(time=obs.time)
        self.camera_seconds += clock() - t0
        if self.acoustic is not None:
            percepts.acoustic = self._listen(obs.sensors)
        t1 = clock()
        fresh, self._inbox = self._inbox, []
        balls = [
            BallMessage(m.sender, m.ball, m.ball_covariance)
            for m in fresh
            if m.ball_seen and m.ball_age_ms <= 500 and not m.penalized
        ]
        mates = [
            TeammateMessage(m.sender, *m.pose, 0.15 if m.localization_trusted else 1.0)
            for m in fresh
        ]
        assert self.world is not None
        dt = 1.0 / self.options.cognition_hz
        state = self.state = self.world.update(percepts, obs.odometry, balls, mates, dt)
        t2 = clock()
        ball = self._ball(state)
        self._set_inputs(obs, state, ball)
        self._opponent_inputs(percepts)
        self.engine.priority = 0 if ball is None else max(0, int(10000 - 1000 * self._cost))
        self.requests.clear()
        received = self._coop_messages()
        activation = self.engine.execute(1000.0 * obs.time, list(received.values()))
        command = self._command(obs, state, ball, percepts)
        if self.recorder is not None:
            command.record = self.recorder.record(activation, obs.time, received)
        t3 = clock()
        prof = self.profile
        prof["perception"] += t1 - t0
        prof["world"] += t2 - t1
        prof["behaviour"] += t3 - t2
        return command

    def _start_half(self, obs: Observation) -> None:
        """New half (sides swap): the world models restart from the known start place."""
        self.half = obs.game.half
        self.frame = TeamFrame(obs.game.attack_sign)
        x, y, theta = start_pose(self.config, obs.game.attack_sign, self.number)
        box = PoseBox(x - 0.2, x + 0.2, y - 0.2, y + 0.2, theta - 0.2, theta + 0.2)
        self.world = WorldModel(self.number, self.config.field, start=box)
        self._last_ball = (0.0, 0.0)  # the ball waits on the centre spot for the kick-off

    def _listen(self, frame: SensorFrame) -> list:
        """Acoustic detections, computed once per new teammate emission."""
        new = {
            (s.sender.number, s.start_time)
            for s in frame.sounds
            if s.sender.team == self.team and s.sender.number != self.number
        }
        if not new - self._heard:
            return []
        self._heard = new
        assert self.acoustic is not None
        return self.acoustic.detect(frame)

    # -- inputs -----------------------------------------------------------------------------

    def _ball(self, state: WorldState) -> tuple[float, float, float] | None:
        """The ball this robot plays: field x, y (m) and distance, own model first."""
        own = state.ball
        p = state.pose
        if own.valid and own.seen_age < 2.0:
            bx, by = own.field_position
        elif state.team_ball is not None:
            bx, by = state.team_ball.position
        elif own.valid:
            bx, by = own.field_position
        elif self._last_ball is not None:
            bx, by = self._last_ball  # where it was last known: the search starts there
        else:
            return None
        self._last_ball = (bx, by)
        return bx, by, math.hypot(bx - p.x, by - p.y)

    def _set_inputs(
        self, obs: Observation, state: WorldState, ball: tuple[float, float, float] | None
    ) -> None:
        inp, frame, game = self.inputs, self.frame, obs.game
        pose = state.pose
        inp.game_state = SIM_GAME_STATE.get(game.state, "init")
        inp.penalized = game.penalized
        inp.x, inp.y = frame.point_to_team(pose.x, pose.y)
        inp.theta = frame.angle_to_team(pose.theta)
        hx, hy, _ = state.pose_box.half_widths
        inp.localization_uncertain = 0.5 * math.hypot(hx, hy) > self.options.uncertain_sigma
        own = state.ball
        inp.ball_seen = own.valid and own.seen_age < 0.5
        inp.ball_time_since_seen = min(1e6, 1000.0 * own.seen_age) if own.valid else 1e6
        inp.team_ball_valid = state.team_ball is not None
        if ball is None:
            inp.ball_distance, inp.ball_angle = 8000.0, 0.0
            inp.ball_x, inp.ball_y = 0.0, 0.0
        else:
            bx, by, d = ball
            if inp.ball_seen:
                lx, ly = own.position
            else:
                lx, ly = to_body((pose.x, pose.y, pose.theta), bx, by)
            inp.ball_distance = 1000.0 * math.hypot(lx, ly)
            inp.ball_angle = math.degrees(math.atan2(ly, lx))
            inp.ball_x, inp.ball_y = frame.point_to_team(bx, by)
        self._team_inputs(state, ball)
        kicking_off = game.kickoff_team == self.team
        spots = KICKOFF_SPOTS[kicking_off]
        inp.kickoff_x, inp.kickoff_y = spots[min(self.number, len(spots)) - 1]

    def _opponent_inputs(self, percepts: Percepts) -> None:
        """Opponents the camera sees now: one near the ball, or one near this robot."""
        inp = self.inputs
        ball = self._ball_body()
        near_ball = near_me = False
        for r in percepts.robots:
            if r.team == self.team:
                continue
            if r.distance < OPEN_RADIUS:
                near_me = True
            if ball is not None:
                ox, oy = r.distance * math.cos(r.bearing), r.distance * math.sin(r.bearing)
                near_ball = near_ball or math.hypot(ox - ball[0], oy - ball[1]) < CONTEST_RADIUS
        inp.opponent_near_ball = near_ball
        self.open_for_pass = not near_me

    def _ball_body(self) -> tuple[float, float] | None:
        """The ball in the body frame, as the input symbols give it (m)."""
        inp = self.inputs
        if inp.ball_distance >= 8000.0:
            return None
        d, a = 0.001 * inp.ball_distance, math.radians(inp.ball_angle)
        return d * math.cos(a), d * math.sin(a)

    def _team_inputs(self, state: WorldState, ball: tuple[float, float, float] | None) -> None:
        inp, frame = self.inputs, self.frame
        pose = state.pose
        players = self.view.field_players()
        if ball is None:
            inp.ball_distance_rank = 0.0
        else:
            ball_xy, sign = (ball[0], ball[1]), self.frame.sign
            mine = self._cost = approach_cost((pose.x, pose.y), ball_xy, sign)
            inp.ball_distance_rank = float(
                sum(1 for m in players if mate_cost(m, ball_xy, sign) < mine)
            )
        offer = next((m for m in players if m.pass_intent and m.pass_target == self.number), None)
        partner = offer
        if offer is None:
            partner = self._best_receiver(players)
        inp.pass_offered = offer is not None
        inp.receiver_available = offer is None and partner is not None
        self.pass_target = partner.sender if partner is not None and offer is None else 0
        if partner is None:
            inp.partner_x = inp.partner_y = inp.partner_angle = 0.0
            return
        px, py, _ = partner.pose
        inp.partner_x, inp.partner_y = frame.point_to_team(px, py)
        lx, ly = to_body((pose.x, pose.y, pose.theta), px, py)
        inp.partner_angle = math.degrees(math.atan2(ly, lx))

    def _best_receiver(self, players: list[SoccerMessage]) -> SoccerMessage | None:
        """An open supporter ahead of this robot at a passing distance (the most advanced)."""
        if self.state is None:
            return None
        pose = self.state.pose
        mx, _ = self.frame.point_to_team(pose.x, pose.y)
        best, best_x = None, -math.inf
        for m in players:
            if not self._is_supporter(m):
                continue
            x, y, _ = m.pose
            tx, _ = self.frame.point_to_team(x, y)
            d = math.hypot(x - pose.x, y - pose.y)
            if m.open_for_pass and tx > mx + 300.0 and 0.7 < d < 2.5 and tx > best_x:
                best, best_x = m, tx
        return best

    def _is_supporter(self, mate: SoccerMessage) -> bool:
        if self._supporter_index is None:
            return True
        coop = self._decoded(mate)
        return coop is not None and self._supporter_index in coop.executing

    def _decoded(self, mate: SoccerMessage) -> Any:
        """A teammate's cooperative message (decoded once), None when foreign or empty."""
        cached = self._coop.get(mate.sender)
        if cached is not None and cached[0] == mate.coop:
            return cached[1]
        decoded = None
        if mate.coop:
            key = (self.engine.fingerprint, mate.coop)
            decoded = _COOP_DECODED.get(key)
            if decoded is None:
                try:
                    decoded = self.engine.decode(mate.coop)
                except MessageError:
                    self.foreign_messages += 1
                else:
                    if len(_COOP_DECODED) >= 64:
                        _COOP_DECODED.clear()
                    _COOP_DECODED[key] = decoded
        self._coop[mate.sender] = (mate.coop, decoded)
        return decoded

    def _coop_messages(self) -> dict[int, Any]:
        """Teammate number -> its cooperative message, for the engine."""
        decoded = ((mate.sender, self._decoded(mate)) for mate in self.view.mates())
        return {sender: coop for sender, coop in decoded if coop is not None}

    # -- outputs ----------------------------------------------------------------------------

    def _command(
        self,
        obs: Observation,
        state: WorldState,
        ball: tuple[float, float, float] | None,
        percepts: Percepts,
    ) -> Command:
        pose = state.pose
        me = (pose.x, pose.y, pose.theta)
        own = state.ball
        fresh = own.valid and own.seen_age < 0.5
        if fresh:
            ball_body: tuple[float, float] | None = own.position
        elif ball is not None:
            ball_body = to_body(me, ball[0], ball[1])
        else:
            ball_body = None
        near = [r for r in percepts.robots if r.distance < 0.6]
        obstacles = tuple(
            (r.distance * math.cos(r.bearing), r.distance * math.sin(r.bearing)) for r in near
        )
        opponents = tuple(o for o, r in zip(obstacles, near, strict=True) if r.team != self.team)
        seen_at = obs.time - own.seen_age if own.valid else -math.inf
        self._situation = situation = Situation(
            obs.time, obs.odometry, me, ball_body, own.velocity if fresh else (0.0, 0.0),
            seen_at, obstacles, opponents,
        )  # fmt: skip
        command = self._motion(obs, situation)
        req = self.requests
        if req.sound and not self._sound_was and obs.time - self.last_sound > 1.5:
            command.sound = self.acoustic is not None
            self.last_sound = obs.time
        self._sound_was = req.sound
        coop = self.engine.message  # built once a cycle: roles, statistics and the radio
        executing = self._executing = coop.executing
        self.role = next((self._role_names[i] for i in executing), "")
        if self.number == 1:
            self.role = "goalie"
        if obs.time - self.last_sent >= self.options.message_interval - 1e-9:
            command.message = self._message(obs, state, coop).encode()
            self.last_sent = obs.time
        if self.options.overlay:
            command.overlay = {"pose": list(me), "text": self.role or req.motion[0]}
            if ball is not None:
                command.overlay["ball"] = [ball[0], ball[1]]
        return command

    def _motion(self, obs: Observation, sit: Situation) -> Command:
        """Walk, head and kick for the basic behaviours' requests in situation ``sit``."""
        frame = self.frame
        me, ball_body, obstacles = sit.pose, sit.ball, sit.obstacles
        name, args = self.requests.motion
        command = Command()
        if name == "walk_to":
            tx, ty = frame.point_to_field(args[0], args[1])
            heading = frame.angle_to_field(args[2])
            command.walk = walk.go_to(to_body(me, tx, ty), wrap(heading - me[2]), obstacles)
        elif name == "approach_ball" and ball_body is not None:
            ax, ay = frame.point_to_field(args[0], args[1])
            command.walk = walk.approach_ball(ball_body, to_body(me, ax, ay), obstacles)
        elif name == "kick" and ball_body is not None:
            if obs.time - sit.seen_at < 0.4 and ball_in_reach(ball_body):
                kind = str(args[0]).removeprefix("kick_kind.")
                command.kick = Kick(kind, float(args[1]))
            else:
                command.walk = creep_to_ball(ball_body)
        elif name == "kick_to" and ball_body is not None:
            aim = to_body(me, *frame.point_to_field(args[0], args[1]))
            kick = self.kicks.kick_towards(ball_body, aim, float(args[2]))
            if kick is not None and obs.time - sit.seen_at < 0.4 and ball_in_reach(ball_body):
                command.kick = kick
            elif kick is not None and ball_close_in_front(ball_body):
                command.walk = creep_to_ball(ball_body)
            else:
                command.walk = walk.approach_ball(ball_body, aim, obstacles)
        elif name == "intercept_ball" and ball_body is not None:
            command.walk = walk.intercept(ball_body, sit.ball_velocity, obstacles)
        elif name == "turn":
            command.walk = walk.limit(0.0, 0.0, math.radians(args[0]))
        command.walk = self._keep_inside(self.pushing.limit(command.walk, sit), me)
        head, hargs = self.requests.head
        if head == "scan_head":
            command.head_pan, command.head_tilt = scan(obs.time, hargs[0])
        else:
            command.head_pan, command.head_tilt = look_at(ball_body)
        self.kicked = command.kick is not None
        return command

    def _keep_inside(
        self, request: tuple[float, float, float], me: tuple[float, float, float]
    ) -> tuple[float, float, float]:
        """Drop the part of a walk that would carry the robot over a field line."""
        vx, vy, omega = (float(v) for v in request)
        geo = self.config.field
        x, y, th = me
        c, s = math.cos(th), math.sin(th)
        fx, fy = c * vx - s * vy, s * vx + c * vy  # field-frame velocity
        margin = 0.05
        if (x > geo.half_length - margin and fx > 0) or (x < -geo.half_length + margin and fx < 0):
            fx = 0.0
        if (y > geo.half_width - margin and fy > 0) or (y < -geo.half_width + margin and fy < 0):
            fy = 0.0
        return (c * fx + s * fy, -s * fx + c * fy, omega)

    def _between_cycles(self, obs: Observation) -> Command:
        """Motion between cognition cycles (every other tick, 15 Hz): the last situation moved
        on by odometry, the same requests; on the ticks between, the same walk and head."""
        sit, last = self._situation, self._last
        if sit is None or last is None:
            return Command()
        if obs.tick % 2:
            return Command(last.walk, last.head_pan, last.head_tilt, overlay=last.overlay)
        began = wallclock.perf_counter()
        command = self._motion(obs, sit.moved(obs.odometry, obs.time))
        if command.kick is not None and self._kicked_at > sit.time:
            command.kick = None  # one kick per cognition cycle
        if command.kick is not None:
            self._kicked_at = obs.time
        command.overlay = last.overlay
        self._last = command
        self.profile["behaviour"] += wallclock.perf_counter() - began
        return command

    def _message(self, obs: Observation, state: WorldState, coop: Any) -> SoccerMessage:
        own = state.ball
        pose = state.pose
        hx, hy, _ = state.pose_box.half_widths
        return SoccerMessage(
            sender=self.number,
            pose=(pose.x, pose.y, pose.theta),
            ball=own.field_position,
            ball_covariance=own.field_covariance,
            ball_age_ms=int(min(own.seen_age, 60.0) * 1000) if own.valid else 0xFFFF,
            ball_seen=own.valid and own.seen_age < 0.5,
            pass_intent=self.requests.pass_intent,
            pass_target=self.pass_target if self.requests.pass_intent else 0,
            penalized=obs.game.penalized,
            open_for_pass=self.open_for_pass,
            localization_trusted=0.5 * math.hypot(hx, hy) <= self.options.uncertain_sigma,
            coop=encode_message(coop, self.engine.fingerprint),
        )

    # -- for statistics ---------------------------------------------------------------------

    @property
    def pose(self) -> Pose2D | None:
        """The pose estimate in the field frame (None before the first tick)."""
        return None if self.state is None else self.state.pose

    @property
    def is_striker(self) -> bool:
        """In the striker state; for a behaviour without one: going for the ball."""
        if self._striker_index is None:
            return self.number != 1 and self.requests.motion[0] in ("approach_ball", "kick")
        return self._striker_index in self._executing


def start_pose(config: MatchConfig, attack_sign: int, number: int) -> tuple[float, float, float]:
    """Where the referee puts a robot at the start of a half: where its odometry starts."""
    return sim2d_start_pose(config, attack_sign, number)
