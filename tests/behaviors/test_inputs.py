"""The input symbols and the pass choice, computed from a world state."""

from __future__ import annotations

import math

import pytest

from behaviors.frames import TeamFrame
from behaviors.inputs import (
    PlayedBall,
    ball_in_body,
    ball_symbols,
    ball_to_play,
    opponents_near,
    robot_symbols,
)
from behaviors.message import TeamMessage
from behaviors.options import AgentOptions
from behaviors.passing import choose_pass
from perception.percepts import RobotPercept
from sim2d.controller import GameInfo, Pose2D
from world import PoseBox, WorldState
from world.ball import BallEstimate
from world.team_ball import TeamBall

OPTIONS = AgentOptions()
ORIGIN = Pose2D()


def ball_estimate(
    field: tuple[float, float], body: tuple[float, float], age: float
) -> BallEstimate:
    return BallEstimate(
        body, (0.0, 0.0), field, (0.0, 0.0), (0.01, 0.0, 0.01), (0, 0, 0), age, True
    )


def world(
    pose: Pose2D = ORIGIN,
    ball: BallEstimate | None = None,
    team_ball: tuple[float, float] | None = None,
    box: float = 0.05,
) -> WorldState:
    own = ball or BallEstimate(
        (0, 0), (0, 0), (0, 0), (0, 0), (1, 0, 1), (0, 0, 0), math.inf, False
    )
    team = None if team_ball is None else TeamBall(team_ball, (0.01, 0.0, 0.01), 1, 3)
    pose_box = PoseBox(pose.x - box, pose.x + box, pose.y - box, pose.y + box, -0.1, 0.1)
    return WorldState(0.0, pose, pose_box, 1.0, own, own.seen_age, team, (), 0, 0)


def test_the_ball_played_is_the_own_while_recent_then_the_team_ball_then_the_last_known() -> None:
    recent = world(Pose2D(), ball_estimate((1.0, 0.0), (1.0, 0.0), 0.5), team_ball=(2.0, 1.0))
    assert ball_to_play(recent, None, OPTIONS) == PlayedBall(1.0, 0.0, 1.0)
    old = world(Pose2D(), ball_estimate((1.0, 0.0), (1.0, 0.0), 3.0), team_ball=(2.0, 1.0))
    assert ball_to_play(old, None, OPTIONS)[:2] == (2.0, 1.0)
    nothing = world()
    assert ball_to_play(nothing, (0.5, 0.5), OPTIONS)[:2] == (0.5, 0.5)
    assert ball_to_play(nothing, None, OPTIONS) is None


def test_ball_symbols_are_team_frame_millimetres_and_degrees() -> None:
    pose = Pose2D(-1.0, 0.0, math.pi / 2)  # facing +y
    state = world(pose, team_ball=(-1.0, 1.0))
    ball = ball_to_play(state, None, OPTIONS)
    body = ball_in_body(state, ball, OPTIONS)
    assert body == pytest.approx((1.0, 0.0))  # straight ahead, from the pose
    values = ball_symbols(state, ball, body, TeamFrame(-1), OPTIONS)
    assert not values.ball_seen and values.team_ball_valid
    assert values.ball_distance == pytest.approx(1000.0)
    assert values.ball_angle == pytest.approx(0.0, abs=1e-9)
    assert (values.ball_x, values.ball_y) == pytest.approx((1000.0, -1000.0))  # turned field


def test_robot_symbols_name_the_kickoff_spot_and_an_uncertain_pose() -> None:
    game = GameInfo("READY", "red", 1, "red", {"red": 0, "blue": 0}, 1, 600.0, False)
    sure = robot_symbols(game, world(box=0.05), TeamFrame(1), 2, True, OPTIONS)
    assert sure.game_state == "ready" and not sure.localization_uncertain
    assert (sure.kickoff_x, sure.kickoff_y) == (-270.0, 0.0)
    lost = robot_symbols(game, world(box=1.0), TeamFrame(1), 2, False, OPTIONS)
    assert lost.localization_uncertain and lost.kickoff_x == -925.0


def test_an_opponent_beside_the_ball_contests_it_and_one_close_by_closes_the_pass() -> None:
    ball = (1.0, 0.0)
    beside_ball = RobotPercept("blue", 1.2, 0.0)
    near_ball, open_for_pass = opponents_near([beside_ball], "red", ball, OPTIONS)
    assert near_ball and open_for_pass
    close_by = RobotPercept("blue", 0.5, math.pi / 2)
    assert opponents_near([close_by], "red", ball, OPTIONS) == (False, False)
    assert opponents_near([RobotPercept("red", 0.5, 0.0)], "red", ball, OPTIONS) == (False, True)


def mate(sender: int, x: float, y: float, **changes: object) -> TeamMessage:
    values: dict = dict(ball=(0.0, 0.0), ball_covariance=(0.01, 0.0, 0.01), ball_age_ms=0)
    values.update(changes)
    return TeamMessage(sender, (x, y, 0.0), **values)


def test_a_pass_goes_to_the_most_advanced_open_supporter_at_a_passing_distance() -> None:
    me = Pose2D(-1.0, 0.0, 0.0)
    mates = [
        mate(2, 0.0, 0.5),  # ahead, 1.1 m away
        mate(3, 0.5, 0.0),  # further ahead, 1.5 m away
        mate(4, 1.0, 0.5, open_for_pass=False),  # the furthest, but marked
    ]
    choice = choose_pass(1, me, mates, lambda m: True, TeamFrame(1), OPTIONS)
    assert choice.offer is None and choice.target == 3
    assert choose_pass(1, me, mates, lambda m: m.sender == 2, TeamFrame(1), OPTIONS).target == 2
    # attacking -x: nobody stands ahead
    assert choose_pass(1, me, mates, lambda m: True, TeamFrame(-1), OPTIONS).partner is None


def test_a_pass_offered_to_this_robot_comes_first() -> None:
    offer = mate(2, -2.0, 0.0, pass_intent=True, pass_target=5)
    choice = choose_pass(
        5, Pose2D(), [mate(3, 1.0, 0.0), offer], lambda m: True, TeamFrame(1), OPTIONS
    )
    assert choice.partner is offer and choice.target == 0
