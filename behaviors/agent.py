"""The soccer agent: one robot's cognition loop, a ``sim2d`` controller.

:meth:`SoccerAgent.step` runs every simulator tick. When a cognition cycle is due
(:meth:`SoccerAgent.cycle`): perception (camera percepts and acoustic detections) -> world
models (own ball, team ball from the teammates' messages, localisation, teammates) -> input
symbols (:mod:`behaviors.inputs`, pass selection in :mod:`behaviors.passing`) -> XABSL engine
cycle (with the teammates' cooperative states, :mod:`behaviors.cooperation`, and a priority from
the approach cost to the ball) -> the basic behaviours' requests become walk, head and kick
commands (:mod:`behaviors.commands`) -> sound and the outgoing team message. Between cycles
motion runs on the last requests. The tuning numbers are :class:`AgentOptions`.

Only perception's sensor models read ``Observation.sensors`` (the ground truth they simulate
sensors from); behaviour and world models see percepts, odometry and messages.
"""

from __future__ import annotations

import math
import time as clock_source

from behaviors import inputs as symbols
from behaviors.bindings import Inputs, Requests, register
from behaviors.commands import MotionControl
from behaviors.cooperation import SharedDecodings, TeammateStates
from behaviors.frames import TeamFrame
from behaviors.inputs import PlayedBall, Point
from behaviors.message import TeamMessage as SoccerMessage
from behaviors.options import AgentOptions
from behaviors.passing import choose_pass
from behaviors.recording import BehaviourRecorder
from behaviors.sensors import Camera, make_camera
from behaviors.situation import situation_at
from behaviors.sound import Sound
from behaviors.team import TeamView
from perception.percepts import Percepts
from runtime import Activation, Engine, Host, encode_message
from runtime.coop import TeamMessage as CoopMessage
from sim2d.config import MatchConfig
from sim2d.controller import Command, Observation, Pose2D
from sim2d.game import start_pose as sim2d_start_pose
from world import BallMessage, PoseBox, TeammateMessage, WorldModel, WorldState

__all__ = ["LAYERS", "AgentOptions", "SoccerAgent", "start_pose"]

LAYERS = ("perception", "world", "behaviour")  # the agent's share of a match's time
CYCLE_TOLERANCE = 1e-6  # s: a cycle due this close to now runs now
SEND_TOLERANCE = 1e-9  # s: a message due this close to now is sent now
BALL_AGE_CAP = 60.0  # s: the team message's ball age saturates here
NO_BALL_AGE_MS = 0xFFFF  # the team message's ball age of a robot that has no ball


class SoccerAgent:
    """A ``sim2d`` controller playing the XABSL behaviour in ``code`` as robot ``number``.

    ``shared`` decodes the teammates' cooperative messages once for all robots of a match that
    run the same behaviour; each agent makes its own when none is given."""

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
        shared: SharedDecodings | None = None,
    ) -> None:
        self.config = config or MatchConfig()
        self.options = opts = options or AgentOptions()
        self.team, self.number = team, number
        self.is_goalie = number == opts.goalie_number
        self.inputs = Inputs(is_goalie=self.is_goalie)
        self.requests = Requests()
        host = Host()
        register(host, self.inputs, self.requests)
        self.engine = Engine(code, host, source=f"{team}{number}")
        self.engine.synchronization_ticks = opts.synchronization_ticks
        roles = {(s.option, s.state): s.index for s in self.engine.coop_states}
        self._striker_index = roles.get(("field_player", "striker"))
        self._supporter_index = roles.get(("field_player", "supporter"))
        self._role_names = {s.index: s.state for s in self.engine.coop_states}
        self.camera = camera or make_camera(opts.perception, self.config, seed, match_seed)
        self.sound = Sound(team, number, self.config, opts)
        self.world: WorldModel | None = None
        self.state: WorldState | None = None
        self.view = TeamView(number, opts.message_max_age, opts.goalie_number)
        self.mates = TeammateStates(self.engine, shared or SharedDecodings())
        self.motion = MotionControl(self.config, opts)
        self.frame = TeamFrame(1)
        self.half = 0
        self.last_sent = -math.inf  # s, the last team message
        self.pass_target = 0
        self.open_for_pass = True  # no opponent seen close by (told to teammates)
        self.role = ""  # the capacity state executed in the last cycle ("" when none)
        self.lost_frames = 0  # camera frames the perception failed on (counted, not fatal)
        self.profile = dict.fromkeys(LAYERS, 0.0)  # CPU s per layer
        self.camera_seconds = 0.0  # of the perception time, the camera's (one frame a cycle)
        self.cycles = 0  # cognition cycles run
        self._executing: tuple[int, ...] = ()
        self._inbox: list[SoccerMessage] = []
        self._last_ball: tuple[float, float] | None = None
        self._next_cycle = -math.inf
        self.recorder: BehaviourRecorder | None = None  # behaviour records for the match log
        self._activation: Activation | None = None  # the engine's last cycle
        self._received: dict[int, CoopMessage] = {}  # teammate -> its cooperative message

    # -- the loop ---------------------------------------------------------------------------

    def step(self, obs: Observation) -> Command:
        """A cognition cycle when one is due, else motion on the last requests."""
        if obs.game.half != self.half or self.world is None:
            self._start_half(obs)
            self._next_cycle = -math.inf
        # the radio delivers on any tick: keep what arrives until the next cognition cycle
        self._inbox.extend(self.view.receive(obs.messages, obs.time))
        if obs.time < self._next_cycle - CYCLE_TOLERANCE and self.motion.last is not None:
            began = clock_source.thread_time()
            command = self.motion.between_cycles(obs, self.requests)
            self.profile["behaviour"] += clock_source.thread_time() - began
            return command
        self._next_cycle = max(self._next_cycle + 1.0 / self.options.cognition_hz, obs.time)
        self.cycles += 1
        command = self.cycle(obs)
        self.motion.sent(command, obs.time)
        return command

    def cycle(self, obs: Observation) -> Command:
        """One cognition cycle: perception, world models, behaviour, the command."""
        clock = clock_source.thread_time
        t0 = clock()
        percepts = self._perceive(obs)
        t1 = clock()
        state = self._believe(obs, percepts)
        t2 = clock()
        ball, ball_body = self._decide(obs, state, percepts)
        command = self._act(obs, state, percepts, ball, ball_body)
        if self.recorder is not None:
            command.record = self.recorder.record(self._activation, obs.time, self._received)
        t3 = clock()
        prof = self.profile
        prof["perception"] += t1 - t0
        prof["world"] += t2 - t1
        prof["behaviour"] += t3 - t2
        return command

    # -- the steps of a cycle ---------------------------------------------------------------

    def _perceive(self, obs: Observation) -> Percepts:
        began = clock_source.thread_time()
        try:
            percepts = self.camera.perceive(obs.sensors)
        except Exception:  # noqa: BLE001 - a frame the camera model cannot make is a lost frame
            self.lost_frames += 1
            percepts = Percepts(time=obs.time)
        self.camera_seconds += clock_source.thread_time() - began
        if self.sound.on:
            percepts.acoustic = self.sound.listen(obs.sensors)
        return percepts

    def _believe(self, obs: Observation, percepts: Percepts) -> WorldState:
        """The world models updated with the percepts and the messages since the last cycle."""
        opts = self.options
        fresh, self._inbox = self._inbox, []
        balls = [
            BallMessage(m.sender, m.ball, m.ball_covariance)
            for m in fresh
            if m.ball_seen and m.ball_age_ms <= 1000.0 * opts.mate_ball_max_age and not m.penalized
        ]
        mates = [
            TeammateMessage(
                m.sender,
                *m.pose,
                opts.trusted_mate_sigma if m.localization_trusted else opts.untrusted_mate_sigma,
            )
            for m in fresh
        ]
        assert self.world is not None
        dt = 1.0 / opts.cognition_hz
        self.state = self.world.update(percepts, obs.odometry, balls, mates, dt)
        return self.state

    def _decide(
        self, obs: Observation, state: WorldState, percepts: Percepts
    ) -> tuple[PlayedBall | None, Point | None]:
        """The input symbols from the world state, then one engine cycle; returns the ball
        played (field frame) and where it is in the body frame."""
        opts, frame, inputs = self.options, self.frame, self.inputs
        ball = symbols.ball_to_play(state, self._last_ball, opts)
        if ball is not None:
            self._last_ball = (ball.x, ball.y)
        ball_body = symbols.ball_in_body(state, ball, opts)
        kicking_off = obs.game.kickoff_team == self.team
        inputs.assign(symbols.robot_symbols(obs.game, state, frame, self.number, kicking_off, opts))
        inputs.assign(symbols.ball_symbols(state, ball, ball_body, frame, opts))
        players = self.view.field_players()
        rank, priority = 0.0, 0
        if ball is not None:
            cost, rank = symbols.approach_rank(state, ball, players, frame)
            priority = max(0, int(opts.priority_at_ball - 1000.0 * cost))
        choice = choose_pass(self.number, state.pose, players, self._is_supporter, frame, opts)
        self.pass_target = choice.target
        inputs.assign(symbols.team_symbols(state, rank, choice.offer, choice.partner, frame))
        near_ball, self.open_for_pass = symbols.opponents_near(
            percepts.robots, self.team, ball_body, opts
        )
        inputs.opponent_near_ball = near_ball
        self.engine.priority = priority
        self.requests.clear()
        self._received = self.mates.by_sender(self.view.mates())
        self._activation = self.engine.execute(1000.0 * obs.time, list(self._received.values()))
        return ball, ball_body

    def _act(
        self,
        obs: Observation,
        state: WorldState,
        percepts: Percepts,
        ball: PlayedBall | None,
        ball_body: Point | None,
    ) -> Command:
        """The requests of the engine cycle as a command, with sound, message and overlay."""
        opts, req = self.options, self.requests
        situation = situation_at(
            obs.time, obs.odometry, state, ball_body, percepts.robots, self.team, opts
        )
        command = self.motion.at_cycle(req, situation)
        command.sound = self.sound.emit(req.sound, obs.time)
        coop = self.engine.message  # built once a cycle: roles, statistics and the radio
        executing = self._executing = coop.executing
        self.role = next((self._role_names[i] for i in executing), "")
        if self.is_goalie:
            self.role = "goalie"
        if obs.time - self.last_sent >= opts.message_interval - SEND_TOLERANCE:
            command.message = self._message(obs, state, coop).encode()
            self.last_sent = obs.time
        if opts.overlay:
            pose = [round(v, 2) for v in situation.pose]  # cm and 10 mrad: enough to draw
            command.overlay = {"pose": pose, "text": self.role or req.motion[0]}
            if ball is not None:
                command.overlay["ball"] = [round(ball.x, 2), round(ball.y, 2)]
        return command

    # -- helpers ----------------------------------------------------------------------------

    def _start_half(self, obs: Observation) -> None:
        """New half (sides swap): the world models restart from the known start place."""
        opts = self.options
        self.half = obs.game.half
        self.frame = self.motion.frame = TeamFrame(obs.game.attack_sign)
        x, y, theta = start_pose(self.config, obs.game.attack_sign, self.number)
        dp, dh = opts.start_position_spread, opts.start_heading_spread
        box = PoseBox(x - dp, x + dp, y - dp, y + dp, theta - dh, theta + dh)
        self.world = WorldModel(self.number, self.config.field, start=box)
        self._last_ball = (0.0, 0.0)  # the ball waits on the centre spot for the kick-off

    def _is_supporter(self, mate: SoccerMessage) -> bool:
        if self._supporter_index is None:
            return True
        return self.mates.executes(mate, self._supporter_index)

    def _message(self, obs: Observation, state: WorldState, coop: CoopMessage) -> SoccerMessage:
        own, pose = state.ball, state.pose
        ball_seen = symbols.ball_seen(state, self.options)
        ball_age_ms = int(min(own.seen_age, BALL_AGE_CAP) * 1000) if own.valid else NO_BALL_AGE_MS
        return SoccerMessage(
            sender=self.number,
            pose=(pose.x, pose.y, pose.theta),
            ball=own.field_position,
            ball_covariance=own.field_covariance,
            ball_age_ms=ball_age_ms,
            ball_seen=ball_seen,
            pass_intent=self.requests.pass_intent,
            pass_target=self.pass_target if self.requests.pass_intent else 0,
            penalized=obs.game.penalized,
            open_for_pass=self.open_for_pass,
            localization_trusted=symbols.position_sigma(state.pose_box)
            <= self.options.uncertain_sigma,
            coop=encode_message(coop, self.engine.fingerprint),
        )

    # -- for statistics ---------------------------------------------------------------------

    @property
    def foreign_messages(self) -> int:
        """Teammates' cooperative messages this robot's behaviour could not read."""
        return self.mates.foreign_messages

    @property
    def pose(self) -> Pose2D | None:
        """The pose estimate in the field frame (None before the first tick)."""
        return None if self.state is None else self.state.pose

    @property
    def in_striker_state(self) -> bool | None:
        """In the behaviour's `field_player.striker` capacity state; None for a behaviour
        without one."""
        if self._striker_index is None:
            return None
        return self._striker_index in self._executing


def start_pose(config: MatchConfig, attack_sign: int, number: int) -> tuple[float, float, float]:
    """Where the referee puts a robot at the start of a half: where its odometry starts."""
    return sim2d_start_pose(config, attack_sign, number)
