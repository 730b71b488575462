"""The input symbols' values, computed from what the robot believes: pure functions.

Each function takes the world state (field frame: m and rad) and returns the values of a group
of input symbols in the team frame the behaviour reads (mm and degrees, the own goal at -x);
:meth:`behaviors.bindings.Inputs.assign` stores them where the engine reads them.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from typing import NamedTuple

from behaviors.bindings import NEVER_MS, NO_BALL_DISTANCE, SIM_GAME_STATE
from behaviors.frames import TeamFrame
from behaviors.message import TeamMessage
from behaviors.options import AgentOptions
from behaviors.team import approach_cost, mate_cost
from perception.percepts import RobotPercept
from sim2d.controller import GameInfo
from sim2d.geometry import to_body
from world import PoseBox, WorldState

# kick-off places in the team frame (mm) by robot number: the kicking-off team and the other one
KICKOFF_SPOTS = {
    True: ((-2700.0, 0.0), (-270.0, 0.0), (-1000.0, 1000.0), (-1000.0, -1000.0)),
    False: ((-2700.0, 0.0), (-925.0, 0.0), (-1400.0, 900.0), (-1400.0, -900.0)),
}

Point = tuple[float, float]


class PlayedBall(NamedTuple):
    """The ball this robot plays, in the field frame."""

    x: float  # m
    y: float  # m
    distance: float  # m from the robot


class RobotSymbols(NamedTuple):
    game_state: str
    penalized: bool
    x: float  # mm
    y: float  # mm
    theta: float  # deg
    localization_uncertain: bool
    kickoff_x: float  # mm
    kickoff_y: float  # mm


class BallSymbols(NamedTuple):
    ball_seen: bool
    ball_time_since_seen: float  # ms
    team_ball_valid: bool
    ball_distance: float  # mm
    ball_angle: float  # deg
    ball_x: float  # mm
    ball_y: float  # mm


class TeamSymbols(NamedTuple):
    ball_distance_rank: float
    pass_offered: bool
    receiver_available: bool
    partner_x: float  # mm
    partner_y: float  # mm
    partner_angle: float  # deg


def position_sigma(box: PoseBox) -> float:
    """A position spread (m) read from the localisation's box."""
    hx, hy, _ = box.half_widths
    return 0.5 * math.hypot(hx, hy)


def ball_seen(state: WorldState, options: AgentOptions) -> bool:
    """The own camera saw the ball just now."""
    own = state.ball
    return own.valid and own.seen_age < options.ball_seen_within


def ball_to_play(
    state: WorldState, last_known: Point | None, options: AgentOptions
) -> PlayedBall | None:
    """The ball to play: the own model while it is recent, else the team ball, else the own
    model, else where the ball was last known (the search starts there)."""
    own = state.ball
    if own.valid and own.seen_age < options.own_ball_memory:
        bx, by = own.field_position
    elif state.team_ball is not None:
        bx, by = state.team_ball.position
    elif own.valid:
        bx, by = own.field_position
    elif last_known is not None:
        bx, by = last_known
    else:
        return None
    pose = state.pose
    return PlayedBall(bx, by, math.hypot(bx - pose.x, by - pose.y))


def ball_in_body(state: WorldState, ball: PlayedBall | None, options: AgentOptions) -> Point | None:
    """The ball in the body frame (m): the camera's when it saw the ball just now."""
    if ball_seen(state, options):
        return state.ball.position
    if ball is None:
        return None
    pose = state.pose
    return to_body((pose.x, pose.y, pose.theta), ball.x, ball.y)


def robot_symbols(
    game: GameInfo,
    state: WorldState,
    frame: TeamFrame,
    number: int,
    kicking_off: bool,
    options: AgentOptions,
) -> RobotSymbols:
    """The game, the own pose and the own kick-off place."""
    pose = state.pose
    x, y = frame.point_to_team(pose.x, pose.y)
    spots = KICKOFF_SPOTS[kicking_off]
    kickoff_x, kickoff_y = spots[min(number, len(spots)) - 1]
    return RobotSymbols(
        game_state=SIM_GAME_STATE.get(game.state, "init"),
        penalized=game.penalized,
        x=x,
        y=y,
        theta=frame.angle_to_team(pose.theta),
        localization_uncertain=position_sigma(state.pose_box) > options.uncertain_sigma,
        kickoff_x=kickoff_x,
        kickoff_y=kickoff_y,
    )


def ball_symbols(
    state: WorldState,
    ball: PlayedBall | None,
    ball_body: Point | None,
    frame: TeamFrame,
    options: AgentOptions,
) -> BallSymbols:
    """Where the ball is (``ball_body``: :func:`ball_in_body`) and how recently it was seen."""
    own = state.ball
    since = min(NEVER_MS, 1000.0 * own.seen_age) if own.valid else NEVER_MS
    seen, team_ball = ball_seen(state, options), state.team_ball is not None
    if ball is None or ball_body is None:
        return BallSymbols(seen, since, team_ball, NO_BALL_DISTANCE, 0.0, 0.0, 0.0)
    lx, ly = ball_body
    ball_x, ball_y = frame.point_to_team(ball.x, ball.y)
    return BallSymbols(
        ball_seen=seen,
        ball_time_since_seen=since,
        team_ball_valid=team_ball,
        ball_distance=1000.0 * math.hypot(lx, ly),
        ball_angle=math.degrees(math.atan2(ly, lx)),
        ball_x=ball_x,
        ball_y=ball_y,
    )


def approach_rank(
    state: WorldState, ball: PlayedBall, players: Sequence[TeamMessage], frame: TeamFrame
) -> tuple[float, float]:
    """The own approach cost to the ball (m) and how many field players have a lower one."""
    pose = state.pose
    ball_xy, sign = (ball.x, ball.y), frame.sign
    cost = approach_cost((pose.x, pose.y), ball_xy, sign)
    return cost, float(sum(1 for m in players if mate_cost(m, ball_xy, sign) < cost))


def team_symbols(
    state: WorldState,
    rank: float,
    offer: TeamMessage | None,
    partner: TeamMessage | None,
    frame: TeamFrame,
) -> TeamSymbols:
    """The ball rank and the pass partner: the teammate offering a pass, or the receiver."""
    if partner is None:
        return TeamSymbols(rank, offer is not None, False, 0.0, 0.0, 0.0)
    pose = state.pose
    px, py, _ = partner.pose
    partner_x, partner_y = frame.point_to_team(px, py)
    lx, ly = to_body((pose.x, pose.y, pose.theta), px, py)
    return TeamSymbols(
        ball_distance_rank=rank,
        pass_offered=offer is not None,
        receiver_available=offer is None,
        partner_x=partner_x,
        partner_y=partner_y,
        partner_angle=math.degrees(math.atan2(ly, lx)),
    )


def opponents_near(
    robots: Sequence[RobotPercept],
    team: str,
    ball_body: Point | None,
    options: AgentOptions,
) -> tuple[bool, bool]:
    """From the robots the camera sees now: (an opponent contests the ball, this robot is open
    for a pass)."""
    near_ball = near_me = False
    for r in robots:
        if r.team == team:
            continue
        if r.distance < options.open_radius:
            near_me = True
        if ball_body is not None:
            ox, oy = r.distance * math.cos(r.bearing), r.distance * math.sin(r.bearing)
            gap = math.hypot(ox - ball_body[0], oy - ball_body[1])
            near_ball = near_ball or gap < options.contest_radius
    return near_ball, not near_me
