"""Configuration: defaults are valid, wrong values are rejected by their dotted name and range."""

from __future__ import annotations

import dataclasses

import pytest

from sim2d.config import (
    ConfigError,
    MatchConfig,
    RadioConfig,
    RobotConfig,
    RulesConfig,
    TimingConfig,
)
from sim2d.field import FieldGeometry


def test_defaults_follow_the_2008_league() -> None:
    cfg = MatchConfig()
    assert (cfg.field.length, cfg.field.width) == (6.0, 4.0)
    assert cfg.robots_per_team == 4
    assert cfg.radio.send_rate_hz == 10.0
    assert cfg.rules.penalty_duration == 30.0
    assert cfg.timing.cognition_hz == 30.0


@pytest.mark.parametrize(
    ("build", "path", "fragment"),
    [
        (
            lambda: MatchConfig(robot=RobotConfig(max_forward=-1.0)),
            "robot.max_forward",
            "[0.0, 2.0]",
        ),
        (lambda: MatchConfig(radio=RadioConfig(loss=1.5)), "radio.loss", "[0.0, 1.0]"),
        (
            lambda: MatchConfig(timing=TimingConfig(physics_substeps=0)),
            "timing.physics_substeps",
            "[1, 100]",
        ),
        (
            lambda: MatchConfig(timing=TimingConfig(physics_substeps=2.5)),
            "timing.physics_substeps",
            "whole number",
        ),
        (lambda: MatchConfig(radio=RadioConfig(latency=float("nan"))), "radio.latency", "range"),
        (lambda: MatchConfig(field=FieldGeometry(length=-6.0)), "field.length", "(0, 100]"),
        (lambda: MatchConfig(robots_per_team=9), "robots_per_team", "[1, 6]"),
    ],
)
def test_wrong_value_names_field_and_range(build, path: str, fragment: str) -> None:
    with pytest.raises(ConfigError) as info:
        build()
    assert info.value.path == path
    assert str(info.value).startswith(f"{path}:")
    assert fragment in str(info.value)


def test_inconsistent_values_are_rejected() -> None:
    with pytest.raises(ConfigError, match="robot.head_tilt_min"):
        MatchConfig(robot=RobotConfig(head_tilt_min=1.0, head_tilt_max=0.5))
    rules = dataclasses.replace(MatchConfig().rules, first_kickoff="green")
    with pytest.raises(ConfigError, match="rules.first_kickoff"):
        MatchConfig(rules=rules)


def test_round_trip_through_plain_data() -> None:
    cfg = MatchConfig(radio=RadioConfig(loss=0.25), field=FieldGeometry(length=7.4))
    assert MatchConfig.from_dict(cfg.to_dict()) == cfg


def test_unknown_setting_is_named_with_its_path() -> None:
    with pytest.raises(ConfigError) as info:
        MatchConfig.from_dict({"radio": {"los": 0.1}})
    assert info.value.path == "radio.los"
    assert "loss" in str(info.value)  # the known names are listed
    with pytest.raises(ConfigError, match="^rules: expected a mapping"):
        MatchConfig.from_dict({"rules": 3})


@pytest.mark.parametrize(
    "cfg",
    [
        MatchConfig(robots_per_team=1),
        MatchConfig(robots_per_team=6),
        MatchConfig(field=FieldGeometry(length=7.4, width=5.4, goal_width=1.6)),
        MatchConfig(timing=TimingConfig(cognition_hz=60.0, physics_substeps=1, log_rate_hz=60.0)),
        MatchConfig(
            field=FieldGeometry(team_colors=("green", "white"), yellow_goal_x_sign=-1),
            rules=RulesConfig(first_kickoff="white"),
        ),
    ],
    ids=["one-a-side", "six-a-side", "bigger-field", "60-hz", "other-colours"],
)
def test_other_configurations_play(cfg: MatchConfig) -> None:
    from sim2d.match import Match
    from sim2d.scripted import chase_team

    match = Match(cfg, seed=1, controllers=chase_team(cfg))
    result = match.run(25.0)
    assert result.controller_errors == {}
    assert kinds_of(result.events) >= {"INITIAL", "READY", "SET", "PLAYING"}
    assert all(cfg.field.inside(r.xya[:2], 1.0) for r in match.robots if not r.penalized)


def kinds_of(events: list[dict]) -> set[str]:
    return {e["state"] for e in events if e["kind"] == "state"}
