"""Rules of the game controller: kick-off, goals, ball out, penalties, halves."""

from __future__ import annotations

import math

import pytest

from sim2d.match import Match
from sim2d.scripted import StandStill


def kinds(match: Match, kind: str) -> list[dict]:
    return [e for e in match.events if e["kind"] == kind]


def test_states_run_from_initial_to_playing(sim) -> None:
    match = Match(sim.config(initial_duration=0.5), seed=1)
    states = []
    sim.play_until(match, lambda m: m.game.state == "PLAYING", 5.0)
    states = [e["state"] for e in kinds(match, "state")]
    assert states == ["INITIAL", "READY", "SET", "PLAYING"]


def test_ready_ends_early_when_every_robot_stands_on_a_legal_spot(sim) -> None:
    match = Match(sim.config(ready_duration=45.0), seed=1)
    sim.play_until(match, lambda m: m.game.state == "SET", 5.0)
    assert match.time == pytest.approx(1.0, abs=0.1)  # READY lasts at least 1 s


def test_kickoff_positions_are_legal_and_illegal_robots_are_placed_in_set(sim) -> None:
    match = Match(sim.config(ready_duration=3.0), seed=1)
    sim.play_until(match, lambda m: m.game.state == "READY", 1.0)
    red3 = match.by_key["red3"]
    match.physics.place_robot(red3.index, 1.0, 1.0, 0.0)  # in the opponent half
    sim.play_until(match, lambda m: m.game.state == "SET", 5.0)
    placed = kinds(match, "placed")
    assert [e["robot"] for e in placed] == ["red3"]
    assert all(match.game.is_legal(r) for r in match.robots)
    x, y, _ = red3.xya
    assert x < 0 and (x, y) == pytest.approx(match.game.kickoff_pose(red3)[:2])
    for robot in match.robots:
        if robot.id.team != match.game.kickoff_team:  # defenders stay out of the centre circle
            assert math.hypot(*robot.xya[:2]) >= match.config.field.centre_circle_radius


def test_goal_is_counted_for_the_attacking_team_and_the_other_kicks_off(sim) -> None:
    match = Match(sim.config(), seed=1)
    sim.to_playing(match)
    hl = match.config.field.half_length
    match.physics.set_ball(hl - 0.1, 0.3, 2.0, 0.0)  # red attacks +x in the first half
    sim.play_until(match, lambda m: bool(kinds(m, "goal")), 3.0)
    goal = kinds(match, "goal")[0]
    assert goal["team"] == "red" and goal["score"] == {"red": 1, "blue": 0}
    assert match.game.state == "READY"
    assert match.game.kickoff_team == "blue"
    assert match.physics.ball_xy == (0.0, 0.0)


def test_own_goal_counts_for_the_opponent(sim) -> None:
    match = Match(sim.config(), seed=1)
    sim.to_playing(match)
    hl = match.config.field.half_length
    match.physics.last_touch = match.by_key["red2"].index
    match.physics.set_ball(-hl + 0.1, -0.4, -2.0, 0.0)
    sim.play_until(match, lambda m: bool(kinds(m, "goal")), 3.0)
    goal = kinds(match, "goal")[0]
    assert (goal["team"], goal["by"]) == ("blue", "red2")
    assert match.game.score == {"red": 0, "blue": 1}


def test_ball_out_over_side_line_goes_back_towards_the_kickers_goal(sim) -> None:
    match = Match(sim.config(), seed=1)
    sim.to_playing(match)
    geo, rules = match.config.field, match.config.rules
    match.physics.last_touch = match.by_key["red3"].index
    match.physics.set_ball(0.5, geo.half_width - 0.05, 0.0, 1.0)
    sim.play_until(match, lambda m: bool(kinds(m, "ball_out")), 2.0)
    out = kinds(match, "ball_out")[0]
    assert out["line"] == "side" and out["touched"] == "red"
    assert out["replaced"] == pytest.approx(
        [0.5 - rules.ball_out_distance, geo.half_width - rules.ball_out_inset], abs=0.01
    )
    assert match.physics.ball_xy == pytest.approx(out["replaced"], abs=1e-3)
    assert match.game.state == "PLAYING"


def test_ball_out_over_goal_line_by_the_attacker(sim) -> None:
    match = Match(sim.config(), seed=1)
    sim.to_playing(match)
    geo = match.config.field
    match.physics.last_touch = match.by_key["red2"].index  # red attacks +x
    match.physics.set_ball(geo.half_length - 0.05, 1.5, 1.0, 0.0)
    sim.play_until(match, lambda m: bool(kinds(m, "ball_out")), 2.0)
    out = kinds(match, "ball_out")[0]
    assert out["line"] == "goal"
    assert out["replaced"][0] == pytest.approx(geo.half_length + geo.ball_radius - 1.0, abs=0.03)
    assert out["replaced"][1] == pytest.approx(geo.half_width - 0.2)


def test_leaving_the_field_is_penalized_and_the_robot_returns_on_the_side_line(sim) -> None:
    match = Match(sim.config(penalty_duration=1.0), seed=1)
    sim.to_playing(match)
    red3 = match.by_key["red3"]
    geo = match.config.field
    match.physics.place_robot(red3.index, 0.5, geo.half_width + 0.3, 0.0)
    sim.play_until(match, lambda m: red3.penalized, 0.2)  # the referee looks 10 times a second
    penalty = kinds(match, "penalty")
    assert [(e["robot"], e["reason"]) for e in penalty] == [("red3", "leaving_field")]
    assert red3.penalized and not red3.rb.in_space
    x, y, _ = red3.xya
    assert not geo.inside((x, y))  # removed: off the carpet, beside the field
    sim.play_until(match, lambda m: not red3.penalized, 2.0)
    back = kinds(match, "unpenalized")[0]
    assert back["robot"] == "red3"
    assert abs(back["y"]) == pytest.approx(geo.half_width)
    assert back["x"] < 0  # red's own half in the first half


def test_penalized_robot_sees_it_in_its_game_info(sim) -> None:
    seen = []

    class Spy:
        def step(self, obs):
            seen.append((obs.game.penalized, obs.game.penalty_seconds_remaining))
            return StandStill().step(obs)

    match = Match(sim.config(penalty_duration=5.0), seed=1, controllers={"red3": Spy()})
    sim.to_playing(match)
    match.game.penalize(match.by_key["red3"], "test", match.time)
    match.step()
    assert seen[-1][0] is True and 4.5 < seen[-1][1] <= 5.0
    truth = [t for t in match._truths() if t.id.number == 3 and t.id.team == "red"][0]
    assert truth.penalized


def test_long_pushing_is_penalized_for_the_pusher_only(sim) -> None:
    cfg = sim.config(pushing_duration=1.0)
    match = Match(cfg, seed=1, controllers={"red2": sim.Walk(0.3), "blue2": StandStill()})
    sim.to_playing(match)
    red2, blue2 = match.by_key["red2"], match.by_key["blue2"]
    match.physics.place_robot(red2.index, 0.0, 1.2, 0.0)
    match.physics.place_robot(blue2.index, 0.32, 1.2, math.pi)
    sim.play_until(match, lambda m: bool(kinds(m, "penalty")), 3.0)
    penalty = kinds(match, "penalty")
    assert [(e["robot"], e["reason"]) for e in penalty] == [("red2", "pushing")]
    assert not blue2.penalized


def test_halves_swap_sides_and_kickoff_and_the_match_finishes(sim) -> None:
    match = Match(sim.config(half_duration=2.0, halves=2), seed=1)
    assert match.game.attack_sign("red") == 1
    sim.play_until(match, lambda m: m.game.half == 2 and m.game.state == "PLAYING", 10.0)
    assert match.game.attack_sign("red") == -1 and match.game.attack_sign("blue") == 1
    assert match.game.kickoff_team == "blue"
    assert match.by_key["red1"].xya[0] > 0  # red's goalie now guards the +x goal
    result = match.run()
    assert match.game.state == "FINISHED"
    assert [e["half"] for e in result.events if e["kind"] == "half_end"] == [1, 2]
    assert result.log.text().splitlines()[-1].startswith('{"type":"end"')


def test_a_stuck_ball_is_moved_to_the_centre(sim) -> None:
    match = Match(sim.config(stuck_duration=2.0), seed=1)
    sim.to_playing(match)
    match.physics.set_ball(1.5, 1.5)
    start = match.time
    sim.play_until(match, lambda m: bool(kinds(m, "ball_stuck")), 3.0)
    event = kinds(match, "ball_stuck")[0]
    assert event["at"] == [1.5, 1.5] and event["replaced"] == [0.0, 0.0]
    assert match.time - start == pytest.approx(2.0, abs=0.15)
    assert match.physics.ball_xy == (0.0, 0.0)
    sim.play_until(match, lambda m: len(kinds(m, "ball_stuck")) == 2, 3.0)
    assert kinds(match, "ball_stuck")[1]["replaced"][1] == pytest.approx(
        -(match.config.field.half_width - match.config.rules.ball_out_inset)
    )
