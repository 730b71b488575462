"""Failing controllers: reported with robot and tick; the robot stands still; the match goes on."""

from __future__ import annotations

import math

import pytest

from sim2d.controller import Command, Kick, Observation
from sim2d.match import MAX_LOGGED_ERRORS, CommandError, Match, check_command
from sim2d.scripted import ChaseBall


class Raising:
    def step(self, observation: Observation) -> Command:
        if observation.tick >= 3:
            raise RuntimeError("lost my mind")
        return Command(walk=(0.3, 0.0, 0.0))


class Garbage:
    def __init__(self, value: object) -> None:
        self.value = value

    def step(self, observation: Observation) -> object:
        return self.value


def test_raising_controller_is_reported_and_its_robot_stands_still(sim, caplog) -> None:
    match = Match(sim.config(), seed=1, controllers={"red2": Raising(), "blue2": ChaseBall()})
    result = match.run(3.0)
    warned = [r.getMessage() for r in caplog.records if r.name == "sim2d"]
    assert warned == [
        "controller of red2 failed at tick 3: RuntimeError: lost my mind (it stands still)"
    ]
    errors = [e for e in result.events if e["kind"] == "controller_error"]
    assert errors[0]["robot"] == "red2" and errors[0]["tick"] == 3
    assert "RuntimeError: lost my mind" in errors[0]["error"]
    assert len(errors) == MAX_LOGGED_ERRORS  # later ones are counted, not logged
    assert result.controller_errors["red2"] == result.ticks - 3
    assert match.by_key["red2"].walk == (0.0, 0.0, 0.0)
    assert result.time == pytest.approx(3.0)  # the match went on


@pytest.mark.parametrize(
    ("value", "fragment"),
    [
        (None, "must return a Command, got NoneType"),
        ("walk", "must return a Command, got str"),
        (Command(walk=(math.nan, 0.0, 0.0)), "walk.vx must be a finite number"),
        (Command(walk=(0.1, 0.2)), "walk must be (vx, vy, omega)"),
        (Command(head_pan="left"), "head_pan must be a finite number"),
        (Command(kick=Kick("bicycle")), "kick.kind must be one of"),
        (Command(kick="forward"), "kick must be a Kick or None"),
        (Command(message="hi"), "message must be bytes or None"),
        (Command(sound=1), "sound must be true or false"),
        (Command(overlay=[1]), "overlay must be a dict"),
    ],
)
def test_garbage_commands_are_named(sim, value: object, fragment: str) -> None:
    with pytest.raises(CommandError, match=None) as info:
        check_command(value)
    assert fragment in str(info.value)
    match = Match(sim.config(), seed=1, controllers={"blue3": Garbage(value)})
    result = match.run(0.2)
    assert result.controller_errors == {"blue3": result.ticks}
    assert fragment in result.events[-1]["error"] or any(
        fragment in e.get("error", "") for e in result.events
    )


def test_valid_commands_pass_the_check() -> None:
    check_command(Command())
    check_command(Command(walk=(1, 0, 0), kick=Kick("left", 0.5), sound=True, message=b"x"))


def test_unloggable_overlay_is_reported_but_the_frame_is_written(sim) -> None:
    class Drawer:
        def step(self, observation: Observation) -> Command:
            return Command(overlay={"pose": [0.0, 0.0, object()]})

    match = Match(sim.config(), seed=1, controllers={"red1": Drawer()})
    result = match.run(0.2)
    assert result.controller_errors["red1"] >= 1
    assert "overlay" in next(e for e in result.events if e["kind"] == "controller_error")["error"]


def test_unknown_robot_key_is_rejected() -> None:
    with pytest.raises(KeyError, match="no robot 'green1'"):
        Match(controllers={"green1": ChaseBall()})


def test_numpy_numbers_are_accepted(sim) -> None:
    import numpy as np

    class Numpy:
        def step(self, observation: Observation) -> Command:
            return Command(
                walk=(np.float32(0.2), np.int64(0), np.float64(0.1)), head_pan=np.int32(1)
            )

    match = Match(sim.config(), seed=1, controllers={"red3": Numpy()})
    result = match.run(1.5)
    assert result.controller_errors == {}
    assert match.by_key["red3"].walk[0] == pytest.approx(0.2, abs=1e-6)
