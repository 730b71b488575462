"""Team ball: validity check, 1 m gating, new filters, pruning after 10 iterations, choice by
smallest variance."""

from __future__ import annotations

import math

import numpy as np
import pytest

from world.messages import BallMessage
from world.team_ball import TeamBallConfig, TeamBallModel


def msg(x: float, y: float, var: float = 0.04, sender: int = 2) -> BallMessage:
    return BallMessage(sender, (x, y), (var, 0.0, var))


def test_messages_within_one_metre_join_one_filter() -> None:
    model = TeamBallModel()
    model.update([msg(1.0, 0.0), msg(1.5, 0.3, sender=3)], 1 / 30)
    assert len(model.filters) == 1 and model.filters[0].measurements == 2
    x, y = model.filters[0].position
    assert 1.0 < x < 1.5 and 0.0 < y < 0.3


def test_a_far_message_starts_a_new_filter() -> None:
    model = TeamBallModel(TeamBallConfig(gate_distance=1.0))
    model.update([msg(1.0, 0.0), msg(-1.0, 0.0, sender=3)], 1 / 30)
    assert len(model.filters) == 2


def test_invalid_messages_are_rejected_and_counted() -> None:
    model = TeamBallModel()
    bad = [
        msg(math.nan, 0.0),
        msg(50.0, 0.0),
        BallMessage(2, (0.0, 0.0), (-1.0, 0.0, 0.1)),
        BallMessage(2, (0.0, 0.0), (0.1, 0.5, 0.1)),  # not positive definite
        BallMessage(2, (0.0, 0.0), (math.inf, 0.0, 0.1)),
        BallMessage(2, (0.0, 0.0), (0.1, math.nan, 0.1)),
        BallMessage(2, (0.0, math.inf), (0.1, 0.0, 0.1)),
    ]
    assert model.update(bad, 1 / 30) is None
    assert model.rejected == 7 and not model.filters


def test_a_filter_without_measurements_for_ten_iterations_is_dropped() -> None:
    model = TeamBallModel(TeamBallConfig(max_missed=10))
    model.update([msg(1.0, 0.0)], 1 / 30)
    for _ in range(9):
        assert model.update([], 1 / 30) is not None
    assert model.update([], 1 / 30) is None


def test_every_filter_is_time_updated() -> None:
    model = TeamBallModel()
    model.update([msg(1.0, 0.0)], 1 / 30)
    before = model.filters[0].variance
    model.update([], 1 / 30)
    assert model.filters[0].variance > before


def test_team_ball_is_the_filter_with_smallest_variance() -> None:
    model = TeamBallModel()
    # three robots agree near (1, 1); one mislocalised robot reports the mirrored ball
    for _ in range(5):
        team = model.update(
            [
                msg(1.0, 1.0),
                msg(1.1, 0.9, sender=3),
                msg(0.9, 1.0, sender=4),
                msg(-1, -1, sender=5),
            ],
            1 / 30,
        )
    assert team is not None and team.hypotheses == 2
    assert team.position == pytest.approx((1.0, 0.97), abs=0.05)


def test_an_old_measurement_is_moved_by_the_filters_velocity() -> None:
    model = TeamBallModel()
    model.update([msg(1.0, 0.0)], 1 / 30)
    f = model.filters[0]
    assert f.tracker is not None  # the tracker's velocity counts: it knows about kicks
    f.tracker.x[2] = 1.0  # the ball rolls along +x at 1 m/s
    f.tracker.P[2][2] = f.tracker.P[3][3] = 1e-4
    z, (rxx, _, _) = f.aged((1.0, 0.0), (0.01, 0.0, 0.01), age=0.2)
    assert z == pytest.approx((1.2, 0.0))
    assert rxx > 0.01
    assert f.distance((0.8, 0.0), age=0.2) == pytest.approx(0.0)  # where it was
    assert f.distance((1.0, 0.0), age=0.2) == pytest.approx(0.2)


def test_a_filter_fed_by_several_robots_ends_with_a_smaller_variance() -> None:
    one, three = TeamBallModel(), TeamBallModel()
    for _ in range(30):
        one.update([msg(1.0, 1.0, 0.01)], 1 / 30)
        three.update([msg(1.0, 1.0, 0.01, sender=s) for s in (2, 3, 4)], 1 / 30)
    assert three.filters[0].measurements == 3 * one.filters[0].measurements
    assert three.filters[0].variance < 0.6 * one.filters[0].variance


def mirrored_scenario(config: TeamBallConfig) -> list[float]:
    """Robots 2 and 3 see the ball from afar (3 m, honest 6 cm); robot 4, mirrored through the
    centre spot, sees it from 0.5 m (2 cm). For 2 s all three see it, then only robot 2 and
    robot 4 do: the team ball's errors during that second part."""
    rng = np.random.default_rng(5)
    model, ball, errors = TeamBallModel(config), np.array([1.5, 1.0]), []
    for k in range(120):
        noisy = [
            (s, ball + rng.normal(0.0, sd, 2), sd)
            for s, sd in ((2, 0.06), (3, 0.06), (4, 0.02))
            if s != 3 or k < 60
        ]
        team = model.update(
            [
                msg(-p[0], -p[1], sd * sd, s) if s == 4 else msg(*p, sd * sd, s)
                for s, p, sd in noisy
            ],
            1 / 30,
        )
        assert team is not None
        if k >= 60:
            errors.append(math.dist(team.position, ball))
    return errors


def test_a_close_mirrored_robot_wins_one_against_one_on_variance_alone() -> None:
    errors = mirrored_scenario(TeamBallConfig(distrust_variance=0.0))
    assert max(errors) > 3.0  # the mirrored hypothesis is the team ball


def test_a_sender_disagreeing_with_the_majority_is_distrusted() -> None:
    config = TeamBallConfig()
    errors = mirrored_scenario(config)
    assert max(errors) < 0.1  # one correct robot against the mirrored one: the correct wins
    model = TeamBallModel(config)
    for _ in range(5):
        team = model.update([msg(1.0, 1.0), msg(1.0, 1.0, sender=3), msg(-1, -1, sender=4)], 0.03)
    assert team is not None and team.distrusted == (4,)


def test_trust_comes_back_once_a_sender_agrees_again() -> None:
    model = TeamBallModel(TeamBallConfig(distrust_after=3, distrust_memory=10))
    for _ in range(10):
        model.update([msg(1.0, 1.0), msg(1.0, 1.0, sender=3), msg(-1.0, -1.0, sender=4)], 1 / 30)
    assert model.distrusted(4) and not model.distrusted(2)
    for _ in range(8):
        model.update([msg(1.0, 1.0, sender=s) for s in (2, 3, 4)], 1 / 30)
    assert not model.distrusted(4)


def test_a_message_in_the_gate_but_far_by_its_covariance_does_not_agree() -> None:
    model = TeamBallModel()
    model.disagreements[4] = 5  # robot 4 is distrusted; it is mirrored, the ball near the centre
    for _ in range(5):
        model.update(
            [msg(0.3, 0.0, 0.001), msg(0.3, 0.0, 0.001, 3), msg(-0.3, 0, 0.001, 4)], 1 / 30
        )
    assert len(model.filters) == 1  # its ball lies within the 1 m gate...
    assert model.disagreements[4] >= 5  # ...but 0.6 m away by 3 cm sigmas: no agreement


def rolling_ball_errors(config: TeamBallConfig, kick_at: int = 60) -> tuple[list[float], int]:
    """Three robots see a ball with 5 cm noise, at rest until ``kick_at``, then rolling at
    1 m/s along x: the team ball's errors per iteration and the kicks its filter noticed."""
    rng, dt = np.random.default_rng(3), 1 / 30
    model, ball, speed, errors = TeamBallModel(config), np.array([0.0, 0.5]), 0.0, []
    for k in range(120):
        if k == kick_at:
            speed = 1.0
        ball = ball + (speed * dt, 0.0)
        speed *= math.exp(-config.friction * dt)
        seen = [msg(*(ball + rng.normal(0.0, 0.05, 2)), 0.0025, s) for s in (2, 3, 4)]
        team = model.update(seen, dt)
        assert team is not None
        errors.append(math.dist(team.position, ball))
    return errors, model.filters[0].kicks


def rms(values: list[float]) -> float:
    return math.sqrt(sum(v * v for v in values) / len(values))


def test_the_steady_filter_averages_longer_than_the_tracker_alone() -> None:
    steady, _ = rolling_ball_errors(TeamBallConfig(), kick_at=10**6)
    alone, _ = rolling_ball_errors(TeamBallConfig(steady_accel_noise=0.0), kick_at=10**6)
    assert rms(steady[30:]) < 0.75 * rms(alone[30:])


def test_a_kick_hands_the_steady_filter_the_trackers_state() -> None:
    errors, kicks = rolling_ball_errors(TeamBallConfig())
    assert kicks >= 1
    assert max(errors[75:]) < 0.06  # half a second after the kick it follows the ball
    lagging, _ = rolling_ball_errors(TeamBallConfig(kick_gate=math.inf))  # never noticed
    assert max(lagging[75:]) > 2.0 * max(errors[75:])


def test_without_steady_noise_a_filter_has_no_tracker() -> None:
    model = TeamBallModel(TeamBallConfig(steady_accel_noise=0.0))
    model.update([msg(1.0, 0.0)], 1 / 30)
    assert model.filters[0].tracker is None


def test_the_variance_rule_compares_the_trackers_variance() -> None:
    model = TeamBallModel()
    for _ in range(90):
        model.update([msg(1.0, 1.0, 1.0, sender=4)], 1 / 30)  # a distrusted sender's widening
    f = model.filters[0]
    assert f.tracker is not None
    steady = f.P[0][0] + f.P[1][1]
    assert f.variance == f.tracker.P[0][0] + f.tracker.P[1][1] > 2.0 * steady


def test_two_agreeing_senders_win_back_their_trust_alone() -> None:
    model = TeamBallModel(TeamBallConfig(distrust_after=3))
    model.disagreements.update({2: 5, 3: 5})  # distrusted earlier, e.g. by a mirrored majority
    for _ in range(10):
        model.update([msg(1.0, 1.0, sender=2), msg(1.02, 0.98, sender=3)], 1 / 30)
    assert not model.distrusted(2) and not model.distrusted(3)
    lone = TeamBallModel(TeamBallConfig(distrust_after=3))
    lone.disagreements[4] = 5
    for _ in range(10):
        lone.update([msg(-1.0, -1.0, sender=4)], 1 / 30)
    assert lone.distrusted(4)  # one sender alone never judges itself


def offset_sender_errors(config: TeamBallConfig) -> tuple[list[float], TeamBallModel]:
    """Robots 2 and 3 see a ball at rest with 5 cm noise; robot 4, whose pose is 0.25 m off,
    sends it 0.25 m off with the same claimed certainty: the team ball's errors (after 2 s)."""
    rng, ball = np.random.default_rng(11), np.array([1.0, -0.5])
    model, errors = TeamBallModel(config), []
    for k in range(180):
        seen = [(s, ball + rng.normal(0.0, 0.05, 2)) for s in (2, 3, 4)]
        team = model.update(
            [msg(p[0] + (0.25 if s == 4 else 0.0), p[1], 0.0025, s) for s, p in seen], 1 / 30
        )
        assert team is not None
        if k >= 60:
            errors.append(math.dist(team.position, ball))
    return errors, model


def test_a_sender_with_a_constant_offset_does_not_drag_the_team_ball() -> None:
    errors, model = offset_sender_errors(TeamBallConfig())
    dragged, _ = offset_sender_errors(TeamBallConfig(disagree_gate=0.0))
    assert model.distrusted(4) and not model.distrusted(2) and not model.distrusted(3)
    assert rms(errors) < 0.04  # the two that agree
    assert rms(dragged) > 0.07  # a third of the offset: one filter averages all three
