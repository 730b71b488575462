"""The synchronized pass: passer and receiver enter execute_pass together."""

from __future__ import annotations

from behaviors.agent import SoccerAgent
from behaviors.build import load_behavior
from sim2d.config import MatchConfig


def _ready(agent: SoccerAgent, **values: object) -> None:
    inputs = agent.inputs
    inputs.game_state = "playing"
    inputs.localization_uncertain = False
    inputs.ball_seen = True
    inputs.team_ball_valid = True
    inputs.ball_time_since_seen = 0.0
    for name, value in values.items():
        setattr(inputs, name, value)


def test_both_robots_enter_execute_pass_together() -> None:
    code = load_behavior().code
    config = MatchConfig()
    passer = SoccerAgent(code, "red", 2, config, seed=1)
    receiver = SoccerAgent(code, "red", 3, config, seed=2)
    index = next(
        s.index
        for s in passer.engine.coop_states
        if (s.option, s.state) == ("pass_play", "execute_pass")
    )
    for agent, priority in ((passer, 9000), (receiver, 8000)):
        agent.engine.priority = priority
        agent.engine.synchronization_ticks = 3
    first: dict[str, int] = {}
    messages = {passer: [], receiver: []}
    for cycle in range(60):
        now = 200.0 * cycle
        # the passer stands at the ball facing the receiver, 1.5 m ahead of it
        _ready(passer, x=-1500.0, y=0.0, ball_distance=220.0, ball_angle=0.0,
               ball_x=-1280.0, ball_y=0.0, ball_distance_rank=0.0, receiver_available=True,
               partner_x=0.0, partner_y=0.0, partner_angle=0.0)  # fmt: skip
        offered = passer.requests.pass_intent
        _ready(receiver, x=0.0, y=0.0, ball_distance=1280.0, ball_angle=0.0,
               ball_x=-1280.0, ball_y=0.0, ball_distance_rank=1.0, pass_offered=offered,
               partner_x=-1500.0, partner_y=0.0, partner_angle=180.0)  # fmt: skip
        for agent in (passer, receiver):
            agent.requests.clear()
            agent.engine.execute(now, messages[agent])
        messages = {passer: [receiver.engine.message], receiver: [passer.engine.message]}
        for name, agent in (("passer", passer), ("receiver", receiver)):
            if index in agent.engine.message.executing:
                first.setdefault(name, cycle)
    assert "passer" in first, "the pass was never carried out"
    # together: within the one cycle a message takes (each sees the other's previous cycle)
    assert abs(first["passer"] - first["receiver"]) <= 1


def test_a_supporter_plays_the_loose_ball_that_comes_to_it() -> None:
    supporter = SoccerAgent(load_behavior().code, "red", 3, MatchConfig(), seed=1)
    supporter.engine.priority = 5000
    motions = []
    for cycle in range(10):
        near = cycle >= 5  # the ball bounces off a duel to the supporter's feet
        _ready(supporter, x=-1000.0, y=0.0, ball_distance=300.0 if near else 900.0,
               ball_angle=0.0, ball_x=-700.0 if near else -100.0, ball_y=0.0,
               ball_distance_rank=1.0)  # fmt: skip
        supporter.requests.clear()
        supporter.engine.execute(100.0 * cycle, [])
        motions.append(supporter.requests.motion[0])
    assert motions[4] == "walk_to" and motions[-1] == "kick_to"
    roles = {s.index: s.state for s in supporter.engine.coop_states}
    assert [roles[i] for i in supporter.engine.message.executing] == ["supporter"]
