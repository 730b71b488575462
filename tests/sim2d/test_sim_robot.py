"""Robots: walking limits, head joints, kicks only in reach, odometry with noise, sounds."""

from __future__ import annotations

import math

import pytest

from sim2d.controller import Command, Kick, Observation
from sim2d.match import Match


class Script:
    def __init__(self, command: Command) -> None:
        self.command = command
        self.seen: list[Observation] = []

    def step(self, observation: Observation) -> Command:
        self.seen.append(observation)
        return self.command


class WalkWhenPlaying:
    def step(self, observation: Observation) -> Command:
        playing = observation.game.state == "PLAYING"
        return Command(walk=(5.0, 0.0, 0.0) if playing else (0.0, 0.0, 0.0))


def test_walking_respects_speed_and_acceleration_limits(sim) -> None:
    script = WalkWhenPlaying()
    match = Match(sim.config(), seed=1, controllers={"red3": script})
    sim.to_playing(match)
    red3 = match.by_key["red3"]
    rc = match.config.robot
    match.step()
    assert red3.walk[0] == pytest.approx(rc.max_acceleration * match.dt)
    x0 = red3.xya[0]
    match.run(2.0)
    assert red3.walk[0] == rc.max_forward
    assert (red3.xya[0] - x0) < rc.max_forward * 2.0 + 0.01


def test_head_moves_with_limited_speed_within_its_limits(sim) -> None:
    script = Script(Command(head_pan=3.0, head_tilt=-2.0))
    match = Match(sim.config(), seed=1, controllers={"blue2": script})
    rc = match.config.robot
    match.step()
    blue2 = match.by_key["blue2"]
    assert blue2.pan == pytest.approx(rc.head_speed * match.dt)
    match.run(2.0)
    assert (blue2.pan, blue2.tilt) == (rc.head_pan_limit, rc.head_tilt_min)
    head = script.seen[-1].head
    assert head.pan == rc.head_pan_limit and head.camera_height == rc.camera_height


def test_kick_only_when_the_ball_is_in_reach_in_front(sim) -> None:
    script = Script(Command(kick=Kick("forward")))
    match = Match(sim.config(), seed=1, controllers={"red3": script})
    sim.to_playing(match)
    red3 = match.by_key["red3"]
    x, y, _ = red3.xya  # facing +x
    match.physics.set_ball(x - 0.3, y)  # behind: no kick
    match.run(0.5)
    assert match.physics.ball.velocity.length < 0.01
    match.physics.set_ball(x + match.config.robot.length / 2 + 0.05, y)
    match.step()
    vx, vy = match.physics.ball.velocity
    assert vx > 1.5 and abs(vy) < 0.6  # forward, with some direction noise
    assert match.physics.last_touch == red3.index
    kick = [e for e in match.events if e["kind"] == "kick"]
    assert [(e["robot"], e["kick"]) for e in kick] == [("red3", "forward")]
    assert kick[0]["speed"] == pytest.approx(math.hypot(vx, vy), abs=0.05)  # minus rolling


def test_side_kick_goes_sideways(sim) -> None:
    match = Match(sim.config(), seed=1, controllers={"red3": Script(Command(kick=Kick("left")))})
    sim.to_playing(match)
    x, y, _ = match.by_key["red3"].xya
    match.physics.set_ball(x + 0.2, y)
    match.step()
    vx, vy = match.physics.ball.velocity
    assert vy > 0.8 and abs(vx) < vy


def test_odometry_follows_the_motion_with_noise(sim) -> None:
    script = Script(Command(walk=(0.3, 0.0, 0.5)))
    match = Match(sim.config(), seed=1, controllers={"red4": script})
    sim.to_playing(match)
    red4 = match.by_key["red4"]
    start_odo = red4.odometry
    x0, y0, a0 = red4.xya
    match.run(3.0)
    x1, y1, a1 = red4.xya
    odo = red4.odometry
    true_turn = a1 - a0
    odo_turn = odo.theta - start_odo.theta
    assert odo_turn == pytest.approx(true_turn, abs=0.1)
    true_dist = math.hypot(x1 - x0, y1 - y0)
    odo_dist = math.hypot(odo.x - start_odo.x, odo.y - start_odo.y)
    assert odo_dist == pytest.approx(true_dist, rel=0.1)
    assert (odo.x, odo.y) != (start_odo.x, start_odo.y)
    assert script.seen[-1].odometry == odo or script.seen[-1].tick == match.tick - 1


def test_sound_appears_in_every_robots_sensor_frame_for_a_while(sim) -> None:
    class Whistle:
        def step(self, observation: Observation) -> Command:
            return Command(sound=observation.tick == 2)

    listener = Script(Command())
    match = Match(sim.config(), seed=1, controllers={"red2": Whistle(), "blue4": listener})
    match.run(0.5)
    heard = [o for o in listener.seen if o.sensors.sounds]
    assert heard and heard[0].tick == 3
    emission = heard[0].sensors.sounds[0]
    assert emission.sender.team == "red" and emission.sender.number == 2
    assert emission.start_time == pytest.approx(2 * match.dt)
    keep = match.config.robot.sound_keep
    assert all(o.time - emission.start_time <= keep + 1e-9 for o in heard)
    assert not listener.seen[-1].sensors.sounds  # forgotten after sound_keep


def test_observation_carries_game_info_and_truth_for_sensor_models(sim) -> None:
    script = Script(Command())
    match = Match(sim.config(), seed=1, controllers={"blue1": script})
    sim.to_playing(match)
    match.step()
    obs = script.seen[-1]
    assert obs.game.team == "blue" and obs.game.attack_sign == -1
    assert obs.game.state == "PLAYING" and obs.game.half == 1
    assert len(obs.sensors.robots) == 8
    assert obs.sensors.pose.x == pytest.approx(match.config.field.half_length - 0.3)


def test_observations_equal_normally_built_ones(sim) -> None:
    import dataclasses

    script = Script(Command())
    match = Match(sim.config(), seed=1, controllers={"red2": script})
    match.run(1.0)
    obs = script.seen[-1]
    rebuilt = dataclasses.replace(obs, sensors=dataclasses.replace(obs.sensors))
    assert rebuilt == obs
    assert set(vars(obs)) == {f.name for f in dataclasses.fields(obs)}
    assert set(vars(obs.sensors)) == {f.name for f in dataclasses.fields(obs.sensors)}


def test_kick_noise_has_the_configured_spread() -> None:
    import statistics

    from sim2d.config import MatchConfig
    from sim2d.controller import RobotId
    from sim2d.physics import Physics
    from sim2d.robot import Robot

    cfg = MatchConfig()
    physics = Physics(cfg)
    robot = Robot(RobotId("red", 2), physics, cfg.robot, seed=5)
    physics.place_robot(robot.index, 0.0, 0.0, 0.0)
    ball = (cfg.robot.length / 2 + 0.05, 0.0)
    angles, speeds = [], []
    for i in range(400):
        vx, vy = robot.try_kick(Kick("forward"), ball, cfg.field.ball_radius, time=float(i))
        angles.append(math.atan2(vy, vx))
        speeds.append(math.hypot(vx, vy))
    assert abs(statistics.mean(angles)) < 0.02
    assert statistics.stdev(angles) == pytest.approx(cfg.robot.kick_direction_noise, rel=0.15)
    assert statistics.mean(speeds) == pytest.approx(cfg.robot.forward_kick_speed, rel=0.03)
    busy = robot.try_kick(Kick("forward"), ball, cfg.field.ball_radius, time=399.1)
    assert busy is None  # still kicking
    dribble = robot.try_kick(Kick("dribble"), ball, cfg.field.ball_radius, time=500.0)
    assert math.hypot(*dribble) < cfg.robot.forward_kick_speed / 2
