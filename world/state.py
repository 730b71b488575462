"""What behaviour reads (``WorldState``) and the facade that keeps it (``WorldModel``)."""

from __future__ import annotations

import math
import time as clock
from collections.abc import Sequence
from dataclasses import dataclass, field

from perception.percepts import BallPercept, Percepts
from sim2d.controller import Pose2D
from sim2d.field import FieldGeometry
from world.ball import BallConfig, BallEstimate, BallModel
from world.frames import PoseUncertainty, field_point
from world.localization.box import Box, PoseBox, half_widths
from world.localization.mci import ConstraintLocalizer, MciConfig
from world.messages import BallMessage, TeammateMessage
from world.odometry import odometry_delta
from world.team_ball import TeamBall, TeamBallConfig, TeamBallModel
from world.teammates import Teammate, TeammateConfig, TeammateTracker
from world.validate import clean_percepts


@dataclass(frozen=True)
class WorldState:
    time: float
    pose: Pose2D  # field frame
    pose_box: PoseBox
    pose_confidence: float  # 0..1
    ball: BallEstimate
    ball_seen_age: float  # s since the own camera last saw the ball (inf: never)
    team_ball: TeamBall | None
    teammates: tuple[Teammate, ...]
    rejected_percepts: int  # percepts dropped as impossible since the start
    localization_resets: int

    @property
    def ball_valid(self) -> bool:
        return self.ball.valid


def best_ball(own: BallEstimate, team: TeamBall | None) -> tuple[float, float] | None:
    """A robot's best ball estimate (field x, y): the team ball when there is one (it fuses
    the own percepts with the teammates'), else where the own model has the ball (the last
    known place, once it is no longer valid), None before the ball was ever seen."""
    if team is not None:
        return team.position
    return own.field_position if math.isfinite(own.seen_age) else None


@dataclass(frozen=True)
class WorldModelConfig:
    mci: MciConfig = field(default_factory=MciConfig)
    ball: BallConfig = field(default_factory=BallConfig)
    team_ball: TeamBallConfig = field(default_factory=TeamBallConfig)
    teammates: TeammateConfig = field(default_factory=TeammateConfig)
    share_own_ball: bool = True  # the own ball percepts join the team ball's measurements
    # a pose box is conservative: one standard deviation of the pose error is about this share
    # of its half-width (measured on the benchmark's runs with the refined pose: 0.08)
    box_sigma: float = 0.08
    # whatever its box says, a robot does not know its pose better than this (the MCI's
    # refined pose errs by 1 to 3 cm in x and y and 0.4 deg on the benchmark's runs)
    min_position_sigma: float = 0.02  # m, in x and in y
    min_heading_sigma: float = math.radians(0.5)
    # a ball percept's distance spread in the team messages, relative to the fitted table: the
    # fit is Gaussian, beyond 3 m the measured radial error is 1.15-1.25 times it, and a camera's
    # distance error persists from tick to tick, which the team ball's filters do not model
    message_distance_scale: float = 2.0
    # the pose's standard deviations in the team messages, relative to pose_uncertainty (whose
    # floors are conservative: the refined pose errs by 1.4 cm and 0.4 deg where it claims
    # 2 cm and 0.66 deg; calibrated on the benchmark's runs, see the README)
    message_pose_scale: float = 0.5


class WorldModel:
    """One robot's world models, updated once per cognition tick."""

    def __init__(
        self,
        number: int,
        field_geometry: FieldGeometry | None = None,
        config: WorldModelConfig | None = None,
        start: PoseBox | None = None,
    ) -> None:
        self.number = number
        self.field = field_geometry or FieldGeometry()
        self.config = cfg = config or WorldModelConfig()
        self.localizer = ConstraintLocalizer(self.field, cfg.mci, start)
        self.ball = BallModel(cfg.ball, cfg.mci.noise)
        self.team_ball = TeamBallModel(cfg.team_ball, self.field)
        self.teammates = TeammateTracker(number, cfg.teammates, cfg.mci.noise)
        self._odometry: Pose2D | None = None
        self.rejected = 0
        self.last_localization_seconds = 0.0  # wall time of the last localisation update
        self.seen_ball: BallMessage | None = None
        self.state: WorldState | None = None

    def update(
        self,
        percepts: Percepts,
        odometry: Pose2D,
        team_ball_messages: Sequence[BallMessage] = (),
        teammate_messages: Sequence[TeammateMessage] = (),
        dt: float = 1.0 / 30.0,
    ) -> WorldState:
        """``odometry`` is the accumulated odometry pose of the robot (as the simulator reports
        it); messages are what teammates sent since the last tick. Impossible odometry or ``dt``
        count as rejected input and as no motion."""
        percepts, dropped = clean_percepts(percepts, self.field)
        self.rejected += dropped
        if not math.isfinite(odometry.x + odometry.y + odometry.theta):  # finite only if each is
            self.rejected += 1
            odometry = self._odometry or Pose2D()
        if not (math.isfinite(dt) and 0.0 <= dt <= 1.0):
            self.rejected += 1
            dt = 0.0
        motion = Pose2D() if self._odometry is None else odometry_delta(self._odometry, odometry)
        self._odometry = odometry
        time = percepts.time if math.isfinite(percepts.time) else 0.0

        self.teammates.receive(teammate_messages, time)
        mates, agreeing = self.teammates.update(
            self.localizer.pose(),
            self._position_sigma(self.localizer.belief),
            percepts.acoustic,
            time,
        )
        began = clock.perf_counter()
        loc = self.localizer.update(percepts, motion, agreeing)
        self.last_localization_seconds = clock.perf_counter() - began

        self.ball.predict(motion, dt)
        pose_sigma = self.pose_uncertainty(loc.box)
        self.seen_ball = None
        if percepts.ball is not None:  # teammates get it even if the own filter gates it
            self.ball.update(percepts.ball)
            self.seen_ball = self._percept_message(percepts.ball, loc.pose, pose_sigma)
        ball = self.ball.estimate(loc.pose, pose_sigma)

        shared = list(team_ball_messages)
        if self.config.share_own_ball and self.seen_ball is not None:
            shared.append(self.seen_ball)
        team = self.team_ball.update(shared, dt)

        self.state = WorldState(
            time=time,
            pose=loc.pose,
            pose_box=loc.box,
            pose_confidence=loc.confidence,
            ball=ball,
            ball_seen_age=ball.seen_age,
            team_ball=team,
            teammates=tuple(mates),
            rejected_percepts=self.rejected + self.ball.rejected,
            localization_resets=self.localizer.resets,
        )
        return self.state

    def _percept_message(
        self, percept: BallPercept, pose: Pose2D, pose_sigma: PoseUncertainty
    ) -> BallMessage:
        """This tick's ball percept as a field measurement: unlike the filtered estimate, its
        percept error is independent from tick to tick, which the team ball's filters assume."""
        cfg = self.config
        bx, by, cov = self.ball.measurement(percept, cfg.message_distance_scale)
        k = cfg.message_pose_scale
        sigma = PoseUncertainty(k * pose_sigma.x, k * pose_sigma.y, k * pose_sigma.theta)
        fx, fy, field_cov = field_point(bx, by, cov, pose, sigma)
        return BallMessage(self.number, (fx, fy), field_cov)

    def percept_message(self) -> BallMessage | None:
        """The ball seen this tick as a field measurement for teammates (None when unseen)."""
        return self.seen_ball

    def pose_uncertainty(self, box: PoseBox) -> PoseUncertainty:
        """Standard deviations of the pose inside ``box``, floored by what localisation can
        guarantee (``min_position_sigma``, ``min_heading_sigma``)."""
        cfg = self.config
        hx, hy, ht = box.half_widths
        return PoseUncertainty(
            max(cfg.min_position_sigma, cfg.box_sigma * hx),
            max(cfg.min_position_sigma, cfg.box_sigma * hy),
            max(cfg.min_heading_sigma, cfg.box_sigma * ht),
        )

    def _position_sigma(self, box: Box) -> float:
        hx, hy, _ = half_widths(box)
        return self.config.box_sigma * math.sqrt(0.5 * (hx * hx + hy * hy))

    def ball_message(self, ball: BallEstimate | None = None) -> BallMessage:
        """The own ball estimate as teammates should receive it."""
        ball = ball or (self.state.ball if self.state else None)
        if ball is None:
            raise ValueError("no ball estimate yet: call update() first")
        return BallMessage(self.number, ball.field_position, ball.field_covariance)

    def pose_message(self) -> TeammateMessage:
        """The own pose as teammates should receive it."""
        if self.state is None:
            raise ValueError("no pose estimate yet: call update() first")
        sigma = self.pose_uncertainty(self.state.pose_box)
        p = self.state.pose
        position = math.sqrt(0.5 * (sigma.x**2 + sigma.y**2))
        return TeammateMessage(self.number, p.x, p.y, p.theta, position, sigma.theta)
