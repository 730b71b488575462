"""The soccer agent's symbol bindings, team messages and motion requests."""

from __future__ import annotations

import math

import pytest

from behaviors.agent import SoccerAgent, start_pose
from behaviors.build import load_behavior
from behaviors.frames import TeamFrame
from behaviors.message import TeamMessage
from behaviors.motion import approach_ball, ball_in_reach, go_to, limit
from sim2d.config import MatchConfig
from sim2d.controller import (
    GameInfo,
    HeadState,
    Message,
    Observation,
    Pose2D,
    RobotId,
    RobotTruth,
    SensorFrame,
)

CONFIG = MatchConfig()


@pytest.fixture(scope="module")
def code() -> str:
    return load_behavior().code


def observe(
    number: int,
    pose: Pose2D,
    ball: tuple[float, float],
    sign: int = 1,
    state: str = "PLAYING",
    time: float = 0.0,
    messages: tuple[Message, ...] = (),
) -> Observation:
    me = RobotId("red", number)
    head = HeadState(0.0, 0.3, 0.2)
    game = GameInfo(state, "red", sign, "red", {"red": 0, "blue": 0}, 1, 600.0, False)
    truth = (RobotTruth(me, pose),)
    frame = SensorFrame(time, pose, head, ball, truth)
    return Observation(me, int(time * 30), time, Pose2D(), head, messages, game, frame)


def test_team_frame_turns_the_field_for_the_second_half() -> None:
    frame = TeamFrame(-1)
    assert frame.point_to_team(1.0, -0.5) == (-1000.0, 500.0)
    assert frame.point_to_field(-1000.0, 500.0) == (1.0, -0.5)
    assert frame.angle_to_team(0.0) == pytest.approx(-180.0)
    assert frame.angle_to_field(90.0) == pytest.approx(-math.pi / 2)


@pytest.mark.parametrize("sign", [1, -1])
def test_inputs_are_team_frame_millimetres_whichever_side_we_attack(code: str, sign: int) -> None:
    agent = SoccerAgent(code, "red", 3, CONFIG, seed=1)
    x, y, theta = start_pose(CONFIG, sign, 3)
    pose = Pose2D(x, y, theta)
    for k in range(6):
        agent.step(observe(3, pose, (0.0, 0.0), sign, time=k / 10))
    inputs = agent.inputs
    assert inputs.x == pytest.approx(-1700.0, abs=250)  # own half, whatever the field side
    assert inputs.y == pytest.approx(1000 * sign * y, abs=250)
    assert inputs.game_state == "playing" and not inputs.is_goalie
    assert inputs.kickoff_x < 0  # kick-off places are in the own half
    assert agent.engine.input_value("game.state") == "game_state.playing"


def test_every_tick_sends_a_team_message_with_the_engine_coop_bytes(code: str) -> None:
    agent = SoccerAgent(code, "red", 2, CONFIG, seed=1)
    x, y, theta = start_pose(CONFIG, 1, 2)
    command = agent.step(observe(2, Pose2D(x, y, theta), (0.3, 0.0)))
    assert command.message is not None
    message = TeamMessage.decode(command.message)
    assert message.sender == 2
    assert message.pose[0] == pytest.approx(x, abs=0.3)
    other = SoccerAgent(code, "red", 3, CONFIG, seed=2)
    decoded = other.engine.decode(message.coop)  # the same behaviour reads it
    assert decoded.priority == agent.engine.priority


def _mate_message(agent: SoccerAgent, sender: int, pose: tuple, **changes: object) -> Message:
    fields = dict(
        sender=sender,
        pose=pose,
        ball=(0.0, 0.0),
        ball_covariance=(0.01, 0.0, 0.01),
        ball_age_ms=0,
        ball_seen=True,
        coop=agent.engine.message_bytes(),
    )
    fields.update(changes)
    return Message(sender, TeamMessage(**fields).encode())  # type: ignore[arg-type]


def test_rank_and_pass_offer_come_from_teammates_messages(code: str) -> None:
    agent = SoccerAgent(code, "red", 3, CONFIG, seed=1)
    x, y, theta = start_pose(CONFIG, 1, 3)
    pose = Pose2D(x, y, theta)
    agent.step(observe(3, pose, (0.0, 0.0)))
    near = _mate_message(agent, 2, (0.1, 0.0, 0.0))
    offer = _mate_message(agent, 4, (-0.5, 0.5, 0.0), pass_intent=True, pass_target=3)
    agent.step(observe(3, pose, (0.0, 0.0), time=0.1, messages=(near, offer)))
    assert agent.inputs.ball_distance_rank >= 1.0  # robot 2 stands at the ball
    assert agent.inputs.pass_offered
    assert agent.inputs.partner_x == pytest.approx(-500.0, abs=1.0)
    garbage = Message(2, b"not a team message")
    agent.step(observe(3, pose, (0.0, 0.0), time=0.2, messages=(garbage,)))
    assert agent.view.bad_messages == 1


def test_motion_walks_behind_the_ball_and_kicks_only_in_reach() -> None:
    vx, vy, _ = approach_ball((1.5, 0.0), (4.0, 0.0))
    assert vx > 0.2 and abs(vy) < 0.05
    # standing between ball and aim: walk around, not through the ball
    vx, vy, _ = approach_ball((-0.3, 0.0), (3.0, 0.0))
    assert vx < 0.1
    assert ball_in_reach((0.22, 0.0)) and not ball_in_reach((0.5, 0.0))
    assert go_to((0.0, 0.0), 0.0) == (0.0, 0.0, 0.0)
    vx, vy, _ = limit(1.0, 1.0, 0.0)
    assert vx == pytest.approx(vy) and vy <= 0.2 + 1e-9


def test_image_mode_agent_sees_the_ball_in_rendered_pixels(code: str) -> None:
    from behaviors.agent import AgentOptions

    agent = SoccerAgent(code, "red", 2, CONFIG, AgentOptions(perception="image"), seed=3)
    x, y, theta = start_pose(CONFIG, 1, 2)
    pose = Pose2D(x, y, theta)
    ball = (x + 0.05, y + 0.6)  # in front of the robot (it faces +y)
    for k in range(3):
        agent.step(observe(2, pose, ball, time=k / 5))
    assert agent.state is not None and agent.state.ball.valid
    assert agent.inputs.ball_distance == pytest.approx(600.0, abs=150.0)


def test_unknown_perception_mode_is_named() -> None:
    from behaviors.sensors import make_camera

    with pytest.raises(ValueError, match="perception mode 'sonar': expected one of geometric"):
        make_camera("sonar", CONFIG, 0)


def test_the_fast_camera_comes_with_fresh_or_lasting_errors() -> None:
    from behaviors.sensors import make_camera

    assert make_camera("geometric", CONFIG, 0).lasting_errors
    assert make_camera("geometric-lasting", CONFIG, 0).lasting_errors
    assert not make_camera("geometric-fresh", CONFIG, 0).lasting_errors


def test_a_robot_stops_pushing_an_opponent_before_the_referee_would_penalise_it() -> None:
    from behaviors.motion import PushingGuard
    from behaviors.situation import Situation

    guard = PushingGuard()
    opponent = ((0.3, 0.0),)  # touching, straight ahead
    walks = []
    for k in range(30):  # 3 s of walking into it, at 10 Hz
        sit = Situation(
            0.1 * k, Pose2D(), (0.0, 0.0, 0.0), None, (0.0, 0.0), 0.0, opponent, opponent
        )
        walks.append(guard.limit((0.3, 0.1, 0.5), sit))
    assert walks[0] == (0.3, 0.1, 0.5)
    paused = [w for w in walks if w[0] == 0.0]
    assert 3 <= len(paused) <= 8  # a short pause breaks the count, sideways steps and turns stay
    assert all(w[1:] == (0.1, 0.5) for w in paused)
    assert walks.index(paused[0]) <= 20  # well before the 3 s that get a robot penalised
